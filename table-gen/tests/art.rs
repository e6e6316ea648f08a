//! ART string-based identification (thesis §5.3): Table 5.1 exactly, the
//! 64 IDs of n = 21, and the 96-letter optimisation torus of §5.8.1.

use table_gen::samplers::art::{string_ids, StringIds};

const NAMES: &str = "ABCDEFGHIJKL";

fn name(id: Option<usize>) -> String {
    id.map_or("-".into(), |i| NAMES[i..=i].to_string())
}

#[test]
fn table_5_1_is_reproduced_for_n_5() {
    let t = string_ids(5).unwrap();
    // (ID string, On 0, On 1, morphed string, children), rows A..L.
    let table = [
        ("01101", "B", "-", "0110100110", "EF"),
        ("11010", "C", "-", "1010011001", "GH"),
        ("10100", "-", "D", "1001100101", "IJ"),
        ("01001", "I", "E", "0110010110", "KL"),
        ("10011", "F", "-", "1001011010", "AB"),
        ("00110", "G", "A", "0101101001", "CD"),
        ("01100", "-", "H", "0110100101", "IJ"),
        ("11001", "I", "E", "1010010110", "KL"),
        ("10010", "-", "J", "1001011001", "GH"),
        ("00101", "-", "K", "0101100110", "EF"),
        ("01011", "L", "-", "0110011010", "AB"),
        ("10110", "G", "A", "1001101001", "CD"),
    ];
    assert_eq!(t.len(), 12);
    for (id, (s, on0, on1, morphed, children)) in table.iter().enumerate() {
        assert_eq!(format!("{:05b}", t.ids[id]), *s, "ID {}", name(Some(id)));
        let [a, b] = t.successors(id);
        assert_eq!((name(a), name(b)), (on0.to_string(), on1.to_string()), "successors of {}", name(Some(id)));
        let m: String = t.morphed(id, 1).iter().map(|b| char::from(b'0' + b)).collect();
        assert_eq!(m, *morphed);
        let c: String = t.children(id, 1).into_iter().map(name).collect();
        assert_eq!(c, *children);
    }
    // §5.3.1: C → IJ → GHEF → IJKLABCD.
    let c = t.id_of(0b10100).unwrap();
    let seq: String = t.children(c, 3).into_iter().map(name).collect();
    assert_eq!(seq, "IJKLABCD");
}

#[test]
fn twenty_one_letters_give_64_ids_with_4x4_children() {
    let t = string_ids(21).unwrap();
    assert_eq!(t.len(), 64, "thesis §5.8.1: 64 × 64 IDs");
    for id in 0..t.len() {
        let c = t.children(id, 2);
        assert_eq!(c.len(), 4);
        assert!(c.iter().all(|c| c.is_some()), "children of {id} are IDs");
        assert!(t.successors(id).iter().filter(|s| s.is_some()).count() >= 1);
    }
    // Every column of T has an ID.
    assert!((20..100_000).all(|x| t.column(x).is_some()));
}

#[test]
fn ninety_six_letters_hold_every_21_letter_id_and_six_neighbours_a_side() {
    // §5.8.1: the first 96 letters of T, wrapped, contain all 21-bit IDs and
    // all combinations of six neighbours on each side (length 33).
    assert!(StringIds::prefix_holds_all_factors(96, 21));
    assert!(StringIds::prefix_holds_all_factors(96, 33));
    assert!(!StringIds::prefix_holds_all_factors(48, 33));
}

#[test]
fn bad_lengths_are_errors() {
    assert!(string_ids(0).is_err() && string_ids(33).is_err());
}

#[test]
fn o1_column_ids_equal_the_definition() {
    use table_gen::samplers::art::{column_id_fast, column_id_table, periodic_column_ids};
    for n in [5, 21] {
        let ids = string_ids(n).unwrap();
        let table = column_id_table(&ids).unwrap();
        for x in 0..1u32 << 20 {
            assert_eq!(Some(column_id_fast(&table, x) as usize), ids.column(x), "n {n}, x {x}");
        }
        let mut s = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..100_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = (s >> 32) as u32;
            assert_eq!(Some(column_id_fast(&table, x) as usize), ids.column(x), "n {n}, x {x}");
        }
    }
    // The 96-column torus names every one of the 64 IDs, each a real ID.
    let ids = string_ids(21).unwrap();
    let torus = periodic_column_ids(&ids, 96);
    assert!(torus.iter().all(|i| i.is_some()));
    let distinct: std::collections::HashSet<_> = torus.iter().flatten().collect();
    assert_eq!(distinct.len(), 64);
}

