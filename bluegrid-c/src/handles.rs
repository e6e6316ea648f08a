//! Sampler handles and windows: a pixel sampler built once in the caller's
//! memory and sampled per call, seeded random windows with Rust's bits,
//! the firmware-sized LDBN fill, AA and ART windows, and the warps.

use super::{buffer, family, fill_counted, guard, ldbn, pixel_status, put, window, BluegridStatus, Family};
use bluegrid::aa::AaWindow;
use bluegrid::art::ArtWindow;
use bluegrid::ldbn::Window;
use bluegrid::pixel::PixelSampler;

/// A window of strata as C sees it: origin and size.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BluegridWindow {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

/// A window of `width` × `height` strata at the seeded random origin of
/// `Window::random(seed, [width, height])` (the same bits as Rust), into
/// `*out`; pass its fields to `bluegrid_ldbn_fill`. With `aligned`, the
/// origin of `Window::random_aligned` (rounded down to a multiple of a
/// power-of-two side, so the window is Latin).
///
/// # Safety
/// `out` must be null or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_window_random(
    seed: u64,
    width: u32,
    height: u32,
    aligned: bool,
    out: *mut BluegridWindow,
) -> BluegridStatus {
    guard(|| {
        let w =
            if aligned { Window::random_aligned(seed, [width, height]) } else { Window::random(seed, [width, height]) };
        let w = w.map_err(|_| BluegridStatus::BadWindow)?;
        let [x0, y0] = w.origin();
        // SAFETY: the caller's promise on `out`.
        unsafe { put(out, BluegridWindow { x0, y0, width, height }) }
    })
}

/// `bluegrid_ldbn_fill` in the least code, for firmware: the same points,
/// bit for bit, from `Ldbn::fill_compact` (a few hundred bytes of
/// Cortex-M4F code where the vectorised fill is several kilobytes).
///
/// # Safety
/// As `bluegrid_ldbn_fill`.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_ldbn_fill_compact(
    profile: u32,
    x0: u32,
    y0: u32,
    width: u32,
    height: u32,
    xy: *mut f32,
    capacity: usize,
    count: *mut usize,
) -> BluegridStatus {
    guard(|| {
        let (l, w) = (ldbn(profile)?, window(x0, y0, width, height)?);
        let n = usize::try_from(w.len()).map_err(|_| BluegridStatus::BadWindow)?;
        // SAFETY: the caller's promises on `xy` and `count`.
        unsafe {
            fill_counted(n, xy, capacity, count, |out| {
                l.fill_compact(&w, out).map(drop).map_err(|_| BluegridStatus::BadWindow)
            })
        }
    })
}

/// A pixel sampler in the caller's memory (stack, static or heap): made
/// once by `bluegrid_pixel_sampler_init`, then sampled per call without
/// rebuilding. Opaque; copy it freely. Immutable once made, so any number
/// of threads may sample one handle at once.
#[repr(C)]
#[derive(Clone, Copy)]
pub struct BluegridPixelSampler {
    opaque: [u64; 32],
}

/// An empty handle (all zero), which the sampling functions refuse with
/// `BadHandle` until `bluegrid_pixel_sampler_init` fills it.
impl Default for BluegridPixelSampler {
    fn default() -> BluegridPixelSampler {
        BluegridPixelSampler { opaque: [0; 32] }
    }
}

/// Marks a handle `bluegrid_pixel_sampler_init` made.
const PIXEL_MAGIC: u64 = 0x626c_7565_7069_7831;

/// What a handle holds.
#[repr(C)]
#[derive(Clone, Copy)]
struct PixelHandle {
    magic: u64,
    sampler: PixelSampler<'static>,
}

const _: () = assert!(
    core::mem::size_of::<PixelHandle>() <= core::mem::size_of::<BluegridPixelSampler>()
        && core::mem::align_of::<PixelHandle>() <= core::mem::align_of::<BluegridPixelSampler>()
);

