//! The LDBN speed/accuracy trade (compare thesis Fig. 4.5): cached push-pull
//! references per table size, and the t × m table of discrepancy, spectrum,
//! dmin and fill speed.

use super::*;

/// A reference set, read from `cache` when present, else optimised and
/// written there (the optimisation is deterministic from profile, t, seed).
pub fn cached_reference(
    profile: &str,
    t: usize,
    seed: u64,
    cache: Option<&std::path::Path>,
) -> Result<Vec<Point>, String> {
    let file = cache.map(|d| d.join(format!("ldbn-reference-{profile}-t{t}-seed{seed}.txt")));
    if let Some(f) = &file {
        if let Ok(text) = std::fs::read_to_string(f) {
            if let Ok((pts, _)) = crate::analysis::pointset::parse_points(&text, t * t) {
                if pts.len() == t * t {
                    return Ok(pts);
                }
            }
        }
    }
    let pts = reference(profile, t, seed, |_, _| {})?;
    if let Some(f) = &file {
        if let Some(dir) = f.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let _ = std::fs::write(f, crate::analysis::pointset::format_points(&pts));
    }
    Ok(pts)
}

/// One row of the speed/accuracy trade (compare thesis Fig. 4.5).
#[derive(Clone, Debug)]
pub struct TradeRow {
    /// Table size t.
    pub t: usize,
    /// Chunk size m.
    pub m: usize,
    /// Table bytes: t² (m ≤ 16, nibbles) or 2t² (m > 16).
    pub bytes: usize,
    /// D* of the 64×64 window at the origin.
    pub star_4096: f64,
    /// D* of the 128×128 window at the origin.
    pub star_16384: f64,
    /// ν_eff of the 128×128 window.
    pub nu_eff: f64,
    /// dmin of the 128×128 window, in the plane.
    pub dmin: f64,
    /// Points per second of `Ldbn::fill` on a 64×64 window (in-process
    /// timing; the criterion bench is authoritative).
    pub points_per_second: f64,
}

fn fill_rate(l: &Ldbn<'_>) -> f64 {
    let w = Window::square([0, 0], 64).expect("non-empty");
    let mut buf = vec![[0.0f32; 2]; 4096];
    let mut best = f64::INFINITY;
    let start = std::time::Instant::now();
    while start.elapsed().as_secs_f64() < 0.05 {
        let t = std::time::Instant::now();
        for _ in 0..16 {
            let _ = l.fill(std::hint::black_box(&w), &mut buf);
            std::hint::black_box(&buf);
        }
        best = best.min(t.elapsed().as_secs_f64() / 16.0);
    }
    4096.0 / best
}

/// The trade study: for every t in `ts` and m in `ms` (m ≤ t), Algorithm 4.2
/// with the swap search on the push-pull reference, then table bytes, D* at
/// 4,096 and 16,384 points, ν_eff, dmin and fill speed.
pub fn trade_study(
    ts: &[usize],
    ms: &[usize],
    seed: u64,
    cache: Option<&std::path::Path>,
    mut progress: impl FnMut(&str),
) -> Result<Vec<TradeRow>, String> {
    let mut rows = Vec::new();
    for &t in ts {
        progress(&format!("reference t = {t}"));
        let r = cached_reference("pushpull", t, seed, cache)?;
        for &m in ms.iter().filter(|&&m| m <= t) {
            progress(&format!("t = {t}, m = {m}"));
            let mut e = match_reference(&r, t, m);
            optimise_swaps(&mut e, t, m, 4);
            let (nib, wide) = (pack(&e), pack_wide(&e));
            let entries = if m <= 16 { Entries::Nibbles(&nib) } else { Entries::Bytes(&wide) };
            let l = Ldbn::new(entries, t as u32, m as u32).map_err(|e| e.to_string())?;
            rows.push(measure_row(&l));
        }
    }
    Ok(rows)
}

