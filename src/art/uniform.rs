//! Uniform sampling: one sample per tile of a window, laid on the grid layer.

use super::*;

impl<'a> Art<'a> {
    /// Uniform sampling: the sample of every tile of the window, row by
    /// row, mapped to [0, 1)² (x by the window width, y by its height).
    /// Returns how many were written (stops when `out` is full).
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::{ArtWindow, LLOYDFPO};
    /// let w = ArtWindow::new([u32::MAX - 2, 9], [6, 3]).unwrap(); // wraps at 2³²
    /// let mut pts = [[0.0f32; 2]; 18];
    /// assert_eq!(LLOYDFPO.fill_uniform(&w, &mut pts), 18);
    /// assert!(pts.iter().enumerate().all(|(k, p)| (p[0] * 6.0) as usize == k % 6));
    /// # }
    /// ```
    pub fn fill_uniform(&self, w: &ArtWindow, out: &mut [[f32; 2]]) -> usize {
        self.fill_with(w, out, |a, x| a.column_id(x))
    }

    /// Tile (i, j) of the window's uniform sampling, in its [0, 1)²: the
    /// point [`Art::fill_uniform`] writes at index j·width + i (indices wrap
    /// at the window's sides).
    ///
    /// ```
    /// # #[cfg(feature = "art-lloydfpo")] {
    /// use bluegrid::art::{ArtWindow, LLOYDFPO};
    /// let w = ArtWindow::new([u32::MAX - 2, 9], [6, 3]).unwrap();
    /// let mut pts = [[0.0f32; 2]; 18];
    /// LLOYDFPO.fill_uniform(&w, &mut pts);
    /// assert_eq!(LLOYDFPO.uniform_point(&w, 4, 2), pts[2 * 6 + 4]);
    /// # }
    /// ```
    #[inline]
    pub fn uniform_point(&self, w: &ArtWindow, i: u32, j: u32) -> [f32; 2] {
        let [i, j] = w.grid.wrap(i, j);
        let pair = self.pair(w.origin[0].wrapping_add(i), w.origin[1].wrapping_add(j));
        crate::grid::map::point_f32(&w.grid, i, j, self.point(pair))
    }

    #[inline]
    pub(super) fn fill_with(&self, w: &ArtWindow, out: &mut [[f32; 2]], id: impl Fn(&Self, u32) -> usize) -> usize {
        crate::grid::map::fill_offsets(&w.grid, out, |x, y| self.point(id(self, y) * self.n + id(self, x)))
    }
}

/// A window of top-level tiles, `[x0, x0 + w) × [y0, y0 + h)`; indices wrap
/// modulo 2³².
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArtWindow {
    pub(super) origin: [u32; 2],
    pub(super) size: [u32; 2],
    /// The same window as LDBN strata: uniform sampling maps a tile's
    /// point into the window's [0, 1)² exactly as LDBN maps a stratum's.
    pub(super) grid: crate::ldbn::Window,
}

impl ArtWindow {
    /// A window of `size` tiles at `origin`, at most 2²⁴ per side; indices
    /// wrap modulo 2³².
    ///
    /// ```
    /// use bluegrid::art::{ArtError, ArtWindow};
    /// assert_eq!(ArtWindow::new([0, 0], [16, 9]).unwrap().tiles(), 144);
    /// assert_eq!(ArtWindow::new([0, 0], [0, 9]), Err(ArtError::EmptyWindow));
    /// // Every sample lies inside its tile as a real number, so a side
    /// // holds at most 2²⁴ tiles (a tile then spans an f32 step).
    /// assert_eq!(ArtWindow::new([0, 0], [(1 << 24) + 1, 9]), Err(ArtError::TooFineForF32));
    /// ```
    pub const fn new(origin: [u32; 2], size: [u32; 2]) -> Result<ArtWindow, ArtError> {
        match crate::ldbn::Window::new(origin, size) {
            Ok(grid) if grid.resolves_f32() => Ok(ArtWindow { origin, size, grid }),
            Ok(_) => Err(ArtError::TooFineForF32),
            Err(_) => Err(ArtError::EmptyWindow),
        }
    }

    /// The window in GPU form (eight u32 words, the layout of LDBN's);
    /// every ART window has one (a side holds at most 2²⁴ tiles).
    ///
    /// ```
    /// use bluegrid::art::ArtWindow;
    /// assert!(ArtWindow::new([0, 0], [1920, 1080]).unwrap().gpu().is_some());
    /// assert!(ArtWindow::new([0, 0], [1 << 24, 2]).unwrap().gpu().is_some());
    /// ```
    #[must_use]
    pub const fn gpu(&self) -> Option<crate::ldbn::gpu::GpuWindow> {
        self.grid.gpu()
    }

    /// The origin tile.
    #[must_use]
    pub const fn origin(&self) -> [u32; 2] {
        self.origin
    }

    /// Width and height in tiles.
    #[must_use]
    pub const fn size(&self) -> [u32; 2] {
        self.size
    }

    /// Number of tiles.
    pub const fn tiles(&self) -> u64 {
        self.size[0] as u64 * self.size[1] as u64
    }
}
