//! Construction of a tile set, its IDs, children, ranks and visit orders.

use super::*;

impl<'a> Art<'a> {
    /// Checks and wraps the tables.
    pub const fn new(t: ArtTables<'a>) -> Result<Art<'a>, ArtError> {
        let (n, levels) = match crate::check::art(t.column_ids, t.torus_ids, t.kids, t.points, t.order, t.visit) {
            Ok(v) => v,
            Err(f) => return Err(ArtError::of(f)),
        };
        Ok(Art { t, n, levels, min_distance: None })
    }

    /// IDs per axis.
    pub const fn ids_per_axis(&self) -> usize {
        self.n
    }

    /// Bytes of tables read.
    pub const fn table_bytes(&self) -> usize {
        self.t.column_ids.len()
            + self.t.kids.len()
            + 4 * self.t.points.len()
            + 8 * self.t.order.len()
            + 8 * self.t.visit.len()
    }

    /// The guaranteed minimum distance between the points of uniform
    /// sampling (one per tile) over the infinite tiling, in tiles: exact over
    /// every pair of adjacent column and row IDs the Thue–Morse tiling can
    /// produce (`build/spacing.rs` derives it when the table is baked).
    /// `None` for a tile set made at run time.
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// let d = bluegrid::art::LLOYDFPO.min_distance().unwrap();
    /// assert!(d > 0.75 && d < 0.77);
    /// # }
    /// ```
    #[must_use]
    pub const fn min_distance(&self) -> Option<f64> {
        self.min_distance
    }

    /// The tile set with its minimum distance declared, for tile sets made
    /// at run time from a table file (table-gen derives the value with the
    /// same `build/spacing.rs`). A wrong value voids the spacing
    /// [`crate::scatter::Scatter`] guarantees.
    #[must_use]
    pub const fn with_min_distance(self, d: f64) -> Art<'a> {
        Art { min_distance: Some(d), ..self }
    }

    /// The ID of column (or row) `x` of the infinite tiling, O(1): two
    /// parities and a lookup. Positions wrap modulo 2³².
    #[inline]
    pub fn column_id(&self, x: u32) -> usize {
        column_id_in(self.t.column_ids, self.n, x)
    }

    /// Period of the periodic variant, in tiles (96 for the shipped table).
    pub const fn period(&self) -> u32 {
        self.t.torus_ids.len() as u32
    }

    /// The column ID of `x` in the periodic variant: the tiling of T's first
    /// [`Art::period`] letters repeated, i.e. the optimisation torus itself.
    #[inline]
    pub fn column_id_periodic(&self, x: u32) -> usize {
        let p = self.t.torus_ids.len().max(1) as u32;
        self.t.torus_ids.get((x % p) as usize).copied().unwrap_or(0) as usize
    }

    /// Uniform sampling of the periodic variant: as [`Art::fill_uniform`],
    /// but the window repeats every [`Art::period`] tiles.
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::{ArtWindow, LLOYDFPO};
    /// let p = LLOYDFPO.period();
    /// let (a, b) = (ArtWindow::new([0, 0], [8, 8]).unwrap(), ArtWindow::new([p, 2 * p], [8, 8]).unwrap());
    /// let (mut pa, mut pb) = ([[0.0f32; 2]; 64], [[0.0f32; 2]; 64]);
    /// LLOYDFPO.fill_uniform_periodic(&a, &mut pa);
    /// LLOYDFPO.fill_uniform_periodic(&b, &mut pb);
    /// assert_eq!(pa, pb);
    /// # }
    /// ```
    pub fn fill_uniform_periodic(&self, w: &ArtWindow, out: &mut [[f32; 2]]) -> usize {
        self.fill_with(w, out, |a, x| a.column_id_periodic(x))
    }

    /// The ID pair of top-level tile (x, y).
    #[inline]
    pub fn pair(&self, x: u32, y: u32) -> usize {
        self.column_id(y) * self.n + self.column_id(x)
    }

    /// The point of an ID pair in its tile, 32-bit fixed point.
    #[inline]
    pub fn point(&self, pair: usize) -> [u32; 2] {
        match self.t.points.get(2 * pair..2 * pair + 2) {
            Some(&[x, y]) => [x, y],
            _ => [0, 0],
        }
    }

    /// The child pair of `pair` in child cell `c = cy·4 + cx`.
    #[inline]
    pub fn child(&self, pair: usize, c: u32) -> usize {
        let [col, row] = self.child_ids([pair % self.n, pair / self.n], c);
        row * self.n + col
    }

    /// The child column and row IDs of `[col, row]` in child cell `c`
    /// (no division: the hot paths carry IDs, not pair indices).
    #[inline]
    pub(super) fn child_ids(&self, ids: [usize; 2], c: u32) -> [usize; 2] {
        let k = |id: usize, d: u32| self.t.kids.get(4 * id + d as usize).copied().unwrap_or(0) as usize;
        [k(ids[0], c % SUB), k(ids[1], c / SUB)]
    }

    /// The child cell of `pair` at rank `r` (0..16).
    #[inline]
    pub fn ranked(&self, pair: usize, r: u32) -> u32 {
        (self.t.order.get(pair).copied().unwrap_or(0) >> (4 * (r & 15))) as u32 & 15
    }

    /// The child cell of `pair` at visit rank `v` (0..16) for step `j`
    /// (1..16): the child that takes its j-th sample v-th, once every
    /// child of every tile holds j.
    #[inline]
    pub fn visited(&self, j: u32, pair: usize, v: u32) -> u32 {
        (self.visit_order(j, pair) >> (4 * (v & 15))) as u32 & 15
    }

    /// The packed visit order of `pair` for step `j`.
    #[inline]
    pub(super) fn visit_order(&self, j: u32, pair: usize) -> u64 {
        if self.levels == 0 {
            return self.t.order.get(pair).copied().unwrap_or(0);
        }
        let l = (j as usize).clamp(1, self.levels) - 1;
        self.t.visit.get(l * self.n * self.n + pair).copied().unwrap_or(0)
    }

    /// Visit orders per ID pair (0..=15): step j ≥ L uses the last; with
    /// none, the child orders serve.
    pub const fn visit_levels(&self) -> usize {
        self.levels
    }
}
