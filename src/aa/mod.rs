//! AA Patterns (thesis ch. 3): optimised, non-periodic points on the
//! integer grid, identified from the coordinates alone.
//!
//! The pattern AA(α) (Eq. 3.4–3.5) holds the grid points (x, y) whose indices
//!
//! ```text
//! dX = {(α·x + y)/2},   dY = {(α·y + x)/2}
//! ```
//!
//! both fall in the set range [0, t), t = (α − 1)/2, so it has density t².
//! Points whose index lies in the same interval between consecutive
//! thresholds (Algorithm 3.1) share an ID and hence the layout of their
//! neighbours; a table made offline (Algorithm 3.2) holds one displacement
//! per ID pair, and Algorithm 3.3 outputs every set point moved by its
//! displacement.
//!
//! **Exact indices.** α/2 is held as a 64-bit fixed-point fraction `a`
//! (value a / 2⁶⁴), so dX = a·x + 2⁶³·y with wrapping `u64` arithmetic: the
//! index of any `i64` grid point is exact — the pattern is AA(a / 2⁶³)
//! everywhere, where an `f64` evaluation loses one bit of index per bit of
//! coordinate. Along a row only one parity of x can be set (dY alternates by
//! ½ and t < ½), and between set points the index advances by one of at most
//! three known steps (the three-gap theorem for first returns), so unset
//! points cost nothing. The column ID comes from a direct bucket table.
//!
//! ```
//! # #[cfg(feature = "aa-pushpull")] {
//! use bluegrid::aa::{AaWindow, PUSHPULL};
//! // A 200×200 window of the grid far from the origin holds ≈ t²·200² points.
//! let w = AaWindow::new([-(1 << 40), 1 << 35], [200, 200]).unwrap();
//! let mut pts = [[0.0f32; 2]; 8192];
//! let n = PUSHPULL.fill_unit_f32(&w, &mut pts);
//! assert_eq!(n, PUSHPULL.count(&w));
//! assert!(pts[..n].iter().all(|p| (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1])));
//! # }
//! ```

pub mod gpu;
mod pattern;
mod walk;
mod window;

use walk::unit_scale_f32;
pub use window::{AaPoint, AaWindow};

/// Fractional bits of a stored displacement: `i16` in units of 2⁻¹² grid
/// steps, so a displacement is below 8 grid steps in each axis.
pub const FRAC_BITS: u32 = 12;

/// Largest displacement in grid steps that [`FRAC_BITS`] can express,
/// rounded up.
pub const MAX_MARGIN: i64 = 8;

/// Headroom a window keeps from the `i64` limits, in grid steps: the
/// margin plus the longest stride between set points (at most 2²⁴), so
/// the scan's coordinate arithmetic cannot overflow.
pub const HEADROOM: i64 = 1 << 25;

/// Largest window side in grid steps; relative fixed-point positions then
/// fit an `i64` with room to spare.
pub const MAX_SIDE: u64 = 1 << 40;

pub(super) const HALF: u64 = 1 << 63;
/// One grid step in displacement units, as `f64`.
pub(super) const ONE: f64 = (1u64 << FRAC_BITS) as f64;

/// Why an [`Aa`] or an [`AaWindow`] cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AaError {
    /// α is not in the open interval (1.5, 2) (or is not a number).
    AlphaOutOfRange,
    /// α is within 2⁻¹⁶/q² of a fraction p/q with q < 2¹⁶: the pattern would
    /// repeat with period 2q over windows of practical size.
    NearlyRational {
        /// Denominator of the fraction α is too close to; 0 when no such
        /// fraction was found but the gaps between a row's set points would
        /// exceed 2²³ steps (α closer to a fraction than the search sees).
        q: u32,
    },
    /// Thresholds are not strictly increasing inside (0, t).
    BadThresholds,
    /// The bucket tables do not reproduce the thresholds.
    BadBuckets,
    /// The displacement map does not hold 2·N² values for N IDs per axis.
    BadDisplacements,
    /// A window of zero width or height, wider than [`MAX_SIDE`], or whose
    /// corners come within [`HEADROOM`] of the `i64` limits.
    BadWindow,
}

impl core::fmt::Display for AaError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            AaError::AlphaOutOfRange => f.write_str("α must lie in the open interval (1.5, 2)"),
            AaError::NearlyRational { q: 0 } => {
                f.write_str("α is too close to a fraction: a row's set points would lie over 2^23 steps apart")
            }
            AaError::NearlyRational { q } => write!(
                f,
                "α is too close to a fraction with denominator {q}: the pattern would repeat every {} grid steps",
                2 * *q as u64
            ),
            AaError::BadThresholds => f.write_str("thresholds must increase strictly inside (0, t)"),
            AaError::BadBuckets => f.write_str("the bucket tables do not match the thresholds"),
            AaError::BadDisplacements => f.write_str("the displacement map must hold 2·N² values for N IDs per axis"),
            AaError::BadWindow => {
                f.write_str("a window needs a side in 1..=2^40 and corners 2^25 steps clear of the i64 limits")
            }
        }
    }
}

