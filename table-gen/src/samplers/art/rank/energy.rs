//! The prefix-energy swap search that refines a ranking (after void-and-cluster).

use super::*;

/// The prefix energy of the child orders on the optimisation torus, and a
/// swap search that lowers it (issue 14: ranking that holds between
/// octaves).
///
/// Level r (1 ≤ r ≤ 14) is the set of every tile's children of rank ≤ r on
/// the torus of `4·period` child cells a side: r + 1 points per tile,
/// spacing s_r = 4/√(r + 1) child cells. Its energy is the Gaussian sum
/// Σ_{i<j} exp(−d²/(2σ_r²)) with σ_r = α·s_r, weighted by 1/(r + 1) so
/// every level counts per point alike. Levels 0 and 15 do not depend on the
/// order (rank 0 holds the parent's point; all 16 children make the full
/// octave), so full octaves and uniform sampling are untouched.
pub struct PrefixEnergy {
    pub(super) side: usize,
    /// Per child cell of the torus: its point, in child-cell units.
    pub(super) pos: Vec<[f64; 2]>,
    /// Per child cell: its rank in its tile's order.
    pub(super) rank: Vec<u8>,
    /// Per pair: the torus tiles it occupies.
    pub(super) tiles_of: Vec<Vec<usize>>,
    /// 1/(32α²): exp(−d²(r+1)/(32α²)) is level r's kernel.
    pub(super) inv: f64,
    /// The narrow term: 1/(32α₂²) and its weight β.
    pub(super) inv2: f64,
    pub(super) beta: f64,
    /// Neighbour box radius per lowest level (cells).
    pub(super) radius: [i64; 16],
    pub(super) period: usize,
    /// Per pair: the pairs with a tile within the kernel's reach of one of
    /// its tiles (itself included), whose swaps a swap of it can change.
    pub(super) near: Vec<Vec<u32>>,
    /// Pairs to visit in the next pass.
    pub(super) dirty: Vec<bool>,
}

/// The kernel of [`PrefixEnergy`] at level r, in units of the level's
/// spacing s_r: a Gaussian of width α·s_r plus β times a narrow one of
/// width α₂·s_r (which repels close pairs, for dmin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kernel {
    /// Width of the wide Gaussian, in spacings.
    pub alpha: f64,
    /// Width of the narrow Gaussian, in spacings.
    pub narrow: f64,
    /// Weight of the narrow Gaussian.
    pub beta: f64,
}

/// The shipped kernel: chosen by the prefix study of issue 14 (wide 0.6
/// spacings for ν_eff, a narrow 0.15 weighted 30 for dmin).
pub const KERNEL: Kernel = Kernel { alpha: 0.6, narrow: 0.15, beta: 30.0 };

/// Swap passes at most (the search stops earlier when a pass makes no swap;
/// the shipped table converges in about ten).
pub const RANK_PASSES: usize = 30;

/// Levels whose membership depends on the order.
pub(super) const LEVELS: std::ops::RangeInclusive<usize> = 1..=14;