#[test]
fn snapped_points_coincide_bit_exactly_with_a_child_and_ranks_start_there() {
    use table_gen::samplers::art::{optimise, Environment, SUB};
    let env = Environment::new(21, 96).unwrap();
    assert_eq!((env.per_axis(), env.col.len()), (64, 96));
    // One ranking pass and no visit pass: the structure, not the
    // converged orders (a visit pass alone takes a minute; the visit
    // orders have their own tests on a small torus and on the shipped table).
    let a = optimise(env.clone(), 4, [1, 1, 0], 7, |_, _| {}).unwrap();
    for (p, u) in a.points.iter().enumerate() {
        let (cx, cy) = ((u[0] >> 30) as usize, (u[1] >> 30) as usize);
        let c = a.points[env.child(p, cx, cy)];
        // The parent's point, in the parent's 32-bit frame, is the child's.
        assert_eq!([((cx as u32) << 30) | (c[0] >> 2), ((cy as u32) << 30) | (c[1] >> 2)], *u, "pair {p}");
        let mut seen = [false; 16];
        for &k in &a.order[p] {
            assert!(!seen[k as usize]);
            seen[k as usize] = true;
        }
        assert_eq!(a.order[p][0] as usize, cy * SUB + cx, "rank 0 is the child holding the point");
    }
    // Same seed, same tiles.
    let b = optimise(env, 4, [1, 1, 0], 7, |_, _| {}).unwrap();
    assert_eq!(a.points, b.points);
    assert_eq!(a.order, b.order);
}

#[test]
fn lloyd_fpo_with_snapping_gives_blue_noise_on_the_torus() {
    use table_gen::samplers::art::{optimise, Environment};
    let t = optimise(Environment::new(21, 96).unwrap(), 20, [0, 1, 0], 1, |_, _| {}).unwrap();
    let q = table_gen::analysis::eval::Quality::of(&t.torus, true).unwrap();
    eprintln!(
        "96×96 torus after 20 iterations: dmin {:.4}, nu_eff {:.4}, anisotropy {:.2} dB",
        q.dmin, q.nu_eff, q.anisotropy
    );
    assert!(q.dmin > 0.55 && q.nu_eff > 0.8, "dmin {} nu_eff {}", q.dmin, q.nu_eff);
}

fn plane_quality(pts: &[table_gen::analysis::pointset::Point]) -> table_gen::analysis::eval::Quality {
    table_gen::analysis::eval::Quality::of(pts, false).unwrap()
}

#[test]
fn uniform_and_full_octaves_are_blue_noise_and_prefixes_meet_the_goal() {
    // Thesis Fig. 5.17: 4,096 uniform points (a 64×64 window), in the plane.
    let l = table_gen::samplers::art::Loaded::from_profile("lloydfpo").unwrap();
    let a = l.tiles().unwrap();
    let u = plane_quality(&table_gen::samplers::art::uniform_points(&a, 4096, 3).unwrap());
    eprintln!("uniform 64×64: dmin {:.4}, nu_eff {:.4} (torus reference {:?})", u.dmin, u.nu_eff, l.reference);
    assert!(u.dmin >= 0.70 && u.nu_eff >= 0.85, "dmin {} nu_eff {}", u.dmin, u.nu_eff);
    // A full octave (16³ samples of one tile) is as good: self-similarity.
    let o = plane_quality(&table_gen::samplers::art::progressive_points(&a, 4096, 3));
    assert!(o.dmin >= 0.70 && o.nu_eff >= 0.85, "octave: dmin {} nu_eff {}", o.dmin, o.nu_eff);
    // Between octaves the goal (ν_eff ≥ 0.50, dmin ≥ 0.45 at 1000,
    // 2000 and 10000 samples, above the thesis authors' 0.46, 0.49, 0.26)
    // holds in each of three tiles with the visit orders; with the child
    // order as the visit order (the thesis' sampling) 10000 falls to 0.30.
    let by_rank = table_gen::samplers::art::Loaded { visit: l.order.clone(), ..l.clone() };
    let thesis = by_rank.tiles().unwrap();
    for n in [1000, 2000, 10000] {
        for t in 3..6 {
            let q = plane_quality(&table_gen::samplers::art::progressive_points(&a, n, t));
            eprintln!("progressive {n}, tile {t}: dmin {:.4}, nu_eff {:.4}", q.dmin, q.nu_eff);
            assert!(
                q.nu_eff >= 0.50 && q.dmin >= 0.45,
                "progressive {n}, tile {t}: nu_eff {} dmin {}",
                q.nu_eff,
                q.dmin
            );
        }
    }
    let q = plane_quality(&table_gen::samplers::art::progressive_points(&thesis, 10000, 3));
    assert!(q.nu_eff < 0.40, "one visit order: nu_eff {} at 10000", q.nu_eff);
}

