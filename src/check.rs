//! The one check of every sampler's tables. The runtime's constructors call
//! these functions, and `build.rs` (and table-gen) include this very file
//! and call them on each decoded table, so the build bakes exactly the
//! tables whose `const` constructor accepts them: no table passes the
//! build and then fails the constructor at compile time, and none is
//! refused by the build that the constructor would take.
//!
//! Only `core`, no paths into the crate: the file is a module of three
//! crates.

/// What is wrong with a table. The runtime maps it onto its samplers'
/// errors; the build prints [`Fault::message`] beside the file's name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// LDBN: table size t or chunk size m is not a power of two.
    NotPowerOfTwo,
    /// LDBN: m > t, or m above what one entry holds.
    ChunkTooLarge,
    /// An array's length does not match the parameters.
    WrongLength,
    /// LDBN: a chunk of m entries along a row (L_X) or column (L_Y) is not
    /// a permutation of 0..m.
    NotPermutation {
        /// The row (column) of the chunk.
        line: u32,
        /// Where the chunk starts along it.
        chunk: u32,
        /// Whether it is a column's L_Y.
        column: bool,
    },
    /// AA: α outside (1.5, 2).
    AlphaOutOfRange,
    /// AA: α within reach of a fraction with denominator `q`.
    NearlyRational {
        /// The fraction's denominator (0: no return within 2²² steps).
        q: u32,
    },
    /// AA: thresholds not strictly increasing inside (0, t), or too many.
    BadThresholds,
    /// AA: bucket tables inconsistent with the thresholds.
    BadBuckets,
    /// AA: not 2·N² displacements.
    BadDisplacements,
    /// ART: an ID at or above the table's ID count.
    BadId,
    /// ART: the child order of an ID pair is not a permutation of 0..16.
    OrderNotPermutation {
        /// The ID pair.
        pair: u32,
    },
    /// ART: an ID pair's rank-0 child is not the cell holding its point.
    OwnChildNotFirst {
        /// The ID pair.
        pair: u32,
    },
    /// Screen tile: levels outside 1..=[`MAX_TILE_LEVELS`].
    BadLevels,
    /// Screen tile: the pixel order is not a permutation of 0..4^L.
    OrderNotBijection,
    /// ART: a visit order is not a permutation of 0..16.
    VisitNotPermutation {
        /// The visit order's step (0-based).
        level: u32,
        /// The ID pair.
        pair: u32,
    },
    /// ART: an ID count outside 1..=255 or a class count outside 2..=8.
    BadCount,
    /// Screen tile: first-sample key bits outside 1..=8.
    BadFirstBits,
    /// Screen tile: a first-sample key at or above 2^bits.
    FirstKeyTooLarge,
    /// Screen tile: 1-spp shift bits outside 1..=4.
    BadShiftBits,
    /// Screen tile: a 1-spp shift with a nibble at or above 2^bits.
    ShiftTooLarge,
}

impl Fault {
    /// What is wrong, in words (the variant's fields add where).
    pub const fn message(&self) -> &'static str {
        match self {
            Fault::NotPowerOfTwo => "table size t and chunk size m must each be a power of two",
            Fault::ChunkTooLarge => "chunk size m must not exceed t nor what one entry holds (16 for a byte)",
            Fault::WrongLength => "an array's length does not match the table's parameters",
            Fault::NotPermutation { .. } => "a chunk of m entries is not a permutation of 0..m",
            Fault::AlphaOutOfRange => "alpha must lie in (1.5, 2)",
            Fault::NearlyRational { .. } => "alpha is too close to a fraction",
            Fault::BadThresholds => "thresholds must increase strictly inside (0, t), at most 65,534 of them",
            Fault::BadBuckets => "the bucket tables do not match the thresholds",
            Fault::BadDisplacements => "the displacements must hold 2·N² values",
            Fault::BadId => "an ID is at or above the table's ID count",
            Fault::OrderNotPermutation { .. } => "a child order is not a permutation of 0..16",
            Fault::OwnChildNotFirst { .. } => "a child order's rank 0 is not the child holding the pair's point",
            Fault::VisitNotPermutation { .. } => "a visit order is not a permutation of 0..16",
            Fault::BadCount => "ID count must be in 1..=255 and class count in 2..=8",
            Fault::BadLevels => "a screen tile's levels L must be in 1..=8 (2 to 256 pixels a side)",
            Fault::OrderNotBijection => "a screen tile's order is not a permutation of its 4^L local indices",
            Fault::BadFirstBits => "a screen tile's first-sample keys need 1 to 8 bits (2 to 256 samples a pixel)",
            Fault::FirstKeyTooLarge => "a screen tile's first-sample key is at or above 2^bits",
            Fault::BadShiftBits => "a screen tile's 1-spp shifts need 1 to 4 bits per coordinate",
            Fault::ShiftTooLarge => "a screen tile's 1-spp shift has a nibble at or above 2^bits",
        }
    }
}

