//! Exact star discrepancy and L2-star discrepancy in the unit square.
//!
//! D* = sup over anchored boxes `[0,a)×[0,b)` of |#points/n − ab|. The supremum
//! is attained at critical boxes whose corners take coordinates of the points
//! (or 1): the "too empty" side on open boxes, the "too full" side on closed
//! ones. The sweep below visits every critical box in O(n²) time and O(n)
//! memory, in parallel over slabs of x; [`star_discrepancy_brute`] is the
//! O(n³) definition it is tested against.

use crate::analysis::pointset::Point;
use rayon::prelude::*;

/// Orders of the points: `by_x` lists indices in x order; `y_rank[i]` is the
/// position of point `i` in y order, whose coordinates `y_sorted` holds.
struct Ranks {
    by_x: Vec<usize>,
    y_rank: Vec<usize>,
    y_sorted: Vec<f64>,
}

fn ranks(points: &[Point]) -> Ranks {
    let n = points.len();
    let mut by_x: Vec<usize> = (0..n).collect();
    by_x.sort_by(|&a, &b| points[a][0].total_cmp(&points[b][0]));
    let mut by_y: Vec<usize> = (0..n).collect();
    by_y.sort_by(|&a, &b| points[a][1].total_cmp(&points[b][1]));
    let mut y_rank = vec![0; n];
    for (r, &i) in by_y.iter().enumerate() {
        y_rank[i] = r;
    }
    let y_sorted = by_y.iter().map(|&i| points[i][1]).collect();
    Ranks { by_x, y_rank, y_sorted }
}

/// Exact star discrepancy of `points` in `[0,1)²`; 0 for an empty set.
pub fn star_discrepancy(points: &[Point]) -> f64 {
    let n = points.len();
    if n == 0 {
        return 0.0;
    }
    let r = ranks(points);
    let inv_n = 1.0 / n as f64;
    // Groups of equal x: the open box at a = x excludes the whole group,
    // the closed one includes it.
    let mut groups: Vec<(usize, usize)> = Vec::new();
    let mut s = 0;
    while s < n {
        let a = points[r.by_x[s]][0];
        let mut e = s + 1;
        while e < n && points[r.by_x[e]][0] == a {
            e += 1;
        }
        groups.push((s, e));
        s = e;
    }
    let slabs = (rayon::current_num_threads() * 4).max(1);
    let per = groups.len().div_ceil(slabs).max(1);
    let worst = groups
        .par_chunks(per)
        .map(|chunk| {
            // 0: x beyond a; 1: x < a (in the open box); 2: x == a (this group).
            let mut state = vec![0u8; n];
            for &i in &r.by_x[..chunk[0].0] {
                state[r.y_rank[i]] = 1;
            }
            let mut worst = 0.0f64;
            for &(s, e) in chunk {
                let a = points[r.by_x[s]][0];
                for &i in &r.by_x[s..e] {
                    state[r.y_rank[i]] = 2;
                }
                let (mut before_count, mut after_count) = (0usize, 0usize);
                for (k, &st) in state.iter().enumerate() {
                    if st == 0 {
                        continue;
                    }
                    let y = r.y_sorted[k];
                    if st == 1 {
                        // Open box [0,a)×[0,y): counts earlier points only.
                        worst = worst.max(a * y - before_count as f64 * inv_n);
                        before_count += 1;
                    }
                    after_count += 1;
                    // Closed box [0,a]×[0,y]; ties in y are covered at the
                    // last member of the tie, where the count is largest.
                    worst = worst.max(after_count as f64 * inv_n - a * y);
                }
                // b = 1: everything with x < a lies in [0,a)×[0,1).
                worst = worst.max(a - before_count as f64 * inv_n);
                for &i in &r.by_x[s..e] {
                    state[r.y_rank[i]] = 1;
                }
            }
            worst
        })
        .reduce(|| 0.0, f64::max);
    // a = 1: the open box [0,1)×[0,b) for every b, and b = 1 (deviation 0).
    let mut tail = 0.0f64;
    for (k, &y) in r.y_sorted.iter().enumerate() {
        tail = tail.max(y - k as f64 * inv_n);
    }
    worst.max(tail)
}

/// Star discrepancy straight from the definition over all critical boxes,
/// O(n³): the reference the fast sweep is tested against.
pub fn star_discrepancy_brute(points: &[Point]) -> f64 {
    let n = points.len() as f64;
    let mut xs: Vec<f64> = points.iter().map(|p| p[0]).chain([1.0]).collect();
    let mut ys: Vec<f64> = points.iter().map(|p| p[1]).chain([1.0]).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let mut worst = 0.0f64;
    for &a in &xs {
        for &b in &ys {
            let open = points.iter().filter(|p| p[0] < a && p[1] < b).count() as f64;
            let closed = points.iter().filter(|p| p[0] <= a && p[1] <= b).count() as f64;
            worst = worst.max(a * b - open / n).max(closed / n - a * b);
        }
    }
    worst
}

/// Fenwick tree over y ranks holding counts and sums of `1 - y`.
struct Fenwick {
    count: Vec<f64>,
    sum: Vec<f64>,
}

