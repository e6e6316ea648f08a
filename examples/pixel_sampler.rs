//! Renders a small analytic scene with a lens and an area light, six
//! dimensions per sample (film, lens and light pairs), at 1, 4, 16 and 64
//! samples per pixel, with bluegrid's `ScreenSampler` (its joint pairs, six
//! jointly stratified dimensions, and its decorrelated pairs) and `PixelSampler`,
//! Owen-scrambled Sobol (`sobol_burley`, six jointly stratified dimensions,
//! one scramble per pixel, as a path tracer would seed it) and white noise.
//!
//! The scene: a disc out of focus (the lens pair moves it by up to ±3 px),
//! a soft shadow edge (the light pair picks a point of a square light), and
//! a smooth ripple. Prints the RMS error per pixel against a 4,096-sample
//! reference, and "blur2", the RMS after a Gaussian of σ = 2 px (what the
//! eye sees from a distance: error that is blue noise between pixels
//! cancels there). Writes each render to `out/pixel-<spp>spp-<sampler>.png`.
//!
//! `cargo run --release --example pixel_sampler`

use bluegrid::ldbn::BALANCED;
use bluegrid::pixel::{Dim, Joint, PixelSampler, ScreenSampler, SCREEN};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

const W: usize = 128;
const H: usize = 128;

/// The scene at film point (x, y) in pixels, seen through lens sample `l`
/// and lit from light sample `s` (each in [0, 1)²).
fn scene(x: f64, y: f64, l: [f64; 2], s: [f64; 2]) -> f64 {
    let (dx, dy) = (6.0 * (l[0] - 0.5), 6.0 * (l[1] - 0.5));
    let disc = if (x + dx - 60.0).powi(2) + (y + dy - 66.0).powi(2) < 41.5f64.powi(2) { 0.55 } else { 0.0 };
    let (sx, sy) = (8.0 * (s[0] - 0.5), 8.0 * (s[1] - 0.5));
    let lit = if 0.8 * (x + sx) + 0.3 * (y + sy) > 70.0 { 0.25 } else { 0.0 };
    let ripple = 0.2 * (0.5 + 0.5 * (x / 6.3).sin() * (y / 4.1).cos());
    disc + lit + ripple
}

/// Averages `spp` samples per pixel from `sample(pixel x, y, index)`, which
/// gives the film, lens and light pairs.
fn render(spp: u32, mut sample: impl FnMut(u32, u32, u32) -> [[f32; 2]; 3]) -> Vec<f64> {
    (0..W * H)
        .map(|p| {
            let (px, py) = ((p % W) as u32, (p / W) as u32);
            let sum: f64 = (0..spp)
                .map(|i| {
                    let [f, l, s] = sample(px, py, i).map(|v| v.map(f64::from));
                    scene(f64::from(px) + f[0], f64::from(py) + f[1], l, s)
                })
                .sum();
            sum / f64::from(spp)
        })
        .collect()
}

/// Six dimensions of Owen-scrambled Sobol, one scramble per pixel and frame.
fn sobol6(x: u32, y: u32, i: u32, frame: u32) -> [[f32; 2]; 3] {
    let seed = (x + y * W as u32).wrapping_mul(0x9e37_79b9) ^ frame.wrapping_mul(0x85eb_ca6b);
    let (a, b) = (sobol_burley::sample_4d(i, 0, seed), sobol_burley::sample_4d(i, 1, seed));
    [[a[0], a[1]], [a[2], a[3]], [b[0], b[1]]]
}

