//! ART runtime: O(1) IDs, bit-exact self-similarity, progressive octaves,
//! adaptive counts against the density's integral, and bad input.
#![cfg(feature = "art-lloydfpo")]

use bluegrid::art::{
    Art, ArtError, ArtTables, ArtWindow, Density, FnDensity, ImageDensity, LLOYDFPO, MAX_TILE_SAMPLES,
};
use bluegrid::parts::thue_morse_window;
use std::collections::{HashMap, HashSet};

#[test]
fn column_ids_are_a_bijection_of_the_21_letter_windows() {
    let mut by_window: HashMap<u32, usize> = HashMap::new();
    let mut check = |x: u32| {
        let id = LLOYDFPO.column_id(x);
        let w = thue_morse_window(x, 21);
        assert_eq!(*by_window.entry(w).or_insert(id), id, "x {x}: one window, two IDs");
    };
    for x in 0..1u32 << 20 {
        check(x);
    }
    let mut s = 0x9e37_79b9u32;
    for _ in 0..200_000 {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        check(s);
    }
    let ids: HashSet<usize> = by_window.values().copied().collect();
    assert_eq!((by_window.len(), ids.len()), (64, 64), "64 windows, 64 IDs");
}

#[test]
fn every_tile_point_is_bit_exactly_a_child_point() {
    let n = LLOYDFPO.ids_per_axis();
    for pair in 0..n * n {
        let c = LLOYDFPO.ranked(pair, 0);
        let child = LLOYDFPO.point(LLOYDFPO.child(pair, c));
        let p = LLOYDFPO.point(pair);
        assert_eq!(p, [((c % 4) << 30) | (child[0] >> 2), ((c / 4) << 30) | (child[1] >> 2)], "pair {pair}");
    }
}

#[test]
fn progressive_prefixes_of_16_to_the_k_are_full_octaves() {
    for tile in [[0u32, 0], [12345, 678], [u32::MAX, 1 << 31]] {
        let pair = LLOYDFPO.pair(tile[0], tile[1]);
        for k in 1..=3u32 {
            // Direct: every depth-k cell (path of k child cells) and its point.
            let mut want = HashSet::new();
            let mut stack = vec![(pair, 0u32, [0u32; 2])];
            while let Some((p, d, pos)) = stack.pop() {
                if d == k {
                    let q = LLOYDFPO.point(p);
                    want.insert([pos[0] | (q[0] >> (2 * d)), pos[1] | (q[1] >> (2 * d))]);
                    continue;
                }
                for c in 0..16u32 {
                    let shift = 30 - 2 * d;
                    stack.push((
                        LLOYDFPO.child(p, c),
                        d + 1,
                        [pos[0] | ((c % 4) << shift), pos[1] | ((c / 4) << shift)],
                    ));
                }
            }
            let got: HashSet<[u32; 2]> = (0..16u32.pow(k)).map(|i| LLOYDFPO.progressive_fixed(tile, i)).collect();
            assert_eq!(got.len(), 16usize.pow(k), "distinct samples");
            assert_eq!(got, want, "tile {tile:?}, depth {k}");
        }
    }
}

