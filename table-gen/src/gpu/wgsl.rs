//! WGSL modules of the LDBN tables, of ART's tile set and of the AA
//! Patterns: `table-gen wgsl PROFILE`.
//!
//! An LDBN module holds the table's storage-buffer binding (t²/4 u32
//! words: the words of [`bluegrid::ldbn::gpu::GpuTable::words`], also
//! written by `table-gen wgsl --words`), the window struct in the layout
//! of [`bluegrid::ldbn::gpu::GpuWindow::words`], and functions that mirror
//! `GpuTable::offsets` and `GpuTable::point_f32` operation for operation.
//! The ART module does the same for [`bluegrid::art::gpu::GpuArt`]'s words
//! and its `progressive` and `uniform_point`, and an AA module for
//! [`bluegrid::aa::gpu::GpuAa`]'s words and its `sample`, `window_rel` and
//! `window_point`. Every integer conversion to f32 in them is
//! exact and every f32 operation is an addition or a multiplication, which
//! WGSL and Vulkan round correctly, so the GPU gives the CPU's bits.
//!
//! The table is a buffer, not a `const` array: naga spills a `const` array
//! indexed at run time into a function-local copy, and lavapipe took more
//! than 300 s to compile that shader for a 4,096-word table.

use bluegrid::ldbn::gpu::{GpuTable, NOT_POW2};
use bluegrid::ldbn::Ldbn;

mod prelude;
use prelude::{aa_module, art_module, hashed_module, ldbn_module, screen_module};

/// The LDBN profiles with a WGSL module, by command-line name: `ldbn`
/// (the default table, as in `table-gen points`) and every LDBN profile.
pub fn profiles() -> Vec<&'static str> {
    crate::samplers::ldbn_profiles()
}

/// Every name `table-gen wgsl` takes: the LDBN profiles, the table-free
/// `ldbn-hashed` (chunks of 16, as `table-gen points` samples it), ART's uniform
/// and progressive samplers (the shipped `art-lloydfpo` tile set) and every
/// AA sampler (the plain pattern and each table).
pub fn samplers() -> Vec<&'static str> {
    let mut v = profiles();
    v.insert(1, HASHED);
    v.extend(["art", "art-progressive"]);
    v.extend(crate::samplers::aa_samplers());
    v
}

/// The table-free LDBN sampler.
pub const HASHED: &str = "ldbn-hashed";

/// The pixel sampler `bluegrid::pixel::ScreenSampler` (a module of its own:
/// its samples are per pixel, not a point set, so `gpu-points` and
/// [`samplers`] leave it out; `table-gen wgsl pixel-screen` writes it).
pub const SCREEN: &str = "pixel-screen";

/// The shipped screen tile, read from `tables/pixel-screen.bin`.
pub fn screen_tile() -> Result<bluegrid::pixel::ScreenTile<'static>, String> {
    crate::samplers::profiles::screen_tile(SCREEN).ok_or_else(|| "tables/pixel-screen.bin is missing".to_string())
}

/// The screen tile's storage buffer, in u32 words.
pub fn screen_words(tile: &bluegrid::pixel::ScreenTile<'_>) -> Vec<u32> {
    (0..tile.gpu_words()).map(|k| tile.gpu_word(k)).collect()
}

/// Whether `sampler` is an AA sampler (every one has a GPU path).
pub fn is_aa(sampler: &str) -> bool {
    crate::samplers::aa_samplers().contains(&sampler)
}

/// Whether `sampler` is one of ART's two GPU samplers (one module serves
/// both).
pub fn is_art(sampler: &str) -> bool {
    sampler == "art" || sampler == "art-progressive"
}

/// The table of an LDBN profile with a GPU form, or why there is none.
pub fn profile_table(name: &str) -> Result<Ldbn<'static>, String> {
    if let Some(t) = crate::samplers::ldbn_table(name) {
        return Ok(t);
    }
    Err(match name {
        HASHED => format!("{HASHED} has no table"),
        _ if is_art(name) || is_aa(name) => format!("{name} is not an LDBN table"),
        "art-adaptive" | "art-postopt" => {
            format!("{name} has no GPU path yet (it walks a density in f64; art and art-progressive have one)")
        }
        "art-multiclass" => {
            format!("{name} has no GPU path yet (its 16-bit class locations have no module; art has one)")
        }
        _ => format!("no GPU path for {name:?}; samplers with one: {}", samplers().join(", ")),
    })
}

