//! The grid layer every sampler family shares: a [`Window`] of strata at
//! any `u32` origin, each axis's fixed-point map into the unit interval
//! (`span`), the batched axis maps of the fills (`map`) and destination
//! rectangles (`rect`). LDBN samples it directly; ART's uniform sampling
//! and the pixel sampler lay their points on it.
//!
//! ```
//! use bluegrid::grid::{GridError, Window};
//! let w = Window::new([u32::MAX - 3, 0], [1920, 1080]).unwrap(); // wraps after 4 columns
//! assert_eq!(w.len(), 1920 * 1080);
//! assert_eq!(Window::new([0, 0], [0, 5]), Err(GridError::EmptyWindow));
//! ```

pub(crate) mod map;
pub(crate) mod rect;
pub(crate) mod span;

pub use rect::Rect;
pub(crate) use span::Span;

/// Why a [`Window`] or a [`Rect`] cannot be made, or a rectangle cannot
/// take a window. Each sampler family's error converts from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridError {
    /// A window of zero strata.
    EmptyWindow,
    /// A rectangle whose origin, width or height is not finite, whose width
    /// or height is not positive, or whose far edge overflows f32.
    BadRect,
    /// A rectangle too small for f32 to give every stratum of the window its
    /// own value (see [`crate::ldbn::Ldbn::fill_rect`]).
    RectTooFine,
    /// A window with more than 2²⁴ strata on a side, which f32 cannot
    /// resolve ([`Window::resolves_f32`]): use the fixed-point or f64 path.
    TooFineForF32,
}

impl core::fmt::Display for GridError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            GridError::EmptyWindow => "a window needs at least one stratum",
            GridError::BadRect => {
                "a rectangle needs a finite origin, a positive finite width and height, and a far edge below f32::MAX"
            }
            GridError::RectTooFine => "the rectangle holds fewer f32 steps per axis than the window has strata",
            GridError::TooFineForF32 => {
                "a window side above 2^24 strata has strata with no f32 inside: use the fixed-point or f64 path"
            }
        })
    }
}

impl core::error::Error for GridError {}

/// A W×H block of strata of the infinite set, and an optional toroidal
/// (Cranley–Patterson) shift of the unit square it is mapped to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    pub(crate) origin: [u32; 2],
    /// Width and height, each with its fixed-point mapping.
    pub(crate) span: [Span; 2],
    pub(crate) shift: [u32; 2],
}

use crate::parts::splitmix64 as splitmix;

impl Window {
    /// `size[0]`×`size[1]` (W×H) strata starting at stratum `origin`;
    /// indices wrap at 2³², so a window may straddle the wrap. A side of 0
    /// is [`GridError::EmptyWindow`]. Either side may be any size: a
    /// 1920×1080 pixel grid is one window, one point per pixel.
    ///
    /// ```
    /// use bluegrid::grid::GridError;
    /// use bluegrid::ldbn::Window; // the grid's, re-exported
    /// let w = Window::new([u32::MAX - 3, 0], [1920, 1080]).unwrap(); // wraps after 4 columns
    /// assert_eq!((w.size(), w.len()), ([1920, 1080], 1920 * 1080));
    /// assert_eq!(Window::new([0, 0], [0, 5]), Err(GridError::EmptyWindow));
    /// ```
    pub const fn new(origin: [u32; 2], size: [u32; 2]) -> Result<Window, GridError> {
        match (Span::new(size[0]), Span::new(size[1])) {
            (Some(x), Some(y)) => Ok(Window { origin, span: [x, y], shift: [0, 0] }),
            _ => Err(GridError::EmptyWindow),
        }
    }

    /// A `side`×`side` window at `origin`.
    ///
    /// ```
    /// use bluegrid::ldbn::Window;
    /// assert_eq!(Window::square([3, 4], 64), Window::new([3, 4], [64, 64]));
    /// ```
    pub const fn square(origin: [u32; 2], side: u32) -> Result<Window, GridError> {
        Window::new(origin, [side, side])
    }

    /// A window at a seeded random origin of the infinite set: the preferred
    /// randomisation for integration (thesis §4.5.3). Every such window is
    /// stratified; it is exactly Latin only when aligned (see
    /// [`Window::random_aligned`]). Unaligned origins matter: aligned windows
    /// of a size near the table period all see the same table entries, so
    /// realisations barely differ.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let (a, b) = (Window::random(1, [32, 32]).unwrap(), Window::random(2, [32, 32]).unwrap());
    /// assert_ne!(a.origin(), b.origin());
    /// assert_eq!(a, Window::random(1, [32, 32]).unwrap()); // deterministic from the seed
    /// assert_ne!(PUSHPULL.point_f32(&a, 0, 0), PUSHPULL.point_f32(&b, 0, 0));
    /// # }
    /// ```
    pub const fn random(seed: u64, size: [u32; 2]) -> Result<Window, GridError> {
        let h = splitmix(seed);
        Window::new([h as u32, (h >> 32) as u32], size)
    }

