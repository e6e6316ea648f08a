//! Push-pull (thesis ch. 6, Algorithms 6.1–6.3): its parameters, outcome and
//! progress, the radii it measures, and the staged continuation for hard
//! targets.

use super::*;

/// Parameters of push-pull (§6.5.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PushPull {
    /// Target conflict radius rf / r_max.
    pub rf: f64,
    /// Target coverage radius rc / r_max.
    pub rc: f64,
    /// Capacity tolerance ∆max relative to the mean cell area; `None` skips
    /// the capacity step.
    pub capacity: Option<f64>,
    /// Iteration bound.
    pub max_iters: usize,
}

impl Default for PushPull {
    /// The report's `pushpull` sampler: rf 0.85, rc 0.67, ∆max 0.0386.
    fn default() -> Self {
        PushPull { rf: 0.85, rc: 0.67, capacity: Some(0.0386), max_iters: 5000 }
    }
}

/// Largest conflict-radius target: the hexagonal lattice's dmin.
pub const MAX_RF: f64 = 1.0;
/// Largest coverage-radius target accepted.
pub const MAX_RC: f64 = 10.0;
/// Largest iteration bound per stage.
pub const MAX_ITERS: usize = 100_000;

impl PushPull {
    /// Checks the parameters' domains.
    pub fn validate(&self) -> Result<(), OptimiseError> {
        let bad = |m: String| Err(OptimiseError::Parameter(m));
        // No point set has dmin above the hexagonal lattice's 1 (the unit
        // of r_max); a far larger target would push points by absurd steps.
        if !(self.rf > 0.0 && self.rf <= MAX_RF) {
            return bad(format!("rf must be in (0, {MAX_RF}] (the hexagonal lattice has dmin 1), got {}", self.rf));
        }
        if !(self.rc > 0.0 && self.rc <= MAX_RC) {
            return bad(format!("rc must be in (0, {MAX_RC}] (white noise has rc ≈ 1.6), got {}", self.rc));
        }
        if let Some(d) = self.capacity {
            if !(d > 0.0 && d <= 1.0) {
                return bad(format!("capacity tolerance must be in (0, 1] (of the mean cell area), got {d}"));
            }
        }
        if self.max_iters == 0 || self.max_iters > MAX_ITERS {
            return bad(format!("max-iters must be in 1..={MAX_ITERS}, got {}", self.max_iters));
        }
        Ok(())
    }
}

/// Outcome of an optimisation run.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// True when an iteration moved nothing.
    pub converged: bool,
    /// Iterations run.
    pub iterations: usize,
    /// Point moves over the whole run.
    pub moves: usize,
    /// Moves in the last iteration.
    pub last_moves: usize,
    /// Iteration whose state was kept: the last one when converged, else the
    /// one closest to the targets (see [`Optimiser::push_pull`]).
    pub kept_iteration: usize,
    /// Continuation stage whose state was kept (1 without stages).
    pub stage: usize,
    /// Conflict radius of the kept state, relative to r_max.
    pub dmin: f64,
    /// Coverage radius of the kept state, relative to r_max.
    pub rc: f64,
}

impl Outcome {
    /// One line for people: converged or the best state reached.
    pub fn summary(&self) -> String {
        if self.converged {
            format!(
                "converged after {} iterations ({} moves): dmin {:.4}, rc {:.4}",
                self.iterations, self.moves, self.dmin, self.rc
            )
        } else {
            format!(
                "did not converge within {} iterations; kept the best state (stage {}, iteration {}): dmin {:.4}, rc {:.4}",
                self.iterations, self.stage, self.kept_iteration, self.dmin, self.rc
            )
        }
    }
}

/// Progress of one iteration, for progress bars.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// 1-based iteration.
    pub iteration: usize,
    /// Points moved in it.
    pub moves: usize,
    /// Fraction of points skipped as stable.
    pub stable: f64,
}

impl Optimiser {
    /// Conflict and coverage radii of the current state, relative to r_max.
    pub fn radii(&self) -> (f64, f64) {
        let (mut dmin, mut rc) = (f64::INFINITY, 0.0f64);
        for i in 0..self.len() {
            let s = self.tri.star(i);
            for o in &s.offsets {
                dmin = dmin.min(norm(*o));
            }
            for &r in &s.radii {
                rc = rc.max(r);
            }
        }
        let r_max = self.r_max();
        (dmin / r_max, rc / r_max)
    }

    /// Runs `visit` on every point that is not stable, in a seeded random
    /// order, pass after pass until a pass moves nothing or `max_iters`
    /// passes. Without convergence, the state with the lowest `score` is
    /// restored.
    fn run<F, S>(
        &mut self,
        max_iters: usize,
        seed: u64,
        mut visit: F,
        score: S,
        mut progress: impl FnMut(Progress),
    ) -> usize
    where
        F: FnMut(&mut Optimiser, usize),
        S: Fn(&Optimiser) -> f64,
    {
        let n = self.len();
        let mut order: Vec<usize> = (0..n).collect();
        let mut r = rng(seed);
        let mut best = (score(self), 0usize, self.positions().to_vec());
        for it in 1..=max_iters {
            let active = std::mem::replace(&mut self.active_next, vec![false; n]);
            self.moved.iter_mut().for_each(|m| *m = false);
            order.shuffle(&mut r);
            let before = self.moves;
            let mut visited = 0;
            for &i in &order {
                if active[i] {
                    visited += 1;
                    visit(self, i);
                }
            }
            let moves = self.moves - before;
            progress(Progress { iteration: it, moves, stable: 1.0 - visited as f64 / n as f64 });
            if moves == 0 {
                return it;
            }
            let sc = score(self);
            if sc < best.0 {
                best = (sc, it, self.positions().to_vec());
            }
        }
        if best.1 != max_iters {
            // A valid earlier state: distinct points in the torus.
            if let Ok(t) = TorusDelaunay::new(&best.2) {
                self.tri = t;
            }
        }
        best.1
    }

