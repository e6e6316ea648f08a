#![cfg(all(
    feature = "ldbn-pushpull",
    feature = "ldbn-lloydfpo",
    feature = "ldbn-balanced",
    feature = "ldbn-balanced64",
    feature = "ldbn-step"
))]
//! LDBN runtime against thesis ch. 4: stratification and Latin property in
//! integer arithmetic, extreme coordinates, f32 edges, parity of the three
//! access paths, golden bits of the shipped tables, and bad input.

mod common;

use bluegrid::grid::GridError;
use bluegrid::ldbn::{
    Entries, Ldbn, LdbnError, LdbnHashed, Rect, Window, BALANCED, BALANCED64, LLOYDFPO, PUSHPULL, PVDC, STEP,
};
use bluegrid::parts::{to_f32, to_f64};

/// All points of a window in unit fixed point.
fn fixed(l: &Ldbn<'_>, w: &Window) -> Vec<[u32; 2]> {
    let k = w.size()[0];
    (0..k * k).map(|q| l.point_fixed(w, q % k, q / k)).collect()
}

/// Stratum i of the n×n grid holds x with floor(x·n/2³²) = i — exact in u64.
fn cell(u: u32, n: u64) -> u64 {
    (u as u64 * n) >> 32
}

fn assert_stratified(pts: &[[u32; 2]], n: u32) {
    let n = n as u64;
    for (q, p) in pts.iter().enumerate() {
        let (i, j) = (q as u64 % n, q as u64 / n);
        assert_eq!((cell(p[0], n), cell(p[1], n)), (i, j), "point {q} leaves its stratum");
    }
}

fn assert_latin(pts: &[[u32; 2]]) {
    let n = pts.len() as u64;
    for axis in 0..2 {
        let mut seen = vec![false; pts.len()];
        for p in pts {
            let c = cell(p[axis], n) as usize;
            assert!(!seen[c], "two points share a column/row of the n×n grid");
            seen[c] = true;
        }
    }
}

#[test]
fn shipped_tables_are_valid() {
    for (l, t, m) in
        [(BALANCED, 128, 16), (BALANCED64, 64, 16), (PUSHPULL, 128, 8), (LLOYDFPO, 128, 16), (STEP, 128, 16)]
    {
        assert_eq!(l.validate(), Ok(()));
        assert_eq!((l.table_size(), l.chunk(), l.table_bytes()), (t, m, (t * t) as usize));
    }
    for id in ["ldbn-balanced", "ldbn-balanced64", "ldbn-lloydfpo", "ldbn-pushpull", "ldbn-step"] {
        assert!(bluegrid::tables::COMPILED_TABLES.contains(&id));
    }
}

/// Latin exactly where `is_latin` promises it: power-of-two sizes from m
/// up, at origins aligned to m (not only to the size), including the last
/// block before the 2³² wrap and seeded random ones; below m the promise is
/// withdrawn, and the cut permutations do break it.
#[test]
fn windows_are_latin_exactly_where_is_latin_says() {
    for l in [BALANCED, BALANCED64, PUSHPULL, LLOYDFPO, STEP] {
        let m = l.chunk();
        for n in [1u32, 2, 4, 8, 16, 32, 64, 128, 256] {
            let mut origins = vec![[0, 0], [m, 3 * m], [7 * n, 0], [0u32.wrapping_sub(n), 0u32.wrapping_sub(n)]];
            for seed in 0..24 {
                origins.push(Window::random_aligned(seed, [n, n]).unwrap().origin());
                let r = Window::random(seed, [n, n]).unwrap().origin();
                origins.push([r[0] & !(m - 1), r[1] & !(m - 1)]);
            }
            let mut latin = 0;
            for origin in origins {
                let w = Window::square(origin, n).unwrap();
                let pts = fixed(&l, &w);
                assert_stratified(&pts, n);
                if l.is_latin(&w) {
                    assert_latin(&pts);
                    latin += 1;
                }
                assert!(!l.is_latin(&w.with_shift(1)));
            }
            assert_eq!(latin > 0, n >= m, "n = {n}, m = {m}");
        }
    }
    // The counterexample that disproved the old, unconditional promise.
    let w = Window::square([0, 0], 2).unwrap();
    assert!(!PUSHPULL.is_latin(&w));
    let x_cells: Vec<u64> = fixed(&PUSHPULL, &w).iter().map(|p| cell(p[0], 4)).collect();
    assert_eq!(x_cells, [1, 3, 0, 3]);
}

