#![cfg(all(
    feature = "ldbn-balanced",
    feature = "ldbn-pushpull",
    feature = "ldbn-lloydfpo",
    feature = "aa-fpo",
    feature = "art-lloydfpo"
))]
//! Every public constructor and sampler at the extremes: origins at the
//! numeric limits and across the wrap, sizes 0, 1, 2, 3, m − 1, m, 2¹⁶, 2³¹
//! and the maximum, NaN/inf/subnormal floats, and short, exact and long
//! buffers. Output is in range, counts are exact, nothing is written past
//! the count, and golden hashes pin the bits, so the debug build (overflow
//! checks on) and the release build must agree.

mod common;

use bluegrid::aa::{AaWindow, FPO, HEADROOM, MAX_SIDE};
use bluegrid::art::{ArtWindow, FnDensity, ImageDensity, LLOYDFPO as ART};
use bluegrid::ldbn::{LdbnError, LdbnHashed, Rect, Window, BALANCED, LLOYDFPO, PUSHPULL};
use proptest::prelude::*;

const SENTINEL: [f32; 2] = [-7.0, -7.0];

/// Origins at both ends of u32 and across the wrap.
fn u32_origins() -> impl Strategy<Value = u32> {
    prop_oneof![Just(0u32), Just(1), Just(u32::MAX), Just(u32::MAX - 2), Just(1 << 31), any::<u32>()]
}

fn ldbn_sizes() -> impl Strategy<Value = u32> {
    prop_oneof![
        Just(1u32),
        Just(2),
        Just(3),
        Just(7),
        Just(8),
        Just(15),
        Just(16),
        Just(17),
        Just(1 << 16),
        Just(1 << 31),
        Just(u32::MAX),
        1u32..300
    ]
}

/// Fills `len` slots behind a sentinel tail and checks count, range and tail.
fn check_fill(len: usize, expect: usize, fill: impl FnOnce(&mut [[f32; 2]]) -> usize) -> Vec<[f32; 2]> {
    let mut buf = vec![SENTINEL; len + 3];
    let n = fill(&mut buf[..len]);
    assert_eq!(n, expect.min(len), "count");
    assert!(buf[..n].iter().all(|p| (0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1])), "range");
    assert!(buf[n..].iter().all(|p| *p == SENTINEL), "wrote past the count");
    buf.truncate(n);
    buf
}

