//! AA Patterns in the form a GPU takes: the 64-bit fixed-point indices in
//! two u32 words (a 32×32-bit product from 16-bit limbs, as WGSL has no
//! u64 and no high multiply), the ID buckets and displacements packed into
//! one fixed-size array of words, f32 only at the end, no slice that could
//! panic. It keeps AA's exactness: [`GpuAa::sample`] is [`Aa::sample`] for
//! every `i64` grid point, and [`GpuAa::window_point`] the point
//! [`Aa::fill_unit_f32`] writes, bit for bit, on every window with a GPU
//! form ([`AaWindow::gpu`]: sides up to [`GPU_MAX_SIDE`]). This is what a
//! rust-gpu shader calls, and what `table-gen wgsl aa-PROFILE` mirrors.
//!
//! A GPU takes the pattern by grid point, not by scan: invocation (gx, gy)
//! of a window's scan grid ([`GpuAaWindow::scan_size`]) asks whether its
//! grid point holds a sample of the window. The scan grid runs row by row
//! in the order [`Aa::for_each`] emits, so compacting the hits in slot
//! order gives the CPU's list.
//!
//! ```
//! # #[cfg(feature = "aa-fpo")] {
//! use bluegrid::aa::gpu::{words_for, GpuAa};
//! use bluegrid::aa::{AaWindow, FPO};
//! const W: usize = words_for(&FPO);
//! let g: GpuAa<W> = GpuAa::new(&FPO).expect("W is the words of FPO");
//! // Random access at the i64 limits, in (low, high) words.
//! let (x, y) = (i64::MAX - 5, i64::MIN + 3);
//! let words = |v: i64| [v as u32, (v >> 32) as u32];
//! assert_eq!(g.sample(words(x), words(y)), FPO.sample(x, y).map(|p| [p.offset[0] as i32, p.offset[1] as i32]));
//! // A window, grid point by grid point, gives the CPU's fill in order.
//! let w = AaWindow::new([-(1 << 40), 1 << 50], [64, 48]).unwrap();
//! let gw = w.gpu().unwrap();
//! let [sx, sy] = gw.scan_size();
//! let gpu: Vec<[f32; 2]> = (0..sy).flat_map(|gy| (0..sx).filter_map(move |gx| g.window_point(&gw, gx, gy))).collect();
//! let mut cpu = vec![[0.0f32; 2]; FPO.count(&w)];
//! FPO.fill_unit_f32(&w, &mut cpu);
//! assert_eq!(gpu, cpu);
//! # }
//! ```

use super::{unit_scale_f32, Aa, AaWindow, FRAC_BITS, MAX_MARGIN};

mod arith;
mod window;

pub use arith::params;
use arith::*;
pub use window::{GpuAaRow, GpuAaWindow};

/// Largest window side with a GPU form, in grid steps: positions relative
/// to the window, in 2⁻¹² steps, then fit an i32 with the margin to spare.
pub const GPU_MAX_SIDE: u64 = 1 << 18;

/// The scan grid reaches this many grid steps beyond each side of a
/// window ([`MAX_MARGIN`]: no displacement is longer), whatever the
/// pattern, so a window's GPU form does not depend on the table.
pub(super) const REACH: u32 = MAX_MARGIN as u32;

/// Words of the GPU form of `aa`: three per ID bucket (the bucket's base
/// ID, then its threshold's low and high words) and one per ID pair (the
/// displacement, x in the low half and y in the high half, as i16).
#[must_use]
pub const fn words_for(aa: &Aa<'_>) -> usize {
    3 * aa.tables.bucket_base.len() + aa.ids as usize * aa.ids as usize
}

/// Word `k` of the GPU form of `aa` (0 beyond [`words_for`]): the layout
/// [`GpuAa::words`] documents, for hosts that pack a table loaded at run
/// time into a buffer of their own.
#[must_use]
pub const fn word(aa: &Aa<'_>, k: usize) -> u32 {
    // `Aa::new` checked the lengths: as many thresholds as bases, 2·N²
    // displacements; the tests below only keep out a panic path.
    let t = &aa.tables;
    let nb = t.bucket_base.len();
    let b = k / 3;
    if k < 3 * nb && b < t.bucket_thr.len() {
        return match k % 3 {
            0 => t.bucket_base[b] as u32,
            1 => t.bucket_thr[b] as u32,
            _ => (t.bucket_thr[b] >> 32) as u32,
        };
    }
    let d = 2 * (k - 3 * nb);
    if k < 3 * nb || d + 1 >= t.displacements.len() {
        return 0;
    }
    (t.displacements[d] as u16 as u32) | ((t.displacements[d + 1] as u16 as u32) << 16)
}

/// An AA Pattern in GPU form: `W` = [`words_for`] its table words.
#[derive(Clone, Copy, Debug)]
pub struct GpuAa<const W: usize> {
    pub(super) words: [u32; W],
    pub(super) params: GpuAaParams,
}

