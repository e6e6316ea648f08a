//! `table-gen screen-tile`: the screen tile of `bluegrid::pixel::ScreenSampler`.

use super::*;
use crate::analysis::screen::Edge;
use crate::optimise::ranks::{self, FirstSetup, FirstState, Kind};
use crate::optimise::zorder::{self, Setup, State, Tile};
use crate::table::format::{self, Array, Param, SamplerKind};

/// Arguments of `table-gen screen-tile`.
#[derive(clap::Args)]
pub struct ScreenTileArgs {
    /// L: the tile is 2^L pixels a side (1..=8).
    #[arg(long, default_value_t = 6)]
    pub levels: u32,
    /// Training edges (8..=4096), drawn from the seed (never the edges
    /// `screen-error` measures with).
    #[arg(long, default_value_t = 512)]
    pub edges: usize,
    /// Sample counts trained for, comma-separated powers of two ≤ 1024; each
    /// weighs the same.
    #[arg(long, value_delimiter = ',', default_values_t = [1u32, 4, 16, 64])]
    pub spp: Vec<u32>,
    /// Most sweeps over the tile's nodes (1..=64); stops early at a sweep
    /// that changes none.
    #[arg(long, default_value_t = 8)]
    pub sweeps: usize,
    /// Seed: the start's hashed permutations, the scramble keys, the edges.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// R: a progressive sampler's pixel owns 2^R samples (1..=8), and the
    /// first-sample keys are optimised for every prefix 2^q < 2^R.
    #[arg(long, default_value_t = 6)]
    pub first_bits: u32,
    /// Training edges of the first-sample keys (8..=8192).
    #[arg(long, default_value_t = 2048)]
    pub first_edges: usize,
    /// Most sweeps over the pixels' first-sample keys (1..=64).
    #[arg(long, default_value_t = 6)]
    pub first_sweeps: usize,
    /// b: a fixed 1-spp sampler flips the top b bits of each coordinate
    /// by its tile pixel's shift (1..=4), optimised at 1 spp.
    #[arg(long, default_value_t = 4)]
    pub one_bits: u32,
    /// Training edges of the 1-spp shifts (8..=8192).
    #[arg(long, default_value_t = 4096)]
    pub one_edges: usize,
    /// Most sweeps over the pixels' 1-spp shifts (1..=64).
    #[arg(long, default_value_t = 6)]
    pub one_sweeps: usize,
    /// Output folder.
    #[arg(long, default_value = "tables")]
    pub out_dir: PathBuf,
}

/// Salts of the keys and the training edges.
const KEYS: u64 = 0x2545_f491_4f6c_dd1d;
const EDGES: u64 = 0x9e6c_63d0_676a_9a99;
const FIRST_EDGES: u64 = 0x3f84_d5b5_b547_0917;
const FIRST_START: u64 = 0x7137_4491_23ef_65cd;
const ONE_EDGES: u64 = 0xb5c0_fbcf_ec4d_3b2f;

/// An optimised tile: its setup, node permutations and the training
/// energies before and after.
pub struct Made {
    /// What was minimised.
    pub setup: Setup,
    /// The node permutations.
    pub tile: Tile,
    /// The hashed start's energy.
    pub start: f64,
    /// The energy after.
    pub end: f64,
    /// The first-sample keys (row-major).
    pub first: Vec<u8>,
    /// Their training energy, hashed start and after.
    pub first_energy: [f64; 2],
    /// The 1-spp shifts (row-major).
    pub one: Vec<u8>,
    /// Their training energy, unshifted start and after.
    pub one_energy: [f64; 2],
}

/// `a`'s numbers in their ranges.
fn check_args(a: &ScreenTileArgs) -> Result<(), String> {
    in_range("levels", a.levels, 1, crate::table::check::MAX_TILE_LEVELS)?;
    in_range("edges", a.edges, 8, 4096)?;
    in_range("sweeps", a.sweeps, 1, 64)?;
    in_range("first-bits", a.first_bits, 1, 8)?;
    in_range("first-edges", a.first_edges, 8, 8192)?;
    in_range("first-sweeps", a.first_sweeps, 1, 64)?;
    in_range("one-bits", a.one_bits, 1, 4)?;
    in_range("one-edges", a.one_edges, 8, 8192)?;
    in_range("one-sweeps", a.one_sweeps, 1, 64)?;
    if a.spp.is_empty() || a.spp.iter().any(|&s| !s.is_power_of_two() || s > 1024) {
        return Err(format!("--spp must list powers of two in 1..=1024, got {:?}", a.spp));
    }
    Ok(())
}