/// The prefix-energy swap search on a small torus (6 IDs per axis, 12×12
/// tiles): it lowers the energy, keeps every order a permutation with rank
/// 0 on the parent's point, and is deterministic.
#[test]
fn refined_ranking_lowers_the_prefix_energy_on_a_small_torus() {
    use table_gen::samplers::art::{
        optimise, rank_on_torus, rank_refined, Environment, PrefixEnergy, KERNEL, RANK_PASSES, VISIT_LEVELS,
        VISIT_PASSES,
    };
    let env = Environment::new(3, 12).unwrap();
    let t = optimise(env.clone(), 3, [RANK_PASSES, VISIT_LEVELS, VISIT_PASSES], 5, |_, _| {}).unwrap();
    let start = rank_on_torus(&env, &t.points, 12);
    let before = PrefixEnergy::new(&env, &t.points, 12, &start, KERNEL).total();
    let mut passes = 0;
    let refined = rank_refined(&env, &t.points, 12, KERNEL, RANK_PASSES, |p, _| passes = p);
    let after = PrefixEnergy::new(&env, &t.points, 12, &refined, KERNEL).total();
    assert!(after < 0.99 * before, "energy {before} -> {after}");
    assert!(passes < RANK_PASSES, "the search should converge");
    for (o, s) in refined.iter().zip(&start) {
        let mut sorted = *o;
        sorted.sort_unstable();
        assert_eq!(sorted, core::array::from_fn(|i| i as u8));
        assert_eq!(o[0], s[0], "rank 0 stays the child holding the point");
    }
    assert_eq!(refined, rank_refined(&env, &t.points, 12, KERNEL, RANK_PASSES, |_, _| {}));
    // `optimise` (what `table-gen art` runs) ships exactly this ranking.
    assert_eq!(t.order, refined);
}

/// The visit-order search on a small torus (6 IDs per axis, 12×12 parent
/// tiles): starting from the child orders, each of the 15 orders lowers
/// the energy of its steps between octaves (steps 1–3 by over 2%) and
/// converges; every order
/// stays a permutation; the search is deterministic and is what
/// `optimise` ships.
#[test]
fn the_visit_orders_lower_the_energy_between_octaves_on_a_small_torus() {
    use table_gen::samplers::art::{
        optimise, visit_levels, visit_orders, Environment, VisitEnergy, KERNEL, RANK_PASSES, VISIT_LEVELS, VISIT_PASSES,
    };
    let env = Environment::new(3, 12).unwrap();
    let t = optimise(env.clone(), 3, [RANK_PASSES, VISIT_LEVELS, VISIT_PASSES], 5, |_, _| {}).unwrap();
    let passes = std::sync::Mutex::new(vec![0; VISIT_LEVELS]);
    let visit = visit_orders(&env, &t.points, &t.order, 12, KERNEL, VISIT_LEVELS, VISIT_PASSES, |l, p, _| {
        passes.lock().unwrap()[l] = p;
    });
    assert_eq!(visit.len(), VISIT_LEVELS);
    for (l, v) in visit.iter().enumerate() {
        let levels = visit_levels(l, VISIT_LEVELS);
        let before = VisitEnergy::new(&env, &t.points, &t.order, 12, &t.order, KERNEL, levels.clone()).total();
        let energy = VisitEnergy::new(&env, &t.points, &t.order, 12, v, KERNEL, levels);
        let after = energy.total();
        eprintln!("visit order {l}: energy {before:.3} -> {after:.3}");
        // The base points' own energy does not move, so the gain is a few
        // per cent, the most where the extra sample weighs most.
        assert!(after < before, "order {l}: energy {before} -> {after}");
        if l < 3 {
            assert!(after < 0.98 * before, "order {l}: energy {before} -> {after}");
        }
        assert!((0..v.len()).all(|p| energy.is_local_minimum(p, &v[p])), "order {l} is not converged");
        for o in v {
            let mut sorted = *o;
            sorted.sort_unstable();
            assert_eq!(sorted, core::array::from_fn(|i| i as u8));
        }
    }
    assert!(passes.lock().unwrap().iter().all(|&p| p < VISIT_PASSES), "every search should converge");
    assert_eq!(visit, visit_orders(&env, &t.points, &t.order, 12, KERNEL, VISIT_LEVELS, VISIT_PASSES, |_, _, _| {}));
    assert_eq!(t.visit, visit);
}

