//! A Delaunay triangulation of the unit torus that supports moving points.
//!
//! Built on spade: every point lives in the triangulation together with its
//! periodic copies within a margin of the border, so the star of a point's
//! original copy is its toroidal star. Moving a point removes all its copies
//! and inserts the new ones (spade's hierarchy keeps the far copies O(log n)).
//!
//! The margin is a fixed number of mean spacings (see [`margin_for`]); a star
//! is correct while every circumcircle around the point stays inside the
//! copied region, which [`TorusDelaunay::check`] verifies, used in tests and
//! after optimisation. spade removes by swapping the last vertex into the
//! hole, so the vertex-to-copy bookkeeping is updated after every removal.

use crate::analysis::mesh::{snap, Site, Star};
use crate::analysis::pointset::{duplicates, Domain, Point};
use spade::handles::FixedVertexHandle;
use spade::{DelaunayTriangulation, HierarchyHintGenerator, Point2, Triangulation};
use std::fmt;

type Dt = DelaunayTriangulation<Site, (), (), (), HierarchyHintGenerator<f64>>;

/// Why a set of points cannot be put on the torus.
#[derive(Debug, Clone, PartialEq)]
pub enum TorusError {
    /// Fewer than three points.
    TooFew(usize),
    /// A NaN or infinite coordinate.
    NotFinite(usize),
    /// A point outside `[0,1)²`.
    Outside(usize),
    /// Two points coincide.
    Duplicate(usize, usize),
}

impl fmt::Display for TorusError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TorusError::TooFew(n) => write!(f, "the torus needs at least 3 points, got {n}"),
            TorusError::NotFinite(i) => write!(f, "point {i} has a NaN or infinite coordinate"),
            TorusError::Outside(i) => write!(f, "point {i} lies outside the unit torus [0,1)x[0,1)"),
            TorusError::Duplicate(a, b) => write!(f, "points {a} and {b} coincide"),
        }
    }
}

impl std::error::Error for TorusError {}

/// Copy margin for `n` points, in units of the period: six mean spacings,
/// which holds the largest empty circles of a random start; a full period
/// for small sets.
pub fn margin_for(n: usize) -> f64 {
    let m = 6.0 / (n as f64).sqrt();
    if m > 0.5 {
        1.0
    } else {
        m
    }
}

/// Wraps a coordinate into `[0, 1)`.
pub fn wrap(v: f64) -> f64 {
    let w = v - v.floor();
    // v − floor(v) rounds to 1.0 for tiny negative v.
    if w >= 1.0 {
        0.0
    } else {
        w
    }
}

/// Wraps a point into the unit torus.
pub fn wrap_point(p: Point) -> Point {
    [wrap(p[0]), wrap(p[1])]
}

/// The Voronoi cell of a point, from its star.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Area.
    pub area: f64,
    /// Centroid relative to the point.
    pub centroid: Point,
    /// Length of the Voronoi edge dual to the edge to neighbour k.
    pub edge_lengths: Vec<f64>,
    /// ∫ over the cell of |x − point|², the point's share of the CVT energy.
    pub second_moment: f64,
}

impl Star {
    /// The Voronoi cell (a closed star is assumed, as on the torus).
    pub fn cell(&self) -> Cell {
        let c = &self.centres;
        let k = c.len();
        let (mut area, mut cx, mut cy, mut moment) = (0.0, 0.0, 0.0, 0.0);
        for j in 0..k {
            let (a, b) = (c[j], c[(j + 1) % k]);
            let cross = a[0] * b[1] - a[1] * b[0];
            area += cross;
            cx += (a[0] + b[0]) * cross;
            cy += (a[1] + b[1]) * cross;
            // ∫ |x|² over triangle (0, a, b) = A/6 · (a·a + a·b + b·b).
            moment +=
                cross / 12.0 * (a[0] * a[0] + a[1] * a[1] + a[0] * b[0] + a[1] * b[1] + b[0] * b[0] + b[1] * b[1]);
        }
        area *= 0.5;
        let centroid = if area > 0.0 { [cx / (6.0 * area), cy / (6.0 * area)] } else { [0.0, 0.0] };
        // Edge to neighbour j is dual to the segment between the centres of
        // the faces on either side of it: (j−1, j) and (j, j+1).
        let edge_lengths = (0..k)
            .map(|j| {
                let (a, b) = (c[(j + k - 1) % k], c[j]);
                (a[0] - b[0]).hypot(a[1] - b[1])
            })
            .collect();
        Cell { area, centroid, edge_lengths, second_moment: moment }
    }
}

