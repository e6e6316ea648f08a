//! Adaptive Regular Tiles (thesis ch. 5): one sample per square tile,
//! self-similar under 4×4 subdivision, for uniform, progressive and
//! adaptive sampling from a table of about 64 KB, plus 15 visit orders
//! (491,520 bytes) that spread the samples between octaves.
//!
//! Columns and rows are identified by the 21 letters of the Thue–Morse word
//! ending at them (§5.3): an O(1) lookup from x mod 32 and two block
//! parities. A tile with ID pair P holds the point `points[P]` (32-bit fixed
//! point in the tile), its 4×4 children have the ID pairs of μ² applied to
//! both strings, and that point is exactly the point of one child (§5.5), so
//! every depth of subdivision is a valid tiling. `order[P]` ranks the
//! children (§5.6): sample i of a tile follows the base-16 digits of i from
//! the least significant, Algorithm 5.2, so the first 16ᵏ samples are the
//! full octave at depth k. Between octaves, visit orders (one per step j,
//! `visit[(j − 1)·N² + P]`) order the children that take the next sample:
//! the digits below the most significant one j walk step j's visit ranks,
//! j itself is a child rank, so sample 16ᵏ·j + m is the rank-j child of
//! the m-th depth-k cell in step j's visit order.
//!
//! ```
//! # #[cfg(feature = "art-lloydfpo")] {
//! use bluegrid::art::{ArtWindow, LLOYDFPO};
//! let w = ArtWindow::new([1 << 20, 77], [64, 64]).unwrap();
//! let mut pts = [[0.0f32; 2]; 64 * 64];
//! assert_eq!(LLOYDFPO.fill_uniform(&w, &mut pts), 4096);
//! // The first 256 samples of one tile are its depth-2 octave.
//! let p = LLOYDFPO.progressive([5, 9], 255);
//! assert!(p[0] < 1.0 && p[1] < 1.0);
//! # }
//! ```

use crate::parts::thue_morse;

mod adaptive;
mod density;
pub mod gpu;
mod multiclass;
mod postopt;
mod progressive;
mod tiles;
mod uniform;

use adaptive::{clean, Cell, MAX_VISIT, ONE_BELOW};
pub use density::{Density, FnDensity, GlobalBound, ImageDensity};
pub use multiclass::MultiClass;
pub use postopt::{PostOpt, POSTOPT_COUNTS};
pub use uniform::ArtWindow;

/// Children per axis.
pub(super) const SUB: u32 = 4;
/// Deepest level a `u32` sample index reaches: 16⁸ = 2³².
pub(super) const MAX_DEPTH: u32 = 8;

/// Most samples [`Art::adaptive`] places in one top-level tile: 16⁶. A
/// density whose bound asks for more is refused rather than walked, since
/// the walk costs about as many steps as the bound allows samples.
pub const MAX_TILE_SAMPLES: u64 = 1 << 24;

/// Why an [`Art`], an [`ArtWindow`] or a density cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArtError {
    /// A table has the wrong length for its number of IDs.
    WrongLength,
    /// A table names an ID that does not exist.
    BadId,
    /// A child order is not a permutation of 0..16, or does not start with
    /// the child that holds the tile's point.
    NotPermutation,
    /// A window of zero tiles.
    EmptyWindow,
    /// An image of zero size, or a mip-map buffer too small for it.
    BadImage,
    /// A density value that is NaN, negative or infinite.
    BadDensity,
    /// A density whose bound asks for more than [`MAX_TILE_SAMPLES`] samples
    /// in one tile.
    TooDense,
    /// A sample count per tile outside what a post-optimised table holds
    /// (1 to [`POSTOPT_COUNTS`]), or a total that no window reaches.
    CountOutOfRange,
    /// A class count a multi-class table does not hold
    /// ([`MultiClass::classes`]), or a class not below the count.
    ClassOutOfRange,
    /// A window with more than 2²⁴ tiles on a side: its tiles are narrower
    /// than f32's step below 1, so some would hold no f32 inside them.
    TooFineForF32,
}

impl ArtError {
    /// The error of a table fault ([`crate::check`]).
    pub(crate) const fn of(f: crate::check::Fault) -> ArtError {
        use crate::check::Fault;
        match f {
            Fault::BadId => ArtError::BadId,
            Fault::OrderNotPermutation { .. } | Fault::OwnChildNotFirst { .. } | Fault::VisitNotPermutation { .. } => {
                ArtError::NotPermutation
            }
            _ => ArtError::WrongLength,
        }
    }
}

