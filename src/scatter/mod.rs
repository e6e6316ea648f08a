//! Scatter in world units: state the scene (a rectangle in metres, a
//! spacing or a density, a seed) and get the points of one infinite LDBN
//! set, AA pattern or ART tiling (uniform), in any chunks, without seams.
//!
//! * **The spacing is guaranteed.** The grid step is derived from the
//!   spacing and the table's exact minimum distance
//!   ([`Ldbn::min_distance`], [`Aa::min_distance`], [`Art::min_distance`]), so no two points of the infinite set are
//!   closer than the spacing asked for: across chunk borders too, since a
//!   chunk is only a view. Any step is allowed, not just integer ones.
//! * **Chunks are exact.** A point belongs to a rectangle `[x0, x1) ×
//!   [y0, y1)` by its world position, which depends on the point alone;
//!   so any partition of a rectangle into rectangles (a streaming world's
//!   chunks) gives exactly the points of the whole, bit for bit, each once.
//! * **Seeds pick other sets.** A seed translates the infinite set by a
//!   whole number of strata or grid steps, which keeps every property;
//!   different seeds give different points.
//!
//! World coordinates must stay within 2³⁰ grid steps of the world origin
//! (the LDBN set repeats every 2³² strata, and f64 then still resolves
//! every offset well inside the spacing margin).
//!
//! ```
//! # #[cfg(feature = "ldbn-balanced")] {
//! use bluegrid::ldbn::BALANCED;
//! use bluegrid::scatter::{Scatter, WorldRect};
//! // Trees at least 6 m apart over a 2 km square, streamed in 64 m chunks.
//! let trees = Scatter::with_spacing(&BALANCED, 6.0, 42).unwrap();
//! let chunk = WorldRect::new([640.0, -128.0], [704.0, -64.0]).unwrap();
//! let mut n = 0;
//! trees.for_each(&chunk, |[x, y]| {
//!     assert!((640.0..704.0).contains(&x) && (-128.0..-64.0).contains(&y));
//!     n += 1;
//! }).unwrap();
//! // About 64² / step² points, step = 6 m / 0.76.
//! assert!((55..80).contains(&n));
//! # }
//! ```

use crate::aa::{Aa, AaWindow};
use crate::art::Art;
use crate::ldbn::Ldbn;
use crate::parts::splitmix64;

mod walk;

/// What a [`Scatter`] lays over the world: an LDBN table (one point per
/// stratum), an AA pattern (density t² per grid step) or an ART tile set
/// (uniform: one point per tile). `From` each.
#[derive(Clone, Copy, Debug)]
pub enum Pattern<'a> {
    /// Low-discrepancy blue noise, one point per stratum.
    Ldbn(Ldbn<'a>),
    /// AA Patterns: non-periodic, the densest at a given spacing.
    Aa(Aa<'a>),
    /// ART, uniform: one point per tile.
    Art(Art<'a>),
}

impl<'a> From<&Art<'a>> for Pattern<'a> {
    fn from(a: &Art<'a>) -> Pattern<'a> {
        Pattern::Art(*a)
    }
}

impl<'a> From<&Ldbn<'a>> for Pattern<'a> {
    fn from(l: &Ldbn<'a>) -> Pattern<'a> {
        Pattern::Ldbn(*l)
    }
}

impl<'a> From<&Aa<'a>> for Pattern<'a> {
    fn from(a: &Aa<'a>) -> Pattern<'a> {
        Pattern::Aa(*a)
    }
}

impl Pattern<'_> {
    /// Guaranteed minimum distance in grid steps, where known.
    #[must_use]
    pub fn min_distance(&self) -> Option<f64> {
        match self {
            Pattern::Ldbn(l) => l.min_distance(),
            Pattern::Aa(a) => a.min_distance(),
            Pattern::Art(a) => a.min_distance(),
        }
    }

    /// Mean points per grid step².
    #[must_use]
    pub fn density(&self) -> f64 {
        match self {
            Pattern::Ldbn(_) | Pattern::Art(_) => 1.0,
            Pattern::Aa(a) => a.density(),
        }
    }
}

/// Why a scatter could not be made or run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScatterError {
    /// The spacing or density must be positive and finite.
    BadSpacing,
    /// The table has no known minimum distance (a table made at run time);
    /// give a density instead.
    UnknownSpacing,
    /// A rectangle needs finite corners with `x0 < x1` and `y0 < y1`.
    BadRect,
    /// The rectangle reaches more than 2³⁰ grid steps from the origin.
    OutOfRange,
    /// A positive, finite spacing or density whose grid step f64 cannot
    /// serve: below 2⁻⁵⁰⁰ (positions near the origin would lose precision,
    /// and the density would overflow) or above 2⁵⁰⁰ (the density would
    /// vanish, and far positions overflow).
    StepOutOfRange,
}

