#![cfg(feature = "ldbn-balanced")]
//! The pixel sampler: stratified power-of-two prefixes inside every pixel,
//! LDBN between pixels at sample 0, decorrelated pairs, frames that
//! reseed, the 1D sequence, and bad input.

use bluegrid::ldbn::BALANCED;
use bluegrid::pixel::{PixelError, PixelSampler};

/// The first k = 2^l samples of a pixel hold one point per cell of the
/// 2^⌈l/2⌉ × 2^⌊l/2⌋ grid and of its transpose.
fn assert_prefixes_stratified(s: &PixelSampler<'_>, pixel: [u32; 2], pair: u32) {
    let mut k = 1u32;
    let mut l = 0u32;
    while k <= s.spp() {
        for (gx, gy) in [(1u32 << l.div_ceil(2), 1u32 << (l / 2)), (1 << (l / 2), 1 << l.div_ceil(2))] {
            let mut seen = vec![false; (gx * gy) as usize];
            for i in 0..k {
                let [u, v] = s.sample_2d(pixel, i, pair).unwrap();
                assert!((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v));
                let c = ((v * gy as f32) as u32 * gx + (u * gx as f32) as u32) as usize;
                assert!(!seen[c], "spp {} pixel {pixel:?}: samples 0..{k} share a cell of {gx}×{gy}", s.spp());
                seen[c] = true;
            }
        }
        k *= 2;
        l += 1;
    }
}

#[test]
fn every_power_of_two_prefix_is_stratified() {
    for spp in [1u32, 2, 3, 4, 8, 16, 32, 64, 256, 1024, 4096] {
        for (size, seed) in [([7u32, 5u32], 1u64), ([1920, 1080], 2), ([1, 1], 3)] {
            let s = PixelSampler::new(&BALANCED, size, spp, seed).unwrap();
            for pixel in [[0, 0], [size[0] - 1, size[1] - 1], [size[0] / 2, size[1] / 3]] {
                for pair in [0, 1, 17] {
                    assert_prefixes_stratified(&s, pixel, pair);
                }
            }
        }
    }
    // A grid at the limit of its sample count: 2³² / 2⁸ pixels wide.
    let wide = PixelSampler::new(&BALANCED, [1 << 24, 2], 1 << 16, 5).unwrap();
    assert_prefixes_stratified(&wide, [(1 << 24) - 1, 1], 3);
}

/// Sample 0 over the grid is one LDBN window: every pixel holds its point,
/// and neighbours keep the table's blue-noise spacing (dmin of the balanced
/// table is 0.71 r_max, about 0.76 pixel; white noise would come within a
/// few hundredths of a pixel).
#[test]
fn sample_zero_is_blue_noise_between_pixels() {
    let n = 96u32;
    let s = PixelSampler::new(&BALANCED, [n, n], 16, 11).unwrap();
    let p: Vec<[f32; 2]> = (0..n * n)
        .map(|q| {
            let (x, y) = (q % n, q / n);
            let [u, v] = s.sample_2d([x, y], 0, 0).unwrap();
            [x as f32 + u, y as f32 + v]
        })
        .collect();
    let mut dmin = f32::INFINITY;
    for y in 0..n as i32 {
        for x in 0..n as i32 {
            for (dx, dy) in [(1, 0), (0, 1), (1, 1), (-1, 1)] {
                let (a, b) = (x + dx, y + dy);
                if (0..n as i32).contains(&a) && (0..n as i32).contains(&b) {
                    let (p0, p1) = (p[(y * n as i32 + x) as usize], p[(b * n as i32 + a) as usize]);
                    dmin = dmin.min((p0[0] - p1[0]).hypot(p0[1] - p1[1]));
                }
            }
        }
    }
    assert!(dmin > 0.5, "sample 0 comes within {dmin} pixel of a neighbour's");
}

fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let (va, vb): (f64, f64) = (a.iter().map(|x| (x - ma).powi(2)).sum(), b.iter().map(|y| (y - mb).powi(2)).sum());
    cov / (va * vb).sqrt()
}

#[test]
fn pairs_are_decorrelated_and_frames_reseed() {
    let s = PixelSampler::new(&BALANCED, [128, 128], 4, 3).unwrap();
    for index in 0..4 {
        let take = |pair: u32, axis: usize| -> Vec<f64> {
            (0..128 * 128).map(|q| s.sample_2d([q % 128, q / 128], index, pair).unwrap()[axis] as f64).collect()
        };
        for (pa, pb) in [(0, 1), (1, 2), (0, 1000)] {
            for (aa, ab) in [(0, 0), (0, 1), (1, 1)] {
                let r = correlation(&take(pa, aa), &take(pb, ab));
                assert!(r.abs() < 0.03, "index {index}: pairs {pa}, {pb} axes {aa}, {ab} correlate {r}");
            }
        }
    }
    let (f1, f2) = (s.with_frame(1), s.with_frame(2));
    let px = [64, 9];
    assert_eq!(f1.sample_2d(px, 2, 0), s.with_frame(1).sample_2d(px, 2, 0), "deterministic");
    let differ = (0..128).filter(|&x| f1.sample_2d([x, 9], 0, 0) != f2.sample_2d([x, 9], 0, 0)).count();
    assert_eq!(differ, 128, "frames must give other samples");
    assert_ne!(f1.sample_1d(px, 0, 0), f2.sample_1d(px, 0, 0));
}

