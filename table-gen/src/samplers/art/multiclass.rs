//! Multi-class ART (thesis §5.4.2, §5.8.1): K samples per tile, one per
//! class, such that every class alone and all K together are blue noise.
//! A flat tiling (no subdivision): 15-letter Thue–Morse IDs (44 per axis)
//! on the 48×48 torus, as the thesis uses; `table-gen art-multiclass`
//! writes `tables/art-multiclass.bin` for K = 2, 3 and 4, which the runtime
//! reads as `bluegrid::art::MULTICLASS`.
//!
//! Each iteration has two passes, as the thesis does: every class alone
//! (one sample per tile, two Lloyd–FPO steps), then all classes at once
//! (Lloyd–FPO on even iterations, [`GLOBAL_LLOYD`] Lloyd steps on odd
//! ones); all tiles of an ID pair move together, confined to the tile. The thesis uses
//! conflict-coverage push-pull per class; here that did worse per class.
//! The two passes pull the classes' spacing and the union's against each
//! other, so a spacing repair ([`repair_multiclass`]) ends the run: it
//! moves only the samples that miss a target, which lifts both minimum
//! distances without undoing the spectra.

use super::*;

mod study;
pub use study::*;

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
/// Spacing targets of the shipped table's repair (measured trade in the
/// README: higher targets cost the union's ν_eff).
pub const REPAIR: RepairTargets = RepairTargets { class: 0.7, union: 0.6 };
/// Sweeps of the repair (it stops early once every sample keeps both).
pub const REPAIR_SWEEPS: usize = 20;
/// The K in-tile locations of every ID pair: `loc[pair · k + class]`.
#[derive(Clone, Debug, PartialEq)]
pub struct MultiClassSet {
    /// Classes per tile.
    pub k: usize,
    /// `pairs · k` positions in [0, 1)².
    pub loc: Vec<[f64; 2]>,
}

/// Optimises `k` classes on `env`'s torus from seeded random locations,
/// then repairs the spacing toward `targets` (`None`: no repair). Returns
/// the set and how many samples still miss a target.
pub fn optimise_multiclass(
    env: &Environment,
    k: usize,
    iterations: usize,
    seed: u64,
    targets: Option<RepairTargets>,
    mut progress: impl FnMut(usize, usize),
) -> Result<(MultiClassSet, usize), String> {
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
    let mut set = MultiClassSet { k, loc };
    let missed = match targets {
        Some(t) => repair_multiclass(env, &mut set, t, REPAIR_SWEEPS, seed ^ 0x5eed),
        None => 0,
    };
    Ok((set, missed))
}

/// Spacing targets of [`repair_multiclass`], as fractions of r_max: each
/// class alone (one sample per tile) and the union (K per tile). A class
/// target of 0 leaves classes free (only the union counts).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RepairTargets {
    /// Same-class distance, in units of one class's r_max.
    pub class: f64,
    /// Distance between any two samples, in units of the union's r_max.
    pub union: f64,
}

/// r_max of one sample per unit area (the densest packing's spacing).
const R_MAX_UNIT: f64 = 1.074_569_931_823_542;

/// How well a location `u` for class `c` of `pair` keeps the targets: the
/// smaller of its same-class and any-class nearest distances over all its
/// torus instances, each in units of its target (≥ 1 keeps both); −∞ where
/// it would bring a sample that keeps its targets (`met`) below one. Only
/// the 3×3 tiles around an instance matter: the targets are below a tile.
#[allow(clippy::too_many_arguments)]
fn repair_score(
    env: &Environment,
    set: &MultiClassSet,
    at: &[Vec<[usize; 2]>],
    met: &[bool],
    pair: usize,
    c: usize,
    u: [f64; 2],
    t: RepairTargets,
) -> f64 {
    let (k, p) = (set.k, env.col.len() as i64);
    let same = R_MAX_UNIT * t.class;
    let any = R_MAX_UNIT / (k as f64).sqrt() * t.union;
    let mut score = f64::INFINITY;
    for &[x, y] in &at[pair] {
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                let (tx, ty) = ((x as i64 + dx).rem_euclid(p) as usize, (y as i64 + dy).rem_euclid(p) as usize);
                let q = env.pair(env.col[tx], env.col[ty]);
                for c2 in 0..k {
                    if dx == 0 && dy == 0 && q == pair && c2 == c {
                        continue;
                    }
                    let v = if q == pair && c2 == c { u } else { set.loc[q * k + c2] };
                    let d = ((dx as f64 + v[0] - u[0]).powi(2) + (dy as f64 + v[1] - u[1]).powi(2)).sqrt();
                    if met[q * k + c2] && (d < any || (c2 == c && d < same)) {
                        return f64::NEG_INFINITY;
                    }
                    score = score.min(d / any);
                    if c2 == c {
                        score = score.min(d / same);
                    }
                }
            }
        }
    }
    score
}

