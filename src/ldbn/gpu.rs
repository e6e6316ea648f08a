//! LDBN in the form a GPU takes: u32 and f32 arithmetic only (no u64, no
//! f64, no division), the table as a fixed-size array of words, and no
//! slice that could panic. This is what a rust-gpu shader calls, and what
//! the WGSL module of `table-gen wgsl` mirrors line by line; both give the
//! bits of [`Ldbn::point_f32`] on every window that has a GPU form
//! ([`Window::gpu`]).
//!
//! ```
//! # #[cfg(feature = "ldbn-balanced")] {
//! use bluegrid::ldbn::gpu::GpuTable;
//! use bluegrid::ldbn::{Window, BALANCED};
//! const TABLE: GpuTable<4096> = match GpuTable::new(&BALANCED) {
//!     Some(t) => t,
//!     None => panic!("BALANCED has t = 128: 4,096 words"),
//! };
//! let w = Window::new([7, u32::MAX - 3], [1920, 1080]).unwrap();
//! let g = w.gpu().unwrap();
//! assert_eq!(TABLE.point_f32(&g, 100, 200), BALANCED.point_f32(&w, 100, 200));
//! # }
//! ```

use super::{Entries, Ldbn, LdbnHashed, Window};
use crate::grid::map::{from24, npot24};
use core::num::NonZeroU32;

/// The `log2` word of an axis whose side is not a power of two.
pub const NOT_POW2: u32 = 32;

/// A window in GPU form: eight u32 words ([`GpuWindow::words`], also its
/// `repr(C)` layout).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub struct GpuWindow {
    pub(crate) origin: [u32; 2],
    pub(crate) size: [NonZeroU32; 2],
    log2: [u32; 2],
    inv: [u32; 2],
}

impl Window {
    /// This window in GPU form, where it has one: no Cranley–Patterson
    /// shift, and both sides at most 2²⁴ strata ([`Window::resolves_f32`]:
    /// the windows whose [`Ldbn::point_f32`] needs no 64-bit arithmetic).
    /// `None` otherwise.
    ///
    /// ```
    /// use bluegrid::ldbn::Window;
    /// assert!(Window::new([0, 0], [1920, 1080]).unwrap().gpu().is_some());
    /// assert!(Window::new([0, 0], [1 << 24, 1 << 24]).unwrap().gpu().is_some());
    /// assert!(Window::new([0, 0], [1 << 30, 1 << 30]).unwrap().gpu().is_none());
    /// assert!(Window::new([0, 0], [(1 << 24) + 1, 4]).unwrap().gpu().is_none());
    /// assert!(Window::square([0, 0], 64).unwrap().with_shift(3).gpu().is_none());
    /// ```
    #[must_use]
    pub const fn gpu(&self) -> Option<GpuWindow> {
        if self.shift[0] != 0 || self.shift[1] != 0 || !self.resolves_f32() {
            return None;
        }
        Some(GpuWindow {
            origin: self.origin,
            size: [self.span[0].n, self.span[1].n],
            log2: [log2_word(self.span[0].log2), log2_word(self.span[1].log2)],
            inv: [self.span[0].inv, self.span[1].inv],
        })
    }
}

const fn log2_word(k: Option<u32>) -> u32 {
    match k {
        Some(k) => k,
        None => NOT_POW2,
    }
}

impl GpuWindow {
    /// The window as a shader reads it: origin x, y; size x, y; log₂ of
    /// each side ([`NOT_POW2`] where it is not a power of two); the bits of
    /// fl₃₂(1/side) of each axis.
    #[must_use]
    pub const fn words(&self) -> [u32; 8] {
        [
            self.origin[0],
            self.origin[1],
            self.size[0].get(),
            self.size[1].get(),
            self.log2[0],
            self.log2[1],
            self.inv[0],
            self.inv[1],
        ]
    }
}

/// A baked LDBN table in GPU form: its t² bytes (the bit-reversed entry
/// nibbles, L_X high) packed little-endian into `W` = t²/4 words, with
/// log₂ t and log₂ m.
#[derive(Clone, Copy, Debug)]
pub struct GpuTable<const W: usize> {
    words: [u32; W],
    t_log2: u32,
    m_log2: u32,
}

impl<const W: usize> GpuTable<W> {
    /// The GPU form of `ldbn`: `None` unless it is a baked table
    /// (reversed nibbles) of t²/4 = `W` words. A `const` item, so it costs
    /// nothing at run time.
    #[must_use]
    pub const fn new(ldbn: &Ldbn<'_>) -> Option<GpuTable<W>> {
        let Entries::Reversed(e) = ldbn.entries else { return None };
        if W == 0 || e.len() != 4 * W {
            return None;
        }
        let mut words = [0u32; W];
        let mut k = 0;
        while k < W {
            words[k] = u32::from_le_bytes([e[4 * k], e[4 * k + 1], e[4 * k + 2], e[4 * k + 3]]);
            k += 1;
        }
        Some(GpuTable { words, t_log2: ldbn.t_log2, m_log2: ldbn.m_log2 })
    }

