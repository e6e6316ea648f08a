//! Delaunay stars of every point, on a torus or in the plane, built on spade.
//!
//! On a torus the points are triangulated together with periodic copies of
//! those within a margin of the border. Each toroidal triangle is then taken
//! from exactly one copy: the one whose circumcentre falls in a fundamental
//! window `[s, s+1)²`, with `s` chosen away from every circumcentre. All
//! triangles of a cocircular group share one circumcentre, so they come from
//! the same copy and agree on the diagonals even where spade's tie-breaking
//! differs between copies (the k×k grid). The result is checked: 2n
//! triangles, every circumcircle inside the copied region (so no periodic
//! image outside it could violate the empty-circle property), and every star
//! closed; otherwise the margin doubles, up to a full 3×3 tiling.
//!
//! spade's bulk loading silently merges coincident points, so duplicates are
//! rejected first and the vertex count is checked.

use crate::analysis::pointset::{Domain, Point};
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};
use std::fmt;

/// A triangulation vertex: a position and the index of the point it copies.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Site {
    pub(crate) pos: Point2<f64>,
    pub(crate) id: u32,
}

impl HasPosition for Site {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

/// The star of one point: neighbours in counter-clockwise order and, between
/// neighbour `k` and `k + 1`, the triangle's circumcentre (relative to the
/// point) and circumradius. In the plane, a hull point has one missing
/// triangle, marked with `f64::NAN` radius.
#[derive(Clone, Debug, Default)]
pub struct Star {
    /// Indices of the Delaunay neighbours.
    pub neighbours: Vec<u32>,
    /// Displacement from the point to each neighbour (wrapped on a torus).
    pub offsets: Vec<Point>,
    /// Circumcentre of triangle (point, k, k+1), relative to the point.
    pub centres: Vec<Point>,
    /// Circumradius of triangle (point, k, k+1); NaN for the outer face.
    pub radii: Vec<f64>,
}

impl Star {
    /// True when every triangle of the star exists (always on a torus).
    pub fn is_closed(&self) -> bool {
        self.radii.iter().all(|r| !r.is_nan())
    }
    /// Area of the Voronoi cell (closed stars only), by the shoelace formula
    /// over the circumcentres.
    pub fn voronoi_area(&self) -> f64 {
        let c = &self.centres;
        let mut a = 0.0;
        for k in 0..c.len() {
            let (p, q) = (c[k], c[(k + 1) % c.len()]);
            a += p[0] * q[1] - p[1] * q[0];
        }
        0.5 * a
    }
}

/// Why a mesh could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshError {
    /// Fewer than three points.
    TooFew(usize),
    /// Two points coincide (spade would merge them silently).
    Duplicate(usize, usize),
    /// spade refused a coordinate (NaN, infinite or too large).
    BadCoordinate(usize),
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshError::TooFew(n) => write!(f, "a triangulation needs at least 3 points, got {n}"),
            MeshError::Duplicate(a, b) => write!(f, "points {a} and {b} coincide"),
            MeshError::BadCoordinate(i) => write!(f, "point {i} has a coordinate spade cannot triangulate"),
        }
    }
}

impl std::error::Error for MeshError {}

/// Delaunay stars of all points.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// The domain the mesh was built in.
    pub domain: Domain,
    /// One star per input point, in input order.
    pub stars: Vec<Star>,
}

