//! Lloyd, local FPO (§5.4), the Lloyd–FPO recipe (§5.4.1) and Latinization
//! on the shared triangulation, honouring cells and groups.

use super::*;

impl Optimiser {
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
