//! Post-optimised ART (§5.6.2): own locations for 1 to 15 samples per tile.

use super::*;

/// Samples per tile a post-optimised table has locations for: 1 to 15
/// (m − 1 for 4×4 subdivision; 16 is the next octave).
pub const POSTOPT_COUNTS: u32 = 15;
/// Locations per ID pair of a post-optimised table: 1 + 2 + … + 15.
pub(super) use crate::check::POSTOPT_SLOTS;

/// Post-optimised ART (thesis §5.6.2), for a density known in advance:
/// every ID pair has its own k sample locations for each count k of 1…15
/// samples per tile, optimised on the torus for that count, and kept
/// coherent across counts (each sample's locations are low-passed over
/// the counts, ending at the point of the child that carries it
/// progressively), so tiles with different counts, and tiles one octave
/// apart, still fit together. One sample per tile is uniform ART.
///
/// The locations are 16-bit fixed point in the tile (value / 2¹⁶): 120
/// pairs of u16 per ID pair, about 1.9 MB for the 64×64 pairs of
/// `art-lloydfpo` (feature `art-postopt`, off by default).
///
/// ```
/// # #[cfg(feature = "art-postopt")] {
/// use bluegrid::art::{ArtError, ArtWindow, POSTOPT};
/// // About 2,000 samples at constant density: the plan picks the window
/// // and the count per tile.
/// let (side, k) = POSTOPT.plan(2000).unwrap();
/// assert_eq!(side * side * k, 2000);
/// let w = ArtWindow::new([0, 0], [side, side]).unwrap();
/// let mut pts = vec![[0.0f32; 2]; (side * side * k) as usize];
/// assert_eq!(POSTOPT.fill_uniform(&w, k, &mut pts), Ok(2000));
/// assert_eq!(POSTOPT.fill_uniform(&w, 16, &mut pts), Err(ArtError::CountOutOfRange));
/// # }
/// ```
#[derive(Clone, Copy, Debug)]
pub struct PostOpt<'a> {
    pub(super) art: Art<'a>,
    pub(super) loc: &'a [u16],
}

