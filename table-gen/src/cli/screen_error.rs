//! `table-gen screen-error [--size N] [--spp 1,4,16,64] [--edges E]
//! [--seed S] [--prefix-of K]`: the screen-space error of bluegrid's pixel
//! samplers beside their peers (white noise, Owen-Sobol per pixel, ZSobol,
//! Heitz et al. 2019's tables), the measure a
//! renderer sees: blur2 (the error image's RMS after a σ = 2 px Gaussian)
//! and the per-pixel RMSE, each the mean over E random edges.

use super::in_range;
use crate::analysis::screen::{
    product_error, screen_error, Bluegrid, Edge, Heitz, OwenSobolPerPixel, PixelSamples, Screen, ScreenJoint, White,
    ZLdbn, ZSobol,
};
use bluegrid::ldbn::BALANCED;
use bluegrid::pixel::{Dim, PixelSampler, ScreenSampler};

/// The samplers measured at `spp` on `grid`: white noise, Owen-Sobol per
/// pixel, ZSobol, Heitz et al. 2019 (its tables for `spp`, up to 256),
/// bluegrid's `ScreenSampler` at the fixed count and progressive (read at
/// its first `spp` samples, up to 2^R; when `tables/pixel-screen.bin` is
/// present) and `PixelSampler`, and, with `experiment`, Z-order over LDBN.
pub fn samplers(grid: [u32; 2], spp: u32, seed: u64, experiment: bool) -> Result<Vec<Box<dyn PixelSamples>>, String> {
    let mut v: Vec<Box<dyn PixelSamples>> =
        vec![Box::new(White { seed }), Box::new(OwenSobolPerPixel { seed }), Box::new(ZSobol::new(grid, spp, seed))];
    if let Some(h) = Heitz::new(spp) {
        v.push(Box::new(h));
    }
    if let Some(tile) = crate::samplers::profiles::screen_tile("pixel-screen") {
        let sampler = ScreenSampler::new(&tile, grid, spp, seed).map_err(|e| e.to_string())?;
        v.push(Box::new(Screen { sampler, dim: Dim::ALL[0] }));
        // Made for 2^R and read at its first spp samples.
        if spp <= 1 << tile.first_bits() {
            let sampler = ScreenSampler::progressive(&tile, grid, seed).map_err(|e| e.to_string())?;
            v.push(Box::new(Screen { sampler, dim: Dim::ALL[0] }));
        }
    }
    let pixel = PixelSampler::new(&BALANCED, grid, spp, seed).map_err(|e| e.to_string())?;
    v.push(Box::new(Bluegrid { sampler: pixel }));
    if experiment {
        v.push(Box::new(ZLdbn::new(grid, spp, seed)?));
    }
    Ok(v)
}

/// Arguments of `table-gen screen-error`.
#[derive(clap::Args)]
pub struct ScreenErrorArgs {
    /// Image side in pixels (8..=1024).
    #[arg(long, default_value_t = 128)]
    size: u32,
    /// Samples per pixel, powers of two in 1..=4096, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = [1u32, 4, 16, 64])]
    spp: Vec<u32>,
    /// Random edges (integrands) averaged over (1..=1000).
    #[arg(long, default_value_t = 24)]
    edges: usize,
    /// Seed of the edges and of every sampler.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Also the prefixes table: each sampler made for this many spp (a
    /// power of two in 1..=4096; 0: no table), read at its first n samples
    /// for each n of `--spp` up to it.
    #[arg(long, default_value_t = 64)]
    prefix_of: u32,
}

