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
        // Sample indices stop at 16^MAX_DEPTH = 2³², so they fit in u32.
        let n = (out.len() as u64).min(1 << (4 * MAX_DEPTH)) as usize;
        let out = &mut out[..n];
        let base: [u32; 16] = core::array::from_fn(|j| j as u32);
        self.fill_cell(ids, [0, 0], 0, &base, out);
        out.len()
    }

    /// The samples cell `ids` at `pos` and depth `depth` adds, then its
    /// children's: its rank-j child (j = 1..15) is sample `base[j]`, which
    /// is 16^depth·j plus the cell's place among the depth's cells in step
    /// j's visit order.
    fn fill_cell(&self, ids: [usize; 2], pos: [u32; 2], depth: u32, base: &[u32; 16], out: &mut [[f32; 2]]) {
        let n = out.len() as u64;
        let step = 1u64 << (4 * depth);
        if depth >= MAX_DEPTH || step >= n {
            return;
        }
        let cell = self.cell(ids, pos, depth);
        self.write_children(&cell, |j| base[j], out);
        if step << 4 >= n || depth + 1 >= MAX_DEPTH {
            return;
        }
        // A child's bases: 16^(depth+1)·j, plus the cell's place scaled
        // up a digit, plus the child's rank in step j's visit order (each
        // order inverted once, not searched per child).
        let pair = ids[1] * self.n + ids[0];
        let up: [u32; 16] = core::array::from_fn(|j| (base[j] as u64 + 15 * j as u64 * step) as u32);
        // rank[c][j]: child c's rank in step j's order, a child's 16
        // contiguous.
        let mut rank = [[0u8; 16]; 16];
        #[allow(clippy::needless_range_loop)] // j picks the order and the column it fills
        for j in 1..16 {
            let w = self.visit_order(j as u32, pair);
            for v in 0..16u8 {
                rank[(w >> (4 * v)) as usize & 15][j] = v;
            }
        }
        let s = 4 * depth;
        // Children whose own children lie past the buffer are written here,
        // not by a call each.
        let last = step << 8 >= n || depth + 2 >= MAX_DEPTH;
        for (c, r) in rank.iter().enumerate() {
            let child = |j: usize| up[j].wrapping_add((r[j] as u32) << s);
            let (gx, gy) = (c & 3, c >> 2);
            let (kids, kpos) = ([cell.kc[gx], cell.kr[gy]], [cell.px[gx], cell.py[gy]]);
            if last {
                let k = self.cell(kids, kpos, depth + 1);
                self.write_children(&k, child, out);
            } else {
                self.fill_cell(kids, kpos, depth + 1, &core::array::from_fn(child), out);
            }
        }
    }

    /// A cell's child columns and rows, and their origins, found once per
    /// cell rather than once per sample.
    #[inline(always)]
    fn cell(&self, ids: [usize; 2], pos: [u32; 2], depth: u32) -> Cell {
        // An ID's four child IDs in one read.
        let kids = |id: usize| match self.t.kids.get(4 * id..4 * id + 4) {
            Some(&[a, b, c, d]) => [a as usize, b as usize, c as usize, d as usize],
            _ => [0; 4],
        };
        let kr = kids(ids[1]);
        let shift = 30 - 2 * depth;
        Cell {
            order: self.t.order.get(ids[1] * self.n + ids[0]).copied().unwrap_or(0),
            kc: kids(ids[0]),
            kr,
            rows: core::array::from_fn(|c| kr[c] * self.n),
            px: core::array::from_fn(|c| pos[0] | ((c as u32) << shift)),
            py: core::array::from_fn(|c| pos[1] | ((c as u32) << shift)),
            d: 2 * (depth + 1) + 8,
        }
    }

    /// Writes a cell's rank-j children's points (j = 1..15) at `base(j)`.
    #[inline(always)]
    fn write_children(&self, cell: &Cell, base: impl Fn(usize) -> u32, out: &mut [[f32; 2]]) {
        let mut o = cell.order;
        for j in 1..16 {
            let idx = base(j);
            o >>= 4;
            let (gx, gy) = (o as usize & 3, (o as usize >> 2) & 3);
            let Some(slot) = out.get_mut(idx as usize) else { continue };
            let p = self.point(cell.rows[gy] + cell.kc[gx]);
            // An origin's low 8 bits are zero (depth < 12), so the f32 of
            // origin | p >> d is the origin's 24 bits | p >> (d + 8).
            *slot = [
                ((cell.px[gx] >> 8) | (p[0] >> cell.d)) as f32 * F32_UNIT,
                ((cell.py[gy] >> 8) | (p[1] >> cell.d)) as f32 * F32_UNIT,
            ];
        }
    }
}

/// 2⁻²⁴: a 24-bit fixed point as f32 ([`crate::parts::to_f32`]'s scale).
const F32_UNIT: f32 = 1.0 / 16_777_216.0;

/// One cell of the progressive walk: its child order, its children's
/// column and row IDs (and row IDs times N), their origins, and the shift
/// that places a child's point inside it at 24 bits.
struct Cell {
    order: u64,
    kc: [usize; 4],
    kr: [usize; 4],
    rows: [usize; 4],
    px: [u32; 4],
    py: [u32; 4],
    d: u32,
}
