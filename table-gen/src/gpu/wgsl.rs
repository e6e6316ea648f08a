//! WGSL modules of the LDBN tables and of ART's tile set: `table-gen wgsl
//! PROFILE`.
//!
//! An LDBN module holds the table's storage-buffer binding (t²/4 u32
//! words: the words of [`bluegrid::ldbn::gpu::GpuTable::words`], also
//! written by `table-gen wgsl --words`), the window struct in the layout
//! of [`bluegrid::ldbn::gpu::GpuWindow::words`], and functions that mirror
//! `GpuTable::offsets` and `GpuTable::point_f32` operation for operation.
//! The ART module does the same for [`bluegrid::art::gpu::GpuArt`]'s words
//! and its `progressive` and `uniform_point`. Every integer conversion to f32 in them is
//! exact and every f32 operation is an addition or a multiplication, which
//! WGSL and Vulkan round correctly, so the GPU gives the CPU's bits.
//!
//! The table is a buffer, not a `const` array: naga spills a `const` array
//! indexed at run time into a function-local copy, and lavapipe took more
//! than 300 s to compile that shader for a 4,096-word table.

use bluegrid::ldbn::gpu::{GpuTable, NOT_POW2};
use bluegrid::ldbn::Ldbn;
use std::fmt::Write as _;

/// The LDBN profiles with a WGSL module, by command-line name, and their
/// tables. `ldbn` is the default table, as in `table-gen points`.
pub const PROFILES: [&str; 6] =
    ["ldbn", "ldbn-balanced", "ldbn-balanced64", "ldbn-step", "ldbn-pushpull", "ldbn-lloydfpo"];

/// Every name `table-gen wgsl` takes: the LDBN profiles and ART's uniform
/// and progressive samplers (the shipped `art-lloydfpo` tile set).
pub const SAMPLERS: [&str; 8] = [
    "ldbn",
    "ldbn-balanced",
    "ldbn-balanced64",
    "ldbn-step",
    "ldbn-pushpull",
    "ldbn-lloydfpo",
    "art",
    "art-progressive",
];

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
        "ldbn-hashed" => "ldbn-hashed has no GPU path (its entries are hashed in 64-bit arithmetic)".into(),
        _ if name == "aa" || name.starts_with("aa-") => {
            format!("{name} has no GPU path yet (AA Patterns run in u64 fixed point)")
        }
        _ if is_art(name) => format!("{name} is not an LDBN table"),
        "art-adaptive" | "art-postopt" => {
            format!("{name} has no GPU path yet (it walks a density in f64; art and art-progressive have one)")
        }
        _ => format!("no GPU path for {name:?}; profiles with one: {}", PROFILES.join(", ")),
    })
}

/// The table's words, log₂ t and log₂ m: its [`GpuTable`] at the size its
/// t gives (shipped tables have t = 64 or 128).
pub fn table_words(l: &Ldbn<'_>) -> Result<(Vec<u32>, [u32; 2]), String> {
    fn of<const W: usize>(l: &Ldbn<'_>) -> Option<(Vec<u32>, [u32; 2])> {
        GpuTable::<W>::new(l).map(|g| (g.words().to_vec(), g.params()))
    }
    match l.table_size() {
        64 => of::<1024>(l),
        128 => of::<4096>(l),
        256 => of::<16384>(l),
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
    let words = if is_art(sampler) {
        art_words(&crate::samplers::art::Loaded::from_profile("lloydfpo")?)?
    } else {
        table_words(&profile_table(sampler)?)?.0
    };
    Ok(words.iter().flat_map(|w| w.to_le_bytes()).collect())
}

/// An ART tile set's storage buffer, in u32 words: its
/// [`bluegrid::art::gpu::GpuArt`] (the shipped tile sets have 64 IDs per
/// axis).
pub fn art_words(l: &crate::samplers::art::Loaded) -> Result<Vec<u32>, String> {
    use bluegrid::art::gpu::{words_for, GpuArt};
    let a = l.tiles()?;
    GpuArt::<{ words_for(64) }>::new(&a)
        .map(|g| g.words().to_vec())
        .ok_or_else(|| format!("no GPU form for a tile set of {} IDs per axis (it is built for 64)", a.ids_per_axis()))
}

/// Where a module binds its table: `@group(group) @binding(binding)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Binding {
    /// The bind group.
    pub group: u32,
    /// The binding in it.
    pub binding: u32,
}

/// The WGSL module of `sampler` (any of [`SAMPLERS`]) with its table at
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
    ldbn_module(sampler, at, command)
}

