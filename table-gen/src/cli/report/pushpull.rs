//! The push-pull sections of the report: thesis Table 6.1 reproduced, and
//! the convergence time against n.

use super::*;

/// Table 6.1 of the thesis: (name, rf, rc, ∆max, dmin, davg, rc, β, ν_eff, Ω, BOO).
/// Push-pull-3 runs with ∆max = 0.1: the thesis notes it needs a larger one.
pub const THESIS_TABLE_6_1: [(&str, f64, f64, f64, [f64; 7]); 3] = [
    ("Push-pull-1", 0.80, 0.63, 0.0386, [0.800, 0.847, 0.630, 0.787, 0.86, 1.894, 0.487]),
    ("Push-pull-2", 0.90, 0.65, 0.0386, [0.900, 0.905, 0.650, 0.722, 0.90, 3.180, 0.499]),
    ("Push-pull-3", 0.92, 0.62, 0.1, [0.920, 0.922, 0.620, 0.674, 0.92, 3.718, 0.597]),
];

/// One optimised set beside its thesis row.
#[derive(Clone, Debug)]
pub struct PushPullRow {
    /// Thesis name.
    pub name: &'static str,
    /// Continuation stages used.
    pub stages: usize,
    /// Outcome of the run.
    pub outcome: crate::optimise::Outcome,
    /// Wall time in seconds.
    pub seconds: f64,
    /// Measured: dmin, davg, rc, β, ν_eff, Ω, BOO.
    pub measured: [f64; 7],
    /// The thesis values in the same order.
    pub thesis: [f64; 7],
}

/// Optimises the three Table 6.1 settings at n points. Push-pull-3 is out
/// of reach in one go; it runs by continuation in 5 stages with ∆max 0.1
/// and reports the best state reached over all stages.
///
/// The quick report gives Push-pull-3 a budget of 60 iterations per stage
/// (the full one 200); it reports the best state either way.
pub fn pushpull_table(n: usize, seed: u64, full: bool) -> Vec<PushPullRow> {
    use crate::optimise::{init, Optimiser, PushPull};
    THESIS_TABLE_6_1
        .iter()
        .map(|&(name, rf, rc, cap, thesis)| {
            let stages = if rf > 0.91 { 5 } else { 1 };
            let max_iters = match (stages > 1, full) {
                (false, _) => 1000,
                (true, true) => 200,
                (true, false) => 60,
            };
            let mut o = Optimiser::new(&init::jitter(n, seed)).expect("a jittered grid is a valid start");
            let t = Instant::now();
            let outcome = o
                .push_pull_staged(&PushPull { rf, rc, capacity: Some(cap), max_iters }, stages, seed, |_, _| {})
                .expect("valid parameters");
            let seconds = t.elapsed().as_secs_f64();
            let e = evaluate(o.positions(), Domain::UNIT_TORUS, default_fmax(n));
            let sp = e.spatial.expect("an optimised set triangulates");
            PushPullRow {
                name,
                stages,
                outcome,
                seconds,
                measured: [sp.dmin, sp.davg, sp.rc, sp.beta, e.nu_eff, e.omega, sp.boo],
                thesis,
            }
        })
        .collect()
}

/// Time to converge at the default targets, per n: (n, iterations, seconds).
pub fn pushpull_scaling(ns: &[usize], seed: u64) -> Vec<(usize, usize, f64)> {
    use crate::optimise::{init, Optimiser, PushPull};
    ns.iter()
        .map(|&n| {
            let mut o = Optimiser::new(&init::jitter(n, seed)).expect("a jittered grid is a valid start");
            let t = Instant::now();
            let out = o.push_pull(&PushPull::default(), seed, |_| {}).expect("valid parameters");
            (n, out.iterations, t.elapsed().as_secs_f64())
        })
        .collect()
}

/// Markdown for the push-pull sections.
pub fn pushpull_markdown(rows: &[PushPullRow], scaling: &[(usize, usize, f64)], n: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\n## Push-pull against thesis Table 6.1 ({n} points, jittered start)\n");
    let _ = writeln!(s, "Each cell: measured / thesis. ∆max = 0.0386 (0.1 for Push-pull-3, which the thesis says needs a larger ∆max).\n");
    let _ = writeln!(s, "| set | dmin | davg | rc | β | ν_eff | Ω | BOO | result | time |");
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|---|---:|");
    for r in rows {
        let cells: Vec<String> = r.measured.iter().zip(&r.thesis).map(|(m, t)| format!("{m:.3} / {t:.3}")).collect();
        let result = if r.outcome.converged {
            format!("converged, {} it.", r.outcome.iterations)
        } else {
            format!("not converged: best state at stage {} of {}", r.outcome.stage, r.stages)
        };
        let _ = writeln!(s, "| {} | {} | {} | {:.2} s |", r.name, cells.join(" | "), result, r.seconds);
    }
    let _ = writeln!(s, "\n## Push-pull convergence time (rf 0.85, rc 0.67, ∆max 0.0386, one core)\n");
    let _ = writeln!(s, "| n | iterations | seconds |");
    let _ = writeln!(s, "|---:|---:|---:|");
    for &(n, it, t) in scaling {
        let _ = writeln!(s, "| {n} | {it} | {t:.2} |");
    }
    if scaling.len() >= 2 {
        let xy: Vec<(f64, f64)> = scaling.iter().map(|&(n, _, t)| (n as f64, t)).collect();
        let _ = writeln!(
            s,
            "\nFitted scaling exponent (log time against log n): {:.2} (the thesis claims O(n) per iteration).",
            crate::analysis::integration::log_log_slope(&xy)
        );
    }
    s
}
