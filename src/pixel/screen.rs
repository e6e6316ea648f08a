//! [`ScreenSampler`]: a pixel sampler whose *error image* is blue noise in
//! screen space, from an optimised tile of pixel orders.
//!
//! * **Per pixel, a net at every power-of-two prefix.** Sample j of a pixel
//!   is Sobol' point `(local·spp + π(j))` of its tile, π a nested scramble
//!   of j's digits per pixel and pair, so a pixel's first 2^m samples are
//!   an aligned block of 2^m consecutive indices: a (0, m, 2)-net in base 2
//!   (every elementary interval of area 2^−m holds one point), kept by the
//!   digital shift of the fine bits and the nested (Owen) scramble applied
//!   after.
//! * **Between pixels, an order optimised for the error.** `local` is the
//!   tile's order: a bijection of the 2^L × 2^L pixels of a tile onto its
//!   local indices, made by `table-gen screen-tile` to minimise the error
//!   image after a Gaussian blur of σ = 2 px (Belcour & Heitz 2021), summed
//!   over random edge integrands and 1, 4, 16 and 64 spp. Its start is a
//!   Morton order with per-node digit permutations (ZSobol, Ahmed & Wonka
//!   2020). Every tile has the same coarse values: the tile's ordinal moves
//!   only the bits below the 2L + log₂ spp the order and the sample fix
//!   (so sample indices differ between every two pixels, and x values
//!   too from 2 spp up).
//! * **1 spp.** A tile's 1-spp shifts ([`ScreenTile::with_one`]) flip the
//!   top bits of a pixel's one sample, optimised for the 1-spp error image
//!   (below Heitz et al. 2019's table made for 1 spp in `table-gen
//!   screen-error`).
//! * **Dimensions.** [`Dim`] d (d < [`Dim::COUNT`]) reads the tile at its
//!   own offset, 64 offsets on a rank-1 lattice at least 0.119 tile sides
//!   apart (7.6 px on the shipped 64-pixel tile): pairs are decorrelated
//!   and each is blue in screen space. [`ScreenSampler::with_frame`] moves
//!   every offset and the fine bits. [`ScreenSample::get_joint`] reads two
//!   more pairs jointly stratified with pair 0 instead (six dimensions of
//!   one Sobol' net per pixel), for a renderer's lens and light from
//!   16 spp up (`table-gen screen-error`'s 6D table).
//! * **Fixed count or progressive.** [`ScreenSampler::new`] serves the
//!   count it is built for; a prefix of it keeps the per-pixel nets but
//!   not the screen-space property. [`ScreenSampler::progressive`] is made
//!   for 2^R = 64 samples and read at any prefix: each pixel's first
//!   sample is an optimised key of the tile, so every power-of-two prefix
//!   is both a net and blue in screen space, a little less blue than the
//!   fixed count at that count (`table-gen screen-error` measures both).
//!
//! ```
//! # #[cfg(feature = "pixel-screen")] {
//! use bluegrid::pixel::{Dim, ScreenSampler, SCREEN};
//! let s = ScreenSampler::new(&SCREEN, [1920, 1080], 16, 7).unwrap().with_frame(3);
//! let sample = s.start([100, 200], 5).unwrap(); // pixel, sample index: checked once
//! let [u, v] = sample.get_2d(Dim::ALL[0]); // camera pair
//! let lens = sample.get_2d(Dim::ALL[1]);
//! let time = sample.get_1d(Dim::ALL[0]);
//! assert!((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v) && (0.0..1.0).contains(&time));
//! assert_ne!([u, v], lens);
//! # }
//! ```

use super::PixelError;
use crate::parts::{owen_scramble, sobol_dim, sobol_pascal, splitmix64, to_f32};

/// A screen tile: the optimised pixel order of a 2^L × 2^L tile and the
/// scramble keys it was optimised under. `Copy`; built from a table's
/// arrays by [`ScreenTile::new`] (the shipped ones are `const`s).
#[derive(Clone, Copy, Debug)]
pub struct ScreenTile<'a> {
    levels: u32,
    order: &'a [u16],
    keys: [u32; 2],
    /// Per pixel, which of its 2^R samples comes first (empty: none).
    first: &'a [u8],
    /// R.
    first_bits: u32,
    /// Per pixel, the 1-spp sample's digital shift: x's top bits in the
    /// low nibble, y's in the high (empty: none).
    one: &'a [u8],
    /// Bits of each shift.
    one_bits: u32,
}

