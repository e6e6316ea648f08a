//! Integration error: two test integrands with exact references, and the
//! error-vs-N study over randomised realisations with a fitted log-log slope.

use crate::analysis::pointset::Point;
use rayon::prelude::*;

/// A test integrand over `[0,1)²` with its exact integral.
#[derive(Clone, Copy, Debug)]
pub enum Integrand {
    /// Indicator of the disk of radius 0.25 centred at (0.5, 0.5): a
    /// discontinuity, where stratification gives variance ~ N^-1.5.
    Disk,
    /// Isotropic Gaussian exp(−|x − c|²/(2σ²)), c = (0.5, 0.5), σ = 0.15.
    Gaussian,
}

const SIGMA: f64 = 0.15;

impl Integrand {
    /// Value at `p`.
    pub fn eval(self, p: Point) -> f64 {
        let (dx, dy) = (p[0] - 0.5, p[1] - 0.5);
        let r2 = dx * dx + dy * dy;
        match self {
            Integrand::Disk => f64::from(u8::from(r2 < 0.0625)),
            Integrand::Gaussian => libm::exp(-r2 / (2.0 * SIGMA * SIGMA)),
        }
    }
    /// Exact integral over the unit square.
    pub fn reference(self) -> f64 {
        match self {
            Integrand::Disk => std::f64::consts::PI / 16.0,
            Integrand::Gaussian => {
                let one_d = SIGMA * (2.0 * std::f64::consts::PI).sqrt() * libm::erf(0.5 / (SIGMA * 2f64.sqrt()));
                one_d * one_d
            }
        }
    }
    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Integrand::Disk => "disk",
            Integrand::Gaussian => "gaussian",
        }
    }
}

/// Quasi-Monte Carlo estimate: the mean of `f` over `points`.
pub fn estimate(points: &[Point], f: Integrand) -> f64 {
    points.iter().map(|&p| f.eval(p)).sum::<f64>() / points.len() as f64
}

/// Mean squared error at one N over `realisations` seeds.
#[derive(Clone, Copy, Debug)]
pub struct ErrorAt {
    /// Number of points.
    pub n: usize,
    /// Mean squared error over the realisations.
    pub mse: f64,
}

/// Least-squares slope of log(y) against log(x).
pub fn log_log_slope(xy: &[(f64, f64)]) -> f64 {
    let m = xy.len() as f64;
    let lx: Vec<f64> = xy.iter().map(|p| p.0.ln()).collect();
    let ly: Vec<f64> = xy.iter().map(|p| p.1.ln()).collect();
    let (mx, my) = (lx.iter().sum::<f64>() / m, ly.iter().sum::<f64>() / m);
    let cov: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let var: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    cov / var
}

/// Error study: MSE at each N over seeds `0..realisations`, and the slope of
/// log MSE against log N (white noise −1, jittered grid −1.5 on the disk).
pub fn error_study<G>(generate: G, ns: &[usize], realisations: u64, f: Integrand) -> (Vec<ErrorAt>, f64)
where
    G: Fn(usize, u64) -> Vec<Point> + Sync,
{
    let reference = f.reference();
    let rows: Vec<ErrorAt> = ns
        .iter()
        .map(|&n| {
            // Collected in seed order and summed serially: a parallel float
            // sum would group additions by work stealing and vary in the
            // last bits from run to run.
            let squares: Vec<f64> = (0..realisations)
                .into_par_iter()
                .map(|seed| {
                    let e = estimate(&generate(n, seed), f) - reference;
                    e * e
                })
                .collect();
            let sq: f64 = squares.iter().sum();
            ErrorAt { n, mse: sq / realisations as f64 }
        })
        .collect();
    let xy: Vec<(f64, f64)> = rows.iter().map(|r| (r.n as f64, r.mse)).collect();
    let slope = log_log_slope(&xy);
    (rows, slope)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_match_dense_quadrature() {
        // Midpoint rule on a 2000² grid.
        let k = 2000;
        for f in [Integrand::Disk, Integrand::Gaussian] {
            let mut s = 0.0;
            for i in 0..k {
                for j in 0..k {
                    s += f.eval([(i as f64 + 0.5) / k as f64, (j as f64 + 0.5) / k as f64]);
                }
            }
            let q = s / (k * k) as f64;
            assert!((q - f.reference()).abs() < 2e-5, "{}: {q} vs {}", f.name(), f.reference());
        }
    }

    #[test]
    fn slope_of_a_power_law() {
        let xy: Vec<(f64, f64)> = [16.0, 64.0, 256.0].iter().map(|&x: &f64| (x, 3.0 * x.powf(-1.5))).collect();
        assert!((log_log_slope(&xy) + 1.5).abs() < 1e-12);
    }
}