/// Between octaves, sample 16ᵏ·j + m is the rank-j child of the m-th
/// depth-k cell in step j's visit order (k = 1, 2): the visit order picks
/// the cell, the child order the sample in it. Checked at tiles next to
/// 2³², for a table with one visit order per step.
#[test]
fn samples_between_octaves_follow_the_visit_order_then_the_child_order() {
    let a = &LLOYDFPO;
    assert_eq!(a.visit_levels(), 15);
    let fixed = |v: u32, bits: u32| v >> (32 - bits);
    for tile in [[0, 0], [u32::MAX, 7], [123_456, u32::MAX - 1]] {
        let pair = a.pair(tile[0], tile[1]);
        for i in 16..256u32 {
            let (m, j) = (i % 16, i / 16);
            // Depth 1: the m-th visited child; depth 2: its rank-j child.
            let c = a.visited(j, pair, m);
            let kid = a.child(pair, c);
            let g = a.ranked(kid, j);
            let p = a.progressive_fixed(tile, i);
            assert_eq!([fixed(p[0], 2), fixed(p[1], 2)], [c % 4, c / 4], "tile {tile:?}, sample {i}: cell");
            assert_eq!([fixed(p[0], 4) & 3, fixed(p[1], 4) & 3], [g % 4, g / 4], "sample {i}: child");
            let q = a.point(a.child(kid, g));
            assert_eq!([p[0] << 4, p[1] << 4], [q[0] & !15, q[1] & !15], "sample {i}: the child's own point");
        }
        for i in 256..4096u32 {
            // Depth 2 cells by visit ranks (m = m₁ + 16·m₂), then rank j.
            let (m1, m2, j) = (i % 16, (i / 16) % 16, i / 256);
            let c1 = a.visited(j, pair, m1);
            let k1 = a.child(pair, c1);
            let c2 = a.visited(j, k1, m2);
            let k2 = a.child(k1, c2);
            let g = a.ranked(k2, j);
            let p = a.progressive_fixed(tile, i);
            let want = [((c1 % 4) << 4) | ((c2 % 4) << 2) | (g % 4), ((c1 / 4) << 4) | ((c2 / 4) << 2) | (g / 4)];
            assert_eq!([fixed(p[0], 6), fixed(p[1], 6)], want, "tile {tile:?}, sample {i}");
        }
    }
}

#[test]
fn batched_progressive_equals_random_access() {
    for n in [1usize, 15, 16, 17, 255, 4097, 70_000] {
        let mut out = vec![[0.0f32; 2]; n];
        LLOYDFPO.fill_progressive([321, 654], &mut out);
        for (i, p) in out.iter().enumerate() {
            assert_eq!(*p, LLOYDFPO.progressive([321, 654], i as u32), "n {n}, sample {i}");
        }
    }
}

/// At a constant density the adaptive sampler keeps exactly the progressive
/// prefix of each tile (indices i with i + θ < density × tile area, θ in
/// (0, 1) the tile's dither threshold), so it
/// walks the same visit orders: counts between octaves of every step kind
/// (j = 1, 2, 3 and 15), at tiles next to 2³².
#[test]
fn adaptive_at_a_constant_density_is_the_progressive_prefix_of_every_tile() {
    let origin = [u32::MAX, 1 << 31];
    let w = ArtWindow::new(origin, [2, 2]).unwrap();
    for n in [300u32, 1000, 6000, 10_000, 61_000] {
        let d = FnDensity::new(|_| 4.0 * n as f64, 4.0 * n as f64).unwrap();
        let got = adaptive(&d, &w);
        let mut want = Vec::new();
        for (ty, tx) in [(0u32, 0u32), (0, 1), (1, 0), (1, 1)] {
            let tile = [origin[0].wrapping_add(tx), origin[1].wrapping_add(ty)];
            for i in 0..n {
                let p = LLOYDFPO.progressive_fixed(tile, i);
                want.push([
                    (tx as f64 + p[0] as f64 / 4_294_967_296.0) / 2.0,
                    (ty as f64 + p[1] as f64 / 4_294_967_296.0) / 2.0,
                ]);
            }
        }
        assert_eq!(got.len(), want.len(), "{n} per tile");
        // Every sample found among the prefixes (f64 against fixed point
        // agree to 1e-10; samples lie far more apart).
        want.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut used = vec![false; want.len()];
        for g in &got {
            let from = want.partition_point(|w| w[0] < g[0] - 1e-9);
            let hit = (from..want.len())
                .take_while(|&k| want[k][0] <= g[0] + 1e-9)
                .find(|&k| !used[k] && (want[k][1] - g[1]).abs() < 1e-9);
            let k = hit.unwrap_or_else(|| panic!("{n} per tile: adaptive sample {g:?} is in no prefix"));
            used[k] = true;
        }
    }
}

/// Counts per cell of an 8×8 grid over [0, 1)².
fn cells(pts: &[[f64; 2]]) -> [[f64; 8]; 8] {
    let mut c = [[0.0; 8]; 8];
    for p in pts {
        c[((p[1] * 8.0) as usize).min(7)][((p[0] * 8.0) as usize).min(7)] += 1.0;
    }
    c
}

