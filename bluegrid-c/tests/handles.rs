//! Handles, windows and the newer fills of the C ABI: the bits of the Rust
//! API, and statuses for bad input.

use bluegrid::profile::{find, Sampler};
use bluegrid_c::*;
use std::ptr::null_mut;

/// The profile number of `name`, if compiled in.
fn number(name: &str) -> Option<u32> {
    let mut n = 0;
    let c = std::ffi::CString::new(name).unwrap();
    let s = unsafe { bluegrid_profile_find(c.as_ptr(), &mut n) };
    (s == BluegridStatus::Ok && bluegrid_profile_available(n)).then_some(n)
}

#[test]
fn random_windows_have_rusts_bits_and_the_compact_fill_the_fast_ones() {
    let Some(p) = number("ldbn-balanced") else { return };
    let Some(Sampler::Ldbn(l)) = find("ldbn-balanced").and_then(|p| p.sampler) else { return };
    for (seed, size, aligned) in [(7u64, [64u32, 64u32], false), (7, [64, 64], true), (u64::MAX, [50, 3], false)] {
        let mut w = BluegridWindow::default();
        assert_eq!(unsafe { bluegrid_window_random(seed, size[0], size[1], aligned, &mut w) }, BluegridStatus::Ok);
        let rust = if aligned {
            bluegrid::ldbn::Window::random_aligned(seed, size).unwrap()
        } else {
            bluegrid::ldbn::Window::random(seed, size).unwrap()
        };
        assert_eq!([w.x0, w.y0], rust.origin());
        let n = (size[0] * size[1]) as usize;
        let (mut fast, mut small) = (vec![[0.0f32; 2]; n], vec![[0.0f32; 2]; n]);
        let mut count = 0;
        let s =
            unsafe { bluegrid_ldbn_fill(p, w.x0, w.y0, w.width, w.height, fast.as_mut_ptr().cast(), n, &mut count) };
        assert_eq!((s, count), (BluegridStatus::Ok, n));
        let s = unsafe {
            bluegrid_ldbn_fill_compact(p, w.x0, w.y0, w.width, w.height, small.as_mut_ptr().cast(), n, &mut count)
        };
        assert_eq!((s, count), (BluegridStatus::Ok, n));
        assert_eq!(fast, small);
        let mut want = vec![[0.0f32; 2]; n];
        l.fill(&rust, &mut want).unwrap();
        assert_eq!(fast, want);
    }
    let mut w = BluegridWindow::default();
    assert_eq!(unsafe { bluegrid_window_random(1, 0, 5, false, &mut w) }, BluegridStatus::BadWindow);
    assert_eq!(unsafe { bluegrid_window_random(1, 5, 5, false, null_mut()) }, BluegridStatus::NullPointer);
    let mut n = 0;
    let s = unsafe { bluegrid_ldbn_fill_compact(p, 0, 0, (1 << 24) + 1, 2, null_mut(), 0, &mut n) };
    assert_eq!(s, BluegridStatus::BadWindow, "a side f32 cannot resolve");
}

#[test]
fn a_pixel_sampler_handle_gives_the_per_call_bits() {
    let Some(p) = number("ldbn-balanced") else { return };
    let mut h = BluegridPixelSampler::default();
    assert_eq!(unsafe { bluegrid_pixel_sampler_init(&mut h, p, 1920, 1080, 16, 3, 5) }, BluegridStatus::Ok);
    let copy = h;
    for (px, py, index, pair) in [(0u32, 0u32, 0u32, 0u32), (1919, 1079, 15, 3), (777, 5, 9, 7)] {
        let (mut a, mut b) = ([0.0f32; 2], [0.0f32; 2]);
        let s = unsafe { bluegrid_pixel_sample_2d(p, 1920, 1080, 16, 3, 5, px, py, index, pair, a.as_mut_ptr()) };
        assert_eq!(s, BluegridStatus::Ok);
        let s = unsafe { bluegrid_pixel_sampler_sample_2d(&copy, px, py, index, pair, b.as_mut_ptr()) };
        assert_eq!((s, a), (BluegridStatus::Ok, b));
        let mut v = 0.0f32;
        assert_eq!(unsafe { bluegrid_pixel_sampler_sample_1d(&h, px, py, index, 4, &mut v) }, BluegridStatus::Ok);
        assert!((0.0..1.0).contains(&v));
    }
    let mut out = [0.0f32; 2];
    let s = unsafe { bluegrid_pixel_sampler_sample_2d(&h, 1920, 0, 0, 0, out.as_mut_ptr()) };
    assert_eq!(s, BluegridStatus::OutOfRange);
    let zero = BluegridPixelSampler::default();
    assert_eq!(
        unsafe { bluegrid_pixel_sampler_sample_2d(&zero, 0, 0, 0, 0, out.as_mut_ptr()) },
        BluegridStatus::BadHandle
    );
    assert_eq!(
        unsafe { bluegrid_pixel_sampler_sample_2d(std::ptr::null(), 0, 0, 0, 0, out.as_mut_ptr()) },
        BluegridStatus::NullPointer
    );
    assert_eq!(unsafe { bluegrid_pixel_sampler_init(null_mut(), p, 4, 4, 1, 0, 0) }, BluegridStatus::NullPointer);
    let mut bad = BluegridPixelSampler::default();
    assert_eq!(unsafe { bluegrid_pixel_sampler_init(&mut bad, p, 4, 4, 0, 0, 0) }, BluegridStatus::BadSampleCount);
    if let Some(aa) = number("aa-fpo") {
        assert_eq!(unsafe { bluegrid_pixel_sampler_init(&mut bad, aa, 4, 4, 1, 0, 0) }, BluegridStatus::WrongSampler);
    }
}