impl<'a> ScreenTile<'a> {
    /// A tile of `levels` L (2^L pixels a side) whose pixel (x, y) takes
    /// local index `order[y·2^L + x]`, its samples scrambled by `keys`
    /// (x, y).
    ///
    /// ```
    /// use bluegrid::pixel::{PixelError, ScreenTile};
    /// assert!(ScreenTile::new(1, &[3, 1, 0, 2], [1, 2]).is_ok());
    /// assert_eq!(ScreenTile::new(1, &[3, 1, 1, 2], [1, 2]).err(), Some(PixelError::BadTile));
    /// assert_eq!(ScreenTile::new(9, &[0; 4], [1, 2]).err(), Some(PixelError::BadTile));
    /// ```
    pub const fn new(levels: u32, order: &'a [u16], keys: [u32; 2]) -> Result<ScreenTile<'a>, PixelError> {
        match crate::check::screen_order(order, levels) {
            Ok(()) => Ok(ScreenTile { levels, order, keys, first: &[], first_bits: 0, one: &[], one_bits: 0 }),
            Err(_) => Err(PixelError::BadTile),
        }
    }

    /// The same tile with first-sample keys, for
    /// [`ScreenSampler::progressive`]: pixel (x, y) owns 2^`bits` samples
    /// and takes sample `first[y·2^L + x]` of them first (`table-gen
    /// screen-tile` optimises them so every power-of-two prefix is blue).
    /// Refused ([`PixelError::BadTile`]): `bits` outside 1..=8, a length
    /// other than 4^L, a key ≥ 2^bits.
    ///
    /// ```
    /// use bluegrid::pixel::{PixelError, ScreenTile};
    /// let t = ScreenTile::new(1, &[3, 1, 0, 2], [1, 2]).unwrap();
    /// assert!(t.with_first(2, &[0, 3, 1, 2]).is_ok());
    /// assert_eq!(t.with_first(2, &[0, 4, 1, 2]).err(), Some(PixelError::BadTile));
    /// assert_eq!(t.with_first(2, &[0, 1]).err(), Some(PixelError::BadTile));
    /// ```
    pub const fn with_first(self, bits: u32, first: &'a [u8]) -> Result<ScreenTile<'a>, PixelError> {
        match crate::check::screen_first(first, self.levels, bits) {
            Ok(()) => Ok(ScreenTile { first, first_bits: bits, ..self }),
            Err(_) => Err(PixelError::BadTile),
        }
    }

    /// The same tile with 1-spp digital shifts, for [`ScreenSampler::new`]
    /// at 1 spp: the sample of the pixel reading tile pixel (x, y) has the
    /// top `bits` bits of x flipped by the low nibble of `one[y·2^L + x]`
    /// and those of y by its high nibble (`table-gen screen-tile`
    /// optimises them for the 1-spp error image, as Heitz et al. 2019
    /// optimise their per-pixel scrambles). Refused
    /// ([`PixelError::BadTile`]): `bits` outside 1..=4, a length other
    /// than 4^L, a nibble ≥ 2^bits.
    ///
    /// ```
    /// use bluegrid::pixel::{PixelError, ScreenTile};
    /// let t = ScreenTile::new(1, &[3, 1, 0, 2], [1, 2]).unwrap();
    /// assert!(t.with_one(2, &[0x00, 0x31, 0x13, 0x33]).is_ok());
    /// assert_eq!(t.with_one(2, &[0x04, 0, 0, 0]).err(), Some(PixelError::BadTile));
    /// assert_eq!(t.with_one(5, &[0; 4]).err(), Some(PixelError::BadTile));
    /// ```
    pub const fn with_one(self, bits: u32, one: &'a [u8]) -> Result<ScreenTile<'a>, PixelError> {
        match crate::check::screen_one(one, self.levels, bits) {
            Ok(()) => Ok(ScreenTile { one, one_bits: bits, ..self }),
            Err(_) => Err(PixelError::BadTile),
        }
    }

    /// Bits of each 1-spp shift; 0 without.
    #[must_use]
    pub const fn one_bits(&self) -> u32 {
        self.one_bits
    }

    /// The 1-spp shift byte of the tile pixel at (x, y) modulo 2^L (x's
    /// nibble low, y's high; 0 without shifts).
    #[must_use]
    pub const fn one(&self, x: u32, y: u32) -> u32 {
        let c = self.cell(x, y);
        if c < self.one.len() {
            self.one[c] as u32
        } else {
            0
        }
    }

    /// R: with first-sample keys, a pixel of a progressive sampler owns
    /// 2^R samples; 0 without.
    #[must_use]
    pub const fn first_bits(&self) -> u32 {
        self.first_bits
    }

    /// The first-sample key of the tile pixel at (x, y) modulo 2^L (0
    /// without keys).
    #[must_use]
    pub const fn first(&self, x: u32, y: u32) -> u32 {
        let c = self.cell(x, y);
        if c < self.first.len() {
            self.first[c] as u32
        } else {
            0
        }
    }

    /// L: the tile is 2^L pixels a side.
    #[must_use]
    pub const fn levels(&self) -> u32 {
        self.levels
    }

    /// The scramble keys (x, y) the order was optimised under.
    #[must_use]
    pub const fn keys(&self) -> [u32; 2] {
        self.keys
    }

    /// The local index of the tile pixel at (x, y) modulo 2^L.
    #[must_use]
    pub const fn local(&self, x: u32, y: u32) -> u32 {
        // Always inside (the constructor checked 4^L entries); the test
        // lets the compiler drop the bounds check's panic path.
        let c = self.cell(x, y);
        if c < self.order.len() {
            self.order[c] as u32
        } else {
            0
        }
    }

    /// Words of the tile's GPU storage buffer ([`ScreenTile::gpu_word`]):
    /// 4^L/2 of the order, 4^L/4 of the first-sample keys, 4^L/4 of the
    /// 1-spp shifts and 1,024 of Sobol' dimension 1's byte tables.
    #[must_use]
    pub const fn gpu_words(&self) -> usize {
        let n = 1usize << (2 * self.levels);
        n + 1024
    }

    /// Word `k` of the tile's GPU storage buffer, the layout the WGSL module
    /// of `table-gen wgsl pixel-screen` reads: the order, two u16 per word
    /// (low half first); then the first-sample keys, four u8 per word (low
    /// byte first; zeros without keys); then the 1-spp shifts, the same
    /// way; then [`crate::parts::sobol_pascal`]'s four tables of 256 words.
    /// 0 past the end.
    #[must_use]
    pub const fn gpu_word(&self, k: usize) -> u32 {
        let n = 1usize << (2 * self.levels);
        let (order, first, one) = (n / 2, n / 2 + n / 4, n);
        if k < order {
            // The constructor checked 4^L entries: always inside.
            let (i, o) = (2 * k, self.order);
            if i + 1 < o.len() {
                o[i] as u32 | (o[i + 1] as u32) << 16
            } else {
                0
            }
        } else if k < first {
            bytes_word(self.first, 4 * (k - order))
        } else if k < one {
            bytes_word(self.one, 4 * (k - first))
        } else if k < one + 1024 {
            crate::parts::pascal_word(k - one)
        } else {
            0
        }
    }

    #[inline(always)]
    const fn cell(&self, x: u32, y: u32) -> usize {
        let m = (1 << self.levels) - 1;
        (((y & m) << self.levels) | (x & m)) as usize
    }
}

/// A pair jointly stratified with pair 0 ([`ScreenSample::get_joint`]):
/// Sobol' dimensions 2k + 2 and 2k + 3 of pair 0's own sample, k <
/// [`Joint::COUNT`]. Checked once ([`Joint::new`], [`Joint::ALL`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Joint(u8);

impl Joint {
    /// Joint pairs: with pair 0, six jointly stratified dimensions.
    pub const COUNT: u32 = 2;

    /// Every joint pair.
    pub const ALL: [Joint; 2] = [Joint(0), Joint(1)];

    /// Joint pair `k`, if k < [`Joint::COUNT`].
    ///
    /// ```
    /// use bluegrid::pixel::{Joint, PixelError};
    /// assert_eq!(Joint::new(1), Ok(Joint::ALL[1]));
    /// assert_eq!(Joint::new(2), Err(PixelError::DimOutside));
    /// ```
    pub const fn new(k: u32) -> Result<Joint, PixelError> {
        if k < Joint::COUNT {
            Ok(Joint(k as u8))
        } else {
            Err(PixelError::DimOutside)
        }
    }

    /// k.
    #[must_use]
    pub const fn get(self) -> u32 {
        self.0 as u32
    }
}

/// Salts of the joint dimensions' scrambles and fine bits.
const JOINT_SALT: [u32; 4] = [0x6a09_e667, 0xbb67_ae85, 0x3c6e_f372, 0xa54f_f53a];

/// Bytes `b..b + 4` of `bytes` in one word, low byte first (0 past the
/// end).
const fn bytes_word(bytes: &[u8], b: usize) -> u32 {
    let mut w = 0;
    let mut i = 0;
    while i < 4 {
        if b + i < bytes.len() {
            w |= (bytes[b + i] as u32) << (8 * i);
        }
        i += 1;
    }
    w
}

/// A dimension slot: [`ScreenSample::get_2d`] reads pair d,
/// [`ScreenSample::get_1d`] the single dimension d, each from its own
/// tile offset. Checked once ([`Dim::new`], [`Dim::ALL`]), so the reads
/// need no `Result`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dim(u8);

impl Dim {
    /// Pairs, and single dimensions, a sampler serves: 32 of each.
    pub const COUNT: u32 = 32;

    /// Every slot, `ALL[d]` = `Dim::new(d)`.
    pub const ALL: [Dim; Dim::COUNT as usize] = {
        let mut a = [Dim(0); Dim::COUNT as usize];
        let mut d = 0;
        while d < Dim::COUNT as usize {
            a[d] = Dim(d as u8);
            d += 1;
        }
        a
    };

    /// Slot `d`, if d < [`Dim::COUNT`].
    ///
    /// ```
    /// use bluegrid::pixel::{Dim, PixelError};
    /// assert_eq!(Dim::new(3), Ok(Dim::ALL[3]));
    /// assert_eq!(Dim::new(32), Err(PixelError::DimOutside));
    /// ```
    pub const fn new(d: u32) -> Result<Dim, PixelError> {
        if d < Dim::COUNT {
            Ok(Dim(d as u8))
        } else {
            Err(PixelError::DimOutside)
        }
    }

    /// d.
    #[must_use]
    pub const fn get(self) -> u32 {
        self.0 as u32
    }
}

/// The tile offset of slot `s` (0..64), in 1/64 of a tile side: the
/// rank-1 lattice (s, 19·s mod 64), whose nearest two points are 0.119
/// sides apart (the best generator for 64 points; tested).
pub(super) const fn lattice(s: u32) -> [u32; 2] {
    [s & 63, (s.wrapping_mul(19)) & 63]
}

/// Salts of the frame offset and the fine bits.
const OFFSET: u64 = 0xa54f_f53a_5f1d_36f1;
const FINE: u64 = 0x510e_527f_ade6_82d1;

/// The sampler: a tile, a grid, a sample count (a power of two) and a
/// seed. `Copy`.
#[derive(Clone, Copy, Debug)]
pub struct ScreenSampler<'a> {
    tile: ScreenTile<'a>,
    size: [u32; 2],
    log2_spp: u32,
    /// 2L + log₂ spp: the index bits the order and the sample fix.
    bits: u32,
    /// The bits below `bits`, where tiles and frames differ.
    fine_mask: u32,
    /// Tiles per row of the offset grid.
    tiles_x: u32,
    /// The frame's offset into the tile (added to every slot's).
    frame: [u32; 2],
    /// The frame's fine bits.
    fine: [u32; 2],
    seed: u64,
    /// Made by [`ScreenSampler::progressive`]: sample j of a pixel is its
    /// sample ω(j) ⊕ ω(0) ⊕ first.
    progressive: bool,
}

impl<'a> ScreenSampler<'a> {
    /// A sampler for a `size` = [W, H] grid at `spp` samples per pixel (a
    /// power of two) over `tile`, seeded by `seed`.
    ///
    /// Refused: an empty grid ([`PixelError::EmptyGrid`]), a count that is
    /// not a power of two ([`PixelError::BadSampleCount`]), and a grid so
    /// large at that count that a sample index (tile ordinal, local index,
    /// sample) would not fit 32 bits ([`PixelError::GridTooLarge`]): two
    /// pixels would then share samples.
    ///
    /// ```
    /// # #[cfg(feature = "pixel-screen")] {
    /// use bluegrid::pixel::{PixelError, ScreenSampler, SCREEN};
    /// assert!(ScreenSampler::new(&SCREEN, [3840, 2160], 256, 1).is_ok());
    /// assert_eq!(ScreenSampler::new(&SCREEN, [0, 1], 4, 1).err(), Some(PixelError::EmptyGrid));
    /// assert_eq!(ScreenSampler::new(&SCREEN, [64, 64], 12, 1).err(), Some(PixelError::BadSampleCount));
    /// assert_eq!(ScreenSampler::new(&SCREEN, [3840, 2160], 1 << 12, 1).err(), Some(PixelError::GridTooLarge));
    /// # }
    /// ```
    pub const fn new(
        tile: &ScreenTile<'a>,
        size: [u32; 2],
        spp: u32,
        seed: u64,
    ) -> Result<ScreenSampler<'a>, PixelError> {
        if size[0] == 0 || size[1] == 0 {
            return Err(PixelError::EmptyGrid);
        }
        if !spp.is_power_of_two() {
            return Err(PixelError::BadSampleCount);
        }
        let log2_spp = spp.trailing_zeros();
        let bits = 2 * tile.levels + log2_spp;
        // Offsets add under 2 tile sides: pixels land in this many tiles.
        let side = 1u64 << tile.levels;
        // A shift, not a division: no 64-bit division helper on firmware.
        let l = tile.levels;
        let (tx, ty) = (((size[0] as u64 + 2 * side - 2) >> l) + 1, ((size[1] as u64 + 2 * side - 2) >> l) + 1);
        let ordinal_bits = 64 - (tx * ty - 1).leading_zeros();
        if bits + ordinal_bits > 32 {
            return Err(PixelError::GridTooLarge);
        }
        let s = ScreenSampler {
            tile: *tile,
            size,
            log2_spp,
            bits,
            fine_mask: if bits >= 32 { 0 } else { u32::MAX >> bits },
            tiles_x: tx as u32,
            frame: [0; 2],
            fine: [0; 2],
            seed,
            progressive: false,
        };
        Ok(s.reseeded(seed))
    }

    /// A progressive sampler for a `size` = [W, H] grid over `tile`'s
    /// first-sample keys, seeded by `seed`: made for 2^R samples per pixel
    /// (R = [`ScreenTile::first_bits`], 64 on the shipped tile), and read
    /// at any prefix. A renderer that stops after n samples has sample
    /// indices 0..n of this one sampler.
    ///
    /// * Every power-of-two prefix 2^q of a pixel is an aligned block of
    ///   its 2^R samples: a (0, q, 2)-net, as at a fixed count.
    /// * Which block holds it is the key of the tile pixel read, optimised
    ///   in screen space for every prefix at once, so each prefix's error
    ///   image is blue (`table-gen screen-error` measures them beside the
    ///   fixed counts). The seed, frame and pair move the tile under the
    ///   grid, as at a fixed count, and reorder the samples inside each
    ///   block, never the block.
    ///
    /// Refused as [`ScreenSampler::new`] at 2^R spp, and a tile without
    /// first-sample keys ([`PixelError::BadTile`]).
    ///
    /// ```
    /// # #[cfg(feature = "pixel-screen")] {
    /// use bluegrid::pixel::{Dim, ScreenSampler, SCREEN};
    /// let s = ScreenSampler::progressive(&SCREEN, [1920, 1080], 7).unwrap();
    /// assert_eq!(s.spp(), 64);
    /// // Stop after 4 samples: those 4 are a (0, 2, 2)-net of the pixel.
    /// let four: Vec<[f32; 2]> = (0..4).map(|j| s.start([10, 20], j).unwrap().get_2d(Dim::ALL[0])).collect();
    /// for k in 0..=2 {
    ///     let mut cells: Vec<u32> =
    ///         four.iter().map(|p| ((p[1] * (4 >> k) as f32) as u32) << k | (p[0] * (1 << k) as f32) as u32).collect();
    ///     cells.sort();
    ///     assert_eq!(cells, [0, 1, 2, 3]);
    /// }
    /// # }
    /// ```
    pub const fn progressive(
        tile: &ScreenTile<'a>,
        size: [u32; 2],
        seed: u64,
    ) -> Result<ScreenSampler<'a>, PixelError> {
        if tile.first_bits == 0 {
            return Err(PixelError::BadTile);
        }
        match ScreenSampler::new(tile, size, 1 << tile.first_bits, seed) {
            Ok(s) => Ok(ScreenSampler { progressive: true, ..s }),
            Err(e) => Err(e),
        }
    }

