#![cfg(all(feature = "ldbn-balanced", feature = "ldbn-pushpull", feature = "art-lloydfpo"))]
//! Stratification as real numbers: every f32 a sampler writes for stratum
//! (tile, sub-cell) d of an n-strata side lies in [d/n, (d + 1)/n) when
//! read as the exact number it is. Checked in integer arithmetic (the f32's
//! exact value times n, floored), never by an f32 multiply, which rounds a
//! point just below an edge back up and hides it. Each property has a
//! negative control: the f32 nearest the exact point, which the old map
//! gave, must fail it on the windows the issue measured.

mod common;

use bluegrid::art::{ArtError, ArtWindow, LLOYDFPO as ART};
use bluegrid::ldbn::{LdbnError, LdbnHashed, Window, BALANCED, PUSHPULL};
use proptest::prelude::*;

/// A finite f32 in [0, 1) as an exact fixed point of 96 fractional bits
/// (every f32 from 2⁻⁷² up is exact there; smaller ones floor to 0, and
/// they lie in stratum 0 of any side below 2⁶⁴).
fn fixed96(v: f32) -> u128 {
    assert!((0.0..1.0).contains(&v), "{v} outside [0, 1)");
    let bits = v.to_bits();
    let exp = (bits >> 23) & 255;
    let mant = (bits & 0x7f_ffff) as u128 | if exp > 0 { 1 << 23 } else { 0 };
    // v = mant · 2^(e − 150) for a normal f32 (e − 149 for a subnormal).
    let scale = exp.max(1) as i32 - 150 + 96;
    if scale >= 0 {
        mant << scale
    } else if scale > -128 {
        mant >> -scale
    } else {
        0
    }
}

/// ⌊v·n⌋ exactly, with v shifted back toroidally by `shift`/2³²: the
/// stratum of a side of n strata that holds the real number v.
fn stratum(v: f32, n: u32, shift: u32) -> u32 {
    let t = fixed96(v).wrapping_sub((shift as u128) << 64) & ((1u128 << 96) - 1);
    ((t * n as u128) >> 96) as u32
}

/// The f32 map of the release before: fl(fl(d + ⌊o/2⁸⌋·2⁻²⁴)·fl(1/n)),
/// which rounds to nearest twice. Column d of n at offset o.
fn rounded(d: u32, o: u32, n: u32) -> f32 {
    ((d as f32 + (o >> 8) as f32 / 16_777_216.0) * (1.0 / n as f32)).min(1.0 - f32::EPSILON / 2.0)
}

/// Windows the sweep and the issue name: the 50×50 of `points --n 2500`,
/// a frame, odd and prime sides, the largest f32 side, both sides of it,
/// at origins near the 2³² wrap.
const SIDES: [[u32; 2]; 9] = [
    [50, 50],
    [1920, 1080],
    [3, 61],
    [63, 65],
    [1000, 7],
    [(1 << 24) - 1, 3],
    [1 << 24, 5],
    [12_345, (1 << 24) - 3],
    [1, 1],
];
const ORIGINS: [[u32; 2]; 4] = [[0, 0], [u32::MAX - 20, 7], [1 << 31, u32::MAX], [12_345, 678]];

/// Indices to probe on a side of n: every one up to 3,000, else the ends
/// and a spread between.
fn probes(n: u32) -> Vec<u32> {
    if n <= 3000 {
        (0..n).collect()
    } else {
        (0..1500).chain((0..1000).map(|k| (k as u64 * 0x9e37_79b9 % n as u64) as u32)).chain(n - 500..n).collect()
    }
}

