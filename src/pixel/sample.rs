//! Sampling: a pixel's 2D and 1D samples, and the stratified prefixes inside a pixel.

use super::*;

impl<'a> PixelSampler<'a> {
    /// Sample `index` of `pixel` for dimension pair `pair`, in the pixel's
    /// own `[0, 1)²` (add the pixel's corner for image-plane coordinates).
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::BALANCED;
    /// use bluegrid::pixel::{PixelError, PixelSampler};
    /// let s = PixelSampler::new(&BALANCED, [4, 4], 4, 9).unwrap();
    /// // The 4 samples of a pixel: one per quadrant.
    /// let mut quadrants: Vec<_> =
    ///     (0..4).map(|i| s.sample_2d([1, 2], i, 0).unwrap()).map(|[u, v]| ((u * 2.0) as u32, (v * 2.0) as u32)).collect();
    /// quadrants.sort();
    /// assert_eq!(quadrants, [(0, 0), (0, 1), (1, 0), (1, 1)]);
    /// assert_eq!(s.sample_2d([4, 0], 0, 0), Err(PixelError::PixelOutside));
    /// assert_eq!(s.sample_2d([0, 0], 4, 0), Err(PixelError::IndexOutside));
    /// # }
    /// ```
    #[inline(always)]
    pub const fn sample_2d(&self, pixel: [u32; 2], index: u32, pair: u32) -> Result<[f32; 2], PixelError> {
        if let Err(e) = self.check(pixel, index) {
            return Err(e);
        }
        let [u, v] = self.fixed_2d(pixel, index, pair);
        Ok([to_f32(u), to_f32(v)])
    }

    /// [`PixelSampler::sample_2d`] in 32-bit fixed point (value / 2³²),
    /// for a valid pixel and index; bits 7…0 (below what the f32 keeps)
    /// are not meaningful.
    #[inline(always)]
    pub(super) const fn fixed_2d(&self, pixel: [u32; 2], index: u32, pair: u32) -> [u32; 2] {
        match self.shipped {
            // Samples ≥ 1 at up to 256 spp: both lookups on the table bytes.
            Some(table) if index > 0 && self.levels <= 4 => {
                let [x, y] = pixel;
                let h = self.origin(pair);
                let (cx0, cy0) = ((h as u32).wrapping_add(x), ((h >> 32) as u32).wrapping_add(y));
                match self.levels {
                    1 => later_shipped::<1>(table, x, y, cx0, cy0, index, h),
                    2 => later_shipped::<2>(table, x, y, cx0, cy0, index, h),
                    3 => later_shipped::<3>(table, x, y, cx0, cy0, index, h),
                    _ => later_shipped::<4>(table, x, y, cx0, cy0, index, h),
                }
            }
            Some(table) => self.fixed_2d_with(&Ldbn::shipped(table), pixel, index, pair),
            None => self.fixed_2d_with(&self.ldbn, pixel, index, pair),
        }
    }

    /// The mixed window origin of `pair`.
    #[inline(always)]
    pub(super) const fn origin(&self, pair: u32) -> u64 {
        if (pair as usize) < CACHED_PAIRS {
            self.mixed[pair as usize]
        } else {
            pair_origin(self.seed, pair)
        }
    }

    /// [`PixelSampler::fixed_2d`] with `ldbn`, this sampler's table.
    #[inline(always)]
    pub(super) const fn fixed_2d_with(&self, ldbn: &Ldbn<'a>, [x, y]: [u32; 2], index: u32, pair: u32) -> [u32; 2] {
        // One mix per window: the pair's coarse origin, and (index ≥ 1) the
        // fine one mixed from it.
        let h = self.origin(pair);
        // Bits 7…0 never reach the f32 (to_f32 keeps 24 bits, and the fine
        // offsets are shifted right by l ≥ 1 below the l cell bits).
        let (cx0, cy0) = ((h as u32).wrapping_add(x), ((h >> 32) as u32).wrapping_add(y));
        if index == 0 {
            return ldbn.offsets_top(cx0, cy0, 24);
        }
        // index ≥ 1 implies spp ≥ 2, so 1 ≤ L ≤ 8. One copy per L: the
        // shifts by L are then constants (a variable shift is three µops on
        // x86 without BMI2, and a sample makes eight).
        match self.levels {
            1 => Self::later::<1>(ldbn, x, y, cx0, cy0, index, h),
            2 => Self::later::<2>(ldbn, x, y, cx0, cy0, index, h),
            3 => Self::later::<3>(ldbn, x, y, cx0, cy0, index, h),
            4 => Self::later::<4>(ldbn, x, y, cx0, cy0, index, h),
            5 => Self::later::<5>(ldbn, x, y, cx0, cy0, index, h),
            6 => Self::later::<6>(ldbn, x, y, cx0, cy0, index, h),
            7 => Self::later::<7>(ldbn, x, y, cx0, cy0, index, h),
            _ => Self::later::<8>(ldbn, x, y, cx0, cy0, index, h),
        }
    }

