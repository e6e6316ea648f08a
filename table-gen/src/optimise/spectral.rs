//! Spectral shaping: gradient descent on the exact periodogram, for noise
//! profiles that push-pull and Lloyd cannot express.
//!
//! The energy is the total power over a band of integer frequencies,
//! E = Σ_{0 < |k| < R} P(k), P(k) = |F(k)|²/n, F(k) = Σⱼ e^{−2πi k·xⱼ}; its
//! gradient is ∂E/∂xⱼ = (4π/n) Σₖ k · Im(conj F(k) · e^{−2πi k·xⱼ}). Driving
//! E to zero gives a *step* profile (no power below the cut-off R, Heck et
//! al. 2013). Points that share a group move by their average gradient
//! (Algorithm 3.2). Every sum runs in a fixed order, so results are bit
//! for bit reproducible whatever the thread count.

use crate::analysis::pointset::{Domain, Point};
use crate::analysis::spectrum::phases;
use crate::optimise::torus::wrap_point;
use crate::optimise::Bounds;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Parameters of [`minimise_band`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Cut-off R in units of √n: frequencies 0 < |k| < R·√n are suppressed.
    pub cutoff: f64,
    /// Iterations.
    pub iters: usize,
    /// First step: the largest move of a point, relative to r_max.
    pub step: f64,
}

impl Default for Band {
    fn default() -> Self {
        Band { cutoff: 0.85, iters: 150, step: 0.05 }
    }
}

/// The half-plane band: kᵧ > 0, or kᵧ = 0 and kₓ > 0, with 0 < |k| < r.
fn band(r: f64) -> (usize, Vec<(i64, i64)>) {
    let rr = r.ceil() as i64;
    let mut ks = Vec::new();
    for ky in 0..=rr {
        for kx in -rr..=rr {
            if (ky == 0 && kx <= 0) || ((kx * kx + ky * ky) as f64) >= r * r {
                continue;
            }
            ks.push((kx, ky));
        }
    }
    (rr as usize, ks)
}

/// Energy and gradient of the band power at `pts`.
fn energy_gradient(pts: &[Point], rr: usize, ks: &[(i64, i64)]) -> (f64, Vec<Point>) {
    let n = pts.len();
    let (w, h) = (2 * rr + 1, rr + 1);
    let xs: Vec<f64> = pts.iter().map(|p| p[0]).collect();
    let ys: Vec<f64> = pts.iter().map(|p| p[1]).collect();
    let (mut exr, mut exi) = (vec![0.0; n * w], vec![0.0; n * w]);
    phases(&xs, -(rr as i64), w, &mut exr, &mut exi);
    let (mut eyr, mut eyi) = (vec![0.0; n * h], vec![0.0; n * h]);
    phases(&ys, 0, h, &mut eyr, &mut eyi);
    // F per frequency of the band, each a sequential sum over points.
    let f: Vec<(f64, f64)> = ks
        .par_iter()
        .map(|&(kx, ky)| {
            let (cx, cy) = ((kx + rr as i64) as usize, ky as usize);
            let (mut re, mut im) = (0.0, 0.0);
            for j in 0..n {
                let (a, b) = (exr[j * w + cx], exi[j * w + cx]);
                let (c, d) = (eyr[j * h + cy], eyi[j * h + cy]);
                re += a * c - b * d;
                im += a * d + b * c;
            }
            (re, im)
        })
        .collect();
    let energy = f.iter().map(|(r, i)| r * r + i * i).sum::<f64>() / n as f64;
    let scale = 4.0 * PI / n as f64;
    let grad: Vec<Point> = (0..n)
        .into_par_iter()
        .map(|j| {
            let (mut gx, mut gy) = (0.0, 0.0);
            for (&(kx, ky), &(fr, fi)) in ks.iter().zip(&f) {
                let (cx, cy) = ((kx + rr as i64) as usize, ky as usize);
                let (a, b) = (exr[j * w + cx], exi[j * w + cx]);
                let (c, d) = (eyr[j * h + cy], eyi[j * h + cy]);
                let (er, ei) = (a * c - b * d, a * d + b * c);
                // Im(conj(F)·e) = fr·ei − fi·er.
                let im = fr * ei - fi * er;
                gx += kx as f64 * im;
                gy += ky as f64 * im;
            }
            [scale * gx, scale * gy]
        })
        .collect();
    (energy, grad)
}

