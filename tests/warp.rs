#![cfg(all(feature = "libm", feature = "ldbn-balanced"))]
//! Warps: measure preservation (moments of 2²⁰ LDBN points within 1e-3),
//! stratification kept by the measure-preserving maps (one point per image
//! of a stratum), and no NaN, infinity or out-of-domain value at the
//! extremes of the input.

use bluegrid::ldbn::{Window, BALANCED};
use bluegrid::warp::{self, Annulus, WarpError};
use std::f64::consts::PI;

/// 2²⁰ LDBN points of a 1024×1024 window.
fn points() -> Vec<[f32; 2]> {
    let w = Window::square([0, 0], 1024).unwrap();
    let mut p = vec![[0.0f32; 2]; 1 << 20];
    assert_eq!(BALANCED.fill(&w, &mut p), Ok(1 << 20));
    p
}

/// Mean of `f` over the points.
fn mean<const D: usize>(pts: &[[f32; D]], f: impl Fn(&[f64; D]) -> f64) -> f64 {
    pts.iter().map(|p| f(&p.map(|c| c as f64))).sum::<f64>() / pts.len() as f64
}

fn close(name: &str, got: f64, want: f64) {
    assert!((got - want).abs() <= 1e-3, "{name}: {got} against {want}");
}

#[test]
fn warps_preserve_measure() {
    let u = points();
    let disk: Vec<[f32; 2]> = u.iter().map(|&p| warp::disk_concentric(p)).collect();
    close("disk E[x]", mean(&disk, |p| p[0]), 0.0);
    close("disk E[y]", mean(&disk, |p| p[1]), 0.0);
    close("disk E[x²]", mean(&disk, |p| p[0] * p[0]), 0.25);
    close("disk E[xy]", mean(&disk, |p| p[0] * p[1]), 0.0);
    close("disk E[r]", mean(&disk, |p| p[0].hypot(p[1])), 2.0 / 3.0);

    let hemi: Vec<[f32; 3]> = u.iter().map(|&p| warp::hemisphere_uniform(p)).collect();
    close("hemisphere E[z]", mean(&hemi, |d| d[2]), 0.5);
    close("hemisphere E[z²]", mean(&hemi, |d| d[2] * d[2]), 1.0 / 3.0);
    close("hemisphere E[x²]", mean(&hemi, |d| d[0] * d[0]), 1.0 / 3.0);
    close("hemisphere E[x]", mean(&hemi, |d| d[0]), 0.0);

    let cos: Vec<[f32; 3]> = u.iter().map(|&p| warp::hemisphere_cosine(p)).collect();
    close("cosine E[z]", mean(&cos, |d| d[2]), 2.0 / 3.0);
    close("cosine E[z²]", mean(&cos, |d| d[2] * d[2]), 0.5);
    close("cosine E[y]", mean(&cos, |d| d[1]), 0.0);
    // The cosine pdf integrates to 1 over the hemisphere, estimated with
    // uniform directions: E[pdf_cos / pdf_uniform] = 1.
    let ratio = |d: &[f64; 3]| (warp::hemisphere_cosine_pdf(d[2] as f32) / warp::HEMISPHERE_UNIFORM_PDF) as f64;
    close("cosine pdf mass", mean(&hemi, ratio), 1.0);

    let sphere: Vec<[f32; 3]> = u.iter().map(|&p| warp::sphere_uniform(p)).collect();
    close("sphere E[z]", mean(&sphere, |d| d[2]), 0.0);
    close("sphere E[z²]", mean(&sphere, |d| d[2] * d[2]), 1.0 / 3.0);
    close("sphere E[y²]", mean(&sphere, |d| d[1] * d[1]), 1.0 / 3.0);
    close("sphere E[xz]", mean(&sphere, |d| d[0] * d[2]), 0.0);

    let tri: Vec<[f32; 3]> = u.iter().map(|&p| warp::triangle_uniform(p)).collect();
    for k in 0..3 {
        close("triangle E[b]", mean(&tri, |b| b[k]), 1.0 / 3.0);
        close("triangle E[b²]", mean(&tri, |b| b[k] * b[k]), 1.0 / 6.0);
    }
    close("triangle E[b0 b1]", mean(&tri, |b| b[0] * b[1]), 1.0 / 12.0);

    let ring = Annulus::new(0.5, 1.0).unwrap();
    let ann: Vec<[f32; 2]> = u.iter().map(|&p| ring.sample(p)).collect();
    close("annulus E[r²]", mean(&ann, |p| p[0] * p[0] + p[1] * p[1]), 0.625);
    close("annulus E[x]", mean(&ann, |p| p[0]), 0.0);
    // E[r] = (2/3)(r1³ − r0³)/(r1² − r0²).
    close("annulus E[r]", mean(&ann, |p| p[0].hypot(p[1])), 2.0 / 3.0 * 0.875 / 0.75);
    close("annulus pdf·area", ring.pdf() as f64 * PI * 0.75, 1.0);
}

