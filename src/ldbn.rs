//! Low-Discrepancy Blue Noise (thesis ch. 4, appendices A–B).
//!
//! The infinite stratified set of Eq. 4.9: stratum (X, Y) holds the point
//!
//! ```text
//! ( X + φ(Y − Y mod m + L_Y),  Y + φ(X − X mod m + L_X) ),   (L_X, L_Y) = T(X mod t, Y mod t)
//! ```
//!
//! where φ is the base-2 radical inverse (a 32-bit bit reversal) and T is a
//! t×t table of per-chunk permutations made offline (Algorithm 4.2) so the
//! set follows a blue-noise reference while every column's x offsets and
//! every row's y offsets stay a chunk-wise permuted van der Corput sequence,
//! hence low discrepancy (Appendix A). A point costs one table lookup and
//! two bit reversals.
//!
//! An n×n [`Window`] of strata at any origin is mapped into the unit square
//! in 32-bit fixed point, then narrowed to `f32`/`f64` by truncation, so a
//! coordinate is never 1.0.
//!
//! ```
//! # #[cfg(feature = "ldbn-pushpull")] {
//! use bluegrid::ldbn::{Window, PUSHPULL};
//! let w = Window::square([0, 0], 64).unwrap();
//! let mut pts = [[0.0f32; 2]; 64 * 64];
//! assert_eq!(PUSHPULL.fill(&w, &mut pts), 4096);
//! assert!(pts.iter().all(|p| p[0] < 1.0 && p[1] < 1.0));
//! # }
//! ```

use crate::parts::{to_f32, to_f64};
use core::num::NonZeroU32;

pub mod gpu;

/// Why an [`Ldbn`], a [`Window`] or a [`Rect`] cannot be made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LdbnError {
    /// t or m is not a power of two.
    NotPowerOfTwo,
    /// m exceeds t, or m exceeds 256 (8 bits per axis).
    ChunkTooLarge,
    /// The table does not hold t² entries.
    WrongLength,
    /// Some column or row chunk of the table is not a permutation of 0..m.
    NotPermutation,
    /// A window of zero strata.
    EmptyWindow,
    /// A rectangle whose origin, width or height is not finite, whose width
    /// or height is not positive, or whose far edge overflows f32.
    BadRect,
    /// A rectangle too small for f32 to give every stratum of the window its
    /// own value (see [`Ldbn::fill_rect`]).
    RectTooFine,
}

impl core::fmt::Display for LdbnError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            LdbnError::NotPowerOfTwo => "table size and chunk size must be powers of two",
            LdbnError::ChunkTooLarge => "chunk size must not exceed the table size (nor 16 for nibbles, 256 for bytes)",
            LdbnError::WrongLength => "the table must hold t² entries",
            LdbnError::NotPermutation => "a chunk of the table is not a permutation of 0..m",
            LdbnError::EmptyWindow => "a window needs at least one stratum",
            LdbnError::BadRect => {
                "a rectangle needs a finite origin, a positive finite width and height, and a far edge below f32::MAX"
            }
            LdbnError::RectTooFine => "the rectangle holds fewer f32 steps per axis than the window has strata",
        })
    }
}

impl core::error::Error for LdbnError {}

/// The table entries: (L_X, L_Y) per stratum, row-major (index `Y·t + X`).
#[derive(Clone, Copy, Debug)]
pub enum Entries<'a> {
    /// m ≤ 16: L_X in the low nibble, L_Y in the high nibble (one byte per
    /// stratum, as in thesis §4.4.3).
    Nibbles(&'a [u8]),
    /// m ≤ 256: L_X in the low byte, L_Y in the high byte.
    Bytes(&'a [u16]),
    /// m ≤ 16, each nibble bit-reversed (rev₄ L_X low, rev₄ L_Y high): the
    /// form the baked tables take ([`reverse_nibbles`] of a
    /// [`Entries::Nibbles`] table). The samplers then OR a table nibble
    /// straight into the top bits of an offset, with no lookup per point.
    Reversed(&'a [u8]),
}

/// rev₄ of every nibble.
const REV4: [u8; 16] = [0, 8, 4, 12, 2, 10, 6, 14, 1, 9, 5, 13, 3, 11, 7, 15];

/// A nibble table in the [`Entries::Reversed`] form: each nibble's 4 bits
/// reversed, so the baked tables are converted at compile time.
///
/// ```
/// use bluegrid::ldbn::{reverse_nibbles, Entries, Ldbn};
/// let natural = [0x00, 0x11, 0x11, 0x00]; // 2×2, m = 2
/// let reversed = reverse_nibbles(&natural);
/// assert_eq!(reversed, [0x00, 0x88, 0x88, 0x00]);
/// let (a, b) = (Ldbn::new(Entries::Nibbles(&natural), 2, 2).unwrap(), Ldbn::new(Entries::Reversed(&reversed), 2, 2).unwrap());
/// assert_eq!(a.offsets(5, 9), b.offsets(5, 9));
/// ```
#[must_use]
pub const fn reverse_nibbles<const N: usize>(table: &[u8; N]) -> [u8; N] {
    let mut r = [0u8; N];
    let mut i = 0;
    while i < N {
        r[i] = REV4[(table[i] & 15) as usize] | (REV4[(table[i] >> 4) as usize] << 4);
        i += 1;
    }
    r
}

impl Entries<'_> {
    const fn len(&self) -> usize {
        match self {
            Entries::Nibbles(e) | Entries::Reversed(e) => e.len(),
            Entries::Bytes(e) => e.len(),
        }
    }

    /// (L_X, L_Y) at `index`; 0 outside the table (cannot happen for a
    /// validated sampler, and keeps the hot path free of panics).
    #[inline(always)]
    const fn get(&self, index: usize) -> (u32, u32) {
        match self {
            Entries::Nibbles(e) => {
                let b = if index < e.len() { e[index] } else { 0 } as u32;
                (b & 0xf, b >> 4)
            }
            Entries::Bytes(e) => {
                let b = if index < e.len() { e[index] } else { 0 } as u32;
                (b & 0xff, b >> 8)
            }
            Entries::Reversed(e) => {
                let b = if index < e.len() { e[index] } else { 0 };
                (REV4[(b & 15) as usize] as u32, REV4[(b >> 4) as usize] as u32)
            }
        }
    }
}

/// Eq. 4.9 for one stratum: the fixed-point offsets of stratum (x, y) whose
/// table entry is (l_x, l_y), with `m_mask = m − 1`. The low log₂ m bits of
/// the row (column) index are replaced by the entry before the bit reversal.
#[inline(always)]
#[must_use]
pub const fn stratum_offsets(x: u32, y: u32, lx: u32, ly: u32, m_mask: u32) -> [u32; 2] {
    [((y & !m_mask) | ly).reverse_bits(), ((x & !m_mask) | lx).reverse_bits()]
}

/// to_f32 of the fixed point ⌊(d·2³² + o)/2^k⌋ (d < 2^k ≤ 2³¹), without a
/// variable shift: (d·2²⁴ + ⌊o/2⁸⌋) with its low k bits cleared has at
/// most 24 significant bits, so it converts exactly, and scaling by
/// 2^−(24+k) is exact. Mask and scale depend only on k, so a loop over one
/// window hoists them.
#[inline(always)]
const fn truncated_f32(d: u32, o: u32, k: u32) -> f32 {
    let v = (((d as u64) << 24) | (o >> 8) as u64) & !(low_mask(k) as u64);
    (v as i64) as f32 * f32::from_bits((127 - 24 - k) << 23)
}

/// The low k bits set (k ≤ 32): i mod 2^k as a mask.
#[inline(always)]
const fn low_mask(k: u32) -> u32 {
    (((1u64) << k) - 1) as u32
}

/// Bit reversal of every byte.
const REV8: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut i = 0;
    while i < 256 {
        t[i] = (i as u8).reverse_bits();
        i += 1;
    }
    t
};