/// One row of the trade for a sampler: D* of the 64×64 and 128×128
/// windows at the origin, ν_eff and dmin of the 128×128 one in the plane,
/// and the quick fill rate.
pub fn measure_row(l: &Ldbn<'_>) -> TradeRow {
    let win = |k: u32| {
        let w = Window::square([0, 0], k).expect("non-empty");
        (0..k * k).map(|q| l.point_f64(&w, q % k, q / k)).collect::<Vec<Point>>()
    };
    let (w64, w128) = (win(64), win(128));
    let e128 = crate::analysis::eval::evaluate(&w128, Domain::UNIT_PLANE, 256);
    TradeRow {
        t: l.table_size() as usize,
        m: l.chunk() as usize,
        bytes: l.table_bytes(),
        star_4096: crate::analysis::discrepancy::star_discrepancy(&w64),
        star_16384: e128.star,
        nu_eff: e128.nu_eff,
        dmin: e128.spatial.map_or(f64::NAN, |s| s.dmin),
        points_per_second: fill_rate(l),
    }
}

/// Every LDBN profile of the registry with its table, in Cargo.toml's order.
pub fn shipped_tables() -> Vec<(&'static str, Ldbn<'static>)> {
    let names = crate::samplers::profiles::names(crate::table::registry::Layout::Ldbn);
    names.into_iter().filter_map(|n| Some((n, crate::samplers::profiles::ldbn(n)?))).collect()
}

/// The trade rows of the shipped tables, measured from the runtime: no
/// reference is re-optimised.
pub fn shipped_rows() -> Vec<(&'static str, TradeRow)> {
    let mut v: Vec<(&'static str, TradeRow)> =
        shipped_tables().into_iter().map(|(n, l)| (n, measure_row(&l))).collect();
    v.push(("P_vdC (m = 1, no table)", measure_row(&bluegrid::ldbn::PVDC)));
    v
}

/// The thesis authors' LDBN table (BNOT reference, t = 128, m = 16) as
/// measured with this evaluator on the 64×64 window at the origin:
/// D*, ν_eff, dmin in the plane.
pub const AUTHORS_4096: (f64, f64, f64) = (0.00142, 0.847, 0.50);

/// Every shipped LDBN profile at 1,024, 2,500, 4,096 and 16,384 points
/// (windows at the origin) and at 4,096 from a random origin, beside the
/// authors' figures, as markdown.
pub fn profiles_markdown() -> String {
    use std::fmt::Write as _;
    let win = |l: &Ldbn<'_>, origin: [u32; 2], k: u32| {
        let w = Window::square(origin, k).expect("non-empty");
        (0..k * k).map(|q| l.point_f64(&w, q % k, q / k)).collect::<Vec<Point>>()
    };
    let star = crate::analysis::discrepancy::star_discrepancy;
    let mut s = String::from(
        "| table | t | m | bytes | D* 1,024 | D* 2,500 | D* 4,096 | D* 16,384 | D* 4,096, random origin | ν_eff 4,096 | dmin 4,096 (plane) | step band power |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let (ad, an, am) = AUTHORS_4096;
    let _ =
        writeln!(s, "| thesis authors (BNOT reference) | 128 | 16 | 16384 | | | {ad:.5} | | | {an:.3} | {am:.2} | |");
    let random = Window::random(5, [64, 64]).expect("non-empty").origin();
    let default = crate::samplers::profiles::default_ldbn();
    for (name, l) in shipped_tables() {
        let name = if Some(name) == default { format!("{name} (default)") } else { name.to_string() };
        let w64 = win(&l, [0, 0], 64);
        let e = crate::analysis::eval::evaluate(&w64, Domain::UNIT_PLANE, 384);
        let _ = writeln!(
            s,
            "| {name} | {} | {} | {} | {:.5} | {:.5} | {:.5} | {:.5} | {:.5} | {:.3} | {:.2} | {:.3} |",
            l.table_size(),
            l.chunk(),
            l.table_bytes(),
            star(&win(&l, [0, 0], 32)),
            star(&win(&l, [0, 0], 50)),
            e.star,
            star(&win(&l, [0, 0], 128)),
            star(&win(&l, random, 64)),
            e.nu_eff,
            e.spatial.map_or(f64::NAN, |s| s.dmin),
            step_band_power(&l)
        );
    }
    s.push_str(
        "\nStep band power: the mean periodogram of one table period (t × t points on the torus) over \
         0 < |k| < 0.85·√n, the band the Step target empties; 0 is the target, 1 white noise.\n",
    );
    s
}

/// Mean periodogram power of one table period over the Step profile's
/// band ([`STEP_BAND`]): 0 on target, 1 for white noise.
pub fn step_band_power(l: &Ldbn<'_>) -> f64 {
    let t = l.table_size();
    let w = Window::square([0, 0], t).expect("non-empty");
    let period: Vec<Point> = (0..t * t).map(|q| l.point_f64(&w, q % t, q / t)).collect();
    crate::optimise::spectral::band_power(&period, STEP_BAND.cutoff)
}

/// Markdown for the trade study.
pub fn trade_markdown(rows: &[TradeRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "| t | m | table bytes | D* (4,096) | D* (16,384) | ν_eff | dmin | fill points/s |");
    let _ = writeln!(s, "|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.6} | {:.6} | {:.3} | {:.3} | {:.3e} |",
            r.t, r.m, r.bytes, r.star_4096, r.star_16384, r.nu_eff, r.dmin, r.points_per_second
        );
    }
    s
}

