//! AA Patterns runtime: exact indices and IDs at extreme coordinates, the
//! arithmetic skipping of unset points, density, non-periodicity, tiling
//! and bad input.
#![cfg(feature = "aa-pushpull")]

mod common;

use bluegrid::aa::{alpha_fixed, check_alpha, Aa, AaError, AaPoint, AaWindow, FRAC_BITS, PUSHPULL};
use proptest::prelude::*;

const M64: i128 = 1 << 64;

/// dX, dY of (x, y) by exact rational arithmetic: α/2 = a/2⁶⁴, so
/// (α x + y)/2 = (a·x + 2⁶³·y)/2⁶⁴, reduced modulo 1 in i128.
fn exact_indices(a: u64, x: i64, y: i64) -> [u64; 2] {
    let a = a as i128;
    let h = 1i128 << 63;
    // Each product is below 2¹²⁷ in magnitude; their sum may not be, so
    // reduce the terms before adding (a debug build checks for overflow).
    let term = |c: i128, v: i64| (c * v as i128).rem_euclid(M64);
    [(term(a, x) + term(h, y)).rem_euclid(M64) as u64, (term(a, y) + term(h, x)).rem_euclid(M64) as u64]
}

/// The ID of an index by definition: thresholds at or below it, counted.
fn exact_id(thresholds: &[u64], d: u64) -> u16 {
    thresholds.iter().filter(|&&t| t <= d).count() as u16
}

/// Every sample of a window by brute force over all grid points it could
/// come from, with exact arithmetic — the reference for `for_each`.
fn brute(aa: &Aa<'_>, thresholds: &[u64], w: &AaWindow) -> Vec<AaPoint> {
    let t = aa.set_range();
    let m = aa.margin();
    let (o, s) = (w.origin(), w.size());
    let one = 1i64 << FRAC_BITS;
    let mut out = Vec::new();
    for y in o[1] - m..o[1] + s[1] as i64 + m {
        for x in o[0] - m..o[0] + s[0] as i64 + m {
            let [dx, dy] = exact_indices(aa.alpha_half(), x, y);
            if dx >= t || dy >= t {
                continue;
            }
            let id = [exact_id(thresholds, dx), exact_id(thresholds, dy)];
            let off = aa.displacement(id);
            let rel = [(x - o[0]) * one + off[0] as i64, (y - o[1]) * one + off[1] as i64];
            if rel[0] >= 0 && rel[0] < (s[0] as i64) * one && rel[1] >= 0 && rel[1] < (s[1] as i64) * one {
                out.push(AaPoint { grid: [x, y], offset: off, id, rel });
            }
        }
    }
    out
}

fn collect(aa: &Aa<'_>, w: &AaWindow) -> Vec<AaPoint> {
    let mut v = Vec::new();
    aa.for_each(w, |p| v.push(p));
    v
}

fn thresholds() -> &'static [u64] {
    &bluegrid::tables::aa_pushpull::THRESHOLDS
}

#[test]
fn fast_path_equals_exact_arithmetic_at_extreme_origins() {
    let lim = i64::MAX - (1 << 26);
    let origins: [[i64; 2]; 9] = [
        [0, 0],
        [-37, -51],
        [1 << 31, -(1 << 31)],
        [(1 << 31) - 40, (1 << 31) - 40],
        [-(1 << 40), 1 << 44],
        [1 << 52, -(1 << 53)],
        [lim, lim],
        [-lim, 12345],
        [i64::MIN + (1 << 25), i64::MIN + (1 << 25)],
    ];
    for o in origins {
        let w = AaWindow::new(o, [96, 80]).unwrap();
        let got = collect(&PUSHPULL, &w);
        let want = brute(&PUSHPULL, thresholds(), &w);
        assert!(!want.is_empty());
        assert_eq!(got, want, "origin {o:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(64)))]
    #[test]
    fn ids_equal_exact_arithmetic_for_random_i64(x in any::<i64>(), y in any::<i64>()) {
        let [dx, dy] = exact_indices(PUSHPULL.alpha_half(), x, y);
        prop_assert_eq!(PUSHPULL.indices(x, y), [dx, dy]);
        let t = PUSHPULL.set_range();
        let want = (dx < t && dy < t).then(|| [exact_id(thresholds(), dx), exact_id(thresholds(), dy)]);
        prop_assert_eq!(PUSHPULL.id(x, y), want);
        // Every index ID (set or not) agrees with the definition.
        for d in [dx % t, dy % t] {
            prop_assert_eq!(PUSHPULL.id_of_index(d), exact_id(thresholds(), d));
        }
    }

    #[test]
    fn windows_at_random_origins_equal_brute_force(
        x in -(1i64 << 62)..(1i64 << 62), y in -(1i64 << 62)..(1i64 << 62), w in 1u64..64, h in 1u64..64
    ) {
        let win = AaWindow::new([x, y], [w, h]).unwrap();
        prop_assert_eq!(collect(&PUSHPULL, &win), brute(&PUSHPULL, thresholds(), &win));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(200)))]
    /// The three-return skipping (Slater's theorem) holds for every α the
    /// constructor accepts, including near 1.5 and 2 where a row's gaps run
    /// to hundreds of steps.
    #[test]
    fn skipping_is_exact_for_any_accepted_alpha(
        a in (3u64 << 62) + 1..u64::MAX, x in -(1i64 << 50)..(1i64 << 50), y in -(1i64 << 50)..(1i64 << 50)
    ) {
        if let Ok(plain) = Aa::vanilla(a) {
            let w = AaWindow::new([x, y], [300, 40]).unwrap();
            prop_assert_eq!(collect(&plain, &w), brute(&plain, &[], &w));
        }
    }
}

