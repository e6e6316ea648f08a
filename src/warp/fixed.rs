//! The disk, hemisphere and sphere warps on integers: from a 32-bit fixed
//! point sample (what every sampler's `*_fixed` read gives) to f32 values
//! that are multiples of 2^−24, every step an integer operation whose
//! result is one number (the floors of products, a square root and a
//! quotient; polynomial sine and cosine on an octant).
//!
//! * **The same bits everywhere.** No float operation is rounded, so every
//!   CPU, firmware core and GPU computes the same values; the WGSL module
//!   of `table-gen wgsl pixel-screen` carries these functions, bit for bit
//!   the CPU's on lavapipe (`table-gen`'s GPU test).
//! * **Exact bounds, as real numbers.** Each coordinate is rounded toward
//!   0 and the sine and cosine from below, so a disk point has
//!   x² + y² ≤ 1 and a direction x² + y² + z² ≤ 1 exactly, not just after
//!   an f32 product; a direction's length is within 2^−21 of 1; hemisphere
//!   directions have z ≥ 0.
//! * **The exact maps' values** of the same sample to within 2^−22 per
//!   coordinate (tested against f64; the cosine hemisphere's z, which is
//!   ill-conditioned at the rim, through the length): the measure-preserving
//!   maps of [`super`]'s f32 warps, so stratification carries over.
//!
//! ```
//! use bluegrid::warp::fixed;
//! let [x, y] = fixed::disk_concentric([0x4000_0000, 0xc000_0000]);
//! assert!(x * x + y * y <= 1.0);
//! let d = fixed::hemisphere_cosine([u32::MAX, 0]); // the rim
//! assert!(d[2] >= 0.0 && d.iter().all(|c| c.is_finite()));
//! ```

/// 1 in Q31.
const ONE: u32 = 1 << 31;

/// π/4 in Q31, rounded.
const QUARTER_PI: u32 = 1_686_629_713;

/// ⌊a·b / 2^31⌋: the product of two Q31 values in [0, 1].
#[inline(always)]
const fn mul31(a: u32, b: u32) -> u32 {
    ((a as u64 * b as u64) >> 31) as u32
}

/// 1 − p·h/k for Q31 values, k's reciprocal `inv` in Q31 (⌊2^31/k⌋): a
/// Horner step of the alternating series, never below 0 for p ≤ π²/16.
#[inline(always)]
const fn step(p: u32, h: u32, inv: u32) -> u32 {
    ONE - mul31(mul31(p, h), inv)
}

/// (sin φ, cos φ) in Q31, each rounded down (by at most 2^−28), for
/// φ = π/4 · t/2^32 in [0, π/4).
#[inline(always)]
const fn sincos_octant(t: u32) -> (u32, u32) {
    let phi = ((t as u64 * QUARTER_PI as u64) >> 32) as u32;
    let p = mul31(phi, phi);
    // sin φ = φ(1 − φ²/6(1 − φ²/20(1 − φ²/42(1 − φ²/72(1 − φ²/110))))).
    let mut h = ONE - mul31(p, ONE / 110);
    h = step(p, h, ONE / 72);
    h = step(p, h, ONE / 42);
    h = step(p, h, ONE / 20);
    h = step(p, h, ONE / 6);
    let s = mul31(phi, h);
    // cos φ = 1 − φ²/2(1 − φ²/12(1 − φ²/30(1 − φ²/56(1 − φ²/90)))).
    let mut c = ONE - mul31(p, ONE / 90);
    c = step(p, c, ONE / 56);
    c = step(p, c, ONE / 30);
    c = step(p, c, ONE / 12);
    c = step(p, c, ONE / 2);
    // The series and the floors err by under 2 units of 2^−31 either way
    // (measured on 2^22 angles): subtracting 4 puts both at or below the
    // true values, which is what keeps x² + y² ≤ r².
    (s.saturating_sub(MARGIN), c - MARGIN)
}

/// Units of 2^−31 taken off the octant's sine and cosine.
const MARGIN: u32 = 4;

/// ⌊√n⌋ for n < 2^50: one number, computed by `u64::isqrt` on 64-bit
/// targets and digit by digit elsewhere (no 64-bit helper on firmware; the
/// WGSL form's loop).
#[inline(always)]
const fn isqrt(n: u64) -> u32 {
    #[cfg(target_pointer_width = "64")]
    {
        n.isqrt() as u32
    }
    #[cfg(not(target_pointer_width = "64"))]
    {
        isqrt_digits(n)
    }
}

/// ⌊√n⌋ for n < 2^50, digit by digit (the remainder stays below 2^27).
#[cfg(any(test, not(target_pointer_width = "64")))]
#[inline(always)]
const fn isqrt_digits(n: u64) -> u32 {
    let (mut root, mut rem) = (0u32, 0u32);
    let mut i = 25;
    while i > 0 {
        i -= 1;
        rem = (rem << 2) | ((n >> (2 * i)) & 3) as u32;
        root <<= 1;
        let cand = (root << 1) | 1;
        if rem >= cand {
            rem -= cand;
            root |= 1;
        }
    }
    root
}

