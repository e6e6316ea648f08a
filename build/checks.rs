//! Sampler-specific checks of decoded tables: a module of the runtime
//! crate's `build.rs` (and included by table-gen), so a bad table fails the
//! build with a message naming what is wrong.

use super::format::{ElemType, Table};
use super::registry::Layout;

/// Checks what the runtime relies on for each sampler.
/// The table's layout is read from its structure ([`Layout::of`]).
pub fn check(table: &Table) -> Result<(), String> {
    Layout::of(table)?.check(table)
}

/// The names the generated module gives a table's parameters and arrays
/// (upper-cased, beside `MIN_DISTANCE`): each a Rust identifier, none
/// twice, so a crafted table fails here, naming its file, rather than in
/// the compiler (E0428).
pub fn check_names(table: &Table) -> Result<(), String> {
    let mut seen = vec!["MIN_DISTANCE".to_string()];
    let params = table.header.params.iter().map(|p| ("parameter", &p.name));
    for (kind, name) in params.chain(table.arrays.iter().map(|a| ("array", &a.name))) {
        let ok = name.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !ok {
            return Err(format!("{kind} name {name:?} is not an identifier (ASCII letters, digits and _)"));
        }
        let upper = name.to_uppercase();
        if seen.contains(&upper) {
            return Err(format!("{kind} `{name}` would be a second `{upper}` in the generated module"));
        }
        seen.push(upper);
    }
    Ok(())
}

fn param(table: &Table, name: &str) -> Result<i64, String> {
    table.param(name).ok_or_else(|| format!("missing parameter `{name}`"))
}

/// LDBN: t and m powers of two with m ≤ t and m ≤ 16, `entries` holding t²
/// bytes (L_X low nibble, L_Y high nibble), and every chunk of m entries along
/// a column (L_Y) and a row (L_X) a permutation of 0..m.
pub fn check_ldbn(table: &Table) -> Result<(), String> {
    let t = param(table, "t")?;
    let m = param(table, "m")?;
    let pow2 = |v: i64| v > 0 && (v & (v - 1)) == 0;
    if !pow2(t) || t > 1 << 15 {
        return Err(format!("table size t = {t} must be a power of two up to 32768"));
    }
    if !pow2(m) {
        return Err(format!("chunk size m = {m} must be a power of two"));
    }
    if m > t || m > 16 {
        return Err(format!("chunk size m = {m} must not exceed t = {t} nor 16 (one byte per stratum)"));
    }
    let a = table.array("entries").ok_or("missing array `entries`")?;
    if a.elem != ElemType::U8 || a.data.len() as i64 != t * t {
        return Err(format!(
            "`entries` must be {} bytes (t²), found {} of {}",
            t * t,
            a.data.len(),
            a.elem.rust_name()
        ));
    }
    let (t, m) = (t as usize, m as usize);
    let e = &a.data;
    for line in 0..t {
        for chunk in (0..t).step_by(m) {
            let mut seen_x = vec![false; m];
            let mut seen_y = vec![false; m];
            for i in 0..m {
                let lx = (e[line * t + chunk + i] & 0xf) as usize;
                let ly = (e[(chunk + i) * t + line] >> 4) as usize;
                if lx >= m || seen_x[lx] {
                    return Err(format!("row {line}, chunk at x = {chunk}: L_X is not a permutation of 0..{m}"));
                }
                if ly >= m || seen_y[ly] {
                    return Err(format!("column {line}, chunk at y = {chunk}: L_Y is not a permutation of 0..{m}"));
                }
                seen_x[lx] = true;
                seen_y[ly] = true;
            }
        }
    }
    Ok(())
}

fn values(table: &Table, name: &str, elem: ElemType) -> Result<Vec<u64>, String> {
    let a = table.array(name).ok_or_else(|| format!("missing array `{name}`"))?;
    if a.elem != elem {
        return Err(format!("`{name}` must hold {}, found {}", elem.rust_name(), a.elem.rust_name()));
    }
    Ok(a.values_u64())
}