/// [φ(y), φ(x)] by one 64-bit reversal: rev₆₄(x·2³² + y) is
/// rev₃₂(y)·2³² + rev₃₂(x), about half the work of two 32-bit reversals
/// where the target has no bit-reverse instruction.
#[inline(always)]
pub(crate) const fn reverse_pair(x: u32, y: u32) -> [u32; 2] {
    let r = (((x as u64) << 32) | y as u64).reverse_bits();
    [(r >> 32) as u32, r as u32]
}

/// An LDBN sampler: a table, its parameters and its guaranteed spacing;
/// `Copy`, a few words.
#[derive(Clone, Copy, Debug)]
pub struct Ldbn<'a> {
    entries: Entries<'a>,
    t_log2: u32,
    m_log2: u32,
    /// Guaranteed minimum distance of the infinite set in strata, where
    /// known (baked tables).
    min_distance: Option<f64>,
}

/// A W×H block of strata of the infinite set, and an optional toroidal
/// (Cranley–Patterson) shift of the unit square it is mapped to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    origin: [u32; 2],
    /// Width and height, each with its fixed-point mapping.
    span: [Span; 2],
    shift: [u32; 2],
}

/// One axis of a window: its strata count and how column (row) d with
/// offset o maps to the unit interval, ⌊(d + o/2³²)/n · 2³²⌋.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Span {
    /// Non-zero by construction, and typed so: the modulo and division of
    /// the per-point paths then have no division-by-zero panic path.
    n: NonZeroU32,
    /// `Some(k)` when n = 2^k: the mapping is a shift.
    log2: Option<u32>,
    /// ⌊(2⁶⁴ − 1) / n⌋: maps a non-power-of-two axis by multiplies instead
    /// of a per-point 64-bit division.
    recip: u64,
    /// ⌈2⁶⁴ / n⌉ as (high, low) 32-bit halves: ⌊o / n⌋ of a 32-bit offset in
    /// two multiplies (Lemire, Kaser & Kurz 2019), for the batched fills.
    magic: [u64; 2],
    /// ⌊2³² / n⌋ and 2³² mod n: how a column's base advances.
    step: [u32; 2],
    /// The bits of fl₃₂(1/n), for the f32 map of [`Window::scaled`]
    /// windows (bits, so that `Span` stays `Eq`).
    inv: u32,
}

impl Span {
    const fn new(n: u32) -> Option<Span> {
        let Some(nz) = NonZeroU32::new(n) else { return None };
        let log2 = if n.is_power_of_two() { Some(n.trailing_zeros()) } else { None };
        let recip = u64::MAX / n as u64;
        let m = recip.wrapping_add(1);
        let wide = 1u64 << 32;
        Some(Span {
            n: nz,
            log2,
            recip,
            magic: [m >> 32, m & 0xffff_ffff],
            step: [(wide / n as u64) as u32, (wide % n as u64) as u32],
            inv: (1.0 / n as f32).to_bits(),
        })
    }

    /// Index taken modulo n; nearly always already inside, and then no
    /// division is made.
    #[inline(always)]
    const fn wrap(&self, d: u32) -> u32 {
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
    const fn unit(&self, d: u32, o: u32) -> u32 {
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

    /// Column d's f32 with offset `o` on a [`Window::scaled`] window: the
    /// truncated exact point on a power-of-two side, else [`scaled_f32`].
    #[inline(always)]
    const fn scaled_f32(&self, d: u32, o: u32) -> f32 {
        match self.log2 {
            Some(_) => to_f32(self.unit(d, o)),
            None => scaled_f32(d, offset_f32(o), f32::from_bits(self.inv)),
        }
    }

    /// The base of column d for [`Span::map`]: (⌊d·2³²/n⌋, d·2³² mod n).
    #[inline(always)]
    const fn base(&self, d: u32) -> [u32; 2] {
        let c = self.unit(d, 0) as u64;
        let c = if c * (self.n.get() as u64) > (d as u64) << 32 { c - 1 } else { c };
        [c as u32, (((d as u64) << 32) - c * self.n.get() as u64) as u32]
    }

    /// The base of column d + 1 from that of column d.
    #[inline(always)]
    const fn next(&self, [c, r]: [u32; 2]) -> [u32; 2] {
        // Branch-free: whether r wraps is quasi-random along a row.
        let r = r as u64 + self.step[1] as u64;
        let over = (r >= self.n.get() as u64) as u32;
        [c.wrapping_add(self.step[0]).wrapping_add(over), (r - (over as u64) * self.n.get() as u64) as u32]
    }

    /// (⌊o/n⌋, o mod n) of a 32-bit offset, by two multiplies.
    #[inline(always)]
    const fn pre(&self, o: u32) -> [u32; 2] {
        let o64 = o as u64;
        let q = ((self.magic[0] * o64 + ((self.magic[1] * o64) >> 32)) >> 32) as u32;
        [q, o - q * self.n.get()]
    }

    /// [`Span::unit`] from a column base and an offset's [`Span::pre`]:
    /// with d·2³² = c·n + r, ⌊(c·n + r + o)/n⌋ = c + ⌊o/n⌋ + [o mod n + r ≥
    /// n], stepped up when that is c and r > 0.
    #[inline(always)]
    const fn apply(&self, [c, r]: [u32; 2], [q, rem]: [u32; 2]) -> u32 {
        let q = q + (rem as u64 + r as u64 >= self.n.get() as u64) as u32;
        c.wrapping_add(q).wrapping_add((q == 0) as u32 & (r > 0) as u32)
    }
}

/// A destination rectangle `[x, x + width) × [y, y + height)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    x: f32,
    y: f32,
    width: f32,
    height: f32,
}

impl Rect {
    /// A rectangle with a finite origin, positive finite width and height,
    /// and far edges that f32 can hold.
    ///
    /// ```
    /// use bluegrid::ldbn::{LdbnError, Rect};
    /// assert!(Rect::new(-1.0, 0.0, 2.0, 0.5).is_ok());
    /// assert_eq!(Rect::new(f32::MAX, 0.0, f32::MAX, 1.0), Err(LdbnError::BadRect));
    /// assert_eq!(Rect::new(0.0, 0.0, f32::NAN, 1.0), Err(LdbnError::BadRect));
    /// ```
    pub fn new(x: f32, y: f32, width: f32, height: f32) -> Result<Rect, LdbnError> {
        let ok = x.is_finite() && y.is_finite() && width.is_finite() && height.is_finite();
        let max = f32::MAX as f64;
        if ok && width > 0.0 && height > 0.0 && x as f64 + width as f64 <= max && y as f64 + height as f64 <= max {
            Ok(Rect { x, y, width, height })
        } else {
            Err(LdbnError::BadRect)
        }
    }
}

use crate::parts::splitmix64 as splitmix;

impl Window {
    /// `size[0]`×`size[1]` (W×H) strata starting at stratum `origin`;
    /// indices wrap at 2³², so a window may straddle the wrap. A side of 0
    /// is [`LdbnError::EmptyWindow`]. Either side may be any size: a
    /// 1920×1080 pixel grid is one window, one point per pixel.
    ///
    /// ```
    /// use bluegrid::ldbn::{LdbnError, Window};
    /// let w = Window::new([u32::MAX - 3, 0], [1920, 1080]).unwrap(); // wraps after 4 columns
    /// assert_eq!((w.size(), w.len()), ([1920, 1080], 1920 * 1080));
    /// assert_eq!(Window::new([0, 0], [0, 5]), Err(LdbnError::EmptyWindow));
    /// ```
    pub const fn new(origin: [u32; 2], size: [u32; 2]) -> Result<Window, LdbnError> {
        match (Span::new(size[0]), Span::new(size[1])) {
            (Some(x), Some(y)) => Ok(Window { origin, span: [x, y], shift: [0, 0] }),
            _ => Err(LdbnError::EmptyWindow),
        }
    }