fn ldbn_module(profile: &str, at: Binding, command: &str) -> Result<String, String> {
    let l = profile_table(profile)?;
    let (words, [t_log2, m_log2]) = table_words(&l)?;
    let mut s = String::with_capacity(4096);
    let _ = write!(
        s,
        "\
// Generated by `{command}` (bluegrid {version}); do not edit.
//
// LDBN sampler `{profile}` (t = {t}, m = {m}): the infinite low-discrepancy
// blue-noise point set, one point per unit stratum of the u32 plane, as
// `bluegrid::ldbn::gpu::GpuTable::point_f32` computes it, bit for bit.
//
// Use:
//   let p: vec2<f32> = ldbn_point(window, i, j);   // point (i, j) in [0, 1)^2
// where `window` holds the eight u32 words of the Rust
// `bluegrid::ldbn::Window::gpu().words()` (a uniform or storage struct in
// the layout of `LdbnWindow` below). Make windows on the CPU: the
// reciprocal of a side that is not a power of two must be the correctly
// rounded one, which a GPU division does not promise. For sides that are
// powers of two 2^k, `log2` is k and `inv` is unused.
//
// The table is the storage buffer `ldbn_table` at @group({group})
// @binding({binding}): {n_words} u32 words, {n_bytes} bytes, the words of the
// Rust `bluegrid::ldbn::gpu::GpuTable::words()` or the file that
// `table-gen wgsl {profile} --words FILE` writes (little-endian). Stratum
// b = (y mod t)*t + (x mod t) is byte b mod 4 of word b / 4 (low byte
// first); its high nibble is the bit-reversed x offset digit, its low
// nibble the y digit. Bind it read-only.
@group({group}) @binding({binding}) var<storage, read> ldbn_table: array<u32, {n_words}>;

const LDBN_T_LOG2: u32 = {t_log2}u;
const LDBN_M_LOG2: u32 = {m_log2}u;

{window}
fn ldbn_word(k: u32) -> u32 {{
    return ldbn_table[k];
}}

// The offsets of stratum (x, y) as 0.32 fixed point: the table digits on
// top, the reversed bits of the chunk index below.
fn ldbn_offsets(x: u32, y: u32) -> vec2<u32> {{
    let t_mask = (1u << LDBN_T_LOG2) - 1u;
    let b = ((y & t_mask) << LDBN_T_LOG2) | (x & t_mask);
    let byte = (ldbn_word(b >> 2u) >> ((b & 3u) * 8u)) & 255u;
    let high = ~((1u << LDBN_M_LOG2) - 1u);
    return vec2<u32>(
        reverseBits(y & high) | ((byte >> 4u) << 28u),
        reverseBits(x & high) | ((byte & 15u) << 28u),
    );
}}

// Point (i, j) of the window in [0, 1)^2 (indices wrap at the sides).
fn ldbn_point(w: LdbnWindow, i: u32, j: u32) -> vec2<f32> {{
    let ii = i % w.size.x;
    let jj = j % w.size.y;
    let o = ldbn_offsets(w.origin.x + ii, w.origin.y + jj);
    return vec2<f32>(ldbn_axis(ii, o.x, w.log2.x, w.inv.x), ldbn_axis(jj, o.y, w.log2.y, w.inv.y));
}}
",
        version = env!("CARGO_PKG_VERSION"),
        t = 1u32 << t_log2,
        m = 1u32 << m_log2,
        n_words = words.len(),
        n_bytes = words.len() * 4,
        group = at.group,
        binding = at.binding,
        window = window_struct("LdbnWindow"),
    );
    s.push_str(&axis_fn("ldbn"));
    Ok(s)
}

