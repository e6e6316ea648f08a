//! Points of a window one at a time: fixed point, f32, f64 and stratum
//! coordinates, and an iterator.

use super::{low_mask, point_f32, truncated_f32, Entries, Ldbn, Window};
use crate::grid::map::{fixed_to_f32, for_rows, point_fixed};
use crate::parts::to_f64;

impl<'a> Ldbn<'a> {
    /// Point `(i, j)` of `window` (column i, row j, taken modulo the window)
    /// in unit-square fixed point (value / 2³²).
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([5, 7], 64).unwrap();
    /// let [x, y] = PUSHPULL.point_fixed(&w, 10, 20);
    /// assert_eq!((x >> 26, y >> 26), (10, 20)); // inside stratum (10, 20)
    /// assert_eq!(PUSHPULL.point_fixed(&w, 10 + 64, 20), [x, y]); // indices wrap
    /// # }
    /// ```
    #[inline(always)]
    #[must_use]
    pub const fn point_fixed(&self, window: &Window, i: u32, j: u32) -> [u32; 2] {
        let [i, j] = window.wrap(i, j);
        point_fixed(window, i, j, self.offsets(window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)))
    }

    /// Point `(i, j)` of `window` in `[0,1)²` as `f32` (never 1.0), inside
    /// its stratum as a real number: the point of column i of a W-strata
    /// side lies in `[i/W, (i + 1)/W)`, read in f64 or exactly, for every
    /// side up to 2²⁴ strata, origin and shift (toroidally on a shifted
    /// window).
    ///
    /// The f32 is the exact point truncated to a multiple of 2⁻²⁴, raised
    /// to the first multiple of 2⁻²⁴ at or above the stratum's edge where
    /// truncation fell below it (a side that is not a power of two has
    /// edges between multiples of 2⁻²⁴). An unshifted window computes it
    /// in u32 and f32 arithmetic only (the GPU form's), a shifted one from
    /// the exact fixed point; both give the same bits on every target.
    ///
    /// A side of more than 2²⁴ strata has strata with no f32 inside: that
    /// axis is NaN ([`Window::resolves_f32`]); use [`Ldbn::point_f64`] or
    /// [`Ldbn::point_fixed`] there.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-lloydfpo")] {
    /// use bluegrid::ldbn::{Window, LLOYDFPO};
    /// // Random access anywhere in a 65,536² window: one lookup per point.
    /// let w = Window::square([0, 0], 1 << 16).unwrap();
    /// let p = LLOYDFPO.point_f32(&w, 40_000, 123);
    /// assert_eq!(((p[0] * 65536.0) as u32, (p[1] * 65536.0) as u32), (40_000, 123));
    /// # }
    /// ```
    #[inline(always)]
    #[must_use]
    pub const fn point_f32(&self, window: &Window, i: u32, j: u32) -> [f32; 2] {
        let (u, v) = self.point_f32_pair(window, i, j);
        [u, v]
    }

    /// [`Ldbn::point_f32`] as a pair of scalars: a `[f32; 2]` result leaves
    /// a function packed into one integer register, and a caller's loop
    /// then pays four instructions to pack it where one vector store of
    /// the pair does (`point_f32` itself is small enough for rustc to
    /// inline before that ABI applies).
    #[inline(always)]
    const fn point_f32_pair(&self, window: &Window, i: u32, j: u32) -> (f32, f32) {
        match (self.entries, window.log2()) {
            // Without a shift, f32 keeps bits 31..8 of ⌊(d·2³² + o)/2^k⌋,
            // which depend only on bits 31..(8 + k) of o: reversing the low
            // 24 − k bits of the stratum index is enough (`offsets_top`). (A
            // shift is added below bit 8 and can carry from o's low bits.)
            (Entries::Reversed(_), Some([kx, ky]))
                if window.shift[0] == 0 && window.shift[1] == 0 && kx <= 24 && ky <= 24 =>
            {
                // Inlined into the caller's loop, so kept small: the wrap is
                // a mask, everything else is out of line.
                let [i, j] = [i & low_mask(kx), j & low_mask(ky)];
                let [x, y] = [window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)];
                let k = if kx < ky { kx } else { ky };
                let o = self.offsets_top(x, y, 24u32.saturating_sub(k));
                (truncated_f32(i, o[0], kx), truncated_f32(j, o[1], ky))
            }
            _ => self.point_f32_general(window, i, j),
        }
    }

    /// [`Ldbn::point_f32`] on the windows its inlined fast path leaves out.
    #[inline]
    const fn point_f32_general(&self, window: &Window, i: u32, j: u32) -> (f32, f32) {
        let [i, j] = window.wrap(i, j);
        let [x, y] = [window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)];
        let [u, v] = point_f32(window, i, j, self.offsets(x, y));
        (u, v)
    }

    /// Point `(i, j)` of `window` in `[0,1)²` as `f64` (exact).
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([0, 0], 63).unwrap(); // any size
    /// let p = PUSHPULL.point_f64(&w, 62, 0);
    /// assert!(p[0] >= 62.0 / 63.0 && p[0] < 1.0 && p[1] < 1.0 / 63.0);
    /// # }
    /// ```
    #[inline]
    #[must_use]
    pub const fn point_f64(&self, window: &Window, i: u32, j: u32) -> [f64; 2] {
        let p = self.point_fixed(window, i, j);
        [to_f64(p[0]), to_f64(p[1])]
    }
}

