
// bluegrid::warp::fixed: the disk, hemisphere and sphere warps on integers,
// from a 32-bit fixed-point sample (screen_get_2d_fixed) to f32 multiples of
// 2^-24, bit for bit the CPU's (table-gen's GPU test). One definition per
// step: floors of products, a digit-by-digit root and a bit-by-bit ratio.

// floor(a*b / 2^31) for a, b <= 2^31.
fn warp_mul31(a: u32, b: u32) -> u32 {
    let w = warp_mul_wide(a, b);
    return (w.y << 1u) | (w.x >> 31u);
}

// floor(a*b / 2^32).
fn warp_mulhi(a: u32, b: u32) -> u32 {
    return warp_mul_wide(a, b).y;
}

fn warp_step(p: u32, h: u32, inv: u32) -> u32 {
    return 0x80000000u - warp_mul31(warp_mul31(p, h), inv);
}

// (sin, cos) in Q31, rounded down, of pi/4 * t / 2^32.
fn warp_sincos_octant(t: u32) -> vec2<u32> {
    let phi = warp_mulhi(t, 1686629713u);
    let p = warp_mul31(phi, phi);
    var h = 0x80000000u - warp_mul31(p, 0x80000000u / 110u);
    h = warp_step(p, h, 0x80000000u / 72u);
    h = warp_step(p, h, 0x80000000u / 42u);
    h = warp_step(p, h, 0x80000000u / 20u);
    h = warp_step(p, h, 0x80000000u / 6u);
    let s = warp_mul31(phi, h);
    var c = 0x80000000u - warp_mul31(p, 0x80000000u / 90u);
    c = warp_step(p, c, 0x80000000u / 56u);
    c = warp_step(p, c, 0x80000000u / 30u);
    c = warp_step(p, c, 0x80000000u / 12u);
    c = warp_step(p, c, 0x80000000u / 2u);
    return vec2<u32>(select(s - 4u, 0u, s < 4u), c - 4u);
}

// floor(sqrt(n)) for n = hi * 2^32 + lo < 2^50, digit by digit.
fn warp_isqrt(hi: u32, lo: u32) -> u32 {
    var root = 0u;
    var rem = 0u;
    for (var i = 25u; i > 0u; i = i - 1u) {
        let k = 2u * (i - 1u);
        var d = 0u;
        if k >= 32u {
            d = (hi >> (k - 32u)) & 3u;
        } else {
            d = (lo >> k) & 3u;
        }
        rem = (rem << 2u) | d;
        root = root << 1u;
        let cand = (root << 1u) | 1u;
        if rem >= cand {
            rem = rem - cand;
            root = root | 1u;
        }
    }
    return root;
}

// floor(n * 2^32 / m) for n < m <= 2^31, bit by bit.
fn warp_ratio(n: u32, m: u32) -> u32 {
    var q = 0u;
    var rem = n;
    for (var i = 0u; i < 32u; i = i + 1u) {
        rem = rem << 1u;
        q = q << 1u;
        if rem >= m {
            rem = rem - m;
            q = q | 1u;
        }
    }
    return q;
}

// A Q24 magnitude (<= 2^24) with a sign, as f32: exact.
fn warp_signed(m: u32, negative: bool) -> f32 {
    let i = i32(m);
    return f32(select(i, -i, negative)) * (1.0 / 16777216.0);
}

// 2^48 - a^2 - b^2 as (hi, lo), for Q24 magnitudes with a^2 + b^2 <= 2^48.
fn warp_rim2(a: u32, b: u32) -> vec2<u32> {
    let sa = warp_mul_wide(a, a);
    let sb = warp_mul_wide(b, b);
    let lo = sa.x + sb.x;
    let hi = sa.y + sb.y + select(0u, 1u, lo < sa.x);
    // 2^48 - (hi, lo).
    let nlo = 0u - lo;
    let nhi = 0x10000u - hi - select(0u, 1u, lo != 0u);
    return vec2<u32>(nhi, nlo);
}

