//! Adaptive Regular Tiles, offline (thesis ch. 5), in progress: the
//! string-based identification of §5.3 (IDs are the n-letter factors of the
//! Thue–Morse word T, a column's ID is the factor ending at it, subdivision
//! applies the morphism μ: 0 ↦ 01, 1 ↦ 10), the 96×96 optimisation torus,
//! Algorithm 5.1 with Lloyd–FPO and snapping (§5.5), ranking (§5.6) and
//! the table file; helpers that sample the runtime tile set for `points`.
//!
//! Strings are held MSB first in a `u64` (n ≤ 32), as
//! [`bluegrid::parts::thue_morse_window`] returns them.

use bluegrid::parts::{thue_morse, thue_morse_window};

/// The n-letter factors of T, in order of first appearance along T.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StringIds {
    /// Length of an ID string.
    pub n: u32,
    /// ID strings; the index is the ID.
    pub ids: Vec<u32>,
}

/// Letters of T scanned for factors: every factor of length n ≤ 32 occurs
/// within the first 2¹² positions (T's recurrence is linear), and the
/// result is checked to be stable under doubling the scan.
const SCAN: u32 = 1 << 12;

fn factors_up_to(n: u32, end: u32) -> Vec<u32> {
    let mut ids: Vec<u32> = Vec::new();
    for x in n - 1..end {
        let w = thue_morse_window(x, n);
        if !ids.contains(&w) {
            ids.push(w);
        }
    }
    ids
}

/// The string IDs of length `n` (1..=32).
pub fn string_ids(n: u32) -> Result<StringIds, String> {
    if !(1..=32).contains(&n) {
        return Err(format!("ID strings must have 1 to 32 letters, got {n}"));
    }
    let ids = factors_up_to(n, SCAN);
    if factors_up_to(n, 2 * SCAN).len() != ids.len() {
        return Err(format!("factors of length {n} not all found in {SCAN} letters"));
    }
    Ok(StringIds { n, ids })
}

/// T morphed `k` times: letter b becomes the 2ᵏ-letter block b ⊕ T(0..2ᵏ).
pub fn morph(bits: &[u8], k: u32) -> Vec<u8> {
    bits.iter().flat_map(|&b| (0..1u32 << k).map(move |j| b ^ thue_morse(j) as u8)).collect()
}

fn to_bits(s: u32, n: u32) -> Vec<u8> {
    (0..n).rev().map(|k| ((s >> k) & 1) as u8).collect()
}

fn from_bits(bits: &[u8]) -> u32 {
    bits.iter().fold(0, |acc, &b| (acc << 1) | b as u32)
}

impl StringIds {
    /// Number of IDs.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Always false: T has factors of every length.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The ID of an n-letter string, if it is a factor of T.
    pub fn id_of(&self, s: u32) -> Option<usize> {
        self.ids.iter().position(|&v| v == s)
    }

    /// The ID of column `x` of T.
    pub fn column(&self, x: u32) -> Option<usize> {
        self.id_of(thue_morse_window(x, self.n))
    }

    /// Successors on reading a 0 and on reading a 1 ("On 0/1" of Table 5.1):
    /// the ID of the string shifted left by one letter with that letter
    /// appended, where that is a factor of T.
    pub fn successors(&self, id: usize) -> [Option<usize>; 2] {
        let mask = if self.n == 32 { u32::MAX } else { (1 << self.n) - 1 };
        let s = self.ids[id];
        [0, 1].map(|b| self.id_of(((s << 1) | b) & mask))
    }

    /// The parent's string morphed `k` times (n·2ᵏ letters, MSB first).
    pub fn morphed(&self, id: usize, k: u32) -> Vec<u8> {
        morph(&to_bits(self.ids[id], self.n), k)
    }

    /// The 2ᵏ children of a column under `k` subdivisions: the IDs of the
    /// windows ending at each of the last 2ᵏ letters of the morphed string.
    pub fn children(&self, id: usize, k: u32) -> Vec<Option<usize>> {
        let m = self.morphed(id, k);
        let (len, n) = (m.len(), self.n as usize);
        (0..1usize << k)
            .map(|c| self.id_of(from_bits(&m[len - (1 << k) + c + 1 - n..len - (1 << k) + c + 1])))
            .collect()
    }

