fn ldbn_word(k: u32) -> u32 {
    return ldbn_table[k];
}

// The offsets of stratum (x, y) as 0.32 fixed point: the table digits on
// top, the reversed bits of the chunk index below.
fn ldbn_offsets(x: u32, y: u32) -> vec2<u32> {
    let t_mask = (1u << LDBN_T_LOG2) - 1u;
    let b = ((y & t_mask) << LDBN_T_LOG2) | (x & t_mask);
    let byte = (ldbn_word(b >> 2u) >> ((b & 3u) * 8u)) & 255u;
    let high = ~((1u << LDBN_M_LOG2) - 1u);
    return vec2<u32>(
        reverseBits(y & high) | ((byte >> 4u) << 28u),
        reverseBits(x & high) | ((byte & 15u) << 28u),
    );
}

// Point (i, j) of the window in [0, 1)^2 (indices wrap at the sides).
fn ldbn_point(w: LdbnWindow, i: u32, j: u32) -> vec2<f32> {
    let ii = i % w.size.x;
    let jj = j % w.size.y;
    let o = ldbn_offsets(w.origin.x + ii, w.origin.y + jj);
    return vec2<f32>(ldbn_axis(ii, o.x, w.log2.x, w.size.x, w.inv.x), ldbn_axis(jj, o.y, w.log2.y, w.size.y, w.inv.y));
}
