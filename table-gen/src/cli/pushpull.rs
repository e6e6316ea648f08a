//! `table-gen pushpull`: push-pull (thesis ch. 6) from a random or jittered
//! start, with continuation stages for hard targets.

use super::{bar, in_range, write_file};
use crate::analysis::{eval, plot, pointset, spectrum};
use crate::optimise::{init as start, Optimiser, PushPull};
use std::path::PathBuf;

/// Most points `pushpull` optimises (65,536 converge in about 25 s here).
pub const MAX_POINTS: usize = 1 << 18;
/// Most continuation stages.
pub const MAX_STAGES: usize = 64;

/// Arguments of `table-gen pushpull`.
#[derive(clap::Args)]
pub struct PushpullArgs {
    /// Number of points (3..=2¹⁸).
    #[arg(long, default_value_t = 4096)]
    n: usize,
    /// Target conflict radius, relative to r_max (at most 1).
    #[arg(long, default_value_t = 0.85)]
    rf: f64,
    /// Target coverage radius, relative to r_max (at most 10).
    #[arg(long, default_value_t = 0.67)]
    rc: f64,
    /// Capacity tolerance ∆max, relative to the mean cell area (at most 1).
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
    /// Iteration bound (per stage, at most 100,000).
    #[arg(long, default_value_t = 1000)]
    max_iters: usize,
    /// Reach hard targets through this many easier ones (continuation,
    /// at most 64).
    #[arg(long, default_value_t = 1)]
    stages: usize,
    /// Output point file (`x y` per line).
    #[arg(long)]
    out: PathBuf,
    /// Also write a summary image.
    #[arg(long)]
    png: Option<PathBuf>,
}

/// Starting sets.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Init {
    /// Uniform random points.
    Random,
    /// A jittered grid (n a square) or jittered cells taken row by row.
    Jitter,
}

/// Optimises, writes the points and prints their measures.
pub fn run(a: PushpullArgs) -> Result<(), String> {
    let params =
        PushPull { rf: a.rf, rc: a.rc, capacity: (!a.no_capacity).then_some(a.capacity), max_iters: a.max_iters };
    params.validate().map_err(|e| e.to_string())?;
    let n = in_range("n", a.n, 3, MAX_POINTS)?;
    let stages = in_range("stages", a.stages, 1, MAX_STAGES)?;
    super::writable(&a.out)?;
    if let Some(p) = &a.png {
        super::writable(p)?;
    }
    let pts = match a.init {
        Init::Random => start::random(n, a.seed),
        Init::Jitter => start::jitter(n, a.seed),
    };
    let mut o = Optimiser::new(&pts).map_err(|e| e.to_string())?;
    let bar = bar((a.max_iters * stages) as u64, "{spinner} iteration {pos} {msg} [{elapsed}]");
    let t = std::time::Instant::now();
    let outcome = o
        .push_pull_staged(&params, stages, a.seed, |stage, p| {
            bar.inc(1);
            bar.set_message(format!("stage {stage}: {} moves, {:.1}% stable", p.moves, 100.0 * p.stable));
        })
        .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    eprintln!("{} in {:.2} s", outcome.summary(), t.elapsed().as_secs_f64());
    write_file(&a.out, pointset::format_points(o.positions()))?;
    let e = eval::evaluate(o.positions(), pointset::Domain::UNIT_TORUS, spectrum::default_fmax(n));
    print!("{}", e.text());
    eprintln!("wrote {}", a.out.display());
    if let Some(path) = a.png {
        plot::summary(&path, "push-pull", o.positions(), [1.0, 1.0], &e.spectrum)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
