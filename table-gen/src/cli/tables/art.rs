//! The ART subcommands (`art`, `art-postopt`, `art-multiclass`) and `ldbn-trade`.

use super::*;

/// `table-gen art`: the optimisation torus, Algorithm 5.1, ranking (void-and-cluster
/// refined by the prefix-energy swap search).
pub fn art(a: ArtArgs) -> Result<(), String> {
    use crate::samplers::art;
    let ArtArgs { ids_bits, period, iterations, visit_orders, seed, out_dir } = a;
    in_range("ids-bits", ids_bits, 3, 32)?;
    in_range("period", period, 1, 256)?;
    in_range("iterations", iterations, 0, 1000)?;
    in_range("visit-orders", visit_orders, 1, 15)?;
    let profile = "lloydfpo";
    let path = out_dir.join(format!("art-{profile}.bin"));
    writable(&path)?;
    let env = art::Environment::new(ids_bits, period)?;
    if !art::StringIds::prefix_holds_all_factors(period, ids_bits + 2) {
        return Err(format!("a {period}-letter torus misses some pairs of neighbouring {ids_bits}-letter IDs"));
    }
    let bar = bar(
        (iterations + art::RANK_PASSES + visit_orders * art::VISIT_PASSES) as u64,
        "{bar:30} {pos}/{len} Lloyd–FPO + snapping, then ranking and visit-order passes (each stops when one makes no swap) [{elapsed}]",
    );
    let t = std::time::Instant::now();
    let passes = [art::RANK_PASSES, visit_orders, art::VISIT_PASSES];
    let tiles = art::optimise(env, iterations, passes, seed, |i, _| bar.set_position(i as u64))?;
    bar.finish_and_clear();
    let q = eval::Quality::of(&tiles.torus, true)?;
    eprintln!(
        "{} IDs per axis, {period}×{period} torus: dmin {:.4}, nu_eff {:.4}, anisotropy {:.2} dB ({:.1} s)",
        tiles.env.per_axis(),
        q.dmin,
        q.nu_eff,
        q.anisotropy,
        t.elapsed().as_secs_f64()
    );
    let bytes = art::encode(&tiles, profile, iterations, seed, &q)?;
    write_file(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen art-postopt`: post-ranking optimisation (§5.6.2) of the
/// shipped `art-lloydfpo` tile set.
pub fn art_postopt(a: ArtPostoptArgs) -> Result<(), String> {
    use crate::samplers::art;
    let ArtPostoptArgs { iterations, sigma, blend, spacing, seed, out_dir, dry_run } = a;
    if !dry_run {
        writable(&out_dir.join("art-postopt.bin"))?;
    }
    in_range("iterations", iterations, 0, 1000)?;
    in_range("sigma", sigma, 0.1, 8.0)?;
    in_range("blend", blend, 0.0, 1.0)?;
    if !(0.0..1.0).contains(&spacing) {
        return Err(format!("--spacing must be in [0, 1), got {spacing}"));
    }
    let l = art::Loaded::from_profile("lloydfpo")?;
    let env = art::Environment::new(21, l.torus_ids.len() as u32)?;
    let points: Vec<[u32; 2]> = l.points.chunks(2).map(|c| [c[0], c[1]]).collect();
    let bar =
        bar(iterations as u64, "{bar:30} {pos}/{len} iterations: Lloyd–FPO per count, then coherence [{elapsed}]");
    let t = std::time::Instant::now();
    let post =
        art::post_optimise(&env, &points, &l.order, iterations, art::Coherence { sigma, blend }, seed, |i, _| {
            bar.set_position(i as u64)
        })?;
    bar.finish_and_clear();
    let mut post = post;
    if spacing > 0.0 {
        let missed = art::repair_postopt(&env, &mut post, spacing, seed);
        eprintln!("repair to {spacing:.2} r_max per count: {missed} samples still miss it");
    }
    eprintln!("{iterations} iterations in {:.1} s", t.elapsed().as_secs_f64());
    let tiles = l.tiles()?;
    let start = art::progressive_start(&env, &points, &l.order);
    eprintln!("k per tile (24×24 tiles): progressive nu_eff/dmin -> post-optimised nu_eff/dmin");
    for k in 1..=art::COUNTS {
        let q = |loc: &[[f64; 2]]| eval::Quality::of(&art::window_points(&tiles, loc, k, 24, [0, 0]), false);
        let (a, b) = (q(&start.loc)?, q(&post.loc)?);
        eprintln!("{k:2}: {:.3}/{:.3} -> {:.3}/{:.3}", a.nu_eff, a.dmin, b.nu_eff, b.dmin);
    }
    if dry_run {
        return Ok(());
    }
    let bytes = art::encode_postopt(&post, &l, iterations, seed, art::Coherence { sigma, blend }, spacing)?;
    let path = out_dir.join("art-postopt.bin");
    write_file(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen art-multiclass`: multi-class ART (§5.4.2) for 2, 3 and 4
/// classes, optimised, repaired, measured (per class and union, about
/// 4,096 points, from the encoded table) and written to
/// `tables/art-multiclass.bin`.
pub fn art_multiclass(a: ArtMulticlassArgs) -> Result<(), String> {
    use crate::samplers::art;
    let ArtMulticlassArgs { iterations, class_target, union_target, seed, out_dir, dry_run } = a;
    if !dry_run {
        writable(&out_dir.join("art-multiclass.bin"))?;
    }
    in_range("iterations", iterations, 0, 1000)?;
    for (name, v) in [("class-target", class_target), ("union-target", union_target)] {
        if !(0.0..1.0).contains(&v) {
            return Err(format!("--{name} must be in [0, 1), got {v}"));
        }
    }
    let targets = (class_target > 0.0 || union_target > 0.0)
        .then_some(art::RepairTargets { class: class_target, union: union_target });
    let env = art::Environment::new(art::MULTICLASS_ID_BITS, art::MULTICLASS_PERIOD)?;
    let bar = bar(
        (iterations * art::CLASS_COUNTS.len()) as u64,
        "{bar:30} {pos}/{len} iterations (2, 3, 4 classes): Lloyd–FPO per class, then over all [{elapsed}]",
    );
    let t = std::time::Instant::now();
    let (mut sets, mut missed) = (Vec::new(), Vec::new());
    for (n, &k) in art::CLASS_COUNTS.iter().enumerate() {
        let (set, m) = art::optimise_multiclass(&env, k, iterations, seed, targets, |i, _| {
            bar.set_position((n * iterations + i) as u64)
        })?;
        sets.push(set);
        missed.push(m.to_string());
    }
    bar.finish_and_clear();
    eprintln!("{} IDs per axis, {} iterations in {:.1} s", env.per_axis(), iterations, t.elapsed().as_secs_f64());
    if let Some(t) = targets {
        eprintln!(
            "repair to {:.2} (class) / {:.2} (union) r_max: {} samples still miss a target (K = 2, 3, 4)",
            t.class,
            t.union,
            missed.join(", ")
        );
    }
    let bytes = art::encode_multiclass(&env, &sets, iterations, seed, targets)?;
    let tables = art::MultiClassTables::from_bytes(&bytes)?;
    let mc = tables.sampler()?;
    eprintln!("{} bytes of tables; nu_eff/dmin in the plane, about 4,096 points at the origin:", mc.table_bytes());
    for k in mc.classes() {
        let pts = art::multiclass_points(&mc, 4096, k, 0)?;
        let (u, per) = art::multiclass_quality(&pts, k)?;
        let classes: Vec<String> = per.iter().map(|q| format!("{:.3}/{:.3}", q.nu_eff, q.dmin)).collect();
        eprintln!("K = {k}: {} points, union {:.3}/{:.3}; classes {}", pts.len(), u.nu_eff, u.dmin, classes.join(" "));
    }
    if dry_run {
        return Ok(());
    }
    let path = out_dir.join("art-multiclass.bin");
    write_file(&path, bytes)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// `table-gen ldbn-trade`: the t × m trade table.
pub fn ldbn_trade(a: TradeArgs) -> Result<(), String> {
    let TradeArgs { t_max, out } = a;
    in_range("t-max", t_max, 32, MAX_LDBN_T)?;
    writable(&out)?;
    let ts: Vec<usize> = [32, 64, 128, 256, 512].into_iter().filter(|&t| t <= t_max).collect();
    if ts.is_empty() {
        return Err(format!("--t-max must be at least 32, got {t_max}"));
    }
    let cache = out.parent().map(|d| d.join("cache"));
    let bar = indicatif::ProgressBar::new_spinner();
    let rows = crate::samplers::ldbn::trade_study(&ts, &[1, 2, 4, 8, 16, 32], 1, cache.as_deref(), |m| {
        bar.set_message(m.to_string());
        bar.tick();
    })?;
    bar.finish_and_clear();
    let text = crate::samplers::ldbn::trade_markdown(&rows);
    write_file(&out, &text)?;
    print!("{text}");
    eprintln!("wrote {}", out.display());
    Ok(())
}