/// The square coordinates a warped point came from, for the separable and
/// the concentric maps (their inverses), so each output can be put back in
/// the stratum of the k×k grid it must occupy.
fn inverse(kind: &str, p: &[f32]) -> [f64; 2] {
    let angle = |x: f64, y: f64| (y.atan2(x) / (2.0 * PI)).rem_euclid(1.0);
    let (x, y) = (p[0] as f64, p[1] as f64);
    match kind {
        "hemisphere" => [p[2] as f64, angle(x, y)],
        "sphere" => [(1.0 - p[2] as f64) / 2.0, angle(x, y)],
        "annulus" => [((x * x + y * y) - 0.25) / 0.75, angle(x, y)],
        "disk" => {
            // Undo Shirley–Chiu: r is the larger of |a|, |b| and the angle
            // inside its wedge gives the other.
            let r = x.hypot(y);
            let t = y.atan2(x);
            let (a, b) = if t.abs() <= PI / 4.0 {
                (r, r * t / (PI / 4.0))
            } else if t.abs() >= 3.0 * PI / 4.0 {
                let t = if t > 0.0 { t - PI } else { t + PI };
                (-r, -r * t / (PI / 4.0))
            } else if t > 0.0 {
                (r * (PI / 2.0 - t) / (PI / 4.0), r)
            } else {
                (-r * (-PI / 2.0 - t) / (PI / 4.0), -r)
            };
            [(a + 1.0) / 2.0, (b + 1.0) / 2.0]
        }
        _ => unreachable!(),
    }
}

#[test]
fn measure_preserving_warps_keep_the_strata() {
    let k = 64u32;
    let w = Window::square([17, 33], k).unwrap();
    let mut u = vec![[0.0f32; 2]; (k * k) as usize];
    BALANCED.fill(&w, &mut u).unwrap();
    let ring = Annulus::new(0.5, 1.0).unwrap();
    for kind in ["disk", "hemisphere", "sphere", "annulus"] {
        let mut seen = vec![0u32; (k * k) as usize];
        let mut near_edge = 0;
        for (q, &p) in u.iter().enumerate() {
            let out: Vec<f32> = match kind {
                "disk" => warp::disk_concentric(p).to_vec(),
                "hemisphere" => warp::hemisphere_uniform(p).to_vec(),
                "sphere" => warp::sphere_uniform(p).to_vec(),
                _ => ring.sample(p).to_vec(),
            };
            let back = inverse(kind, &out);
            let cell = back.map(|c| (c * k as f64).floor());
            let want = [(q as u32 % k) as f64, (q as u32 / k) as f64];
            // f32 rounding can move a point across a cell edge only when it
            // lies within 1e-4 of a stratum of that edge.
            let edge = back.iter().any(|c| {
                let f = (c * k as f64).fract();
                !(1e-4..1.0 - 1e-4).contains(&f)
            });
            if cell == want {
                seen[q] += 1;
            } else {
                assert!(edge, "{kind}: point {q} of stratum {want:?} landed in {cell:?}");
                near_edge += 1;
            }
        }
        assert!(near_edge <= 8, "{kind}: {near_edge} points off their stratum's image");
    }
}

