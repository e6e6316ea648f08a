//! Stratification and Latin-hypercube checks, in exact integer arithmetic.
//!
//! Cell indices are computed from the exact binary value of each `f64`
//! (mantissa × 2^exponent) times the number of cells, so a point on a cell
//! boundary is never misplaced by floating-point rounding.

use crate::analysis::pointset::Point;

/// floor(x · cells), exactly, for x in [0, 1) and cells < 2^40.
pub fn cell_index(x: f64, cells: u64) -> u64 {
    debug_assert!((0.0..1.0).contains(&x));
    if x <= 0.0 {
        return 0;
    }
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let (mant, e) =
        if exp == 0 { (bits & ((1 << 52) - 1), -1074) } else { ((bits & ((1 << 52) - 1)) | (1 << 52), exp - 1075) };
    // x = mant · 2^e with e < 0 for x < 1.
    let prod = mant as u128 * cells as u128;
    let shift = (-e) as u32;
    if shift >= 128 {
        0
    } else {
        (prod >> shift) as u64
    }
}

/// True when every cell of the k×k grid over `[0,1)²` holds exactly one
/// point (so `points.len()` must be k²).
pub fn is_stratified(points: &[Point], k: u64) -> bool {
    if points.len() as u64 != k * k {
        return false;
    }
    let mut seen = vec![false; points.len()];
    for p in points {
        let c = (cell_index(p[1], k) * k + cell_index(p[0], k)) as usize;
        if seen[c] {
            return false;
        }
        seen[c] = true;
    }
    true
}

/// True when the n points fall in n distinct columns and n distinct rows of
/// the n×n grid (a Latin hypercube / n-rooks arrangement).
pub fn is_latin(points: &[Point]) -> bool {
    let n = points.len() as u64;
    for axis in 0..2 {
        let mut seen = vec![false; points.len()];
        for p in points {
            let c = cell_index(p[axis], n) as usize;
            if seen[c] {
                return false;
            }
            seen[c] = true;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_on_boundaries() {
        // 0.3 · 10 rounds to exactly 3.0 in floating point, but the f64
        // nearest 0.3 is below 3/10, so its exact cell is 2.
        assert_eq!(cell_index(0.3, 10), 2);
        assert_eq!((0.3f64 * 10.0).floor() as u64, 3, "what naive floats say");
        assert_eq!(cell_index(0.5, 2), 1);
        assert_eq!(cell_index(0.5 - f64::EPSILON / 4.0, 2), 0);
        assert_eq!(cell_index(f64::MIN_POSITIVE, 1 << 39), 0);
        assert_eq!(cell_index(1.0 - f64::EPSILON / 2.0, 1 << 39), (1 << 39) - 1);
    }

    #[test]
    fn grid_and_rooks() {
        let k = 8u64;
        let grid: Vec<Point> =
            (0..k * k).map(|i| [((i % k) as f64 + 0.5) / k as f64, ((i / k) as f64 + 0.5) / k as f64]).collect();
        assert!(is_stratified(&grid, k));
        assert!(!is_latin(&grid));
        let n = 64u64;
        let rooks: Vec<Point> = (0..n).map(|i| [i as f64 / n as f64, ((i * 37) % n) as f64 / n as f64]).collect();
        assert!(is_latin(&rooks));
        let mut bad = rooks.clone();
        bad[1][1] = bad[0][1];
        assert!(!is_latin(&bad));
    }
}
