//! Push-pull and the optimisation toolbox against thesis ch. 6 and §4.4.2,
//! §5.4: Table 6.1 targets, monotone Lloyd, confinement, groups, determinism.

use table_gen::analysis::eval::evaluate;
use table_gen::analysis::pointset::{Domain, Point};
use table_gen::analysis::strat::{is_latin, is_stratified};
use table_gen::optimise::{init, OptimiseError, Optimiser, PushPull};

const TOL: f64 = 1e-6;

fn push_pull(n: usize, rf: f64, rc: f64, seed: u64) -> (Vec<Point>, table_gen::optimise::Outcome) {
    let mut o = Optimiser::new(&init::jitter(n, seed)).unwrap();
    let out = o.push_pull(&PushPull { rf, rc, ..Default::default() }, seed, |_| {}).unwrap();
    (o.positions().to_vec(), out)
}

#[test]
fn push_pull_1_meets_its_targets() {
    // Table 6.1, Push-pull-1: rf 0.80, rc 0.63 -> dmin 0.800, rc 0.630, BOO 0.487.
    let (pts, out) = push_pull(1024, 0.80, 0.63, 1);
    assert!(out.converged, "{}", out.summary());
    let e = evaluate(&pts, Domain::UNIT_TORUS, 200);
    let s = e.spatial.unwrap();
    assert!(s.dmin >= 0.80 - TOL && s.rc <= 0.64, "dmin {} rc {}", s.dmin, s.rc);
    assert!(s.boo < 0.55, "no hexagonal regularity: BOO {}", s.boo);
    assert!(e.nu_eff > 0.75, "blue-noise band: nu_eff {}", e.nu_eff);
}

#[test]
fn push_pull_2_meets_its_targets() {
    // Table 6.1, Push-pull-2: rf 0.90, rc 0.65.
    let (pts, out) = push_pull(1024, 0.90, 0.65, 2);
    assert!(out.converged, "{}", out.summary());
    let s = evaluate(&pts, Domain::UNIT_TORUS, 200).spatial.unwrap();
    assert!(s.dmin >= 0.90 - TOL && s.rc <= 0.66, "dmin {} rc {}", s.dmin, s.rc);
    // Capacity constraint (default ∆max 0.0386): cells close to the mean area.
    assert!(s.capacity_max_dev < 0.2, "capacity spread {}", s.capacity_max_dev);
}

