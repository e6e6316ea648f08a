//! Adaptive sampling to a density: the subdivision walk, and its cells.

use super::*;

impl<'a> Art<'a> {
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
    pub(super) fn top_tiles(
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
    pub(super) fn keep(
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
    pub(super) fn descend(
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

/// A tile of the subdivision: its top-level tile, its origin inside it
/// (2 bits per level), its depth and, per visit order, its index among
/// the cells of its depth (the lower digits of its children's samples).
pub(super) struct Cell {
    pub(super) tile: [u32; 2],
    pub(super) pos: [u32; 2],
    pub(super) depth: u32,
    pub(super) bases: [u64; MAX_VISIT],
}

/// Visit orders per pair at most (one per step j = 1..15).
pub(super) const MAX_VISIT: usize = 15;

/// Where a [`Cell`] lies in the window: its side in tiles, the window's
/// scale and the cell's corner in tiles.
pub(super) struct Frame {
    pub(super) size: f64,
    pub(super) scale: [f64; 2],
    pub(super) origin: [f64; 2],
}

impl Frame {
    /// In-cell position u ∈ [0, 1)² in the window's [0, 1)².
    pub(super) fn at(&self, u: [f64; 2]) -> [f64; 2] {
        [(self.origin[0] + u[0] * self.size) * self.scale[0], (self.origin[1] + u[1] * self.size) * self.scale[1]]
    }

    /// The cell's corners in the window's [0, 1)².
    pub(super) fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let [sx, sy] = self.scale;
        let o = self.origin;
        ([o[0] * sx, o[1] * sy], [(o[0] + self.size) * sx, (o[1] + self.size) * sy])
    }
}

impl Cell {
    pub(super) fn frame(&self, w: &ArtWindow) -> Frame {
        Frame {
            size: 1.0 / (1u64 << (2 * self.depth)) as f64,
            scale: [1.0 / w.size[0] as f64, 1.0 / w.size[1] as f64],
            origin: [self.tile[0] as f64 + fx(self.pos[0]), self.tile[1] as f64 + fx(self.pos[1])],
        }
    }

    /// Child cell `c = cy·4 + cx`, with indices `bases`.
    pub(super) fn child(&self, c: u32, bases: [u64; MAX_VISIT]) -> Cell {
        let shift = 30 - 2 * self.depth;
        Cell {
            tile: self.tile,
            pos: [self.pos[0] | ((c % SUB) << shift), self.pos[1] | ((c / SUB) << shift)],
            depth: self.depth + 1,
            bases,
        }
    }
}

pub(super) const ONE_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;

pub(super) fn fx(v: u32) -> f64 {
    v as f64 * (1.0 / 4_294_967_296.0)
}

pub(super) fn clean(v: f64) -> f64 {
    if v.is_nan() || v < 0.0 {
        0.0
    } else {
        v
    }
}