#[test]
fn any_window_is_stratified() {
    // Unaligned origins, sizes that are not powers of two, and windows that
    // straddle the u32 wrap of the stratum index.
    let random = Window::random(9, [64, 64]).unwrap().origin();
    for (origin, n) in [
        ([12_345u32, 777_777u32], 48u32),
        ([3, 5], 100),
        ([u32::MAX - 10, u32::MAX - 3], 37),
        ([u32::MAX, 0], 64),
        (random, 64),
    ] {
        assert_stratified(&fixed(&PUSHPULL, &Window::square(origin, n).unwrap()), n);
    }
}

#[test]
fn hashed_variant_keeps_the_proof_conditions() {
    for seed in [0u32, 1, 0xdead_beef] {
        for m in [1u32, 4, 16, 256] {
            let h = LdbnHashed::new(m, seed).unwrap();
            let w = Window::square([256 * 5, 256 * 9], 256).unwrap();
            let pts: Vec<[u32; 2]> = (0..256 * 256)
                .map(|q| {
                    let (i, j) = (q % 256, q / 256);
                    let p = h.point_f32(&w, i, j);
                    // f32 → fixed point is exact: 24 bits, truncated.
                    [(p[0] as f64 * 4_294_967_296.0) as u32, (p[1] as f64 * 4_294_967_296.0) as u32]
                })
                .collect();
            assert_stratified(&pts, 256);
            assert_latin(&pts);
        }
    }
}

#[test]
fn p_vdc_is_eq_4_5() {
    // m = 1: (X + φ(Y), Y + φ(X)).
    let w = Window::square([0, 0], 32).unwrap();
    for (x, y) in [(0u32, 0u32), (1, 0), (5, 17), (31, 31)] {
        let p = PVDC.point_f64(&w, x, y);
        assert_eq!(p[0], (x as f64 + to_f64(y.reverse_bits())) / 32.0);
        assert_eq!(p[1], (y as f64 + to_f64(x.reverse_bits())) / 32.0);
    }
}

#[test]
fn f32_never_reaches_one_and_stays_in_its_stratum_at_65536_per_axis() {
    let n = 65_536u32;
    for origin in [[0, 0], [u32::MAX - n + 1, u32::MAX - n + 1]] {
        let w = Window::square(origin, n).unwrap();
        for j in [0, 1, n / 2, n - 2, n - 1] {
            for i in 0..n {
                let p = PUSHPULL.point_f32(&w, i, j);
                assert!(p[0] < 1.0 && p[1] < 1.0);
                // ×2¹⁶ is exact in f32, so the stratum test is exact too.
                assert_eq!(((p[0] * 65_536.0) as u32, (p[1] * 65_536.0) as u32), (i, j));
            }
        }
    }
    // The extreme corner of the unit square.
    let last = Window::square([u32::MAX, u32::MAX], 1).unwrap();
    let p = PUSHPULL.point_f32(&last, 0, 0);
    assert!(p[0] < 1.0 && p[1] < 1.0);
}

#[test]
fn per_point_batched_and_iterator_agree_bit_for_bit() {
    for w in [Window::square([3, 9], 61).unwrap(), Window::random(42, [64, 64]).unwrap().with_shift(7)] {
        let n = w.len() as usize;
        let mut batched = vec![[0.0f32; 2]; n];
        assert_eq!(PUSHPULL.fill(&w, &mut batched), Ok(n));
        let iter: Vec<[f32; 2]> = PUSHPULL.points(&w).collect();
        let k = w.size()[0];
        let single: Vec<[f32; 2]> = (0..n as u32).map(|q| PUSHPULL.point_f32(&w, q % k, q / k)).collect();
        let bits = |v: &[[f32; 2]]| v.iter().flat_map(|p| [p[0].to_bits(), p[1].to_bits()]).collect::<Vec<_>>();
        assert_eq!(bits(&batched), bits(&single));
        assert_eq!(bits(&iter), bits(&single));
        // Shifted or power-of-two: the truncated exact point.
        if w.size()[0].is_power_of_two() {
            let fx: Vec<[f32; 2]> = (0..n as u32)
                .map(|q| PUSHPULL.point_fixed(&w, q % k, q / k))
                .map(|p| [to_f32(p[0]), to_f32(p[1])])
                .collect();
            assert_eq!(bits(&fx), bits(&single));
        }
    }
    // A short buffer gets a prefix, a long one the whole window.
    let w = Window::square([0, 0], 8).unwrap();
    let mut short = [[0.0f32; 2]; 10];
    assert_eq!(PUSHPULL.fill(&w, &mut short), Ok(10));
    let mut long = vec![[0.0f32; 2]; 100];
    assert_eq!(PUSHPULL.fill(&w, &mut long), Ok(64));
}

