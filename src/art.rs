//! Adaptive Regular Tiles (thesis ch. 5): one sample per square tile,
//! self-similar under 4×4 subdivision, for uniform, progressive and
//! adaptive sampling from a table of about 64 KB, plus 15 visit orders
//! (491,520 bytes) that spread the samples between octaves.
//!
//! Columns and rows are identified by the 21 letters of the Thue–Morse word
//! ending at them (§5.3): an O(1) lookup from x mod 32 and two block
//! parities. A tile with ID pair P holds the point `points[P]` (32-bit fixed
//! point in the tile), its 4×4 children have the ID pairs of μ² applied to
//! both strings, and that point is exactly the point of one child (§5.5), so
//! every depth of subdivision is a valid tiling. `order[P]` ranks the
//! children (§5.6): sample i of a tile follows the base-16 digits of i from
//! the least significant, Algorithm 5.2, so the first 16ᵏ samples are the
//! full octave at depth k. Between octaves, visit orders (one per step j,
//! `visit[(j − 1)·N² + P]`) order the children that take the next sample:
//! the digits below the most significant one j walk step j's visit ranks,
//! j itself is a child rank, so sample 16ᵏ·j + m is the rank-j child of
//! the m-th depth-k cell in step j's visit order.
//!
//! ```
//! # #[cfg(feature = "art-lloydfpo")] {
//! use bluegrid::art::{ArtWindow, LLOYDFPO};
//! let w = ArtWindow::new([1 << 20, 77], [64, 64]).unwrap();
//! let mut pts = [[0.0f32; 2]; 64 * 64];
//! assert_eq!(LLOYDFPO.fill_uniform(&w, &mut pts), 4096);
//! // The first 256 samples of one tile are its depth-2 octave.
//! let p = LLOYDFPO.progressive([5, 9], 255);
//! assert!(p[0] < 1.0 && p[1] < 1.0);
//! # }
//! ```

use crate::parts::thue_morse;

pub mod gpu;

/// Children per axis.
const SUB: u32 = 4;
/// Deepest level a `u32` sample index reaches: 16⁸ = 2³².
const MAX_DEPTH: u32 = 8;

/// Most samples [`Art::adaptive`] places in one top-level tile: 16⁶. A
/// density whose bound asks for more is refused rather than walked, since
/// the walk costs about as many steps as the bound allows samples.
pub const MAX_TILE_SAMPLES: u64 = 1 << 24;

/// Why an [`Art`], an [`ArtWindow`] or a density cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArtError {
    /// A table has the wrong length for its number of IDs.
    WrongLength,
    /// A table names an ID that does not exist.
    BadId,
    /// A child order is not a permutation of 0..16, or does not start with
    /// the child that holds the tile's point.
    NotPermutation,
    /// A window of zero tiles, or wider than 2³¹ tiles.
    EmptyWindow,
    /// An image of zero size, or a mip-map buffer too small for it.
    BadImage,
    /// A density value that is NaN, negative or infinite.
    BadDensity,
    /// A density whose bound asks for more than [`MAX_TILE_SAMPLES`] samples
    /// in one tile.
    TooDense,
    /// A sample count per tile outside what a post-optimised table holds
    /// (1 to [`POSTOPT_COUNTS`]), or a total that no window reaches.
    CountOutOfRange,
    /// A class count a multi-class table does not hold
    /// ([`MultiClass::classes`]), or a class not below the count.
    ClassOutOfRange,
}

impl core::fmt::Display for ArtError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ArtError::WrongLength => "an ART table has the wrong length for its number of IDs",
            ArtError::BadId => "an ART table names an ID that does not exist",
            ArtError::NotPermutation => "a child order is not a permutation of 0..16 starting at the point's child",
            ArtError::EmptyWindow => "a window needs 1 to 2^31 tiles per side",
            ArtError::BadImage => "an image needs a positive size and a mip-map buffer of ImageDensity::buffer_len",
            ArtError::BadDensity => "density values must be finite and non-negative",
            ArtError::TooDense => "the density's bound asks for more than 2^24 samples in one tile",
            ArtError::CountOutOfRange => {
                "post-optimised ART holds 1 to 15 samples per tile, in windows of at most 2^31 tiles per side"
            }
            ArtError::ClassOutOfRange => {
                "the multi-class table does not hold that many classes, or the class is not below the count"
            }
        })
    }
}

impl core::error::Error for ArtError {}

/// The tables of an ART tile set, as `table-gen art` writes them.
#[derive(Clone, Copy, Debug)]
pub struct ArtTables<'a> {
    /// 32×4: the ID of column x at `[x mod 32][2·T(q−1) + T(q)]`, q = x/32.
    pub column_ids: &'a [u8],
    /// The column IDs of the periodic optimisation torus (T's first P
    /// letters, wrapped): the periodic variant of the tiling.
    pub torus_ids: &'a [u8],
    /// N×4: the child column IDs of each column ID, left to right.
    pub kids: &'a [u8],
    /// N²×2: the point of each ID pair `row·N + col` in its tile.
    pub points: &'a [u32],
    /// N²: the child order of each ID pair, rank r in nibble r, child
    /// `cy·4 + cx`.
    pub order: &'a [u64],
    /// L·N² (L = 0..=15): the visit orders of each ID pair's children
    /// between octaves, which child takes its j-th sample first once all
    /// hold j (j ≥ 1), visit rank v in nibble v, child `cy·4 + cx`. Order ℓ
    /// of pair P at ℓ·N² + P serves step j = ℓ + 1, the last one every later
    /// step too. Empty (L = 0): the child orders serve as visit orders, as
    /// in the thesis (a smaller table, a worse spread between octaves).
    pub visit: &'a [u64],
}

/// An ART tile set.
#[derive(Clone, Copy, Debug)]
pub struct Art<'a> {
    t: ArtTables<'a>,
    n: usize,
    /// Visit orders per pair, L.
    levels: usize,
    /// Guaranteed minimum distance of uniform sampling in tiles, where known.
    min_distance: Option<f64>,
}

