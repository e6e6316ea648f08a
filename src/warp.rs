//! Warps from the unit square onto the domains renderers sample (feature
//! `libm`): the concentric disk, uniform and cosine-weighted hemispheres,
//! the sphere, the triangle and the annulus, as in pbrt-v4's
//! `sampling.h`.
//!
//! Each warp is measure preserving (up to its density, stated with it), so
//! a stratified point set on the square stays stratified on the domain:
//! the image of a k×k grid of strata is k² regions of equal measure, one
//! point each. The trigonometry is `libm`'s, pure Rust, so every platform
//! gets the same bits.
//!
//! Inputs are meant to lie in `[0, 1)²`; anything else is clamped into
//! `[0, 1]` first (NaN counts as 0), so no input gives NaN, an infinity or
//! a value outside the domain: the disk's points satisfy `x² + y² ≤ 1` in
//! f32 arithmetic, hemisphere directions have `z ≥ 0`, barycentrics are
//! non-negative, and an annulus point's radius is in `[inner, outer]` up
//! to the rounding of one product.
//!
//! ```
//! use bluegrid::warp;
//! let [x, y] = warp::disk_concentric([0.25, 0.75]);
//! assert!(x * x + y * y <= 1.0);
//! let d = warp::hemisphere_cosine([0.0, 0.999_999_94]); // the extremes
//! assert!(d[2] >= 0.0 && d.iter().all(|c| c.is_finite()));
//! ```

use core::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

pub mod fixed;
#[cfg(feature = "glam")]
pub mod vec;

/// Density of [`hemisphere_uniform`] per unit solid angle: 1/(2π).
pub const HEMISPHERE_UNIFORM_PDF: f32 = 1.0 / TAU;

/// Density of [`sphere_uniform`] per unit solid angle: 1/(4π).
pub const SPHERE_UNIFORM_PDF: f32 = 1.0 / (2.0 * TAU);

/// Why a warp could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WarpError {
    /// Radii must be finite with `0 ≤ inner < outer`, `outer²` finite and
    /// an area whose pdf is finite.
    BadRadii,
}

impl core::fmt::Display for WarpError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            WarpError::BadRadii => {
                "an annulus needs finite radii with 0 <= inner < outer, outer² finite and an area whose pdf is finite"
            }
        })
    }
}

impl core::error::Error for WarpError {}

/// `v` clamped into `[0, 1]`, NaN to 0.
#[inline(always)]
fn unit(v: f32) -> f32 {
    if v > 0.0 {
        if v < 1.0 {
            v
        } else {
            1.0
        }
    } else {
        0.0
    }
}

/// √max(0, v): no NaN from a value rounded just below zero.
#[inline(always)]
fn sqrt0(v: f32) -> f32 {
    libm::sqrtf(if v > 0.0 { v } else { 0.0 })
}

/// The point at radius r and angle 2π·v.
#[inline(always)]
fn circle(r: f32, v: f32) -> [f32; 2] {
    let (sin, cos) = libm::sincosf(TAU * unit(v));
    [r * cos, r * sin]
}

/// A point of the unit disk (Shirley–Chiu concentric map, area
/// preserving, density 1/π): squares around the centre become rings.
///
/// ```
/// let [x, y] = bluegrid::warp::disk_concentric([0.5, 0.5]);
/// assert_eq!([x, y], [0.0, 0.0]); // the centre maps to the centre
/// ```
#[must_use]
pub fn disk_concentric(u: [f32; 2]) -> [f32; 2] {
    let (a, b) = (2.0 * unit(u[0]) - 1.0, 2.0 * unit(u[1]) - 1.0);
    if a == 0.0 && b == 0.0 {
        return [0.0, 0.0];
    }
    let (r, theta) = if a.abs() > b.abs() { (a, FRAC_PI_4 * (b / a)) } else { (b, FRAC_PI_2 - FRAC_PI_4 * (a / b)) };
    let (sin, cos) = libm::sincosf(theta);
    let (x, y) = (r * cos, r * sin);
    // cos² + sin² can round above 1 on the rim: pull such a point in by
    // one part in 2²³, which keeps it on the rim within f32's resolution.
    if x * x + y * y > 1.0 {
        let k = 1.0 - f32::EPSILON;
        [x * k, y * k]
    } else {
        [x, y]
    }
}

/// A direction of the upper hemisphere (z ≥ 0), uniform in solid angle
/// (density [`HEMISPHERE_UNIFORM_PDF`]); `u[0]` is z.
///
/// ```
/// let d = bluegrid::warp::hemisphere_uniform([1.0, 0.0]);
/// assert_eq!(d, [0.0, 0.0, 1.0]); // straight up
/// ```
#[must_use]
pub fn hemisphere_uniform(u: [f32; 2]) -> [f32; 3] {
    let z = unit(u[0]);
    let [x, y] = circle(sqrt0(1.0 - z * z), u[1]);
    [x, y, z]
}

