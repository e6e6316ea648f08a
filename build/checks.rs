//! Sampler-specific checks of decoded tables: a module of the runtime
//! crate's `build.rs` (and included by table-gen), so a bad table fails the
//! build with a message naming what is wrong.

use super::check::{self, Fault};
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

/// A parameter the runtime reads as `u32`.
fn param_u32(table: &Table, name: &str) -> Result<u32, String> {
    let v = param(table, name)?;
    u32::try_from(v).map_err(|_| format!("parameter `{name}` = {v} is out of range"))
}

/// A [`Fault`] of the shared check, with where it is.
fn fault(f: Fault) -> String {
    let what = f.message();
    match f {
        Fault::NotPermutation { line, chunk, column: false } => {
            format!("row {line}, chunk at x = {chunk}: L_X: {what}")
        }
        Fault::NotPermutation { line, chunk, column: true } => {
            format!("column {line}, chunk at y = {chunk}: L_Y: {what}")
        }
        Fault::NearlyRational { q: 0 } => format!("{what}: a row's set points would lie over 2^23 steps apart"),
        Fault::NearlyRational { q } => format!("{what} with denominator {q}"),
        Fault::OrderNotPermutation { pair } | Fault::OwnChildNotFirst { pair } => format!("pair {pair}: {what}"),
        Fault::VisitNotPermutation { level, pair } => format!("visit order {level} of pair {pair}: {what}"),
        _ => what.to_string(),
    }
}

/// LDBN: `entries` of bytes (L_X low nibble, L_Y high nibble) and the
/// shared check ([`check::ldbn_nibbles`]): t and m powers of two, m ≤ t
/// and m ≤ 16, t² entries, every chunk a permutation.
pub fn check_ldbn(table: &Table) -> Result<(), String> {
    let (t, m) = (param_u32(table, "t")?, param_u32(table, "m")?);
    let a = table.array("entries").ok_or("missing array `entries`")?;
    if a.elem != ElemType::U8 {
        return Err(format!("`entries` must hold u8, found {}", a.elem.rust_name()));
    }
    check::ldbn_nibbles(&a.data, t, m).map_err(|f| match f {
        Fault::WrongLength => format!("`entries` must be {} bytes (t²), found {}", t as u64 * t as u64, a.data.len()),
        f => fault(f),
    })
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

/// AA: its arrays' types, and the shared check ([`check::aa`]): α, the
/// thresholds, the bucket tables and 2·N² displacements.
pub fn check_aa(table: &Table) -> Result<(), String> {
    let alpha = values(table, "alpha_half", ElemType::U64)?;
    let &[a] = alpha.as_slice() else { return Err("`alpha_half` must hold one value".into()) };
    let th = values(table, "thresholds", ElemType::U64)?;
    let base: Vec<u16> = values(table, "bucket_base", ElemType::U16)?.iter().map(|&v| v as u16).collect();
    let thr = values(table, "bucket_thr", ElemType::U64)?;
    let d: Vec<i16> = values(table, "displacements", ElemType::I16)?.iter().map(|&v| v as i16).collect();
    check::aa(a, &th, param_u32(table, "bucket_bits")?, &base, &thr, &d).map(|_| ()).map_err(fault)
}

/// ART: its arrays' types, N = `ids`, and the shared check
/// ([`check::art`]): IDs, points, child and visit orders.
pub fn check_art(table: &Table) -> Result<(), String> {
    let n = param(table, "ids")?;
    let bytes = |name: &str| -> Result<Vec<u8>, String> {
        Ok(values(table, name, ElemType::U8)?.iter().map(|&v| v as u8).collect())
    };
    let (col, torus, kids) = (bytes("column_ids")?, bytes("torus_ids")?, bytes("kids")?);
    if kids.len() as i64 != 4 * n {
        return Err(format!("`kids` must hold 4·ids = {} IDs", 4 * n));
    }
    let points: Vec<u32> = values(table, "points", ElemType::U32)?.iter().map(|&v| v as u32).collect();
    let order = values(table, "order", ElemType::U64)?;
    let visit = values(table, "visit", ElemType::U64)?;
    check::art(&col, &torus, &kids, &points, &order, &visit).map(|_| ()).map_err(fault)
}

/// Post-optimised ART (`art-postopt`): `counts` = 15, the checksum of its
/// tile set, and the shared check ([`check::art_postopt`]) of `locations`
/// against `ids` (build.rs also checks that the tile set has `ids` IDs).
pub fn check_art_postopt(table: &Table) -> Result<(), String> {
    let n = param(table, "ids")?;
    if param(table, "counts")? != 15 {
        return Err("`counts` must be 15 (4×4 subdivision)".into());
    }
    param(table, "base_checksum")?;
    let loc = values(table, "locations", ElemType::U16)?;
    check::art_postopt(usize::try_from(n).unwrap_or(0), loc.len()).map_err(fault)
}

/// Multi-class ART (`art-multiclass`): the shared check
/// ([`check::art_multiclass`]) of its column IDs and `locations`.
pub fn check_art_multiclass(table: &Table) -> Result<(), String> {
    let n = usize::try_from(param(table, "ids")?).unwrap_or(0);
    let k = u32::try_from(param(table, "classes")?).unwrap_or(0);
    let col: Vec<u8> = values(table, "column_ids", ElemType::U8)?.iter().map(|&v| v as u8).collect();
    let loc = values(table, "locations", ElemType::U16)?;
    check::art_multiclass(&col, n, k, loc.len()).map_err(fault)
}

/// A screen tile: `order` of u16, 4^L of them, a permutation of the local
/// indices ([`check::screen_order`]); the keys fit `u32`; `first` of u8,
/// 4^L keys below 2^`first_bits` ([`check::screen_first`]); `one` of u8,
/// 4^L shifts of `one_bits` a coordinate ([`check::screen_one`]).
pub fn check_pixel_screen(table: &Table) -> Result<(), String> {
    let levels = param_u32(table, "levels")?;
    param_u32(table, "key_x")?;
    param_u32(table, "key_y")?;
    let a = table.array("order").ok_or("missing array `order`")?;
    if a.elem != ElemType::U16 {
        return Err(format!("`order` must hold u16, found {}", a.elem.rust_name()));
    }
    let order: Vec<u16> = a.values_u64().iter().map(|&v| v as u16).collect();
    check::screen_order(&order, levels).map_err(|f| match f {
        Fault::WrongLength => {
            format!("`order` must hold 4^L = {} values, found {}", 1u64 << (2 * levels.min(16)), order.len())
        }
        f => fault(f),
    })?;
    let bits = param_u32(table, "first_bits")?;
    let first: Vec<u8> = values(table, "first", ElemType::U8)?.iter().map(|&v| v as u8).collect();
    check::screen_first(&first, levels, bits).map_err(|f| match f {
        Fault::WrongLength => format!("`first` must hold 4^L = {} values, found {}", order.len(), first.len()),
        f => fault(f),
    })?;
    let bits = param_u32(table, "one_bits")?;
    let one: Vec<u8> = values(table, "one", ElemType::U8)?.iter().map(|&v| v as u8).collect();
    check::screen_one(&one, levels, bits).map_err(|f| match f {
        Fault::WrongLength => format!("`one` must hold 4^L = {} values, found {}", order.len(), one.len()),
        f => fault(f),
    })
}
