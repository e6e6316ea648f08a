//! Guaranteed minimum distances of the infinite point sets the tables
//! make, computed exactly from the table over every neighbour
//! configuration the runtime can produce (not from a sample window).
//! `build.rs` bakes them as `MIN_DISTANCE`; table-gen tests them.

use super::format::{ElemType, SamplerKind, Table};

/// The guaranteed minimum distance of a table's infinite set in its own
/// units (LDBN: strata; AA: grid steps; ART: top-level tiles, uniform
/// sampling), or `None` for a malformed table.
pub fn min_distance(table: &Table) -> Option<f64> {
    match table.header.sampler {
        SamplerKind::Ldbn => {
            let t = table.param("t")? as usize;
            let m = table.param("m")? as usize;
            let a = table.array("entries")?;
            let wide = a.elem == ElemType::U16;
            let entries: Vec<(u32, u32)> = a
                .values_u64()
                .iter()
                .map(|&v| if wide { ((v & 0xff) as u32, (v >> 8) as u32) } else { ((v & 15) as u32, (v >> 4) as u32) })
                .collect();
            ldbn_min_distance(&entries, t, m)
        }
        SamplerKind::Aa => {
            let &[a] = table.array("alpha_half")?.values_u64().as_slice() else { return None };
            let th = table.array("thresholds")?.values_u64();
            let d: Vec<i16> = table.array("displacements")?.values_u64().iter().map(|&v| v as i16).collect();
            aa_min_distance(a, &th, &d)
        }
        SamplerKind::Art => {
            let n = table.param("ids")? as usize;
            let col: Vec<usize> = table.array("column_ids")?.values_u64().iter().map(|&v| v as usize).collect();
            let pts: Vec<u64> = table.array("points")?.values_u64();
            art_min_distance(n, &col, &pts)
        }
        // A pixel order has no point set of its own.
        SamplerKind::Pixel => None,
    }
}

/// ART, uniform (one point per tile): tile (x, y) holds the point of ID
/// pair (column ID of y, column ID of x). The column ID of x is
/// `ids[4·(x mod 32) + 2·T(q − 1) + T(q)]`, q = x / 32, with T Thue–Morse.
/// Inside a block of 32 the parity pair is common to x and x + 1 and takes
/// all four values; from x ≡ 31 to the next block the triple
/// (T(q − 1), T(q), T(q + 1)) takes the six Thue–Morse factors of length 3
/// (000 and 111 never occur, and the 2³² wrap gives 010). Rows and
/// columns are independent, so the configurations of two adjacent tiles
/// are the products of these pairs: all enumerated. Returns the minimum
/// distance in tiles (checked < 1, so farther tiles cannot come closer).
pub fn art_min_distance(n: usize, column_ids: &[usize], points: &[u64]) -> Option<f64> {
    if column_ids.len() != 128 || points.len() != 2 * n * n || column_ids.iter().any(|&c| c >= n) {
        return None;
    }
    let id = |k: usize, p: usize| column_ids[4 * k + p];
    let mut adjacent: Vec<(usize, usize)> = Vec::new();
    for k in 0..31 {
        for p in 0..4 {
            adjacent.push((id(k, p), id(k + 1, p)));
        }
    }
    for (a, b, c) in [(0, 0, 1), (0, 1, 0), (0, 1, 1), (1, 0, 0), (1, 0, 1), (1, 1, 0)] {
        adjacent.push((id(31, 2 * a + b), id(0, 2 * b + c)));
    }
    adjacent.sort_unstable();
    adjacent.dedup();
    let mut single: Vec<usize> = column_ids.to_vec();
    single.sort_unstable();
    single.dedup();
    let same: Vec<(usize, usize)> = single.iter().map(|&c| (c, c)).collect();
    let frac = 1.0 / 4_294_967_296.0;
    let at = |row: usize, col: usize| {
        let k = 2 * (row * n + col);
        [points[k] as f64 * frac, points[k + 1] as f64 * frac]
    };
    let mut best = f64::INFINITY;
    // (dx, dy, column pairs, row pairs): the second tile at (dx, dy); for
    // dy = −1 its row precedes, so the row pair is read backwards.
    for (dx, dy, cols, rows, flip) in [
        (1.0, 0.0, &adjacent, &same, false),
        (0.0, 1.0, &same, &adjacent, false),
        (1.0, 1.0, &adjacent, &adjacent, false),
        (1.0, -1.0, &adjacent, &adjacent, true),
    ] {
        for &(c1, c2) in cols.iter() {
            for &(ra, rb) in rows.iter() {
                let (r1, r2) = if flip { (rb, ra) } else { (ra, rb) };
                let (p, q) = (at(r1, c1), at(r2, c2));
                best = best.min((dx + q[0] - p[0]).hypot(dy + q[1] - p[1]));
            }
        }
    }
    (best < 1.0).then_some(best)
}

