//! The table builders: `table-gen ldbn`, `aa`, `art`, and the LDBN trade
//! study. Each writes `tables/<sampler>-<profile>.bin` (or the folder given),
//! deterministically from its seed.

use super::{bar, in_range, write_file};
use crate::analysis::{eval, plot, pointset, spectrum};
use std::path::PathBuf;

/// Largest LDBN table side: the reference has t² points (512² = 262,144).
pub const MAX_LDBN_T: usize = 512;
/// Fewest AA IDs per axis: with fewer, the periodic set's groups hold
/// hundreds of points each, and a grouped move costs as many
/// re-triangulations, so the optimisation practically never ends.
pub const MIN_AA_IDS: usize = 8;
/// Most AA IDs per axis (the build check's bound).
pub const MAX_AA_IDS: usize = 4096;

/// Arguments of `table-gen ldbn`.
#[derive(clap::Args)]
pub struct LdbnArgs {
    /// Reference profile: pushpull or lloydfpo.
    #[arg(long, default_value = "pushpull")]
    profile: String,
    /// Table size t (a power of two, at most 512).
    #[arg(long, default_value_t = 128)]
    t: usize,
    /// Chunk size m (a power of two, at most 16 and at most t).
    #[arg(long, default_value_t = 16)]
    m: usize,
    /// Seed of the reference optimisation.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Passes of the permutation swap search (0 = plain Algorithm 4.2; at most 64).
    #[arg(long, default_value_t = 4)]
    swap_passes: usize,
    /// Output folder.
    #[arg(long, default_value = "tables")]
    out_dir: PathBuf,
}

/// Arguments of `table-gen aa`.
#[derive(clap::Args)]
pub struct AaArgs {
    /// Noise profile: pushpull, fpo or step.
    #[arg(long, default_value = "pushpull")]
    profile: String,
    /// IDs per axis (8..=4096; Algorithm 3.1 stops at this or one more);
    /// other than 63 it suffixes the table name, e.g. `aa-fpo16`.
    #[arg(long, default_value_t = 63)]
    ids: usize,
    /// Instead of --ids: the ID window width W (offsets ±W/2), as
    /// Algorithm 3.1 allows; names the table `<profile>w<W>`.
    #[arg(long, conflicts_with = "ids")]
    window: Option<u32>,
    /// Context steps the periodic pattern must share beyond the ID window (at most 64).
    #[arg(long, default_value_t = 4)]
    context: u32,
    /// Smallest periodic optimisation set (at most 2²⁰).
    #[arg(long, default_value_t = 4096)]
    min_points: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder.
    #[arg(long, default_value = "tables")]
    out_dir: PathBuf,
    /// Also write a summary image of the runtime output (≈4096 points).
    #[arg(long)]
    png: Option<PathBuf>,
}

/// Arguments of `table-gen art`.
#[derive(clap::Args)]
pub struct ArtArgs {
    /// Length of the ID strings (21 gives 64 IDs per axis; 3..=32).
    #[arg(long, default_value_t = 21)]
    ids_bits: u32,
    /// Torus period in tiles (a prefix of T that holds every factor of
    /// length n + 2r; 96 for n = 21, r = 6; at most 256).
    #[arg(long, default_value_t = 96)]
    period: u32,
    /// Lloyd–FPO iterations, each followed by snapping (at most 1000).
    #[arg(long, default_value_t = 20)]
    iterations: usize,
    /// Visit orders between octaves, 1..=15: one per step j → j + 1
    /// samples per cell, the last serving every later step (1 gives a
    /// 99 KB table, 15 the shipped 558 KB one).
    #[arg(long, default_value_t = 15)]
    visit_orders: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder.
    #[arg(long, default_value = "tables")]
    out_dir: PathBuf,
}

