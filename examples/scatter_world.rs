//! A streamed game world (features `glam`, `aa-fpo`, `ldbn-balanced`):
//! trees at least 6 m apart over a 256 m square, generated chunk by chunk
//! (64 m chunks, in a shuffled order, as a player would stream them) with
//! bluegrid's `Scatter` over AA Patterns and over LDBN, beside
//! `fast_poisson` run per chunk, which is what a game would otherwise do.
//! Prints, per method, the points and the smallest distance anywhere and
//! across chunk borders, and writes `out/scatter-world.png` (three panels:
//! AA, LDBN, `fast_poisson` per chunk).
//!
//! `cargo run --release --example scatter_world --features glam`

mod common;

use bluegrid::aa::FPO;
use bluegrid::ldbn::BALANCED;
use bluegrid::scatter::{Scatter, WorldRect};
use common::Panels;
use glam::DVec2;
use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};

const WORLD: f64 = 256.0;
const CHUNK: f64 = 64.0;
const SPACING: f64 = 6.0;

/// Smallest distance between two points, and between two points of
/// different chunks.
fn spacing(pts: &[(DVec2, usize)]) -> (f64, f64) {
    let (mut any, mut across) = (f64::INFINITY, f64::INFINITY);
    for (i, (a, ca)) in pts.iter().enumerate() {
        for (b, cb) in &pts[i + 1..] {
            let d = a.distance(*b);
            any = any.min(d);
            if ca != cb {
                across = across.min(d);
            }
        }
    }
    (any, across)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut rng = SmallRng::seed_from_u64(2026);
    let k = (WORLD / CHUNK) as usize;
    let mut chunks: Vec<(usize, usize)> = (0..k * k).map(|c| (c % k, c / k)).collect();
    chunks.shuffle(&mut rng);
    let seed: u64 = rng.random();
    let aa = Scatter::with_spacing(&FPO, SPACING, seed)?;
    let ldbn = Scatter::with_spacing(&BALANCED, SPACING, seed)?;
    let mut img = Panels::new(3, 512);
    println!("| method | points | smallest distance | smallest across chunk borders |");
    println!("|---|---:|---:|---:|");
    for (panel, name) in
        ["bluegrid Scatter over aa-fpo", "bluegrid Scatter over ldbn-balanced", "fast_poisson per chunk"]
            .iter()
            .enumerate()
    {
        let mut pts: Vec<(DVec2, usize)> = Vec::new();
        for (c, &(cx, cy)) in chunks.iter().enumerate() {
            let lo = [cx as f64 * CHUNK, cy as f64 * CHUNK];
            let rect = WorldRect::new(lo, [lo[0] + CHUNK, lo[1] + CHUNK])?;
            match panel {
                0 => aa.for_each(&rect, |p| pts.push((DVec2::from(p), c)))?,
                1 => ldbn.for_each(&rect, |p| pts.push((DVec2::from(p), c)))?,
                _ => {
                    let chunk_seed = seed ^ (c as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
                    let local =
                        fast_poisson::Poisson2D::new().with_dimensions([CHUNK, CHUNK], SPACING).with_seed(chunk_seed);
                    for p in local.generate() {
                        pts.push((DVec2::new(lo[0] + p[0], lo[1] + p[1]), c));
                    }
                    0
                }
            };
        }
        let (any, across) = spacing(&pts);
        println!("| {name} | {} | {any:.2} m | {across:.2} m |", pts.len());
        for (p, _) in &pts {
            img.dot(panel, (p.x / WORLD) as f32, (p.y / WORLD) as f32);
        }
    }
    img.save("out/scatter-world.png")?;
    println!("\nwrote out/scatter-world.png (AA, LDBN, fast_poisson per chunk; 256 m square, 64 m chunks)");
    Ok(())
}