/// AA Patterns: grid point (x, y) is set when both indices dX = a·x +
/// 2⁶³·y and dY = a·y + 2⁶³·x (wrapping u64) lie in [0, t), and its IDs are
/// the threshold intervals holding them; it sits at (x, y) + D(ID)/2¹².
/// A neighbour at grid offset δ has indices shifted by the constants
/// c_X = a·δx + 2⁶³·δy and c_Y = a·δy + 2⁶³·δx, so the ID pairs that can
/// meet at δ are, per axis, the intervals i whose shift by c meets
/// interval j: exact interval arithmetic, and the two axes independent.
/// Every δ within reach (|δ| − 2·max|D| below the best so far) is
/// enumerated. Returns the minimum distance in grid steps.
pub fn aa_min_distance(a: u64, thresholds: &[u64], displacements: &[i16]) -> Option<f64> {
    let t = a.checked_sub(1 << 63)?;
    let n = thresholds.len() + 1;
    if displacements.len() != 2 * n * n || t == 0 {
        return None;
    }
    // Interval of ID i: [edges[i], edges[i + 1]).
    let mut edges = Vec::with_capacity(n + 1);
    edges.push(0u64);
    edges.extend_from_slice(thresholds);
    edges.push(t);
    let one = 4096.0;
    let disp = |ix: usize, iy: usize| {
        let k = 2 * (iy * n + ix);
        [displacements[k] as f64 / one, displacements[k + 1] as f64 / one]
    };
    let dmax = displacements.iter().map(|&v| (v as f64 / one).abs()).fold(0.0, f64::max) * 2f64.sqrt();
    // Pairs (i, j): some index of interval i, shifted by c, lies in j.
    let pairs = |c: u64| -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for i in 0..n {
            // The shifted interval, in u128 so it cannot wrap; the targets
            // repeat every 2⁶⁴.
            let (lo, hi) = (edges[i] as u128 + c as u128, edges[i + 1] as u128 + c as u128);
            for base in [0u128, 1 << 64] {
                let (tlo, thi) = (base, base + t as u128);
                if hi <= tlo || lo >= thi {
                    continue;
                }
                let (from, to) = ((lo.max(tlo) - base) as u64, (hi.min(thi) - base) as u64);
                // IDs j whose interval meets [from, to).
                let first = edges.partition_point(|&e| e <= from) - 1;
                let mut j = first;
                while j < n && edges[j] < to {
                    out.push((i, j));
                    j += 1;
                }
            }
        }
        out
    };
    // Offsets by increasing length, half plane (δ and −δ are the same pairs).
    let reach = 64i64;
    let mut offsets: Vec<(i64, i64)> = (-reach..=reach)
        .flat_map(|dy| (-reach..=reach).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| dy > 0 || (dy == 0 && dx > 0))
        .collect();
    offsets.sort_by_key(|&(dx, dy)| dx * dx + dy * dy);
    let mut best = f64::INFINITY;
    for (dx, dy) in offsets {
        let len = ((dx * dx + dy * dy) as f64).sqrt();
        if len - 2.0 * dmax >= best {
            break;
        }
        let half = 1u64 << 63;
        let cx = a.wrapping_mul(dx as u64).wrapping_add(half.wrapping_mul(dy as u64));
        let cy = a.wrapping_mul(dy as u64).wrapping_add(half.wrapping_mul(dx as u64));
        let (px, py) = (pairs(cx), pairs(cy));
        for &(ix, jx) in &px {
            for &(iy, jy) in &py {
                let (p, q) = (disp(ix, iy), disp(jx, jy));
                best = best.min((dx as f64 + q[0] - p[0]).hypot(dy as f64 + q[1] - p[1]));
            }
        }
    }
    // The search must have been able to close: every farther δ is longer
    // than the best by more than the displacements can make up.
    ((reach as f64) - 2.0 * dmax > best).then_some(best)
}

