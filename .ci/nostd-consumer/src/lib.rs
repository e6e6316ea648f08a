//! A firmware-style consumer of bluegrid: no std, no alloc, abort on panic,
//! and only the table profiles its features name. Every exported function
//! calls one sampling path with arguments the optimiser cannot see, so the
//! cdylib holds exactly the code those paths need, and a panic symbol in it
//! is a panic path in bluegrid.
#![no_std]

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {}
}

// Only the requested tables may be compiled in.
const _: () = assert!(
    bluegrid::tables::COMPILED_TABLES.len()
        == cfg!(feature = "ldbn") as usize
            + cfg!(feature = "ldbn-balanced64") as usize
            + cfg!(feature = "ldbn-lloydfpo") as usize
            + cfg!(feature = "aa") as usize
            + cfg!(feature = "aa-fpo") as usize
            + cfg!(feature = "art") as usize
            + cfg!(feature = "art-multiclass") as usize
            + cfg!(feature = "pixel-screen") as usize
);

/// A caller's buffer, as C passes it; empty for a null pointer.
#[allow(dead_code)]
fn buffer<'a, T>(out: *mut T, len: usize) -> &'a mut [T] {
    if out.is_null() {
        return &mut [];
    }
    // SAFETY: the C caller promises `len` writable, aligned elements. This
    // shim is the only unsafe code, and bluegrid itself forbids it.
    unsafe { core::slice::from_raw_parts_mut(out, len) }
}

/// One coordinate of the base-2 radical inverse.
#[no_mangle]
pub extern "C" fn bluegrid_radical_inverse(i: u32) -> f32 {
    bluegrid::parts::to_f32(bluegrid::parts::van_der_corput(i))
}

#[cfg(any(feature = "ldbn", feature = "ldbn-balanced64", feature = "ldbn-lloydfpo"))]
mod ldbn {
    use super::buffer;
    use bluegrid::ldbn::{Ldbn, LdbnHashed, Rect, Window};

    #[cfg(feature = "ldbn")]
    const L: Ldbn<'static> = bluegrid::ldbn::BALANCED;
    #[cfg(all(not(feature = "ldbn"), feature = "ldbn-balanced64"))]
    const L: Ldbn<'static> = bluegrid::ldbn::BALANCED64;
    #[cfg(all(not(feature = "ldbn"), not(feature = "ldbn-balanced64"), feature = "ldbn-lloydfpo"))]
    const L: Ldbn<'static> = bluegrid::ldbn::LLOYDFPO;

    fn window(x: u32, y: u32, size: u32, shift: u64) -> Option<Window> {
        let w = Window::square([x, y], size).ok()?;
        Some(if shift != 0 { w.with_shift(shift) } else { w })
    }

    /// Points of a world rectangle at a guaranteed spacing, as a game
    /// streaming chunks would ask for them.
    #[no_mangle]
    pub extern "C" fn bluegrid_scatter_ldbn(
        rect: &[f64; 4],
        spacing: f64,
        seed: u64,
        out: *mut [f64; 2],
        len: usize,
    ) -> i64 {
        use bluegrid::scatter::{Scatter, WorldRect};
        let (Ok(s), Ok(r)) =
            (Scatter::with_spacing(&L, spacing, seed), WorldRect::new([rect[0], rect[1]], [rect[2], rect[3]]))
        else {
            return -1;
        };
        match s.fill(&r, buffer(out, len)) {
            Ok((n, _)) => n as i64,
            Err(_) => -1,
        }
    }

    /// A renderer's pixel sample (2D and 1D), as a shader would call it.
    #[no_mangle]
    pub extern "C" fn bluegrid_pixel_sample(
        size: &[u32; 2],
        spp: u32,
        px: &[u32; 2],
        i: u32,
        pair: u32,
        out: &mut [f32; 3],
    ) -> bool {
        let Ok(s) = bluegrid::pixel::PixelSampler::new(&L, *size, spp, 7) else { return false };
        match (s.with_frame(pair as u64).sample_2d(*px, i, pair), s.sample_1d(*px, i, pair)) {
            (Ok([u, v]), Ok(w)) => {
                *out = [u, v, w];
                true
            }
            _ => false,
        }
    }

