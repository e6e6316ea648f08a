//! AA Patterns (thesis ch. 3): optimised, non-periodic points on the
//! integer grid, identified from the coordinates alone.
//!
//! The pattern AA(α) (Eq. 3.4–3.5) holds the grid points (x, y) whose indices
//!
//! ```text
//! dX = {(α·x + y)/2},   dY = {(α·y + x)/2}
//! ```
//!
//! both fall in the set range [0, t), t = (α − 1)/2, so it has density t².
//! Points whose index lies in the same interval between consecutive
//! thresholds (Algorithm 3.1) share an ID and hence the layout of their
//! neighbours; a table made offline (Algorithm 3.2) holds one displacement
//! per ID pair, and Algorithm 3.3 outputs every set point moved by its
//! displacement.
//!
//! **Exact indices.** α/2 is held as a 64-bit fixed-point fraction `a`
//! (value a / 2⁶⁴), so dX = a·x + 2⁶³·y with wrapping `u64` arithmetic: the
//! index of any `i64` grid point is exact — the pattern is AA(a / 2⁶³)
//! everywhere, where an `f64` evaluation loses one bit of index per bit of
//! coordinate. Along a row only one parity of x can be set (dY alternates by
//! ½ and t < ½), and between set points the index advances by one of at most
//! three known steps (the three-gap theorem for first returns), so unset
//! points cost nothing. The column ID comes from a direct bucket table.
//!
//! ```
//! # #[cfg(feature = "aa-pushpull")] {
//! use bluegrid::aa::{AaWindow, PUSHPULL};
//! // A 200×200 window of the grid far from the origin holds ≈ t²·200² points.
//! let w = AaWindow::new([-(1 << 40), 1 << 35], [200, 200]).unwrap();
//! let mut pts = [[0.0f32; 2]; 8192];
//! let n = PUSHPULL.fill_unit_f32(&w, &mut pts);
//! assert_eq!(n, PUSHPULL.count(&w));
//! assert!(pts[..n].iter().all(|p| (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1])));
//! # }
//! ```

pub mod gpu;

/// Fractional bits of a stored displacement: `i16` in units of 2⁻¹² grid
/// steps, so a displacement is below 8 grid steps in each axis.
pub const FRAC_BITS: u32 = 12;

/// Largest displacement in grid steps that [`FRAC_BITS`] can express,
/// rounded up.
pub const MAX_MARGIN: i64 = 8;

/// Headroom a window keeps from the `i64` limits, in grid steps: the
/// margin plus the longest stride between set points (at most 2²⁴), so
/// the scan's coordinate arithmetic cannot overflow.
pub const HEADROOM: i64 = 1 << 25;

/// Largest window side in grid steps; relative fixed-point positions then
/// fit an `i64` with room to spare.
pub const MAX_SIDE: u64 = 1 << 40;

const HALF: u64 = 1 << 63;
/// One grid step in displacement units, as `f64`.
const ONE: f64 = (1u64 << FRAC_BITS) as f64;

/// Why an [`Aa`] or an [`AaWindow`] cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AaError {
    /// α is not in the open interval (1.5, 2) (or is not a number).
    AlphaOutOfRange,
    /// α is within 2⁻¹⁶/q² of a fraction p/q with q < 2¹⁶: the pattern would
    /// repeat with period 2q over windows of practical size.
    NearlyRational {
        /// Denominator of the fraction α is too close to; 0 when no such
        /// fraction was found but the gaps between a row's set points would
        /// exceed 2²³ steps (α closer to a fraction than the search sees).
        q: u32,
    },
    /// Thresholds are not strictly increasing inside (0, t).
    BadThresholds,
    /// The bucket tables do not reproduce the thresholds.
    BadBuckets,
    /// The displacement map does not hold 2·N² values for N IDs per axis.
    BadDisplacements,
    /// A window of zero width or height, wider than [`MAX_SIDE`], or whose
    /// corners come within [`HEADROOM`] of the `i64` limits.
    BadWindow,
}

