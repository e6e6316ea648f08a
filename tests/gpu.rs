#![cfg(all(feature = "ldbn-balanced", feature = "ldbn-balanced64"))]
//! The GPU form of LDBN (u32 and f32 only) gives the bits of
//! `Ldbn::point_f32` on every window that has one, for every baked table,
//! at the numeric extremes; the windows without one are refused.

use bluegrid::ldbn::gpu::{GpuTable, NOT_POW2};
use bluegrid::ldbn::{Ldbn, Window};

fn check<const W: usize>(name: &str, l: &Ldbn<'_>) {
    let g = GpuTable::<W>::new(l).unwrap_or_else(|| panic!("{name}: no GPU form"));
    let mut k = 0x9e37_79b9u32;
    let mut next = || {
        k ^= k << 13;
        k ^= k >> 17;
        k ^= k << 5;
        k
    };
    let mut sides = vec![1u32, 2, 3, 5, 63, 64, 80, 1080, 1920, (1 << 24) - 1, 1 << 24, 1 << 31];
    sides.extend((0..32).map(|e| 1u32 << e));
    let origins = [0u32, 1, 127, 128, u32::MAX, u32::MAX - 63, 1 << 31];
    let mut windows = 0;
    for &sx in &sides {
        for &sy in &sides {
            let origin = [origins[(sx % 7) as usize], origins[(sy % 5) as usize] ^ next()];
            let w = Window::new(origin, [sx, sy]).unwrap();
            let Some(gw) = w.gpu() else {
                // Only a side above 2²⁴ (which f32 cannot resolve) has no
                // GPU form.
                assert!(sx > 1 << 24 || sy > 1 << 24);
                assert!(!w.resolves_f32());
                continue;
            };
            windows += 1;
            let words = gw.words();
            assert_eq!(words[4] == NOT_POW2, !sx.is_power_of_two());
            for _ in 0..64 {
                // Indices inside the window, at its edges, and beyond it (wrap).
                let (i, j) = match next() % 4 {
                    0 => (next() % sx, next() % sy),
                    1 => (sx - 1, sy - 1),
                    2 => (0, sy - 1),
                    _ => (next(), next()),
                };
                let (a, b) = (g.point_f32(&gw, i, j), l.point_f32(&w, i, j));
                assert!(
                    a[0].to_bits() == b[0].to_bits() && a[1].to_bits() == b[1].to_bits(),
                    "{name}: window {origin:?} {sx}×{sy}, ({i}, {j}): GPU {a:?}, CPU {b:?}"
                );
                let o = [w.origin()[0].wrapping_add(i % sx), w.origin()[1].wrapping_add(j % sy)];
                assert_eq!(g.offsets(o[0], o[1]), l.offsets(o[0], o[1]));
            }
        }
    }
    assert!(windows > 1200, "{name}: {windows} windows");
}

#[test]
fn gpu_form_gives_the_cpu_bits_for_every_table() {
    check::<4096>("ldbn-balanced", &bluegrid::ldbn::BALANCED);
    check::<1024>("ldbn-balanced64", &bluegrid::ldbn::BALANCED64);
    #[cfg(feature = "ldbn-step")]
    check::<4096>("ldbn-step", &bluegrid::ldbn::STEP);
    #[cfg(feature = "ldbn-pushpull")]
    check::<4096>("ldbn-pushpull", &bluegrid::ldbn::PUSHPULL);
    #[cfg(feature = "ldbn-lloydfpo")]
    check::<4096>("ldbn-lloydfpo", &bluegrid::ldbn::LLOYDFPO);
}

/// The table-free sampler's GPU form gives its CPU bits too, for any seed.
#[test]
fn hashed_gpu_form_gives_the_cpu_bits() {
    let max = u32::MAX;
    for seed in [0, 7, max] {
        for m in [1, 16, 1 << 31] {
            let h = bluegrid::ldbn::LdbnHashed::new(m, seed).unwrap();
            for (origin, size) in [
                ([0, 0], [64, 64]),
                ([max - 3, 7], [1920, 1080]),
                ([max, max], [1 << 24, 4]),
                ([1 << 31, 0], [(1 << 24) - 1, 5]),
            ] {
                let w = Window::new(origin, size).unwrap();
                let g = w.gpu().unwrap();
                for q in 0..4096u32 {
                    let (i, j) = (q.wrapping_mul(0x9e37_79b1) % size[0], q.wrapping_mul(0x85eb_ca77) % size[1]);
                    assert_eq!(h.gpu_point_f32(&g, i, j), h.point_f32(&w, i, j), "seed {seed}, m {m}, {origin:?}");
                }
            }
        }
    }
}

