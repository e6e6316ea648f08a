//! Bakes `tables/*.bin` into `OUT_DIR/tables.rs` as `static` arrays.
//!
//! The format, the checks and the code generator live in `build/` and ship
//! with the package; table-gen includes the same files, so writer and reader
//! share one definition. Only tables whose Cargo feature
//! (`<sampler>-<profile>`) is enabled are emitted: a firmware build carries
//! exactly the profiles it names.

// table-gen uses all of them; the build script only reads. `check` is
// the runtime's own table check, shared so both accept the same tables.
#[path = "src/check.rs"]
#[allow(dead_code)]
mod check;
#[path = "build/checks.rs"]
#[allow(dead_code)]
mod checks;
#[path = "build/codegen.rs"]
#[allow(dead_code)]
mod codegen;
#[path = "build/format.rs"]
#[allow(dead_code)]
mod format;
#[path = "build/registry.rs"]
#[allow(dead_code)]
mod registry;
#[path = "build/spacing.rs"]
#[allow(dead_code)]
mod spacing;

use std::path::{Path, PathBuf};

fn fail(path: &Path, what: &dyn std::fmt::Display) -> ! {
    eprintln!("error: table file {}: {what}", path.display());
    eprintln!("       regenerate it with table-gen (see docs/table-format.md).");
    std::process::exit(1);
}

fn main() {
    let root = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let dir = root.join("tables");
    println!("cargo:rerun-if-changed=tables");
    println!("cargo:rerun-if-changed=build");
    println!("cargo:rerun-if-changed=Cargo.toml");

    // The profile lines as written: a packaged crate's Cargo.toml is
    // normalised (comments dropped, features sorted), its original kept.
    let manifest = ["Cargo.toml.orig", "Cargo.toml"]
        .iter()
        .map(|f| root.join(f))
        .find(|p| p.exists())
        .unwrap_or_else(|| root.join("Cargo.toml"));
    let text = std::fs::read_to_string(&manifest).unwrap_or_else(|e| fail(&manifest, &e));
    let features = registry::profile_features(&text).unwrap_or_else(|e| fail(&manifest, &e));

    let mut files: Vec<PathBuf> = match std::fs::read_dir(&dir) {
        Ok(entries) => entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "bin"))
            .collect(),
        Err(_) => Vec::new(),
    };
    files.sort();

    let mut tables = Vec::new();
    for path in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let bytes = std::fs::read(path).unwrap_or_else(|e| fail(path, &e));
        let table = format::decode(&bytes).unwrap_or_else(|e| fail(path, &e));
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        if stem != table.id() {
            fail(path, &format!("holds table {:?}; the file must be named {}.bin", table.id(), table.id()));
        }
        tables.push((format!("tables/{stem}.bin"), table));
    }
    // Every file is validated and needs its feature line, and every
    // feature its file; only enabled ones are compiled in.
    let (entries, missing) = registry::join(&features, tables).unwrap_or_else(|(file, e)| fail(&root.join(file), &e));
    let enabled = |name: &str| std::env::var_os(codegen::feature_env_of(name)).is_some();
    if let Some(f) = missing.iter().find(|f| enabled(&f.name)) {
        fail(&dir.join(format!("{}.bin", f.name)), &"feature enabled but the table file is missing");
    }
    let compiled = |e: &registry::Entry| enabled(&e.table.id());

    // Post-optimised locations belong to one tile set, compiled in with
    // them: refuse a file made from another.
    let mut bases = std::collections::HashMap::new();
    for e in entries.iter().filter(|e| e.layout == registry::Layout::ArtPostOpt) {
        let file = root.join(format!("tables/{}.bin", e.table.id()));
        let Some(base) = registry::postopt_base(&entries, &e.table) else {
            fail(&file, &"made from an ART tile set no table file holds; regenerate it");
        };
        // The constructor checks the locations against the tile set's IDs.
        let ids = |t: &format::Table| t.param("ids");
        if ids(&base.table) != ids(&e.table) {
            fail(&file, &format!("has {:?} IDs but its tile set {:?}", ids(&e.table), ids(&base.table)));
        }
        if compiled(e) && !compiled(base) {
            fail(&file, &format!("needs feature `{}` (its tile set) in the same build", base.table.id()));
        }
        bases.insert(e.table.id(), registry::const_name(&base.table));
    }

    let chosen: Vec<&registry::Entry> = entries.iter().filter(|e| compiled(e)).collect();
    let shown: Vec<String> = chosen.iter().map(|e| format!("tables/{}.bin", e.table.id())).collect();
    let sources: Vec<codegen::Source<'_>> =
        chosen.iter().zip(&shown).map(|(e, path)| codegen::Source { path, table: &e.table }).collect();
    let mut code = codegen::generate(&sources, registry::regenerate);
    code.push('\n');
    code.push_str(&codegen::generate_profiles(&features, &entries, compiled));
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let write = |name: &str, text: &str| {
        let out = out_dir.join(name);
        std::fs::write(&out, text).unwrap_or_else(|e| fail(&out, &e));
    };
    write("tables.rs", &code);
    for module in registry::Layout::modules() {
        write(
            &format!("profiles_{module}.rs"),
            &codegen::generate_consts(module, &chosen, |e| bases.get(&e.table.id()).cloned()),
        );
    }
}