/// Arguments of `table-gen art-postopt`.
#[derive(clap::Args)]
pub struct ArtPostoptArgs {
    /// Iterations, each one Lloyd–FPO pass per count and one coherence
    /// blend (at most 1000).
    #[arg(long, default_value_t = crate::samplers::art::POSTOPT_ITERATIONS)]
    iterations: usize,
    /// Gaussian σ, in counts, of the coherence low-pass (0.1..=8).
    #[arg(long, default_value_t = crate::samplers::art::COHERENCE.sigma)]
    sigma: f64,
    /// Blend toward the low-pass per iteration (0..=1; 0 turns coherence off).
    #[arg(long, default_value_t = crate::samplers::art::COHERENCE.blend)]
    blend: f64,
    /// Spacing the final repair gives every count, in units of its r_max
    /// (0..1; 0 turns the repair off).
    #[arg(long, default_value_t = crate::samplers::art::POSTOPT_SPACING)]
    spacing: f64,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder.
    #[arg(long, default_value = "tables")]
    out_dir: PathBuf,
    /// Measure and print, do not write the table.
    #[arg(long)]
    dry_run: bool,
}

/// Arguments of `table-gen art-multiclass`.
#[derive(clap::Args)]
pub struct ArtMulticlassArgs {
    /// Iterations, each a Lloyd–FPO pass per class, then Lloyd steps over
    /// all classes (at most 1000).
    #[arg(long, default_value_t = crate::samplers::art::MULTICLASS_ITERATIONS)]
    iterations: usize,
    /// Same-class spacing the final repair aims for, in units of one
    /// class's r_max (0..1; 0 turns the repair off).
    #[arg(long, default_value_t = crate::samplers::art::REPAIR.class)]
    class_target: f64,
    /// Spacing between any two samples the repair aims for, in units of the
    /// union's r_max (0..1).
    #[arg(long, default_value_t = crate::samplers::art::REPAIR.union)]
    union_target: f64,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Output folder.
    #[arg(long, default_value = "tables")]
    out_dir: PathBuf,
    /// Measure and print, do not write the table.
    #[arg(long)]
    dry_run: bool,
}

/// Arguments of `table-gen ldbn-trade`.
#[derive(clap::Args)]
pub struct TradeArgs {
    /// Largest table size (32..=512).
    #[arg(long, default_value_t = 256)]
    t_max: usize,
    /// Output file.
    #[arg(long, default_value = "out/ldbn-trade.md")]
    out: PathBuf,
}

