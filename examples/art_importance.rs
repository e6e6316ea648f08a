//! Importance sampling with ART: `cargo run --release --example art_importance`.
//! Estimates ∫ g·h over [0, 1)² with samples distributed ∝ g (a Gaussian
//! blob), I ≈ (∫g / N) · Σ h(xᵢ), from ART adaptive samples at 16 window
//! origins and from white-noise rejection sampling with the same expected
//! count, and prints the RMS error of each against a fine quadrature.

use bluegrid::art::{ArtWindow, FnDensity, LLOYDFPO};
use rand::{Rng, SeedableRng};

fn g(p: [f64; 2]) -> f64 {
    (-((p[0] - 0.4).powi(2) + (p[1] - 0.55).powi(2)) / (2.0 * 0.12 * 0.12)).exp()
}

fn h(p: [f64; 2]) -> f64 {
    (6.0 * p[0]).sin() * (4.0 * p[1]).cos() + 1.5
}

fn quadrature(f: impl Fn([f64; 2]) -> f64) -> f64 {
    let m = 1024;
    let mut s = 0.0;
    for j in 0..m {
        for i in 0..m {
            s += f([(i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64]);
        }
    }
    s / (m * m) as f64
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = 4096.0;
    let (ig, exact) = (quadrature(g), quadrature(|p| g(p) * h(p)));
    let density = FnDensity::new(|p| n / ig * g(p), n / ig)?;
    let mut rng = rand::rngs::SmallRng::seed_from_u64(7);
    let (mut art_err, mut white_err, mut count) = (0.0, 0.0, 0usize);
    for k in 0..16u32 {
        let w = ArtWindow::new([1000 * k, 77 * k], [4, 4])?;
        let mut sum = 0.0;
        LLOYDFPO.adaptive(&w, &density, |p| {
            sum += h(p);
            count += 1;
        })?;
        art_err += (ig / n * sum - exact).powi(2);
        // White noise: rejection sampling against the peak, same expected N.
        let mut sum = 0.0;
        for _ in 0..(n / ig) as usize {
            let p = [rng.random::<f64>(), rng.random::<f64>()];
            if rng.random::<f64>() < g(p) {
                sum += h(p);
            }
        }
        white_err += (ig / n * sum - exact).powi(2);
    }
    println!("∫ g·h = {exact:.6}; {:.0} ART samples per estimate on average", count as f64 / 16.0);
    println!(
        "RMS error over 16 estimates: ART {:.2e}, white-noise rejection {:.2e}",
        (art_err / 16.0).sqrt(),
        (white_err / 16.0).sqrt()
    );
    Ok(())
}
