//! Post-optimised locations as points: windows, the file, and the study.

use super::*;

/// k samples in every tile of a `side`×`side` window of the plane tiling
/// (tile pairs from `art`), from `loc` (`pairs · SLOTS` in-tile positions),
/// in the window's [0, 1)².
pub fn window_points(art: &Art<'_>, loc: &[[f64; 2]], k: usize, side: u32, origin: [u32; 2]) -> Vec<Point> {
    let mut pts = Vec::with_capacity(side as usize * side as usize * k);
    for ty in 0..side {
        for tx in 0..side {
            let p = art.pair(origin[0].wrapping_add(tx), origin[1].wrapping_add(ty));
            for r in 0..k {
                let u = loc[p * SLOTS + slot(k, r)];
                pts.push([(tx as f64 + u[0]) / side as f64, (ty as f64 + u[1]) / side as f64]);
            }
        }
    }
    pts
}

/// Encodes post-optimised locations as `tables/art-postopt.bin`: 16-bit
/// in-tile coordinates, `[pairs][SLOTS][x, y]`, with the checksum of the
/// `art-lloydfpo` table they were made from (build.rs refuses a pair that
/// does not match).
pub fn encode_postopt(
    post: &Locations,
    base: &Loaded,
    iterations: usize,
    seed: u64,
    coherence: Coherence,
    spacing: f64,
) -> Result<Vec<u8>, String> {
    use crate::table::format::{self, Array, Param, SamplerKind};
    let pairs = (base.kids.len() / SUB).pow(2);
    if post.loc.len() != pairs * SLOTS {
        return Err(format!("{} locations for {pairs} pairs", post.loc.len()));
    }
    let params = vec![
        Param { name: "ids".into(), value: (base.kids.len() / SUB) as i64 },
        Param { name: "counts".into(), value: COUNTS as i64 },
        Param { name: "base_checksum".into(), value: base.checksum as i64 },
        Param { name: "iterations".into(), value: iterations as i64 },
        Param { name: "seed".into(), value: seed as i64 },
        Param { name: "sigma_e3".into(), value: (coherence.sigma * 1e3).round() as i64 },
        Param { name: "blend_e3".into(), value: (coherence.blend * 1e3).round() as i64 },
        Param { name: "spacing_e3".into(), value: (spacing * 1e3).round() as i64 },
    ];
    let arrays = vec![Array::from_u16("locations", vec![pairs as u32, SLOTS as u32, 2], &post.fixed())];
    format::encode(SamplerKind::Art, "postopt", params, arrays).map_err(|e| e.to_string())
}

/// The locations of `tables/art-postopt.bin`, checked against the tile set
/// `base` they were made from.
pub fn load_postopt(base: &Loaded) -> Result<Vec<u16>, String> {
    let table = crate::table::shipped_table("art-postopt")?;
    crate::table::checks::check_art_postopt(&table)?;
    if table.param("base_checksum") != Some(base.checksum as i64) {
        return Err("tables/art-postopt.bin was made from another art-lloydfpo.bin; run table-gen art-postopt".into());
    }
    Ok(table.array("locations").map(|a| a.values_u64().into_iter().map(|v| v as u16).collect()).unwrap_or_default())
}

/// About `n` post-optimised samples at constant density over the unit
/// square ([`PostOpt::plan`]'s window and count), in a window at the seed's
/// origin.
pub fn postopt_points(post: &PostOpt<'_>, n: usize, seed: u64) -> Result<Vec<Point>, String> {
    let (side, k) = post.plan(n as u64).map_err(|e| e.to_string())?;
    let w = ArtWindow::new(origin(seed), [side, side]).map_err(|e| e.to_string())?;
    let mut out = vec![[0.0f32; 2]; side as usize * side as usize * k as usize];
    let got = post.fill_uniform(&w, k, &mut out).map_err(|e| e.to_string())?;
    Ok(out[..got].iter().map(|p| [p[0] as f64, p[1] as f64]).collect())
}

/// Counts of the post-optimised study (issue 14's goals are at 1,000,
/// 2,000, 3,000 and 10,000).
pub(super) const STUDY_COUNTS: [usize; 7] = [256, 1000, 2000, 3000, 4096, 10000, 16384];

