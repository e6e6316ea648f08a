//! One call that measures everything the thesis reports about a point set.

use crate::analysis::discrepancy::{l2_star_discrepancy, star_discrepancy};
use crate::analysis::integration::Integrand;
use crate::analysis::pointset::{duplicates, Domain, Point};
use crate::analysis::spatial::{spatial_stats, SpatialStats};
use crate::analysis::spectrum::{spectrum, Spectrum};
use crate::analysis::strat::{is_latin, is_stratified};

/// All measures of one point set.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// Number of points.
    pub n: usize,
    /// Whether the spatial measures wrapped around.
    pub torus: bool,
    /// Pairs of coincident points (input indices).
    pub duplicates: Vec<(usize, usize)>,
    /// Spatial measures over the distinct points; dmin is 0 with duplicates.
    pub spatial: Option<SpatialStats>,
    /// Exact star discrepancy.
    pub star: f64,
    /// L2-star discrepancy.
    pub l2_star: f64,
    /// The periodogram and radial measures.
    pub spectrum: Spectrum,
    /// Effective Nyquist frequency (units of √n).
    pub nu_eff: f64,
    /// Oscillation Ω.
    pub omega: f64,
    /// Stratified on the k×k grid, when n = k².
    pub stratified: Option<bool>,
    /// Latin (n-rooks) on the n×n grid.
    pub latin: bool,
    /// Absolute integration errors (disk, Gaussian).
    pub integration: [(Integrand, f64); 2],
}

/// Measures `points` (in `[0,1)²`); `fmax` bounds the periodogram.
pub fn evaluate(points: &[Point], domain: Domain, fmax: usize) -> Evaluation {
    let dups = duplicates(points);
    let spatial = if dups.is_empty() {
        spatial_stats(points, domain).ok()
    } else {
        let mut keep = vec![true; points.len()];
        for &(_, b) in &dups {
            keep[b] = false;
        }
        let distinct: Vec<Point> = points.iter().zip(&keep).filter(|(_, &k)| k).map(|(p, _)| *p).collect();
        spatial_stats(&distinct, domain).ok().map(|mut s| {
            s.dmin = 0.0;
            s.beta = f64::INFINITY;
            s
        })
    };
    let spec = spectrum(points, fmax);
    let k = (points.len() as f64).sqrt().round() as u64;
    Evaluation {
        n: points.len(),
        torus: domain.wrap,
        duplicates: dups,
        spatial,
        star: star_discrepancy(points),
        l2_star: l2_star_discrepancy(points),
        nu_eff: spec.effective_nyquist(),
        omega: spec.oscillation(),
        spectrum: spec,
        stratified: (k * k == points.len() as u64).then(|| is_stratified(points, k)),
        latin: is_latin(points),
        integration: [Integrand::Disk, Integrand::Gaussian]
            .map(|f| (f, (crate::analysis::integration::estimate(points, f) - f.reference()).abs())),
    }
}

impl Evaluation {
    /// Human-readable summary, one measure per line.
    pub fn text(&self) -> String {
        let mut s = String::new();
        use std::fmt::Write as _;
        let _ = writeln!(s, "points           {}", self.n);
        let _ = writeln!(s, "domain           {}", if self.torus { "torus" } else { "plane (no wrap-around)" });
        if !self.duplicates.is_empty() {
            let _ = writeln!(s, "duplicates       {} (dmin = 0)", self.duplicates.len());
        }
        let _ = writeln!(s, "star discrepancy {:.12}", self.star);
        let _ = writeln!(s, "L2-star          {:.12}", self.l2_star);
        if let Some(sp) = &self.spatial {
            // A crop too small for any interior star has no BOO or
            // capacity: say so rather than print NaN.
            let v = |x: f64| if x.is_finite() { format!("{x:.4}") } else { "n/a (no interior point)".into() };
            let _ = writeln!(s, "dmin (rf)        {}", v(sp.dmin));
            let _ = writeln!(s, "davg             {}", v(sp.davg));
            let _ = writeln!(s, "rc               {}", v(sp.rc));
            let _ = writeln!(s, "beta = rc/dmin   {}", v(sp.beta));
            let _ = writeln!(s, "BOO              {}", v(sp.boo));
            let _ = writeln!(s, "capacity std     {}", v(sp.capacity_std));
            let _ = writeln!(s, "capacity max dev {}", v(sp.capacity_max_dev));
            if !self.torus {
                let _ = writeln!(s, "interior points  {}", sp.interior);
            }
        }
        let _ = writeln!(s, "nu_eff           {:.4}", self.nu_eff);
        let _ = writeln!(s, "Omega            {:.4}", self.omega);
        let _ =
            writeln!(s, "stratified       {}", self.stratified.map_or("n/a (n not square)".into(), |b| b.to_string()));
        let _ = writeln!(s, "latin            {}", self.latin);
        for (f, e) in &self.integration {
            let _ = writeln!(s, "error {:<10} {:.3e}", f.name(), e);
        }
        s
    }

