//! Point sets, their domain, and reading them from text with clear errors.

use std::fmt;

/// A 2D point.
pub type Point = [f64; 2];

/// The rectangle `[0, width) × [0, height)` the points live in, and whether
/// it wraps around (a torus) or is a crop of an unbounded pattern (plane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain {
    /// Extent along x.
    pub width: f64,
    /// Extent along y.
    pub height: f64,
    /// `true`: toroidal distances; `false`: plane, no wrap-around.
    pub wrap: bool,
}

impl Domain {
    /// The unit torus, where optimisers and tables live.
    pub const UNIT_TORUS: Domain = Domain { width: 1.0, height: 1.0, wrap: true };
    /// The unit square without wrap-around, for crops of unbounded sets.
    pub const UNIT_PLANE: Domain = Domain { width: 1.0, height: 1.0, wrap: false };

    /// Area of the domain.
    pub fn area(&self) -> f64 {
        self.width * self.height
    }

    /// Largest attainable conflict radius for `n` points: the spacing of a
    /// hexagonal lattice of the same density, sqrt(2A / (√3 n)) (thesis §6.5.1).
    pub fn r_max(&self, n: usize) -> f64 {
        (2.0 * self.area() / (3f64.sqrt() * n as f64)).sqrt()
    }

    /// Shortest displacement from `a` to `b` (wrapped on a torus).
    pub fn delta(&self, a: Point, b: Point) -> Point {
        let mut d = [b[0] - a[0], b[1] - a[1]];
        if self.wrap {
            d[0] -= self.width * (d[0] / self.width).round();
            d[1] -= self.height * (d[1] / self.height).round();
        }
        d
    }

    /// Distance from `a` to `b` in this domain.
    pub fn distance(&self, a: Point, b: Point) -> f64 {
        let d = self.delta(a, b);
        d[0].hypot(d[1])
    }
}

/// Why a point file was refused.
#[derive(Debug, Clone, PartialEq)]
pub enum ParseError {
    /// A line that is not two numbers.
    NotTwoNumbers {
        /// 1-based line number.
        line: usize,
        /// The offending text (trimmed, shortened).
        text: String,
    },
    /// NaN or an infinity.
    NotFinite {
        /// 1-based line number.
        line: usize,
    },
    /// A coordinate outside `[0, width) × [0, height)`.
    OutOfRange {
        /// 1-based line number.
        line: usize,
        /// The point.
        point: Point,
    },
    /// Fewer points than the analysis needs.
    TooFew {
        /// Points found.
        found: usize,
        /// Points needed.
        needed: usize,
    },
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParseError::NotTwoNumbers { line, text } => {
                write!(f, "line {line}: expected two numbers \"x y\", found {text:?}")
            }
            ParseError::NotFinite { line } => write!(f, "line {line}: coordinate is NaN or infinite"),
            ParseError::OutOfRange { line, point } => {
                write!(f, "line {line}: point ({}, {}) lies outside the domain [0,1)x[0,1)", point[0], point[1])
            }
            ParseError::TooFew { found, needed } => {
                write!(f, "{found} points found, at least {needed} are needed")
            }
        }
    }
}

impl std::error::Error for ParseError {}

/// Parses one `x y` pair per line; blank lines and lines starting with `#`
/// are skipped. Every point must lie in `[0,1)²`. Returns the points and the
/// 1-based line number each came from.
pub fn parse_points(text: &str, min_points: usize) -> Result<(Vec<Point>, Vec<usize>), ParseError> {
    let mut points = Vec::new();
    let mut lines = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let mut it = t.split(|c: char| c.is_whitespace() || c == ',').filter(|s| !s.is_empty());
        let parsed = match (it.next(), it.next(), it.next()) {
            (Some(a), Some(b), None) => a.parse::<f64>().ok().zip(b.parse::<f64>().ok()),
            _ => None,
        };
        let Some((x, y)) = parsed else {
            let text: String = t.chars().take(60).collect();
            return Err(ParseError::NotTwoNumbers { line, text });
        };
        if !x.is_finite() || !y.is_finite() {
            return Err(ParseError::NotFinite { line });
        }
        if !(0.0..1.0).contains(&x) || !(0.0..1.0).contains(&y) {
            return Err(ParseError::OutOfRange { line, point: [x, y] });
        }
        points.push([x, y]);
        lines.push(line);
    }
    if points.len() < min_points {
        return Err(ParseError::TooFew { found: points.len(), needed: min_points });
    }
    Ok((points, lines))
}

/// Pairs of indices of exactly coincident points (each later copy paired
/// with the first occurrence), in input order.
pub fn duplicates(points: &[Point]) -> Vec<(usize, usize)> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    let key = |i: usize| (points[i][0].to_bits(), points[i][1].to_bits());
    order.sort_by_key(|&i| (key(i), i));
    let mut out = Vec::new();
    let mut first = 0;
    for w in 1..order.len() {
        if key(order[w]) == key(order[first]) {
            out.push((order[first], order[w]));
        } else {
            first = w;
        }
    }
    out.sort_by_key(|&(_, b)| b);
    out
}

/// Formats points one `x y` per line with Rust's shortest round-trip
/// formatting, so reading them back gives the identical values.
pub fn format_points(points: &[Point]) -> String {
    let mut s = String::with_capacity(points.len() * 40);
    for p in points {
        use std::fmt::Write as _;
        let _ = writeln!(s, "{} {}", p[0], p[1]);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_reports_the_bad_line() {
        let e = parse_points("0.1 0.2\n\n0.3 x\n", 1).unwrap_err();
        assert_eq!(e, ParseError::NotTwoNumbers { line: 3, text: "0.3 x".into() });
        assert_eq!(parse_points("0.1 NaN\n", 1).unwrap_err(), ParseError::NotFinite { line: 1 });
        assert_eq!(parse_points("0.1 inf\n", 1).unwrap_err(), ParseError::NotFinite { line: 1 });
        assert!(matches!(parse_points("# c\n1.0 0.5\n", 1).unwrap_err(), ParseError::OutOfRange { line: 2, .. }));
        assert!(matches!(parse_points("-0.1 0.5\n", 1).unwrap_err(), ParseError::OutOfRange { line: 1, .. }));
        assert!(parse_points("0.1 0.1 0.1\n", 1).unwrap_err().to_string().contains("line 1"));
        assert_eq!(parse_points("0.1 0.2\n", 3).unwrap_err(), ParseError::TooFew { found: 1, needed: 3 });
    }

    #[test]
    fn round_trip_is_exact() {
        let pts = vec![[0.1, 1.0 / 3.0], [f64::MIN_POSITIVE, 0.999_999_999_999_999_9]];
        let (back, lines) = parse_points(&format_points(&pts), 1).unwrap();
        assert_eq!(back, pts);
        assert_eq!(lines, vec![1, 2]);
    }

    #[test]
    fn duplicates_are_found_not_dropped() {
        let pts = vec![[0.5, 0.5], [0.1, 0.2], [0.5, 0.5], [0.1, 0.2], [0.5, 0.5]];
        assert_eq!(duplicates(&pts), vec![(0, 2), (1, 3), (0, 4)]);
    }

    #[test]
    fn torus_distance_wraps() {
        let d = Domain::UNIT_TORUS;
        assert!((d.distance([0.05, 0.5], [0.95, 0.5]) - 0.1).abs() < 1e-12);
        assert!((Domain::UNIT_PLANE.distance([0.05, 0.5], [0.95, 0.5]) - 0.9).abs() < 1e-12);
    }
}
