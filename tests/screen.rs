#![cfg(feature = "pixel-screen")]
//! `ScreenSampler`: pbrt-v4's sampler properties (re-entry, per-pixel
//! nets at every power-of-two prefix, no shared sample index), pairs that
//! are decorrelated, the extremes of grids and counts, and bad input. Each
//! property has a negative control that the same check catches.

use bluegrid::pixel::{Dim, Joint, PixelError, ScreenSampler, ScreenTile, SCREEN};
use std::collections::HashSet;

/// Whether `pts` (32-bit fixed point, 2^k of them) hold exactly one point
/// in every elementary interval of area 2^−k: for each split a + b = k,
/// the cells of 2^a columns by 2^b rows. Exact: integer bits only.
fn is_net(pts: &[[u32; 2]]) -> Result<(), String> {
    let k = pts.len().trailing_zeros();
    if pts.len() != 1 << k {
        return Err(format!("{} points is not a power of two", pts.len()));
    }
    for a in 0..=k {
        let b = k - a;
        let mut seen = vec![false; 1 << k];
        for p in pts {
            let cx = if a == 0 { 0 } else { (p[0] >> (32 - a)) as usize };
            let cy = if b == 0 { 0 } else { (p[1] >> (32 - b)) as usize };
            let c = (cy << a) | cx;
            if seen[c] {
                return Err(format!("two points share a cell of {} × {} at split {a} + {b}", 1u64 << a, 1u64 << b));
            }
            seen[c] = true;
        }
    }
    Ok(())
}

fn pixel_points(s: &ScreenSampler<'_>, pixel: [u32; 2], n: u32, dim: Dim) -> Vec<[u32; 2]> {
    (0..n).map(|i| s.start(pixel, i).unwrap().get_2d_fixed(dim)).collect()
}

/// Every power-of-two prefix of a pixel's 2^m samples (m = 2..10) is a
/// (0, k, 2)-net, at the grid's corners and far pixels, in several pairs
/// and frames. The control: one digit of one point swapped fails.
#[test]
fn every_power_of_two_prefix_of_a_pixel_is_a_net() {
    for m in 2..=10u32 {
        let size = [1024, 1024];
        let s = ScreenSampler::new(&SCREEN, size, 1 << m, 3).unwrap();
        for frame in [0, 7] {
            let s = s.with_frame(frame);
            for pixel in [[0, 0], [size[0] - 1, 0], [0, size[1] - 1], [size[0] - 1, size[1] - 1], [517, 301]] {
                for dim in [Dim::ALL[0], Dim::ALL[5], Dim::ALL[31]] {
                    let pts = pixel_points(&s, pixel, 1 << m, dim);
                    for k in 0..=m {
                        is_net(&pts[..1 << k]).unwrap_or_else(|e| panic!("m {m} pixel {pixel:?} prefix 2^{k}: {e}"));
                    }
                }
            }
        }
    }
    // The control: the top x digit of one point swapped with its
    // neighbour's cell breaks an interval.
    let s = ScreenSampler::new(&SCREEN, [64, 64], 16, 3).unwrap();
    let mut pts = pixel_points(&s, [9, 9], 16, Dim::ALL[0]);
    assert!(is_net(&pts).is_ok());
    pts[0][0] ^= 1 << 28;
    assert!(is_net(&pts).is_err(), "the control passed");
}

/// The 1D values of a pixel's first 2^k samples fall one in each interval
/// of width 2^−k. The control: sample 0 of 2^k neighbouring pixels (no
/// such promise) repeats an interval.
#[test]
fn one_d_prefixes_are_stratified() {
    let stratified = |v: &[f32]| {
        let mut seen = vec![false; v.len()];
        v.iter().all(|&u| !std::mem::replace(&mut seen[(f64::from(u) * v.len() as f64) as usize], true))
    };
    let s0 = ScreenSampler::new(&SCREEN, [300, 200], 256, 11).unwrap();
    let across: Vec<f32> = (0..64).map(|x| s0.start([x, 5], 0).unwrap().get_1d(Dim::ALL[0])).collect();
    assert!(!stratified(&across), "the control: 64 pixels' sample 0 were stratified");
    let s = ScreenSampler::new(&SCREEN, [300, 200], 256, 11).unwrap();
    for pixel in [[0, 0], [299, 199], [150, 77]] {
        for dim in [Dim::ALL[0], Dim::ALL[9]] {
            for k in 0..=8u32 {
                let mut seen = vec![false; 1 << k];
                for i in 0..1 << k {
                    let v = s.start(pixel, i).unwrap().get_1d(dim);
                    let c = (f64::from(v) * f64::from(1u32 << k)) as usize;
                    assert!(!seen[c], "pixel {pixel:?} dim {dim:?}: prefix 2^{k} repeats an interval");
                    seen[c] = true;
                }
            }
        }
    }
}

