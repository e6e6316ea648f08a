//! Point-set pictures: one panel per set, in a grid or overlaid.

use super::*;

/// One row of [`points_grid_png`]: a legend name and one point set per
/// column, in data units over `[0, extent)²`.
pub struct PointRow<'a> {
    /// Legend entry (one colour per row).
    pub name: &'a str,
    /// Per column, its points.
    pub sets: Vec<Vec<(f64, f64)>>,
}

/// Point sets in a grid of small charts (rows × columns), each with axes
/// labelled `axis` over [0, extent)², column captions, one colour and
/// legend entry per row, a title and a note.
pub fn points_grid_png(
    path: &Path,
    title: &str,
    note: &str,
    columns: &[String],
    extent: (f64, &str),
    rows: &[PointRow<'_>],
) -> Result<(), String> {
    points_png(path, title, note, columns, extent, rows, false)
}

/// As [`points_grid_png`], but one chart per column in which every row's
/// set of that column is drawn over the others (in its colour, with its
/// legend entry): a few classes of samples, alone and together.
pub fn points_overlaid_png(
    path: &Path,
    title: &str,
    note: &str,
    columns: &[String],
    extent: (f64, &str),
    rows: &[PointRow<'_>],
) -> Result<(), String> {
    points_png(path, title, note, columns, extent, rows, true)
}

pub(super) fn points_png(
    path: &Path,
    title: &str,
    note: &str,
    columns: &[String],
    (extent, axis): (f64, &str),
    rows: &[PointRow<'_>],
    overlaid: bool,
) -> Result<(), String> {
    fonts()?;
    let cell = 300u32;
    let grid_rows = if overlaid { 1 } else { rows.len() };
    let (w, h) = (cell * columns.len() as u32, cell * grid_rows as u32 + 110);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root.titled(title, ("sans-serif", 28)).map_err(|e| err(&e))?;
    let (main, foot) = root.split_vertically(h - 110);
    foot.draw_text(note, &("sans-serif", 16).into_text_style(&foot), (20, 30)).map_err(|e| err(&e))?;
    let areas = main.split_evenly((grid_rows, columns.len()));
    for panel_row in 0..grid_rows {
        // The rows this panel row draws: all of them overlaid, else its own.
        let drawn: Vec<usize> = if overlaid { (0..rows.len()).collect() } else { vec![panel_row] };
        for (ci, caption) in columns.iter().enumerate() {
            let Some(area) = areas.get(panel_row * columns.len() + ci) else { continue };
            let caption = if overlaid { caption.clone() } else { format!("{caption}, {}", rows[panel_row].name) };
            let mut b = ChartBuilder::on(area);
            b.caption(caption, ("sans-serif", 15)).margin(8).x_label_area_size(30).y_label_area_size(34);
            let mut chart = b.build_cartesian_2d(0.0..extent, 0.0..extent).map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(axis)
                .y_desc(axis)
                .x_labels(3)
                .y_labels(3)
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .axis_desc_style(("sans-serif", 12))
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(|e| err(&e))?;
            for &ri in &drawn {
                let (row, colour) = (&rows[ri], PALETTE[ri % PALETTE.len()]);
                let pts = row.sets.get(ci).cloned().unwrap_or_default();
                chart
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, 2, colour.filled())))
                    .map_err(|e| err(&e))?
                    .label(row.name)
                    .legend(move |(x, y)| Circle::new((x + 8, y), 4, colour.filled()));
            }
            if ci == 0 {
                super::legend(&mut chart, 12).map_err(|e| err(&e))?;
            }
        }
    }
    root.present().map_err(|e| err(&e))
}
