//! How a fill maps each axis of a window to f32, exactly: every point of
//! stratum d of an n-strata side is an f32 in [d/n, (d + 1)/n) as a real
//! number. A power-of-two side maps by shifts, another side of an
//! unshifted window by [`npot24`] (f32 estimate, integer correction: u32 and
//! f32 only, the GPU's form too), a shifted window's other sides by the
//! reciprocal [`Span`]; chosen once per call so that each combination is
//! its own loop. And the row walk every fill shares.
//!
//! Why "exactly" needs care: the f32 kept is the point's 24-bit fixed
//! point (a multiple of 2⁻²⁴). Truncating the exact point can land one
//! step below a stratum edge d/n that is not itself a multiple of 2⁻²⁴,
//! and f32 arithmetic (`x * n`) then rounds back up and hides it. So each
//! map raises the truncated point to the smallest multiple of 2⁻²⁴ at or
//! above the edge, ⌈d·2²⁴/n⌉, which lies inside the stratum whenever
//! n ≤ 2²⁴ ([`Window::resolves_f32`]); the truncated point never reaches
//! the next edge.

use super::{Span, Window};
use crate::parts::to_f32;

/// Runs `$body` with the two axis maps of `$window` bound to `$mx`, `$my`:
/// [`Shift`] for power-of-two sides, otherwise [`Npot`] on an unshifted
/// window and the reciprocal [`Span`] on a shifted one, so each
/// combination is its own monomorphic loop. The window must resolve in f32
/// ([`Window::resolves_f32`]); the callers check.
macro_rules! with_maps {
    ($window:expr, |$mx:ident, $my:ident| $body:expr) => {{
        use $crate::grid::map::{AxisKind as K, Shift as S};
        let w = &$window;
        match K::of(w) {
            [K::Shift(a), K::Shift(b)] => {
                let ($mx, $my) = (S(a), S(b));
                $body
            }
            [K::Shift(a), K::Span(b)] => {
                let ($mx, $my) = (S(a), b);
                $body
            }
            [K::Span(a), K::Shift(b)] => {
                let ($mx, $my) = (a, S(b));
                $body
            }
            [K::Span(a), K::Span(b)] => {
                let ($mx, $my) = (a, b);
                $body
            }
            [K::Npot(a), K::Npot(b)] => {
                let ($mx, $my) = (a, b);
                $body
            }
            [K::Npot(a), K::Shift(b)] => {
                let ($mx, $my) = (a, S(b));
                $body
            }
            [K::Shift(a), K::Npot(b)] => {
                let ($mx, $my) = (S(a), b);
                $body
            }
            // A window is unshifted on both axes or on none
            // (`AxisKind::of`), so the mixed pairs cannot occur.
            [K::Npot(_), K::Span(_)] | [K::Span(_), K::Npot(_)] => 0,
        }
    }};
}
pub(crate) use with_maps;

/// How a fill maps one axis of a window.
#[derive(Clone, Copy)]
pub(crate) enum AxisKind {
    Shift(u32),
    Span(Span),
    Npot(Npot),
}

