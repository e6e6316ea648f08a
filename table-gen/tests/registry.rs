//! The profile registry: Cargo.toml's profile features, `tables/*.bin`,
//! the runtime's `PROFILES` and the C ABI agree; what build.rs refuses
//! (an unknown layout, a file without a feature line, an undocumented or
//! doubled line) it refuses naming the file.

use std::path::Path;
use table_gen::table::format::{decode, encode, Array, Param, SamplerKind};
use table_gen::table::registry::{join, profile_features, split_size, Layout};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn shipped() -> Vec<(String, table_gen::table::format::Table)> {
    let mut v: Vec<_> = std::fs::read_dir(root().join("tables"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "bin"))
        .map(|p| {
            let t = decode(&std::fs::read(&p).unwrap()).unwrap();
            (format!("tables/{}", p.file_name().unwrap().to_string_lossy()), t)
        })
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

#[test]
fn cargo_features_tables_and_the_runtime_list_agree() {
    let manifest = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    let features = profile_features(&manifest).unwrap();
    let names: Vec<&str> = features.iter().map(|f| f.name.as_str()).collect();
    let runtime: Vec<&str> = bluegrid::profile::PROFILES.iter().map(|p| p.name).collect();
    assert_eq!(names, runtime, "Cargo.toml's profile lines are PROFILES, in order");
    let (entries, missing) = join(&features, shipped()).unwrap();
    assert!(missing.is_empty(), "features without a table file: {missing:?}");
    assert_eq!(entries.len(), features.len());
    for (f, p) in features.iter().zip(bluegrid::profile::PROFILES) {
        assert_eq!(f.default, p.default, "{}", f.name);
        assert!(!f.doc.is_empty(), "{}", f.name);
    }
    // Every layout is in use, each const named after its profile.
    for layout in Layout::ALL {
        assert!(entries.iter().any(|e| e.layout == layout), "{layout:?}");
    }
    // The C ABI forwards bluegrid's features instead of naming profiles.
    let c = std::fs::read_to_string(root().join("bluegrid-c/Cargo.toml")).unwrap();
    assert!(profile_features(&c).unwrap().is_empty(), "bluegrid-c/Cargo.toml must not list profiles");
}

fn table(kind: SamplerKind, profile: &str, arrays: Vec<Array>) -> table_gen::table::format::Table {
    let params = vec![Param { name: "t".into(), value: 2 }, Param { name: "m".into(), value: 2 }];
    decode(&encode(kind, profile, params, arrays).unwrap()).unwrap()
}

#[test]
fn build_refuses_unknown_layouts_and_unlisted_files_by_name() {
    let features = profile_features("[features]\n# doc\nldbn-x = []\n").unwrap();
    let good = table(SamplerKind::Ldbn, "x", vec![Array::from_u8("entries", vec![4], &[0x00, 0x11, 0x11, 0x00])]);
    assert_eq!(Layout::of(&good), Ok(Layout::Ldbn));
    let (entries, missing) = join(&features, vec![("tables/ldbn-x.bin".into(), good.clone())]).unwrap();
    assert_eq!((entries.len(), missing.len()), (1, 0));
    // Negative controls: an LDBN file without its entries is no layout.
    let odd = table(SamplerKind::Ldbn, "x", vec![Array::from_u8("perm", vec![4], &[0; 4])]);
    let (file, why) = join(&features, vec![("tables/ldbn-x.bin".into(), odd)]).unwrap_err();
    assert_eq!(file, "tables/ldbn-x.bin");
    assert!(why.contains("unknown layout"), "{why}");
    // A file whose profile has no feature line.
    let other = table(SamplerKind::Ldbn, "y", vec![Array::from_u8("entries", vec![4], &[0x00, 0x11, 0x11, 0x00])]);
    let (file, why) = join(&features, vec![("tables/ldbn-y.bin".into(), other)]).unwrap_err();
    assert_eq!(file, "tables/ldbn-y.bin");
    assert!(why.contains("no feature `ldbn-y`"), "{why}");
    // Two files claiming one profile.
    let two = vec![("tables/ldbn-x.bin".into(), good.clone()), ("tables/copy/ldbn-x.bin".into(), good.clone())];
    let (file, why) = join(&features, two).unwrap_err();
    assert_eq!(file, "tables/copy/ldbn-x.bin");
    assert!(why.contains("second file"), "{why}");
    // A feature with no file is reported, not fatal (table-gen must build
    // to regenerate it); build.rs fails only when it is enabled.
    let (_, missing) = join(&features, vec![]).unwrap();
    assert_eq!(missing[0].name, "ldbn-x");
    // Undocumented or doubled lines.
    assert!(profile_features("[features]\nldbn-x = []\n").unwrap_err().contains("doc line"));
    assert!(profile_features("[features]\n# a\nldbn-x = []\n# b\nldbn-x = []\n").unwrap_err().contains("twice"));
    // Other sections and non-profile features are not profiles.
    let f = profile_features("[package]\n# no\nart-x = 1\n[features]\n# i\nlibm = []\n# d\naa-z = []\n").unwrap();
    assert_eq!(f.iter().map(|f| f.name.as_str()).collect::<Vec<_>>(), ["aa-z"]);
}

#[test]
fn the_size_suffix_rule() {
    assert_eq!(split_size("balanced64"), ("balanced", Some(64)));
    assert_eq!(split_size("fpo"), ("fpo", None));
    assert_eq!(split_size("lloydfpo"), ("lloydfpo", None));
}

/// table-gen reads LDBN tables at run time, so that a new profile needs no
/// line here: each must be the baked `const`, bit for bit, spacing included.
#[test]
fn ldbn_tables_read_at_run_time_are_the_baked_consts() {
    use bluegrid::ldbn::Window;
    let mut compared = 0;
    for p in bluegrid::profile::PROFILES {
        let Some(bluegrid::profile::Sampler::Ldbn(baked)) = p.sampler else { continue };
        let read = table_gen::samplers::profiles::ldbn(p.name).unwrap();
        assert_eq!(read.min_distance(), baked.min_distance(), "{}", p.name);
        for w in [Window::square([0, 0], 64).unwrap(), Window::new([u32::MAX - 7, 123_456], [50, 33]).unwrap()] {
            let (mut a, mut b) = (vec![[0.0f32; 2]; 4096], vec![[0.0f32; 2]; 4096]);
            assert_eq!(read.fill(&w, &mut a), baked.fill(&w, &mut b));
            assert_eq!(a, b, "{}", p.name);
        }
        compared += 1;
    }
    assert!(compared >= 5, "table-gen compiles in five LDBN profiles");
}

/// The command each generated module names to regenerate its table, for
/// every layout; a table of no known layout gets the bare command.
#[test]
fn regenerate_commands_name_the_builder_and_its_size() {
    use table_gen::table::registry::regenerate;
    let got: std::collections::HashMap<String, String> =
        shipped().into_iter().map(|(_, t)| (t.id(), regenerate(&t))).collect();
    let run = "cargo run --release -p table-gen -- ";
    assert_eq!(got["ldbn-balanced"], format!("{run}ldbn --profile balanced --m 16"));
    assert_eq!(got["ldbn-balanced64"], format!("{run}ldbn --profile balanced --t 64 --m 16"));
    assert_eq!(got["aa-fpo"], format!("{run}aa --profile fpo"));
    assert_eq!(got["aa-fpo16"], format!("{run}aa --profile fpo --ids 16"));
    assert_eq!(got["art-lloydfpo"], format!("{run}art"));
    assert_eq!(got["art-postopt"], format!("{run}art-postopt"));
    assert_eq!(got["art-multiclass"], format!("{run}art-multiclass"));
    let odd = table(SamplerKind::Ldbn, "x", vec![Array::from_u8("perm", vec![4], &[0; 4])]);
    assert_eq!(regenerate(&odd), format!("{run}--help"));
}
