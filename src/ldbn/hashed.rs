//! LDBN without a table: hashed chunk permutations, and the template set.

use super::{fill_with, point_f32, stratum_offsets, with_maps, Entries, Ldbn, LdbnError, Window};

/// The table-free variant of Algorithm 4.1: every chunk of m strata along a
/// column and along a row is permuted by a bijection drawn from a hash of
/// (column or row, chunk, seed). Low discrepancy with no table at all, but
/// no spectral control (white-ish within chunks).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LdbnHashed {
    seed: u32,
    m_log2: u32,
}

/// 32-bit integer hash (a murmur3-style finaliser with extra rounds).
#[inline(always)]
const fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

/// A bijection of `bits`-bit values chosen by `h`: xor and multiplication by
/// an odd number are both invertible modulo 2^bits.
#[inline(always)]
const fn permute(i: u32, h: u32, mask: u32) -> u32 {
    let i = ((i ^ h) & mask).wrapping_mul((h >> 8) | 1) & mask;
    ((i ^ (h >> 16)) & mask).wrapping_mul((h >> 24) | 1) & mask
}

impl LdbnHashed {
    /// Chunk size `m` (a power of two up to 2³¹) and a seed.
    ///
    /// ```
    /// use bluegrid::ldbn::{LdbnHashed, Window};
    /// let h = LdbnHashed::new(16, 7).unwrap();
    /// let w = Window::square([0, 0], 32).unwrap();
    /// let mut pts = [[0.0f32; 2]; 32 * 32];
    /// assert_eq!(h.fill(&w, &mut pts), Ok(1024));
    /// assert_eq!(pts[33], h.point_f32(&w, 1, 1));
    /// ```
    pub const fn new(m: u32, seed: u32) -> Result<LdbnHashed, LdbnError> {
        if !m.is_power_of_two() {
            return Err(LdbnError::NotPowerOfTwo);
        }
        Ok(LdbnHashed { seed, m_log2: m.trailing_zeros() })
    }

    /// Fixed-point offsets of stratum (x, y).
    #[inline(always)]
    #[must_use]
    pub const fn offsets(&self, x: u32, y: u32) -> [u32; 2] {
        let mask = (1u32 << self.m_log2) - 1;
        let s = self.seed;
        let hy = hash(hash(x ^ s).wrapping_add(y >> self.m_log2));
        let hx = hash(hash(y ^ s ^ 0xa5a5_a5a5).wrapping_add(x >> self.m_log2));
        stratum_offsets(x, y, permute(x & mask, hx, mask), permute(y & mask, hy, mask), mask)
    }

    /// Point `(i, j)` of `window` as `f32`, inside its stratum as
    /// [`Ldbn::point_f32`] says (NaN on a side above 2²⁴ strata).
    #[inline]
    #[must_use]
    pub const fn point_f32(&self, window: &Window, i: u32, j: u32) -> [f32; 2] {
        let [i, j] = window.wrap(i, j);
        point_f32(window, i, j, self.offsets(window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)))
    }

    /// Writes the window's points row by row; returns the count written
    /// ([`LdbnError::TooFineForF32`] on a side above 2²⁴ strata, as
    /// [`Ldbn::fill`]).
    pub fn fill(&self, window: &Window, out: &mut [[f32; 2]]) -> Result<usize, LdbnError> {
        window.check_f32()?;
        Ok(with_maps!(window, |mx, my| fill_with(window, out, mx, my, |x, y| self.offsets(x, y))))
    }
}

/// The template set P_vdC of Eq. 4.5 (m = 1: no table at all).
pub const PVDC: Ldbn<'static> = match Ldbn::new(Entries::Nibbles(&[0]), 1, 1) {
    Ok(l) => l,
    Err(_) => panic!("P_vdC parameters are valid"),
};