/// LDBN: the point of stratum (X, Y) is (X + o_x, Y + o_y) with
/// o_x = rev(L_Y)/m + e(Y) and o_y = rev(L_X)/m + e(X), where rev reverses
/// log₂ m bits and e(Z) = φ(Z with its low log₂ m bits cleared)/2³² lies in
/// [0, 1/m). Within a chunk of m rows (columns) e is common and cancels;
/// from Z to Z + 1 across a chunk, with k = Z >> log₂ m ending in j ones,
/// e rises by (3·2^−(j+1) − 1)/m (and by (2^−B − 1)/m where k wraps, B =
/// 32 − log₂ m), and j is fixed by the table position unless its low bits
/// are all ones. Points two strata apart on an axis are at least 1 apart,
/// so the four neighbour directions decide (the result is checked < 1).
/// `entries[Y·t + X] = (L_X, L_Y)`. Returns `None` for bad parameters.
pub fn ldbn_min_distance(entries: &[(u32, u32)], t: usize, m: usize) -> Option<f64> {
    if !t.is_power_of_two() || !m.is_power_of_two() || m > t || entries.len() != t * t || m > 256 {
        return None;
    }
    let k = m.trailing_zeros();
    let big_b = 32 - k;
    let low_bits = (t / m).trailing_zeros();
    let mf = m as f64;
    let rev = |v: u32| if k == 0 { 0.0 } else { (v.reverse_bits() >> (32 - k)) as f64 / mf };
    // e(Z + 1) − e(Z) for a crossing with j trailing ones, j = 0..=B.
    let rise = |j: u32| {
        if j >= big_b {
            ((-(big_b as f64)).exp2() - 1.0) / mf
        } else {
            (3.0 * (-(j as f64) - 1.0).exp2() - 1.0) / mf
        }
    };
    // The rises possible from table position z (Z mod t) to z + 1.
    let rises = |z: usize| -> Vec<f64> {
        if z % m != m - 1 {
            return vec![0.0];
        }
        let kl = (z / m) as u32;
        let all = if low_bits == 0 { 0 } else { (1u32 << low_bits) - 1 };
        if kl != all {
            vec![rise(kl.trailing_ones())]
        } else {
            (low_bits..=big_b).map(rise).collect()
        }
    };
    let at = |x: usize, y: usize| entries[(y % t) * t + (x % t)];
    let mut best = f64::INFINITY;
    for y in 0..t {
        for x in 0..t {
            let (lx1, ly1) = at(x, y);
            for (dx, dy) in [(1i32, 0i32), (0, 1), (1, 1), (1, -1)] {
                let (x2, y2) = (x + dx as usize, (y + t).wrapping_add_signed(dy as isize));
                let (lx2, ly2) = at(x2, y2);
                let bx = dx as f64 + rev(ly2) - rev(ly1);
                let by = dy as f64 + rev(lx2) - rev(lx1);
                // x offsets follow the row: Y → Y + dy; y offsets the column.
                let ex: Vec<f64> = match dy {
                    0 => vec![0.0],
                    1 => rises(y),
                    _ => rises((y + t - 1) % t).iter().map(|r| -r).collect(),
                };
                let ey: Vec<f64> = if dx == 1 { rises(x) } else { vec![0.0] };
                for &a in &ex {
                    for &b in &ey {
                        best = best.min((bx + a).hypot(by + b));
                    }
                }
            }
        }
    }
    (best < 1.0).then_some(best)
}
