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
use std::fmt::Write as _;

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
        _ => format!("no GPU path for {name:?}; profiles with one: {}", profiles().join(", ")),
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

/// The table-free LDBN sampler at chunks of 16 (`LdbnHashed::new(16,
/// seed)`), mirroring `LdbnHashed::gpu_point_f32`: a 32-bit hash, an
/// odd-multiplier bijection per chunk and LDBN's exact map; no buffer.
fn hashed_module(command: &str) -> String {
    let mut s = format!(
        "\
// Generated by `{command}` (bluegrid {version}); do not edit.
//
// LDBN without a table (`ldbn-hashed`, chunks of m = 16): every chunk of
// 16 strata along a column and along a row is permuted by a bijection
// drawn from a 32-bit hash of (column or row, chunk, seed), as the Rust
// `bluegrid::ldbn::LdbnHashed::new(16, seed).gpu_point_f32` computes it,
// bit for bit. Low discrepancy with no table and no buffer at all; no
// spectral control.
//   let p = ldbn_hashed_point(window, seed, i, j);   // in [0, 1)^2
// where `window` holds the eight u32 words of the Rust
// `bluegrid::ldbn::Window::gpu().words()`, as for the tabled LDBN modules.

const LDBN_HASHED_M_LOG2: u32 = 4u;

{window}
fn ldbn_hash(x: u32) -> u32 {{
    var v = x ^ (x >> 16u);
    v = v * 0x7feb352du;
    v = v ^ (v >> 15u);
    v = v * 0x846ca68bu;
    return v ^ (v >> 16u);
}}

// A bijection of the values below mask + 1, chosen by h.
fn ldbn_permute(i: u32, h: u32, mask: u32) -> u32 {{
    let a = (((i ^ h) & mask) * ((h >> 8u) | 1u)) & mask;
    return (((a ^ (h >> 16u)) & mask) * ((h >> 24u) | 1u)) & mask;
}}

fn ldbn_hashed_offsets(x: u32, y: u32, seed: u32) -> vec2<u32> {{
    let mask = (1u << LDBN_HASHED_M_LOG2) - 1u;
    let hy = ldbn_hash(ldbn_hash(x ^ seed) + (y >> LDBN_HASHED_M_LOG2));
    let hx = ldbn_hash(ldbn_hash(y ^ seed ^ 0xa5a5a5a5u) + (x >> LDBN_HASHED_M_LOG2));
    let lx = ldbn_permute(x & mask, hx, mask);
    let ly = ldbn_permute(y & mask, hy, mask);
    return vec2<u32>(reverseBits((y & ~mask) | ly), reverseBits((x & ~mask) | lx));
}}

// Point (i, j) of the window in [0, 1)^2 (indices wrap at the sides).
fn ldbn_hashed_point(w: LdbnWindow, seed: u32, i: u32, j: u32) -> vec2<f32> {{
    let ii = i % w.size.x;
    let jj = j % w.size.y;
    let o = ldbn_hashed_offsets(w.origin.x + ii, w.origin.y + jj, seed);
    return vec2<f32>(ldbn_axis(ii, o.x, w.log2.x, w.inv.x), ldbn_axis(jj, o.y, w.log2.y, w.inv.y));
}}
",
        version = env!("CARGO_PKG_VERSION"),
        window = window_struct("LdbnWindow"),
    );
    s.push_str(&axis_fn("ldbn"));
    s
}