impl core::fmt::Display for ScatterError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ScatterError::BadSpacing => "the spacing (or density) must be positive and finite",
            ScatterError::UnknownSpacing => "this table has no known minimum distance; give a density",
            ScatterError::BadRect => "a rectangle needs finite corners with x0 < x1 and y0 < y1",
            ScatterError::OutOfRange => "the rectangle reaches more than 2^30 grid steps from the world origin",
            ScatterError::StepOutOfRange => {
                "the spacing (or density) gives a grid step outside 2^-500..2^500 world units, which f64 positions cannot serve"
            }
        })
    }
}

impl core::error::Error for ScatterError {}

/// A half-open world rectangle `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldRect {
    pub(super) lo: [f64; 2],
    pub(super) hi: [f64; 2],
}

impl WorldRect {
    /// The rectangle from corner `lo` (included) to corner `hi` (excluded).
    pub fn new(lo: [f64; 2], hi: [f64; 2]) -> Result<WorldRect, ScatterError> {
        let finite = lo.iter().chain(&hi).all(|v| v.is_finite());
        if finite && lo[0] < hi[0] && lo[1] < hi[1] {
            Ok(WorldRect { lo, hi })
        } else {
            Err(ScatterError::BadRect)
        }
    }

    /// Lower (included) and upper (excluded) corners.
    #[must_use]
    pub fn corners(&self) -> [[f64; 2]; 2] {
        [self.lo, self.hi]
    }
}

/// ⌊v⌋ for |v| < 2⁶² (core has no `f64::floor`).
pub(super) fn floor(v: f64) -> i64 {
    let t = v as i64;
    if (t as f64) > v {
        t - 1
    } else {
        t
    }
}

/// √v for finite v > 0 by Newton's method from a halved exponent (core has
/// no `f64::sqrt`): within an ulp or two, and the same bits everywhere.
pub(super) fn sqrt(v: f64) -> f64 {
    let mut r = f64::from_bits((v.to_bits() >> 1) + (1023u64 << 51));
    for _ in 0..8 {
        r = 0.5 * (r + v / r);
    }
    r
}

/// Largest distance from the world origin, in grid steps.
pub(super) const RANGE: f64 = (1u64 << 30) as f64;

/// One infinite point set laid over the world at a grid step, translated
/// by a seed. `Copy`.
#[derive(Clone, Copy, Debug)]
pub struct Scatter<'a> {
    pub(super) pattern: Pattern<'a>,
    pub(super) step: f64,
    /// The seed's translation, in strata (LDBN, wrapping) or grid steps (AA).
    pub(super) origin: [u32; 2],
    pub(super) shift: [i64; 2],
}

/// The largest f64 below finite `x` (`f64::next_down`, which the MSRV
/// lacks).
fn below(x: f64) -> f64 {
    if x > 0.0 {
        f64::from_bits(x.to_bits() - 1)
    } else if x < 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        -f64::from_bits(1)
    }
}

/// The smallest grid step, 2⁻⁵⁰⁰: every position's f64 is then normal and
/// the density (points per unit area, about 1/step²) finite.
pub const MIN_STEP: f64 = 3.054936363499605e-151;
/// The largest grid step, 2⁵⁰⁰: the density stays a normal f64 above 0,
/// and positions 2³¹ steps out stay finite.
pub const MAX_STEP: f64 = 3.273390607896142e150;

