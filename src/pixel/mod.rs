//! Stateless pixel samplers for renderers, in the shape of pbrt-v4's
//! `Sampler`: a sample of a pixel, then its dimension pairs.
//!
//! * [`ScreenSampler`] (feature `pixel-screen`): the one to use when the
//!   error image should be blue noise in screen space. A fixed
//!   power-of-two count; every pixel's samples are a (0, m, 2)-net at every
//!   power-of-two prefix; pixels ordered by an optimised tile. Below
//!   ZSobol's blurred error at 1 to 16 spp and level at 64 (`table-gen screen-error`,
//!   docs/pixel.md). Checked once per sample ([`ScreenSampler::start`]),
//!   its dimensions read without a `Result`.
//! * [`PixelSampler`]: any W×H grid at any count from 1 to 65,536, every
//!   power-of-two prefix stratified inside the pixel; its error is *not*
//!   blue in screen space.
//!
//! `PixelSampler` in detail:
//!
//! * **Between pixels, sample 0 is LDBN.** Sample 0 of every pixel is the
//!   LDBN point of that pixel's stratum in a W×H window at a seeded random
//!   origin: at 1 spp the image's sample positions are one low-discrepancy
//!   blue-noise set. The *error image* is not blue noise in screen space
//!   (measured by `table-gen screen-error`: at 1 spp its blurred error is
//!   above white noise's; docs/pixel.md).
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

mod sample;
mod screen;
#[cfg(test)]
mod tests;
pub use screen::{Dim, Joint, ScreenSample, ScreenSampler, ScreenTile};

/// Builds a [`ScreenTile`] from a generated table module (build.rs's
/// `const`s), with the check build.rs made.
#[allow(unused_macros)] // with no screen profile compiled in
macro_rules! screen_from_tables {
    ($t:ident) => {
        match ScreenTile::new($t::LEVELS as u32, &$t::ORDER, [$t::KEY_X as u32, $t::KEY_Y as u32]) {
            Ok(tile) => match tile.with_first($t::FIRST_BITS as u32, &$t::FIRST) {
                Ok(tile) => tile.with_one($t::ONE_BITS as u32, &$t::ONE),
                Err(e) => Err(e),
            },
            Err(e) => Err(e),
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/profiles_pixel.rs"));

/// Why a pixel sampler could not be built or could not sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PixelError {
    /// A grid side of 0.
    EmptyGrid,
    /// Samples per pixel must be in 1..=[`PixelSampler::MAX_SPP`].
    BadSampleCount,
    /// W·2^L or H·2^L (L levels for the sample count) exceeds 2³², so
    /// pixels would share strata; for a [`ScreenSampler`], a sample index
    /// would not fit 32 bits.
    GridTooLarge,
    /// The pixel lies outside the grid.
    PixelOutside,
    /// The sample index is not below the sample count.
    IndexOutside,
    /// A dimension slot at or above [`Dim::COUNT`].
    DimOutside,
    /// A screen tile's order is not a bijection of its 4^L local indices,
    /// or L is outside 1..=8; its first-sample keys do not fit it; or a
    /// progressive sampler's tile has none.
    BadTile,
}

impl core::fmt::Display for PixelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            PixelError::EmptyGrid => "a pixel grid needs a width and a height of at least 1",
            PixelError::BadSampleCount => {
                "samples per pixel must be between 1 and 65,536 (a power of two for a ScreenSampler)"
            }
            PixelError::GridTooLarge => "the grid times the per-pixel subdivision exceeds 2^32 strata per side",
            PixelError::PixelOutside => "the pixel lies outside the grid",
            PixelError::IndexOutside => "the sample index is not below the samples per pixel",
            PixelError::DimOutside => "a dimension slot must be below 32",
            PixelError::BadTile => {
                "a screen tile needs 1 to 8 levels, an order that is a permutation of its 4^L indices and, \
                 to be progressive, 4^L first-sample keys below 2^bits"
            }
        })
    }
}

impl core::error::Error for PixelError {}

/// The sampler: an LDBN table, a grid, a sample count and a seed. `Copy`.
#[derive(Clone, Copy, Debug)]
pub struct PixelSampler<'a> {
    pub(super) ldbn: Ldbn<'a>,
    pub(super) size: [u32; 2],
    pub(super) spp: u32,
    pub(super) levels: u32,
    pub(super) seed: u64,
    /// The mixed window origins of pairs 0…3 (camera, lens, light, BSDF in
    /// a path tracer), so those pairs skip the per-call mix.
    pub(super) mixed: [u64; CACHED_PAIRS],
    /// `ldbn`'s table when it has the shipped shape (t = 128, m = 16), for
    /// a path with its sizes as constants.
    pub(super) shipped: Option<&'a [u8; 1 << 14]>,
}

/// Pairs whose window origins [`PixelSampler`] mixes once, up front.
pub(super) const CACHED_PAIRS: usize = 4;

/// The mixed window origin of `pair` under `seed`.
pub(super) const fn pair_origin(seed: u64, pair: u32) -> u64 {
    splitmix64(seed ^ (pair as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

/// [`pair_origin`] of the cached pairs.
pub(super) const fn mix_pairs(seed: u64) -> [u64; CACHED_PAIRS] {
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
pub(super) const FINE: u64 = 0x6a09_e667_f3bc_c908;
pub(super) const ONE_D: u64 = 0xbb67_ae85_84ca_a73b;
pub(super) const FRAME: u64 = 0x3c6e_f372_fe94_f82b;

/// (a, b): the sub-cell offsets of sample `i` on a 2^levels grid, digit k of
/// i (base 4, lowest first) giving bit levels − 1 − k; digit d adds
/// (d ⊕ d/2, d) mod 2 (quadrant (0,0), (1,1), (1,0), (0,1)). The loop, for
/// [`DIGITS`] and the tests.
pub(super) const fn digits_by_loop(i: u32, levels: u32) -> [u32; 2] {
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
pub(super) const DIGITS: [u8; 256] = {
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
pub(super) const fn digits(i: u32, levels: u32) -> [u32; 2] {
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

    pub(super) const fn check(&self, pixel: [u32; 2], index: u32) -> Result<(), PixelError> {
        if pixel[0] >= self.size[0] || pixel[1] >= self.size[1] {
            Err(PixelError::PixelOutside)
        } else if index >= self.spp {
            Err(PixelError::IndexOutside)
        } else {
            Ok(())
        }
    }
}