/// The shape of an LDBN table of `len` entries: t and m powers of two,
/// m ≤ t, m ≤ `limit` (what one entry holds), len = t².
pub const fn ldbn_shape(len: usize, t: u32, m: u32, limit: u32) -> Result<(), Fault> {
    if !t.is_power_of_two() || !m.is_power_of_two() {
        return Err(Fault::NotPowerOfTwo);
    }
    if m > t || m > limit {
        return Err(Fault::ChunkTooLarge);
    }
    if len as u64 != t as u64 * t as u64 {
        return Err(Fault::WrongLength);
    }
    Ok(())
}

/// A baked LDBN table (`entries`: t² bytes, L_X in the low nibble, L_Y in
/// the high one): its shape, and every chunk of m entries along a row
/// (L_X) and a column (L_Y) a permutation of 0..m, the condition of the
/// low-discrepancy proof.
pub const fn ldbn_nibbles(entries: &[u8], t: u32, m: u32) -> Result<(), Fault> {
    if let Err(f) = ldbn_shape(entries.len(), t, m, 16) {
        return Err(f);
    }
    let (t, m) = (t as usize, m as usize);
    let mut line = 0;
    while line < t {
        let mut chunk = 0;
        while chunk < t {
            let (mut seen_x, mut seen_y) = (0u32, 0u32);
            let mut i = 0;
            while i < m {
                let lx = (entries[line * t + chunk + i] & 15) as usize;
                let ly = (entries[(chunk + i) * t + line] >> 4) as usize;
                if lx >= m || seen_x & (1 << lx) != 0 {
                    return Err(Fault::NotPermutation { line: line as u32, chunk: chunk as u32, column: false });
                }
                if ly >= m || seen_y & (1 << ly) != 0 {
                    return Err(Fault::NotPermutation { line: line as u32, chunk: chunk as u32, column: true });
                }
                seen_x |= 1 << lx;
                seen_y |= 1 << ly;
                i += 1;
            }
            chunk += m;
        }
        line += 1;
    }
    Ok(())
}

/// ½ in 64-bit fixed point.
const HALF: u64 = 1 << 63;

/// α = a/2⁶³ in (1.5, 2) and not within reach of a fraction of small
/// denominator: its continued fraction reaches a denominator of 2¹⁶
/// before a partial quotient of 2¹⁶.
pub const fn aa_alpha(a: u64) -> Result<(), Fault> {
    if a <= 3 << 62 {
        return Err(Fault::AlphaOutOfRange);
    }
    // α = a / 2^63 = [1; a1, a2, ...]; |α − p_k/q_k| < 1/(a_{k+1}·q_k²).
    // Everything fits u64: remainders are below 2⁶³, denominators below 2³².
    let mut den = HALF;
    let mut r = a % den;
    let (mut q_prev, mut q) = (0u64, 1u64);
    loop {
        if r == 0 {
            return Err(Fault::NearlyRational { q: q as u32 });
        }
        let next = den / r;
        if next >= 1 << 16 {
            return Err(Fault::NearlyRational { q: q as u32 });
        }
        let q_next = next * q + q_prev;
        if q_next >= 1 << 16 {
            return Ok(());
        }
        let r_next = den % r;
        den = r;
        r = r_next;
        q_prev = q;
        q = q_next;
    }
}

