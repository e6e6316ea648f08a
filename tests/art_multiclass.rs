//! Multi-class ART (thesis §5.4.2) at run time: every class in its tile,
//! the three fill paths agreeing, the spacing each class and the union keep
//! at extreme origins, and bad input. Spectra are table-gen's test
//! (`shipped_multiclass_table_meets_the_goals`).
#![cfg(feature = "art-multiclass")]

use bluegrid::art::{ArtError, ArtWindow, MultiClass, MULTICLASS};

/// r_max of one sample per tile, in tiles (the densest packing's spacing).
const R_MAX: f64 = 1.074_569_931_823_542;

/// Origins near both ends of the u32 tile range, and windows that end
/// exactly at the 2³² wrap or start just after it.
const ORIGINS: [[u32; 2]; 5] =
    [[0, 0], [u32::MAX - 63, u32::MAX - 63], [1 << 31, 12_345], [7, u32::MAX - 100], [0x8000_0001, 0x7fff_ffc0]];

/// Sample positions in tiles (f64), per tile of a side×side window, with
/// classes, from `for_each`.
fn tiles(w: &ArtWindow, k: u32) -> Vec<([f64; 2], u32)> {
    let side = w.size()[0] as f64;
    let mut v = Vec::new();
    let n = MULTICLASS.for_each(w, k, |p, c| v.push(([p[0] as f64 * side, p[1] as f64 * side], c))).unwrap();
    assert_eq!(n as usize, v.len());
    v
}

/// Every sample lies in its own tile, tiles come row by row with classes
/// 0…k−1 in turn, and `fill` and `fill_class` write what `for_each` emits.
#[test]
fn every_class_lies_in_its_tile_and_the_fill_paths_agree() {
    for origin in ORIGINS {
        let w = ArtWindow::new(origin, [24, 24]).unwrap();
        for k in MULTICLASS.classes() {
            let v = tiles(&w, k);
            assert_eq!(v.len(), 24 * 24 * k as usize);
            for (s, (p, c)) in v.iter().enumerate() {
                let tile = s / k as usize;
                assert_eq!(*c as usize, s % k as usize);
                assert_eq!([p[0].floor() as usize, p[1].floor() as usize], [tile % 24, tile / 24], "{origin:?} k {k}");
            }
            let mut all = vec![[0.0f32; 2]; v.len()];
            assert_eq!(MULTICLASS.fill(&w, k, &mut all), Ok(v.len()));
            let mut emitted = Vec::new();
            MULTICLASS.for_each(&w, k, |p, _| emitted.push(p)).unwrap();
            assert_eq!(all, emitted);
            for c in 0..k {
                let mut one = vec![[0.0f32; 2]; 24 * 24];
                assert_eq!(MULTICLASS.fill_class(&w, k, c, &mut one), Ok(24 * 24));
                let every: Vec<[f32; 2]> = all.iter().skip(c as usize).step_by(k as usize).copied().collect();
                assert_eq!(one, every, "class {c} of {k} at {origin:?}");
            }
        }
    }
}

/// A tile's locations depend on its ID pair alone: the same column and row
/// IDs give the same in-tile samples anywhere in the tiling.
#[test]
fn locations_follow_the_id_pair() {
    let ids: Vec<usize> = (0..4096u32).map(|x| MULTICLASS.column_id(x)).collect();
    let mut seen: Vec<usize> = ids.clone();
    seen.sort_unstable();
    seen.dedup();
    assert_eq!(seen, (0..MULTICLASS.ids_per_axis()).collect::<Vec<_>>(), "every ID occurs");
    // Two columns far apart with one ID, in one row.
    let x0 = 100u32;
    let x1 = (x0 + 1..4096).find(|&x| ids[x as usize] == ids[x0 as usize] && x > x0 + 64).unwrap();
    for k in MULTICLASS.classes() {
        let at = |x: u32| {
            let mut v = Vec::new();
            MULTICLASS.for_each(&ArtWindow::new([x, 9], [1, 1]).unwrap(), k, |p, _| v.push(p)).unwrap();
            v
        };
        assert_eq!(at(x0), at(x1));
    }
}