/// Mean of `v` over each group, written back to every member.
fn group_mean(v: &mut [Point], groups: &[u32]) {
    let count = groups.iter().copied().max().map_or(0, |m| m as usize + 1);
    let mut sum = vec![[0.0, 0.0, 0.0]; count];
    for (g, p) in groups.iter().zip(v.iter()) {
        let s = &mut sum[*g as usize];
        s[0] += p[0];
        s[1] += p[1];
        s[2] += 1.0;
    }
    for (g, p) in groups.iter().zip(v.iter_mut()) {
        let s = sum[*g as usize];
        *p = [s[0] / s[2], s[1] / s[2]];
    }
}

/// The band energy E and its gradient per point, for a cut-off in √n units.
pub fn band_gradient(pts: &[Point], cutoff: f64) -> (f64, Vec<Point>) {
    let (rr, ks) = band(cutoff * (pts.len() as f64).sqrt());
    energy_gradient(pts, rr, &ks)
}

/// Band power of a set, E / |band| (mean P over the band; 1 for white noise).
pub fn band_power(pts: &[Point], cutoff: f64) -> f64 {
    let (rr, ks) = band(cutoff * (pts.len() as f64).sqrt());
    let (e, _) = energy_gradient(pts, rr, &ks);
    e / ks.len().max(1) as f64
}

/// Descends the band power from `pts` with moves shared by `groups` (one id
/// per point). A step that raises the energy is undone and halved; one that
/// lowers it is kept and grown by 20%. Returns the mean band power at the
/// end; `progress` sees (iteration, mean band power).
pub fn minimise_band(
    pts: &mut [Point],
    groups: &[u32],
    params: &Band,
    progress: impl FnMut(usize, f64),
) -> Result<f64, String> {
    if groups.len() != pts.len() {
        return Err(format!("{} points with {} group ids", pts.len(), groups.len()));
    }
    descend(pts, groups, None, params, progress)
}

/// [`minimise_band`] for points confined to cells (`cells[i]` holds point
/// i, each moving alone): a move that would take a point out of its cell is
/// skipped for that step, the policy thesis §4.4.2 prefers to clamping
/// because it biases the cell edges less.
pub fn minimise_band_confined(
    pts: &mut [Point],
    cells: &[Bounds],
    params: &Band,
    progress: impl FnMut(usize, f64),
) -> Result<f64, String> {
    if cells.len() != pts.len() {
        return Err(format!("{} points with {} cells", pts.len(), cells.len()));
    }
    if pts.iter().zip(cells).any(|(p, c)| !inside(p, c)) {
        return Err("a point starts outside its cell".into());
    }
    let groups: Vec<u32> = (0..pts.len() as u32).collect();
    descend(pts, &groups, Some(cells), params, progress)
}

fn inside(p: &Point, [lo, hi]: &Bounds) -> bool {
    (lo[0]..hi[0]).contains(&p[0]) && (lo[1]..hi[1]).contains(&p[1])
}

fn descend(
    pts: &mut [Point],
    groups: &[u32],
    cells: Option<&[Bounds]>,
    params: &Band,
    mut progress: impl FnMut(usize, f64),
) -> Result<f64, String> {
    let n = pts.len();
    if n < 3 {
        return Err(format!("{n} points; the band needs at least 3"));
    }
    if !(params.cutoff > 0.0 && params.cutoff <= 4.0 && params.step > 0.0 && params.step.is_finite()) {
        return Err("cut-off must be in (0, 4] and the step positive".into());
    }
    let (rr, ks) = band(params.cutoff * (n as f64).sqrt());
    let r_max = Domain::UNIT_TORUS.r_max(n);
    let mut step = params.step * r_max;
    let (mut e, mut g) = energy_gradient(pts, rr, &ks);
    group_mean(&mut g, groups);
    for it in 1..=params.iters {
        let gmax = g.iter().map(|v| v[0].hypot(v[1])).fold(0.0, f64::max);
        if gmax == 0.0 || step < 1e-6 * r_max {
            break;
        }
        let k = step / gmax;
        let trial: Vec<Point> = pts
            .iter()
            .zip(&g)
            .enumerate()
            .map(|(i, (p, v))| {
                let q = [p[0] - k * v[0], p[1] - k * v[1]];
                match cells {
                    Some(c) if !inside(&q, &c[i]) => *p,
                    Some(_) => q,
                    None => wrap_point(q),
                }
            })
            .collect();
        let (e2, mut g2) = energy_gradient(&trial, rr, &ks);
        if e2 < e {
            pts.copy_from_slice(&trial);
            group_mean(&mut g2, groups);
            (e, g) = (e2, g2);
            step *= 1.2;
        } else {
            step *= 0.5;
        }
        progress(it, e / ks.len() as f64);
    }
    Ok(e / ks.len().max(1) as f64)
}
