//! AA Patterns offline (thesis ch. 3): the structural maps of Algorithm 3.1,
//! the periodic approximation AA(p/q) that shares their IDs and contexts,
//! Algorithm 3.2 on it with the toolbox, and the table file.
//!
//! Everything runs on exact integers: α/2 is the 64-bit fraction the runtime
//! uses (`a / 2⁶⁴`), thresholds are `u64`, and the rational pattern works in
//! units of 1/(2q). So the IDs table-gen assigns are the runtime's IDs.

use crate::analysis::eval::Quality;
use crate::analysis::peers::rng;
use crate::analysis::pointset::{Domain, Point};
use crate::optimise::{Optimiser, PushPull};
use crate::table::format::{self, Array, Param, SamplerKind};
use bluegrid::aa::{Aa, AaTables, AaWindow, FRAC_BITS};
use rand::Rng;

mod make;
pub use make::*;
mod trade;
pub use trade::*;

/// α/2 for the default α = (5 − √3)/2 of thesis §3.5.1 in 2⁻⁶⁴ units:
/// ⌊(5 − √3)/4 · 2⁶⁴⌋ = 5·2⁶² − ⌈√3·2⁶²⌉, from an exact integer square root.
pub fn default_alpha_half() -> u64 {
    let s = (3u128 << 124).isqrt();
    ((5u128 << 62) - (s + 1)) as u64
}

/// The set range t = α/2 − ½ in 2⁻⁶⁴ units.
pub fn set_range(a: u64) -> u64 {
    a.wrapping_sub(1 << 63)
}

/// One threshold of Algorithm 3.1 and the grid offset that made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Threshold {
    /// Threshold value in 2⁻⁶⁴ units.
    pub value: u64,
    /// Offset x along the row.
    pub offset: i64,
    /// `t − dX(x)` (a right delimiter) rather than `1 − dX(x)`.
    pub right: bool,
}

/// How far Algorithm 3.1 looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// Offsets up to this many steps on each side (window width 2h + 1).
    HalfWidth(u32),
    /// Grow the window until at least this many IDs per axis.
    Ids(usize),
}

/// The 1-D structural map: sorted thresholds over offsets ±1..=±half_width.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Structure {
    /// α/2 in 2⁻⁶⁴ units.
    pub a: u64,
    /// Half-width of the ID window.
    pub half_width: u32,
    /// Thresholds sorted by value.
    pub thresholds: Vec<Threshold>,
}

fn threshold_of(a: u64, x: i64) -> Option<Threshold> {
    let t = set_range(a);
    let d = a.wrapping_mul(x as u64);
    if d < t {
        Some(Threshold { value: t - d, offset: x, right: true })
    } else if d.wrapping_neg() < t {
        Some(Threshold { value: d.wrapping_neg(), offset: x, right: false })
    } else {
        None
    }
}

/// Algorithm 3.1 for α/2 = a/2⁶⁴.
pub fn structure(a: u64, limit: Limit) -> Result<Structure, String> {
    bluegrid::aa::check_alpha(a).map_err(|e| e.to_string())?;
    let mut thresholds = Vec::new();
    let mut i = 0u32;
    loop {
        let done = match limit {
            Limit::HalfWidth(h) => i >= h,
            Limit::Ids(n) => thresholds.len() + 1 >= n,
        };
        if done {
            break;
        }
        if i >= 1 << 20 {
            return Err("Algorithm 3.1 did not reach the requested number of IDs".into());
        }
        i += 1;
        for x in [i as i64, -(i as i64)] {
            if let Some(th) = threshold_of(a, x) {
                thresholds.push(th);
            }
        }
    }
    thresholds.sort_by_key(|t| t.value);
    if thresholds.windows(2).any(|w| w[0].value == w[1].value) {
        return Err("two thresholds coincide; choose another α".into());
    }
    Ok(Structure { a, half_width: i, thresholds })
}

impl Structure {
    /// IDs per axis, N (thresholds + 1).
    pub fn ids(&self) -> usize {
        self.thresholds.len() + 1
    }

    /// Threshold values in order, as the runtime table stores them.
    pub fn values(&self) -> Vec<u64> {
        self.thresholds.iter().map(|t| t.value).collect()
    }

    /// ID of an index: the number of thresholds at or below it.
    pub fn id_of(&self, d: u64) -> usize {
        self.thresholds.partition_point(|t| t.value <= d)
    }

    /// IDs with more than one context of `r` steps: those whose interval is
    /// split by the thresholds of offsets half_width+1 ..= half_width+r
    /// (thesis §3.4.1, "Contexts").
    pub fn multi_context_ids(&self, r: u32) -> usize {
        let mut split = vec![false; self.ids()];
        for i in self.half_width + 1..=self.half_width + r {
            for x in [i as i64, -(i as i64)] {
                if let Some(th) = threshold_of(self.a, x) {
                    split[self.id_of(th.value)] = true;
                }
            }
        }
        split.iter().filter(|&&s| s).count()
    }
}

