//! The optimisation torus of §5.4/§5.8.1 and Algorithm 5.1: Lloyd–FPO with
//! confined, grouped moves and snapping (§5.5), then conflict repair.

use super::*;

/// Subdivision per axis (μ applied twice): 4×4 children per tile.
pub const SUB: usize = 4;
/// Fractional bits of a stored in-tile coordinate.
pub const POINT_BITS: u32 = 32;

/// The optimisation environment of §5.4/§5.8.1: the first `period` letters
/// of T, wrapped, name the columns (and rows) of a `period`×`period` torus of
/// tiles; tile (X, Y) holds ID pair (`col[X]`, `col[Y]`).
#[derive(Clone, Debug)]
pub struct Environment {
    /// The string IDs (n = 21: 64 per axis).
    pub ids: StringIds,
    /// Column ID per torus column.
    pub col: Vec<usize>,
    /// Per column ID, its 4 child column IDs left to right (μ²).
    pub kids: Vec<[usize; SUB]>,
}

impl Environment {
    /// The thesis set-up: 21-letter IDs on a 96×96 torus.
    pub fn new(n: u32, period: u32) -> Result<Environment, String> {
        let ids = string_ids(n)?;
        let col: Vec<usize> = periodic_column_ids(&ids, period)
            .into_iter()
            .enumerate()
            .map(|(x, id)| id.ok_or(format!("column {x} of the {period}-letter torus is not an ID")))
            .collect::<Result<_, _>>()?;
        let mut kids = Vec::with_capacity(ids.len());
        for id in 0..ids.len() {
            let c = ids.children(id, 2);
            let mut k = [0usize; SUB];
            for (slot, child) in k.iter_mut().zip(c) {
                *slot = child.ok_or(format!("a child of ID {id} is not an ID"))?;
            }
            kids.push(k);
        }
        Ok(Environment { ids, col, kids })
    }

    /// IDs per axis.
    pub fn per_axis(&self) -> usize {
        self.ids.len()
    }

    /// Pair index `row · N + col`.
    pub fn pair(&self, col: usize, row: usize) -> usize {
        row * self.per_axis() + col
    }

    /// The child pair of `pair` at child cell (cx, cy).
    pub fn child(&self, pair: usize, cx: usize, cy: usize) -> usize {
        let n = self.per_axis();
        self.pair(self.kids[pair % n][cx], self.kids[pair / n][cy])
    }

    /// Snapping (§5.5, Eq. 5.7 with orthogonal coordinates): each pair
    /// nominates the child cell `digits[pair]` holding its point; its
    /// self-similar point is the concatenation of the nominated cells' base-4
    /// digits along the chain pair → nominated child → … , 16 levels, so
    /// exactly 32 bits per axis.
    pub fn snap(&self, digits: &[[u8; 2]]) -> Vec<[u32; 2]> {
        (0..digits.len())
            .map(|p0| {
                let (mut p, mut u) = (p0, [0u32; 2]);
                for level in 0..16 {
                    let [dx, dy] = digits[p];
                    u[0] |= (dx as u32) << (30 - 2 * level);
                    u[1] |= (dy as u32) << (30 - 2 * level);
                    p = self.child(p, dx as usize, dy as usize);
                }
                u
            })
            .collect()
    }
}

impl Environment {
    /// Snapping to the *nearest* child point (Fig. 5.8a): starting from the
    /// child cells that contain the wanted positions, each pair nominates the
    /// child whose current self-similar point is closest to its wanted
    /// position, and the points are re-derived; a few rounds settle it.
    pub fn snap_nearest(&self, want: &[[f64; 2]]) -> (Vec<[u8; 2]>, Vec<[u32; 2]>) {
        let f = |v: u32| v as f64 / 4_294_967_296.0;
        let mut digits: Vec<[u8; 2]> = want.iter().map(|u| [digit(u[0]), digit(u[1])]).collect();
        let mut pts = self.snap(&digits);
        for _ in 0..4 {
            for (p, w) in want.iter().enumerate() {
                let mut best = (f64::INFINITY, digits[p]);
                for cy in 0..SUB {
                    for cx in 0..SUB {
                        let q = pts[self.child(p, cx, cy)];
                        let c = [(cx as f64 + f(q[0])) / SUB as f64, (cy as f64 + f(q[1])) / SUB as f64];
                        let d = (c[0] - w[0]).powi(2) + (c[1] - w[1]).powi(2);
                        if d < best.0 {
                            best = (d, [cx as u8, cy as u8]);
                        }
                    }
                }
                digits[p] = best.1;
            }
            pts = self.snap(&digits);
        }
        (digits, pts)
    }
}

