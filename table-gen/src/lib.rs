//! # table-gen
//!
//! The offline half of bluegrid: optimisers that make the tables
//! ([`optimise`]), the offline half of each sampler ([`samplers`]), the table
//! file format shared with the runtime's build script ([`table`]), the
//! command line and the report ([`cli`]), and a point-set analysis toolkit
//! ([`analysis`]: (star discrepancy, spatial
//! statistics on a torus or in the plane, exact periodogram with the
//! measures of Heck et al. 2013, integration error studies, PNG plots).
//!
//! Everything here is std-only and deterministic from a seed.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

// Dependencies point one way: cli → samplers → optimise → analysis, and
// samplers → table (ARCHITECTURE.md at the workspace root).
pub mod analysis;
pub mod cli;
pub mod gpu;
pub mod optimise;
pub mod samplers;
pub mod table;
