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

/// k samples in every tile of a `side`×`side` window of the plane tiling
/// (tile pairs from `art`), from `loc` (`pairs · SLOTS` in-tile positions),
/// in the window's [0, 1)².
pub fn window_points(art: &Art<'_>, loc: &[[f64; 2]], k: usize, side: u32, origin: [u32; 2]) -> Vec<Point> {
    let mut pts = Vec::with_capacity(side as usize * side as usize * k);
    for ty in 0..side {
        for tx in 0..side {
            let p = art.pair(origin[0].wrapping_add(tx), origin[1].wrapping_add(ty));
            for r in 0..k {
                let u = loc[p * SLOTS + slot(k, r)];
                pts.push([(tx as f64 + u[0]) / side as f64, (ty as f64 + u[1]) / side as f64]);
            }
        }
    }
    pts
}

/// Encodes post-optimised locations as `tables/art-postopt.bin`: 16-bit
/// in-tile coordinates, `[pairs][SLOTS][x, y]`, with the checksum of the
/// `art-lloydfpo` table they were made from (build.rs refuses a pair that
/// does not match).
pub fn encode_postopt(
    post: &Locations,
    base: &Loaded,
    iterations: usize,
    seed: u64,
    coherence: Coherence,
    spacing: f64,
) -> Result<Vec<u8>, String> {
    use crate::table::format::{self, Array, Param, SamplerKind};
    let pairs = (base.kids.len() / SUB).pow(2);
    if post.loc.len() != pairs * SLOTS {
        return Err(format!("{} locations for {pairs} pairs", post.loc.len()));
    }
    let params = vec![
        Param { name: "ids".into(), value: (base.kids.len() / SUB) as i64 },
        Param { name: "counts".into(), value: COUNTS as i64 },
        Param { name: "base_checksum".into(), value: base.checksum as i64 },
        Param { name: "iterations".into(), value: iterations as i64 },
        Param { name: "seed".into(), value: seed as i64 },
        Param { name: "sigma_e3".into(), value: (coherence.sigma * 1e3).round() as i64 },
        Param { name: "blend_e3".into(), value: (coherence.blend * 1e3).round() as i64 },
        Param { name: "spacing_e3".into(), value: (spacing * 1e3).round() as i64 },
    ];
    let arrays = vec![Array::from_u16("locations", vec![pairs as u32, SLOTS as u32, 2], &post.fixed())];
    format::encode(SamplerKind::Art, "postopt", params, arrays).map_err(|e| e.to_string())
}

/// The locations of `tables/art-postopt.bin`, checked against the tile set
/// `base` they were made from.
pub fn load_postopt(base: &Loaded) -> Result<Vec<u16>, String> {
    let table = crate::table::shipped_table("art-postopt")?;
    crate::table::checks::check_art_postopt(&table)?;
    if table.param("base_checksum") != Some(base.checksum as i64) {
        return Err("tables/art-postopt.bin was made from another art-lloydfpo.bin; run table-gen art-postopt".into());
    }
    Ok(table.array("locations").map(|a| a.values_u64().into_iter().map(|v| v as u16).collect()).unwrap_or_default())
}

/// About `n` post-optimised samples at constant density over the unit
/// square ([`PostOpt::plan`]'s window and count), in a window at the seed's
/// origin.
pub fn postopt_points(post: &PostOpt<'_>, n: usize, seed: u64) -> Result<Vec<Point>, String> {
    let (side, k) = post.plan(n as u64).map_err(|e| e.to_string())?;
    let w = ArtWindow::new(origin(seed), [side, side]).map_err(|e| e.to_string())?;
    let mut out = vec![[0.0f32; 2]; side as usize * side as usize * k as usize];
    let got = post.fill_uniform(&w, k, &mut out).map_err(|e| e.to_string())?;
    Ok(out[..got].iter().map(|p| [p[0] as f64, p[1] as f64]).collect())
}

/// Counts of the post-optimised study (issue 14's goals are at 1,000,
/// 2,000, 3,000 and 10,000).
const STUDY_COUNTS: [usize; 7] = [256, 1000, 2000, 3000, 4096, 10000, 16384];

