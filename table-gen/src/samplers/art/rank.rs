//! Ranking (§5.6): the child orders of every ID pair by void-and-cluster on
//! the torus, and the table file with its reader.

use super::*;

/// Ranking (§5.6) on the whole optimisation torus, void-and-cluster style:
/// rank 0 of every pair is the child holding its point; then rank by rank,
/// each pair (in a fixed order) takes the unchosen child whose point, in
/// every tile of that pair, lies farthest from all points chosen so far on
/// the torus — so partial octaves are spread across tile borders too.
pub fn rank_on_torus(env: &Environment, points: &[[u32; 2]], period: usize) -> Vec<[u8; 16]> {
    let f = |v: u32| v as f64 / 4_294_967_296.0;
    let side = SUB * period;
    let pairs = points.len();
    let mut tiles_of = vec![Vec::new(); pairs];
    for y in 0..period {
        for x in 0..period {
            tiles_of[env.pair(env.col[x], env.col[y])].push((x, y));
        }
    }
    // Child point of tile (x, y), cell c, in child-cell units of the torus.
    let child_at = |p: usize, x: usize, y: usize, c: usize| {
        let (cx, cy) = (c % SUB, c / SUB);
        let q = points[env.child(p, cx, cy)];
        [(SUB * x + cx) as f64 + f(q[0]), (SUB * y + cy) as f64 + f(q[1])]
    };
    let mut grid: Vec<Option<[f64; 2]>> = vec![None; side * side];
    let put = |grid: &mut Vec<Option<[f64; 2]>>, q: [f64; 2]| {
        let (i, j) = ((q[0] as usize) % side, (q[1] as usize) % side);
        grid[j * side + i] = Some(q);
    };
    let nearest = |grid: &[Option<[f64; 2]>], q: [f64; 2], radius: i64| {
        let (ci, cj) = (q[0] as i64, q[1] as i64);
        let mut best = f64::INFINITY;
        for dj in -radius..=radius {
            for di in -radius..=radius {
                let (i, j) = ((ci + di).rem_euclid(side as i64) as usize, (cj + dj).rem_euclid(side as i64) as usize);
                if let Some(o) = grid[j * side + i] {
                    let half = side as f64 / 2.0;
                    let wrap = |d: f64| {
                        if d > half {
                            d - side as f64
                        } else if d < -half {
                            d + side as f64
                        } else {
                            d
                        }
                    };
                    let (dx, dy) = (wrap(o[0] - q[0]), wrap(o[1] - q[1]));
                    best = best.min(dx * dx + dy * dy);
                }
            }
        }
        best
    };
    let mut order: Vec<Vec<usize>> =
        (0..pairs).map(|p| vec![(points[p][1] >> 30) as usize * SUB + (points[p][0] >> 30) as usize]).collect();
    for p in 0..pairs {
        for &(x, y) in &tiles_of[p] {
            put(&mut grid, child_at(p, x, y, order[p][0]));
        }
    }
    for r in 1..16 {
        // Points chosen so far are about 4/√r child cells apart.
        let radius = (8.0 / (r as f64).sqrt()).ceil() as i64 + 1;
        for p in 0..pairs {
            let mut best = (f64::NEG_INFINITY, 0);
            for c in (0..16).filter(|c| !order[p].contains(c)) {
                let score = tiles_of[p]
                    .iter()
                    .map(|&(x, y)| nearest(&grid, child_at(p, x, y, c), radius))
                    .fold(f64::INFINITY, f64::min);
                if score > best.0 {
                    best = (score, c);
                }
            }
            order[p].push(best.1);
            for &(x, y) in &tiles_of[p] {
                put(&mut grid, child_at(p, x, y, best.1));
            }
        }
    }
    order
        .into_iter()
        .map(|o| {
            let mut out = [0u8; 16];
            for (slot, c) in out.iter_mut().zip(o) {
                *slot = c as u8;
            }
            out
        })
        .collect()
}

/// Squared distance on a torus of side `s` (what both swap searches use).
pub(super) fn torus_d2(s: f64, a: [f64; 2], b: [f64; 2]) -> f64 {
    let w = |d: f64| {
        let d = d.abs() % s;
        d.min(s - d)
    };
    let (dx, dy) = (w(a[0] - b[0]), w(a[1] - b[1]));
    dx * dx + dy * dy
}

/// Packs a child order into a `u64`, rank r in nibble r.
pub fn pack_order(order: &[u8; 16]) -> u64 {
    order.iter().enumerate().fold(0u64, |acc, (r, &c)| acc | ((c as u64 & 15) << (4 * r)))
}