    /// Whether the cyclic word formed by T's first `len` letters holds
    /// every factor of T of length `m` (the optimisation torus of §5.8.1).
    pub fn prefix_holds_all_factors(len: u32, m: u32) -> bool {
        let word: Vec<u8> = (0..len).map(|i| thue_morse(i) as u8).collect();
        let all = factors_up_to(m, SCAN);
        let found: std::collections::HashSet<u32> = (0..len as usize)
            .map(|i| from_bits(&(0..m as usize).map(|k| word[(i + k) % len as usize]).collect::<Vec<_>>()))
            .collect();
        all.iter().all(|f| found.contains(f)) && found.len() == all.len()
    }
}

/// The O(1) column-ID table of §5.3: the window of n ≤ 32 letters ending
/// at x depends only on r = x mod 32 and the parities T(q − 1), T(q) of the
/// 32-letter blocks it spans (q = x / 32), so `table[r][2·T(q−1) + T(q)]`
/// is the ID. Entries are `u8::MAX` where a combination never occurs.
pub fn column_id_table(ids: &StringIds) -> Result<[[u8; 4]; 32], String> {
    if ids.len() > u8::MAX as usize {
        return Err(format!("{} IDs do not fit a byte", ids.len()));
    }
    let mut table = [[u8::MAX; 4]; 32];
    // Blocks q with each parity pair occur early in T: q = 1 (0,1), 2 (1,1),
    // 3 (1,0), 6 (0,0) cover all four.
    for q in [1u32, 2, 3, 6] {
        let p = 2 * thue_morse(q - 1) + thue_morse(q);
        for r in 0..32 {
            let x = 32 * q + r;
            if let Some(id) = ids.column(x) {
                table[r as usize][p as usize] = id as u8;
            }
        }
    }
    Ok(table)
}

/// The column ID of x by [`column_id_table`]: two popcounts and a lookup.
pub fn column_id_fast(table: &[[u8; 4]; 32], x: u32) -> u8 {
    let q = x >> 5;
    let p = 2 * thue_morse(q.wrapping_sub(1) & (u32::MAX >> 5)) + thue_morse(q);
    table[(x & 31) as usize][p as usize]
}

/// Column IDs over the periodic substring T(0..period) (the optimisation
/// torus, §5.8.1): column x reads the cyclic word, so IDs repeat every
/// `period` columns. `None` where the cyclic window is not an ID.
pub fn periodic_column_ids(ids: &StringIds, period: u32) -> Vec<Option<usize>> {
    let n = ids.n;
    (0..period)
        .map(|x| {
            let s = (0..n).fold(0u32, |acc, k| (acc << 1) | thue_morse((x + period * n - (n - 1 - k)) % period));
            ids.id_of(s)
        })
        .collect()
}

/// Subdivision per axis (μ applied twice): 4×4 children per tile.
pub const SUB: usize = 4;
/// Fractional bits of a stored in-tile coordinate.
pub const POINT_BITS: u32 = 32;

/// The optimisation environment of §5.4/§5.8.1: the first `period` letters
/// of T, wrapped, name the columns (and rows) of a `period`×`period` torus of
/// tiles; tile (X, Y) holds ID pair (col[X], col[Y]).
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
    /// The periodic optimised set on its torus (after the last snap).
    pub torus: Vec<Point>,
}

use crate::analysis::peers::rng;
use crate::analysis::pointset::{Domain, Point};
use crate::optimise::{Bounds, Optimiser};
use rand::Rng;

/// The nominated child cell of an in-tile position u ∈ [0, 1).
fn digit(u: f64) -> u8 {
    ((u * SUB as f64).floor() as i64).clamp(0, SUB as i64 - 1) as u8
}

