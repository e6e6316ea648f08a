//! A stateless pixel sampler for renderers: `sample_2d(pixel, index, pair)`
//! on any W×H grid at any sample count per pixel, in the shape of pbrt-v4's
//! `Sampler::Get2D`, with a per-frame reseed.
//!
//! * **Between pixels, sample 0 is LDBN.** Sample 0 of every pixel is the
//!   LDBN point of that pixel's stratum in a W×H window at a seeded random
//!   origin: at 1 spp the image's samples are one low-discrepancy
//!   blue-noise set, so the error is blue noise.
//! * **Inside a pixel, every power-of-two prefix is stratified.** With L
//!   levels (4^L ≥ spp), sample i lies in sub-cell (t ⊕ a(i)) of the
//!   2^L × 2^L grid of the pixel, where t is sample 0's sub-cell and a(i)
//!   reads i's base-4 digits, lowest first, as the top bits of the cell
//!   (digit 0, 1, 2, 3 → quadrant (0,0), (1,1), (1,0), (0,1)). So the first
//!   4^m samples hold one point in each cell of the 2^m × 2^m grid, and the
//!   first 2·4^m one in each cell of the 2^(m+1) × 2^m and the 2^m × 2^(m+1)
//!   grids; a renderer that stops early keeps a stratified prefix. Inside
//!   its sub-cell sample i takes the offsets of the LDBN point of a second,
//!   finer window (W·2^L × H·2^L strata). Only sample 0's blue noise
//!   between pixels is tested.
//! * **Pairs are decorrelated** (pbrt's padding): each dimension pair seeds
//!   its own window origins. [`PixelSampler::with_frame`] reseeds everything
//!   for the next frame.
//! * **The odd dimension**: [`PixelSampler::sample_1d`] is a per-pixel,
//!   per-dimension digitally shifted van der Corput sequence, stratified for
//!   every power-of-two prefix.
//!
//! ```
//! # #[cfg(feature = "ldbn-balanced")] {
//! use bluegrid::ldbn::BALANCED;
//! use bluegrid::pixel::PixelSampler;
//! let sampler = PixelSampler::new(&BALANCED, [1920, 1080], 16, 7).unwrap();
//! let frame = sampler.with_frame(3);
//! let [u, v] = frame.sample_2d([100, 200], 5, 0).unwrap(); // pixel, sample, pair
//! assert!((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v));
//! let lens = frame.sample_2d([100, 200], 5, 1).unwrap(); // another pair
//! assert_ne!([u, v], lens);
//! # }
//! ```

use crate::ldbn::Ldbn;
use crate::parts::{splitmix64, to_f32};

/// Why a pixel sampler could not be built or could not sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelError {
    /// A grid side of 0.
    EmptyGrid,
    /// Samples per pixel must be in 1..=[`PixelSampler::MAX_SPP`].
    BadSampleCount,
    /// W·2^L or H·2^L (L levels for the sample count) exceeds 2³², so
    /// pixels would share strata.
    GridTooLarge,
    /// The pixel lies outside the grid.
    PixelOutside,
    /// The sample index is not below the sample count.
    IndexOutside,
}

impl core::fmt::Display for PixelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            PixelError::EmptyGrid => "a pixel grid needs a width and a height of at least 1",
            PixelError::BadSampleCount => "samples per pixel must be between 1 and 65,536",
            PixelError::GridTooLarge => "the grid times the per-pixel subdivision exceeds 2^32 strata per side",
            PixelError::PixelOutside => "the pixel lies outside the grid",
            PixelError::IndexOutside => "the sample index is not below the samples per pixel",
        })
    }
}

impl core::error::Error for PixelError {}

/// The sampler: an LDBN table, a grid, a sample count and a seed. `Copy`.
#[derive(Clone, Copy, Debug)]
pub struct PixelSampler<'a> {
    ldbn: Ldbn<'a>,
    size: [u32; 2],
    spp: u32,
    levels: u32,
    seed: u64,
    /// The mixed window origins of pairs 0…3 (camera, lens, light, BSDF in
    /// a path tracer), so those pairs skip the per-call mix.
    mixed: [u64; CACHED_PAIRS],
    /// `ldbn`'s table when it has the shipped shape (t = 128, m = 16), for
    /// a path with its sizes as constants.
    shipped: Option<&'a [u8; 1 << 14]>,
}