/// The direct ID table of an AA Pattern: the smallest power-of-two bucket
/// width 2⁻ᵇ (b ≤ 24) with at most one threshold per bucket over [0, t);
/// per bucket the ID at its lower edge and its threshold (`u64::MAX` if
/// none). table-gen writes it and the build re-derives it to check it.
pub fn aa_buckets(thresholds: &[u64], t: u64) -> Result<(u32, Vec<u16>, Vec<u64>), String> {
    'width: for b in 1..=24u32 {
        let shift = 64 - b;
        let nb = (t >> shift) as usize + 1;
        let mut base = vec![0u16; nb];
        let mut thr = vec![u64::MAX; nb];
        let mut j = 0;
        for k in 0..nb {
            let lo = (k as u64) << shift;
            while j < thresholds.len() && thresholds[j] <= lo {
                j += 1;
            }
            base[k] = j as u16;
            let hi = if k + 1 < nb { ((k + 1) as u64) << shift } else { t };
            match thresholds[j..].iter().take_while(|&&v| v < hi).count() {
                0 => {}
                1 => thr[k] = thresholds[j],
                _ => continue 'width,
            }
        }
        return Ok((b, base, thr));
    }
    Err("thresholds too close for a 2^24-bucket table".into())
}

/// AA: α/2 in (0.75, 1), thresholds strictly increasing inside (0, t) with
/// N ≤ 4096 IDs per axis, the bucket tables equal to [`aa_buckets`] of the
/// thresholds, and 2·N² displacements.
pub fn check_aa(table: &Table) -> Result<(), String> {
    let alpha = values(table, "alpha_half", ElemType::U64)?;
    let &[a] = alpha.as_slice() else { return Err("`alpha_half` must hold one value".into()) };
    if a <= 3 << 62 {
        return Err(format!("alpha_half = {a:#x} puts α outside (1.5, 2)"));
    }
    let t = a - (1 << 63);
    let th = values(table, "thresholds", ElemType::U64)?;
    if th.iter().any(|&v| v == 0 || v >= t) || th.windows(2).any(|w| w[0] >= w[1]) {
        return Err("thresholds must increase strictly inside (0, t)".into());
    }
    let n = th.len() + 1;
    if n > 4096 {
        return Err(format!("{n} IDs per axis; at most 4096"));
    }
    let (b, base, thr) = aa_buckets(&th, t)?;
    if param(table, "bucket_bits")? != b as i64 {
        return Err(format!("bucket_bits must be {b} for these thresholds"));
    }
    let stored_base = values(table, "bucket_base", ElemType::U16)?;
    let stored_thr = values(table, "bucket_thr", ElemType::U64)?;
    if stored_base.iter().map(|&v| v as u16).ne(base.iter().copied()) || stored_thr != thr {
        return Err("bucket tables do not match the thresholds".into());
    }
    let d = values(table, "displacements", ElemType::I16)?;
    if d.len() != 2 * n * n {
        return Err(format!("`displacements` must hold 2·N² = {} values, found {}", 2 * n * n, d.len()));
    }
    Ok(())
}