proptest! {
    #![proptest_config(ProptestConfig { cases: common::cases(256), ..ProptestConfig::default() })]

    #[test]
    fn ldbn_windows_at_the_limits(x in u32_origins(), y in u32_origins(), size in ldbn_sizes(),
                                  height in ldbn_sizes(), seed in any::<u64>(), pick in 0usize..5) {
        // Square half the time, else W×H with any pairing of the sizes.
        let w = Window::new([x, y], [size, if seed % 2 == 0 { size } else { height }]).unwrap();
        let w = if seed % 3 == 0 { w.with_shift(seed) } else { w };
        let len = [0usize, 1, 31, 64, 1 << 12][pick];
        if !w.resolves_f32() {
            // A side above 2^24 strata: the f32 paths refuse, the exact ones serve.
            let wide = [size > 1 << 24, w.size()[1] > 1 << 24];
            for l in [BALANCED, PUSHPULL, LLOYDFPO] {
                prop_assert_eq!(l.fill(&w, &mut [[0.0; 2]; 4]), Err(LdbnError::TooFineForF32));
                let p = l.point_f32(&w, seed as u32, (seed >> 32) as u32);
                prop_assert_eq!([p[0].is_nan(), p[1].is_nan()], wide);
                let q = l.point_f64(&w, seed as u32, (seed >> 32) as u32);
                prop_assert!((0.0..1.0).contains(&q[0]) && (0.0..1.0).contains(&q[1]));
            }
            return Ok(());
        }
        for l in [BALANCED, PUSHPULL, LLOYDFPO] {
            let pts = check_fill(len, w.len().min(usize::MAX as u64) as usize, |b| l.fill(&w, b).unwrap());
            for (q, p) in pts.iter().enumerate() {
                let (i, j) = ((q as u64 % size as u64) as u32, (q as u64 / size as u64) as u32);
                prop_assert_eq!(*p, l.point_f32(&w, i, j));
            }
            // Random access anywhere, including indices past the window.
            for (i, j) in [(0, 0), (u32::MAX, u32::MAX), (size - 1, height / 2), (seed as u32, (seed >> 32) as u32)] {
                let p = l.point_f64(&w, i, j);
                prop_assert!((0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1]));
            }
        }
        let h = LdbnHashed::new(1 << (seed % 32), seed as u32).unwrap();
        check_fill(len, w.len().min(usize::MAX as u64) as usize, |b| h.fill(&w, b).unwrap());
    }

    #[test]
    fn ldbn_rects_of_any_float(vals in proptest::array::uniform4(prop_oneof![
        Just(f32::NAN), Just(f32::INFINITY), Just(f32::NEG_INFINITY), Just(f32::MAX), Just(f32::MIN),
        Just(f32::MIN_POSITIVE), Just(1e-45f32), Just(0.0f32), Just(-0.0f32), Just(16_777_216.0f32),
        -1e6f32..1e6f32, 1e-3f32..10.0f32
    ]), size in 1u32..70) {
        let w = Window::square([3, 9], size).unwrap();
        match Rect::new(vals[0], vals[1], vals[2], vals[3]) {
            Err(_) => prop_assert!(!(vals.iter().all(|v| v.is_finite()) && vals[2] > 0.0 && vals[3] > 0.0)
                || vals[0] as f64 + vals[2] as f64 > f32::MAX as f64 || vals[1] as f64 + vals[3] as f64 > f32::MAX as f64),
            Ok(r) => {
                let mut buf = vec![SENTINEL; (size * size) as usize + 2];
                if let Ok(n) = PUSHPULL.fill_rect(&w, &r, &mut buf[..(size * size) as usize]) {
                    prop_assert_eq!(n, (size * size) as usize);
                    for p in &buf[..n] {
                        prop_assert!(p[0] >= vals[0] && (p[0] as f64) < vals[0] as f64 + vals[2] as f64);
                        prop_assert!(p[1] >= vals[1] && (p[1] as f64) < vals[1] as f64 + vals[3] as f64);
                    }
                    prop_assert!(buf[n..].iter().all(|p| *p == SENTINEL));
                }
            }
        }
    }

    #[test]
    fn aa_windows_at_the_limits(ox in prop_oneof![Just(i64::MIN), Just(i64::MIN + HEADROOM), Just(-1i64), Just(0),
                                                  Just(i64::MAX - HEADROOM - 64), Just(i64::MAX), any::<i64>()],
                                oy in any::<i64>(),
                                side in prop_oneof![Just(0u64), Just(1), Just(2), Just(3), Just(64), Just(1 << 16), Just(1 << 30),
                                                   Just(MAX_SIDE), Just(MAX_SIDE + 1), Just(u64::MAX)],
                                len in 0usize..600) {
        // Tall windows of any height; widths up to 2¹⁶, since a row is
        // scanned across the whole width before its samples are emitted.
        let size = [side.min(1 << 16), side];
        match AaWindow::new([ox, oy], size) {
            Err(_) => prop_assert!(side == 0 || side > MAX_SIDE || ox.checked_sub(HEADROOM).is_none()
                || oy.checked_sub(HEADROOM).is_none()
                || ox.checked_add(size[0] as i64).and_then(|v| v.checked_add(HEADROOM)).is_none()
                || oy.checked_add(size[1] as i64).and_then(|v| v.checked_add(HEADROOM)).is_none()),
            Ok(w) => {
                // A short buffer returns at once even from a 2⁴⁰-wide window.
                let expect = if side <= 64 { FPO.count(&w) } else { usize::MAX };
                let pts = check_fill(len, expect, |b| FPO.fill_unit_f32(&w, b));
                let mut f64s = vec![[0.0f64; 2]; pts.len()];
                prop_assert_eq!(FPO.fill_unit_f64(&w, &mut f64s), pts.len());
            }
        }
    }

    #[test]
    fn art_windows_and_indices_at_the_limits(x in u32_origins(), y in u32_origins(),
                                             w in prop_oneof![Just(0u32), Just(1), Just(3), Just(1 << 24), Just((1 << 24) + 1), Just(1 << 31), Just(u32::MAX)],
                                             i in any::<u32>(), len in 0usize..300) {
        match ArtWindow::new([x, y], [w, 2]) {
            Err(_) => prop_assert!(w == 0 || w > 1 << 24),
            Ok(win) => {
                check_fill(len, win.tiles().min(usize::MAX as u64) as usize, |b| ART.fill_uniform(&win, b));
                check_fill(len, win.tiles().min(usize::MAX as u64) as usize, |b| ART.fill_uniform_periodic(&win, b));
            }
        }
        let p = ART.progressive([x, y], i);
        prop_assert!((0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1]));
        let pts = check_fill(len, len, |b| ART.fill_progressive([x, y], b));
        if let Some(last) = pts.last() {
            prop_assert_eq!(*last, ART.progressive([x, y], len as u32 - 1));
        }
    }

    #[test]
    fn art_densities_of_any_float(v in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(-1.0f64), Just(0.0f64),
                                                   Just(f64::MIN_POSITIVE), Just(5e-324f64), Just(1e30f64), 0.0f64..5000.0],
                                  bound in prop_oneof![Just(f64::NAN), Just(-3.0f64), Just(0.0f64), Just(1e300f64), 0.0f64..5000.0]) {
        let win = ArtWindow::new([7, 7], [2, 2]).unwrap();
        if let Ok(d) = FnDensity::new(move |_| v, bound) {
            let mut n = 0u64;
            if let Ok(k) = ART.adaptive(&win, &d, |p| {
                assert!((0.0..1.0).contains(&p[0]) && (0.0..1.0).contains(&p[1]));
                n += 1;
            }) {
                prop_assert_eq!(k, n);
            }
        }
        let px = [v as f32; 4];
        let mut mip = [0.0f32; 5];
        if let Ok(img) = ImageDensity::new(&px, 2, 2, bound, &mut mip) {
            let _ = ART.adaptive(&win, &img, |p| assert!(p[0] < 1.0 && p[1] < 1.0));
        }
    }
}