    /// A `side`×`side` window at `origin`.
    ///
    /// ```
    /// use bluegrid::ldbn::Window;
    /// assert_eq!(Window::square([3, 4], 64), Window::new([3, 4], [64, 64]));
    /// ```
    pub const fn square(origin: [u32; 2], side: u32) -> Result<Window, LdbnError> {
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
    pub const fn random(seed: u64, size: [u32; 2]) -> Result<Window, LdbnError> {
        let h = splitmix(seed);
        Window::new([h as u32, (h >> 32) as u32], size)
    }

    /// A random origin rounded down, per axis, to a multiple of the side
    /// when that side is a power of two. Such a window is stratified, and
    /// exactly Latin when it is square, a power of two and at least the
    /// sampler's chunk size m (see [`Ldbn::is_latin`]); below m a chunk's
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
    pub const fn random_aligned(seed: u64, size: [u32; 2]) -> Result<Window, LdbnError> {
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

    /// Whether [`Ldbn::point_f32`] and [`Ldbn::fill`] map the sides that are
    /// not powers of two by f32 arithmetic ([`scaled_f32`]) rather than by
    /// truncating the exact point: both sides below 2²⁴ and no shift.
    const fn scaled(&self) -> bool {
        let max = 1 << 24;
        self.shift[0] == 0 && self.shift[1] == 0 && self.span[0].n.get() < max && self.span[1].n.get() < max
    }

    /// Both axes a power of two: `Some([k_x, k_y])`.
    const fn log2(&self) -> Option<[u32; 2]> {
        match (self.span[0].log2, self.span[1].log2) {
            (Some(a), Some(b)) => Some([a, b]),
            _ => None,
        }
    }
}

/// Runs `$body` with the two axis maps of `$window` bound to `$mx`, `$my`:
/// a shift for power-of-two sides, otherwise [`Scaled`] on a
/// [`Window::scaled`] window and the reciprocal [`Span`] elsewhere, so each combination is its own
/// monomorphic loop.
macro_rules! with_maps {
    ($window:expr, |$mx:ident, $my:ident| $body:expr) => {{
        let w = &$window;
        match AxisKind::of(w) {
            [AxisKind::Shift(a), AxisKind::Shift(b)] => {
                let ($mx, $my) = (Shift(a), Shift(b));
                $body
            }
            [AxisKind::Shift(a), AxisKind::Span(b)] => {
                let ($mx, $my) = (Shift(a), b);
                $body
            }
            [AxisKind::Span(a), AxisKind::Shift(b)] => {
                let ($mx, $my) = (a, Shift(b));
                $body
            }
            [AxisKind::Span(a), AxisKind::Span(b)] => {
                let ($mx, $my) = (a, b);
                $body
            }
            [AxisKind::Scaled(a), AxisKind::Scaled(b)] => {
                let ($mx, $my) = (a, b);
                $body
            }
            [AxisKind::Scaled(a), AxisKind::Shift(b)] => {
                let ($mx, $my) = (a, Shift(b));
                $body
            }
            [AxisKind::Shift(a), AxisKind::Scaled(b)] => {
                let ($mx, $my) = (Shift(a), b);
                $body
            }
            // A window is either scaled on every non-power-of-two axis or
            // on none (`AxisKind::of`), so the mixed pairs cannot occur.
            [AxisKind::Scaled(_), AxisKind::Span(_)] | [AxisKind::Span(_), AxisKind::Scaled(_)] => 0,
        }
    }};
}

/// How a fill maps one axis of a window.
#[derive(Clone, Copy)]
enum AxisKind {
    Shift(u32),
    Span(Span),
    Scaled(Scaled),
}

impl AxisKind {
    #[inline(always)]
    fn of(w: &Window) -> [AxisKind; 2] {
        // Scaled applies to every non-power-of-two axis or to none.
        let scaled = w.scaled();
        core::array::from_fn(|axis| {
            let span = w.span[axis];
            match span.log2 {
                Some(k) => AxisKind::Shift(k),
                None if scaled => AxisKind::Scaled(Scaled { inv: f32::from_bits(span.inv) }),
                None => AxisKind::Span(span),
            }
        })
    }
}

impl<'a> Ldbn<'a> {
    /// A sampler over `entries` with table size `t` and chunk size `m`
    /// (powers of two, m ≤ t, m ≤ 16 for nibbles and ≤ 256 for bytes).
    /// The permutation property is checked by [`Ldbn::validate`] (and for
    /// baked tables by `build.rs`).
    ///
    /// ```
    /// use bluegrid::ldbn::{Entries, Ldbn, LdbnError};
    /// // A 2×2 table with m = 2: each row's L_X and each column's L_Y is a
    /// // permutation of {0, 1} (L_X in the low nibble, L_Y in the high one).
    /// let table = [0x00, 0x11, 0x11, 0x00];
    /// let l = Ldbn::new(Entries::Nibbles(&table), 2, 2).unwrap();
    /// assert_eq!(l.validate(), Ok(()));
    /// assert_eq!(Ldbn::new(Entries::Nibbles(&table), 3, 2).err(), Some(LdbnError::NotPowerOfTwo));
    /// ```
    pub const fn new(entries: Entries<'a>, t: u32, m: u32) -> Result<Ldbn<'a>, LdbnError> {
        if !t.is_power_of_two() || !m.is_power_of_two() {
            return Err(LdbnError::NotPowerOfTwo);
        }
        let limit = match entries {
            Entries::Nibbles(_) | Entries::Reversed(_) => 16,
            Entries::Bytes(_) => 256,
        };
        if m > t || m > limit {
            return Err(LdbnError::ChunkTooLarge);
        }
        if entries.len() as u64 != t as u64 * t as u64 {
            return Err(LdbnError::WrongLength);
        }
        Ok(Ldbn { entries, t_log2: t.trailing_zeros(), m_log2: m.trailing_zeros(), min_distance: None })
    }

    /// Checks that every chunk of m entries along a column (L_Y) and along a
    /// row (L_X) is a permutation of 0..m: the condition of the
    /// low-discrepancy proof.
    pub const fn validate(&self) -> Result<(), LdbnError> {
        let (t, m) = (self.table_size(), self.chunk());
        let mut line = 0;
        while line < t {
            let mut chunk = 0;
            while chunk < t {
                // Bit k set when value k was seen; m ≤ 256 fits four u64.
                let (mut seen_x, mut seen_y) = ([0u64; 4], [0u64; 4]);
                let mut i = 0;
                while i < m {
                    let (lx, _) = self.entries.get((line * t + chunk + i) as usize);
                    let (_, ly) = self.entries.get(((chunk + i) * t + line) as usize);
                    if lx >= m || ly >= m {
                        return Err(LdbnError::NotPermutation);
                    }
                    seen_x[(lx / 64) as usize] |= 1 << (lx % 64);
                    seen_y[(ly / 64) as usize] |= 1 << (ly % 64);
                    i += 1;
                }
                let mut w = 0;
                let mut ones = 0;
                while w < 4 {
                    ones += seen_x[w].count_ones() + seen_y[w].count_ones();
                    w += 1;
                }
                if ones != 2 * m {
                    return Err(LdbnError::NotPermutation);
                }
                chunk += m;
            }
            line += 1;
        }
        Ok(())
    }

    /// The guaranteed minimum distance between any two points of the
    /// infinite set, in strata (one stratum = one unit): exact over every
    /// neighbour configuration the table and the bit reversal can produce
    /// (`build/spacing.rs` derives it when the table is baked). `None` for
    /// a table made at run time with [`Ldbn::new`].
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::BALANCED;
    /// let d = BALANCED.min_distance().unwrap();
    /// assert!(d > 0.75 && d < 0.77); // 0.71 of the densest packing's spacing
    /// # }
    /// ```
    #[must_use]
    pub const fn min_distance(&self) -> Option<f64> {
        self.min_distance
    }

    /// The sampler with its minimum distance declared, for tables loaded at
    /// run time from a table file (table-gen derives the value with the
    /// same `build/spacing.rs`). A wrong value voids the spacing
    /// [`crate::scatter::Scatter`] guarantees.
    #[must_use]
    pub const fn with_min_distance(self, d: f64) -> Ldbn<'a> {
        Ldbn { min_distance: Some(d), ..self }
    }

    /// Table size t.
    pub const fn table_size(&self) -> u32 {
        1 << self.t_log2
    }

    /// Chunk size m.
    pub const fn chunk(&self) -> u32 {
        1 << self.m_log2
    }

    /// Whether `window` is guaranteed to be exactly Latin (one point in each
    /// of the size² columns and rows of width 1/size²): its size is a power
    /// of two, at least the chunk size m, its origin a multiple of m on both
    /// axes, and it has no Cranley–Patterson shift. Then every column's x
    /// offsets are the bit reversals of size consecutive integers, chunk by
    /// chunk permuted, hence distinct in their top log₂ size bits (Appendix
    /// A). Every window is stratified whatever this says.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-lloydfpo")] {
    /// use bluegrid::ldbn::{Window, LLOYDFPO};
    /// assert_eq!(LLOYDFPO.chunk(), 16);
    /// assert!(LLOYDFPO.is_latin(&Window::square([48, 16], 32).unwrap()));
    /// assert!(!LLOYDFPO.is_latin(&Window::square([0, 0], 8).unwrap()));
    /// assert!(!LLOYDFPO.is_latin(&Window::square([3, 0], 32).unwrap()));
    /// # }
    /// ```
    pub const fn is_latin(&self, window: &Window) -> bool {
        let m_mask = (1u32 << self.m_log2) - 1;
        let aligned = window.origin[0] & m_mask == 0 && window.origin[1] & m_mask == 0;
        let unshifted = window.shift[0] == 0 && window.shift[1] == 0;
        let [w, h] = window.size();
        window.log2().is_some() && w == h && w >= self.chunk() && aligned && unshifted
    }

    /// Table bytes.
    pub const fn table_bytes(&self) -> usize {
        match self.entries {
            Entries::Nibbles(e) | Entries::Reversed(e) => e.len(),
            Entries::Bytes(e) => e.len() * 2,
        }
    }

    /// The point of stratum (x, y) as fixed-point offsets inside the stratum
    /// (Eq. 4.9), for any u32 stratum indices.
    #[inline(always)]
    #[must_use]
    pub const fn offsets(&self, x: u32, y: u32) -> [u32; 2] {
        let t_mask = (1u32 << self.t_log2) - 1;
        let high = !((1u32 << self.m_log2) - 1);
        let index = (((y & t_mask) << self.t_log2) | (x & t_mask)) as usize;
        match self.entries {
            Entries::Reversed(e) => {
                let b = if index < e.len() { e[index] } else { 0 } as u32;
                let [ox, oy] = reverse_pair(x & high, y & high);
                [ox | (b >> 4) << 28, oy | b << 28]
            }
            _ => {
                let (lx, ly) = self.entries.get(index);
                reverse_pair((x & high) | lx, (y & high) | ly)
            }
        }
    }

    /// The table of a sampler of the shipped shape (a baked t = 128, m = 16
    /// table), sized, for [`Ldbn::shipped`].
    #[inline]
    pub(crate) const fn shipped_table(&self) -> Option<&'a [u8; 1 << 14]> {
        match self.entries {
            Entries::Reversed(e) if self.t_log2 == 7 && self.m_log2 == 4 => e.first_chunk(),
            _ => None,
        }
    }

    /// The sampler over a [`Ldbn::shipped_table`]: inlined, its sizes are
    /// constants, so a caller that holds a sampler by value (and would
    /// otherwise pay variable shifts, a bounds check and the entry-kind
    /// match on every lookup) gets the code of a `const` sampler.
    #[inline(always)]
    pub(crate) const fn shipped(table: &'a [u8; 1 << 14]) -> Ldbn<'a> {
        Ldbn { entries: Entries::Reversed(table), t_log2: 7, m_log2: 4, min_distance: None }
    }

    /// The table byte of stratum (x, y) (0 outside the table, which a
    /// validated sampler never reads).
    #[inline(always)]
    const fn byte(&self, e: &[u8], x: u32, y: u32) -> u32 {
        let t_mask = (1u32 << self.t_log2) - 1;
        let index = (((y & t_mask) << self.t_log2) | (x & t_mask)) as usize;
        (if index < e.len() { e[index] } else { 0 }) as u32
    }

    /// The top `bits` bits (≤ 24) of [`Ldbn::offsets`], exact; the bits
    /// below them are not meaningful. An f32 keeps 24 bits, and a point of
    /// a 2^k-wide unshifted window only 24 − k offset bits, so the f32 paths
    /// read no more than that: for a baked table the table's m bits, then
    /// one byte lookup for both axes where 8 bits do (m = 16), else one
    /// 64-bit reversal (cheaper than four or six byte lookups, measured in
    /// the pixel path).
    #[inline(always)]
    pub(crate) const fn offsets_top(&self, x: u32, y: u32, bits: u32) -> [u32; 2] {
        match self.entries {
            Entries::Reversed(e) => {
                let high = !((1u32 << self.m_log2) - 1);
                let b = self.byte(e, x, y);
                if self.m_log2 == 4 && bits <= 8 {
                    // Reversing the byte (x bits 7…4, y bits 7…4) puts rev₄
                    // of y's nibble high and rev₄ of x's low.
                    let r = REV8[((x & 0xf0) | ((y >> 4) & 15)) as usize] as u32;
                    return [((b & 0xf0) | (r >> 4)) << 24, (((b & 15) << 4) | (r & 15)) << 24];
                }
                let (nx, ny) = ((b >> 4) << 28, b << 28);
                if bits <= self.m_log2 {
                    [nx, ny]
                } else {
                    let [ox, oy] = reverse_pair(x & high, y & high);
                    [ox | nx, oy | ny]
                }
            }
            _ => self.offsets(x, y),
        }
    }

    /// The top `l` bits (1 ≤ l ≤ 24) of [`Ldbn::offsets`]: for a baked
    /// table and l ≤ log₂ m they are the stored nibbles' top bits (the
    /// reversed row and column bits sit below them), so no reversal.
    #[inline(always)]
    pub(crate) const fn top_bits(&self, x: u32, y: u32, l: u32) -> [u32; 2] {
        match self.entries {
            Entries::Reversed(e) if l <= self.m_log2 && l <= 4 => {
                let b = self.byte(e, x, y);
                [(b >> 4) >> (4 - l), (b & 15) >> (4 - l)]
            }
            _ => {
                let o = self.offsets_top(x, y, l);
                [o[0] >> (32 - l), o[1] >> (32 - l)]
            }
        }
    }

    /// [`Ldbn::offsets`] of the 16 strata (x, y) … (x + 15, y) of a row
    /// (wrapping at 2³²), computed together: for the baked tables that is
    /// one table read and a few vector operations.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::BALANCED;
    /// let row = BALANCED.offsets16(u32::MAX - 4, 77);
    /// for (q, o) in row.iter().enumerate() {
    ///     assert_eq!(*o, BALANCED.offsets((u32::MAX - 4).wrapping_add(q as u32), 77));
    /// }
    /// # }
    /// ```
    #[inline]
    #[must_use]
    pub fn offsets16(&self, x: u32, y: u32) -> [[u32; 2]; 16] {
        match self.entries {
            Entries::Reversed(e) if self.t_log2 >= 4 => {
                let t = 1usize << self.t_log2;
                let t_mask = t as u32 - 1;
                let m_mask = (1u32 << self.m_log2) - 1;
                let hi = !m_mask & 15;
                let start = ((y & t_mask) as usize) << self.t_log2;
                let row = e.get(start..start + t).unwrap_or(&[]);
                let ry = (y & !m_mask).reverse_bits();
                let (low, at) = ((x & 15) as usize, (x & t_mask) as usize);
                let ent: [u8; 16] = match row.get(at..at + 16).and_then(|b| <[u8; 16]>::try_from(b).ok()) {
                    Some(b) => b,
                    None => core::array::from_fn(|q| row.get((at + q) & (t - 1)).copied().unwrap_or(0)),
                };
                let ra = (x & !15).reverse_bits();
                let rb = (x & !15).wrapping_add(16).reverse_bits();
                core::array::from_fn(|q| {
                    let b = ent[q] as u32;
                    let group = if low + q < 16 { ra } else { rb };
                    let col = group | (((low + q) & 15) as u32 & hi).reverse_bits();
                    [ry | (b >> 4) << 28, col | b << 28]
                })
            }
            _ => core::array::from_fn(|q| self.offsets(x.wrapping_add(q as u32), y)),
        }
    }

    /// Point `(i, j)` of `window` (column i, row j, taken modulo the window)
    /// in unit-square fixed point (value / 2³²).
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([5, 7], 64).unwrap();
    /// let [x, y] = PUSHPULL.point_fixed(&w, 10, 20);
    /// assert_eq!((x >> 26, y >> 26), (10, 20)); // inside stratum (10, 20)
    /// assert_eq!(PUSHPULL.point_fixed(&w, 10 + 64, 20), [x, y]); // indices wrap
    /// # }
    /// ```
    #[inline(always)]
    #[must_use]
    pub const fn point_fixed(&self, window: &Window, i: u32, j: u32) -> [u32; 2] {
        let [i, j] = window.wrap(i, j);
        point_fixed(window, i, j, self.offsets(window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)))
    }

    /// Point `(i, j)` of `window` in `[0,1)²` as `f32` (never 1.0).
    ///
    /// * A power-of-two side maps by truncating the exact point; up to 2²⁴
    ///   strata the f32 stays inside its stratum.
    /// * Another side of a window with no shift and both sides below 2²⁴
    ///   strata maps by f32 arithmetic, column d at offset o as
    ///   fl(fl(d + ⌊o/2⁸⌋·2⁻²⁴)·fl(1/n)), kept below 1. That is within
    ///   2⁻²⁴ plus two f32 steps of the exact point and keeps the strata in
    ///   order along the axis; two rounded operations, so the same bits on
    ///   every IEEE-754 binary32 target; and [`Ldbn::fill`] then runs at
    ///   nearly its power-of-two speed.
    /// * Any other side maps by truncating the exact point.
    ///
    /// Stratum boundaries of a side that is not a power of two are not
    /// representable in f32, so there a point can sit an f32 step or two
    /// outside its stratum: use [`Ldbn::point_f64`], [`Ldbn::point_fixed`]
    /// or [`Ldbn::point_strata`] where that matters.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-lloydfpo")] {
    /// use bluegrid::ldbn::{Window, LLOYDFPO};
    /// // Random access anywhere in a 65,536² window: one lookup per point.
    /// let w = Window::square([0, 0], 1 << 16).unwrap();
    /// let p = LLOYDFPO.point_f32(&w, 40_000, 123);
    /// assert_eq!(((p[0] * 65536.0) as u32, (p[1] * 65536.0) as u32), (40_000, 123));
    /// # }
    /// ```
    #[inline(always)]
    #[must_use]
    pub const fn point_f32(&self, window: &Window, i: u32, j: u32) -> [f32; 2] {
        let (u, v) = self.point_f32_pair(window, i, j);
        [u, v]
    }

    /// [`Ldbn::point_f32`] as a pair of scalars: a `[f32; 2]` result leaves
    /// a function packed into one integer register, and a caller's loop
    /// then pays four instructions to pack it where one vector store of
    /// the pair does (`point_f32` itself is small enough for rustc to
    /// inline before that ABI applies).
    #[inline(always)]
    const fn point_f32_pair(&self, window: &Window, i: u32, j: u32) -> (f32, f32) {
        match (self.entries, window.log2()) {
            // Without a shift, f32 keeps bits 31..8 of ⌊(d·2³² + o)/2^k⌋,
            // which depend only on bits 31..(8 + k) of o: reversing the low
            // 24 − k bits of the stratum index is enough (`offsets_top`). (A
            // shift is added below bit 8 and can carry from o's low bits.)
            (Entries::Reversed(_), Some([kx, ky])) if window.shift[0] == 0 && window.shift[1] == 0 => {
                // Inlined into the caller's loop, so kept small: the wrap is
                // a mask, everything else is out of line.
                let [i, j] = [i & low_mask(kx), j & low_mask(ky)];
                let [x, y] = [window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)];
                let k = if kx < ky { kx } else { ky };
                let o = self.offsets_top(x, y, 24u32.saturating_sub(k));
                (truncated_f32(i, o[0], kx), truncated_f32(j, o[1], ky))
            }
            _ => self.point_f32_general(window, i, j),
        }
    }

