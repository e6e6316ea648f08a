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
    /// Classes of `art-multiclass` (2..=4; default 3): prints `x y class`,
    /// about N samples over a square of tiles.
    #[arg(long)]
    classes: Option<u32>,
}

/// Prints the points (or the sampler list).
pub fn run(a: PointsArgs) -> Result<(), String> {
    if a.list {
        println!("{}", samplers::names().join("\n"));
        return Ok(());
    }
    let name = a.sampler.unwrap_or_default();
    let text = if name == "art-multiclass" {
        let max = samplers::max_points(&name);
        if a.n == 0 || a.n > max {
            return Err(format!("--n must be in 1..={max} for {name}, got {}", a.n));
        }
        let k = a.classes.unwrap_or(samplers::MULTICLASS_DEFAULT);
        let mut s = String::new();
        for (p, c) in samplers::multiclass_points(a.n, k, a.seed)? {
            use std::fmt::Write as _;
            let _ = writeln!(s, "{} {} {c}", p[0], p[1]);
        }
        s
    } else if a.classes.is_some() {
        return Err(format!("--classes applies to art-multiclass only, not {name}"));
    } else {
        pointset::format_points(&samplers::generate_with(&name, a.n, a.seed, &a.density)?)
    };
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    out.write_all(text.as_bytes()).map_err(|e| e.to_string())?;
    out.flush().map_err(|e| e.to_string())
}
