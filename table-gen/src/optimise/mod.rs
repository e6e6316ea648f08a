//! Point optimisers on the torus, sharing one dynamic triangulation: push-pull
//! (thesis ch. 6), Lloyd, local FPO (§5.4), the Lloyd–FPO recipe (§5.4.1) and
//! Latinization, under two constraints the sampler tables need:
//!
//! * **confinement** (§4.4.2): a point must stay inside its cell; a step that
//!   would take it out is skipped, which biases the cell edges least;
//! * **groups** (Alg. 3.2, Alg. 5.1, §5.4.3): points that share an ID move
//!   identically — a step of one member moves all of them by the same shift
//!   (and is skipped if any member would leave its cell).
//!
//! All distances are relative to r_max = sqrt(2/(√3 n)) and capacities to the
//! mean cell area 1/n, as in §6.5.1.

pub mod spectral;
pub mod torus;

use crate::analysis::mesh::Star;
use crate::analysis::peers::rng;
use crate::analysis::pointset::{Domain, Point};
use crate::optimise::torus::{TorusDelaunay, TorusError};
use rand::seq::SliceRandom;
use std::fmt;

/// An axis-aligned cell `[lo, hi)` a point must stay in.
pub type Bounds = [Point; 2];

/// Why an optimisation could not start.
#[derive(Debug, Clone, PartialEq)]
pub enum OptimiseError {
    /// The points cannot form a torus triangulation.
    Points(TorusError),
    /// A parameter is out of its domain.
    Parameter(String),
}