fn adaptive(d: &impl Density, w: &ArtWindow) -> Vec<[f64; 2]> {
    let mut v = Vec::new();
    LLOYDFPO.adaptive(w, d, |p| v.push(p)).unwrap();
    v
}

#[test]
fn adaptive_counts_follow_the_integral_of_a_ramp_and_a_gaussian() {
    let w = ArtWindow::new([1000, 2000], [16, 16]).unwrap();
    let total = 200_000.0;
    // Ramp ρ = 2N·x: cell (i, j) holds N·(x1² − x0²)/8.
    let ramp = FnDensity::new(|p: [f64; 2]| 2.0 * total * p[0], 2.0 * total).unwrap();
    let pts = adaptive(&ramp, &w);
    let c = cells(&pts);
    for (j, row) in c.iter().enumerate() {
        for (i, &got) in row.iter().enumerate() {
            let (x0, x1) = (i as f64 / 8.0, (i + 1) as f64 / 8.0);
            let want = total * (x1 * x1 - x0 * x0) / 8.0;
            assert!((got / want - 1.0).abs() < 0.03, "ramp cell ({i}, {j}): {got} vs {want:.0}");
        }
    }
    assert!((pts.len() as f64 / total - 1.0).abs() < 0.01, "{} samples", pts.len());
    // Gaussian blob, σ = 0.2 at the centre (≈620k samples, ≥ 1,100 a cell);
    // cells are compared with the integral by a fine midpoint rule.
    let sigma: f64 = 0.2;
    let peak = 2_500_000.0;
    let g = move |p: [f64; 2]| peak * (-((p[0] - 0.5).powi(2) + (p[1] - 0.5).powi(2)) / (2.0 * sigma * sigma)).exp();
    let gauss = FnDensity::new(g, peak).unwrap();
    let pts = adaptive(&gauss, &w);
    assert!(pts.len() > 100_000);
    let c = cells(&pts);
    for (j, row) in c.iter().enumerate() {
        for (i, &got) in row.iter().enumerate() {
            let m = 64;
            let mut want = 0.0;
            for b in 0..m {
                for a in 0..m {
                    let p = [
                        (i as f64 + (a as f64 + 0.5) / m as f64) / 8.0,
                        (j as f64 + (b as f64 + 0.5) / m as f64) / 8.0,
                    ];
                    want += g(p) / (64.0 * (m * m) as f64);
                }
            }
            assert!((got / want - 1.0).abs() < 0.03, "gauss cell ({i}, {j}): {got} vs {want:.0}");
        }
    }
}

/// A density that counts its queries: what a walk costs.
struct Counted<D> {
    d: D,
    queries: std::cell::Cell<u64>,
}

impl<D: Density> Density for Counted<D> {
    fn at(&self, p: [f64; 2]) -> f64 {
        self.queries.set(self.queries.get() + 1);
        self.d.at(p)
    }
    fn max_over(&self, lo: [f64; 2], hi: [f64; 2]) -> f64 {
        self.queries.set(self.queries.get() + 1);
        self.d.max_over(lo, hi)
    }
}