/// An optimised ART tile set.
#[derive(Clone, Debug)]
pub struct TileSet {
    /// The environment it was made in.
    pub env: Environment,
    /// Per pair, its point in the tile, 32-bit fixed point per axis.
    pub points: Vec<[u32; 2]>,
    /// Per pair, its 16 children in delivery order (index cy·4 + cx); the
    /// first holds the pair's own point.
    pub order: Vec<[u8; 16]>,
    /// Visit orders between octaves ([`VISIT_LEVELS`] of them; order ℓ
    /// serves [`visit_levels`]): per pair, its 16 children in visit order.
    pub visit: Vec<Vec<[u8; 16]>>,
    /// The periodic optimised set on its torus (after the last snap).
    pub torus: Vec<Point>,
}

/// The nominated child cell of an in-tile position u ∈ [0, 1).
fn digit(u: f64) -> u8 {
    ((u * SUB as f64).floor() as i64).clamp(0, SUB as i64 - 1) as u8
}

/// Algorithm 5.1 with the Lloyd–FPO recipe (§5.4.1) on the torus: points
/// confined to their tiles, all points of one ID pair moved together, and
/// snapping (§5.5) after every iteration. Then ranking (§5.6, refined by
/// [`rank_refined`], at most `rank_passes` swap passes; the shipped table
/// uses [`RANK_PASSES`]) and `visit_levels` visit orders (1..=15,
/// [`visit_orders`], at most `visit_passes` each; shipped:
/// [`VISIT_LEVELS`], [`VISIT_PASSES`]). `progress(step, steps)` counts the iterations, then
/// the ranking and visit passes (`steps` bounds them: the searches stop
/// early).
pub fn optimise(
    env: Environment,
    iterations: usize,
    [rank_passes, visit_levels, visit_passes]: [usize; 3],
    seed: u64,
    progress: impl Fn(usize, usize) + Sync,
) -> Result<TileSet, String> {
    let period = env.col.len();
    let n = env.per_axis();
    let pairs = n * n;
    let mut r = rng(seed);
    let start: Vec<[f64; 2]> = (0..pairs).map(|_| [r.random::<f64>(), r.random::<f64>()]).collect();
    let s = 1.0 / period as f64;
    let mut pts = Vec::with_capacity(period * period);
    let mut cells: Vec<Bounds> = Vec::with_capacity(period * period);
    let mut group = Vec::with_capacity(period * period);
    for y in 0..period {
        for x in 0..period {
            let p = env.pair(env.col[x], env.col[y]);
            pts.push([(x as f64 + start[p][0]) * s, (y as f64 + start[p][1]) * s]);
            cells.push([[x as f64 * s, y as f64 * s], [(x + 1) as f64 * s, (y + 1) as f64 * s]]);
            group.push(p as u32);
        }
    }
    let mut o = Optimiser::new(&pts)
        .map_err(|e| e.to_string())?
        .with_cells(cells)
        .map_err(|e| e.to_string())?
        .with_groups(&group)
        .map_err(|e| e.to_string())?;
    let first: Vec<usize> = {
        let mut f = vec![usize::MAX; pairs];
        for (i, &g) in group.iter().enumerate() {
            if f[g as usize] == usize::MAX {
                f[g as usize] = i;
            }
        }
        f
    };
    if first.contains(&usize::MAX) {
        return Err("some ID pair holds no tile of the torus".into());
    }
    let in_tile = |o: &Optimiser, i: usize| {
        let q = o.positions()[i];
        let (x, y) = (i % period, i / period);
        [q[0] * period as f64 - x as f64, q[1] * period as f64 - y as f64]
    };
    let move_to = |o: &mut Optimiser, snapped: &[[u32; 2]]| {
        for (p, &i) in first.iter().enumerate() {
            let u = in_tile(o, i);
            let target = [snapped[p][0] as f64 / 4_294_967_296.0, snapped[p][1] as f64 / 4_294_967_296.0];
            o.shift(i, [(target[0] - u[0]) * s, (target[1] - u[1]) * s]);
        }
    };
    let mut snapped = Vec::new();
    let mut digits = Vec::new();
    for it in 0..iterations.max(1) {
        if it < iterations {
            o.lloyd_fpo_iteration(seed.wrapping_add(it as u64));
        }
        let want: Vec<[f64; 2]> = first.iter().map(|&i| in_tile(&o, i)).collect();
        (digits, snapped) = env.snap_nearest(&want);
        move_to(&mut o, &snapped);
        progress(it + 1, iterations);
    }
    // Snapping jitters points by up to a child's coverage radius, which
    // costs conflict radius; repair the closest conflicts by nominating
    // another child where that widens the pair's nearest distance.
    for _ in 0..REPAIR_PASSES {
        if repair(&env, &mut o, &first, &group, &mut digits, period) == 0 {
            break;
        }
        snapped = env.snap(&digits);
        move_to(&mut o, &snapped);
    }
    let torus: Vec<Point> = (0..period * period)
        .map(|i| {
            let p = group[i] as usize;
            let (x, y) = (i % period, i / period);
            [
                (x as f64 + snapped[p][0] as f64 / 4_294_967_296.0) * s,
                (y as f64 + snapped[p][1] as f64 / 4_294_967_296.0) * s,
            ]
        })
        .collect();
    // Ranking: void-and-cluster, then the prefix-energy swap search; its
    // passes continue the progress count after the iterations.
    let steps = iterations + rank_passes + visit_levels * visit_passes;
    let order = rank_refined(&env, &snapped, period, KERNEL, rank_passes, |pass, _| progress(iterations + pass, steps));
    let done = std::sync::atomic::AtomicUsize::new(0);
    let visit = visit_orders(&env, &snapped, &order, period, KERNEL, visit_levels, visit_passes, |_, _, _| {
        let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        progress(iterations + rank_passes + d, steps)
    });
    Ok(TileSet { env, points: snapped, order, visit, torus })
}