struct WarpPolar {
    m: vec2<u32>,
    negative: vec2<bool>,
}

// The point at Q24 radius r and angle 2 pi v / 2^32.
fn warp_circle(r: u32, v: u32) -> WarpPolar {
    let octant = v >> 29u;
    let odd = (octant & 1u) == 1u;
    var t = v << 3u;
    if odd {
        t = ~t;
    }
    let sc = warp_sincos_octant(t);
    var cb = sc.y;
    var sb = sc.x;
    if odd {
        cb = sc.x;
        sb = sc.y;
    }
    let q = octant >> 1u;
    var m = vec2<u32>(cb, sb);
    if (q & 1u) == 1u {
        m = vec2<u32>(sb, cb);
    }
    let negative = vec2<bool>(q == 1u || q == 2u, q >= 2u);
    return WarpPolar(vec2<u32>(warp_mul31(r, m.x), warp_mul31(r, m.y)), negative);
}

fn warp_pair(p: WarpPolar) -> vec2<f32> {
    return vec2<f32>(warp_signed(p.m.x, p.negative.x), warp_signed(p.m.y, p.negative.y));
}

fn warp_disk_q24(u: vec2<u32>) -> WarpPolar {
    let na = u.x < 0x80000000u;
    let nb = u.y < 0x80000000u;
    let a = select(u.x - 0x80000000u, 0x80000000u - u.x, na);
    let b = select(u.y - 0x80000000u, 0x80000000u - u.y, nb);
    let m = max(a, b);
    let n = min(a, b);
    if m == 0u {
        return WarpPolar(vec2<u32>(0u, 0u), vec2<bool>(false, false));
    }
    var t = 0xffffffffu;
    if n < m {
        t = warp_ratio(n, m);
    }
    let sc = warp_sincos_octant(t);
    let r = m >> 7u;
    let major = warp_mul31(r, sc.y);
    let minor = warp_mul31(r, sc.x);
    if a > b {
        return WarpPolar(vec2<u32>(major, minor), vec2<bool>(na, nb));
    }
    return WarpPolar(vec2<u32>(minor, major), vec2<bool>(na, nb));
}

// bluegrid::warp::fixed::disk_concentric: the concentric disk; x^2 + y^2 <= 1 exactly.
fn warp_disk_concentric(u: vec2<u32>) -> vec2<f32> {
    return warp_pair(warp_disk_q24(u));
}

fn warp_rim(z: u32) -> u32 {
    let n = warp_rim2(z, 0u);
    return warp_isqrt(n.x, n.y);
}

// bluegrid::warp::fixed::hemisphere_uniform: z from u.x's top 24 bits.
fn warp_hemisphere_uniform(u: vec2<u32>) -> vec3<f32> {
    let z = u.x >> 8u;
    let xy = warp_pair(warp_circle(warp_rim(z), u.y));
    return vec3<f32>(xy, warp_signed(z, false));
}

// bluegrid::warp::fixed::hemisphere_cosine: the disk lifted (density cos / pi).
fn warp_hemisphere_cosine(u: vec2<u32>) -> vec3<f32> {
    let d = warp_disk_q24(u);
    let n = warp_rim2(d.m.x, d.m.y);
    return vec3<f32>(warp_pair(d), warp_signed(warp_isqrt(n.x, n.y), false));
}

// bluegrid::warp::fixed::sphere_uniform: z = 1 - 2 u.x from its top 24 bits.
fn warp_sphere_uniform(u: vec2<u32>) -> vec3<f32> {
    let zs = (1i << 24u) - 2i * i32(u.x >> 8u);
    let z = u32(abs(zs));
    let xy = warp_pair(warp_circle(warp_rim(z), u.y));
    return vec3<f32>(xy, warp_signed(z, zs < 0i));
}