impl core::fmt::Display for ArtError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ArtError::WrongLength => "an ART table has the wrong length for its number of IDs",
            ArtError::BadId => "an ART table names an ID that does not exist",
            ArtError::NotPermutation => "a child order is not a permutation of 0..16 starting at the point's child",
            ArtError::EmptyWindow => "a window needs at least one tile per side",
            ArtError::BadImage => "an image needs a positive size and a mip-map buffer of ImageDensity::buffer_len",
            ArtError::BadDensity => "density values must be finite and non-negative",
            ArtError::TooDense => "the density's bound asks for more than 2^24 samples in one tile",
            ArtError::CountOutOfRange => {
                "post-optimised ART holds 1 to 15 samples per tile, in windows of at most 2^24 tiles per side"
            }
            ArtError::ClassOutOfRange => {
                "the multi-class table does not hold that many classes, or the class is not below the count"
            }
            ArtError::TooFineForF32 => "a window side above 2^24 tiles has tiles with no f32 inside",
        })
    }
}

impl core::error::Error for ArtError {}

/// The tables of an ART tile set, as `table-gen art` writes them.
#[derive(Clone, Copy, Debug)]
pub struct ArtTables<'a> {
    /// 32×4: the ID of column x at `[x mod 32][2·T(q−1) + T(q)]`, q = x/32.
    pub column_ids: &'a [u8],
    /// The column IDs of the periodic optimisation torus (T's first P
    /// letters, wrapped): the periodic variant of the tiling.
    pub torus_ids: &'a [u8],
    /// N×4: the child column IDs of each column ID, left to right.
    pub kids: &'a [u8],
    /// N²×2: the point of each ID pair `row·N + col` in its tile.
    pub points: &'a [u32],
    /// N²: the child order of each ID pair, rank r in nibble r, child
    /// `cy·4 + cx`.
    pub order: &'a [u64],
    /// L·N² (L = 0..=15): the visit orders of each ID pair's children
    /// between octaves, which child takes its j-th sample first once all
    /// hold j (j ≥ 1), visit rank v in nibble v, child `cy·4 + cx`. Order ℓ
    /// of pair P at ℓ·N² + P serves step j = ℓ + 1, the last one every later
    /// step too. Empty (L = 0): the child orders serve as visit orders, as
    /// in the thesis (a smaller table, a worse spread between octaves).
    pub visit: &'a [u64],
}

/// An ART tile set.
#[derive(Clone, Copy, Debug)]
pub struct Art<'a> {
    t: ArtTables<'a>,
    n: usize,
    /// Visit orders per pair, L.
    levels: usize,
    /// Guaranteed minimum distance of uniform sampling in tiles, where known.
    min_distance: Option<f64>,
}

/// The ID of column `x` by the 32×4 table of §5.3 (`[x mod 32][2·T(q−1) +
/// T(q)]`, q = x/32): two parities and a lookup; 0 for an entry that
/// names no ID below `n` (combinations that never occur).
#[inline]
pub(super) fn column_id_in(table: &[u8], n: usize, x: u32) -> usize {
    let q = x >> 5;
    let p = 2 * thue_morse(q.wrapping_sub(1) & (u32::MAX >> 5)) + thue_morse(q);
    let id = table.get((4 * (x & 31) + p) as usize).copied().unwrap_or(0) as usize;
    if id < n {
        id
    } else {
        0
    }
}

// Unused when no table of this sampler is enabled.
#[allow(unused_macros)]
macro_rules! art_from_tables {
    ($t:ident) => {
        match Art::new(ArtTables {
            column_ids: &$t::COLUMN_IDS,
            torus_ids: &$t::TORUS_IDS,
            kids: &$t::KIDS,
            points: &$t::POINTS,
            order: &$t::ORDER,
            visit: &$t::VISIT,
        }) {
            Ok(a) => Ok(Art { min_distance: Some($t::MIN_DISTANCE), ..a }),
            Err(e) => Err(e),
        }
    };
}

// Unused when the post-optimised table is not enabled.
#[allow(unused_macros)]
macro_rules! postopt_from_tables {
    ($t:ident, $base:ident) => {
        PostOpt::new($base, &$t::LOCATIONS)
    };
}

// Unused when the multi-class table is not enabled.
#[allow(unused_macros)]
macro_rules! multiclass_from_tables {
    ($t:ident) => {
        MultiClass::new(&$t::COLUMN_IDS, $t::IDS as usize, $t::CLASSES as u32, &$t::LOCATIONS)
    };
}

include!(concat!(env!("OUT_DIR"), "/profiles_art.rs"));