/// Pairs whose window origins [`PixelSampler`] mixes once, up front.
const CACHED_PAIRS: usize = 4;

/// The mixed window origin of `pair` under `seed`.
const fn pair_origin(seed: u64, pair: u32) -> u64 {
    splitmix64(seed ^ (pair as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

/// [`pair_origin`] of the cached pairs.
const fn mix_pairs(seed: u64) -> [u64; CACHED_PAIRS] {
    let mut m = [0; CACHED_PAIRS];
    let mut p = 0;
    while p < CACHED_PAIRS {
        m[p] = pair_origin(seed, p as u32);
        p += 1;
    }
    m
}

/// Salts that keep the coarse window, the fine window, the 1D sequence and
/// frames apart when they are derived from one seed.
const FINE: u64 = 0x6a09_e667_f3bc_c908;
const ONE_D: u64 = 0xbb67_ae85_84ca_a73b;
const FRAME: u64 = 0x3c6e_f372_fe94_f82b;

/// (a, b): the sub-cell offsets of sample `i` on a 2^levels grid, digit k of
/// i (base 4, lowest first) giving bit levels − 1 − k; digit d adds
/// (d ⊕ d/2, d) mod 2 (quadrant (0,0), (1,1), (1,0), (0,1)). The loop, for
/// [`DIGITS`] and the tests.
const fn digits_by_loop(i: u32, levels: u32) -> [u32; 2] {
    let (mut a, mut b, mut k) = (0, 0, 0);
    while k < levels {
        let d = (i >> (2 * k)) & 3;
        a |= ((d ^ (d >> 1)) & 1) << (levels - 1 - k);
        b |= (d & 1) << (levels - 1 - k);
        k += 1;
    }
    [a, b]
}

/// [`digits_by_loop`] of every byte at 4 levels, as a·16 + b.
const DIGITS: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut v = 0;
    while v < 256 {
        let [a, b] = digits_by_loop(v as u32, 4);
        t[v] = (a * 16 + b) as u8;
        v += 1;
    }
    t
};

/// [`digits_by_loop`] for i < 4^levels, 1 ≤ levels ≤ 8, by two lookups: the
/// low byte's four digits are the top four of the 8-level offsets, the
/// high byte's the next four.
#[inline(always)]
const fn digits(i: u32, levels: u32) -> [u32; 2] {
    let (lo, hi) = (DIGITS[(i & 255) as usize] as u32, DIGITS[((i >> 8) & 255) as usize] as u32);
    let drop = 8u32.wrapping_sub(levels) & 7;
    [((lo & 0xf0) | (hi >> 4)) >> drop, (((lo & 15) << 4) | (hi & 15)) >> drop]
}

impl<'a> PixelSampler<'a> {
    /// The largest sample count per pixel: 4⁸ (8 levels of subdivision).
    pub const MAX_SPP: u32 = 1 << 16;

    /// A sampler for a `size` = [W, H] grid with `spp` samples per pixel
    /// from the LDBN table `ldbn`.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::BALANCED;
    /// use bluegrid::pixel::{PixelError, PixelSampler};
    /// assert!(PixelSampler::new(&BALANCED, [640, 480], 8, 1).is_ok());
    /// assert_eq!(PixelSampler::new(&BALANCED, [0, 480], 8, 1).err(), Some(PixelError::EmptyGrid));
    /// assert_eq!(PixelSampler::new(&BALANCED, [640, 480], 0, 1).err(), Some(PixelError::BadSampleCount));
    /// assert_eq!(PixelSampler::new(&BALANCED, [u32::MAX, 1], 4, 1).err(), Some(PixelError::GridTooLarge));
    /// # }
    /// ```
    pub const fn new(ldbn: &Ldbn<'a>, size: [u32; 2], spp: u32, seed: u64) -> Result<PixelSampler<'a>, PixelError> {
        if size[0] == 0 || size[1] == 0 {
            return Err(PixelError::EmptyGrid);
        }
        if spp == 0 || spp > Self::MAX_SPP {
            return Err(PixelError::BadSampleCount);
        }
        // L = ⌈log₄ spp⌉.
        let levels = (32 - (spp - 1).leading_zeros()).div_ceil(2);
        if (size[0] as u64) << levels > 1 << 32 || (size[1] as u64) << levels > 1 << 32 {
            return Err(PixelError::GridTooLarge);
        }
        Ok(PixelSampler { ldbn: *ldbn, size, spp, levels, seed, mixed: mix_pairs(seed), shipped: ldbn.shipped_table() })
    }

    /// The same sampler reseeded for frame `frame`: every sample changes,
    /// every property holds.
    #[must_use]
    pub const fn with_frame(self, frame: u64) -> PixelSampler<'a> {
        let seed = splitmix64(self.seed ^ splitmix64(frame ^ FRAME));
        PixelSampler { seed, mixed: mix_pairs(seed), ..self }
    }

    /// Grid size [W, H].
    #[must_use]
    pub const fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Samples per pixel.
    #[must_use]
    pub const fn spp(&self) -> u32 {
        self.spp
    }

    const fn check(&self, pixel: [u32; 2], index: u32) -> Result<(), PixelError> {
        if pixel[0] >= self.size[0] || pixel[1] >= self.size[1] {
            Err(PixelError::PixelOutside)
        } else if index >= self.spp {
            Err(PixelError::IndexOutside)
        } else {
            Ok(())
        }
    }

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
    const fn fixed_2d(&self, pixel: [u32; 2], index: u32, pair: u32) -> [u32; 2] {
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
    const fn origin(&self, pair: u32) -> u64 {
        if (pair as usize) < CACHED_PAIRS {
            self.mixed[pair as usize]
        } else {
            pair_origin(self.seed, pair)
        }
    }

    /// [`PixelSampler::fixed_2d`] with `ldbn`, this sampler's table.
    #[inline(always)]
    const fn fixed_2d_with(&self, ldbn: &Ldbn<'a>, [x, y]: [u32; 2], index: u32, pair: u32) -> [u32; 2] {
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
    const fn later<const L: u32>(ldbn: &Ldbn<'_>, x: u32, y: u32, cx0: u32, cy0: u32, index: u32, h: u64) -> [u32; 2] {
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
const fn later_shipped<const L: u32>(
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
const fn stratum(x: u32, y: u32) -> usize {
    (((y & 127) << 7) | (x & 127)) as usize
}

#[cfg(test)]
mod tests {
    /// The lookups agree with the loop for every index of every level.
    #[test]
    fn digits_by_lookup_equal_the_loop() {
        for levels in 1..=8 {
            for i in 0..1u32 << (2 * levels) {
                assert_eq!(super::digits(i, levels), super::digits_by_loop(i, levels), "i = {i}, L = {levels}");
            }
        }
    }

    /// The path over the shipped table shape, whose sizes are constants,
    /// gives the bits of the general path: every level count, cached and
    /// other pairs, frames, and grids up to the 2³² strata limit.
    #[test]
    #[cfg(feature = "ldbn-balanced")]
    fn shipped_path_equals_the_general_path() {
        use super::PixelSampler;
        use crate::ldbn::BALANCED;
        let mut k = 12_345u32;
        let mut next = || {
            k = k.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
            k
        };
        for (size, spp) in [
            ([1920, 1080], 1),
            ([1920, 1080], 2),
            ([7, 3], 5),
            ([640, 480], 16),
            ([33, 65], 1000),
            ([1 << 16, 9], 1 << 16),
            ([(u32::MAX >> 4) + 1, 1], 256),
        ] {
            for frame in [0, 1, u64::MAX] {
                let s = PixelSampler::new(&BALANCED, size, spp, 0xdead_beef).unwrap().with_frame(frame);
                assert!(s.shipped.is_some());
                let general = PixelSampler { shipped: None, ..s };
                for _ in 0..2000 {
                    let pixel = [next() % size[0], next() % size[1]];
                    let (index, pair) = (next() % spp, next() % 7);
                    assert_eq!(
                        s.sample_2d(pixel, index, pair),
                        general.sample_2d(pixel, index, pair),
                        "{size:?} spp {spp} {pixel:?} {index} {pair}"
                    );
                }
                let last = [size[0] - 1, size[1] - 1];
                assert_eq!(s.sample_2d(last, spp - 1, 3), general.sample_2d(last, spp - 1, 3));
            }
        }
    }
}