impl PrefixEnergy {
    /// The energy of `order` for the tile set (`points` per pair), kernel
    /// width α (σ_r = α·s_r).
    pub fn new(
        env: &Environment,
        points: &[[u32; 2]],
        period: usize,
        order: &[[u8; 16]],
        kernel: Kernel,
    ) -> PrefixEnergy {
        let Kernel { alpha, narrow, beta } = kernel;
        let f = |v: u32| v as f64 / 4_294_967_296.0;
        let side = SUB * period;
        let mut pos = vec![[0.0; 2]; side * side];
        let mut rank = vec![0u8; side * side];
        let mut tiles_of = vec![Vec::new(); points.len()];
        for y in 0..period {
            for x in 0..period {
                let p = env.pair(env.col[x], env.col[y]);
                tiles_of[p].push(y * period + x);
                for (r, &c) in order[p].iter().enumerate() {
                    let (cx, cy) = (c as usize % SUB, c as usize / SUB);
                    let q = points[env.child(p, cx, cy)];
                    let k = (SUB * y + cy) * side + SUB * x + cx;
                    pos[k] = [(SUB * x + cx) as f64 + f(q[0]), (SUB * y + cy) as f64 + f(q[1])];
                    rank[k] = r as u8;
                }
            }
        }
        let inv = 1.0 / (32.0 * alpha * alpha);
        let inv2 = 1.0 / (32.0 * narrow * narrow);
        // Kernel below 10⁻⁴ beyond d² = ln(10⁴)/((r+1)·inv).
        let radius = core::array::from_fn(|r| ((9.21 / ((r + 1) as f64 * inv.min(inv2))).sqrt().ceil() as i64).max(1));
        // Tiles within reach: the widest box, in tiles, plus the tile.
        let reach = (radius[1] as usize).div_ceil(SUB) + 1;
        let pair_at = |x: usize, y: usize| env.pair(env.col[x % period], env.col[y % period]);
        let near = tiles_of
            .iter()
            .map(|tiles| {
                let mut v: Vec<u32> = Vec::new();
                for &t in tiles {
                    let (x, y) = (t % period, t / period);
                    for dy in 0..=2 * reach {
                        for dx in 0..=2 * reach {
                            v.push(pair_at(x + period - reach + dx, y + period - reach + dy) as u32);
                        }
                    }
                }
                v.sort_unstable();
                v.dedup();
                v
            })
            .collect();
        let dirty = vec![true; points.len()];
        PrefixEnergy { side, pos, rank, tiles_of, inv, inv2, beta, radius, period, near, dirty }
    }

    /// The cell of child `c` in torus tile `t`.
    pub(super) fn cell(&self, t: usize, c: u8) -> usize {
        let (x, y) = (t % self.period, t / self.period);
        (SUB * y + c as usize / SUB) * self.side + SUB * x + c as usize % SUB
    }

    /// Squared torus distance between two points in child-cell units.
    pub(super) fn d2(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        torus_d2(self.side as f64, a, b)
    }

    /// Σ over levels lo..=hi of the weighted kernel sum between `at` and the
    /// points of rank ≤ r, skipping the cells in `skip`.
    pub(super) fn point_energy(&self, at: [f64; 2], lo: usize, hi: usize, skip: &[usize]) -> f64 {
        let side = self.side as i64;
        let rad = self.radius[lo];
        let (ci, cj) = (at[0] as i64, at[1] as i64);
        let mut e = 0.0;
        for dj in -rad..=rad {
            let j = (cj + dj).rem_euclid(side) as usize;
            for di in -rad..=rad {
                let k = j * self.side + (ci + di).rem_euclid(side) as usize;
                let rk = self.rank[k] as usize;
                if rk > hi || skip.contains(&k) {
                    continue;
                }
                let d2 = self.d2(at, self.pos[k]);
                let first = rk.max(lo);
                // Outside the box's circle the kernel is below 10⁻⁴ at
                // every level the cell is in.
                if d2 * self.inv * (first + 1) as f64 > 9.21 {
                    continue;
                }
                // The narrow term is below 10⁻⁵ beyond d²·inv₂ = 12.
                let (u, v) =
                    ((-d2 * self.inv).exp(), if d2 * self.inv2 < 12.0 { (-d2 * self.inv2).exp() } else { 0.0 });
                let (mut tu, mut tv) = (u.powi(first as i32 + 1), v.powi(first as i32 + 1));
                for r in first..=hi {
                    e += (tu + self.beta * tv) / (r + 1) as f64;
                    tu *= u;
                    tv *= v;
                }
            }
        }
        e
    }

    /// The weighted kernel between two points over levels lo..=hi.
    pub(super) fn pair_energy(&self, a: [f64; 2], b: [f64; 2], lo: usize, hi: usize) -> f64 {
        let d2 = self.d2(a, b);
        let (u, v) = ((-d2 * self.inv).exp(), (-d2 * self.inv2).exp());
        (lo..=hi).map(|r| (u.powi(r as i32 + 1) + self.beta * v.powi(r as i32 + 1)) / (r + 1) as f64).sum()
    }

