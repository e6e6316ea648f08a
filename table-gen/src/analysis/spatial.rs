//! Spatial statistics of thesis §6.2 and Table 6.1, normalised by the
//! hexagonal spacing r_max = sqrt(2A/(√3 n)) of §6.5.1.
//!
//! On a torus every point and triangle counts. In the plane (a crop of an
//! unbounded pattern) only what the crop fully determines counts: triangles
//! whose circumcircle lies inside the domain (they are Delaunay triangles of
//! the whole pattern too), and for BOO and capacity only points whose whole
//! star is such triangles.

use crate::analysis::mesh::{Mesh, MeshError, Star};
use crate::analysis::pointset::{Domain, Point};

/// Spatial measures of a point set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialStats {
    /// Number of points.
    pub n: usize,
    /// Conflict radius rf: smallest pair distance / r_max.
    pub dmin: f64,
    /// Average nearest-neighbour distance / r_max.
    pub davg: f64,
    /// Coverage radius: largest Delaunay circumradius / r_max.
    pub rc: f64,
    /// Voronoi aspect ratio β = rc / dmin.
    pub beta: f64,
    /// Bond orientational order (1 for a hexagonal lattice).
    pub boo: f64,
    /// Standard deviation of Voronoi cell areas, relative to the mean area.
    pub capacity_std: f64,
    /// Largest |area − mean| / mean over cells.
    pub capacity_max_dev: f64,
    /// Points whose star is fully determined (all of them on a torus).
    pub interior: usize,
}

fn inside(domain: &Domain, p: Point, centre: Point, r: f64) -> bool {
    let c = [p[0] + centre[0], p[1] + centre[1]];
    c[0] - r >= 0.0 && c[0] + r <= domain.width && c[1] - r >= 0.0 && c[1] + r <= domain.height
}

/// A star all of whose triangles are trustworthy in this domain.
fn determined(domain: &Domain, p: Point, s: &Star) -> bool {
    s.is_closed() && (domain.wrap || s.centres.iter().zip(&s.radii).all(|(&c, &r)| inside(domain, p, c, r)))
}

/// PSA's form of BOO (Heck et al. 2013): for each point, the sum over
/// consecutive neighbour pairs of e^{6iθ} with θ the direction of the edge
/// joining them; the magnitudes are summed and divided by the total degree.
fn orientation_sum(s: &Star) -> (f64, usize) {
    let k = s.offsets.len();
    let (mut re, mut im) = (0.0, 0.0);
    for j in 0..k {
        let (a, b) = (s.offsets[j], s.offsets[(j + 1) % k]);
        let theta = 6.0 * (a[1] - b[1]).atan2(a[0] - b[0]);
        re += theta.cos();
        im += theta.sin();
    }
    (re.hypot(im), k)
}

/// Computes [`SpatialStats`] from a mesh of `points`.
pub fn from_mesh(points: &[Point], mesh: &Mesh) -> SpatialStats {
    let d = &mesh.domain;
    let n = points.len();
    let r_max = d.r_max(n);
    let mean_area = d.area() / n as f64;
    let (mut dmin, mut nn_sum, mut rc) = (f64::INFINITY, 0.0, 0.0f64);
    let (mut boo_sum, mut boo_deg) = (0.0, 0usize);
    let mut areas = Vec::with_capacity(n);
    for (p, s) in points.iter().zip(&mesh.stars) {
        let nn = s.offsets.iter().map(|o| o[0].hypot(o[1])).fold(f64::INFINITY, f64::min);
        dmin = dmin.min(nn);
        nn_sum += nn;
        for (&c, &r) in s.centres.iter().zip(&s.radii) {
            if !r.is_nan() && (d.wrap || inside(d, *p, c, r)) {
                rc = rc.max(r);
            }
        }
        if determined(d, *p, s) {
            let (m, k) = orientation_sum(s);
            boo_sum += m;
            boo_deg += k;
            areas.push(s.voronoi_area() / mean_area);
        }
    }
    let interior = areas.len();
    let mean = areas.iter().sum::<f64>() / interior.max(1) as f64;
    let var = areas.iter().map(|a| (a - mean) * (a - mean)).sum::<f64>() / interior.max(1) as f64;
    let max_dev = areas.iter().map(|a| (a - 1.0).abs()).fold(0.0, f64::max);
    let (dmin, rc) = (dmin / r_max, rc / r_max);
    SpatialStats {
        n,
        dmin,
        davg: nn_sum / n as f64 / r_max,
        rc,
        beta: rc / dmin,
        boo: if boo_deg > 0 { boo_sum / boo_deg as f64 } else { f64::NAN },
        capacity_std: var.sqrt(),
        capacity_max_dev: max_dev,
        interior,
    }
}

