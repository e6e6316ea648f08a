//! The table profiles table-gen knows: the root Cargo.toml's profile lines
//! joined with `tables/*.bin` by the registry build.rs uses
//! (`build/registry.rs`), read at run time. A profile added there is a
//! sampler name of `points`, `scatter`, `wgsl`, the frontier and the trade
//! tables without a line here; a table file that is missing is left out
//! (so it can be regenerated).

use crate::table::registry::{self, Entry, Layout};
use bluegrid::ldbn::{Entries, Ldbn};
use std::path::PathBuf;
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn load() -> Result<Vec<Entry>, String> {
    let manifest = root().join("Cargo.toml");
    let text = std::fs::read_to_string(&manifest).map_err(|e| format!("{}: {e}", manifest.display()))?;
    let features = registry::profile_features(&text)?;
    let mut tables = Vec::new();
    for f in &features {
        let path = root().join("tables").join(format!("{}.bin", f.name));
        let Ok(bytes) = std::fs::read(&path) else { continue };
        let table = crate::table::format::decode(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        tables.push((format!("tables/{}.bin", f.name), table));
    }
    let (entries, _missing) = registry::join(&features, tables).map_err(|(file, e)| format!("{file}: {e}"))?;
    Ok(entries)
}

/// Every profile whose table file is present, in Cargo.toml's order.
pub fn entries() -> &'static [Entry] {
    static ENTRIES: OnceLock<Vec<Entry>> = OnceLock::new();
    ENTRIES.get_or_init(|| {
        load().unwrap_or_else(|e| {
            eprintln!("warning: the profile registry: {e}");
            Vec::new()
        })
    })
}

/// The profile called `name` (`<sampler>-<profile>`).
pub fn entry(name: &str) -> Option<&'static Entry> {
    entries().iter().find(|e| e.feature.name == name)
}

/// The names of the profiles of one layout, in Cargo.toml's order.
pub fn names(layout: Layout) -> Vec<&'static str> {
    entries().iter().filter(|e| e.layout == layout).map(|e| e.feature.name.as_str()).collect()
}

/// The LDBN sampler of profile `name`, made from its file as the `const`
/// is at build time: nibbles reversed, its exact spacing declared.
pub fn ldbn(name: &str) -> Option<Ldbn<'static>> {
    static LOADED: OnceLock<Vec<(&'static str, Ldbn<'static>)>> = OnceLock::new();
    let loaded = LOADED.get_or_init(|| {
        let mut v = Vec::new();
        for e in entries().iter().filter(|e| e.layout == Layout::Ldbn) {
            let t = &e.table;
            let (Some(a), Some(size), Some(m)) = (t.array("entries"), t.param("t"), t.param("m")) else { continue };
            let reversed: Vec<u8> = a.data.iter().map(|&b| bluegrid::ldbn::reverse_nibble_pair(b)).collect();
            let table: &'static [u8] = Box::leak(reversed.into_boxed_slice());
            let l = match Ldbn::new(Entries::Reversed(table), size as u32, m as u32) {
                Ok(l) => l,
                Err(err) => {
                    eprintln!("warning: tables/{}.bin: {err}; the profile is left out", e.feature.name);
                    continue;
                }
            };
            let l = match crate::table::spacing::min_distance(t) {
                Some(d) => l.with_min_distance(d),
                None => l,
            };
            v.push((e.feature.name.as_str(), l));
        }
        v
    });
    loaded.iter().find(|(n, _)| *n == name).map(|(_, l)| *l)
}

/// The default LDBN profile, which the name `ldbn` means: the first LDBN
/// line of Cargo.toml (`ldbn-balanced`).
pub fn default_ldbn() -> Option<&'static str> {
    names(Layout::Ldbn).first().copied()
}

/// The screen tile of profile `name` (`pixel-screen`), made from its file
/// as the `const` is at build time.
pub fn screen_tile(name: &str) -> Option<bluegrid::pixel::ScreenTile<'static>> {
    let e = entry(name).filter(|e| e.layout == Layout::PixelScreen)?;
    let t = &e.table;
    let order: Vec<u16> = t.array("order")?.values_u64().iter().map(|&v| v as u16).collect();
    let order: &'static [u16] = Box::leak(order.into_boxed_slice());
    let first: Vec<u8> = t.array("first")?.values_u64().iter().map(|&v| v as u8).collect();
    let first: &'static [u8] = Box::leak(first.into_boxed_slice());
    let one: Vec<u8> = t.array("one")?.values_u64().iter().map(|&v| v as u8).collect();
    let one: &'static [u8] = Box::leak(one.into_boxed_slice());
    let key = |k: &str| t.param(k).map(|v| v as u32);
    let (bits, one_bits) = (key("first_bits")?, key("one_bits")?);
    let tile = bluegrid::pixel::ScreenTile::new(t.param("levels")? as u32, order, [key("key_x")?, key("key_y")?])
        .and_then(|tile| tile.with_first(bits, first))
        .and_then(|tile| tile.with_one(one_bits, one));
    match tile {
        Ok(tile) => Some(tile),
        Err(err) => {
            eprintln!("warning: tables/{name}.bin: {err}; the profile is left out");
            None
        }
    }
}
