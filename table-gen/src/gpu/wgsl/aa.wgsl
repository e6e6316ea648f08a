
struct AaSample {
    hit: bool,
    value: vec2<i32>,
}

struct AaWindow {
    scan_origin: vec4<u32>,
    size: vec2<u32>,
    scale: vec2<u32>,
}

// a * x mod 2^64.
fn aa_mul64(a: vec2<u32>, x: vec2<u32>) -> vec2<u32> {
    let w = aa_mul_wide(a.x, x.x);
    return vec2<u32>(w.x, w.y + a.x * x.y + a.y * x.x);
}

fn aa_less(a: vec2<u32>, b: vec2<u32>) -> bool {
    return a.y < b.y || (a.y == b.y && a.x < b.x);
}

fn aa_add(v: vec2<u32>, g: u32) -> vec2<u32> {
    let lo = v.x + g;
    return vec2<u32>(lo, v.y + select(0u, 1u, lo < g));
}

// The indices (dX, dY) of grid point (x, y): dX = (alpha/2) x + y/2 and
// dY = (alpha/2) y + x/2 mod 1, as (dX low, dX high, dY low, dY high).
fn aa_indices(x: vec2<u32>, y: vec2<u32>) -> vec4<u32> {
    let dx = aa_mul64(AA_ALPHA_HALF, x);
    let dy = aa_mul64(AA_ALPHA_HALF, y);
    return vec4<u32>(dx.x, dx.y ^ (y.x << 31u), dy.x, dy.y ^ (x.x << 31u));
}

// The ID of an index in [0, t): its bucket's ID, plus one past the
// bucket's threshold.
fn aa_id_of_index(d: vec2<u32>) -> u32 {
    let b = 3u * (d.y >> AA_BUCKET_SHIFT);
    let thr = vec2<u32>(aa_table[b + 1u], aa_table[b + 2u]);
    return aa_table[b] + select(1u, 0u, aa_less(d, thr));
}

// Whether grid point (x, y) is set, and its displacement.
fn aa_sample(x: vec2<u32>, y: vec2<u32>) -> AaSample {
    let d = aa_indices(x, y);
    if !(aa_less(d.xy, AA_SET_RANGE) && aa_less(d.zw, AA_SET_RANGE)) {
        return AaSample(false, vec2<i32>(0, 0));
    }
    let w = aa_table[AA_DISPLACEMENTS + aa_id_of_index(d.zw) * AA_IDS + aa_id_of_index(d.xy)];
    return AaSample(true, vec2<i32>(bitcast<i32>(w << 16u) >> 16u, bitcast<i32>(w) >> 16u));
}

// The sample of scan point (gx, gy), if it belongs to the window: its
// position relative to the window origin in 2^-12 grid steps.
fn aa_window_rel(w: AaWindow, gx: u32, gy: u32) -> AaSample {
    let scan = w.size + vec2<u32>(2u * AA_REACH);
    if gx >= scan.x || gy >= scan.y {
        return AaSample(false, vec2<i32>(0, 0));
    }
    let s = aa_sample(aa_add(w.scan_origin.xy, gx), aa_add(w.scan_origin.zw, gy));
    if !s.hit {
        return s;
    }
    return aa_in_window(w, gx, gy, s.value);
}

// The sample of scan point (gx, gy) displaced by `off`, if it lies in the
// window: its position relative to the window origin.
fn aa_in_window(w: AaWindow, gx: u32, gy: u32, off: vec2<i32>) -> AaSample {
    let grid = bitcast<vec2<i32>>((vec2<u32>(gx, gy) - vec2<u32>(AA_REACH)) << vec2<u32>(12u));
    let rel = grid + off;
    let side = bitcast<vec2<i32>>(w.size << vec2<u32>(12u));
    return AaSample(all(rel >= vec2<i32>(0)) && all(rel < side), rel);
}

// The row walk: a scan row's set grid points one after another (only one
// parity of x can be set in a row, and the next set point is one of three
// known advances away), with no test of the unset ones:
//   var r = aa_row_start(window, gy);
//   loop {
//       if r.gx == AA_DEAD { break; }
//       let s = aa_row_hit(window, r);     // as aa_window_rel(window, r.gx, gy)
//       r = aa_row_next(window, r);
//   }
// Scanned row by row, the hits come in the order of the CPU's for_each.
struct AaRow {
    gx: u32,
    gy: u32,
    d: vec2<u32>,
    id: u32,
}

