//! Windows of the infinite grid, and the samples they hold.

use super::*;

/// A rectangle of the grid `[x0, x0 + w) × [y0, y0 + h)`; a sample belongs
/// to it when its displaced position does, so adjacent windows tile without
/// gaps or duplicates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AaWindow {
    pub(super) origin: [i64; 2],
    pub(super) size: [u64; 2],
}

impl AaWindow {
    /// Window at `origin` of `size` grid steps.
    ///
    /// ```
    /// use bluegrid::aa::{AaError, AaWindow, HEADROOM};
    /// assert!(AaWindow::new([i64::MIN + HEADROOM, 0], [1 << 20, 1]).is_ok());
    /// assert_eq!(AaWindow::new([i64::MAX - 10, 0], [5, 5]), Err(AaError::BadWindow));
    /// assert_eq!(AaWindow::new([0, 0], [0, 5]), Err(AaError::BadWindow));
    /// ```
    pub const fn new(origin: [i64; 2], size: [u64; 2]) -> Result<AaWindow, AaError> {
        let mut k = 0;
        while k < 2 {
            if size[k] == 0 || size[k] > MAX_SIDE {
                return Err(AaError::BadWindow);
            }
            let lo = origin[k].checked_sub(HEADROOM);
            let hi = match origin[k].checked_add(size[k] as i64) {
                Some(v) => v.checked_add(HEADROOM),
                None => None,
            };
            if lo.is_none() || hi.is_none() {
                return Err(AaError::BadWindow);
            }
            k += 1;
        }
        Ok(AaWindow { origin, size })
    }

    /// A square window at `origin` expected to hold about `n` samples of a
    /// pattern with the given density (side ⌈√(n/density)⌉, at most 2³¹;
    /// larger requests, and densities outside (0, 1], are
    /// [`AaError::BadWindow`]).
    ///
    /// ```
    /// # #[cfg(feature = "aa-fpo")] {
    /// use bluegrid::aa::{AaWindow, FPO};
    /// let w = AaWindow::for_count([0, 0], 4096, FPO.density()).unwrap();
    /// let n = FPO.count(&w);
    /// assert!((3900..4300).contains(&n));
    /// assert!(AaWindow::for_count([0, 0], u64::MAX, 1e-9).is_err());
    /// # }
    /// ```
    pub fn for_count(origin: [i64; 2], n: u64, density: f64) -> Result<AaWindow, AaError> {
        if !(density > 0.0 && density <= 1.0) {
            return Err(AaError::BadWindow);
        }
        let side = ceil_sqrt(n as f64 / density);
        AaWindow::new(origin, [side, side])
    }

    /// Origin in grid steps.
    pub const fn origin(&self) -> [i64; 2] {
        self.origin
    }

    /// Width and height in grid steps.
    pub const fn size(&self) -> [u64; 2] {
        self.size
    }

    /// A position relative to the origin ([`AaPoint::rel`]) in the
    /// window's [0, 1)², as [`Aa::fill_unit_f64`] writes it: for hosts
    /// that map positions a GPU computed ([`gpu::GpuAa::window_rel`]).
    ///
    /// ```
    /// use bluegrid::aa::AaWindow;
    /// let w = AaWindow::new([0, 0], [2, 4]).unwrap();
    /// assert_eq!(w.unit_f64([4096, 4096]), [0.5, 0.25]);
    /// ```
    #[inline]
    #[must_use]
    pub fn unit_f64(&self, rel: [i64; 2]) -> [f64; 2] {
        let s = [1.0 / ((self.size[0] as f64) * ONE), 1.0 / ((self.size[1] as f64) * ONE)];
        [rel[0] as f64 * s[0], rel[1] as f64 * s[1]]
    }
}

/// ⌈√v⌉ for v ≥ 1 (1 below), by the integer square root of ⌈v⌉ in u64
/// (no 128-bit helpers on 32-bit targets); sides beyond 2³¹ come back as
/// `MAX_SIDE + 1`, which windows refuse.
pub(super) fn ceil_sqrt(v: f64) -> u64 {
    if v.is_nan() || v < 1.0 {
        return 1;
    }
    if v > (1u64 << 62) as f64 {
        return MAX_SIDE + 1;
    }
    // Exact: below 2⁵³ the cast truncates, above it v is already an integer.
    let t = v as u64;
    let t = if (t as f64) < v { t + 1 } else { t };
    let s = t.isqrt();
    if s * s < t {
        s + 1
    } else {
        s
    }
}

/// One sample of an AA Pattern.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AaPoint {
    /// The set grid point.
    pub grid: [i64; 2],
    /// Its displacement in 2⁻¹² grid steps.
    pub offset: [i16; 2],
    /// `[ID(dX), ID(dY)]`.
    pub id: [u16; 2],
    /// Displaced position relative to the window origin, in 2⁻¹² grid steps
    /// (`[0, 0]` from [`Aa::sample`]).
    pub rel: [i64; 2],
}

impl AaPoint {
    /// Displaced position in grid units (rounded to `f64`).
    pub fn position(&self) -> [f64; 2] {
        let s = 1.0 / (1u64 << FRAC_BITS) as f64;
        [self.grid[0] as f64 + self.offset[0] as f64 * s, self.grid[1] as f64 + self.offset[1] as f64 * s]
    }
}
