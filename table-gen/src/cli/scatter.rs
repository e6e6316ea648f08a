//! `table-gen scatter SAMPLER --rect X0 Y0 W H --spacing D [--seed S]
//! [--chunk C]`: points of one infinite LDBN set, AA pattern or ART tiling
//! (uniform) at least D apart over a
//! world rectangle, `x y` per line in world units, computed chunk by chunk
//! (C × C) as a streaming world would: the same set for any C.

use super::in_range;
use bluegrid::scatter::{Pattern, Scatter, WorldRect};
use std::io::Write as _;

/// At most this many points.
pub const MAX_POINTS: f64 = (1u64 << 24) as f64;

/// The samplers `scatter` knows, by the names `points` uses: every LDBN
/// and AA profile, and ART's uniform tiling.
pub fn samplers() -> Vec<&'static str> {
    use crate::table::registry::Layout;
    let mut v = crate::samplers::ldbn_profiles();
    v.extend(crate::samplers::profiles::names(Layout::Aa));
    v.push("art");
    v
}

/// Arguments of `table-gen scatter`.
#[derive(clap::Args)]
pub struct ScatterArgs {
    /// Sampler (an LDBN profile).
    sampler: String,
    /// World rectangle: X0 Y0 W H.
    #[arg(long, num_args = 4, value_names = ["X0", "Y0", "W", "H"], allow_negative_numbers = true)]
    rect: Vec<f64>,
    /// Guaranteed minimum distance between points, in world units.
    #[arg(long)]
    spacing: f64,
    /// Seed: another seed, another infinite set.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Compute in square chunks of this side (world units); 0 = in one go.
    #[arg(long, default_value_t = 0.0)]
    chunk: f64,
}

/// Prints the points.
pub fn run(a: ScatterArgs) -> Result<(), String> {
    if !samplers().contains(&a.sampler.as_str()) {
        return Err(format!("scatter knows {}; got {:?}", samplers().join(", "), a.sampler));
    }
    match crate::samplers::ldbn_table(&a.sampler) {
        Some(l) => scatter(&a, Pattern::from(&l)),
        None if a.sampler == "art" => {
            // ART and AA tables are read from tables/ at run time (table-gen
            // does not bake them), with the spacing build.rs would bake.
            let table = crate::table::shipped_table("art-lloydfpo")?;
            let d = crate::table::spacing::min_distance(&table).ok_or("art-lloydfpo: no minimum distance")?;
            let loaded = crate::samplers::art::Loaded::from_profile("lloydfpo")?;
            let tiles = loaded.tiles()?.with_min_distance(d);
            scatter(&a, Pattern::from(&tiles))
        }
        None => {
            let id = a.sampler.as_str();
            let table = crate::table::shipped_table(id)?;
            let d = crate::table::spacing::min_distance(&table).ok_or(format!("{id}: no minimum distance"))?;
            let loaded = crate::samplers::aa::Loaded::from_table(&table)?;
            let p = loaded.pattern()?.with_min_distance(d);
            scatter(&a, Pattern::from(&p))
        }
    }
}

fn scatter(a: &ScatterArgs, pattern: Pattern<'_>) -> Result<(), String> {
    let &[x0, y0, w, h] = a.rect.as_slice() else { return Err("--rect takes X0 Y0 W H".into()) };
    if !(w > 0.0 && h > 0.0) {
        return Err(format!("--rect needs a positive width and height, got {w} × {h}"));
    }
    let whole = WorldRect::new([x0, y0], [x0 + w, y0 + h]).map_err(|e| format!("--rect: {e}"))?;
    let s = Scatter::with_spacing(pattern, a.spacing, a.seed).map_err(|e| format!("--spacing: {e}"))?;
    // The O(1) upper bound of the count, in strata: no product of a huge
    // area and a tiny density (or the reverse) to overflow or vanish.
    let bound = s.max_count(&whole).map_err(|e| format!("--rect: {e}"))?;
    if bound as f64 > MAX_POINTS {
        return Err(format!("up to {bound} points requested; at most {MAX_POINTS}"));
    }
    if !(a.chunk >= 0.0 && a.chunk.is_finite()) {
        return Err(format!("--chunk must be 0 or a positive side, got {}", a.chunk));
    }
    in_range(
        "chunk count",
        if a.chunk > 0.0 { (w / a.chunk).ceil() * (h / a.chunk).ceil() } else { 1.0 },
        1.0,
        MAX_POINTS,
    )?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let mut err = Ok(());
    let mut emit = |r: &WorldRect| {
        s.for_each(r, |[x, y]| {
            if err.is_ok() {
                err = writeln!(out, "{x} {y}").map_err(|e| e.to_string());
            }
        })
        .map_err(|e| e.to_string())
    };
    if a.chunk > 0.0 {
        // Chunk edges on a world grid of side C, clipped to the rectangle.
        let c = a.chunk;
        let (i0, j0) = ((x0 / c).floor() as i64, (y0 / c).floor() as i64);
        let (i1, j1) = (((x0 + w) / c).ceil() as i64, ((y0 + h) / c).ceil() as i64);
        for j in j0..j1 {
            for i in i0..i1 {
                let lo = [(i as f64 * c).max(x0), (j as f64 * c).max(y0)];
                let hi = [((i + 1) as f64 * c).min(x0 + w), ((j + 1) as f64 * c).min(y0 + h)];
                if let Ok(r) = WorldRect::new(lo, hi) {
                    emit(&r)?;
                }
            }
        }
    } else {
        emit(&whole)?;
    }
    err?;
    out.flush().map_err(|e| e.to_string())
}