/// ART: N ≤ 255 IDs per axis; the 32×4 column-ID table, the periodic
/// torus' column IDs and the N×4 child IDs name IDs; 2·N² points; and for each of the N² ID pairs a child order
/// (16 nibbles) that is a permutation of 0..16 whose first entry is the
/// child cell holding the pair's own point (top two bits per axis); and
/// 1 to 15 visit orders per pair, each a permutation of 0..16.
pub fn check_art(table: &Table) -> Result<(), String> {
    let n = param(table, "ids")?;
    if !(1..=255).contains(&n) {
        return Err(format!("ids = {n} must be in 1..=255"));
    }
    let n = n as u64;
    let col = values(table, "column_ids", ElemType::U8)?;
    if col.len() != 128 || col.iter().any(|&c| c >= n && c != 255) {
        return Err("`column_ids` must hold 32×4 IDs below `ids` (255 for combinations that never occur)".into());
    }
    let torus = values(table, "torus_ids", ElemType::U8)?;
    if torus.is_empty() || torus.iter().any(|&c| c >= n) {
        return Err("`torus_ids` must hold at least one column ID below `ids`".into());
    }
    let kids = values(table, "kids", ElemType::U8)?;
    if kids.len() as u64 != 4 * n || kids.iter().any(|&k| k >= n) {
        return Err(format!("`kids` must hold 4·{n} IDs below {n}"));
    }
    let points = values(table, "points", ElemType::U32)?;
    let order = values(table, "order", ElemType::U64)?;
    let visit = values(table, "visit", ElemType::U64)?;
    if points.len() as u64 != 2 * n * n || order.len() as u64 != n * n {
        return Err(format!("`points` must hold 2·{n}² values and `order` {n}²"));
    }
    let levels = visit.len() as u64 / (n * n);
    if visit.len() as u64 != levels * n * n || !(1..=15).contains(&levels) {
        return Err(format!("`visit` must hold 1 to 15 visit orders of {n}² pairs"));
    }
    let permutation = |o: u64| (0..16).fold(0u16, |seen, r| seen | 1 << ((o >> (4 * r)) & 15)) == u16::MAX;
    if let Some(k) = visit.iter().position(|&v| !permutation(v)) {
        return Err(format!(
            "visit order {} of pair {} is not a permutation of 0..16",
            k as u64 / (n * n),
            k as u64 % (n * n)
        ));
    }
    for (p, &o) in order.iter().enumerate() {
        if !permutation(o) {
            return Err(format!("the child order of pair {p} is not a permutation of 0..16"));
        }
        let own = ((points[2 * p + 1] >> 30) << 2) | (points[2 * p] >> 30);
        if o & 15 != own {
            return Err(format!("pair {p}: rank 0 must be the child holding the point (cell {own})"));
        }
    }
    Ok(())
}

/// Post-optimised ART (`art-postopt`): `locations` holding ids² × 120
/// (x, y) pairs of u16, and the checksum of the tile set they belong to.
pub fn check_art_postopt(table: &Table) -> Result<(), String> {
    let n = param(table, "ids")?;
    if !(1..=255).contains(&n) {
        return Err(format!("ids = {n} must be in 1..=255"));
    }
    if param(table, "counts")? != 15 {
        return Err("`counts` must be 15 (4×4 subdivision)".into());
    }
    param(table, "base_checksum")?;
    let loc = values(table, "locations", ElemType::U16)?;
    if loc.len() as i64 != n * n * 120 * 2 {
        return Err(format!("`locations` must hold {n}²·120 (x, y) pairs"));
    }
    Ok(())
}

/// Multi-class ART (`art-multiclass`): the 32×4 column-ID table of `ids`
/// IDs, and `locations` holding, per ID pair, the K (x, y) pairs of u16 of
/// each K = 2…`classes` in turn.
pub fn check_art_multiclass(table: &Table) -> Result<(), String> {
    let n = param(table, "ids")?;
    if !(1..=255).contains(&n) {
        return Err(format!("ids = {n} must be in 1..=255"));
    }
    let k = param(table, "classes")?;
    if !(2..=8).contains(&k) {
        return Err(format!("classes = {k} must be in 2..=8"));
    }
    let col = values(table, "column_ids", ElemType::U8)?;
    if col.len() != 128 || col.iter().any(|&c| c >= n as u64 && c != 255) {
        return Err("`column_ids` must hold 32×4 IDs below `ids` (255 for combinations that never occur)".into());
    }
    let slots = k * (k + 1) / 2 - 1;
    let loc = values(table, "locations", ElemType::U16)?;
    if loc.len() as i64 != n * n * slots * 2 {
        return Err(format!("`locations` must hold {n}²·{slots} (x, y) pairs"));
    }
    Ok(())
}
