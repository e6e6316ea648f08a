#![cfg(all(feature = "aa-fpo", feature = "aa-pushpull", feature = "aa-step"))]
//! The GPU form of AA Patterns (u32 and f32 only, the 64-bit indices in two
//! words) gives `Aa::sample` at every i64 grid point and the points of
//! `Aa::fill_unit_f32`, in order and bit for bit, on every window that has
//! one, for every baked table and the plain pattern; the windows and word
//! counts without one are refused.

use bluegrid::aa::gpu::{words_for, GpuAa, GPU_MAX_SIDE};
use bluegrid::aa::{alpha_fixed, Aa, AaWindow, HEADROOM};

fn words(v: i64) -> [u32; 2] {
    [v as u32, (v >> 32) as u32]
}

fn xorshift(mut s: u64) -> impl FnMut() -> u64 {
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        s
    }
}

/// Coordinates at the limits of i64 and at the word boundaries (where the
/// high word's products and the carry between the words decide the index).
fn coordinates() -> Vec<i64> {
    let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
    let edges =
        [i64::MIN, i64::MIN + 1, -(1 << 32), -(1 << 31), -1, 0, 1, (1 << 31) - 1, 1 << 32, i64::MAX - 1, i64::MAX];
    let mut v: Vec<i64> = edges.iter().flat_map(|&e| (0..40).map(move |k| e.wrapping_add(k - 20))).collect();
    v.extend((0..400).map(|_| next() as i64));
    v
}

fn random_access<const W: usize>(name: &str, aa: &Aa<'_>) -> usize {
    let g = GpuAa::<W>::new(aa).unwrap_or_else(|| panic!("{name}: no GPU form"));
    let c = coordinates();
    let mut set = 0;
    for (k, &x) in c.iter().enumerate() {
        for &y in c.iter().skip(k % 7).step_by(7) {
            let cpu = aa.sample(x, y).map(|p| [p.offset[0] as i32, p.offset[1] as i32]);
            assert_eq!(g.sample(words(x), words(y)), cpu, "{name}: ({x}, {y})");
            let [dx, dy] = g.indices(words(x), words(y));
            let both = |d: [u32; 2]| d[0] as u64 | (d[1] as u64) << 32;
            assert_eq!([both(dx), both(dy)], aa.indices(x, y), "{name}: indices of ({x}, {y})");
            if let Some(p) = aa.sample(x, y) {
                assert_eq!(g.id_of_index(dx), p.id[0] as u32);
                set += 1;
            }
        }
    }
    set
}

/// Windows at the extremes of the grid, and sides where a position needs
/// more than an f32's 24 bits (wider than 4,096 steps) up to the largest
/// side with a GPU form.
fn windows(large: bool) -> Vec<AaWindow> {
    let lo = i64::MIN + HEADROOM;
    let hi = i64::MAX - HEADROOM;
    let mut w = vec![
        ([0, 0], [64, 48]),
        ([lo, lo], [17, 33]),
        ([hi - 300, hi - 7], [300, 7]),
        ([-(1 << 32) - 40, (1 << 32) - 3], [100, 100]),
        ([(1 << 31) - 2, -(1 << 31) - 1], [1, 1]),
        ([-5_000_000_017, 3], [5000, 3]),
    ];
    if large {
        w.push(([hi - (GPU_MAX_SIDE as i64), lo], [GPU_MAX_SIDE, 1]));
    }
    w.into_iter().map(|(o, s)| AaWindow::new(o, s).unwrap()).collect()
}

fn window_scan<const W: usize>(name: &str, aa: &Aa<'_>, large: bool) {
    let g = GpuAa::<W>::new(aa).unwrap();
    let bits = |v: &[[f32; 2]]| v.iter().map(|p| [p[0].to_bits(), p[1].to_bits()]).collect::<Vec<_>>();
    for w in windows(large) {
        let gw = w.gpu().unwrap_or_else(|| panic!("{name}: {w:?} has no GPU form"));
        let [sx, sy] = gw.scan_size();
        // Random access, scan point by scan point.
        let mut gpu_rel = Vec::new();
        let mut gpu_f32 = Vec::new();
        for gy in 0..sy {
            for gx in 0..sx {
                if let Some(r) = g.window_rel(&gw, gx, gy) {
                    gpu_rel.push([r[0] as i64, r[1] as i64]);
                    gpu_f32.push(g.window_point(&gw, gx, gy).unwrap());
                }
            }
        }
        let mut cpu_rel = Vec::new();
        aa.for_each(&w, |p| cpu_rel.push(p.rel));
        assert_eq!(gpu_rel, cpu_rel, "{name}: {w:?}");
        let mut cpu = vec![[0.0f32; 2]; cpu_rel.len()];
        assert_eq!(aa.fill_unit_f32(&w, &mut cpu), cpu.len());
        assert_eq!(bits(&gpu_f32), bits(&cpu), "{name}: {w:?}");
        // Beyond the scan grid: nothing.
        assert_eq!(g.window_rel(&gw, sx, 0), None);
        assert_eq!(g.window_rel(&gw, 0, sy), None);
        // The row walk, whole rows and in segments of a row (each stopped
        // where the next begins), visits every set grid point once and
        // gives the same samples in the same order.
        let o = gw.words();
        let (x0, y0) = ((o[0] as u64 | (o[1] as u64) << 32) as i64, (o[2] as u64 | (o[3] as u64) << 32) as i64);
        for width in [sx, 1, 2, 7, 64] {
            let (mut walked, mut visited, mut set) = (Vec::new(), 0, 0);
            for gy in 0..sy {
                for gx0 in (0..sx).step_by(width as usize) {
                    let mut r = if width == sx { g.row_start(&gw, gy) } else { g.row_start_at(&gw, gy, gx0) };
                    while r.live() && r.column() < gx0 + width {
                        visited += 1;
                        assert!(aa.is_set(x0 + r.column() as i64, y0 + gy as i64));
                        if let Some(rel) = g.row_hit(&gw, &r) {
                            assert_eq!(g.window_rel(&gw, r.column(), gy), Some(rel));
                            walked.push(gw.unit(rel));
                        }
                        r = g.row_next(&gw, r);
                    }
                }
                set += (0..sx).filter(|&gx| aa.is_set(x0 + gx as i64, y0 + gy as i64)).count();
            }
            assert_eq!(bits(&walked), bits(&cpu), "{name}: {w:?}, segments of {width}");
            assert_eq!(visited, set, "{name}: {w:?}, segments of {width}");
        }
    }
}

