//! Labelled charts for people (plotters): a title, axes with units, a
//! legend. The speed–accuracy frontier is the first user; its points carry a
//! family (colour), a size (marker area) and a name (label).

use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;

mod points;
pub use points::*;

/// One marker of a scatter chart.
#[derive(Clone, Debug)]
pub struct Mark {
    /// Label drawn beside the marker.
    pub name: String,
    /// Legend group; one colour each.
    pub family: String,
    /// Position, in data units.
    pub x: f64,
    /// Position, in data units.
    pub y: f64,
    /// Marker radius in pixels.
    pub radius: u32,
}

/// A scatter panel: log or linear axes, a Pareto front through the marks
/// that no other mark beats on both axes (`better` says which way is better
/// on each axis: true = smaller).
pub struct Panel<'a> {
    /// Panel title.
    pub title: &'a str,
    /// X axis label, with units.
    pub x_label: &'a str,
    /// Y axis label, with units.
    pub y_label: &'a str,
    /// Log scale on x.
    pub x_log: bool,
    /// Log scale on y.
    pub y_log: bool,
    /// Whether smaller is better on x and on y.
    pub smaller_is_better: [bool; 2],
    /// The marks.
    pub marks: &'a [Mark],
}

/// Indices of the marks on the Pareto front, sorted by x.
pub fn pareto_front(marks: &[Mark], smaller_is_better: [bool; 2]) -> Vec<usize> {
    let key = |m: &Mark| {
        let x = if smaller_is_better[0] { m.x } else { -m.x };
        let y = if smaller_is_better[1] { m.y } else { -m.y };
        (x, y)
    };
    let mut front: Vec<usize> = (0..marks.len())
        .filter(|&i| {
            let (xi, yi) = key(&marks[i]);
            !marks.iter().enumerate().any(|(j, m)| {
                let (xj, yj) = key(m);
                j != i && xj <= xi && yj <= yi && (xj < xi || yj < yi)
            })
        })
        .collect();
    front.sort_by(|&a, &b| marks[a].x.total_cmp(&marks[b].x));
    front
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(120, 120, 120),
    RGBColor(30, 90, 200),
    RGBColor(210, 90, 20),
    RGBColor(20, 150, 70),
    RGBColor(160, 40, 160),
    RGBColor(200, 30, 60),
    RGBColor(0, 160, 180),
    RGBColor(30, 30, 30),
];

/// Registers DejaVu Sans (Debian's fonts-dejavu-core) as plotters'
/// sans-serif, once. Without a font file the chart cannot be labelled, so
/// that is an error naming the package.
pub(crate) fn fonts() -> Result<(), String> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let candidates = [
            "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
            "/usr/share/fonts/TTF/DejaVuSans.ttf",
            "/usr/share/fonts/dejavu/DejaVuSans.ttf",
        ];
        let bytes = candidates
            .iter()
            .find_map(|p| std::fs::read(p).ok())
            .ok_or("no DejaVuSans.ttf found for the chart labels (apt-get install fonts-dejavu-core)".to_string())?;
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
            .map_err(|_| "DejaVuSans.ttf is not a usable font".to_string())
    })
    .clone()
}

/// The legend every chart draws: upper right, on a translucent white box
/// with a black border, in `size`-pixel type.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    size: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", size))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
}

/// A tick label: plain decimals in the readable range, else 1e-5 style.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (0.01..10_000.0).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.0e}")
    }
}

fn axis_range(values: impl Iterator<Item = f64> + Clone, log: bool) -> (f64, f64) {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(f64::NEG_INFINITY, f64::max);
    if log {
        (lo / 2.0, hi * 2.0)
    } else {
        let pad = (hi - lo).max(1e-9) * 0.08;
        (lo - pad, hi + pad)
    }
}

