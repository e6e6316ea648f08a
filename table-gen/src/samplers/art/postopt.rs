//! Post-ranking optimisation (thesis §5.6.2): for a density known in
//! advance, each ID pair stores its own sample locations for every count of
//! 1…15 samples per tile (m(m − 1)/2 = 120 locations for 4×4), optimised
//! on the torus per count and kept coherent across counts.
//!
//! * **Per count.** For k samples per tile, every torus tile holds its
//!   pair's k locations; one Lloyd–FPO optimiser per k moves all instances
//!   of a (pair, sample) together, confined to the tile.
//! * **Coherence** (the thesis's low-pass filtering inside the optimiser):
//!   after every iteration each sample's list of locations over the counts
//!   is blended with its Gaussian low-pass. The list starts where the
//!   sample appears (sample 0 at count 1 is the pair's own point, fixed, so
//!   one sample per tile is uniform ART) and ends, for inter-octave
//!   coherence, at the point of the child that carries it progressively
//!   (count 16 is the next octave).
//! * Locations start at the progressive positions (the first k ranked
//!   children's points), so iteration 0 is progressive ART.

use super::*;
use bluegrid::art::PostOpt;

mod study;
pub use study::*;

/// Largest count per tile with its own locations (m − 1).
pub const COUNTS: usize = SUB * SUB - 1;
/// Locations per pair: 1 + 2 + … + 15.
pub const SLOTS: usize = COUNTS * (COUNTS + 1) / 2;

/// Where location r of count k (1 ≤ k ≤ 15, r < k) sits among a pair's
/// [`SLOTS`].
pub const fn slot(k: usize, r: usize) -> usize {
    k * (k - 1) / 2 + r
}

/// How strongly each sample's locations are pulled together across counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coherence {
    /// Gaussian σ of the low-pass, in counts.
    pub sigma: f64,
    /// Blend toward the low-pass per iteration, 0 (none) to 1.
    pub blend: f64,
}

/// What the shipped table uses (tuned on the report's measures).
pub const COHERENCE: Coherence = Coherence { sigma: 1.0, blend: 0.3 };
/// Iterations of the shipped table.
pub const POSTOPT_ITERATIONS: usize = 24;
/// Spacing the shipped table's repair gives every count, in units of that
/// count's r_max (the README's measured trade: it moves about 0.1% of the
/// locations and leaves ν_eff as it was).
pub const POSTOPT_SPACING: f64 = 0.70;

/// Post-optimised locations: per pair, [`SLOTS`] in-tile positions in
/// [0, 1)², indexed by [`slot`].
#[derive(Clone, Debug, PartialEq)]
pub struct Locations {
    /// `pairs · SLOTS` positions.
    pub loc: Vec<[f64; 2]>,
}

/// Fixed point (value / 2¹⁶) of an in-tile coordinate, kept below 1.
pub fn to_u16(u: f64) -> u16 {
    (u * 65536.0).floor().clamp(0.0, 65535.0) as u16
}

impl Locations {
    /// The locations rounded to the table's 16-bit fixed point, x then y.
    pub fn fixed(&self) -> Vec<u16> {
        self.loc.iter().flat_map(|p| [to_u16(p[0]), to_u16(p[1])]).collect()
    }
}

/// The in-tile position of progressive sample r of `pair`: its rank-r
/// child's point (r = 0: the pair's own point).
fn progressive_location(env: &Environment, points: &[[u32; 2]], order: &[u64], pair: usize, r: usize) -> [f64; 2] {
    let f = |v: u32| v as f64 / 4_294_967_296.0;
    let c = ((order[pair] >> (4 * r)) & 15) as usize;
    let (cx, cy) = (c % SUB, c / SUB);
    let q = points[env.child(pair, cx, cy)];
    [(cx as f64 + f(q[0])) / SUB as f64, (cy as f64 + f(q[1])) / SUB as f64]
}

/// The progressive locations (where the optimisation starts).
pub fn progressive_start(env: &Environment, points: &[[u32; 2]], order: &[u64]) -> Locations {
    let pairs = points.len();
    let mut loc = vec![[0.0; 2]; pairs * SLOTS];
    for p in 0..pairs {
        for k in 1..=COUNTS {
            for r in 0..k {
                loc[p * SLOTS + slot(k, r)] = progressive_location(env, points, order, p, r);
            }
        }
    }
    Locations { loc }
}

