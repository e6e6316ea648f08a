//! Multi-class ART (§5.4.2): K sample sets that share one domain.

use super::*;

/// Multi-class ART (thesis §5.4.2): K samples per tile, one of each class
/// 0…K−1, such that every class alone and all K together are blue noise,
/// for sampling where a few independent sample sets share one domain
/// (area lights: one class per light, or per frame). A flat tiling of
/// 15-letter Thue–Morse IDs (44 per axis), optimised on the 48×48 torus for
/// each K of [`MultiClass::classes`]; locations are 16-bit fixed point in
/// the tile. Table `art-multiclass` (feature `art-multiclass`, 70 KB, off
/// by default).
///
/// Spacing: the table's repair gives samples of one class at least
/// 0.70 r_max between them and any two samples 0.60 r_max (r_max of one
/// sample per tile, and of K per tile), on the torus that holds every 3×3
/// neighbourhood of tiles the plane can produce. After the 16-bit rounding
/// `tests/art_multiclass.rs` checks 0.69 and 0.59 over 48×48 tiles at five
/// extreme origins, the 2³² wrap among them.
///
/// ```
/// # #[cfg(feature = "art-multiclass")] {
/// use bluegrid::art::{ArtError, ArtWindow, MULTICLASS};
/// // Three classes over 37×37 tiles: 4,107 samples, each with its class.
/// let w = ArtWindow::new([0, 0], [37, 37]).unwrap();
/// let mut per_class = [0usize; 3];
/// let n = MULTICLASS.for_each(&w, 3, |p, class| {
///     assert!(p[0] < 1.0 && p[1] < 1.0);
///     per_class[class as usize] += 1;
/// });
/// assert_eq!(n, Ok(4107));
/// assert_eq!(per_class, [1369; 3]);
/// assert_eq!(MULTICLASS.for_each(&w, 9, |_, _| ()), Err(ArtError::ClassOutOfRange));
/// # }
/// ```
#[derive(Clone, Copy, Debug)]
pub struct MultiClass<'a> {
    pub(super) column_ids: &'a [u8],
    pub(super) loc: &'a [u16],
    pub(super) n: usize,
    pub(super) max_classes: u32,
}

// First location slot of K classes: K = 2 starts at 0, then 2, 5, 9, …
pub(super) use crate::check::multiclass_slot;

impl<'a> MultiClass<'a> {
    /// Most classes a multi-class table may hold.
    pub const MAX_CLASSES: u32 = crate::check::MAX_CLASSES;