#[test]
fn skipping_is_exact_near_the_ends_of_the_range() {
    for alpha in
        [1.5 + 1e-4 * 2f64.sqrt(), 1.5 + 3e-3 * 3f64.sqrt(), 2.0 - 1e-4 * 5f64.sqrt(), 1.75 + 1e-3 * 2f64.sqrt()]
    {
        let plain = Aa::vanilla(alpha_fixed(alpha).unwrap()).unwrap();
        let w = AaWindow::new([-(1 << 33), 1 << 20], [3000, 60]).unwrap();
        let got = collect(&plain, &w);
        assert_eq!(got, brute(&plain, &[], &w), "α = {alpha}");
        assert!(!got.is_empty());
    }
}

/// Why the indices are integers: at 2⁴⁰ an f64 index keeps only 12
/// fractional bits, so the naive float formula gets IDs (intervals of about
/// 1/200) and memberships wrong, while at moderate coordinates it agrees.
#[test]
fn naive_f64_indices_drift_where_fixed_point_does_not() {
    let alpha = PUSHPULL.alpha();
    let t = (alpha - 1.0) / 2.0;
    let th: Vec<f64> = thresholds().iter().map(|&v| v as f64 / M64 as f64).collect();
    // Grid points scattered over [base, 2·base)², so their indices are
    // dense in [0, t) (a small window's indices keep clear of thresholds).
    let wrong_at = |base: i64| {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            s = s.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            base + ((s >> 33) as i64 % base.max(1))
        };
        let mut wrong = 0;
        for _ in 0..40_000 {
            let (x, y) = (next(), next());
            let frac = |v: f64| v - v.floor();
            let (dx, dy) = (frac((alpha * x as f64 + y as f64) / 2.0), frac((alpha * y as f64 + x as f64) / 2.0));
            let id = |d: f64| th.iter().filter(|&&v| v <= d).count() as u16;
            let naive = (dx < t && dy < t).then(|| [id(dx), id(dy)]);
            wrong += (naive != PUSHPULL.id(x, y)) as usize;
        }
        wrong
    };
    assert_eq!(wrong_at(1 << 10), 0);
    let far = wrong_at(1 << 40);
    assert!(far > 40, "f64 got {far} of 40000 IDs wrong at 2^40");
}

#[test]
fn density_is_t_squared_within_one_percent() {
    let t2 = PUSHPULL.density();
    for o in [[0i64, 0], [-(1 << 45), 1 << 33], [987_654_321, -123_456_789]] {
        let w = AaWindow::new(o, [1500, 1500]).unwrap();
        let n = PUSHPULL.count(&w) as f64;
        let rel = n / (1500.0 * 1500.0) / t2 - 1.0;
        assert!(rel.abs() < 0.01, "origin {o:?}: density off by {:.3}%", 100.0 * rel);
    }
}

