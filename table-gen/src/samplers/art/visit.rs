//! The visit orders between octaves (issue 14): per ID pair and per step
//! j → j + 1 samples per cell, the order in which its 16 children take
//! their (j + 1)-th sample, optimised on a two-level torus.
//!
//! Between octaves 16ᵏ·j and 16ᵏ·(j + 1) every depth-k cell holds its j
//! first-ranked children and the first cells in visit order one more. With
//! the child order as visit order (as the thesis has it), which cells get the
//! extra is itself a prefix of the child order, set for the cells' own
//! points: at 10,000 samples that pattern has ν_eff 0.51 and the extras
//! alone 0.22, so the whole set falls to 0.30. Visit orders of their own,
//! chosen for where the extras land among the samples already there, lift
//! it without touching constant densities, full octaves or uniform sampling.
//! One order shared by all steps trades them against each other, so each
//! step gets its own.

use super::*;
use rayon::prelude::*;

/// The visit-order energy on the two-level torus of a `period` torus of
/// parent tiles: their 4·period children, and those children's children
/// (the grandchildren, `16·period` cells a side), each at its point.
///
/// Level (j, m) (j in the energy's `levels`, 1 ≤ m ≤ 15) holds every
/// child's j first-ranked grandchildren and the rank-j grandchild of each
/// child whose visit rank in its parent is below m: j + m/16 points per child, spacing
/// s = 4/√(j + m/16) cells. Its energy is the kernel sum of
/// [`PrefixEnergy`] with σ = α·s (plus β times a narrow one), weighted by
/// 1/(j + m/16).
pub struct VisitEnergy {
    side: usize,
    /// Per grandchild cell: its point, in grandchild-cell units.
    pos: Vec<[f64; 2]>,
    /// Per grandchild cell: its rank in its child tile's child order.
    rank: Vec<u8>,
    /// Per child tile (row-major, `4·period` a side): its visit rank.
    visit: Vec<u8>,
    /// Per child tile: its grandchild cells by rank.
    by_rank: Vec<[u32; 16]>,
    /// Per pair: the parent tiles it occupies.
    tiles_of: Vec<Vec<usize>>,
    /// The kernel's 1/(32α²), 1/(32α₂²) and β, as in [`PrefixEnergy`].
    inv: f64,
    inv2: f64,
    beta: f64,
    /// Box radius (cells) per j.
    radius: [i64; 16],
    period: usize,
    /// Per pair: the pairs with a parent tile next to one of its own.
    near: Vec<Vec<u32>>,
    dirty: Vec<bool>,
    /// The levels j this energy sums.
    levels: std::ops::RangeInclusive<usize>,
}

/// Swap passes of the visit-order search at most.
pub const VISIT_PASSES: usize = 12;

impl VisitEnergy {
    /// The energy of `visit` (per pair, its children in visit order) for
    /// the tile set's points and child orders.
    pub fn new(
        env: &Environment,
        points: &[[u32; 2]],
        order: &[[u8; 16]],
        period: usize,
        visit: &[[u8; 16]],
        kernel: Kernel,
        levels: std::ops::RangeInclusive<usize>,
    ) -> VisitEnergy {
        let Kernel { alpha, narrow, beta } = kernel;
        let f = |v: u32| v as f64 / 4_294_967_296.0;
        let kids = SUB * period;
        let side = SUB * kids;
        let mut pos = vec![[0.0; 2]; side * side];
        let mut rank = vec![0u8; side * side];
        let mut vis = vec![0u8; kids * kids];
        let mut by_rank = vec![[0u32; 16]; kids * kids];
        let mut tiles_of = vec![Vec::new(); points.len()];
        for py in 0..period {
            for px in 0..period {
                let p = env.pair(env.col[px], env.col[py]);
                tiles_of[p].push(py * period + px);
                for (v, &c) in visit[p].iter().enumerate() {
                    let (cx, cy) = (c as usize % SUB, c as usize / SUB);
                    let (x, y) = (SUB * px + cx, SUB * py + cy);
                    vis[y * kids + x] = v as u8;
                    let q = env.child(p, cx, cy);
                    for (r, &g) in order[q].iter().enumerate() {
                        let (gx, gy) = (g as usize % SUB, g as usize / SUB);
                        let pt = points[env.child(q, gx, gy)];
                        let k = (SUB * y + gy) * side + SUB * x + gx;
                        pos[k] = [(SUB * x + gx) as f64 + f(pt[0]), (SUB * y + gy) as f64 + f(pt[1])];
                        rank[k] = r as u8;
                        by_rank[y * kids + x][r] = k as u32;
                    }
                }
            }
        }
        let inv = 1.0 / (32.0 * alpha * alpha);
        let inv2 = 1.0 / (32.0 * narrow * narrow);
        let radius = core::array::from_fn(|j| ((9.21 / (j.max(1) as f64 * inv.min(inv2))).sqrt().ceil() as i64).max(1));
        let near = tiles_of
            .iter()
            .map(|tiles| {
                let mut v: Vec<u32> = Vec::new();
                for &t in tiles {
                    let (x, y) = (t % period, t / period);
                    for dy in 0..3 {
                        for dx in 0..3 {
                            let (nx, ny) = ((x + period + dx - 1) % period, (y + period + dy - 1) % period);
                            v.push(env.pair(env.col[nx], env.col[ny]) as u32);
                        }
                    }
                }
                v.sort_unstable();
                v.dedup();
                v
            })
            .collect();
        let dirty = vec![true; points.len()];
        VisitEnergy {
            side,
            pos,
            rank,
            visit: vis,
            by_rank,
            tiles_of,
            inv,
            inv2,
            beta,
            radius,
            period,
            near,
            dirty,
            levels,
        }
    }

