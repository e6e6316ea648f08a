//! The `table-gen` command line: make bluegrid's tables, print points,
//! measure point sets, and the report.

pub mod report;

use crate::analysis::{eval, plot, pointset, spectrum};
use crate::samplers;
use clap::{Parser, Subcommand};
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "table-gen", version, about = "Offline optimiser, table builder and point-set analysis for bluegrid")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Print N points of a sampler, one `x y` per line, exactly.
    Points {
        /// Sampler name (see `table-gen points --list`).
        #[arg(required_unless_present = "list")]
        sampler: Option<String>,
        /// Number of points.
        #[arg(long, default_value_t = 1024)]
        n: usize,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// List the available samplers.
        #[arg(long)]
        list: bool,
        /// Density of `art-adaptive`: ramp or gauss (scaled so its integral
        /// is N; the count is then about N).
        #[arg(long, default_value = "ramp")]
        density: String,
    },
    /// Measure a point file (`x y` per line in [0,1)²).
    Eval {
        /// The point file; `-` reads standard input.
        file: PathBuf,
        /// Write a four-panel summary image.
        #[arg(long)]
        png: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// Measure in the plane (a crop of an unbounded pattern) instead of
        /// on the torus.
        #[arg(long)]
        plane: bool,
        /// Largest frequency of the periodogram (default 6·√n).
        #[arg(long)]
        max_freq: Option<usize>,
        /// Measure despite coincident points (dmin is then 0).
        #[arg(long)]
        allow_duplicates: bool,
    },
    /// Push-pull blue-noise optimisation (thesis ch. 6) on the unit torus.
    Pushpull {
        /// Number of points.
        #[arg(long, default_value_t = 4096)]
        n: usize,
        /// Target conflict radius, relative to r_max.
        #[arg(long, default_value_t = 0.85)]
        rf: f64,
        /// Target coverage radius, relative to r_max.
        #[arg(long, default_value_t = 0.67)]
        rc: f64,
        /// Capacity tolerance ∆max, relative to the mean cell area.
        #[arg(long, default_value_t = 0.0386)]
        capacity: f64,
        /// Skip the capacity step.
        #[arg(long)]
        no_capacity: bool,
        /// Starting set.
        #[arg(long, value_enum, default_value_t = Init::Jitter)]
        init: Init,
        /// Seed of the start and of the visiting order.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Iteration bound (per stage).
        #[arg(long, default_value_t = 1000)]
        max_iters: usize,
        /// Reach hard targets through this many easier ones (continuation).
        #[arg(long, default_value_t = 1)]
        stages: usize,
        /// Output point file (`x y` per line).
        #[arg(long)]
        out: PathBuf,
        /// Also write a summary image.
        #[arg(long)]
        png: Option<PathBuf>,
    },
    /// Make an LDBN table: stratified reference, Algorithm 4.2, swap search.
    Ldbn {
        /// Reference profile: pushpull or lloydfpo.
        #[arg(long, default_value = "pushpull")]
        profile: String,
        /// Table size t (a power of two).
        #[arg(long, default_value_t = 128)]
        t: usize,
        /// Chunk size m (a power of two, at most 16 and at most t).
        #[arg(long, default_value_t = 16)]
        m: usize,
        /// Seed of the reference optimisation.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Passes of the permutation swap search (0 = plain Algorithm 4.2).
        #[arg(long, default_value_t = 4)]
        swap_passes: usize,
        /// Output folder.
        #[arg(long, default_value = "tables")]
        out_dir: PathBuf,
    },
    /// Make an AA Patterns table: Algorithm 3.1 IDs, Algorithm 3.2 on AA(p/q).
    Aa {
        /// Noise profile: pushpull, fpo or step.
        #[arg(long, default_value = "pushpull")]
        profile: String,
        /// IDs per axis (Algorithm 3.1 stops at this or one more); other than
        /// 63 it suffixes the table name, e.g. `aa-fpo16`.
        #[arg(long, default_value_t = 63)]
        ids: usize,
        /// Instead of --ids: the ID window width W (offsets ±W/2), as
        /// Algorithm 3.1 allows; names the table `<profile>w<W>`.
        #[arg(long, conflicts_with = "ids")]
        window: Option<u32>,
        /// Context steps the periodic pattern must share beyond the ID window.
        #[arg(long, default_value_t = 4)]
        context: u32,
        /// Smallest periodic optimisation set.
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
    },
    /// Make an ART table: 21-letter Thue–Morse IDs on the 96×96 torus,
    /// Algorithm 5.1 (Lloyd–FPO) with snapping, ranking.
    Art {
        /// Length of the ID strings (21 gives 64 IDs per axis).
        #[arg(long, default_value_t = 21)]
        ids_bits: u32,
        /// Torus period in tiles (a prefix of T that holds every factor of
        /// length n + 2r; 96 for n = 21, r = 6).
        #[arg(long, default_value_t = 96)]
        period: u32,
        /// Lloyd–FPO iterations, each followed by snapping.
        #[arg(long, default_value_t = 20)]
        iterations: usize,
        /// Seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "tables")]
        out_dir: PathBuf,
    },
    /// LDBN speed/accuracy trade: t in 32..=256, m in 1..=32 (writes a table).
    LdbnTrade {
        /// Largest table size.
        #[arg(long, default_value_t = 256)]
        t_max: usize,
        /// Output file.
        #[arg(long, default_value = "out/ldbn-trade.md")]
        out: PathBuf,
    },
    /// The main job: measure every sampler and write out/report.md.
    Report {
        /// Points per sampler (a perfect square).
        #[arg(long, default_value_t = 4096)]
        n: usize,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Seed.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Init {
    /// Uniform random points.
    Random,
    /// A jittered grid (n a square) or jittered cells taken row by row.
    Jitter,
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command.unwrap_or(Command::Report { n: 4096, out: PathBuf::from("out"), seed: 0 }) {
        Command::Points { sampler, n, seed, list, density } => {
            if list {
                println!("{}", samplers::names().join("\n"));
                return Ok(());
            }
            let name = sampler.unwrap_or_default();
            let pts = samplers::generate_with(&name, n, seed, &density)?;
            let mut out = std::io::BufWriter::new(std::io::stdout().lock());
            out.write_all(pointset::format_points(&pts).as_bytes()).map_err(|e| e.to_string())?;
            out.flush().map_err(|e| e.to_string())
        }
        Command::Eval { file, png, json, plane, max_freq, allow_duplicates } => {
            let text = if file.as_os_str() == "-" {
                std::io::read_to_string(std::io::stdin()).map_err(|e| format!("standard input: {e}"))?
            } else {
                std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?
            };
            let (pts, lines) = pointset::parse_points(&text, 3).map_err(|e| format!("{}: {e}", file.display()))?;
            let dups = pointset::duplicates(&pts);
            if let Some(&(a, b)) = dups.first() {
                let msg = format!(
                    "{}: line {} repeats the point of line {} ({} {}); {} duplicate(s) in all, so dmin = 0",
                    file.display(),
                    lines[b],
                    lines[a],
                    pts[a][0],
                    pts[a][1],
                    dups.len()
                );
                if !allow_duplicates {
                    return Err(msg + " (pass --allow-duplicates to measure anyway)");
                }
                eprintln!("warning: {msg}");
            }
            let domain = if plane { pointset::Domain::UNIT_PLANE } else { pointset::Domain::UNIT_TORUS };
            let fmax = max_freq.unwrap_or_else(|| spectrum::default_fmax(pts.len())).max(1);
            let e = eval::evaluate(&pts, domain, fmax);
            if json {
                println!("{}", e.json());
            } else {
                print!("{}", e.text());
            }
            if let Some(path) = png {
                plot::summary(&pts, [1.0, 1.0], &e.spectrum)
                    .save(&path)
                    .map_err(|err| format!("{}: {err}", path.display()))?;
                eprintln!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Pushpull { n, rf, rc, capacity, no_capacity, init, seed, max_iters, stages, out, png } => {
            use crate::optimise::{init as start, Optimiser, PushPull};
            let params = PushPull { rf, rc, capacity: (!no_capacity).then_some(capacity), max_iters };
            params.validate().map_err(|e| e.to_string())?;
            if n < 3 {
                return Err(format!("--n must be at least 3, got {n}"));
            }
            let pts = match init {
                Init::Random => start::random(n, seed),
                Init::Jitter => start::jitter(n, seed),
            };
            let mut o = Optimiser::new(&pts).map_err(|e| e.to_string())?;
            let bar = indicatif::ProgressBar::new((max_iters * stages.max(1)) as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{spinner} iteration {pos} {msg} [{elapsed}]")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner()),
            );
            let t = std::time::Instant::now();
            let outcome = o
                .push_pull_staged(&params, stages, seed, |stage, p| {
                    bar.inc(1);
                    bar.set_message(format!("stage {stage}: {} moves, {:.1}% stable", p.moves, 100.0 * p.stable));
                })
                .map_err(|e| e.to_string())?;
            bar.finish_and_clear();
            eprintln!("{} in {:.2} s", outcome.summary(), t.elapsed().as_secs_f64());
            std::fs::write(&out, pointset::format_points(o.positions()))
                .map_err(|e| format!("{}: {e}", out.display()))?;
            let e = eval::evaluate(o.positions(), pointset::Domain::UNIT_TORUS, spectrum::default_fmax(n));
            print!("{}", e.text());
            eprintln!("wrote {}", out.display());
            if let Some(path) = png {
                plot::summary(o.positions(), [1.0, 1.0], &e.spectrum)
                    .save(&path)
                    .map_err(|err| format!("{}: {err}", path.display()))?;
                eprintln!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Ldbn { profile, t, m, seed, swap_passes, out_dir } => {
            use crate::samplers::ldbn;
            let pow2 = |v: usize| v > 0 && v.is_power_of_two();
            if !pow2(t) || !pow2(m) || m > t || m > 16 {
                return Err(format!("t and m must be powers of two with m <= t and m <= 16 (got t = {t}, m = {m})"));
            }
            let bar = indicatif::ProgressBar::new(1);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {msg} [{elapsed}]")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar.set_message(format!("optimising the {t}x{t} {profile} reference"));
            let reference = ldbn::reference(&profile, t, seed, |i, k| {
                bar.set_length(k as u64);
                bar.set_position(i as u64);
            })?;
            bar.set_message("Algorithm 4.2 and swap search");
            let mut entries = ldbn::match_reference(&reference, t, m);
            let measure = |p: &[pointset::Point]| {
                crate::analysis::spatial::spatial_stats(p, pointset::Domain::UNIT_TORUS).map_err(|e| e.to_string())
            };
            let r = measure(&reference)?;
            let before = measure(&ldbn::period_points(&entries, t, m))?;
            let kept = ldbn::optimise_swaps(&mut entries, t, m, swap_passes);
            let after = measure(&ldbn::period_points(&entries, t, m))?;
            bar.finish_and_clear();
            eprintln!("reference ({}): dmin {:.4}, rc {:.4}", ldbn::describe(&profile), r.dmin, r.rc);
            eprintln!("Algorithm 4.2 (m = {m}): dmin {:.4}, rc {:.4}", before.dmin, before.rc);
            eprintln!("after {kept} swaps: dmin {:.4}, rc {:.4}", after.dmin, after.rc);
            let fmax = (2.0 * t as f64).ceil() as usize;
            let (sr, sl) =
                (spectrum::spectrum(&reference, fmax), spectrum::spectrum(&ldbn::period_points(&entries, t, m), fmax));
            eprintln!(
                "spectrum: nu_eff reference {:.4}, table {:.4}; radial power distance (RMS) {:.4}",
                sr.effective_nyquist(),
                sl.effective_nyquist(),
                spectrum::radial_distance(&sr, &sl)
            );
            let bytes = ldbn::encode(&profile, t, m, seed, &entries, ldbn::ReferenceMeasures::of(&reference, t))?;
            std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
            let path = out_dir.join(format!("ldbn-{profile}.bin"));
            std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {}", path.display());
            Ok(())
        }
        Command::Aa { profile, ids, window, context, min_points, seed, out_dir, png } => {
            use crate::samplers::aa;
            let limit = match window {
                Some(w) if w >= 2 => aa::Limit::HalfWidth(w / 2),
                Some(w) => return Err(format!("--window must be at least 2, got {w}")),
                None => aa::Limit::Ids(ids),
            };
            let opts = aa::Options { profile: aa::Profile::parse(&profile)?, ids, limit, context, min_points, seed };
            let bar = indicatif::ProgressBar::new(1);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {msg} [{elapsed}]")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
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
            std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
            let path = out_dir.join(format!("aa-{}.bin", opts.table_name()));
            std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
            if let Some(img) = png {
                let s = spectrum::spectrum(&pts, spectrum::default_fmax(pts.len()));
                plot::summary(&pts, [1.0, 1.0], &s).save(&img).map_err(|e| format!("{}: {e}", img.display()))?;
                eprintln!("wrote {}", img.display());
            }
            println!("wrote {}", path.display());
            Ok(())
        }
        Command::Art { ids_bits, period, iterations, seed, out_dir } => {
            use crate::samplers::art;
            let env = art::Environment::new(ids_bits, period)?;
            if !art::StringIds::prefix_holds_all_factors(period, ids_bits + 2) {
                return Err(format!("a {period}-letter torus misses some pairs of neighbouring {ids_bits}-letter IDs"));
            }
            let bar = indicatif::ProgressBar::new(iterations as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} Lloyd–FPO + snapping [{elapsed}]")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            let t = std::time::Instant::now();
            let tiles = art::optimise(env, iterations, seed, |i, _| bar.set_position(i as u64))?;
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
            std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
            let path = out_dir.join(format!("art-{profile}.bin"));
            std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
            println!("wrote {}", path.display());
            Ok(())
        }
        Command::LdbnTrade { t_max, out } => {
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
            if let Some(dir) = out.parent() {
                std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            }
            std::fs::write(&out, &text).map_err(|e| format!("{}: {e}", out.display()))?;
            print!("{text}");
            eprintln!("wrote {}", out.display());
            Ok(())
        }
        Command::Report { n, out, seed } => {
            let opts = report::ReportOptions { n, out, seed, ..Default::default() };
            let path = report::run(&opts, true)?;
            println!("wrote {} (and one PNG per sampler beside it)", path.display());
            Ok(())
        }
    }
}

/// Parses the arguments, runs the subcommand, and reports an error in one
/// line on stderr with a non-zero exit.
pub fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