    /// [`Ldbn::point_f32`] on the windows its inlined fast path leaves out.
    #[inline]
    const fn point_f32_general(&self, window: &Window, i: u32, j: u32) -> (f32, f32) {
        let [i, j] = window.wrap(i, j);
        let [x, y] = [window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)];
        let [u, v] = point_f32(window, i, j, self.offsets(x, y));
        (u, v)
    }

    /// Point `(i, j)` of `window` in `[0,1)²` as `f64` (exact).
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([0, 0], 63).unwrap(); // any size
    /// let p = PUSHPULL.point_f64(&w, 62, 0);
    /// assert!(p[0] >= 62.0 / 63.0 && p[0] < 1.0 && p[1] < 1.0 / 63.0);
    /// # }
    /// ```
    #[inline]
    #[must_use]
    pub const fn point_f64(&self, window: &Window, i: u32, j: u32) -> [f64; 2] {
        let p = self.point_fixed(window, i, j);
        [to_f64(p[0]), to_f64(p[1])]
    }

    /// Writes the window's points, row by row, into `out`; returns how many
    /// were written (`min(out.len(), size²)`); nothing past that is touched.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([0, 0], 8).unwrap();
    /// let mut short = [[9.0f32; 2]; 10];
    /// assert_eq!(PUSHPULL.fill(&w, &mut short), 10); // the first 10 of 64
    /// assert_eq!(short[9], PUSHPULL.point_f32(&w, 1, 1));
    /// # }
    /// ```
    pub fn fill(&self, window: &Window, out: &mut [[f32; 2]]) -> usize {
        // One match per call, not per point: each arm is its own loop.
        match self.entries {
            Entries::Reversed(e) if self.t_log2 >= 4 => {
                with_maps!(window, |mx, my| self.fill_reversed(e, window, mx, my, out))
            }
            _ => with_maps!(window, |mx, my| fill_with(window, out, mx, my, |x, y| self.offsets(x, y))),
        }
    }

