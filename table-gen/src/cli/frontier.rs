//! The speed–accuracy frontier: every sampler, profile and table size, and
//! the peers, timed in one run and measured on the same integrands, drawn
//! as `out/frontier.png` with the Pareto front marked.
//!
//! Speed is the runtime's own batched fill into a caller's `[f32; 2]`
//! buffer (bluegrid samplers through the same code the baked tables use),
//! criterion-style: a warm-up, then the median of repeated timed batches,
//! all in this one process. Error is the mean squared error of the disk and
//! the Gaussian integrands at 4,096 points over seeded realisations
//! (random origins for LDBN/AA/ART, Cranley–Patterson shifts for fixed
//! sets), relative to white noise.

use crate::analysis::chart::{scatter_png, Mark, Panel};
use crate::analysis::eval::evaluate;
use crate::analysis::integration::{estimate, Integrand};
use crate::analysis::peers;
use crate::analysis::pointset::Domain;
use crate::samplers;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

/// Points per set.
pub const N: usize = 4096;

/// One point of the frontier.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Registry name (`table-gen points NAME`).
    pub name: &'static str,
    /// Family, for the legend.
    pub family: &'static str,
    /// Table bytes the sampler reads (0 for none).
    pub table_bytes: usize,
    /// Median ns per point of the batched fill.
    pub ns_per_point: f64,
    /// MSE of the disk integrand at N points.
    pub mse_disk: f64,
    /// MSE of the Gaussian integrand at N points.
    pub mse_gauss: f64,
    /// Star discrepancy at N points.
    pub star: f64,
    /// Effective Nyquist frequency at N points.
    pub nu_eff: f64,
}

type Fill = Box<dyn FnMut(&mut [[f32; 2]]) -> usize>;