/// Makes the pixel sampler of `bluegrid_pixel_sample_2d`'s parameters in
/// `*handle`: `PixelSampler::new(profile, [width, height], spp, seed)
/// .with_frame(frame)`. LDBN profiles only.
///
/// # Safety
/// `handle` must be null or valid for one write of a
/// `BluegridPixelSampler`.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_pixel_sampler_init(
    handle: *mut BluegridPixelSampler,
    profile: u32,
    width: u32,
    height: u32,
    spp: u32,
    seed: u64,
    frame: u64,
) -> BluegridStatus {
    guard(|| {
        if handle.is_null() {
            return Err(BluegridStatus::NullPointer);
        }
        let l = ldbn(profile)?;
        let sampler = PixelSampler::new(&l, [width, height], spp, seed).map_err(pixel_status)?.with_frame(frame);
        let mut h = BluegridPixelSampler { opaque: [0; 32] };
        // SAFETY: `PixelHandle` fits in the opaque words and their alignment
        // (asserted at compile time); it is Copy and holds only 'static
        // references.
        unsafe { h.opaque.as_mut_ptr().cast::<PixelHandle>().write(PixelHandle { magic: PIXEL_MAGIC, sampler }) };
        // SAFETY: checked non-null; the caller promises it is writable.
        unsafe { handle.write(h) };
        Ok(())
    })
}

/// The sampler in `handle`, if `bluegrid_pixel_sampler_init` made it.
///
/// # Safety
/// `handle` must be null or point to a `BluegridPixelSampler`.
unsafe fn pixel<'h>(handle: *const BluegridPixelSampler) -> Result<&'h PixelSampler<'static>, BluegridStatus> {
    if handle.is_null() {
        return Err(BluegridStatus::NullPointer);
    }
    // SAFETY: readable by the caller's promise; any bits are a valid u64.
    let words = unsafe { &(*handle).opaque };
    if words[0] != PIXEL_MAGIC {
        return Err(BluegridStatus::BadHandle);
    }
    // SAFETY: the magic says `bluegrid_pixel_sampler_init` wrote a
    // `PixelHandle` here (or a copy of one), aligned as the words are; it
    // is read in place, not copied, and the caller keeps it for the call.
    Ok(unsafe { &(*words.as_ptr().cast::<PixelHandle>()).sampler })
}

/// Sample `index` of pixel (px, py) for pair `pair` from a handle: the
/// bits of `bluegrid_pixel_sample_2d` with the handle's parameters.
///
/// # Safety
/// `handle` must be null or point to a `BluegridPixelSampler`; `out` null
/// or valid for two writes of `float`.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_pixel_sampler_sample_2d(
    handle: *const BluegridPixelSampler,
    px: u32,
    py: u32,
    index: u32,
    pair: u32,
    out: *mut f32,
) -> BluegridStatus {
    guard(|| {
        // SAFETY: the caller's promises.
        let s = unsafe { pixel(handle)? };
        let p = s.sample_2d([px, py], index, pair).map_err(pixel_status)?;
        unsafe { put(out.cast::<[f32; 2]>(), p) }
    })
}

/// Sample `index` of pixel (px, py) for the single dimension `dim`
/// (`PixelSampler::sample_1d`).
///
/// # Safety
/// `handle` must be null or point to a `BluegridPixelSampler`; `out` null
/// or valid for one write of `float`.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_pixel_sampler_sample_1d(
    handle: *const BluegridPixelSampler,
    px: u32,
    py: u32,
    index: u32,
    dim: u32,
    out: *mut f32,
) -> BluegridStatus {
    guard(|| {
        // SAFETY: the caller's promises.
        let s = unsafe { pixel(handle)? };
        let v = s.sample_1d([px, py], index, dim).map_err(pixel_status)?;
        unsafe { put(out, v) }
    })
}