/// FNV-1a over the bits of a run of points.
fn hash(pts: &[[f32; 2]]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for p in pts {
        for v in p {
            for b in v.to_bits().to_le_bytes() {
                h = (h ^ b as u64).wrapping_mul(0x100_0000_01b3);
            }
        }
    }
    h
}

/// The same calls at the extremes give the same bits in every build: CI
/// runs this in debug (overflow checks on) and in release, against the same
/// constants.
#[test]
fn golden_hashes_at_the_extremes() {
    let mut buf = vec![[0.0f32; 2]; 4096];
    let mut all = Vec::new();
    for (origin, size) in [([u32::MAX - 20, u32::MAX], 64u32), ([1 << 31, 0], 63), ([0, 0], 1 << 24), ([5, 5], 3)] {
        let w = Window::square(origin, size).unwrap();
        let n = PUSHPULL.fill(&w, &mut buf).unwrap();
        all.push(hash(&buf[..n]));
        let n = LLOYDFPO.fill(&w.with_shift(9), &mut buf).unwrap();
        all.push(hash(&buf[..n]));
    }
    for origin in [[i64::MIN + HEADROOM, i64::MAX - HEADROOM - 300], [-(1 << 40), 1 << 50]] {
        let w = AaWindow::new(origin, [200, 200]).unwrap();
        let n = FPO.fill_unit_f32(&w, &mut buf);
        all.push(hash(&buf[..n]));
    }
    let w = ArtWindow::new([u32::MAX - 3, 77], [8, 8]).unwrap();
    let n = ART.fill_uniform(&w, &mut buf);
    all.push(hash(&buf[..n]));
    let n = ART.fill_progressive([u32::MAX, 0], &mut buf);
    all.push(hash(&buf[..n]));
    let total = all.iter().fold(0u64, |h, &v| (h ^ v).wrapping_mul(0x100_0000_01b3));
    assert_eq!(total, GOLDEN, "per call: {all:x?}");
}

/// Recorded from a release build; the debug build must give the same.
/// (Re-recorded three times: when unshifted LDBN windows with sides that
/// are not powers of two moved to the f32 map, only the 63 and 3 windows'
/// hashes changed; when the ART ranking was refined, only the progressive
/// fill's; when ART's uniform sampling took LDBN's map (its GPU form), only
/// the ART uniform fill's, 3a85541aefd138e9 to d49834eb324f852a; when ART
/// took its visit orders between octaves, only the progressive fill's, to
/// e3fd9f60abd65073; when every f32 map became exact (raised to its
/// stratum's edge), the shifted 64 window's, both 63 and 3 windows' and
/// the wide window's, now 2²⁴ (f32 refuses 2³¹); the unshifted
/// power-of-two, AA and ART hashes kept their bits.)
const GOLDEN: u64 = 0xdf27_93f4_cdb9_e9da;