/// Re-entering a pixel and sample index gives the same values in every
/// dimension, from the same sampler and from a second one built alike.
#[test]
fn reentering_a_sample_gives_the_same_values() {
    let a = ScreenSampler::new(&SCREEN, [640, 480], 32, 99).unwrap().with_frame(4);
    let b = ScreenSampler::new(&SCREEN, [640, 480], 32, 99).unwrap().with_frame(4);
    let c = a.with_frame(5);
    for (pixel, index) in [([0, 0], 0), ([639, 479], 31), ([320, 17], 9)] {
        let first: Vec<[f32; 2]> = Dim::ALL.iter().map(|&d| a.start(pixel, index).unwrap().get_2d(d)).collect();
        // Interleaved with other pixels' samples, then again.
        let _ = a.start([1, 1], 1).unwrap().get_2d(Dim::ALL[0]);
        let again: Vec<[f32; 2]> = Dim::ALL.iter().map(|&d| a.start(pixel, index).unwrap().get_2d(d)).collect();
        let twin: Vec<[f32; 2]> = Dim::ALL.iter().map(|&d| b.start(pixel, index).unwrap().get_2d(d)).collect();
        assert_eq!(first, again);
        assert_eq!(first, twin);
        for &d in &Dim::ALL {
            assert_eq!(a.start(pixel, index).unwrap().get_1d(d), b.start(pixel, index).unwrap().get_1d(d));
        }
        for k in Joint::ALL {
            let j = a.start(pixel, index).unwrap().get_joint(k);
            let _ = a.start([2, 3], 4).unwrap().get_joint(k);
            assert_eq!(
                (j, j),
                (a.start(pixel, index).unwrap().get_joint(k), b.start(pixel, index).unwrap().get_joint(k))
            );
            assert_ne!(j, c.start(pixel, index).unwrap().get_joint(k), "the control: joint {k:?} in another frame");
        }
        // The control: another frame changes them.
        let other: Vec<[f32; 2]> = Dim::ALL.iter().map(|&d| c.start(pixel, index).unwrap().get_2d(d)).collect();
        assert_ne!(first, other);
    }
}

/// No two (pixel, index) of a sampler share a global sample index, nor an
/// x value, in any pair. The control: the index without its tile ordinal
/// (what a repeating tile would give) repeats.
#[test]
fn no_two_samples_share_a_global_index() {
    for (size, spp) in [([100, 70], 4), ([257, 3], 1), ([5, 130], 16)] {
        let s = ScreenSampler::new(&SCREEN, size, spp, 5).unwrap().with_frame(2);
        for dim in [Dim::ALL[0], Dim::ALL[3]] {
            let (mut index, mut xs, mut local) = (HashSet::new(), HashSet::new(), HashSet::new());
            for y in 0..size[1] {
                for x in 0..size[0] {
                    for i in 0..spp {
                        let t = s.start([x, y], i).unwrap();
                        assert!(
                            index.insert(t.global_index(dim)),
                            "{size:?}: pixel ({x}, {y}) sample {i} repeats an index"
                        );
                        assert!(
                            xs.insert(t.get_2d_fixed(dim)[0]),
                            "{size:?}: pixel ({x}, {y}) sample {i} repeats an x"
                        );
                        local.insert(t.global_index(dim) & ((4096 * spp) - 1));
                    }
                }
            }
            let n = (size[0] * size[1] * spp) as usize;
            assert_eq!(index.len(), n);
            assert!(local.len() < n, "the control: without the ordinal no index repeats");
        }
    }
}