#[test]
fn same_seed_same_bits() {
    let (a, _) = push_pull(400, 0.85, 0.67, 5);
    let (b, _) = push_pull(400, 0.85, 0.67, 5);
    let bits = |p: &[Point]| p.iter().flat_map(|q| [q[0].to_bits(), q[1].to_bits()]).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    let (c, _) = push_pull(400, 0.85, 0.67, 6);
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn lloyd_lowers_cvt_energy_every_iteration() {
    let mut o = Optimiser::new(&init::random(500, 3)).unwrap();
    let mut e = o.cvt_energy();
    for it in 0..15 {
        o.lloyd_iteration();
        let next = o.cvt_energy();
        assert!(next <= e * (1.0 + 1e-12), "iteration {it}: {e} -> {next}");
        e = next;
    }
    // The optimum for n points is near the hexagonal 5/(18√3)/n ≈ 0.1604/n.
    assert!(e * 500.0 < 0.17, "energy per point·n {}", e * 500.0);
}

#[test]
fn confined_points_never_leave_their_strata() {
    let t = 16;
    let cells = init::strata(t);
    let mut o = Optimiser::new(&init::jitter(t * t, 4)).unwrap().with_cells(cells.clone()).unwrap();
    let check = |o: &Optimiser| {
        for (p, c) in o.positions().iter().zip(&cells) {
            assert!(p[0] >= c[0][0] && p[0] < c[1][0] && p[1] >= c[0][1] && p[1] < c[1][1]);
        }
    };
    for it in 0..5 {
        o.lloyd_fpo_iteration(it);
        check(&o);
    }
    o.latinize(t).unwrap();
    check(&o);
    assert!(is_stratified(o.positions(), t as u64) && is_latin(o.positions()));
    o.push_pull(&PushPull { rf: 0.8, rc: 0.75, capacity: None, max_iters: 30 }, 0, |_| {}).unwrap();
    check(&o);
}

#[test]
fn grouped_points_move_identically() {
    // Two copies of a set, one shifted by (0.5, 0): group i holds i and i+n.
    let n = 64;
    let base = init::jitter(n, 8).iter().map(|p| [p[0] * 0.5, p[1]]).collect::<Vec<_>>();
    let mut pts = base.clone();
    pts.extend(base.iter().map(|p| [p[0] + 0.5, p[1]]));
    let groups: Vec<u32> = (0..2 * n as u32).map(|i| i % n as u32).collect();
    let mut o = Optimiser::new(&pts).unwrap().with_groups(&groups).unwrap();
    let same = |o: &Optimiser| {
        let p = o.positions();
        for i in 0..n {
            let d = Domain::UNIT_TORUS.delta(p[i], p[i + n]);
            assert!((d[0].abs() - 0.5).abs() < 1e-9 && d[1].abs() < 1e-9, "group {i}: {d:?}");
        }
    };
    for _ in 0..5 {
        o.lloyd_iteration();
        same(&o);
    }
    for k in 0..3 {
        o.lloyd_fpo_iteration(k);
        same(&o);
    }
    o.push_pull(&PushPull { rf: 0.8, rc: 0.7, capacity: Some(0.05), max_iters: 20 }, 1, |_| {}).unwrap();
    same(&o);
    assert!(o.radii().0 > 0.5, "the pair still relaxes: dmin {}", o.radii().0);
}

#[test]
fn impossible_targets_stop_with_the_best_state() {
    let mut o = Optimiser::new(&init::jitter(256, 1)).unwrap();
    let out = o.push_pull(&PushPull { rf: 0.97, rc: 0.58, capacity: Some(0.0386), max_iters: 40 }, 1, |_| {}).unwrap();
    assert!(!out.converged && out.iterations == 40);
    assert!(out.summary().contains("did not converge within 40 iterations"), "{}", out.summary());
    // What is kept is measured on the state returned.
    let (d, c) = o.radii();
    assert_eq!((d, c), (out.dmin, out.rc));
}

#[test]
fn bad_parameters_and_points_are_errors() {
    let pts = init::jitter(64, 1);
    for (rf, rc) in [(0.0, 0.6), (-1.0, 0.6), (f64::NAN, 0.6), (0.8, 0.0), (0.8, f64::INFINITY)] {
        let mut o = Optimiser::new(&pts).unwrap();
        let e = o.push_pull(&PushPull { rf, rc, ..Default::default() }, 0, |_| {}).unwrap_err();
        assert!(matches!(e, OptimiseError::Parameter(_)), "{rf} {rc}: {e}");
    }
    assert!(Optimiser::new(&pts[..2]).is_err());
    let mut dup = pts.clone();
    dup[3] = dup[2];
    assert!(Optimiser::new(&dup).err().unwrap().to_string().contains("coincide"));
    let mut nan = pts.clone();
    nan[0][1] = f64::NAN;
    assert!(Optimiser::new(&nan).is_err());
    let mut out = pts;
    out[0][0] = 1.0;
    assert!(Optimiser::new(&out).err().unwrap().to_string().contains("outside"));
}

#[test]
fn staged_runs_keep_the_best_stage() {
    let mut o = Optimiser::new(&init::jitter(256, 2)).unwrap();
    let p = PushPull { rf: 0.95, rc: 0.60, capacity: Some(0.0386), max_iters: 25 };
    let out = o.push_pull_staged(&p, 3, 2, |_, _| {}).unwrap();
    assert!(!out.converged && (1..=3).contains(&out.stage), "{}", out.summary());
    // The state left in the optimiser is the one the outcome describes.
    assert_eq!(o.radii(), (out.dmin, out.rc));
    assert!(out.summary().contains(&format!("stage {}", out.stage)));
    // Easy targets converge in the last stage.
    let mut o = Optimiser::new(&init::jitter(256, 2)).unwrap();
    let out = o.push_pull_staged(&PushPull { rf: 0.8, rc: 0.7, ..Default::default() }, 2, 2, |_, _| {}).unwrap();
    assert!(out.converged && out.stage == 2, "{}", out.summary());
}
