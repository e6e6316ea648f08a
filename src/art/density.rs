//! Densities for adaptive sampling: a function with bounds, or an image.

use super::*;

/// A density over the window's [0, 1)² in expected samples per unit area.
pub trait Density {
    /// The density at `p`.
    fn at(&self, p: [f64; 2]) -> f64;
    /// An upper bound of the density over the rectangle `[lo, hi)`; the
    /// tighter, the more subtrees are skipped. It must not be below any
    /// value of `at` there, or samples are lost.
    fn max_over(&self, lo: [f64; 2], hi: [f64; 2]) -> f64;
}

/// A density given by a function and a bound: one global bound
/// ([`FnDensity::new`]) or a function bounding it over rectangles
/// ([`FnDensity::with_bounds`]), which lets [`Art::adaptive`] skip what
/// cannot be sampled.
#[derive(Clone, Copy, Debug)]
pub struct FnDensity<F, B = GlobalBound> {
    pub(super) f: F,
    pub(super) bound: B,
}

/// The single bound of [`FnDensity::new`].
#[derive(Clone, Copy, Debug)]
pub struct GlobalBound(f64);

impl<F: Fn([f64; 2]) -> f64> FnDensity<F, GlobalBound> {
    /// `f` with `max` ≥ every value of `f`; a negative or NaN bound is 0,
    /// an infinite one an error.
    ///
    /// ```
    /// use bluegrid::art::FnDensity;
    /// assert!(FnDensity::new(|p: [f64; 2]| 100.0 * p[1], 100.0).is_ok());
    /// assert!(FnDensity::new(|_| 1.0, f64::INFINITY).is_err());
    /// ```
    pub fn new(f: F, max: f64) -> Result<Self, ArtError> {
        if max.is_infinite() {
            return Err(ArtError::BadDensity);
        }
        Ok(FnDensity { f, bound: GlobalBound(clean(max)) })
    }
}

impl<F: Fn([f64; 2]) -> f64, B: Fn([f64; 2], [f64; 2]) -> f64> FnDensity<F, B> {
    /// `f` with `bound(lo, hi)` ≥ every value of `f` over `[lo, hi)`: the
    /// tighter the bound, the fewer cells [`Art::adaptive`] visits.
    ///
    /// ```
    /// use bluegrid::art::{Density, FnDensity};
    /// // A ramp in x: its largest value over a rectangle is at the right edge.
    /// let d = FnDensity::with_bounds(|p: [f64; 2]| 50.0 * p[0], |_lo: [f64; 2], hi: [f64; 2]| 50.0 * hi[0]);
    /// assert_eq!(d.max_over([0.0, 0.0], [0.5, 1.0]), 25.0);
    /// ```
    pub fn with_bounds(f: F, bound: B) -> Self {
        FnDensity { f, bound }
    }
}

impl<F: Fn([f64; 2]) -> f64> Density for FnDensity<F, GlobalBound> {
    fn at(&self, p: [f64; 2]) -> f64 {
        clean((self.f)(p)).min(self.bound.0)
    }
    fn max_over(&self, _: [f64; 2], _: [f64; 2]) -> f64 {
        self.bound.0
    }
}

impl<F: Fn([f64; 2]) -> f64, B: Fn([f64; 2], [f64; 2]) -> f64> Density for FnDensity<F, B> {
    fn at(&self, p: [f64; 2]) -> f64 {
        clean((self.f)(p))
    }
    fn max_over(&self, lo: [f64; 2], hi: [f64; 2]) -> f64 {
        (self.bound)(lo, hi)
    }
}

/// A density from a row-major image (row 0 at the top, any size), scaled
/// to samples per unit area, with a max mip-map in a caller's buffer so
/// that bounds over a cell cost a few lookups and nothing is allocated.
#[derive(Debug)]
pub struct ImageDensity<'a> {
    pub(super) w: usize,
    pub(super) h: usize,
    pub(super) scale: f64,
    pub(super) levels: &'a [f32],
    pub(super) count: usize,
    /// Per mip level: offset into `levels` and width.
    pub(super) level: [(usize, usize); 64],
}

impl<'a> ImageDensity<'a> {
    /// Floats the mip-map of a `w`×`h` image needs (all levels, level 0
    /// being the image itself); `None` for an empty image or when the count
    /// overflows `usize`.
    ///
    /// ```
    /// use bluegrid::art::ImageDensity;
    /// assert_eq!(ImageDensity::buffer_len(4, 4), Some(16 + 4 + 1));
    /// assert_eq!(ImageDensity::buffer_len(usize::MAX, 2), None);
    /// ```
    pub const fn buffer_len(w: usize, h: usize) -> Option<usize> {
        let (mut w, mut h, mut n) = (w, h, 0usize);
        if w == 0 || h == 0 {
            return None;
        }
        loop {
            let Some(level) = w.checked_mul(h) else { return None };
            n = match n.checked_add(level) {
                Some(v) => v,
                None => return None,
            };
            if w == 1 && h == 1 {
                return Some(n);
            }
            w = w.div_ceil(2);
            h = h.div_ceil(2);
        }
    }