    /// A random origin rounded down, per axis, to a multiple of the side
    /// when that side is a power of two. Such a window is stratified, and
    /// exactly Latin when it is square, a power of two and at least the
    /// sampler's chunk size m (see [`Ldbn::is_latin`](crate::ldbn::Ldbn::is_latin)); below m a chunk's
    /// permutation is cut, and the window is Latin only by chance.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::random_aligned(42, [64, 64]).unwrap();
    /// assert_eq!(w.origin()[0] % 64, 0);
    /// assert!(PUSHPULL.is_latin(&w));
    /// assert!(!PUSHPULL.is_latin(&Window::random_aligned(42, [4, 4]).unwrap())); // m = 8
    /// # }
    /// ```
    pub const fn random_aligned(seed: u64, size: [u32; 2]) -> Result<Window, GridError> {
        let h = splitmix(seed);
        let mut origin = [h as u32, (h >> 32) as u32];
        let mut k = 0;
        while k < 2 {
            if size[k].is_power_of_two() {
                origin[k] &= !(size[k] - 1);
            }
            k += 1;
        }
        Window::new(origin, size)
    }

    /// The same window with a seeded Cranley–Patterson shift: the unit square
    /// is shifted toroidally by a random vector (stratification of the
    /// shifted set is only toroidal).
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([0, 0], 16).unwrap();
    /// let p = PUSHPULL.point_f64(&w.with_shift(9), 3, 4);
    /// assert!(p[0] < 1.0 && p[1] < 1.0 && p != PUSHPULL.point_f64(&w, 3, 4));
    /// # }
    /// ```
    pub const fn with_shift(self, seed: u64) -> Window {
        let h = splitmix(seed ^ 0x5bd1_e995_5bd1_e995);
        Window { shift: [h as u32, (h >> 32) as u32], ..self }
    }

    /// Strata per axis, `[width, height]`.
    pub const fn size(&self) -> [u32; 2] {
        [self.span[0].n.get(), self.span[1].n.get()]
    }

    /// First stratum.
    pub const fn origin(&self) -> [u32; 2] {
        self.origin
    }

    /// Number of points, width × height.
    pub const fn len(&self) -> u64 {
        self.span[0].n.get() as u64 * self.span[1].n.get() as u64
    }

    /// Never true: a window holds at least one stratum.
    pub const fn is_empty(&self) -> bool {
        false
    }

    /// Column and row indices taken modulo the window, so that position and
    /// stratum agree for any index.
    #[inline(always)]
    pub(crate) const fn wrap(&self, i: u32, j: u32) -> [u32; 2] {
        [self.span[0].wrap(i), self.span[1].wrap(j)]
    }

    /// Whether f32 can give every stratum of this window a value inside
    /// it: both sides at most 2²⁴ strata (a stratum then spans at least one
    /// multiple of 2⁻²⁴). The f32 paths refuse other windows
    /// ([`GridError::TooFineForF32`], NaN from a `point_f32`); the fixed-point
    /// and f64 paths serve every window.
    ///
    /// ```
    /// use bluegrid::grid::Window;
    /// assert!(Window::new([0, 0], [1 << 24, 1080]).unwrap().resolves_f32());
    /// assert!(!Window::new([0, 0], [(1 << 24) + 1, 1080]).unwrap().resolves_f32());
    /// ```
    #[must_use]
    pub const fn resolves_f32(&self) -> bool {
        let max = map::MAX_F32_SIDE;
        self.span[0].n.get() <= max && self.span[1].n.get() <= max
    }

    /// [`GridError::TooFineForF32`] unless [`Window::resolves_f32`].
    pub(crate) const fn check_f32(&self) -> Result<(), GridError> {
        if self.resolves_f32() {
            Ok(())
        } else {
            Err(GridError::TooFineForF32)
        }
    }

    /// Both axes a power of two: `Some([k_x, k_y])`.
    pub(crate) const fn log2(&self) -> Option<[u32; 2]> {
        match (self.span[0].log2, self.span[1].log2) {
            (Some(a), Some(b)) => Some([a, b]),
            _ => None,
        }
    }
}