#[test]
fn windows_and_tables_without_a_gpu_form_are_refused() {
    assert!(Window::square([0, 0], 64).unwrap().with_shift(1).gpu().is_none());
    assert!(Window::new([0, 0], [(1 << 24) + 3, 7]).unwrap().gpu().is_none());
    assert!(Window::new([0, 0], [1 << 30, 1080]).unwrap().gpu().is_none());
    // The wrong word count, and a table made at run time (not reversed).
    assert!(GpuTable::<1024>::new(&bluegrid::ldbn::BALANCED).is_none());
    let natural = [0x00u8, 0x11, 0x11, 0x00];
    let l = Ldbn::new(bluegrid::ldbn::Entries::Nibbles(&natural), 2, 2).unwrap();
    assert!(GpuTable::<1>::new(&l).is_none());
}

#[cfg(feature = "art-lloydfpo")]
mod art {
    use bluegrid::art::gpu::{words_for, GpuArt};
    use bluegrid::art::{ArtWindow, LLOYDFPO};

    const W: usize = words_for(&LLOYDFPO);
    // A static, borrowed: the GPU form is 557 KB, too large for a test
    // thread's stack in a debug build.
    static G: Option<GpuArt<W>> = GpuArt::new(&LLOYDFPO);

    /// Progressive sampling in GPU form gives `Art::progressive`'s bits at
    /// every kind of tile (Thue–Morse block edges, the 2³² wrap) and index
    /// (every octave boundary, deep indices to 2³² − 1).
    #[test]
    fn progressive_gpu_form_gives_the_cpu_bits() {
        let g = G.as_ref().unwrap();
        assert_eq!(g.ids_per_axis() as usize, LLOYDFPO.ids_per_axis());
        let mut s = 0x2545_f491u32;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 17;
            s ^= s << 5;
            s
        };
        let edges = [0u32, 1, 31, 32, 33, 63, 64, 1 << 31, u32::MAX - 32, u32::MAX];
        for _ in 0..200 {
            let tile = [edges[(next() % 10) as usize] ^ (next() & 0x3ff), edges[(next() % 10) as usize]];
            for i in
                (0..300).chain([255, 256, 4095, 4096, 65535, 65536, 1 << 20, u32::MAX]).chain((0..50).map(|_| next()))
            {
                assert_eq!(g.progressive(tile, i), LLOYDFPO.progressive(tile, i), "tile {tile:?}, index {i}");
                assert_eq!(g.progressive_fixed(tile, i), LLOYDFPO.progressive_fixed(tile, i));
            }
            let x = tile[0];
            assert_eq!(g.column_id(x) as usize, LLOYDFPO.column_id(x));
        }
    }

    /// Uniform sampling in GPU form gives `Art::uniform_point`'s bits (and
    /// so `Art::fill_uniform`'s) on windows at the extremes; the windows
    /// without a GPU form are refused.
    #[test]
    fn uniform_gpu_form_gives_the_cpu_bits() {
        let g = G.as_ref().unwrap();
        let max = u32::MAX;
        let windows: [([u32; 2], [u32; 2]); 8] = [
            ([0, 0], [8, 8]),
            ([max - 3, 77], [1920, 1080]),
            ([max, max], [1, 1]),
            ([1 << 31, max - 5], [63, 65]),
            ([7, 9], [(1 << 24) - 1, 3]),
            ([max - 100, 0], [1 << 24, 1 << 24]),
            ([12345, 678], [1 << 24, 2]),
            ([0x9e37_79b9, 0x7f4a_7c15], [4096, 1 << 20]),
        ];
        for (origin, size) in windows {
            let w = ArtWindow::new(origin, size).unwrap();
            let gw = w.gpu().unwrap();
            for k in 0..4000u32 {
                let (i, j) = (k.wrapping_mul(0x9e37_79b1) % size[0], k.wrapping_mul(0x85eb_ca77) % size[1]);
                assert_eq!(
                    g.uniform_point(&gw, i, j),
                    LLOYDFPO.uniform_point(&w, i, j),
                    "{origin:?} {size:?} ({i}, {j})"
                );
            }
            // And the fill writes the same points, row by row.
            let mut pts = vec![[0.0f32; 2]; 256];
            let n = LLOYDFPO.fill_uniform(&w, &mut pts);
            for (q, p) in pts[..n].iter().enumerate() {
                let q = q as u32;
                assert_eq!(*p, g.uniform_point(&gw, q % size[0], q / size[0]));
            }
        }
        assert_eq!(ArtWindow::new([0, 0], [(1 << 24) + 1, 2]), Err(bluegrid::art::ArtError::TooFineForF32));
        // At compile time: the wrong size is refused.
        const { assert!(GpuArt::<{ words_for(&LLOYDFPO) - 1 }>::new(&LLOYDFPO).is_none()) };
    }
}
