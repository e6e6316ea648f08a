//! Unit tests of the lookup paths.

/// The lookups agree with the loop for every index of every level.
#[test]
fn digits_by_lookup_equal_the_loop() {
    for levels in 1..=8 {
        for i in 0..1u32 << (2 * levels) {
            assert_eq!(super::digits(i, levels), super::digits_by_loop(i, levels), "i = {i}, L = {levels}");
        }
    }
}

/// The path over the shipped table shape, whose sizes are constants,
/// gives the bits of the general path: every level count, cached and
/// other pairs, frames, and grids up to the 2³² strata limit.
#[test]
#[cfg(feature = "ldbn-balanced")]
fn shipped_path_equals_the_general_path() {
    use super::PixelSampler;
    use crate::ldbn::BALANCED;
    let mut k = 12_345u32;
    let mut next = || {
        k = k.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
        k
    };
    for (size, spp) in [
        ([1920, 1080], 1),
        ([1920, 1080], 2),
        ([7, 3], 5),
        ([640, 480], 16),
        ([33, 65], 1000),
        ([1 << 16, 9], 1 << 16),
        ([(u32::MAX >> 4) + 1, 1], 256),
    ] {
        for frame in [0, 1, u64::MAX] {
            let s = PixelSampler::new(&BALANCED, size, spp, 0xdead_beef).unwrap().with_frame(frame);
            assert!(s.shipped.is_some());
            let general = PixelSampler { shipped: None, ..s };
            for _ in 0..2000 {
                let pixel = [next() % size[0], next() % size[1]];
                let (index, pair) = (next() % spp, next() % 7);
                assert_eq!(
                    s.sample_2d(pixel, index, pair),
                    general.sample_2d(pixel, index, pair),
                    "{size:?} spp {spp} {pixel:?} {index} {pair}"
                );
            }
            let last = [size[0] - 1, size[1] - 1];
            assert_eq!(s.sample_2d(last, spp - 1, 3), general.sample_2d(last, spp - 1, 3));
        }
    }
}

/// The 64 slot offsets of `ScreenSampler`: distinct, their nearest two
/// 0.119 tile sides apart on the torus, and no odd generator does better
/// (the control: generator 1, a diagonal line, is far worse).
#[test]
fn slot_offsets_are_the_best_rank1_lattice() {
    let min_distance = |pts: &[[u32; 2]]| -> f64 {
        let mut best = f64::MAX;
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[i + 1..] {
                let d = |u: u32, v: u32| {
                    let t = (u as f64 - v as f64).abs() / 64.0;
                    t.min(1.0 - t)
                };
                best = best.min(d(a[0], b[0]).hypot(d(a[1], b[1])));
            }
        }
        best
    };
    let shipped: [[u32; 2]; 64] = core::array::from_fn(|s| super::screen::lattice(s as u32));
    let d = min_distance(&shipped);
    assert!(d > 0.1189, "{d}");
    for g in (1..64u32).step_by(2) {
        let other: [[u32; 2]; 64] = core::array::from_fn(|s| [s as u32, (s as u32 * g) & 63]);
        assert!(min_distance(&other) <= d + 1e-12, "generator {g} beats 19");
    }
    let diagonal: [[u32; 2]; 64] = core::array::from_fn(|s| [s as u32, s as u32]);
    assert!(min_distance(&diagonal) < 0.5 * d);
}