impl<'a> Art<'a> {
    /// Checks and wraps the tables.
    pub const fn new(t: ArtTables<'a>) -> Result<Art<'a>, ArtError> {
        let n = t.kids.len() / SUB as usize;
        if n == 0 || n > 255 || t.kids.len() != SUB as usize * n || t.column_ids.len() != 128 {
            return Err(ArtError::WrongLength);
        }
        let levels = t.visit.len() / (n * n);
        if t.points.len() != 2 * n * n || t.order.len() != n * n || t.visit.len() != levels * n * n {
            return Err(ArtError::WrongLength);
        }
        if levels > MAX_VISIT {
            return Err(ArtError::WrongLength);
        }
        let mut i = 0;
        while i < t.kids.len() {
            if t.kids[i] as usize >= n {
                return Err(ArtError::BadId);
            }
            i += 1;
        }
        if t.torus_ids.is_empty() {
            return Err(ArtError::WrongLength);
        }
        i = 0;
        while i < t.torus_ids.len() {
            if t.torus_ids[i] as usize >= n {
                return Err(ArtError::BadId);
            }
            i += 1;
        }
        if let Err(e) = column_ids_valid(t.column_ids, n) {
            return Err(e);
        }
        let mut p = 0;
        while p < n * n {
            let o = t.order[p];
            let own = ((t.points[2 * p + 1] >> 30) << 2) | (t.points[2 * p] >> 30);
            if !permutation(o) || (o & 15) as u32 != own {
                return Err(ArtError::NotPermutation);
            }
            p += 1;
        }
        p = 0;
        while p < t.visit.len() {
            if !permutation(t.visit[p]) {
                return Err(ArtError::NotPermutation);
            }
            p += 1;
        }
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
    fn child_ids(&self, ids: [usize; 2], c: u32) -> [usize; 2] {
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
    fn visit_order(&self, j: u32, pair: usize) -> u64 {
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

    /// Uniform sampling: the sample of every tile of the window, row by
    /// row, mapped to [0, 1)² (x by the window width, y by its height).
    /// Returns how many were written (stops when `out` is full).
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::{ArtWindow, LLOYDFPO};
    /// let w = ArtWindow::new([u32::MAX - 2, 9], [6, 3]).unwrap(); // wraps at 2³²
    /// let mut pts = [[0.0f32; 2]; 18];
    /// assert_eq!(LLOYDFPO.fill_uniform(&w, &mut pts), 18);
    /// assert!(pts.iter().enumerate().all(|(k, p)| (p[0] * 6.0) as usize == k % 6));
    /// # }
    /// ```
    pub fn fill_uniform(&self, w: &ArtWindow, out: &mut [[f32; 2]]) -> usize {
        self.fill_with(w, out, |a, x| a.column_id(x))
    }

    /// Tile (i, j) of the window's uniform sampling, in its [0, 1)²: the
    /// point [`Art::fill_uniform`] writes at index j·width + i (indices wrap
    /// at the window's sides).
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::{ArtWindow, LLOYDFPO};
    /// let w = ArtWindow::new([u32::MAX - 2, 9], [6, 3]).unwrap();
    /// let mut pts = [[0.0f32; 2]; 18];
    /// LLOYDFPO.fill_uniform(&w, &mut pts);
    /// assert_eq!(LLOYDFPO.uniform_point(&w, 4, 2), pts[2 * 6 + 4]);
    /// # }
    /// ```
    #[inline]
    pub fn uniform_point(&self, w: &ArtWindow, i: u32, j: u32) -> [f32; 2] {
        let [i, j] = w.grid.wrap(i, j);
        let pair = self.pair(w.origin[0].wrapping_add(i), w.origin[1].wrapping_add(j));
        crate::ldbn::point_f32(&w.grid, i, j, self.point(pair))
    }

    #[inline]
    fn fill_with(&self, w: &ArtWindow, out: &mut [[f32; 2]], id: impl Fn(&Self, u32) -> usize) -> usize {
        crate::ldbn::fill_offsets(&w.grid, out, |x, y| self.point(id(self, y) * self.n + id(self, x)))
    }

    /// Sample `i` of top-level tile `tile` (Algorithm 5.2), in the tile's
    /// [0, 1)², 32-bit fixed point: the base-16 digits of i from the least
    /// significant pick children downwards (by visit rank, the most
    /// significant digit by child rank), and the deepest tile's point is
    /// returned. Samples 0..16ᵏ are exactly the tile's depth-k octave.
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::LLOYDFPO;
    /// // The first 16 samples of a tile: one in each of its 4×4 children.
    /// let mut cells: Vec<u32> = (0..16).map(|i| {
    ///     let [x, y] = LLOYDFPO.progressive_fixed([3, 4], i);
    ///     (y >> 30) * 4 + (x >> 30)
    /// }).collect();
    /// cells.sort();
    /// assert_eq!(cells, (0..16).collect::<Vec<_>>());
    /// # }
    /// ```
    #[inline]
    pub fn progressive_fixed(&self, tile: [u32; 2], i: u32) -> [u32; 2] {
        let mut ids = [self.column_id(tile[0]), self.column_id(tile[1])];
        let (mut i, mut shift) = (i, 0u32);
        let mut pos = [0u32; 2];
        // The most significant digit j: the cell's j-th child.
        let j = i.checked_shr((31 - (i | 1).leading_zeros()) & !3).unwrap_or(0);
        while i > 0 {
            let (pair, d) = (ids[1] * self.n + ids[0], i & 15);
            i >>= 4;
            // Lower digits pick the cell in step j's visit order, the top
            // digit its ranked child.
            let c = if i == 0 { self.ranked(pair, d) } else { self.visited(j, pair, d) };
            ids = self.child_ids(ids, c);
            // The child cell's origin at this depth: 2 bits per level.
            pos[0] |= (c % SUB) << (30 - shift);
            pos[1] |= (c / SUB) << (30 - shift);
            shift += 2;
        }
        let p = self.point(ids[1] * self.n + ids[0]);
        [pos[0] | p[0].checked_shr(shift).unwrap_or(0), pos[1] | p[1].checked_shr(shift).unwrap_or(0)]
    }

    /// As [`Art::progressive_fixed`], as `f32` in [0, 1).
    #[inline]
    pub fn progressive(&self, tile: [u32; 2], i: u32) -> [f32; 2] {
        self.progressive_fixed(tile, i).map(crate::parts::to_f32)
    }

    /// The first `out.len()` samples of a tile, in [0, 1)² (sample i in
    /// `out[i]`, equal to [`Art::progressive`]); the prefix of length 16ᵏ is
    /// the full octave at depth k. Walks the subdivision depth first, so
    /// each sample costs one child step instead of a walk from the top.
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::LLOYDFPO;
    /// let mut pts = [[0.0f32; 2]; 300];
    /// assert_eq!(LLOYDFPO.fill_progressive([1, 2], &mut pts), 300);
    /// assert_eq!(pts[299], LLOYDFPO.progressive([1, 2], 299));
    /// # }
    /// ```
    pub fn fill_progressive(&self, tile: [u32; 2], out: &mut [[f32; 2]]) -> usize {
        let n = out.len() as u64;
        if n == 0 {
            return 0;
        }
        let ids = [self.column_id(tile[0]), self.column_id(tile[1])];
        if let Some(first) = out.first_mut() {
            *first = self.point(ids[1] * self.n + ids[0]).map(crate::parts::to_f32);
        }
        // Depth by depth, step j by step j: sample j·16^depth + m is the
        // rank-j child of the m-th cell in step j's visit order.
        let (mut step, mut depth) = (1u64, 0);
        while step < n && depth < MAX_DEPTH {
            for j in 1..16u64 {
                if j * step >= n {
                    break;
                }
                self.fill_step(ids, [0, 0], 0, [depth, j as u32], j * step, out);
            }
            step <<= 4;
            depth += 1;
        }
        out.len()
    }

    /// Writes step j's samples below a tile at depth `level` whose cell has
    /// index `base` (the step's sample of its first descendant cell):
    /// walks the cells of depth `depth` in visit order and writes each
    /// one's rank-j child.
    fn fill_step(
        &self,
        ids: [usize; 2],
        pos: [u32; 2],
        level: u32,
        [depth, j]: [u32; 2],
        base: u64,
        out: &mut [[f32; 2]],
    ) {
        let n = out.len() as u64;
        let pair = ids[1] * self.n + ids[0];
        let shift = 30 - 2 * level;
        let kid_at = |c: u32| (self.child_ids(ids, c), [pos[0] | ((c % SUB) << shift), pos[1] | ((c / SUB) << shift)]);
        if level == depth {
            let (kid, kpos) = kid_at(self.ranked(pair, j));
            let p = self.point(kid[1] * self.n + kid[0]);
            let d = 2 * (depth + 1);
            if let Some(o) = out.get_mut(base as usize) {
                *o = [
                    crate::parts::to_f32(kpos[0] | p[0].checked_shr(d).unwrap_or(0)),
                    crate::parts::to_f32(kpos[1] | p[1].checked_shr(d).unwrap_or(0)),
                ];
            }
            return;
        }
        let step = 1u64 << (4 * level);
        let d = 2 * (depth + 1);
        for v in 0..16u64 {
            let idx = base + v * step;
            if idx >= n {
                break;
            }
            let (kid, kpos) = kid_at(self.visited(j, pair, v as u32));
            if level + 1 < depth {
                self.fill_step(kid, kpos, level + 1, [depth, j], idx, out);
                continue;
            }
            // The cells' parents write their samples in one loop.
            let g = self.ranked(kid[1] * self.n + kid[0], j);
            let gid = self.child_ids(kid, g);
            let p = self.point(gid[1] * self.n + gid[0]);
            let gpos = [kpos[0] | ((g % SUB) << (shift - 2)), kpos[1] | ((g / SUB) << (shift - 2))];
            if let Some(o) = out.get_mut(idx as usize) {
                *o = [
                    crate::parts::to_f32(gpos[0] | p[0].checked_shr(d).unwrap_or(0)),
                    crate::parts::to_f32(gpos[1] | p[1].checked_shr(d).unwrap_or(0)),
                ];
            }
        }
    }

    /// Adaptive sampling (§5.7.2): samples of the window following
    /// `density`, given in expected samples per unit area of the window's
    /// [0, 1)² (so the expected count is its integral). The tiles act as an
    /// ordered-dither matrix with unbounded thresholds: the sample of
    /// progressive index i in its top tile is kept where i + ½ < density ·
    /// (tile area), and a subtree is skipped when the density's bound over
    /// its cell cannot reach its first index. Values that are NaN or
    /// negative count as 0. Calls `f` with positions in [0, 1)² and returns
    /// how many it emitted.
    ///
    /// **Cost** follows the bounds, not the output: the walk visits about as
    /// many cells as `max_over` allows samples. [`ImageDensity`]'s mip-map
    /// bounds are tight, so its cost is proportional to the output; an
    /// [`FnDensity`] with one global bound visits bound × tile area cells
    /// per tile whatever its function returns (give it
    /// [`FnDensity::with_bounds`] where you can). A density whose bound over
    /// the window asks for more than [`MAX_TILE_SAMPLES`] samples in a tile
    /// is refused with [`ArtError::TooDense`] before any work.
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::{ArtError, ArtWindow, FnDensity, LLOYDFPO};
    /// let w = ArtWindow::new([0, 0], [4, 4]).unwrap();
    /// // A ramp holding about 2,000 samples over the window.
    /// let ramp = FnDensity::new(|p: [f64; 2]| 4000.0 * p[0], 4000.0).unwrap();
    /// let mut n = 0;
    /// let emitted = LLOYDFPO.adaptive(&w, &ramp, |_| n += 1).unwrap();
    /// assert_eq!(emitted, n);
    /// assert!((1900..2100).contains(&n));
    /// let huge = FnDensity::new(|_| 1.0, 1e12).unwrap();
    /// assert_eq!(LLOYDFPO.adaptive(&w, &huge, |_| ()), Err(ArtError::TooDense));
    /// # }
    /// ```
    pub fn adaptive(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        mut f: impl FnMut([f64; 2]),
    ) -> Result<u64, ArtError> {
        let mut emitted = 0u64;
        let mut emit = |p| {
            emitted += 1;
            f(p)
        };
        self.top_tiles(w, density, |ids, cell, area| {
            self.keep(w, density, area, ids[1] * self.n + ids[0], cell, 0, &mut emit);
            self.descend(w, density, area, ids, cell, &mut emit)
        })?;
        Ok(emitted)
    }

    /// What both adaptive samplers share: a density whose bound asks for
    /// more than [`MAX_TILE_SAMPLES`] in a tile is refused before any work,
    /// then `visit(ids, root cell, tile area)` runs for every top-level
    /// tile of the window, row by row.
    fn top_tiles(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        mut visit: impl FnMut([usize; 2], &Cell, f64),
    ) -> Result<(), ArtError> {
        let area = 1.0 / (w.size[0] as f64 * w.size[1] as f64);
        let peak = clean(density.max_over([0.0, 0.0], [1.0, 1.0])) * area;
        // `clean` has removed NaN; an infinite bound is refused here too.
        if peak > MAX_TILE_SAMPLES as f64 {
            return Err(ArtError::TooDense);
        }
        for j in 0..w.size[1] {
            for i in 0..w.size[0] {
                let ids = [self.column_id(w.origin[0].wrapping_add(i)), self.column_id(w.origin[1].wrapping_add(j))];
                visit(ids, &Cell { tile: [i, j], pos: [0, 0], depth: 0, bases: [0; MAX_VISIT] }, area);
            }
        }
        Ok(())
    }

    /// Emits the point of `pair` in `cell` if its progressive index passes
    /// the density's threshold there.
    #[allow(clippy::too_many_arguments)]
    fn keep(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        area: f64,
        pair: usize,
        cell: &Cell,
        index: u64,
        f: &mut impl FnMut([f64; 2]),
    ) {
        let p = self.point(pair);
        let at = cell.frame(w).at([fx(p[0]), fx(p[1])]);
        if (index as f64 + 0.5) < clean(density.at(at)) * area {
            f([at[0].min(ONE_BELOW), at[1].min(ONE_BELOW)]);
        }
    }

    /// Visits one tile of the subdivision: emits the points its children
    /// add at the next depth that pass the threshold (child r is the sample
    /// step r adds: `cell.bases[ℓ(r)] + r·16^depth`), then visits its
    /// children where the density bound allows.
    fn descend(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        area: f64,
        ids: [usize; 2],
        cell: &Cell,
        f: &mut impl FnMut([f64; 2]),
    ) {
        if cell.depth >= MAX_DEPTH {
            return;
        }
        let pair = ids[1] * self.n + ids[0];
        let step = 16u64.pow(cell.depth);
        let (lo, hi) = cell.frame(w).bounds();
        let bound = clean(density.max_over(lo, hi)) * area;
        // With no visit order the child orders serve as one.
        let levels = self.levels.clamp(1, MAX_VISIT);
        // Rank 0 shares this tile's point, already decided.
        for r in 1..16u32 {
            let index =
                cell.bases[(r as usize).min(levels).saturating_sub(1) % MAX_VISIT].saturating_add(r as u64 * step);
            if index as f64 + 0.5 < bound {
                let c = self.ranked(pair, r);
                let kid = self.child_ids(ids, c);
                self.keep(w, density, area, kid[1] * self.n + kid[0], &cell.child(c, cell.bases), index, f);
            }
        }
        // Only steps r with r·16^(depth+1) below the bound have samples
        // below the children that can pass: the visit orders of the others
        // are not followed (their indices become unreachable).
        let need = ((bound / (16 * step) as f64) as usize).saturating_add(1).min(levels);
        // Each child's place in those visit orders: its digit at this depth.
        let mut rank = [[0u8; 16]; MAX_VISIT];
        for (l, ranks) in rank.iter_mut().enumerate().take(need) {
            let o = self.visit_order(l as u32 + 1, pair);
            for v in 0..16u32 {
                if let Some(slot) = ranks.get_mut(((o >> (4 * v)) & 15) as usize) {
                    *slot = v as u8;
                }
            }
        }
        for c in 0..16u32 {
            let mut bases = [u64::MAX; MAX_VISIT];
            let mut first = u64::MAX;
            for ((b, &parent), ranks) in bases.iter_mut().zip(&cell.bases).zip(&rank).take(need) {
                *b = parent.saturating_add(ranks[(c & 15) as usize] as u64 * step);
                first = first.min(*b);
            }
            // The subtree's samples all come after its cells' first index
            // at the next depth.
            if first.saturating_add(16 * step) as f64 + 0.5 < bound {
                self.descend(w, density, area, self.child_ids(ids, c), &cell.child(c, bases), f);
            }
        }
    }
}

/// Whether the 16 nibbles of `o` are a permutation of 0..16.
const fn permutation(o: u64) -> bool {
    let (mut seen, mut r) = (0u32, 0);
    while r < 16 {
        seen |= 1 << ((o >> (4 * r)) & 15);
        r += 1;
    }
    seen == 0xffff
}

/// The ID of column `x` by the 32×4 table of §5.3 (`[x mod 32][2·T(q−1) +
/// T(q)]`, q = x/32): two parities and a lookup; 0 for an entry that
/// names no ID below `n` (combinations that never occur).
#[inline]
fn column_id_in(table: &[u8], n: usize, x: u32) -> usize {
    let q = x >> 5;
    let p = 2 * thue_morse(q.wrapping_sub(1) & (u32::MAX >> 5)) + thue_morse(q);
    let id = table.get((4 * (x & 31) + p) as usize).copied().unwrap_or(0) as usize;
    if id < n {
        id
    } else {
        0
    }
}

/// Checks a 32×4 column-ID table: every entry an ID below `n`, or 255.
const fn column_ids_valid(table: &[u8], n: usize) -> Result<(), ArtError> {
    if table.len() != 128 {
        return Err(ArtError::WrongLength);
    }
    let mut i = 0;
    while i < 128 {
        if table[i] as usize >= n && table[i] != u8::MAX {
            return Err(ArtError::BadId);
        }
        i += 1;
    }
    Ok(())
}

/// Samples per tile a post-optimised table has locations for: 1 to 15
/// (m − 1 for 4×4 subdivision; 16 is the next octave).
pub const POSTOPT_COUNTS: u32 = 15;
/// Locations per ID pair of a post-optimised table: 1 + 2 + … + 15.
const POSTOPT_SLOTS: usize = 120;

/// Post-optimised ART (thesis §5.6.2), for a density known in advance:
/// every ID pair has its own k sample locations for each count k of 1…15
/// samples per tile, optimised on the torus for that count, and kept
/// coherent across counts (each sample's locations are low-passed over
/// the counts, ending at the point of the child that carries it
/// progressively), so tiles with different counts, and tiles one octave
/// apart, still fit together. One sample per tile is uniform ART.
///
/// The locations are 16-bit fixed point in the tile (value / 2¹⁶): 120
/// pairs of u16 per ID pair, about 1.9 MB for the 64×64 pairs of
/// `art-lloydfpo` (feature `art-postopt`, off by default).
///
/// ```
/// # #[cfg(feature = "art-postopt")] {
/// use bluegrid::art::{ArtError, ArtWindow, POSTOPT};
/// // About 2,000 samples at constant density: the plan picks the window
/// // and the count per tile.
/// let (side, k) = POSTOPT.plan(2000).unwrap();
/// assert_eq!(side * side * k, 2000);
/// let w = ArtWindow::new([0, 0], [side, side]).unwrap();
/// let mut pts = vec![[0.0f32; 2]; (side * side * k) as usize];
/// assert_eq!(POSTOPT.fill_uniform(&w, k, &mut pts), Ok(2000));
/// assert_eq!(POSTOPT.fill_uniform(&w, 16, &mut pts), Err(ArtError::CountOutOfRange));
/// # }
/// ```
#[derive(Clone, Copy, Debug)]
pub struct PostOpt<'a> {
    art: Art<'a>,
    loc: &'a [u16],
}

impl<'a> PostOpt<'a> {
    /// The post-optimised locations `locations` (`[pair][120][x, y]`, as
    /// `table-gen art-postopt` writes them) of the tile set `art`.
    pub const fn new(art: Art<'a>, locations: &'a [u16]) -> Result<PostOpt<'a>, ArtError> {
        if locations.len() != art.n * art.n * POSTOPT_SLOTS * 2 {
            return Err(ArtError::WrongLength);
        }
        Ok(PostOpt { art, loc: locations })
    }

    /// The tile set the locations belong to (its IDs, and its progressive
    /// and uniform sampling).
    pub const fn tiles(&self) -> &Art<'a> {
        &self.art
    }

    /// Bytes of the location table (the tile set's own tables come on top).
    pub const fn table_bytes(&self) -> usize {
        self.loc.len() * 2
    }

    /// Location `r` of the `k` samples of a tile with ID pair `pair`, in
    /// the tile's [0, 1)² as 16-bit fixed point; `None` unless
    /// 1 ≤ k ≤ [`POSTOPT_COUNTS`], r < k and the pair exists.
    #[inline]
    pub fn location(&self, pair: usize, k: u32, r: u32) -> Option<[u16; 2]> {
        if k == 0 || k > POSTOPT_COUNTS || r >= k {
            return None;
        }
        let at = pair.checked_mul(POSTOPT_SLOTS)?.checked_add((k * (k - 1) / 2 + r) as usize)?;
        match self.loc.get(at.saturating_mul(2)..at.saturating_mul(2).saturating_add(2)) {
            Some(&[x, y]) => Some([x, y]),
            _ => None,
        }
    }

    /// The square window side and count per tile whose side² · k is closest
    /// to `n` (ties to the larger window): `n` samples at constant density
    /// over the unit square, within 2% for every n ≥ 942 and within 4% for
    /// n ≥ 100 (tested at every n below 5,000 and every 97th to 10⁶),
    /// exactly for many n.
    pub fn plan(&self, n: u64) -> Result<(u32, u32), ArtError> {
        if n == 0 {
            return Err(ArtError::CountOutOfRange);
        }
        let mut best: Option<(u64, u32, u32)> = None;
        for k in 1..=POSTOPT_COUNTS {
            // ⌊√(n/k)⌋ = isqrt(⌊n/k⌋); the best side is it or the next.
            let root = (n / k as u64).isqrt();
            for side in [root, root + 1] {
                if side == 0 || side > 1 << 31 {
                    continue;
                }
                let err = side.saturating_mul(side).saturating_mul(k as u64).abs_diff(n);
                if best.is_none_or(|(e, s, _)| err < e || (err == e && side as u32 > s)) {
                    best = Some((err, side as u32, k));
                }
            }
        }
        match best {
            Some((_, side, k)) => Ok((side, k)),
            None => Err(ArtError::CountOutOfRange),
        }
    }

    /// Uniform sampling at `k` samples per tile: each tile of the window,
    /// row by row, writes its k post-optimised locations, mapped to the
    /// window's [0, 1)² (x by its width, y by its height). Returns how many
    /// were written (it stops when `out` is full).
    pub fn fill_uniform(&self, w: &ArtWindow, k: u32, out: &mut [[f32; 2]]) -> Result<usize, ArtError> {
        if k == 0 || k > POSTOPT_COUNTS {
            return Err(ArtError::CountOutOfRange);
        }
        let mut slots = out.iter_mut();
        let mut written = 0;
        for j in 0..w.size[1] {
            let row = self.art.column_id(w.origin[1].wrapping_add(j)) * self.art.n;
            for i in 0..w.size[0] {
                let pair = row + self.art.column_id(w.origin[0].wrapping_add(i));
                for r in 0..k {
                    let Some(slot) = slots.next() else { return Ok(written) };
                    let [x, y] = self.location(pair, k, r).unwrap_or([0, 0]);
                    *slot = crate::ldbn::point_f32(&w.grid, i, j, [(x as u32) << 16, (y as u32) << 16]);
                    written += 1;
                }
            }
        }
        Ok(written)
    }

    /// Adaptive sampling with the post-optimised locations: a cell of the
    /// subdivision whose expected count (the density at its centre times
    /// its area) rounds to at most 15 takes that many of its own
    /// locations; a denser cell is split into its 4×4 children. Children
    /// round by their rank as an ordered dither (rank r rounds up above
    /// (r + ½)/16), so siblings keep their parent's count and the total
    /// follows the density's integral; neighbouring leaves of different
    /// counts or depths fit together by the table's coherence. Density and errors as in
    /// [`Art::adaptive`]; calls `f` with positions in the window's [0, 1)²
    /// and returns how many it emitted.
    ///
    /// ```
    /// # #[cfg(feature = "art-postopt")] {
    /// use bluegrid::art::{ArtWindow, FnDensity, POSTOPT};
    /// let w = ArtWindow::new([0, 0], [4, 4]).unwrap();
    /// let ramp = FnDensity::new(|p: [f64; 2]| 4000.0 * p[0], 4000.0).unwrap();
    /// let n = POSTOPT.adaptive(&w, &ramp, |_| ()).unwrap();
    /// assert!((1900..2100).contains(&n));
    /// # }
    /// ```
    pub fn adaptive(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        mut f: impl FnMut([f64; 2]),
    ) -> Result<u64, ArtError> {
        let mut emitted = 0u64;
        let mut emit = |p| {
            emitted += 1;
            f(p)
        };
        self.art
            .top_tiles(w, density, |ids, cell, area| self.leaf_or_split(w, density, area, ids, cell, 0.5, &mut emit))?;
        Ok(emitted)
    }

    /// One cell: its rounded expected count of its own locations, or its
    /// 4×4 children.
    #[allow(clippy::too_many_arguments)]
    fn leaf_or_split(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        area: f64,
        ids: [usize; 2],
        cell: &Cell,
        t: f64,
        f: &mut impl FnMut([f64; 2]),
    ) {
        let frame = cell.frame(w);
        let (lo, hi) = frame.bounds();
        let cell_area = area * frame.size * frame.size;
        if clean(density.max_over(lo, hi)) * cell_area < t {
            return;
        }
        let centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
        // Rounded by the threshold t: its fraction goes up where it exceeds t.
        let k = clean(density.at(centre)) * cell_area + (1.0 - t);
        if k < POSTOPT_COUNTS as f64 + 1.0 || cell.depth >= MAX_DEPTH {
            let k = k.min(POSTOPT_COUNTS as f64) as u32;
            let pair = ids[1] * self.art.n + ids[0];
            for r in 0..k {
                let [x, y] = self.location(pair, k, r).unwrap_or([0, 0]);
                let at = frame.at([x as f64 / 65536.0, y as f64 / 65536.0]);
                f([at[0].min(ONE_BELOW), at[1].min(ONE_BELOW)]);
            }
            return;
        }
        let pair = ids[1] * self.art.n + ids[0];
        for r in 0..16u32 {
            // The children's ranks are an ordered dither: child of rank r
            // rounds up above (r + ½)/16, so 16 siblings of equal expected
            // count c take c between them, not 16·round(c).
            let c = self.art.ranked(pair, r);
            let child = cell.child(c, [0; MAX_VISIT]);
            let t = (r as f64 + 0.5) / 16.0;
            self.leaf_or_split(w, density, area, self.art.child_ids(ids, c), &child, t, f);
        }
    }
}

/// A tile of the subdivision: its top-level tile, its origin inside it
/// (2 bits per level), its depth and, per visit order, its index among
/// the cells of its depth (the lower digits of its children's samples).
struct Cell {
    tile: [u32; 2],
    pos: [u32; 2],
    depth: u32,
    bases: [u64; MAX_VISIT],
}

/// Visit orders per pair at most (one per step j = 1..15).
const MAX_VISIT: usize = 15;

/// Where a [`Cell`] lies in the window: its side in tiles, the window's
/// scale and the cell's corner in tiles.
struct Frame {
    size: f64,
    scale: [f64; 2],
    origin: [f64; 2],
}

impl Frame {
    /// In-cell position u ∈ [0, 1)² in the window's [0, 1)².
    fn at(&self, u: [f64; 2]) -> [f64; 2] {
        [(self.origin[0] + u[0] * self.size) * self.scale[0], (self.origin[1] + u[1] * self.size) * self.scale[1]]
    }

