//! `table-gen points SAMPLER --n N [--seed S]`: points of any sampler, one
//! `x y` per line with shortest round-trip formatting.

use crate::analysis::pointset;
use crate::samplers;
use std::io::Write as _;

/// Arguments of `table-gen points`.
#[derive(clap::Args)]
pub struct PointsArgs {
    /// Sampler name (see `table-gen points --list`).
    #[arg(required_unless_present = "list")]
    sampler: Option<String>,
    /// Number of points (at most `samplers::max_points` of the sampler:
    /// 2²⁴ for lookup samplers, less for optimisers and dart throwing).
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
}

/// Prints the points (or the sampler list).
pub fn run(a: PointsArgs) -> Result<(), String> {
    if a.list {
        println!("{}", samplers::names().join("\n"));
        return Ok(());
    }
    let name = a.sampler.unwrap_or_default();
    let pts = samplers::generate_with(&name, a.n, a.seed, &a.density)?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    out.write_all(pointset::format_points(&pts).as_bytes()).map_err(|e| e.to_string())?;
    out.flush().map_err(|e| e.to_string())
}