/// The shipped table's points come out of Algorithm 5.1 bit for bit, and
/// its child orders are a local minimum of the prefix energy: one more
/// swap pass from them makes no swap (the cheap half of regeneration,
/// 15 s; the full one is the ignored test below).
#[test]
fn shipped_points_regenerate_and_the_shipped_order_is_converged() {
    use table_gen::samplers::art::{optimise, Environment, Loaded, PrefixEnergy, KERNEL};
    let env = Environment::new(21, 96).unwrap();
    let t = optimise(env.clone(), 20, [0, 1, 0], 1, |_, _| {}).unwrap();
    let l = Loaded::from_profile("lloydfpo").unwrap();
    let shipped: Vec<[u32; 2]> = l.points.chunks(2).map(|c| [c[0], c[1]]).collect();
    assert!(t.points == shipped, "Algorithm 5.1 no longer reproduces the shipped points");
    let mut order: Vec<[u8; 16]> =
        l.order.iter().map(|&o| core::array::from_fn(|r| ((o >> (4 * r)) & 15) as u8)).collect();
    let mut energy = PrefixEnergy::new(&env, &shipped, 96, &order, KERNEL);
    assert_eq!(energy.pass(&mut order).0, 0, "the shipped order is not a local minimum of the prefix energy");
    // The visit orders: a full pass takes minutes, so every 256th pair of
    // each order.
    use table_gen::samplers::art::{visit_levels, VisitEnergy};
    let levels = l.visit.len() / order.len();
    for (v, lv) in l.visit.chunks(order.len()).enumerate() {
        let visit: Vec<[u8; 16]> = lv.iter().map(|&o| core::array::from_fn(|r| ((o >> (4 * r)) & 15) as u8)).collect();
        let energy = VisitEnergy::new(&env, &shipped, &order, 96, &visit, KERNEL, visit_levels(v, levels));
        for p in (v * 17..visit.len()).step_by(256) {
            assert!(energy.is_local_minimum(p, &visit[p]), "visit order {v}, pair {p}: a swap lowers the energy");
        }
    }
}

/// `table-gen art` reproduces the shipped table byte for byte: the full
/// optimiser (about 40 s), so not in CI; run with `--ignored`.
#[test]
#[ignore]
fn regenerating_the_table_is_bit_for_bit() {
    use table_gen::samplers::art::{encode, optimise, Environment, RANK_PASSES, VISIT_LEVELS, VISIT_PASSES};
    let t = optimise(Environment::new(21, 96).unwrap(), 20, [RANK_PASSES, VISIT_LEVELS, VISIT_PASSES], 1, |_, _| {})
        .unwrap();
    let q = table_gen::analysis::eval::Quality::of(&t.torus, true).unwrap();
    let bytes = encode(&t, "lloydfpo", 20, 1, &q).unwrap();
    let shipped = std::fs::read(format!("{}/../tables/art-lloydfpo.bin", env!("CARGO_MANIFEST_DIR"))).unwrap();
    assert!(bytes == shipped, "`table-gen art` no longer reproduces tables/art-lloydfpo.bin");
}