/// Convergents p/q of α = a/2⁶³ with q < 2³², in exact integer arithmetic.
pub fn convergents(a: u64) -> Vec<(u64, u64)> {
    let (mut num, mut den) = (a as u128, 1u128 << 63);
    let (mut p0, mut q0, mut p1, mut q1) = (1u128, 0u128, 0u128, 1u128);
    let mut out = Vec::new();
    while den != 0 {
        let k = num / den;
        let (p, q) = (k * p0 + p1, k * q0 + q1);
        if q >= 1 << 32 {
            break;
        }
        out.push((p as u64, q as u64));
        (p1, q1, p0, q0) = (p0, q0, p, q);
        (num, den) = (den, num - k * den);
    }
    out
}

/// The periodic pattern AA(p/q) (period 2q) standing in for AA(α) during
/// optimisation (thesis §3.5).
#[derive(Clone, Debug)]
pub struct Periodic {
    /// Numerator.
    pub p: u64,
    /// Denominator; the period is 2q.
    pub q: u64,
    /// Set grid points of one period, row by row.
    pub grid: Vec<[u64; 2]>,
    /// Per point `[ID(dX), ID(dY)]`, the IDs of AA(α).
    pub ids: Vec<[u16; 2]>,
}

impl Periodic {
    /// Period 2q in grid steps.
    pub fn period(&self) -> u64 {
        2 * self.q
    }
}

/// Thresholds of AA(p/q) over the same offsets, in units of 1/(2q): the
/// value, sorted in the order of `offsets`' α thresholds if they agree.
fn rational_threshold(p: u64, q: u64, x: i64) -> Option<(u64, bool)> {
    let m = 2 * q as i128;
    let tq = (p - q) as i128;
    let r = (p as i128 * x as i128).rem_euclid(m);
    if r < tq {
        Some(((tq - r) as u64, true))
    } else if m - r < tq {
        Some(((m - r) as u64, false))
    } else {
        None
    }
}

/// Whether AA(p/q) orders the thresholds of offsets ±1..=±width exactly as
/// AA(α) does, with no ties (they then share all IDs of that window).
pub fn shares_structure(a: u64, p: u64, q: u64, width: u32) -> bool {
    let s = match structure(a, Limit::HalfWidth(width)) {
        Ok(s) => s,
        Err(_) => return false,
    };
    let mut prev = 0u64;
    let mut count = 0;
    for th in &s.thresholds {
        match rational_threshold(p, q, th.offset) {
            Some((v, right)) if right == th.right && v > prev => prev = v,
            _ => return false,
        }
        count += 1;
    }
    // No offset may make a rational threshold that α does not make.
    let extra = (1..=width as i64).flat_map(|i| [i, -i]).filter(|&x| rational_threshold(p, q, x).is_some()).count();
    extra == count
}

/// Builds AA(p/q) for the first convergent of α that shares the structure
/// (and `context` more steps of contexts), gives every ID at least one
/// point, and holds at least `min_points` points.
pub fn periodic(s: &Structure, context: u32, min_points: usize) -> Result<Periodic, String> {
    for (p, q) in convergents(s.a) {
        if q < 2 || (p - q) as u128 * ((p - q) as u128) < min_points as u128 {
            continue;
        }
        if (p - q) * (p - q) > 1 << 22 {
            break;
        }
        if !shares_structure(s.a, p, q, s.half_width + context) {
            continue;
        }
        let (m, tq) = (2 * q, p - q);
        // Rational thresholds in the order of α's (checked above).
        let th: Vec<u64> =
            s.thresholds.iter().filter_map(|t| rational_threshold(p, q, t.offset)).map(|v| v.0).collect();
        let id_of = |r: u64| th.partition_point(|&v| v <= r) as u16;
        let covered = {
            let mut seen = vec![false; s.ids()];
            for r in 0..tq {
                seen[id_of(r) as usize] = true;
            }
            seen.iter().all(|&b| b)
        };
        if !covered {
            continue;
        }
        let mut grid = Vec::new();
        let mut ids = Vec::new();
        for y in 0..m {
            for x in 0..m {
                let rx = (p * x + q * y) % m;
                let ry = (p * y + q * x) % m;
                if rx < tq && ry < tq {
                    grid.push([x, y]);
                    ids.push([id_of(rx), id_of(ry)]);
                }
            }
        }
        return Ok(Periodic { p, q, grid, ids });
    }
    Err(format!(
        "no convergent of α with at most 4M points shares {} IDs per axis with {context} context steps",
        s.ids()
    ))
}