    /// The child tile of parent tile `t` at child cell `c`.
    fn kid(&self, t: usize, c: u8) -> usize {
        let kids = SUB * self.period;
        let (x, y) = (SUB * (t % self.period) + c as usize % SUB, SUB * (t / self.period) + c as usize / SUB);
        y * kids + x
    }

    /// Squared torus distance in grandchild-cell units.
    fn d2(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        torus_d2(self.side as f64, a, b)
    }

    /// Σ over m in lo < m ≤ hi of level (j, m)'s weighted kernel between `at`
    /// and the level's points near it, skipping the cells in `skip`.
    fn point_energy(&self, at: [f64; 2], j: usize, lo: usize, hi: usize, skip: &[u32]) -> f64 {
        let side = self.side as i64;
        let kids = self.side / SUB;
        let rad = self.radius[j];
        let (ci, cj) = (at[0] as i64, at[1] as i64);
        let mut e = 0.0;
        for dj in -rad..=rad {
            let y = (cj + dj).rem_euclid(side) as usize;
            for di in -rad..=rad {
                let x = (ci + di).rem_euclid(side) as usize;
                let k = y * self.side + x;
                let rk = self.rank[k] as usize;
                // Base points are in every level; a rank-j point from the
                // level past its child's visit rank.
                let first = match rk.cmp(&j) {
                    std::cmp::Ordering::Less => lo,
                    std::cmp::Ordering::Equal => lo.max(self.visit[(y / SUB) * kids + x / SUB] as usize),
                    std::cmp::Ordering::Greater => continue,
                };
                if first >= hi || skip.contains(&(k as u32)) {
                    continue;
                }
                e += self.pair_energy(at, self.pos[k], j, first, hi);
            }
        }
        e
    }

    /// The weighted kernel between two points over levels (j, m),
    /// lo < m ≤ hi.
    fn pair_energy(&self, a: [f64; 2], b: [f64; 2], j: usize, lo: usize, hi: usize) -> f64 {
        let d2 = self.d2(a, b);
        let n0 = j as f64 + (lo + 1) as f64 / 16.0;
        if d2 * self.inv * n0 > 9.21 {
            return 0.0;
        }
        let (mut u, du) = ((-d2 * self.inv * n0).exp(), (-d2 * self.inv / 16.0).exp());
        let narrow = d2 * self.inv2 * n0 < 12.0;
        let (mut v, dv) =
            if narrow { ((-d2 * self.inv2 * n0).exp(), (-d2 * self.inv2 / 16.0).exp()) } else { (0.0, 0.0) };
        let mut e = 0.0;
        let mut n = n0;
        for _ in lo..hi {
            e += (u + self.beta * v) / n;
            u *= du;
            v *= dv;
            n += 1.0 / 16.0;
        }
        e
    }

    /// Total energy over every level (for tests; O(cells · box · 15)).
    pub fn total(&self) -> f64 {
        let kids = self.side / SUB;
        let mut e = 0.0;
        for (k, &at) in self.pos.iter().enumerate() {
            let rk = self.rank[k] as usize;
            let t = self.visit[(k / self.side / SUB) * kids + (k % self.side) / SUB] as usize;
            for j in self.levels.clone().filter(|&j| j >= rk) {
                let first = if rk < j { 0 } else { t };
                e += self.point_energy(at, j, first, 15, &[k as u32]);
            }
        }
        e / 2.0
    }

