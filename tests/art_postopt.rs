//! Post-optimised ART (thesis §5.6.2) at run time: counts, tiles, the
//! plan's accuracy, adaptive counts, extremes and bad input. Quality is
//! table-gen's test (`shipped_post_optimised_table_meets_the_goals`).
#![cfg(feature = "art-postopt")]

use bluegrid::art::{ArtError, ArtWindow, FnDensity, PostOpt, LLOYDFPO, POSTOPT, POSTOPT_COUNTS};

/// Every count writes k samples per tile, in its tile, row by row, at
/// origins that wrap; count 1 is uniform ART up to the table's 16 bits.
#[test]
fn every_count_puts_its_samples_in_their_tiles() {
    for origin in [[0u32, 0u32], [u32::MAX - 2, 5], [1 << 31, u32::MAX]] {
        let w = ArtWindow::new(origin, [6, 5]).unwrap();
        for k in 1..=POSTOPT_COUNTS {
            let mut out = vec![[9.0f32; 2]; 30 * k as usize + 3];
            assert_eq!(POSTOPT.fill_uniform(&w, k, &mut out), Ok(30 * k as usize));
            for (q, p) in out[..30 * k as usize].iter().enumerate() {
                let tile = q / k as usize;
                let (i, j) = ((tile % 6) as f32, (tile / 6) as f32);
                assert!(p[0] >= i / 6.0 && p[0] < (i + 1.0) / 6.0 && p[1] >= j / 5.0 && p[1] < (j + 1.0) / 5.0);
                assert!(p[0] < 1.0 && p[1] < 1.0);
            }
            assert_eq!(out[30 * k as usize], [9.0, 9.0], "nothing past the count is touched");
        }
        let (mut one, mut uniform) = ([[0.0f32; 2]; 30], [[0.0f32; 2]; 30]);
        POSTOPT.fill_uniform(&w, 1, &mut one).unwrap();
        LLOYDFPO.fill_uniform(&w, &mut uniform);
        for (a, b) in one.iter().zip(&uniform) {
            assert!((a[0] - b[0]).abs() < 1.0 / 65536.0 && (a[1] - b[1]).abs() < 1.0 / 65536.0);
        }
    }
}

/// A short buffer gets its prefix; counts outside 1…15 and impossible
/// totals are errors; a table of the wrong length is refused.
#[test]
fn bad_input_is_an_error_not_a_panic() {
    let w = ArtWindow::new([0, 0], [4, 4]).unwrap();
    let mut short = [[0.0f32; 2]; 7];
    assert_eq!(POSTOPT.fill_uniform(&w, 3, &mut short), Ok(7));
    for k in [0, 16, u32::MAX] {
        assert_eq!(POSTOPT.fill_uniform(&w, k, &mut short), Err(ArtError::CountOutOfRange));
        assert_eq!(POSTOPT.location(0, k, 0), None);
    }
    assert_eq!(POSTOPT.location(0, 5, 5), None);
    assert_eq!(POSTOPT.location(usize::MAX / 2, 5, 0), None);
    assert_eq!(POSTOPT.plan(0), Err(ArtError::CountOutOfRange));
    // The largest window, 2²⁴ tiles a side at 15 samples a tile, plans; a
    // total past it is no window's.
    assert_eq!(POSTOPT.plan(15 << 48), Ok((1 << 24, 15)));
    assert_eq!(POSTOPT.plan(u64::MAX), Err(ArtError::CountOutOfRange));
    assert_eq!(PostOpt::new(LLOYDFPO, &[0u16; 10]).err(), Some(ArtError::WrongLength));
    assert!(POSTOPT.table_bytes() > 1_000_000);
}

/// `plan` is within 2% of every total from 942 to 10⁶ and within 4% from
/// 100 (its documented bounds; 941 itself is 2.2% off), and exact where the
/// total is side² · k.
#[test]
fn the_plan_is_within_two_percent_from_942() {
    for n in (100u64..5000).chain((5000..1_000_000).step_by(97)) {
        let (side, k) = POSTOPT.plan(n).unwrap();
        assert!((1..=POSTOPT_COUNTS).contains(&k));
        let got = side as u64 * side as u64 * k as u64;
        let bound = if n >= 942 { 50 } else { 25 };
        assert!(got.abs_diff(n) * bound <= n, "{n}: {side}² × {k} = {got}");
    }
    let (side, k) = POSTOPT.plan(941).unwrap();
    assert!((side as u64 * side as u64 * k as u64).abs_diff(941) * 50 > 941, "the bound is tight at 941");
    assert_eq!(POSTOPT.plan(2000), Ok((20, 5)));
    // 10,000 is 100² × 1 and 50² × 4: a tie goes to the larger window.
    assert_eq!(POSTOPT.plan(10_000), Ok((100, 1)));
    assert_eq!(POSTOPT.plan(1000), Ok((10, 10)));
}

/// Adaptive counts follow the density's integral within 2% (the rank
/// dither keeps each parent's count among its children), and every sample
/// lies in the window.
#[test]
fn adaptive_counts_follow_the_integral() {
    let w = ArtWindow::new([3, u32::MAX - 1], [4, 4]).unwrap();
    for total in [500.0, 20_000.0, 300_000.0] {
        let ramp = FnDensity::new(move |p: [f64; 2]| 2.0 * total * p[0], 2.0 * total).unwrap();
        let mut inside = true;
        let n = POSTOPT
            .adaptive(&w, &ramp, |p| inside &= (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1]))
            .unwrap();
        assert!(inside);
        assert!((n as f64 - total).abs() < 0.02 * total, "{total}: {n}");
    }
    let huge = FnDensity::new(|_| 1.0, 1e12).unwrap();
    assert_eq!(POSTOPT.adaptive(&w, &huge, |_| ()), Err(ArtError::TooDense));
}
