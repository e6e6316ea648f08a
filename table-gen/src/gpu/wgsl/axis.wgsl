// Column d at offset o on one axis: exact 24-bit fixed point for a side
// 2^k (k < 32), else (d + o / 2^32) * fl(1 / side), kept below 1 (log2 is
// NOT_POW2 for a side that is not a power of two).
fn PREFIX_axis(d: u32, o: u32, log2: u32, inv: u32) -> f32 {
    let scale = 0x1p-24f;
    if log2 < 24u {
        return f32((d << (24u - log2)) | (o >> (8u + log2))) * scale;
    }
    if log2 < NOT_POW2u {
        return f32(d >> (log2 - 24u)) * scale;
    }
    let v = (f32(d) + f32(o >> 8u) * scale) * bitcast<f32>(inv);
    let below_one = 0x1.fffffep-1f;
    return select(below_one, v, v < below_one);
}