    /// Whether no swap of `pair`'s visit ranks lowers the energy.
    pub fn is_local_minimum(&self, pair: usize, visit: &[u8; 16]) -> bool {
        (0..15).all(|a| (a + 1..16).all(|b| self.delta(pair, visit, a, b) >= -1e-12))
    }

    /// The energy change of swapping visit ranks a < b of `pair`.
    fn delta(&self, pair: usize, visit: &[u8; 16], a: usize, b: usize) -> f64 {
        let tiles = &self.tiles_of[pair];
        let ka: Vec<usize> = tiles.iter().map(|&t| self.kid(t, visit[a])).collect();
        let kb: Vec<usize> = tiles.iter().map(|&t| self.kid(t, visit[b])).collect();
        // One level j per task, summed in a fixed order: deterministic.
        let per_level: Vec<f64> = self
            .levels
            .clone()
            .into_par_iter()
            .map(|j| {
                let mut d = 0.0;
                let ca: Vec<u32> = ka.iter().map(|&k| self.by_rank[k][j]).collect();
                let cb: Vec<u32> = kb.iter().map(|&k| self.by_rank[k][j]).collect();
                let skip: Vec<u32> = ca.iter().chain(&cb).copied().collect();
                for (&xa, &xb) in ca.iter().zip(&cb) {
                    d += self.point_energy(self.pos[xb as usize], j, a, b, &skip)
                        - self.point_energy(self.pos[xa as usize], j, a, b, &skip);
                }
                for i in 0..ca.len() {
                    for k in i + 1..ca.len() {
                        let p = |c: &[u32], i: usize| self.pos[c[i] as usize];
                        d += self.pair_energy(p(&cb, i), p(&cb, k), j, a, b)
                            - self.pair_energy(p(&ca, i), p(&ca, k), j, a, b);
                    }
                }
                d
            })
            .collect();
        per_level.iter().sum()
    }

    /// One pass of the swap search over every pair whose neighbourhood
    /// changed since its last visit: every swap of two visit ranks that
    /// lowers the energy, in a fixed order. Returns the swaps made.
    pub fn pass(&mut self, visit: &mut [[u8; 16]]) -> usize {
        let mut swaps = 0;
        for (pair, o) in visit.iter_mut().enumerate() {
            if self.tiles_of[pair].is_empty() || !std::mem::take(&mut self.dirty[pair]) {
                continue;
            }
            for a in 0..15 {
                for b in a + 1..16 {
                    if self.delta(pair, o, a, b) < -1e-12 {
                        for &t in &self.tiles_of[pair] {
                            let (ka, kb) = (self.kid(t, o[a]), self.kid(t, o[b]));
                            self.visit[ka] = b as u8;
                            self.visit[kb] = a as u8;
                        }
                        o.swap(a, b);
                        for &q in &self.near[pair] {
                            self.dirty[q as usize] = true;
                        }
                        swaps += 1;
                    }
                }
            }
        }
        swaps
    }
}

/// Visit orders of the shipped tables: one per j for the first
/// `VISIT_LEVELS − 1` steps between octaves (1 → 2, 2 → 3, … samples per
/// cell), the last for every later step.
pub const VISIT_LEVELS: usize = 15;

/// The levels j that visit order ℓ (0-based) of `levels` orders serves.
pub fn visit_levels(l: usize, levels: usize) -> std::ops::RangeInclusive<usize> {
    if l + 1 < levels {
        l + 1..=l + 1
    } else {
        l + 1..=15
    }
}

/// The visit orders (`levels` of them, 1..=15; order ℓ serves
/// [`visit_levels`]): each starts from the child order and takes swap
/// passes of its [`VisitEnergy`] until one makes no swap or `passes` are
/// done. The orders are independent and optimised in parallel;
/// `progress(order, pass, swaps)` after each pass.
#[allow(clippy::too_many_arguments)]
pub fn visit_orders(
    env: &Environment,
    points: &[[u32; 2]],
    order: &[[u8; 16]],
    period: usize,
    kernel: Kernel,
    levels: usize,
    passes: usize,
    progress: impl Fn(usize, usize, usize) + Sync,
) -> Vec<Vec<[u8; 16]>> {
    (0..levels.clamp(1, 15))
        .into_par_iter()
        .map(|l| {
            let mut visit = order.to_vec();
            let mut energy =
                VisitEnergy::new(env, points, order, period, &visit, kernel, visit_levels(l, levels.clamp(1, 15)));
            for pass in 0..passes {
                let swaps = energy.pass(&mut visit);
                progress(l, pass + 1, swaps);
                if swaps == 0 {
                    break;
                }
            }
            visit
        })
        .collect()
}