/// Pearson's correlation of two equally long series.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma) * (x - ma)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb) * (y - mb)).sum();
    cov / (va * vb).sqrt()
}

/// At 1 spp over a 256² image, all 32 pairs are decorrelated from each other,
/// at the same pixel and at the neighbouring one: |ρ| < 0.06 in u and v
/// (measured at most 0.048 over the 4,096 correlations; the tile's 4,096
/// values make the standard error 0.016). The control: a pair against
/// itself one pixel over is anticorrelated (measured −0.20 or below), the
/// screen-space blue noise the measure must see.
#[test]
fn pairs_are_decorrelated() {
    let n = 256u32;
    let s = ScreenSampler::new(&SCREEN, [n + 1, n], 1, 8).unwrap();
    let field = |d: usize, c: usize, dx: u32| -> Vec<f64> {
        (0..n * n).map(|k| f64::from(s.start([k % n + dx, k / n], 0).unwrap().get_2d(Dim::ALL[d])[c])).collect()
    };
    let fields: Vec<[Vec<f64>; 2]> = (0..32).map(|d| [field(d, 0, 0), field(d, 1, 0)]).collect();
    let shifted: Vec<[Vec<f64>; 2]> = (0..32).map(|d| [field(d, 0, 1), field(d, 1, 1)]).collect();
    for a in 0..32 {
        for b in 0..32 {
            for c in 0..2 {
                if a != b {
                    let r = correlation(&fields[a][c], &fields[b][c]);
                    assert!(r.abs() < 0.06, "pairs {a} and {b}, coordinate {c}: rho {r}");
                }
                if a != b {
                    let r = correlation(&fields[a][c], &shifted[b][c]);
                    assert!(r.abs() < 0.06, "pair {a} and its neighbour's pair {b}, coordinate {c}: rho {r}");
                }
            }
        }
        let r = correlation(&fields[a][0], &shifted[a][0]);
        assert!(r < -0.1, "the control: pair {a} against its neighbour, rho {r}");
    }
}

/// The extremes: the smallest grid, one pixel wide or tall, the largest
/// grids, each at the largest count its 32-bit index serves (the count
/// shown; the README and docs/pixel.md quote three of them), where every
/// value lies in [0, 1); one doubling more is refused.
#[test]
fn extreme_grids_and_counts() {
    for (size, most) in [
        ([1, 1], 1 << 18),
        ([1, 40_000], 512),
        ([65_536, 1024], 32),
        ([1920, 1080], 1024),
        ([3840, 2160], 256),
        ([1 << 20, 1], 16),
    ] {
        let mut spp = 1u32;
        while ScreenSampler::new(&SCREEN, size, spp * 2, 0).is_ok() {
            spp *= 2;
        }
        assert_eq!(spp, most, "{size:?}");
        assert_eq!(ScreenSampler::new(&SCREEN, size, spp * 2, 0).err(), Some(PixelError::GridTooLarge), "{size:?}");
        let s = ScreenSampler::new(&SCREEN, size, spp, u64::MAX).unwrap();
        for pixel in [[0, 0], [size[0] - 1, size[1] - 1]] {
            for index in [0, spp - 1] {
                let t = s.start(pixel, index).unwrap();
                for &d in &Dim::ALL {
                    let [u, v] = t.get_2d(d);
                    assert!((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v));
                    assert!((0.0..1.0).contains(&t.get_1d(d)));
                }
            }
        }
    }
}