    /// The table words, for a storage buffer.
    #[must_use]
    pub const fn words(&self) -> &[u32; W] {
        &self.words
    }

    /// log₂ t and log₂ m.
    #[must_use]
    pub const fn params(&self) -> [u32; 2] {
        [self.t_log2, self.m_log2]
    }

    /// [`Ldbn::offsets`] of stratum (x, y): one word, one byte of it, and a
    /// 32-bit bit reversal per axis (WGSL's `reverseBits`).
    #[inline]
    #[must_use]
    pub const fn offsets(&self, x: u32, y: u32) -> [u32; 2] {
        let t_mask = (1u32 << self.t_log2) - 1;
        let b = ((y & t_mask) << self.t_log2) | (x & t_mask);
        // W > 0 (`new`), and a power of two, so the index is in range and
        // the compiler knows it.
        let word = self.words[(b >> 2) as usize % W];
        let byte = (word >> ((b & 3) * 8)) & 255;
        let high = !((1u32 << self.m_log2) - 1);
        [(y & high).reverse_bits() | (byte >> 4) << 28, (x & high).reverse_bits() | (byte & 15) << 28]
    }

    /// Point (i, j) of `w` in `[0, 1)²`, bit for bit [`Ldbn::point_f32`]
    /// (indices wrap as they do there).
    #[inline]
    #[must_use]
    pub const fn point_f32(&self, w: &GpuWindow, i: u32, j: u32) -> [f32; 2] {
        let (i, j) = (i % w.size[0].get(), j % w.size[1].get());
        let o = self.offsets(w.origin[0].wrapping_add(i), w.origin[1].wrapping_add(j));
        w.map(i, j, o)
    }
}

impl LdbnHashed {
    /// [`LdbnHashed::point_f32`] on the GPU form of its window, bit for
    /// bit: the hashed offsets are u32 arithmetic already (a 32-bit hash,
    /// an odd-multiplier bijection, two bit reversals), and the map is
    /// [`GpuTable::point_f32`]'s. No table at all: what a shader with no
    /// storage buffer to spare calls.
    ///
    /// ```
    /// use bluegrid::ldbn::{LdbnHashed, Window};
    /// let h = LdbnHashed::new(16, 7).unwrap();
    /// let w = Window::new([u32::MAX - 2, 5], [1920, 1080]).unwrap();
    /// assert_eq!(h.gpu_point_f32(&w.gpu().unwrap(), 3, 1079), h.point_f32(&w, 3, 1079));
    /// ```
    #[inline]
    #[must_use]
    pub const fn gpu_point_f32(&self, w: &GpuWindow, i: u32, j: u32) -> [f32; 2] {
        let (i, j) = (i % w.size[0].get(), j % w.size[1].get());
        w.map(i, j, self.offsets(w.origin[0].wrapping_add(i), w.origin[1].wrapping_add(j)))
    }
}

impl GpuWindow {
    /// Column i, row j (inside the window) at offsets `o`: what
    /// `ldbn::point_f32` gives, in u32 and f32 only. ART's uniform
    /// sampling maps its tiles with it too.
    #[inline]
    pub(crate) const fn map(&self, i: u32, j: u32, o: [u32; 2]) -> [f32; 2] {
        [
            axis_f32(i, o[0], self.log2[0], self.size[0].get(), self.inv[0]),
            axis_f32(j, o[1], self.log2[1], self.size[1].get(), self.inv[1]),
        ]
    }
}

/// Column d at offset o on one axis, `ldbn::point_f32`'s bits in u32 and
/// f32 only. A side 2^k (k ≤ 24): the exact point truncated to a multiple
/// of 2⁻²⁴, the 24-bit integer (d·2^(24−k) + ⌊o/2^(8+k)⌋) scaled (both
/// exact); another side: `grid::map::npot24`, the exact point raised to
/// its stratum's edge.
#[inline]
const fn axis_f32(d: u32, o: u32, log2: u32, n: u32, inv: u32) -> f32 {
    if log2 < 24 {
        from24((d << (24 - log2)) | (o >> (8 + log2)))
    } else if log2 < NOT_POW2 {
        // A GPU window's power-of-two side is at most 2²⁴.
        from24(d)
    } else {
        from24(npot24(d, o >> 8, n, f32::from_bits(inv)))
    }
}