    /// Made by [`ScreenSampler::progressive`].
    #[must_use]
    pub const fn is_progressive(&self) -> bool {
        self.progressive
    }

    /// The sampler's state as the WGSL module's `ScreenState` holds it
    /// (16 u32 words, 64 bytes): size, log₂ spp, index bits, fine mask,
    /// tiles per row, frame offset, fine bits, progressive (0 or 1),
    /// levels, keys, the tile's 1-spp shift bits, a zero word. With the tile's
    /// [`ScreenTile::gpu_word`]s, a GPU computes every sample bit for bit
    /// (`table-gen`'s GPU test on lavapipe).
    #[must_use]
    pub const fn gpu_state(&self) -> [u32; 16] {
        [
            self.size[0],
            self.size[1],
            self.log2_spp,
            self.bits,
            self.fine_mask,
            self.tiles_x,
            self.frame[0],
            self.frame[1],
            self.fine[0],
            self.fine[1],
            self.progressive as u32,
            self.tile.levels,
            self.tile.keys[0],
            self.tile.keys[1],
            self.tile.one_bits,
            0,
        ]
    }

    const fn reseeded(self, seed: u64) -> ScreenSampler<'a> {
        let o = splitmix64(seed ^ OFFSET);
        let f = splitmix64(seed ^ FINE);
        let m = (1u32 << self.tile.levels) - 1;
        ScreenSampler { frame: [o as u32 & m, (o >> 32) as u32 & m], fine: [f as u32, (f >> 32) as u32], seed, ..self }
    }

    /// The same sampler for frame `frame`: every offset and every fine bit
    /// move; every property holds.
    #[must_use]
    pub const fn with_frame(self, frame: u64) -> ScreenSampler<'a> {
        self.reseeded(splitmix64(self.seed ^ splitmix64(frame ^ 0x3c6e_f372_fe94_f82b)))
    }

    /// Grid size [W, H].
    #[must_use]
    pub const fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Samples per pixel.
    #[must_use]
    pub const fn spp(&self) -> u32 {
        1 << self.log2_spp
    }

    /// Sample `index` of `pixel`, checked once: pixel inside the grid,
    /// index below the count.
    ///
    /// ```
    /// # #[cfg(feature = "pixel-screen")] {
    /// use bluegrid::pixel::{PixelError, ScreenSampler, SCREEN};
    /// let s = ScreenSampler::new(&SCREEN, [8, 8], 4, 1).unwrap();
    /// assert_eq!(s.start([8, 0], 0).err(), Some(PixelError::PixelOutside));
    /// assert_eq!(s.start([0, 0], 4).err(), Some(PixelError::IndexOutside));
    /// # }
    /// ```
    pub const fn start(&self, pixel: [u32; 2], index: u32) -> Result<ScreenSample<'_, 'a>, PixelError> {
        if pixel[0] >= self.size[0] || pixel[1] >= self.size[1] {
            Err(PixelError::PixelOutside)
        } else if index >> self.log2_spp != 0 {
            Err(PixelError::IndexOutside)
        } else {
            Ok(ScreenSample { sampler: self, pixel, index })
        }
    }

    /// The global sample index of `pixel`'s sample `index` in slot `slot`
    /// (0..64), and its tile ordinal's place: (index, ordinal << bits).
    #[inline(always)]
    pub(super) const fn global(&self, pixel: [u32; 2], index: u32, slot: u32) -> [u32; 2] {
        let [lo, high, _] = self.parts(pixel, index, slot);
        [lo, high]
    }

    /// [`ScreenSampler::global`] and the sample's digital shift: the tile
    /// pixel's 1-spp shift byte at 1 spp, else 0.
    #[inline(always)]
    const fn parts(&self, pixel: [u32; 2], index: u32, slot: u32) -> [u32; 3] {
        let l = self.tile.levels;
        let [qx, qy] = self.place(pixel, slot);
        let local = self.tile.local(qx, qy);
        let ordinal = (qy >> l) * self.tiles_x + (qx >> l);
        // bits + ordinal bits ≤ 32 (checked in `new`); at bits = 32 the
        // ordinal is 0.
        let high = ((ordinal as u64) << self.bits) as u32;
        // The sample's digits scrambled per pixel and slot, nested from the
        // top (a bit flips by a hash of the bits above it): a pixel's set
        // is unchanged and its first 2^k samples are still an aligned
        // block, but two pairs no longer pair sample j with the same cell
        // of their nets (Sobol' padding's decorrelation).
        let (j, flip) = if self.log2_spp == 0 {
            // One sample: no digits, and the tile's 1-spp shift.
            (0, self.tile.one(qx, qy))
        } else {
            let seed = local.wrapping_mul(0x9e37_79b9) ^ high ^ slot.wrapping_mul(0x85eb_ca6b) ^ self.fine[1];
            let shift = 32 - self.log2_spp;
            let j = owen_scramble(index << shift, seed) >> shift;
            if self.progressive {
                // ω(0) cancels: the first sample is the key's, and prefix
                // 2^q the aligned block holding it, whatever the seed.
                (j ^ (owen_scramble(0, seed) >> shift) ^ self.tile.first(qx, qy), 0)
            } else {
                (j, 0)
            }
        };
        [(local << self.log2_spp) | j, high, flip]
    }

    /// The tile coordinates of `pixel` in slot `slot`.
    #[inline(always)]
    const fn place(&self, pixel: [u32; 2], slot: u32) -> [u32; 2] {
        let l = self.tile.levels;
        // Offsets in 1/64 of a side; a tile under 64 pixels shares them.
        let o = lattice(slot);
        [pixel[0] + self.frame[0] + ((o[0] << l) >> 6), pixel[1] + self.frame[1] + ((o[1] << l) >> 6)]
    }

    /// Slot `slot`'s x of `pixel`'s sample `index`, 32-bit fixed point:
    /// Sobol' dimension 0 of the whole index (the ordinal lands in the fine
    /// bits), and with it the index's parts for [`ScreenSampler::y`].
    #[inline(always)]
    pub(super) const fn x(&self, pixel: [u32; 2], index: u32, slot: u32) -> (u32, [u32; 3]) {
        let parts = self.parts(pixel, index, slot);
        let [lo, high, shift] = parts;
        let salt = slot.wrapping_mul(0x9e37_79b9);
        let x = (lo | high).reverse_bits() ^ ((self.fine[0] ^ salt) & self.fine_mask);
        (owen_scramble(x, self.tile.keys[0]) ^ self.top(shift), parts)
    }

    /// A shift nibble's flip of a value's top bits.
    #[inline(always)]
    const fn top(&self, nibble: u32) -> u32 {
        // A 64-bit shift: at 0 bits it flips nothing.
        (((nibble & 15) as u64) << 32 >> self.tile.one_bits) as u32
    }

    /// The y of the sample whose index parts `x` gave: Sobol' dimension 1
    /// of the tile's part, the ordinal's bits hashed into the fine bits, so
    /// every tile has the coarse values the order was optimised on.
    #[inline(always)]
    pub(super) const fn y(&self, [lo, high, shift]: [u32; 3], slot: u32) -> u32 {
        let salt = slot.wrapping_mul(0x9e37_79b9);
        let fine = (high.reverse_bits().wrapping_mul(0x85eb_ca6b) ^ self.fine[1] ^ salt) & self.fine_mask;
        owen_scramble(sobol_pascal(lo) ^ fine, self.tile.keys[1]) ^ self.top(shift >> 4)
    }

    /// Joint pair `k`'s point of `pixel`'s sample `index`: Sobol'
    /// dimensions 2k + 2 and 2k + 3 of slot 0's own index, each with its
    /// fine bits and scramble.
    #[inline(always)]
    pub(super) const fn joint(&self, pixel: [u32; 2], index: u32, k: u32) -> [u32; 2] {
        let [lo, high, _] = self.parts(pixel, index, 0);
        let ordinal = high.reverse_bits().wrapping_mul(0x85eb_ca6b);
        let d = 2 * (k & 1);
        [self.joint_value(lo, ordinal, d), self.joint_value(lo, ordinal, d + 1)]
    }

    /// Sobol' dimension d + 2 (d < 4) of tile index `lo`, with its fine
    /// bits (from the hashed `ordinal` and the frame) and scramble.
    #[inline(always)]
    const fn joint_value(&self, lo: u32, ordinal: u32, d: u32) -> u32 {
        let salt = JOINT_SALT[(d & 3) as usize];
        let fine = (ordinal ^ self.fine[(d & 1) as usize] ^ salt) & self.fine_mask;
        owen_scramble(sobol_dim(d + 2, lo) ^ fine, self.tile.keys[(d & 1) as usize] ^ salt)
    }

    /// Slot `slot`'s point of `pixel`'s sample `index`, 32-bit fixed point.
    #[inline(always)]
    pub(super) const fn fixed(&self, pixel: [u32; 2], index: u32, slot: u32) -> [u32; 2] {
        let (x, parts) = self.x(pixel, index, slot);
        [x, self.y(parts, slot)]
    }
}

