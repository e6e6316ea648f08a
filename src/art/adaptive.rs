//! Adaptive sampling to a density: the subdivision walk, and its cells.

use super::*;

impl<'a> Art<'a> {
    /// Adaptive sampling (§5.7.2): samples of the window following
    /// `density`, given in expected samples per unit area of the window's
    /// [0, 1)² (so the expected count is its integral). The tiles act as an
    /// ordered-dither matrix with unbounded thresholds: the sample of
    /// progressive index i in its top tile is kept where i + θ < density ·
    /// (tile area), and a subtree is skipped when the density's bound over
    /// its cell cannot reach its first index. θ ∈ (0, 1) is the top tile's
    /// own threshold, a Bayer ordered dither over the absolute tile
    /// coordinates (every aligned 2^k × 2^k block of tiles holds each
    /// (r + ½)/4^k once), so fractional counts carry across tiles: a
    /// uniform c per tile gives about c·tiles samples, not
    /// round(c)·tiles, and the count follows the integral (within the
    /// bound `tests/art.rs` states). Values that are NaN or negative count
    /// as 0. Calls `f` with positions in [0, 1)² and returns how many it
    /// emitted.
    ///
    /// **Cost** follows the bounds, not the output or the window: blocks of
    /// top tiles whose density bound is 0 are skipped whole (halving the
    /// window, so a window with no density costs a few bound queries), and
    /// the walk visits about as many cells as `max_over` allows samples. [`ImageDensity`]'s mip-map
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
        self.top_tiles(w, density, |ids, cell, area, theta| {
            let dither = Dither { area, theta };
            self.keep(w, density, dither, ids[1] * self.n + ids[0], cell, 0, &mut emit);
            self.descend(w, density, dither, ids, cell, &mut emit)
        })?;
        Ok(emitted)
    }

    /// What both adaptive samplers share: a density whose bound asks for
    /// more than [`MAX_TILE_SAMPLES`] in a tile is refused before any work,
    /// then `visit(ids, root cell, tile area, θ)` runs for every top-level
    /// tile of the window whose density bound is not 0, row by row, with
    /// θ its [`tile_threshold`].
    pub(super) fn top_tiles(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        mut visit: impl FnMut([usize; 2], &Cell, f64, f64),
    ) -> Result<(), ArtError> {
        let area = 1.0 / (w.size[0] as f64 * w.size[1] as f64);
        let bound = clean(density.max_over([0.0, 0.0], [1.0, 1.0]));
        // `clean` has removed NaN; an infinite bound is refused here too.
        if bound * area > MAX_TILE_SAMPLES as f64 {
            return Err(ArtError::TooDense);
        }
        if bound > 0.0 {
            self.tile_blocks(w, density, area, [0, 0], w.size, &mut visit);
        }
        Ok(())
    }

    /// The tiles of block [lo, lo + size) whose density bound is not 0, in
    /// row-major order: a block is halved by rows while taller than one,
    /// then by columns, and a half with bound 0 is skipped whole.
    fn tile_blocks(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        area: f64,
        lo: [u32; 2],
        size: [u32; 2],
        visit: &mut impl FnMut([usize; 2], &Cell, f64, f64),
    ) {
        if size[1] > 1 || size[0] > 1 {
            let (a, b) = if size[1] > 1 {
                let top = size[1] / 2;
                (([lo[0], lo[1]], [size[0], top]), ([lo[0], lo[1] + top], [size[0], size[1] - top]))
            } else {
                let left = size[0] / 2;
                (([lo[0], lo[1]], [left, 1]), ([lo[0] + left, lo[1]], [size[0] - left, 1]))
            };
            for (lo, size) in [a, b] {
                let scale = [1.0 / w.size[0] as f64, 1.0 / w.size[1] as f64];
                let from = [lo[0] as f64 * scale[0], lo[1] as f64 * scale[1]];
                let to = [(lo[0] + size[0]) as f64 * scale[0], (lo[1] + size[1]) as f64 * scale[1]];
                if clean(density.max_over(from, to)) > 0.0 {
                    self.tile_blocks(w, density, area, lo, size, visit);
                }
            }
            return;
        }
        let [i, j] = lo;
        let [x, y] = [w.origin[0].wrapping_add(i), w.origin[1].wrapping_add(j)];
        let ids = [self.column_id(x), self.column_id(y)];
        visit(ids, &Cell { tile: [i, j], pos: [0, 0], depth: 0, bases: [0; MAX_VISIT] }, area, tile_threshold(x, y));
    }

    /// Emits the point of `pair` in `cell` if its progressive index passes
    /// the density's threshold there.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn keep(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        d: Dither,
        pair: usize,
        cell: &Cell,
        index: u64,
        f: &mut impl FnMut([f64; 2]),
    ) {
        let p = self.point(pair);
        let at = cell.frame(w).at([fx(p[0]), fx(p[1])]);
        if (index as f64 + d.theta) < clean(density.at(at)) * d.area {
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
        d: Dither,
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
        let bound = clean(density.max_over(lo, hi)) * d.area;
        // With no visit order the child orders serve as one.
        let levels = self.levels.clamp(1, MAX_VISIT);
        // Rank 0 shares this tile's point, already decided.
        for r in 1..16u32 {
            let index =
                cell.bases[(r as usize).min(levels).saturating_sub(1) % MAX_VISIT].saturating_add(r as u64 * step);
            if index as f64 + d.theta < bound {
                let c = self.ranked(pair, r);
                let kid = self.child_ids(ids, c);
                self.keep(w, density, d, kid[1] * self.n + kid[0], &cell.child(c, cell.bases), index, f);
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
            if first.saturating_add(16 * step) as f64 + d.theta < bound {
                self.descend(w, density, d, self.child_ids(ids, c), &cell.child(c, bases), f);
            }
        }
    }
}

/// A top tile's dither: its area in the window's unit square and its
/// threshold θ ([`tile_threshold`]).
#[derive(Clone, Copy)]
pub(super) struct Dither {
    pub(super) area: f64,
    pub(super) theta: f64,
}

/// The ordered-dither threshold of top tile (x, y), in (0, 1): the Bayer
/// matrix over absolute tile coordinates, (rev(interleave(x ⊕ y, y)) + ½)/2³²
/// on the low 16 bits of each. Every aligned 2^k × 2^k block (k ≤ 16)
/// holds each of its 4^k strata of (0, 1) once, so a count's fraction is
/// carried across neighbouring tiles; a function of the absolute tile, so
/// chunks agree.
pub(super) fn tile_threshold(x: u32, y: u32) -> f64 {
    let (a, b) = ((x ^ y) & 0xffff, y & 0xffff);
    let mut m = 0u32;
    for bit in 0..16 {
        m |= ((b >> bit) & 1) << (2 * bit) | ((a >> bit) & 1) << (2 * bit + 1);
    }
    (m.reverse_bits() as f64 + 0.5) / 4_294_967_296.0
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
