//! The four-panel summary of one point set, drawn with plotters as the
//! frontier is: the points, the periodogram, the radial power and the
//! anisotropy, under a title naming the set and its count, with axes in
//! the units of the thesis (frequency in units of √n, power relative to
//! white noise, anisotropy in dB) and the reference levels labelled.

use crate::analysis::pointset::Point;
use crate::analysis::spectrum::Spectrum;
use plotters::prelude::*;
use std::path::Path;

/// Width and height of a summary picture, in pixels.
pub const SIZE: (u32, u32) = (1400, 1060);

const BLUE: RGBColor = RGBColor(30, 90, 200);
const RED: RGBColor = RGBColor(200, 30, 60);

/// Writes the summary of `pts` (in `[0, extent[0]) × [0, extent[1])`) and
/// its spectrum `s` to `path` as a PNG titled `title`.
pub fn summary(path: &Path, title: &str, pts: &[Point], extent: [f64; 2], s: &Spectrum) -> Result<(), String> {
    super::chart::fonts()?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let heading = format!("{title}: {} points (ν_eff {:.3})", pts.len(), s.effective_nyquist());
    let root = root.titled(&heading, ("sans-serif", 30)).map_err(|e| err(&e))?;
    let areas = root.split_evenly((2, 2));
    // Frequencies in units of the spectrum's own √n (never 0).
    let sqrt_n = (s.n.max(1) as f64).sqrt();
    points_panel(&square(&areas[0]), pts, extent).map_err(|e| err(&e))?;
    periodogram_panel(&square(&areas[1]), s, sqrt_n).map_err(|e| err(&e))?;
    let radial = curve(&s.radial, sqrt_n);
    let nu_eff = s.effective_nyquist();
    curve_panel(
        &areas[2],
        "Radial power",
        "P(ν), white noise = 1",
        &radial,
        (0.0, 3.0),
        (1.0, "P = 1 (white noise)"),
        Some(nu_eff),
    )
    .map_err(|e| err(&e))?;
    let aniso = curve(&s.anisotropy, sqrt_n);
    curve_panel(
        &areas[3],
        "Anisotropy",
        "anisotropy (dB)",
        &aniso,
        (-10.0, 20.0),
        (0.0, "0 dB (isotropic noise)"),
        None,
    )
    .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// (ν, value) of a per-ring series, ν = ring / √n, without the rings that
/// have no value.
fn curve(ys: &[f64], sqrt_n: f64) -> Vec<(f64, f64)> {
    ys.iter().enumerate().filter(|(_, v)| v.is_finite()).map(|(i, &v)| (i as f64 / sqrt_n, v)).collect()
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// The centred square of `area` whose plotting region is square (the
/// caption and the x labels take 20 more pixels than the y labels).
fn square<'a>(area: &Area<'a>) -> Area<'a> {
    let (w, h) = area.dim_in_pixel();
    let side = w.min(h + 20).saturating_sub(20);
    area.clone().shrink(((w - side - 20) / 2, 0), (side + 20, side))
}
type DrawResult<'a> = Result<(), DrawingAreaErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>>;

fn points_panel<'a>(area: &Area<'a>, pts: &[Point], extent: [f64; 2]) -> DrawResult<'a> {
    let mut chart = ChartBuilder::on(area)
        .caption("Points", ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..extent[0], 0.0..extent[1])?;
    chart.configure_mesh().disable_mesh().x_desc("x").y_desc("y").label_style(("sans-serif", 14)).draw()?;
    let r = (420.0 / (pts.len().max(1) as f64).sqrt() / 5.0).clamp(1.0, 3.0) as u32;
    chart.draw_series(pts.iter().map(|p| Circle::new((p[0], p[1]), r, BLACK.filled())))?;
    Ok(())
}

