//! AA Patterns offline (thesis ch. 3): the structural maps of Algorithm 3.1,
//! the periodic approximation AA(p/q) that shares their IDs and contexts,
//! Algorithm 3.2 on it with the toolbox, and the table file.
//!
//! Everything runs on exact integers: α/2 is the 64-bit fraction the runtime
//! uses (`a / 2⁶⁴`), thresholds are `u64`, and the rational pattern works in
//! units of 1/(2q). So the IDs table-gen assigns are the runtime's IDs.

use crate::analysis::eval::Quality;
use crate::analysis::peers::rng;
use crate::analysis::pointset::{Domain, Point};
use crate::optimise::{Optimiser, PushPull};
use crate::table::format::{self, Array, Param, SamplerKind};
use bluegrid::aa::{Aa, AaTables, AaWindow, FRAC_BITS};
use rand::Rng;

/// α/2 for the default α = (5 − √3)/2 of thesis §3.5.1 in 2⁻⁶⁴ units:
/// ⌊(5 − √3)/4 · 2⁶⁴⌋ = 5·2⁶² − ⌈√3·2⁶²⌉, from an exact integer square root.
pub fn default_alpha_half() -> u64 {
    let s = (3u128 << 124).isqrt();
    ((5u128 << 62) - (s + 1)) as u64
}

/// The set range t = α/2 − ½ in 2⁻⁶⁴ units.
pub fn set_range(a: u64) -> u64 {
    a.wrapping_sub(1 << 63)
}

/// One threshold of Algorithm 3.1 and the grid offset that made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Threshold {
    /// Threshold value in 2⁻⁶⁴ units.
    pub value: u64,
    /// Offset x along the row.
    pub offset: i64,
    /// `t − dX(x)` (a right delimiter) rather than `1 − dX(x)`.
    pub right: bool,
}

/// How far Algorithm 3.1 looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// Offsets up to this many steps on each side (window width 2h + 1).
    HalfWidth(u32),
    /// Grow the window until at least this many IDs per axis.
    Ids(usize),
}

/// The 1-D structural map: sorted thresholds over offsets ±1..=±half_width.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Structure {
    /// α/2 in 2⁻⁶⁴ units.
    pub a: u64,
    /// Half-width of the ID window.
    pub half_width: u32,
    /// Thresholds sorted by value.
    pub thresholds: Vec<Threshold>,
}

fn threshold_of(a: u64, x: i64) -> Option<Threshold> {
    let t = set_range(a);
    let d = a.wrapping_mul(x as u64);
    if d < t {
        Some(Threshold { value: t - d, offset: x, right: true })
    } else if d.wrapping_neg() < t {
        Some(Threshold { value: d.wrapping_neg(), offset: x, right: false })
    } else {
        None
    }
}

/// Algorithm 3.1 for α/2 = a/2⁶⁴.
pub fn structure(a: u64, limit: Limit) -> Result<Structure, String> {
    bluegrid::aa::check_alpha(a).map_err(|e| e.to_string())?;
    let mut thresholds = Vec::new();
    let mut i = 0u32;
    loop {
        let done = match limit {
            Limit::HalfWidth(h) => i >= h,
            Limit::Ids(n) => thresholds.len() + 1 >= n,
        };
        if done {
            break;
        }
        if i >= 1 << 20 {
            return Err("Algorithm 3.1 did not reach the requested number of IDs".into());
        }
        i += 1;
        for x in [i as i64, -(i as i64)] {
            if let Some(th) = threshold_of(a, x) {
                thresholds.push(th);
            }
        }
    }
    thresholds.sort_by_key(|t| t.value);
    if thresholds.windows(2).any(|w| w[0].value == w[1].value) {
        return Err("two thresholds coincide; choose another α".into());
    }
    Ok(Structure { a, half_width: i, thresholds })
}

impl Structure {
    /// IDs per axis, N (thresholds + 1).
    pub fn ids(&self) -> usize {
        self.thresholds.len() + 1
    }

    /// Threshold values in order, as the runtime table stores them.
    pub fn values(&self) -> Vec<u64> {
        self.thresholds.iter().map(|t| t.value).collect()
    }

    /// ID of an index: the number of thresholds at or below it.
    pub fn id_of(&self, d: u64) -> usize {
        self.thresholds.partition_point(|t| t.value <= d)
    }