/// The points of an AA window of grid steps [x0, x0 + width) × [y0, y0 +
/// height), mapped to its unit square, as x, y pairs: what
/// `Aa::fill_unit_f32` gives. When they all fit, `*count` receives how many
/// were written; otherwise the first `capacity` are, `*count` receives an
/// upper bound (the lattice points within the displacement margin) and the
/// status is `BLUEGRID_STATUS_BUFFER_TOO_SHORT`. AA profiles only.
///
/// # Safety
/// `xy` must be null or valid for 2·`capacity` writes of `float`; `count`
/// null or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_aa_fill(
    profile: u32,
    x0: i64,
    y0: i64,
    width: u64,
    height: u64,
    xy: *mut f32,
    capacity: usize,
    count: *mut usize,
) -> BluegridStatus {
    guard(|| {
        let Family::Aa(a) = family(profile)? else { return Err(BluegridStatus::WrongSampler) };
        let w = AaWindow::new([x0, y0], [width, height]).map_err(|_| BluegridStatus::BadWindow)?;
        if count.is_null() {
            return Err(BluegridStatus::NullPointer);
        }
        // SAFETY: the caller's promises on `xy` and `count`.
        let out = unsafe { buffer(xy.cast::<[f32; 2]>(), capacity)? };
        let n = a.fill_unit_f32(&w, out);
        // All of them unless the buffer filled up and a point follows (at
        // most capacity + 1 points walked to tell).
        let complete = n < capacity || {
            let mut seen = 0usize;
            a.for_each_while(&w, |_| {
                seen += 1;
                seen <= n
            });
            seen <= n
        };
        let m = 2 * a.margin().max(0) as u64;
        let bound = (width.saturating_add(m + 2)).saturating_mul(height.saturating_add(m + 2));
        let total = if complete { n } else { usize::try_from(bound).unwrap_or(usize::MAX) };
        unsafe { put(count, total)? };
        if complete {
            Ok(())
        } else {
            Err(BluegridStatus::BufferTooShort)
        }
    })
}

/// Uniform ART over a window of `width` × `height` tiles at (x0, y0): one
/// sample per tile, row by row, in the window's unit square (what
/// `Art::fill_uniform` gives). `*count` receives width·height; a shorter
/// buffer gets the first `capacity` and `BLUEGRID_STATUS_BUFFER_TOO_SHORT`.
/// ART profiles only.
///
/// # Safety
/// `xy` must be null or valid for 2·`capacity` writes of `float`; `count`
/// null or valid for one write.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_art_fill_uniform(
    profile: u32,
    x0: u32,
    y0: u32,
    width: u32,
    height: u32,
    xy: *mut f32,
    capacity: usize,
    count: *mut usize,
) -> BluegridStatus {
    guard(|| {
        let Family::Art(a) = family(profile)? else { return Err(BluegridStatus::WrongSampler) };
        let w = ArtWindow::new([x0, y0], [width, height]).map_err(|_| BluegridStatus::BadWindow)?;
        let n = usize::try_from(w.tiles()).map_err(|_| BluegridStatus::BadWindow)?;
        // SAFETY: the caller's promises on `xy` and `count`.
        unsafe {
            fill_counted(n, xy, capacity, count, |out| {
                a.fill_uniform(&w, out);
                Ok(())
            })
        }
    })
}

/// The measure-preserving maps of the unit square that `bluegrid::warp`
/// names, by number: what `bluegrid_warp` computes.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BluegridWarp {
    /// Shirley–Chiu concentric map to the unit disk (x, y; z = 0).
    DiskConcentric = 0,
    /// Uniform on the unit hemisphere around +z.
    HemisphereUniform = 1,
    /// Cosine-weighted on the unit hemisphere around +z.
    HemisphereCosine = 2,
    /// Uniform on the unit sphere.
    SphereUniform = 3,
    /// Uniform barycentric coordinates of a triangle.
    TriangleUniform = 4,
}

/// Warps the unit-square point (u0, u1) by `warp` (a `BluegridWarp`
/// number) into `out[0..3]` (a disk point has `out[2] = 0`): the bits of the
/// Rust function.
///
/// # Safety
/// `out` must be null or valid for three writes of `float`.
#[no_mangle]
pub unsafe extern "C" fn bluegrid_warp(warp: u32, u0: f32, u1: f32, out: *mut f32) -> BluegridStatus {
    use bluegrid::warp;
    guard(|| {
        let u = [u0, u1];
        let p = match warp {
            0 => {
                let [x, y] = warp::disk_concentric(u);
                [x, y, 0.0]
            }
            1 => warp::hemisphere_uniform(u),
            2 => warp::hemisphere_cosine(u),
            3 => warp::sphere_uniform(u),
            4 => warp::triangle_uniform(u),
            _ => return Err(BluegridStatus::OutOfRange),
        };
        // SAFETY: the caller's promise on `out`.
        unsafe { put(out.cast::<[f32; 3]>(), p) }
    })
}