/// The radial power spectrum of one table period of the Step profile
/// beside its target (0 below the cut-off, 1 above) and two other
/// profiles, as a labelled chart at `path`. Returns the Step profile's
/// RMS distance to the target over 0 < |k| ≤ 2·√n.
pub fn step_spectrum_png(path: &std::path::Path) -> Result<f64, String> {
    use crate::analysis::chart::{lines_png, Series};
    use crate::analysis::spectrum::spectrum;
    use bluegrid::ldbn::{BALANCED, PUSHPULL, STEP};
    let period = |l: &Ldbn<'_>| {
        let t = l.table_size();
        let w = Window::square([0, 0], t).expect("non-empty");
        (0..t * t).map(|q| l.point_f64(&w, q % t, q / t)).collect::<Vec<Point>>()
    };
    let cut = STEP_BAND.cutoff;
    let mut series = Vec::new();
    let mut distance = 0.0;
    for (name, l) in [("ldbn-step", STEP), ("ldbn-balanced (default)", BALANCED), ("ldbn-pushpull", PUSHPULL)] {
        let pts = period(&l);
        let root = (pts.len() as f64).sqrt();
        let s = spectrum(&pts, (2.0 * root) as usize);
        let curve: Vec<(f64, f64)> = s.radial.iter().enumerate().skip(1).map(|(b, &p)| (b as f64 / root, p)).collect();
        if name == "ldbn-step" {
            let target = |r: f64| if r < cut { 0.0 } else { 1.0 };
            let sq: f64 = curve.iter().map(|&(r, p)| (p - target(r)).powi(2)).sum();
            distance = (sq / curve.len() as f64).sqrt();
        }
        series.push(Series { name, points: curve, dashed: false });
    }
    series.push(Series {
        name: "Step target (Heck et al. 2013)",
        points: vec![(0.0, 0.0), (cut, 0.0), (cut, 1.0), (2.0, 1.0)],
        dashed: true,
    });
    lines_png(
        path,
        "LDBN radial power spectrum: the Step profile against its target",
        [
            "frequency |k| / √n (one table period, n = 16,384 points on the torus)",
            "radial mean power P(k) (white noise = 1)",
        ],
        &format!("Step profile RMS distance to the target over 0 < |k| ≤ 2√n: {distance:.3}. Rings of integer |k|."),
        &series,
    )?;
    Ok(distance)
}