impl core::fmt::Display for AaError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            AaError::AlphaOutOfRange => f.write_str("α must lie in the open interval (1.5, 2)"),
            AaError::NearlyRational { q: 0 } => {
                f.write_str("α is too close to a fraction: a row's set points would lie over 2^23 steps apart")
            }
            AaError::NearlyRational { q } => write!(
                f,
                "α is too close to a fraction with denominator {q}: the pattern would repeat every {} grid steps",
                2 * *q as u64
            ),
            AaError::BadThresholds => f.write_str("thresholds must increase strictly inside (0, t)"),
            AaError::BadBuckets => f.write_str("the bucket tables do not match the thresholds"),
            AaError::BadDisplacements => f.write_str("the displacement map must hold 2·N² values for N IDs per axis"),
            AaError::BadWindow => {
                f.write_str("a window needs a side in 1..=2^40 and corners 2^25 steps clear of the i64 limits")
            }
        }
    }
}

impl core::error::Error for AaError {}

/// The tables of an optimised pattern, as `table-gen aa` writes them.
#[derive(Clone, Copy, Debug)]
pub struct AaTables<'a> {
    /// The N − 1 thresholds of Algorithm 3.1 in 2⁻⁶⁴ units, sorted.
    pub thresholds: &'a [u64],
    /// Bucket width 2⁻ᵇ: at most one threshold per bucket.
    pub bucket_bits: u32,
    /// Per bucket: the ID at the bucket's lower edge.
    pub bucket_base: &'a [u16],
    /// Per bucket: the threshold inside it, or `u64::MAX` if none.
    pub bucket_thr: &'a [u64],
    /// N×N displacements `[row = ID(dY)][col = ID(dX)][x, y]` in 2⁻¹² steps.
    pub displacements: &'a [i16],
}

/// The two-bucket table of the pattern without IDs: every index has ID 0.
const VANILLA: AaTables<'static> =
    AaTables { thresholds: &[], bucket_bits: 1, bucket_base: &[0], bucket_thr: &[u64::MAX], displacements: &[0, 0] };

/// An AA Pattern with its displacement map.
#[derive(Clone, Copy, Debug)]
pub struct Aa<'a> {
    a: u64,
    t: u64,
    ids: u16,
    tables: AaTables<'a>,
    shift: u32,
    margin: i64,
    /// The three index advances between consecutive set points of a row
    /// (Slater's theorem), ascending: `(advance, strides of 2 grid steps)`.
    steps: [(u64, u64); 3],
    /// Guaranteed minimum distance of the infinite pattern in grid steps,
    /// where known (baked tables).
    min_distance: Option<f64>,
}

/// α as a fixed-point `a = α/2 · 2⁶⁴`, from an `f64` (exactly: the scaling
/// is by a power of two).
///
/// ```
/// use bluegrid::aa::alpha_fixed;
/// assert_eq!(alpha_fixed(1.75), Ok(7 << 61));
/// assert!(alpha_fixed(2.0).is_err() && alpha_fixed(f64::NAN).is_err());
/// ```
pub const fn alpha_fixed(alpha: f64) -> Result<u64, AaError> {
    if !(alpha > 1.5 && alpha < 2.0) {
        return Err(AaError::AlphaOutOfRange);
    }
    // alpha/2 in (0.75, 1): 2^64 times it is below 2^64 and has ≤ 53 bits.
    Ok((alpha * 9_223_372_036_854_775_808.0) as u64)
}

/// Checks that α/2 = `a`/2⁶⁴ lies in (0.75, 1) and is not nearly rational
/// (see [`AaError::NearlyRational`]), by its continued fraction in exact
/// integer arithmetic.
pub const fn check_alpha(a: u64) -> Result<(), AaError> {
    if a <= 3 << 62 {
        return Err(AaError::AlphaOutOfRange);
    }
    // α = a / 2^63 = [1; a1, a2, ...]; |α − p_k/q_k| < 1/(a_{k+1}·q_k²).
    // Everything fits u64: remainders are below 2⁶³, denominators below 2³².
    let mut den = HALF;
    let mut r = a % den;
    let (mut q_prev, mut q) = (0u64, 1u64);
    loop {
        if r == 0 {
            return Err(AaError::NearlyRational { q: q as u32 });
        }
        let next = den / r;
        if next >= 1 << 16 {
            return Err(AaError::NearlyRational { q: q as u32 });
        }
        let q_next = next * q + q_prev;
        if q_next >= 1 << 16 {
            return Ok(());
        }
        let r_next = den % r;
        den = r;
        r = r_next;
        q_prev = q;
        q = q_next;
    }
}