impl AxisKind {
    #[inline(always)]
    pub(crate) fn of(w: &Window) -> [AxisKind; 2] {
        // Npot applies to every non-power-of-two axis or to none.
        let unshifted = w.shift[0] == 0 && w.shift[1] == 0;
        core::array::from_fn(|axis| {
            let span = w.span[axis];
            match span.log2 {
                Some(k) => AxisKind::Shift(k),
                None if unshifted => AxisKind::Npot(Npot(span)),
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

/// [`Ldbn::point_f32`](crate::ldbn::Ldbn::point_f32) of window column i,
/// row j (both inside the window) whose stratum has offsets `o`: per axis
/// [`axis_f32`], NaN on an axis f32 cannot resolve (more than 2²⁴ strata).
/// ART's uniform sampling maps its tiles with it too, so both samplers
/// share one map and one GPU form of it.
#[inline(always)]
pub(crate) const fn point_f32(window: &Window, i: u32, j: u32, o: [u32; 2]) -> [f32; 2] {
    [axis_f32(&window.span[0], i, o[0], window.shift[0]), axis_f32(&window.span[1], j, o[1], window.shift[1])]
}

/// Column d (inside the side) at offset o, shifted by `shift`, as the
/// exact f32 of the module's rule; NaN when the side has more than 2²⁴
/// strata, where no such f32 exists. An unshifted side that is not a power
/// of two takes [`Span`]'s map at 24 bits (the reciprocal, faster on a CPU
/// than [`npot24`]'s correction steps, which the GPU form runs; both are
/// exact, so their bits agree).
#[inline(always)]
pub(crate) const fn axis_f32(span: &Span, d: u32, o: u32, shift: u32) -> f32 {
    let n = span.n.get();
    if n > MAX_F32_SIDE {
        return f32::NAN;
    }
    match span.log2 {
        None if shift == 0 => from24(span.apply(span.base24(d), span.pre(o >> 8))),
        _ => raised_f32(span.unit(d, o), span.unit(d, 0), shift),
    }
}

/// The most strata per side whose every stratum holds a multiple of 2⁻²⁴,
/// and so an f32 inside it.
pub(crate) const MAX_F32_SIDE: u32 = 1 << 24;

/// The f32 of fixed point `u` in the stratum whose lower edge (as a
/// fixed-point ceiling) is `lo`, shifted toroidally by `shift`: `u` raised
/// to at least `lo + 255`, so that its truncation to 24 bits stays at or
/// above the (shifted) edge. On an unshifted power-of-two side this is the
/// plain truncation.
#[inline(always)]
pub(crate) const fn raised_f32(u: u32, lo: u32, shift: u32) -> f32 {
    let r = lo.saturating_add(255);
    to_f32((if u > r { u } else { r }).wrapping_add(shift))
}

/// A 24-bit fixed point (value / 2²⁴, below 2²⁴) as f32, exactly.
#[inline(always)]
pub(crate) const fn from24(v: u32) -> f32 {
    v as f32 * (1.0 / 16_777_216.0)
}

/// Column d < n of a side of n < 2²⁴ strata (not a power of two) at 24-bit
/// offset `o8` < 2²⁴, with `inv` = fl₃₂(1/n): the exact 24-bit point
/// ⌊(d·2²⁴ + o8)/n⌋, raised to ⌈d·2²⁴/n⌉ where it falls below the
/// stratum's edge. u32 and f32 only, so the GPU form runs it as is.
///
/// The f32 estimate fl(fl(d + o8·2⁻²⁴)·inv)·2²⁴ carries three roundings of
/// relative error 2⁻²⁴ each on a value below 2²⁴, so it is within 3.0001
/// of the exact quotient, and its truncation q within −4..=3 of the floor.
/// The remainder d·2²⁴ + o8 − q·n is then below 2²⁷ in magnitude, so it is
/// exact in wrapping u32 arithmetic, and three decrements and four
/// increments make q the floor whatever the estimate's rounding.
#[inline(always)]
pub(crate) const fn npot24(d: u32, o8: u32, n: u32, inv: f32) -> u32 {
    let v = (d as f32 + o8 as f32 * (1.0 / 16_777_216.0)) * inv;
    let mut q = (v * 16_777_216.0) as u32;
    let num = (d << 24).wrapping_add(o8);
    let mut r = num.wrapping_sub(q.wrapping_mul(n)) as i32;
    let n_i = n as i32;
    let mut k = 0;
    while k < 3 {
        let neg = (r < 0) as u32;
        q = q.wrapping_sub(neg);
        r = r.wrapping_add(n_i & (neg as i32).wrapping_neg());
        k += 1;
    }
    k = 0;
    while k < 4 {
        let over = (r >= n_i) as u32;
        q = q.wrapping_add(over);
        r = r.wrapping_sub(n_i & (over as i32).wrapping_neg());
        k += 1;
    }
    // q·n < d·2²⁴ ⟺ q < ⌈d·2²⁴/n⌉ (then q + 1 is that ceiling, since q ≥
    // ⌊d·2²⁴/n⌋); the difference is o8 − r, small, so exact wrapping.
    let below = (q.wrapping_mul(n).wrapping_sub(d << 24) as i32) < 0;
    q + below as u32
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
    /// What the bases of the columns q = 0…16 after one share, so that a
    /// block of 16 columns gets each one's base at once ([`Map::lane`])
    /// instead of by 16 dependent [`Map::next`] steps.
    type Lanes: Copy;
    fn lanes(&self) -> Self::Lanes;
    /// The base of the column q ≤ 16 after the one of base `b`.
    fn lane(&self, b: Self::Base, l: &Self::Lanes, q: usize) -> Self::Base;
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
        // b is the stratum's edge, a multiple of 2^(32−k) ≥ 2⁸: unshifted,
        // the truncation never falls below it (the raise would change
        // nothing, and costs a vector max without SSE4.1).
        if shift == 0 {
            to_f32(b | p)
        } else {
            raised_f32(b | p, b, shift)
        }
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
    type Lanes = ();
    #[inline(always)]
    fn lanes(&self) {}
    #[inline(always)]
    fn lane(&self, b: u32, _: &(), q: usize) -> u32 {
        b.wrapping_add((((1u64 << 32) >> self.0) as u32).wrapping_mul(q as u32))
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
        // The column's edge ⌈d·2³²/n⌉ from its base (⌊d·2³²/n⌋, remainder).
        raised_f32(Span::apply(self, b, p), b[0].wrapping_add((b[1] > 0) as u32), shift)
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
    type Lanes = [[u32; 2]; 17];
    #[inline(always)]
    fn lanes(&self) -> [[u32; 2]; 17] {
        self.lane_steps(self.step)
    }
    #[inline(always)]
    fn lane(&self, b: [u32; 2], l: &[[u32; 2]; 17], q: usize) -> [u32; 2] {
        self.lane_at(b, l, q)
    }
}

/// A non-power-of-two side of an unshifted window in a fill: the exact
/// 24-bit point of [`npot24`], from a column base (⌊d·2²⁴/n⌋, d·2²⁴ mod n)
/// that advances by an add and an offset's (⌊o₈/n⌋, o₈ mod n) by two
/// 32×32-bit multiplies ([`Span::pre`]), which a row precomputes for the 16
/// table nibbles: [`Span`]'s map at 24 bits, so the same bits as
/// `npot24` with no correction steps.
#[derive(Clone, Copy)]
pub(crate) struct Npot(pub(crate) Span);

impl Map for Npot {
    type Base = [u32; 2];
    type Pre = [u32; 2];
    #[inline(always)]
    fn base(&self, d: u32) -> [u32; 2] {
        self.0.base24(d)
    }
    #[inline(always)]
    fn next(&self, b: [u32; 2]) -> [u32; 2] {
        self.0.next_by(b, self.0.step24)
    }
    #[inline(always)]
    fn pre(&self, o: u32) -> [u32; 2] {
        self.0.pre(o >> 8)
    }
    #[inline(always)]
    fn out(&self, b: [u32; 2], p: [u32; 2], _shift: u32) -> f32 {
        // An Npot window has no shift; `apply` raises to the edge.
        from24(self.0.apply(b, p))
    }
    type Row = [[u32; 2]; 16];
    #[inline(always)]
    fn row(&self, ry: u32) -> [[u32; 2]; 16] {
        core::array::from_fn(|v| self.0.pre((ry | (v as u32) << 28) >> 8))
    }
    #[inline(always)]
    fn row_pre(&self, row: &[[u32; 2]; 16], v: u32) -> [u32; 2] {
        row[(v & 15) as usize]
    }
    type Lanes = [[u32; 2]; 17];
    #[inline(always)]
    fn lanes(&self) -> [[u32; 2]; 17] {
        self.0.lane_steps(self.0.step24)
    }
    #[inline(always)]
    fn lane(&self, b: [u32; 2], l: &[[u32; 2]; 17], q: usize) -> [u32; 2] {
        self.0.lane_at(b, l, q)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact 24-bit point by 64-bit division: ⌊(d·2²⁴ + o₈)/n⌋ raised
    /// to ⌈d·2²⁴/n⌉.
    fn exact(d: u32, o8: u32, n: u32) -> u32 {
        let (v, n) = (((d as u64) << 24) + o8 as u64, n as u64);
        (v / n).max(((d as u64) << 24).div_ceil(n)) as u32
    }

    /// The GPU's estimate-and-correct map and the CPU's 24-bit reciprocal
    /// map both give the exact point, at the ends of every range, where
    /// the f32 estimate is furthest off.
    #[test]
    fn npot24_and_the_reciprocal_map_are_exact() {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut raw_off = 0;
        for k in 0..400_000u32 {
            let n = match k % 4 {
                0 => (next() % 1000) as u32 + 3,
                1 => (1 << 24) - 1 - (next() % 4096) as u32,
                _ => (next() % (1 << 24)) as u32 | 3,
            };
            if n.is_power_of_two() {
                continue;
            }
            let d = match k % 3 {
                0 => n - 1 - (next() % n.min(8) as u64) as u32,
                1 => (next() % n.min(8) as u64) as u32,
                _ => (next() % n as u64) as u32,
            };
            let o8 = match k % 5 {
                0 => (1 << 24) - 1 - (next() % 300) as u32,
                1 => (next() % 300) as u32,
                _ => (next() % (1 << 24)) as u32,
            };
            let span = Span::new(n).unwrap();
            let want = exact(d, o8, n);
            // The control: the f32 estimate alone is off here and there.
            let v = (d as f32 + o8 as f32 * (1.0 / 16_777_216.0)) * f32::from_bits(span.inv);
            raw_off += ((v * 16_777_216.0) as u32 != want) as u32;
            assert_eq!(npot24(d, o8, n, f32::from_bits(span.inv)), want, "n {n} d {d} o8 {o8}");
            assert_eq!(span.apply(span.base24(d), span.pre(o8)), want, "n {n} d {d} o8 {o8}");
        }
        assert!(raw_off > 1000, "the estimate needs its corrections: {raw_off} off");
    }
}
