//! One axis of a window: its strata count and the fixed-point map of a
//! column and an offset into the unit interval.

use core::num::NonZeroU32;

/// One axis of a window: its strata count and how column (row) d with
/// offset o maps to the unit interval, ⌊(d + o/2³²)/n · 2³²⌋.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Span {
    /// Non-zero by construction, and typed so: the modulo and division of
    /// the per-point paths then have no division-by-zero panic path.
    pub(crate) n: NonZeroU32,
    /// `Some(k)` when n = 2^k: the mapping is a shift.
    pub(crate) log2: Option<u32>,
    /// ⌊(2⁶⁴ − 1) / n⌋: maps a non-power-of-two axis by multiplies instead
    /// of a per-point 64-bit division.
    pub(crate) recip: u64,
    /// ⌈2⁶⁴ / n⌉ as (high, low) 32-bit halves: ⌊o / n⌋ of a 32-bit offset in
    /// two multiplies (Lemire, Kaser & Kurz 2019), for the batched fills.
    pub(crate) magic: [u64; 2],
    /// ⌊2³² / n⌋ and 2³² mod n: how a column's base advances.
    pub(crate) step: [u32; 2],
    /// ⌊2²⁴ / n⌋ and 2²⁴ mod n: the same at 24 bits, for the exact f32 map
    /// of a fill (n < 2²⁴ where it is used).
    pub(crate) step24: [u32; 2],
    /// The bits of fl₃₂(1/n), the estimate of the f32 map on unshifted
    /// windows (`map::npot24`; bits, so that `Span` stays `Eq`).
    pub(crate) inv: u32,
}

impl Span {
    pub(crate) const fn new(n: u32) -> Option<Span> {
        let Some(nz) = NonZeroU32::new(n) else { return None };
        let log2 = if n.is_power_of_two() { Some(n.trailing_zeros()) } else { None };
        let recip = max_over(n);
        let m = recip.wrapping_add(1);
        // 2³² = q·n + r + 1 with (q, r) = (2³² − 1) div n: a 32-bit divide.
        let (q, r) = (u32::MAX / n, u32::MAX % n);
        let step = if r + 1 == n { [q.wrapping_add(1), 0] } else { [q, r + 1] };
        let step24 = [(1 << 24) / n, (1 << 24) % n];
        let magic = [m >> 32, m & 0xffff_ffff];
        Some(Span { n: nz, log2, recip, magic, step, step24, inv: (1.0 / n as f32).to_bits() })
    }

    /// Index taken modulo n; nearly always already inside, and then no
    /// division is made.
    #[inline(always)]
    pub(crate) const fn wrap(&self, d: u32) -> u32 {
        let n = self.n.get();
        if d < n {
            d
        } else {
            d % n
        }
    }

    /// Unit-interval fixed point of offset `o` in column `d`:
    /// ⌊(d + o/2³²)/n · 2³²⌋, kept inside stratum d of the fixed-point grid:
    /// for n not a power of two a tiny offset can floor to just below the
    /// stratum's first value, and is then stepped up by one unit (which
    /// stays inside stratum d for n up to 2³¹).
    #[inline(always)]
    pub(crate) const fn unit(&self, d: u32, o: u32) -> u32 {
        let v = ((d as u64) << 32) | o as u64;
        match self.log2 {
            Some(k) => (v >> k) as u32,
            None => {
                let n = self.n.get() as u64;
                // v < n·2³²: the reciprocal's estimate is ⌊v/n⌋ or one less.
                let mut u = mul_high(v, self.recip);
                if (u + 1) * n <= v {
                    u += 1;
                }
                (if u * n < (d as u64) << 32 { u + 1 } else { u }) as u32
            }
        }
    }

    /// The base of column d for [`Span::map`]: (⌊d·2³²/n⌋, d·2³² mod n).
    #[inline(always)]
    pub(crate) const fn base(&self, d: u32) -> [u32; 2] {
        let c = self.unit(d, 0) as u64;
        let c = if c * (self.n.get() as u64) > (d as u64) << 32 { c - 1 } else { c };
        [c as u32, (((d as u64) << 32) - c * self.n.get() as u64) as u32]
    }

    /// The base of column d + 1 from that of column d.
    #[inline(always)]
    pub(crate) const fn next(&self, b: [u32; 2]) -> [u32; 2] {
        self.next_by(b, self.step)
    }

    /// A base advanced by `step` (⌊2^s/n⌋, 2^s mod n): the next column's.
    #[inline(always)]
    pub(crate) const fn next_by(&self, [c, r]: [u32; 2], step: [u32; 2]) -> [u32; 2] {
        // Branch-free: whether r wraps is quasi-random along a row.
        let r = r as u64 + step[1] as u64;
        let over = (r >= self.n.get() as u64) as u32;
        [c.wrapping_add(step[0]).wrapping_add(over), (r - (over as u64) * self.n.get() as u64) as u32]
    }