/// A seeded 64-bit LCG's top 32 bits: origins and offsets for the tests.
fn lcg(mut state: u64) -> impl FnMut() -> u32 {
    move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (state >> 32) as u32
    }
}

/// Sides that are not powers of two, on an unshifted window below 2²⁴
/// strata per side: the f32 is the exact point truncated to a multiple of
/// 2⁻²⁴, or the stratum's first multiple of 2⁻²⁴ where that truncation
/// fell below its edge, so within 2⁻²⁴ of the exact point, never 1.0, and
/// in stratum order along each axis. (That it lies inside its stratum as a
/// real number is tests/exact.rs's.)
#[test]
fn f32_map_of_other_sides_is_within_one_step_and_keeps_stratum_order() {
    let mut next = lcg(0x2545_f491_4f6c_dd1du64);
    let sides = [3u32, 61, 63, 1080, 1920, 65_535, (1 << 23) + 1, (1 << 24) - 1];
    for &n in &sides {
        for _ in 0..4 {
            let w = Window::new([next(), next()], [n, 5]).unwrap();
            for l in [BALANCED, STEP] {
                let mut last = [-1.0f32; 5];
                // Every column of small sides; both ends and a random run of large ones.
                let start = if n <= 2048 { 0 } else { next() % (n - 4096) };
                let cols = (0..n.min(2048)).map(|c| start + c).chain([0, 1, n - 2, n - 1]);
                for i in cols {
                    for j in 0..5 {
                        let p = l.point_f32(&w, i, j);
                        let f = l.point_fixed(&w, i, j)[0];
                        assert!((0.0..1.0).contains(&p[0]), "n {n}: {} at column {i}", p[0]);
                        // The 24-bit truncation, or one step above it at the edge.
                        let t = (f >> 8) as f64 / 16_777_216.0;
                        let edge = ((i as u64) << 24).div_ceil(n as u64) as f64 / 16_777_216.0;
                        assert_eq!(p[0] as f64, t.max(edge), "n {n}, column {i}");
                        // Along a run of columns (the run ends where the
                        // end columns are appended).
                        if last[j as usize] >= 0.0 && i > start && i < start + n.min(2048) {
                            assert!(p[0] >= last[j as usize], "n {n}: column {i} before column {}", i - 1);
                        }
                        last[j as usize] = p[0];
                    }
                }
            }
        }
    }
}

