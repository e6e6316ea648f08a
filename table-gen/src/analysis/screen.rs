//! Screen-space error of a pixel sampler, the measure a renderer sees
//! (Heitz & Belcour 2019; Belcour & Heitz 2021): every pixel of a W×H image
//! estimates the same integrand, a random Heaviside edge over its [0, 1)²,
//! from its own samples; the error image E = estimate − truth is blurred
//! by a Gaussian of σ = 2 px ("blur2", what the eye sees from a distance)
//! and its RMS taken. White noise's blurred error is its RMSE times the
//! kernel's L2 norm (≈ 0.141 at σ = 2); a sampler whose error is blue
//! noise in screen space pushes it below that.
//!
//! The peers are built here as their papers and pbrt-v4 describe them:
//! white noise, Owen-scrambled Sobol' per pixel (`sobol_burley`, seeded
//! per pixel), and ZSobol (Ahmed & Wonka 2020, pbrt-v4's `ZSobolSampler`):
//! the pixel's Morton index above the sample index, each base-4 digit
//! permuted by a hash of the digits above it, into Owen-scrambled Sobol'.

use crate::analysis::peers::rng;
use bluegrid::parts::owen_scramble;
use bluegrid::pixel::{Dim, Joint};
use rand::Rng;

/// A pixel sampler as a renderer calls it: sample `index` of `pixel`, in
/// the pixel's [0, 1)².
pub trait PixelSamples: Sync {
    /// The name printed in tables.
    fn name(&self) -> String;
    /// Sample `index` of `pixel`.
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2];
    /// Whether its samples are the same at every count (a prefix of one
    /// sampler), so a prefixes table names it without "made for".
    fn progressive(&self) -> bool {
        false
    }
    /// Three pairs of sample `index` of `pixel` (a renderer's film, lens
    /// and light), where the sampler has six dimensions; `None` where it
    /// has not.
    fn sample_6d(&self, _pixel: [u32; 2], _index: u32) -> Option<[[f64; 2]; 3]> {
        None
    }
}

/// A random edge: the indicator of the half-plane n·p ≥ c, its line
/// through a uniform point of [0, 1)² at a uniform angle.
#[derive(Clone, Copy, Debug)]
pub struct Edge {
    n: [f64; 2],
    c: f64,
}

impl Edge {
    /// The edges of `seed`, `count` of them.
    pub fn random(count: usize, seed: u64) -> Vec<Edge> {
        let mut r = rng(seed);
        (0..count)
            .map(|_| {
                let a = r.random::<f64>() * std::f64::consts::TAU;
                let p = [r.random::<f64>(), r.random::<f64>()];
                let n = [a.cos(), a.sin()];
                Edge { n, c: n[0] * p[0] + n[1] * p[1] }
            })
            .collect()
    }

    /// The integrand at `p`: 1 on the half-plane, else 0.
    pub fn at(&self, p: [f64; 2]) -> f64 {
        f64::from(u8::from(self.n[0] * p[0] + self.n[1] * p[1] >= self.c))
    }

    /// Its integral over [0, 1)², exactly: the area of the unit square
    /// clipped by the half-plane (Sutherland–Hodgman on four corners, then
    /// the shoelace formula).
    pub fn truth(&self) -> f64 {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let side = |p: &[f64; 2]| self.n[0] * p[0] + self.n[1] * p[1] - self.c;
        let mut poly: Vec<[f64; 2]> = Vec::new();
        for k in 0..4 {
            let (a, b) = (square[k], square[(k + 1) % 4]);
            let (sa, sb) = (side(&a), side(&b));
            if sa >= 0.0 {
                poly.push(a);
            }
            if (sa >= 0.0) != (sb >= 0.0) {
                let t = sa / (sa - sb);
                poly.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
            }
        }
        let n = poly.len();
        (0..n).map(|k| poly[k][0] * poly[(k + 1) % n][1] - poly[(k + 1) % n][0] * poly[k][1]).sum::<f64>().abs() / 2.0
    }
}