/// Fractional expected counts carry across tiles (each top tile keeps its
/// sample i where i + θ < ρ·area, θ a Bayer dither of the absolute tile):
/// the sweep's cases, which rounded per tile to 0 or 256·round(c), now
/// follow the integral. The bound stated: within 1 + 2% of the integral
/// on these windows (exact to ±1 on aligned power-of-two blocks at a
/// uniform density). PostOpt rounds its top tiles by the same threshold.
#[test]
fn adaptive_counts_carry_fractions_across_tiles() {
    let count = |w: &ArtWindow, d: &dyn Fn([f64; 2]) -> f64, bound: f64| {
        let density = FnDensity::new(d, bound).unwrap();
        let a = LLOYDFPO.adaptive(w, &density, |_| ()).unwrap();
        #[cfg(feature = "art-postopt")]
        {
            let b = bluegrid::art::POSTOPT.adaptive(w, &density, |_| ()).unwrap();
            (a, Some(b))
        }
        #[cfg(not(feature = "art-postopt"))]
        (a, None::<u64>)
    };
    let within = |got: u64, want: f64| (got as f64 - want).abs() <= 1.0 + 0.02 * want;
    // 25.6 samples over 16×16 tiles (was 0).
    let w = ArtWindow::new([12345, 678], [16, 16]).unwrap();
    let (a, b) = count(&w, &|_| 25.6, 25.6);
    assert!(within(a, 25.6) && b.is_none_or(|b| within(b, 25.6)), "{a} {b:?} for 25.6");
    // c per tile, uniform: c·256 (was 256·round(c)).
    for c in [0.01, 0.25, 0.49, 0.5, 0.51, 1.49, 2.75, 7.1] {
        for origin in [[0u32, 0u32], [12345, 678], [u32::MAX - 7, 1 << 31]] {
            let w = ArtWindow::new(origin, [16, 16]).unwrap();
            let (a, b) = count(&w, &|_| c * 256.0, c * 256.0);
            let want = c * 256.0;
            assert!(within(a, want) && b.is_none_or(|b| within(b, want)), "c {c} at {origin:?}: {a} {b:?} vs {want}");
            if origin == [0, 0] {
                assert!((a as f64 - want).abs() <= 1.0, "an aligned block is exact to ±1: {a} vs {want}");
            }
        }
    }
    // A ramp holding 1,000 over 64×64 tiles, below half a sample a tile (was 0).
    let w = ArtWindow::new([77, 5], [64, 64]).unwrap();
    let (a, b) = count(&w, &|p: [f64; 2]| 2000.0 * p[0], 2000.0);
    assert!(within(a, 1000.0) && b.is_none_or(|b| within(b, 1000.0)), "ramp: {a} {b:?}");
}

/// The walk's cost follows the density's bound, not the window: blocks of
/// tiles with bound 0 are skipped whole, so a zero density over the widest
/// window costs one query, and a density confined to one corner of 2²⁴ ×
/// 2²⁴ tiles a few hundred.
#[test]
fn adaptive_cost_follows_the_bound_not_the_window() {
    let wide = ArtWindow::new([3, 3], [1 << 24, 1 << 24]).unwrap();
    let zero = Counted { d: FnDensity::new(|_| 0.0, 0.0).unwrap(), queries: Default::default() };
    assert_eq!(LLOYDFPO.adaptive(&wide, &zero, |_| ()), Ok(0));
    assert!(zero.queries.get() <= 2, "{} queries", zero.queries.get());
    // Density only in the first tile's square: its bound is 0 elsewhere.
    let t = 1.0 / (1u64 << 24) as f64;
    let corner = FnDensity::with_bounds(
        move |p: [f64; 2]| if p[0] < t && p[1] < t { 3.0 / (t * t) } else { 0.0 },
        move |lo: [f64; 2], _hi: [f64; 2]| if lo[0] < t && lo[1] < t { 3.0 / (t * t) } else { 0.0 },
    );
    let corner = Counted { d: corner, queries: Default::default() };
    let n = LLOYDFPO.adaptive(&wide, &corner, |_| ()).unwrap();
    assert_eq!(n, 3, "three samples in the one tile");
    assert!(corner.queries.get() < 500, "{} queries", corner.queries.get());
    #[cfg(feature = "art-postopt")]
    assert_eq!(bluegrid::art::POSTOPT.adaptive(&wide, &zero, |_| ()), Ok(0));
}