#[test]
fn a_table_whose_child_orders_are_not_permutations_fails_the_check() {
    use table_gen::table::format;
    let t = table_gen::table::shipped_table("art-lloydfpo").unwrap();
    assert!(table_gen::table::checks::check(&t).is_ok());
    let mut arrays = t.arrays.clone();
    let o = arrays.iter_mut().find(|a| a.name == "order").unwrap();
    o.data[8 * 9 + 1] ^= 0x01;
    let bad =
        format::decode(&format::encode(t.header.sampler, &t.header.profile, t.header.params.clone(), arrays).unwrap())
            .unwrap();
    assert!(table_gen::table::checks::check(&bad).unwrap_err().contains("permutation"));
}

/// The post-ranking optimiser (§5.6.2) on a small seeded torus (6 IDs per
/// axis, 12×12 tiles): it starts from the progressive locations, keeps one
/// sample per tile at the pair's own point, keeps every location inside
/// its tile, lifts every count's ν_eff on the torus by more than 0.1 over
/// progressive (about 0.5 to 0.8–0.9) with dmin above 0.55, and is
/// deterministic.
#[test]
fn post_optimisation_improves_every_count_on_a_small_torus() {
    use table_gen::analysis::eval::Quality;
    use table_gen::samplers::art::{
        optimise, pack_order, post_optimise, progressive_start, repair_postopt, slot, Coherence, Environment,
        COHERENCE, COUNTS, SLOTS,
    };
    let env = Environment::new(3, 12).unwrap();
    let t = optimise(env.clone(), 3, [2, 2, 2], 5, |_, _| {}).unwrap();
    let order: Vec<u64> = t.order.iter().map(pack_order).collect();
    let start = progressive_start(&env, &t.points, &order);
    let post = post_optimise(&env, &t.points, &order, 6, COHERENCE, 9, |_, _| {}).unwrap();
    let torus = |loc: &[[f64; 2]], k: usize| -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        for y in 0..12 {
            for x in 0..12 {
                let p = env.pair(env.col[x], env.col[y]);
                for r in 0..k {
                    let u = loc[p * SLOTS + slot(k, r)];
                    v.push([(x as f64 + u[0]) / 12.0, (y as f64 + u[1]) / 12.0]);
                }
            }
        }
        v
    };
    for p in 0..t.points.len() {
        assert_eq!(post.loc[p * SLOTS + slot(1, 0)], start.loc[p * SLOTS + slot(1, 0)], "one per tile is uniform ART");
    }
    assert!(post.loc.iter().all(|u| (0.0..1.0).contains(&u[0]) && (0.0..1.0).contains(&u[1])));
    for k in 2..=COUNTS {
        let (a, b) =
            (Quality::of(&torus(&start.loc, k), true).unwrap(), Quality::of(&torus(&post.loc, k), true).unwrap());
        assert!(b.nu_eff > a.nu_eff + 0.1 && b.dmin > 0.55, "k = {k}: {a:?} -> {b:?}");
    }
    assert_eq!(post, post_optimise(&env, &t.points, &order, 6, COHERENCE, 9, |_, _| {}).unwrap());
    // Coherence pulls a sample's locations over the counts together.
    let spread = |loc: &[[f64; 2]]| -> f64 {
        let mut s = 0.0;
        for p in 0..t.points.len() {
            for k in 2..COUNTS {
                let (a, b) = (loc[p * SLOTS + slot(k, 0)], loc[p * SLOTS + slot(k + 1, 0)]);
                s += (a[0] - b[0]).hypot(a[1] - b[1]);
            }
        }
        s
    };
    let loose = post_optimise(&env, &t.points, &order, 6, Coherence { sigma: 1.0, blend: 0.0 }, 9, |_, _| {}).unwrap();
    assert!(spread(&post.loc) < spread(&loose.loc), "coherence should keep locations closer across counts");
    // The spacing repair: every count reaches 0.70 r_max on the torus, one
    // per tile stays uniform ART, and the spectra stay where they were.
    let mut repaired = post.clone();
    assert_eq!(repair_postopt(&env, &mut repaired, 0.70, 9), 0);
    assert_ne!(repaired, post, "the small torus must need a repair for this to mean anything");
    for p in 0..t.points.len() {
        assert_eq!(repaired.loc[p * SLOTS + slot(1, 0)], post.loc[p * SLOTS + slot(1, 0)]);
    }
    for k in 2..=COUNTS {
        let (a, b) =
            (Quality::of(&torus(&post.loc, k), true).unwrap(), Quality::of(&torus(&repaired.loc, k), true).unwrap());
        assert!(b.dmin >= 0.699 && b.nu_eff > a.nu_eff - 0.05, "k = {k}: {a:?} -> {b:?}");
    }
}