/// FNV-1a over the fixed-point coordinates of the first 64×64 window.
fn golden(l: &Ldbn<'_>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for p in fixed(l, &Window::square([0, 0], 64).unwrap()) {
        for b in p[0].to_le_bytes().into_iter().chain(p[1].to_le_bytes()) {
            h = (h ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    h
}

#[test]
fn golden_bits_of_the_shipped_tables() {
    // Recorded from tables/ldbn-*.bin as committed (table-gen ldbn, seed 1);
    // regenerating a table changes them on purpose.
    // P_vdC needs no table: its value pins the Eq. 4.9 arithmetic itself.
    assert_eq!(golden(&PVDC), 0x5d67_2332_9080_4525, "P_vdC");
    assert_eq!(golden(&PUSHPULL), 0x2d45_e097_f99e_1705, "pushpull");
    assert_eq!(golden(&LLOYDFPO), 0x4b4b_3da0_2e10_a885, "lloydfpo");
    assert_eq!(golden(&BALANCED), 0x6080_ed9d_3cca_e1e5, "balanced");
    assert_eq!(golden(&BALANCED64), 0xd736_1b25_2ce6_8f85, "balanced64");
    assert_eq!(golden(&STEP), 0x7b46_6738_d105_5765, "step");
}

#[test]
fn bad_input_is_an_error() {
    assert_eq!(Window::square([0, 0], 0), Err(GridError::EmptyWindow));
    assert_eq!(Window::random(1, [0, 0]), Err(GridError::EmptyWindow));
    // Each family's error converts from the grid's, so `?` keeps working.
    assert_eq!(LdbnError::from(GridError::EmptyWindow), LdbnError::EmptyWindow);
    for r in [(0.0, 0.0, 0.0, 1.0), (0.0, 0.0, -1.0, 1.0), (0.0, 0.0, 1.0, f32::NAN), (f32::INFINITY, 0.0, 1.0, 1.0)] {
        assert_eq!(Rect::new(r.0, r.1, r.2, r.3), Err(GridError::BadRect));
    }
    let table = [0u8; 64];
    assert_eq!(Ldbn::new(Entries::Nibbles(&table), 6, 2).err(), Some(LdbnError::NotPowerOfTwo));
    assert_eq!(Ldbn::new(Entries::Nibbles(&table), 8, 3).err(), Some(LdbnError::NotPowerOfTwo));
    assert_eq!(Ldbn::new(Entries::Nibbles(&table), 8, 16).err(), Some(LdbnError::ChunkTooLarge));
    assert_eq!(Ldbn::new(Entries::Nibbles(&table[..63]), 8, 2).err(), Some(LdbnError::WrongLength));
    // All-zero entries are not permutations for m = 2.
    assert_eq!(Ldbn::new(Entries::Nibbles(&table), 8, 2).unwrap().validate(), Err(LdbnError::NotPermutation));
    assert_eq!(LdbnHashed::new(3, 0), Err(LdbnError::NotPowerOfTwo));
}

/// Every point of `fill_rect` is inside the half-open rectangle, at most one
/// f32 step from the exact point and never beyond it, for the rectangles
/// that broke the old `x + u·w` in f32 (1007.0 in a [1000, 1007) rectangle,
/// inf, a collapsed axis, subnormal sides).
#[test]
fn rect_output_is_always_inside() {
    let mut b = vec![[0.0f32; 2]; 256 * 256];
    for (x, y, wd, ht) in [
        (-2.0f32, 10.0f32, 4.0f32, 0.5f32),
        (1000.0, 1000.0, 3.0, 7.0),
        (-1e30, 1e30, 1e30, 2e30),
        (0.0, 0.0, 1e-30, 1e-30),
        (-3.0e38, 0.0, 3.2e38, 1.0),
        (16_777_000.0, -1.0, 512.0, 2.0),
    ] {
        let r = Rect::new(x, y, wd, ht).unwrap();
        for (size, origin) in [(16u32, [0u32, 0u32]), (256, [u32::MAX - 100, 77]), (63, [5, u32::MAX])] {
            let w = Window::square(origin, size).unwrap();
            let n = match PUSHPULL.fill_rect(&w, &r, &mut b) {
                Ok(n) => n,
                Err(e) => {
                    assert_eq!(e, LdbnError::RectTooFine, "{r:?}");
                    continue;
                }
            };
            assert_eq!(n, (size * size) as usize);
            for (q, p) in b[..n].iter().enumerate() {
                let f = PUSHPULL.point_f64(&w, q as u32 % size, q as u32 / size);
                for (axis, (lo, ext)) in [(x, wd), (y, ht)].into_iter().enumerate() {
                    let exact = lo as f64 + f[axis] * ext as f64;
                    let v = p[axis] as f64;
                    assert!(v >= lo as f64 && v < lo as f64 + ext as f64, "{r:?}: {v} outside");
                    let step = (p[axis].abs() * f32::EPSILON).max(f32::from_bits(1)) as f64;
                    assert!(v <= exact + 1e-300 && exact - v <= 2.0 * step, "{r:?}: {v} vs exact {exact}");
                }
            }
        }
    }
    // Rectangles f32 cannot hold or resolve are refused, never collapsed.
    assert_eq!(Rect::new(f32::MAX, 0.0, f32::MAX, 1.0), Err(GridError::BadRect));
    let w = Window::square([0, 0], 16).unwrap();
    for r in [(16_777_216.0f32, 0.0f32, 1.0f32, 1.0f32), (0.0, 0.0, 1e-45, 1e-45), (0.0, 0.0, 1.0, 1e-44)] {
        let r = Rect::new(r.0, r.1, r.2, r.3).unwrap();
        assert_eq!(PUSHPULL.fill_rect(&w, &r, &mut b), Err(LdbnError::RectTooFine));
    }
}

/// "Taken modulo the window" holds for position and stratum alike: an index
/// past the window gives exactly the point of its residue (it used to take
/// the stratum's offsets from outside the window).
#[test]
fn indices_beyond_the_window_are_their_residues() {
    let h = LdbnHashed::new(16, 3).unwrap();
    for (origin, n) in [([5u32, 7u32], 64u32), ([u32::MAX - 2, 1], 37), ([0, u32::MAX], 1)] {
        let w = Window::square(origin, n).unwrap();
        for (i, j) in [(0u32, 0u32), (n - 1, n / 2), (n / 3, n - 1)] {
            for k in [1u32, 2, 1000] {
                let (bi, bj) = (i.wrapping_add(k.wrapping_mul(n)), j.wrapping_add(n));
                if bi % n != i {
                    continue; // the u32 index itself wrapped
                }
                assert_eq!(PUSHPULL.point_fixed(&w, bi, bj), PUSHPULL.point_fixed(&w, i, j));
                assert_eq!(h.point_f32(&w, bi, bj), h.point_f32(&w, i, j));
            }
        }
    }
}

/// The reciprocal mapping of non-power-of-two windows equals the exact
/// division ⌊(d·2³² + o)/n⌋ (stepped into the stratum), for sizes up to
/// 2³² − 1 and offsets at both ends.
#[test]
fn non_power_of_two_mapping_is_the_exact_division() {
    let exact = |d: u32, o: u32, n: u32| {
        let v = ((d as u64) << 32) | o as u64;
        let u = v / n as u64;
        (if u * (n as u64) < (d as u64) << 32 { u + 1 } else { u }) as u32
    };
    for n in [3u32, 5, 63, 100, 1000, 65_535, 1 << 20 | 1, u32::MAX / 3, u32::MAX - 1, u32::MAX] {
        let w = Window::square([0, 0], n).unwrap();
        for d in [0, 1, n / 2, n - 2, n - 1] {
            let o = PVDC.offsets(d, 0);
            assert_eq!(PVDC.point_fixed(&w, d, 0)[0], exact(d, o[0], n), "n = {n}, d = {d}");
        }
    }
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    for _ in 0..200_000 {
        rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let n = ((rng >> 32) as u32).max(3) | 1;
        let d = (rng as u32) % n;
        let w = Window::square([0, 0], n).unwrap();
        let o = PVDC.offsets(d, 0);
        assert_eq!(PVDC.point_fixed(&w, d, 0)[0], exact(d, o[0], n), "n = {n}, d = {d}");
    }
}

/// W×H windows of any size, at origins across the wrap: the batched fill
/// equals random access bit for bit, every point stays in its stratum on
/// both axes (integer check), and stratum coordinates keep pixel (i, j)
/// inside [i, i + 1) × [j, j + 1).
#[test]
fn rectangular_windows_of_any_size() {
    let h = LdbnHashed::new(16, 9).unwrap();
    for (origin, size) in [
        ([0u32, 0u32], [1920u32, 1080u32]),
        ([u32::MAX - 5, 17], [64, 48]),
        ([3, u32::MAX], [37, 64]),
        ([1 << 31, 5], [1, 5]),
        ([9, 9], [5, 1]),
        ([100, 200], [129, 127]),
        ([0, 0], [65_536, 3]),
    ] {
        let w = Window::new(origin, size).unwrap();
        let n = w.len() as usize;
        let mut buf = vec![[0.0f32; 2]; n];
        let mut strata = vec![[0.0f32; 2]; n];
        for l in [BALANCED, PUSHPULL] {
            assert_eq!(l.fill(&w, &mut buf), Ok(n));
            assert_eq!(l.fill_strata(&w, &mut strata), n);
            for (q, (p, s)) in buf.iter().zip(&strata).enumerate() {
                let (i, j) = ((q % size[0] as usize) as u32, (q / size[0] as usize) as u32);
                assert_eq!(*p, l.point_f32(&w, i, j), "{size:?} at ({i}, {j})");
                let f = l.point_fixed(&w, i, j);
                assert_eq!((cell(f[0], size[0] as u64), cell(f[1], size[1] as u64)), (i as u64, j as u64));
                assert!(s[0] >= i as f32 && s[0] < (i + 1) as f32 && s[1] >= j as f32 && s[1] < (j + 1) as f32);
            }
        }
        assert_eq!(h.fill(&w, &mut buf), Ok(n));
        for (q, p) in buf.iter().enumerate().step_by(97) {
            let (i, j) = ((q % size[0] as usize) as u32, (q / size[0] as usize) as u32);
            assert_eq!(*p, h.point_f32(&w, i, j));
        }
    }
}

/// The batched fill maps a side that is not a power of two in f64 on
/// 64-bit hosts (below 2²⁶ strata, unshifted) and by integer reciprocals
/// elsewhere; both must equal random access bit for bit, up to the largest
/// side each handles and across the switch between them.
#[test]
fn fill_equals_random_access_on_every_side_kind() {
    let mut next = lcg(0x9e37_79b9_7f4a_7c15u64);
    let sizes = [
        [3u32, 3u32],
        [63, 65],
        [1, (1 << 24) - 1],
        [(1 << 24) - 3, 1],
        [1, 1 << 24],
        [5, (1 << 24) - 5],
        [(1 << 20) + 7, 2],
        [17, 1 << 20],
        [1 << 12, 4095],
    ];
    let mut buf = vec![[0.0f32; 2]; 1 << 18];
    // Quick runs: two trials per side kind, one of them shifted.
    let trials = if common::quick() { [0, 2].as_slice() } else { [0, 1, 2, 3, 4, 5].as_slice() };
    for size in sizes {
        for &trial in trials {
            let origin = [next(), next()];
            let mut w = Window::new(origin, size).unwrap();
            if trial % 3 == 2 {
                w = w.with_shift(next() as u64);
            }
            for l in [BALANCED, PUSHPULL, LLOYDFPO, STEP] {
                let n = l.fill(&w, &mut buf).unwrap();
                assert_eq!(n as u64, w.len().min(buf.len() as u64));
                for (q, p) in buf[..n].iter().enumerate() {
                    let (i, j) = ((q as u64 % size[0] as u64) as u32, (q as u64 / size[0] as u64) as u32);
                    assert_eq!(*p, l.point_f32(&w, i, j), "{size:?} at {origin:?}, point ({i}, {j})");
                }
            }
        }
    }
}

/// Random access on an unshifted power-of-two window reads only the offset
/// bits its f32 keeps (fewer table bytes the larger the window): it must
/// still be the truncation of the exact point, for every side 2^k, on
/// square and oblong windows, at origins that wrap, for every table kind
/// (a side above 2²⁴, which f32 cannot resolve, is NaN).
#[test]
fn power_of_two_random_access_truncates_the_exact_point_at_every_side() {
    let mut next = lcg(0x5851_f42d_4c95_7f2d);
    for l in [BALANCED, BALANCED64, PUSHPULL, LLOYDFPO, STEP, PVDC] {
        for kx in 0..25u32 {
            for ky in [kx, (kx * 7 + 3) % 25] {
                let origin = [next().wrapping_sub(1 << kx), u32::MAX - (next() & 0xff)];
                let w = Window::new(origin, [1 << kx, 1 << ky]).unwrap();
                for _ in 0..64 {
                    let (i, j) = (next(), next());
                    let f = l.point_fixed(&w, i, j);
                    assert_eq!(l.point_f32(&w, i, j), [to_f32(f[0]), to_f32(f[1])], "2^{kx}×2^{ky} at ({i}, {j})");
                }
            }
        }
    }
}