    /// The cell's corners in the window's [0, 1)².
    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let [sx, sy] = self.scale;
        let o = self.origin;
        ([o[0] * sx, o[1] * sy], [(o[0] + self.size) * sx, (o[1] + self.size) * sy])
    }
}

impl Cell {
    fn frame(&self, w: &ArtWindow) -> Frame {
        Frame {
            size: 1.0 / (1u64 << (2 * self.depth)) as f64,
            scale: [1.0 / w.size[0] as f64, 1.0 / w.size[1] as f64],
            origin: [self.tile[0] as f64 + fx(self.pos[0]), self.tile[1] as f64 + fx(self.pos[1])],
        }
    }

    /// Child cell `c = cy·4 + cx`, with indices `bases`.
    fn child(&self, c: u32, bases: [u64; MAX_VISIT]) -> Cell {
        let shift = 30 - 2 * self.depth;
        Cell {
            tile: self.tile,
            pos: [self.pos[0] | ((c % SUB) << shift), self.pos[1] | ((c / SUB) << shift)],
            depth: self.depth + 1,
            bases,
        }
    }
}

const ONE_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;

fn fx(v: u32) -> f64 {
    v as f64 * (1.0 / 4_294_967_296.0)
}

fn clean(v: f64) -> f64 {
    if v.is_nan() || v < 0.0 {
        0.0
    } else {
        v
    }
}