/// The scalars of a [`GpuAa`], as the WGSL module writes them as
/// constants.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GpuAaParams {
    /// α/2 as 0.64 fixed point, (low, high) words.
    pub alpha_half: [u32; 2],
    /// The set range t, (low, high) words.
    pub set_range: [u32; 2],
    /// An index's bucket is its high word shifted right by this.
    pub bucket_shift: u32,
    /// IDs per axis, N.
    pub ids: u32,
    /// Where the displacements start: 3 × the bucket count.
    pub displacements_at: u32,
    /// The three index advances between consecutive set points of a row,
    /// ascending in strides: (advance low, advance high, strides of 2
    /// grid steps).
    pub steps: [[u32; 3]; 3],
}

impl<const W: usize> GpuAa<W> {
    /// The GPU form of `aa`; `None` unless `W` is [`words_for`]`(aa)`. A
    /// `const` item, so it costs nothing at run time.
    #[must_use]
    pub const fn new(aa: &Aa<'_>) -> Option<GpuAa<W>> {
        if W != words_for(aa) {
            return None;
        }
        let mut words = [0u32; W];
        let mut k = 0;
        while k < W {
            words[k] = word(aa, k);
            k += 1;
        }
        Some(GpuAa { words, params: params(aa) })
    }

    /// The words, for a storage buffer: buckets first (base ID, threshold
    /// low, threshold high), then the N² displacements of ID pair
    /// row·N + col (x in bits 15…0, y in bits 31…16, two's complement, in
    /// 2⁻¹² grid steps).
    #[must_use]
    pub const fn words(&self) -> &[u32; W] {
        &self.words
    }

    /// The pattern's scalars.
    #[must_use]
    pub const fn params(&self) -> GpuAaParams {
        self.params
    }

    #[inline]
    pub(super) const fn word(&self, k: u32) -> u32 {
        crate::parts::gpu_word(&self.words, k)
    }

    /// [`Aa::indices`] of grid point (x, y), each coordinate the (low,
    /// high) words of its `i64`: (dX, dY) as (low, high) words, exact.
    #[inline]
    #[must_use]
    pub const fn indices(&self, x: [u32; 2], y: [u32; 2]) -> [[u32; 2]; 2] {
        let a = self.params.alpha_half;
        let [xl, xh] = mul64(a, x);
        let [yl, yh] = mul64(a, y);
        // + 2⁶³·y and + 2⁶³·x: the parity flips the top bit.
        [[xl, xh ^ (y[0] << 31)], [yl, yh ^ (x[0] << 31)]]
    }

    /// [`Aa::id_of_index`] of an index in [0, t).
    #[inline]
    #[must_use]
    pub const fn id_of_index(&self, d: [u32; 2]) -> u32 {
        let b = 3 * (d[1] >> self.params.bucket_shift);
        let base = self.word(b);
        let thr = [self.word(b + 1), self.word(b + 2)];
        base + !less(d, thr) as u32
    }

    /// [`Aa::sample`]: the displacement of grid point (x, y) in 2⁻¹² grid
    /// steps, if it is set (coordinates as in [`GpuAa::indices`]).
    #[inline]
    #[must_use]
    pub const fn sample(&self, x: [u32; 2], y: [u32; 2]) -> Option<[i32; 2]> {
        let [dx, dy] = self.indices(x, y);
        let t = self.params.set_range;
        if !(less(dx, t) && less(dy, t)) {
            return None;
        }
        let pair = self.id_of_index(dy) * self.params.ids + self.id_of_index(dx);
        let w = self.word(self.params.displacements_at + pair);
        Some([((w << 16) as i32) >> 16, (w as i32) >> 16])
    }

    /// The sample of scan grid point (gx, gy) of `w`, if it belongs to the
    /// window: its position relative to the window origin in 2⁻¹² grid
    /// steps, [`super::AaPoint::rel`] of [`Aa::for_each`].
    #[inline]
    #[must_use]
    pub const fn window_rel(&self, w: &GpuAaWindow, gx: u32, gy: u32) -> Option<[i32; 2]> {
        let [sx, sy] = w.scan_size();
        if gx >= sx || gy >= sy {
            return None;
        }
        match self.sample(add(w.scan_origin[0], gx), add(w.scan_origin[1], gy)) {
            Some(off) => window_rel(w, gx, gy, off),
            None => None,
        }
    }