    /// IDs with more than one context of `r` steps: those whose interval is
    /// split by the thresholds of offsets half_width+1 ..= half_width+r
    /// (thesis §3.4.1, "Contexts").
    pub fn multi_context_ids(&self, r: u32) -> usize {
        let mut split = vec![false; self.ids()];
        for i in self.half_width + 1..=self.half_width + r {
            for x in [i as i64, -(i as i64)] {
                if let Some(th) = threshold_of(self.a, x) {
                    split[self.id_of(th.value)] = true;
                }
            }
        }
        split.iter().filter(|&&s| s).count()
    }
}

/// Convergents p/q of α = a/2⁶³ with q < 2³², in exact integer arithmetic.
pub fn convergents(a: u64) -> Vec<(u64, u64)> {
    let (mut num, mut den) = (a as u128, 1u128 << 63);
    let (mut p0, mut q0, mut p1, mut q1) = (1u128, 0u128, 0u128, 1u128);
    let mut out = Vec::new();
    while den != 0 {
        let k = num / den;
        let (p, q) = (k * p0 + p1, k * q0 + q1);
        if q >= 1 << 32 {
            break;
        }
        out.push((p as u64, q as u64));
        (p1, q1, p0, q0) = (p0, q0, p, q);
        (num, den) = (den, num - k * den);
    }
    out
}

/// The periodic pattern AA(p/q) (period 2q) standing in for AA(α) during
/// optimisation (thesis §3.5).
#[derive(Clone, Debug)]
pub struct Periodic {
    /// Numerator.
    pub p: u64,
    /// Denominator; the period is 2q.
    pub q: u64,
    /// Set grid points of one period, row by row.
    pub grid: Vec<[u64; 2]>,
    /// Per point `[ID(dX), ID(dY)]`, the IDs of AA(α).
    pub ids: Vec<[u16; 2]>,
}

impl Periodic {
    /// Period 2q in grid steps.
    pub fn period(&self) -> u64 {
        2 * self.q
    }
}

/// Thresholds of AA(p/q) over the same offsets, in units of 1/(2q): the
/// value, sorted in the order of `offsets`' α thresholds if they agree.
fn rational_threshold(p: u64, q: u64, x: i64) -> Option<(u64, bool)> {
    let m = 2 * q as i128;
    let tq = (p - q) as i128;
    let r = (p as i128 * x as i128).rem_euclid(m);
    if r < tq {
        Some(((tq - r) as u64, true))
    } else if m - r < tq {
        Some(((m - r) as u64, false))
    } else {
        None
    }
}

/// Whether AA(p/q) orders the thresholds of offsets ±1..=±width exactly as
/// AA(α) does, with no ties (they then share all IDs of that window).
pub fn shares_structure(a: u64, p: u64, q: u64, width: u32) -> bool {
    let s = match structure(a, Limit::HalfWidth(width)) {
        Ok(s) => s,
        Err(_) => return false,
    };
    let mut prev = 0u64;
    let mut count = 0;
    for th in &s.thresholds {
        match rational_threshold(p, q, th.offset) {
            Some((v, right)) if right == th.right && v > prev => prev = v,
            _ => return false,
        }
        count += 1;
    }
    // No offset may make a rational threshold that α does not make.
    let extra = (1..=width as i64).flat_map(|i| [i, -i]).filter(|&x| rational_threshold(p, q, x).is_some()).count();
    extra == count
}

/// Builds AA(p/q) for the first convergent of α that shares the structure
/// (and `context` more steps of contexts), gives every ID at least one
/// point, and holds at least `min_points` points.
pub fn periodic(s: &Structure, context: u32, min_points: usize) -> Result<Periodic, String> {
    for (p, q) in convergents(s.a) {
        if q < 2 || (p - q) as u128 * ((p - q) as u128) < min_points as u128 {
            continue;
        }
        if (p - q) * (p - q) > 1 << 22 {
            break;
        }
        if !shares_structure(s.a, p, q, s.half_width + context) {
            continue;
        }
        let (m, tq) = (2 * q, p - q);
        // Rational thresholds in the order of α's (checked above).
        let th: Vec<u64> =
            s.thresholds.iter().filter_map(|t| rational_threshold(p, q, t.offset)).map(|v| v.0).collect();
        let id_of = |r: u64| th.partition_point(|&v| v <= r) as u16;
        let covered = {
            let mut seen = vec![false; s.ids()];
            for r in 0..tq {
                seen[id_of(r) as usize] = true;
            }
            seen.iter().all(|&b| b)
        };
        if !covered {
            continue;
        }
        let mut grid = Vec::new();
        let mut ids = Vec::new();
        for y in 0..m {
            for x in 0..m {
                let rx = (p * x + q * y) % m;
                let ry = (p * y + q * x) % m;
                if rx < tq && ry < tq {
                    grid.push([x, y]);
                    ids.push([id_of(rx), id_of(ry)]);
                }
            }
        }
        return Ok(Periodic { p, q, grid, ids });
    }
    Err(format!(
        "no convergent of α with at most 4M points shares {} IDs per axis with {context} context steps",
        s.ids()
    ))
}