/// RMS of the error, and of the error blurred by a Gaussian of σ = 2 px
/// (truncated at 4σ, the border mirrored).
fn errors(img: &[f64], reference: &[f64]) -> (f64, f64) {
    let e: Vec<f64> = img.iter().zip(reference).map(|(a, b)| a - b).collect();
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    let k: Vec<f64> = (-8i32..=8).map(|t| (-f64::from(t * t) / 8.0).exp()).collect();
    let norm: f64 = k.iter().sum();
    let at = |i: i64, n: usize| -> usize {
        let n = n as i64;
        let m = i.rem_euclid(2 * n);
        (if m < n { m } else { 2 * n - 1 - m }) as usize
    };
    let pass = |src: &[f64], horizontal: bool| -> Vec<f64> {
        (0..W * H)
            .map(|p| {
                let (x, y) = ((p % W) as i64, (p / W) as i64);
                k.iter()
                    .enumerate()
                    .map(|(t, w)| {
                        let d = t as i64 - 8;
                        let q = if horizontal { y as usize * W + at(x + d, W) } else { at(y + d, H) * W + x as usize };
                        w * src[q]
                    })
                    .sum::<f64>()
                    / norm
            })
            .collect()
    };
    (rms(&e), rms(&pass(&pass(&e, true), false)))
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
    // The reference: 4,096 Sobol samples per pixel, other scrambles.
    let reference = render(4096, |x, y, i| sobol6(x, y, i, 1000));
    save("out/pixel-reference.png", &reference)?;
    println!("| spp | sampler | RMS error | blur2 (σ = 2 px) |");
    println!("|---:|---|---:|---:|");
    let (film, lens, light) = (Dim::ALL[0], Dim::ALL[1], Dim::ALL[2]);
    let size = [W as u32, H as u32];
    for spp in [1u32, 4, 16, 64] {
        // Averaged over 8 frames (seeds), so one lucky frame does not decide.
        let frames = 8;
        let names = [
            "bluegrid ScreenSampler, joint pairs",
            "bluegrid ScreenSampler",
            "bluegrid PixelSampler",
            "sobol_burley (6D Sobol, Owen)",
            "white noise",
        ];
        for name in names {
            let (mut rms, mut low) = (0.0, 0.0);
            for frame in 0..frames {
                let img = match name {
                    "bluegrid ScreenSampler, joint pairs" => {
                        let s = ScreenSampler::new(&SCREEN, size, spp, 1)?.with_frame(frame);
                        render(spp, |x, y, i| match s.start([x, y], i) {
                            Ok(t) => [t.get_2d(film), t.get_joint(Joint::ALL[0]), t.get_joint(Joint::ALL[1])],
                            Err(_) => [[0.5; 2]; 3],
                        })
                    }
                    "bluegrid ScreenSampler" => {
                        let s = ScreenSampler::new(&SCREEN, size, spp, 1)?.with_frame(frame);
                        render(spp, |x, y, i| match s.start([x, y], i) {
                            Ok(t) => [t.get_2d(film), t.get_2d(lens), t.get_2d(light)],
                            Err(_) => [[0.5; 2]; 3],
                        })
                    }
                    "bluegrid PixelSampler" => {
                        let s = PixelSampler::new(&BALANCED, size, spp, 1)?.with_frame(frame);
                        render(spp, |x, y, i| [0, 1, 2].map(|p| s.sample_2d([x, y], i, p).unwrap_or([0.5; 2])))
                    }
                    "white noise" => {
                        let mut rng = SmallRng::seed_from_u64(frame);
                        render(spp, |_, _, _| [(); 3].map(|_| [rng.random::<f32>(), rng.random::<f32>()]))
                    }
                    _ => render(spp, |x, y, i| sobol6(x, y, i, frame as u32)),
                };
                if frame == 0 {
                    let words = name.split('(').next().unwrap_or(name).replace(',', "");
                    let tag = words.split_whitespace().collect::<Vec<_>>().join("-").to_lowercase();
                    save(&format!("out/pixel-{spp}spp-{tag}.png"), &img)?;
                }
                let (r, l) = errors(&img, &reference);
                rms += r / frames as f64;
                low += l / frames as f64;
            }
            println!("| {spp} | {name} | {rms:.5} | {low:.5} |");
        }
    }
    println!("\nwrote out/pixel-reference.png and out/pixel-<spp>spp-<sampler>.png");
    Ok(())
}
