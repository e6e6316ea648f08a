//! The shipped multi-class table at run time: its sampler, points and quality study.

use super::*;

/// The tables of an `art-multiclass` file, owned, for [`bluegrid::art::MultiClass`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MultiClassTables {
    /// 32×4 column-ID table.
    pub column_ids: Vec<u8>,
    /// IDs per axis.
    pub ids: usize,
    /// Largest class count.
    pub classes: u32,
    /// `[pair][slot][x, y]` 16-bit locations.
    pub locations: Vec<u16>,
}

impl MultiClassTables {
    /// Decodes and checks an encoded table ([`encode_multiclass`]).
    pub fn from_bytes(bytes: &[u8]) -> Result<MultiClassTables, String> {
        Self::from_table(crate::table::format::decode(bytes).map_err(|e| e.to_string())?)
    }

    /// `tables/art-multiclass.bin` of the workspace.
    pub fn shipped() -> Result<MultiClassTables, String> {
        Self::from_table(crate::table::shipped_table("art-multiclass")?)
    }

    pub(super) fn from_table(t: crate::table::format::Table) -> Result<MultiClassTables, String> {
        crate::table::checks::check_art_multiclass(&t)?;
        let values = |name: &str| t.array(name).map(|a| a.values_u64()).unwrap_or_default();
        Ok(MultiClassTables {
            column_ids: values("column_ids").into_iter().map(|v| v as u8).collect(),
            ids: t.param("ids").unwrap_or(0) as usize,
            classes: t.param("classes").unwrap_or(0) as u32,
            locations: values("locations").into_iter().map(|v| v as u16).collect(),
        })
    }

    /// The runtime sampler over these tables.
    pub fn sampler(&self) -> Result<bluegrid::art::MultiClass<'_>, String> {
        bluegrid::art::MultiClass::new(&self.column_ids, self.ids, self.classes, &self.locations)
            .map_err(|e| e.to_string())
    }
}

/// The square window of about `n` samples at `k` classes: side
/// round(√(n/k)) tiles, at least 1.
pub fn multiclass_side(n: usize, k: u32) -> u32 {
    ((n as f64 / k.max(1) as f64).sqrt().round() as u32).max(1)
}

/// About `n` samples of `k` classes at the seed's origin ([`origin`]), with
/// their classes, in the unit square.
pub fn multiclass_points(
    mc: &bluegrid::art::MultiClass<'_>,
    n: usize,
    k: u32,
    seed: u64,
) -> Result<Vec<(Point, u32)>, String> {
    let side = multiclass_side(n, k);
    let w = ArtWindow::new(origin(seed), [side, side]).map_err(|e| e.to_string())?;
    let mut v = Vec::with_capacity(side as usize * side as usize * k as usize);
    mc.for_each(&w, k, |p, c| v.push(([p[0] as f64, p[1] as f64], c))).map_err(|e| e.to_string())?;
    Ok(v)
}

/// ν_eff / dmin in the plane of the union and of each class of `pts`.
pub fn multiclass_quality(
    pts: &[(Point, u32)],
    k: u32,
) -> Result<(crate::analysis::eval::Quality, Vec<crate::analysis::eval::Quality>), String> {
    use crate::analysis::eval::Quality;
    let all: Vec<Point> = pts.iter().map(|p| p.0).collect();
    let classes = (0..k)
        .map(|c| Quality::of(&pts.iter().filter(|p| p.1 == c).map(|p| p.0).collect::<Vec<_>>(), false))
        .collect::<Result<_, _>>()?;
    Ok((Quality::of(&all, false)?, classes))
}

/// The report's multi-class section: per K, each class's and the union's
/// ν_eff / dmin in the plane at about 4,096 samples, from the shipped
/// table at the seed's origin, and a figure of K = 3 (each class alone and
/// all together).
pub fn multiclass_markdown(seed: u64, png: Option<&std::path::Path>) -> Result<String, String> {
    use std::fmt::Write as _;
    let table = crate::table::shipped_table("art-multiclass")?;
    let tables = MultiClassTables::shipped()?;
    let mc = tables.sampler()?;
    let p = |k: &str| table.param(k).unwrap_or(0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nMulti-class ART (§5.4.2, `table-gen art-multiclass`): {} bytes, {}×{} ID pairs on the {}×{} torus, {} \
         iterations of a per-class and a global pass, then a spacing repair to {:.2} r_max per class and {:.2} \
         r_max for the union. ν_eff / dmin in the plane, about 4,096 samples:\n",
        mc.table_bytes(),
        p("ids"),
        p("ids"),
        p("period"),
        p("period"),
        p("iterations"),
        p("class_target_e3") as f64 / 1e3,
        p("union_target_e3") as f64 / 1e3,
    );
    let _ = writeln!(s, "| K | tiles | samples | each class | union |\n|---:|---:|---:|---|---:|");
    for k in mc.classes() {
        let pts = multiclass_points(&mc, 4096, k, seed)?;
        let (u, per) = multiclass_quality(&pts, k)?;
        let classes: Vec<String> = per.iter().map(|q| format!("{:.2} / {:.2}", q.nu_eff, q.dmin)).collect();
        let side = multiclass_side(4096, k);
        let _ = writeln!(
            s,
            "| {k} | {side}×{side} | {} | {} | {:.2} / {:.2} |",
            pts.len(),
            classes.join(", "),
            u.nu_eff,
            u.dmin
        );
    }
    if let Some(path) = png {
        use crate::analysis::chart::{points_overlaid_png, PointRow};
        let (k, side) = (3u32, 12u32);
        let w = ArtWindow::new(origin(seed), [side, side]).map_err(|e| e.to_string())?;
        let mut by_class = vec![Vec::new(); k as usize];
        mc.for_each(&w, k, |q, c| by_class[c as usize].push((q[0] as f64 * side as f64, q[1] as f64 * side as f64)))
            .map_err(|e| e.to_string())?;
        let names: Vec<String> = (0..k).map(|c| format!("class {c}")).collect();
        let rows: Vec<PointRow<'_>> = (0..k as usize)
            .map(|c| PointRow {
                name: &names[c],
                sets: (0..=k as usize)
                    .map(|col| if col == c || col == k as usize { by_class[c].clone() } else { Vec::new() })
                    .collect(),
            })
            .collect();
        let mut columns = names.clone();
        columns.push("all three classes".into());
        points_overlaid_png(
            path,
            "Multi-class ART, 3 classes: each class alone and all together (thesis §5.4.2)",
            "12×12 tiles of art-multiclass, one sample of each class per tile; every class alone is blue noise, and so is the union.",
            &columns,
            (side as f64, "tiles"),
            &rows,
        )?;
        let _ = writeln!(s, "\n![Multi-class ART: three classes alone and together](art-multiclass-classes.png)");
    }
    Ok(s)
}
