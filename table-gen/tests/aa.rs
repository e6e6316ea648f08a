//! AA Patterns offline: Algorithm 3.1 as the thesis reports it, the shared
//! structure of AA(183/112), the quality the runtime keeps, determinism and
//! bad input.

use bluegrid::aa::{Aa, AaWindow};
use table_gen::analysis::eval::Quality;
use table_gen::optimise::spectral::{band_gradient, band_power, minimise_band, Band};
use table_gen::samplers::aa::{self, Limit, Loaded, Options, Profile};
use table_gen::table::format;

fn alpha() -> u64 {
    aa::default_alpha_half()
}

#[test]
fn default_alpha_is_five_minus_root_three_over_two_exactly() {
    // a = ⌊(5 − √3)/4 · 2⁶⁴⌋ ⇔ s = 5·2⁶² − a = ⌈√3·2⁶²⌉: (s − 1)² < 3·2¹²⁴ < s².
    let s = (5u128 << 62) - alpha() as u128;
    assert!((s - 1) * (s - 1) < 3 << 124 && 3 << 124 < s * s);
    let f = alpha() as f64 / 2f64.powi(64);
    assert!((f - (5.0 - 3f64.sqrt()) / 4.0).abs() < 1e-15);
}

#[test]
fn algorithm_3_1_reproduces_the_thesis_set_up() {
    // §3.5.1: a window of 99 steps (49 each side) gives 63 IDs per axis, and
    // AA(183/112) stands in for AA((5 − √3)/2) with 5041 = 71² points (§3.6.1).
    let s = aa::structure(alpha(), Limit::HalfWidth(49)).unwrap();
    assert_eq!(s.ids(), 63);
    assert_eq!(aa::structure(alpha(), Limit::Ids(63)).unwrap(), s);
    assert!(aa::convergents(alpha()).contains(&(183, 112)));
    let p = aa::periodic(&s, 4, 4096).unwrap();
    assert_eq!((p.p, p.q, p.grid.len()), (183, 112, 71 * 71));
    // Earlier convergents order the thresholds differently.
    assert!(aa::shares_structure(alpha(), 183, 112, 53));
    assert!(!aa::shares_structure(alpha(), 49, 30, 53));
    // Most IDs have a single context (§3.4.2).
    let multi = s.multi_context_ids(4);
    assert!(multi > 0 && multi < s.ids() / 4, "{multi}");
}

/// The layout of set points along the row within ±h, by `set`.
fn row_layout(set: impl Fn(i64) -> bool, h: i64) -> Vec<bool> {
    (-h..=h).map(set).collect()
}

#[test]
fn points_sharing_an_id_share_their_neighbourhood_in_both_patterns() {
    // §3.4.1: every interval between thresholds is one layout of the
    // dX-bitmap's row (dX < t) around a set point, so the ID fixes the
    // layout — in AA(α) and in the periodic AA(p/q) alike.
    let s = aa::structure(alpha(), Limit::HalfWidth(49)).unwrap();
    let plain = Aa::vanilla(alpha()).unwrap();
    let mut layouts: Vec<Option<Vec<bool>>> = vec![None; s.ids()];
    let w = AaWindow::new([1 << 36, -(1 << 20)], [300, 300]).unwrap();
    plain.for_each(&w, |p| {
        let [x, y] = p.grid;
        let id = s.id_of(plain.indices(x, y)[0]);
        let l = row_layout(|o| plain.indices(x + o, y)[0] < plain.set_range(), 49);
        match &layouts[id] {
            Some(prev) => assert_eq!(prev, &l, "ID {id}"),
            None => layouts[id] = Some(l),
        }
    });
    assert!(layouts.iter().all(|l| l.is_some()), "every ID occurs in a 300² window");
    let distinct: std::collections::HashSet<_> = layouts.iter().flatten().collect();
    assert_eq!(distinct.len(), s.ids(), "one layout per ID");
    let per = aa::periodic(&s, 4, 4096).unwrap();
    let m = per.period() as i64;
    let (p, q) = (per.p as i64, per.q as i64);
    let set_q = |x: i64, y: i64| (p * x + q * y).rem_euclid(m) < p - q;
    for (g, id) in per.grid.iter().zip(&per.ids) {
        let (x, y) = (g[0] as i64, g[1] as i64);
        let l = row_layout(|o| set_q(x + o, y), 49);
        assert_eq!(layouts[id[0] as usize].as_ref(), Some(&l), "periodic point {g:?}");
    }
}

fn loaded(profile: &str) -> Loaded {
    Loaded::from_profile(profile).unwrap()
}

fn reference(profile: &str) -> (f64, f64) {
    let t = table_gen::table::shipped_table(&format!("aa-{profile}")).unwrap();
    (t.param("reference_dmin_e4").unwrap() as f64 / 1e4, t.param("reference_nu_eff_e4").unwrap() as f64 / 1e4)
}