/// Longest search for the two basic returns of an AA row; α that needs
/// more is treated as nearly rational.
pub const MAX_RETURN: u64 = 1 << 22;

/// The first-return times of a row's set points (x strides of 2, index step
/// s = 2a ≡ 2t mod 1) to the set range [0, t). By Slater's theorem they take
/// at most three values: k_a, the first k with {k·s} in [0, t) (a small
/// forward shift), k_b, the first with {k·s} in (1 − t, 1) (a small backward
/// shift), and k_a + k_b. The next set point is the smallest of the three
/// that lands in [0, t).
pub const fn return_steps(t: u64) -> Option<[(u64, u64); 3]> {
    let s = t.wrapping_mul(2);
    let (mut ka, mut kb) = (0u64, 0u64);
    let mut k = 1u64;
    let mut off = s;
    while (ka == 0 || kb == 0) && k <= MAX_RETURN {
        if ka == 0 && off < t {
            ka = k;
        }
        if kb == 0 && off != 0 && off.wrapping_neg() < t {
            kb = k;
        }
        k += 1;
        off = off.wrapping_add(s);
    }
    if ka == 0 || kb == 0 {
        return None;
    }
    let (a, b) = (s.wrapping_mul(ka), s.wrapping_mul(kb));
    let (lo, hi) = if ka < kb { ((a, ka), (b, kb)) } else { ((b, kb), (a, ka)) };
    Some([lo, hi, (a.wrapping_add(b), ka + kb)])
}

/// The tables of an AA pattern AA(2a/2⁶⁴) ([`aa_alpha`]): thresholds
/// strictly increasing inside (0, t) (N − 1 of them, N ≤ 65,535 IDs per
/// axis), 2·N² displacements, and bucket tables of width 2⁻ᵇ (1 ≤ b ≤ 24)
/// in which every bucket names the ID at its lower edge and its one
/// threshold, so the lookup equals counting thresholds. Returns the row
/// returns ([`return_steps`]).
pub const fn aa(
    a: u64,
    thresholds: &[u64],
    bucket_bits: u32,
    bucket_base: &[u16],
    bucket_thr: &[u64],
    displacements: &[i16],
) -> Result<[(u64, u64); 3], Fault> {
    if let Err(f) = aa_alpha(a) {
        return Err(f);
    }
    let t = a - HALF;
    let th = thresholds;
    let mut i = 0;
    while i < th.len() {
        if th[i] == 0 || th[i] >= t || (i > 0 && th[i] <= th[i - 1]) {
            return Err(Fault::BadThresholds);
        }
        i += 1;
    }
    let ids = th.len() + 1;
    if ids > u16::MAX as usize {
        return Err(Fault::BadThresholds);
    }
    if displacements.len() as u64 != 2 * ids as u64 * ids as u64 {
        return Err(Fault::BadDisplacements);
    }
    let b = bucket_bits;
    if b == 0 || b > 24 {
        return Err(Fault::BadBuckets);
    }
    let shift = 64 - b;
    let nb = (t >> shift) as usize + 1;
    if bucket_base.len() != nb || bucket_thr.len() != nb {
        return Err(Fault::BadBuckets);
    }
    let (mut k, mut j) = (0, 0);
    while k < nb {
        let lo = (k as u64) << shift;
        while j < th.len() && th[j] <= lo {
            j += 1;
        }
        if bucket_base[k] as usize != j {
            return Err(Fault::BadBuckets);
        }
        let hi = if k + 1 < nb { ((k + 1) as u64) << shift } else { t };
        let inside = j < th.len() && th[j] < hi;
        if (inside && bucket_thr[k] != th[j]) || (!inside && bucket_thr[k] != u64::MAX) {
            return Err(Fault::BadBuckets);
        }
        if inside && j + 1 < th.len() && th[j + 1] < hi {
            return Err(Fault::BadBuckets);
        }
        k += 1;
    }
    match return_steps(t) {
        Some(s) => Ok(s),
        None => Err(Fault::NearlyRational { q: 0 }),
    }
}

