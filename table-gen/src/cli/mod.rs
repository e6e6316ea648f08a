//! The `table-gen` command line: make bluegrid's tables, print points,
//! measure point sets, and the report. One file per subcommand, each with
//! its arguments, their limits, and the function that runs it.
//!
//! Bad input never panics or runs without bound: every number has a
//! documented range, and an error is one line on stderr with exit code 2.

pub mod frontier;
pub mod gpu;
pub mod list;
pub mod measure;
pub mod pixels;
pub mod points;
pub mod pushpull;
pub mod report;
pub mod scatter;
pub mod screen_error;
pub mod tables;

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::path::Path;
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
    Points(points::PointsArgs),
    /// Points at least D apart over a world rectangle, in world units.
    Scatter(scatter::ScatterArgs),
    /// A renderer's pixel samples, `x y` per line in image-plane coordinates.
    Pixels(pixels::PixelsArgs),
    /// A pixel sampler's screen-space error beside its peers (blur2, RMSE).
    ScreenError(screen_error::ScreenErrorArgs),
    /// The names the other subcommands take (samplers, profiles, GPU paths).
    List(list::ListArgs),
    /// The WGSL module of a sampler: LDBN, ART or AA (validated with naga).
    Wgsl(gpu::WgslArgs),
    /// `points` of a sampler computed on a GPU through wgpu (feature `gpu`),
    /// bit for bit; `table-gen list --gpu` names them.
    GpuPoints(gpu::GpuPointsArgs),
    /// Measure a point file (`x y` per line in [0,1)²).
    Eval(measure::EvalArgs),
    /// Push-pull blue-noise optimisation (thesis ch. 6) on the unit torus.
    Pushpull(pushpull::PushpullArgs),
    /// Make an LDBN table: stratified reference, Algorithm 4.2, swap search.
    Ldbn(tables::LdbnArgs),
    /// Make an AA Patterns table: Algorithm 3.1 IDs, Algorithm 3.2 on AA(p/q).
    Aa(tables::AaArgs),
    /// Make an ART table: 21-letter Thue–Morse IDs on the 96×96 torus,
    /// Algorithm 5.1 (Lloyd–FPO) with snapping, ranking.
    Art(tables::ArtArgs),
    /// Make the post-optimised ART table (§5.6.2) from `art-lloydfpo`: own
    /// locations for every count of 1…15 samples per tile.
    ArtPostopt(tables::ArtPostoptArgs),
    /// Make the multi-class ART table (§5.4.2): 2, 3 and 4 classes, one
    /// sample per class per tile, 44×44 IDs on the 48×48 torus.
    ArtMulticlass(tables::ArtMulticlassArgs),
    /// Make the screen tile of `bluegrid::pixel::ScreenSampler`: a Morton
    /// pixel order whose digit permutations minimise the blurred error of
    /// random edges at 1, 4, 16 and 64 spp.
    ScreenTile(tables::ScreenTileArgs),
    /// LDBN speed/accuracy trade: t in 32..=256, m in 1..=32 (writes a table).
    LdbnTrade(tables::TradeArgs),
    /// The main job: measure every sampler and write out/report.md.
    Report(report::ReportArgs),
}

/// Runs `table-gen` on `args` (the program name first).
pub fn run<I: IntoIterator<Item = T>, T: Into<OsString> + Clone>(args: I) -> Result<(), String> {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help and --version: clap's own output, success.
            let _ = e.print();
            return Ok(());
        }
        Err(e) => return Err(clap_error(&e)),
    };
    match cli.command {
        None => report::run_cli(report::ReportArgs::default()),
        Some(Command::Points(a)) => points::run(a),
        Some(Command::Scatter(a)) => scatter::run(a),
        Some(Command::Pixels(a)) => pixels::run(a),
        Some(Command::ScreenError(a)) => screen_error::run(a),
        Some(Command::List(a)) => list::run(a),
        Some(Command::Wgsl(a)) => gpu::wgsl(a),
        Some(Command::GpuPoints(a)) => gpu::gpu_points(a),
        Some(Command::Eval(a)) => measure::run(a),
        Some(Command::Pushpull(a)) => pushpull::run(a),
        Some(Command::Ldbn(a)) => tables::ldbn(a),
        Some(Command::Aa(a)) => tables::aa(a),
        Some(Command::Art(a)) => tables::art(a),
        Some(Command::ArtPostopt(a)) => tables::art_postopt(a),
        Some(Command::ArtMulticlass(a)) => tables::art_multiclass(a),
        Some(Command::ScreenTile(a)) => tables::screen_tile(a),
        Some(Command::LdbnTrade(a)) => tables::ldbn_trade(a),
        Some(Command::Report(a)) => report::run_cli(a),
    }
}

/// clap's message in one line: its lines before the usage joined, without the `error: ` that
/// [`main`] adds again, and the hint to try `--help`.
fn clap_error(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    format!("{} (try --help)", message.join(" ").trim_start_matches("error: "))
}

/// Parses the process arguments, runs the subcommand, and reports an error
/// in one line on stderr with exit code 2.
pub fn main() -> ExitCode {
    match run(std::env::args_os()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.lines().collect::<Vec<_>>().join("; "));
            ExitCode::from(2)
        }
    }
}

/// `Ok` when `value` lies in `lo..=hi`, else a message naming the option.
pub fn in_range<T: PartialOrd + std::fmt::Display>(option: &str, value: T, lo: T, hi: T) -> Result<T, String> {
    if value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(format!("--{option} must be in {lo}..={hi}, got {value}"))
    }
}

/// Writes `bytes` to `path`, creating its folder.
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))
}

/// Fails, naming the path, unless `path` can be written: its directory is
/// made (as [`write_file`] would) and a probe file created and removed in
/// it, and an existing `path` must open for writing. Called before long
/// work, so that a bad `--out`/`--out-dir` costs no minutes.
pub fn writable(path: &Path) -> Result<(), String> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    if path.is_dir() {
        return Err(format!("{}: is a directory", path.display()));
    }
    if path.exists() {
        std::fs::OpenOptions::new().append(true).open(path).map_err(|e| format!("{}: {e}", path.display()))?;
        return Ok(());
    }
    let probe = dir.join(format!(".table-gen-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| format!("{}: {e}", dir.display()))?;
    std::fs::remove_file(&probe).map_err(|e| format!("{}: {e}", probe.display()))
}

/// A progress bar with `template` (indicatif syntax), on stderr.
pub fn bar(len: u64, template: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template(template).unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}