/// The noise profiles `table-gen aa` makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Profile {
    /// Blue noise by push-pull (thesis ch. 6) with grouped moves.
    PushPull,
    /// Lloyd then local FPO steps (the §3.5.1 variant: the farthest point
    /// inside the hull of the immediate neighbours), grouped.
    Fpo,
    /// A step profile: low-frequency power minimised below a cut-off by
    /// gradient descent on the exact periodogram, grouped.
    Step,
}

impl Profile {
    /// All profiles.
    pub const ALL: [Profile; 3] = [Profile::PushPull, Profile::Fpo, Profile::Step];

    /// Name used in files and features.
    pub fn name(self) -> &'static str {
        match self {
            Profile::PushPull => "pushpull",
            Profile::Fpo => "fpo",
            Profile::Step => "step",
        }
    }

    /// Parses a profile name.
    pub fn parse(s: &str) -> Result<Profile, String> {
        Profile::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| format!("unknown AA profile {s:?}; expected pushpull, fpo or step"))
    }

    /// How the profile is made, for docs and reports.
    pub fn describe(self) -> &'static str {
        match self {
            Profile::PushPull => "push-pull, rf 0.85, rc 0.67, ∆max 0.0386, moves shared by ID",
            Profile::Fpo => "20 Lloyd passes then 80 Lloyd–FPO passes, displacements averaged by ID",
            Profile::Step => "gradient descent on Σ P(k) over 0 < |k| < 0.85·√n, gradients averaged by ID",
        }
    }
}

/// Options of [`make`].
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Profile to optimise.
    pub profile: Profile,
    /// IDs per axis requested (Algorithm 3.1 stops at or just above it).
    pub ids: usize,
    /// How far Algorithm 3.1 looks: `Limit::Ids(ids)` by default, or an ID
    /// window half-width.
    pub limit: Limit,
    /// Context steps the periodic pattern must share beyond the ID window.
    pub context: u32,
    /// Smallest optimisation set.
    pub min_points: usize,
    /// Seed.
    pub seed: u64,
}

impl Default for Options {
    /// The thesis set-up of §3.5.1: 63 IDs per axis, 4-step contexts.
    fn default() -> Self {
        Options { profile: Profile::PushPull, ids: 63, limit: Limit::Ids(63), context: 4, min_points: 4096, seed: 1 }
    }
}

/// A made table, before encoding.
#[derive(Clone, Debug)]
pub struct Made {
    /// The structural map.
    pub structure: Structure,
    /// The periodic pattern optimised.
    pub periodic: Periodic,
    /// The runtime arrays: thresholds, buckets and the displacement map
    /// `[row][col][x, y]` in 2⁻¹² grid steps.
    pub arrays: Loaded,
    /// The optimised periodic set, with the quantised displacements, on the
    /// unit torus.
    pub points: Vec<Point>,
}

/// What `progress` hears from [`make`]: the stage and its position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Iteration within the optimiser.
    pub iteration: usize,
    /// Iterations planned.
    pub of: usize,
    /// A figure of merit of the current state (moves, or band power).
    pub value: f64,
}

/// Iterations of the Lloyd and Lloyd–FPO passes of the `fpo` profile.
const FPO_PASSES: (usize, usize) = (20, 80);
/// Iteration bound of the `pushpull` profile.
const PUSHPULL_ITERS: usize = 400;

/// Runs Algorithm 3.2 for `opts` on AA((5 − √3)/2) and quantises the map.
pub fn make(opts: &Options, mut progress: impl FnMut(Progress)) -> Result<Made, String> {
    make_with_alpha(default_alpha_half(), opts, &mut progress)
}