/// Algorithm 5.1 with the Lloyd–FPO recipe (§5.4.1) on the torus: points
/// confined to their tiles, all points of one ID pair moved together, and
/// snapping (§5.5) after every iteration. Then ranking (§5.6).
pub fn optimise(
    env: Environment,
    iterations: usize,
    seed: u64,
    mut progress: impl FnMut(usize, usize),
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
    let order = rank_on_torus(&env, &snapped, period);
    Ok(TileSet { env, points: snapped, order, torus })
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
    /// Column IDs of the periodic optimisation torus.
    pub torus_ids: Vec<u8>,
    /// dmin and ν_eff of the optimised torus.
    pub reference: (f64, f64),
}

impl Loaded {
    /// Reads `tables/art-<profile>.bin` of the workspace.
    pub fn from_profile(profile: &str) -> Result<Loaded, String> {
        let table = crate::table::shipped_table(&format!("art-{profile}"))?;
        crate::table::checks::check_art(&table)?;
        let get = |name: &str| table.array(name).map(|a| a.values_u64()).unwrap_or_default();
        let p = |k: &str| table.param(k).unwrap_or(0) as f64 / 1e4;
        Ok(Loaded {
            column_ids: get("column_ids").into_iter().map(|v| v as u8).collect(),
            kids: get("kids").into_iter().map(|v| v as u8).collect(),
            points: get("points").into_iter().map(|v| v as u32).collect(),
            order: get("order"),
            torus_ids: get("torus_ids").into_iter().map(|v| v as u8).collect(),
            reference: (p("reference_dmin_e4"), p("reference_nu_eff_e4")),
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
        };
        Art::new(t).map_err(|e| e.to_string())
    }
}

use bluegrid::art::{Art, ArtTables, ArtWindow, FnDensity};

/// The window origin of a seed: the origin for seed 0, else a tile drawn
/// from the seed.
pub fn origin(seed: u64) -> [u32; 2] {
    if seed == 0 {
        return [0, 0];
    }
    let z = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    [(z >> 32) as u32, z as u32]
}

/// `n` uniform samples: the first n tiles, row by row, of a window ⌈√n⌉
/// tiles wide and just tall enough (exactly square when n is).
pub fn uniform_points(a: &Art<'_>, n: usize, seed: u64) -> Result<Vec<Point>, String> {
    let k = ((n as f64).sqrt().ceil() as u32).max(1);
    let rows = (n.div_ceil(k as usize) as u32).max(1);
    let w = ArtWindow::new(origin(seed), [k, rows]).map_err(|e| e.to_string())?;
    let mut out = vec![[0.0f32; 2]; n];
    a.fill_uniform(&w, &mut out);
    Ok(out.iter().map(|p| [p[0] as f64, p[1] as f64]).collect())
}

/// The first `n` progressive samples of the top tile the seed picks.
pub fn progressive_points(a: &Art<'_>, n: usize, seed: u64) -> Vec<Point> {
    let t = origin(seed);
    (0..n as u32).map(|i| a.progressive(t, i)).map(|p| [p[0] as f64, p[1] as f64]).collect()
}

/// Densities of `table-gen points art-adaptive`, scaled to integrate to n.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DensityKind {
    /// ρ ∝ x.
    Ramp,
    /// A Gaussian blob, σ = 0.15, at the centre.
    Gauss,
}

impl DensityKind {
    /// Parses `ramp` or `gauss`.
    pub fn parse(s: &str) -> Result<DensityKind, String> {
        match s {
            "ramp" => Ok(DensityKind::Ramp),
            "gauss" => Ok(DensityKind::Gauss),
            _ => Err(format!("unknown density {s:?}; expected ramp or gauss")),
        }
    }

    /// The unscaled shape.
    pub fn shape(self, p: [f64; 2]) -> f64 {
        match self {
            DensityKind::Ramp => p[0],
            DensityKind::Gauss => (-((p[0] - 0.5).powi(2) + (p[1] - 0.5).powi(2)) / (2.0 * 0.15 * 0.15)).exp(),
        }
    }

    /// ∫ shape over [0, 1)², by a 512² midpoint rule.
    pub fn integral(self) -> f64 {
        integral(|p| self.shape(p), [0.0, 0.0], [1.0, 1.0], 512)
    }
}