/// The report's post-optimisation section: every count per tile,
/// progressive against post-optimised; the study counts through
/// [`PostOpt::plan`]; adaptive counts; and the Fig. 5.10-style figure.
pub fn postopt_markdown(seed: u64, png: Option<&std::path::Path>) -> Result<String, String> {
    use crate::analysis::eval::Quality;
    use std::fmt::Write as _;
    let l = Loaded::from_profile("lloydfpo")?;
    let a = l.tiles()?;
    let loc = load_postopt(&l)?;
    let post = PostOpt::new(a, &loc).map_err(|e| e.to_string())?;
    let table = crate::table::shipped_table("art-postopt")?;
    let p = |k: &str| table.param(k).unwrap_or(0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nPost-ranking optimisation (§5.6.2, `table-gen art-postopt`): every ID pair holds its own locations for \
         each count of 1…15 samples per tile, {} bytes (16-bit in-tile coordinates) on top of `art-lloydfpo`; \
         {} iterations of Lloyd–FPO per count on the 96×96 torus, each followed by a coherence blend of {:.2} \
         toward a Gaussian low-pass (σ = {:.1} counts) of every sample's locations, anchored at the child that \
         carries it in the next octave; then a spacing repair to {:.2} r_max per count. ν_eff / dmin in the \
         plane, a 24×24-tile window:\n",
        post.table_bytes(),
        p("iterations"),
        p("blend_e3") as f64 / 1e3,
        p("sigma_e3") as f64 / 1e3,
        p("spacing_e3") as f64 / 1e3,
    );
    let _ = writeln!(s, "| samples per tile | progressive | post-optimised |\n|---:|---:|---:|");
    let o = origin(seed);
    let window = |side: u32, k: u32| -> Result<Vec<Point>, String> {
        let w = ArtWindow::new(o, [side, side]).map_err(|e| e.to_string())?;
        let mut out = vec![[0.0f32; 2]; (side * side * k) as usize];
        post.fill_uniform(&w, k, &mut out).map_err(|e| e.to_string())?;
        Ok(out.iter().map(|p| [p[0] as f64, p[1] as f64]).collect())
    };
    for k in 1..=COUNTS as u32 {
        let (pr, po) = (Quality::of(&per_tile_points(&a, k, 24, seed), false)?, Quality::of(&window(24, k)?, false)?);
        let _ = writeln!(s, "| {k} | {:.2} / {:.2} | {:.2} / {:.2} |", pr.nu_eff, pr.dmin, po.nu_eff, po.dmin);
    }
    let _ = writeln!(
        s,
        "\nAbout N samples at constant density over the unit square: `PostOpt::plan` picks the square window \
         and the count per tile whose product is closest to N (`table-gen points art-postopt --n N`). The \
         progressive column is N samples of one tile.\n\n\
         | N | plan: tiles, per tile | drawn | post-optimised | progressive, one tile |\n|---:|---|---:|---:|---:|"
    );
    for n in STUDY_COUNTS {
        let (side, k) = post.plan(n as u64).map_err(|e| e.to_string())?;
        let pts = window(side, k)?;
        let (q, pr) = (Quality::of(&pts, false)?, Quality::of(&progressive_points(&a, n, seed), false)?);
        let _ = writeln!(
            s,
            "| {n} | {side}×{side}, {k} | {} | {:.2} / {:.2} | {:.2} / {:.2} |",
            pts.len(),
            q.nu_eff,
            q.dmin,
            pr.nu_eff,
            pr.dmin
        );
    }
    let _ = writeln!(s, "\n| adaptive, post-optimised | expected | drawn |\n|---|---:|---:|");
    for kind in [DensityKind::Ramp, DensityKind::Gauss] {
        let n = 200_000;
        let w = ArtWindow::new(origin(seed), [8, 8]).map_err(|e| e.to_string())?;
        let scale = n as f64 / kind.integral();
        let d = FnDensity::new(move |p| scale * kind.shape(p), scale).map_err(|e| e.to_string())?;
        let got = post.adaptive(&w, &d, |_| ()).map_err(|e| e.to_string())?;
        let _ = writeln!(s, "| {kind:?} | {n} | {got} |");
    }
    if let Some(path) = png {
        use crate::analysis::chart::{points_grid_png, PointRow};
        let ks: Vec<u32> = (1..=COUNTS as u32).step_by(2).collect();
        let side = 3u32;
        let to_tiles = |pts: Vec<Point>| pts.into_iter().map(|p| (p[0] * side as f64, p[1] * side as f64)).collect();
        let progressive: Vec<Vec<(f64, f64)>> =
            ks.iter().map(|&k| to_tiles(per_tile_points(&a, k, side, seed))).collect();
        let optimised: Vec<Vec<(f64, f64)>> =
            ks.iter().map(|&k| window(side, k).map(to_tiles)).collect::<Result<_, _>>()?;
        points_grid_png(
            path,
            "ART at k samples per tile (SPT): progressive against post-optimised (thesis Fig. 5.10)",
            "3×3 tiles of art-lloydfpo and art-postopt at the same origin. Progressive: the first k ranked children of \
             each tile; post-optimised: the tile's own k locations.",
            &ks.iter().map(|k| format!("{k} SPT")).collect::<Vec<_>>(),
            (side as f64, "tiles"),
            &[PointRow { name: "progressive", sets: progressive }, PointRow { name: "post-optimised", sets: optimised }],
        )?;
        let _ = writeln!(s, "\n![ART progressive against post-optimised](art-postopt.png)");
    }
    Ok(s)
}
