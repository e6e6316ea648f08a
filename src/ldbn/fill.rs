//! The batched fills: a window's points row by row, the vectorised path of
//! the baked tables, and a fill into a rectangle.

use super::{fill_with, with_maps, Entries, Ldbn, LdbnError, Rect, Window};
use crate::grid::map::{for_rows, Map};
use crate::grid::rect::Axis;

impl Ldbn<'_> {
    /// Writes the window's points, row by row, into `out`; returns how many
    /// were written (`min(out.len(), size²)`); nothing past that is touched.
    /// Each is [`Ldbn::point_f32`]'s, inside its stratum as a real number.
    /// A window with a side above 2²⁴ strata, which f32 cannot resolve, is
    /// [`LdbnError::TooFineForF32`].
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([0, 0], 8).unwrap();
    /// let mut short = [[9.0f32; 2]; 10];
    /// assert_eq!(PUSHPULL.fill(&w, &mut short), Ok(10)); // the first 10 of 64
    /// assert_eq!(short[9], PUSHPULL.point_f32(&w, 1, 1));
    /// let wide = Window::new([0, 0], [1 << 25, 1]).unwrap();
    /// assert_eq!(PUSHPULL.fill(&wide, &mut short), Err(bluegrid::ldbn::LdbnError::TooFineForF32));
    /// # }
    /// ```
    pub fn fill(&self, window: &Window, out: &mut [[f32; 2]]) -> Result<usize, LdbnError> {
        window.check_f32()?;
        // One match per call, not per point: each arm is its own loop.
        Ok(match self.entries {
            Entries::Reversed(e) if self.t_log2 >= 4 => {
                with_maps!(window, |mx, my| self.fill_reversed(e, window, mx, my, out))
            }
            _ => with_maps!(window, |mx, my| fill_with(window, out, mx, my, |x, y| self.offsets(x, y))),
        })
    }

    /// The hot path: a reversed-nibble table (t ≥ 16), any window. Bit
    /// reversal is linear over disjoint bits, so φ((Y & !mask) | L) =
    /// φ(Y & !mask) | φ(L): the first term is constant along a row, and φ(L)
    /// is the stored nibble moved to the top. A row is walked in blocks of
    /// 16 columns: inside one, φ(X & !15) takes two values and the bits of X
    /// between log₂ m and 4 a fixed pattern, so on power-of-two axes a point
    /// is a few shifts, ORs and adds that the compiler vectorises (no table
    /// but the row's bytes).
    /// Other axes map by multiplies from a column base that advances by an
    /// add; no per-point division either way.
    #[inline]
    fn fill_reversed<X: Map, Y: Map>(&self, e: &[u8], window: &Window, mx: X, my: Y, out: &mut [[f32; 2]]) -> usize {
        let t = 1usize << self.t_log2;
        let t_mask = t as u32 - 1;
        let m_mask = (1u32 << self.m_log2) - 1;
        let hi = !m_mask & 15;
        let shift = window.shift;
        let [x0, y0] = window.origin;
        // Every block of a row starts at the same x mod 16: lane q holds
        // column x + q, in the first aligned group of 16 while `first[q]`,
        // and `cols[q]` is the reversal of its bits between log₂ m and 4.
        let low = (x0 & 15) as usize;
        let cols: [u32; 16] = core::array::from_fn(|q| (((low + q) & 15) as u32 & hi).reverse_bits());
        let first: [u32; 16] = core::array::from_fn(|q| if low + q < 16 { u32::MAX } else { 0 });
        let lanes = mx.lanes();
        // Rows are walked over the whole output, not row slices: a row's
        // short last block is written 16 wide where the output has room,
        // and the next row overwrites the excess.
        let n = out.len().min(window.len().min(usize::MAX as u64) as usize);
        let Some((head, _)) = out.split_at_mut_checked(n) else { return 0 };
        let size = window.size()[0] as usize;
        let (mut k, mut j) = (0usize, 0u32);
        while k < n {
            let row_len = size.min(n - k);
            let y = y0.wrapping_add(j);
            let start = ((y & t_mask) as usize) << self.t_log2;
            let Some(row) = e.get(start..start + t) else { return k };
            let yb = my.base(j);
            let px = mx.row((y & !m_mask).reverse_bits());
            let mut xb = mx.base(0);
            let mut i = 0usize;
            while i < row_len {
                let x = x0.wrapping_add(i as u32);
                let at = (x & t_mask) as usize;
                // The block's 16 columns x..x + 16 straddle two aligned
                // groups of 16, with φ(X & !15) = ra before and rb after.
                let ra = (x & !15).reverse_bits();
                let rb = (x & !15).wrapping_add(16).reverse_bits();
                let ycol: [u32; 16] = core::array::from_fn(|q| (ra & first[q]) | (rb & !first[q]) | cols[q]);
                // `get`, not indexing: no panic path even where the
                // optimiser cannot prove the bounds.
                // Read in place (a copy on the stack can stall the loads
                // behind the output's stores); copied only across the
                // table period, where the block wraps within the row.
                let wrapped: [u8; 16];
                let ent: &[u8; 16] = match row.get(at..at + 16).and_then(|b| <&[u8; 16]>::try_from(b).ok()) {
                    Some(b) => b,
                    None => {
                        wrapped = core::array::from_fn(|q| row.get((at + q) & (t - 1)).copied().unwrap_or(0));
                        &wrapped
                    }
                };
                let seg = 16.min(row_len - i);
                let at_out = k + i;
                if let Some(full) =
                    head.get_mut(at_out..at_out + 16).and_then(|s| <&mut [[f32; 2]; 16]>::try_from(s).ok())
                {
                    // A short block's `xb` is not used after.
                    xb = block16(mx, my, ent, (xb, &lanes), &px, yb, &ycol, shift, full);
                } else {
                    // The output's last, short block.
                    let Some(slots) = head.get_mut(at_out..at_out + seg) else { return k };
                    let mut tmp = [[0.0f32; 2]; 16];
                    block16(mx, my, ent, (xb, &lanes), &px, yb, &ycol, shift, &mut tmp);
                    for (d, s) in slots.iter_mut().zip(tmp.iter()) {
                        *d = *s;
                    }
                }
                i += seg;
            }
            k += row_len;
            j = j.wrapping_add(1);
        }
        n
    }

    /// [`Ldbn::fill`] in the least code, for firmware: the same points,
    /// bit for bit, one at a time through one out-of-line axis map, with
    /// no vectorised block walk. On a Cortex-M4F (opt-level "s", LTO) it
    /// is a few hundred bytes where [`Ldbn::fill`] is several kilobytes,
    /// and it calls no 64-bit division helper and no panic path; on a
    /// desktop it runs at a fraction of [`Ldbn::fill`]'s speed
    /// (docs/benchmarks.md has both measures). Only the function called is
    /// linked, so a firmware image that calls this one carries no fast fill.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced64")] {
    /// use bluegrid::ldbn::{Window, BALANCED64};
    /// let w = Window::new([3, 9], [50, 7]).unwrap();
    /// let (mut small, mut fast) = ([[0.0f32; 2]; 350], [[0.0f32; 2]; 350]);
    /// assert_eq!(BALANCED64.fill_compact(&w, &mut small), Ok(350));
    /// BALANCED64.fill(&w, &mut fast).unwrap();
    /// assert_eq!(small, fast);
    /// # }
    /// ```
    pub fn fill_compact(&self, window: &Window, out: &mut [[f32; 2]]) -> Result<usize, LdbnError> {
        window.check_f32()?;
        let [x0, y0] = window.origin;
        Ok(for_rows(window, out, |j, row| {
            let mut i = 0u32;
            for p in row {
                let o = self.offsets(x0.wrapping_add(i), y0.wrapping_add(j));
                *p = [
                    compact_axis(&window.span[0], i, o[0], window.shift[0]),
                    compact_axis(&window.span[1], j, o[1], window.shift[1]),
                ];
                i = i.wrapping_add(1);
            }
            true
        }))
    }

    /// Like [`Ldbn::fill`], mapped into `rect`: every point lies in
    /// `[x, x + width) × [y, y + height)`, exactly (it is the exact point
    /// rounded toward the rectangle's origin, then kept below its far edge).
    ///
    /// Fails with [`LdbnError::RectTooFine`] when f32 cannot resolve the
    /// window in the rectangle: each axis must hold at least `size` f32
    /// steps, so that every stratum owns a representable value (at
    /// `x = 2²⁴` f32 steps by 2, so `Rect::new(16777216.0, 0.0, 1.0, 1.0)`
    /// resolves no window). Rounding toward the origin can still move a
    /// point into the stratum below where the f32 grid is coarser than the
    /// point's offset.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{LdbnError, Rect, Window, PUSHPULL};
    /// let w = Window::square([0, 0], 16).unwrap();
    /// let rect = Rect::new(1000.0, 1000.0, 3.0, 7.0).unwrap();
    /// let mut pts = [[0.0f32; 2]; 256];
    /// assert_eq!(PUSHPULL.fill_rect(&w, &rect, &mut pts), Ok(256));
    /// assert!(pts.iter().all(|p| (1000.0..1003.0).contains(&p[0]) && (1000.0..1007.0).contains(&p[1])));
    /// let coarse = Rect::new(16_777_216.0, 0.0, 1.0, 1.0).unwrap();
    /// assert_eq!(PUSHPULL.fill_rect(&w, &coarse, &mut pts), Err(LdbnError::RectTooFine));
    /// # }
    /// ```
    pub fn fill_rect(&self, window: &Window, rect: &Rect, out: &mut [[f32; 2]]) -> Result<usize, LdbnError> {
        let [width, height] = window.size();
        let ax = Axis::new(rect.x, rect.width, width)?;
        let ay = Axis::new(rect.y, rect.height, height)?;
        let n = out.len().min(window.len().min(usize::MAX as u64) as usize);
        let (mut i, mut j) = (0u32, 0u32);
        for p in out.iter_mut().take(n) {
            let f = self.point_fixed(window, i, j);
            *p = [ax.map(f[0]), ay.map(f[1])];
            i += 1;
            if i == width {
                i = 0;
                j += 1;
            }
        }
        Ok(n)
    }
}