/// Smallest distance between two samples accepted by `same` among the
/// 3×3 tiles around each tile (both below one tile), in tiles.
fn min_distance(v: &[([f64; 2], u32)], side: usize, k: usize, same: impl Fn(u32, u32) -> bool) -> f64 {
    let mut best = f64::INFINITY;
    for (s, (p, c)) in v.iter().enumerate() {
        let (tx, ty) = ((s / k) % side, (s / k) / side);
        for ny in ty.saturating_sub(1)..(ty + 2).min(side) {
            for nx in tx.saturating_sub(1)..(tx + 2).min(side) {
                for (t, &(q, c2)) in v.iter().enumerate().skip((ny * side + nx) * k).take(k) {
                    if t != s && same(*c, c2) {
                        best = best.min(((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt());
                    }
                }
            }
        }
    }
    best
}

/// The spacing the table's repair targets (0.70 r_max per class, 0.60 for
/// the union), less the 16-bit rounding, holds over 48×48 tiles at every
/// origin, including windows at the 2³² wrap.
#[test]
fn each_class_and_the_union_keep_their_spacing_at_the_extremes() {
    for origin in ORIGINS {
        let w = ArtWindow::new(origin, [48, 48]).unwrap();
        for k in MULTICLASS.classes() {
            let v = tiles(&w, k);
            let class = min_distance(&v, 48, k as usize, |a, b| a == b) / R_MAX;
            let union = min_distance(&v, 48, k as usize, |_, _| true) / (R_MAX / (k as f64).sqrt());
            assert!(class >= 0.69, "{origin:?} k {k}: class dmin {class}");
            assert!(union >= 0.59, "{origin:?} k {k}: union dmin {union}");
        }
    }
}

/// Class counts outside the table, classes not below the count and tables
/// of the wrong shape are errors; a short buffer gets its prefix.
#[test]
fn bad_input_is_an_error_not_a_panic() {
    let w = ArtWindow::new([0, 0], [4, 4]).unwrap();
    let mut short = [[0.0f32; 2]; 7];
    assert_eq!(MULTICLASS.fill(&w, 3, &mut short), Ok(7));
    assert_eq!(MULTICLASS.fill_class(&w, 3, 1, &mut short), Ok(7));
    for k in [0, 1, 5, 9, u32::MAX] {
        assert_eq!(MULTICLASS.fill(&w, k, &mut short), Err(ArtError::ClassOutOfRange));
        assert_eq!(MULTICLASS.for_each(&w, k, |_, _| ()), Err(ArtError::ClassOutOfRange));
        assert_eq!(MULTICLASS.fill_class(&w, k, 0, &mut short), Err(ArtError::ClassOutOfRange));
        assert_eq!(MULTICLASS.location(0, k, 0), None);
    }
    assert_eq!(MULTICLASS.fill_class(&w, 3, 3, &mut short), Err(ArtError::ClassOutOfRange));
    assert_eq!(MULTICLASS.location(0, 3, 3), None);
    assert_eq!(MULTICLASS.location(44 * 44, 3, 0), None);
    assert_eq!(MULTICLASS.location(usize::MAX, 3, 0), None);
    assert_eq!(MULTICLASS.classes(), 2..=4);
    let col = [0u8; 128];
    assert_eq!(MultiClass::new(&col, 2, 3, &[0u16; 10]).err(), Some(ArtError::WrongLength));
    assert_eq!(MultiClass::new(&col, 0, 3, &[]).err(), Some(ArtError::WrongLength));
    assert_eq!(MultiClass::new(&col, 1, 1, &[0u16; 0]).err(), Some(ArtError::WrongLength));
    assert_eq!(MultiClass::new(&col, 1, 9, &[0u16; 2 * 44]).err(), Some(ArtError::WrongLength));
    assert_eq!(MultiClass::new(&col[..100], 1, 2, &[0u16; 4]).err(), Some(ArtError::WrongLength));
    let mut bad = col;
    bad[5] = 3;
    assert_eq!(MultiClass::new(&bad, 2, 2, &[0u16; 4 * 2 * 2]).err(), Some(ArtError::BadId));
    let tiny = MultiClass::new(&col, 1, 2, &[1, 2, 3, 4]).unwrap();
    assert_eq!(tiny.location(0, 2, 1), Some([3, 4]));
    assert!(MULTICLASS.table_bytes() > 60_000 && MULTICLASS.table_bytes() < 80_000);
}
