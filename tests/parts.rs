//! The runtime's building blocks against their definitions, at the extremes.

use bluegrid::parts::{thue_morse, thue_morse_window, to_f32, to_f64, to_f64_from_u64, van_der_corput};
use proptest::prelude::*;

#[test]
fn conversions_never_reach_one() {
    assert!(to_f32(u32::MAX) < 1.0);
    assert!(to_f64(u32::MAX) < 1.0);
    assert!(to_f64_from_u64(u64::MAX) < 1.0);
    assert_eq!(to_f32(0), 0.0);
    assert_eq!(to_f32(1 << 31), 0.5);
    // The largest f32 below one, reached only by the top 2^8 inputs.
    assert_eq!(to_f32(u32::MAX), 1.0 - f32::EPSILON / 2.0);
    assert_eq!(to_f32(u32::MAX - 255), 1.0 - f32::EPSILON / 2.0);
    assert!(to_f32(u32::MAX - 256) < 1.0 - f32::EPSILON / 2.0);
}

/// φ(i) of thesis Eq. 4.4, digit by digit.
fn radical_inverse(mut i: u32) -> f64 {
    let (mut f, mut r) = (0.5, 0.0);
    while i > 0 {
        r += (i & 1) as f64 * f;
        i >>= 1;
        f *= 0.5;
    }
    r
}

/// The window by its definition: n letters of T ending at x, modulo 2³².
fn window_by_definition(x: u32, n: u32) -> u32 {
    (0..n).fold(0, |acc, k| (acc << 1) | thue_morse(x.wrapping_sub(n - 1 - k)))
}

#[test]
fn thue_morse_windows_equal_the_definition_for_every_x_below_2_20() {
    for n in [1, 5, 21, 32] {
        for x in 0..1u32 << 20 {
            assert_eq!(thue_morse_window(x, n), window_by_definition(x, n), "x {x}, n {n}");
        }
    }
}

fn thue_morse_recursive(i: u32) -> u32 {
    // t(0) = 0, t(2i) = t(i), t(2i + 1) = 1 − t(i).
    match i {
        0 => 0,
        _ if i % 2 == 0 => thue_morse_recursive(i / 2),
        _ => 1 - thue_morse_recursive(i / 2),
    }
}

proptest! {
    #[test]
    fn f32_is_a_truncation(x in any::<u32>()) {
        let f = to_f32(x) as f64;
        let exact = to_f64(x);
        prop_assert!(f <= exact && f < 1.0);
        // Within one f32 step (2^-24) below the exact value.
        prop_assert!(exact - f < 1.0 / 16_777_216.0);
    }

    #[test]
    fn conversions_are_monotone(a in any::<u32>(), b in any::<u32>()) {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        prop_assert!(to_f32(lo) <= to_f32(hi));
        prop_assert!(to_f64(lo) <= to_f64(hi));
    }

    #[test]
    fn van_der_corput_is_eq_4_4(i in any::<u32>()) {
        prop_assert_eq!(to_f64(van_der_corput(i)), radical_inverse(i));
    }

    #[test]
    fn thue_morse_windows_equal_the_definition_for_random_x(x in any::<u32>(), n in 1u32..=32) {
        prop_assert_eq!(thue_morse_window(x, n), window_by_definition(x, n));
    }

    #[test]
    fn thue_morse_is_the_recursive_word(i in any::<u32>()) {
        prop_assert_eq!(thue_morse(i), thue_morse_recursive(i));
    }
}

