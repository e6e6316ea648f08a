//! Points from the runtime tile set for `table-gen points` and the report:
//! uniform, progressive and adaptive samples, the test densities, and the
//! ART study.

use super::*;

/// The window origin of a seed: the origin for seed 0, else a tile drawn
/// from the seed.
pub fn origin(seed: u64) -> [u32; 2] {
    if seed == 0 {
        return [0, 0];
    }
    let z = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    [(z >> 32) as u32, z as u32]
}

/// `n` uniform samples: the first n tiles, row by row, of a window ⌈√n⌉
/// tiles wide and just tall enough (exactly square when n is).
pub fn uniform_points(a: &Art<'_>, n: usize, seed: u64) -> Result<Vec<Point>, String> {
    let w = uniform_window(n, seed)?;
    let mut out = vec![[0.0f32; 2]; n];
    a.fill_uniform(&w, &mut out);
    Ok(out.iter().map(|p| [p[0] as f64, p[1] as f64]).collect())
}

/// The window of [`uniform_points`]: ⌈√n⌉ tiles wide, as many rows as n
/// needs, at the seed's origin.
pub fn uniform_window(n: usize, seed: u64) -> Result<ArtWindow, String> {
    let k = ((n as f64).sqrt().ceil() as u32).max(1);
    let rows = (n.div_ceil(k as usize) as u32).max(1);
    ArtWindow::new(origin(seed), [k, rows]).map_err(|e| e.to_string())
}

/// The first `n` progressive samples of the top tile the seed picks.
pub fn progressive_points(a: &Art<'_>, n: usize, seed: u64) -> Vec<Point> {
    let t = origin(seed);
    (0..n as u32).map(|i| a.progressive(t, i)).map(|p| [p[0] as f64, p[1] as f64]).collect()
}

/// Densities of `table-gen points art-adaptive`, scaled to integrate to n.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DensityKind {
    /// ρ ∝ x.
    Ramp,
    /// A Gaussian blob, σ = 0.15, at the centre.
    Gauss,
}

impl DensityKind {
    /// Parses `ramp` or `gauss`.
    pub fn parse(s: &str) -> Result<DensityKind, String> {
        match s {
            "ramp" => Ok(DensityKind::Ramp),
            "gauss" => Ok(DensityKind::Gauss),
            _ => Err(format!("unknown density {s:?}; expected ramp or gauss")),
        }
    }

    /// The unscaled shape.
    pub fn shape(self, p: [f64; 2]) -> f64 {
        match self {
            DensityKind::Ramp => p[0],
            DensityKind::Gauss => (-((p[0] - 0.5).powi(2) + (p[1] - 0.5).powi(2)) / (2.0 * 0.15 * 0.15)).exp(),
        }
    }

    /// ∫ shape over [0, 1)², by a 512² midpoint rule.
    pub fn integral(self) -> f64 {
        integral(|p| self.shape(p), [0.0, 0.0], [1.0, 1.0], 512)
    }
}

/// ∫ f over the rectangle [lo, hi) by the midpoint rule on an m×m grid.
pub fn integral(f: impl Fn([f64; 2]) -> f64, lo: [f64; 2], hi: [f64; 2], m: usize) -> f64 {
    let (dx, dy) = ((hi[0] - lo[0]) / m as f64, (hi[1] - lo[1]) / m as f64);
    let mut s = 0.0;
    for j in 0..m {
        for i in 0..m {
            s += f([lo[0] + (i as f64 + 0.5) * dx, lo[1] + (j as f64 + 0.5) * dy]);
        }
    }
    s * dx * dy
}

/// Adaptive samples over an 8×8-tile window, density scaled so its
/// integral is `n` (the count is then n on average).
pub fn adaptive_points(a: &Art<'_>, n: usize, seed: u64, kind: DensityKind) -> Result<Vec<Point>, String> {
    let w = ArtWindow::new(origin(seed), [8, 8]).map_err(|e| e.to_string())?;
    let scale = n as f64 / kind.integral();
    // Both shapes peak at 1 on [0, 1)².
    let d = FnDensity::new(move |p| scale * kind.shape(p), scale).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    a.adaptive(&w, &d, |p| out.push(p)).map_err(|e| e.to_string())?;
    Ok(out)
}