/// Spacing repair after the optimiser: every sample that misses a target
/// moves to the nearest of a seeded set of candidates in its tile that
/// meets both (or, failing that, to the best of them), worst first, for
/// `sweeps` sweeps. While a sweep still makes progress, a sample that keeps
/// both targets never moves and no move brings it below one (such
/// candidates are refused); after the first sweep without progress, the
/// few samples left may push such neighbours, which are then repaired in
/// turn. So most samples stay where the optimiser put them and the
/// spectrum barely changes. Returns how many samples still miss a target.
pub fn repair_multiclass(
    env: &Environment,
    set: &mut MultiClassSet,
    t: RepairTargets,
    sweeps: usize,
    seed: u64,
) -> usize {
    let (k, period) = (set.k, env.col.len());
    let mut at = vec![Vec::new(); env.per_axis() * env.per_axis()];
    for y in 0..period {
        for x in 0..period {
            at[env.pair(env.col[x], env.col[y])].push([x, y]);
        }
    }
    let mut r = rng(seed);
    let none = vec![false; set.loc.len()];
    let scores = |set: &MultiClassSet| -> Vec<f64> {
        (0..set.loc.len()).map(|g| repair_score(env, set, &at, &none, g / k, g % k, set.loc[g], t)).collect()
    };
    // Guarded sweeps first; once one makes no progress, the samples left
    // are boxed in by neighbours that keep their targets, and those may
    // then give way.
    let (mut guard, mut last) = (true, usize::MAX);
    for _ in 0..sweeps {
        let now_scores = scores(set);
        let mut bad: Vec<(f64, usize)> =
            now_scores.iter().enumerate().filter(|(_, &s)| s < 1.0).map(|(g, &s)| (s, g)).collect();
        if bad.is_empty() {
            return 0;
        }
        guard &= bad.len() < last;
        last = bad.len();
        let mut met: Vec<bool> = now_scores.iter().map(|&s| guard && s >= 1.0).collect();
        bad.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (_, g) in bad {
            let now = set.loc[g];
            let here = repair_score(env, set, &at, &met, g / k, g % k, now, t);
            if here >= 1.0 {
                met[g] = true;
                continue;
            }
            let mut best = (here, 0.0, now);
            for n in 0..256 {
                let cand = if n < 128 {
                    let s = 0.02 + 0.2 * (n as f64 / 128.0);
                    let j = |v: f64, r: f64| (v + s * (2.0 * r - 1.0)).clamp(1e-6, 1.0 - 1e-6);
                    [j(now[0], r.random::<f64>()), j(now[1], r.random::<f64>())]
                } else {
                    [r.random::<f64>().min(1.0 - 1e-6), r.random::<f64>().min(1.0 - 1e-6)]
                };
                let s = repair_score(env, set, &at, &met, g / k, g % k, cand, t).min(1.0);
                let moved = (cand[0] - now[0]).powi(2) + (cand[1] - now[1]).powi(2);
                if s > best.0 || (s == best.0 && moved < best.1) {
                    best = (s, moved, cand);
                }
            }
            set.loc[g] = best.2;
            met[g] = guard && best.0 >= 1.0;
        }
    }
    scores(set).iter().filter(|&&s| s < 1.0).count()
}

/// Encodes the sets (K = 2, 3, … in turn, as [`CLASS_COUNTS`]) as
/// `tables/art-multiclass.bin`: the 32×4 column-ID table and 16-bit
/// in-tile locations `[pair][slot][x, y]`.
pub fn encode_multiclass(
    env: &Environment,
    sets: &[MultiClassSet],
    iterations: usize,
    seed: u64,
    targets: Option<RepairTargets>,
) -> Result<Vec<u8>, String> {
    use crate::table::format::{self, Array, Param, SamplerKind};
    let pairs = env.per_axis() * env.per_axis();
    for (i, set) in sets.iter().enumerate() {
        if set.k != i + 2 || set.loc.len() != pairs * set.k {
            return Err(format!("set {i} must hold 2 + {i} classes for {pairs} pairs"));
        }
    }
    let classes = sets.len() + 1;
    let mut fixed = Vec::new();
    for p in 0..pairs {
        for set in sets {
            for u in &set.loc[p * set.k..(p + 1) * set.k] {
                fixed.extend([to_u16(u[0]), to_u16(u[1])]);
            }
        }
    }
    let e3 = |v: f64| (v * 1e3).round() as i64;
    let params = vec![
        Param { name: "ids".into(), value: env.per_axis() as i64 },
        Param { name: "classes".into(), value: classes as i64 },
        Param { name: "period".into(), value: env.col.len() as i64 },
        Param { name: "iterations".into(), value: iterations as i64 },
        Param { name: "seed".into(), value: seed as i64 },
        Param { name: "class_target_e3".into(), value: targets.map_or(0, |t| e3(t.class)) },
        Param { name: "union_target_e3".into(), value: targets.map_or(0, |t| e3(t.union)) },
    ];
    let column_ids = column_id_table(&env.ids)?;
    let arrays = vec![
        Array::from_u8("column_ids", vec![32, 4], column_ids.as_flattened()),
        Array::from_u16("locations", vec![pairs as u32, (fixed.len() / 2 / pairs) as u32, 2], &fixed),
    ];
    format::encode(SamplerKind::Art, "multiclass", params, arrays).map_err(|e| e.to_string())
}