/// Runs the post-ranking optimisation from the progressive locations of
/// the tile set (`points`, packed `order`) on `env`'s torus. `progress(i,
/// n)` counts iterations.
pub fn post_optimise(
    env: &Environment,
    points: &[[u32; 2]],
    order: &[u64],
    iterations: usize,
    coherence: Coherence,
    seed: u64,
    mut progress: impl FnMut(usize, usize),
) -> Result<Locations, String> {
    let pairs = points.len();
    if pairs != env.per_axis() * env.per_axis() || order.len() != pairs {
        return Err(format!("{pairs} points and {} orders for {} ID pairs", order.len(), env.per_axis().pow(2)));
    }
    let mut post = progressive_start(env, points, order);
    // One optimiser per count k ≥ 2; group p·k + r is sample r of pair p.
    let mut counts: Vec<(usize, TileGroups)> = (2..=COUNTS)
        .map(|k| {
            let items = |p: usize| (0..k).map(|r| (p * k + r, p * SLOTS + slot(k, r))).collect();
            TileGroups::new(env, &post.loc, items).map(|g| (k, g))
        })
        .collect::<Result<_, _>>()?;
    for it in 0..iterations {
        for (k, g) in &mut counts {
            g.o.lloyd_fpo_iteration(seed.wrapping_add((it * 16 + *k) as u64));
            g.read(&mut post.loc);
        }
        smooth(env, points, order, &mut post, coherence);
        for (_, g) in &mut counts {
            g.write(&post.loc);
            // A refused shift (it would leave the tile) keeps the optimiser's
            // position: read it back so the table is what was optimised.
            g.read(&mut post.loc);
        }
        progress(it + 1, iterations);
    }
    Ok(post)
}

/// The multi-class spacing repair ([`repair_multiclass`]) applied to each
/// count k = 2…15 on its own, with the k samples of a tile as k classes
/// and only the union's target (`spacing` of r_max for k per tile): after
/// the optimiser, the few samples closer than that move to the nearest
/// candidate in their tile that keeps it. Count 1 is uniform ART and stays.
/// Returns how many samples still miss the target (0 for the shipped
/// table).
pub fn repair_postopt(env: &Environment, post: &mut Locations, spacing: f64, seed: u64) -> usize {
    let pairs = env.per_axis() * env.per_axis();
    let mut missed = 0;
    for k in 2..=COUNTS {
        let at = |g: usize| (g / k) * SLOTS + slot(k, g % k);
        let mut set = MultiClassSet { k, loc: (0..pairs * k).map(|g| post.loc[at(g)]).collect() };
        let t = RepairTargets { class: 0.0, union: spacing };
        missed += repair_multiclass(env, &mut set, t, REPAIR_SWEEPS, seed.wrapping_add(k as u64));
        for (g, u) in set.loc.into_iter().enumerate() {
            post.loc[at(g)] = u;
        }
    }
    missed
}

/// Blends each sample's locations over the counts toward their Gaussian
/// low-pass; sample 0 at count 1 and the count-16 anchor (the carrying
/// child's point) stay fixed.
fn smooth(env: &Environment, points: &[[u32; 2]], order: &[u64], post: &mut Locations, c: Coherence) {
    if c.blend <= 0.0 {
        return;
    }
    let w = |d: f64| (-d * d / (2.0 * c.sigma * c.sigma)).exp();
    for p in 0..points.len() {
        for r in 0..COUNTS {
            // Counts r+1 ..= 15, then the anchor at 16.
            let mut list: Vec<[f64; 2]> = (r + 1..=COUNTS).map(|k| post.loc[p * SLOTS + slot(k, r)]).collect();
            list.push(progressive_location(env, points, order, p, r));
            let lows: Vec<[f64; 2]> = (0..list.len())
                .map(|a| {
                    let (mut sx, mut sy, mut sw) = (0.0, 0.0, 0.0);
                    for (b, q) in list.iter().enumerate() {
                        let g = w(a as f64 - b as f64);
                        sx += g * q[0];
                        sy += g * q[1];
                        sw += g;
                    }
                    [sx / sw, sy / sw]
                })
                .collect();
            for (a, k) in (r + 1..=COUNTS).enumerate() {
                if k == 1 {
                    continue;
                }
                let v = &mut post.loc[p * SLOTS + slot(k, r)];
                let t = [v[0] + c.blend * (lows[a][0] - v[0]), v[1] + c.blend * (lows[a][1] - v[1])];
                *v = [t[0].clamp(0.0, ONE_BELOW), t[1].clamp(0.0, ONE_BELOW)];
            }
        }
    }
}

/// The largest f64 below 1.
const ONE_BELOW: f64 = 1.0 - f64::EPSILON / 2.0;
