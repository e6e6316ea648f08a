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
//! const W: usize = words_for(64);
//! let g: GpuArt<W> = GpuArt::new(&LLOYDFPO).expect("64 IDs per axis");
//! assert_eq!(g.progressive([u32::MAX, 7], 4095), LLOYDFPO.progressive([u32::MAX, 7], 4095));
//! let w = ArtWindow::new([u32::MAX - 3, 77], [1920, 1080]).unwrap();
//! assert_eq!(g.uniform_point(&w.gpu().unwrap(), 5, 1079), LLOYDFPO.uniform_point(&w, 5, 1079));
//! # }
//! ```

use super::{Art, ArtTables, SUB};
use crate::ldbn::gpu::GpuWindow;

/// Words of the GPU form of a tile set with `ids` IDs per axis: 32 for the
/// column-ID bytes, `ids` for the child IDs (four bytes each), 2·ids² for
/// the points and 2·ids² for the child orders.
#[must_use]
pub const fn words_for(ids: usize) -> usize {
    32 + ids + 4 * ids * ids
}

/// An ART tile set in GPU form: `W` = [`words_for`]`(N)` words. Layout
/// (bytes low first): words 0..32 the 32×4 column-ID bytes; then N words,
/// the four child column IDs of each ID; then 2N² words, the point (x, y)
/// of each ID pair row·N + col as 0.32 fixed point; then 2N² words, the
/// child order of each pair as the (low, high) words of its u64.
#[derive(Clone, Copy, Debug)]
pub struct GpuArt<const W: usize> {
    words: [u32; W],
    n: u32,
}

impl<const W: usize> GpuArt<W> {
    /// The GPU form of `art`; `None` unless `W` is [`words_for`] its IDs
    /// per axis. A `const` item, so it costs nothing at run time.
    #[must_use]
    pub const fn new(art: &Art<'_>) -> Option<GpuArt<W>> {
        let n = art.n;
        if W != words_for(n) {
            return None;
        }
        let ArtTables { column_ids, kids, points, order, .. } = art.t;
        let mut words = [0u32; W];
        let mut k = 0;
        // `Art::new` checked every length: 128 column IDs, 4N kids, 2N²
        // points, N² orders.
        while k < 128 {
            words[k / 4] |= (column_ids[k] as u32) << (8 * (k % 4));
            k += 1;
        }
        k = 0;
        while k < 4 * n {
            words[32 + k / 4] |= (kids[k] as u32) << (8 * (k % 4));
            k += 1;
        }
        k = 0;
        while k < 2 * n * n {
            words[32 + n + k] = points[k];
            k += 1;
        }
        k = 0;
        while k < n * n {
            words[32 + n + 2 * n * n + 2 * k] = order[k] as u32;
            words[32 + n + 2 * n * n + 2 * k + 1] = (order[k] >> 32) as u32;
            k += 1;
        }
        Some(GpuArt { words, n: n as u32 })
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
        while i > 0 {
            let s = 4 * (i & 15);
            let c = (self.word(self.order_at() + 2 * (ids[1] * self.n + ids[0]) + (s >> 5)) >> (s & 31)) & 15;
            ids = [self.byte(32, 4 * ids[0] + c % SUB), self.byte(32, 4 * ids[1] + c / SUB)];
            pos[0] |= (c % SUB) << (30 - shift);
            pos[1] |= (c / SUB) << (30 - shift);
            shift += 2;
            i >>= 4;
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
