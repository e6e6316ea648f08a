//! Bakes `tables/*.bin` into `OUT_DIR/tables.rs` as `static` arrays.
//!
//! The format, the checks and the code generator live in `build/` and ship
//! with the package; table-gen includes the same files, so writer and reader
//! share one definition. Only tables whose Cargo feature
//! (`<sampler>-<profile>`) is enabled are emitted: a firmware build carries
//! exactly the profiles it names.

// table-gen uses all of them; the build script only reads.
#[path = "build/checks.rs"]
#[allow(dead_code)]
mod checks;
#[path = "build/codegen.rs"]
#[allow(dead_code)]
mod codegen;
#[path = "build/format.rs"]
#[allow(dead_code)]
mod format;
#[path = "build/spacing.rs"]
#[allow(dead_code)]
mod spacing;

use std::path::{Path, PathBuf};

fn fail(path: &Path, what: &dyn std::fmt::Display) -> ! {
    eprintln!("error: table file {}: {what}", path.display());
    eprintln!("       regenerate it with table-gen (see README.md, \"Tables and features\").");
    std::process::exit(1);
}

fn main() {
    let root = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let dir = root.join("tables");
    println!("cargo:rerun-if-changed=tables");
    println!("cargo:rerun-if-changed=build");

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
        checks::check(&table).unwrap_or_else(|e| fail(path, &e));
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
        if stem != table.id() {
            fail(path, &format!("holds table {:?}; the file must be named {}.bin", table.id(), table.id()));
        }
        // Every file is validated; only enabled ones are compiled in.
        if std::env::var_os(codegen::feature_env(&table)).is_some() {
            let shown = format!("tables/{stem}.bin");
            tables.push((shown, table));
        }
    }

    // A table feature without its file would fail later with an obscure
    // "unresolved module"; say what is missing instead.
    for (key, _) in std::env::vars() {
        let Some(feature) = key.strip_prefix("CARGO_FEATURE_") else { continue };
        let is_table = ["LDBN_", "ART_", "AA_"].iter().any(|p| feature.starts_with(p));
        let found = tables.iter().any(|(_, t)| codegen::feature_env(t) == key);
        if is_table && !found {
            let name = feature.to_lowercase().replace('_', "-");
            fail(&dir.join(format!("{name}.bin")), &"feature enabled but the table file is missing");
        }
    }

    // Post-optimised locations belong to one tile set: refuse a pair of
    // files that were not made together.
    let checksum_of = |id: &str| tables.iter().find(|(_, t)| t.id() == id).map(|(_, t)| t.header.checksum);
    if let (Some(post), Some(base)) = (
        tables.iter().find(|(_, t)| t.id() == "art-postopt").map(|(_, t)| t.param("base_checksum")),
        checksum_of("art-lloydfpo"),
    ) {
        if post != Some(base as i64) {
            fail(&dir.join("art-postopt.bin"), &"made from another art-lloydfpo.bin; regenerate it");
        }
    }

    let sources: Vec<codegen::Source<'_>> =
        tables.iter().map(|(path, table)| codegen::Source { path, table }).collect();
    let code = codegen::generate(&sources, |t| {
        let name = &t.header.profile;
        let args = match t.header.sampler {
            // `balanced64` is profile `balanced` with t = 64.
            format::SamplerKind::Ldbn => {
                let base = name.trim_end_matches(|c: char| c.is_ascii_digit());
                let t_arg =
                    if base.len() < name.len() { format!(" --t {}", &name[base.len()..]) } else { String::new() };
                format!("ldbn --profile {base}{t_arg} --m {}", t.param("m").unwrap_or(16))
            }
            // `aa-fpo16` is profile `fpo` with 16 IDs requested.
            format::SamplerKind::Aa => {
                let base = name.trim_end_matches(|c: char| c.is_ascii_digit());
                let ids = &name[base.len()..];
                format!("aa --profile {base}{}", if ids.is_empty() { String::new() } else { format!(" --ids {ids}") })
            }
            format::SamplerKind::Art if name == "postopt" => "art-postopt".to_string(),
            format::SamplerKind::Art if name == "multiclass" => "art-multiclass".to_string(),
            format::SamplerKind::Art => "art".to_string(),
        };
        format!("cargo run --release -p table-gen -- {args}")
    });
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR")).join("tables.rs");
    std::fs::write(&out, code).unwrap_or_else(|e| fail(&out, &e));
}