    /// Builds the max mip-map of `pixels` (`w`×`h`, values ≥ 0 and finite)
    /// into `buffer` (at least [`ImageDensity::buffer_len`] floats). A pixel
    /// of value v is v·`scale` samples per unit area.
    ///
    /// ```
    /// use bluegrid::art::{ArtError, Density, ImageDensity};
    /// let pixels = [0.0, 1.0, 2.0, 3.0];
    /// let mut buf = [0.0f32; 5];
    /// let d = ImageDensity::new(&pixels, 2, 2, 10.0, &mut buf).unwrap();
    /// assert_eq!(d.max_over([0.0, 0.0], [1.0, 1.0]), 30.0);
    /// assert_eq!(ImageDensity::new(&[], usize::MAX, 2, 1.0, &mut buf).err(), Some(ArtError::BadImage));
    /// ```
    pub fn new(pixels: &[f32], w: usize, h: usize, scale: f64, buffer: &'a mut [f32]) -> Result<Self, ArtError> {
        let (Some(len), Some(need)) = (w.checked_mul(h), Self::buffer_len(w, h)) else {
            return Err(ArtError::BadImage);
        };
        if pixels.len() != len || buffer.len() < need {
            return Err(ArtError::BadImage);
        }
        if pixels.iter().any(|v| !v.is_finite() || *v < 0.0) || !scale.is_finite() || scale < 0.0 {
            return Err(ArtError::BadDensity);
        }
        let Some(base) = buffer.get_mut(..len) else { return Err(ArtError::BadImage) };
        base.copy_from_slice(pixels);
        let (mut lw, mut lh, mut at, mut count) = (w, h, 0, 1);
        while lw > 1 || lh > 1 {
            let (nw, nh) = (lw.div_ceil(2), lh.div_ceil(2));
            let next = at + lw * lh;
            for y in 0..nh {
                for x in 0..nw {
                    let mut m = 0.0f32;
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let (sx, sy) = ((2 * x + dx).min(lw - 1), (2 * y + dy).min(lh - 1));
                        m = m.max(buffer.get(at + sy * lw + sx).copied().unwrap_or(0.0));
                    }
                    if let Some(slot) = buffer.get_mut(next + y * nw + x) {
                        *slot = m;
                    }
                }
            }
            at = next;
            lw = nw;
            lh = nh;
            count += 1;
        }
        let mut level = [(0, 0); 64];
        let (mut lw, mut lh, mut at) = (w, h, 0);
        for slot in level.iter_mut().take(count) {
            *slot = (at, lw);
            at += lw * lh;
            lw = lw.div_ceil(2);
            lh = lh.div_ceil(2);
        }
        Ok(ImageDensity { w, h, scale, levels: buffer, count, level })
    }
}

impl Density for ImageDensity<'_> {
    fn at(&self, p: [f64; 2]) -> f64 {
        let x = ((p[0] * self.w as f64) as usize).min(self.w - 1);
        let y = (((1.0 - p[1]) * self.h as f64) as usize).min(self.h - 1);
        self.levels.get(y * self.w + x).copied().unwrap_or(0.0) as f64 * self.scale
    }

    /// The largest texel over `[lo, hi)`, whichever way round the corners
    /// are given.
    fn max_over(&self, lo: [f64; 2], hi: [f64; 2]) -> f64 {
        // Texel range of the rectangle at level 0 (rows flipped).
        let px = |v: f64, n: usize| ((v * n as f64).max(0.0) as usize).min(n - 1);
        let order = |a: usize, b: usize| if a <= b { (a, b) } else { (b, a) };
        let (x0, x1) = order(px(lo[0], self.w), px(hi[0], self.w));
        let (y0, y1) = order(px(1.0 - hi[1], self.h), px(1.0 - lo[1], self.h));
        // Climb until the range spans at most 2×2 texels.
        let (mut k, mut r) = (0, [x0, x1, y0, y1]);
        while k + 1 < self.count && (r[1] - r[0] > 1 || r[3] - r[2] > 1) {
            r = r.map(|v| v / 2);
            k += 1;
        }
        let (at, w) = self.level.get(k).copied().unwrap_or((0, 0));
        let mut m = 0.0f32;
        for y in r[2]..=r[3] {
            for x in r[0]..=r[1] {
                m = m.max(self.levels.get(at + y * w + x).copied().unwrap_or(0.0));
            }
        }
        m as f64 * self.scale
    }
}