impl<'a> Aa<'a> {
    /// The pattern AA(2a/2⁶⁴) with `tables`; checks α and every table.
    pub const fn new(a: u64, tables: AaTables<'a>) -> Result<Aa<'a>, AaError> {
        if let Err(e) = check_alpha(a) {
            return Err(e);
        }
        let t = a - HALF;
        let th = tables.thresholds;
        let mut i = 0;
        while i < th.len() {
            if th[i] == 0 || th[i] >= t || (i > 0 && th[i] <= th[i - 1]) {
                return Err(AaError::BadThresholds);
            }
            i += 1;
        }
        let ids = th.len() + 1;
        if ids > u16::MAX as usize {
            return Err(AaError::BadThresholds);
        }
        if tables.displacements.len() != 2 * ids * ids {
            return Err(AaError::BadDisplacements);
        }
        let b = tables.bucket_bits;
        if b == 0 || b > 24 {
            return Err(AaError::BadBuckets);
        }
        let shift = 64 - b;
        let nb = (t >> shift) as usize + 1;
        if tables.bucket_base.len() != nb || tables.bucket_thr.len() != nb {
            return Err(AaError::BadBuckets);
        }
        // Every bucket must name the ID at its lower edge and its one
        // threshold, so the lookup equals counting thresholds ≤ index.
        let mut k = 0;
        let mut j = 0;
        while k < nb {
            let lo = (k as u64) << shift;
            while j < th.len() && th[j] <= lo {
                j += 1;
            }
            if tables.bucket_base[k] as usize != j {
                return Err(AaError::BadBuckets);
            }
            let hi = if k + 1 < nb { ((k + 1) as u64) << shift } else { t };
            let inside = j < th.len() && th[j] < hi;
            if (inside && tables.bucket_thr[k] != th[j]) || (!inside && tables.bucket_thr[k] != u64::MAX) {
                return Err(AaError::BadBuckets);
            }
            if inside && j + 1 < th.len() && th[j + 1] < hi {
                return Err(AaError::BadBuckets);
            }
            k += 1;
        }
        let mut margin = 0i64;
        let mut m = 0;
        while m < tables.displacements.len() {
            let v = tables.displacements[m] as i64;
            let v = if v < 0 { -v } else { v };
            let steps = (v + (1 << FRAC_BITS) - 1) >> FRAC_BITS;
            if steps > margin {
                margin = steps;
            }
            m += 1;
        }
        let steps = match return_steps(t) {
            Some(s) => s,
            None => return Err(AaError::NearlyRational { q: 0 }),
        };
        Ok(Aa { a, t, ids: ids as u16, tables, shift, margin, steps, min_distance: None })
    }

    /// The plain pattern AA(2a/2⁶⁴): set points, undisplaced, all of ID 0.
    ///
    /// ```
    /// use bluegrid::aa::{alpha_fixed, Aa, AaError};
    /// let p = Aa::vanilla(alpha_fixed(1.8).unwrap()).unwrap_err();
    /// assert!(matches!(p, AaError::NearlyRational { .. })); // 9/5
    /// // The thesis' α = (5 − √3)/2: set range t = (α − 1)/2, density t².
    /// let a = Aa::vanilla(alpha_fixed(1.633_974_596_215_561_4).unwrap()).unwrap();
    /// assert!((a.density() - 0.317 * 0.317).abs() < 1e-3);
    /// ```
    pub const fn vanilla(a: u64) -> Result<Aa<'static>, AaError> {
        Aa::new(a, VANILLA)
    }

    /// The guaranteed minimum distance between any two samples of the
    /// infinite pattern, in grid steps: exact over every pair of IDs that
    /// can meet at every grid offset (`build/spacing.rs` derives it from the
    /// thresholds and displacements when the table is baked). `None` for a
    /// pattern made at run time.
    ///
    /// ```
    /// # #[cfg(feature = "aa-fpo")] {
    /// use bluegrid::aa::FPO;
    /// let d = FPO.min_distance().unwrap();
    /// assert!(d > 2.9 && d < 3.0); // 0.88 of the densest packing's spacing at density t²
    /// # }
    /// ```
    #[must_use]
    pub const fn min_distance(&self) -> Option<f64> {
        self.min_distance
    }

