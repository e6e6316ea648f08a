//! Progressive sampling inside one tile (Algorithm 5.2 with the visit orders).

use super::*;

impl<'a> Art<'a> {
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
    pub(super) fn fill_step(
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
        // One visit word for the 16 children (read once, not per child).
        let order = self.visit_order(j, pair);
        for v in 0..16u64 {
            let idx = base + v * step;
            if idx >= n {
                break;
            }
            let (kid, kpos) = kid_at((order >> (4 * v)) as u32 & 15);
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
}
