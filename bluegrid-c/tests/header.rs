//! `include/bluegrid.h` is what cbindgen makes of the crate today; a stale
//! header fails here. `BLUEGRID_BLESS=1 cargo test -p bluegrid-c --test
//! header` rewrites it.

use std::path::Path;

#[test]
fn header_is_current() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml parses");
    let bindings = cbindgen::Builder::new().with_crate(dir).with_config(config).generate().expect("cbindgen runs");
    let mut made = Vec::new();
    bindings.write(&mut made);
    let path = dir.join("../include/bluegrid.h");
    if std::env::var_os("BLUEGRID_BLESS").is_some() {
        std::fs::write(&path, &made).expect("include/bluegrid.h is writable");
        return;
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == made,
        "include/bluegrid.h is stale: regenerate it with BLUEGRID_BLESS=1 cargo test -p bluegrid-c --test header"
    );
}