impl<'a> PostOpt<'a> {
    /// The post-optimised locations `locations` (`[pair][120][x, y]`, as
    /// `table-gen art-postopt` writes them) of the tile set `art`.
    pub const fn new(art: Art<'a>, locations: &'a [u16]) -> Result<PostOpt<'a>, ArtError> {
        if let Err(f) = crate::check::art_postopt(art.n, locations.len()) {
            return Err(ArtError::of(f));
        }
        Ok(PostOpt { art, loc: locations })
    }

    /// The tile set the locations belong to (its IDs, and its progressive
    /// and uniform sampling).
    pub const fn tiles(&self) -> &Art<'a> {
        &self.art
    }

    /// Bytes of the location table (the tile set's own tables come on top).
    pub const fn table_bytes(&self) -> usize {
        self.loc.len() * 2
    }

    /// Location `r` of the `k` samples of a tile with ID pair `pair`, in
    /// the tile's [0, 1)² as 16-bit fixed point; `None` unless
    /// 1 ≤ k ≤ [`POSTOPT_COUNTS`], r < k and the pair exists.
    #[inline]
    pub fn location(&self, pair: usize, k: u32, r: u32) -> Option<[u16; 2]> {
        if k == 0 || k > POSTOPT_COUNTS || r >= k {
            return None;
        }
        let at = pair.checked_mul(POSTOPT_SLOTS)?.checked_add((k * (k - 1) / 2 + r) as usize)?;
        match self.loc.get(at.saturating_mul(2)..at.saturating_mul(2).saturating_add(2)) {
            Some(&[x, y]) => Some([x, y]),
            _ => None,
        }
    }

    /// The square window side and count per tile whose side² · k is closest
    /// to `n` (ties to the larger window): `n` samples at constant density
    /// over the unit square, within 2% for every n ≥ 942 and within 4% for
    /// n ≥ 100 (tested at every n below 5,000 and every 97th to 10⁶),
    /// exactly for many n.
    pub fn plan(&self, n: u64) -> Result<(u32, u32), ArtError> {
        if n == 0 {
            return Err(ArtError::CountOutOfRange);
        }
        let mut best: Option<(u64, u32, u32)> = None;
        for k in 1..=POSTOPT_COUNTS {
            // ⌊√(n/k)⌋ = isqrt(⌊n/k⌋); the best side is it or the next.
            let root = (n / k as u64).isqrt();
            for side in [root, root + 1] {
                if side == 0 || side > 1 << 24 {
                    continue;
                }
                let err = side.saturating_mul(side).saturating_mul(k as u64).abs_diff(n);
                if best.is_none_or(|(e, s, _)| err < e || (err == e && side as u32 > s)) {
                    best = Some((err, side as u32, k));
                }
            }
        }
        match best {
            Some((_, side, k)) => Ok((side, k)),
            None => Err(ArtError::CountOutOfRange),
        }
    }

    /// Uniform sampling at `k` samples per tile: each tile of the window,
    /// row by row, writes its k post-optimised locations, mapped to the
    /// window's [0, 1)² (x by its width, y by its height). Returns how many
    /// were written (it stops when `out` is full).
    pub fn fill_uniform(&self, w: &ArtWindow, k: u32, out: &mut [[f32; 2]]) -> Result<usize, ArtError> {
        if k == 0 || k > POSTOPT_COUNTS {
            return Err(ArtError::CountOutOfRange);
        }
        let mut slots = out.iter_mut();
        let mut written = 0;
        for j in 0..w.size[1] {
            let row = self.art.column_id(w.origin[1].wrapping_add(j)) * self.art.n;
            for i in 0..w.size[0] {
                let pair = row + self.art.column_id(w.origin[0].wrapping_add(i));
                for r in 0..k {
                    let Some(slot) = slots.next() else { return Ok(written) };
                    let [x, y] = self.location(pair, k, r).unwrap_or([0, 0]);
                    *slot = crate::grid::map::point_f32(&w.grid, i, j, [(x as u32) << 16, (y as u32) << 16]);
                    written += 1;
                }
            }
        }
        Ok(written)
    }

    /// Adaptive sampling with the post-optimised locations: a cell of the
    /// subdivision whose expected count (the density at its centre times
    /// its area) rounds to at most 15 takes that many of its own
    /// locations; a denser cell is split into its 4×4 children. Children
    /// round by their rank as an ordered dither (rank r rounds up above
    /// (r + ½)/16), so siblings keep their parent's count, and top tiles
    /// round by [`Art::adaptive`]'s per-tile threshold θ, so the total
    /// follows the density's integral; neighbouring leaves of different
    /// counts or depths fit together by the table's coherence. Density and errors as in
    /// [`Art::adaptive`]; calls `f` with positions in the window's [0, 1)²
    /// and returns how many it emitted.
    ///
    /// ```
    /// # #[cfg(feature = "art-postopt")] {
    /// use bluegrid::art::{ArtWindow, FnDensity, POSTOPT};
    /// let w = ArtWindow::new([0, 0], [4, 4]).unwrap();
    /// let ramp = FnDensity::new(|p: [f64; 2]| 4000.0 * p[0], 4000.0).unwrap();
    /// let n = POSTOPT.adaptive(&w, &ramp, |_| ()).unwrap();
    /// assert!((1900..2100).contains(&n));
    /// # }
    /// ```
    pub fn adaptive(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        mut f: impl FnMut([f64; 2]),
    ) -> Result<u64, ArtError> {
        let mut emitted = 0u64;
        let mut emit = |p| {
            emitted += 1;
            f(p)
        };
        self.art.top_tiles(w, density, |ids, cell, area, theta| {
            self.leaf_or_split(w, density, area, ids, cell, theta, &mut emit)
        })?;
        Ok(emitted)
    }

    /// One cell: its rounded expected count of its own locations, or its
    /// 4×4 children.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn leaf_or_split(
        &self,
        w: &ArtWindow,
        density: &impl Density,
        area: f64,
        ids: [usize; 2],
        cell: &Cell,
        t: f64,
        f: &mut impl FnMut([f64; 2]),
    ) {
        let frame = cell.frame(w);
        let (lo, hi) = frame.bounds();
        let cell_area = area * frame.size * frame.size;
        if clean(density.max_over(lo, hi)) * cell_area < t {
            return;
        }
        let centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
        // Rounded by the threshold t: its fraction goes up where it exceeds t.
        let k = clean(density.at(centre)) * cell_area + (1.0 - t);
        if k < POSTOPT_COUNTS as f64 + 1.0 || cell.depth >= MAX_DEPTH {
            let k = k.min(POSTOPT_COUNTS as f64) as u32;
            let pair = ids[1] * self.art.n + ids[0];
            for r in 0..k {
                let [x, y] = self.location(pair, k, r).unwrap_or([0, 0]);
                let at = frame.at([x as f64 / 65536.0, y as f64 / 65536.0]);
                f([at[0].min(ONE_BELOW), at[1].min(ONE_BELOW)]);
            }
            return;
        }
        let pair = ids[1] * self.art.n + ids[0];
        for r in 0..16u32 {
            // The children's ranks are an ordered dither: child of rank r
            // rounds up above (r + ½)/16, so 16 siblings of equal expected
            // count c take c between them, not 16·round(c).
            let c = self.art.ranked(pair, r);
            let child = cell.child(c, [0; MAX_VISIT]);
            let t = (r as f64 + 0.5) / 16.0;
            self.leaf_or_split(w, density, area, self.art.child_ids(ids, c), &child, t, f);
        }
    }
}