/// ART's uniform and progressive samplers (Algorithm 5.2) for the tile set
/// `l`, mirroring `GpuArt`: u32 throughout, the u64 child orders read as
/// two words, and LDBN's exact f32 maps.
fn art_module(l: &crate::samplers::art::Loaded, at: Binding, command: &str) -> Result<String, String> {
    let n = l.kids.len() / 4;
    let words = art_words(l)?;
    let (kids, points) = (32, 32 + n);
    let order = points + 2 * n * n;
    let levels = l.visit.len() / (n * n);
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
//                            words of a u64: rank r in nibble r, child cy*4 + cx;
//   words [ART_ORDER + 2N^2, +2LN^2) the L = ART_LEVELS visit orders between
//                            octaves the same way, order l of pair p at
//                            2(l*N^2 + p); a sample whose top digit is j walks
//                            order min(j, L) - 1.
@group({group}) @binding({binding}) var<storage, read> art_table: array<u32, {total}>;

const ART_N: u32 = {n}u;
const ART_KIDS: u32 = {kids}u;
const ART_POINTS: u32 = {points}u;
const ART_ORDER: u32 = {order}u;
const ART_LEVELS: u32 = {levels}u;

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

// The child cell (cy*4 + cx) of ID pair `pair` at rank r of the orders at
// word `table` (ART_ORDER, or a visit order's words).
fn art_ranked(table: u32, pair: u32, r: u32) -> u32 {{
    let s = 4u * (r & 15u);
    return (art_table[table + 2u * pair + (s >> 5u)] >> (s & 31u)) & 15u;
}}

// Sample i of top-level tile `tile` in the tile's [0, 1)^2, 0.32 fixed
// point: the base-16 digits of i pick children downwards, by visit rank
// below the most significant digit and by child rank at it.
fn art_progressive_fixed(tile: vec2<u32>, index: u32) -> vec2<u32> {{
    var ids = vec2<u32>(art_column_id(tile.x), art_column_id(tile.y));
    var i = index;
    var shift = 0u;
    var pos = vec2<u32>(0u, 0u);
    // The top digit j of the index picks the visit order of the others.
    let j = index >> (firstLeadingBit(index | 1u) & ~3u);
    let visit = ART_ORDER + 2u * ART_N * ART_N * min(j, ART_LEVELS);
    loop {{
        if i == 0u {{
            break;
        }}
        let digit = i & 15u;
        i = i >> 4u;
        let c = art_ranked(select(visit, ART_ORDER, i == 0u), ids.y * ART_N + ids.x, digit);
        ids = vec2<u32>(art_byte(ART_KIDS, 4u * ids.x + (c % 4u)), art_byte(ART_KIDS, 4u * ids.y + (c / 4u)));
        pos = pos | (vec2<u32>(c % 4u, c / 4u) << vec2<u32>(30u - shift));
        shift += 2u;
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

/// The AA pattern `aa` (sampler `name`), mirroring `GpuAa`: the 64-bit
/// indices in two u32 words with a 16-bit-limb product, the buckets and
/// displacements from the buffer, and the exact f32 map of
/// `Aa::fill_unit_f32`.
fn aa_module(name: &str, aa: &bluegrid::aa::Aa<'_>, at: Binding, command: &str) -> String {
    let p = bluegrid::aa::gpu::params(aa);
    let words = bluegrid::aa::gpu::words_for(aa);
    format!(
        "\
// Generated by `{command}` (bluegrid {version}); do not edit.
//
// AA Pattern `{name}` (thesis ch. 3; {ids} IDs per axis, density {density:.6}):
// the optimised points of the integer grid, as `bluegrid::aa::gpu::GpuAa`
// computes them, bit for bit and exact at every i64 grid point. The
// indices are 0.64 fixed point held in (low, high) u32 words; a coordinate
// is an i64 as (low, high) words.
//   let s = aa_sample(x, y);                // s.hit: is grid point (x, y) set;
//                                           // s.value: its displacement, 2^-12 steps
//   let r = aa_window_rel(window, gx, gy);  // scan point (gx, gy) of a window:
//   if r.hit {{ let p = aa_window_unit(window, r.value); }}  // in [0, 1)^2
// `window` holds the eight u32 words of the Rust `AaWindow::gpu().words()`
// (made on the CPU: its scale is the f64 reciprocal rounded to f32), in the
// layout of `AaWindow` below. Its scan grid is the window grown by
// AA_REACH steps on every side; scan point (gx, gy) is grid point
// (origin - AA_REACH + (gx, gy)), and its sample belongs to the window when
// r.hit. Scanned row by row, the hits come in the order of the CPU's
// `Aa::for_each`; the row walk below finds the same hits without testing
// the unset grid points (about 1 - t^2 of them).
//
// The table is the storage buffer `aa_table` at @group({group})
// @binding({binding}): {words} u32 words ({bytes} bytes, the file that
// `table-gen wgsl {name} --words FILE` writes, little-endian):
//   words [0, AA_DISPLACEMENTS)  per ID bucket: the ID at its lower edge,
//                                then its threshold's low and high words
//                                (all ones: none);
//   words [AA_DISPLACEMENTS, +N^2) the displacement of ID pair row*N + col:
//                                x in bits 15..0, y in bits 31..16, i16
//                                in 2^-12 grid steps.
@group({group}) @binding({binding}) var<storage, read> aa_table: array<u32, {words}>;

const AA_ALPHA_HALF: vec2<u32> = vec2<u32>({a0}u, {a1}u);
const AA_SET_RANGE: vec2<u32> = vec2<u32>({t0}u, {t1}u);
const AA_BUCKET_SHIFT: u32 = {shift}u;
const AA_IDS: u32 = {ids}u;
const AA_DISPLACEMENTS: u32 = {disp}u;
const AA_REACH: u32 = {reach}u;
// The three index advances between consecutive set points of a row:
// (advance low, advance high, strides of 2 grid steps).
const AA_STEP0: vec3<u32> = vec3<u32>({s00}u, {s01}u, {s02}u);
const AA_STEP1: vec3<u32> = vec3<u32>({s10}u, {s11}u, {s12}u);
const AA_STEP2: vec3<u32> = vec3<u32>({s20}u, {s21}u, {s22}u);

struct AaSample {{
    hit: bool,
    value: vec2<i32>,
}}

struct AaWindow {{
    scan_origin: vec4<u32>,
    size: vec2<u32>,
    scale: vec2<u32>,
}}

// a * b as (low, high) words from 16-bit limbs (WGSL has no u64).
fn aa_mul_wide(a: u32, b: u32) -> vec2<u32> {{
    let a0 = a & 0xffffu;
    let a1 = a >> 16u;
    let b0 = b & 0xffffu;
    let b1 = b >> 16u;
    let p00 = a0 * b0;
    let p01 = a0 * b1;
    let p10 = a1 * b0;
    let p11 = a1 * b1;
    let mid = (p00 >> 16u) + (p01 & 0xffffu) + (p10 & 0xffffu);
    return vec2<u32>((p00 & 0xffffu) | (mid << 16u), p11 + (p01 >> 16u) + (p10 >> 16u) + (mid >> 16u));
}}

// a * x mod 2^64.
fn aa_mul64(a: vec2<u32>, x: vec2<u32>) -> vec2<u32> {{
    let w = aa_mul_wide(a.x, x.x);
    return vec2<u32>(w.x, w.y + a.x * x.y + a.y * x.x);
}}

fn aa_less(a: vec2<u32>, b: vec2<u32>) -> bool {{
    return a.y < b.y || (a.y == b.y && a.x < b.x);
}}

fn aa_add(v: vec2<u32>, g: u32) -> vec2<u32> {{
    let lo = v.x + g;
    return vec2<u32>(lo, v.y + select(0u, 1u, lo < g));
}}

// The indices (dX, dY) of grid point (x, y): dX = (alpha/2) x + y/2 and
// dY = (alpha/2) y + x/2 mod 1, as (dX low, dX high, dY low, dY high).
fn aa_indices(x: vec2<u32>, y: vec2<u32>) -> vec4<u32> {{
    let dx = aa_mul64(AA_ALPHA_HALF, x);
    let dy = aa_mul64(AA_ALPHA_HALF, y);
    return vec4<u32>(dx.x, dx.y ^ (y.x << 31u), dy.x, dy.y ^ (x.x << 31u));
}}

// The ID of an index in [0, t): its bucket's ID, plus one past the
// bucket's threshold.
fn aa_id_of_index(d: vec2<u32>) -> u32 {{
    let b = 3u * (d.y >> AA_BUCKET_SHIFT);
    let thr = vec2<u32>(aa_table[b + 1u], aa_table[b + 2u]);
    return aa_table[b] + select(1u, 0u, aa_less(d, thr));
}}

// Whether grid point (x, y) is set, and its displacement.
fn aa_sample(x: vec2<u32>, y: vec2<u32>) -> AaSample {{
    let d = aa_indices(x, y);
    if !(aa_less(d.xy, AA_SET_RANGE) && aa_less(d.zw, AA_SET_RANGE)) {{
        return AaSample(false, vec2<i32>(0, 0));
    }}
    let w = aa_table[AA_DISPLACEMENTS + aa_id_of_index(d.zw) * AA_IDS + aa_id_of_index(d.xy)];
    return AaSample(true, vec2<i32>(bitcast<i32>(w << 16u) >> 16u, bitcast<i32>(w) >> 16u));
}}

// The sample of scan point (gx, gy), if it belongs to the window: its
// position relative to the window origin in 2^-12 grid steps.
fn aa_window_rel(w: AaWindow, gx: u32, gy: u32) -> AaSample {{
    let scan = w.size + vec2<u32>(2u * AA_REACH);
    if gx >= scan.x || gy >= scan.y {{
        return AaSample(false, vec2<i32>(0, 0));
    }}
    let s = aa_sample(aa_add(w.scan_origin.xy, gx), aa_add(w.scan_origin.zw, gy));
    if !s.hit {{
        return s;
    }}
    return aa_in_window(w, gx, gy, s.value);
}}

// The sample of scan point (gx, gy) displaced by `off`, if it lies in the
// window: its position relative to the window origin.
fn aa_in_window(w: AaWindow, gx: u32, gy: u32, off: vec2<i32>) -> AaSample {{
    let grid = bitcast<vec2<i32>>((vec2<u32>(gx, gy) - vec2<u32>(AA_REACH)) << vec2<u32>(12u));
    let rel = grid + off;
    let side = bitcast<vec2<i32>>(w.size << vec2<u32>(12u));
    return AaSample(all(rel >= vec2<i32>(0)) && all(rel < side), rel);
}}

// The row walk: a scan row's set grid points one after another (only one
// parity of x can be set in a row, and the next set point is one of three
// known advances away), with no test of the unset ones:
//   var r = aa_row_start(window, gy);
//   loop {{
//       if r.gx == AA_DEAD {{ break; }}
//       let s = aa_row_hit(window, r);     // as aa_window_rel(window, r.gx, gy)
//       r = aa_row_next(window, r);
//   }}
// Scanned row by row, the hits come in the order of the CPU's for_each.
struct AaRow {{
    gx: u32,
    gy: u32,
    d: vec2<u32>,
    id: u32,
}}

const AA_DEAD: u32 = 0xffffffffu;

fn aa_add64(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {{
    let lo = a.x + b.x;
    return vec2<u32>(lo, a.y + b.y + select(0u, 1u, lo < b.x));
}}

fn aa_row_start(w: AaWindow, gy: u32) -> AaRow {{
    return aa_row_start_at(w, gy, 0u);
}}

// The first set grid point of row gy at scan column gx0 or after: walks
// over consecutive segments of a row, each stopped where the next begins,
// visit its set points once each, in order.
fn aa_row_start_at(w: AaWindow, gy: u32, gx0: u32) -> AaRow {{
    let scan = w.size + vec2<u32>(2u * AA_REACH);
    if gy >= scan.y || gx0 >= scan.x {{
        return AaRow(AA_DEAD, gy, vec2<u32>(0u, 0u), 0u);
    }}
    let y = aa_add(w.scan_origin.zw, gy);
    let c = aa_mul64(AA_ALPHA_HALF, y);
    var dy = c;
    var parity = 0u;
    if !aa_less(c, AA_SET_RANGE) {{
        dy = vec2<u32>(c.x, c.y ^ 0x80000000u);
        parity = 1u;
        if !aa_less(dy, AA_SET_RANGE) {{
            return AaRow(AA_DEAD, gy, vec2<u32>(0u, 0u), 0u);
        }}
    }}
    var gx = gx0 + (((w.scan_origin.x + gx0) ^ parity) & 1u);
    var d = aa_mul64(AA_ALPHA_HALF, aa_add(w.scan_origin.xy, gx));
    d.y = d.y ^ (y.x << 31u);
    let two_a = aa_mul64(AA_ALPHA_HALF, vec2<u32>(2u, 0u));
    loop {{
        if aa_less(d, AA_SET_RANGE) || gx >= scan.x {{
            break;
        }}
        d = aa_add64(d, two_a);
        gx += 2u;
    }}
    return AaRow(select(AA_DEAD, gx, gx < scan.x), gy, d, aa_id_of_index(dy));
}}

fn aa_row_next(w: AaWindow, r: AaRow) -> AaRow {{
    let c0 = aa_add64(r.d, AA_STEP0.xy);
    let c1 = aa_add64(r.d, AA_STEP1.xy);
    var d = aa_add64(r.d, AA_STEP2.xy);
    var k = AA_STEP2.z;
    if aa_less(c1, AA_SET_RANGE) {{
        d = c1;
        k = AA_STEP1.z;
    }}
    if aa_less(c0, AA_SET_RANGE) {{
        d = c0;
        k = AA_STEP0.z;
    }}
    let gx = r.gx + 2u * k;
    let live = r.gx != AA_DEAD && gx < w.size.x + 2u * AA_REACH;
    return AaRow(select(AA_DEAD, gx, live), r.gy, d, r.id);
}}

fn aa_row_hit(w: AaWindow, r: AaRow) -> AaSample {{
    if r.gx == AA_DEAD {{
        return AaSample(false, vec2<i32>(0, 0));
    }}
    let dw = aa_table[AA_DISPLACEMENTS + r.id * AA_IDS + aa_id_of_index(r.d)];
    return aa_in_window(w, r.gx, r.gy, vec2<i32>(bitcast<i32>(dw << 16u) >> 16u, bitcast<i32>(dw) >> 16u));
}}

// A position of the window in [0, 1)^2, as `Aa::fill_unit_f32` maps it:
// both halves of `rel` convert exactly (below 2^24), and their correctly
// rounded sum is the correctly rounded `rel`.
fn aa_unit(rel: i32, scale: u32) -> f32 {{
    let whole = f32(rel >> 12u) * 4096.0;
    return (whole + f32(rel & 4095)) * bitcast<f32>(scale);
}}

fn aa_window_unit(w: AaWindow, rel: vec2<i32>) -> vec2<f32> {{
    return vec2<f32>(aa_unit(rel.x, w.scale.x), aa_unit(rel.y, w.scale.y));
}}
",
        version = env!("CARGO_PKG_VERSION"),
        ids = p.ids,
        density = aa.density(),
        group = at.group,
        binding = at.binding,
        bytes = words * 4,
        a0 = p.alpha_half[0],
        a1 = p.alpha_half[1],
        t0 = p.set_range[0],
        t1 = p.set_range[1],
        shift = p.bucket_shift,
        disp = p.displacements_at,
        reach = bluegrid::aa::MAX_MARGIN,
        s00 = p.steps[0][0],
        s01 = p.steps[0][1],
        s02 = p.steps[0][2],
        s10 = p.steps[1][0],
        s11 = p.steps[1][1],
        s12 = p.steps[1][2],
        s20 = p.steps[2][0],
        s21 = p.steps[2][1],
        s22 = p.steps[2][2],
    )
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
