//! Algorithm 3.2 on the periodic AA(p/q): the noise profiles, the options of
//! `table-gen aa`, the grouped optimisation that shares one displacement per
//! ID pair, and the table file.

use super::*;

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

impl Options {
    /// The table's profile name: the profile, suffixed with the requested
    /// IDs per axis unless it is the default 63 (e.g. `fpo16`), or with the
    /// window width when the window was given (e.g. `fpow99`).
    pub fn table_name(&self) -> String {
        match self.limit {
            Limit::HalfWidth(h) => format!("{}w{}", self.profile.name(), 2 * h + 1),
            Limit::Ids(_) => {
                crate::table::registry::sized(self.profile.name(), self.ids as u32, Options::default().ids as u32)
            }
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
        let named = |e: String| format!("tables/aa-{profile}.bin: {e}");
        let loaded = Loaded::from_table(&crate::table::shipped_table(&format!("aa-{profile}"))?).map_err(named)?;
        // What the runtime's constructor refuses, refused here with the file's name.
        loaded.pattern().map_err(named)?;
        Ok(loaded)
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
