//! Ranking (§5.6): the child orders of every ID pair by void-and-cluster on
//! the torus, and the table file with its reader.

use super::*;

mod energy;
pub use energy::*;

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
        let named = |e: String| format!("tables/art-{profile}.bin: {e}");
        let loaded = Loaded::from_table(crate::table::shipped_table(&format!("art-{profile}"))?).map_err(named)?;
        // What the runtime's constructor refuses, refused here with the file's name.
        loaded.tiles().map_err(named)?;
        Ok(loaded)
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
