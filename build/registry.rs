//! The registry of table profiles, defined once.
//!
//! A profile is its file `tables/<sampler>-<profile>.bin` plus one feature
//! line in the root `Cargo.toml`, under a `#` comment that becomes the doc
//! line of its `const` sampler. Everything else (the `const`s, the runtime's
//! `PROFILES` list, the C ABI's numbers, table-gen's sampler names, CI's
//! loops) derives from these two. The order of the feature lines is the
//! order of `PROFILES`, so it is the C ABI's profile numbering: append new
//! profiles, never reorder.
//!
//! A module of the runtime crate's `build.rs`, included by table-gen too.
//! The layout is read from a table's structure (its sampler kind and the
//! arrays and parameters its header declares), never from its name.

use super::format::{SamplerKind, Table};

/// How a table's arrays are laid out, and so which runtime type it feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// LDBN: t² bytes of per-chunk permutations, one nibble per axis.
    Ldbn,
    /// AA Patterns: thresholds, bucket IDs and displacement maps.
    Aa,
    /// ART: ID tables, tile points, child orders and visit orders.
    Art,
    /// Post-optimised ART: locations per count over the ART tile set whose
    /// checksum it names (`base_checksum`).
    ArtPostOpt,
    /// Multi-class ART: column IDs and per-class locations.
    ArtMultiClass,
    /// A screen tile: the optimised pixel order of a tile (`order`, 4^L
    /// `u16`) and its scramble keys.
    PixelScreen,
}

impl Layout {
    /// Every layout, in the order the runtime's `Sampler` enum lists them.
    pub const ALL: [Layout; 6] =
        [Layout::Ldbn, Layout::Aa, Layout::Art, Layout::ArtPostOpt, Layout::ArtMultiClass, Layout::PixelScreen];

    /// The runtime modules that hold profile `const`s, each once, in
    /// [`Layout::ALL`]'s order.
    pub fn modules() -> Vec<&'static str> {
        let mut m: Vec<&'static str> = Vec::new();
        for l in Layout::ALL {
            if !m.contains(&l.module()) {
                m.push(l.module());
            }
        }
        m
    }

    /// The layout `table` declares, or why none fits.
    pub fn of(table: &Table) -> Result<Layout, String> {
        let has = |a: &str| table.array(a).is_some();
        let param = |p: &str| table.param(p).is_some();
        let layout = match table.header.sampler {
            SamplerKind::Ldbn if has("entries") => Layout::Ldbn,
            SamplerKind::Aa if has("displacements") && has("thresholds") => Layout::Aa,
            SamplerKind::Art if has("locations") && param("base_checksum") => Layout::ArtPostOpt,
            SamplerKind::Art if has("locations") && has("column_ids") && param("classes") => Layout::ArtMultiClass,
            SamplerKind::Art if has("points") && has("kids") => Layout::Art,
            SamplerKind::Pixel if has("order") => Layout::PixelScreen,
            kind => {
                let arrays: Vec<&str> = table.arrays.iter().map(|a| a.name.as_str()).collect();
                return Err(format!(
                    "unknown layout: a {} table with arrays {arrays:?} matches no runtime type",
                    kind.name()
                ));
            }
        };
        Ok(layout)
    }

    /// The runtime module whose `const`s this layout's profiles are.
    pub fn module(self) -> &'static str {
        match self {
            Layout::Ldbn => "ldbn",
            Layout::Aa => "aa",
            Layout::Art | Layout::ArtPostOpt | Layout::ArtMultiClass => "art",
            Layout::PixelScreen => "pixel",
        }
    }

    /// The runtime type of a `const` of this layout (in [`Layout::module`]),
    /// which is also its variant of the runtime's `profile::Sampler`.
    pub fn rust_type(self) -> &'static str {
        match self {
            Layout::Ldbn => "Ldbn",
            Layout::Aa => "Aa",
            Layout::Art => "Art",
            Layout::ArtPostOpt => "PostOpt",
            Layout::ArtMultiClass => "MultiClass",
            Layout::PixelScreen => "ScreenTile",
        }
    }

    /// What the runtime relies on, checked (`build/checks.rs`).
    pub fn check(self, table: &Table) -> Result<(), String> {
        use super::checks;
        checks::check_names(table)?;
        match self {
            Layout::Ldbn => checks::check_ldbn(table),
            Layout::Aa => checks::check_aa(table),
            Layout::Art => checks::check_art(table),
            Layout::ArtPostOpt => checks::check_art_postopt(table),
            Layout::ArtMultiClass => checks::check_art_multiclass(table),
            Layout::PixelScreen => checks::check_pixel_screen(table),
        }
    }
}

/// A profile name split into its base profile and its size suffix:
/// `balanced64` is profile `balanced` at size 64 (LDBN's t, AA's IDs).
/// The one place this naming rule lives.
pub fn split_size(profile: &str) -> (&str, Option<u32>) {
    let base = profile.trim_end_matches(|c: char| c.is_ascii_digit());
    (base, profile[base.len()..].parse().ok())
}

/// The profile name for a base profile at a size: [`split_size`] inverted,
/// with no suffix at the size the base profile ships at.
pub fn sized(base: &str, size: u32, shipped: u32) -> String {
    if size == shipped {
        base.to_string()
    } else {
        format!("{base}{size}")
    }
}