impl core::error::Error for AaError {}

/// The tables of an optimised pattern, as `table-gen aa` writes them.
#[derive(Clone, Copy, Debug)]
pub struct AaTables<'a> {
    /// The N − 1 thresholds of Algorithm 3.1 in 2⁻⁶⁴ units, sorted.
    pub thresholds: &'a [u64],
    /// Bucket width 2⁻ᵇ: at most one threshold per bucket.
    pub bucket_bits: u32,
    /// Per bucket: the ID at the bucket's lower edge.
    pub bucket_base: &'a [u16],
    /// Per bucket: the threshold inside it, or `u64::MAX` if none.
    pub bucket_thr: &'a [u64],
    /// N×N displacements `[row = ID(dY)][col = ID(dX)][x, y]` in 2⁻¹² steps.
    pub displacements: &'a [i16],
}

/// The two-bucket table of the pattern without IDs: every index has ID 0.
pub(super) const VANILLA: AaTables<'static> =
    AaTables { thresholds: &[], bucket_bits: 1, bucket_base: &[0], bucket_thr: &[u64::MAX], displacements: &[0, 0] };

/// An AA Pattern with its displacement map.
#[derive(Clone, Copy, Debug)]
pub struct Aa<'a> {
    a: u64,
    t: u64,
    ids: u16,
    tables: AaTables<'a>,
    shift: u32,
    margin: i64,
    /// The three index advances between consecutive set points of a row
    /// (Slater's theorem), ascending: `(advance, strides of 2 grid steps)`.
    steps: [(u64, u64); 3],
    /// Guaranteed minimum distance of the infinite pattern in grid steps,
    /// where known (baked tables).
    min_distance: Option<f64>,
}

/// α as a fixed-point `a = α/2 · 2⁶⁴`, from an `f64` (exactly: the scaling
/// is by a power of two).
///
/// ```
/// use bluegrid::aa::alpha_fixed;
/// assert_eq!(alpha_fixed(1.75), Ok(7 << 61));
/// assert!(alpha_fixed(2.0).is_err() && alpha_fixed(f64::NAN).is_err());
/// ```
pub const fn alpha_fixed(alpha: f64) -> Result<u64, AaError> {
    if !(alpha > 1.5 && alpha < 2.0) {
        return Err(AaError::AlphaOutOfRange);
    }
    // alpha/2 in (0.75, 1): 2^64 times it is below 2^64 and has ≤ 53 bits.
    Ok((alpha * 9_223_372_036_854_775_808.0) as u64)
}

/// Checks that α/2 = `a`/2⁶⁴ lies in (0.75, 1) and is not nearly rational
/// (see [`AaError::NearlyRational`]), by its continued fraction in exact
/// integer arithmetic.
pub const fn check_alpha(a: u64) -> Result<(), AaError> {
    match crate::check::aa_alpha(a) {
        Ok(()) => Ok(()),
        Err(f) => Err(AaError::of(f)),
    }
}

impl AaError {
    /// The error of a table fault ([`crate::check`]).
    pub(crate) const fn of(f: crate::check::Fault) -> AaError {
        use crate::check::Fault;
        match f {
            Fault::AlphaOutOfRange => AaError::AlphaOutOfRange,
            Fault::NearlyRational { q } => AaError::NearlyRational { q },
            Fault::BadThresholds => AaError::BadThresholds,
            Fault::BadDisplacements => AaError::BadDisplacements,
            _ => AaError::BadBuckets,
        }
    }
}

// Unused when no table of this sampler is enabled.
#[allow(unused_macros)]
macro_rules! aa_from_tables {
    ($t:ident) => {
        match Aa::new(
            $t::ALPHA_HALF[0],
            AaTables {
                thresholds: &$t::THRESHOLDS,
                bucket_bits: $t::BUCKET_BITS as u32,
                bucket_base: &$t::BUCKET_BASE,
                bucket_thr: &$t::BUCKET_THR,
                displacements: &$t::DISPLACEMENTS,
            },
        ) {
            Ok(p) => Ok(Aa { min_distance: Some($t::MIN_DISTANCE), ..p }),
            Err(e) => Err(e),
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/profiles_aa.rs"));
