//! ART in the form a GPU takes: the tile set's tables packed into one
//! fixed-size array of u32 words, u32 arithmetic throughout (the u64 child
//! orders read as two words) and f32 only at the end, no slice that could
//! panic. Progressive sampling gives the bits of [`Art::progressive`] for
//! every tile and index; uniform sampling those of [`Art::uniform_point`]
//! on every window with a GPU form ([`super::ArtWindow::gpu`]). This is what a
//! rust-gpu shader calls, and what `table-gen wgsl art-progressive` mirrors.
//!
//! ```
//! # #[cfg(feature = "art-lloydfpo")] {
//! use bluegrid::art::gpu::{words_for, GpuArt};
//! use bluegrid::art::{ArtWindow, LLOYDFPO};
//! // A static, borrowed: with its visit orders the GPU form is 557 KB.
//! static G: Option<GpuArt<{ words_for(&LLOYDFPO) }>> = GpuArt::new(&LLOYDFPO);
//! let g = G.as_ref().expect("a tile set with a GPU form");
//! assert_eq!(g.progressive([u32::MAX, 7], 4095), LLOYDFPO.progressive([u32::MAX, 7], 4095));
//! let w = ArtWindow::new([u32::MAX - 3, 77], [1920, 1080]).unwrap();
//! assert_eq!(g.uniform_point(&w.gpu().unwrap(), 5, 1079), LLOYDFPO.uniform_point(&w, 5, 1079));
//! # }
//! ```

use super::{Art, ArtTables, SUB};
use crate::ldbn::gpu::GpuWindow;

/// Words of the GPU form of `art`, with N IDs per axis and L visit orders:
/// 32 for the column-ID bytes, N for the child IDs (four bytes each), 2·N²
/// for the points, 2·N² for the child orders and 2·L·N² for the visit
/// orders.
#[must_use]
pub const fn words_for(art: &Art<'_>) -> usize {
    32 + art.n + (4 + 2 * art.levels) * art.n * art.n
}

/// Byte i of `t`, 0 beyond it.
const fn byte(t: &[u8], i: usize) -> u32 {
    if i < t.len() {
        t[i] as u32
    } else {
        0
    }
}

/// Bytes 4w..4w+4 of `t` as a little-endian word.
const fn bytes(t: &[u8], w: usize) -> u32 {
    byte(t, 4 * w) | byte(t, 4 * w + 1) << 8 | byte(t, 4 * w + 2) << 16 | byte(t, 4 * w + 3) << 24
}

/// Word i of `t` read as (low, high) u32 pairs, 0 beyond it.
const fn half(t: &[u64], i: usize) -> u32 {
    if i / 2 < t.len() {
        (t[i / 2] >> (32 * (i % 2))) as u32
    } else {
        0
    }
}

/// Word `k` of the GPU form of `art` (0 beyond [`words_for`]): the
/// layout [`GpuArt`] documents, for hosts that pack a table loaded at run
/// time into a buffer of their own.
#[must_use]
pub const fn word(art: &Art<'_>, k: usize) -> u32 {
    let ArtTables { column_ids, kids, points, order, visit, .. } = art.t;
    let n = art.n;
    // `Art::new` checked every length: 128 column IDs, 4N kids, 2N² points,
    // N² child and L·N² visit orders; the helpers keep out a panic path.
    let (kids_at, points_at) = (32, 32 + n);
    let (order_at, visit_at) = (points_at + 2 * n * n, points_at + 4 * n * n);
    if k < kids_at {
        bytes(column_ids, k)
    } else if k < points_at {
        bytes(kids, k - kids_at)
    } else if k < order_at {
        if k - points_at < points.len() {
            points[k - points_at]
        } else {
            0
        }
    } else if k < visit_at {
        half(order, k - order_at)
    } else {
        half(visit, k - visit_at)
    }
}

/// An ART tile set in GPU form: `W` = [`words_for`]`(N)` words. Layout
/// (bytes low first): words 0..32 the 32×4 column-ID bytes; then N words,
/// the four child column IDs of each ID; then 2N² words, the point (x, y)
/// of each ID pair row·N + col as 0.32 fixed point; then 2N² words, the
/// child order of each pair as the (low, high) words of its u64; then
/// 2LN² words, visit order ℓ of pair p at 2(ℓN² + p), the same way.
#[derive(Clone, Copy, Debug)]
pub struct GpuArt<const W: usize> {
    words: [u32; W],
    n: u32,
    levels: u32,
}