    /// The pattern with its minimum distance declared: for patterns made at
    /// run time from a table file (table-gen derives the value with the
    /// same `build/spacing.rs` that bakes the shipped ones). A wrong value
    /// voids the spacing [`crate::scatter::Scatter`] guarantees.
    #[must_use]
    pub const fn with_min_distance(self, d: f64) -> Aa<'a> {
        Aa { min_distance: Some(d), ..self }
    }

    /// α/2 in 2⁻⁶⁴ units.
    pub const fn alpha_half(&self) -> u64 {
        self.a
    }

    /// α as `f64` (rounded).
    pub const fn alpha(&self) -> f64 {
        self.a as f64 / HALF as f64
    }

    /// Set range t = (α − 1)/2 in 2⁻⁶⁴ units.
    pub const fn set_range(&self) -> u64 {
        self.t
    }

    /// Expected set points per grid point, t².
    pub const fn density(&self) -> f64 {
        let t = self.t as f64 / 18_446_744_073_709_551_616.0;
        t * t
    }

    /// IDs per axis, N.
    pub const fn ids_per_axis(&self) -> u16 {
        self.ids
    }

    /// Largest displacement, rounded up to whole grid steps.
    pub const fn margin(&self) -> i64 {
        self.margin
    }

    /// Bytes of table data the pattern reads (thresholds, buckets, map).
    pub const fn table_bytes(&self) -> usize {
        let t = &self.tables;
        8 * t.thresholds.len() + 2 * t.bucket_base.len() + 8 * t.bucket_thr.len() + 2 * t.displacements.len()
    }

    /// The indices (dX, dY) of grid point (x, y), exact for every `i64`.
    #[inline]
    pub const fn indices(&self, x: i64, y: i64) -> [u64; 2] {
        let (x, y) = (x as u64, y as u64);
        [self.a.wrapping_mul(x).wrapping_add(y << 63), self.a.wrapping_mul(y).wrapping_add(x << 63)]
    }

    /// Whether grid point (x, y) belongs to the pattern.
    #[inline]
    pub const fn is_set(&self, x: i64, y: i64) -> bool {
        let [dx, dy] = self.indices(x, y);
        dx < self.t && dy < self.t
    }

    /// ID of an index in [0, t): the number of thresholds at or below it.
    #[inline]
    pub fn id_of_index(&self, d: u64) -> u16 {
        let b = (d >> self.shift) as usize;
        let base = self.tables.bucket_base.get(b).copied().unwrap_or(0);
        let thr = self.tables.bucket_thr.get(b).copied().unwrap_or(u64::MAX);
        base + (d >= thr) as u16
    }

    /// `[ID(dX), ID(dY)]` of a set grid point, `None` if (x, y) is unset.
    pub fn id(&self, x: i64, y: i64) -> Option<[u16; 2]> {
        let [dx, dy] = self.indices(x, y);
        if dx < self.t && dy < self.t {
            Some([self.id_of_index(dx), self.id_of_index(dy)])
        } else {
            None
        }
    }

    /// Displacement `[x, y]` of an ID pair `[col, row]` in 2⁻¹² grid steps
    /// (`[0, 0]` for an ID outside the table).
    #[inline]
    pub fn displacement(&self, id: [u16; 2]) -> [i16; 2] {
        let k = 2 * (id[1] as usize * self.ids as usize + id[0] as usize);
        let d = self.tables.displacements;
        match (d.get(k), d.get(k + 1)) {
            (Some(&x), Some(&y)) => [x, y],
            _ => [0, 0],
        }
    }

    /// The sample of grid point (x, y), if set: random access to the
    /// infinite pattern, exact at any `i64` coordinate.
    ///
    /// ```
    /// # #[cfg(feature = "aa-fpo")] {
    /// use bluegrid::aa::FPO;
    /// let set = (0..100).filter_map(|x| FPO.sample(i64::MAX - x, -7)).count();
    /// assert!(set > 0 && set < 25); // about t² ≈ 0.1 of the grid points
    /// # }
    /// ```
    pub fn sample(&self, x: i64, y: i64) -> Option<AaPoint> {
        let id = self.id(x, y)?;
        Some(AaPoint { grid: [x, y], offset: self.displacement(id), id, rel: [0, 0] })
    }

    /// Calls `f` for every sample whose displaced position lies in the
    /// window, row by row (rows and points in increasing order of the grid
    /// point). `rel` is the position relative to the window origin.
    ///
    /// ```
    /// # #[cfg(feature = "aa-pushpull")] {
    /// use bluegrid::aa::{AaWindow, FRAC_BITS, PUSHPULL};
    /// let w = AaWindow::new([1 << 50, -(1 << 50)], [64, 32]).unwrap();
    /// let mut n = 0;
    /// PUSHPULL.for_each(&w, |p| {
    ///     assert!(p.rel[0] >= 0 && p.rel[0] < 64 << FRAC_BITS && p.rel[1] >= 0 && p.rel[1] < 32 << FRAC_BITS);
    ///     n += 1;
    /// });
    /// assert_eq!(n, PUSHPULL.count(&w));
    /// # }
    /// ```
    #[inline]
    pub fn for_each(&self, w: &AaWindow, mut f: impl FnMut(AaPoint)) {
        self.for_each_while(w, |p| {
            f(p);
            true
        });
    }

    /// As [`Aa::for_each`], stopping as soon as `f` returns false. The work
    /// is then the rows scanned so far, each across the window's width (the
    /// first 2·margin + 1 rows, whose samples mostly fall outside, included),
    /// not the whole window: a short buffer from a tall window returns at
    /// once, and from a wide one after a few rows of its width.
    ///
    /// ```
    /// # #[cfg(feature = "aa-fpo")] {
    /// use bluegrid::aa::{AaWindow, FPO};
    /// let tall = AaWindow::new([0, 0], [4096, 1 << 40]).unwrap(); // ≈10¹⁴ samples
    /// let mut first = Vec::new();
    /// FPO.for_each_while(&tall, |p| {
    ///     first.push(p.grid);
    ///     first.len() < 5
    /// });
    /// assert_eq!(first.len(), 5);
    /// # }
    /// ```
    #[inline]
    pub fn for_each_while(&self, w: &AaWindow, f: impl FnMut(AaPoint) -> bool) {
        let full = [[0, (w.size[0] as i64) << FRAC_BITS], [0, (w.size[1] as i64) << FRAC_BITS]];
        self.for_each_clipped(w, full, f);
    }

    /// [`Aa::for_each_while`] of the samples whose position relative to
    /// the window origin (`rel`, fixed point) lies in `clip` = [[x₀, x₁),
    /// [y₀, y₁)], a part of the window: the exact integer test of a
    /// rectangle that is not grid-aligned, made only near its edges.
    #[inline]
    pub(crate) fn for_each_clipped(&self, w: &AaWindow, clip: [[i64; 2]; 2], mut f: impl FnMut(AaPoint) -> bool) {
        let m = self.margin;
        let [ox, oy] = w.origin;
        let (sx, sy) = (w.size[0] as i64, w.size[1] as i64);
        // The grid steps wholly inside the clip: [c₀, c₁) per axis.
        let one = 1i64 << FRAC_BITS;
        let cells = |c: [i64; 2]| [(c[0] + one - 1) >> FRAC_BITS, c[1] >> FRAC_BITS];
        let ([cx0, cx1], [cy0, cy1]) = (cells(clip[0]), cells(clip[1]));
        let t = self.t;
        let mut y = oy - m;
        while y < oy + sy + m {
            let c = self.a.wrapping_mul(y as u64);
            // dY(x, y) = c + x·2^63: only one parity of x can have dY < t < ½.
            let (dy, parity) = if c < t {
                (c, 0)
            } else if c ^ HALF < t {
                (c ^ HALF, 1)
            } else {
                y += 1;
                continue;
            };
            let row = Row { y, ry: (y - oy) << FRAC_BITS, row: self.id_of_index(dy) };
            let (x_lo, x_hi) = (ox - m, ox + sx + m);
            let mut x = x_lo + ((x_lo ^ parity) & 1);
            let step = self.a.wrapping_mul(2);
            let mut d = self.a.wrapping_mul(x as u64).wrapping_add((y as u64) << 63);
            // First set point of the row at or after x_lo.
            while d >= t && x < x_hi {
                d = d.wrapping_add(step);
                x += 2;
            }
            // Only samples within `m` of an edge can fall outside: the
            // interior of interior rows skips the test.
            let go = if y >= oy + cy0 + m && y < oy + cy1 - m && cx1 - cx0 > 2 * m {
                self.scan::<true>(w, &clip, &row, &mut x, &mut d, ox + cx0 + m, &mut f)
                    && self.scan::<false>(w, &clip, &row, &mut x, &mut d, ox + cx1 - m, &mut f)
                    && self.scan::<true>(w, &clip, &row, &mut x, &mut d, x_hi, &mut f)
            } else {
                self.scan::<true>(w, &clip, &row, &mut x, &mut d, x_hi, &mut f)
            };
            if !go {
                return;
            }
            y += 1;
        }
    }

    /// Emits the set points of one row from (x, d) up to `x_end`, testing
    /// the displaced position against the clip when `CHECK`; false when
    /// `f` asked to stop.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan<const CHECK: bool>(
        &self,
        w: &AaWindow,
        clip: &[[i64; 2]; 2],
        row: &Row,
        x: &mut i64,
        d: &mut u64,
        x_end: i64,
        f: &mut impl FnMut(AaPoint) -> bool,
    ) -> bool {
        let t = self.t;
        let [s0, s1, s2] = self.steps;
        let [[x0, x1], [y0, y1]] = *clip;
        let base = row.row as usize * self.ids as usize;
        let disp = self.tables.displacements;
        let (mut xx, mut dd) = (*x, *d);
        while xx < x_end {
            let col = self.id_of_index(dd);
            let k = 2 * (base + col as usize);
            let off = match disp.get(k..k + 2) {
                Some(&[a, b]) => [a, b],
                _ => [0, 0],
            };
            let rel = [((xx - w.origin[0]) << FRAC_BITS) + off[0] as i64, row.ry + off[1] as i64];
            if (!CHECK || (rel[0] >= x0 && rel[0] < x1 && rel[1] >= y0 && rel[1] < y1))
                && !f(AaPoint { grid: [xx, row.y], offset: off, id: [col, row.row], rel })
            {
                (*x, *d) = (xx, dd);
                return false;
            }
            // Next set point: the smallest of the three returns landing in
            // [0, t), chosen by selects rather than branches (the gaps are
            // quasi-random, so a branch would mispredict often).
            let (c0, c1, c2) = (dd.wrapping_add(s0.0), dd.wrapping_add(s1.0), dd.wrapping_add(s2.0));
            let (mut nd, mut nk) = (c2, s2.1);
            let h1 = c1 < t;
            nd = if h1 { c1 } else { nd };
            nk = if h1 { s1.1 } else { nk };
            let h0 = c0 < t;
            nd = if h0 { c0 } else { nd };
            nk = if h0 { s0.1 } else { nk };
            dd = nd;
            // nk ≤ 2·MAX_RETURN: within HEADROOM of the window, no overflow.
            xx += 2 * nk as i64;
        }
        (*x, *d) = (xx, dd);
        true
    }

    /// Number of samples in the window.
    pub fn count(&self, w: &AaWindow) -> usize {
        let mut n = 0;
        self.for_each(w, |_| n += 1);
        n
    }

    /// Writes the window's samples into `out` mapped to [0, 1)² (x by the
    /// window width, y by its height) and returns how many were written;
    /// stops as soon as `out` is full (size it with [`Aa::count`]), so a
    /// short buffer costs the rows it reaches, not the whole window (see
    /// [`Aa::for_each_while`]).
    pub fn fill_unit_f32(&self, w: &AaWindow, out: &mut [[f32; 2]]) -> usize {
        let s = [unit_scale_f32(w.size[0]), unit_scale_f32(w.size[1])];
        let mut slots = out.iter_mut();
        let mut i = 0;
        self.for_each_while(w, |p| match slots.next() {
            Some(o) => {
                *o = [p.rel[0] as f32 * s[0], p.rel[1] as f32 * s[1]];
                i += 1;
                true
            }
            None => false,
        });
        i
    }

    /// As [`Aa::fill_unit_f32`], in `f64`.
    ///
    /// ```
    /// # #[cfg(feature = "aa-step")] {
    /// use bluegrid::aa::{AaWindow, STEP};
    /// let w = AaWindow::new([0, 0], [100, 100]).unwrap();
    /// let mut pts = vec![[0.0f64; 2]; STEP.count(&w)];
    /// assert_eq!(STEP.fill_unit_f64(&w, &mut pts), pts.len());
    /// assert!(pts.iter().all(|p| p[0] < 1.0 && p[1] < 1.0));
    /// # }
    /// ```
    pub fn fill_unit_f64(&self, w: &AaWindow, out: &mut [[f64; 2]]) -> usize {
        let mut slots = out.iter_mut();
        let mut i = 0;
        self.for_each_while(w, |p| match slots.next() {
            Some(o) => {
                *o = w.unit_f64(p.rel);
                i += 1;
                true
            }
            None => false,
        });
        i
    }
}