/// Whether the 16 nibbles of `o` are a permutation of 0..16.
pub const fn permutation(o: u64) -> bool {
    let (mut seen, mut r) = (0u32, 0);
    while r < 16 {
        seen |= 1 << ((o >> (4 * r)) & 15);
        r += 1;
    }
    seen == 0xffff
}

/// A 32×4 column-ID table: 128 entries, each an ID below `n` or 255 (a
/// combination that never occurs).
pub const fn column_ids(table: &[u8], n: usize) -> Result<(), Fault> {
    if table.len() != 128 {
        return Err(Fault::WrongLength);
    }
    let mut i = 0;
    while i < 128 {
        if table[i] as usize >= n && table[i] != u8::MAX {
            return Err(Fault::BadId);
        }
        i += 1;
    }
    Ok(())
}

/// Most visit orders per ID pair (one per step j = 1..15).
pub const MAX_VISIT: usize = 15;

/// An ART tile set: N = kids/4 IDs per axis (1..=255), the column-ID
/// table, a non-empty torus of IDs, child IDs below N, 2·N² points, and
/// per ID pair a child order that is a permutation of 0..16 whose rank 0
/// is the child cell holding the pair's point (top two bits per axis),
/// and 0 to 15 visit orders, each a permutation. Returns (N, visit
/// orders per pair).
pub const fn art(
    column_ids_table: &[u8],
    torus_ids: &[u8],
    kids: &[u8],
    points: &[u32],
    order: &[u64],
    visit: &[u64],
) -> Result<(usize, usize), Fault> {
    let n = kids.len() / 4;
    if n == 0 || n > 255 || kids.len() != 4 * n {
        return Err(Fault::WrongLength);
    }
    let levels = visit.len() / (n * n);
    if points.len() != 2 * n * n || order.len() != n * n || visit.len() != levels * n * n || levels > MAX_VISIT {
        return Err(Fault::WrongLength);
    }
    if let Err(f) = column_ids(column_ids_table, n) {
        return Err(f);
    }
    if torus_ids.is_empty() {
        return Err(Fault::WrongLength);
    }
    if !ids_below(kids, n) || !ids_below(torus_ids, n) {
        return Err(Fault::BadId);
    }
    let mut p = 0;
    while p < n * n {
        let o = order[p];
        if !permutation(o) {
            return Err(Fault::OrderNotPermutation { pair: p as u32 });
        }
        let own = ((points[2 * p + 1] >> 30) << 2) | (points[2 * p] >> 30);
        if (o & 15) as u32 != own {
            return Err(Fault::OwnChildNotFirst { pair: p as u32 });
        }
        p += 1;
    }
    p = 0;
    while p < visit.len() {
        if !permutation(visit[p]) {
            return Err(Fault::VisitNotPermutation { level: (p / (n * n)) as u32, pair: (p % (n * n)) as u32 });
        }
        p += 1;
    }
    Ok((n, levels))
}

/// Whether every ID is below `n`.
const fn ids_below(ids: &[u8], n: usize) -> bool {
    let mut i = 0;
    while i < ids.len() {
        if ids[i] as usize >= n {
            return false;
        }
        i += 1;
    }
    true
}

/// Post-optimised locations per ID pair: the (x, y) of each count k = 1…15.
pub const POSTOPT_SLOTS: usize = 120;

/// Post-optimised ART locations of a tile set of `n` IDs per axis:
/// `len` = n²·120 (x, y) pairs.
pub const fn art_postopt(n: usize, len: usize) -> Result<(), Fault> {
    if n == 0 || n > 255 {
        return Err(Fault::BadCount);
    }
    if len != n * n * POSTOPT_SLOTS * 2 {
        return Err(Fault::WrongLength);
    }
    Ok(())
}

