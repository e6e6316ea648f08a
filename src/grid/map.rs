//! How a fill maps each axis of a window: by shifts on a power-of-two side,
//! by reciprocal multiplies elsewhere, or by f32 arithmetic on a scaled
//! window, chosen once per call so that each combination is its own loop;
//! and the row walk every fill shares.

use super::{Span, Window};
use crate::parts::to_f32;

/// Runs `$body` with the two axis maps of `$window` bound to `$mx`, `$my`:
/// a shift for power-of-two sides, otherwise [`Scaled`] on a
/// [`Window::scaled`] window and the reciprocal [`Span`] elsewhere, so each combination is its own
/// monomorphic loop.
macro_rules! with_maps {
    ($window:expr, |$mx:ident, $my:ident| $body:expr) => {{
        let w = &$window;
        match $crate::grid::map::AxisKind::of(w) {
            [$crate::grid::map::AxisKind::Shift(a), $crate::grid::map::AxisKind::Shift(b)] => {
                let ($mx, $my) = ($crate::grid::map::Shift(a), $crate::grid::map::Shift(b));
                $body
            }
            [$crate::grid::map::AxisKind::Shift(a), $crate::grid::map::AxisKind::Span(b)] => {
                let ($mx, $my) = ($crate::grid::map::Shift(a), b);
                $body
            }
            [$crate::grid::map::AxisKind::Span(a), $crate::grid::map::AxisKind::Shift(b)] => {
                let ($mx, $my) = (a, $crate::grid::map::Shift(b));
                $body
            }
            [$crate::grid::map::AxisKind::Span(a), $crate::grid::map::AxisKind::Span(b)] => {
                let ($mx, $my) = (a, b);
                $body
            }
            [$crate::grid::map::AxisKind::Scaled(a), $crate::grid::map::AxisKind::Scaled(b)] => {
                let ($mx, $my) = (a, b);
                $body
            }
            [$crate::grid::map::AxisKind::Scaled(a), $crate::grid::map::AxisKind::Shift(b)] => {
                let ($mx, $my) = (a, $crate::grid::map::Shift(b));
                $body
            }
            [$crate::grid::map::AxisKind::Shift(a), $crate::grid::map::AxisKind::Scaled(b)] => {
                let ($mx, $my) = ($crate::grid::map::Shift(a), b);
                $body
            }
            // A window is either scaled on every non-power-of-two axis or
            // on none (`$crate::grid::map::AxisKind::of`), so the mixed pairs cannot occur.
            [$crate::grid::map::AxisKind::Scaled(_), $crate::grid::map::AxisKind::Span(_)]
            | [$crate::grid::map::AxisKind::Span(_), $crate::grid::map::AxisKind::Scaled(_)] => 0,
        }
    }};
}
pub(crate) use with_maps;

/// How a fill maps one axis of a window.
#[derive(Clone, Copy)]
pub(crate) enum AxisKind {
    Shift(u32),
    Span(Span),
    Scaled(Scaled),
}

impl AxisKind {
    #[inline(always)]
    pub(crate) fn of(w: &Window) -> [AxisKind; 2] {
        // Scaled applies to every non-power-of-two axis or to none.
        let scaled = w.scaled();
        core::array::from_fn(|axis| {
            let span = w.span[axis];
            match span.log2 {
                Some(k) => AxisKind::Shift(k),
                None if scaled => AxisKind::Scaled(Scaled { inv: f32::from_bits(span.inv) }),
                None => AxisKind::Span(span),
            }
        })
    }
}

/// The unit-square fixed point of window column i, row j (both inside the
/// window) whose stratum has offsets `o`.
#[inline(always)]
pub(crate) const fn point_fixed(window: &Window, i: u32, j: u32, o: [u32; 2]) -> [u32; 2] {
    [
        window.span[0].unit(i, o[0]).wrapping_add(window.shift[0]),
        window.span[1].unit(j, o[1]).wrapping_add(window.shift[1]),
    ]
}

/// [`Ldbn::point_f32`](crate::ldbn::Ldbn::point_f32) of window column i, row j (both inside the window)
/// whose stratum has offsets `o`: the truncated exact point, or on a
/// [`Window::scaled`] window [`scaled_f32`] on the sides that are not
/// powers of two.
/// ART's uniform sampling maps its tiles with it too, so both samplers share
/// one GPU form of the map.
#[inline(always)]
pub(crate) const fn point_f32(window: &Window, i: u32, j: u32, o: [u32; 2]) -> [f32; 2] {
    if window.scaled() {
        [window.span[0].scaled_f32(i, o[0]), window.span[1].scaled_f32(j, o[1])]
    } else {
        let p = point_fixed(window, i, j, o);
        [to_f32(p[0]), to_f32(p[1])]
    }
}