#[test]
fn zero_density_gets_no_sample_and_images_work_with_a_caller_buffer() {
    // Left half black (density 0), right half a constant.
    let (iw, ih) = (37, 21);
    let px: Vec<f32> = (0..iw * ih).map(|k| if k % iw < iw / 2 { 0.0 } else { 1.0 }).collect();
    let mut buf = vec![0.0f32; ImageDensity::buffer_len(iw, ih).unwrap()];
    let img = ImageDensity::new(&px, iw, ih, 50_000.0, &mut buf).unwrap();
    let w = ArtWindow::new([7, 7], [8, 8]).unwrap();
    let pts = adaptive(&img, &w);
    let edge = (iw / 2) as f64 / iw as f64;
    assert!(pts.iter().all(|p| p[0] >= edge), "a sample where the density is 0");
    let want = 50_000.0 * (1.0 - edge);
    assert!((pts.len() as f64 / want - 1.0).abs() < 0.03, "{} vs {want:.0}", pts.len());
    // All zero: nothing.
    let zero = vec![0.0f32; 16];
    let mut buf = vec![0.0f32; ImageDensity::buffer_len(4, 4).unwrap()];
    let img = ImageDensity::new(&zero, 4, 4, 1e6, &mut buf).unwrap();
    assert!(adaptive(&img, &w).is_empty());
    // NaN or negative values of a function count as 0.
    let nan = FnDensity::new(|p: [f64; 2]| if p[0] < 0.5 { f64::NAN } else { -1.0 }, 1e5).unwrap();
    assert!(adaptive(&nan, &w).is_empty());
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    assert_eq!(ArtWindow::new([0, 0], [0, 4]), Err(ArtError::EmptyWindow));
    assert_eq!(ArtWindow::new([0, 0], [4, (1 << 24) + 1]), Err(ArtError::TooFineForF32));
    assert!(ArtWindow::new([0, 0], [4, 1 << 24]).is_ok());
    let mut buf = vec![0.0f32; 64];
    assert_eq!(ImageDensity::new(&[], 0, 0, 1.0, &mut buf).err(), Some(ArtError::BadImage));
    assert_eq!(ImageDensity::new(&[1.0; 4], 2, 2, 1.0, &mut buf[..3]).err(), Some(ArtError::BadImage));
    assert_eq!(ImageDensity::new(&[1.0, f32::NAN, 0.0, 0.0], 2, 2, 1.0, &mut buf).err(), Some(ArtError::BadDensity));
    assert_eq!(ImageDensity::new(&[1.0, -1.0, 0.0, 0.0], 2, 2, 1.0, &mut buf).err(), Some(ArtError::BadDensity));
    assert_eq!(
        ImageDensity::new(&[1.0, f32::INFINITY, 0.0, 0.0], 2, 2, 1.0, &mut buf).err(),
        Some(ArtError::BadDensity)
    );
    assert_eq!(ImageDensity::new(&[1.0; 4], 2, 2, f64::NAN, &mut buf).err(), Some(ArtError::BadDensity));
    assert_eq!(FnDensity::new(|_| 1.0, f64::INFINITY).err().map(|_| ()), Some(()));
    // A child order that is not a permutation.
    let t = bluegrid::tables::art_lloydfpo::ORDER;
    let mut order = t;
    order[5] ^= 0x10;
    let tables = ArtTables {
        column_ids: &bluegrid::tables::art_lloydfpo::COLUMN_IDS,
        torus_ids: &bluegrid::tables::art_lloydfpo::TORUS_IDS,
        kids: &bluegrid::tables::art_lloydfpo::KIDS,
        points: &bluegrid::tables::art_lloydfpo::POINTS,
        order: &order,
        visit: &bluegrid::tables::art_lloydfpo::VISIT,
    };
    assert_eq!(Art::new(tables).err(), Some(ArtError::NotPermutation));
    // A visit order that is not one.
    let mut visit = bluegrid::tables::art_lloydfpo::VISIT;
    visit[7] ^= 0x100;
    assert_eq!(Art::new(ArtTables { order: &t, visit: &visit, ..tables }).err(), Some(ArtError::NotPermutation));
    // No visit order: the child orders serve (the thesis' sampling).
    let thesis = Art::new(ArtTables { order: &t, visit: &[], ..tables }).unwrap();
    assert_eq!(thesis.visit_levels(), 0);
    let pair = thesis.pair(9, 4);
    for i in 16..256u32 {
        let (m, j) = (i % 16, i / 16);
        let c = thesis.ranked(pair, m);
        assert_eq!(thesis.visited(j, pair, m), c);
        let p = thesis.progressive_fixed([9, 4], i);
        assert_eq!([p[0] >> 30, p[1] >> 30], [c % 4, c / 4], "sample {i}");
    }
    let mut out = [[0.0f32; 2]; 300];
    thesis.fill_progressive([9, 4], &mut out);
    assert!(out.iter().enumerate().all(|(i, p)| *p == thesis.progressive([9, 4], i as u32)));
    let tables = ArtTables { order: &t, kids: &[0; 3], ..tables };
    assert_eq!(Art::new(tables).err(), Some(ArtError::WrongLength));
    assert_eq!(Art::new(ArtTables { visit: &t[1..], ..tables }).err(), Some(ArtError::WrongLength));
}