/// The f32 scale of [`Aa::fill_unit_f32`] for a window side: 1/width shrunk
/// by 2⁻²², so one multiply per coordinate maps rel < width·2¹² below 1.0
/// without a clamp (the three roundings, integer to f32, the scale and the
/// product, stay within 3·2⁻²⁴ relative). The shrink moves points by under
/// 2.4·10⁻⁷ of the window.
const fn unit_scale_f32(side: u64) -> f32 {
    (1.0 / (side as f64 * ONE) * (1.0 - 1.0 / 4_194_304.0)) as f32
}

/// Per-row constants of a scan.
struct Row {
    y: i64,
    ry: i64,
    row: u16,
}

/// Longest search for the two basic returns; α that needs more is treated
/// as nearly rational.
const MAX_RETURN: u64 = 1 << 22;

/// The first-return times of a row's set points (x strides of 2, index step
/// s = 2a ≡ 2t mod 1) to the set range [0, t). By Slater's theorem they take
/// at most three values: k_a, the first k with {k·s} in [0, t) (a small
/// forward shift), k_b, the first with {k·s} in (1 − t, 1) (a small backward
/// shift), and k_a + k_b. The next set point is the smallest of the three
/// that lands in [0, t).
const fn return_steps(t: u64) -> Option<[(u64, u64); 3]> {
    let s = t.wrapping_mul(2);
    let (mut ka, mut kb) = (0u64, 0u64);
    let mut k = 1u64;
    let mut off = s;
    while (ka == 0 || kb == 0) && k <= MAX_RETURN {
        if ka == 0 && off < t {
            ka = k;
        }
        if kb == 0 && off != 0 && off.wrapping_neg() < t {
            kb = k;
        }
        k += 1;
        off = off.wrapping_add(s);
    }
    if ka == 0 || kb == 0 {
        return None;
    }
    let (a, b) = (s.wrapping_mul(ka), s.wrapping_mul(kb));
    let (lo, hi) = if ka < kb { ((a, ka), (b, kb)) } else { ((b, kb), (a, ka)) };
    Some([lo, hi, (a.wrapping_add(b), ka + kb)])
}

/// A rectangle of the grid `[x0, x0 + w) × [y0, y0 + h)`; a sample belongs
/// to it when its displaced position does, so adjacent windows tile without
/// gaps or duplicates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AaWindow {
    origin: [i64; 2],
    size: [u64; 2],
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
fn ceil_sqrt(v: f64) -> u64 {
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

// Unused when no table of this sampler is enabled.
#[allow(unused_macros)]
macro_rules! aa_from_tables {
    ($t:ident) => {
        match Aa::new(
            $t::ALPHA_HALF[0],
            AaTables {
                thresholds: &$t::THRESHOLDS,
                bucket_bits: $t::BUCKET_BITS as u32,
                bucket_base: &$t::BUCKET_BASE,
                bucket_thr: &$t::BUCKET_THR,
                displacements: &$t::DISPLACEMENTS,
            },
        ) {
            Ok(p) => Ok(Aa { min_distance: Some($t::MIN_DISTANCE), ..p }),
            Err(e) => Err(e),
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/profiles_aa.rs"));
