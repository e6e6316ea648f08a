//! # table-gen
//!
//! The offline half of bluegrid: optimisers that make the tables, the table
//! file format, and a point-set analysis toolkit (star discrepancy, spatial
//! statistics on a torus or in the plane, exact periodogram with the
//! measures of Heck et al. 2013, integration error studies, PNG plots).
//!
//! Everything here is std-only and deterministic from a seed.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod aa;
pub mod art;
pub mod discrepancy;
pub mod eval;
pub mod integration;
pub mod ldbn;
pub mod mesh;
pub mod optimise;
pub mod peers;
pub mod plot;
pub mod pointset;
pub mod report;
pub mod samplers;
pub mod spatial;
pub mod spectral;
pub mod spectrum;
pub mod strat;
pub mod table;
pub mod torus;