/// Median ns per point of `fill` over batches, with a warm-up, within
/// `budget` (at least three batches).
fn time(mut fill: Fill, budget: Duration) -> f64 {
    let mut buf = vec![[0.0f32; 2]; N + 64];
    let start = Instant::now();
    let mut points = 0usize;
    while start.elapsed() < Duration::from_millis(20) {
        points += fill(std::hint::black_box(&mut buf));
    }
    // Batches of at least 2 ms.
    let per_call = start.elapsed().as_secs_f64() / (points.max(1) as f64 / N as f64);
    let reps = ((0.002 / per_call.max(1e-9)).ceil() as usize).clamp(1, 10_000);
    let mut samples = Vec::new();
    let t0 = Instant::now();
    while samples.len() < 3 || (samples.len() < 15 && t0.elapsed() < budget) {
        let t = Instant::now();
        let mut k = 0;
        for _ in 0..reps {
            k += fill(std::hint::black_box(&mut buf));
        }
        samples.push(t.elapsed().as_secs_f64() * 1e9 / k.max(1) as f64);
    }
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// MSE of the disk and the Gaussian over `r` realisations, summed in seed
/// order (bit-reproducible).
fn mse(name: &str, r: u64) -> Result<(f64, f64), String> {
    let errs: Vec<(f64, f64)> = (0..r)
        .into_par_iter()
        .map(|seed| {
            let p = samplers::realisation(name, N, seed + 1)?;
            let d = estimate(&p, Integrand::Disk) - Integrand::Disk.reference();
            let g = estimate(&p, Integrand::Gaussian) - Integrand::Gaussian.reference();
            Ok((d * d, g * g))
        })
        .collect::<Result<_, String>>()?;
    let (d, g) = errs.iter().fold((0.0, 0.0), |a, e| (a.0 + e.0, a.1 + e.1));
    Ok((d / r as f64, g / r as f64))
}

/// The samplers on the frontier with their fills.
fn fills() -> Result<Vec<(&'static str, &'static str, usize, Fill)>, String> {
    use bluegrid::ldbn::{LdbnHashed, Window};
    let side = (N as f64).sqrt() as u32;
    let w = Window::square([0, 0], side).map_err(|e| e.to_string())?;
    let mut v: Vec<(&'static str, &'static str, usize, Fill)> = Vec::new();
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
    v.push((
        "white",
        "peers",
        0,
        Box::new(move |b| {
            for p in b[..N].iter_mut() {
                *p = [rng.random::<f32>(), rng.random::<f32>()];
            }
            N
        }),
    ));
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(2);
    v.push((
        "jitter",
        "peers",
        0,
        Box::new(move |b| {
            let k = side as usize;
            for (q, p) in b[..N].iter_mut().enumerate() {
                let (i, j) = ((q % k) as f32, (q / k) as f32);
                *p = [(i + rng.random::<f32>()) / k as f32, (j + rng.random::<f32>()) / k as f32];
            }
            N
        }),
    ));
    v.push((
        "hammersley",
        "peers",
        0,
        Box::new(|b| {
            for (i, p) in b[..N].iter_mut().enumerate() {
                *p = [i as f32 / N as f32, bluegrid::parts::to_f32((i as u32).reverse_bits())];
            }
            N
        }),
    ));
    v.push((
        "halton",
        "peers",
        0,
        Box::new(|b| {
            for (i, p) in b[..N].iter_mut().enumerate() {
                *p = [peers::radical_inverse(i as u64, 2) as f32, peers::radical_inverse(i as u64, 3) as f32];
            }
            N
        }),
    ));
    v.push((
        "sobol",
        "peers",
        0,
        Box::new(|b| {
            for (i, p) in b[..N].iter_mut().enumerate() {
                *p = [sobol_burley::sample(i as u32, 0, 7), sobol_burley::sample(i as u32, 1, 7)];
            }
            N
        }),
    ));
    let copy = |pts: Vec<[f64; 2]>, b: &mut [[f32; 2]]| {
        for (o, p) in b.iter_mut().zip(&pts) {
            *o = [p[0] as f32, p[1] as f32];
        }
        pts.len()
    };
    v.push(("poisson", "peers", 0, Box::new(move |b| copy(peers::poisson(N, 3), b))));
    v.push(("pushpull", "peers", 0, Box::new(move |b| copy(samplers::pushpull(N, 3).unwrap_or_default(), b))));
    let wb = w;
    for (name, l) in crate::samplers::ldbn::shipped_tables() {
        v.push((name, "LDBN", l.table_bytes(), Box::new(move |b| l.fill(&wb, b).unwrap_or(0))));
    }
    let hashed = LdbnHashed::new(16, 7).map_err(|e| e.to_string())?;
    v.push(("ldbn-hashed", "LDBN", 0, Box::new(move |b| hashed.fill(&wb, b).unwrap_or(0))));
    // AA: tables read from tables/ (the same runtime code as the baked ones),
    // windows sized to hold about N points, far from the origin.
    for name in crate::samplers::aa_samplers() {
        let profile = name.strip_prefix("aa-");
        let loaded: &'static crate::samplers::aa::Loaded = match profile {
            Some(p) => Box::leak(Box::new(crate::samplers::aa::Loaded::from_profile(p)?)),
            None => {
                let a = crate::samplers::aa::default_alpha_half();
                let plain = bluegrid::aa::Aa::vanilla(a).map_err(|e| e.to_string())?;
                let bytes = 0;
                let win = bluegrid::aa::AaWindow::for_count([1 << 31, -(1 << 33)], N as u64, plain.density())
                    .map_err(|e| e.to_string())?;
                v.push((name, "AA", bytes, Box::new(move |b| plain.fill_unit_f32(&win, b))));
                continue;
            }
        };
        let aa = loaded.pattern()?;
        let win = bluegrid::aa::AaWindow::for_count([1 << 31, -(1 << 33)], N as u64, aa.density())
            .map_err(|e| e.to_string())?;
        v.push((name, "AA", aa.table_bytes(), Box::new(move |b| aa.fill_unit_f32(&win, b))));
    }
    let art: &'static crate::samplers::art::Loaded =
        Box::leak(Box::new(crate::samplers::art::Loaded::from_profile("lloydfpo")?));
    let tiles = art.tiles()?;
    let aw = bluegrid::art::ArtWindow::new([5, 9], [side, side]).map_err(|e| e.to_string())?;
    v.push(("art", "ART", tiles.table_bytes(), Box::new(move |b| tiles.fill_uniform(&aw, b))));
    v.push((
        "art-progressive",
        "ART",
        tiles.table_bytes(),
        Box::new(move |b| tiles.fill_progressive([5, 9], &mut b[..N])),
    ));
    Ok(v)
}

