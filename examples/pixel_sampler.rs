//! Renders a small analytic scene (a hard-edged disc, a diagonal edge and a
//! soft ripple) at 1, 4 and 16 samples per pixel with bluegrid's pixel
//! sampler, Owen-scrambled Sobol (`sobol_burley`, one scramble per pixel, as
//! a path tracer would seed it) and white noise. Prints the RMS error per
//! pixel against a 64×64-per-pixel reference, and the RMS of the error after
//! a 5×5 box low-pass (what the eye sees from a distance: blue-noise error
//! between pixels mostly cancels there). Writes each render to
//! `out/pixel-<spp>spp-<sampler>.png`.
//!
//! `cargo run --release --example pixel_sampler`

use bluegrid::ldbn::BALANCED;
use bluegrid::pixel::PixelSampler;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

const W: usize = 128;
const H: usize = 128;

/// The scene at image-plane point (x, y), in pixels.
fn scene(x: f64, y: f64) -> f64 {
    let disc = if (x - 60.0).powi(2) + (y - 66.0).powi(2) < 41.5f64.powi(2) { 0.55 } else { 0.0 };
    let edge = if 0.8 * x + 0.3 * y > 70.0 { 0.25 } else { 0.0 };
    let ripple = 0.2 * (0.5 + 0.5 * (x / 6.3).sin() * (y / 4.1).cos());
    disc + edge + ripple
}

fn reference() -> Vec<f64> {
    let k = 64;
    (0..W * H)
        .map(|p| {
            let (px, py) = ((p % W) as f64, (p / W) as f64);
            let mut s = 0.0;
            for j in 0..k {
                for i in 0..k {
                    s += scene(px + (i as f64 + 0.5) / k as f64, py + (j as f64 + 0.5) / k as f64);
                }
            }
            s / (k * k) as f64
        })
        .collect()
}

/// Averages `spp` samples per pixel from `sample(pixel x, pixel y, index)`.
fn render(spp: u32, mut sample: impl FnMut(u32, u32, u32) -> [f32; 2]) -> Vec<f64> {
    (0..W * H)
        .map(|p| {
            let (px, py) = ((p % W) as u32, (p / W) as u32);
            let sum: f64 = (0..spp)
                .map(|i| {
                    let [u, v] = sample(px, py, i);
                    scene(px as f64 + u as f64, py as f64 + v as f64)
                })
                .sum();
            sum / spp as f64
        })
        .collect()
}

/// RMS of the error, and of the error box-filtered over 5×5 pixels.
fn errors(img: &[f64], reference: &[f64]) -> (f64, f64) {
    let e: Vec<f64> = img.iter().zip(reference).map(|(a, b)| a - b).collect();
    let rms = (e.iter().map(|v| v * v).sum::<f64>() / e.len() as f64).sqrt();
    let (mut sum, mut n) = (0.0, 0);
    for y in 2..H - 2 {
        for x in 2..W - 2 {
            let mut m = 0.0;
            for dy in 0..5 {
                for dx in 0..5 {
                    m += e[(y + dy - 2) * W + x + dx - 2];
                }
            }
            sum += (m / 25.0).powi(2);
            n += 1;
        }
    }
    (rms, (sum / n as f64).sqrt())
}

fn save(path: &str, img: &[f64]) -> Result<(), Box<dyn std::error::Error>> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut enc = png::Encoder::new(file, W as u32, H as u32);
    enc.set_color(png::ColorType::Grayscale);
    let bytes: Vec<u8> = img.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
    enc.write_header()?.write_image_data(&bytes)?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all("out")?;
    let reference = reference();
    save("out/pixel-reference.png", &reference)?;
    println!("| spp | sampler | RMS error | low-pass (5×5) RMS error |");
    println!("|---:|---|---:|---:|");
    for spp in [1u32, 4, 16] {
        // Averaged over 8 frames (seeds), so one lucky frame does not decide.
        let frames = 8;
        let mut rows: Vec<(&str, f64, f64)> = Vec::new();
        for name in ["bluegrid PixelSampler (ldbn-balanced)", "sobol_burley (Owen-scrambled Sobol)", "white noise"] {
            let (mut rms, mut low) = (0.0, 0.0);
            for frame in 0..frames {
                let img = match name.split(' ').next() {
                    Some("bluegrid") => {
                        let s = PixelSampler::new(&BALANCED, [W as u32, H as u32], spp, 1)?.with_frame(frame);
                        render(spp, |x, y, i| s.sample_2d([x, y], i, 0).unwrap_or([0.5, 0.5]))
                    }
                    Some("sobol_burley") => render(spp, |x, y, i| {
                        let seed =
                            (x + y * W as u32).wrapping_mul(0x9e37_79b9) ^ (frame as u32).wrapping_mul(0x85eb_ca6b);
                        [sobol_burley::sample(i, 0, seed), sobol_burley::sample(i, 1, seed)]
                    }),
                    _ => {
                        let mut rng = SmallRng::seed_from_u64(frame);
                        render(spp, |_, _, _| [rng.random::<f32>(), rng.random::<f32>()])
                    }
                };
                if frame == 0 {
                    let tag = name.split(' ').next().unwrap_or("x");
                    save(&format!("out/pixel-{spp}spp-{tag}.png"), &img)?;
                }
                let (r, l) = errors(&img, &reference);
                rms += r / frames as f64;
                low += l / frames as f64;
            }
            rows.push((name, rms, low));
        }
        for (name, rms, low) in rows {
            println!("| {spp} | {name} | {rms:.5} | {low:.5} |");
        }
    }
    println!("\nwrote out/pixel-reference.png and out/pixel-<spp>spp-<sampler>.png");
    Ok(())
}