/// ∫ f over the rectangle [lo, hi) by the midpoint rule on an m×m grid.
pub fn integral(f: impl Fn([f64; 2]) -> f64, lo: [f64; 2], hi: [f64; 2], m: usize) -> f64 {
    let (dx, dy) = ((hi[0] - lo[0]) / m as f64, (hi[1] - lo[1]) / m as f64);
    let mut s = 0.0;
    for j in 0..m {
        for i in 0..m {
            s += f([lo[0] + (i as f64 + 0.5) * dx, lo[1] + (j as f64 + 0.5) * dy]);
        }
    }
    s * dx * dy
}

/// Adaptive samples over an 8×8-tile window, density scaled so its
/// integral is `n` (the count is then n on average).
pub fn adaptive_points(a: &Art<'_>, n: usize, seed: u64, kind: DensityKind) -> Result<Vec<Point>, String> {
    let w = ArtWindow::new(origin(seed), [8, 8]).map_err(|e| e.to_string())?;
    let scale = n as f64 / kind.integral();
    // Both shapes peak at 1 on [0, 1)².
    let d = FnDensity::new(move |p| scale * kind.shape(p), scale).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    a.adaptive(&w, &d, |p| out.push(p)).map_err(|e| e.to_string())?;
    Ok(out)
}

/// The ART section of the report: uniform and progressive quality in the
/// plane, and how adaptive counts follow the density's integral.
pub fn study_markdown(seed: u64) -> Result<String, String> {
    use std::fmt::Write as _;
    let l = Loaded::from_profile("lloydfpo")?;
    let a = l.tiles()?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table `art-lloydfpo` ({} bytes): the optimised 96×96 torus has dmin {:.3}, ν_eff {:.3}. \
         Windows in the plane, seed {seed}.\n",
        a.table_bytes(),
        l.reference.0,
        l.reference.1
    );
    let _ = writeln!(s, "| set | points | dmin | ν_eff | anisotropy (dB) |\n|---|---:|---:|---:|---:|");
    let mut row = |name: &str, pts: &[Point]| -> Result<(), String> {
        let q = crate::analysis::eval::Quality::of(pts, false)?;
        let _ = writeln!(s, "| {name} | {} | {:.3} | {:.3} | {:.2} |", pts.len(), q.dmin, q.nu_eff, q.anisotropy);
        Ok(())
    };
    row("uniform, 64×64 tiles", &uniform_points(&a, 4096, seed)?)?;
    for n in [256, 1000, 2000, 4096, 10000, 65536] {
        let label = if (n as f64).log(16.0).fract() == 0.0 {
            "progressive, full octave"
        } else {
            "progressive, between octaves"
        };
        row(label, &progressive_points(&a, n, seed))?;
    }
    let _ = writeln!(
        s,
        "\n| density | expected | drawn | worst 8×8 cell vs its integral (cells ≥ 1,000 expected) |\n|---|---:|---:|---:|"
    );
    for kind in [DensityKind::Ramp, DensityKind::Gauss] {
        let n = 200_000;
        let pts = adaptive_points(&a, n, seed, kind)?;
        let mut cells = [[0.0f64; 8]; 8];
        for p in &pts {
            cells[((p[1] * 8.0) as usize).min(7)][((p[0] * 8.0) as usize).min(7)] += 1.0;
        }
        let scale = n as f64 / kind.integral();
        let mut worst = 0.0f64;
        for (j, row) in cells.iter().enumerate() {
            for (i, &got) in row.iter().enumerate() {
                let (x, y) = (i as f64 / 8.0, j as f64 / 8.0);
                let want = scale * integral(|p| kind.shape(p), [x, y], [x + 0.125, y + 0.125], 32);
                // Sparse cells (the Gaussian's corners) measure counting
                // noise, not the dither: judge cells with ≥ 1,000 samples.
                if want >= 1000.0 {
                    worst = worst.max((got / want - 1.0).abs());
                }
            }
        }
        let _ = writeln!(s, "| {kind:?} | {n} | {} | {:.2}% |", pts.len(), 100.0 * worst);
    }
    Ok(s)
}
