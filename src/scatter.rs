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
}

impl core::fmt::Display for ScatterError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ScatterError::BadSpacing => "the spacing (or density) must be positive and finite",
            ScatterError::UnknownSpacing => "this table has no known minimum distance; give a density",
            ScatterError::BadRect => "a rectangle needs finite corners with x0 < x1 and y0 < y1",
            ScatterError::OutOfRange => "the rectangle reaches more than 2^30 grid steps from the world origin",
        })
    }
}

impl core::error::Error for ScatterError {}

/// A half-open world rectangle `[x0, x1) × [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldRect {
    lo: [f64; 2],
    hi: [f64; 2],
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
fn floor(v: f64) -> i64 {
    let t = v as i64;
    if (t as f64) > v {
        t - 1
    } else {
        t
    }
}

/// √v for finite v > 0 by Newton's method from a halved exponent (core has
/// no `f64::sqrt`): within an ulp or two, and the same bits everywhere.
fn sqrt(v: f64) -> f64 {
    let mut r = f64::from_bits((v.to_bits() >> 1) + (1023u64 << 51));
    for _ in 0..8 {
        r = 0.5 * (r + v / r);
    }
    r
}

/// Largest distance from the world origin, in grid steps.
const RANGE: f64 = (1u64 << 30) as f64;

