fn ldbn_hash(x: u32) -> u32 {
    var v = x ^ (x >> 16u);
    v = v * 0x7feb352du;
    v = v ^ (v >> 15u);
    v = v * 0x846ca68bu;
    return v ^ (v >> 16u);
}

// A bijection of the values below mask + 1, chosen by h.
fn ldbn_permute(i: u32, h: u32, mask: u32) -> u32 {
    let a = (((i ^ h) & mask) * ((h >> 8u) | 1u)) & mask;
    return (((a ^ (h >> 16u)) & mask) * ((h >> 24u) | 1u)) & mask;
}

fn ldbn_hashed_offsets(x: u32, y: u32, seed: u32) -> vec2<u32> {
    let mask = (1u << LDBN_HASHED_M_LOG2) - 1u;
    let hy = ldbn_hash(ldbn_hash(x ^ seed) + (y >> LDBN_HASHED_M_LOG2));
    let hx = ldbn_hash(ldbn_hash(y ^ seed ^ 0xa5a5a5a5u) + (x >> LDBN_HASHED_M_LOG2));
    let lx = ldbn_permute(x & mask, hx, mask);
    let ly = ldbn_permute(y & mask, hy, mask);
    return vec2<u32>(reverseBits((y & ~mask) | ly), reverseBits((x & ~mask) | lx));
}

// Point (i, j) of the window in [0, 1)^2 (indices wrap at the sides).
fn ldbn_hashed_point(w: LdbnWindow, seed: u32, i: u32, j: u32) -> vec2<f32> {
    let ii = i % w.size.x;
    let jj = j % w.size.y;
    let o = ldbn_hashed_offsets(w.origin.x + ii, w.origin.y + jj, seed);
    return vec2<f32>(ldbn_axis(ii, o.x, w.log2.x, w.size.x, w.inv.x), ldbn_axis(jj, o.y, w.log2.y, w.size.y, w.inv.y));
}
