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
    decode_as(&bytes, id, &path)
}

/// Decodes `bytes`, read from `path`, as table `id`. The build refuses a
/// file whose header names another table; so does the run-time loader, or
/// `points aa-step` would print FPO's points from a misnamed copy.
pub fn decode_as(bytes: &[u8], id: &str, path: &std::path::Path) -> Result<format::Table, String> {
    let table = format::decode(bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    if table.id() != id {
        return Err(format!("{}: holds table {:?}, not {id:?}", path.display(), table.id()));
    }
    Ok(table)
}

#[cfg(test)]
mod tests {
    /// A table's bytes under another table's name are refused, naming the
    /// file; under its own they load.
    #[test]
    fn a_misnamed_table_is_refused() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tables/aa-fpo.bin");
        let bytes = std::fs::read(&path).unwrap();
        let e = super::decode_as(&bytes, "aa-step", std::path::Path::new("tables/aa-step.bin")).unwrap_err();
        assert!(e.contains("tables/aa-step.bin") && e.contains("aa-fpo"), "{e}");
        assert!(super::decode_as(&bytes, "aa-fpo", &path).is_ok());
    }

    /// A parameter whose generated constant would collide with an array's
    /// (or that is no identifier) is refused by the checks build.rs runs,
    /// not left to the compiler.
    #[test]
    fn colliding_or_odd_names_are_refused() {
        let mut t = super::shipped_table("ldbn-balanced64").unwrap();
        assert!(super::checks::check(&t).is_ok());
        t.header.params.push(super::format::Param { name: "entries".into(), value: 1 });
        let e = super::checks::check(&t).unwrap_err();
        assert!(e.contains("ENTRIES"), "{e}");
        t.header.params.pop();
        t.header.params.push(super::format::Param { name: "min-distance".into(), value: 1 });
        assert!(super::checks::check(&t).unwrap_err().contains("not an identifier"));
    }
}