/// Times and measures every entry. `realisations` per integrand (push-pull,
/// which optimises from scratch each time, gets a quarter).
pub fn measure(realisations: u64, progress: impl Fn(&str)) -> Result<Vec<Entry>, String> {
    let mut out = Vec::new();
    for (name, family, table_bytes, fill) in fills()? {
        progress(name);
        let budget = if name == "pushpull" { Duration::from_millis(1) } else { Duration::from_millis(150) };
        let ns_per_point = time(fill, budget);
        let r = if name == "pushpull" { (realisations / 4).max(2) } else { realisations };
        let (mse_disk, mse_gauss) = mse(name, r)?;
        let pts = samplers::generate(name, N, 0)?;
        let domain = if samplers::is_toroidal(name) { Domain::UNIT_TORUS } else { Domain::UNIT_PLANE };
        // The spectrum to 2√n is enough for ν_eff; D* is exact.
        let e = evaluate(&pts, domain, 2 * (N as f64).sqrt() as usize);
        out.push(Entry {
            name,
            family,
            table_bytes,
            ns_per_point,
            mse_disk,
            mse_gauss,
            star: e.star,
            nu_eff: e.nu_eff,
        });
    }
    Ok(out)
}

/// Marker radius from table bytes: 4 px without a table, growing with log bytes.
fn radius(bytes: usize) -> u32 {
    if bytes == 0 {
        4
    } else {
        (4.0 + 1.3 * (bytes as f64 / 512.0).max(1.0).log2()) as u32
    }
}

fn marks(entries: &[Entry], xy: impl Fn(&Entry) -> (f64, f64)) -> Vec<Mark> {
    entries
        .iter()
        .map(|e| {
            let (x, y) = xy(e);
            Mark { name: e.name.into(), family: e.family.into(), x, y, radius: radius(e.table_bytes) }
        })
        .collect()
}

/// Draws the three panels into `path`: each integrand's MSE against time
/// per point (kept apart: lattice-like sets such as shifted Hammersley are
/// near-exact on the smooth, separable Gaussian but not on the disk, and a
/// mean would hide which), and ν_eff against D*.
pub fn draw(entries: &[Entry], path: &Path) -> Result<(), String> {
    let disk = marks(entries, |e| (e.ns_per_point, e.mse_disk));
    let gauss = marks(entries, |e| (e.ns_per_point, e.mse_gauss));
    let spectrum = marks(entries, |e| (e.star, e.nu_eff));
    scatter_png(
        path,
        "bluegrid: speed against accuracy, 4,096 points",
        "Marker area grows with table bytes (no table: smallest). Ringed marks lie on each panel's Pareto front. \
         Timing: the runtime's batched fill, one process, median of batches; error: mean over seeded realisations.",
        &[
            Panel {
                title: "Disk (discontinuous) integrand",
                x_label: "time per point (ns, log)",
                y_label: "mean squared error (log)",
                x_log: true,
                y_log: true,
                smaller_is_better: [true, true],
                marks: &disk,
            },
            Panel {
                title: "Gaussian (smooth) integrand",
                x_label: "time per point (ns, log)",
                y_label: "mean squared error (log)",
                x_log: true,
                y_log: true,
                smaller_is_better: [true, true],
                marks: &gauss,
            },
            Panel {
                title: "Blue noise against discrepancy",
                x_label: "star discrepancy D* (log)",
                y_label: "effective Nyquist frequency ν_eff (units of √n)",
                x_log: true,
                y_log: false,
                smaller_is_better: [true, false],
                marks: &spectrum,
            },
        ],
    )
}

/// The frontier as a markdown table; the front columns name the panels
/// whose Pareto front holds the sampler.
pub fn markdown(entries: &[Entry]) -> String {
    use crate::analysis::chart::pareto_front;
    let mut s = String::new();
    let Some(white) = entries.iter().find(|e| e.name == "white") else { return s };
    let disk = pareto_front(&marks(entries, |e| (e.ns_per_point, e.mse_disk)), [true, true]);
    let gauss = pareto_front(&marks(entries, |e| (e.ns_per_point, e.mse_gauss)), [true, true]);
    let spec = pareto_front(&marks(entries, |e| (e.star, e.nu_eff)), [true, false]);
    let _ = writeln!(
        s,
        "| sampler | family | table bytes | ns/point | disk MSE (× white) | Gaussian MSE (× white) | D* | ν_eff | on the front of |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---|");
    for (i, e) in entries.iter().enumerate() {
        let on: Vec<&str> = [(&disk, "disk"), (&gauss, "Gaussian"), (&spec, "ν_eff–D*")]
            .iter()
            .filter(|(f, _)| f.contains(&i))
            .map(|(_, n)| *n)
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.2} | {:.2e} ({:.4}) | {:.2e} ({:.2e}) | {:.6} | {:.3} | {} |",
            e.name,
            e.family,
            e.table_bytes,
            e.ns_per_point,
            e.mse_disk,
            e.mse_disk / white.mse_disk,
            e.mse_gauss,
            e.mse_gauss / white.mse_gauss,
            e.star,
            e.nu_eff,
            on.join(", ")
        );
    }
    s
}