/// The table-gen command that regenerates `table`'s file (a checked table,
/// so its layout is known; any other gets the bare command).
pub fn regenerate(table: &Table) -> String {
    let (base, size) = split_size(&table.header.profile);
    let Ok(layout) = Layout::of(table) else { return "cargo run --release -p table-gen -- --help".into() };
    let args = match layout {
        Layout::Ldbn => {
            let t = size.map(|t| format!(" --t {t}")).unwrap_or_default();
            format!("ldbn --profile {base}{t} --m {}", table.param("m").unwrap_or(16))
        }
        Layout::Aa => format!("aa --profile {base}{}", size.map(|s| format!(" --ids {s}")).unwrap_or_default()),
        Layout::Art => "art".to_string(),
        Layout::ArtPostOpt => "art-postopt".to_string(),
        Layout::ArtMultiClass => "art-multiclass".to_string(),
        Layout::PixelScreen => "screen-tile".to_string(),
    };
    format!("cargo run --release -p table-gen -- {args}")
}

/// One profile's line in `Cargo.toml`'s `[features]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Feature {
    /// `<sampler>-<profile>`: the feature, the table's id and file stem.
    pub name: String,
    /// The `#` comment lines directly above it, joined: the doc line.
    pub doc: String,
    /// Whether the `default` feature list names it.
    pub default: bool,
}

/// Whether a feature name is a table profile's: `<family>-<name>` with a
/// sampler family's prefix.
pub fn is_profile_feature(name: &str) -> bool {
    use super::format::SamplerKind;
    SamplerKind::ALL.iter().any(|k| name.strip_prefix(k.name()).is_some_and(|rest| rest.starts_with('-')))
}

/// The profile features of a manifest, in the order written. Each needs a
/// `#` comment above it; a duplicate or an undocumented line is an error.
pub fn profile_features(manifest: &str) -> Result<Vec<Feature>, String> {
    let mut out: Vec<Feature> = Vec::new();
    let mut defaults: Vec<String> = Vec::new();
    let (mut in_features, mut doc) = (false, Vec::<String>::new());
    for (k, line) in manifest.lines().enumerate() {
        let line = line.trim();
        if line.starts_with('[') {
            in_features = line == "[features]";
            doc.clear();
            continue;
        }
        if !in_features {
            continue;
        }
        if let Some(c) = line.strip_prefix('#') {
            doc.push(c.trim().to_string());
            continue;
        }
        let Some((key, value)) = line.split_once('=') else {
            doc.clear();
            continue;
        };
        let key = key.trim();
        if key == "default" {
            defaults = value.split(['[', ']', ',']).map(|s| s.trim().trim_matches('"').to_string()).collect();
        } else if is_profile_feature(key) {
            if doc.is_empty() {
                return Err(format!(
                    "Cargo.toml line {}: profile feature `{key}` needs a `#` doc line above it",
                    k + 1
                ));
            }
            if out.iter().any(|f| f.name == key) {
                return Err(format!("Cargo.toml line {}: profile feature `{key}` is listed twice", k + 1));
            }
            out.push(Feature { name: key.to_string(), doc: doc.join(" "), default: false });
        }
        doc.clear();
    }
    for f in &mut out {
        f.default = defaults.contains(&f.name);
    }
    Ok(out)
}

/// The `const` a profile is in its runtime module: its profile name in
/// upper case (`ldbn-balanced64` is `ldbn::BALANCED64`).
pub fn const_name(table: &Table) -> String {
    table.header.profile.to_uppercase()
}

/// One entry of the registry: a feature line and its table file agree.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The feature line.
    pub feature: Feature,
    /// The decoded, checked table.
    pub table: Table,
    /// Its layout.
    pub layout: Layout,
}

/// Joins the feature lines with the decoded tables (`(file, table)`):
/// every table needs a feature line. Returns the entries in the features'
/// order and the features that have no file (an error only where enabled:
/// table-gen must build to regenerate a missing table). Errors name the file.
pub fn join(
    features: &[Feature],
    tables: Vec<(String, Table)>,
) -> Result<(Vec<Entry>, Vec<Feature>), (String, String)> {
    let mut found: Vec<Option<Entry>> = vec![None; features.len()];
    for (file, table) in tables {
        let layout = Layout::of(&table).map_err(|e| (file.clone(), e))?;
        layout.check(&table).map_err(|e| (file.clone(), e))?;
        let id = table.id();
        let Some(k) = features.iter().position(|f| f.name == id) else {
            return Err((file, format!("no feature `{id}` in Cargo.toml: add `{id} = []` under a `#` doc line")));
        };
        if found[k].is_some() {
            return Err((file, format!("a second file claims profile `{id}`")));
        }
        found[k] = Some(Entry { feature: features[k].clone(), table, layout });
    }
    let missing = features.iter().zip(&found).filter(|(_, e)| e.is_none()).map(|(f, _)| f.clone()).collect();
    Ok((found.into_iter().flatten().collect(), missing))
}

/// The ART tile set a post-optimised table was made over: the `Art` entry
/// whose checksum its `base_checksum` names.
pub fn postopt_base<'a>(entries: &'a [Entry], post: &Table) -> Option<&'a Entry> {
    let want = post.param("base_checksum")?;
    entries.iter().find(|e| e.layout == Layout::Art && e.table.header.checksum as i64 == want)
}