/// Bad input is refused where it enters, with its own error; nothing
/// wraps.
#[test]
fn bad_input_is_refused() {
    assert_eq!(ScreenSampler::new(&SCREEN, [0, 5], 1, 0).err(), Some(PixelError::EmptyGrid));
    assert_eq!(ScreenSampler::new(&SCREEN, [5, 0], 1, 0).err(), Some(PixelError::EmptyGrid));
    for spp in [0, 3, 12, 1000, u32::MAX] {
        assert_eq!(ScreenSampler::new(&SCREEN, [5, 5], spp, 0).err(), Some(PixelError::BadSampleCount), "{spp}");
    }
    assert_eq!(ScreenSampler::new(&SCREEN, [u32::MAX, u32::MAX], 1, 0).err(), Some(PixelError::GridTooLarge));
    assert_eq!(ScreenSampler::new(&SCREEN, [5, 5], 1 << 31, 0).err(), Some(PixelError::GridTooLarge));
    let s = ScreenSampler::new(&SCREEN, [5, 7], 8, 0).unwrap();
    assert_eq!(s.start([5, 0], 0).err(), Some(PixelError::PixelOutside));
    assert_eq!(s.start([0, 7], 0).err(), Some(PixelError::PixelOutside));
    assert_eq!(s.start([u32::MAX, 0], 0).err(), Some(PixelError::PixelOutside));
    assert_eq!(s.start([4, 6], 8).err(), Some(PixelError::IndexOutside));
    assert_eq!(s.start([4, 6], u32::MAX).err(), Some(PixelError::IndexOutside));
    assert!(s.start([4, 6], 7).is_ok());
    assert_eq!(Dim::new(Dim::COUNT), Err(PixelError::DimOutside));
    assert_eq!(Dim::new(u32::MAX), Err(PixelError::DimOutside));
    // A tile whose order repeats an index, or is too short, or too deep.
    assert_eq!(ScreenTile::new(2, &[0; 16], [1, 2]).err(), Some(PixelError::BadTile));
    assert_eq!(ScreenTile::new(2, &[0, 1, 2], [1, 2]).err(), Some(PixelError::BadTile));
    assert_eq!(ScreenTile::new(0, &[], [1, 2]).err(), Some(PixelError::BadTile));
    let order: Vec<u16> = (0..16).rev().collect();
    assert!(ScreenTile::new(2, &order, [1, 2]).is_ok());
}

/// Inside a pixel at 16 spp, two pairs do not pair sample j with the same
/// cell of their nets: pooled over 64² pixels, pair a's and pair b's x
/// share their top two bits in 1/4 of the samples (independent quarters),
/// within ±0.02 (with sample j read unscrambled, as this sampler first
/// did, they shared them in every sample). The control: a pair against
/// itself shares them always.
#[test]
fn pairs_are_decorrelated_inside_pixels() {
    let fixed = ScreenSampler::new(&SCREEN, [64, 64], 16, 21).unwrap();
    let progressive = ScreenSampler::progressive(&SCREEN, [64, 64], 21).unwrap();
    for s in [fixed, progressive] {
        pairs_share_quarters_by_chance(&s);
    }
}

fn pairs_share_quarters_by_chance(s: &ScreenSampler<'_>) {
    let same_quarter = |a: Dim, b: Dim| -> f64 {
        let mut hits = 0u32;
        for k in 0..64 * 64u32 {
            for i in 0..16 {
                let t = s.start([k % 64, k / 64], i).unwrap();
                hits += u32::from(t.get_2d_fixed(a)[0] >> 30 == t.get_2d_fixed(b)[0] >> 30);
            }
        }
        f64::from(hits) / f64::from(64 * 64 * 16)
    };
    for a in 0..6 {
        for b in a + 1..6 {
            let f = same_quarter(Dim::ALL[a], Dim::ALL[b]);
            assert!((f - 0.25).abs() < 0.02, "pairs {a} and {b} share their x quarter in {f} of the samples");
        }
    }
    assert_eq!(same_quarter(Dim::ALL[2], Dim::ALL[2]), 1.0);
}