/// The samplers made for `k` spp, read at every count of `spp` up to k:
/// what a renderer that stops early sees.
pub fn measure_prefixes(
    size: u32,
    spp: &[u32],
    edges: usize,
    seed: u64,
    k: u32,
) -> Result<(Vec<Row>, Vec<u32>), String> {
    in_range("prefix-of", k, 1, 4096)?;
    if !k.is_power_of_two() {
        return Err(format!("--prefix-of {k} is not a power of two"));
    }
    let grid = [size, size];
    let e = Edge::random(edges, seed);
    let counts: Vec<u32> = spp.iter().copied().filter(|&n| n <= k).collect();
    let list = samplers(grid, k, seed, false)?;
    let rows = list
        .iter()
        .map(|x| Row {
            name: if x.progressive() { x.name() } else { format!("{}, made for {k}", x.name()) },
            at: counts
                .iter()
                .map(|&n| {
                    let m = screen_error(x.as_ref(), grid, n, &e);
                    Some((m.blur2, m.rmse))
                })
                .collect(),
        })
        .collect();
    Ok((rows, counts))
}

/// Salt of the 6D product's edges.
const PRODUCT: u64 = 0x1f83_d9ab_fb41_bd6b;

/// The 6D product integrand (three random edges, one per pair: a
/// renderer's film, lens and light) for every sampler with six dimensions,
/// at fixed counts: `ScreenSampler` with its decorrelated pairs and with
/// its joint pairs, beside 6D Owen-Sobol per pixel, ZSobol's padding,
/// Heitz's tables and white noise.
pub fn measure_product(size: u32, spp: &[u32], edges: usize, seed: u64) -> Result<Vec<Row>, String> {
    let grid = [size, size];
    let e = Edge::random(3 * edges, seed ^ PRODUCT);
    let triples: Vec<[Edge; 3]> = e.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let mut rows: Vec<Row> = Vec::new();
    for (c, &s) in spp.iter().enumerate() {
        let mut list = samplers(grid, s, seed, false)?;
        if let Some(tile) = crate::samplers::profiles::screen_tile("pixel-screen") {
            let sampler = ScreenSampler::new(&tile, grid, s, seed).map_err(|e| e.to_string())?;
            list.push(Box::new(ScreenJoint { sampler }));
        }
        for sampler in list.iter().filter(|x| !x.progressive()) {
            let Some(m) = product_error(sampler.as_ref(), grid, s, &triples) else { continue };
            put(&mut rows, sampler.name(), spp.len(), c, (m.blur2, m.rmse));
        }
    }
    Ok(rows)
}

/// Puts `value` at count `c` of `name`'s row (a new row of `counts`
/// cells, in first-seen order, when it has none).
fn put(rows: &mut Vec<Row>, name: String, counts: usize, c: usize, value: (f64, f64)) {
    let k = match rows.iter().position(|r| r.name == name) {
        Some(k) => k,
        None => {
            rows.push(Row { name, at: vec![None; counts] });
            rows.len() - 1
        }
    };
    rows[k].at[c] = Some(value);
}

/// One table row: a sampler's blur2 and RMSE at each count.
pub struct Row {
    /// The sampler's name.
    pub name: String,
    /// (blur2, RMSE) per count; `None` where the sampler cannot serve it.
    pub at: Vec<Option<(f64, f64)>>,
}

/// The measured rows, white noise first, for `spp` counts.
pub fn measure(size: u32, spp: &[u32], edges: usize, seed: u64) -> Result<Vec<Row>, String> {
    in_range("size", size, 8, 1024)?;
    in_range("edges", edges, 1, 1000)?;
    if spp.is_empty() {
        return Err("--spp needs at least one count".into());
    }
    for &s in spp {
        in_range("spp", s, 1, 4096)?;
        if !s.is_power_of_two() {
            return Err(format!("--spp {s} is not a power of two (ZSobol needs one)"));
        }
    }
    let grid = [size, size];
    let e = Edge::random(edges, seed);
    let mut rows: Vec<Row> = Vec::new();
    for (c, &s) in spp.iter().enumerate() {
        for sampler in samplers(grid, s, seed, true)? {
            let m = screen_error(sampler.as_ref(), grid, s, &e);
            put(&mut rows, sampler.name(), spp.len(), c, (m.blur2, m.rmse));
        }
    }
    Ok(rows)
}

