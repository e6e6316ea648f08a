// Tile (i, j) of the window's uniform sampling (indices wrap at the sides).
fn art_uniform(w: ArtWindow, i: u32, j: u32) -> vec2<f32> {
    let ii = i % w.size.x;
    let jj = j % w.size.y;
    let pair = art_column_id(w.origin.y + jj) * ART_N + art_column_id(w.origin.x + ii);
    let p = vec2<u32>(art_table[ART_POINTS + 2u * pair], art_table[ART_POINTS + 2u * pair + 1u]);
    return vec2<f32>(art_axis(ii, p.x, w.log2.x, w.size.x, w.inv.x), art_axis(jj, p.y, w.log2.y, w.size.y, w.inv.y));
}
