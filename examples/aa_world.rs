//! Scatters objects over a patch of an unbounded world with AA Patterns:
//! `cargo run --release --example aa_world`. Writes `out/aa-world.png`:
//! the plain pattern AA(α) (left), the push-pull table (middle) and the
//! step-profile table (right), all for the same 100×100 patch of the grid
//! at (2⁴⁰, −2⁴⁰). The patch is sampled as four 50×50 tiles, as a streaming
//! world would: samples belong to the tile their displaced position falls
//! in, so the tiles join without seams, gaps or duplicates.

mod common;

use bluegrid::aa::{Aa, AaWindow, PUSHPULL, STEP};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let origin = [1i64 << 40, -(1i64 << 40)];
    let plain = Aa::vanilla(PUSHPULL.alpha_half())?;
    let mut img = common::Panels::new(3, 512);
    for (k, pattern) in [plain, PUSHPULL, STEP].iter().enumerate() {
        let mut count = 0;
        for (tx, ty) in [(0, 0), (50, 0), (0, 50), (50, 50)] {
            let tile = AaWindow::new([origin[0] + tx, origin[1] + ty], [50, 50])?;
            pattern.for_each(&tile, |p| {
                // Tile-relative position in grid steps, placed in the patch.
                let [x, y] = p.rel.map(|v| v as f32 / (1 << bluegrid::aa::FRAC_BITS) as f32);
                img.dot(k, (tx as f32 + x) / 100.0, (ty as f32 + y) / 100.0);
                count += 1;
            });
        }
        println!("panel {k}: {count} samples (t² · 100² = {:.0} expected)", pattern.density() * 1e4);
    }
    img.save("out/aa-world.png")?;
    println!("wrote out/aa-world.png (left: plain AA(α), middle: aa-pushpull, right: aa-step)");
    Ok(())
}