#[test]
fn one_dimension_is_stratified_for_every_power_of_two_prefix() {
    let s = PixelSampler::new(&BALANCED, [33, 17], 1024, 8).unwrap();
    for pixel in [[0, 0], [32, 16], [5, 9]] {
        for dim in [0, 1, 99] {
            let mut k = 1;
            while k <= 1024 {
                let mut seen = vec![false; k as usize];
                for i in 0..k {
                    let u = s.sample_1d(pixel, i, dim).unwrap();
                    assert!((0.0..1.0).contains(&u));
                    let c = (u * k as f32) as usize;
                    assert!(!seen[c], "1D prefix {k} of pixel {pixel:?} dim {dim}");
                    seen[c] = true;
                }
                k *= 2;
            }
        }
    }
    // Other dimensions and pixels get other shifts.
    assert_ne!(s.sample_1d([0, 0], 0, 0), s.sample_1d([0, 0], 0, 1));
    assert_ne!(s.sample_1d([0, 0], 0, 0), s.sample_1d([1, 0], 0, 0));
}

#[test]
fn bad_input_is_an_error() {
    let new = |size, spp| PixelSampler::new(&BALANCED, size, spp, 0).err();
    assert_eq!(new([0, 1], 1), Some(PixelError::EmptyGrid));
    assert_eq!(new([1, 0], 1), Some(PixelError::EmptyGrid));
    assert_eq!(new([1, 1], 0), Some(PixelError::BadSampleCount));
    assert_eq!(new([1, 1], PixelSampler::MAX_SPP + 1), Some(PixelError::BadSampleCount));
    assert_eq!(new([1, 1], u32::MAX), Some(PixelError::BadSampleCount));
    assert_eq!(new([(1 << 24) + 1, 1], 1 << 16), Some(PixelError::GridTooLarge));
    assert_eq!(new([1, (1 << 31) + 1], 2), Some(PixelError::GridTooLarge));
    assert!(new([1, 1 << 31], 2).is_none(), "2³¹ rows of 2×2 sub-cells fill 2³² exactly");
    assert!(PixelSampler::new(&BALANCED, [u32::MAX, u32::MAX], 1, 0).is_ok(), "1 spp needs no subdivision");
    let s = PixelSampler::new(&BALANCED, [u32::MAX, 3], 1, 0).unwrap();
    assert!(s.sample_2d([u32::MAX - 1, 2], 0, u32::MAX).is_ok());
    assert_eq!(s.sample_2d([u32::MAX, 0], 0, 0), Err(PixelError::PixelOutside));
    assert_eq!(s.sample_2d([0, 3], 0, 0), Err(PixelError::PixelOutside));
    assert_eq!(s.sample_2d([0, 0], 1, 0), Err(PixelError::IndexOutside));
    assert_eq!(s.sample_1d([0, 0], 1, 0), Err(PixelError::IndexOutside));
    assert_eq!(s.sample_1d([0, 9], 0, 0), Err(PixelError::PixelOutside));
    assert!(!PixelError::GridTooLarge.to_string().is_empty());
}

/// What docs/pixel.md says: the samples follow the sample count, so a
/// 16-spp and a 64-spp sampler share sample 0 of every pixel and none of
/// the next 15 (raising spp does not extend a renderer's samples).
#[test]
fn samples_follow_the_sample_count() {
    let (a, b) =
        (PixelSampler::new(&BALANCED, [4, 4], 16, 3).unwrap(), PixelSampler::new(&BALANCED, [4, 4], 64, 3).unwrap());
    let mut shared = 0;
    for px in 0..16u32 {
        let p = [px % 4, px / 4];
        assert_eq!(a.sample_2d(p, 0, 0), b.sample_2d(p, 0, 0), "sample 0 of {p:?}");
        shared += (1..16).filter(|&i| a.sample_2d(p, i, 0) == b.sample_2d(p, i, 0)).count();
    }
    assert_eq!(shared, 0, "samples 1..16 shared between 16 and 64 spp");
    // The control: a second 16-spp sampler of the same seed shares them all.
    let c = PixelSampler::new(&BALANCED, [4, 4], 16, 3).unwrap();
    assert!((1..16).all(|i| a.sample_2d([1, 2], i, 0) == c.sample_2d([1, 2], i, 0)));
}