/// Whether every point of `point(i, j)` lies in stratum (i, j) exactly,
/// and how many of a control map's points (`control(i, j)`) do not: the
/// negative control's count.
fn check_window(w: &Window, point: impl Fn(u32, u32) -> [f32; 2], control: impl Fn(u32, u32) -> [f32; 2]) -> usize {
    let [width, height] = w.size();
    let (pi, pj) = (probes(width), probes(height));
    let mut nearest_outside = 0;
    // Every point of a small window; else every probed column against a
    // spread of rows.
    let pairs: Vec<(u32, u32)> = if w.len() <= 10_000 {
        (0..height).flat_map(|j| (0..width).map(move |i| (i, j))).collect()
    } else {
        pi.iter()
            .enumerate()
            .flat_map(|(k, &i)| [(i, pj[k % pj.len()]), (pi[(k * 7) % pi.len()], pj[(k * 7) % pj.len()])])
            .collect()
    };
    {
        for (i, j) in pairs {
            let p = point(i, j);
            assert_eq!([stratum(p[0], width, 0), stratum(p[1], height, 0)], [i, j], "{w:?} point ({i}, {j}) = {p:?}");
            let q = control(i, j);
            nearest_outside += ([stratum(q[0], width, 0), stratum(q[1], height, 0)] != [i, j]) as usize;
        }
    }
    nearest_outside
}

/// LDBN's f32 points, one at a time and filled, and the table-free
/// sampler's, lie in their strata on every window above; the rounding map
/// of the release before does not on the 50×50 window at the origin (56 of
/// its 2,500 points).
#[test]
fn ldbn_points_lie_in_their_strata_as_real_numbers() {
    let hashed = LdbnHashed::new(16, 7).unwrap();
    let mut buf = vec![[0.0f32; 2]; 1 << 16];
    for size in SIDES {
        for origin in ORIGINS {
            let w = Window::new(origin, size).unwrap();
            let control = |i: u32, j: u32| {
                let o = BALANCED.offsets(origin[0].wrapping_add(i), origin[1].wrapping_add(j));
                [rounded(i, o[0], size[0]), rounded(j, o[1], size[1])]
            };
            let outside = check_window(&w, |i, j| BALANCED.point_f32(&w, i, j), control);
            check_window(&w, |i, j| hashed.point_f32(&w, i, j), |i, j| hashed.point_f32(&w, i, j));
            if size == [50, 50] && origin == [0, 0] {
                assert!(outside > 0, "the control: the rounding map stays inside");
            }
            // The fill writes point_f32's bits, so the rows it writes are
            // exact too; check them directly on the first rows.
            let n = BALANCED.fill(&w, &mut buf).unwrap();
            for (q, p) in buf[..n].iter().enumerate() {
                let (i, j) = ((q as u64 % size[0] as u64) as u32, (q as u64 / size[0] as u64) as u32);
                assert_eq!([stratum(p[0], size[0], 0), stratum(p[1], size[1], 0)], [i, j], "fill {w:?} ({i}, {j})");
            }
            let n = PUSHPULL.fill(&w, &mut buf).unwrap();
            assert!(buf[..n]
                .iter()
                .enumerate()
                .all(|(q, p)| stratum(p[0], size[0], 0) as usize == q % size[0] as usize));
        }
    }
}