/// Fixed point `p` scaled by a side of `n` strata, truncated: at or above
/// the stratum index, which has at most 24 bits; NaN above 2²⁴ strata.
const fn strata_f32(p: u32, n: u32) -> f32 {
    if n > crate::grid::map::MAX_F32_SIDE {
        f32::NAN
    } else {
        fixed_to_f32(p as u64 * n as u64)
    }
}

impl<'a> Ldbn<'a> {
    /// Point `(i, j)` of `window` in stratum coordinates, `[0, W) × [0, H)`:
    /// the unit-square point scaled by the window's size, computed exactly
    /// and truncated to f32, so the point of pixel (i, j) of a W×H grid lies
    /// in `[i, i + 1) × [j, j + 1)` as real numbers when the window has no
    /// Cranley–Patterson shift. A side above 2²⁴ strata, whose indices f32
    /// cannot hold, is NaN.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::{Window, BALANCED};
    /// let frame = Window::new([0, 0], [1920, 1080]).unwrap(); // one sample per pixel
    /// let p = BALANCED.point_strata(&frame, 1919, 540);
    /// assert!(p[0] >= 1919.0 && p[0] < 1920.0 && p[1] >= 540.0 && p[1] < 541.0);
    /// # }
    /// ```
    #[inline]
    #[must_use]
    pub const fn point_strata(&self, window: &Window, i: u32, j: u32) -> [f32; 2] {
        let p = self.point_fixed(window, i, j);
        let [w, h] = window.size();
        [strata_f32(p[0], w), strata_f32(p[1], h)]
    }

    /// Writes the window's points in stratum coordinates (see
    /// [`Ldbn::point_strata`]), row by row; returns the count written.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::{Window, BALANCED};
    /// let w = Window::new([7, 7], [5, 3]).unwrap();
    /// let mut px = [[0.0f32; 2]; 15];
    /// assert_eq!(BALANCED.fill_strata(&w, &mut px), 15);
    /// assert!(px.iter().enumerate().all(|(k, p)| p[0] as usize == k % 5 && p[1] as usize == k / 5));
    /// # }
    /// ```
    pub fn fill_strata(&self, window: &Window, out: &mut [[f32; 2]]) -> usize {
        for_rows(window, out, |j, row| {
            for (i, p) in row.iter_mut().enumerate() {
                *p = self.point_strata(window, i as u32, j);
            }
            true
        })
    }

    /// The window's points, row by row, as `f32`.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([0, 0], 4).unwrap();
    /// let left = PUSHPULL.points(&w).filter(|p| p[0] < 0.5).count();
    /// assert_eq!(left, 8); // stratified: half the strata lie left of 0.5
    /// # }
    /// ```
    pub fn points(&self, window: &Window) -> Points<'a> {
        Points { sampler: *self, window: *window, i: 0, j: 0, left: window.len() }
    }
}

/// Iterator over a window's points (see [`Ldbn::points`]).
#[derive(Clone, Debug)]
pub struct Points<'a> {
    sampler: Ldbn<'a>,
    window: Window,
    i: u32,
    j: u32,
    left: u64,
}

impl Iterator for Points<'_> {
    type Item = [f32; 2];
    #[inline]
    fn next(&mut self) -> Option<[f32; 2]> {
        if self.left == 0 {
            return None;
        }
        let p = self.sampler.point_f32(&self.window, self.i, self.j);
        self.left -= 1;
        self.i += 1;
        if self.i == self.window.size()[0] {
            self.i = 0;
            self.j += 1;
        }
        Some(p)
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.left.min(usize::MAX as u64) as usize;
        (left, Some(left))
    }
}

impl ExactSizeIterator for Points<'_> {}