/// The progressive sampler: every power-of-two prefix 2^q ≤ 64 of a pixel
/// is a (0, q, 2)-net, at the grid's corners and far pixels, in several
/// pairs, frames and seeds; it re-enters; no two samples share an index.
/// The control: the same samples with one digit swapped fail.
#[test]
fn progressive_prefixes_are_nets() {
    let size = [3840, 2160];
    for seed in [0, 3, u64::MAX] {
        let s = ScreenSampler::progressive(&SCREEN, size, seed).unwrap();
        assert!(s.is_progressive());
        assert_eq!(s.spp(), 1 << SCREEN.first_bits());
        for frame in [0, 9] {
            let s = s.with_frame(frame);
            for pixel in [[0, 0], [size[0] - 1, 0], [0, size[1] - 1], [size[0] - 1, size[1] - 1], [1517, 901]] {
                for dim in [Dim::ALL[0], Dim::ALL[5], Dim::ALL[31]] {
                    let pts = pixel_points(&s, pixel, s.spp(), dim);
                    for q in 0..=s.spp().trailing_zeros() {
                        is_net(&pts[..1 << q]).unwrap_or_else(|e| panic!("pixel {pixel:?} prefix 2^{q}: {e}"));
                    }
                    let again = pixel_points(&s, pixel, s.spp(), dim);
                    assert_eq!(pts, again);
                }
            }
        }
    }
    let s = ScreenSampler::progressive(&SCREEN, [64, 64], 1).unwrap();
    let mut pts = pixel_points(&s, [9, 9], 8, Dim::ALL[0]);
    assert!(is_net(&pts).is_ok());
    pts[0][1] ^= 1 << 31;
    assert!(is_net(&pts).is_err(), "the control passed");
    let mut index = HashSet::new();
    let s = ScreenSampler::progressive(&SCREEN, [100, 70], 4).unwrap();
    for k in 0..100 * 70 {
        for i in 0..s.spp() {
            assert!(index.insert(s.start([k % 100, k / 100], i).unwrap().global_index(Dim::ALL[2])));
        }
    }
}

/// A pixel's first sample is its key's, and prefix 2^q the aligned block
/// of 2^q samples holding it, whatever the seed, frame and pair: on a tile
/// whose every key is 5 (of 8 samples), sample 0 of every pixel is local
/// sample 5, samples 0..2 are {4, 5}, 0..4 are {4..8}. The control: the
/// fixed-count sampler over the same tile starts pixels at other samples.
#[test]
fn progressive_prefixes_start_at_the_key() {
    let order: Vec<u16> = vec![2, 0, 3, 1];
    let tile = ScreenTile::new(1, &order, [7, 9]).unwrap().with_first(3, &[5; 4]).unwrap();
    let low = |s: &ScreenSampler<'_>, pixel: [u32; 2], n: u32, dim: Dim| {
        let mut v: Vec<u32> = (0..n).map(|i| s.start(pixel, i).unwrap().global_index(dim) & 7).collect();
        v.sort_unstable();
        v
    };
    let mut fixed_starts = HashSet::new();
    for seed in [1, 2, 3] {
        let p = ScreenSampler::progressive(&tile, [9, 9], seed).unwrap().with_frame(seed);
        let f = ScreenSampler::new(&tile, [9, 9], 8, seed).unwrap();
        for k in 0..81 {
            let pixel = [k % 9, k / 9];
            for dim in [Dim::ALL[0], Dim::ALL[17]] {
                assert_eq!(low(&p, pixel, 1, dim), [5]);
                assert_eq!(low(&p, pixel, 2, dim), [4, 5]);
                assert_eq!(low(&p, pixel, 4, dim), [4, 5, 6, 7]);
                assert_eq!(low(&p, pixel, 8, dim), [0, 1, 2, 3, 4, 5, 6, 7]);
                fixed_starts.insert(low(&f, pixel, 1, dim)[0]);
            }
        }
    }
    assert!(fixed_starts.len() > 4, "the control: the fixed count started at {fixed_starts:?}");
}

