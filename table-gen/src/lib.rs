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
pub mod checks;
pub mod codegen;
pub mod discrepancy;
pub mod eval;
pub mod format;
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
pub mod torus;

/// Reads and decodes the workspace's `tables/<id>.bin` (e.g. `aa-fpo16`),
/// for the tables table-gen reads at run time rather than through bluegrid's
/// features, so they can be regenerated even when missing.
pub fn shipped_table(id: &str) -> Result<format::Table, String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("tables").join(format!("{id}.bin"));
    let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e} (regenerate it with table-gen)", path.display()))?;
    format::decode(&bytes).map_err(|e| format!("{}: {e}", path.display()))
}