    /// The first set grid point of scan row `gy` of `w` (the row walk:
    /// a row's set points one after another, as [`Aa::for_each`] visits
    /// them, with no test of the unset ones). Only one parity of x can be
    /// set in a row, and the next set point is one of three known
    /// advances away (the three-gap theorem).
    ///
    /// ```
    /// # #[cfg(feature = "aa-fpo")] {
    /// use bluegrid::aa::gpu::{words_for, GpuAa};
    /// use bluegrid::aa::{AaWindow, FPO};
    /// let g = GpuAa::<{ words_for(&FPO) }>::new(&FPO).unwrap();
    /// let w = AaWindow::new([1 << 45, -77], [300, 200]).unwrap();
    /// let gw = w.gpu().unwrap();
    /// let mut walked = Vec::new();
    /// for gy in 0..gw.scan_size()[1] {
    ///     let mut r = g.row_start(&gw, gy);
    ///     while r.live() {
    ///         if let Some(rel) = g.row_hit(&gw, &r) {
    ///             walked.push([rel[0] as i64, rel[1] as i64]);
    ///         }
    ///         r = g.row_next(&gw, r);
    ///     }
    /// }
    /// let mut cpu = Vec::new();
    /// FPO.for_each(&w, |p| cpu.push(p.rel));
    /// assert_eq!(walked, cpu);
    /// # }
    /// ```
    #[must_use]
    pub const fn row_start(&self, w: &GpuAaWindow, gy: u32) -> GpuAaRow {
        self.row_start_at(w, gy, 0)
    }

    /// The first set grid point of scan row `gy` at scan column `gx0` or
    /// after: a walk over a segment of a row, for more invocations than
    /// rows (walks from consecutive segments, each stopped where the next
    /// begins, visit the row's set points once each, in order).
    #[must_use]
    pub const fn row_start_at(&self, w: &GpuAaWindow, gy: u32, gx0: u32) -> GpuAaRow {
        let dead = GpuAaRow { gx: u32::MAX, gy, d: [0, 0], id: 0 };
        let [sx, sy] = w.scan_size();
        if gy >= sy {
            return dead;
        }
        let (a, t) = (self.params.alpha_half, self.params.set_range);
        let y = add(w.scan_origin[1], gy);
        // dY(x, y) = a·y + x·2⁶³: only the parity of x with dY < t.
        let c = mul64(a, y);
        let (dy, parity) = if less(c, t) {
            (c, 0)
        } else if less([c[0], c[1] ^ (1 << 31)], t) {
            ([c[0], c[1] ^ (1 << 31)], 1)
        } else {
            return dead;
        };
        if gx0 >= sx {
            return dead;
        }
        let mut gx = gx0 + ((w.scan_origin[0][0].wrapping_add(gx0) ^ parity) & 1);
        let x = add(w.scan_origin[0], gx);
        let mut d = mul64(a, x);
        d[1] ^= y[0] << 31;
        let two_a = mul64(a, [2, 0]);
        while !less(d, t) && gx < sx {
            d = add64(d, two_a);
            gx += 2;
        }
        GpuAaRow { gx: if gx < sx { gx } else { u32::MAX }, gy, d, id: self.id_of_index(dy) }
    }

    /// The next set grid point of the row after `r`.
    #[must_use]
    pub const fn row_next(&self, w: &GpuAaWindow, r: GpuAaRow) -> GpuAaRow {
        let t = self.params.set_range;
        let [s0, s1, s2] = self.params.steps;
        // The smallest of the three returns that lands in [0, t), chosen
        // by selects (the gaps are quasi-random).
        let (c0, c1, c2) = (add64(r.d, [s0[0], s0[1]]), add64(r.d, [s1[0], s1[1]]), add64(r.d, [s2[0], s2[1]]));
        let (mut d, mut k) = (c2, s2[2]);
        if less(c1, t) {
            (d, k) = (c1, s1[2]);
        }
        if less(c0, t) {
            (d, k) = (c0, s0[2]);
        }
        // gx < 2¹⁹ and k ≤ 2²³: no wrap.
        let gx = r.gx.saturating_add(2 * k);
        GpuAaRow { gx: if gx < w.scan_size()[0] { gx } else { u32::MAX }, d, ..r }
    }

    /// The sample of the row walk's current grid point, if it belongs to
    /// the window: as [`GpuAa::window_rel`] of that point.
    #[must_use]
    pub const fn row_hit(&self, w: &GpuAaWindow, r: &GpuAaRow) -> Option<[i32; 2]> {
        if !r.live() {
            return None;
        }
        let pair = r.id * self.params.ids + self.id_of_index(r.d);
        let dw = self.word(self.params.displacements_at + pair);
        window_rel(w, r.gx, r.gy, [((dw << 16) as i32) >> 16, (dw as i32) >> 16])
    }

    /// [`GpuAa::window_rel`] mapped to the window's [0, 1)² exactly as
    /// [`Aa::fill_unit_f32`] maps it.
    #[inline]
    #[must_use]
    pub const fn window_point(&self, w: &GpuAaWindow, gx: u32, gy: u32) -> Option<[f32; 2]> {
        match self.window_rel(w, gx, gy) {
            Some(rel) => Some(w.unit(rel)),
            None => None,
        }
    }
}