/// The report's post-optimisation section: every count per tile,
/// progressive against post-optimised; the study counts through
/// [`PostOpt::plan`]; adaptive counts; and the Fig. 5.10-style figure.
pub fn postopt_markdown(seed: u64, png: Option<&std::path::Path>) -> Result<String, String> {
    use crate::analysis::eval::Quality;
    use std::fmt::Write as _;
    let l = Loaded::from_profile("lloydfpo")?;
    let a = l.tiles()?;
    let loc = load_postopt(&l)?;
    let post = PostOpt::new(a, &loc).map_err(|e| e.to_string())?;
    let table = crate::table::shipped_table("art-postopt")?;
    let p = |k: &str| table.param(k).unwrap_or(0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nPost-ranking optimisation (§5.6.2, `table-gen art-postopt`): every ID pair holds its own locations for \
         each count of 1…15 samples per tile, {} bytes (16-bit in-tile coordinates) on top of `art-lloydfpo`; \
         {} iterations of Lloyd–FPO per count on the 96×96 torus, each followed by a coherence blend of {:.2} \
         toward a Gaussian low-pass (σ = {:.1} counts) of every sample's locations, anchored at the child that \
         carries it in the next octave; then a spacing repair to {:.2} r_max per count. ν_eff / dmin in the \
         plane, a 24×24-tile window:\n",
        post.table_bytes(),
        p("iterations"),
        p("blend_e3") as f64 / 1e3,
        p("sigma_e3") as f64 / 1e3,
        p("spacing_e3") as f64 / 1e3,
    );
    let _ = writeln!(s, "| samples per tile | progressive | post-optimised |\n|---:|---:|---:|");
    let o = origin(seed);
    let window = |side: u32, k: u32| -> Result<Vec<Point>, String> {
        let w = ArtWindow::new(o, [side, side]).map_err(|e| e.to_string())?;
        let mut out = vec![[0.0f32; 2]; (side * side * k) as usize];
        post.fill_uniform(&w, k, &mut out).map_err(|e| e.to_string())?;
        Ok(out.iter().map(|p| [p[0] as f64, p[1] as f64]).collect())
    };
    for k in 1..=COUNTS as u32 {
        let (pr, po) = (Quality::of(&per_tile_points(&a, k, 24, seed), false)?, Quality::of(&window(24, k)?, false)?);
        let _ = writeln!(s, "| {k} | {:.2} / {:.2} | {:.2} / {:.2} |", pr.nu_eff, pr.dmin, po.nu_eff, po.dmin);
    }
    let _ = writeln!(
        s,
        "\nAbout N samples at constant density over the unit square: `PostOpt::plan` picks the square window \
         and the count per tile whose product is closest to N (`table-gen points art-postopt --n N`). The \
         progressive column is N samples of one tile.\n\n\
         | N | plan: tiles, per tile | drawn | post-optimised | progressive, one tile |\n|---:|---|---:|---:|---:|"
    );
    for n in STUDY_COUNTS {
        let (side, k) = post.plan(n as u64).map_err(|e| e.to_string())?;
        let pts = window(side, k)?;
        let (q, pr) = (Quality::of(&pts, false)?, Quality::of(&progressive_points(&a, n, seed), false)?);
        let _ = writeln!(
            s,
            "| {n} | {side}×{side}, {k} | {} | {:.2} / {:.2} | {:.2} / {:.2} |",
            pts.len(),
            q.nu_eff,
            q.dmin,
            pr.nu_eff,
            pr.dmin
        );
    }
    let _ = writeln!(s, "\n| adaptive, post-optimised | expected | drawn |\n|---|---:|---:|");
    for kind in [DensityKind::Ramp, DensityKind::Gauss] {
        let n = 200_000;
        let w = ArtWindow::new(origin(seed), [8, 8]).map_err(|e| e.to_string())?;
        let scale = n as f64 / kind.integral();
        let d = FnDensity::new(move |p| scale * kind.shape(p), scale).map_err(|e| e.to_string())?;
        let got = post.adaptive(&w, &d, |_| ()).map_err(|e| e.to_string())?;
        let _ = writeln!(s, "| {kind:?} | {n} | {got} |");
    }
    if let Some(path) = png {
        use crate::analysis::chart::{points_grid_png, PointRow};
        let ks: Vec<u32> = (1..=COUNTS as u32).step_by(2).collect();
        let side = 3u32;
        let to_tiles = |pts: Vec<Point>| pts.into_iter().map(|p| (p[0] * side as f64, p[1] * side as f64)).collect();
        let progressive: Vec<Vec<(f64, f64)>> =
            ks.iter().map(|&k| to_tiles(per_tile_points(&a, k, side, seed))).collect();
        let optimised: Vec<Vec<(f64, f64)>> =
            ks.iter().map(|&k| window(side, k).map(to_tiles)).collect::<Result<_, _>>()?;
        points_grid_png(
            path,
            "ART at k samples per tile (SPT): progressive against post-optimised (thesis Fig. 5.10)",
            "3×3 tiles of art-lloydfpo and art-postopt at the same origin. Progressive: the first k ranked children of \
             each tile; post-optimised: the tile's own k locations.",
            &ks.iter().map(|k| format!("{k} SPT")).collect::<Vec<_>>(),
            (side as f64, "tiles"),
            &[PointRow { name: "progressive", sets: progressive }, PointRow { name: "post-optimised", sets: optimised }],
        )?;
        let _ = writeln!(s, "\n![ART progressive against post-optimised](art-postopt.png)");
    }
    Ok(s)
}