    /// One point of any window, as firmware would call it per sample.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_point(x: u32, y: u32, size: u32, i: u32, j: u32, out: &mut [f32; 2]) -> bool {
        let Some(w) = window(x, y, size, 0) else { return false };
        *out = L.point_f32(&w, i, j);
        true
    }

    /// The GPU form (u32 and f32 only), as a shader runs it.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_gpu_point(
        w: &bluegrid::ldbn::gpu::GpuWindow,
        i: u32,
        j: u32,
        out: &mut [f32; 2],
    ) -> bool {
        use bluegrid::ldbn::gpu::GpuTable;
        #[cfg(any(feature = "ldbn", not(feature = "ldbn-balanced64")))]
        const G: Option<GpuTable<4096>> = GpuTable::new(&L);
        #[cfg(all(not(feature = "ldbn"), feature = "ldbn-balanced64"))]
        const G: Option<GpuTable<1024>> = GpuTable::new(&L);
        match G {
            Some(g) => {
                *out = g.point_f32(w, i, j);
                true
            }
            None => false,
        }
    }

    /// The table-free sampler's GPU form.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_hashed_gpu_point(
        w: &bluegrid::ldbn::gpu::GpuWindow,
        seed: u32,
        i: u32,
        j: u32,
        out: &mut [f32; 2],
    ) -> bool {
        match bluegrid::ldbn::LdbnHashed::new(16, seed) {
            Ok(h) => {
                *out = h.gpu_point_f32(w, i, j);
                true
            }
            Err(_) => false,
        }
    }

    /// The same in f64 and in fixed point.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_point_exact(x: u32, y: u32, size: u32, i: u32, j: u32, out: &mut [f64; 2]) -> u64 {
        let Some(w) = window(x, y, size, 0) else { return 0 };
        *out = L.point_f64(&w, i, j);
        let f = L.point_fixed(&w, i, j);
        ((f[1] as u64) << 32) | f[0] as u64
    }

    /// The batched fill into a caller's buffer of any length.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_fill(
        x: u32,
        y: u32,
        size: u32,
        shift: u64,
        out: *mut [f32; 2],
        len: usize,
    ) -> usize {
        let Some(w) = window(x, y, size, shift) else { return 0 };
        L.fill(&w, buffer(out, len)).unwrap_or(0)
    }

    /// The firmware-sized fill: the same points in the least code.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_fill_compact(
        x: u32,
        y: u32,
        size: u32,
        shift: u64,
        out: *mut [f32; 2],
        len: usize,
    ) -> usize {
        let Some(w) = window(x, y, size, shift) else { return 0 };
        L.fill_compact(&w, buffer(out, len)).unwrap_or(0)
    }

    /// The fill mapped into a rectangle.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_fill_rect(size: u32, r: &[f32; 4], out: *mut [f32; 2], len: usize) -> usize {
        let (Some(w), Ok(r)) = (window(0, 0, size, 0), Rect::new(r[0], r[1], r[2], r[3])) else { return 0 };
        L.fill_rect(&w, &r, buffer(out, len)).unwrap_or(0)
    }

    /// The iterator.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_sum(size: u32) -> f32 {
        let Some(w) = window(0, 0, size, 0) else { return 0.0 };
        L.points(&w).map(|p| p[0] + p[1]).sum()
    }

    /// The table-free variant, per point and batched.
    #[no_mangle]
    pub extern "C" fn bluegrid_ldbn_hashed(m: u32, seed: u32, size: u32, out: *mut [f32; 2], len: usize) -> usize {
        let (Ok(h), Some(w)) = (LdbnHashed::new(m, seed), window(0, 0, size, 0)) else { return 0 };
        let buf = buffer(out, len);
        if let Some(first) = buf.first_mut() {
            *first = h.point_f32(&w, m, seed);
        }
        h.fill(&w, buf).unwrap_or(0)
    }
}

#[cfg(any(feature = "aa", feature = "aa-fpo"))]
mod aa {
    use super::buffer;
    use bluegrid::aa::{Aa, AaWindow};

    #[cfg(feature = "aa")]
    const A: Aa<'static> = bluegrid::aa::FPO16;
    #[cfg(all(not(feature = "aa"), feature = "aa-fpo"))]
    const A: Aa<'static> = bluegrid::aa::FPO;

