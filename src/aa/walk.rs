//! The window walk: the set positions of a window row by row, by return steps, with their samples.

use super::*;

impl<'a> Aa<'a> {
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
    /// is then the rows scanned so far, not the whole window. A row below
    /// or above the window whose samples' displacements cannot reach it
    /// costs one pass over its row ID's displacements, not the window's
    /// width, so a short buffer returns at once from a tall window, and
    /// from a wide one after the samples it asked for (a margin row's few
    /// samples inside are spread along it).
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
            // A row below or above the clip whose samples cannot reach it
            // is skipped, not scanned across the window's width: otherwise
            // a short buffer from a wide window would wait for every
            // margin row. Rows inside the clip always scan.
            if (row.ry < clip[1][0] || row.ry >= clip[1][1]) && !self.row_reaches(row.row, row.ry, clip[1]) {
                y += 1;
                continue;
            }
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

    /// Whether a sample of row ID `row` at relative height `ry` can lie in
    /// `[y0, y1)`: the y displacements of the row's column IDs span it.
    fn row_reaches(&self, row: u16, ry: i64, [y0, y1]: [i64; 2]) -> bool {
        let ids = self.ids as usize;
        let base = 2 * row as usize * ids;
        let disp = self.tables.displacements.get(base..base + 2 * ids).unwrap_or(&[]);
        let (lo, hi) = disp
            .iter()
            .skip(1)
            .step_by(2)
            .fold((i64::MAX, i64::MIN), |(lo, hi), &v| (lo.min(v as i64), hi.max(v as i64)));
        ry + hi >= y0 && ry + lo < y1
    }

    /// Emits the set points of one row from (x, d) up to `x_end`, testing
    /// the displaced position against the clip when `CHECK`; false when
    /// `f` asked to stop.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn scan<const CHECK: bool>(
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
pub(super) const fn unit_scale_f32(side: u64) -> f32 {
    (1.0 / (side as f64 * ONE) * (1.0 - 1.0 / 4_194_304.0)) as f32
}

/// Per-row constants of a scan.
pub(super) struct Row {
    pub(super) y: i64,
    pub(super) ry: i64,
    pub(super) row: u16,
}