/// The rows as a Markdown table: blur2 and RMSE per count.
pub fn table(rows: &[Row], spp: &[u32]) -> String {
    let mut out = String::from("| sampler |");
    for s in spp {
        out.push_str(&format!(" blur2 {s} spp | RMSE {s} spp |"));
    }
    out.push_str("\n|---|");
    out.push_str(&"---:|---:|".repeat(spp.len()));
    out.push('\n');
    for r in rows {
        out.push_str(&format!("| {} |", r.name));
        for at in &r.at {
            match at {
                Some((b, e)) => out.push_str(&format!(" {b:.4} | {e:.4} |")),
                None => out.push_str(" — | — |"),
            }
        }
        out.push('\n');
    }
    out
}

/// Prints the table.
pub fn run(a: ScreenErrorArgs) -> Result<(), String> {
    // Checked before the long work.
    if a.prefix_of > 0 && (a.prefix_of > 4096 || !a.prefix_of.is_power_of_two()) {
        return Err(format!("--prefix-of must be 0 or a power of two in 1..=4096, got {}", a.prefix_of));
    }
    let rows = measure(a.size, &a.spp, a.edges, a.seed)?;
    println!(
        "{}x{} pixels, {} random edges, blur2 = RMS of the error after a Gaussian of 2 px (reflected border)\n",
        a.size, a.size, a.edges
    );
    print!("{}", table(&rows, &a.spp));
    if a.prefix_of > 0 {
        let (rows, counts) = measure_prefixes(a.size, &a.spp, a.edges, a.seed, a.prefix_of)?;
        println!("\nPrefixes: each sampler made for {} spp, its first n samples per pixel\n", a.prefix_of);
        print!("{}", table(&rows, &counts));
    }
    let rows = measure_product(a.size, &a.spp, a.edges, a.seed)?;
    println!(
        "\n6D product: per pixel the product of three random edges, one on each pair (film, lens, light), {} triples\n",
        a.edges
    );
    print!("{}", table(&rows, &a.spp));
    Ok(())
}