/// ⌊n·2^32 / m⌋ for n < m ≤ 2^31: a 64-bit division on 64-bit targets,
/// bit by bit elsewhere (and in the WGSL form).
#[inline(always)]
const fn ratio(n: u32, m: u32) -> u32 {
    #[cfg(target_pointer_width = "64")]
    {
        (((n as u64) << 32) / m as u64) as u32
    }
    #[cfg(not(target_pointer_width = "64"))]
    {
        ratio_bits(n, m)
    }
}

/// ⌊n·2^32 / m⌋ for n < m ≤ 2^31, bit by bit (32-bit steps only).
#[cfg(any(test, not(target_pointer_width = "64")))]
#[inline(always)]
const fn ratio_bits(n: u32, m: u32) -> u32 {
    let (mut q, mut rem) = (0u32, n);
    let mut i = 0;
    while i < 32 {
        rem <<= 1;
        q <<= 1;
        if rem >= m {
            rem -= m;
            q |= 1;
        }
        i += 1;
    }
    q
}

/// A Q24 magnitude with a sign, as f32 (exact: at most 2^24).
#[inline(always)]
const fn signed(m: u32, negative: bool) -> f32 {
    let i = m as i32;
    (if negative { -i } else { i }) as f32 * (1.0 / 16_777_216.0)
}

/// The point at Q24 radius `r` (≤ 2^24) and angle 2π·v/2^32, as Q24
/// magnitudes and signs (x, y).
#[inline(always)]
const fn circle(r: u32, v: u32) -> ([u32; 2], [bool; 2]) {
    let octant = v >> 29;
    let mut t = v << 3;
    if octant & 1 == 1 {
        // β = π/2 − ψ in the octant's upper half: ψ from the complement.
        t = !t;
    }
    let (s, c) = sincos_octant(t);
    let (cb, sb) = if octant & 1 == 1 { (s, c) } else { (c, s) };
    // Quadrant q turns (cos β, sin β) by q·π/2.
    let (mx, my, nx, ny) = match octant >> 1 {
        0 => (cb, sb, false, false),
        1 => (sb, cb, true, false),
        2 => (cb, sb, true, true),
        _ => (sb, cb, false, true),
    };
    ([mul31(r, mx), mul31(r, my)], [nx, ny])
}

/// Q24 magnitudes and signs as an f32 pair.
#[inline(always)]
const fn pair(m: [u32; 2], negative: [bool; 2]) -> [f32; 2] {
    [signed(m[0], negative[0]), signed(m[1], negative[1])]
}

/// A point of the unit disk (Shirley–Chiu concentric map, area
/// preserving, density 1/π) from a fixed-point sample; x² + y² ≤ 1
/// exactly.
///
/// ```
/// use bluegrid::warp::fixed;
/// assert_eq!(fixed::disk_concentric([1 << 31, 1 << 31]), [0.0, 0.0]); // the centre
/// assert_eq!(fixed::disk_concentric([u32::MAX, 1 << 31])[1], 0.0); // on the x axis
/// ```
#[must_use]
pub const fn disk_concentric(u: [u32; 2]) -> [f32; 2] {
    let (m, n) = disk_q24(u);
    pair(m, n)
}

/// 2u − 1 in Q31: its magnitude (≤ 2^31) and sign.
#[inline(always)]
const fn split(v: u32) -> (u32, bool) {
    if v >= ONE {
        (v - ONE, false)
    } else {
        (ONE - v, true)
    }
}

/// The disk point as Q24 magnitudes and signs.
#[inline(always)]
const fn disk_q24(u: [u32; 2]) -> ([u32; 2], [bool; 2]) {
    let ((a, na), (b, nb)) = (split(u[0]), split(u[1]));
    let (m, n) = if a > b { (a, b) } else { (b, a) };
    if m == 0 {
        return ([0, 0], [false, false]);
    }
    // φ = π/4 · n/m; on the diagonal the largest angle below π/4.
    let t = if n < m { ratio(n, m) } else { u32::MAX };
    let (s, c) = sincos_octant(t);
    let r = m >> 7;
    let (major, minor) = (mul31(r, c), mul31(r, s));
    if a > b {
        ([major, minor], [na, nb])
    } else {
        ([minor, major], [na, nb])
    }
}

/// √(1 − z²) in Q24 for a Q24 magnitude |z| ≤ 2^24.
#[inline(always)]
const fn rim(z: u32) -> u32 {
    isqrt((1u64 << 48) - z as u64 * z as u64)
}