/// On a shifted window the strata are shifted toroidally: the point of
/// stratum d lies in [d/n + s, (d + 1)/n + s) mod 1, exactly.
#[test]
fn shifted_windows_keep_their_shifted_strata() {
    for size in SIDES {
        for (k, origin) in ORIGINS.into_iter().enumerate() {
            let w = Window::new(origin, size).unwrap().with_shift(k as u64 + 1);
            // The shift, from the exact point of a stratum's fixed point.
            let s = [0, 1].map(|a| {
                let f = BALANCED.point_fixed(&w, 0, 0)[a];
                let unshifted = BALANCED.point_fixed(&Window::new(origin, size).unwrap(), 0, 0)[a];
                f.wrapping_sub(unshifted)
            });
            let mut buf = vec![[0.0f32; 2]; 4096];
            let n = BALANCED.fill(&w, &mut buf).unwrap();
            for (q, p) in buf[..n].iter().enumerate() {
                let (i, j) = ((q as u64 % size[0] as u64) as u32, (q as u64 / size[0] as u64) as u32);
                assert_eq!([stratum(p[0], size[0], s[0]), stratum(p[1], size[1], s[1])], [i, j], "{w:?} ({i}, {j})");
                assert_eq!(*p, BALANCED.point_f32(&w, i, j));
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: common::cases(512), ..ProptestConfig::default() })]

    /// Any side up to 2²⁴ (most of them not powers of two), any origin,
    /// any index, shifted or not.
    #[test]
    fn any_window_any_point_lies_in_its_stratum(
        w0 in 1u32..=1 << 24, h0 in 1u32..=1 << 24, small in any::<bool>(),
        x in any::<u32>(), y in any::<u32>(), i in any::<u32>(), j in any::<u32>(), shift in 0u64..4,
    ) {
        let size = if small { [w0 % 3000 + 1, h0 % 3000 + 1] } else { [w0, h0] };
        let mut w = Window::new([x, y], size).unwrap();
        if shift > 0 {
            w = w.with_shift(shift);
        }
        let [i, j] = [i % size[0], j % size[1]];
        let s = [0, 1].map(|a| {
            BALANCED.point_fixed(&w, i, j)[a].wrapping_sub(BALANCED.point_fixed(&Window::new([x, y], size).unwrap(), i, j)[a])
        });
        let p = BALANCED.point_f32(&w, i, j);
        prop_assert_eq!([stratum(p[0], size[0], s[0]), stratum(p[1], size[1], s[1])], [i, j]);
        // And it is the exact point to within one 2⁻²⁴ step.
        if shift == 0 {
            let e = BALANCED.point_f64(&w, i, j);
            prop_assert!((p[0] as f64 - e[0]).abs() < 1.0 / 16_777_216.0 && (p[1] as f64 - e[1]).abs() < 1.0 / 16_777_216.0);
        }
        let q = BALANCED.point_strata(&w, i, j);
        if shift == 0 {
            prop_assert!(q[0].floor() as u32 == i && q[1].floor() as u32 == j, "{:?}", q);
        }
    }
}

/// Sides above 2²⁴ strata have strata with no f32 inside: the f32 paths
/// refuse them, the exact ones serve.
#[test]
fn windows_f32_cannot_resolve_are_refused() {
    let w = Window::new([5, 5], [(1 << 24) + 1, 64]).unwrap();
    assert!(!w.resolves_f32());
    assert_eq!(BALANCED.fill(&w, &mut [[0.0; 2]; 8]), Err(LdbnError::TooFineForF32));
    assert!(BALANCED.point_f32(&w, 3, 3)[0].is_nan() && !BALANCED.point_f32(&w, 3, 3)[1].is_nan());
    assert!(BALANCED.point_strata(&w, 3, 3)[0].is_nan());
    assert!(w.gpu().is_none());
    let p = BALANCED.point_f64(&w, (1 << 24) - 7, 3);
    assert_eq!((p[0] * ((1u64 << 24) + 1) as f64) as u32, (1 << 24) - 7);
    assert_eq!(ArtWindow::new([0, 0], [1 << 31, 4]), Err(ArtError::TooFineForF32));
    assert!(Window::new([5, 5], [1 << 24, 64]).unwrap().resolves_f32());
}

/// ART's uniform sampling lays a tile's point on the same map: every
/// sample lies in its tile as a real number, and within 2⁻²⁴ of the exact
/// point; the rounding map of the release before does not.
#[test]
fn art_samples_lie_in_their_tiles() {
    let mut outside = 0;
    for size in SIDES {
        for origin in ORIGINS {
            let w = ArtWindow::new(origin, size).unwrap();
            let grid = Window::new(origin, size).unwrap();
            let control = |i: u32, j: u32| {
                let o = ART.point(ART.pair(origin[0].wrapping_add(i), origin[1].wrapping_add(j)));
                [rounded(i, o[0], size[0]), rounded(j, o[1], size[1])]
            };
            outside += check_window(&grid, |i, j| ART.uniform_point(&w, i, j), control);
        }
    }
    assert!(outside > 0, "the control: the rounding map stays inside");
}