    /// The hot path: a reversed-nibble table (t ≥ 16), any window. Bit
    /// reversal is linear over disjoint bits, so φ((Y & !mask) | L) =
    /// φ(Y & !mask) | φ(L): the first term is constant along a row, and φ(L)
    /// is the stored nibble moved to the top. A row is walked in blocks of
    /// 16 columns: inside one, φ(X & !15) takes two values and the bits of X
    /// between log₂ m and 4 a fixed pattern, so on power-of-two axes a point
    /// is a few shifts, ORs and adds that the compiler vectorises (no table
    /// but the row's bytes).
    /// Other axes map by multiplies from a column base that advances by an
    /// add; no per-point division either way.
    #[inline]
    fn fill_reversed<X: Map, Y: Map>(&self, e: &[u8], window: &Window, mx: X, my: Y, out: &mut [[f32; 2]]) -> usize {
        let t = 1usize << self.t_log2;
        let t_mask = t as u32 - 1;
        let m_mask = (1u32 << self.m_log2) - 1;
        let hi = !m_mask & 15;
        let shift = window.shift;
        let [x0, y0] = window.origin;
        // Every block of a row starts at the same x mod 16: lane q holds
        // column x + q, in the first aligned group of 16 while `first[q]`,
        // and `cols[q]` is the reversal of its bits between log₂ m and 4.
        let low = (x0 & 15) as usize;
        let cols: [u32; 16] = core::array::from_fn(|q| (((low + q) & 15) as u32 & hi).reverse_bits());
        let first: [u32; 16] = core::array::from_fn(|q| if low + q < 16 { u32::MAX } else { 0 });
        // Rows are walked over the whole output, not row slices: a row's
        // short last block is written 16 wide where the output has room,
        // and the next row overwrites the excess.
        let n = out.len().min(window.len().min(usize::MAX as u64) as usize);
        let Some((head, _)) = out.split_at_mut_checked(n) else { return 0 };
        let size = window.size()[0] as usize;
        let (mut k, mut j) = (0usize, 0u32);
        while k < n {
            let row_len = size.min(n - k);
            let y = y0.wrapping_add(j);
            let start = ((y & t_mask) as usize) << self.t_log2;
            let Some(row) = e.get(start..start + t) else { return k };
            let yb = my.base(j);
            let px = mx.row((y & !m_mask).reverse_bits());
            let mut xb = mx.base(0);
            let mut i = 0usize;
            while i < row_len {
                let x = x0.wrapping_add(i as u32);
                let at = (x & t_mask) as usize;
                // The block's 16 columns x..x + 16 straddle two aligned
                // groups of 16, with φ(X & !15) = ra before and rb after.
                let ra = (x & !15).reverse_bits();
                let rb = (x & !15).wrapping_add(16).reverse_bits();
                let ycol: [u32; 16] = core::array::from_fn(|q| (ra & first[q]) | (rb & !first[q]) | cols[q]);
                // `get`, not indexing: no panic path even where the
                // optimiser cannot prove the bounds.
                // Read in place (a copy on the stack can stall the loads
                // behind the output's stores); copied only across the
                // table period, where the block wraps within the row.
                let wrapped: [u8; 16];
                let ent: &[u8; 16] = match row.get(at..at + 16).and_then(|b| <&[u8; 16]>::try_from(b).ok()) {
                    Some(b) => b,
                    None => {
                        wrapped = core::array::from_fn(|q| row.get((at + q) & (t - 1)).copied().unwrap_or(0));
                        &wrapped
                    }
                };
                let seg = 16.min(row_len - i);
                let at_out = k + i;
                if let Some(full) =
                    head.get_mut(at_out..at_out + 16).and_then(|s| <&mut [[f32; 2]; 16]>::try_from(s).ok())
                {
                    // A short block's `xb` is not used after.
                    xb = block16(mx, my, ent, xb, &px, yb, &ycol, shift, full);
                } else {
                    // The output's last, short block.
                    let Some(slots) = head.get_mut(at_out..at_out + seg) else { return k };
                    let mut tmp = [[0.0f32; 2]; 16];
                    block16(mx, my, ent, xb, &px, yb, &ycol, shift, &mut tmp);
                    for (d, s) in slots.iter_mut().zip(tmp.iter()) {
                        *d = *s;
                    }
                }
                i += seg;
            }
            k += row_len;
            j = j.wrapping_add(1);
        }
        n
    }