/// The error image of `sampler` at `spp` samples per pixel on integrand
/// `edge`, row-major.
pub fn error_image(sampler: &dyn PixelSamples, size: [u32; 2], spp: u32, edge: &Edge) -> Vec<f64> {
    use rayon::prelude::*;
    let truth = edge.truth();
    (0..size[0] as usize * size[1] as usize)
        .into_par_iter()
        .map(|k| {
            let pixel = [(k % size[0] as usize) as u32, (k / size[0] as usize) as u32];
            let sum: f64 = (0..spp).map(|i| edge.at(sampler.sample(pixel, i))).sum();
            sum / f64::from(spp) - truth
        })
        .collect()
}

/// The error image of the 6D product integrand: per pixel the mean over
/// `spp` samples of the product of `edges`' three indicators, each on one
/// pair of [`PixelSamples::sample_6d`], minus the product of their truths;
/// `None` for a sampler without six dimensions.
pub fn product_image(sampler: &dyn PixelSamples, size: [u32; 2], spp: u32, edges: &[Edge; 3]) -> Option<Vec<f64>> {
    use rayon::prelude::*;
    sampler.sample_6d([0, 0], 0)?;
    let truth: f64 = edges.iter().map(Edge::truth).product();
    let img = (0..size[0] as usize * size[1] as usize)
        .into_par_iter()
        .map(|k| {
            let pixel = [(k % size[0] as usize) as u32, (k / size[0] as usize) as u32];
            let sum: f64 = (0..spp)
                .map(|i| match sampler.sample_6d(pixel, i) {
                    Some(p) => edges.iter().zip(&p).map(|(e, q)| e.at(*q)).product(),
                    None => 0.0,
                })
                .sum();
            sum / f64::from(spp) - truth
        })
        .collect();
    Some(img)
}

/// blur2 and RMSE of the 6D product integrand, each the mean over
/// `triples` of edges; `None` for a sampler without six dimensions.
pub fn product_error(
    sampler: &dyn PixelSamples,
    size: [u32; 2],
    spp: u32,
    triples: &[[Edge; 3]],
) -> Option<ScreenError> {
    let (mut b, mut r) = (0.0, 0.0);
    for t in triples {
        let img = product_image(sampler, size, spp, t)?;
        b += rms(&blur(&img, size, 2.0));
        r += rms(&img);
    }
    let n = triples.len().max(1) as f64;
    Some(ScreenError { blur2: b / n, rmse: r / n })
}

/// The normalised Gaussian of σ pixels, truncated at 4σ (as SciPy's
/// `gaussian_filter`).
pub fn gaussian_kernel(sigma: f64) -> Vec<f64> {
    let r = (4.0 * sigma).round() as i64;
    let w: Vec<f64> = (-r..=r).map(|x| (-(x * x) as f64 / (2.0 * sigma * sigma)).exp()).collect();
    let s: f64 = w.iter().sum();
    w.into_iter().map(|v| v / s).collect()
}

/// `img` (W×H, row-major) blurred by a separable Gaussian of σ pixels, the
/// border mirrored (SciPy's default `reflect`: d c b a | a b c d).
pub fn blur(img: &[f64], size: [u32; 2], sigma: f64) -> Vec<f64> {
    blur_with(img, size, &gaussian_kernel(sigma))
}

/// `img` filtered by the separable kernel `k` (odd length) along both axes,
/// the border mirrored.
pub fn blur_with(img: &[f64], size: [u32; 2], k: &[f64]) -> Vec<f64> {
    let r = (k.len() / 2) as i64;
    let (w, h) = (size[0] as i64, size[1] as i64);
    let reflect = |i: i64, n: i64| {
        let p = 2 * n;
        let m = i.rem_euclid(p);
        if m < n {
            m
        } else {
            p - 1 - m
        }
    };
    let mut tmp = vec![0.0; img.len()];
    for y in 0..h {
        for x in 0..w {
            tmp[(y * w + x) as usize] =
                k.iter().enumerate().map(|(t, kv)| kv * img[(y * w + reflect(x + t as i64 - r, w)) as usize]).sum();
        }
    }
    let mut out = vec![0.0; img.len()];
    for y in 0..h {
        for x in 0..w {
            out[(y * w + x) as usize] =
                k.iter().enumerate().map(|(t, kv)| kv * tmp[(reflect(y + t as i64 - r, h) * w + x) as usize]).sum();
        }
    }
    out
}

