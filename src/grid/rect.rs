//! Destination rectangles, and how a fill maps a window into one.

use super::GridError;
use crate::parts::to_f64;

/// A destination rectangle `[x, x + width) × [y, y + height)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub(crate) x: f32,
    pub(crate) y: f32,
    pub(crate) width: f32,
    pub(crate) height: f32,
}

impl Rect {
    /// A rectangle with a finite origin, positive finite width and height,
    /// and far edges that f32 can hold.
    ///
    /// ```
    /// use bluegrid::grid::{GridError, Rect};
    /// assert!(Rect::new(-1.0, 0.0, 2.0, 0.5).is_ok());
    /// assert_eq!(Rect::new(f32::MAX, 0.0, f32::MAX, 1.0), Err(GridError::BadRect));
    /// assert_eq!(Rect::new(0.0, 0.0, f32::NAN, 1.0), Err(GridError::BadRect));
    /// ```
    pub fn new(x: f32, y: f32, width: f32, height: f32) -> Result<Rect, GridError> {
        let ok = x.is_finite() && y.is_finite() && width.is_finite() && height.is_finite();
        let max = f32::MAX as f64;
        if ok && width > 0.0 && height > 0.0 && x as f64 + width as f64 <= max && y as f64 + height as f64 <= max {
            Ok(Rect { x, y, width, height })
        } else {
            Err(GridError::BadRect)
        }
    }
}

/// One axis of a [`Rect`] as [`Ldbn::fill_rect`](crate::ldbn::Ldbn::fill_rect) maps into it: `[lo, end)`
/// with `end` exact in f64 and `hi` the largest f32 below it.
pub(crate) struct Axis {
    lo: f32,
    extent: f64,
    hi: f32,
}

impl Axis {
    pub(crate) fn new(lo: f32, extent: f32, strata: u32) -> Result<Axis, GridError> {
        let end = lo as f64 + extent as f64;
        if end > f32::MAX as f64 {
            return Err(GridError::BadRect);
        }
        // f32's step at the far end of the axis (the coarser end).
        let far = if end.abs() > (lo as f64).abs() { end as f32 } else { lo };
        if (extent as f64) < strata as f64 * f32_step(far) {
            return Err(GridError::RectTooFine);
        }
        let mut hi = end as f32;
        while hi as f64 >= end {
            hi = next_down(hi);
        }
        Ok(Axis { lo, extent: extent as f64, hi })
    }

    /// `lo + u·extent` rounded toward `lo`, kept in `[lo, hi]`.
    #[inline]
    pub(crate) fn map(&self, u: u32) -> f32 {
        let v = self.lo as f64 + to_f64(u) * self.extent;
        let mut f = v as f32;
        if f as f64 > v {
            f = next_down(f);
        }
        // Not `clamp`: it has an assertion (a panic path) for lo > hi.
        if f < self.lo {
            self.lo
        } else if f > self.hi {
            self.hi
        } else {
            f
        }
    }
}

/// The distance from `v` to the next f32 away from zero (its unit in the
/// last place; `2⁻¹⁴⁹` for subnormals).
fn f32_step(v: f32) -> f64 {
    let exp = ((v.to_bits() >> 23) & 0xff) as i32;
    let e = if exp == 0 { -149 } else { exp - 150 };
    // 2^e as f64, exactly (e ≥ −149 is a normal f64 exponent).
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// The largest f32 below `f` (for finite `f`).
fn next_down(f: f32) -> f32 {
    let b = f.to_bits();
    if f == 0.0 {
        -f32::from_bits(1)
    } else if f > 0.0 {
        f32::from_bits(b - 1)
    } else {
        f32::from_bits(b + 1)
    }
}