/// Multi-class ART (thesis §5.4.2): K samples per tile, one of each class
/// 0…K−1, such that every class alone and all K together are blue noise,
/// for sampling where a few independent sample sets share one domain
/// (area lights: one class per light, or per frame). A flat tiling of
/// 15-letter Thue–Morse IDs (44 per axis), optimised on the 48×48 torus for
/// each K of [`MultiClass::classes`]; locations are 16-bit fixed point in
/// the tile. Table `art-multiclass` (feature `art-multiclass`, 70 KB, off
/// by default).
///
/// Spacing: the table's repair gives samples of one class at least
/// 0.70 r_max between them and any two samples 0.60 r_max (r_max of one
/// sample per tile, and of K per tile), on the torus that holds every 3×3
/// neighbourhood of tiles the plane can produce. After the 16-bit rounding
/// `tests/art_multiclass.rs` checks 0.69 and 0.59 over 48×48 tiles at five
/// extreme origins, the 2³² wrap among them.
///
/// ```
/// # #[cfg(feature = "art-multiclass")] {
/// use bluegrid::art::{ArtError, ArtWindow, MULTICLASS};
/// // Three classes over 37×37 tiles: 4,107 samples, each with its class.
/// let w = ArtWindow::new([0, 0], [37, 37]).unwrap();
/// let mut per_class = [0usize; 3];
/// let n = MULTICLASS.for_each(&w, 3, |p, class| {
///     assert!(p[0] < 1.0 && p[1] < 1.0);
///     per_class[class as usize] += 1;
/// });
/// assert_eq!(n, Ok(4107));
/// assert_eq!(per_class, [1369; 3]);
/// assert_eq!(MULTICLASS.for_each(&w, 9, |_, _| ()), Err(ArtError::ClassOutOfRange));
/// # }
/// ```
#[derive(Clone, Copy, Debug)]
pub struct MultiClass<'a> {
    column_ids: &'a [u8],
    loc: &'a [u16],
    n: usize,
    max_classes: u32,
}