impl Mesh {
    /// Triangulates `points` in `domain`.
    pub fn build(points: &[Point], domain: Domain) -> Result<Mesh, MeshError> {
        if points.len() < 3 {
            return Err(MeshError::TooFew(points.len()));
        }
        if let Some(&(a, b)) = crate::analysis::pointset::duplicates(points).first() {
            return Err(MeshError::Duplicate(a, b));
        }
        if let Some(i) = points.iter().position(|p| !p[0].is_finite() || !p[1].is_finite()) {
            return Err(MeshError::BadCoordinate(i));
        }
        if !domain.wrap {
            let dt = triangulate(points.iter().enumerate().map(|(i, &p)| site(p, i)).collect(), points)?;
            return Ok(Mesh { domain, stars: plane_stars(&dt, points.len()) });
        }
        // Margin in units of the domain: 4 mean spacings, as a start.
        let mut margin = (4.0 / (points.len() as f64).sqrt()).min(1.0);
        loop {
            let full = margin >= 1.0;
            let sites = periodic_sites(points, &domain, margin);
            let dt = triangulate(sites, points)?;
            if let Some(stars) = torus_stars(&dt, points.len(), &domain, margin) {
                return Ok(Mesh { domain, stars });
            }
            if full {
                // Unreachable for a valid 3×3 tiling; report rather than loop.
                return Err(MeshError::BadCoordinate(0));
            }
            margin = (margin * 2.0).min(1.0);
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.stars.len()
    }

    /// True when the mesh holds no point.
    pub fn is_empty(&self) -> bool {
        self.stars.is_empty()
    }
}

fn site(p: Point, id: usize) -> Site {
    Site { pos: Point2::new(snap(p[0]), snap(p[1])), id: id as u32 }
}

/// A coordinate as spade can hold it: it refuses magnitudes below
/// `MIN_ALLOWED_VALUE` (≈ 1.8·10⁻⁴³) other than 0, which made whole point
/// sets lose their spatial measures. Snapping them to 0 moves a point by
/// less than that, far below any measure's precision.
pub fn snap(v: f64) -> f64 {
    if v.abs() < spade::MIN_ALLOWED_VALUE {
        0.0
    } else {
        v
    }
}

fn periodic_sites(points: &[Point], d: &Domain, margin: f64) -> Vec<Site> {
    let (mx, my) = (margin * d.width, margin * d.height);
    let mut sites = Vec::with_capacity(points.len() * 2);
    for (i, &p) in points.iter().enumerate() {
        for dy in [-1.0, 0.0, 1.0] {
            for dx in [-1.0, 0.0, 1.0] {
                let q = [snap(p[0]) + dx * d.width, snap(p[1]) + dy * d.height];
                let inside = q[0] >= -mx && q[0] < d.width + mx && q[1] >= -my && q[1] < d.height + my;
                if inside {
                    sites.push(site(q, i));
                }
            }
        }
    }
    sites
}

fn triangulate(sites: Vec<Site>, points: &[Point]) -> Result<DelaunayTriangulation<Site>, MeshError> {
    let count = sites.len();
    let dt = DelaunayTriangulation::<Site>::bulk_load(sites).map_err(|_| MeshError::BadCoordinate(0))?;
    if dt.num_vertices() != count {
        // Only possible if two sites coincide; duplicates were rejected, so
        // report the first pair spade would have merged.
        let d = crate::analysis::pointset::duplicates(points);
        let (a, b) = d.first().copied().unwrap_or((0, 0));
        return Err(MeshError::Duplicate(a, b));
    }
    Ok(dt)
}

/// One triangle as seen from one of its corners.
struct Corner {
    angle: f64,
    next: (u32, Point),
    after: (u32, Point),
    centre: Point,
    radius: f64,
}

/// Offset in `[-m/2, m/2]` farthest (mod 1) from every value in `values`.
fn window_offset(values: &[f64], period: f64, margin: f64) -> f64 {
    let candidates = 64;
    let mut best = (f64::NEG_INFINITY, 0.0);
    for t in 0..candidates {
        let s = (-0.5 + (t as f64 + 0.5) / candidates as f64) * margin * period;
        let clearance = values
            .iter()
            .map(|&v| {
                let r = (v - s).rem_euclid(period);
                r.min(period - r)
            })
            .fold(f64::INFINITY, f64::min);
        if clearance > best.0 {
            best = (clearance, s);
        }
    }
    best.1
}

/// Canonical toroidal stars, or `None` if this margin cannot be trusted.
fn torus_stars(dt: &DelaunayTriangulation<Site>, n: usize, d: &Domain, margin: f64) -> Option<Vec<Star>> {
    let faces: Vec<([Site; 3], Point, f64)> = dt
        .inner_faces()
        .map(|f| {
            let (c, r2) = f.circumcircle();
            (f.vertices().map(|v| *v.data()), [c.x, c.y], r2.sqrt())
        })
        .collect();
    let sx = window_offset(&faces.iter().map(|f| f.1[0]).collect::<Vec<_>>(), d.width, margin);
    let sy = window_offset(&faces.iter().map(|f| f.1[1]).collect::<Vec<_>>(), d.height, margin);
    let lo = [-margin * d.width, -margin * d.height];
    let hi = [(1.0 + margin) * d.width, (1.0 + margin) * d.height];
    let mut corners: Vec<Vec<Corner>> = (0..n).map(|_| Vec::with_capacity(6)).collect();
    let mut triangles = 0;
    for (v, c, r) in &faces {
        let in_window = c[0] >= sx && c[0] < sx + d.width && c[1] >= sy && c[1] < sy + d.height;
        if !in_window {
            continue;
        }
        if c[0] - r < lo[0] || c[0] + r > hi[0] || c[1] - r < lo[1] || c[1] + r > hi[1] {
            return None;
        }
        triangles += 1;
        let p = v.map(|s| [s.pos.x, s.pos.y]);
        let orient = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
        let order = if orient > 0.0 { [0, 1, 2] } else { [0, 2, 1] };
        let centroid = [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0];
        for k in 0..3 {
            let (a, b, e) = (order[k], order[(k + 1) % 3], order[(k + 2) % 3]);
            let rel = |q: Point| [q[0] - p[a][0], q[1] - p[a][1]];
            corners[v[a].id as usize].push(Corner {
                angle: (centroid[1] - p[a][1]).atan2(centroid[0] - p[a][0]),
                next: (v[b].id, rel(p[b])),
                after: (v[e].id, rel(p[e])),
                centre: rel(*c),
                radius: *r,
            });
        }
    }
    if triangles != 2 * n {
        return None;
    }
    let mut stars = Vec::with_capacity(n);
    for mut cs in corners {
        cs.sort_by(|a, b| a.angle.total_cmp(&b.angle));
        let k = cs.len();
        let tol = 1e-9 * d.width.max(d.height);
        for j in 0..k {
            let (after, next) = (cs[j].after, cs[(j + 1) % k].next);
            let same =
                after.0 == next.0 && (after.1[0] - next.1[0]).abs() < tol && (after.1[1] - next.1[1]).abs() < tol;
            if !same {
                return None;
            }
        }
        stars.push(Star {
            neighbours: cs.iter().map(|c| c.next.0).collect(),
            offsets: cs.iter().map(|c| c.next.1).collect(),
            centres: cs.iter().map(|c| c.centre).collect(),
            radii: cs.iter().map(|c| c.radius).collect(),
        });
    }
    Some(stars)
}

/// The star of one spade vertex: neighbours ccw with offsets, and the
/// circumcentre (relative) and radius of each face between consecutive
/// neighbours; the outer face is marked with NaN. Serves the static mesh
/// and the dynamic torus alike (the handle type does not carry the hint
/// generator).
pub(crate) fn star_of(v: spade::handles::VertexHandle<'_, Site>) -> Star {
    let p = v.position();
    let mut s = Star::default();
    for e in v.out_edges() {
        let to = e.to();
        let q = to.position();
        s.neighbours.push(to.data().id);
        s.offsets.push([q.x - p.x, q.y - p.y]);
        match e.face().as_inner() {
            Some(f) => {
                let (c, r2) = f.circumcircle();
                s.centres.push([c.x - p.x, c.y - p.y]);
                s.radii.push(r2.sqrt());
            }
            None => {
                s.centres.push([f64::NAN, f64::NAN]);
                s.radii.push(f64::NAN);
            }
        }
    }
    s
}

/// Stars straight from spade's triangulation of the plane.
fn plane_stars(dt: &DelaunayTriangulation<Site>, n: usize) -> Vec<Star> {
    let mut out = vec![Star::default(); n];
    for v in dt.vertices() {
        out[v.data().id as usize] = star_of(v);
    }
    out
}

#[cfg(test)]
mod tests;