/// The optimised tile of `a`.
pub fn optimise(a: &ScreenTileArgs, mut tick: impl FnMut()) -> Result<Made, String> {
    check_args(a)?;
    let k = bluegrid::parts::splitmix64(a.seed ^ KEYS);
    let setup = Setup {
        levels: a.levels,
        spps: a.spp.clone(),
        edges: Edge::random(a.edges, a.seed ^ EDGES),
        keys: [k as u32, (k >> 32) as u32],
    };
    let mut st = State::new(&setup, Tile::hashed(a.levels, a.seed));
    let start = st.energy;
    for _ in 0..a.sweeps {
        if st.sweep(&mut tick) == 0 {
            break;
        }
    }
    let kept = st.energy;
    st.rebuild();
    if (kept - st.energy).abs() > 1e-6 * st.energy.abs() {
        return Err(format!("the kept energy {kept} drifted from the rebuilt {}", st.energy));
    }
    let end = st.energy;
    let first = FirstSetup {
        kind: Kind::Keys,
        rank_bits: a.first_bits,
        order: st.tile.order(),
        side: 1 << a.levels,
        edges: Edge::random(a.first_edges, a.seed ^ FIRST_EDGES),
        keys: setup.keys,
    };
    let start_keys = ranks::hashed(first.side * first.side, a.first_bits, a.seed ^ FIRST_START);
    let (first, first_energy) = descend("first keys'", first, start_keys, a.first_sweeps, &mut tick)?;
    let one = FirstSetup {
        kind: Kind::Shifts(a.one_bits),
        rank_bits: 0,
        order: st.tile.order(),
        side: 1 << a.levels,
        edges: Edge::random(a.one_edges, a.seed ^ ONE_EDGES),
        keys: setup.keys,
    };
    let unshifted = vec![0; one.side * one.side];
    let (one, one_energy) = descend("1-spp shifts'", one, unshifted, a.one_sweeps, &mut tick)?;
    Ok(Made { setup, tile: st.tile, start, end, first, first_energy, one, one_energy })
}

/// The per-pixel choices of `setup` from `start` after at most `sweeps`
/// sweeps, and their energies before and after.
fn descend(
    what: &str,
    setup: FirstSetup,
    start: Vec<u8>,
    sweeps: usize,
    tick: &mut impl FnMut(),
) -> Result<(Vec<u8>, [f64; 2]), String> {
    let mut st = FirstState::new(setup, start);
    let start = st.energy;
    for _ in 0..sweeps {
        if st.sweep(&mut *tick) == 0 {
            break;
        }
    }
    let kept = st.energy;
    st.rebuild();
    if (kept - st.energy).abs() > 1e-6 * st.energy.abs() {
        return Err(format!("the {what} kept energy {kept} drifted from the rebuilt {}", st.energy));
    }
    Ok((st.ranks, [start, st.energy]))
}

/// The table file of a tile.
pub fn encode(a: &ScreenTileArgs, made: &Made) -> Result<Vec<u8>, String> {
    let Made { setup, tile, start, end, first, first_energy, one, one_energy } = made;
    let p = |name: &str, value: i64| Param { name: name.into(), value };
    let params = vec![
        p("levels", i64::from(tile.levels)),
        p("key_x", i64::from(setup.keys[0])),
        p("key_y", i64::from(setup.keys[1])),
        p("seed", a.seed as i64),
        p("edges", a.edges as i64),
        // The training energy after, in millionths of the hashed start's.
        p("energy_ppm", (end / start * 1e6).round() as i64),
        p("first_bits", i64::from(a.first_bits)),
        p("first_edges", a.first_edges as i64),
        p("first_energy_ppm", (first_energy[1] / first_energy[0] * 1e6).round() as i64),
        p("one_bits", i64::from(a.one_bits)),
        p("one_edges", a.one_edges as i64),
        p("one_energy_ppm", (one_energy[1] / one_energy[0] * 1e6).round() as i64),
    ];
    let side = 1u32 << tile.levels;
    let arrays = vec![
        Array::from_u16("order", vec![side, side], &tile.order()),
        Array::from_u8("first", vec![side, side], first),
        Array::from_u8("one", vec![side, side], one),
    ];
    format::encode(SamplerKind::Pixel, "screen", params, arrays).map_err(|e| e.to_string())
}