/// One infinite point set laid over the world at a grid step, translated
/// by a seed. `Copy`.
#[derive(Clone, Copy, Debug)]
pub struct Scatter<'a> {
    pattern: Pattern<'a>,
    step: f64,
    /// The seed's translation, in strata (LDBN, wrapping) or grid steps (AA).
    origin: [u32; 2],
    shift: [i64; 2],
}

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

    fn with_step(pattern: Pattern<'a>, step: f64, seed: u64) -> Result<Scatter<'a>, ScatterError> {
        if !(step > 0.0 && step.is_finite()) {
            return Err(ScatterError::BadSpacing);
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
    /// offsets inside it are `o` (32-bit fixed point).
    #[inline]
    fn position(&self, sx: i64, sy: i64, o: [u32; 2]) -> [f64; 2] {
        let frac = 1.0 / 4_294_967_296.0;
        // Strata lie within 2³⁰ + 2 of the origin ([`RANGE`]), so the i32
        // conversion is exact, and it vectorises where i64's does not.
        let s = [sx as i32 as f64, sy as i32 as f64];
        [(s[0] + o[0] as f64 * frac) * self.step, (s[1] + o[1] as f64 * frac) * self.step]
    }

    /// The seeded stratum (tile) of world stratum (sx, sy), wrapping at 2³².
    #[inline]
    fn cell(&self, sx: i64, sy: i64) -> [u32; 2] {
        [(sx as u32).wrapping_add(self.origin[0]), (sy as u32).wrapping_add(self.origin[1])]
    }

    /// Calls `f` with every point in `rect`, row by row of strata; returns
    /// how many. The same point always has the same position, whatever
    /// rectangle it is found through.
    pub fn for_each(&self, rect: &WorldRect, mut f: impl FnMut([f64; 2])) -> Result<u64, ScatterError> {
        let mut n = 0;
        self.for_each_while(rect, |p| {
            f(p);
            n += 1;
            true
        })?;
        Ok(n)
    }

    /// The strata (tiles, grid points) `[x0, x1] × [y0, y1]` whose points
    /// can lie in `rect`, before the one stratum of slack each side that
    /// rounding needs.
    fn strata(&self, rect: &WorldRect) -> Result<[i64; 4], ScatterError> {
        let s = |v: f64| v / self.step;
        let [lo, hi] = [rect.lo, rect.hi];
        if [lo[0], lo[1], hi[0], hi[1]].iter().any(|&v| s(v).abs() >= RANGE) {
            return Err(ScatterError::OutOfRange);
        }
        Ok([floor(s(lo[0])), floor(s(lo[1])), floor(s(hi[0])), floor(s(hi[1]))])
    }

    /// The strata `[a, b]` along one axis whose points can lie in `[lo,
    /// hi)`, exactly: [`Scatter::position`] rounds fl(s + f) into [s, s + 1]
    /// and then the product into [fl(s·step), fl((s + 1)·step)], both
    /// monotonically, so stratum s holds a candidate only if fl((s + 1)·
    /// step) ≥ lo and fl(s·step) < hi. Starts from the estimate `[a0 − 1,
    /// b0 + 1]` of [`Scatter::strata`].
    fn trim(&self, a0: i64, b0: i64, lo: f64, hi: f64) -> [i64; 2] {
        let (mut a, mut b) = (a0 - 1, b0 + 1);
        while a <= b && ((a + 1) as f64 * self.step) < lo {
            a += 1;
        }
        while b >= a && (b as f64 * self.step) >= hi {
            b -= 1;
        }
        [a, b]
    }

    /// [`Scatter::fill`] of an LDBN set: the same points in the same order
    /// as [`Scatter::for_each`]. The strata wholly inside `rect` (by the
    /// bounds of [`Scatter::trim`]) are written 16 at a time with no test;
    /// only the rim is tested point by point.
    fn fill_ldbn(&self, l: &Ldbn<'_>, rect: &WorldRect, out: &mut [[f64; 2]]) -> Result<(usize, bool), ScatterError> {
        let [x0, y0, x1, y1] = self.strata(rect)?;
        let [lo, hi] = [rect.lo, rect.hi];
        let ([xa, xb], [ya, yb]) = (self.trim(x0, x1, lo[0], hi[0]), self.trim(y0, y1, lo[1], hi[1]));
        let inside = |p: [f64; 2]| p[0] >= lo[0] && p[0] < hi[0] && p[1] >= lo[1] && p[1] < hi[1];
        // The first and last stratum whose points all lie in [lo, hi).
        let first = |a: i64, b: i64, lo: f64| (a..=b).find(|&s| s as f64 * self.step >= lo).unwrap_or(b + 1);
        let last =
            |a: i64, b: i64, hi: f64| (a..=b).rev().find(|&s| ((s + 1) as f64 * self.step) < hi).unwrap_or(a - 1);
        let [fa, fb] = [first(xa, xb, lo[0]), last(xa, xb, hi[0])];
        let [ra, rb] = [first(ya, yb, lo[1]), last(ya, yb, hi[1])];
        let mut n = 0usize;
        // One stratum with the test; false once `out` is full.
        let tested = |out: &mut [[f64; 2]], n: &mut usize, sx: i64, sy: i64| {
            let [cx, cy] = self.cell(sx, sy);
            let p = self.position(sx, sy, l.offsets(cx, cy));
            if inside(p) {
                match out.get_mut(*n) {
                    Some(slot) => *slot = p,
                    None => return false,
                }
                *n += 1;
            }
            true
        };
        for sy in ya..=yb {
            let (run_a, run_b) = if (ra..=rb).contains(&sy) { (fa, fb) } else { (xb + 1, xb) };
            for sx in xa..run_a.min(xb + 1) {
                if !tested(out, &mut n, sx, sy) {
                    return Ok((n, false));
                }
            }
            let mut sx = run_a;
            while sx <= run_b {
                let lanes = (run_b + 1 - sx).min(16) as usize;
                let [cx, cy] = self.cell(sx, sy);
                let offs = l.offsets16(cx, cy);
                match out.get_mut(n..n + 16).and_then(|r| <&mut [[f64; 2]; 16]>::try_from(r).ok()) {
                    Some(room) => {
                        // Past `lanes` the slots are overwritten later or
                        // lie past the count.
                        for (q, (slot, o)) in room.iter_mut().zip(&offs).enumerate() {
                            *slot = self.position(sx + q as i64, sy, *o);
                        }
                        n += lanes;
                    }
                    None => {
                        for (q, o) in offs.iter().take(lanes).enumerate() {
                            match out.get_mut(n) {
                                Some(slot) => *slot = self.position(sx + q as i64, sy, *o),
                                None => return Ok((n, false)),
                            }
                            n += 1;
                        }
                    }
                }
                sx += 16;
            }
            for sx in run_b.max(run_a - 1).max(xa - 1) + 1..=xb {
                if !tested(out, &mut n, sx, sy) {
                    return Ok((n, false));
                }
            }
        }
        Ok((n, true))
    }

    /// The smallest AA world fixed-point coordinate v (grid steps ·
    /// 2^FRAC_BITS, seed shift removed) whose world position
    /// fl(v·2^−FRAC_BITS·step) is at least `edge`. Positions are monotone
    /// in v, so `v ≥ first(lo) && v < first(hi)` is exactly the world
    /// test `lo ≤ p < hi`, made on integers.
    fn aa_first(&self, edge: f64) -> i64 {
        let unit = 1i64 << crate::aa::FRAC_BITS;
        let p = |v: i64| v as f64 / unit as f64 * self.step;
        // |edge| < 2³⁰ steps: v below 2⁴³, exact in f64.
        let mut a = floor(edge / self.step * unit as f64) - 2;
        while p(a) >= edge {
            a -= unit;
        }
        let mut b = a + 1;
        while p(b) < edge {
            b += unit;
        }
        // p(a) < edge ≤ p(b).
        while b - a > 1 {
            let mid = a + (b - a) / 2;
            if p(mid) >= edge {
                b = mid;
            } else {
                a = mid;
            }
        }
        b
    }

    /// Calls `f` with the world position of every AA sample in `rect`
    /// (whose [`Scatter::strata`] are given), row by row; stops when `f`
    /// returns false. The membership test is
    /// [`Scatter::aa_first`]'s exact integer form of the world test, made by
    /// the AA scan itself and only near the edges.
    #[inline(always)]
    fn aa_inside(
        &self,
        a: &Aa<'_>,
        rect: &WorldRect,
        [x0, y0, x1, y1]: [i64; 4],
        mut f: impl FnMut([f64; 2]) -> bool,
    ) -> Result<(), ScatterError> {
        // One grid step of slack each side holds the rectangle; the scan
        // adds the displacement margin itself.
        let [tx, ty] = self.shift;
        let origin = [x0 - 1 + tx, y0 - 1 + ty];
        let size = [(x1 - x0 + 3) as u64, (y1 - y0 + 3) as u64];
        let w = AaWindow::new(origin, size).map_err(|_| ScatterError::OutOfRange)?;
        let unit = 1i64 << crate::aa::FRAC_BITS;
        let rel = |axis: usize| {
            let base = [x0 - 1, y0 - 1][axis] * unit;
            // max then min, not `clamp` (whose min ≤ max assertion is a panic path).
            let edge = |e: f64| (self.aa_first(e) - base).max(0).min(size[axis] as i64 * unit);
            [edge(rect.lo[axis]), edge(rect.hi[axis])]
        };
        let clip = [rel(0), rel(1)];
        let one = 1.0 / unit as f64;
        a.for_each_clipped(&w, clip, |q| {
            f([
                ((q.grid[0] - tx) as f64 + q.offset[0] as f64 * one) * self.step,
                ((q.grid[1] - ty) as f64 + q.offset[1] as f64 * one) * self.step,
            ])
        });
        Ok(())
    }

    /// Like [`Scatter::for_each`], stopping as soon as `f` returns false.
    pub fn for_each_while(&self, rect: &WorldRect, mut f: impl FnMut([f64; 2]) -> bool) -> Result<(), ScatterError> {
        let [x0, y0, x1, y1] = self.strata(rect)?;
        let [lo, hi] = [rect.lo, rect.hi];
        // A stratum's point lies in [s, s + 1) steps up to rounding: the
        // strata whose rounded points can reach the rectangle, and the
        // exact test decides.
        let inside = |p: [f64; 2]| p[0] >= lo[0] && p[0] < hi[0] && p[1] >= lo[1] && p[1] < hi[1];
        let ([xa, xb], [ya, yb]) = (self.trim(x0, x1, lo[0], hi[0]), self.trim(y0, y1, lo[1], hi[1]));
        match &self.pattern {
            Pattern::Ldbn(l) => {
                // 16 strata of a row at a time (one table read).
                for sy in ya..=yb {
                    let mut sx = xa;
                    while sx <= xb {
                        let [cx, cy] = self.cell(sx, sy);
                        let offs = l.offsets16(cx, cy);
                        let lanes = (xb + 1 - sx).min(16) as usize;
                        for (q, o) in offs.iter().take(lanes).enumerate() {
                            let p = self.position(sx + q as i64, sy, *o);
                            if inside(p) && !f(p) {
                                return Ok(());
                            }
                        }
                        sx += 16;
                    }
                }
            }
            Pattern::Art(a) => {
                for sy in ya..=yb {
                    let row = self.cell(0, sy)[1];
                    for sx in xa..=xb {
                        let p = self.position(sx, sy, a.point(a.pair(self.cell(sx, 0)[0], row)));
                        if inside(p) && !f(p) {
                            return Ok(());
                        }
                    }
                }
            }
            Pattern::Aa(a) => self.aa_inside(a, rect, [x0, y0, x1, y1], f)?,
        }
        Ok(())
    }

    /// Writes the points in `rect` into `out`, in [`Scatter::for_each`]
    /// order; returns how many were written (at most `out.len()`) and
    /// whether that was all of them. Slots past the count are scratch: an
    /// LDBN fill writes 16 points at a time where `out` has room.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::BALANCED;
    /// use bluegrid::scatter::{Scatter, WorldRect};
    /// let s = Scatter::with_spacing(&BALANCED, 2.0, 7).unwrap();
    /// let rect = WorldRect::new([-50.0, 10.0], [50.0, 60.0]).unwrap();
    /// let mut out = vec![[0.0f64; 2]; 4096];
    /// let (n, complete) = s.fill(&rect, &mut out).unwrap();
    /// assert!(complete && n > 500);
    /// let mut seen = Vec::new();
    /// s.for_each(&rect, |p| seen.push(p)).unwrap();
    /// assert_eq!(&out[..n], &seen[..]);
    /// # }
    /// ```
    pub fn fill(&self, rect: &WorldRect, out: &mut [[f64; 2]]) -> Result<(usize, bool), ScatterError> {
        // AA and ART store straight from the scan (AA clips in it).
        if let Pattern::Ldbn(l) = &self.pattern {
            return self.fill_ldbn(l, rect, out);
        }
        let mut n = 0;
        let mut complete = true;
        self.for_each_while(rect, |p| match out.get_mut(n) {
            Some(slot) => {
                *slot = p;
                n += 1;
                true
            }
            None => {
                complete = false;
                false
            }
        })?;
        Ok((n, complete))
    }
}