#[test]
fn no_nan_inf_or_out_of_domain_at_the_extremes() {
    let below_one = 1.0 - f32::EPSILON / 2.0;
    let edges = [
        0.0f32,
        -0.0,
        f32::from_bits(1),
        f32::MIN_POSITIVE,
        1e-30,
        0.5,
        0.5 - f32::EPSILON / 4.0,
        below_one,
        1.0,
        1.5,
        -3.0,
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
    ];
    let ring = Annulus::new(0.25, 2.0).unwrap();
    let unit_len = |d: [f32; 3]| ((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - 1.0).abs() <= 1e-6;
    for &a in &edges {
        for &b in &edges {
            let u = [a, b];
            let [x, y] = warp::disk_concentric(u);
            assert!(x.is_finite() && y.is_finite() && x * x + y * y <= 1.0, "disk {u:?} -> {x}, {y}");
            let h = warp::hemisphere_uniform(u);
            assert!(h.iter().all(|c| c.is_finite()) && h[2] >= 0.0 && unit_len(h), "hemisphere {u:?} -> {h:?}");
            let c = warp::hemisphere_cosine(u);
            assert!(c.iter().all(|c| c.is_finite()) && c[2] >= 0.0 && unit_len(c), "cosine {u:?} -> {c:?}");
            assert!(warp::hemisphere_cosine_pdf(c[2]).is_finite());
            let s = warp::sphere_uniform(u);
            assert!(s.iter().all(|c| c.is_finite()) && unit_len(s), "sphere {u:?} -> {s:?}");
            let t = warp::triangle_uniform(u);
            assert!(t.iter().all(|&c| (0.0..=1.0).contains(&c)), "triangle {u:?} -> {t:?}");
            assert!((t.iter().sum::<f32>() - 1.0).abs() <= 1e-6, "triangle {u:?} -> {t:?}");
            let p = ring.sample(u);
            let r = (p[0] * p[0] + p[1] * p[1]).sqrt();
            assert!(p.iter().all(|c| c.is_finite()) && (0.25 * (1.0 - 1e-6)..=2.0 * (1.0 + 1e-6)).contains(&r));
        }
    }
    for (inner, outer) in [(1.0, 0.5), (0.5, 0.5), (-0.1, 1.0), (0.0, f32::INFINITY), (f32::NAN, 1.0), (0.0, 1e20)] {
        assert_eq!(Annulus::new(inner, outer), Err(WarpError::BadRadii), "({inner}, {outer})");
    }
    assert_eq!(Annulus::new(0.0, 1.0).unwrap().radii(), [0.0, 1.0]);
}

/// Fixed-point inputs: the extremes of each coordinate and 2^16 hashed.
fn fixed_inputs() -> Vec<[u32; 2]> {
    let edges =
        [0u32, 1, 255, 256, (1 << 31) - 1, 1 << 31, (1 << 31) + 1, 0x2000_0000, 0xe000_0000, u32::MAX - 1, u32::MAX];
    let mut v: Vec<[u32; 2]> = edges.iter().flat_map(|&a| edges.iter().map(move |&b| [a, b])).collect();
    let mut h = 7u64;
    for _ in 0..1 << 16 {
        h = bluegrid::parts::splitmix64(h);
        v.push([h as u32, (h >> 32) as u32]);
    }
    v
}

/// x·2^24 as an exact integer (the fixed warps' values are multiples of
/// 2^−24 up to 1).
fn q24(x: f32) -> i64 {
    let q = f64::from(x) * 16_777_216.0;
    assert_eq!(q, q.round(), "{x} is not a multiple of 2^-24");
    q as i64
}

/// Squared length times 2^48, exactly.
fn norm2(c: &[f32]) -> i64 {
    c.iter().map(|&x| q24(x) * q24(x)).sum()
}

/// The maps the integer warps compute, in f64 from the same sample: the
/// disk from all 32 bits, z from the top 24, the angle from all 32.
mod exact {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, TAU};
    fn unit(v: u32) -> f64 {
        f64::from(v) / 4_294_967_296.0
    }
    fn z24(v: u32) -> f64 {
        f64::from(v >> 8) / 16_777_216.0
    }
    pub fn disk(u: [u32; 2]) -> [f64; 2] {
        let (a, b) = (2.0 * unit(u[0]) - 1.0, 2.0 * unit(u[1]) - 1.0);
        if a == 0.0 && b == 0.0 {
            return [0.0, 0.0];
        }
        let (r, t) = if a.abs() > b.abs() { (a, FRAC_PI_4 * (b / a)) } else { (b, FRAC_PI_2 - FRAC_PI_4 * (a / b)) };
        [r * t.cos(), r * t.sin()]
    }
    pub fn circle(z: f64, v: u32) -> [f64; 3] {
        let r = (1.0 - z * z).max(0.0).sqrt();
        let t = TAU * unit(v);
        [r * t.cos(), r * t.sin(), z]
    }
    pub fn hemisphere(u: [u32; 2]) -> [f64; 3] {
        circle(z24(u[0]), u[1])
    }
    pub fn sphere(u: [u32; 2]) -> [f64; 3] {
        circle(1.0 - 2.0 * z24(u[0]), u[1])
    }
}