/// Root mean square.
pub fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|e| e * e).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

/// blur2 and the per-pixel RMSE of one sampler at one count, each the mean
/// over `edges`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenError {
    /// RMS of the error image blurred by σ = 2 px.
    pub blur2: f64,
    /// RMS of the error image (per-pixel RMSE).
    pub rmse: f64,
}

/// [`ScreenError`] of `sampler` at `spp` over `edges`.
pub fn screen_error(sampler: &dyn PixelSamples, size: [u32; 2], spp: u32, edges: &[Edge]) -> ScreenError {
    let (mut b, mut r) = (0.0, 0.0);
    for e in edges {
        let img = error_image(sampler, size, spp, e);
        b += rms(&blur(&img, size, 2.0));
        r += rms(&img);
    }
    let n = edges.len().max(1) as f64;
    ScreenError { blur2: b / n, rmse: r / n }
}

/// The radially averaged power spectrum of a square image (side n): the
/// squared modulus of its 2D DFT, normalised by the pixel count (so white
/// noise of variance σ² is flat at σ²), averaged over rings of integer
/// radius 1..n/2 in cycles per image. A separable DFT: O(n³).
pub fn radial_power(img: &[f64], n: usize) -> Vec<f64> {
    let tw: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let a = -std::f64::consts::TAU * k as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .collect();
    // Rows, then columns.
    let mut rows = vec![(0.0, 0.0); n * n];
    for y in 0..n {
        for u in 0..n {
            let (mut re, mut im) = (0.0, 0.0);
            for x in 0..n {
                let (c, s) = tw[(u * x) % n];
                re += img[y * n + x] * c;
                im += img[y * n + x] * s;
            }
            rows[y * n + u] = (re, im);
        }
    }
    let (mut sum, mut count) = (vec![0.0; n / 2 + 1], vec![0usize; n / 2 + 1]);
    for u in 0..n {
        for v in 0..n {
            let (mut re, mut im) = (0.0, 0.0);
            for y in 0..n {
                let (c, s) = tw[(v * y) % n];
                let (a, b) = rows[y * n + u];
                re += a * c - b * s;
                im += a * s + b * c;
            }
            let fu = if u <= n / 2 { u as f64 } else { u as f64 - n as f64 };
            let fv = if v <= n / 2 { v as f64 } else { v as f64 - n as f64 };
            let r = (fu * fu + fv * fv).sqrt().round() as usize;
            if (1..=n / 2).contains(&r) {
                sum[r] += (re * re + im * im) / (n * n) as f64;
                count[r] += 1;
            }
        }
    }
    (0..=n / 2).map(|r| if count[r] > 0 { sum[r] / count[r] as f64 } else { f64::NAN }).collect()
}

/// What an error-image grid says around its images.
pub struct GridLabels<'a> {
    /// Title at the top.
    pub title: &'a str,
    /// A line at the bottom (the grey scale).
    pub note: &'a str,
    /// One label per row (the samplers).
    pub rows: &'a [String],
    /// One count per column (samples per pixel).
    pub spp: &'a [u32],
}