/// `table-gen ldbn`: reference, Algorithm 4.2, swap search, table file.
pub fn ldbn(a: LdbnArgs) -> Result<(), String> {
    use crate::samplers::ldbn;
    let LdbnArgs { profile, t, m, seed, swap_passes, out_dir } = a;
    in_range("t", t, 2, MAX_LDBN_T)?;
    in_range("swap-passes", swap_passes, 0, 64)?;
    let pow2 = |v: usize| v > 0 && v.is_power_of_two();
    if !pow2(t) || !pow2(m) || m > t || m > 16 {
        return Err(format!("t and m must be powers of two with m <= t and m <= 16 (got t = {t}, m = {m})"));
    }
    let bar = bar(1, "{bar:30} {msg} [{elapsed}]");
    bar.set_message(format!("optimising the {t}x{t} {profile} reference"));
    let reference = ldbn::reference(&profile, t, seed, |i, k| {
        bar.set_length(k as u64);
        bar.set_position(i as u64);
    })?;
    bar.set_message("Algorithm 4.2 and swap search");
    let measure = |p: &[pointset::Point]| {
        crate::analysis::spatial::spatial_stats(p, pointset::Domain::UNIT_TORUS).map_err(|e| e.to_string())
    };
    let r = measure(&reference)?;
    let before = measure(&ldbn::period_points(&ldbn::match_reference(&reference, t, m), t, m))?;
    let (entries, [kept, balanced]) = ldbn::build_entries(&profile, &reference, t, m, swap_passes);
    let after = measure(&ldbn::period_points(&entries, t, m))?;
    bar.finish_and_clear();
    eprintln!("reference ({}): dmin {:.4}, rc {:.4}", ldbn::describe(&profile), r.dmin, r.rc);
    eprintln!("Algorithm 4.2 (m = {m}): dmin {:.4}, rc {:.4}", before.dmin, before.rc);
    eprintln!("after {kept} dmin swaps and {balanced} discrepancy swaps: dmin {:.4}, rc {:.4}", after.dmin, after.rc);
    let star = |k: u32| {
        let l = ldbn::period_points(&entries, t, m);
        // The k×k window at the origin is the lower-left corner of the period.
        let w: Vec<pointset::Point> = l
            .iter()
            .enumerate()
            .filter(|(q, _)| q % t < k as usize && q / t < k as usize)
            .map(|(_, p)| [p[0] * t as f64 / k as f64, p[1] * t as f64 / k as f64])
            .collect();
        crate::analysis::discrepancy::star_discrepancy(&w)
    };
    eprintln!(
        "D* of the windows at the origin: {}",
        [32u32, 64, 128]
            .iter()
            .filter(|&&k| k as usize <= t)
            .map(|&k| format!("{k}×{k} {:.6}", star(k)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let fmax = (2.0 * t as f64).ceil() as usize;
    let (sr, sl) =
        (spectrum::spectrum(&reference, fmax), spectrum::spectrum(&ldbn::period_points(&entries, t, m), fmax));
    eprintln!(
        "spectrum: nu_eff reference {:.4}, table {:.4}; radial power distance (RMS) {:.4}",
        sr.effective_nyquist(),
        sl.effective_nyquist(),
        spectrum::radial_distance(&sr, &sl)
    );
    // Table sizes other than 128 suffix the name (`balanced64`).
    let name = crate::table::registry::sized(&profile, t as u32, 128);
    let bytes = ldbn::encode(&name, t, m, seed, &entries, ldbn::ReferenceMeasures::of(&reference, t))?;
    let path = out_dir.join(format!("ldbn-{name}.bin"));
    write_file(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen aa`: Algorithm 3.1, the periodic AA(p/q), Algorithm 3.2.
pub fn aa(a: AaArgs) -> Result<(), String> {
    use crate::samplers::aa;
    let AaArgs { profile, ids, window, context, min_points, seed, out_dir, png } = a;
    in_range("ids", ids, MIN_AA_IDS, MAX_AA_IDS)?;
    in_range("context", context, 0, 64)?;
    in_range("min-points", min_points, 1, 1 << 20)?;
    let limit = match window {
        Some(w) => aa::Limit::HalfWidth(in_range("window", w, 2 * MIN_AA_IDS as u32, 2 * MAX_AA_IDS as u32)? / 2),
        None => aa::Limit::Ids(ids),
    };
    let opts = aa::Options { profile: aa::Profile::parse(&profile)?, ids, limit, context, min_points, seed };
    let bar = bar(1, "{bar:30} {pos}/{len} {msg} [{elapsed}]");
    bar.set_message(format!("Algorithm 3.2, {}", opts.profile.describe()));
    let t = std::time::Instant::now();
    let made = aa::make(&opts, |p| {
        bar.set_length(p.of as u64);
        bar.set_position(p.iteration as u64);
    })?;
    bar.finish_and_clear();
    let per = &made.periodic;
    eprintln!(
        "{} IDs per axis (window ±{}), {} with several {context}-step contexts; AA({}/{}): {} points; {:.1} s",
        made.structure.ids(),
        made.structure.half_width,
        made.structure.multi_context_ids(context),
        per.p,
        per.q,
        per.grid.len(),
        t.elapsed().as_secs_f64()
    );
    let reference = eval::Quality::of(&made.points, true)?;
    let runtime = made.arrays.pattern()?;
    let pts = aa::window_points(&runtime, 4096, [1 << 31, -(1 << 33)])?;
    let out = eval::Quality::of(&pts, false)?;
    eprintln!(
        "periodic optimised set: dmin {:.4}, nu_eff {:.4}; runtime window of {} points (plane): dmin {:.4}, nu_eff {:.4}, anisotropy {:.2} dB; table {} bytes",
        reference.dmin, reference.nu_eff, out.n, out.dmin, out.nu_eff, out.anisotropy, runtime.table_bytes()
    );
    let bytes = aa::encode(&made, &opts, &reference)?;
    let path = out_dir.join(format!("aa-{}.bin", opts.table_name()));
    write_file(&path, bytes)?;
    if let Some(img) = png {
        let s = spectrum::spectrum(&pts, spectrum::default_fmax(pts.len()));
        plot::summary(&pts, [1.0, 1.0], &s).save(&img).map_err(|e| format!("{}: {e}", img.display()))?;
        eprintln!("wrote {}", img.display());
    }
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen art`: the optimisation torus, Algorithm 5.1, ranking (void-and-cluster
/// refined by the prefix-energy swap search).
pub fn art(a: ArtArgs) -> Result<(), String> {
    use crate::samplers::art;
    let ArtArgs { ids_bits, period, iterations, visit_orders, seed, out_dir } = a;
    in_range("ids-bits", ids_bits, 3, 32)?;
    in_range("period", period, 1, 256)?;
    in_range("iterations", iterations, 0, 1000)?;
    in_range("visit-orders", visit_orders, 1, 15)?;
    let env = art::Environment::new(ids_bits, period)?;
    if !art::StringIds::prefix_holds_all_factors(period, ids_bits + 2) {
        return Err(format!("a {period}-letter torus misses some pairs of neighbouring {ids_bits}-letter IDs"));
    }
    let bar = bar(
        (iterations + art::RANK_PASSES + visit_orders * art::VISIT_PASSES) as u64,
        "{bar:30} {pos}/{len} Lloyd–FPO + snapping, then ranking and visit-order passes (each stops when one makes no swap) [{elapsed}]",
    );
    let t = std::time::Instant::now();
    let passes = [art::RANK_PASSES, visit_orders, art::VISIT_PASSES];
    let tiles = art::optimise(env, iterations, passes, seed, |i, _| bar.set_position(i as u64))?;
    bar.finish_and_clear();
    let q = eval::Quality::of(&tiles.torus, true)?;
    eprintln!(
        "{} IDs per axis, {period}×{period} torus: dmin {:.4}, nu_eff {:.4}, anisotropy {:.2} dB ({:.1} s)",
        tiles.env.per_axis(),
        q.dmin,
        q.nu_eff,
        q.anisotropy,
        t.elapsed().as_secs_f64()
    );
    let profile = "lloydfpo";
    let bytes = art::encode(&tiles, profile, iterations, seed, &q)?;
    let path = out_dir.join(format!("art-{profile}.bin"));
    write_file(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen art-postopt`: post-ranking optimisation (§5.6.2) of the
/// shipped `art-lloydfpo` tile set.
pub fn art_postopt(a: ArtPostoptArgs) -> Result<(), String> {
    use crate::samplers::art;
    let ArtPostoptArgs { iterations, sigma, blend, spacing, seed, out_dir, dry_run } = a;
    in_range("iterations", iterations, 0, 1000)?;
    in_range("sigma", sigma, 0.1, 8.0)?;
    in_range("blend", blend, 0.0, 1.0)?;
    if !(0.0..1.0).contains(&spacing) {
        return Err(format!("--spacing must be in [0, 1), got {spacing}"));
    }
    let l = art::Loaded::from_profile("lloydfpo")?;
    let env = art::Environment::new(21, l.torus_ids.len() as u32)?;
    let points: Vec<[u32; 2]> = l.points.chunks(2).map(|c| [c[0], c[1]]).collect();
    let bar =
        bar(iterations as u64, "{bar:30} {pos}/{len} iterations: Lloyd–FPO per count, then coherence [{elapsed}]");
    let t = std::time::Instant::now();
    let post =
        art::post_optimise(&env, &points, &l.order, iterations, art::Coherence { sigma, blend }, seed, |i, _| {
            bar.set_position(i as u64)
        })?;
    bar.finish_and_clear();
    let mut post = post;
    if spacing > 0.0 {
        let missed = art::repair_postopt(&env, &mut post, spacing, seed);
        eprintln!("repair to {spacing:.2} r_max per count: {missed} samples still miss it");
    }
    eprintln!("{iterations} iterations in {:.1} s", t.elapsed().as_secs_f64());
    let tiles = l.tiles()?;
    let start = art::progressive_start(&env, &points, &l.order);
    eprintln!("k per tile (24×24 tiles): progressive nu_eff/dmin -> post-optimised nu_eff/dmin");
    for k in 1..=art::COUNTS {
        let q = |loc: &[[f64; 2]]| eval::Quality::of(&art::window_points(&tiles, loc, k, 24, [0, 0]), false);
        let (a, b) = (q(&start.loc)?, q(&post.loc)?);
        eprintln!("{k:2}: {:.3}/{:.3} -> {:.3}/{:.3}", a.nu_eff, a.dmin, b.nu_eff, b.dmin);
    }
    if dry_run {
        return Ok(());
    }
    let bytes = art::encode_postopt(&post, &l, iterations, seed, art::Coherence { sigma, blend }, spacing)?;
    let path = out_dir.join("art-postopt.bin");
    write_file(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen art-multiclass`: multi-class ART (§5.4.2) for 2, 3 and 4
/// classes, optimised, repaired, measured (per class and union, about
/// 4,096 points, from the encoded table) and written to
/// `tables/art-multiclass.bin`.
pub fn art_multiclass(a: ArtMulticlassArgs) -> Result<(), String> {
    use crate::samplers::art;
    let ArtMulticlassArgs { iterations, class_target, union_target, seed, out_dir, dry_run } = a;
    in_range("iterations", iterations, 0, 1000)?;
    for (name, v) in [("class-target", class_target), ("union-target", union_target)] {
        if !(0.0..1.0).contains(&v) {
            return Err(format!("--{name} must be in [0, 1), got {v}"));
        }
    }
    let targets = (class_target > 0.0 || union_target > 0.0)
        .then_some(art::RepairTargets { class: class_target, union: union_target });
    let env = art::Environment::new(art::MULTICLASS_ID_BITS, art::MULTICLASS_PERIOD)?;
    let bar = bar(
        (iterations * art::CLASS_COUNTS.len()) as u64,
        "{bar:30} {pos}/{len} iterations (2, 3, 4 classes): Lloyd–FPO per class, then over all [{elapsed}]",
    );
    let t = std::time::Instant::now();
    let (mut sets, mut missed) = (Vec::new(), Vec::new());
    for (n, &k) in art::CLASS_COUNTS.iter().enumerate() {
        let (set, m) = art::optimise_multiclass(&env, k, iterations, seed, targets, |i, _| {
            bar.set_position((n * iterations + i) as u64)
        })?;
        sets.push(set);
        missed.push(m.to_string());
    }
    bar.finish_and_clear();
    eprintln!("{} IDs per axis, {} iterations in {:.1} s", env.per_axis(), iterations, t.elapsed().as_secs_f64());
    if let Some(t) = targets {
        eprintln!(
            "repair to {:.2} (class) / {:.2} (union) r_max: {} samples still miss a target (K = 2, 3, 4)",
            t.class,
            t.union,
            missed.join(", ")
        );
    }
    let bytes = art::encode_multiclass(&env, &sets, iterations, seed, targets)?;
    let tables = art::MultiClassTables::from_bytes(&bytes)?;
    let mc = tables.sampler()?;
    eprintln!("{} bytes of tables; nu_eff/dmin in the plane, about 4,096 points at the origin:", mc.table_bytes());
    for k in mc.classes() {
        let pts = art::multiclass_points(&mc, 4096, k, 0)?;
        let (u, per) = art::multiclass_quality(&pts, k)?;
        let classes: Vec<String> = per.iter().map(|q| format!("{:.3}/{:.3}", q.nu_eff, q.dmin)).collect();
        eprintln!("K = {k}: {} points, union {:.3}/{:.3}; classes {}", pts.len(), u.nu_eff, u.dmin, classes.join(" "));
    }
    if dry_run {
        return Ok(());
    }
    let path = out_dir.join("art-multiclass.bin");
    write_file(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen ldbn-trade`: the t × m trade table.
pub fn ldbn_trade(a: TradeArgs) -> Result<(), String> {
    let TradeArgs { t_max, out } = a;
    in_range("t-max", t_max, 32, MAX_LDBN_T)?;
    let ts: Vec<usize> = [32, 64, 128, 256, 512].into_iter().filter(|&t| t <= t_max).collect();
    if ts.is_empty() {
        return Err(format!("--t-max must be at least 32, got {t_max}"));
    }
    let cache = out.parent().map(|d| d.join("cache"));
    let bar = indicatif::ProgressBar::new_spinner();
    let rows = crate::samplers::ldbn::trade_study(&ts, &[1, 2, 4, 8, 16, 32], 1, cache.as_deref(), |m| {
        bar.set_message(m.to_string());
        bar.tick();
    })?;
    bar.finish_and_clear();
    let text = crate::samplers::ldbn::trade_markdown(&rows);
    write_file(&out, &text)?;
    print!("{text}");
    eprintln!("wrote {}", out.display());
    Ok(())
}