#[test]
fn aa_and_art_windows_give_the_rust_points() {
    if let (Some(p), Some(Sampler::Aa(a))) = (number("aa-fpo"), find("aa-fpo").and_then(|p| p.sampler)) {
        let w = bluegrid::aa::AaWindow::new([-(1 << 40), 1 << 33], [200, 150]).unwrap();
        let n = a.count(&w);
        let mut want = vec![[0.0f32; 2]; n];
        a.fill_unit_f32(&w, &mut want);
        let mut got = vec![[0.0f32; 2]; n];
        let mut count = 0;
        let s = unsafe { bluegrid_aa_fill(p, -(1 << 40), 1 << 33, 200, 150, got.as_mut_ptr().cast(), n, &mut count) };
        assert_eq!((s, count), (BluegridStatus::Ok, n));
        assert_eq!(got, want);
        // Short: a prefix and an upper bound.
        let s =
            unsafe { bluegrid_aa_fill(p, -(1 << 40), 1 << 33, 200, 150, got.as_mut_ptr().cast(), n - 1, &mut count) };
        assert_eq!(s, BluegridStatus::BufferTooShort);
        assert!(count >= n, "{count} < {n}");
        let s = unsafe { bluegrid_aa_fill(p, 0, 0, 0, 5, null_mut(), 0, &mut count) };
        assert_eq!(s, BluegridStatus::BadWindow);
    }
    if let (Some(p), Some(Sampler::Art(a))) = (number("art-lloydfpo"), find("art-lloydfpo").and_then(|p| p.sampler)) {
        let w = bluegrid::art::ArtWindow::new([u32::MAX - 3, 7], [50, 9]).unwrap();
        let mut want = vec![[0.0f32; 2]; 450];
        a.fill_uniform(&w, &mut want);
        let mut got = vec![[0.0f32; 2]; 450];
        let mut count = 0;
        let s =
            unsafe { bluegrid_art_fill_uniform(p, u32::MAX - 3, 7, 50, 9, got.as_mut_ptr().cast(), 450, &mut count) };
        assert_eq!((s, count, got), (BluegridStatus::Ok, 450, want));
        let s = unsafe { bluegrid_art_fill_uniform(p, 0, 0, (1 << 24) + 1, 1, null_mut(), 0, &mut count) };
        assert_eq!(s, BluegridStatus::BadWindow);
    }
}

#[test]
fn warps_give_the_rust_bits() {
    use bluegrid::warp;
    for u in [[0.0f32, 0.0f32], [0.25, 0.75], [0.999_999_9, 0.5]] {
        let want: [[f32; 3]; 5] = [
            {
                let [x, y] = warp::disk_concentric(u);
                [x, y, 0.0]
            },
            warp::hemisphere_uniform(u),
            warp::hemisphere_cosine(u),
            warp::sphere_uniform(u),
            warp::triangle_uniform(u),
        ];
        for (k, w) in want.iter().enumerate() {
            let mut out = [f32::NAN; 3];
            assert_eq!(unsafe { bluegrid_warp(k as u32, u[0], u[1], out.as_mut_ptr()) }, BluegridStatus::Ok);
            assert_eq!(&out, w, "warp {k}");
        }
    }
    let mut out = [0.0f32; 3];
    assert_eq!(unsafe { bluegrid_warp(5, 0.5, 0.5, out.as_mut_ptr()) }, BluegridStatus::OutOfRange);
    assert_eq!(unsafe { bluegrid_warp(0, 0.5, 0.5, null_mut()) }, BluegridStatus::NullPointer);
}

/// The header's thread-safety promise: threads sampling one handle at once,
/// and filling at once, get the bits a single thread gets (the functions
/// keep no state and the handle is only read).
#[test]
fn threads_share_one_handle_and_get_the_single_thread_bits() {
    let Some(p) = number("ldbn-balanced") else { return };
    let mut h = BluegridPixelSampler::default();
    assert_eq!(unsafe { bluegrid_pixel_sampler_init(&mut h, p, 1920, 1080, 16, 3, 5) }, BluegridStatus::Ok);
    let work = |h: &BluegridPixelSampler, k: u32| -> (Vec<[f32; 2]>, Vec<[f32; 2]>) {
        let mut samples = Vec::new();
        for q in 0..20_000u32 {
            let v = q.wrapping_mul(2_654_435_761).wrapping_add(k);
            let mut s = [0.0f32; 2];
            let st =
                unsafe { bluegrid_pixel_sampler_sample_2d(h, v % 1920, (v >> 11) % 1080, v % 16, 0, s.as_mut_ptr()) };
            assert_eq!(st, BluegridStatus::Ok);
            samples.push(s);
        }
        let mut fill = vec![[0.0f32; 2]; 4096];
        let mut n = 0;
        let st = unsafe { bluegrid_ldbn_fill(p, k, 2 * k, 64, 64, fill.as_mut_ptr().cast(), 4096, &mut n) };
        assert_eq!((st, n), (BluegridStatus::Ok, 4096));
        (samples, fill)
    };
    let alone: Vec<_> = (0..4).map(|k| work(&h, k)).collect();
    let together: Vec<_> = std::thread::scope(|s| {
        let h = &h;
        let handles: Vec<_> = (0..4).map(|k| s.spawn(move || work(h, k))).collect();
        handles.into_iter().map(|t| t.join().unwrap()).collect()
    });
    assert_eq!(alone, together);
    // Being read from four threads left the handle as it was.
    assert_eq!((0..4).map(|k| work(&h, k)).collect::<Vec<_>>(), alone);
}