    /// Sample `index` ≥ 1 of pixel (x, y), whose coarse stratum is (cx0,
    /// cy0) and pair origin h, at L levels.
    #[inline(always)]
    pub(super) const fn later<const L: u32>(
        ldbn: &Ldbn<'_>,
        x: u32,
        y: u32,
        cx0: u32,
        cy0: u32,
        index: u32,
        h: u64,
    ) -> [u32; 2] {
        // Of sample 0 only its sub-cell is needed, its offsets' top L bits.
        let [a, b] = digits(index, L);
        let t = ldbn.top_bits(cx0, cy0, L);
        let (cx, cy) = (t[0] ^ a, t[1] ^ b);
        // A second origin from the first, without a second full mix: h is
        // already mixed, and the fine window is another scale.
        let f = h.rotate_left(29) ^ FINE;
        let fo = ldbn.offsets_top(
            (f as u32).wrapping_add((x << L) | cx),
            ((f >> 32) as u32).wrapping_add((y << L) | cy),
            24 - L,
        );
        [(cx << (32 - L)) | (fo[0] >> L), (cy << (32 - L)) | (fo[1] >> L)]
    }

    /// Sample `index` of `pixel` for the single dimension `dim`, in
    /// `[0, 1)`: the van der Corput sequence with a per-pixel, per-dimension
    /// digital shift, so its first 2^k values fall one in each 2^−k interval.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::BALANCED;
    /// use bluegrid::pixel::PixelSampler;
    /// let s = PixelSampler::new(&BALANCED, [8, 8], 8, 2).unwrap();
    /// let mut halves = [0; 2];
    /// for i in 0..2 {
    ///     halves[(s.sample_1d([3, 3], i, 4).unwrap() * 2.0) as usize] += 1;
    /// }
    /// assert_eq!(halves, [1, 1]);
    /// # }
    /// ```
    pub const fn sample_1d(&self, pixel: [u32; 2], index: u32, dim: u32) -> Result<f32, PixelError> {
        if let Err(e) = self.check(pixel, index) {
            return Err(e);
        }
        let key = splitmix64(self.seed ^ ONE_D ^ splitmix64(dim as u64));
        let h = splitmix64(key ^ (((pixel[1] as u64) << 32) | pixel[0] as u64));
        Ok(to_f32(index.reverse_bits() ^ h as u32))
    }
}

/// [`PixelSampler::later`] on the shipped table shape (t = 128, m = 16) at
/// L ≤ 4 levels, in scalars: sample 0's sub-cell and index's digits are
/// both the top L bits of the nibbles of a byte (the table's, and
/// [`DIGITS`]'), so one XOR of bytes gives the sub-cell, and the fine
/// lookup is [`Ldbn::offsets_top`]'s, inlined. Same bits (tested against
/// the general path).
#[inline(always)]
pub(super) const fn later_shipped<const L: u32>(
    table: &[u8; 1 << 14],
    x: u32,
    y: u32,
    cx0: u32,
    cy0: u32,
    index: u32,
    h: u64,
) -> [u32; 2] {
    // index < 4^L ≤ 256: its digits are DIGITS of its low byte.
    let c = table[stratum(cx0, cy0)] as u32 ^ DIGITS[(index & 255) as usize] as u32;
    let (cx, cy) = ((c & 0xff) >> (8 - L), (c & 15) >> (4 - L));
    let f = h.rotate_left(29) ^ FINE;
    let (fx, fy) = ((f as u32).wrapping_add((x << L) | cx), ((f >> 32) as u32).wrapping_add((y << L) | cy));
    let b = table[stratum(fx, fy)] as u32;
    let r = crate::ldbn::reverse_pair(fx & !15, fy & !15);
    let (ox, oy) = (r[0] | ((b >> 4) << 28), r[1] | (b << 28));
    [(cx << (32 - L)) | (ox >> L), (cy << (32 - L)) | (oy >> L)]
}

/// The byte of stratum (x, y) in a t = 128 table (below 2¹⁴, so no bounds
/// check).
#[inline(always)]
pub(super) const fn stratum(x: u32, y: u32) -> usize {
    (((y & 127) << 7) | (x & 127)) as usize
}
