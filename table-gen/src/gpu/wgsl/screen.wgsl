// The sampler's state: the 16 words of the Rust
// `bluegrid::pixel::ScreenSampler::gpu_state()`.
struct ScreenState {
    size: vec2<u32>,
    log2_spp: u32,
    bits: u32,
    fine_mask: u32,
    tiles_x: u32,
    frame: vec2<u32>,
    fine: vec2<u32>,
    progressive: u32,
    levels: u32,
    keys: vec2<u32>,
    one_bits: u32,
    unused: u32,
}

// bluegrid::parts::owen_scramble: Laine & Karras's hash on the reversed value.
fn screen_owen(v: u32, seed: u32) -> u32 {
    var x = reverseBits(v);
    x = x ^ (x * 0x3d20adeau);
    x = x + seed;
    x = x * ((seed >> 16u) | 1u);
    x = x ^ (x * 0x05526c56u);
    x = x ^ (x * 0x53a22864u);
    return reverseBits(x);
}

// bluegrid::parts::sobol_pascal: Sobol' dimension 1 by four table lookups.
fn screen_pascal(s: ScreenState, i: u32) -> u32 {
    let p = 1u << (2u * s.levels);
    return screen_tile[p + (i & 255u)] ^ screen_tile[p + 256u + ((i >> 8u) & 255u)]
        ^ screen_tile[p + 512u + ((i >> 16u) & 255u)] ^ screen_tile[p + 768u + (i >> 24u)];
}

fn screen_cell(s: ScreenState, q: vec2<u32>) -> u32 {
    let m = (1u << s.levels) - 1u;
    return ((q.y & m) << s.levels) | (q.x & m);
}

// The tile pixel's local index: two u16 a word, low half first.
fn screen_local(s: ScreenState, q: vec2<u32>) -> u32 {
    let c = screen_cell(s, q);
    return (screen_tile[c >> 1u] >> ((c & 1u) * 16u)) & 0xffffu;
}

// Byte `c` of the byte array at word `base`: four u8 a word, low byte first.
fn screen_byte(base: u32, c: u32) -> u32 {
    return (screen_tile[base + (c >> 2u)] >> ((c & 3u) * 8u)) & 0xffu;
}

// The tile pixel's first-sample key.
fn screen_first(s: ScreenState, q: vec2<u32>) -> u32 {
    return screen_byte((1u << (2u * s.levels)) >> 1u, screen_cell(s, q));
}

// The tile pixel's 1-spp shift byte (x's nibble low, y's high).
fn screen_one(s: ScreenState, q: vec2<u32>) -> u32 {
    let n = 1u << (2u * s.levels);
    return screen_byte((n >> 1u) + (n >> 2u), screen_cell(s, q));
}

// A shift nibble's flip of a value's top one_bits bits.
fn screen_top(s: ScreenState, nibble: u32) -> u32 {
    if s.one_bits == 0u {
        return 0u;
    }
    return (nibble & 15u) << (32u - s.one_bits);
}

// The sample index of `pixel`'s sample `index` in slot `slot`, (index,
// ordinal << bits, the 1-spp shift byte or 0).
fn screen_global(s: ScreenState, pixel: vec2<u32>, index: u32, slot: u32) -> vec3<u32> {
    let l = s.levels;
    let o = vec2<u32>(slot & 63u, (slot * 19u) & 63u);
    let q = pixel + s.frame + vec2<u32>((o.x << l) >> 6u, (o.y << l) >> 6u);
    let local = screen_local(s, q);
    let ordinal = (q.y >> l) * s.tiles_x + (q.x >> l);
    var high = 0u;
    if s.bits < 32u {
        high = ordinal << s.bits;
    }
    var j = 0u;
    var flip = 0u;
    if s.log2_spp == 0u {
        flip = screen_one(s, q);
    } else {
        let seed = (local * 0x9e3779b9u) ^ high ^ (slot * 0x85ebca6bu) ^ s.fine.y;
        let shift = 32u - s.log2_spp;
        j = screen_owen(index << shift, seed) >> shift;
        if s.progressive != 0u {
            j = j ^ (screen_owen(0u, seed) >> shift) ^ screen_first(s, q);
        }
    }
    return vec3<u32>((local << s.log2_spp) | j, high, flip);
}