/// The shipped post-optimised table against issue 14's goal: ν_eff ≥ 0.80
/// and dmin ≥ 0.60 at 1,000, 2,000, 3,000 and 10,000 samples (through
/// `PostOpt::plan`, within 2%), here dmin ≥ 0.65 at each of 8 origins; and
/// at every count per tile ν_eff ≥ 0.80, 0.15 above progressive, with
/// dmin ≥ 0.65; it belongs to the shipped tile set.
#[test]
fn shipped_post_optimised_table_meets_the_goals() {
    use table_gen::analysis::eval::Quality;
    use table_gen::samplers::art::{load_postopt, per_tile_points, postopt_points, Loaded, COUNTS};
    let l = Loaded::from_profile("lloydfpo").unwrap();
    let a = l.tiles().unwrap();
    let loc = load_postopt(&l).unwrap();
    let post = bluegrid::art::PostOpt::new(a, &loc).unwrap();
    let mut other = l.clone();
    other.checksum ^= 1;
    assert!(load_postopt(&other).unwrap_err().contains("another art-lloydfpo"), "a foreign base is refused");
    // At each of 8 window origins (before the spacing repair, a window's
    // one closest pair put 1,000 at 0.59–0.70 over these origins; the
    // repair gives every count 0.70 r_max).
    for n in [1000usize, 2000, 3000, 10000] {
        for seed in 1..=8 {
            let pts = postopt_points(&post, n, seed).unwrap();
            assert!(pts.len().abs_diff(n) * 50 <= n, "{n}: drew {}", pts.len());
            let q = Quality::of(&pts, false).unwrap();
            assert!(q.nu_eff >= 0.80 && q.dmin >= 0.65, "{n} at origin {seed}: {q:?}");
        }
    }
    for k in 2..=COUNTS as u32 {
        let w = bluegrid::art::ArtWindow::new([7, 9], [24, 24]).unwrap();
        let mut out = vec![[0.0f32; 2]; 576 * k as usize];
        assert_eq!(post.fill_uniform(&w, k, &mut out), Ok(out.len()));
        let pts: Vec<[f64; 2]> = out.iter().map(|p| [p[0] as f64, p[1] as f64]).collect();
        let (q, pr) = (Quality::of(&pts, false).unwrap(), Quality::of(&per_tile_points(&a, k, 24, 3), false).unwrap());
        assert!(
            q.nu_eff >= 0.80 && q.nu_eff > pr.nu_eff + 0.15 && q.dmin >= 0.65,
            "k = {k}: {q:?} (progressive nu_eff {})",
            pr.nu_eff
        );
    }
}

/// `table-gen art-postopt` reproduces the shipped table byte for byte: the
/// full optimiser (about 11 minutes on 2 cores), so not in CI; run with
/// `--ignored`.
#[test]
#[ignore]
fn regenerating_the_post_optimised_table_is_bit_for_bit() {
    use table_gen::samplers::art::{
        encode_postopt, post_optimise, repair_postopt, Environment, Loaded, COHERENCE, POSTOPT_ITERATIONS,
        POSTOPT_SPACING,
    };
    let l = Loaded::from_profile("lloydfpo").unwrap();
    let env = Environment::new(21, l.torus_ids.len() as u32).unwrap();
    let points: Vec<[u32; 2]> = l.points.chunks(2).map(|c| [c[0], c[1]]).collect();
    let mut post = post_optimise(&env, &points, &l.order, POSTOPT_ITERATIONS, COHERENCE, 1, |_, _| {}).unwrap();
    assert_eq!(repair_postopt(&env, &mut post, POSTOPT_SPACING, 1), 0);
    let bytes = encode_postopt(&post, &l, POSTOPT_ITERATIONS, 1, COHERENCE, POSTOPT_SPACING).unwrap();
    let shipped = std::fs::read(format!("{}/../tables/art-postopt.bin", env!("CARGO_MANIFEST_DIR"))).unwrap();
    assert!(bytes == shipped, "`table-gen art-postopt` no longer reproduces tables/art-postopt.bin");
}

