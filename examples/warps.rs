//! A picture of each warp (feature `libm`): 1,024 LDBN points of one
//! 32×32 window mapped onto the concentric disk, the uniform and the
//! cosine-weighted hemispheres (seen from above), the sphere (its upper
//! half from above, its lower half beside it would look the same), a
//! triangle and an annulus. Writes `out/warps.png` (six panels, left to
//! right in that order) and prints each warp's first moments.
//!
//! `cargo run --release --example warps --features libm`

mod common;

use bluegrid::ldbn::{Window, BALANCED};
use bluegrid::warp::{self, Annulus};
use common::Panels;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let w = Window::random(5, [32, 32])?;
    let mut u = [[0.0f32; 2]; 1024];
    BALANCED.fill(&w, &mut u)?;
    let ring = Annulus::new(0.45, 1.0)?;
    let mut img = Panels::new(6, 360);
    // Panel coordinates in [0, 1)²: the unit disk fills its panel.
    let disk = |p: [f32; 2]| [0.5 + 0.49 * p[0], 0.5 + 0.49 * p[1]];
    let mut z = [0.0f64; 4];
    for &p in &u {
        let d = warp::disk_concentric(p);
        let [x, y] = disk(d);
        img.dot(0, x, y);
        let h = warp::hemisphere_uniform(p);
        let [x, y] = disk([h[0], h[1]]);
        img.dot(1, x, y);
        let c = warp::hemisphere_cosine(p);
        let [x, y] = disk([c[0], c[1]]);
        img.dot(2, x, y);
        let s = warp::sphere_uniform(p);
        if s[2] >= 0.0 {
            let [x, y] = disk([s[0], s[1]]);
            img.dot(3, x, y);
        }
        let [b0, b1, b2] = warp::triangle_uniform(p);
        // Corners (0.02, 0.02), (0.98, 0.02), (0.5, 0.9).
        let (x, y) = (0.02 * b0 + 0.98 * b1 + 0.5 * b2, 0.02 * b0 + 0.02 * b1 + 0.9 * b2);
        img.dot(4, x, y);
        let [x, y] = disk(ring.sample(p));
        img.dot(5, x, y);
        z[0] += h[2] as f64;
        z[1] += c[2] as f64;
        z[2] += (s[2] as f64).powi(2);
        z[3] += (d[0] as f64).powi(2) + (d[1] as f64).powi(2);
    }
    let n = u.len() as f64;
    println!("uniform hemisphere E[z] = {:.4} (exact 1/2)", z[0] / n);
    println!("cosine hemisphere E[z]  = {:.4} (exact 2/3)", z[1] / n);
    println!("sphere E[z²]            = {:.4} (exact 1/3)", z[2] / n);
    println!("disk E[r²]              = {:.4} (exact 1/2)", z[3] / n);
    img.save("out/warps.png")?;
    println!("wrote out/warps.png: disk, uniform hemisphere, cosine hemisphere, sphere (z ≥ 0), triangle, annulus");
    Ok(())
}