/// Runs `table-gen screen-tile`.
pub fn screen_tile(a: ScreenTileArgs) -> Result<(), String> {
    check_args(&a)?;
    let path = a.out_dir.join("pixel-screen.bin");
    writable(&path)?;
    let levels = a.levels.min(crate::table::check::MAX_TILE_LEVELS);
    let bar = bar(
        (zorder::node_count(levels) * a.sweeps.clamp(1, 64)
            + (1 << (2 * levels)) * (a.first_sweeps.clamp(1, 64) + a.one_sweeps.clamp(1, 64))) as u64,
        "{bar:30} {pos}/{len} node permutations, then pixels' first samples and 1-spp shifts (sweeps stop at one that changes none) [{elapsed}]",
    );
    let t = std::time::Instant::now();
    let made = optimise(&a, || bar.inc(1))?;
    bar.finish_and_clear();
    let (start, end) = (made.start, made.end);
    eprintln!(
        "{0}×{0} tile, {1} edges at {2:?} spp: training energy {3:.4} → {4:.4} ({5:.1}% of ZSobol's hashed start; {6:.1} s)",
        1u32 << a.levels,
        a.edges,
        a.spp,
        start,
        end,
        100.0 * end / start,
        t.elapsed().as_secs_f64()
    );
    let [fs, fe] = made.first_energy;
    eprintln!(
        "first-sample keys for 2^{} spp, {} edges: training energy {fs:.4} → {fe:.4} ({:.1}% of the hashed start)",
        a.first_bits,
        a.first_edges,
        100.0 * fe / fs
    );
    let [os, oe] = made.one_energy;
    eprintln!(
        "1-spp shifts of {} bits, {} edges: training energy {os:.4} → {oe:.4} ({:.1}% of the unshifted start)",
        a.one_bits,
        a.one_edges,
        100.0 * oe / os
    );
    write_file(&path, encode(&a, &made)?)?;
    println!("wrote {}", path.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::screen::{screen_error, Screen, ZSobol};
    use bluegrid::pixel::{Dim, ScreenSampler, ScreenTile};

    fn args(levels: u32) -> ScreenTileArgs {
        ScreenTileArgs {
            levels,
            edges: 8,
            spp: vec![1, 4],
            sweeps: 1,
            seed: 3,
            first_bits: 3,
            first_edges: 8,
            first_sweeps: 1,
            one_bits: 2,
            one_edges: 8,
            one_sweeps: 1,
            out_dir: PathBuf::from("unused"),
        }
    }

    /// The runtime's coarse values are the optimiser's: over one tile's
    /// worth of pixels at 1 spp, the top 2L bits of the runtime's samples
    /// are, as a multiset, the optimiser's points of the tile's local
    /// indices. The control: the optimiser's points under other keys
    /// differ.
    #[test]
    fn the_runtime_reads_the_values_the_optimiser_priced() {
        let made = optimise(&args(3), || {}).unwrap();
        let order = made.tile.order();
        let tile = ScreenTile::new(3, &order, made.setup.keys).unwrap();
        let s = ScreenSampler::new(&tile, [8, 8], 1, 17).unwrap().with_frame(2);
        let top = |p: [u32; 2]| [p[0] >> 26, p[1] >> 26];
        let mut runtime: Vec<[u32; 2]> =
            (0..64u32).map(|k| top(s.start([k % 8, k / 8], 0).unwrap().get_2d_fixed(Dim::ALL[4]))).collect();
        runtime.sort_unstable();
        let priced = |keys: [u32; 2]| {
            let mut v: Vec<[u32; 2]> = order.iter().map(|&lo| top(zorder::point(u32::from(lo), keys))).collect();
            v.sort_unstable();
            v
        };
        assert_eq!(runtime, priced(made.setup.keys));
        assert_ne!(runtime, priced([made.setup.keys[0] ^ 1, made.setup.keys[1] ^ 1]), "the control matched");
    }

    /// The shipped tile's Morton structure is what makes the error blue:
    /// the same points in row-major order (a bijection, not a hierarchy)
    /// lose to ZSobol at 4 spp, where the shipped order beats it, in pair 0
    /// and in pairs 1, 7 and 31.
    #[test]
    fn a_row_major_order_over_the_same_points_loses_to_zsobol() {
        let Some(shipped) = crate::samplers::profiles::screen_tile("pixel-screen") else {
            panic!("tables/pixel-screen.bin is missing");
        };
        let levels = shipped.levels();
        let side = 1u32 << levels;
        let n = (side * side) as usize;
        let row_major: Vec<u16> = (0..n as u16).collect();
        let keys = [0x1234_5678, 0x9abc_def1];
        let flat = ScreenTile::new(levels, &row_major, keys).unwrap();
        let (grid, spp) = ([128, 128], 4);
        let edges = Edge::random(8, 1);
        let z = screen_error(&ZSobol::new(grid, spp, 1), grid, spp, &edges).blur2;
        let good = Screen { sampler: ScreenSampler::new(&shipped, grid, spp, 1).unwrap(), dim: Dim::ALL[0] };
        let bad = Screen { sampler: ScreenSampler::new(&flat, grid, spp, 1).unwrap(), dim: Dim::ALL[0] };
        let (g, b) = (screen_error(&good, grid, spp, &edges).blur2, screen_error(&bad, grid, spp, &edges).blur2);
        assert!(g < z, "shipped {g} against ZSobol {z}");
        // Every pair reads the tile at its own offset: each is as blue.
        for d in [1, 7, 31] {
            let pair = Screen { sampler: ScreenSampler::new(&shipped, grid, spp, 1).unwrap(), dim: Dim::ALL[d] };
            let p = screen_error(&pair, grid, spp, &edges).blur2;
            assert!(p < z, "pair {d}: {p} against ZSobol {z}");
        }
        assert!(b > z, "the control: row-major {b} against ZSobol {z}");
    }

    /// The shipped 1-spp shifts are what puts 1 spp below Heitz et al.
    /// 2019's table made for 1 spp: the shipped tile is below it, and the
    /// same tile without its shifts (the control) is above it.
    #[test]
    fn the_one_spp_shifts_beat_heitz_and_the_unshifted_tile_does_not() {
        use crate::analysis::screen::Heitz;
        let Some(shipped) = crate::samplers::profiles::screen_tile("pixel-screen") else {
            panic!("tables/pixel-screen.bin is missing");
        };
        let levels = shipped.levels();
        let n = 1usize << (2 * levels);
        let order: Vec<u16> =
            (0..n).map(|c| shipped.local(c as u32 % (1 << levels), c as u32 >> levels) as u16).collect();
        let bare = ScreenTile::new(levels, &order, shipped.keys()).unwrap();
        let (grid, edges) = ([128, 128], Edge::random(16, 1));
        let blur = |t: &ScreenTile<'_>| {
            let s = Screen { sampler: ScreenSampler::new(t, grid, 1, 1).unwrap(), dim: Dim::ALL[0] };
            screen_error(&s, grid, 1, &edges).blur2
        };
        let heitz = screen_error(&Heitz::new(1).unwrap(), grid, 1, &edges).blur2;
        let (good, bad) = (blur(&shipped), blur(&bare));
        assert!(shipped.one_bits() > 0 && good < heitz, "shipped {good} against Heitz {heitz}");
        assert!(bad > heitz, "the control: unshifted {bad} against Heitz {heitz}");
    }
}