/// A progressive sampler needs a tile with first-sample keys, and a grid
/// whose index fits at 2^R samples; keys must fit the tile.
#[test]
fn progressive_bad_input_is_refused() {
    let order: Vec<u16> = (0..16).rev().collect();
    let bare = ScreenTile::new(2, &order, [1, 2]).unwrap();
    assert_eq!(bare.first_bits(), 0);
    assert_eq!(bare.first(3, 1), 0);
    let keyed = bare.with_first(2, &[3; 16]).unwrap();
    assert_eq!((keyed.first_bits(), keyed.first(3, 1)), (2, 3));
    // The GPU words: the order two to a word, the keys four, the 1-spp
    // shifts four, then Sobol's tables, 0 past the end (a bare tile's keys
    // and shifts are zeros).
    assert_eq!(keyed.gpu_words(), 8 + 4 + 4 + 1024);
    assert_eq!(keyed.gpu_word(0), u32::from(order[0]) | u32::from(order[1]) << 16);
    assert_eq!((keyed.gpu_word(8), bare.gpu_word(8)), (0x0303_0303, 0));
    let shifted = keyed.with_one(2, &[0x21; 16]).unwrap();
    assert_eq!((shifted.gpu_word(12), keyed.gpu_word(12)), (0x2121_2121, 0));
    assert_eq!(shifted.gpu_word(16), bluegrid::parts::pascal_word(0));
    assert_eq!(keyed.gpu_word(16 + 1024), 0);
    assert_eq!(ScreenSampler::progressive(&bare, [8, 8], 0).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_first(0, &[0; 16]).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_first(9, &[0; 16]).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_first(2, &[4; 16]).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_first(2, &[0; 15]).err(), Some(PixelError::BadTile));
    assert!(bare.with_first(2, &[3; 16]).is_ok());
    assert_eq!(ScreenSampler::progressive(&SCREEN, [0, 8], 0).err(), Some(PixelError::EmptyGrid));
    // 65,536 × 1024 serves 32 spp at a fixed count, so not 64.
    assert_eq!(ScreenSampler::progressive(&SCREEN, [65_536, 1024], 0).err(), Some(PixelError::GridTooLarge));
    assert!(ScreenSampler::progressive(&SCREEN, [7680, 4320], 0).is_ok());
    let s = ScreenSampler::progressive(&SCREEN, [8, 8], 0).unwrap();
    assert_eq!(s.start([0, 0], s.spp()).err(), Some(PixelError::IndexOutside));
}

/// A tile's 1-spp shifts flip the top bits of a 1-spp sample's x by the
/// low nibble and y by the high, and nothing else; at 2 spp and up (the
/// control) the samples are the unshifted tile's. Bad shifts are refused.
#[test]
fn one_spp_shifts_flip_only_the_top_bits_at_one_spp() {
    let order: Vec<u16> = (0..16).rev().collect();
    let bare = ScreenTile::new(2, &order, [1, 2]).unwrap();
    assert_eq!((bare.one_bits(), bare.one(1, 2)), (0, 0));
    let bytes: Vec<u8> = (0..16u8).map(|c| (c & 3) | (c >> 2) << 4).collect();
    let shifted = bare.with_one(2, &bytes).unwrap();
    assert_eq!((shifted.one_bits(), shifted.one(1, 2)), (2, 0x21));
    for spp in [1, 2, 16] {
        let (a, b) =
            (ScreenSampler::new(&bare, [9, 7], spp, 3).unwrap(), ScreenSampler::new(&shifted, [9, 7], spp, 3).unwrap());
        let mut flipped = 0;
        for q in 0..63u32 {
            let pixel = [q % 9, q / 9];
            for dim in [Dim::ALL[0], Dim::ALL[5]] {
                let (p, r) =
                    (a.start(pixel, 0).unwrap().get_2d_fixed(dim), b.start(pixel, 0).unwrap().get_2d_fixed(dim));
                let d = [p[0] ^ r[0], p[1] ^ r[1]];
                assert_eq!(d.map(|v| v & 0x3fff_ffff), [0, 0], "spp {spp} pixel {pixel:?}: below the top bits");
                let one = (a.start(pixel, 0).unwrap().get_1d(dim).to_bits()
                    ^ b.start(pixel, 0).unwrap().get_1d(dim).to_bits())
                    != 0;
                if spp == 1 {
                    flipped += usize::from(d != [0, 0]);
                    assert_eq!(
                        a.start(pixel, 0).unwrap().global_index(dim),
                        b.start(pixel, 0).unwrap().global_index(dim)
                    );
                } else {
                    assert!(d == [0, 0] && !one, "the control: spp {spp} pixel {pixel:?} moved");
                }
            }
        }
        if spp == 1 {
            // 15 of a tile's 16 shifts are not 0.
            assert!(flipped > 100, "only {flipped} of 126 samples moved");
        }
    }
    assert_eq!(bare.with_one(0, &[0; 16]).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_one(5, &[0; 16]).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_one(2, &[0x04; 16]).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_one(2, &[0x40; 16]).err(), Some(PixelError::BadTile));
    assert_eq!(bare.with_one(2, &[0; 15]).err(), Some(PixelError::BadTile));
}

