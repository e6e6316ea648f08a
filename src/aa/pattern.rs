//! An AA pattern: construction from its tables, its parameters, and the ID and displacement of a grid position.

use super::*;

impl<'a> Aa<'a> {
    /// The pattern AA(2a/2⁶⁴) with `tables`; checks α and every table.
    pub const fn new(a: u64, tables: AaTables<'a>) -> Result<Aa<'a>, AaError> {
        let steps = match crate::check::aa(
            a,
            tables.thresholds,
            tables.bucket_bits,
            tables.bucket_base,
            tables.bucket_thr,
            tables.displacements,
        ) {
            Ok(s) => s,
            Err(f) => return Err(AaError::of(f)),
        };
        let t = a - HALF;
        let ids = tables.thresholds.len() + 1;
        let shift = 64 - tables.bucket_bits;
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
}