/// The report's section: the table at 1, 4 and 16 spp (and 64 with
/// `full`), the error images of one edge and the error's radial spectra,
/// written into `out`.
pub fn report_markdown(out: &std::path::Path, seed: u64, full: bool) -> Result<String, String> {
    use crate::analysis::chart::{lines_png, Series};
    use crate::analysis::screen::{error_image, error_images_png, radial_power, rms, GridLabels};
    let (size, edges) = (128u32, if full { 24 } else { 8 });
    let spp: Vec<u32> = if full { vec![1, 4, 16, 64] } else { vec![1, 4, 16] };
    let rows = measure(size, &spp, edges, seed)?;
    let k = *spp.last().unwrap_or(&16);
    let (prefix_rows, counts) = measure_prefixes(size, &spp, edges, seed, k)?;
    let grid = [size, size];
    let shown = [1u32, 4, 16];
    let e = Edge::random(edges, seed);
    let mut images: Vec<Vec<Vec<f64>>> = vec![Vec::new(); rows.len()];
    let mut spectra: Vec<Vec<Vec<f64>>> = vec![Vec::new(); rows.len()];
    let mut names: Vec<String> = Vec::new();
    for &s in &shown {
        // The pictures show the samplers, not the experiment.
        let list = samplers(grid, s, seed, false)?;
        names = list.iter().map(|x| x.name()).collect();
        for (k, sampler) in list.iter().enumerate() {
            let imgs: Vec<Vec<f64>> = e.iter().map(|edge| error_image(sampler.as_ref(), grid, s, edge)).collect();
            let mut mean = vec![0.0; size as usize / 2 + 1];
            for img in &imgs {
                for (m, p) in mean.iter_mut().zip(radial_power(img, size as usize)) {
                    *m += p / imgs.len() as f64;
                }
            }
            images[k].push(imgs[0].clone());
            spectra[k].push(mean);
        }
    }
    // Each column's grey scale: ±2 white-noise RMSEs of that count.
    let white_rmse: Vec<f64> = (0..shown.len()).map(|c| rms(&images[0][c])).collect();
    let scaled: Vec<Vec<Vec<f64>>> = images
        .iter()
        .take(names.len())
        .map(|row| row.iter().zip(&white_rmse).map(|(img, w)| img.iter().map(|v| v / w).collect()).collect())
        .collect();
    let img_png = out.join("screen-error.png");
    let labels = GridLabels {
        title: "Error images: estimate minus truth of one edge integrand, 128x128 pixels",
        note: "Mid grey: no error; black and white: -2 and +2 white-noise RMSEs of that sample count.",
        rows: &names,
        spp: &shown,
    };
    error_images_png(&img_png, &labels, &scaled, size as usize, 2.0)?;
    let mut pngs = Vec::new();
    for (c, s) in shown.iter().enumerate().take(2) {
        let white_mean = {
            let w = &spectra[0][c];
            w[1..].iter().filter(|v| v.is_finite()).sum::<f64>() / (w.len() - 1) as f64
        };
        let series: Vec<Series<'_>> = names
            .iter()
            .enumerate()
            .map(|(k, n)| Series {
                name: n,
                points: spectra[k][c].iter().enumerate().skip(1).map(|(r, p)| (r as f64, p / white_mean)).collect(),
                dashed: k == 0,
            })
            .collect();
        let png = out.join(format!("screen-error-spectrum-{s}spp.png"));
        lines_png(
            &png,
            &format!("Radial power of the error image at {s} spp, mean of {edges} edges"),
            ["frequency (cycles per 128 pixels)", "power / white noise's mean power"],
            "Blue noise in screen space: little power at low frequencies (left), where a blur keeps it.",
            &series,
        )?;
        pngs.push(png);
    }
    let file = |p: &std::path::Path| p.file_name().and_then(|f| f.to_str()).unwrap_or_default().to_string();
    Ok(format!(
        "\n## Pixel sampler: screen-space error (Heitz & Belcour 2019's test)\n\n\
         Every pixel of a 128×128 image estimates the same integrand, a random edge over its [0, 1)², from its \
         own samples (pair 0). blur2 is the RMS of the error image after a Gaussian of σ = 2 px (reflected \
         border), what the eye sees from a distance; RMSE is per pixel. Means over {edges} edges \
         (`table-gen screen-error` runs 24 and any count). White noise's blur2 is its RMSE × 0.141; below \
         that the error is blue in screen space. ZSobol is pbrt-v4's `ZSobolSampler` (Ahmed & Wonka 2020), \
         built in table-gen; Heitz et al. 2019 is their own tables (the `blue-noise-sampler` crate), the \
         table made for each count. `ScreenSampler, progressive` is one sampler made for 64 spp read at its \
         first n samples.\n\n{}\n\
         Prefixes: each sampler made for {k} spp and read at its first n samples per pixel (a renderer that \
         stops early). ZSobol and the fixed-count `ScreenSampler` order pixels for their full count, so a \
         prefix keeps the per-pixel nets but not the screen-space order; Heitz's ranking keys and the \
         progressive `ScreenSampler`'s first-sample keys keep both.\n\n{}\n\
         6D product: every pixel estimates the product of three random edges, one on each pair (a \
         renderer's film, lens and light), from its own samples: `ScreenSampler`'s decorrelated pairs \
         (`get_2d`) and its joint pairs (`get_joint`, six jointly stratified dimensions) beside 6D \
         Owen-Sobol per pixel, ZSobol's padding and Heitz's tables; {edges} triples.\n\n{}\n\
         ![error images]({})\n\n![spectrum at 1 spp]({})\n\n![spectrum at 4 spp]({})\n",
        table(&rows, &spp),
        table(&prefix_rows, &counts),
        table(&measure_product(size, &spp, edges, seed)?, &spp),
        file(&img_png),
        file(&pngs[0]),
        file(&pngs[1]),
    ))
}
