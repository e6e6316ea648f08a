// Column d at offset o on one axis, inside its stratum as a real number:
// exact 24-bit fixed point for a side 2^k (k <= 24); for a side n that is
// not a power of two (log2 is NOT_POW2), the f32 estimate of
// floor((d * 2^24 + o / 2^8) / n) corrected by its exact u32 remainder,
// raised to ceil(d * 2^24 / n) where it falls below the stratum's edge.
fn PREFIX_axis(d: u32, o: u32, log2: u32, n: u32, inv: u32) -> f32 {
    let scale = 0x1p-24f;
    if log2 < 24u {
        return f32((d << (24u - log2)) | (o >> (8u + log2))) * scale;
    }
    if log2 < NOT_POW2u {
        return f32(d) * scale;
    }
    let o8 = o >> 8u;
    let v = (f32(d) + f32(o8) * scale) * bitcast<f32>(inv);
    var q = u32(v * 16777216.0);
    var r = bitcast<i32>(((d << 24u) + o8) - q * n);
    let ni = i32(n);
    for (var k = 0u; k < 3u; k++) {
        let neg = r < 0;
        q = select(q, q - 1u, neg);
        r = select(r, r + ni, neg);
    }
    for (var k = 0u; k < 4u; k++) {
        let over = r >= ni;
        q = select(q, q + 1u, over);
        r = select(r, r - ni, over);
    }
    let below = bitcast<i32>(q * n - (d << 24u)) < 0;
    return f32(select(q, q + 1u, below)) * scale;
}
