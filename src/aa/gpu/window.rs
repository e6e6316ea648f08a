//! AA windows and rows in GPU form.

use super::*;

/// A point of a row walk ([`GpuAa::row_start`]): a set grid point of a
/// scan row and its index, or past the row's end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GpuAaRow {
    /// Scan column, `u32::MAX` past the end of the row.
    pub(super) gx: u32,
    pub(super) gy: u32,
    /// dX of the grid point, (low, high) words.
    pub(super) d: [u32; 2],
    /// The row's ID, ID(dY).
    pub(super) id: u32,
}

impl GpuAaRow {
    /// Whether the walk is still on a grid point of the row.
    #[must_use]
    pub const fn live(&self) -> bool {
        self.gx != u32::MAX
    }

    /// The scan column of the current grid point.
    #[must_use]
    pub const fn column(&self) -> u32 {
        self.gx
    }
}

/// A window in GPU form: eight u32 words ([`GpuAaWindow::words`], also its
/// `repr(C)` layout).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(C)]
pub struct GpuAaWindow {
    /// The scan grid's first point, [`MAX_MARGIN`] steps before the
    /// window's origin: x then y, each as (low, high) words of its i64.
    pub(super) scan_origin: [[u32; 2]; 2],
    pub(super) size: [u32; 2],
    /// [`Aa::fill_unit_f32`]'s scale per axis, as f32 bits.
    pub(super) scale: [u32; 2],
}

impl AaWindow {
    /// This window in GPU form, where it has one: both sides at most
    /// [`GPU_MAX_SIDE`] grid steps. `None` otherwise.
    ///
    /// ```
    /// use bluegrid::aa::{AaWindow, HEADROOM};
    /// assert!(AaWindow::new([i64::MIN + HEADROOM, 0], [1 << 18, 7]).unwrap().gpu().is_some());
    /// assert!(AaWindow::new([0, 0], [(1 << 18) + 1, 7]).unwrap().gpu().is_none());
    /// ```
    #[must_use]
    pub const fn gpu(&self) -> Option<GpuAaWindow> {
        if self.size[0] > GPU_MAX_SIDE || self.size[1] > GPU_MAX_SIDE {
            return None;
        }
        Some(GpuAaWindow {
            scan_origin: [scan_start(self.origin[0]), scan_start(self.origin[1])],
            size: [self.size[0] as u32, self.size[1] as u32],
            scale: [unit_scale_f32(self.size[0]).to_bits(), unit_scale_f32(self.size[1]).to_bits()],
        })
    }
}

/// The scan's first grid coordinate for a window origin `v`, as (low, high)
/// words; a window keeps [`super::HEADROOM`] (more than the reach) from the
/// i64 limits, so it does not wrap.
pub(super) const fn scan_start(v: i64) -> [u32; 2] {
    let s = v - REACH as i64;
    [s as u32, (s >> 32) as u32]
}

impl GpuAaWindow {
    /// The eight words: the scan origin (x low, x high, y low, y high),
    /// the window's width and height in grid steps, and the f32 bits of
    /// the two unit scales.
    #[must_use]
    pub const fn words(&self) -> [u32; 8] {
        let [[a, b], [c, d]] = self.scan_origin;
        [a, b, c, d, self.size[0], self.size[1], self.scale[0], self.scale[1]]
    }

    /// A position relative to the origin ([`GpuAa::window_rel`],
    /// [`GpuAa::row_hit`]) in the window's [0, 1)², exactly as
    /// [`Aa::fill_unit_f32`] maps it.
    #[must_use]
    pub const fn unit(&self, rel: [i32; 2]) -> [f32; 2] {
        [unit(rel[0], self.scale[0]), unit(rel[1], self.scale[1])]
    }

    /// The scan grid: every grid point whose sample can fall in the
    /// window, the window grown by [`MAX_MARGIN`] steps on each side.
    #[must_use]
    pub const fn scan_size(&self) -> [u32; 2] {
        [self.size[0] + 2 * REACH, self.size[1] + 2 * REACH]
    }
}