/// Draws error images into a PNG: one row per sampler, one column per
/// count (`images[row][column]`, each `side`² row-major), each shown at 2×
/// with mid grey for zero error and ±`range` at black and white.
pub fn error_images_png(
    path: &std::path::Path,
    labels: &GridLabels<'_>,
    images: &[Vec<Vec<f64>>],
    side: usize,
    range: f64,
) -> Result<(), String> {
    use plotters::prelude::*;
    let GridLabels { title, note, rows: names, spp } = *labels;
    crate::analysis::chart::fonts()?;
    // The label column fits the longest name (about 9 px a character).
    let longest = names.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    let (scale, gap, left, top) = (2usize, 16usize, (9 * longest + 30).max(210), 90usize);
    let cell = side * scale;
    let w = left + spp.len() * (cell + gap) + gap;
    let h = top + names.len() * (cell + gap) + 60;
    let root = BitMapBackend::new(path, (w as u32, h as u32)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let text = |s: &str, x: usize, y: usize, size: u32| {
        root.draw_text(s, &("sans-serif", size).into_text_style(&root), (x as i32, y as i32)).map_err(|e| err(&e))
    };
    text(title, 20, 15, 24)?;
    for (c, s) in spp.iter().enumerate() {
        text(&format!("{s} spp"), left + c * (cell + gap) + cell / 2 - 25, top - 28, 18)?;
    }
    for (r, name) in names.iter().enumerate() {
        text(name, 15, top + r * (cell + gap) + cell / 2 - 8, 17)?;
        for (c, img) in images[r].iter().enumerate() {
            let (x0, y0) = (left + c * (cell + gap), top + r * (cell + gap));
            for y in 0..cell {
                for x in 0..cell {
                    let e = img[(y / scale) * side + x / scale];
                    let g = ((0.5 + 0.5 * (e / range)).clamp(0.0, 1.0) * 255.0) as u8;
                    root.draw_pixel(((x0 + x) as i32, (y0 + y) as i32), &RGBColor(g, g, g)).map_err(|e| err(&e))?;
                }
            }
        }
    }
    text(note, 15, h - 40, 15)?;
    root.present().map_err(|e| err(&e))
}

/// 64-bit mixer: bluegrid's splitmix64 step.
use bluegrid::parts::splitmix64 as mix;

/// Independent uniform samples per pixel and index.
pub struct White {
    /// Seed.
    pub seed: u64,
}

impl PixelSamples for White {
    fn name(&self) -> String {
        "white noise".into()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        let h = mix(self.seed ^ mix(((pixel[1] as u64) << 32 | pixel[0] as u64) ^ mix(index as u64 + 1)));
        let mut r = rng(h);
        [r.random::<f64>(), r.random::<f64>()]
    }
    fn sample_6d(&self, pixel: [u32; 2], index: u32) -> Option<[[f64; 2]; 3]> {
        let h = mix(self.seed ^ mix(((pixel[1] as u64) << 32 | pixel[0] as u64) ^ mix(index as u64 + 1)));
        let mut r = rng(h);
        Some([(); 3].map(|_| [r.random::<f64>(), r.random::<f64>()]))
    }
}

/// Owen-scrambled Sobol' per pixel: every pixel its own seed.
pub struct OwenSobolPerPixel {
    /// Seed.
    pub seed: u64,
}

impl PixelSamples for OwenSobolPerPixel {
    fn name(&self) -> String {
        "Owen-Sobol per pixel".into()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        let s = mix(self.seed ^ ((pixel[1] as u64) << 32 | pixel[0] as u64)) as u32;
        [f64::from(sobol_burley::sample(index, 0, s)), f64::from(sobol_burley::sample(index, 1, s))]
    }
    /// Six jointly stratified dimensions: one Owen-scrambled 6D Sobol'
    /// sequence per pixel.
    fn sample_6d(&self, pixel: [u32; 2], index: u32) -> Option<[[f64; 2]; 3]> {
        let s = mix(self.seed ^ ((pixel[1] as u64) << 32 | pixel[0] as u64)) as u32;
        let d = |k: u32| f64::from(sobol_burley::sample(index, k, s));
        Some([[d(0), d(1)], [d(2), d(3)], [d(4), d(5)]])
    }
}

/// Sobol' dimensions 0 and 1 of `index` (32-bit fixed point): the bit
/// reversal and the Pascal matrix mod 2, bluegrid's own.
pub fn sobol2(index: u64) -> [u32; 2] {
    let i = index as u32;
    [bluegrid::parts::van_der_corput(i), bluegrid::parts::sobol_pascal(i)]
}

/// The bits of x and y interleaved, x in the even bits (the Morton index).
pub fn morton(x: u32, y: u32) -> u64 {
    let spread = |v: u32| {
        let mut v = v as u64;
        v = (v | (v << 16)) & 0x0000_ffff_0000_ffff;
        v = (v | (v << 8)) & 0x00ff_00ff_00ff_00ff;
        v = (v | (v << 4)) & 0x0f0f_0f0f_0f0f_0f0f;
        v = (v | (v << 2)) & 0x3333_3333_3333_3333;
        (v | (v << 1)) & 0x5555_5555_5555_5555
    };
    spread(x) | (spread(y) << 1)
}

/// The 24 permutations of 0..4, lexicographic (0 is the identity).
pub const PERMUTATIONS: [[u8; 4]; 24] = {
    let mut t = [[0u8; 4]; 24];
    let mut k = 0;
    let mut a = 0;
    while a < 4 {
        let mut b = 0;
        while b < 4 {
            let mut c = 0;
            while c < 4 {
                let d = 6 - a - b - c;
                if a != b && a != c && b != c {
                    t[k] = [a as u8, b as u8, c as u8, d as u8];
                    k += 1;
                }
                c += 1;
            }
            b += 1;
        }
        a += 1;
    }
    t
};

/// ZSobol (Ahmed & Wonka 2020): the sample index is the pixel's Morton
/// index times spp plus the sample, each base-4 digit permuted by a hash
/// of the digits above it, read as an index into Owen-scrambled Sobol'.
pub struct ZSobol {
    /// Seed.
    pub seed: u64,
    /// log₂ of the samples per pixel.
    pub log2_spp: u32,
    /// Base-4 digits of the index (the grid's and the samples').
    pub digits: u32,
}

impl ZSobol {
    /// ZSobol for a grid of `size` at `spp` (a power of two) samples per pixel.
    pub fn new(size: [u32; 2], spp: u32, seed: u64) -> ZSobol {
        let log2_spp = spp.max(1).ilog2();
        let res = size[0].max(size[1]).max(1).next_power_of_two();
        ZSobol { seed, log2_spp, digits: res.ilog2() + log2_spp.div_ceil(2) }
    }

    /// The pair of dimension `dim`: Sobol' dimensions 0 and 1 of its own
    /// scrambled index, each Owen-scrambled by the dimension.
    fn pair(&self, pixel: [u32; 2], index: u32, dim: u64) -> [f64; 2] {
        let s = sobol2(self.index(pixel, index, dim));
        let h = mix(dim ^ self.seed);
        let unit = |v: u32| f64::from(v) / 4_294_967_296.0;
        [unit(owen_scramble(s[0], h as u32)), unit(owen_scramble(s[1], (h >> 32) as u32))]
    }

    /// The scrambled sample index of `pixel`'s sample `index` in dimension
    /// pair `dim` (pbrt-v4's `GetSampleIndex`).
    pub fn index(&self, pixel: [u32; 2], index: u32, dim: u64) -> u64 {
        let m = (morton(pixel[0], pixel[1]) << self.log2_spp) | index as u64;
        let odd = self.log2_spp & 1 == 1;
        let last = u32::from(odd);
        let mut out = 0u64;
        for i in (last..self.digits).rev() {
            let shift = 2 * i - last;
            let digit = (m >> shift) & 3;
            let higher = m >> (shift + 2);
            let p = ((mix(higher ^ (0x5555_5555u64.wrapping_mul(dim)) ^ self.seed) >> 24) % 24) as usize;
            out |= (PERMUTATIONS[p][digit as usize] as u64) << shift;
        }
        if odd {
            out |= (m & 1) ^ (mix((m >> 1) ^ (0x5555_5555u64.wrapping_mul(dim)) ^ self.seed) & 1);
        }
        out
    }
}

impl PixelSamples for ZSobol {
    fn name(&self) -> String {
        "ZSobol".into()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        self.pair(pixel, index, 2)
    }
    /// pbrt-v4's padding: pair k is dimension 2 + 2k's own index.
    fn sample_6d(&self, pixel: [u32; 2], index: u32) -> Option<[[f64; 2]; 3]> {
        Some([2, 4, 6].map(|d| self.pair(pixel, index, d)))
    }
}

/// Heitz, Belcour et al. 2019 ("A low-discrepancy sampler that distributes
/// Monte Carlo errors as a blue noise in screen space"): their 256-point
/// Owen-scrambled Sobol' table read through a 128×128 tile of per-pixel
/// ranking keys (XORed into the sample index) and scrambling keys (XORed
/// into the 8-bit value), each optimised for one sample count; the
/// tables from the `blue-noise-sampler` crate, the sampler as the paper's
/// code reads them.
pub struct Heitz {
    /// The sample count the tables were optimised for.
    pub made_for: u32,
    sobol: &'static [i32],
    scrambling: &'static [i32],
    ranking: &'static [i32],
}

impl Heitz {
    /// The tables optimised for `spp` (a power of two in 1..=256).
    pub fn new(spp: u32) -> Option<Heitz> {
        use blue_noise_sampler as b;
        let (sobol, scrambling, ranking): (&'static [i32], &'static [i32], &'static [i32]) = match spp {
            1 => (b::spp1::SOBOL, b::spp1::SCRAMBLING_TILE, b::spp1::RANKING_TILE),
            2 => (b::spp2::SOBOL, b::spp2::SCRAMBLING_TILE, b::spp2::RANKING_TILE),
            4 => (b::spp4::SOBOL, b::spp4::SCRAMBLING_TILE, b::spp4::RANKING_TILE),
            8 => (b::spp8::SOBOL, b::spp8::SCRAMBLING_TILE, b::spp8::RANKING_TILE),
            16 => (b::spp16::SOBOL, b::spp16::SCRAMBLING_TILE, b::spp16::RANKING_TILE),
            32 => (b::spp32::SOBOL, b::spp32::SCRAMBLING_TILE, b::spp32::RANKING_TILE),
            64 => (b::spp64::SOBOL, b::spp64::SCRAMBLING_TILE, b::spp64::RANKING_TILE),
            128 => (b::spp128::SOBOL, b::spp128::SCRAMBLING_TILE, b::spp128::RANKING_TILE),
            256 => (b::spp256::SOBOL, b::spp256::SCRAMBLING_TILE, b::spp256::RANKING_TILE),
            _ => return None,
        };
        Some(Heitz { made_for: spp, sobol, scrambling, ranking })
    }

    /// Dimension `dim` (0..8) of `pixel`'s sample `index`, as the paper's
    /// `samplerBlueNoiseErrorDistribution`: wrapped to the tile, the 256
    /// samples and 256 dimensions.
    pub fn value(&self, pixel: [u32; 2], index: u32, dim: u32) -> f64 {
        let (i, j, d) = ((pixel[0] & 127) as usize, (pixel[1] & 127) as usize, (dim & 255) as usize);
        let cell = (i + j * 128) * 8;
        let ranked = (index as usize & 255) ^ self.ranking[d + cell] as usize;
        let v = self.sobol[d + ranked * 256] ^ self.scrambling[(d % 8) + cell];
        (0.5 + f64::from(v)) / 256.0
    }
}

impl PixelSamples for Heitz {
    fn name(&self) -> String {
        "Heitz et al. 2019".into()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        [self.value(pixel, index, 0), self.value(pixel, index, 1)]
    }
    /// Dimensions 0..6 of the tables (optimised jointly, 8 a pixel).
    fn sample_6d(&self, pixel: [u32; 2], index: u32) -> Option<[[f64; 2]; 3]> {
        Some([0, 2, 4].map(|d| [self.value(pixel, index, d), self.value(pixel, index, d + 1)]))
    }
}

/// bluegrid's [`bluegrid::pixel::PixelSampler`], pair 0.
pub struct Bluegrid<'a> {
    /// The sampler.
    pub sampler: bluegrid::pixel::PixelSampler<'a>,
}