    /// Scatters a patch of an unbounded world at grid origin (x, y).
    #[no_mangle]
    pub extern "C" fn bluegrid_aa_fill(x: i64, y: i64, w: u64, h: u64, out: *mut [f32; 2], len: usize) -> usize {
        match AaWindow::new([x, y], [w, h]) {
            Ok(win) => A.fill_unit_f32(&win, buffer(out, len)),
            Err(_) => 0,
        }
    }

    /// The same in f64, and the count.
    #[no_mangle]
    pub extern "C" fn bluegrid_aa_fill_f64(x: i64, y: i64, w: u64, h: u64, out: *mut [f64; 2], len: usize) -> usize {
        match AaWindow::new([x, y], [w, h]) {
            Ok(win) => A.fill_unit_f64(&win, buffer(out, len)) + A.count(&win),
            Err(_) => 0,
        }
    }

    /// Per grid point: ID and displaced position; a window sized by count.
    #[no_mangle]
    pub extern "C" fn bluegrid_aa_sample(x: i64, y: i64, n: u64, out: &mut [f64; 2]) -> i32 {
        if let Some(p) = A.sample(x, y) {
            *out = p.position();
        }
        match AaWindow::for_count([x, y], n, A.density()) {
            Ok(w) => w.size()[0] as i32,
            Err(_) => -1,
        }
    }

    /// The plain pattern for any α: the constructor's checks at run time.
    /// AA Patterns scattered over a world rectangle at a guaranteed spacing.
    #[no_mangle]
    pub extern "C" fn bluegrid_scatter_aa(
        rect: &[f64; 4],
        spacing: f64,
        seed: u64,
        out: *mut [f64; 2],
        len: usize,
    ) -> i64 {
        use bluegrid::scatter::{Scatter, WorldRect};
        let (Ok(s), Ok(r)) =
            (Scatter::with_spacing(&A, spacing, seed), WorldRect::new([rect[0], rect[1]], [rect[2], rect[3]]))
        else {
            return -1;
        };
        match s.fill(&r, buffer(out, len)) {
            Ok((n, _)) => n as i64,
            Err(_) => -1,
        }
    }

    #[no_mangle]
    pub extern "C" fn bluegrid_aa_vanilla(a: u64, x: i64, y: i64) -> i32 {
        match Aa::vanilla(a) {
            Ok(p) => p.is_set(x, y) as i32,
            Err(_) => -1,
        }
    }

    /// The GPU form (u32 and f32 only), as a shader runs it: random access
    /// at a grid point given as (low, high) words, and scan point (gx, gy)
    /// of a window.
    #[no_mangle]
    pub extern "C" fn bluegrid_aa_gpu_point(
        x: &[u32; 2],
        y: &[u32; 2],
        w: &bluegrid::aa::gpu::GpuAaWindow,
        g: &[u32; 2],
        out: &mut [f32; 4],
    ) -> bool {
        use bluegrid::aa::gpu::{words_for, GpuAa};
        const G: Option<GpuAa<{ words_for(&A) }>> = GpuAa::new(&A);
        let Some(g_) = G else { return false };
        let Some(d) = g_.sample(*x, *y) else { return false };
        let Some(p) = g_.window_point(w, g[0], g[1]) else { return false };
        *out = [d[0] as f32, d[1] as f32, p[0], p[1]];
        true
    }
}

#[cfg(feature = "pixel-screen")]
mod screen {
    use bluegrid::pixel::{Dim, Joint, PixelError, ScreenSampler, SCREEN};

    /// A renderer's sample: pair `dim` of sample `index` of pixel (x, y) on a
    /// w×h grid at `spp`, into `out`; false for bad input.
    #[no_mangle]
    #[allow(clippy::too_many_arguments)]
    pub extern "C" fn bluegrid_screen_sample(
        w: u32,
        h: u32,
        spp: u32,
        seed: u64,
        x: u32,
        y: u32,
        index: u32,
        dim: u32,
        out: *mut [f32; 2],
    ) -> bool {
        write(ScreenSampler::new(&SCREEN, [w, h], spp, seed), [x, y], index, dim, out)
    }

    /// The progressive form: one sampler for up to 64 spp.
    #[no_mangle]
    #[allow(clippy::too_many_arguments)]
    pub extern "C" fn bluegrid_screen_progressive_sample(
        w: u32,
        h: u32,
        seed: u64,
        x: u32,
        y: u32,
        index: u32,
        dim: u32,
        out: *mut [f32; 2],
    ) -> bool {
        write(ScreenSampler::progressive(&SCREEN, [w, h], seed), [x, y], index, dim, out)
    }

