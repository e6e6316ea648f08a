//! The table pipeline: the on-disk format, the per-sampler checks and the
//! Rust code generator.
//!
//! These files are modules of the runtime crate's build script (`build/` at
//! the workspace root), shipped with the published package; table-gen
//! includes the very same files, so the writer here and the reader in
//! `build.rs` cannot drift apart.

#[path = "../../../build/format.rs"]
pub mod format;

#[path = "../../../build/checks.rs"]
pub mod checks;

#[path = "../../../build/codegen.rs"]
pub mod codegen;

#[path = "../../../build/registry.rs"]
pub mod registry;

#[path = "../../../build/spacing.rs"]
pub mod spacing;

/// Reads and decodes the workspace's `tables/<id>.bin` (e.g. `aa-fpo16`),
/// for the tables table-gen reads at run time rather than through bluegrid's
/// features, so they can be regenerated even when missing.
pub fn shipped_table(id: &str) -> Result<format::Table, String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("tables").join(format!("{id}.bin"));
    let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e} (regenerate it with table-gen)", path.display()))?;
    format::decode(&bytes).map_err(|e| format!("{}: {e}", path.display()))
}