    /// The points of level r (ranks ≤ r) on the torus, scaled to [0, 1)².
    pub fn level_points(&self, r: usize) -> Vec<crate::analysis::pointset::Point> {
        let s = self.side as f64;
        self.pos.iter().zip(&self.rank).filter(|(_, &k)| k as usize <= r).map(|(p, _)| [p[0] / s, p[1] / s]).collect()
    }

    /// Total energy (for reports and tests; O(cells · box)).
    pub fn total(&self) -> f64 {
        let mut e = 0.0;
        for (k, &p) in self.pos.iter().enumerate() {
            let rk = self.rank[k] as usize;
            let lo = rk.max(*LEVELS.start());
            if lo <= *LEVELS.end() {
                e += self.point_energy(p, lo, *LEVELS.end(), &[k]);
            }
        }
        e / 2.0
    }

    /// The energy change of swapping ranks a < b of `pair`.
    pub(super) fn delta(&self, pair: usize, order: &[u8; 16], a: usize, b: usize) -> f64 {
        let (lo, hi) = (a, (b - 1).min(*LEVELS.end()));
        let tiles = &self.tiles_of[pair];
        let cells_a: Vec<usize> = tiles.iter().map(|&t| self.cell(t, order[a])).collect();
        let cells_b: Vec<usize> = tiles.iter().map(|&t| self.cell(t, order[b])).collect();
        let skip: Vec<usize> = cells_a.iter().chain(&cells_b).copied().collect();
        let mut d = 0.0;
        for (&ka, &kb) in cells_a.iter().zip(&cells_b) {
            d += self.point_energy(self.pos[kb], lo, hi, &skip) - self.point_energy(self.pos[ka], lo, hi, &skip);
        }
        for i in 0..tiles.len() {
            for j in i + 1..tiles.len() {
                d += self.pair_energy(self.pos[cells_b[i]], self.pos[cells_b[j]], lo, hi)
                    - self.pair_energy(self.pos[cells_a[i]], self.pos[cells_a[j]], lo, hi);
            }
        }
        d
    }

    /// One pass of the swap search: every pair whose neighbourhood changed
    /// since its last visit (all, in the first pass), every swap of two
    /// ranks 1 ≤ a < b ≤ 15 that lowers the energy, in a fixed order (so
    /// the result is deterministic). Returns the swaps made and the energy
    /// change.
    pub fn pass(&mut self, order: &mut [[u8; 16]]) -> (usize, f64) {
        let (mut swaps, mut gain) = (0, 0.0);
        for (pair, o) in order.iter_mut().enumerate() {
            // Pairs whose neighbourhood has not changed since their last
            // visit found no improving swap then and would find none now.
            if self.tiles_of[pair].is_empty() || !std::mem::take(&mut self.dirty[pair]) {
                continue;
            }
            for a in 1..15 {
                for b in a + 1..16 {
                    let d = self.delta(pair, o, a, b);
                    if d < -1e-12 {
                        for &t in &self.tiles_of[pair] {
                            let (ka, kb) = (self.cell(t, o[a]), self.cell(t, o[b]));
                            self.rank[ka] = b as u8;
                            self.rank[kb] = a as u8;
                        }
                        o.swap(a, b);
                        for &q in &self.near[pair] {
                            self.dirty[q as usize] = true;
                        }
                        swaps += 1;
                        gain += d;
                    }
                }
            }
        }
        (swaps, gain)
    }
}

/// Ranking refined by [`PrefixEnergy`]: [`rank_on_torus`], then swap
/// passes until one makes no swap or `passes` are done; `progress(pass,
/// swaps)` after each.
pub fn rank_refined(
    env: &Environment,
    points: &[[u32; 2]],
    period: usize,
    kernel: Kernel,
    passes: usize,
    mut progress: impl FnMut(usize, usize),
) -> Vec<[u8; 16]> {
    let mut order = rank_on_torus(env, points, period);
    let mut energy = PrefixEnergy::new(env, points, period, &order, kernel);
    for pass in 0..passes {
        let (swaps, _) = energy.pass(&mut order);
        progress(pass + 1, swaps);
        if swaps == 0 {
            break;
        }
    }
    order
}