/// The first `k` samples of every tile of a `side`×`side` window: a
/// constant density of k per tile, in the window's [0, 1)².
pub fn per_tile_points(a: &Art<'_>, k: u32, side: u32, seed: u64) -> Vec<Point> {
    let o = origin(seed);
    let mut pts = Vec::with_capacity((side * side * k) as usize);
    for ty in 0..side {
        for tx in 0..side {
            for i in 0..k {
                let p = a.progressive([o[0].wrapping_add(tx), o[1].wrapping_add(ty)], i);
                pts.push([(tx as f64 + p[0] as f64) / side as f64, (ty as f64 + p[1] as f64) / side as f64]);
            }
        }
    }
    pts
}

/// Prefix counts of the ranking study (issue 14), and the thesis authors'
/// ν_eff where the issue quotes it.
const PREFIXES: [(usize, Option<f64>); 7] = [
    (256, None),
    (1000, Some(0.46)),
    (2000, Some(0.49)),
    (3000, None),
    (4096, Some(0.86)),
    (10000, Some(0.26)),
    (16384, None),
];

/// Tiles a prefix quality is averaged over.
const STUDY_TILES: u64 = 3;

/// The ranking study: ν_eff and dmin (plane) of progressive prefixes of a
/// tile (mean over three tiles) and of every constant density of
/// 1…15 samples per tile (a 24×24-tile window), for the shipped ranking
/// and for the void-and-cluster ranking it starts from.
pub fn ranking_markdown(l: &Loaded, seed: u64, png: Option<&std::path::Path>) -> Result<String, String> {
    use std::fmt::Write as _;
    let shipped = l.tiles()?;
    let env = Environment::new(21, l.torus_ids.len() as u32)?;
    let points: Vec<[u32; 2]> = l.points.chunks(2).map(|c| [c[0], c[1]]).collect();
    let vc_order: Vec<u64> = rank_on_torus(&env, &points, l.torus_ids.len()).iter().map(pack_order).collect();
    let vc_loaded = Loaded { visit: vc_order.clone(), order: vc_order, ..l.clone() };
    let vc = vc_loaded.tiles()?;
    // The child order as visit order: the shipped ranking as the thesis
    // samples it between octaves.
    let by_rank = Loaded { visit: l.order.clone(), ..l.clone() };
    let ranked = by_rank.tiles()?;
    let mean = |f: &dyn Fn(u64) -> Vec<Point>| -> Result<(f64, f64), String> {
        let (mut nu, mut dm) = (0.0, 0.0);
        for t in 0..STUDY_TILES {
            let q = crate::analysis::eval::Quality::of(&f(seed + t), false)?;
            nu += q.nu_eff / STUDY_TILES as f64;
            dm += q.dmin / STUDY_TILES as f64;
        }
        Ok((nu, dm))
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nRanking (issue 14): the void-and-cluster order of §5.6 refined by a swap search on the torus \
         against a Gaussian energy summed over every prefix density (`rank_refined`), and between octaves \
         visit orders of each pair's children, one per step j → j + 1 samples per cell, optimised on the \
         two-level torus for where the extra samples land (`visit_orders`). Full octaves, constant densities and uniform sampling depend on \
         neither. ν_eff / dmin in the plane, mean of {STUDY_TILES} tiles:\n"
    );
    let _ = writeln!(
        s,
        "| progressive prefix | shipped (visit orders) | refined ranking alone | void-and-cluster | thesis authors' ν_eff |\n|---:|---:|---:|---:|---:|"
    );
    let mut curves: [Vec<(f64, f64)>; 4] = Default::default();
    for (n, authors) in PREFIXES {
        let [a, b, c] = [&shipped, &ranked, &vc].map(|art| mean(&|t| progressive_points(art, n, t)));
        let (a, b, c) = (a?, b?, c?);
        let au = authors.map_or("".to_string(), |v| format!("{v:.2}"));
        let _ =
            writeln!(s, "| {n} | {:.2} / {:.2} | {:.2} / {:.2} | {:.2} / {:.2} | {au} |", a.0, a.1, b.0, b.1, c.0, c.1);
        let x = (n as f64).log2();
        curves[0].push((x, a.0));
        curves[1].push((x, b.0));
        curves[2].push((x, c.0));
        if let Some(v) = authors {
            curves[3].push((x, v));
        }
    }
    if let Some(path) = png {
        use crate::analysis::chart::{lines_png, Series};
        let [visit, refined, vc, authors] = curves;
        lines_png(
            path,
            "ART progressive prefixes: blue noise between octaves",
            ["log₂ of the samples taken from one tile (8 = 256, 12 = 4,096: full octaves)", "ν_eff (effective Nyquist frequency; blue noise ≈ 0.85, white noise ≈ 0)"],
            &format!("art-lloydfpo, in the plane, mean of {STUDY_TILES} tiles. The authors' values are their own table as issue 14 measured it."),
            &[
                Series { name: "refined ranking + visit orders (shipped)", points: visit, dashed: false },
                Series { name: "refined ranking alone", points: refined, dashed: false },
                Series { name: "void-and-cluster (before)", points: vc, dashed: false },
                Series { name: "thesis authors' table", points: authors, dashed: true },
            ],
        )?;
        let _ = writeln!(s, "\n![ART progressive prefixes](art-ranking.png)");
    }
    let _ =
        writeln!(s, "\n| samples per tile (24×24 tiles) | shipped (refined) | void-and-cluster |\n|---:|---:|---:|");
    for k in 1..=15u32 {
        let q = |a: &Art<'_>| crate::analysis::eval::Quality::of(&per_tile_points(a, k, 24, seed), false);
        let (a, b) = (q(&shipped)?, q(&vc)?);
        let _ = writeln!(s, "| {k} | {:.2} / {:.2} | {:.2} / {:.2} |", a.nu_eff, a.dmin, b.nu_eff, b.dmin);
    }
    Ok(s)
}