/// Triangulates and measures `points` in `domain`.
pub fn spatial_stats(points: &[Point], domain: Domain) -> Result<SpatialStats, MeshError> {
    let mesh = Mesh::build(points, domain)?;
    Ok(from_mesh(points, &mesh))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_grid_on_torus() {
        let k = 32;
        let pts: Vec<Point> =
            (0..k * k).map(|i| [((i % k) as f64 + 0.5) / k as f64, ((i / k) as f64 + 0.5) / k as f64]).collect();
        let s = spatial_stats(&pts, Domain::UNIT_TORUS).unwrap();
        let dmin = (3f64.sqrt() / 2.0).sqrt();
        let rc = (3f64.sqrt() / 4.0).sqrt();
        assert!((s.dmin - dmin).abs() < 1e-9, "{}", s.dmin);
        assert!((s.davg - dmin).abs() < 1e-9);
        assert!((s.rc - rc).abs() < 1e-9, "{}", s.rc);
        assert!(s.capacity_std < 1e-9 && s.capacity_max_dev < 1e-9);
        assert_eq!(s.interior, k * k);
    }

    /// A hexagonal lattice tiles a torus of size k·a × 2j·a·√3/2 exactly.
    fn hex(k: usize, rows: usize) -> (Vec<Point>, Domain) {
        let a = 1.0;
        let h = a * 3f64.sqrt() / 2.0;
        let pts = (0..rows)
            .flat_map(|r| (0..k).map(move |c| [(c as f64 + 0.5 * (r % 2) as f64 + 0.25) * a, (r as f64 + 0.5) * h]))
            .collect();
        (pts, Domain { width: k as f64 * a, height: rows as f64 * h, wrap: true })
    }

    #[test]
    fn hexagonal_lattice_is_the_ideal() {
        let (pts, dom) = hex(24, 28);
        let s = spatial_stats(&pts, dom).unwrap();
        assert!((s.dmin - 1.0).abs() < 1e-9, "{}", s.dmin);
        assert!((s.rc - 1.0 / 3f64.sqrt()).abs() < 1e-9, "{}", s.rc);
        assert!((s.boo - 1.0).abs() < 1e-9, "{}", s.boo);
    }

    #[test]
    fn plane_crop_ignores_the_seam() {
        // A 32x32 grid in the plane: the torus would see the same spacing
        // across the seam; the plane must not invent neighbours there, and
        // hull triangles (empty circles reaching outside) must not count.
        let k = 32;
        let pts: Vec<Point> =
            (0..k * k).map(|i| [((i % k) as f64 + 0.5) / k as f64, ((i / k) as f64 + 0.5) / k as f64]).collect();
        let s = spatial_stats(&pts, Domain::UNIT_PLANE).unwrap();
        assert!((s.rc - (3f64.sqrt() / 4.0).sqrt()).abs() < 1e-9);
        assert!(s.interior < k * k && s.interior >= (k - 2) * (k - 2));
        // A crop whose left half is empty: in the plane the hole's circles
        // leave the domain, so rc stays that of the grid.
        let half: Vec<Point> = pts.iter().copied().filter(|p| p[0] > 0.5).collect();
        let t = spatial_stats(&half, Domain::UNIT_PLANE).unwrap();
        let torus = spatial_stats(&half, Domain::UNIT_TORUS).unwrap();
        assert!(torus.rc > 3.0 * t.rc / 2.0f64.sqrt(), "torus sees the hole: {} vs {}", torus.rc, t.rc);
    }
}