/// [`Ldbn::fill_compact`]'s axis map: `grid::map::axis_f32` kept out of
/// line, so both axes share one copy.
#[inline(never)]
fn compact_axis(span: &crate::grid::Span, d: u32, o: u32, shift: u32) -> f32 {
    crate::grid::map::axis_f32(span, d, o, shift)
}

/// 16 points of one aligned block of a row: table bytes `ent`, the x base
/// of the block's first column, the row's x offsets `row`, the y base and
/// the y offsets of the 16 columns less φ(L_X). Returns the x base after
/// the block. Branch-free and gather-free for [`Shift`] axes.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn block16<X: Map, Y: Map>(
    mx: X,
    my: Y,
    ent: &[u8; 16],
    (xb, lanes): (X::Base, &X::Lanes),
    row: &X::Row,
    yb: Y::Base,
    ycol: &[u32; 16],
    [sx, sy]: [u32; 2],
    out: &mut [[f32; 2]; 16],
) -> X::Base {
    for q in 0..16 {
        let b = ent[q] as u32;
        let u = mx.out(mx.lane(xb, lanes, q), mx.row_pre(row, b >> 4), sx);
        let v = my.map(yb, ycol[q] | b << 28, sy);
        out[q] = [u, v];
    }
    mx.lane(xb, lanes, 16)
}