/// A direction of the upper hemisphere with density cos θ / π (Malley's
/// method: the concentric disk lifted onto the hemisphere).
///
/// ```
/// let d = bluegrid::warp::hemisphere_cosine([0.5, 0.5]);
/// assert_eq!(d, [0.0, 0.0, 1.0]); // the disk's centre is the pole
/// ```
#[must_use]
pub fn hemisphere_cosine(u: [f32; 2]) -> [f32; 3] {
    let [x, y] = disk_concentric(u);
    [x, y, sqrt0(1.0 - x * x - y * y)]
}

/// Density of [`hemisphere_cosine`] per unit solid angle at a direction
/// whose z is `cos_theta`: cos θ / π (0 below the horizon).
#[must_use]
pub fn hemisphere_cosine_pdf(cos_theta: f32) -> f32 {
    if cos_theta > 0.0 {
        cos_theta / PI
    } else {
        0.0
    }
}

/// A direction of the unit sphere, uniform in solid angle (density
/// [`SPHERE_UNIFORM_PDF`]); z = 1 − 2·`u[0]`.
///
/// ```
/// let d = bluegrid::warp::sphere_uniform([0.0, 0.0]);
/// assert_eq!(d, [0.0, 0.0, 1.0]);
/// ```
#[must_use]
pub fn sphere_uniform(u: [f32; 2]) -> [f32; 3] {
    let z = 1.0 - 2.0 * unit(u[0]);
    let [x, y] = circle(sqrt0(1.0 - z * z), u[1]);
    [x, y, z]
}

/// Barycentric coordinates `[b0, b1, b2]` of a point uniform over any
/// triangle (pbrt-v4's low-distortion square-to-triangle map, area
/// preserving): the point is b0·A + b1·B + b2·C.
///
/// ```
/// let b = bluegrid::warp::triangle_uniform([0.3, 0.6]);
/// assert!(b.iter().all(|&c| c >= 0.0) && (b[0] + b[1] + b[2] - 1.0).abs() < 1e-6);
/// ```
#[must_use]
pub fn triangle_uniform(u: [f32; 2]) -> [f32; 3] {
    let (u0, u1) = (unit(u[0]), unit(u[1]));
    let (b0, b1) = if u0 < u1 {
        let b0 = u0 / 2.0;
        (b0, u1 - b0)
    } else {
        let b1 = u1 / 2.0;
        (u0 - b1, b1)
    };
    let b2 = 1.0 - b0 - b1;
    [b0, b1, if b2 > 0.0 { b2 } else { 0.0 }]
}

/// An annulus `inner ≤ |p| ≤ outer` around the origin, sampled uniformly
/// in area.
///
/// ```
/// use bluegrid::warp::{Annulus, WarpError};
/// let ring = Annulus::new(0.5, 1.0).unwrap();
/// let [x, y] = ring.sample([0.0, 0.25]);
/// assert!((x * x + y * y).sqrt() >= 0.5);
/// assert_eq!(Annulus::new(1.0, 0.5), Err(WarpError::BadRadii));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Annulus {
    inner: f32,
    outer: f32,
    inner2: f32,
    span2: f32,
}

impl Annulus {
    /// The annulus between radii `inner` and `outer`; an annulus whose
    /// area or pdf f32 cannot hold (outer² overflows, or the area
    /// π(outer² − inner²) is so small that its pdf is infinite) is
    /// [`WarpError::BadRadii`].
    ///
    /// ```
    /// use bluegrid::warp::{Annulus, WarpError};
    /// assert_eq!(Annulus::new(0.0, 1.2e-38), Err(WarpError::BadRadii)); // pdf would be inf
    /// assert!(Annulus::new(0.0, 1e-15).unwrap().pdf().is_finite());
    /// ```
    pub fn new(inner: f32, outer: f32) -> Result<Annulus, WarpError> {
        let ok = inner.is_finite() && outer.is_finite() && inner >= 0.0 && inner < outer;
        let (inner2, outer2) = (inner * inner, outer * outer);
        let span2 = outer2 - inner2;
        let pdf = 1.0 / (PI * span2);
        if !ok || !outer2.is_finite() || span2.is_nan() || span2 <= 0.0 || !pdf.is_finite() {
            return Err(WarpError::BadRadii);
        }
        Ok(Annulus { inner, outer, inner2, span2 })
    }

    /// Inner and outer radius.
    #[must_use]
    pub fn radii(&self) -> [f32; 2] {
        [self.inner, self.outer]
    }

    /// Density per unit area: 1 / (π (outer² − inner²)).
    #[must_use]
    pub fn pdf(&self) -> f32 {
        1.0 / (PI * self.span2)
    }

    /// A point of the annulus: `u[0]` picks the radius (r² linear in it),
    /// `u[1]` the angle.
    #[must_use]
    pub fn sample(&self, u: [f32; 2]) -> [f32; 2] {
        let r = sqrt0(self.inner2 + unit(u[0]) * self.span2);
        let r = if r < self.inner {
            self.inner
        } else if r > self.outer {
            self.outer
        } else {
            r
        };
        circle(r, u[1])
    }
}
