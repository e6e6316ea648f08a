//! Adaptive Regular Tiles, offline (thesis ch. 5), in progress: the
//! string-based identification of §5.3 (IDs are the n-letter factors of the
//! Thue–Morse word T, a column's ID is the factor ending at it, subdivision
//! applies the morphism μ: 0 ↦ 01, 1 ↦ 10), the 96×96 optimisation torus,
//! Algorithm 5.1 with Lloyd–FPO and snapping (§5.5), and ranking (§5.6).
//! Not yet: the table file and the runtime samplers.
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
    pub fn snap_nearest(&self, want: &[[f64; 2]]) -> Vec<[u32; 2]> {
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
        pts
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

use crate::optimise::{Bounds, Optimiser};
use crate::peers::rng;
use crate::pointset::{Domain, Point};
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
    let mut snapped = Vec::new();
    for it in 0..iterations.max(1) {
        if it < iterations {
            o.lloyd_fpo_iteration(seed.wrapping_add(it as u64));
        }
        let want: Vec<[f64; 2]> = first.iter().map(|&i| in_tile(&o, i)).collect();
        snapped = env.snap_nearest(&want);
        for (p, &i) in first.iter().enumerate() {
            let u = in_tile(&o, i);
            let target = [snapped[p][0] as f64 / 4_294_967_296.0, snapped[p][1] as f64 / 4_294_967_296.0];
            o.shift(i, [(target[0] - u[0]) * s, (target[1] - u[1]) * s]);
        }
        progress(it + 1, iterations);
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
    let order = rank(&env, &snapped);
    Ok(TileSet { env, points: snapped, order, torus })
}

/// Ranking (§5.6): the first child is the one holding the parent's point;
/// then, like the void step of void-and-cluster, each next child is the one
/// whose point lies farthest from those already chosen, on the parent tile
/// taken as a torus (its neighbours are tiles of the same set).
pub fn rank(env: &Environment, points: &[[u32; 2]]) -> Vec<[u8; 16]> {
    let f = |v: u32| v as f64 / 4_294_967_296.0;
    (0..points.len())
        .map(|p| {
            let child_pos: Vec<[f64; 2]> = (0..16)
                .map(|c| {
                    let (cx, cy) = (c % SUB, c / SUB);
                    let q = points[env.child(p, cx, cy)];
                    [(cx as f64 + f(q[0])) / SUB as f64, (cy as f64 + f(q[1])) / SUB as f64]
                })
                .collect();
            let own = [digit(f(points[p][0])), digit(f(points[p][1]))];
            let mut order = vec![own[1] as usize * SUB + own[0] as usize];
            while order.len() < 16 {
                let best = (0..16)
                    .filter(|c| !order.contains(c))
                    .map(|c| {
                        let d = order
                            .iter()
                            .map(|&k| Domain::UNIT_TORUS.distance(child_pos[c], child_pos[k]))
                            .fold(f64::INFINITY, f64::min);
                        (d, c)
                    })
                    .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a });
                order.push(best.1);
            }
            let mut out = [0u8; 16];
            for (slot, c) in out.iter_mut().zip(order) {
                *slot = c as u8;
            }
            out
        })
        .collect()
}