/// Multi-class ART's two-pass optimiser (§5.4.2) on a small torus (6 IDs
/// per axis, 12×12 tiles, 2 classes): from random locations it makes every
/// class and the union blue noise, keeps locations in their tiles, and is
/// deterministic.
#[test]
fn multiclass_optimisation_makes_each_class_and_the_union_blue_noise() {
    use table_gen::analysis::eval::Quality;
    use table_gen::samplers::art::{optimise_multiclass, Environment, MultiClassSet};
    let env = Environment::new(3, 12).unwrap();
    let torus = |set: &MultiClassSet, class: Option<usize>| -> Vec<[f64; 2]> {
        let mut v = Vec::new();
        for y in 0..12 {
            for x in 0..12 {
                let p = env.pair(env.col[x], env.col[y]);
                for c in (0..set.k).filter(|&c| class.is_none_or(|k| k == c)) {
                    let u = set.loc[p * set.k + c];
                    v.push([(x as f64 + u[0]) / 12.0, (y as f64 + u[1]) / 12.0]);
                }
            }
        }
        v
    };
    let start = optimise_multiclass(&env, 2, 0, 4, None, |_, _| {}).unwrap().0;
    let done = optimise_multiclass(&env, 2, 30, 4, None, |_, _| {}).unwrap().0;
    assert!(done.loc.iter().all(|u| (0.0..1.0).contains(&u[0]) && (0.0..1.0).contains(&u[1])));
    for class in [Some(0), Some(1), None] {
        let (a, b) =
            (Quality::of(&torus(&start, class), true).unwrap(), Quality::of(&torus(&done, class), true).unwrap());
        assert!(b.dmin > a.dmin + 0.2 && b.nu_eff > a.nu_eff + 0.2, "{class:?}: {a:?} -> {b:?}");
    }
    assert_eq!(done, optimise_multiclass(&env, 2, 30, 4, None, |_, _| {}).unwrap().0);
}

/// The spacing repair (`repair_multiclass`) on the small torus, measured
/// independently on the torus: after it, no two samples of a class are
/// closer than the class target and no two samples at all closer than the
/// union target (it reports no miss); a sample that met both targets before
/// it never moved (here the guarded sweeps suffice); and the whole run,
/// encoded, is the same bytes twice.
#[test]
fn the_multiclass_repair_meets_its_targets_and_moves_only_what_missed() {
    use table_gen::samplers::art::{
        encode_multiclass, optimise_multiclass, repair_multiclass, Environment, MultiClassSet, RepairTargets,
    };
    const R: f64 = 1.074_569_931_823_542;
    let env = Environment::new(3, 12).unwrap();
    let p = 12usize;
    // For each sample: its nearest same-class and any-class distance on the
    // torus, in tiles.
    let nearest = |set: &MultiClassSet| -> Vec<[f64; 2]> {
        let pos = |x: usize, y: usize, c: usize| {
            let u = set.loc[env.pair(env.col[x % p], env.col[y % p]) * set.k + c];
            [x as f64 + u[0], y as f64 + u[1]]
        };
        let mut out = vec![[f64::INFINITY; 2]; set.loc.len()];
        for y in 0..p {
            for x in 0..p {
                for c in 0..set.k {
                    let a = pos(x, y, c);
                    let g = env.pair(env.col[x], env.col[y]) * set.k + c;
                    for (dx, dy) in (0..9).map(|i| (i % 3, i / 3)) {
                        for c2 in 0..set.k {
                            if dx == 1 && dy == 1 && c2 == c {
                                continue;
                            }
                            let b = pos(x + p + dx - 1, y + p + dy - 1, c2);
                            let b = [b[0] - p as f64, b[1] - p as f64];
                            let d = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
                            out[g][1] = out[g][1].min(d);
                            if c2 == c {
                                out[g][0] = out[g][0].min(d);
                            }
                        }
                    }
                }
            }
        }
        out
    };
    let t = RepairTargets { class: 0.7, union: 0.6 };
    for k in 2..=4usize {
        let (before, _) = optimise_multiclass(&env, k, 3, 5, None, |_, _| {}).unwrap();
        let ok = |d: [f64; 2]| d[0] >= t.class * R && d[1] >= t.union * R / (k as f64).sqrt();
        let pre = nearest(&before);
        let missed_before = pre.iter().filter(|&&d| !ok(d)).count();
        assert!(missed_before > 0, "k = {k}: the start must need a repair for the test to mean anything");
        let mut after = before.clone();
        let missed = repair_multiclass(&env, &mut after, t, 20, 9);
        let post = nearest(&after);
        assert_eq!(missed, post.iter().filter(|&&d| !ok(d)).count(), "k = {k}: the reported misses");
        assert_eq!(missed, 0, "k = {k}: {missed_before} samples missed before, {missed} after");
        for (g, &d) in pre.iter().enumerate() {
            if ok(d) {
                assert_eq!(before.loc[g], after.loc[g], "k = {k}: sample {g} kept its targets and must stay");
            }
        }
    }
    let run = || {
        let sets: Vec<MultiClassSet> =
            (2..=4).map(|k| optimise_multiclass(&env, k, 4, 2, Some(t), |_, _| {}).unwrap().0).collect();
        encode_multiclass(&env, &sets, 4, 2, Some(t)).unwrap()
    };
    assert_eq!(run(), run(), "same seed, same table bytes");
}