    /// Like [`Ldbn::fill`], mapped into `rect`: every point lies in
    /// `[x, x + width) × [y, y + height)`, exactly (it is the exact point
    /// rounded toward the rectangle's origin, then kept below its far edge).
    ///
    /// Fails with [`LdbnError::RectTooFine`] when f32 cannot resolve the
    /// window in the rectangle: each axis must hold at least `size` f32
    /// steps, so that every stratum owns a representable value (at
    /// `x = 2²⁴` f32 steps by 2, so `Rect::new(16777216.0, 0.0, 1.0, 1.0)`
    /// resolves no window). Rounding toward the origin can still move a
    /// point into the stratum below where the f32 grid is coarser than the
    /// point's offset.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{LdbnError, Rect, Window, PUSHPULL};
    /// let w = Window::square([0, 0], 16).unwrap();
    /// let rect = Rect::new(1000.0, 1000.0, 3.0, 7.0).unwrap();
    /// let mut pts = [[0.0f32; 2]; 256];
    /// assert_eq!(PUSHPULL.fill_rect(&w, &rect, &mut pts), Ok(256));
    /// assert!(pts.iter().all(|p| (1000.0..1003.0).contains(&p[0]) && (1000.0..1007.0).contains(&p[1])));
    /// let coarse = Rect::new(16_777_216.0, 0.0, 1.0, 1.0).unwrap();
    /// assert_eq!(PUSHPULL.fill_rect(&w, &coarse, &mut pts), Err(LdbnError::RectTooFine));
    /// # }
    /// ```
    pub fn fill_rect(&self, window: &Window, rect: &Rect, out: &mut [[f32; 2]]) -> Result<usize, LdbnError> {
        let [width, height] = window.size();
        let ax = Axis::new(rect.x, rect.width, width)?;
        let ay = Axis::new(rect.y, rect.height, height)?;
        let n = out.len().min(window.len().min(usize::MAX as u64) as usize);
        let (mut i, mut j) = (0u32, 0u32);
        for p in out.iter_mut().take(n) {
            let f = self.point_fixed(window, i, j);
            *p = [ax.map(f[0]), ay.map(f[1])];
            i += 1;
            if i == width {
                i = 0;
                j += 1;
            }
        }
        Ok(n)
    }

    /// Point `(i, j)` of `window` in stratum coordinates, `[0, W) × [0, H)`:
    /// the unit-square point scaled by the window's size, computed exactly
    /// and truncated to f32, so the point of pixel (i, j) of a W×H grid lies
    /// in `[i, i + 1) × [j, j + 1)` whenever f32 can tell them apart (side
    /// up to 2²⁴) and the window has no Cranley–Patterson shift.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::{Window, BALANCED};
    /// let frame = Window::new([0, 0], [1920, 1080]).unwrap(); // one sample per pixel
    /// let p = BALANCED.point_strata(&frame, 1919, 540);
    /// assert!(p[0] >= 1919.0 && p[0] < 1920.0 && p[1] >= 540.0 && p[1] < 541.0);
    /// # }
    /// ```
    #[inline]
    #[must_use]
    pub const fn point_strata(&self, window: &Window, i: u32, j: u32) -> [f32; 2] {
        let p = self.point_fixed(window, i, j);
        let [w, h] = window.size();
        [fixed_to_f32(p[0] as u64 * w as u64), fixed_to_f32(p[1] as u64 * h as u64)]
    }