const AA_DEAD: u32 = 0xffffffffu;

fn aa_add64(a: vec2<u32>, b: vec2<u32>) -> vec2<u32> {
    let lo = a.x + b.x;
    return vec2<u32>(lo, a.y + b.y + select(0u, 1u, lo < b.x));
}

fn aa_row_start(w: AaWindow, gy: u32) -> AaRow {
    return aa_row_start_at(w, gy, 0u);
}

// The first set grid point of row gy at scan column gx0 or after: walks
// over consecutive segments of a row, each stopped where the next begins,
// visit its set points once each, in order.
fn aa_row_start_at(w: AaWindow, gy: u32, gx0: u32) -> AaRow {
    let scan = w.size + vec2<u32>(2u * AA_REACH);
    if gy >= scan.y || gx0 >= scan.x {
        return AaRow(AA_DEAD, gy, vec2<u32>(0u, 0u), 0u);
    }
    let y = aa_add(w.scan_origin.zw, gy);
    let c = aa_mul64(AA_ALPHA_HALF, y);
    var dy = c;
    var parity = 0u;
    if !aa_less(c, AA_SET_RANGE) {
        dy = vec2<u32>(c.x, c.y ^ 0x80000000u);
        parity = 1u;
        if !aa_less(dy, AA_SET_RANGE) {
            return AaRow(AA_DEAD, gy, vec2<u32>(0u, 0u), 0u);
        }
    }
    var gx = gx0 + (((w.scan_origin.x + gx0) ^ parity) & 1u);
    var d = aa_mul64(AA_ALPHA_HALF, aa_add(w.scan_origin.xy, gx));
    d.y = d.y ^ (y.x << 31u);
    let two_a = aa_mul64(AA_ALPHA_HALF, vec2<u32>(2u, 0u));
    loop {
        if aa_less(d, AA_SET_RANGE) || gx >= scan.x {
            break;
        }
        d = aa_add64(d, two_a);
        gx += 2u;
    }
    return AaRow(select(AA_DEAD, gx, gx < scan.x), gy, d, aa_id_of_index(dy));
}

fn aa_row_next(w: AaWindow, r: AaRow) -> AaRow {
    let c0 = aa_add64(r.d, AA_STEP0.xy);
    let c1 = aa_add64(r.d, AA_STEP1.xy);
    var d = aa_add64(r.d, AA_STEP2.xy);
    var k = AA_STEP2.z;
    if aa_less(c1, AA_SET_RANGE) {
        d = c1;
        k = AA_STEP1.z;
    }
    if aa_less(c0, AA_SET_RANGE) {
        d = c0;
        k = AA_STEP0.z;
    }
    let gx = r.gx + 2u * k;
    let live = r.gx != AA_DEAD && gx < w.size.x + 2u * AA_REACH;
    return AaRow(select(AA_DEAD, gx, live), r.gy, d, r.id);
}

fn aa_row_hit(w: AaWindow, r: AaRow) -> AaSample {
    if r.gx == AA_DEAD {
        return AaSample(false, vec2<i32>(0, 0));
    }
    let dw = aa_table[AA_DISPLACEMENTS + r.id * AA_IDS + aa_id_of_index(r.d)];
    return aa_in_window(w, r.gx, r.gy, vec2<i32>(bitcast<i32>(dw << 16u) >> 16u, bitcast<i32>(dw) >> 16u));
}

// A position of the window in [0, 1)^2, as `Aa::fill_unit_f32` maps it:
// both halves of `rel` convert exactly (below 2^24), and their correctly
// rounded sum is the correctly rounded `rel`.
fn aa_unit(rel: i32, scale: u32) -> f32 {
    let whole = f32(rel >> 12u) * 4096.0;
    return (whole + f32(rel & 4095)) * bitcast<f32>(scale);
}

fn aa_window_unit(w: AaWindow, rel: vec2<i32>) -> vec2<f32> {
    return vec2<f32>(aa_unit(rel.x, w.scale.x), aa_unit(rel.y, w.scale.y));
}
