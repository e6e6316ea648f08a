//! Stipples a grayscale image with ART adaptive sampling:
//! `cargo run --release --example art_stipple [image.pgm] [N]`.
//! Without a file it stipples a built-in synthetic image. Writes
//! `out/stipple.png` and `out/stipple.svg`; darker pixels get more dots,
//! about N in all (default 20,000). The density's max mip-map lives in a
//! buffer this program owns: the runtime allocates nothing.

mod common;

use bluegrid::art::{ArtWindow, ImageDensity, LLOYDFPO};
use std::fmt::Write as _;

/// Reads a binary (P5) or ASCII (P2) PGM as gray values in [0, 1].
fn read_pgm(path: &str) -> Result<(Vec<f32>, usize, usize), Box<dyn std::error::Error>> {
    let bytes = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
    let mut pos = 0;
    // Header tokens, skipping whitespace and `#` comments.
    let mut token = || -> Result<String, String> {
        loop {
            while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if pos < bytes.len() && bytes[pos] == b'#' {
                while pos < bytes.len() && bytes[pos] != b'\n' {
                    pos += 1;
                }
                continue;
            }
            break;
        }
        let start = pos;
        while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        if start == pos {
            return Err(format!("{path}: truncated PGM header"));
        }
        Ok(String::from_utf8_lossy(&bytes[start..pos]).into_owned())
    };
    let magic = token()?;
    let num = |s: String| s.parse::<usize>().map_err(|_| format!("{path}: bad number {s:?} in the PGM header"));
    let (w, h, max) = (num(token()?)?, num(token()?)?, num(token()?)?);
    if w == 0 || h == 0 || max == 0 || max > 65535 {
        return Err(format!("{path}: a PGM needs a positive size and 1 <= maxval <= 65535").into());
    }
    let px: Vec<f32> = match magic.as_str() {
        "P5" => {
            let data = &bytes[(pos + 1).min(bytes.len())..];
            let size = if max < 256 { 1 } else { 2 };
            if data.len() < w * h * size {
                return Err(format!("{path}: {} pixel bytes, {} expected", data.len(), w * h * size).into());
            }
            (0..w * h)
                .map(|i| {
                    let v = if size == 1 {
                        data[i] as usize
                    } else {
                        (data[2 * i] as usize) << 8 | data[2 * i + 1] as usize
                    };
                    v.min(max) as f32 / max as f32
                })
                .collect()
        }
        "P2" => {
            let mut v = Vec::with_capacity(w * h);
            for _ in 0..w * h {
                v.push(num(token()?)?.min(max) as f32 / max as f32);
            }
            v
        }
        _ => return Err(format!("{path}: not a PGM (magic {magic:?}, expected P5 or P2)").into()),
    };
    Ok((px, w, h))
}

/// A synthetic 256×256 image: a soft dark disc, rings and a gradient.
fn synthetic() -> (Vec<f32>, usize, usize) {
    let n = 256;
    let px = (0..n * n)
        .map(|k| {
            let (x, y) = ((k % n) as f32 / n as f32, (k / n) as f32 / n as f32);
            let r = ((x - 0.5).powi(2) + (y - 0.45).powi(2)).sqrt();
            let disc = (1.0 - (r / 0.28).powi(4)).max(0.0);
            let rings = 0.5 + 0.5 * (r * 60.0).cos();
            (1.0 - 0.85 * disc * (0.4 + 0.6 * rings)) * (0.6 + 0.4 * x)
        })
        .collect();
    (px, n, n)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (gray, w, h) = match args.first() {
        Some(path) if !path.chars().all(|c| c.is_ascii_digit()) => read_pgm(path)?,
        _ => synthetic(),
    };
    let n: f64 = args.iter().find_map(|a| a.parse().ok()).unwrap_or(20_000.0);
    // Darkness, scaled so that its integral over [0, 1)² is n.
    let dark: Vec<f32> = gray.iter().map(|g| 1.0 - g.clamp(0.0, 1.0)).collect();
    let mean = dark.iter().map(|&v| v as f64).sum::<f64>() / dark.len() as f64;
    if mean == 0.0 {
        return Err("the image is white everywhere: nothing to stipple".into());
    }
    let mut mip = vec![0.0f32; ImageDensity::buffer_len(w, h).ok_or("image too large")?];
    let density = ImageDensity::new(&dark, w, h, n / mean, &mut mip)?;
    // 16×16 top-level tiles over the picture, keeping its aspect ratio.
    let (tw, th) = if w >= h { (16, (16 * h / w).max(1) as u32) } else { ((16 * w / h).max(1) as u32, 16) };
    let window = ArtWindow::new([3, 5], [tw, th])?;
    let mut dots = Vec::new();
    LLOYDFPO.adaptive(&window, &density, |p| dots.push(p))?;

    let side = 1024;
    let mut img = common::Panels::new(1, side);
    let mut svg = String::new();
    let (sw, sh) = (side as f64, side as f64 * h as f64 / w as f64);
    writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{sw}" height="{sh:.0}" viewBox="0 0 {sw} {sh:.0}">"#
    )?;
    writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#)?;
    for p in &dots {
        img.dot(0, p[0] as f32, (p[1] * sh / sw) as f32);
        writeln!(svg, r#"<circle cx="{:.2}" cy="{:.2}" r="1.3"/>"#, p[0] * sw, (1.0 - p[1]) * sh)?;
    }
    svg.push_str("</svg>\n");
    img.save("out/stipple.png")?;
    std::fs::write("out/stipple.svg", svg)?;
    println!("{} dots (density integral {n:.0}); wrote out/stipple.png and out/stipple.svg", dots.len());
    Ok(())
}