/// [`make`] for any α/2 = `a`/2⁶⁴.
pub fn make_with_alpha(a: u64, opts: &Options, progress: &mut dyn FnMut(Progress)) -> Result<Made, String> {
    let limit = match opts.limit {
        Limit::Ids(_) => Limit::Ids(opts.ids),
        w => w,
    };
    if opts.ids < 2 || opts.ids > 4096 {
        return Err(format!("--ids must be in 2..=4096, got {}", opts.ids));
    }
    let s = structure(a, limit)?;
    if s.ids() > 4096 {
        return Err(format!("the window gives {} IDs per axis; at most 4096", s.ids()));
    }
    let per = periodic(&s, opts.context, opts.min_points)?;
    let n = s.ids();
    let m = per.period() as f64;
    let group: Vec<u32> = per.ids.iter().map(|id| id[1] as u32 * n as u32 + id[0] as u32).collect();
    // A tiny shared jitter per ID breaks the grid's cocircular ties without
    // separating points that must move together.
    let mut r = rng(opts.seed);
    let jitter: Vec<Point> = (0..n * n).map(|_| [r.random_range(-0.01..0.01), r.random_range(-0.01..0.01)]).collect();
    let home: Vec<Point> = per.grid.iter().map(|g| [g[0] as f64 / m, g[1] as f64 / m]).collect();
    let start: Vec<Point> = home
        .iter()
        .zip(&group)
        .map(|(h, &g)| {
            crate::optimise::torus::wrap_point([h[0] + jitter[g as usize][0] / m, h[1] + jitter[g as usize][1] / m])
        })
        .collect();
    let seed = opts.seed;
    let positions: Vec<Point> = match opts.profile {
        Profile::PushPull => {
            let mut o =
                Optimiser::new(&start).map_err(|e| e.to_string())?.with_groups(&group).map_err(|e| e.to_string())?;
            let params = PushPull { max_iters: PUSHPULL_ITERS, ..PushPull::default() };
            o.push_pull(&params, seed, |p| {
                progress(Progress { iteration: p.iteration, of: PUSHPULL_ITERS, value: p.moves as f64 })
            })
            .map_err(|e| e.to_string())?;
            o.positions().to_vec()
        }
        Profile::Fpo => {
            let mut o =
                Optimiser::new(&start).map_err(|e| e.to_string())?.with_groups(&group).map_err(|e| e.to_string())?;
            let total = FPO_PASSES.0 + FPO_PASSES.1;
            for it in 0..FPO_PASSES.0 {
                let moves = o.lloyd_iteration();
                progress(Progress { iteration: it + 1, of: total, value: moves as f64 });
            }
            for it in 0..FPO_PASSES.1 {
                let moves = o.lloyd_fpo_iteration(seed.wrapping_add(it as u64));
                progress(Progress { iteration: FPO_PASSES.0 + it + 1, of: total, value: moves as f64 });
            }
            o.positions().to_vec()
        }
        Profile::Step => {
            let mut pts = start.clone();
            let band = crate::optimise::spectral::Band::default();
            crate::optimise::spectral::minimise_band(&mut pts, &group, &band, |it, v| {
                progress(Progress { iteration: it, of: band.iters, value: v })
            })?;
            pts
        }
    };
    // One displacement per ID: the mean over its points (they agree up to
    // rounding, having moved together), in grid steps.
    let mut sum = vec![[0.0f64; 3]; n * n];
    for ((p, h), &g) in positions.iter().zip(&home).zip(&group) {
        let d = Domain::UNIT_TORUS.delta(*h, *p);
        let e = &mut sum[g as usize];
        e[0] += d[0] * m;
        e[1] += d[1] * m;
        e[2] += 1.0;
    }
    // The optimisers are translation invariant and may drift the whole set;
    // removing the mean keeps displacements (and the runtime margin) local.
    let total: f64 = sum.iter().map(|e| e[2]).sum();
    let drift = [sum.iter().map(|e| e[0]).sum::<f64>() / total, sum.iter().map(|e| e[1]).sum::<f64>() / total];
    let one = (1u32 << FRAC_BITS) as f64;
    let mut displacements = vec![0i16; 2 * n * n];
    for (g, e) in sum.iter().enumerate() {
        if e[2] == 0.0 {
            return Err(format!("ID {g} holds no point of the periodic pattern"));
        }
        for k in 0..2 {
            let v = ((e[k] / e[2] - drift[k]) * one).round();
            if v.abs() > i16::MAX as f64 {
                return Err(format!("ID {g} moved {:.2} grid steps; a table holds at most 7.99", v / one));
            }
            displacements[2 * g + k] = v as i16;
        }
    }
    let points: Vec<Point> = per
        .grid
        .iter()
        .zip(&group)
        .map(|(gp, &g)| {
            let d = [displacements[2 * g as usize] as f64 / one, displacements[2 * g as usize + 1] as f64 / one];
            crate::optimise::torus::wrap_point([(gp[0] as f64 + d[0]) / m, (gp[1] as f64 + d[1]) / m])
        })
        .collect();
    let thresholds = s.values();
    let (bucket_bits, bucket_base, bucket_thr) = crate::table::checks::aa_buckets(&thresholds, set_range(a))?;
    let arrays = Loaded { a, thresholds, bucket_bits, bucket_base, bucket_thr, displacements };
    Ok(Made { structure: s, periodic: per, arrays, points })
}

