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

pub mod lloyd;
pub mod pushpull;
pub mod spectral;
pub use pushpull::{Outcome, Progress, PushPull};
pub mod ranks;
pub mod torus;
pub mod zorder;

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
}

fn inside(c: &Bounds, p: Point) -> bool {
    p[0] >= c[0][0] && p[0] < c[1][0] && p[1] >= c[0][1] && p[1] < c[1][1]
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