#[test]
fn compiled_tables_are_exactly_the_enabled_features() {
    // The shipped profiles by their cfg (a profile added since is checked
    // through the registry below).
    let compiled = bluegrid::tables::COMPILED_TABLES;
    let features = [
        ("ldbn-balanced", cfg!(feature = "ldbn-balanced")),
        ("ldbn-balanced64", cfg!(feature = "ldbn-balanced64")),
        ("ldbn-step", cfg!(feature = "ldbn-step")),
        ("ldbn-pushpull", cfg!(feature = "ldbn-pushpull")),
        ("ldbn-lloydfpo", cfg!(feature = "ldbn-lloydfpo")),
        ("aa-pushpull", cfg!(feature = "aa-pushpull")),
        ("aa-fpo", cfg!(feature = "aa-fpo")),
        ("aa-step", cfg!(feature = "aa-step")),
        ("aa-fpo16", cfg!(feature = "aa-fpo16")),
        ("aa-fpo32", cfg!(feature = "aa-fpo32")),
        ("aa-fpo128", cfg!(feature = "aa-fpo128")),
        ("art-lloydfpo", cfg!(feature = "art-lloydfpo")),
        ("art-postopt", cfg!(feature = "art-postopt")),
        ("art-multiclass", cfg!(feature = "art-multiclass")),
    ];
    for (name, on) in features {
        assert_eq!(compiled.contains(&name), on, "{name}");
    }
    // The registry agrees: a profile has its sampler exactly when its
    // table is compiled in, in the same order.
    let with_sampler: Vec<&str> =
        bluegrid::profile::PROFILES.iter().filter(|p| p.sampler.is_some()).map(|p| p.name).collect();
    assert_eq!(with_sampler, compiled);
    // `first_ldbn` is the first of them that is LDBN, and None without one
    // (CI runs this file with no table at all).
    let first = bluegrid::profile::PROFILES.iter().find_map(|p| match p.sampler {
        Some(bluegrid::profile::Sampler::Ldbn(l)) => Some(l),
        _ => None,
    });
    let got = bluegrid::profile::first_ldbn();
    assert_eq!(got.is_some(), first.is_some());
    if let (Some(a), Some(b)) = (got, first) {
        assert_eq!((a.table_size(), a.chunk(), a.min_distance()), (b.table_size(), b.chunk(), b.min_distance()));
        let w = bluegrid::ldbn::Window::square([3, 9], 8).unwrap();
        assert_eq!(a.point_f32(&w, 5, 6), b.point_f32(&w, 5, 6));
    }
    #[cfg(feature = "ldbn-balanced")]
    assert!(bluegrid::profile::find("ldbn-balanced").is_some_and(|p| p.default && !p.doc.is_empty()));
    assert!(bluegrid::profile::find("ldbn-nonesuch").is_none());
}

/// Sobol's second dimension by byte tables is the Pascal matrix mod 2
/// applied bit by bit; with the van der Corput first dimension, every
/// aligned block of 2^m indices is a (0, m, 2)-net, also Owen-scrambled.
/// The control: one point's top x digit flipped breaks it.
#[test]
fn sobol_pascal_blocks_are_nets_and_the_scramble_keeps_them() {
    use bluegrid::parts::{owen_scramble, sobol_pascal, van_der_corput};
    let by_loop = |i: u32| {
        let (mut y, mut v, mut bits) = (0u32, 1u32 << 31, i);
        while bits != 0 {
            if bits & 1 != 0 {
                y ^= v;
            }
            bits >>= 1;
            v ^= v >> 1;
        }
        y
    };
    let mut k = 7u32;
    for _ in 0..100_000 {
        k = k.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
        assert_eq!(sobol_pascal(k), by_loop(k), "{k}");
    }
    let net = |pts: &[[u32; 2]]| {
        let m = pts.len().trailing_zeros();
        (0..=m).all(|a| {
            let mut seen = vec![false; pts.len()];
            pts.iter().all(|p| {
                let cx = if a == 0 { 0 } else { (p[0] >> (32 - a)) as usize };
                let cy = if a == m { 0 } else { (p[1] >> (32 - (m - a))) as usize };
                !std::mem::replace(&mut seen[(cy << a) | cx], true)
            })
        })
    };
    for m in 1..=10u32 {
        for block in [0u32, 1, 12_345, (u32::MAX >> m) - 1] {
            let idx = |j: u32| (block << m) | j;
            let plain: Vec<[u32; 2]> = (0..1 << m).map(|j| [van_der_corput(idx(j)), sobol_pascal(idx(j))]).collect();
            assert!(net(&plain), "m {m} block {block}");
            let scrambled: Vec<[u32; 2]> =
                plain.iter().map(|p| [owen_scramble(p[0], 0xdead_beef), owen_scramble(p[1], 0x1234_5678)]).collect();
            assert!(net(&scrambled), "scrambled, m {m} block {block}");
            let mut broken = scrambled.clone();
            broken[0][0] ^= 1 << 31;
            assert!(!net(&broken), "the control, m {m} block {block}");
        }
    }
}