/// Samples of a square window expected to hold about `n` points, at
/// `origin`, mapped to the unit square.
pub fn window_points(aa: &Aa<'_>, n: usize, origin: [i64; 2]) -> Result<Vec<Point>, String> {
    let w = AaWindow::for_count(origin, n as u64, aa.density()).map_err(|e| e.to_string())?;
    let mut out = vec![[0.0f64; 2]; aa.count(&w)];
    let k = aa.fill_unit_f64(&w, &mut out);
    out.truncate(k);
    Ok(out)
}

impl Options {
    /// The table's profile name: the profile, suffixed with the requested
    /// IDs per axis unless it is the default 63 (e.g. `fpo16`), or with the
    /// window width when the window was given (e.g. `fpow99`).
    pub fn table_name(&self) -> String {
        match self.limit {
            Limit::HalfWidth(h) => format!("{}w{}", self.profile.name(), 2 * h + 1),
            Limit::Ids(_) if self.ids == Options::default().ids => self.profile.name().to_string(),
            Limit::Ids(_) => format!("{}{}", self.profile.name(), self.ids),
        }
    }
}

/// Encodes a made table as `tables/aa-<profile>.bin`, with the measures of
/// the optimised periodic set as parameters.
pub fn encode(made: &Made, opts: &Options, reference: &Quality) -> Result<Vec<u8>, String> {
    let n = made.structure.ids() as u32;
    let params = vec![
        Param { name: "ids".into(), value: n as i64 },
        Param { name: "half_width".into(), value: made.structure.half_width as i64 },
        Param { name: "context".into(), value: opts.context as i64 },
        Param { name: "p".into(), value: made.periodic.p as i64 },
        Param { name: "q".into(), value: made.periodic.q as i64 },
        Param { name: "points".into(), value: made.periodic.grid.len() as i64 },
        Param { name: "bucket_bits".into(), value: made.arrays.bucket_bits as i64 },
        Param { name: "seed".into(), value: opts.seed as i64 },
        Param { name: "reference_dmin_e4".into(), value: (reference.dmin * 1e4).round() as i64 },
        Param { name: "reference_nu_eff_e4".into(), value: (reference.nu_eff * 1e4).round() as i64 },
    ];
    let arrays = vec![
        Array::from_u64("alpha_half", vec![1], &[made.structure.a]),
        Array::from_u64("thresholds", vec![made.arrays.thresholds.len() as u32], &made.arrays.thresholds),
        Array::from_u16("bucket_base", vec![made.arrays.bucket_base.len() as u32], &made.arrays.bucket_base),
        Array::from_u64("bucket_thr", vec![made.arrays.bucket_thr.len() as u32], &made.arrays.bucket_thr),
        Array::from_i16("displacements", vec![n, n, 2], &made.arrays.displacements),
    ];
    format::encode(SamplerKind::Aa, &opts.table_name(), params, arrays).map_err(|e| e.to_string())
}

/// The arrays of a decoded AA table, owned, ready to lend to [`Aa::new`].
#[derive(Clone, Debug)]
pub struct Loaded {
    /// α/2 in 2⁻⁶⁴ units.
    pub a: u64,
    /// Thresholds.
    pub thresholds: Vec<u64>,
    /// Bucket width exponent.
    pub bucket_bits: u32,
    /// Bucket IDs.
    pub bucket_base: Vec<u16>,
    /// Bucket thresholds.
    pub bucket_thr: Vec<u64>,
    /// Displacement map.
    pub displacements: Vec<i16>,
}