impl fmt::Display for OptimiseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptimiseError::Points(e) => write!(f, "{e}"),
            OptimiseError::Parameter(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for OptimiseError {}

impl From<TorusError> for OptimiseError {
    fn from(e: TorusError) -> Self {
        OptimiseError::Points(e)
    }
}

/// Points on the torus with their constraints.
pub struct Optimiser {
    tri: TorusDelaunay,
    cells: Option<Vec<Bounds>>,
    group_of: Vec<u32>,
    members: Vec<Vec<u32>>,
    /// Per point: moved during the current pass.
    moved: Vec<bool>,
    /// Per point: must be visited next pass (it or a neighbour moved).
    active_next: Vec<bool>,
    moves: usize,
}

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

impl PushPull {
    /// Checks the parameters' domains.
    pub fn validate(&self) -> Result<(), OptimiseError> {
        let bad = |m: String| Err(OptimiseError::Parameter(m));
        if !(self.rf > 0.0 && self.rf.is_finite()) {
            return bad(format!("rf must be a positive number, got {}", self.rf));
        }
        if !(self.rc > 0.0 && self.rc.is_finite()) {
            return bad(format!("rc must be a positive number, got {}", self.rc));
        }
        if let Some(d) = self.capacity {
            if !(d > 0.0 && d.is_finite()) {
                return bad(format!("capacity tolerance must be a positive number, got {d}"));
            }
        }
        if self.max_iters == 0 {
            return bad("max-iters must be at least 1".into());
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

fn norm(v: Point) -> f64 {
    v[0].hypot(v[1])
}

fn obtuse(a: Point, b: Point) -> bool {
    // Triangle (0, a, b): an angle is obtuse where its two edges' dot < 0.
    let dot = |u: Point, v: Point| u[0] * v[0] + u[1] * v[1];
    let (ab, ba) = ([b[0] - a[0], b[1] - a[1]], [a[0] - b[0], a[1] - b[1]]);
    dot(a, b) < 0.0 || dot([-a[0], -a[1]], ab) < 0.0 || dot([-b[0], -b[1]], ba) < 0.0
}

impl Optimiser {
    /// Starts from `points` without constraints.
    pub fn new(points: &[Point]) -> Result<Optimiser, OptimiseError> {
        let tri = TorusDelaunay::new(points)?;
        let n = points.len();
        Ok(Optimiser {
            tri,
            cells: None,
            group_of: (0..n as u32).collect(),
            members: (0..n as u32).map(|i| vec![i]).collect(),
            moved: vec![false; n],
            active_next: vec![true; n],
            moves: 0,
        })
    }

    /// Confines point i to `cells[i]`; every point must start inside.
    pub fn with_cells(mut self, cells: Vec<Bounds>) -> Result<Optimiser, OptimiseError> {
        if cells.len() != self.len() {
            return Err(OptimiseError::Parameter(format!("{} cells for {} points", cells.len(), self.len())));
        }
        for (i, c) in cells.iter().enumerate() {
            if !inside(c, self.tri.position(i)) {
                return Err(OptimiseError::Parameter(format!("point {i} starts outside its cell")));
            }
        }
        self.cells = Some(cells);
        Ok(self)
    }

    /// Makes points with equal `group[i]` move identically.
    pub fn with_groups(mut self, group: &[u32]) -> Result<Optimiser, OptimiseError> {
        if group.len() != self.len() {
            return Err(OptimiseError::Parameter(format!("{} group ids for {} points", group.len(), self.len())));
        }
        let count = group.iter().copied().max().map_or(0, |m| m as usize + 1);
        let mut members = vec![Vec::new(); count];
        for (i, &g) in group.iter().enumerate() {
            members[g as usize].push(i as u32);
        }
        self.group_of = group.to_vec();
        self.members = members;
        Ok(self)
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.tri.len()
    }

    /// Always false (a torus holds at least three points).
    pub fn is_empty(&self) -> bool {
        self.tri.is_empty()
    }

    /// Current positions.
    pub fn positions(&self) -> &[Point] {
        self.tri.positions()
    }

    /// The triangulation, e.g. for stars and cells.
    pub fn triangulation(&self) -> &TorusDelaunay {
        &self.tri
    }

    fn r_max(&self) -> f64 {
        Domain::UNIT_TORUS.r_max(self.len())
    }

    /// Shifts point `i` — and with it its whole group — by `d`, unless a
    /// member would leave its cell. Returns whether anything moved.
    pub fn shift(&mut self, i: usize, d: Point) -> bool {
        if !(d[0].is_finite() && d[1].is_finite()) || (d[0] == 0.0 && d[1] == 0.0) {
            return false;
        }
        let g = self.group_of[i] as usize;
        if let Some(cells) = &self.cells {
            for &m in &self.members[g] {
                let p = self.tri.position(m as usize);
                if !inside(&cells[m as usize], [p[0] + d[0], p[1] + d[1]]) {
                    return false;
                }
            }
        }
        for k in 0..self.members[g].len() {
            let m = self.members[g][k] as usize;
            let p = self.tri.position(m);
            self.tri.move_point(m, [p[0] + d[0], p[1] + d[1]]);
            self.moved[m] = true;
            self.active_next[m] = true;
            // Disjoint fields: no need to collect the neighbours first.
            for nb in self.tri.neighbours(m) {
                self.active_next[nb] = true;
            }
            self.moves += 1;
        }
        true
    }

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

    /// The Voronoi centroid of point `i`, relative to it.
    pub fn lloyd_target(&self, i: usize) -> Point {
        self.tri.star(i).cell().centroid
    }

    /// Local FPO (§5.4): the farthest location from the neighbours inside
    /// their convex hull — the circumcentre of the largest empty triangle of
    /// the neighbours alone — relative to point `i`.
    pub fn fpo_target(&self, i: usize) -> Point {
        farthest_in_hull(&self.tri.star(i))
    }

    /// Moves group `g` by the mean of `target` over its members (Alg. 3.2).
    fn group_step(&mut self, g: usize, target: fn(&Optimiser, usize) -> Point) {
        let m = &self.members[g];
        let Some(&first) = m.first() else { return };
        let (mut sx, mut sy) = (0.0, 0.0);
        for &i in m {
            let c = target(self, i as usize);
            sx += c[0];
            sy += c[1];
        }
        let k = m.len() as f64;
        self.shift(first as usize, [sx / k, sy / k]);
    }

    /// One serial Lloyd pass: each group (a lone point by default) moves by
    /// the average of its members' displacements to their centroids
    /// (Alg. 3.2).
    pub fn lloyd_iteration(&mut self) -> usize {
        let before = self.moves;
        for g in 0..self.members.len() {
            self.group_step(g, Optimiser::lloyd_target);
        }
        self.moves - before
    }

    /// One Lloyd–FPO pass (§5.4.1): each group (a lone point by default),
    /// in a seeded random order, takes an FPO step, then a Lloyd step in its
    /// new cell, each the mean over its members.
    pub fn lloyd_fpo_iteration(&mut self, seed: u64) -> usize {
        let before = self.moves;
        let mut order: Vec<usize> = (0..self.members.len()).collect();
        order.shuffle(&mut rng(seed));
        for g in order {
            self.group_step(g, Optimiser::fpo_target);
            self.group_step(g, Optimiser::lloyd_target);
        }
        self.moves - before
    }

    /// CVT energy Σᵢ ∫_{Vᵢ} |x − xᵢ|² dx, which Lloyd never increases.
    pub fn cvt_energy(&self) -> f64 {
        (0..self.len()).map(|i| self.tri.star(i).cell().second_moment).sum()
    }

    /// Latinizes a stratified t×t set whose point `Y·t + X` lies in stratum
    /// (X, Y): within each column the points' x ranks pick distinct columns of
    /// the n×n grid, keeping each point's offset inside its fine cell; the
    /// same for rows and y. Strata are preserved.
    pub fn latinize(&mut self, t: usize) -> Result<(), OptimiseError> {
        let n = self.len();
        if t * t != n {
            return Err(OptimiseError::Parameter(format!("latinize needs t² = n points, got t = {t}, n = {n}")));
        }
        let mut target: Vec<Point> = self.positions().to_vec();
        let nf = n as f64;
        for axis in [0usize, 1] {
            for line in 0..t {
                // Column X = line (axis 0) holds points Y·t + X; row Y = line holds Y·t + X.
                let mut idx: Vec<usize> = (0..t).map(|k| if axis == 0 { k * t + line } else { line * t + k }).collect();
                idx.sort_by(|&a, &b| target[a][axis].total_cmp(&target[b][axis]));
                for (rank, &i) in idx.iter().enumerate() {
                    let v = target[i][axis] * nf;
                    let fine = v - v.floor();
                    target[i][axis] = ((line * t + rank) as f64 + fine) / nf;
                }
            }
        }
        for (i, p) in target.into_iter().enumerate() {
            let q = self.tri.position(i);
            self.shift(i, [p[0] - q[0], p[1] - q[1]]);
        }
        Ok(())
    }
}

fn inside(c: &Bounds, p: Point) -> bool {
    p[0] >= c[0][0] && p[0] < c[1][0] && p[1] >= c[0][1] && p[1] < c[1][1]
}

/// Circumcentre of the largest triangle of the star's neighbours whose
/// circumcentre lies inside their convex hull; [0, 0] if none.
fn farthest_in_hull(s: &Star) -> Point {
    use spade::{DelaunayTriangulation, Point2, Triangulation};
    let pts: Vec<Point2<f64>> = s.offsets.iter().map(|o| Point2::new(o[0], o[1])).collect();
    let Ok(dt) = DelaunayTriangulation::<Point2<f64>>::bulk_load(pts) else {
        return [0.0, 0.0];
    };
    // Convex hull of the neighbours, counter-clockwise.
    let hull: Vec<Point> = dt.convex_hull().map(|e| e.from().position()).map(|p| [p.x, p.y]).collect();
    let inside_hull = |c: Point| {
        let k = hull.len();
        (0..k).all(|j| {
            let (a, b) = (hull[j], hull[(j + 1) % k]);
            // Hull edges run clockwise around the outer face in spade.
            let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            cross <= 0.0
        }) || (0..k).all(|j| {
            let (a, b) = (hull[j], hull[(j + 1) % k]);
            let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            cross >= 0.0
        })
    };
    let mut best = (0.0, [0.0, 0.0]);
    for f in dt.inner_faces() {
        let (c, r2) = f.circumcircle();
        if r2 > best.0 && inside_hull([c.x, c.y]) {
            best = (r2, [c.x, c.y]);
        }
    }
    best.1
}

/// Starting sets for the optimisers.
pub mod init {
    use super::*;

    /// Uniform random points.
    pub fn random(n: usize, seed: u64) -> Vec<Point> {
        crate::analysis::peers::white(n, seed)
    }

    /// A jittered grid when n is a square, else random points in a
    /// ⌈√n⌉-wide grid of cells taken row by row.
    pub fn jitter(n: usize, seed: u64) -> Vec<Point> {
        crate::analysis::peers::jitter(n, seed).unwrap_or_else(|_| {
            let k = (n as f64).sqrt().ceil() as usize;
            let mut all = crate::analysis::peers::jitter(k * k, seed).unwrap_or_default();
            all.truncate(n);
            all
        })
    }

    /// The strata of a t×t stratified set: point Y·t + X in cell (X, Y).
    pub fn strata(t: usize) -> Vec<Bounds> {
        let s = 1.0 / t as f64;
        (0..t * t)
            .map(|i| {
                let (x, y) = ((i % t) as f64, (i / t) as f64);
                [[x * s, y * s], [(x + 1.0) * s, (y + 1.0) * s]]
            })
            .collect()
    }
}