impl PixelSamples for Bluegrid<'_> {
    fn name(&self) -> String {
        "bluegrid PixelSampler".into()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        let [u, v] = self.sampler.sample_2d(pixel, index, 0).unwrap_or([0.0; 2]);
        [f64::from(u), f64::from(v)]
    }
}

/// bluegrid's [`bluegrid::pixel::ScreenSampler`], pair `dim` (fixed count
/// or progressive).
pub struct Screen<'a> {
    /// The sampler.
    pub sampler: bluegrid::pixel::ScreenSampler<'a>,
    /// The pair.
    pub dim: bluegrid::pixel::Dim,
}

impl PixelSamples for Screen<'_> {
    fn name(&self) -> String {
        if self.sampler.is_progressive() {
            "bluegrid ScreenSampler, progressive".into()
        } else {
            "bluegrid ScreenSampler".into()
        }
    }
    fn progressive(&self) -> bool {
        self.sampler.is_progressive()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        match self.sampler.start(pixel, index) {
            Ok(s) => s.get_2d_fixed(self.dim).map(|v| f64::from(v) / 4_294_967_296.0),
            Err(_) => [0.0; 2],
        }
    }
    /// Pairs `dim`, `dim` + 1 and `dim` + 2 (`get_2d`): each blue in screen
    /// space, decorrelated from the others.
    fn sample_6d(&self, pixel: [u32; 2], index: u32) -> Option<[[f64; 2]; 3]> {
        let s = self.sampler.start(pixel, index).ok()?;
        let unit = |p: [u32; 2]| p.map(|v| f64::from(v) / 4_294_967_296.0);
        let d = self.dim.get();
        let pair = |k: u32| Dim::new((d + k) % Dim::COUNT).map(|dim| unit(s.get_2d_fixed(dim)));
        Some([pair(0).ok()?, pair(1).ok()?, pair(2).ok()?])
    }
}