/// A Delaunay triangulation of points on the unit torus.
pub struct TorusDelaunay {
    dt: Dt,
    pos: Vec<Point>,
    /// Vertex indices of each point's copies; `copies[i][0]` is the original.
    copies: Vec<Vec<u32>>,
    margin: f64,
}

impl TorusDelaunay {
    /// Triangulates `points` (in `[0,1)²`, distinct, at least three).
    pub fn new(points: &[Point]) -> Result<TorusDelaunay, TorusError> {
        validate(points)?;
        let margin = margin_for(points.len());
        let mut sites = Vec::new();
        for (i, &p) in points.iter().enumerate() {
            for q in copies_of(p, margin) {
                sites.push(Site { pos: Point2::new(snap(q[0]), snap(q[1])), id: i as u32 });
            }
        }
        let count = sites.len();
        let dt = Dt::bulk_load(sites).map_err(|_| TorusError::NotFinite(0))?;
        if dt.num_vertices() != count {
            // Distinct points whose copies coincide cannot happen in [0,1)².
            return Err(TorusError::Duplicate(0, 0));
        }
        let mut copies = vec![Vec::new(); points.len()];
        for v in dt.vertices() {
            let s = v.data();
            let idx = v.fix().index() as u32;
            let is_original = s.pos.x == points[s.id as usize][0] && s.pos.y == points[s.id as usize][1];
            let list = &mut copies[s.id as usize];
            if is_original {
                list.insert(0, idx);
            } else {
                list.push(idx);
            }
        }
        Ok(TorusDelaunay { dt, pos: points.to_vec(), copies, margin })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Always false: a torus triangulation holds at least three points.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Position of point `i` in `[0,1)²`.
    pub fn position(&self, i: usize) -> Point {
        self.pos[i]
    }

    /// All positions.
    pub fn positions(&self) -> &[Point] {
        &self.pos
    }

    /// The star of point `i`: neighbours ccw with wrapped offsets, and the
    /// circumcentres and radii of the triangles between them.
    pub fn star(&self, i: usize) -> Star {
        crate::analysis::mesh::star_of(self.dt.vertex(FixedVertexHandle::from_index(self.copies[i][0] as usize)))
    }

    /// Neighbour indices of point `i`.
    pub fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        let v = self.dt.vertex(FixedVertexHandle::from_index(self.copies[i][0] as usize));
        v.out_edges().map(|e| e.to().data().id as usize)
    }

    /// Moves point `i` to `to` (wrapped into the torus). A target exactly on
    /// another point is nudged by one ulp so spade never merges two points.
    pub fn move_point(&mut self, i: usize, to: Point) {
        let mut to = wrap_point(to);
        while let Some(v) = self.dt.locate_vertex(Point2::new(to[0], to[1])) {
            if v.data().id as usize == i {
                break;
            }
            to[0] = wrap(f64::from_bits(to[0].to_bits() + 1));
        }
        while let Some(h) = self.copies[i].pop() {
            self.dt.remove(FixedVertexHandle::from_index(h as usize));
            // spade moved its last vertex into slot h; follow it.
            let moved_from = self.dt.num_vertices() as u32;
            if h != moved_from {
                let id = self.dt.vertex(FixedVertexHandle::from_index(h as usize)).data().id as usize;
                if let Some(slot) = self.copies[id].iter_mut().find(|x| **x == moved_from) {
                    *slot = h;
                }
            }
        }
        self.pos[i] = to;
        for q in copies_of(to, self.margin) {
            let site = Site { pos: Point2::new(snap(q[0]), snap(q[1])), id: i as u32 };
            // Positions are distinct from every other point's copies (checked
            // above for the original; copies are translates by whole periods).
            if let Ok(h) = self.dt.insert(site) {
                self.copies[i].push(h.index() as u32);
            }
        }
    }

    /// Verifies the toroidal triangulation: every star closed, its
    /// circumcircles inside the copied region, degrees summing to 6n, and
    /// every point's copies present. Returns a description of the first
    /// violation.
    pub fn check(&self) -> Result<(), String> {
        let (lo, hi) = (-self.margin, 1.0 + self.margin);
        let mut degrees = 0;
        for i in 0..self.len() {
            if self.copies[i].len() != copies_of(self.pos[i], self.margin).len() {
                return Err(format!("point {i} has {} copies", self.copies[i].len()));
            }
            let s = self.star(i);
            let p = self.pos[i];
            if !s.is_closed() {
                return Err(format!("star of point {i} is open"));
            }
            for (c, r) in s.centres.iter().zip(&s.radii) {
                let c = [p[0] + c[0], p[1] + c[1]];
                if c[0] - r < lo || c[0] + r > hi || c[1] - r < lo || c[1] + r > hi {
                    return Err(format!("a circumcircle of point {i} leaves the copied margin"));
                }
            }
            degrees += s.neighbours.len();
        }
        if degrees != 6 * self.len() {
            return Err(format!("degrees sum to {degrees}, not 6n = {}", 6 * self.len()));
        }
        Ok(())
    }