    /// Pair 0 and the two joint pairs (six jointly stratified dimensions)
    /// of `pixel`'s sample `index` at a fixed count into `out`.
    #[no_mangle]
    #[allow(clippy::too_many_arguments)]
    pub extern "C" fn bluegrid_screen_joint_sample(
        w: u32,
        h: u32,
        spp: u32,
        seed: u64,
        x: u32,
        y: u32,
        index: u32,
        out: *mut [f32; 2],
    ) -> bool {
        let Ok(s) = ScreenSampler::new(&SCREEN, [w, h], spp, seed) else { return false };
        let Ok(t) = s.start([x, y], index) else { return false };
        let o = super::buffer(out, 3);
        if o.len() < 3 {
            return false;
        }
        o[0] = t.get_2d(Dim::ALL[0]);
        o[1] = t.get_joint(Joint::ALL[0]);
        o[2] = t.get_joint(Joint::ALL[1]);
        true
    }

    /// Pair `dim` of `pixel`'s sample `index` into `out`; false for bad input.
    #[inline(always)]
    fn write(
        s: Result<ScreenSampler<'_>, PixelError>,
        pixel: [u32; 2],
        index: u32,
        dim: u32,
        out: *mut [f32; 2],
    ) -> bool {
        let (Ok(s), Ok(d)) = (s, Dim::new(dim)) else { return false };
        let Ok(t) = s.start(pixel, index) else { return false };
        match super::buffer(out, 1).first_mut() {
            Some(o) => {
                *o = t.get_2d(d);
                true
            }
            None => false,
        }
    }
}

#[cfg(feature = "art-multiclass")]
mod art_multiclass {
    use super::buffer;
    use bluegrid::art::{ArtWindow, MULTICLASS};

    /// Multi-class sampling: all k classes into a buffer, one class alone,
    /// and the callback that reports classes (its count of class 0 is
    /// returned when `class` is k).
    #[no_mangle]
    #[allow(clippy::too_many_arguments)]
    pub extern "C" fn bluegrid_art_multiclass(
        x: u32,
        y: u32,
        w: u32,
        h: u32,
        k: u32,
        class: u32,
        out: *mut [f32; 2],
        len: usize,
    ) -> usize {
        let Ok(win) = ArtWindow::new([x, y], [w, h]) else { return 0 };
        let buf = buffer(out, len);
        if class == k {
            let mut zero = 0usize;
            return match MULTICLASS.for_each(&win, k, |_, c| zero += (c == 0) as usize) {
                Ok(_) => zero,
                Err(_) => 0,
            };
        }
        let r = if class < k { MULTICLASS.fill_class(&win, k, class, buf) } else { MULTICLASS.fill(&win, k, buf) };
        r.unwrap_or(0)
    }
}

#[cfg(feature = "art")]
mod art {
    use super::buffer;
    use bluegrid::art::{ArtWindow, FnDensity, ImageDensity, LLOYDFPO};

    /// Uniform sampling, aperiodic and periodic.
    #[no_mangle]
    pub extern "C" fn bluegrid_art_uniform(
        x: u32,
        y: u32,
        w: u32,
        h: u32,
        periodic: bool,
        out: *mut [f32; 2],
        len: usize,
    ) -> usize {
        let Ok(win) = ArtWindow::new([x, y], [w, h]) else { return 0 };
        if periodic {
            LLOYDFPO.fill_uniform_periodic(&win, buffer(out, len))
        } else {
            LLOYDFPO.fill_uniform(&win, buffer(out, len))
        }
    }

    /// Progressive sampling: random access and the batched walk.
    #[no_mangle]
    pub extern "C" fn bluegrid_art_progressive(x: u32, y: u32, i: u32, out: *mut [f32; 2], len: usize) -> usize {
        let buf = buffer(out, len);
        let p = LLOYDFPO.progressive([x, y], i);
        let n = LLOYDFPO.fill_progressive([x, y], buf);
        if let Some(last) = buf.last_mut() {
            *last = p;
        }
        n
    }