/// The ART section of the report: uniform and progressive quality in the
/// plane, and how adaptive counts follow the density's integral.
pub fn study_markdown(seed: u64, full: bool, png: Option<&std::path::Path>) -> Result<String, String> {
    use std::fmt::Write as _;
    let l = Loaded::from_profile("lloydfpo")?;
    let a = l.tiles()?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table `art-lloydfpo` ({} bytes): the optimised 96×96 torus has dmin {:.3}, ν_eff {:.3}. \
         Windows in the plane, seed {seed}.\n",
        a.table_bytes(),
        l.reference.0,
        l.reference.1
    );
    let _ = writeln!(s, "| set | points | dmin | ν_eff | anisotropy (dB) |\n|---|---:|---:|---:|---:|");
    let mut row = |name: &str, pts: &[Point]| -> Result<(), String> {
        let q = crate::analysis::eval::Quality::of(pts, false)?;
        let _ = writeln!(s, "| {name} | {} | {:.3} | {:.3} | {:.2} |", pts.len(), q.dmin, q.nu_eff, q.anisotropy);
        Ok(())
    };
    row("uniform, 64×64 tiles", &uniform_points(&a, 4096, seed)?)?;
    if full {
        row("progressive, full octave", &progressive_points(&a, 65536, seed))?;
    }
    s.push_str(&ranking_markdown(&l, seed, png)?);
    let _ = writeln!(
        s,
        "\n| density | expected | drawn | worst 8×8 cell vs its integral (cells ≥ 1,000 expected) |\n|---|---:|---:|---:|"
    );
    for kind in [DensityKind::Ramp, DensityKind::Gauss] {
        let n = 200_000;
        let pts = adaptive_points(&a, n, seed, kind)?;
        let mut cells = [[0.0f64; 8]; 8];
        for p in &pts {
            cells[((p[1] * 8.0) as usize).min(7)][((p[0] * 8.0) as usize).min(7)] += 1.0;
        }
        let scale = n as f64 / kind.integral();
        let mut worst = 0.0f64;
        for (j, row) in cells.iter().enumerate() {
            for (i, &got) in row.iter().enumerate() {
                let (x, y) = (i as f64 / 8.0, j as f64 / 8.0);
                let want = scale * integral(|p| kind.shape(p), [x, y], [x + 0.125, y + 0.125], 32);
                // Sparse cells (the Gaussian's corners) measure counting
                // noise, not the dither: judge cells with ≥ 1,000 samples.
                if want >= 1000.0 {
                    worst = worst.max((got / want - 1.0).abs());
                }
            }
        }
        let _ = writeln!(s, "| {kind:?} | {n} | {} | {:.2}% |", pts.len(), 100.0 * worst);
    }
    Ok(s)
}