/// ART's uniform and progressive samplers (Algorithm 5.2) for the tile set
/// `l`, mirroring `GpuArt`: u32 throughout, the u64 child orders read as
/// two words, and LDBN's exact f32 maps.
fn art_module(l: &crate::samplers::art::Loaded, at: Binding, command: &str) -> Result<String, String> {
    let n = l.kids.len() / 4;
    let words = art_words(l)?;
    let (kids, points) = (32, 32 + n);
    let order = points + 2 * n * n;
    let mut s = format!(
        "\
// Generated by `{command}` (bluegrid {version}); do not edit.
//
// ART (thesis ch. 5) on the shipped tile set `art-lloydfpo` ({n} IDs per
// axis), as `bluegrid::art::gpu::GpuArt` computes it, bit for bit:
//   let p = art_progressive(vec2<u32>(x, y), i);   // in [0, 1)^2
// is sample i of top-level tile (x, y) of the infinite Thue–Morse tiling
// (Algorithm 5.2; samples 0..16^k of a tile are its depth-k octave), and
//   let q = art_uniform(window, i, j);             // in [0, 1)^2
// is tile (i, j) of a window's uniform sampling (one sample per tile),
// mapped into the window's unit square. `window` holds the eight u32 words
// of the Rust `ArtWindow::gpu().words()`, made on the CPU (see the LDBN
// module: the same layout and the same exact map).
//
// The table is the storage buffer `art_table` at @group({group})
// @binding({binding}): {total} u32 words ({bytes} bytes, the file that
// `table-gen wgsl art-progressive --words FILE` writes, little-endian):
//   words [0, 32)            the 32x4 column-ID bytes, low byte first;
//   words [ART_KIDS, +N)     the N x 4 child column IDs, one word per ID;
//   words [ART_POINTS, +2N^2) the point of each ID pair row*N + col,
//                            (x, y) as 0.32 fixed point in the tile;
//   words [ART_ORDER, +2N^2) the child order of each pair as (low, high)
//                            words of a u64: rank r in nibble r, child cy*4 + cx.
@group({group}) @binding({binding}) var<storage, read> art_table: array<u32, {total}>;

const ART_N: u32 = {n}u;
const ART_KIDS: u32 = {kids}u;
const ART_POINTS: u32 = {points}u;
const ART_ORDER: u32 = {order}u;

fn art_byte(base: u32, k: u32) -> u32 {{
    return (art_table[base + (k >> 2u)] >> ((k & 3u) * 8u)) & 255u;
}}

// The ID of column (or row) x of the infinite tiling: two Thue–Morse
// parities and a lookup.
fn art_column_id(x: u32) -> u32 {{
    let q = x >> 5u;
    let p = 2u * (countOneBits((q - 1u) & (0xffffffffu >> 5u)) & 1u) + (countOneBits(q) & 1u);
    let id = art_byte(0u, 4u * (x & 31u) + p);
    return select(0u, id, id < ART_N);
}}

// The child cell (cy*4 + cx) of ID pair `pair` at rank r.
fn art_ranked(pair: u32, r: u32) -> u32 {{
    let s = 4u * (r & 15u);
    return (art_table[ART_ORDER + 2u * pair + (s >> 5u)] >> (s & 31u)) & 15u;
}}

// Sample i of top-level tile `tile` in the tile's [0, 1)^2, 0.32 fixed
// point: the base-16 digits of i pick ranked children downwards.
fn art_progressive_fixed(tile: vec2<u32>, index: u32) -> vec2<u32> {{
    var ids = vec2<u32>(art_column_id(tile.x), art_column_id(tile.y));
    var i = index;
    var shift = 0u;
    var pos = vec2<u32>(0u, 0u);
    loop {{
        if i == 0u {{
            break;
        }}
        let c = art_ranked(ids.y * ART_N + ids.x, i & 15u);
        ids = vec2<u32>(art_byte(ART_KIDS, 4u * ids.x + (c % 4u)), art_byte(ART_KIDS, 4u * ids.y + (c / 4u)));
        pos = pos | (vec2<u32>(c % 4u, c / 4u) << vec2<u32>(30u - shift));
        shift += 2u;
        i = i >> 4u;
    }}
    let pair = ids.y * ART_N + ids.x;
    let p = vec2<u32>(art_table[ART_POINTS + 2u * pair], art_table[ART_POINTS + 2u * pair + 1u]);
    return pos | (p >> vec2<u32>(shift));
}}

// As art_progressive_fixed, in [0, 1)^2: the top 24 bits, exactly.
fn art_progressive(tile: vec2<u32>, index: u32) -> vec2<f32> {{
    return vec2<f32>(art_progressive_fixed(tile, index) >> vec2<u32>(8u)) * 0x1p-24f;
}}

{window}
// Tile (i, j) of the window's uniform sampling (indices wrap at the sides).
fn art_uniform(w: ArtWindow, i: u32, j: u32) -> vec2<f32> {{
    let ii = i % w.size.x;
    let jj = j % w.size.y;
    let pair = art_column_id(w.origin.y + jj) * ART_N + art_column_id(w.origin.x + ii);
    let p = vec2<u32>(art_table[ART_POINTS + 2u * pair], art_table[ART_POINTS + 2u * pair + 1u]);
    return vec2<f32>(art_axis(ii, p.x, w.log2.x, w.inv.x), art_axis(jj, p.y, w.log2.y, w.inv.y));
}}
",
        version = env!("CARGO_PKG_VERSION"),
        total = words.len(),
        bytes = words.len() * 4,
        group = at.group,
        binding = at.binding,
        window = window_struct("ArtWindow"),
    );
    s.push_str(&axis_fn("art"));
    Ok(s)
}

/// The window struct, in the layout of `GpuWindow::words` (LDBN's and
/// ART's windows are the same eight words).
fn window_struct(name: &str) -> String {
    format!(
        "struct {name} {{
    origin: vec2<u32>,
    size: vec2<u32>,
    log2: vec2<u32>,
    inv: vec2<u32>,
}}
"
    )
}

/// The exact map of column d at 0.32 offset o of a window side, as
/// `GpuWindow` maps it: exact 24-bit fixed point for a side 2^k (k < 32),
/// else (d + o/2³²)·fl(1/side), kept below 1. One text for both modules.
fn axis_fn(prefix: &str) -> String {
    format!(
        "
// Column d at offset o on one axis: exact 24-bit fixed point for a side
// 2^k (k < 32), else (d + o / 2^32) * fl(1 / side), kept below 1 (log2 is
// {NOT_POW2} for a side that is not a power of two).
fn {prefix}_axis(d: u32, o: u32, log2: u32, inv: u32) -> f32 {{
    let scale = 0x1p-24f;
    if log2 < 24u {{
        return f32((d << (24u - log2)) | (o >> (8u + log2))) * scale;
    }}
    if log2 < {NOT_POW2}u {{
        return f32(d >> (log2 - 24u)) * scale;
    }}
    let v = (f32(d) + f32(o >> 8u) * scale) * bitcast<f32>(inv);
    let below_one = 0x1.fffffep-1f;
    return select(below_one, v, v < below_one);
}}
"
    )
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