/// The shift of the indices under a translation (u, v): δ(τ) = (a·u + 2⁶³·v,
/// a·v + 2⁶³·u), as signed fractions of 2⁶⁴.
fn index_shift(a: u64, u: i64, v: i64) -> [i64; 2] {
    [
        a.wrapping_mul(u as u64).wrapping_add((v as u64) << 63) as i64,
        a.wrapping_mul(v as u64).wrapping_add((u as u64) << 63) as i64,
    ]
}

/// Translations τ, |u|, |v| < `r`, that can map a window whose set points
/// have indices in [lo, hi] (per axis) onto itself. If δX ≥ t − hi the set
/// point of largest dX leaves the set range (t < ½, so a shift under ½
/// cannot wrap back in); if δX < −lo the one of smallest dX wraps out. So τ
/// must have −lo ≤ δ < t − hi on both axes. δX depends on u and the parity
/// of v, δY on v and the parity of u, so the search is linear in r.
fn candidates(a: u64, lo: [u64; 2], hi: [u64; 2], r: i64) -> Vec<(i64, i64)> {
    let t = a.wrapping_sub(1 << 63);
    let ok = |d: i64, k: usize| d >= -(lo[k] as i64) && d < (t - hi[k]) as i64;
    let mut out = Vec::new();
    for pv in 0..2i64 {
        let us: Vec<i64> = (-r + 1..r).filter(|&u| ok(index_shift(a, u, pv)[0], 0)).collect();
        let vs: [Vec<i64>; 2] = [0, 1]
            .map(|pu| (-r + 1..r).filter(|&v| v.rem_euclid(2) == pv && ok(index_shift(a, pu, v)[1], 1)).collect());
        for &u in &us {
            out.extend(vs[u.rem_euclid(2) as usize].iter().map(|&v| (u, v)));
        }
    }
    out.sort();
    out
}

/// Index range of the set points of a window, by brute force (any `a`).
fn index_range(a: u64, o: [i64; 2], side: i64) -> ([u64; 2], [u64; 2]) {
    let t = a.wrapping_sub(1 << 63);
    let (mut lo, mut hi) = ([u64::MAX; 2], [0u64; 2]);
    for y in o[1]..o[1] + side {
        for x in o[0]..o[0] + side {
            let d = index_shift(a, x, y).map(|v| v as u64);
            if d[0] < t && d[1] < t {
                for k in 0..2 {
                    lo[k] = lo[k].min(d[k]);
                    hi[k] = hi[k].max(d[k]);
                }
            }
        }
    }
    (lo, hi)
}

/// Whether the window's set bitmap reappears translated by τ; stops at the
/// first difference.
fn reappears(a: u64, o: [i64; 2], side: i64, tau: (i64, i64)) -> bool {
    let t = a.wrapping_sub(1 << 63);
    let set = |x: i64, y: i64| {
        let d = index_shift(a, x, y).map(|v| v as u64);
        d[0] < t && d[1] < t
    };
    (o[1]..o[1] + side).all(|y| (o[0]..o[0] + side).all(|x| set(x, y) == set(x + tau.0, y + tau.1)))
}

/// A window of side 2¹⁶ appears nowhere else within 2¹⁶ steps: the pattern
/// has no period that short. (Smaller windows do recur — the pattern is
/// quasi-periodic, a window of side L reappears about L steps away — so the
/// window has to be as large as the translations.) Quick runs check a
/// window of side 2¹³ against translations below 2¹² (at 2¹³ itself one
/// recurs, as the quasi-periodicity says).
#[test]
fn no_translation_shorter_than_2_16_maps_a_large_window_onto_itself() {
    let (bits, reach) = if common::quick() { (13, 12) } else { (16, 16) };
    let side = 1i64 << bits;
    let o = [1 << 31, -(1 << 29)];
    let plain = Aa::vanilla(PUSHPULL.alpha_half()).unwrap();
    let (mut lo, mut hi) = ([u64::MAX; 2], [0u64; 2]);
    plain.for_each(&AaWindow::new(o, [side as u64, side as u64]).unwrap(), |p| {
        let d = plain.indices(p.grid[0], p.grid[1]);
        for k in 0..2 {
            lo[k] = lo[k].min(d[k]);
            hi[k] = hi[k].max(d[k]);
        }
    });
    let c = candidates(plain.alpha_half(), lo, hi, 1 << reach);
    assert!(c.contains(&(0, 0)), "the identity must pass the filter");
    for tau in c.into_iter().filter(|&t| t != (0, 0)) {
        assert!(!reappears(plain.alpha_half(), o, side, tau), "the window reappears at {tau:?}");
    }
}