    /// The tables of `table-gen art-multiclass`: the 32×4 column-ID table of
    /// `ids` IDs per axis, and `locations` (`[pair][slot][x, y]`, the K
    /// locations of each K = 2…`max_classes` in turn, 16-bit fixed point).
    pub const fn new(
        column_ids: &'a [u8],
        ids: usize,
        max_classes: u32,
        locations: &'a [u16],
    ) -> Result<MultiClass<'a>, ArtError> {
        if let Err(f) = crate::check::art_multiclass(column_ids, ids, max_classes, locations.len()) {
            return Err(ArtError::of(f));
        }
        Ok(MultiClass { column_ids, loc: locations, n: ids, max_classes })
    }

    /// The class counts K the table holds (2 to 4 for the shipped table).
    pub const fn classes(&self) -> core::ops::RangeInclusive<u32> {
        2..=self.max_classes
    }

    /// IDs per axis (44 for the shipped table).
    pub const fn ids_per_axis(&self) -> usize {
        self.n
    }

    /// Bytes of tables read.
    pub const fn table_bytes(&self) -> usize {
        self.column_ids.len() + 2 * self.loc.len()
    }

    /// The ID of column (or row) `x` of the tiling, O(1) as
    /// [`Art::column_id`]. Positions wrap modulo 2³².
    #[inline]
    pub fn column_id(&self, x: u32) -> usize {
        column_id_in(self.column_ids, self.n, x)
    }

    /// The location of `class` among `k` classes in a tile with ID pair
    /// `pair` (`row · N + col`), in the tile's [0, 1)² as 16-bit fixed
    /// point; `None` unless k is in [`MultiClass::classes`], class < k and
    /// the pair exists.
    #[inline]
    pub fn location(&self, pair: usize, k: u32, class: u32) -> Option<[u16; 2]> {
        if k < 2 || k > self.max_classes || class >= k || pair >= self.n * self.n {
            return None;
        }
        let at = pair * multiclass_slot(self.max_classes + 1) + multiclass_slot(k) + class as usize;
        match self.loc.get(2 * at..2 * at + 2) {
            Some(&[x, y]) => Some([x, y]),
            _ => None,
        }
    }

    pub(super) fn check(&self, k: u32) -> Result<(), ArtError> {
        if self.classes().contains(&k) {
            Ok(())
        } else {
            Err(ArtError::ClassOutOfRange)
        }
    }

    /// Every sample of the window's tiles at `k` classes: tiles row by row,
    /// each tile's classes 0…k−1 in turn, as (position in the window's
    /// [0, 1)², x by its width and y by its height; class). Returns how
    /// many it emitted, the window's tiles times k.
    pub fn for_each(&self, w: &ArtWindow, k: u32, mut f: impl FnMut([f32; 2], u32)) -> Result<u64, ArtError> {
        self.check(k)?;
        for j in 0..w.size[1] {
            let row = self.column_id(w.origin[1].wrapping_add(j)) * self.n;
            for i in 0..w.size[0] {
                let pair = row + self.column_id(w.origin[0].wrapping_add(i));
                for c in 0..k {
                    f(self.point(w, pair, i, j, k, c), c);
                }
            }
        }
        Ok(w.tiles().saturating_mul(k as u64))
    }

    #[inline]
    pub(super) fn point(&self, w: &ArtWindow, pair: usize, i: u32, j: u32, k: u32, class: u32) -> [f32; 2] {
        let [x, y] = self.location(pair, k, class).unwrap_or([0, 0]);
        crate::grid::map::point_f32(&w.grid, i, j, [(x as u32) << 16, (y as u32) << 16])
    }

    /// As [`MultiClass::for_each`] into a buffer: sample s has class
    /// s mod k. Returns how many were written (it stops when `out` is full).
    ///
    /// ```
    /// # #[cfg(feature = "art-multiclass")] {
    /// use bluegrid::art::{ArtWindow, MULTICLASS};
    /// let w = ArtWindow::new([u32::MAX - 3, 9], [8, 8]).unwrap();
    /// let mut pts = [[0.0f32; 2]; 8 * 8 * 4];
    /// assert_eq!(MULTICLASS.fill(&w, 4, &mut pts), Ok(256));
    /// let mut class2 = [[0.0f32; 2]; 64];
    /// assert_eq!(MULTICLASS.fill_class(&w, 4, 2, &mut class2), Ok(64));
    /// assert_eq!(class2[5], pts[4 * 5 + 2]);
    /// # }
    /// ```
    pub fn fill(&self, w: &ArtWindow, k: u32, out: &mut [[f32; 2]]) -> Result<usize, ArtError> {
        self.check(k)?;
        let mut slots = out.iter_mut();
        let mut written = 0;
        for j in 0..w.size[1] {
            let row = self.column_id(w.origin[1].wrapping_add(j)) * self.n;
            for i in 0..w.size[0] {
                let pair = row + self.column_id(w.origin[0].wrapping_add(i));
                for c in 0..k {
                    let Some(slot) = slots.next() else { return Ok(written) };
                    *slot = self.point(w, pair, i, j, k, c);
                    written += 1;
                }
            }
        }
        Ok(written)
    }

    /// The samples of one class among `k`: one per tile, row by row (what
    /// [`MultiClass::fill`] writes at every k-th slot from `class`).
    pub fn fill_class(&self, w: &ArtWindow, k: u32, class: u32, out: &mut [[f32; 2]]) -> Result<usize, ArtError> {
        self.check(k)?;
        if class >= k {
            return Err(ArtError::ClassOutOfRange);
        }
        // k and class are checked: per point only the pair's slot remains.
        let (stride, first) = (multiclass_slot(self.max_classes + 1), multiclass_slot(k) + class as usize);
        Ok(crate::grid::map::fill_offsets(&w.grid, out, |x, y| {
            let at = 2 * ((self.column_id(y) * self.n + self.column_id(x)) * stride + first);
            match self.loc.get(at..at + 2) {
                Some(&[u, v]) => [(u as u32) << 16, (v as u32) << 16],
                _ => [0, 0],
            }
        }))
    }
}
