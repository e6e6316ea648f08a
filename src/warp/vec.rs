//! The warps on `glam` types (features `glam` and `libm`): the same
//! values as [`crate::warp`]'s array functions.
//!
//! ```
//! use bluegrid::warp;
//! use glam::Vec2;
//! let d = warp::vec::hemisphere_cosine(Vec2::new(0.3, 0.8));
//! assert_eq!(d.to_array(), warp::hemisphere_cosine([0.3, 0.8]));
//! ```

use crate::warp;
use glam::{Vec2, Vec3};

/// [`warp::disk_concentric`].
#[must_use]
pub fn disk_concentric(u: Vec2) -> Vec2 {
    Vec2::from(warp::disk_concentric(u.to_array()))
}
/// [`warp::hemisphere_uniform`].
#[must_use]
pub fn hemisphere_uniform(u: Vec2) -> Vec3 {
    Vec3::from(warp::hemisphere_uniform(u.to_array()))
}
/// [`warp::hemisphere_cosine`].
#[must_use]
pub fn hemisphere_cosine(u: Vec2) -> Vec3 {
    Vec3::from(warp::hemisphere_cosine(u.to_array()))
}
/// [`warp::sphere_uniform`].
#[must_use]
pub fn sphere_uniform(u: Vec2) -> Vec3 {
    Vec3::from(warp::sphere_uniform(u.to_array()))
}
/// [`warp::triangle_uniform`]: the barycentrics as a `Vec3`.
#[must_use]
pub fn triangle_uniform(u: Vec2) -> Vec3 {
    Vec3::from(warp::triangle_uniform(u.to_array()))
}
/// A point of triangle (a, b, c), uniform in area.
///
/// ```
/// use bluegrid::warp::vec::triangle_point;
/// use glam::{Vec2, Vec3};
/// let p = triangle_point(Vec2::new(0.2, 0.7), [Vec3::ZERO, Vec3::X, Vec3::Y]);
/// assert!(p.x >= 0.0 && p.y >= 0.0 && p.x + p.y <= 1.0 + 1e-6 && p.z == 0.0);
/// ```
#[must_use]
pub fn triangle_point(u: Vec2, [a, b, c]: [Vec3; 3]) -> Vec3 {
    let [b0, b1, b2] = warp::triangle_uniform(u.to_array());
    a * b0 + b * b1 + c * b2
}
