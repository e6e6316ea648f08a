//! The Delaunay measures against brute force.

use super::*;

fn grid(k: usize) -> Vec<Point> {
    (0..k * k).map(|i| [((i % k) as f64 + 0.5) / k as f64, ((i / k) as f64 + 0.5) / k as f64]).collect()
}

#[test]
fn torus_invariants_on_jittered_set() {
    let pts = crate::analysis::peers::jitter(24 * 24, 11).unwrap();
    let m = Mesh::build(&pts, Domain::UNIT_TORUS).unwrap();
    assert_torus_invariants(&pts, &m);
}

/// Degrees sum to 6n, adjacency is symmetric with opposite offsets equal
/// to the wrapped displacement, cells tile the torus, and every edge is
/// locally Delaunay (the opposite corners see it at angles summing ≤ π).
fn assert_torus_invariants(pts: &[Point], m: &Mesh) {
    let n = pts.len();
    let degrees: usize = m.stars.iter().map(|s| s.neighbours.len()).sum();
    assert_eq!(degrees, 6 * n, "Euler on a torus: average degree 6");
    let area: f64 = m.stars.iter().map(Star::voronoi_area).sum();
    assert!((area - 1.0).abs() < 1e-9, "Voronoi cells tile the torus: {area}");
    for (i, s) in m.stars.iter().enumerate() {
        let k = s.offsets.len();
        for (j, (&nb, off)) in s.neighbours.iter().zip(&s.offsets).enumerate() {
            let d = Domain::UNIT_TORUS.delta(pts[i], pts[nb as usize]);
            assert!((d[0] - off[0]).abs() < 1e-12 && (d[1] - off[1]).abs() < 1e-12, "offset wraps");
            let back = &m.stars[nb as usize];
            let found = back
                .neighbours
                .iter()
                .zip(&back.offsets)
                .any(|(&b, o)| b as usize == i && (o[0] + off[0]).abs() < 1e-12 && (o[1] + off[1]).abs() < 1e-12);
            assert!(found, "edge {i}-{nb} is seen from both ends");
            // Opposite corners of edge (i, nb): neighbours j-1 and j+1.
            let (a, b) = (s.offsets[(j + k - 1) % k], s.offsets[(j + 1) % k]);
            let angle = |p: Point, q: Point, r: Point| {
                let (u, v) = ([q[0] - p[0], q[1] - p[1]], [r[0] - p[0], r[1] - p[1]]);
                (u[0] * v[1] - u[1] * v[0]).abs().atan2(u[0] * v[0] + u[1] * v[1])
            };
            let sum = angle(a, [0.0, 0.0], *off) + angle(b, [0.0, 0.0], *off);
            assert!(sum <= std::f64::consts::PI + 1e-9, "edge {i}-{nb} is locally Delaunay: {sum}");
        }
    }
}

#[test]
fn torus_invariants_on_degenerate_grid() {
    // Every quad is cocircular: the canonical window must still give one
    // consistent triangulation.
    let k = 16;
    let pts = grid(k);
    let m = Mesh::build(&pts, Domain::UNIT_TORUS).unwrap();
    assert_torus_invariants(&pts, &m);
    for s in &m.stars {
        assert!((s.voronoi_area() - 1.0 / (k * k) as f64).abs() < 1e-12);
    }
}

#[test]
fn rejects_duplicates_and_too_few() {
    assert_eq!(Mesh::build(&[[0.1, 0.1], [0.2, 0.2]], Domain::UNIT_TORUS).unwrap_err(), MeshError::TooFew(2));
    let pts = [[0.1, 0.1], [0.5, 0.2], [0.1, 0.1], [0.7, 0.9]];
    assert_eq!(Mesh::build(&pts, Domain::UNIT_TORUS).unwrap_err(), MeshError::Duplicate(0, 2));
}

#[test]
fn sparse_sets_grow_the_margin() {
    // Three points leave huge empty circles: the margin must grow to 1.
    let pts = [[0.1, 0.1], [0.6, 0.3], [0.3, 0.8]];
    let m = Mesh::build(&pts, Domain::UNIT_TORUS).unwrap();
    let area: f64 = m.stars.iter().map(Star::voronoi_area).sum();
    assert!((area - 1.0).abs() < 1e-9, "{area}");
}