/// Splits the first `min(out.len(), size²)` slots of `out` into the
/// window's rows and calls `row(j, slots)` for each (the last row may be
/// short); stops early when `row` returns false. Returns the slots written.
/// Splitting by `split_at_mut_checked` keeps the fill free of panic paths.
#[inline(always)]
pub(crate) fn for_rows(
    window: &Window,
    out: &mut [[f32; 2]],
    mut row: impl FnMut(u32, &mut [[f32; 2]]) -> bool,
) -> usize {
    let size = window.size()[0] as usize;
    let n = out.len().min(window.len().min(usize::MAX as u64) as usize);
    let mut rest = match out.split_at_mut_checked(n) {
        Some((head, _)) => head,
        None => return 0,
    };
    let mut j = 0u32;
    while !rest.is_empty() {
        let take = rest.len().min(size);
        let Some((slots, tail)) = core::mem::take(&mut rest).split_at_mut_checked(take) else { break };
        if !row(j, slots) {
            return n - tail.len() - slots.len();
        }
        rest = tail;
        j = j.wrapping_add(1);
    }
    n
}

/// Row-major fill shared by the byte tables and the table-free samplers:
/// offsets per stratum, each axis mapped as [`Map`] says (chosen once per
/// call).
#[inline(always)]
pub(crate) fn fill_with<X: Map, Y: Map>(
    window: &Window,
    out: &mut [[f32; 2]],
    mx: X,
    my: Y,
    offsets: impl Fn(u32, u32) -> [u32; 2],
) -> usize {
    let [sx, sy] = window.shift;
    for_rows(window, out, |j, row| {
        let y = window.origin[1].wrapping_add(j);
        let yb = my.base(j);
        let mut xb = mx.base(0);
        for (i, p) in row.iter_mut().enumerate() {
            let o = offsets(window.origin[0].wrapping_add(i as u32), y);
            *p = [mx.map(xb, o[0], sx), my.map(yb, o[1], sy)];
            xb = mx.next(xb);
        }
        true
    })
}

/// The window's points row by row, with the offsets of each stratum from
/// `offsets(x, y)`: [`point_f32`] of every point, with the axis maps chosen
/// once. ART's uniform fill is this with its tiles' points as offsets.
#[inline]
pub(crate) fn fill_offsets(window: &Window, out: &mut [[f32; 2]], offsets: impl Fn(u32, u32) -> [u32; 2]) -> usize {
    with_maps!(window, |mx, my| fill_with(window, out, mx, my, offsets))
}

/// How a fill maps one axis: column d's base, the next column's, and an
/// offset within a column, to the f32 that [`Ldbn::point_f32`](crate::ldbn::Ldbn::point_f32) gives.
pub(crate) trait Map: Copy {
    /// Per column (row): what its strata share.
    type Base: Copy;
    /// Per offset: what does not depend on the column.
    type Pre: Copy;
    /// Per row: the x offsets φ(Y & !mask) | φ(L_Y) for the 16 values of
    /// φ(L_Y), ready to apply.
    type Row: Copy;
    fn base(&self, d: u32) -> Self::Base;
    fn next(&self, b: Self::Base) -> Self::Base;
    fn pre(&self, o: u32) -> Self::Pre;
    /// The f32 coordinate from a column base, an offset's [`Map::pre`] and
    /// the window's shift on this axis.
    fn out(&self, b: Self::Base, p: Self::Pre, shift: u32) -> f32;
    fn row(&self, ry: u32) -> Self::Row;
    /// [`Map::pre`] of `ry | v·2²⁸` for the row's `ry`, v < 16.
    fn row_pre(&self, row: &Self::Row, v: u32) -> Self::Pre;
    #[inline(always)]
    fn map(&self, b: Self::Base, o: u32, shift: u32) -> f32 {
        self.out(b, self.pre(o), shift)
    }
}

/// A power-of-two axis of 2^k strata: ⌊(d·2³² + o) / 2^k⌋ by shifts.
#[derive(Clone, Copy)]
pub(crate) struct Shift(pub(crate) u32);