/// The shipped multi-class table meets issue 14's goals for K = 3 at about
/// 4,096 points (37×37 tiles), in the plane, at origins near 0, the middle
/// and the 2³² wrap: every class ν_eff ≥ 0.80 and dmin ≥ 0.55, the union
/// ν_eff ≥ 0.75; every class of K = 2 and 4 is blue noise too (ν_eff ≥ 0.80).
#[test]
fn shipped_multiclass_table_meets_the_goals() {
    use table_gen::samplers::art::{multiclass_points, multiclass_quality, MultiClassTables};
    let tables = MultiClassTables::shipped().unwrap();
    let mc = tables.sampler().unwrap();
    assert_eq!(mc.classes(), 2..=4);
    for seed in [0u64, 3, 0x9e37_79b9] {
        for k in mc.classes() {
            let pts = multiclass_points(&mc, 4096, k, seed).unwrap();
            assert!(pts.len().abs_diff(4096) * 50 <= 4096, "k = {k}: {} samples", pts.len());
            let (union, per) = multiclass_quality(&pts, k).unwrap();
            for (c, q) in per.iter().enumerate() {
                assert!(q.nu_eff >= 0.80, "seed {seed} k = {k} class {c}: {q:?}");
                if k == 3 {
                    assert!(q.dmin >= 0.55, "seed {seed} class {c}: {q:?}");
                }
            }
            if k == 3 {
                assert!(union.nu_eff >= 0.75, "seed {seed}: union {union:?}");
            }
        }
    }
}

/// `table-gen art-multiclass` reproduces the shipped table byte for byte
/// (about 2 minutes), so not in CI; run with `--ignored`.
#[test]
#[ignore]
fn regenerating_the_multiclass_table_is_bit_for_bit() {
    use table_gen::samplers::art::*;
    let env = Environment::new(MULTICLASS_ID_BITS, MULTICLASS_PERIOD).unwrap();
    let sets: Vec<MultiClassSet> = CLASS_COUNTS
        .iter()
        .map(|&k| optimise_multiclass(&env, k, MULTICLASS_ITERATIONS, 1, Some(REPAIR), |_, _| {}).unwrap().0)
        .collect();
    let bytes = encode_multiclass(&env, &sets, MULTICLASS_ITERATIONS, 1, Some(REPAIR)).unwrap();
    let shipped = std::fs::read(format!("{}/../tables/art-multiclass.bin", env!("CARGO_MANIFEST_DIR"))).unwrap();
    assert!(bytes == shipped, "`table-gen art-multiclass` no longer reproduces tables/art-multiclass.bin");
}
