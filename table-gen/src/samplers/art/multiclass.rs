//! Multi-class ART (thesis §5.4.2, §5.8.1): K samples per tile, one per
//! class, such that every class alone and all K together are blue noise.
//! A flat tiling (no subdivision): 15-letter Thue–Morse IDs (44 per axis)
//! on the 48×48 torus, as the thesis uses. The optimiser and its measures
//! only, so far (`table-gen art-multiclass`); no table or runtime yet, and
//! the goals are not met (see the README).
//!
//! Each iteration has two passes, as the thesis does: every class alone
//! (one sample per tile, two Lloyd–FPO steps), then all classes at once
//! (Lloyd–FPO on even iterations, [`GLOBAL_LLOYD`] Lloyd steps on odd
//! ones); all tiles of an ID pair move together, confined to the tile. The thesis uses
//! conflict-coverage push-pull per class; here that did worse per class.

use super::*;
use crate::optimise::Optimiser;

/// Letters of a multi-class ID string: 44 IDs per axis.
pub const MULTICLASS_ID_BITS: u32 = 15;
/// The multi-class optimisation torus, in tiles per side.
pub const MULTICLASS_PERIOD: u32 = 48;
/// Class counts the table holds.
pub const CLASS_COUNTS: [usize; 3] = [2, 3, 4];
/// Iterations of the shipped table.
pub const MULTICLASS_ITERATIONS: usize = 80;
/// Lloyd steps of the global pass on odd iterations.
pub const GLOBAL_LLOYD: usize = 2;
/// The K in-tile locations of every ID pair: `loc[pair · k + class]`.
#[derive(Clone, Debug, PartialEq)]
pub struct MultiClassSet {
    /// Classes per tile.
    pub k: usize,
    /// `pairs · k` positions in [0, 1)².
    pub loc: Vec<[f64; 2]>,
}

/// One optimiser over some of the classes and, per (pair, class) group it
/// holds, one instance.
struct Pass {
    classes: Vec<usize>,
    o: Optimiser,
    first: Vec<(usize, usize)>,
}

/// Optimises `k` classes on `env`'s torus from seeded random locations.
pub fn optimise_multiclass(
    env: &Environment,
    k: usize,
    iterations: usize,
    seed: u64,
    mut progress: impl FnMut(usize, usize),
) -> Result<MultiClassSet, String> {
    if !(1..=8).contains(&k) {
        return Err(format!("{k} classes; 1..=8 are supported"));
    }
    let period = env.col.len();
    let pairs = env.per_axis() * env.per_axis();
    let s = 1.0 / period as f64;
    let mut r = rng(seed);
    let mut loc: Vec<[f64; 2]> = (0..pairs * k).map(|_| [r.random::<f64>(), r.random::<f64>()]).collect();
    let build = |classes: Vec<usize>, loc: &[[f64; 2]]| -> Result<Pass, String> {
        let (mut pts, mut cells, mut group, mut first) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut seen = vec![false; pairs * k];
        for y in 0..period {
            for x in 0..period {
                let p = env.pair(env.col[x], env.col[y]);
                for &c in &classes {
                    let u = loc[p * k + c];
                    if !seen[p * k + c] {
                        seen[p * k + c] = true;
                        first.push((p * k + c, pts.len()));
                    }
                    pts.push([(x as f64 + u[0]) * s, (y as f64 + u[1]) * s]);
                    cells.push([[x as f64 * s, y as f64 * s], [(x + 1) as f64 * s, (y + 1) as f64 * s]]);
                    group.push((p * k + c) as u32);
                }
            }
        }
        let o = Optimiser::new(&pts)
            .map_err(|e| e.to_string())?
            .with_cells(cells)
            .map_err(|e| e.to_string())?
            .with_groups(&group)
            .map_err(|e| e.to_string())?;
        Ok(Pass { classes, o, first })
    };
    let mut passes: Vec<Pass> = (0..k).map(|c| build(vec![c], &loc)).collect::<Result<_, _>>()?;
    if k > 1 {
        passes.push(build((0..k).collect(), &loc)?);
    }
    if passes.iter().any(|p| p.first.len() != pairs * p.classes.len()) {
        return Err("some ID pair holds no tile of the torus".into());
    }
    let in_tile = |o: &Optimiser, i: usize| {
        let q = o.positions()[i];
        let t = |v: f64| (v * period as f64).floor().clamp(0.0, period as f64 - 1.0);
        [q[0] * period as f64 - t(q[0]), q[1] * period as f64 - t(q[1])]
    };
    for it in 0..iterations {
        for (n, pass) in passes.iter_mut().enumerate() {
            // Bring the pass up to date with the others' moves.
            for &(g, i) in &pass.first {
                let (now, want) = (in_tile(&pass.o, i), loc[g]);
                pass.o.shift(i, [(want[0] - now[0]) * s, (want[1] - now[1]) * s]);
            }
            let pass_seed = seed.wrapping_add((it * 16 + n) as u64);
            if pass.classes.len() == 1 && k > 1 {
                pass.o.lloyd_fpo_iteration(pass_seed);
                pass.o.lloyd_fpo_iteration(pass_seed ^ 1);
            } else if it % 2 == 0 {
                pass.o.lloyd_fpo_iteration(pass_seed);
            } else {
                // Every other iteration globally plain Lloyd steps: smaller
                // moves than the per-class passes, so the classes keep
                // their spacing.
                for _ in 0..GLOBAL_LLOYD {
                    pass.o.lloyd_iteration();
                }
            }
            for &(g, i) in &pass.first {
                loc[g] = in_tile(&pass.o, i);
            }
        }
        progress(it + 1, iterations);
    }
    Ok(MultiClassSet { k, loc })
}

/// The `k` classes of every tile of a `side`×`side` window of the plane
/// tiling (`column_id` of the multi-class IDs), in the window's [0, 1)²,
/// with each sample's class.
pub fn multiclass_window(
    column_id: impl Fn(u32) -> usize,
    per_axis: usize,
    set: &MultiClassSet,
    side: u32,
    origin: [u32; 2],
) -> Vec<(Point, usize)> {
    let mut v = Vec::new();
    for ty in 0..side {
        for tx in 0..side {
            let p = column_id(origin[1].wrapping_add(ty)) * per_axis + column_id(origin[0].wrapping_add(tx));
            for c in 0..set.k {
                let u = set.loc[p * set.k + c];
                v.push(([(tx as f64 + u[0]) / side as f64, (ty as f64 + u[1]) / side as f64], c));
            }
        }
    }
    v
}