    /// Push-pull (Algorithms 6.1–6.3 combined): each visited point pushes
    /// conflicting neighbours out to rf, pulls the far corners of its
    /// non-obtuse triangles whose circumradius exceeds rc, and by the
    /// pressure rule moves its neighbours until its cell area is within ∆max
    /// of the mean. Converges when a pass moves nothing.
    pub fn push_pull(
        &mut self,
        params: &PushPull,
        seed: u64,
        mut progress: impl FnMut(Progress),
    ) -> Result<Outcome, OptimiseError> {
        params.validate()?;
        let r_max = self.r_max();
        // Tolerances keep a point placed exactly on a target from re-triggering.
        let eps = 1e-9 * r_max;
        let (rf, rc) = (params.rf * r_max, params.rc * r_max);
        let mean_area = 1.0 / self.len() as f64;
        let dmax = params.capacity.map(|d| d * mean_area);
        self.active_next.iter_mut().for_each(|a| *a = true);
        let moves_before = self.moves;
        let (target_rf, target_rc) = (params.rf, params.rc);
        let mut iterations = 0;
        let mut last_moves = 0;
        let kept = self.run(
            params.max_iters,
            seed,
            |o, i| {
                let s = o.tri.star(i);
                for (&j, &off) in s.neighbours.iter().zip(&s.offsets) {
                    let d = norm(off);
                    if d < rf - eps {
                        let k = (rf - d + eps) / d;
                        o.shift(j as usize, [off[0] * k, off[1] * k]);
                    }
                }
                let s = o.tri.star(i);
                let k = s.neighbours.len();
                for f in 0..k {
                    let (a, b) = (s.offsets[f], s.offsets[(f + 1) % k]);
                    if s.radii[f] > rc + eps && !obtuse(a, b) {
                        let pull = 1.0 - rc / s.radii[f];
                        for (j, v) in [(s.neighbours[f], a), (s.neighbours[(f + 1) % k], b)] {
                            o.shift(j as usize, [-v[0] * pull, -v[1] * pull]);
                        }
                    }
                }
                if let Some(dmax) = dmax {
                    let s = o.tri.star(i);
                    let cell = s.cell();
                    let delta = cell.area - mean_area;
                    if delta.abs() >= dmax {
                        let sum: f64 = cell.edge_lengths.iter().map(|l| l * l).sum();
                        let p = -delta / sum;
                        for ((&j, &off), &l) in s.neighbours.iter().zip(&s.offsets).zip(&cell.edge_lengths) {
                            let k = 2.0 * p * l / norm(off);
                            o.shift(j as usize, [off[0] * k, off[1] * k]);
                        }
                    }
                }
            },
            // Distance from the targets, relative: 0 once both are met.
            |o| {
                let (d, c) = o.radii();
                (target_rf - d).max(0.0) / target_rf + (c - target_rc).max(0.0) / target_rc
            },
            |p| {
                iterations = p.iteration;
                last_moves = p.moves;
                progress(p)
            },
        );
        let (dmin, rc) = self.radii();
        let converged = last_moves == 0 && iterations > 0;
        Ok(Outcome {
            converged,
            iterations,
            moves: self.moves - moves_before,
            last_moves,
            kept_iteration: if converged { iterations } else { kept },
            stage: 1,
            dmin,
            rc,
        })
    }

    /// Push-pull by continuation for hard targets: `stages` runs whose
    /// targets step linearly from an easy setting (rf ≤ 0.9, rc ≥ 0.65) to
    /// `params`, each starting from the previous one's state. One stage is
    /// plain [`Optimiser::push_pull`].
    pub fn push_pull_staged(
        &mut self,
        params: &PushPull,
        stages: usize,
        seed: u64,
        mut progress: impl FnMut(usize, Progress),
    ) -> Result<Outcome, OptimiseError> {
        params.validate()?;
        let stages = stages.max(1);
        let start = (params.rf.min(0.9), params.rc.max(0.65));
        // Distance from the final targets: a later stage can end worse than
        // an earlier one, so the best state over all stages is kept.
        let score = |d: f64, c: f64| (params.rf - d).max(0.0) / params.rf + (c - params.rc).max(0.0) / params.rc;
        let mut total = 0;
        let mut best: Option<(f64, Vec<Point>, Outcome)> = None;
        for k in 1..=stages {
            let t = k as f64 / stages as f64;
            let p = PushPull {
                rf: start.0 + (params.rf - start.0) * t,
                rc: start.1 + (params.rc - start.1) * t,
                ..*params
            };
            let mut o = self.push_pull(&p, seed.wrapping_add(k as u64), |pr| progress(k, pr))?;
            total += o.moves;
            o.stage = k;
            // Converged on the final targets: nothing can beat it.
            let sc = if k == stages && o.converged { f64::NEG_INFINITY } else { score(o.dmin, o.rc) };
            if best.as_ref().is_none_or(|b| sc < b.0) {
                best = Some((sc, self.positions().to_vec(), o));
            }
        }
        let (_, positions, mut o) = best.expect("at least one stage");
        if positions.as_slice() != self.positions() {
            self.tri = TorusDelaunay::new(&positions)?;
        }
        o.converged = o.converged && o.stage == stages;
        o.moves = total;
        Ok(o)
    }
}
