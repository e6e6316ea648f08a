//! Adaptive Regular Tiles, offline (thesis ch. 5), in progress: the
//! string-based identification of §5.3 (IDs are the n-letter factors of the
//! Thue–Morse word T, a column's ID is the factor ending at it, subdivision
//! applies the morphism μ: 0 ↦ 01, 1 ↦ 10), the 96×96 optimisation torus,
//! Algorithm 5.1 with Lloyd–FPO and snapping (§5.5), ranking (§5.6) and
//! the table file; helpers that sample the runtime tile set for `points`.
//!
//! Strings are held MSB first in a `u64` (n ≤ 32), as
//! [`bluegrid::parts::thue_morse_window`] returns them.

use crate::analysis::peers::rng;
use crate::analysis::pointset::{Domain, Point};
use crate::optimise::{Bounds, Optimiser};
use bluegrid::art::{Art, ArtTables, ArtWindow, FnDensity};
use bluegrid::parts::{thue_morse, thue_morse_window};
use rand::Rng;

mod runtime;
pub use runtime::*;
mod multiclass;
pub use multiclass::*;
mod postopt;
pub use postopt::*;
mod rank;
pub use rank::*;
mod tilegroups;
use tilegroups::TileGroups;
mod tiles;
pub use tiles::*;
mod visit;
pub use visit::*;

/// The n-letter factors of T, in order of first appearance along T.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StringIds {
    /// Length of an ID string.
    pub n: u32,
    /// ID strings; the index is the ID.
    pub ids: Vec<u32>,
}

/// Letters of T scanned for factors: every factor of length n ≤ 32 occurs
/// within the first 2¹² positions (T's recurrence is linear), and the
/// result is checked to be stable under doubling the scan.
const SCAN: u32 = 1 << 12;

fn factors_up_to(n: u32, end: u32) -> Vec<u32> {
    let mut ids: Vec<u32> = Vec::new();
    for x in n - 1..end {
        let w = thue_morse_window(x, n);
        if !ids.contains(&w) {
            ids.push(w);
        }
    }
    ids
}

/// The string IDs of length `n` (1..=32).
pub fn string_ids(n: u32) -> Result<StringIds, String> {
    if !(1..=32).contains(&n) {
        return Err(format!("ID strings must have 1 to 32 letters, got {n}"));
    }
    let ids = factors_up_to(n, SCAN);
    if factors_up_to(n, 2 * SCAN).len() != ids.len() {
        return Err(format!("factors of length {n} not all found in {SCAN} letters"));
    }
    Ok(StringIds { n, ids })
}

/// T morphed `k` times: letter b becomes the 2ᵏ-letter block b ⊕ T(0..2ᵏ).
pub fn morph(bits: &[u8], k: u32) -> Vec<u8> {
    bits.iter().flat_map(|&b| (0..1u32 << k).map(move |j| b ^ thue_morse(j) as u8)).collect()
}

fn to_bits(s: u32, n: u32) -> Vec<u8> {
    (0..n).rev().map(|k| ((s >> k) & 1) as u8).collect()
}

fn from_bits(bits: &[u8]) -> u32 {
    bits.iter().fold(0, |acc, &b| (acc << 1) | b as u32)
}

impl StringIds {
    /// Number of IDs.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Always false: T has factors of every length.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The ID of an n-letter string, if it is a factor of T.
    pub fn id_of(&self, s: u32) -> Option<usize> {
        self.ids.iter().position(|&v| v == s)
    }

    /// The ID of column `x` of T.
    pub fn column(&self, x: u32) -> Option<usize> {
        self.id_of(thue_morse_window(x, self.n))
    }

    /// Successors on reading a 0 and on reading a 1 ("On 0/1" of Table 5.1):
    /// the ID of the string shifted left by one letter with that letter
    /// appended, where that is a factor of T.
    pub fn successors(&self, id: usize) -> [Option<usize>; 2] {
        let mask = if self.n == 32 { u32::MAX } else { (1 << self.n) - 1 };
        let s = self.ids[id];
        [0, 1].map(|b| self.id_of(((s << 1) | b) & mask))
    }

    /// The parent's string morphed `k` times (n·2ᵏ letters, MSB first).
    pub fn morphed(&self, id: usize, k: u32) -> Vec<u8> {
        morph(&to_bits(self.ids[id], self.n), k)
    }

    /// The 2ᵏ children of a column under `k` subdivisions: the IDs of the
    /// windows ending at each of the last 2ᵏ letters of the morphed string.
    pub fn children(&self, id: usize, k: u32) -> Vec<Option<usize>> {
        let m = self.morphed(id, k);
        let (len, n) = (m.len(), self.n as usize);
        (0..1usize << k)
            .map(|c| self.id_of(from_bits(&m[len - (1 << k) + c + 1 - n..len - (1 << k) + c + 1])))
            .collect()
    }

    /// Whether the cyclic word formed by T's first `len` letters holds
    /// every factor of T of length `m` (the optimisation torus of §5.8.1).
    pub fn prefix_holds_all_factors(len: u32, m: u32) -> bool {
        let word: Vec<u8> = (0..len).map(|i| thue_morse(i) as u8).collect();
        let all = factors_up_to(m, SCAN);
        let found: std::collections::HashSet<u32> = (0..len as usize)
            .map(|i| from_bits(&(0..m as usize).map(|k| word[(i + k) % len as usize]).collect::<Vec<_>>()))
            .collect();
        all.iter().all(|f| found.contains(f)) && found.len() == all.len()
    }
}

/// The O(1) column-ID table of §5.3: the window of n ≤ 32 letters ending
/// at x depends only on r = x mod 32 and the parities T(q − 1), T(q) of the
/// 32-letter blocks it spans (q = x / 32), so `table[r][2·T(q−1) + T(q)]`
/// is the ID. Entries are `u8::MAX` where a combination never occurs.
pub fn column_id_table(ids: &StringIds) -> Result<[[u8; 4]; 32], String> {
    if ids.len() > u8::MAX as usize {
        return Err(format!("{} IDs do not fit a byte", ids.len()));
    }
    let mut table = [[u8::MAX; 4]; 32];
    // Blocks q with each parity pair occur early in T: q = 1 (0,1), 2 (1,1),
    // 3 (1,0), 6 (0,0) cover all four.
    for q in [1u32, 2, 3, 6] {
        let p = 2 * thue_morse(q - 1) + thue_morse(q);
        for r in 0..32 {
            let x = 32 * q + r;
            if let Some(id) = ids.column(x) {
                table[r as usize][p as usize] = id as u8;
            }
        }
    }
    Ok(table)
}

/// The column ID of x by [`column_id_table`]: two popcounts and a lookup.
pub fn column_id_fast(table: &[[u8; 4]; 32], x: u32) -> u8 {
    let q = x >> 5;
    let p = 2 * thue_morse(q.wrapping_sub(1) & (u32::MAX >> 5)) + thue_morse(q);
    table[(x & 31) as usize][p as usize]
}

/// Column IDs over the periodic substring T(0..period) (the optimisation
/// torus, §5.8.1): column x reads the cyclic word, so IDs repeat every
/// `period` columns. `None` where the cyclic window is not an ID.
pub fn periodic_column_ids(ids: &StringIds, period: u32) -> Vec<Option<usize>> {
    let n = ids.n;
    (0..period)
        .map(|x| {
            let s = (0..n).fold(0u32, |acc, k| (acc << 1) | thue_morse((x + period * n - (n - 1 - k)) % period));
            ids.id_of(s)
        })
        .collect()
}