/// The largest t such that some 4D elementary interval of volume 2^(t−m)
/// (a + b + c + d = m − t digits) holds other than 2^t of `pts`' 2^m
/// points; 0 when every interval is balanced (exact, integer bits only).
fn t_value_4d(pts: &[[u32; 4]]) -> u32 {
    let m = pts.len().trailing_zeros();
    for t in 0..=m {
        let k = m - t;
        let mut balanced = true;
        for a in 0..=k {
            for b in 0..=k - a {
                for c in 0..=k - a - b {
                    let d = k - a - b - c;
                    let mut count = vec![0u32; 1 << k];
                    for p in pts {
                        let digit = |v: u32, n: u32| if n == 0 { 0 } else { (v >> (32 - n)) as usize };
                        let cell =
                            (((digit(p[3], d) << c | digit(p[2], c)) << b | digit(p[1], b)) << a) | digit(p[0], a);
                        count[cell] += 1;
                    }
                    balanced &= count.iter().all(|&n| n == 1 << t);
                }
            }
        }
        if balanced {
            return t;
        }
    }
    m
}

/// Pair 0 and a joint pair are four jointly stratified dimensions: a
/// pixel's first 2^m samples (m = 4..8) are a block of Sobol' dimensions
/// 0..3's net, t ≤ 3 (every 4D elementary interval of volume 2^(t−m)
/// holds 2^t), pair 0 with joint pair 1 Sobol's 0, 1, 4, 5 at t ≤ 4, at
/// fixed counts and progressive, corners and far pixels; each joint
/// coordinate is stratified alone. The control: pair 0 with the
/// decorrelated pair 1 (`get_2d`) is only two independent nets (t = m − 1
/// measured; above 3 from m = 5).
#[test]
fn joint_pairs_are_jointly_stratified_with_pair_0() {
    let size = [3840, 2160];
    for (s, ms) in [
        (ScreenSampler::new(&SCREEN, size, 256, 7).unwrap().with_frame(4), 4..=8),
        (ScreenSampler::progressive(&SCREEN, size, 1).unwrap(), 4..=6),
    ] {
        for pixel in [[0, 0], [3839, 2159], [1234, 777]] {
            for m in ms.clone() {
                let n = 1u32 << m;
                let four = |k: Joint| -> Vec<[u32; 4]> {
                    (0..n)
                        .map(|i| {
                            let t = s.start(pixel, i).unwrap();
                            let ([x, y], [z, w]) = (t.get_2d_fixed(Dim::ALL[0]), t.get_joint_fixed(k));
                            [x, y, z, w]
                        })
                        .collect()
                };
                assert!(t_value_4d(&four(Joint::ALL[0])) <= 3, "m {m} pixel {pixel:?}: pair 0 with joint 0");
                assert!(t_value_4d(&four(Joint::ALL[1])) <= 4, "m {m} pixel {pixel:?}: pair 0 with joint 1");
                for k in Joint::ALL {
                    for c in 0..2 {
                        let mut cells: Vec<u32> = four(k).iter().map(|p| p[2 + c] >> (32 - m)).collect();
                        cells.sort_unstable();
                        assert!(
                            cells.iter().enumerate().all(|(i, &v)| v == i as u32),
                            "m {m}: joint {k:?} coordinate {c}"
                        );
                    }
                }
                let padded: Vec<[u32; 4]> = (0..n)
                    .map(|i| {
                        let t = s.start(pixel, i).unwrap();
                        let ([x, y], [z, w]) = (t.get_2d_fixed(Dim::ALL[0]), t.get_2d_fixed(Dim::ALL[1]));
                        [x, y, z, w]
                    })
                    .collect();
                if m >= 5 {
                    assert!(t_value_4d(&padded) > 3, "the control: padded pairs at m {m} are jointly stratified");
                }
            }
        }
    }
}