/// One sample of one pixel, checked: its dimensions read without a
/// `Result` ([`ScreenSampler::start`]).
#[derive(Clone, Copy, Debug)]
pub struct ScreenSample<'s, 'a> {
    sampler: &'s ScreenSampler<'a>,
    pixel: [u32; 2],
    index: u32,
}

impl ScreenSample<'_, '_> {
    /// Pair `dim` of this sample, in the pixel's own `[0, 1)²`.
    #[inline(always)]
    #[must_use]
    pub const fn get_2d(&self, dim: Dim) -> [f32; 2] {
        let [x, y] = self.sampler.fixed(self.pixel, self.index, dim.0 as u32);
        [to_f32(x), to_f32(y)]
    }

    /// [`ScreenSample::get_2d`] in 32-bit fixed point (value / 2³²).
    #[inline(always)]
    #[must_use]
    pub const fn get_2d_fixed(&self, dim: Dim) -> [u32; 2] {
        self.sampler.fixed(self.pixel, self.index, dim.0 as u32)
    }

    /// Joint pair `k` of this sample, in `[0, 1)²`: Sobol' dimensions 2k + 2
    /// and 2k + 3 of pair 0's own sample index, so pair 0 and the joint
    /// pairs are six jointly stratified dimensions (the first 2^m samples
    /// of a pixel are a block of Sobol's 6D net), as one Owen-scrambled 6D
    /// Sobol' sequence per pixel is. Pairs read by [`ScreenSample::get_2d`]
    /// are instead each blue in screen space and only decorrelated; a
    /// joint pair is not optimised in screen space. Which pays is the
    /// renderer's measure (docs/pixel.md).
    #[inline(always)]
    #[must_use]
    pub const fn get_joint(&self, k: Joint) -> [f32; 2] {
        let [x, y] = self.sampler.joint(self.pixel, self.index, k.0 as u32);
        [to_f32(x), to_f32(y)]
    }

    /// [`ScreenSample::get_joint`] in 32-bit fixed point.
    #[inline(always)]
    #[must_use]
    pub const fn get_joint_fixed(&self, k: Joint) -> [u32; 2] {
        self.sampler.joint(self.pixel, self.index, k.0 as u32)
    }

    /// Single dimension `dim` of this sample, in `[0, 1)`: the first
    /// coordinate of its own slot, so a pixel's first 2^m values fall one
    /// in each interval of width 2^−m.
    #[inline(always)]
    #[must_use]
    pub const fn get_1d(&self, dim: Dim) -> f32 {
        // x alone: a 1D read skips y's lookups and scramble.
        to_f32(self.sampler.x(self.pixel, self.index, Dim::COUNT + dim.0 as u32).0)
    }

    /// The global sample index of this sample in slot `dim` of pairs: its
    /// tile's ordinal above its local index and sample. Distinct for every
    /// two (pixel, index) of a sampler.
    #[must_use]
    pub const fn global_index(&self, dim: Dim) -> u32 {
        let [lo, high] = self.sampler.global(self.pixel, self.index, dim.0 as u32);
        lo | high
    }
}