/// First location slot of K classes: K = 2 starts at 0, then 2, 5, 9, …
const fn multiclass_slot(k: u32) -> usize {
    (k * (k - 1) / 2 - 1) as usize
}

impl<'a> MultiClass<'a> {
    /// Most classes a multi-class table may hold.
    pub const MAX_CLASSES: u32 = 8;

    /// The tables of `table-gen art-multiclass`: the 32×4 column-ID table of
    /// `ids` IDs per axis, and `locations` (`[pair][slot][x, y]`, the K
    /// locations of each K = 2…`max_classes` in turn, 16-bit fixed point).
    pub const fn new(
        column_ids: &'a [u8],
        ids: usize,
        max_classes: u32,
        locations: &'a [u16],
    ) -> Result<MultiClass<'a>, ArtError> {
        if ids == 0 || ids > 255 || max_classes < 2 || max_classes > Self::MAX_CLASSES {
            return Err(ArtError::WrongLength);
        }
        if let Err(e) = column_ids_valid(column_ids, ids) {
            return Err(e);
        }
        if locations.len() != ids * ids * multiclass_slot(max_classes + 1) * 2 {
            return Err(ArtError::WrongLength);
        }
        Ok(MultiClass { column_ids, loc: locations, n: ids, max_classes })
    }

    /// The class counts K the table holds (2 to 4 for the shipped table).
    pub const fn classes(&self) -> core::ops::RangeInclusive<u32> {
        2..=self.max_classes
    }

    /// IDs per axis (44 for the shipped table).
    pub const fn ids_per_axis(&self) -> usize {
        self.n
    }

    /// Bytes of tables read.
    pub const fn table_bytes(&self) -> usize {
        self.column_ids.len() + 2 * self.loc.len()
    }

    /// The ID of column (or row) `x` of the tiling, O(1) as
    /// [`Art::column_id`]. Positions wrap modulo 2³².
    #[inline]
    pub fn column_id(&self, x: u32) -> usize {
        column_id_in(self.column_ids, self.n, x)
    }

    /// The location of `class` among `k` classes in a tile with ID pair
    /// `pair` (`row · N + col`), in the tile's [0, 1)² as 16-bit fixed
    /// point; `None` unless k is in [`MultiClass::classes`], class < k and
    /// the pair exists.
    #[inline]
    pub fn location(&self, pair: usize, k: u32, class: u32) -> Option<[u16; 2]> {
        if k < 2 || k > self.max_classes || class >= k || pair >= self.n * self.n {
            return None;
        }
        let at = pair * multiclass_slot(self.max_classes + 1) + multiclass_slot(k) + class as usize;
        match self.loc.get(2 * at..2 * at + 2) {
            Some(&[x, y]) => Some([x, y]),
            _ => None,
        }
    }

    fn check(&self, k: u32) -> Result<(), ArtError> {
        if self.classes().contains(&k) {
            Ok(())
        } else {
            Err(ArtError::ClassOutOfRange)
        }
    }

    /// Every sample of the window's tiles at `k` classes: tiles row by row,
    /// each tile's classes 0…k−1 in turn, as (position in the window's
    /// [0, 1)², x by its width and y by its height; class). Returns how
    /// many it emitted, the window's tiles times k.
    pub fn for_each(&self, w: &ArtWindow, k: u32, mut f: impl FnMut([f32; 2], u32)) -> Result<u64, ArtError> {
        self.check(k)?;
        for j in 0..w.size[1] {
            let row = self.column_id(w.origin[1].wrapping_add(j)) * self.n;
            for i in 0..w.size[0] {
                let pair = row + self.column_id(w.origin[0].wrapping_add(i));
                for c in 0..k {
                    f(self.point(w, pair, i, j, k, c), c);
                }
            }
        }
        Ok(w.tiles().saturating_mul(k as u64))
    }

    #[inline]
    fn point(&self, w: &ArtWindow, pair: usize, i: u32, j: u32, k: u32, class: u32) -> [f32; 2] {
        let [x, y] = self.location(pair, k, class).unwrap_or([0, 0]);
        crate::ldbn::point_f32(&w.grid, i, j, [(x as u32) << 16, (y as u32) << 16])
    }

    /// As [`MultiClass::for_each`] into a buffer: sample s has class
    /// s mod k. Returns how many were written (it stops when `out` is full).
    ///
    /// ```
    /// # #[cfg(feature = "art-multiclass")] {
    /// use bluegrid::art::{ArtWindow, MULTICLASS};
    /// let w = ArtWindow::new([u32::MAX - 3, 9], [8, 8]).unwrap();
    /// let mut pts = [[0.0f32; 2]; 8 * 8 * 4];
    /// assert_eq!(MULTICLASS.fill(&w, 4, &mut pts), Ok(256));
    /// let mut class2 = [[0.0f32; 2]; 64];
    /// assert_eq!(MULTICLASS.fill_class(&w, 4, 2, &mut class2), Ok(64));
    /// assert_eq!(class2[5], pts[4 * 5 + 2]);
    /// # }
    /// ```
    pub fn fill(&self, w: &ArtWindow, k: u32, out: &mut [[f32; 2]]) -> Result<usize, ArtError> {
        self.check(k)?;
        let mut slots = out.iter_mut();
        let mut written = 0;
        for j in 0..w.size[1] {
            let row = self.column_id(w.origin[1].wrapping_add(j)) * self.n;
            for i in 0..w.size[0] {
                let pair = row + self.column_id(w.origin[0].wrapping_add(i));
                for c in 0..k {
                    let Some(slot) = slots.next() else { return Ok(written) };
                    *slot = self.point(w, pair, i, j, k, c);
                    written += 1;
                }
            }
        }
        Ok(written)
    }

    /// The samples of one class among `k`: one per tile, row by row (what
    /// [`MultiClass::fill`] writes at every k-th slot from `class`).
    pub fn fill_class(&self, w: &ArtWindow, k: u32, class: u32, out: &mut [[f32; 2]]) -> Result<usize, ArtError> {
        self.check(k)?;
        if class >= k {
            return Err(ArtError::ClassOutOfRange);
        }
        // k and class are checked: per point only the pair's slot remains.
        let (stride, first) = (multiclass_slot(self.max_classes + 1), multiclass_slot(k) + class as usize);
        Ok(crate::ldbn::fill_offsets(&w.grid, out, |x, y| {
            let at = 2 * ((self.column_id(y) * self.n + self.column_id(x)) * stride + first);
            match self.loc.get(at..at + 2) {
                Some(&[u, v]) => [(u as u32) << 16, (v as u32) << 16],
                _ => [0, 0],
            }
        }))
    }
}