/// The table's words, log₂ t and log₂ m: its [`GpuTable`] at the size its
/// t gives (every table size `table-gen ldbn` makes, 16 to 512).
pub fn table_words(l: &Ldbn<'_>) -> Result<(Vec<u32>, [u32; 2]), String> {
    fn of<const W: usize>(l: &Ldbn<'_>) -> Option<(Vec<u32>, [u32; 2])> {
        GpuTable::<W>::new(l).map(|g| (g.words().to_vec(), g.params()))
    }
    match l.table_size() {
        16 => of::<64>(l),
        32 => of::<256>(l),
        64 => of::<1024>(l),
        128 => of::<4096>(l),
        256 => of::<16384>(l),
        512 => of::<65536>(l),
        _ => None,
    }
    .ok_or_else(|| format!("no GPU form for a table of t = {}", l.table_size()))
}

/// WebGPU's guaranteed bind groups (`maxBindGroups`) and binding numbers
/// (`maxBindingsPerBindGroup`).
pub const MAX_GROUPS: u32 = 4;
/// See [`MAX_GROUPS`].
pub const MAX_BINDING: u32 = 1000;

/// The table's words as the storage buffer holds them (little-endian).
pub fn table_bytes(sampler: &str) -> Result<Vec<u8>, String> {
    let words = if sampler == HASHED {
        Vec::new()
    } else if sampler == SCREEN {
        screen_words(&screen_tile()?)
    } else if is_art(sampler) {
        art_words(&crate::samplers::art::Loaded::from_profile("lloydfpo")?)?
    } else if is_aa(sampler) {
        crate::samplers::with_aa(sampler, |aa| Ok(aa_words(aa)))?
    } else {
        table_words(&profile_table(sampler)?)?.0
    };
    Ok(words.iter().flat_map(|w| w.to_le_bytes()).collect())
}

/// An ART tile set's storage buffer, in u32 words: the words of its
/// [`bluegrid::art::gpu::GpuArt`].
pub fn art_words(l: &crate::samplers::art::Loaded) -> Result<Vec<u32>, String> {
    let a = l.tiles()?;
    Ok((0..bluegrid::art::gpu::words_for(&a)).map(|k| bluegrid::art::gpu::word(&a, k)).collect())
}

/// An AA pattern's storage buffer, in u32 words: the words of its
/// [`bluegrid::aa::gpu::GpuAa`].
pub fn aa_words(aa: &bluegrid::aa::Aa<'_>) -> Vec<u32> {
    (0..bluegrid::aa::gpu::words_for(aa)).map(|k| bluegrid::aa::gpu::word(aa, k)).collect()
}

/// Where a module binds its table: `@group(group) @binding(binding)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Binding {
    /// The bind group.
    pub group: u32,
    /// The binding in it.
    pub binding: u32,
}

/// The WGSL module of `sampler` (any of [`samplers`]) with its table at
/// `at`, its first line naming `command`.
pub fn module(sampler: &str, at: Binding, command: &str) -> Result<String, String> {
    if at.group >= MAX_GROUPS || at.binding >= MAX_BINDING {
        return Err(format!(
            "--group must be below {MAX_GROUPS} and --binding below {MAX_BINDING} (WebGPU's limits), got {} and {}",
            at.group, at.binding
        ));
    }
    if is_art(sampler) {
        let l = crate::samplers::art::Loaded::from_profile("lloydfpo")?;
        return art_module(&l, at, command);
    }
    if is_aa(sampler) {
        return crate::samplers::with_aa(sampler, |aa| Ok(aa_module(sampler, aa, at, command)));
    }
    if sampler == HASHED {
        return Ok(hashed_module(command));
    }
    if sampler == SCREEN {
        return Ok(screen_module(&screen_tile()?, at, command));
    }
    ldbn_module(sampler, at, command)
}

/// Parses and validates WGSL with naga, as a driver would before running
/// it; the error in one line.
pub fn validate(source: &str) -> Result<(), String> {
    let module = naga::front::wgsl::parse_str(source)
        .map_err(|e| format!("WGSL does not parse: {}", e.emit_to_string(source).replace('\n', " ")))?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .map_err(|e| format!("WGSL does not validate: {}", e.emit_to_string(source).replace('\n', " ")))?;
    Ok(())
}