/// Draws `panels` side by side into a PNG at `path`, under `title`, with a
/// legend of families and a `note` line at the bottom.
pub fn scatter_png(path: &Path, title: &str, note: &str, panels: &[Panel<'_>]) -> Result<(), String> {
    fonts()?;
    let (w, h) = (800 * panels.len() as u32, 760);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root.titled(title, ("sans-serif", 30)).map_err(|e| err(&e))?;
    let (main, foot) = root.split_vertically(h - 80);
    foot.draw_text(note, &("sans-serif", 16).into_text_style(&foot), (20, 40)).map_err(|e| err(&e))?;
    let mut families: Vec<String> = Vec::new();
    for p in panels {
        for m in p.marks {
            if !families.contains(&m.family) {
                families.push(m.family.clone());
            }
        }
    }
    let colour = |f: &str| PALETTE[families.iter().position(|g| g == f).unwrap_or(0) % PALETTE.len()];
    for (area, p) in main.split_evenly((1, panels.len())).iter().zip(panels) {
        let xr = axis_range(p.marks.iter().map(|m| m.x), p.x_log);
        let yr = axis_range(p.marks.iter().map(|m| m.y), p.y_log);
        let mut b = ChartBuilder::on(area);
        b.caption(p.title, ("sans-serif", 22)).margin(20).x_label_area_size(55).y_label_area_size(80);
        // Four axis combinations: plotters types a log axis differently.
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart.map_err(|e| err(&e))?;
                chart
                    .configure_mesh()
                    .x_desc(p.x_label)
                    .y_desc(p.y_label)
                    .x_labels(7)
                    .y_labels(10)
                    .x_label_formatter(&|v| tick(*v))
                    .y_label_formatter(&|v| tick(*v))
                    .axis_desc_style(("sans-serif", 18))
                    .label_style(("sans-serif", 14))
                    .draw()
                    .map_err(|e| err(&e))?;
                let front = pareto_front(p.marks, p.smaller_is_better);
                let line: Vec<(f64, f64)> = front.iter().map(|&i| (p.marks[i].x, p.marks[i].y)).collect();
                chart
                    .draw_series(LineSeries::new(line, ShapeStyle::from(&BLACK.mix(0.5)).stroke_width(2)))
                    .map_err(|e| err(&e))?
                    .label("Pareto front")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5).stroke_width(2)));
                for f in &families {
                    let c = colour(f);
                    let ms: Vec<&Mark> = p.marks.iter().filter(|m| &m.family == f).collect();
                    chart
                        .draw_series(ms.iter().map(|m| Circle::new((m.x, m.y), m.radius, c.mix(0.75).filled())))
                        .map_err(|e| err(&e))?
                        .label(f.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 6, c.filled()));
                }
                for &i in &front {
                    let m = &p.marks[i];
                    chart
                        .draw_series(std::iter::once(Circle::new((m.x, m.y), m.radius + 3, BLACK.stroke_width(2))))
                        .map_err(|e| err(&e))?;
                }
                // Labels beside their markers, not on them.
                chart
                    .draw_series(p.marks.iter().map(|m| {
                        EmptyElement::at((m.x, m.y))
                            + Text::new(m.name.clone(), (m.radius as i32 + 3, -7), ("sans-serif", 13).into_font())
                    }))
                    .map_err(|e| err(&e))?;
                legend(&mut chart, 15).map_err(|e| err(&e))?;
            }};
        }
        match (p.x_log, p.y_log) {
            (true, true) => draw!(b.build_cartesian_2d((xr.0..xr.1).log_scale(), (yr.0..yr.1).log_scale())),
            (true, false) => draw!(b.build_cartesian_2d((xr.0..xr.1).log_scale(), yr.0..yr.1)),
            (false, true) => draw!(b.build_cartesian_2d(xr.0..xr.1, (yr.0..yr.1).log_scale())),
            (false, false) => draw!(b.build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)),
        }
    }
    root.present().map_err(|e| err(&e))
}

/// One curve of a line chart.
pub struct Series<'a> {
    /// Legend entry.
    pub name: &'a str,
    /// (x, y) in data units, in drawing order; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Dashed (for targets and references) rather than solid.
    pub dashed: bool,
}

/// Draws `series` as lines on linear axes into a PNG at `path`: a title,
/// labelled axes, a legend and a `note` line at the bottom.
pub fn lines_png(
    path: &Path,
    title: &str,
    [x_label, y_label]: [&str; 2],
    note: &str,
    series: &[Series<'_>],
) -> Result<(), String> {
    fonts()?;
    let (w, h) = (1000u32, 640u32);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(|e| err(&e))?;
    let (main, foot) = root.split_vertically(h - 70);
    foot.draw_text(note, &("sans-serif", 15).into_text_style(&foot), (20, 30)).map_err(|e| err(&e))?;
    let finite = |s: &&Series<'_>| s.points.clone().into_iter().filter(|p| p.0.is_finite() && p.1.is_finite());
    let xr = axis_range(series.iter().flat_map(|s| finite(&s).map(|p| p.0)).collect::<Vec<_>>().into_iter(), false);
    let yr = axis_range(series.iter().flat_map(|s| finite(&s).map(|p| p.1)).collect::<Vec<_>>().into_iter(), false);
    let mut chart = ChartBuilder::on(&main)
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(70)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| err(&e))?;
    for (k, s) in series.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let style = ShapeStyle::from(&c).stroke_width(if s.dashed { 2 } else { 3 });
        let pts: Vec<(f64, f64)> = finite(&s).collect();
        if s.dashed {
            chart.draw_series(DashedLineSeries::new(pts, 8, 6, style)).map_err(|e| err(&e))?
        } else {
            chart.draw_series(LineSeries::new(pts, style)).map_err(|e| err(&e))?
        }
        .label(s.name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], c.stroke_width(3)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mark(x: f64, y: f64) -> Mark {
        Mark { name: format!("{x},{y}"), family: "f".into(), x, y, radius: 4 }
    }

    #[test]
    fn pareto_front_keeps_exactly_the_undominated() {
        let m = [mark(1.0, 5.0), mark(2.0, 2.0), mark(3.0, 3.0), mark(4.0, 1.0), mark(2.0, 2.5)];
        assert_eq!(pareto_front(&m, [true, true]), vec![0, 1, 3]);
        // Larger is better on y: the highest y at each x.
        assert_eq!(pareto_front(&m, [true, false]), vec![0]);
        assert_eq!(pareto_front(&m, [false, false]), vec![0, 2, 3]);
    }
}