    /// Writes the window's points in stratum coordinates (see
    /// [`Ldbn::point_strata`]), row by row; returns the count written.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-balanced")] {
    /// use bluegrid::ldbn::{Window, BALANCED};
    /// let w = Window::new([7, 7], [5, 3]).unwrap();
    /// let mut px = [[0.0f32; 2]; 15];
    /// assert_eq!(BALANCED.fill_strata(&w, &mut px), 15);
    /// assert!(px.iter().enumerate().all(|(k, p)| p[0] as usize == k % 5 && p[1] as usize == k / 5));
    /// # }
    /// ```
    pub fn fill_strata(&self, window: &Window, out: &mut [[f32; 2]]) -> usize {
        for_rows(window, out, |j, row| {
            for (i, p) in row.iter_mut().enumerate() {
                *p = self.point_strata(window, i as u32, j);
            }
            true
        })
    }

    /// The window's points, row by row, as `f32`.
    ///
    /// ```
    /// # #[cfg(feature = "ldbn-pushpull")] {
    /// use bluegrid::ldbn::{Window, PUSHPULL};
    /// let w = Window::square([0, 0], 4).unwrap();
    /// let left = PUSHPULL.points(&w).filter(|p| p[0] < 0.5).count();
    /// assert_eq!(left, 8); // stratified: half the strata lie left of 0.5
    /// # }
    /// ```
    pub fn points(&self, window: &Window) -> Points<'a> {
        Points { sampler: *self, window: *window, i: 0, j: 0, left: window.len() }
    }
}

/// Iterator over a window's points (see [`Ldbn::points`]).
#[derive(Clone, Debug)]
pub struct Points<'a> {
    sampler: Ldbn<'a>,
    window: Window,
    i: u32,
    j: u32,
    left: u64,
}

impl Iterator for Points<'_> {
    type Item = [f32; 2];
    #[inline]
    fn next(&mut self) -> Option<[f32; 2]> {
        if self.left == 0 {
            return None;
        }
        let p = self.sampler.point_f32(&self.window, self.i, self.j);
        self.left -= 1;
        self.i += 1;
        if self.i == self.window.size()[0] {
            self.i = 0;
            self.j += 1;
        }
        Some(p)
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.left.min(usize::MAX as u64) as usize;
        (left, Some(left))
    }
}

impl ExactSizeIterator for Points<'_> {}

/// ⌊a·b / 2⁶⁴⌋ from four 32×32→64 multiplies: one `umull` each on 32-bit
/// targets, where a 128-bit product would call a helper. Exact.
#[inline(always)]
const fn mul_high(a: u64, b: u64) -> u64 {
    let (ah, al, bh, bl) = (a >> 32, a & 0xffff_ffff, b >> 32, b & 0xffff_ffff);
    let low = al * bl;
    let mid1 = ah * bl;
    let mid2 = al * bh;
    let carry = ((low >> 32) + (mid1 & 0xffff_ffff) + (mid2 & 0xffff_ffff)) >> 32;
    ah * bh + (mid1 >> 32) + (mid2 >> 32) + carry
}

/// The unit-square fixed point of window column i, row j (both inside the
/// window) whose stratum has offsets `o`.
#[inline(always)]
const fn point_fixed(window: &Window, i: u32, j: u32, o: [u32; 2]) -> [u32; 2] {
    [
        window.span[0].unit(i, o[0]).wrapping_add(window.shift[0]),
        window.span[1].unit(j, o[1]).wrapping_add(window.shift[1]),
    ]
}

/// [`Ldbn::point_f32`] of window column i, row j (both inside the window)
/// whose stratum has offsets `o`: the truncated exact point, or on a
/// [`Window::scaled`] window [`scaled_f32`] on the sides that are not
/// powers of two.
/// ART's uniform sampling maps its tiles with it too, so both samplers share
/// one GPU form of the map.
#[inline(always)]
pub(crate) const fn point_f32(window: &Window, i: u32, j: u32, o: [u32; 2]) -> [f32; 2] {
    if window.scaled() {
        [window.span[0].scaled_f32(i, o[0]), window.span[1].scaled_f32(j, o[1])]
    } else {
        let p = point_fixed(window, i, j, o);
        [to_f32(p[0]), to_f32(p[1])]
    }
}

/// Splits the first `min(out.len(), size²)` slots of `out` into the
/// window's rows and calls `row(j, slots)` for each (the last row may be
/// short); stops early when `row` returns false. Returns the slots written.
/// Splitting by `split_at_mut_checked` keeps the fill free of panic paths.
#[inline(always)]
fn for_rows(window: &Window, out: &mut [[f32; 2]], mut row: impl FnMut(u32, &mut [[f32; 2]]) -> bool) -> usize {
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
fn fill_with<X: Map, Y: Map>(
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

/// 16 points of one aligned block of a row: table bytes `ent`, the x base
/// of the block's first column, the row's x offsets `row`, the y base and
/// the y offsets of the 16 columns less φ(L_X). Returns the x base after
/// the block. Branch-free and gather-free for [`Shift`] axes.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn block16<X: Map, Y: Map>(
    mx: X,
    my: Y,
    ent: &[u8; 16],
    mut xb: X::Base,
    row: &X::Row,
    yb: Y::Base,
    ycol: &[u32; 16],
    [sx, sy]: [u32; 2],
    out: &mut [[f32; 2]; 16],
) -> X::Base {
    for q in 0..16 {
        let b = ent[q] as u32;
        let u = mx.out(xb, mx.row_pre(row, b >> 4), sx);
        let v = my.map(yb, ycol[q] | b << 28, sy);
        xb = mx.next(xb);
        out[q] = [u, v];
    }
    xb
}

/// How a fill maps one axis: column d's base, the next column's, and an
/// offset within a column, to the f32 that [`Ldbn::point_f32`] gives.
trait Map: Copy {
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
}

/// A power-of-two axis of 2^k strata: ⌊(d·2³² + o) / 2^k⌋ by shifts.
#[derive(Clone, Copy)]
struct Shift(u32);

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
        to_f32((b | p).wrapping_add(shift))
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
        to_f32(Span::apply(self, b, p).wrapping_add(shift))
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
}

/// A non-power-of-two axis of a [`Window::scaled`] window, mapped to f32
/// by [`scaled_f32`]: 4-lane f32 arithmetic on any SIMD unit, where the
/// exact map needs 64-bit products.
#[derive(Clone, Copy)]
struct Scaled {
    /// fl₃₂(1/n).
    inv: f32,
}

impl Map for Scaled {
    // The column itself: an integer induction vectorises, an f32 one (in
    // strict IEEE arithmetic) does not.
    type Base = u32;
    type Pre = f32;
    #[inline(always)]
    fn base(&self, d: u32) -> u32 {
        d
    }
    #[inline(always)]
    fn next(&self, d: u32) -> u32 {
        d.wrapping_add(1)
    }
    #[inline(always)]
    fn pre(&self, o: u32) -> f32 {
        offset_f32(o)
    }
    #[inline(always)]
    fn out(&self, d: u32, p: f32, _shift: u32) -> f32 {
        // A scaled window has no shift.
        scaled_f32(d, p, self.inv)
    }
    type Row = u32;
    #[inline(always)]
    fn row(&self, ry: u32) -> u32 {
        ry
    }
    #[inline(always)]
    fn row_pre(&self, ry: &u32, v: u32) -> f32 {
        offset_f32(ry | v << 28)
    }
}