    /// Machine-readable summary.
    pub fn json(&self) -> serde_json::Value {
        let sp = self.spatial.as_ref();
        let num = |v: f64| if v.is_finite() { serde_json::json!(v) } else { serde_json::Value::Null };
        serde_json::json!({
            "n": self.n,
            "torus": self.torus,
            "duplicates": self.duplicates.len(),
            "star_discrepancy": self.star,
            "l2_star_discrepancy": self.l2_star,
            "dmin": sp.map(|s| num(s.dmin)),
            "davg": sp.map(|s| num(s.davg)),
            "rc": sp.map(|s| num(s.rc)),
            "beta": sp.map(|s| num(s.beta)),
            "boo": sp.map(|s| num(s.boo)),
            "capacity_std": sp.map(|s| num(s.capacity_std)),
            "capacity_max_dev": sp.map(|s| num(s.capacity_max_dev)),
            "interior": sp.map(|s| s.interior),
            "nu_eff": num(self.nu_eff),
            "omega": num(self.omega),
            "stratified": self.stratified,
            "latin": self.latin,
            "error_disk": self.integration[0].1,
            "error_gaussian": self.integration[1].1,
            "radial_power": self.spectrum.radial.iter().skip(1).map(|&v| num(v)).collect::<Vec<_>>(),
        })
    }
}

/// The quick measures the samplers' tests and trade tables use: dmin
/// (relative to r_max), ν_eff (units of √n) and mean anisotropy, without
/// [`evaluate`]'s O(n²) star discrepancy or its 6√n periodogram, so 65,536
/// points take seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quality {
    /// Points measured.
    pub n: usize,
    /// Conflict radius / r_max.
    pub dmin: f64,
    /// Effective Nyquist frequency.
    pub nu_eff: f64,
    /// Mean anisotropy (dB) over rings 1..=2√n.
    pub anisotropy: f64,
}

impl Quality {
    /// Measures `points` on the torus (`wrap`) or in the plane.
    pub fn of(points: &[Point], wrap: bool) -> Result<Quality, String> {
        let domain = Domain { width: 1.0, height: 1.0, wrap };
        let st = spatial_stats(points, domain).map_err(|e| e.to_string())?;
        // ν_eff is decided where the disk mean first exceeds ½, near √n:
        // 2.5·√n covers it at a fraction of the full periodogram's cost.
        let sp = spectrum(points, ((2.5 * (points.len() as f64).sqrt()).ceil() as usize).max(8));
        let hi = ((2.0 * (points.len() as f64).sqrt()) as usize).min(sp.fmax);
        let an: Vec<f64> = sp.anisotropy[1..=hi].iter().copied().filter(|v| v.is_finite()).collect();
        let anisotropy = an.iter().sum::<f64>() / an.len().max(1) as f64;
        Ok(Quality { n: points.len(), dmin: st.dmin, nu_eff: sp.effective_nyquist(), anisotropy })
    }
}
