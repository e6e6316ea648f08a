//! Runtime windows of a made or shipped table, and the table-size trade of
//! thesis Fig. 3.16.

use super::*;

/// Samples of a square window expected to hold about `n` points, at
/// `origin`, mapped to the unit square.
pub fn window_points(aa: &Aa<'_>, n: usize, origin: [i64; 2]) -> Result<Vec<Point>, String> {
    let w = AaWindow::for_count(origin, n as u64, aa.density()).map_err(|e| e.to_string())?;
    let mut out = vec![[0.0f64; 2]; aa.count(&w)];
    let k = aa.fill_unit_f64(&w, &mut out);
    out.truncate(k);
    Ok(out)
}

/// One row of the AA table-size trade (thesis Fig. 3.16).
#[derive(Clone, Debug)]
pub struct TradeRow {
    /// Table name, e.g. `fpo16`.
    pub profile: String,
    /// IDs per axis.
    pub ids: u16,
    /// Bytes of runtime tables.
    pub bytes: usize,
    /// Largest displacement in grid steps.
    pub margin: i64,
    /// The periodic set the table was learnt from, AA(p/q).
    pub p_q: (i64, i64),
    /// dmin and ν_eff of that set (on its torus).
    pub reference: (f64, f64),
    /// Runtime windows of about each requested size (in the plane).
    pub runtime: Vec<(usize, Quality)>,
    /// Quick in-process rate of `fill_unit_f32` over a ≈1M-point window.
    pub points_per_second: f64,
}

/// Measures every AA table in `tables/` named in `profiles`, at runtime
/// windows of about each of `sizes` points.
pub fn trade_study(profiles: &[&str], origin: [i64; 2], sizes: &[usize]) -> Result<Vec<TradeRow>, String> {
    let mut rows = Vec::new();
    for &profile in profiles {
        let table = crate::table::shipped_table(&format!("aa-{profile}"))?;
        let l = Loaded::from_table(&table)?;
        let a = l.pattern()?;
        let p = |k: &str| table.param(k).unwrap_or(0);
        let runtime = sizes
            .iter()
            .map(|&n| Ok((n, Quality::of(&window_points(&a, n, origin)?, false)?)))
            .collect::<Result<_, String>>()?;
        let w = AaWindow::for_count(origin, 1 << 20, a.density()).map_err(|e| e.to_string())?;
        let mut buf = vec![[0.0f32; 2]; a.count(&w)];
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t = std::time::Instant::now();
            std::hint::black_box(a.fill_unit_f32(&w, &mut buf));
            best = best.min(t.elapsed().as_secs_f64());
        }
        rows.push(TradeRow {
            profile: profile.to_string(),
            ids: a.ids_per_axis(),
            bytes: a.table_bytes(),
            margin: a.margin(),
            p_q: (p("p"), p("q")),
            reference: (p("reference_dmin_e4") as f64 / 1e4, p("reference_nu_eff_e4") as f64 / 1e4),
            runtime,
            points_per_second: buf.len() as f64 / best,
        });
    }
    Ok(rows)
}

/// Markdown table of [`trade_study`] rows.
pub fn trade_markdown(rows: &[TradeRow]) -> String {
    use std::fmt::Write as _;
    let k = |n: usize| if n >= 1000 { format!("{}k", n / 1000) } else { n.to_string() };
    let sizes: Vec<usize> = rows.first().map(|r| r.runtime.iter().map(|q| q.0).collect()).unwrap_or_default();
    let mut s = String::from("| table | IDs/axis | bytes | margin | learnt on | ref dmin | ref ν_eff |");
    for &n in &sizes {
        let _ = write!(s, " dmin {0} | ν_eff {0} | anis. {0} (dB) |", k(n));
    }
    s.push_str(" points/s (quick) |\n|---|---:|---:|---:|---|---:|---:|");
    s.push_str(&"---:|---:|---:|".repeat(sizes.len()));
    s.push_str("---:|\n");
    for r in rows {
        let _ = write!(
            s,
            "| aa-{} | {} | {} | {} | AA({}/{}) | {:.3} | {:.3} |",
            r.profile, r.ids, r.bytes, r.margin, r.p_q.0, r.p_q.1, r.reference.0, r.reference.1
        );
        for (_, q) in &r.runtime {
            let _ = write!(s, " {:.3} | {:.3} | {:.2} |", q.dmin, q.nu_eff, q.anisotropy);
        }
        let _ = writeln!(s, " {:.3e} |", r.points_per_second);
    }
    s
}