impl<'a> Scatter<'a> {
    /// Points at least `spacing` apart (world units), as dense as the
    /// table allows: the step is `spacing / min_distance`, inflated by one
    /// part in 2²⁰ so that f64 rounding of world positions cannot eat into
    /// the spacing.
    pub fn with_spacing(pattern: impl Into<Pattern<'a>>, spacing: f64, seed: u64) -> Result<Scatter<'a>, ScatterError> {
        let pattern = pattern.into();
        if !(spacing > 0.0 && spacing.is_finite()) {
            return Err(ScatterError::BadSpacing);
        }
        let d = pattern.min_distance().ok_or(ScatterError::UnknownSpacing)?;
        Scatter::with_step(pattern, spacing / d * (1.0 + 1.0 / (1u64 << 20) as f64), seed)
    }

    /// `density` points per unit area on average (the step is
    /// √(pattern density / density)); the spacing is then
    /// [`Scatter::spacing`].
    pub fn with_density(pattern: impl Into<Pattern<'a>>, density: f64, seed: u64) -> Result<Scatter<'a>, ScatterError> {
        let pattern = pattern.into();
        if !(density > 0.0 && density.is_finite()) {
            return Err(ScatterError::BadSpacing);
        }
        Scatter::with_step(pattern, sqrt(pattern.density() / density), seed)
    }

    pub(super) fn with_step(pattern: Pattern<'a>, step: f64, seed: u64) -> Result<Scatter<'a>, ScatterError> {
        if step.is_nan() || step <= 0.0 {
            return Err(ScatterError::BadSpacing);
        }
        // Far from subnormal positions and an infinite density below, and
        // from a vanishing density above: 2⁻⁵⁰⁰ ≤ step ≤ 2⁵⁰⁰.
        if !(MIN_STEP..=MAX_STEP).contains(&step) {
            return Err(ScatterError::StepOutOfRange);
        }
        let h = splitmix64(seed ^ 0x2545_f491_4f6c_dd1d);
        let g = splitmix64(h);
        // AA: a translation within ±2³⁹ grid steps, far from the i64 limits.
        let shift = [(h as i64) >> 24, (g as i64) >> 24];
        Ok(Scatter { pattern, step, origin: [h as u32, (h >> 32) as u32], shift })
    }

    /// The grid step (side of one stratum) in world units.
    #[must_use]
    pub fn step(&self) -> f64 {
        self.step
    }

    /// The guaranteed minimum distance between points, in world units
    /// (`None` for a table without a known one).
    #[must_use]
    pub fn spacing(&self) -> Option<f64> {
        self.pattern.min_distance().map(|d| d * self.step)
    }

    /// Mean points per unit area.
    #[must_use]
    pub fn density(&self) -> f64 {
        self.pattern.density() / (self.step * self.step)
    }

    /// World position of the point of world stratum (tile) (sx, sy) whose
    /// offsets inside it are `o` (32-bit fixed point), kept below the next
    /// stratum's edge fl((s + 1)·step): far from the origin fl(s + f) can
    /// round up to s + 1, and a point would land on that edge, so a
    /// rectangle starting there would have to scan the whole row below it
    /// for such points ([`Scatter::trim`] now excludes that row).
    #[inline]
    pub(super) fn position(&self, sx: i64, sy: i64, o: [u32; 2]) -> [f64; 2] {
        let frac = 1.0 / 4_294_967_296.0;
        // Strata lie within 2³⁰ + 2 of the origin ([`RANGE`]), so the i32
        // conversion is exact, and it vectorises where i64's does not.
        let s = [sx as i32 as f64, sy as i32 as f64];
        let axis = |s: f64, o: u32| {
            let p = (s + o as f64 * frac) * self.step;
            let edge = (s + 1.0) * self.step;
            if p < edge {
                p
            } else {
                below(edge)
            }
        };
        [axis(s[0], o[0]), axis(s[1], o[1])]
    }

    /// The seeded stratum (tile) of world stratum (sx, sy), wrapping at 2³².
    #[inline]
    pub(super) fn cell(&self, sx: i64, sy: i64) -> [u32; 2] {
        [(sx as u32).wrapping_add(self.origin[0]), (sy as u32).wrapping_add(self.origin[1])]
    }
}