/// The largest f32 below 1.
const BELOW_ONE: f32 = 1.0 - 1.0 / 16_777_216.0;

/// A 32-bit offset inside a stratum as an f32 fraction: its top 24 bits,
/// exactly.
#[inline(always)]
const fn offset_f32(o: u32) -> f32 {
    ((o >> 8) as i32 as f32) * (1.0 / 16_777_216.0)
}

/// The f32 map of column d < 2²⁴ of a side with fl₃₂(1/n) = `inv`, at
/// fraction `p` (an [`offset_f32`]): fl(fl(d + p)·inv), kept below 1. Two
/// correctly rounded operations (the conversions are exact), so the same
/// bits on every IEEE-754 binary32 target, within two f32 steps of the
/// exact point.
#[inline(always)]
const fn scaled_f32(d: u32, p: f32, inv: f32) -> f32 {
    let v = (d as i32 as f32 + p) * inv;
    if v < BELOW_ONE {
        v
    } else {
        BELOW_ONE
    }
}

/// One axis of a [`Rect`] as [`Ldbn::fill_rect`] maps into it: `[lo, end)`
/// with `end` exact in f64 and `hi` the largest f32 below it.
struct Axis {
    lo: f32,
    extent: f64,
    hi: f32,
}

impl Axis {
    fn new(lo: f32, extent: f32, strata: u32) -> Result<Axis, LdbnError> {
        let end = lo as f64 + extent as f64;
        if end > f32::MAX as f64 {
            return Err(LdbnError::BadRect);
        }
        // f32's step at the far end of the axis (the coarser end).
        let far = if end.abs() > (lo as f64).abs() { end as f32 } else { lo };
        if (extent as f64) < strata as f64 * f32_step(far) {
            return Err(LdbnError::RectTooFine);
        }
        let mut hi = end as f32;
        while hi as f64 >= end {
            hi = next_down(hi);
        }
        Ok(Axis { lo, extent: extent as f64, hi })
    }

    /// `lo + u·extent` rounded toward `lo`, kept in `[lo, hi]`.
    #[inline]
    fn map(&self, u: u32) -> f32 {
        let v = self.lo as f64 + to_f64(u) * self.extent;
        let mut f = v as f32;
        if f as f64 > v {
            f = next_down(f);
        }
        // Not `clamp`: it has an assertion (a panic path) for lo > hi.
        if f < self.lo {
            self.lo
        } else if f > self.hi {
            self.hi
        } else {
            f
        }
    }
}

/// The distance from `v` to the next f32 away from zero (its unit in the
/// last place; `2⁻¹⁴⁹` for subnormals).
fn f32_step(v: f32) -> f64 {
    let exp = ((v.to_bits() >> 23) & 0xff) as i32;
    let e = if exp == 0 { -149 } else { exp - 150 };
    // 2^e as f64, exactly (e ≥ −149 is a normal f64 exponent).
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// `v / 2³²` as f32, truncated (never rounded up): the 24 leading bits
/// scaled by a power of two, both exact.
const fn fixed_to_f32(v: u64) -> f32 {
    let bits = 64 - v.leading_zeros() as i32;
    let shift = if bits > 24 { bits - 24 } else { 0 };
    let m = (v >> shift) as f32;
    // 2^(shift − 32) with shift − 32 in −32..=8: a normal f32.
    m * f32::from_bits(((shift - 32 + 127) as u32) << 23)
}

/// The largest f32 below `f` (for finite `f`).
fn next_down(f: f32) -> f32 {
    let b = f.to_bits();
    if f == 0.0 {
        -f32::from_bits(1)
    } else if f > 0.0 {
        f32::from_bits(b - 1)
    } else {
        f32::from_bits(b + 1)
    }
}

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
    /// assert_eq!(h.fill(&w, &mut pts), 1024);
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

    /// Point `(i, j)` of `window` as `f32`.
    #[inline]
    #[must_use]
    pub const fn point_f32(&self, window: &Window, i: u32, j: u32) -> [f32; 2] {
        let [i, j] = window.wrap(i, j);
        point_f32(window, i, j, self.offsets(window.origin[0].wrapping_add(i), window.origin[1].wrapping_add(j)))
    }

    /// Writes the window's points row by row; returns the count written.
    pub fn fill(&self, window: &Window, out: &mut [[f32; 2]]) -> usize {
        with_maps!(window, |mx, my| fill_with(window, out, mx, my, |x, y| self.offsets(x, y)))
    }
}

/// The template set P_vdC of Eq. 4.5 (m = 1: no table at all).
pub const PVDC: Ldbn<'static> = match Ldbn::new(Entries::Nibbles(&[0]), 1, 1) {
    Ok(l) => l,
    Err(_) => panic!("P_vdC parameters are valid"),
};

// Unused when no table of this sampler is enabled.
#[allow(unused_macros)]
macro_rules! ldbn_from_tables {
    ($t:ident) => {
        // Shipped tables use m ≤ 16, one byte per stratum (build.rs checks),
        // reversed at compile time for the hot path.
        {
            const REVERSED: [u8; $t::ENTRIES.len()] = reverse_nibbles(&$t::ENTRIES);
            match Ldbn::new(Entries::Reversed(&REVERSED), $t::T as u32, $t::M as u32) {
                Ok(l) => Ok(Ldbn { min_distance: Some($t::MIN_DISTANCE), ..l }),
                Err(e) => Err(e),
            }
        }
    };
}

include!(concat!(env!("OUT_DIR"), "/profiles_ldbn.rs"));

#[cfg(test)]
mod tests {
    use super::*;

    /// The partial lookups the f32 paths use agree with the full offsets in
    /// every bit they keep, for nibble, byte and reversed tables (m = 8 and
    /// 16) at any stratum.
    #[test]
    fn partial_offsets_agree_with_the_full_ones() {
        let natural: [u8; 256] =
            core::array::from_fn(|i| (((i * 7 + i / 16 * 3) % 16) | (((i * 5 + i / 16 * 11) % 16) << 4)) as u8);
        let eight: [u8; 256] = core::array::from_fn(|i| natural[i] & 0x77);
        let reversed = reverse_nibbles(&natural);
        let reversed8 = reverse_nibbles(&eight);
        let wide: [u16; 256] = core::array::from_fn(|i| natural[i] as u16 & 0x0f0f);
        let tables = [
            Ldbn { entries: Entries::Reversed(&reversed), t_log2: 4, m_log2: 4, min_distance: None },
            Ldbn { entries: Entries::Reversed(&reversed8), t_log2: 4, m_log2: 3, min_distance: None },
            Ldbn { entries: Entries::Nibbles(&natural), t_log2: 4, m_log2: 4, min_distance: None },
            Ldbn { entries: Entries::Bytes(&wide), t_log2: 4, m_log2: 4, min_distance: None },
        ];
        let mut s = 0x243f_6a88_85a3_08d3u64;
        for _ in 0..20_000 {
            s = crate::parts::splitmix64(s);
            let (x, y) = (s as u32, (s >> 32) as u32);
            for l in &tables {
                let full = l.offsets(x, y);
                for bits in 1..=24 {
                    let keep = !(u32::MAX >> bits);
                    let top = l.offsets_top(x, y, bits);
                    assert_eq!([top[0] & keep, top[1] & keep], [full[0] & keep, full[1] & keep], "{bits} bits");
                }
                for bits in 1..=8 {
                    assert_eq!(l.top_bits(x, y, bits), [full[0] >> (32 - bits), full[1] >> (32 - bits)], "l = {bits}");
                }
            }
        }
    }
}
