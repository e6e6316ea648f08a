//! Minimal raster plots written as PNG: point sets, periodograms, curves.
//!
//! Labels live in the report text beside the images; the pictures carry
//! only reference lines (P = 1, ν = 1, 0 dB) so they stay dependency-light.

use crate::analysis::pointset::Point;
use crate::analysis::spectrum::Spectrum;
use std::path::Path;

/// An RGB raster.
pub struct Canvas {
    w: usize,
    h: usize,
    px: Vec<u8>,
}

/// An RGB colour.
pub type Rgb = [u8; 3];
const WHITE: Rgb = [255, 255, 255];
const BLACK: Rgb = [0, 0, 0];
const GREY: Rgb = [170, 170, 170];
const BLUE: Rgb = [30, 80, 200];

impl Canvas {
    /// A white canvas.
    pub fn new(w: usize, h: usize) -> Canvas {
        Canvas { w, h, px: vec![255; w * h * 3] }
    }
    /// Sets one pixel; outside the canvas is ignored.
    pub fn set(&mut self, x: i64, y: i64, c: Rgb) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            let i = (y as usize * self.w + x as usize) * 3;
            self.px[i..i + 3].copy_from_slice(&c);
        }
    }
    /// Fills a rectangle.
    pub fn rect(&mut self, x0: i64, y0: i64, w: i64, h: i64, c: Rgb) {
        for y in y0..y0 + h {
            for x in x0..x0 + w {
                self.set(x, y, c);
            }
        }
    }
    /// A filled disk.
    pub fn dot(&mut self, x: f64, y: f64, r: f64, c: Rgb) {
        let ri = r.ceil() as i64;
        let (cx, cy) = (x.round() as i64, y.round() as i64);
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if ((dx * dx + dy * dy) as f64) <= r * r + 0.5 {
                    self.set(cx + dx, cy + dy, c);
                }
            }
        }
    }
    /// A line segment (DDA); `dash` > 0 draws dashes of that length.
    pub fn line(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, c: Rgb, dash: usize) {
        let steps = (x1 - x0).abs().max((y1 - y0).abs()).ceil().max(1.0) as usize;
        for s in 0..=steps {
            if dash > 0 && (s / dash) % 2 == 1 {
                continue;
            }
            let t = s as f64 / steps as f64;
            self.set((x0 + t * (x1 - x0)).round() as i64, (y0 + t * (y1 - y0)).round() as i64, c);
        }
    }
    /// Writes the canvas as an 8-bit RGB PNG.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut enc = png::Encoder::new(file, self.w as u32, self.h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(std::io::Error::other)?;
        writer.write_image_data(&self.px).map_err(std::io::Error::other)?;
        Ok(())
    }
}

/// Draws points of `[0,w)×[0,h)` into the square panel at (x0, y0).
pub fn draw_points(c: &mut Canvas, pts: &[Point], extent: [f64; 2], x0: i64, y0: i64, size: i64) {
    c.rect(x0, y0, size, size, WHITE);
    let scale = size as f64 / extent[0].max(extent[1]);
    let r = (size as f64 / (pts.len() as f64).sqrt() / 6.0).clamp(0.6, 3.0);
    for p in pts {
        // y up, as in the thesis' figures.
        c.dot(x0 as f64 + p[0] * scale, y0 as f64 + size as f64 - 1.0 - p[1] * scale, r, BLACK);
    }
}

/// Draws the periodogram, log-scaled (10^-2 black … 10^1 white), DC centred,
/// for |k| up to `fimg`.
pub fn draw_periodogram(c: &mut Canvas, s: &Spectrum, fimg: usize, x0: i64, y0: i64, size: i64) {
    let fimg = fimg.min(s.fmax) as i64;
    for py in 0..size {
        for px in 0..size {
            let kx = ((px as f64 + 0.5) / size as f64 * (2 * fimg + 1) as f64).floor() as i64 - fimg;
            let ky = fimg - ((py as f64 + 0.5) / size as f64 * (2 * fimg + 1) as f64).floor() as i64;
            let v = if kx == 0 && ky == 0 { None } else { s.power(kx, ky) };
            let g = match v {
                Some(p) => (((p.max(1e-2).log10() + 2.0) / 3.0).clamp(0.0, 1.0) * 255.0) as u8,
                None => 0,
            };
            c.set(x0 + px, y0 + py, [g, g, g]);
        }
    }
}

/// Draws `ys` against ν = index/√n in a panel, with y in `[lo, hi]` and a
/// dashed reference at `reference`.
#[allow(clippy::too_many_arguments)]
pub fn draw_curve(
    c: &mut Canvas,
    ys: &[f64],
    sqrt_n: f64,
    lo: f64,
    hi: f64,
    reference: f64,
    x0: i64,
    y0: i64,
    w: i64,
    h: i64,
) {
    c.rect(x0, y0, w, h, WHITE);
    let numax = (ys.len().saturating_sub(1)) as f64 / sqrt_n;
    let to_x = |nu: f64| x0 as f64 + nu / numax * (w - 1) as f64;
    let to_y = |v: f64| y0 as f64 + (h - 1) as f64 * (1.0 - ((v - lo) / (hi - lo)).clamp(0.0, 1.0));
    c.line(to_x(0.0), to_y(reference), to_x(numax), to_y(reference), GREY, 4);
    let mut nu = 1.0;
    while nu < numax {
        c.line(to_x(nu), y0 as f64, to_x(nu), (y0 + h - 1) as f64, GREY, 2);
        nu += 1.0;
    }
    let mut last: Option<(f64, f64)> = None;
    for (i, &v) in ys.iter().enumerate() {
        if v.is_nan() {
            last = None;
            continue;
        }
        let p = (to_x(i as f64 / sqrt_n), to_y(v));
        if let Some(q) = last {
            c.line(q.0, q.1, p.0, p.1, BLUE, 0);
        }
        last = Some(p);
    }
    c.line(x0 as f64, (y0 + h - 1) as f64, (x0 + w - 1) as f64, (y0 + h - 1) as f64, BLACK, 0);
}

/// The four-panel summary used by `eval --png` and the report: points,
/// periodogram, radial power (0..3, reference 1) and anisotropy
/// (−10..20 dB, reference 0).
pub fn summary(pts: &[Point], extent: [f64; 2], s: &Spectrum) -> Canvas {
    let mut c = Canvas::new(1024, 768);
    let sqrt_n = (pts.len() as f64).sqrt();
    draw_points(&mut c, pts, extent, 0, 0, 512);
    draw_periodogram(&mut c, s, (2.5 * sqrt_n).ceil() as usize, 512, 0, 512);
    draw_curve(&mut c, &s.radial, sqrt_n, 0.0, 3.0, 1.0, 0, 512, 512, 256);
    draw_curve(&mut c, &s.anisotropy, sqrt_n, -10.0, 20.0, 0.0, 512, 512, 512, 256);
    c.line(511.5, 0.0, 511.5, 767.0, BLACK, 0);
    c.line(0.0, 511.5, 1023.0, 511.5, BLACK, 0);
    c
}