/// Controls for the search above: a small window of AA(α) does recur (so
/// the filter lets real repeats through), and the rational AA(183/112)
/// repeats every 224 steps.
#[test]
fn the_same_search_finds_recurrences_and_periods() {
    let o = [5000, 7000];
    let a = PUSHPULL.alpha_half();
    let (lo, hi) = index_range(a, o, 64);
    let found: Vec<_> = candidates(a, lo, hi, 1 << 10).into_iter().filter(|&t| reappears(a, o, 64, t)).collect();
    assert!(found.len() > 1, "a 64-wide window recurs within 1024 steps");
    // α/2 = 183/224 in 2⁻⁶⁴ units, rounded: within 224 units of exact over
    // 2¹⁶ steps, far inside the gaps.
    let r = ((183u128 << 64) / 224) as u64;
    let (lo, hi) = index_range(r, o, 256);
    let found: Vec<_> = candidates(r, lo, hi, 1 << 10).into_iter().filter(|&t| reappears(r, o, 256, t)).collect();
    assert!(found.contains(&(224, 0)) && found.contains(&(0, 224)), "{found:?}");
    assert_eq!(check_alpha(r), Err(AaError::NearlyRational { q: 112 }));
}

#[test]
fn adjacent_windows_tile_without_gaps_or_duplicates() {
    let o = [-(1 << 33), 77];
    let whole = collect(&PUSHPULL, &AaWindow::new(o, [200, 100]).unwrap());
    let left = collect(&PUSHPULL, &AaWindow::new(o, [120, 100]).unwrap());
    let right = collect(&PUSHPULL, &AaWindow::new([o[0] + 120, o[1]], [80, 100]).unwrap());
    assert_eq!(left.len() + right.len(), whole.len());
    let key = |p: &AaPoint| p.grid;
    let mut a: Vec<_> = whole.iter().map(key).collect();
    let mut b: Vec<_> = left.iter().chain(&right).map(key).collect();
    a.sort();
    b.sort();
    assert_eq!(a, b);
}

#[test]
fn unit_coordinates_stay_below_one_and_agree_between_f32_and_f64() {
    for side in [1u64, 7, 300, 1 << 20] {
        let w = AaWindow::new([i64::MAX - (1 << 26) - (1 << 20), -(1 << 50)], [side, side.min(300)]).unwrap();
        let n = PUSHPULL.count(&w).min(100_000);
        let mut f = vec![[0.0f32; 2]; n];
        let mut d = vec![[0.0f64; 2]; n];
        assert_eq!(PUSHPULL.fill_unit_f32(&w, &mut f), n);
        assert_eq!(PUSHPULL.fill_unit_f64(&w, &mut d), n);
        for (a, b) in f.iter().zip(&d) {
            for k in 0..2 {
                assert!((0.0..1.0).contains(&a[k]) && (0.0..1.0).contains(&b[k]));
                assert!((a[k] as f64 - b[k]).abs() < 1e-6);
            }
        }
    }
}