/// Passes of the conflict repair after the last snap.
const REPAIR_PASSES: usize = 6;
/// Conflicts below this distance (relative to r_max) are repaired.
const REPAIR_BELOW: f64 = 0.8;

/// One pass of conflict repair: for each pair with a member closer than
/// `REPAIR_BELOW`·r_max to a neighbour, tries the 16 child points (with the
/// current child points) and keeps the one with the widest nearest
/// distance. Returns the number of pairs changed.
fn repair(
    env: &Environment,
    o: &mut Optimiser,
    first: &[usize],
    group: &[u32],
    digits: &mut [[u8; 2]],
    period: usize,
) -> usize {
    let f = |v: u32| v as f64 / 4_294_967_296.0;
    let r_max = Domain::UNIT_TORUS.r_max(o.len());
    let s = 1.0 / period as f64;
    let pts = env.snap(digits);
    let mut members = vec![Vec::new(); first.len()];
    for (i, &g) in group.iter().enumerate() {
        members[g as usize].push(i);
    }
    let mut changed = 0;
    for p in 0..first.len() {
        let nearest = |o: &Optimiser, u: [f64; 2]| {
            let mut m = f64::INFINITY;
            for &i in &members[p] {
                let (x, y) = (i % period, i / period);
                let q = [(x as f64 + u[0]) * s, (y as f64 + u[1]) * s];
                for j in o.triangulation().neighbours(i) {
                    if group[j] as usize != p || j != i {
                        m = m.min(Domain::UNIT_TORUS.distance(q, o.positions()[j]));
                    }
                }
            }
            m
        };
        let cur = [f(pts[p][0]), f(pts[p][1])];
        let now = nearest(o, cur);
        if now >= REPAIR_BELOW * r_max {
            continue;
        }
        let mut best = (now, digits[p], cur);
        for cy in 0..SUB {
            for cx in 0..SUB {
                let q = pts[env.child(p, cx, cy)];
                let u = [(cx as f64 + f(q[0])) / SUB as f64, (cy as f64 + f(q[1])) / SUB as f64];
                let m = nearest(o, u);
                if m > best.0 {
                    best = (m, [cx as u8, cy as u8], u);
                }
            }
        }
        if best.1 != digits[p] {
            digits[p] = best.1;
            let i = first[p];
            let (x, y) = (i % period, i / period);
            let q = o.positions()[i];
            let now_u = [q[0] * period as f64 - x as f64, q[1] * period as f64 - y as f64];
            o.shift(i, [(best.2[0] - now_u[0]) * s, (best.2[1] - now_u[1]) * s]);
            changed += 1;
        }
    }
    changed
}