impl Fenwick {
    fn new(n: usize) -> Fenwick {
        Fenwick { count: vec![0.0; n + 1], sum: vec![0.0; n + 1] }
    }
    fn add(&mut self, at: usize, v: f64) {
        let mut i = at + 1;
        while i < self.count.len() {
            self.count[i] += 1.0;
            self.sum[i] += v;
            i += i & i.wrapping_neg();
        }
    }
    /// (count, sum) over ranks `0..=at`.
    fn prefix(&self, at: usize) -> (f64, f64) {
        let (mut c, mut s) = (0.0, 0.0);
        let mut i = at + 1;
        while i > 0 {
            c += self.count[i];
            s += self.sum[i];
            i -= i & i.wrapping_neg();
        }
        (c, s)
    }
}

/// L2-star discrepancy by Warnock's formula, in O(n log n): the pair sum
/// Σ (1 − max xᵢxⱼ)(1 − max yᵢyⱼ) is accumulated in x order with a Fenwick
/// tree over y ranks instead of the O(n²) double loop.
pub fn l2_star_discrepancy(points: &[Point]) -> f64 {
    let n = points.len();
    if n == 0 {
        return 0.0;
    }
    let r = ranks(points);
    let nf = n as f64;
    let single: f64 = points.iter().map(|p| (1.0 - p[0] * p[0]) * (1.0 - p[1] * p[1]) / 4.0).sum();
    let mut tree = Fenwick::new(n);
    let mut total_sum = 0.0;
    let mut pairs = 0.0;
    for &i in &r.by_x {
        let [x, y] = points[i];
        let k = r.y_rank[i];
        // Earlier points j have x_j <= x, so max(x_i, x_j) = x.
        let (c_le, _) = tree.prefix(k);
        let s_gt = total_sum - tree.prefix(k).1;
        // Ties in y: ranks below k with equal y still give max = y.
        let inner = c_le * (1.0 - y) + s_gt;
        pairs += 2.0 * (1.0 - x) * inner + (1.0 - x) * (1.0 - y);
        tree.add(k, 1.0 - y);
        total_sum += 1.0 - y;
    }
    (1.0 / 9.0 - 2.0 / nf * single + pairs / (nf * nf)).max(0.0).sqrt()
}

/// Warnock's formula with the plain O(n²) double sum, for tests.
pub fn l2_star_brute(points: &[Point]) -> f64 {
    let nf = points.len() as f64;
    let single: f64 = points.iter().map(|p| (1.0 - p[0] * p[0]) * (1.0 - p[1] * p[1]) / 4.0).sum();
    let mut pairs = 0.0;
    for p in points {
        for q in points {
            pairs += (1.0 - p[0].max(q[0])) * (1.0 - p[1].max(q[1]));
        }
    }
    (1.0 / 9.0 - 2.0 / nf * single + pairs / (nf * nf)).max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn hammersley(m: u32) -> Vec<Point> {
        let n = 1u32 << m;
        (0..n).map(|i| [i as f64 / n as f64, bluegrid::parts::to_f64(i.reverse_bits())]).collect()
    }

    #[test]
    fn hammersley_matches_closed_form() {
        // Base-2 Hammersley, N = 2^m: N·D* = m/3 + 13/9 − (−1)^m·4/(9·2^m).
        for m in 2..=14u32 {
            let n = (1u64 << m) as f64;
            let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
            let expected = (m as f64 / 3.0 + 13.0 / 9.0 - sign * 4.0 / (9.0 * n)) / n;
            let got = star_discrepancy(&hammersley(m));
            assert!((got - expected).abs() < 1e-12, "m={m}: {got} vs {expected}");
        }
    }

    #[test]
    fn p_vdc_32x32_matches_thesis() {
        // Thesis Eq. 4.5 and Fig. 4.5 (m = 1): D* = 0.004665374756.
        let k = 32u32;
        let pts: Vec<Point> = (0..k)
            .flat_map(|y| (0..k).map(move |x| (x, y)))
            .map(|(x, y)| {
                let fx = (x as f64 + bluegrid::parts::to_f64(y.reverse_bits())) / k as f64;
                let fy = (y as f64 + bluegrid::parts::to_f64(x.reverse_bits())) / k as f64;
                [fx, fy]
            })
            .collect();
        let d = star_discrepancy(&pts);
        assert!((d - 0.004665374756).abs() < 5e-13, "{d}");
    }

    #[test]
    fn sweep_equals_brute_force_with_ties() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        for trial in 0..60 {
            let n = 1 + trial % 40;
            // Coarse coordinates force ties in x, in y and whole duplicates.
            let levels = if trial % 2 == 0 { 8.0 } else { 1e9 };
            let pts: Vec<Point> = (0..n)
                .map(|_| {
                    let x: f64 = (rng.random::<f64>() * levels).floor() / levels;
                    let y: f64 = (rng.random::<f64>() * levels).floor() / levels;
                    [x, y]
                })
                .collect();
            let fast = star_discrepancy(&pts);
            let slow = star_discrepancy_brute(&pts);
            assert!((fast - slow).abs() < 1e-12, "trial {trial}: {fast} vs {slow}");
            let l2 = l2_star_discrepancy(&pts);
            let l2b = l2_star_brute(&pts);
            assert!((l2 - l2b).abs() < 1e-9, "trial {trial}: {l2} vs {l2b}");
        }
    }

    #[test]
    fn single_point_at_origin() {
        // One point at 0: the closed box [0,0]² holds it, deviation 1.
        assert!((star_discrepancy(&[[0.0, 0.0]]) - 1.0).abs() < 1e-15);
        assert_eq!(star_discrepancy(&[]), 0.0);
    }
}