/// Encodes a tile set as `tables/art-<profile>.bin`, with the measures of
/// the optimised torus as parameters.
pub fn encode(
    t: &TileSet,
    profile: &str,
    iterations: usize,
    seed: u64,
    reference: &crate::analysis::eval::Quality,
) -> Result<Vec<u8>, String> {
    use crate::table::format::{self, Array, Param, SamplerKind};
    let n = t.env.per_axis() as u32;
    let table = column_id_table(&t.env.ids)?;
    let flat_table: Vec<u8> = table.iter().flatten().copied().collect();
    let kids: Vec<u8> = t.env.kids.iter().flatten().map(|&k| k as u8).collect();
    let points: Vec<u32> = t.points.iter().flatten().copied().collect();
    let order: Vec<u64> = t.order.iter().map(pack_order).collect();
    let visit: Vec<u64> = t.visit.iter().flatten().map(pack_order).collect();
    let params = vec![
        Param { name: "n".into(), value: t.env.ids.n as i64 },
        Param { name: "ids".into(), value: n as i64 },
        Param { name: "period".into(), value: t.env.col.len() as i64 },
        Param { name: "iterations".into(), value: iterations as i64 },
        Param { name: "seed".into(), value: seed as i64 },
        Param { name: "reference_dmin_e4".into(), value: (reference.dmin * 1e4).round() as i64 },
        Param { name: "reference_nu_eff_e4".into(), value: (reference.nu_eff * 1e4).round() as i64 },
    ];
    let torus: Vec<u8> = t.env.col.iter().map(|&c| c as u8).collect();
    let arrays = vec![
        Array::from_u8("column_ids", vec![32, 4], &flat_table),
        Array::from_u8("torus_ids", vec![torus.len() as u32], &torus),
        Array::from_u8("kids", vec![n, SUB as u32], &kids),
        Array::from_u32("points", vec![n * n, 2], &points),
        Array::from_u64("order", vec![n * n], &order),
        Array::from_u64("visit", vec![t.visit.len() as u32, n * n], &visit),
    ];
    format::encode(SamplerKind::Art, profile, params, arrays).map_err(|e| e.to_string())
}

/// The arrays of a decoded ART table, owned, ready to lend to [`Art::new`].
#[derive(Clone, Debug)]
pub struct Loaded {
    /// 32×4 column-ID table.
    pub column_ids: Vec<u8>,
    /// N×4 child IDs.
    pub kids: Vec<u8>,
    /// N²×2 points.
    pub points: Vec<u32>,
    /// N² child orders.
    pub order: Vec<u64>,
    /// L·N² visit orders (L = 1..=15; order ℓ of pair p at ℓ·N² + p).
    pub visit: Vec<u64>,
    /// Column IDs of the periodic optimisation torus.
    pub torus_ids: Vec<u8>,
    /// dmin and ν_eff of the optimised torus.
    pub reference: (f64, f64),
    /// The file's header checksum (what `art-postopt` records as its base).
    pub checksum: u64,
}

impl Loaded {
    /// Reads `tables/art-<profile>.bin` of the workspace.
    pub fn from_profile(profile: &str) -> Result<Loaded, String> {
        Loaded::from_table(crate::table::shipped_table(&format!("art-{profile}"))?)
    }

    /// Reads an encoded ART table (what [`encode`] wrote).
    pub fn from_bytes(bytes: &[u8]) -> Result<Loaded, String> {
        Loaded::from_table(crate::table::format::decode(bytes).map_err(|e| e.to_string())?)
    }

    fn from_table(table: crate::table::format::Table) -> Result<Loaded, String> {
        crate::table::checks::check_art(&table)?;
        let get = |name: &str| table.array(name).map(|a| a.values_u64()).unwrap_or_default();
        let p = |k: &str| table.param(k).unwrap_or(0) as f64 / 1e4;
        Ok(Loaded {
            column_ids: get("column_ids").into_iter().map(|v| v as u8).collect(),
            kids: get("kids").into_iter().map(|v| v as u8).collect(),
            points: get("points").into_iter().map(|v| v as u32).collect(),
            order: get("order"),
            visit: get("visit"),
            torus_ids: get("torus_ids").into_iter().map(|v| v as u8).collect(),
            reference: (p("reference_dmin_e4"), p("reference_nu_eff_e4")),
            checksum: table.header.checksum,
        })
    }

    /// The runtime tile set over these arrays.
    pub fn tiles(&self) -> Result<Art<'_>, String> {
        let t = ArtTables {
            column_ids: &self.column_ids,
            torus_ids: &self.torus_ids,
            kids: &self.kids,
            points: &self.points,
            order: &self.order,
            visit: &self.visit,
        };
        Art::new(t).map_err(|e| e.to_string())
    }
}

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
    side: usize,
    /// Per child cell of the torus: its point, in child-cell units.
    pos: Vec<[f64; 2]>,
    /// Per child cell: its rank in its tile's order.
    rank: Vec<u8>,
    /// Per pair: the torus tiles it occupies.
    tiles_of: Vec<Vec<usize>>,
    /// 1/(32α²): exp(−d²(r+1)/(32α²)) is level r's kernel.
    inv: f64,
    /// The narrow term: 1/(32α₂²) and its weight β.
    inv2: f64,
    beta: f64,
    /// Neighbour box radius per lowest level (cells).
    radius: [i64; 16],
    period: usize,
    /// Per pair: the pairs with a tile within the kernel's reach of one of
    /// its tiles (itself included), whose swaps a swap of it can change.
    near: Vec<Vec<u32>>,
    /// Pairs to visit in the next pass.
    dirty: Vec<bool>,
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
const LEVELS: std::ops::RangeInclusive<usize> = 1..=14;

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
    fn cell(&self, t: usize, c: u8) -> usize {
        let (x, y) = (t % self.period, t / self.period);
        (SUB * y + c as usize / SUB) * self.side + SUB * x + c as usize % SUB
    }

    /// Squared torus distance between two points in child-cell units.
    fn d2(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        torus_d2(self.side as f64, a, b)
    }

    /// Σ over levels lo..=hi of the weighted kernel sum between `at` and the
    /// points of rank ≤ r, skipping the cells in `skip`.
    fn point_energy(&self, at: [f64; 2], lo: usize, hi: usize, skip: &[usize]) -> f64 {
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
    fn pair_energy(&self, a: [f64; 2], b: [f64; 2], lo: usize, hi: usize) -> f64 {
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
    fn delta(&self, pair: usize, order: &[u8; 16], a: usize, b: usize) -> f64 {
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