/// bluegrid's [`bluegrid::pixel::ScreenSampler`] with jointly stratified
/// pairs: pair 0 and the two joint pairs (`get_joint`), six dimensions
/// of one Sobol' net per pixel. In 2D, pair 0.
pub struct ScreenJoint<'a> {
    /// The sampler.
    pub sampler: bluegrid::pixel::ScreenSampler<'a>,
}

impl PixelSamples for ScreenJoint<'_> {
    fn name(&self) -> String {
        "bluegrid ScreenSampler, joint pairs".into()
    }
    fn progressive(&self) -> bool {
        self.sampler.is_progressive()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        Screen { sampler: self.sampler, dim: Dim::ALL[0] }.sample(pixel, index)
    }
    fn sample_6d(&self, pixel: [u32; 2], index: u32) -> Option<[[f64; 2]; 3]> {
        let s = self.sampler.start(pixel, index).ok()?;
        let unit = |p: [u32; 2]| p.map(|v| f64::from(v) / 4_294_967_296.0);
        let [a, b] = Joint::ALL.map(|k| unit(s.get_joint_fixed(k)));
        Some([unit(s.get_2d_fixed(Dim::ALL[0])), a, b])
    }
}

/// An experiment: ZSobol's scrambled index read as a stratum of an LDBN
/// window instead of a Sobol' point (the index's base-4 digits, lowest
/// first, as the stratum's bits from the top, so every aligned block of
/// 4^k indices holds one stratum of each cell of the 2^k × 2^k grid).
/// Measured worse than ZSobol at every count: a pixel's samples share the
/// index bits below theirs, so they sit at one offset in their coarse
/// cells, a shifted grid (Sobol's higher bits move them; LDBN's do not).
pub struct ZLdbn {
    /// The Morton ordering and its digit permutations.
    pub z: ZSobol,
    /// The LDBN window, 2^digits strata a side.
    pub window: bluegrid::ldbn::Window,
}