/// Image sizes whose products overflow, and corners given the wrong way
/// round: errors or the right answer, never an overflow (these panicked in
/// debug builds and wrapped in release).
#[test]
fn image_density_sizes_and_corners_at_the_limits() {
    assert_eq!(ImageDensity::buffer_len(usize::MAX, 2), None);
    assert_eq!(ImageDensity::buffer_len(1 << 40, 1 << 40), None);
    assert_eq!(ImageDensity::buffer_len(0, 7), None);
    assert_eq!(ImageDensity::buffer_len(1, 1), Some(1));
    assert_eq!(ImageDensity::buffer_len(3, 2), Some(6 + 2 + 1));
    let mut buf = vec![0.0f32; 64];
    assert_eq!(ImageDensity::new(&[], usize::MAX, 2, 1.0, &mut buf).err(), Some(ArtError::BadImage));
    assert_eq!(ImageDensity::new(&[], 2, usize::MAX, 1.0, &mut buf).err(), Some(ArtError::BadImage));
    let px: Vec<f32> = (0..16).map(|v| v as f32).collect();
    let d = ImageDensity::new(&px, 4, 4, 1.0, &mut buf).unwrap();
    // Row 0 is the top: texel 15 is the bottom-right corner, texel 3 the top right.
    for (lo, hi) in [([0.0, 0.0], [1.0, 1.0]), ([0.9, 0.9], [0.1, 0.1]), ([1.0, 0.0], [0.0, 1.0])] {
        assert_eq!(d.max_over(lo, hi), 15.0, "{lo:?} {hi:?}");
    }
    assert_eq!(d.max_over([0.8, 0.8], [0.9, 0.9]), 3.0);
    assert_eq!(d.max_over([0.9, 0.9], [0.8, 0.8]), 3.0);
    for p in [[-1e300, 2.0], [f64::NAN, 0.5], [1e300, -1e300]] {
        assert!(d.at(p).is_finite());
    }
}

/// The adaptive walk is bounded: a density whose bound asks for more than
/// MAX_TILE_SAMPLES per tile is refused before any work, and a bound given
/// per rectangle makes the work follow the output (one sample from a
/// density bounded by 10⁹ took 10 s with the global bound alone).
#[test]
fn adaptive_work_is_bounded() {
    let w = ArtWindow::new([0, 0], [1, 1]).unwrap();
    for max in [1e8, 1e9, 1e300] {
        let d = FnDensity::new(|_| 1.0, max).unwrap();
        assert_eq!(LLOYDFPO.adaptive(&w, &d, |_| ()), Err(ArtError::TooDense));
    }
    // At the limit the walk is allowed (and cut short by an empty function).
    let edge =
        FnDensity::with_bounds(|_| 0.0, |lo: [f64; 2], _| if lo == [0.0, 0.0] { MAX_TILE_SAMPLES as f64 } else { 0.0 });
    assert_eq!(LLOYDFPO.adaptive(&w, &edge, |_| ()), Ok(0));
    // Bounds that follow the function: 1 sample, a handful of cells visited.
    let visits = std::cell::Cell::new(0u64);
    let d = FnDensity::with_bounds(
        |_| 1.0,
        |_, _| {
            visits.set(visits.get() + 1);
            1.0
        },
    );
    let mut n = 0;
    assert_eq!(LLOYDFPO.adaptive(&w, &d, |_| n += 1), Ok(1));
    assert_eq!(n, 1);
    assert!(visits.get() <= 2, "{} bound queries for one sample", visits.get());
}