/// Thesis Fig. 3.15: the runtime output keeps the quality of the optimised
/// periodic set it was learnt from (dmin in the plane, ν_eff in √n units).
fn keeps_quality(profile: &str, ns: &[usize]) {
    let l = loaded(profile);
    let a = l.pattern().unwrap();
    let (dmin, nu) = reference(profile);
    for &n in ns {
        let pts = aa::window_points(&a, n, [-(1 << 40), 1 << 31]).unwrap();
        let q = Quality::of(&pts, false).unwrap();
        eprintln!("{profile} n {}: dmin {:.4} (ref {dmin:.4}), nu_eff {:.4} (ref {nu:.4})", q.n, q.dmin, q.nu_eff);
        assert!((q.dmin / dmin - 1.0).abs() < 0.05, "{profile} n {n}: dmin {} vs {dmin}", q.dmin);
        assert!((q.nu_eff / nu - 1.0).abs() < 0.05, "{profile} n {n}: nu_eff {} vs {nu}", q.nu_eff);
    }
}

#[test]
fn pushpull_keeps_its_quality_at_4096_and_65536() {
    keeps_quality("pushpull", &[4096, 65536]);
}

#[test]
fn fpo_and_step_keep_their_quality_at_4096_and_65536() {
    keeps_quality("fpo", &[4096, 65536]);
    keeps_quality("step", &[4096, 65536]);
}

#[test]
fn same_seed_same_table_bit_for_bit() {
    // Regenerates the shipped 17-ID table (a few seconds) and compares bytes.
    let opts = Options { profile: Profile::Fpo, ids: 16, ..Options::default() };
    let made = aa::make(&opts, |_| {}).unwrap();
    let q = Quality::of(&made.points, true).unwrap();
    let bytes = aa::encode(&made, &opts, &q).unwrap();
    let shipped = std::fs::read(format!("{}/../tables/aa-fpo16.bin", env!("CARGO_MANIFEST_DIR"))).unwrap();
    assert!(bytes == shipped, "table-gen aa --profile fpo --ids 16 no longer reproduces tables/aa-fpo16.bin");
}

#[test]
fn spectral_gradient_matches_finite_differences_and_descends() {
    let pts0 = table_gen::analysis::peers::white(200, 3);
    let (e, g) = band_gradient(&pts0, 0.7);
    let h = 1e-6;
    for i in [0, 17, 199] {
        for k in 0..2 {
            let (mut plus, mut minus) = (pts0.clone(), pts0.clone());
            plus[i][k] += h;
            minus[i][k] -= h;
            let fd = (band_gradient(&plus, 0.7).0 - band_gradient(&minus, 0.7).0) / (2.0 * h);
            assert!((fd - g[i][k]).abs() < 1e-5 * (1.0 + e), "point {i} axis {k}: {fd} vs {}", g[i][k]);
        }
    }
    let groups: Vec<u32> = (0..200).collect();
    let band = Band { cutoff: 0.7, iters: 60, step: 0.05 };
    let before = band_power(&pts0, band.cutoff);
    let mut pts = pts0.clone();
    let after = minimise_band(&mut pts, &groups, &band, |_, _| {}).unwrap();
    assert!(after < 0.2 * before, "band power {before} -> {after}");
    // Groups move together: pair up points and check equal moves.
    let mut pts = pts0.clone();
    let pairs: Vec<u32> = (0..200).map(|i| i / 2).collect();
    minimise_band(&mut pts, &pairs, &Band { iters: 10, ..band }, |_, _| {}).unwrap();
    for k in (0..200).step_by(2) {
        let d = |i: usize| table_gen::analysis::pointset::Domain::UNIT_TORUS.delta(pts0[i], pts[i]);
        let (a, b) = (d(k), d(k + 1));
        assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    }
}

#[test]
fn bad_input_is_an_error() {
    assert!(Profile::parse("pink").is_err());
    for ids in [0, 1, 5000] {
        let opts = Options { ids, ..Options::default() };
        assert!(aa::make(&opts, |_| {}).is_err(), "ids {ids}");
    }
    let opts = Options { limit: Limit::HalfWidth(5000), ..Options::default() };
    assert!(aa::make(&opts, |_| {}).is_err(), "a 10001-step window gives too many IDs");
    assert!(aa::structure(0, Limit::Ids(10)).is_err());
    assert!(minimise_band(&mut [[0.1, 0.2]], &[0], &Band::default(), |_, _| {}).is_err());
    // A table whose buckets do not match its thresholds fails the build check.
    let t = table_gen::table::shipped_table("aa-fpo16").unwrap();
    assert!(table_gen::table::checks::check(&t).is_ok());
    let mut arrays = t.arrays.clone();
    let b = arrays.iter_mut().find(|a| a.name == "bucket_base").unwrap();
    b.data[2] ^= 1;
    let bad =
        format::decode(&format::encode(t.header.sampler, &t.header.profile, t.header.params.clone(), arrays).unwrap())
            .unwrap();
    let e = table_gen::table::checks::check(&bad).unwrap_err();
    assert!(e.contains("bucket"), "{e}");
    let mut arrays = t.arrays.clone();
    let th = arrays.iter_mut().find(|a| a.name == "thresholds").unwrap();
    th.data.swap(0, 8);
    let bad =
        format::decode(&format::encode(t.header.sampler, &t.header.profile, t.header.params.clone(), arrays).unwrap())
            .unwrap();
    assert!(table_gen::table::checks::check(&bad).unwrap_err().contains("thresholds"));
}