impl ZLdbn {
    /// For a grid of `size` at `spp` (a power of four) samples per pixel.
    pub fn new(size: [u32; 2], spp: u32, seed: u64) -> Result<ZLdbn, String> {
        let z = ZSobol::new(size, spp, seed);
        let side = 1u32.checked_shl(z.digits).ok_or("too many digits")?;
        let window = bluegrid::ldbn::Window::random(seed, [side, side]).map_err(|e| e.to_string())?;
        Ok(ZLdbn { z, window })
    }
}

impl PixelSamples for ZLdbn {
    fn name(&self) -> String {
        "experiment: Z-order over LDBN".into()
    }
    fn sample(&self, pixel: [u32; 2], index: u32) -> [f64; 2] {
        let s = self.z.index(pixel, index, 2);
        let m = self.z.digits;
        let (mut i, mut j) = (0u32, 0u32);
        for k in 0..m {
            let d = (s >> (2 * k)) & 3;
            i |= ((d & 1) as u32) << (m - 1 - k);
            j |= ((d >> 1) as u32) << (m - 1 - k);
        }
        let side = f64::from(1u32 << m);
        let p = bluegrid::ldbn::BALANCED.point_f64(&self.window, i, j);
        // The point in the unit square (its stratum's place included).
        [p[0], p[1]].map(|v| v.min(1.0 - 1.0 / side / 4_294_967_296.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The clipped area agrees with a dense midpoint count.
    #[test]
    fn edge_truth_is_the_clipped_area() {
        for e in Edge::random(20, 3) {
            let k = 1000;
            let inside: f64 =
                (0..k * k).map(|i| e.at([((i % k) as f64 + 0.5) / k as f64, ((i / k) as f64 + 0.5) / k as f64])).sum();
            assert!((inside / (k * k) as f64 - e.truth()).abs() < 2e-3, "{e:?}");
        }
    }

    /// White noise's blurred error is its RMSE times the kernel's L2 norm
    /// (independent pixels); a blur that forgot to normalise (negative
    /// control) misses it by far.
    #[test]
    fn white_noise_blur2_is_its_rmse_times_the_kernel_norm() {
        let size = [128, 128];
        let edges = Edge::random(8, 1);
        let s = screen_error(&White { seed: 5 }, size, 4, &edges);
        let k = gaussian_kernel(2.0);
        let norm = k.iter().map(|v| v * v).sum::<f64>(); // 1D; 2D is its square
        let want = s.rmse * norm;
        assert!((s.blur2 / want - 1.0).abs() < 0.1, "blur2 {} against {want}", s.blur2);
        // The control: the same measure with the kernel's weights not
        // normalised to sum to 1.
        let raw: Vec<f64> = (-8i32..=8).map(|x| (-(x * x) as f64 / 8.0).exp()).collect();
        let bad: f64 = edges
            .iter()
            .map(|e| rms(&blur_with(&error_image(&White { seed: 5 }, size, 4, e), size, &raw)))
            .sum::<f64>()
            / edges.len() as f64;
        assert!((bad / want - 1.0).abs() > 0.5, "the control passed: {bad} against {want}");
    }

    /// White noise's radial power is flat at its variance; a smooth image
    /// (the control) has its power at the lowest rings.
    #[test]
    fn radial_power_is_flat_for_white_noise() {
        let n = 64;
        let mut r = rng(3);
        let img: Vec<f64> = (0..n * n).map(|_| r.random::<f64>() - 0.5).collect();
        let p = radial_power(&img, n);
        let var = 1.0 / 12.0;
        let mean: f64 = p[1..].iter().sum::<f64>() / (p.len() - 1) as f64;
        assert!((mean / var - 1.0).abs() < 0.1, "{mean} against {var}");
        let smooth: Vec<f64> = (0..n * n).map(|k| (std::f64::consts::TAU * (k % n) as f64 / n as f64).sin()).collect();
        let q = radial_power(&smooth, n);
        assert!(q[1] > 100.0 * q[10].max(1e-12));
    }

    /// ZSobol's samples of one pixel are a (0, m, 2)-net at 4^m spp: every
    /// elementary interval of area 4^-m holds one (the digit permutations
    /// keep each pixel's block of indices).
    #[test]
    fn zsobol_pixels_hold_nets() {
        for spp in [4u32, 16, 64] {
            let z = ZSobol::new([128, 128], spp, 9);
            let m = spp.ilog2();
            for pixel in [[0u32, 0u32], [77, 5], [127, 127]] {
                let pts: Vec<[f64; 2]> = (0..spp).map(|i| z.sample(pixel, i)).collect();
                for a in 0..=m {
                    let (nx, ny) = (1u32 << a, 1u32 << (m - a));
                    let mut seen = vec![false; spp as usize];
                    for p in &pts {
                        let c = (p[1] * ny as f64) as u32 * nx + (p[0] * nx as f64) as u32;
                        assert!(!seen[c as usize], "spp {spp}, pixel {pixel:?}, {nx}×{ny}");
                        seen[c as usize] = true;
                    }
                }
            }
        }
    }
}