fn periodogram_panel<'a>(area: &Area<'a>, s: &Spectrum, sqrt_n: f64) -> DrawResult<'a> {
    // 2.5√n either side of DC, as in the thesis' figures.
    let f = ((2.5 * sqrt_n).ceil() as usize).min(s.fmax) as i64;
    let reach = f as f64 / sqrt_n;
    let mut chart = ChartBuilder::on(area)
        .caption("Periodogram, log₁₀ P from −2 (black) to 1 (white)", ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(-reach..reach, -reach..reach)?;
    chart.configure_mesh().disable_mesh().x_desc("kₓ / √n").y_desc("kᵧ / √n").label_style(("sans-serif", 14)).draw()?;
    let cell = 1.0 / sqrt_n;
    chart.draw_series((-f..=f).flat_map(|ky| (-f..=f).map(move |kx| (kx, ky))).map(|(kx, ky)| {
        let g = match s.power(kx, ky) {
            Some(p) if kx != 0 || ky != 0 => (((p.max(1e-2).log10() + 2.0) / 3.0).clamp(0.0, 1.0) * 255.0) as u8,
            _ => 0,
        };
        let (x, y) = (kx as f64 * cell, ky as f64 * cell);
        Rectangle::new([(x - cell / 2.0, y - cell / 2.0), (x + cell / 2.0, y + cell / 2.0)], RGBColor(g, g, g).filled())
    }))?;
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn curve_panel<'a>(
    area: &Area<'a>,
    caption: &str,
    y_desc: &str,
    line: &[(f64, f64)],
    (lo, hi): (f64, f64),
    (level, level_name): (f64, &str),
    nu_eff: Option<f64>,
) -> DrawResult<'a> {
    let numax = line.last().map_or(1.0, |p| p.0).max(1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..numax, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("ν = |k| / √n (ν = 1 is the mean spacing's frequency)")
        .y_desc(y_desc)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .draw()?;
    let grey = BLACK.mix(0.45);
    chart
        .draw_series(DashedLineSeries::new(vec![(0.0, level), (numax, level)], 6, 4, grey.stroke_width(2)))?
        .label(level_name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey.stroke_width(2)));
    let mut nu = 1.0;
    while nu < numax {
        chart.draw_series(LineSeries::new(vec![(nu, lo), (nu, hi)], BLACK.mix(0.15)))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("ν = {nu:.0}"),
            (nu + 0.03, lo + 0.04 * (hi - lo)),
            ("sans-serif", 14).into_font(),
        )))?;
        nu += 1.0;
    }
    if let Some(v) = nu_eff.filter(|v| v.is_finite() && *v < numax) {
        chart
            .draw_series(LineSeries::new(vec![(v, lo), (v, hi)], RED.stroke_width(2)))?
            .label(format!("ν_eff = {v:.3} (effective Nyquist frequency)"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
    }
    chart
        .draw_series(LineSeries::new(line.iter().map(|&(x, y)| (x, y.clamp(lo, hi))), BLUE.stroke_width(2)))?
        .label(caption.to_lowercase())
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    super::chart::legend(&mut chart, 15)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Decodes an RGB PNG: (width, height, pixels).
    fn read(path: &Path) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        (info.width, info.height, buf[..info.buffer_size()].to_vec())
    }

    /// Dark pixels in the rectangle [x0, x1) × [y0, y1).
    fn ink(img: &(u32, u32, Vec<u8>), [x0, y0, x1, y1]: [u32; 4]) -> usize {
        let (w, _, px) = img;
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| px[((y * w + x) * 3) as usize] < 100)
            .count()
    }

    #[test]
    fn the_summary_has_a_title_and_four_drawn_panels() {
        let pts = crate::analysis::peers::generate("jitter", 1024, 3).unwrap();
        let s = crate::analysis::spectrum::spectrum(&pts, 200);
        let dir = std::env::temp_dir().join(format!("bluegrid-plot-{}", std::process::id()));
        let path = dir.join("summary.png");
        summary(&path, "jitter", &pts, [1.0, 1.0], &s).unwrap();
        let img = read(&path);
        assert_eq!((img.0, img.1), SIZE);
        let (w, h) = SIZE;
        assert!(ink(&img, [w / 4, 0, 3 * w / 4, 40]) > 200, "the title is drawn");
        // The points panel's plotting region (inside its axes).
        let points = ink(&img, [w / 8, 90, 3 * w / 8, h / 2 - 80]);
        assert!(points > 2000, "points drawn: {points} dark pixels");
        for q in [
            [w / 2 + 80, 90, w - 80, h / 2 - 80],
            [80, h / 2 + 80, w / 2 - 40, h - 80],
            [w / 2 + 80, h / 2 + 80, w - 40, h - 80],
        ] {
            assert!(ink(&img, q) > 200, "panel {q:?} is drawn");
        }
        // Negative control: with no points the points panel stays empty.
        summary(&path, "none", &[], [1.0, 1.0], &s).unwrap();
        assert!(ink(&read(&path), [w / 8, 90, 3 * w / 8, h / 2 - 80]) < points / 10);
        let _ = std::fs::remove_dir_all(dir);
    }
}