#[test]
fn the_periodic_variant_repeats_every_period_and_uses_every_id() {
    let p = LLOYDFPO.period();
    assert_eq!(p, 96);
    let ids: HashSet<usize> = (0..p).map(|x| LLOYDFPO.column_id_periodic(x)).collect();
    assert_eq!(ids.len(), 64);
    let w = ArtWindow::new([5, 7], [2 * p, 3]).unwrap();
    let mut pts = vec![[0.0f32; 2]; (2 * p * 3) as usize];
    LLOYDFPO.fill_uniform_periodic(&w, &mut pts);
    for k in 0..pts.len() {
        let (i, j) = (k as u32 % (2 * p), k as u32 / (2 * p));
        if i >= p {
            // Same in-tile offset one period to the right.
            let a = pts[(j * 2 * p + i - p) as usize];
            let (ua, ub) = (a[0] * (2 * p) as f32 - (i - p) as f32, pts[k][0] * (2 * p) as f32 - i as f32);
            assert!((ua - ub).abs() < 1e-3 && (a[1] - pts[k][1]).abs() < 1e-6, "tile {i}, {j}");
        }
    }
}

#[test]
fn uniform_windows_wrap_and_stay_inside() {
    let w = ArtWindow::new([u32::MAX - 10, u32::MAX - 3], [40, 30]).unwrap();
    let mut pts = vec![[0.0f32; 2]; 1200];
    assert_eq!(LLOYDFPO.fill_uniform(&w, &mut pts), 1200);
    for (k, p) in pts.iter().enumerate() {
        let (i, j) = ((k % 40) as f32, (k / 40) as f32);
        assert!(p[0] >= i / 40.0 && p[0] < (i + 1.0) / 40.0 && p[1] >= j / 30.0 && p[1] < (j + 1.0) / 30.0, "{k}");
    }
}

/// Uniform sampling maps a tile's point into the window as LDBN maps a
/// stratum's: on every side the f32 point lies within 2⁻²⁴ of the exact
/// (i + p/2³²)/side (the truncation, or the raise to the tile's edge), is
/// below 1, and keeps tile order along each axis; on power-of-two sides it
/// is the exact point truncated, bit for bit. (That it lies inside its
/// tile as a real number is tests/exact.rs's.)
#[test]
fn uniform_points_are_within_one_step_of_the_exact_point() {
    let mut raised = 0;
    for size in [[1u32, 1], [8, 8], [3, 61], [63, 65], [1920, 1080], [(1 << 24) - 1, 3], [1 << 24, 1 << 20]] {
        let w = ArtWindow::new([u32::MAX - 7, 1 << 31], size).unwrap();
        let mut last = -1.0f32;
        for k in 0..3000u32 {
            let (i, j) = (k.min(size[0] - 1), k.wrapping_mul(0x9e37_79b1) % size[1]);
            let p = LLOYDFPO.uniform_point(&w, i, j);
            let pair = LLOYDFPO.pair(w.origin()[0].wrapping_add(i), w.origin()[1].wrapping_add(j));
            let o = LLOYDFPO.point(pair);
            for (axis, (d, n)) in [(i, size[0]), (j, size[1])].into_iter().enumerate() {
                let exact = (d as f64 + o[axis] as f64 / 4_294_967_296.0) / n as f64;
                let v = p[axis];
                let truncated = (exact * 16_777_216.0).floor() / 16_777_216.0;
                assert!((0.0..1.0).contains(&v), "{size:?}: {v}");
                if n.is_power_of_two() {
                    assert_eq!(v as f64, truncated, "{size:?} axis {axis}, tile {d}");
                } else {
                    assert!(
                        (v as f64 - exact).abs() < 1.0 / 16_777_216.0,
                        "{size:?} axis {axis}, tile {d}: {v} vs {exact}"
                    );
                    raised += (v as f64 > truncated) as usize;
                }
            }
            if k < size[0] {
                assert!(p[0] >= last, "{size:?}: tile {i} before tile {}", i.saturating_sub(1));
                last = p[0];
            }
        }
    }
    // Tile points this close to an edge are rare; on these windows some are.
    println!("{raised} points raised to their tile's edge");
}