impl Loaded {
    /// Reads the arrays of a checked table.
    pub fn from_table(table: &format::Table) -> Result<Loaded, String> {
        crate::table::checks::check_aa(table)?;
        let get = |name: &str| table.array(name).map(|a| a.values_u64()).unwrap_or_default();
        Ok(Loaded {
            a: get("alpha_half")[0],
            thresholds: get("thresholds"),
            bucket_bits: table.param("bucket_bits").unwrap_or(0) as u32,
            bucket_base: get("bucket_base").into_iter().map(|v| v as u16).collect(),
            bucket_thr: get("bucket_thr"),
            displacements: get("displacements").into_iter().map(|v| v as i16).collect(),
        })
    }

    /// Reads `tables/aa-<profile>.bin` of the workspace.
    pub fn from_profile(profile: &str) -> Result<Loaded, String> {
        Loaded::from_table(&crate::table::shipped_table(&format!("aa-{profile}"))?)
    }

    /// The runtime view of these arrays.
    pub fn tables(&self) -> AaTables<'_> {
        AaTables {
            thresholds: &self.thresholds,
            bucket_bits: self.bucket_bits,
            bucket_base: &self.bucket_base,
            bucket_thr: &self.bucket_thr,
            displacements: &self.displacements,
        }
    }

    /// The runtime pattern over these arrays.
    pub fn pattern(&self) -> Result<Aa<'_>, String> {
        Aa::new(self.a, self.tables()).map_err(|e| e.to_string())
    }
}

/// One row of the AA table-size trade (thesis Fig. 3.16).
#[derive(Clone, Debug)]
pub struct TradeRow {
    /// Table name, e.g. `fpo16`.
    pub profile: String,
    /// IDs per axis.
    pub ids: u16,
    /// Bytes of runtime tables.
    pub bytes: usize,
    /// Largest displacement in grid steps.
    pub margin: i64,
    /// The periodic set the table was learnt from, AA(p/q).
    pub p_q: (i64, i64),
    /// dmin and ν_eff of that set (on its torus).
    pub reference: (f64, f64),
    /// Runtime windows of ≈4096 and ≈65536 points (in the plane).
    pub runtime: [Quality; 2],
    /// Quick in-process rate of `fill_unit_f32` over a ≈1M-point window.
    pub points_per_second: f64,
}

/// Measures every AA table in `tables/` named in `profiles`.
pub fn trade_study(profiles: &[&str], origin: [i64; 2]) -> Result<Vec<TradeRow>, String> {
    let mut rows = Vec::new();
    for &profile in profiles {
        let table = crate::table::shipped_table(&format!("aa-{profile}"))?;
        let l = Loaded::from_table(&table)?;
        let a = l.pattern()?;
        let p = |k: &str| table.param(k).unwrap_or(0);
        let runtime = [
            Quality::of(&window_points(&a, 4096, origin)?, false)?,
            Quality::of(&window_points(&a, 65536, origin)?, false)?,
        ];
        let w = AaWindow::for_count(origin, 1 << 20, a.density()).map_err(|e| e.to_string())?;
        let mut buf = vec![[0.0f32; 2]; a.count(&w)];
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t = std::time::Instant::now();
            std::hint::black_box(a.fill_unit_f32(&w, &mut buf));
            best = best.min(t.elapsed().as_secs_f64());
        }
        rows.push(TradeRow {
            profile: profile.to_string(),
            ids: a.ids_per_axis(),
            bytes: a.table_bytes(),
            margin: a.margin(),
            p_q: (p("p"), p("q")),
            reference: (p("reference_dmin_e4") as f64 / 1e4, p("reference_nu_eff_e4") as f64 / 1e4),
            runtime,
            points_per_second: buf.len() as f64 / best,
        });
    }
    Ok(rows)
}

/// Markdown table of [`trade_study`] rows.
pub fn trade_markdown(rows: &[TradeRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "| table | IDs/axis | bytes | margin | learnt on | ref dmin | ref ν_eff | dmin 4k | ν_eff 4k | anis. 4k (dB) | dmin 65k | ν_eff 65k | anis. 65k (dB) | points/s (quick) |\n\
         |---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let [a, b] = &r.runtime;
        let _ = writeln!(
            s,
            "| aa-{} | {} | {} | {} | AA({}/{}) | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | {:.3} | {:.3} | {:.2} | {:.3e} |",
            r.profile,
            r.ids,
            r.bytes,
            r.margin,
            r.p_q.0,
            r.p_q.1,
            r.reference.0,
            r.reference.1,
            a.dmin,
            a.nu_eff,
            a.anisotropy,
            b.dmin,
            b.nu_eff,
            b.anisotropy,
            r.points_per_second
        );
    }
    s
}