    /// q columns' advance for q = 0…16 by `step` (⌊2^s/n⌋, 2^s mod n):
    /// (⌊q·2^s/n⌋, q·2^s mod n), by adds with a carry (no division, so no
    /// 64-bit helper on a 32-bit target).
    pub(crate) const fn lane_steps(&self, step: [u32; 2]) -> [[u32; 2]; 17] {
        let mut out = [[0u32; 2]; 17];
        let mut q = 1;
        while q < 17 {
            out[q] = self.next_by(out[q - 1], step);
            q += 1;
        }
        out
    }

    /// The base q columns after base `b`, from [`Span::lane_steps`]: one
    /// add and one carry, independent across q (so 16 lanes vectorise).
    #[inline(always)]
    pub(crate) const fn lane_at(&self, b: [u32; 2], l: &[[u32; 2]; 17], q: usize) -> [u32; 2] {
        // An advance of q columns is a step like any other.
        self.next_by(b, if q < 17 { l[q] } else { [0, 0] })
    }

    /// (⌊d·2²⁴/n⌋, d·2²⁴ mod n) for column d < n < 2²⁴: the 24-bit base
    /// of the fill's exact f32 map, by the reciprocal (no division).
    #[inline(always)]
    pub(crate) const fn base24(&self, d: u32) -> [u32; 2] {
        let v = (d as u64) << 24;
        let n = self.n.get() as u64;
        // v < n·2²⁴ < 2⁴⁸: the reciprocal's estimate is ⌊v/n⌋ or one less.
        let mut c = mul_high(v, self.recip);
        if (c + 1) * n <= v {
            c += 1;
        }
        [c as u32, (v - c * n) as u32]
    }

    /// (⌊o/n⌋, o mod n) of a 32-bit offset, by two multiplies.
    #[inline(always)]
    pub(crate) const fn pre(&self, o: u32) -> [u32; 2] {
        let o64 = o as u64;
        let q = ((self.magic[0] * o64 + ((self.magic[1] * o64) >> 32)) >> 32) as u32;
        [q, o - q * self.n.get()]
    }

    /// [`Span::unit`] from a column base and an offset's [`Span::pre`]:
    /// with d·2³² = c·n + r, ⌊(c·n + r + o)/n⌋ = c + ⌊o/n⌋ + [o mod n + r ≥
    /// n], stepped up when that is c and r > 0.
    #[inline(always)]
    pub(crate) const fn apply(&self, [c, r]: [u32; 2], [q, rem]: [u32; 2]) -> u32 {
        let q = q + (rem as u64 + r as u64 >= self.n.get() as u64) as u32;
        c.wrapping_add(q).wrapping_add((q == 0) as u32 & (r > 0) as u32)
    }
}

/// ⌊(2⁶⁴ − 1)/n⌋ with 32-bit divides and shifts only: a window made at
/// run time on a 32-bit target then calls no 64-bit division helper
/// (`__aeabi_uldivmod`). The high word is (2³² − 1) div n; the low word is
/// the remainder's long division by n, one bit at a time (32 steps, once
/// per window).
const fn max_over(n: u32) -> u64 {
    let high = (u32::MAX / n) as u64;
    let mut rem = (u32::MAX % n) as u64;
    let mut low = 0u64;
    let mut bit = 32;
    while bit > 0 {
        bit -= 1;
        // The dividend's low word is all ones: bring down a one.
        rem = rem << 1 | 1;
        if rem >= n as u64 {
            rem -= n as u64;
            low |= 1 << bit;
        }
    }
    high << 32 | low
}

/// ⌊a·b / 2⁶⁴⌋ from four 32×32→64 multiplies: one `umull` each on 32-bit
/// targets, where a 128-bit product would call a helper. Exact.
#[inline(always)]
pub(crate) const fn mul_high(a: u64, b: u64) -> u64 {
    let (ah, al, bh, bl) = (a >> 32, a & 0xffff_ffff, b >> 32, b & 0xffff_ffff);
    let low = al * bl;
    let mid1 = ah * bl;
    let mid2 = al * bh;
    let carry = ((low >> 32) + (mid1 & 0xffff_ffff) + (mid2 & 0xffff_ffff)) >> 32;
    ah * bh + (mid1 >> 32) + (mid2 >> 32) + carry
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The division-free constructor gives what 64-bit division gives.
    #[test]
    fn span_constants_match_64_bit_division() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let ns = (1..3000u32).chain([u32::MAX, u32::MAX - 1, 1 << 31, (1 << 31) + 1, (1 << 24) - 1, 1 << 24]);
        let ns = ns.chain((0..3000).map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x as u32).max(1)
        }));
        for n in ns {
            let s = Span::new(n).unwrap();
            let wide = 1u64 << 32;
            assert_eq!(s.recip, u64::MAX / n as u64, "n = {n}");
            assert_eq!(s.step, [(wide / n as u64) as u32, (wide % n as u64) as u32], "n = {n}");
        }
    }
}