/// A window of top-level tiles, `[x0, x0 + w) × [y0, y0 + h)`; indices wrap
/// modulo 2³².
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArtWindow {
    origin: [u32; 2],
    size: [u32; 2],
    /// The same window as LDBN strata: uniform sampling maps a tile's
    /// point into the window's [0, 1)² exactly as LDBN maps a stratum's.
    grid: crate::ldbn::Window,
}

impl ArtWindow {
    /// A window of `size` tiles at `origin`; indices wrap modulo 2³².
    ///
    /// ```
    /// use bluegrid::art::{ArtError, ArtWindow};
    /// assert_eq!(ArtWindow::new([0, 0], [16, 9]).unwrap().tiles(), 144);
    /// assert_eq!(ArtWindow::new([0, 0], [0, 9]), Err(ArtError::EmptyWindow));
    /// ```
    pub const fn new(origin: [u32; 2], size: [u32; 2]) -> Result<ArtWindow, ArtError> {
        if size[0] == 0 || size[1] == 0 || size[0] > 1 << 31 || size[1] > 1 << 31 {
            return Err(ArtError::EmptyWindow);
        }
        match crate::ldbn::Window::new(origin, size) {
            Ok(grid) => Ok(ArtWindow { origin, size, grid }),
            Err(_) => Err(ArtError::EmptyWindow),
        }
    }