impl<const W: usize> GpuArt<W> {
    /// The GPU form of `art`; `None` unless `W` is [`words_for`] its IDs
    /// per axis. A `const` item, so it costs nothing at run time.
    #[must_use]
    pub const fn new(art: &Art<'_>) -> Option<GpuArt<W>> {
        if W != words_for(art) {
            return None;
        }
        let mut words = [0u32; W];
        let mut k = 0;
        while k < W {
            words[k] = word(art, k);
            k += 1;
        }
        Some(GpuArt { words, n: art.n as u32, levels: art.levels as u32 })
    }

    /// The words, for a storage buffer.
    #[must_use]
    pub const fn words(&self) -> &[u32; W] {
        &self.words
    }

    /// IDs per axis, N.
    #[must_use]
    pub const fn ids_per_axis(&self) -> u32 {
        self.n
    }

    #[inline]
    const fn word(&self, k: u32) -> u32 {
        crate::parts::gpu_word(&self.words, k)
    }

    #[inline]
    const fn byte(&self, base: u32, k: u32) -> u32 {
        (self.word(base + (k >> 2)) >> ((k & 3) * 8)) & 255
    }

    /// [`Art::column_id`]: two Thue–Morse parities and a lookup.
    #[inline]
    #[must_use]
    pub const fn column_id(&self, x: u32) -> u32 {
        let q = x >> 5;
        let p = 2 * ((q.wrapping_sub(1) & (u32::MAX >> 5)).count_ones() & 1) + (q.count_ones() & 1);
        let id = self.byte(0, 4 * (x & 31) + p);
        if id < self.n {
            id
        } else {
            0
        }
    }

    const fn points_at(&self) -> u32 {
        32 + self.n
    }

    const fn order_at(&self) -> u32 {
        32 + self.n + 2 * self.n * self.n
    }

    /// The point of ID pair `pair` in its tile, 0.32 fixed point.
    #[inline]
    const fn point(&self, pair: u32) -> [u32; 2] {
        [self.word(self.points_at() + 2 * pair), self.word(self.points_at() + 2 * pair + 1)]
    }

    /// [`Art::progressive_fixed`].
    #[inline]
    #[must_use]
    pub const fn progressive_fixed(&self, tile: [u32; 2], index: u32) -> [u32; 2] {
        let mut ids = [self.column_id(tile[0]), self.column_id(tile[1])];
        let (mut i, mut shift) = (index, 0u32);
        let mut pos = [0u32; 2];
        // The top digit j picks visit order min(j, L) − 1 for the others:
        // its words follow the child orders' at 2N²·min(j, L) (with L = 0,
        // the child orders themselves).
        let j = index >> ((31 - (index | 1).leading_zeros()) & !3);
        let l = if j < self.levels { j } else { self.levels };
        let visit = self.order_at() + 2 * self.n * self.n * l;
        while i > 0 {
            let s = 4 * (i & 15);
            i >>= 4;
            // Lower digits walk visit ranks, the top digit child ranks.
            let table = if i == 0 { self.order_at() } else { visit };
            let c = (self.word(table + 2 * (ids[1] * self.n + ids[0]) + (s >> 5)) >> (s & 31)) & 15;
            ids = [self.byte(32, 4 * ids[0] + c % SUB), self.byte(32, 4 * ids[1] + c / SUB)];
            pos[0] |= (c % SUB) << (30 - shift);
            pos[1] |= (c / SUB) << (30 - shift);
            shift += 2;
        }
        // At most eight levels for a u32 index: shift ≤ 16.
        let p = self.point(ids[1] * self.n + ids[0]);
        [pos[0] | p[0] >> shift, pos[1] | p[1] >> shift]
    }

    /// [`Art::progressive`]: the top 24 bits of the fixed point, exactly.
    #[inline]
    #[must_use]
    pub const fn progressive(&self, tile: [u32; 2], index: u32) -> [f32; 2] {
        let p = self.progressive_fixed(tile, index);
        [crate::parts::to_f32(p[0]), crate::parts::to_f32(p[1])]
    }

    /// [`Art::uniform_point`] on the GPU form of its window: tile (i, j),
    /// indices wrapping at the window's sides.
    #[inline]
    #[must_use]
    pub const fn uniform_point(&self, w: &GpuWindow, i: u32, j: u32) -> [f32; 2] {
        let (i, j) = (i % w.size[0].get(), j % w.size[1].get());
        let x = self.column_id(w.origin[0].wrapping_add(i));
        let y = self.column_id(w.origin[1].wrapping_add(j));
        w.map(i, j, self.point(y * self.n + x))
    }
}