/// A direction of the upper hemisphere, uniform in solid angle (density
/// 1/(2π)); z is `u[0]`'s top 24 bits, z ≥ 0.
///
/// ```
/// use bluegrid::warp::fixed;
/// let [x, y, z] = fixed::hemisphere_uniform([0, 0]); // on the horizon, along x
/// assert!((1.0 - x).abs() < 1e-6 && y == 0.0 && z == 0.0);
/// ```
#[must_use]
pub const fn hemisphere_uniform(u: [u32; 2]) -> [f32; 3] {
    let z = u[0] >> 8;
    let (m, n) = circle(rim(z), u[1]);
    let [x, y] = pair(m, n);
    [x, y, signed(z, false)]
}

/// A direction of the upper hemisphere with density cos θ / π (the
/// concentric disk lifted onto the hemisphere, as Malley's method).
///
/// ```
/// use bluegrid::warp::fixed;
/// assert_eq!(fixed::hemisphere_cosine([1 << 31, 1 << 31]), [0.0, 0.0, 1.0]); // the pole
/// ```
#[must_use]
pub const fn hemisphere_cosine(u: [u32; 2]) -> [f32; 3] {
    let (m, n) = disk_q24(u);
    let z = isqrt((1u64 << 48) - m[0] as u64 * m[0] as u64 - m[1] as u64 * m[1] as u64);
    let [x, y] = pair(m, n);
    [x, y, signed(z, false)]
}

/// A direction of the unit sphere, uniform in solid angle (density
/// 1/(4π)); z = 1 − 2·`u[0]`, from its top 24 bits.
///
/// ```
/// use bluegrid::warp::fixed;
/// assert_eq!(fixed::sphere_uniform([0, 0]), [0.0, 0.0, 1.0]); // the north pole
/// ```
#[must_use]
pub const fn sphere_uniform(u: [u32; 2]) -> [f32; 3] {
    // 2^24 − 2·⌊u/2^8⌋: in (−2^24, 2^24], even.
    let zs = (1i32 << 24) - 2 * (u[0] >> 8) as i32;
    let z = zs.unsigned_abs();
    let (m, n) = circle(rim(z), u[1]);
    let [x, y] = pair(m, n);
    [x, y, signed(z, zs < 0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The octant's sine and cosine are at or below the true values and
    /// within 2^−28 of them, on 2^21 angles (half hashed) and both ends; the control:
    /// without the margin the cosine is above the truth somewhere.
    #[test]
    fn octant_sine_and_cosine_are_rounded_down() {
        let mut above = false;
        let mut h = 12_345u64;
        for k in 0..1u64 << 21 {
            // Half spread evenly with the ends, half hashed.
            h = crate::parts::splitmix64(h);
            let t = if k & 1 == 0 { ((k << 11) as u32) | (k as u32 >> 10) } else { h as u32 };
            let t = if k == 2 { u32::MAX } else { t };
            let phi = core::f64::consts::FRAC_PI_4 * f64::from(t) / 4_294_967_296.0;
            let (s, c) = sincos_octant(t);
            let (s, c) = (f64::from(s) / 2_147_483_648.0, f64::from(c) / 2_147_483_648.0);
            let (ts, tc) = (libm::sin(phi), libm::cos(phi));
            assert!(s <= ts && ts - s < 1.0 / (1 << 28) as f64, "sin at t = {t}: {s} against {ts}");
            assert!(c <= tc && tc - c < 1.0 / (1 << 28) as f64, "cos at t = {t}: {c} against {tc}");
            let m = f64::from(MARGIN) / 2_147_483_648.0;
            above |= c + m > tc || (s > 0.0 && s + m > ts);
        }
        assert!(above, "the control: the margin was never needed");
    }

    /// The root and the ratio are the floors (what the WGSL form's
    /// digit-by-digit loops compute).
    #[test]
    fn root_and_ratio_are_floors() {
        let root = |n: u64| {
            let r = u64::from(isqrt(n));
            assert!(r * r <= n && (r + 1) * (r + 1) > n, "isqrt({n}) = {r}");
            assert_eq!(isqrt_digits(n), r as u32, "digits of {n}");
        };
        let quotient = |n: u32, m: u32| {
            let q = (u64::from(n) << 32) / u64::from(m);
            assert_eq!((u64::from(ratio(n, m)), u64::from(ratio_bits(n, m))), (q, q), "{n}/{m}");
        };
        for n in [0u64, 1, 2, 3, 4, 15, 16, 17, 1 << 48, (1 << 48) - 1, (1 << 50) - 1] {
            root(n);
        }
        for (n, m) in [(0, 1), (1, 2), (5, 7), (ONE - 1, ONE), (12_345, 1 << 31)] {
            quotient(n, m);
        }
        let mut h = 9u64;
        for _ in 0..100_000 {
            h = crate::parts::splitmix64(h);
            root(h >> 14);
            let r = (h >> 40) as u32;
            root(u64::from(r) * u64::from(r) - u64::from(r > 0));
            let m = ((h as u32) >> 1).max(1);
            quotient((h >> 32) as u32 % m, m);
        }
    }
}