#[test]
fn every_shipped_profile_is_consistent() {
    let mut list: Vec<(&str, Aa<'static>)> = vec![("pushpull", PUSHPULL)];
    #[cfg(feature = "aa-fpo")]
    list.push(("fpo", bluegrid::aa::FPO));
    #[cfg(feature = "aa-step")]
    list.push(("step", bluegrid::aa::STEP));
    for (name, aa) in list {
        assert_eq!(aa.alpha_half(), PUSHPULL.alpha_half(), "{name}");
        assert_eq!(aa.ids_per_axis(), 63, "{name}: thesis §3.5.1 uses 63 IDs per axis");
        eprintln!("{name}: margin {}", aa.margin());
        // The displaced points stay apart: no two closer than a third of a step.
        let w = AaWindow::new([1 << 40, 1 << 40], [128, 128]).unwrap();
        let pts: Vec<[f64; 2]> = collect(&aa, &w).iter().map(|p| [p.rel[0] as f64, p.rel[1] as f64]).collect();
        let one = (1u64 << FRAC_BITS) as f64;
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[i + 1..] {
                let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() / one;
                assert!(d > 1.0 / 3.0, "{name}: two samples {d} steps apart");
            }
        }
    }
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    assert_eq!(alpha_fixed(1.5), Err(AaError::AlphaOutOfRange));
    assert_eq!(alpha_fixed(2.0), Err(AaError::AlphaOutOfRange));
    assert_eq!(alpha_fixed(f64::NAN), Err(AaError::AlphaOutOfRange));
    assert_eq!(alpha_fixed(f64::INFINITY), Err(AaError::AlphaOutOfRange));
    // Rational and nearly rational α: the pattern would repeat.
    assert_eq!(Aa::vanilla(alpha_fixed(1.75).unwrap()).err(), Some(AaError::NearlyRational { q: 4 }));
    assert_eq!(Aa::vanilla(alpha_fixed(1.6).unwrap()).err(), Some(AaError::NearlyRational { q: 5 }));
    assert_eq!(Aa::vanilla(0).err(), Some(AaError::AlphaOutOfRange));
    assert!(Aa::vanilla(alpha_fixed(3f64.sqrt()).unwrap()).is_ok());
    // Windows.
    assert_eq!(AaWindow::new([0, 0], [0, 5]), Err(AaError::BadWindow));
    assert_eq!(AaWindow::new([0, 0], [5, (1 << 40) + 1]), Err(AaError::BadWindow));
    assert_eq!(AaWindow::new([i64::MAX - (1 << 25), 0], [10, 10]), Err(AaError::BadWindow));
    assert_eq!(AaWindow::new([0, i64::MIN + (1 << 25) - 1], [10, 10]), Err(AaError::BadWindow));
    assert!(AaWindow::new([0, i64::MIN + (1 << 25)], [10, 10]).is_ok());
    assert_eq!(AaWindow::for_count([0, 0], 100, f64::NAN), Err(AaError::BadWindow));
    assert_eq!(AaWindow::for_count([0, 0], 100, 0.0), Err(AaError::BadWindow));
    assert_eq!(AaWindow::for_count([0, 0], u64::MAX, 1e-9), Err(AaError::BadWindow));
    assert_eq!(AaWindow::for_count([0, 0], 4096, PUSHPULL.density()).map(|w| w.size()), Ok([202, 202]));
    // Tables that break the invariants.
    let th = bluegrid::tables::aa_pushpull::THRESHOLDS;
    let mut tables = bluegrid::aa::AaTables {
        thresholds: &th,
        bucket_bits: bluegrid::tables::aa_pushpull::BUCKET_BITS as u32,
        bucket_base: &bluegrid::tables::aa_pushpull::BUCKET_BASE,
        bucket_thr: &bluegrid::tables::aa_pushpull::BUCKET_THR,
        displacements: &bluegrid::tables::aa_pushpull::DISPLACEMENTS,
    };
    assert!(Aa::new(PUSHPULL.alpha_half(), tables).is_ok());
    let mut swapped = th;
    swapped.swap(3, 4);
    tables.thresholds = &swapped;
    assert_eq!(Aa::new(PUSHPULL.alpha_half(), tables).err(), Some(AaError::BadThresholds));
    tables.thresholds = &th;
    tables.bucket_bits += 1;
    assert_eq!(Aa::new(PUSHPULL.alpha_half(), tables).err(), Some(AaError::BadBuckets));
    tables.bucket_bits -= 1;
    tables.displacements = &[0; 10];
    assert_eq!(Aa::new(PUSHPULL.alpha_half(), tables).err(), Some(AaError::BadDisplacements));
    // Messages say what is wrong.
    assert!(AaError::NearlyRational { q: 5 }.to_string().contains("every 10 grid steps"));
}

#[test]
fn vanilla_pattern_has_the_same_set_points_undisplaced() {
    let v = Aa::vanilla(PUSHPULL.alpha_half()).unwrap();
    assert_eq!(v.ids_per_axis(), 1);
    let w = AaWindow::new([-(1 << 35), 3], [100, 100]).unwrap();
    let pts = collect(&v, &w);
    assert!(pts.iter().all(|p| p.offset == [0, 0] && PUSHPULL.is_set(p.grid[0], p.grid[1])));
    let mut set = 0;
    for y in 3..103 {
        for x in -(1i64 << 35)..-(1i64 << 35) + 100 {
            set += PUSHPULL.is_set(x, y) as usize;
        }
    }
    assert_eq!(pts.len(), set);
}
