//! # bluegrid
//!
//! Real-time point samplers from *A. G. M. Ahmed, "Grid-based point
//! sampling"* (PhD thesis, chapters 3–6): a regular grid morphed by
//! displacements optimised offline, so a sample costs a few bit operations
//! and one table lookup. `#![no_std]`, no allocation, no dependencies, no
//! panic path on any sampling function: for firmware, shaders written in
//! Rust, games, and raw-throughput benchmarks.
//!
//! ## Which sampler for which job
//!
//! | job | sampler | why |
//! |---|---|---|
//! | Monte Carlo integration, pixel sampling | [`ldbn`] | stratified, Latin and low discrepancy (D* within 1.3× of Owen-scrambled Sobol) with a blue-noise spectrum; any stratum in O(1) |
//! | scattering objects over a world in its own units, at a guaranteed spacing, in seamless chunks | [`scatter::Scatter`] | an AA pattern or LDBN set laid at a step derived from the table's exact minimum distance |
//! | scattering objects over an unbounded world (trees, rocks, stars) | [`aa`] | non-periodic blue noise at any `i64` coordinate, exact; adjacent windows tile without seams |
//! | stippling, importance sampling, progressive refinement | [`art`] | one sample per tile at any depth, ordered for progressive use; adaptive to a density |
//! | no table at all | [`ldbn::LdbnHashed`], [`ldbn::PVDC`] | low discrepancy from a hash or the plain van der Corput template |
//! | a renderer's per-pixel samples, error blue in screen space | [`pixel::ScreenSampler`] | stateless `start(pixel, index)` then `get_2d(dim)`: a (0,m,2)-net per pixel at every power-of-two prefix, pixels in an optimised Morton order; power-of-two spp |
//! | a renderer's per-pixel samples (any W×H, any spp) | [`pixel::PixelSampler`] | stateless `sample_2d(pixel, index, pair)`: LDBN between pixels at 1 spp, every power-of-two prefix stratified inside a pixel |
//! | disks, hemispheres, spheres, triangles, annuli | `warp` (feature `libm`) | measure-preserving maps from the unit square, so stratification carries over |
//!
//! The repository's `docs/` measure every sampler's speed and quality side
//! by side (`docs/benchmarks.md` and one page per sampler), with pictures.
//! [`profile::PROFILES`] lists every table profile.
//!
//! ## Quick start
//!
//! LDBN: a 64×64 window of strata at a seeded random origin.
//!
//! ```
//! # #[cfg(feature = "ldbn-pushpull")] {
//! use bluegrid::ldbn::{Window, PUSHPULL};
//! let window = Window::random(7, [64, 64]).unwrap();
//! let mut points = [[0.0f32; 2]; 64 * 64];
//! PUSHPULL.fill(&window, &mut points).unwrap();
//! # }
//! ```
//!
//! AA Patterns: the objects of a 200×200 patch of the grid, far from the origin.
//!
//! ```
//! # #[cfg(feature = "aa-fpo")] {
//! use bluegrid::aa::{AaWindow, FPO};
//! let patch = AaWindow::new([1 << 40, -(1 << 33)], [200, 200]).unwrap();
//! let mut points = vec![[0.0f32; 2]; FPO.count(&patch)];
//! FPO.fill_unit_f32(&patch, &mut points);
//! # }
//! ```
//!
//! ART: 4×4 tiles, uniform; or the first 1,000 progressive samples of a tile.
//!
//! ```
//! # #[cfg(feature = "art-lloydfpo")] {
//! use bluegrid::art::{ArtWindow, LLOYDFPO};
//! let tiles = ArtWindow::new([0, 0], [4, 4]).unwrap();
//! let mut points = [[0.0f32; 2]; 16];
//! LLOYDFPO.fill_uniform(&tiles, &mut points);
//! let mut refined = [[0.0f32; 2]; 1000];
//! LLOYDFPO.fill_progressive([0, 0], &mut refined);
//! # }
//! ```
//!
//! Table-free LDBN (Algorithm 4.1): chunk size 16, seed 3.
//!
//! ```
//! use bluegrid::ldbn::{LdbnHashed, Window};
//! let sampler = LdbnHashed::new(16, 3).unwrap();
//! let mut points = [[0.0f32; 2]; 32 * 32];
//! sampler.fill(&Window::square([0, 0], 32).unwrap(), &mut points).unwrap();
//! ```
//!
//! ## Features: build only what a scene needs
//!
//! Each baked table is a Cargo feature named `<sampler>-<profile>`
//! (`ldbn-balanced`, `ldbn-balanced64`, `ldbn-step`, `ldbn-pushpull`,
//! `ldbn-lloydfpo`, `aa-pushpull`, `aa-fpo`, `aa-step`, `art-lloydfpo` by
//! default; `aa-fpo16`, `aa-fpo32`, `aa-fpo128`, `art-postopt`, the
//! 1.9 MB post-optimised ART of §5.6.2, and `art-multiclass`, the 70 KB
//! multi-class ART of §5.4.2, on request). With
//! `default-features = false` and one feature, a build
//! carries exactly that table; [`tables::COMPILED_TABLES`] lists them.
//!
//! ## Conventions
//!
//! * **Integer core, float edge.** Coordinates are computed as 32-bit fixed
//!   point (`u32`, value / 2³²) and converted last with [`parts::to_f32`] or
//!   [`parts::to_f64`]. Both are exact truncations and never return `1.0`.
//! * **Errors, not panics.** Constructors return a `Result`; sampling
//!   functions wrap indices and write at most the caller's buffer. An LTO
//!   build of every sampling path links no panic machinery (checked in CI).
//! * **Deterministic.** Integer arithmetic throughout the core: the same
//!   inputs give the same bits on every platform.
//!
//! ```
//! use bluegrid::parts;
//! // The van der Corput radical inverse is a bit reversal in fixed point.
//! assert_eq!(parts::to_f64(parts::van_der_corput(1)), 0.5);
//! assert_eq!(parts::to_f64(parts::van_der_corput(3)), 0.75);
//! assert!(parts::to_f32(u32::MAX) < 1.0);
//! ```
#![no_std]
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod aa;
pub mod art;
// Also a module of build.rs and table-gen, which use all of it.
#[allow(dead_code)]
mod check;
pub mod grid;
mod integrations;
pub mod ldbn;
pub mod parts;
pub mod pixel;
pub mod profile;
pub mod scatter;
#[cfg(feature = "libm")]
pub mod warp;

// The README's recipes are doctests (they use the default tables and the
// warps).
#[cfg(all(
    doctest,
    feature = "libm",
    feature = "ldbn-balanced",
    feature = "ldbn-balanced64",
    feature = "aa-fpo",
    feature = "pixel-screen"
))]
#[doc = include_str!("../README.md")]
pub struct ReadmeRecipes;

/// The tables compiled into this build (see the crate docs on features).
///
/// Generated by `build.rs` from `tables/*.bin`: one module per enabled
/// table with its parameters as `pub const` and its arrays as `pub static`.
pub mod tables {
    include!(concat!(env!("OUT_DIR"), "/tables.rs"));
}