/// Post-optimised and multi-class ART put each sample in its own tile,
/// exactly, on the widest windows an ArtWindow accepts.
#[cfg(all(feature = "art-postopt", feature = "art-multiclass"))]
#[test]
fn postopt_and_multiclass_samples_lie_in_their_tiles() {
    use bluegrid::art::{MULTICLASS, POSTOPT};
    for size in [[1 << 24, 3], [(1 << 24) - 1, 50], [50, 50], [1920, 1080]] {
        for origin in ORIGINS {
            let w = ArtWindow::new(origin, size).unwrap();
            let mut buf = vec![[0.0f32; 2]; 3 * 4096];
            let n = POSTOPT.fill_uniform(&w, 3, &mut buf).unwrap();
            for (q, p) in buf[..n].iter().enumerate() {
                let t = q / 3;
                let (i, j) = ((t % size[0] as usize) as u32, (t / size[0] as usize) as u32);
                assert_eq!([stratum(p[0], size[0], 0), stratum(p[1], size[1], 0)], [i, j], "{size:?} sample {q}");
            }
            let k = *MULTICLASS.classes().end();
            let n = MULTICLASS.fill(&w, k, &mut buf).unwrap();
            for (q, p) in buf[..n].iter().enumerate() {
                let t = q / k as usize;
                let (i, j) = ((t % size[0] as usize) as u32, (t / size[0] as usize) as u32);
                assert_eq!([stratum(p[0], size[0], 0), stratum(p[1], size[1], 0)], [i, j], "{size:?} sample {q}");
            }
        }
    }
}

/// The pixel sampler's sub-cells are powers of two inside a pixel: the 4^L
/// samples of a pixel at 4^L spp fill the 2^L × 2^L sub-cells one each,
/// read exactly.
#[test]
fn pixel_sub_cells_hold_one_sample_each_exactly() {
    use bluegrid::pixel::PixelSampler;
    for (spp, l) in [(4u32, 1u32), (16, 2), (64, 3), (256, 4)] {
        let s = PixelSampler::new(&BALANCED, [1920, 1080], spp, 3).unwrap();
        for pixel in [[0u32, 0], [1919, 1079], [777, 3]] {
            for pair in 0..3 {
                let mut seen = vec![false; (spp) as usize];
                for i in 0..spp {
                    let [u, v] = s.sample_2d(pixel, i, pair).unwrap();
                    let c = (stratum(v, 1 << l, 0) << l | stratum(u, 1 << l, 0)) as usize;
                    assert!(!seen[c], "spp {spp} pixel {pixel:?}: two samples in sub-cell {c}");
                    seen[c] = true;
                }
            }
        }
    }
}

/// The exact reader itself: it sees the f32 just below an edge that an f32
/// multiply rounds back up.
#[test]
fn the_exact_reader_sees_what_an_f32_multiply_hides() {
    let a = 1.0f32 / 50.0;
    // The largest f32 below the real 1/50.
    let v = if stratum(a, 50, 0) == 1 { f32::from_bits(a.to_bits() - 1) } else { a };
    assert_eq!(stratum(v, 50, 0), 0);
    assert_eq!(stratum(f32::from_bits(v.to_bits() + 1), 50, 0), 1);
    assert_eq!((v * 50.0) as u32, 1, "f32 arithmetic puts it in stratum 1");
    assert_eq!(stratum(0.5, 2, 0), 1);
    assert_eq!(stratum(f32::from_bits(0.5f32.to_bits() - 1), 2, 0), 0);
    assert_eq!(stratum(1.0 - f32::EPSILON / 2.0, u32::MAX, 0), u32::MAX - 256);
    assert_eq!(stratum(0.0, 8, 1 << 31), 4);
}