    /// The GPU form (u32 and f32 only): progressive and uniform sampling,
    /// as a shader runs them.
    #[no_mangle]
    pub extern "C" fn bluegrid_art_gpu_point(
        w: &bluegrid::ldbn::gpu::GpuWindow,
        i: u32,
        j: u32,
        out: &mut [f32; 4],
    ) -> bool {
        use bluegrid::art::gpu::{words_for, GpuArt};
        // A static, borrowed: the 557 KB GPU form never goes on the stack.
        static G: Option<GpuArt<{ words_for(&LLOYDFPO) }>> = GpuArt::new(&LLOYDFPO);
        match &G {
            Some(g) => {
                let [a, b] = g.progressive([i, j], i ^ j);
                let [c, d] = g.uniform_point(w, i, j);
                *out = [a, b, c, d];
                true
            }
            None => false,
        }
    }

    /// Adaptive sampling from a function and from an image.
    #[no_mangle]
    pub extern "C" fn bluegrid_art_adaptive(
        scale: f64,
        pixels: *mut f32,
        w: usize,
        h: usize,
        mip: *mut f32,
        mip_len: usize,
        out: *mut [f32; 2],
        len: usize,
    ) -> u64 {
        let Ok(win) = ArtWindow::new([0, 0], [2, 2]) else { return 0 };
        let buf = buffer(out, len);
        let mut k = 0;
        let mut put = |p: [f64; 2]| {
            if let Some(o) = buf.get_mut(k) {
                *o = [p[0] as f32, p[1] as f32];
            }
            k += 1;
        };
        let mut n = 0;
        if let Ok(d) = FnDensity::new(|p: [f64; 2]| scale * p[0], scale) {
            n += LLOYDFPO.adaptive(&win, &d, &mut put).unwrap_or(0);
        }
        let px = buffer(pixels, w.saturating_mul(h));
        if let Ok(d) = ImageDensity::new(px, w, h, scale, buffer(mip, mip_len)) {
            n += LLOYDFPO.adaptive(&win, &d, &mut put).unwrap_or(0);
        }
        n
    }
}

#[cfg(feature = "warp")]
mod warps {
    use bluegrid::warp;

    #[no_mangle]
    pub extern "C" fn bluegrid_warp_disk(u: &[f32; 2], out: &mut [f32; 2]) {
        *out = warp::disk_concentric(*u);
    }

    #[no_mangle]
    pub extern "C" fn bluegrid_warp_hemispheres(u: &[f32; 2], out: &mut [[f32; 3]; 2]) -> f32 {
        *out = [warp::hemisphere_uniform(*u), warp::hemisphere_cosine(*u)];
        warp::hemisphere_cosine_pdf(out[1][2])
    }

    #[no_mangle]
    pub extern "C" fn bluegrid_warp_sphere_triangle(u: &[f32; 2], out: &mut [[f32; 3]; 2]) {
        *out = [warp::sphere_uniform(*u), warp::triangle_uniform(*u)];
    }

    /// The integer warps, one export each (their code bytes are read per
    /// symbol).
    #[no_mangle]
    pub extern "C" fn bluegrid_warp_fixed_disk(u: &[u32; 2], out: &mut [f32; 2]) {
        *out = warp::fixed::disk_concentric(*u);
    }

    #[no_mangle]
    pub extern "C" fn bluegrid_warp_fixed_hemisphere_cosine(u: &[u32; 2], out: &mut [f32; 3]) {
        *out = warp::fixed::hemisphere_cosine(*u);
    }

    #[no_mangle]
    pub extern "C" fn bluegrid_warp_fixed_sphere(u: &[u32; 2], out: &mut [f32; 3]) {
        *out = warp::fixed::sphere_uniform(*u);
    }

    #[no_mangle]
    pub extern "C" fn bluegrid_warp_triangle_point(u: &[f32; 2], corners: &[[f32; 3]; 3], out: &mut [f32; 3]) {
        let c = corners.map(glam::Vec3::from);
        *out = warp::vec::triangle_point(glam::Vec2::from(*u), c).to_array();
    }

    #[no_mangle]
    pub extern "C" fn bluegrid_warp_annulus(inner: f32, outer: f32, u: &[f32; 2], out: &mut [f32; 2]) -> bool {
        match warp::Annulus::new(inner, outer) {
            Ok(a) => {
                *out = a.sample(*u);
                true
            }
            Err(_) => false,
        }
    }
}
