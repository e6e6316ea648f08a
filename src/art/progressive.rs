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
    /// the full octave at depth k. Walks the subdivision once, depth first,
    /// cell by cell: a cell at depth k writes its 15 samples of that depth
    /// (sample 16ᵏ·j + m is its rank-j child, m its place among the depth-k
    /// cells in step j's visit order), so each sample costs its child's
    /// point and no walk from the top.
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
        let ids = [self.column_id(tile[0]), self.column_id(tile[1])];
        let Some(first) = out.first_mut() else { return 0 };
        *first = self.point(ids[1] * self.n + ids[0]).map(crate::parts::to_f32);
        self.fill_cell(ids, [0, 0], 0, [0; 16], out);
        out.len()
    }

    /// The samples cell `ids` at `pos` and depth `depth` adds (its rank-j
    /// children, j = 1..15, at indices 16^depth·j + m[j], with m[j] the
    /// cell's place in step j's visit order), then its children's.
    fn fill_cell(&self, ids: [usize; 2], pos: [u32; 2], depth: u32, m: [u64; 16], out: &mut [[f32; 2]]) {
        let n = out.len() as u64;
        let step = 1u64 << (4 * depth);
        if depth >= MAX_DEPTH || step >= n {
            return;
        }
        let pair = ids[1] * self.n + ids[0];
        let order = self.t.order.get(pair).copied().unwrap_or(0);
        let shift = 30 - 2 * depth;
        let d = 2 * (depth + 1);
        for j in 1..16u64 {
            let idx = j * step + m[j as usize];
            let Some(slot) = out.get_mut(idx as usize) else { continue };
            let g = (order >> (4 * j)) as u32 & 15;
            let gid = self.child_ids(ids, g);
            let p = self.point(gid[1] * self.n + gid[0]);
            let gpos = [pos[0] | ((g % SUB) << shift), pos[1] | ((g / SUB) << shift)];
            *slot = [crate::parts::to_f32(gpos[0] | (p[0] >> d)), crate::parts::to_f32(gpos[1] | (p[1] >> d))];
        }
        if step << 4 >= n || depth + 1 >= MAX_DEPTH {
            return;
        }
        // The children's places: each one's rank in every step's visit
        // order of this cell, the digit of `depth`.
        let words: [u64; 16] = core::array::from_fn(|j| if j == 0 { 0 } else { self.visit_order(j as u32, pair) });
        for c in 0..16u32 {
            let mut mc = m;
            for j in 1..16 {
                mc[j] += (rank_of(words[j], c) as u64) << (4 * depth);
            }
            let kpos = [pos[0] | ((c % SUB) << shift), pos[1] | ((c / SUB) << shift)];
            self.fill_cell(self.child_ids(ids, c), kpos, depth + 1, mc, out);
        }
    }
}

/// The place of nibble `c` in `word`, a permutation of 0..16 packed as 16
/// nibbles: the lowest zero nibble of word ⊕ c·0x1111…, by the SWAR test
/// (exact for the lowest; a permutation holds c once).
#[inline(always)]
fn rank_of(word: u64, c: u32) -> u32 {
    const ONES: u64 = 0x1111_1111_1111_1111;
    let x = word ^ (ONES * (c as u64 & 15));
    let zero = x.wrapping_sub(ONES) & !x & (ONES << 3);
    (zero.trailing_zeros() / 4) & 15
}