fn screen_x(s: ScreenState, g: vec3<u32>, slot: u32) -> u32 {
    let salt = slot * 0x9e3779b9u;
    return screen_owen(reverseBits(g.x | g.y) ^ ((s.fine.x ^ salt) & s.fine_mask), s.keys.x) ^ screen_top(s, g.z);
}

fn screen_y(s: ScreenState, g: vec3<u32>, slot: u32) -> u32 {
    let salt = slot * 0x9e3779b9u;
    let fine = ((reverseBits(g.y) * 0x85ebca6bu) ^ s.fine.y ^ salt) & s.fine_mask;
    return screen_owen(screen_pascal(s, g.x) ^ fine, s.keys.y) ^ screen_top(s, g.z >> 4u);
}

// Pair `dim` (0..32) of `pixel`'s sample `index`, 32-bit fixed point:
// `ScreenSample::get_2d_fixed`. The caller checks pixel < size, index < spp.
fn screen_get_2d_fixed(s: ScreenState, pixel: vec2<u32>, index: u32, dim: u32) -> vec2<u32> {
    let g = screen_global(s, pixel, index, dim);
    return vec2<u32>(screen_x(s, g, dim), screen_y(s, g, dim));
}

// Exact: the top 24 bits, scaled by a power of two.
fn screen_to_f32(v: u32) -> f32 {
    return f32(v >> 8u) * (1.0 / 16777216.0);
}

// `ScreenSample::get_2d`: in the pixel's [0, 1)^2.
fn screen_get_2d(s: ScreenState, pixel: vec2<u32>, index: u32, dim: u32) -> vec2<f32> {
    let v = screen_get_2d_fixed(s, pixel, index, dim);
    return vec2<f32>(screen_to_f32(v.x), screen_to_f32(v.y));
}

// `ScreenSample::get_1d`: dimension `dim` (0..32), its own slot's x.
fn screen_get_1d(s: ScreenState, pixel: vec2<u32>, index: u32, dim: u32) -> f32 {
    let g = screen_global(s, pixel, index, 32u + dim);
    return screen_to_f32(screen_x(s, g, 32u + dim));
}

// bluegrid::parts::sobol_dim: Sobol' dimension d (2..=5) of index i.
fn screen_sobol_dim(d: u32, i: u32) -> u32 {
    let base = ((d - 2u) & 3u) * 32u;
    var v = 0u;
    var x = i;
    loop {
        if x == 0u {
            break;
        }
        v = v ^ screen_sobol_2_5[base + countTrailingZeros(x)];
        x = x & (x - 1u);
    }
    return v;
}

fn screen_joint_salt(d: u32) -> u32 {
    switch d & 3u {
        case 0u: { return 0x6a09e667u; }
        case 1u: { return 0xbb67ae85u; }
        case 2u: { return 0x3c6ef372u; }
        default: { return 0xa54ff53au; }
    }
}

fn screen_joint_value(s: ScreenState, lo: u32, ordinal: u32, d: u32) -> u32 {
    let salt = screen_joint_salt(d);
    let fine = (ordinal ^ s.fine[d & 1u] ^ salt) & s.fine_mask;
    return screen_owen(screen_sobol_dim(d + 2u, lo) ^ fine, s.keys[d & 1u] ^ salt);
}

// `ScreenSample::get_joint_fixed`: joint pair k (0 or 1), Sobol' dimensions
// 2k + 2 and 2k + 3 of pair 0's own index.
fn screen_get_joint_fixed(s: ScreenState, pixel: vec2<u32>, index: u32, k: u32) -> vec2<u32> {
    let g = screen_global(s, pixel, index, 0u);
    let ordinal = reverseBits(g.y) * 0x85ebca6bu;
    let d = 2u * (k & 1u);
    return vec2<u32>(screen_joint_value(s, g.x, ordinal, d), screen_joint_value(s, g.x, ordinal, d + 1u));
}

// `ScreenSample::get_joint`: in the pixel's [0, 1)^2.
fn screen_get_joint(s: ScreenState, pixel: vec2<u32>, index: u32, k: u32) -> vec2<f32> {
    let v = screen_get_joint_fixed(s, pixel, index, k);
    return vec2<f32>(screen_to_f32(v.x), screen_to_f32(v.y));
}
