//! `table-gen screen-tile`: the screen tile of `bluegrid::pixel::ScreenSampler`.

use super::*;
use crate::analysis::screen::Edge;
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
    #[arg(long, default_value_t = 128)]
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
    /// Output folder.
    #[arg(long, default_value = "tables")]
    pub out_dir: PathBuf,
}

/// Salts of the keys and the training edges.
const KEYS: u64 = 0x2545_f491_4f6c_dd1d;
const EDGES: u64 = 0x9e6c_63d0_676a_9a99;

/// The optimised tile of `a`, its setup and the energies before and after.
pub fn optimise(a: &ScreenTileArgs, mut tick: impl FnMut()) -> Result<(Setup, Tile, f64, f64), String> {
    in_range("levels", a.levels, 1, crate::table::check::MAX_TILE_LEVELS)?;
    in_range("edges", a.edges, 8, 4096)?;
    in_range("sweeps", a.sweeps, 1, 64)?;
    if a.spp.is_empty() || a.spp.iter().any(|&s| !s.is_power_of_two() || s > 1024) {
        return Err(format!("--spp must list powers of two in 1..=1024, got {:?}", a.spp));
    }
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
    Ok((setup, st.tile, start, st.energy))
}

/// The table file of a tile.
pub fn encode(a: &ScreenTileArgs, setup: &Setup, tile: &Tile, start: f64, end: f64) -> Result<Vec<u8>, String> {
    let p = |name: &str, value: i64| Param { name: name.into(), value };
    let params = vec![
        p("levels", i64::from(tile.levels)),
        p("key_x", i64::from(setup.keys[0])),
        p("key_y", i64::from(setup.keys[1])),
        p("seed", a.seed as i64),
        p("edges", a.edges as i64),
        // The training energy after, in millionths of the hashed start's.
        p("energy_ppm", (end / start * 1e6).round() as i64),
    ];
    let side = 1u32 << tile.levels;
    let arrays = vec![Array::from_u16("order", vec![side, side], &tile.order())];
    format::encode(SamplerKind::Pixel, "screen", params, arrays).map_err(|e| e.to_string())
}

/// Runs `table-gen screen-tile`.
pub fn screen_tile(a: ScreenTileArgs) -> Result<(), String> {
    let path = a.out_dir.join("pixel-screen.bin");
    writable(&path)?;
    let nodes = zorder::node_count(a.levels.min(crate::table::check::MAX_TILE_LEVELS));
    let bar = bar(
        (nodes * a.sweeps.clamp(1, 64)) as u64,
        "{bar:30} {pos}/{len} node permutations (sweeps stop at one that changes none) [{elapsed}]",
    );
    let t = std::time::Instant::now();
    let (setup, tile, start, end) = optimise(&a, || bar.inc(1))?;
    bar.finish_and_clear();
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
    write_file(&path, encode(&a, &setup, &tile, start, end)?)?;
    println!("wrote {}", path.display());
    Ok(())
}