    /// The window in GPU form (eight u32 words, the layout of LDBN's):
    /// `None` unless both sides are powers of two or both are below 2²⁴.
    ///
    /// ```
    /// use bluegrid::art::ArtWindow;
    /// assert!(ArtWindow::new([0, 0], [1920, 1080]).unwrap().gpu().is_some());
    /// assert!(ArtWindow::new([0, 0], [(1 << 24) + 1, 2]).unwrap().gpu().is_none());
    /// ```
    #[must_use]
    pub const fn gpu(&self) -> Option<crate::ldbn::gpu::GpuWindow> {
        self.grid.gpu()
    }

    /// The origin tile.
    #[must_use]
    pub const fn origin(&self) -> [u32; 2] {
        self.origin
    }

    /// Width and height in tiles.
    #[must_use]
    pub const fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Number of tiles.
    pub const fn tiles(&self) -> u64 {
        self.size[0] as u64 * self.size[1] as u64
    }
}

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
    f: F,
    bound: B,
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
    w: usize,
    h: usize,
    scale: f64,
    levels: &'a [f32],
    count: usize,
    /// Per mip level: offset into `levels` and width.
    level: [(usize, usize); 64],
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

// Unused when no table of this sampler is enabled.
#[allow(unused_macros)]
macro_rules! art_from_tables {
    ($t:ident) => {
        match Art::new(ArtTables {
            column_ids: &$t::COLUMN_IDS,
            torus_ids: &$t::TORUS_IDS,
            kids: &$t::KIDS,
            points: &$t::POINTS,
            order: &$t::ORDER,
            visit: &$t::VISIT,
        }) {
            Ok(a) => Ok(Art { min_distance: Some($t::MIN_DISTANCE), ..a }),
            Err(e) => Err(e),
        }
    };
}

// Unused when the post-optimised table is not enabled.
#[allow(unused_macros)]
macro_rules! postopt_from_tables {
    ($t:ident, $base:ident) => {
        PostOpt::new($base, &$t::LOCATIONS)
    };
}

// Unused when the multi-class table is not enabled.
#[allow(unused_macros)]
macro_rules! multiclass_from_tables {
    ($t:ident) => {
        MultiClass::new(&$t::COLUMN_IDS, $t::IDS as usize, $t::CLASSES as u32, &$t::LOCATIONS)
    };
}

include!(concat!(env!("OUT_DIR"), "/profiles_art.rs"));
