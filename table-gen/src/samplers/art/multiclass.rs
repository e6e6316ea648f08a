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
    let pairs = env.per_axis() * env.per_axis();
    let mut r = rng(seed);
    let mut loc: Vec<[f64; 2]> = (0..pairs * k).map(|_| [r.random::<f64>(), r.random::<f64>()]).collect();
    // Group p·k + c is class c of pair p: one pass per class, then one over
    // all classes.
    let pass = |classes: Vec<usize>, loc: &[[f64; 2]]| {
        let items = |p: usize| classes.iter().map(|&c| (p * k + c, p * k + c)).collect();
        TileGroups::new(env, loc, items).map(|g| (classes.len(), g))
    };
    let mut passes: Vec<(usize, TileGroups)> = (0..k).map(|c| pass(vec![c], &loc)).collect::<Result<_, _>>()?;
    if k > 1 {
        passes.push(pass((0..k).collect(), &loc)?);
    }
    for it in 0..iterations {
        for (n, (classes, g)) in passes.iter_mut().enumerate() {
            // Bring the pass up to date with the others' moves.
            g.write(&loc);
            let pass_seed = seed.wrapping_add((it * 16 + n) as u64);
            if *classes == 1 && k > 1 {
                g.o.lloyd_fpo_iteration(pass_seed);
                g.o.lloyd_fpo_iteration(pass_seed ^ 1);
            } else if it % 2 == 0 {
                g.o.lloyd_fpo_iteration(pass_seed);
            } else {
                // Every other iteration globally plain Lloyd steps: smaller
                // moves than the per-class passes, so the classes keep
                // their spacing.
                for _ in 0..GLOBAL_LLOYD {
                    g.o.lloyd_iteration();
                }
            }
            g.read(&mut loc);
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