#[test]
fn random_access_gives_the_cpu_sample_at_every_i64() {
    const W: usize = words_for(&bluegrid::aa::FPO);
    let set = random_access::<W>("aa-fpo", &bluegrid::aa::FPO);
    // About t² ≈ 0.1 of the pairs are set; both outcomes were exercised.
    assert!(set > 1000, "{set} set points");
    random_access::<{ words_for(&bluegrid::aa::PUSHPULL) }>("aa-pushpull", &bluegrid::aa::PUSHPULL);
    random_access::<{ words_for(&bluegrid::aa::STEP) }>("aa-step", &bluegrid::aa::STEP);
    #[cfg(feature = "aa-fpo16")]
    random_access::<{ words_for(&bluegrid::aa::FPO16) }>("aa-fpo16", &bluegrid::aa::FPO16);
    #[cfg(feature = "aa-fpo32")]
    random_access::<{ words_for(&bluegrid::aa::FPO32) }>("aa-fpo32", &bluegrid::aa::FPO32);
    #[cfg(feature = "aa-fpo128")]
    random_access::<{ words_for(&bluegrid::aa::FPO128) }>("aa-fpo128", &bluegrid::aa::FPO128);
    // The plain pattern (one bucket, ID 0 everywhere) and another α.
    let plain = Aa::vanilla(bluegrid::aa::FPO.alpha_half()).unwrap();
    random_access::<{ 3 + 1 }>("aa", &plain);
    let other = Aa::vanilla(alpha_fixed(1.633_974_596_215_561_4).unwrap()).unwrap();
    random_access::<{ 3 + 1 }>("aa(1.634)", &other);
}

#[test]
fn window_scan_gives_the_cpu_fill_in_order() {
    window_scan::<{ words_for(&bluegrid::aa::FPO) }>("aa-fpo", &bluegrid::aa::FPO, true);
    window_scan::<{ words_for(&bluegrid::aa::PUSHPULL) }>("aa-pushpull", &bluegrid::aa::PUSHPULL, false);
    window_scan::<{ words_for(&bluegrid::aa::STEP) }>("aa-step", &bluegrid::aa::STEP, false);
    #[cfg(feature = "aa-fpo128")]
    window_scan::<{ words_for(&bluegrid::aa::FPO128) }>("aa-fpo128", &bluegrid::aa::FPO128, false);
    let plain = Aa::vanilla(bluegrid::aa::FPO.alpha_half()).unwrap();
    window_scan::<4>("aa", &plain, false);
}

/// The coordinates above reach the high words: dropping them (a u32-only
/// index) changes the answer, so the equality above is not one the low
/// words alone could pass.
#[test]
fn the_high_words_matter_at_these_coordinates() {
    const G: Option<GpuAa<{ words_for(&bluegrid::aa::FPO) }>> = GpuAa::new(&bluegrid::aa::FPO);
    let g = G.unwrap();
    let c = coordinates();
    let differs = c.iter().zip(c.iter().rev()).any(|(&x, &y)| {
        g.sample([x as u32, 0], [y as u32, 0]) != bluegrid::aa::FPO.sample(x, y).map(|p| p.offset.map(i32::from))
    });
    assert!(differs);
}

#[test]
fn windows_and_word_counts_without_a_gpu_form_are_refused() {
    assert!(AaWindow::new([0, 0], [GPU_MAX_SIDE + 1, 1]).unwrap().gpu().is_none());
    assert!(AaWindow::new([0, 0], [1, GPU_MAX_SIDE + 1]).unwrap().gpu().is_none());
    assert!(AaWindow::new([0, 0], [GPU_MAX_SIDE, GPU_MAX_SIDE]).unwrap().gpu().is_some());
    assert!(GpuAa::<100>::new(&bluegrid::aa::FPO).is_none());
    let gw = AaWindow::new([3, 4], [10, 20]).unwrap().gpu().unwrap();
    assert_eq!(gw.scan_size(), [26, 36]);
    let w = gw.words();
    assert_eq!([w[0] as i32, w[1] as i32, w[2] as i32, w[4] as i32, w[5] as i32], [-5, -1, -4, 10, 20]);
}
