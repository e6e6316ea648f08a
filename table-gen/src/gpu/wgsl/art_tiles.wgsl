fn art_byte(base: u32, k: u32) -> u32 {
    return (art_table[base + (k >> 2u)] >> ((k & 3u) * 8u)) & 255u;
}

// The ID of column (or row) x of the infinite tiling: two Thue–Morse
// parities and a lookup.
fn art_column_id(x: u32) -> u32 {
    let q = x >> 5u;
    let p = 2u * (countOneBits((q - 1u) & (0xffffffffu >> 5u)) & 1u) + (countOneBits(q) & 1u);
    let id = art_byte(0u, 4u * (x & 31u) + p);
    return select(0u, id, id < ART_N);
}

// The child cell (cy*4 + cx) of ID pair `pair` at rank r of the orders at
// word `table` (ART_ORDER, or a visit order's words).
fn art_ranked(table: u32, pair: u32, r: u32) -> u32 {
    let s = 4u * (r & 15u);
    return (art_table[table + 2u * pair + (s >> 5u)] >> (s & 31u)) & 15u;
}

// Sample i of top-level tile `tile` in the tile's [0, 1)^2, 0.32 fixed
// point: the base-16 digits of i pick children downwards, by visit rank
// below the most significant digit and by child rank at it.
fn art_progressive_fixed(tile: vec2<u32>, index: u32) -> vec2<u32> {
    var ids = vec2<u32>(art_column_id(tile.x), art_column_id(tile.y));
    var i = index;
    var shift = 0u;
    var pos = vec2<u32>(0u, 0u);
    // The top digit j of the index picks the visit order of the others.
    let j = index >> (firstLeadingBit(index | 1u) & ~3u);
    let visit = ART_ORDER + 2u * ART_N * ART_N * min(j, ART_LEVELS);
    loop {
        if i == 0u {
            break;
        }
        let digit = i & 15u;
        i = i >> 4u;
        let c = art_ranked(select(visit, ART_ORDER, i == 0u), ids.y * ART_N + ids.x, digit);
        ids = vec2<u32>(art_byte(ART_KIDS, 4u * ids.x + (c % 4u)), art_byte(ART_KIDS, 4u * ids.y + (c / 4u)));
        pos = pos | (vec2<u32>(c % 4u, c / 4u) << vec2<u32>(30u - shift));
        shift += 2u;
    }
    let pair = ids.y * ART_N + ids.x;
    let p = vec2<u32>(art_table[ART_POINTS + 2u * pair], art_table[ART_POINTS + 2u * pair + 1u]);
    return pos | (p >> vec2<u32>(shift));
}

// As art_progressive_fixed, in [0, 1)^2: the top 24 bits, exactly.
fn art_progressive(tile: vec2<u32>, index: u32) -> vec2<f32> {
    return vec2<f32>(art_progressive_fixed(tile, index) >> vec2<u32>(8u)) * 0x1p-24f;
}