    /// The unit torus.
    pub fn domain(&self) -> Domain {
        Domain::UNIT_TORUS
    }
}

fn validate(points: &[Point]) -> Result<(), TorusError> {
    if points.len() < 3 {
        return Err(TorusError::TooFew(points.len()));
    }
    for (i, p) in points.iter().enumerate() {
        if !p[0].is_finite() || !p[1].is_finite() {
            return Err(TorusError::NotFinite(i));
        }
        if !(0.0..1.0).contains(&p[0]) || !(0.0..1.0).contains(&p[1]) {
            return Err(TorusError::Outside(i));
        }
    }
    if let Some(&(a, b)) = duplicates(points).first() {
        return Err(TorusError::Duplicate(a, b));
    }
    Ok(())
}

/// The original (first) and the periodic copies of `p` inside the margin.
fn copies_of(p: Point, margin: f64) -> Vec<Point> {
    let mut out = vec![p];
    for dy in [-1.0, 0.0, 1.0] {
        for dx in [-1.0, 0.0, 1.0] {
            if dx == 0.0 && dy == 0.0 {
                continue;
            }
            let q = [p[0] + dx, p[1] + dy];
            if q[0] >= -margin && q[0] < 1.0 + margin && q[1] >= -margin && q[1] < 1.0 + margin {
                out.push(q);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn moves_keep_a_valid_torus_triangulation() {
        let n = 400;
        let pts = crate::analysis::peers::jitter(n, 3).unwrap();
        let mut t = TorusDelaunay::new(&pts).unwrap();
        t.check().unwrap();
        let mut r = rand_pcg::Pcg64Mcg::seed_from_u64(9);
        for step in 0..3000 {
            let i = r.random_range(0..n);
            let p = t.position(i);
            // Small moves, some across the seam.
            let to = [p[0] + (r.random::<f64>() - 0.5) * 0.05, p[1] + (r.random::<f64>() - 0.5) * 0.05];
            t.move_point(i, to);
            if step % 500 == 0 {
                t.check().unwrap();
            }
        }
        t.check().unwrap();
        // The stars agree with a fresh static triangulation of the same points.
        let fresh = crate::analysis::mesh::Mesh::build(t.positions(), Domain::UNIT_TORUS).unwrap();
        for i in 0..n {
            let mut a: Vec<u32> = t.star(i).neighbours;
            let mut b = fresh.stars[i].neighbours.clone();
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b, "point {i}");
        }
    }

    #[test]
    fn rejects_bad_input() {
        assert_eq!(TorusDelaunay::new(&[[0.1, 0.1], [0.2, 0.2]]).err(), Some(TorusError::TooFew(2)));
        assert_eq!(
            TorusDelaunay::new(&[[0.1, 0.1], [0.2, f64::NAN], [0.3, 0.3]]).err(),
            Some(TorusError::NotFinite(1))
        );
        assert_eq!(TorusDelaunay::new(&[[0.1, 0.1], [1.0, 0.2], [0.3, 0.3]]).err(), Some(TorusError::Outside(1)));
        assert_eq!(TorusDelaunay::new(&[[0.1, 0.1], [0.5, 0.2], [0.1, 0.1]]).err(), Some(TorusError::Duplicate(0, 2)));
    }

    #[test]
    fn moving_onto_another_point_does_not_merge() {
        let pts = crate::analysis::peers::jitter(64, 1).unwrap();
        let mut t = TorusDelaunay::new(&pts).unwrap();
        t.move_point(5, pts[6]);
        assert_ne!(t.position(5), t.position(6));
        t.check().unwrap();
    }

    #[test]
    fn cell_of_a_grid_point() {
        let k = 8;
        let pts = crate::analysis::peers::grid(k * k).unwrap();
        let t = TorusDelaunay::new(&pts).unwrap();
        let c = t.star(10).cell();
        let h = 1.0 / k as f64;
        assert!((c.area - h * h).abs() < 1e-12);
        assert!(c.centroid[0].abs() < 1e-12 && c.centroid[1].abs() < 1e-12);
        // ∫ over a square of side h of |x|² = h⁴/6.
        assert!((c.second_moment - h.powi(4) / 6.0).abs() < 1e-15);
        let perimeter: f64 = c.edge_lengths.iter().sum();
        assert!((perimeter - 4.0 * h).abs() < 1e-12, "{perimeter}");
    }
}
