//! u32 arithmetic for the GPU form: 64-bit values in two words, and the window map.

use super::*;

/// The scalars of `aa`'s GPU form ([`GpuAa::params`] without the words).
#[must_use]
pub const fn params(aa: &Aa<'_>) -> GpuAaParams {
    GpuAaParams {
        alpha_half: [aa.a as u32, (aa.a >> 32) as u32],
        set_range: [aa.t as u32, (aa.t >> 32) as u32],
        // `Aa::new` keeps shift = 64 − bucket bits with 1 ≤ bits ≤ 24.
        bucket_shift: aa.shift - 32,
        ids: aa.ids as u32,
        displacements_at: 3 * aa.tables.bucket_base.len() as u32,
        // The strides are at most 2·MAX_RETURN = 2²³ (`crate::check`).
        steps: [step(aa.steps[0]), step(aa.steps[1]), step(aa.steps[2])],
    }
}

pub(super) const fn step((advance, strides): (u64, u64)) -> [u32; 3] {
    [advance as u32, (advance >> 32) as u32, strides as u32]
}

/// The position relative to `w`'s origin of the sample of scan point
/// (gx, gy) displaced by `off`, if it lies in the window.
pub(super) const fn window_rel(w: &GpuAaWindow, gx: u32, gy: u32, off: [i32; 2]) -> Option<[i32; 2]> {
    let rel = [((gx as i32 - REACH as i32) << FRAC_BITS) + off[0], ((gy as i32 - REACH as i32) << FRAC_BITS) + off[1]];
    if inside(rel[0], w.size[0]) && inside(rel[1], w.size[1]) {
        Some(rel)
    } else {
        None
    }
}

/// Whether a position `r` relative to a window side of `side` grid steps
/// lies in [0, side), in 2⁻¹² steps (the clip of [`Aa::for_each`]).
#[inline]
pub(super) const fn inside(r: i32, side: u32) -> bool {
    r >= 0 && r < (side << FRAC_BITS) as i32
}

/// a·b as (low, high) words, from 16-bit limbs: u32 products only.
#[inline]
pub(super) const fn mul_wide(a: u32, b: u32) -> [u32; 2] {
    let (a0, a1, b0, b1) = (a & 0xffff, a >> 16, b & 0xffff, b >> 16);
    let (p00, p01, p10, p11) = (a0 * b0, a0 * b1, a1 * b0, a1 * b1);
    // Below 3·2¹⁶, and the high word is below 2³²: neither sum wraps.
    let mid = (p00 >> 16) + (p01 & 0xffff) + (p10 & 0xffff);
    [(p00 & 0xffff) | (mid << 16), p11 + (p01 >> 16) + (p10 >> 16) + (mid >> 16)]
}

/// a·x mod 2⁶⁴ in (low, high) words.
#[inline]
pub(super) const fn mul64(a: [u32; 2], x: [u32; 2]) -> [u32; 2] {
    let [lo, hi] = mul_wide(a[0], x[0]);
    [lo, hi.wrapping_add(a[0].wrapping_mul(x[1])).wrapping_add(a[1].wrapping_mul(x[0]))]
}

/// a < b for (low, high) words.
#[inline]
pub(super) const fn less(a: [u32; 2], b: [u32; 2]) -> bool {
    a[1] < b[1] || (a[1] == b[1] && a[0] < b[0])
}

/// a + b mod 2⁶⁴ for (low, high) words.
#[inline]
pub(super) const fn add64(a: [u32; 2], b: [u32; 2]) -> [u32; 2] {
    let lo = a[0].wrapping_add(b[0]);
    [lo, a[1].wrapping_add(b[1]).wrapping_add((lo < b[0]) as u32)]
}

/// v + g for (low, high) words and a u32 g, wrapping.
#[inline]
pub(super) const fn add(v: [u32; 2], g: u32) -> [u32; 2] {
    let lo = v[0].wrapping_add(g);
    [lo, v[1].wrapping_add((lo < g) as u32)]
}

/// `rel as f32 * scale` for 0 ≤ rel < 2³¹, where a GPU's integer-to-float
/// conversion promises only exact values: both halves convert exactly
/// (below 2²⁴), and their correctly rounded sum is the rounded `rel`.
#[inline]
pub(super) const fn unit(rel: i32, scale: u32) -> f32 {
    let whole = ((rel >> FRAC_BITS) as f32) * (1 << FRAC_BITS) as f32;
    (whole + (rel & ((1 << FRAC_BITS) - 1)) as f32) * f32::from_bits(scale)
}