/// Most classes a multi-class table may hold.
pub const MAX_CLASSES: u32 = 8;

/// The first slot of K classes' locations (K ≥ 2) in a pair's run of
/// them, or, for K = max + 1, the slots a pair holds.
pub const fn multiclass_slot(k: u32) -> usize {
    (k * (k - 1) / 2 - 1) as usize
}

/// Multi-class ART: 1..=255 IDs per axis, 2..=8 classes, the column-ID
/// table, and `len` = ids²·slots (x, y) pairs, the K locations of each
/// K = 2…classes in turn.
pub const fn art_multiclass(column_ids_table: &[u8], ids: usize, classes: u32, len: usize) -> Result<(), Fault> {
    if ids == 0 || ids > 255 || classes < 2 || classes > MAX_CLASSES {
        return Err(Fault::BadCount);
    }
    if let Err(f) = column_ids(column_ids_table, ids) {
        return Err(f);
    }
    if len != ids * ids * multiclass_slot(classes + 1) * 2 {
        return Err(Fault::WrongLength);
    }
    Ok(())
}

/// Most levels of a screen tile: 2⁸ pixels a side, indices in a `u16`.
pub const MAX_TILE_LEVELS: u32 = 8;

/// A screen tile's first-sample keys: 1 ≤ `bits` ≤ 8, 4^L keys (L ≤
/// [`MAX_TILE_LEVELS`]), each below 2^bits.
pub const fn screen_first(first: &[u8], levels: u32, bits: u32) -> Result<(), Fault> {
    if bits == 0 || bits > 8 {
        return Err(Fault::BadFirstBits);
    }
    if levels == 0 || levels > MAX_TILE_LEVELS || first.len() != 1usize << (2 * levels) {
        return Err(Fault::WrongLength);
    }
    let mut k = 0;
    while k < first.len() {
        if (first[k] as u32) >> bits != 0 {
            return Err(Fault::FirstKeyTooLarge);
        }
        k += 1;
    }
    Ok(())
}

/// A screen tile's 1-spp digital shifts: 1 ≤ `bits` ≤ 4, 4^L bytes (L ≤
/// [`MAX_TILE_LEVELS`]), each nibble (x low, y high) below 2^bits.
pub const fn screen_one(one: &[u8], levels: u32, bits: u32) -> Result<(), Fault> {
    if bits == 0 || bits > 4 {
        return Err(Fault::BadShiftBits);
    }
    if levels == 0 || levels > MAX_TILE_LEVELS || one.len() != 1usize << (2 * levels) {
        return Err(Fault::WrongLength);
    }
    let m = (1u32 << bits) - 1;
    let mut k = 0;
    while k < one.len() {
        if one[k] as u32 & !(m | m << 4) != 0 {
            return Err(Fault::ShiftTooLarge);
        }
        k += 1;
    }
    Ok(())
}

/// A screen tile of 2^L × 2^L pixels: 1 ≤ L ≤ [`MAX_TILE_LEVELS`], 4^L
/// entries, each local index 0..4^L once, so no two pixels of a tile
/// share a sample index.
pub const fn screen_order(order: &[u16], levels: u32) -> Result<(), Fault> {
    if levels == 0 || levels > MAX_TILE_LEVELS {
        return Err(Fault::BadLevels);
    }
    let n = 1usize << (2 * levels);
    if order.len() != n {
        return Err(Fault::WrongLength);
    }
    let mut seen = [0u64; 1 << 10];
    let mut k = 0;
    while k < n {
        let v = order[k] as usize;
        if v >= n || seen[v / 64] & (1 << (v % 64)) != 0 {
            return Err(Fault::OrderNotBijection);
        }
        seen[v / 64] |= 1 << (v % 64);
        k += 1;
    }
    Ok(())
}
