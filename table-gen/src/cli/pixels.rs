//! `table-gen pixels --width W --height H --spp K [--index I] [--pair P]
//! [--seed S] [--frame F]`: the pixel sampler's samples in image-plane
//! coordinates `[0, W) × [0, H)`, one `x y` per line: pixels in row-major
//! order, each pixel's K samples in index order (or only sample I).

use super::in_range;
use bluegrid::ldbn::BALANCED;
use bluegrid::pixel::PixelSampler;
use std::io::Write as _;

/// At most this many lines: the command is for scripts and checks.
pub const MAX_LINES: u64 = 1 << 24;

/// Arguments of `table-gen pixels`.
#[derive(clap::Args)]
pub struct PixelsArgs {
    /// Grid width in pixels.
    #[arg(long)]
    width: u32,
    /// Grid height in pixels.
    #[arg(long)]
    height: u32,
    /// Samples per pixel (1..=65,536).
    #[arg(long, default_value_t = 1)]
    spp: u32,
    /// Print only sample I of each pixel.
    #[arg(long)]
    index: Option<u32>,
    /// Dimension pair.
    #[arg(long, default_value_t = 0)]
    pair: u32,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Frame (reseeds every sample).
    #[arg(long, default_value_t = 0)]
    frame: u64,
}

/// Prints the samples.
pub fn run(a: PixelsArgs) -> Result<(), String> {
    in_range("width", a.width, 1, u32::MAX)?;
    in_range("height", a.height, 1, u32::MAX)?;
    in_range("spp", a.spp, 1, PixelSampler::MAX_SPP)?;
    if let Some(i) = a.index {
        in_range("index", i, 0, a.spp - 1)?;
    }
    let per_pixel = if a.index.is_some() { 1 } else { a.spp as u64 };
    let lines = a.width as u64 * a.height as u64 * per_pixel;
    if lines > MAX_LINES {
        return Err(format!("{lines} lines requested; at most {MAX_LINES} (width × height × samples)"));
    }
    let s = PixelSampler::new(&BALANCED, [a.width, a.height], a.spp, a.seed).map_err(|e| e.to_string())?;
    let s = s.with_frame(a.frame);
    let indices = match a.index {
        Some(i) => i..i + 1,
        None => 0..a.spp,
    };
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for y in 0..a.height {
        for x in 0..a.width {
            for i in indices.clone() {
                let [u, v] = s.sample_2d([x, y], i, a.pair).map_err(|e| e.to_string())?;
                // Exact in f64: the pixel corner plus a 24-bit fraction.
                writeln!(out, "{} {}", x as f64 + u as f64, y as f64 + v as f64).map_err(|e| e.to_string())?;
            }
        }
    }
    out.flush().map_err(|e| e.to_string())
}