/// The integer warps' promises as real numbers: every disk point has
/// x² + y² ≤ 1 and every direction x² + y² + z² ≤ 1 exactly, within 2^−21
/// of 1 in length; hemisphere z ≥ 0; each coordinate within 2^−22 of the
/// exact map of the same sample (the cosine hemisphere's z, ill-conditioned
/// at the rim, through its length), and z exact where it is u[0]'s. The
/// control: the same check on a rim point pushed out by 2^−22 fails.
#[test]
fn the_fixed_warps_keep_their_bounds_exactly_and_match_the_exact_maps() {
    let one = 1i64 << 48;
    let tol = 1.0 / f64::from(1u32 << 22);
    let near = |name: &str, u: [u32; 2], got: &[f32], want: &[f64]| {
        for (g, w) in got.iter().zip(want) {
            assert!((f64::from(*g) - w).abs() <= tol, "{name} {u:?}: {got:?} against the exact {want:?}");
        }
    };
    let unit = |name: &str, u: [u32; 2], d: &[f32]| {
        let n = norm2(d);
        // |d| ≥ 1 − 2^−21 ⇔ n ≥ (1 − 2^−21)² · 2^48 > 2^48 − 2^28.
        assert!(n <= one && n >= one - (1 << 28), "{name} {u:?}: |d|² · 2^48 = {n}");
    };
    let mut worst = 0.0f64;
    for u in fixed_inputs() {
        let d = warp::fixed::disk_concentric(u);
        assert!(norm2(&d) <= one, "disk {u:?}: {d:?}");
        near("disk", u, &d, &exact::disk(u));
        let e = exact::disk(u);
        worst = worst.max((f64::from(d[0]) - e[0]).abs().max((f64::from(d[1]) - e[1]).abs()));
        let h = warp::fixed::hemisphere_uniform(u);
        unit("hemisphere", u, &h);
        near("hemisphere", u, &h, &exact::hemisphere(u));
        assert!(h[2] >= 0.0 && f64::from(h[2]) == exact::hemisphere(u)[2]);
        let c = warp::fixed::hemisphere_cosine(u);
        unit("cosine", u, &c);
        assert!(c[2] >= 0.0);
        near("cosine", u, &c[..2], &exact::disk(u));
        let s = warp::fixed::sphere_uniform(u);
        unit("sphere", u, &s);
        near("sphere", u, &s, &exact::sphere(u));
        assert_eq!(f64::from(s[2]), exact::sphere(u)[2]);
    }
    assert!(worst > 0.0, "the disk is never rounded?");
    // The control: a rim point pushed out by 2^−22.
    let rim = warp::fixed::disk_concentric([u32::MAX, 0x8000_0000 + 12_345]);
    let out = [rim[0] + 1.0 / 4_194_304.0, rim[1]];
    assert!(norm2(&rim) <= one && norm2(&out) > one, "the control: {rim:?} and {out:?}");
}

/// The integer warps preserve measure: the moments of 2^20 LDBN points
/// (as fixed point) match the domains' within 1e-3, as the f32 warps do.
#[test]
fn the_fixed_warps_preserve_measure() {
    let u: Vec<[u32; 2]> = points().iter().map(|p| p.map(|c| (f64::from(c) * 4_294_967_296.0) as u32)).collect();
    let disk: Vec<[f32; 2]> = u.iter().map(|&p| warp::fixed::disk_concentric(p)).collect();
    close("disk E[x²]", mean(&disk, |p| p[0] * p[0]), 0.25);
    close("disk E[r]", mean(&disk, |p| p[0].hypot(p[1])), 2.0 / 3.0);
    let hemi: Vec<[f32; 3]> = u.iter().map(|&p| warp::fixed::hemisphere_uniform(p)).collect();
    close("hemisphere E[z²]", mean(&hemi, |d| d[2] * d[2]), 1.0 / 3.0);
    close("hemisphere E[x²]", mean(&hemi, |d| d[0] * d[0]), 1.0 / 3.0);
    let cos: Vec<[f32; 3]> = u.iter().map(|&p| warp::fixed::hemisphere_cosine(p)).collect();
    close("cosine E[z]", mean(&cos, |d| d[2]), 2.0 / 3.0);
    let sphere: Vec<[f32; 3]> = u.iter().map(|&p| warp::fixed::sphere_uniform(p)).collect();
    close("sphere E[z]", mean(&sphere, |d| d[2]), 0.0);
    close("sphere E[y²]", mean(&sphere, |d| d[1] * d[1]), 1.0 / 3.0);
    close("sphere E[xy]", mean(&sphere, |d| d[0] * d[1]), 0.0);
}