impl Map for Shift {
    type Base = u32;
    type Pre = u32;
    #[inline(always)]
    fn base(&self, d: u32) -> u32 {
        // k ≤ 31: a u32 size is at most 2³¹ when a power of two.
        (((d as u64) << 32) >> self.0) as u32
    }
    #[inline(always)]
    fn next(&self, b: u32) -> u32 {
        b.wrapping_add(((1u64 << 32) >> self.0) as u32)
    }
    #[inline(always)]
    fn pre(&self, o: u32) -> u32 {
        o >> self.0
    }
    #[inline(always)]
    fn out(&self, b: u32, p: u32, shift: u32) -> f32 {
        to_f32((b | p).wrapping_add(shift))
    }
    type Row = u32;
    #[inline(always)]
    fn row(&self, ry: u32) -> u32 {
        ry
    }
    #[inline(always)]
    fn row_pre(&self, ry: &u32, v: u32) -> u32 {
        (ry | v << 28) >> self.0
    }
}

impl Map for Span {
    type Base = [u32; 2];
    type Pre = [u32; 2];
    #[inline(always)]
    fn base(&self, d: u32) -> [u32; 2] {
        Span::base(self, d)
    }
    #[inline(always)]
    fn next(&self, b: [u32; 2]) -> [u32; 2] {
        Span::next(self, b)
    }
    #[inline(always)]
    fn pre(&self, o: u32) -> [u32; 2] {
        Span::pre(self, o)
    }
    #[inline(always)]
    fn out(&self, b: [u32; 2], p: [u32; 2], shift: u32) -> f32 {
        to_f32(Span::apply(self, b, p).wrapping_add(shift))
    }
    type Row = [[u32; 2]; 16];
    #[inline(always)]
    fn row(&self, ry: u32) -> [[u32; 2]; 16] {
        core::array::from_fn(|v| Span::pre(self, ry | (v as u32) << 28))
    }
    #[inline(always)]
    fn row_pre(&self, row: &[[u32; 2]; 16], v: u32) -> [u32; 2] {
        row[(v & 15) as usize]
    }
}

/// A non-power-of-two axis of a [`Window::scaled`] window, mapped to f32
/// by [`scaled_f32`]: 4-lane f32 arithmetic on any SIMD unit, where the
/// exact map needs 64-bit products.
#[derive(Clone, Copy)]
pub(crate) struct Scaled {
    /// fl₃₂(1/n).
    pub(crate) inv: f32,
}

impl Map for Scaled {
    // The column itself: an integer induction vectorises, an f32 one (in
    // strict IEEE arithmetic) does not.
    type Base = u32;
    type Pre = f32;
    #[inline(always)]
    fn base(&self, d: u32) -> u32 {
        d
    }
    #[inline(always)]
    fn next(&self, d: u32) -> u32 {
        d.wrapping_add(1)
    }
    #[inline(always)]
    fn pre(&self, o: u32) -> f32 {
        offset_f32(o)
    }
    #[inline(always)]
    fn out(&self, d: u32, p: f32, _shift: u32) -> f32 {
        // A scaled window has no shift.
        scaled_f32(d, p, self.inv)
    }
    type Row = u32;
    #[inline(always)]
    fn row(&self, ry: u32) -> u32 {
        ry
    }
    #[inline(always)]
    fn row_pre(&self, ry: &u32, v: u32) -> f32 {
        offset_f32(ry | v << 28)
    }
}

/// The largest f32 below 1.
pub(crate) const BELOW_ONE: f32 = 1.0 - 1.0 / 16_777_216.0;

/// A 32-bit offset inside a stratum as an f32 fraction: its top 24 bits,
/// exactly.
#[inline(always)]
pub(crate) const fn offset_f32(o: u32) -> f32 {
    ((o >> 8) as i32 as f32) * (1.0 / 16_777_216.0)
}

/// The f32 map of column d < 2²⁴ of a side with fl₃₂(1/n) = `inv`, at
/// fraction `p` (an [`offset_f32`]): fl(fl(d + p)·inv), kept below 1. Two
/// correctly rounded operations (the conversions are exact), so the same
/// bits on every IEEE-754 binary32 target, within two f32 steps of the
/// exact point.
#[inline(always)]
pub(crate) const fn scaled_f32(d: u32, p: f32, inv: f32) -> f32 {
    let v = (d as i32 as f32 + p) * inv;
    if v < BELOW_ONE {
        v
    } else {
        BELOW_ONE
    }
}

/// `v / 2³²` as f32, truncated (never rounded up): the 24 leading bits
/// scaled by a power of two, both exact.
pub(crate) const fn fixed_to_f32(v: u64) -> f32 {
    let bits = 64 - v.leading_zeros() as i32;
    let shift = if bits > 24 { bits - 24 } else { 0 };
    let m = (v >> shift) as f32;
    // 2^(shift − 32) with shift − 32 in −32..=8: a normal f32.
    m * f32::from_bits(((shift - 32 + 127) as u32) << 23)
}
