//! The table pipeline: the on-disk format, the per-sampler checks and the
//! Rust code generator.
//!
//! These files are modules of the runtime crate's build script (`build/` at
//! the workspace root), shipped with the published package; table-gen
//! includes the very same files, so the writer here and the reader in
//! `build.rs` cannot drift apart.

#[path = "../../../build/format.rs"]
pub mod format;

#[path = "../../../src/check.rs"]
pub mod check;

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

    use super::format::{Array, Table};

    fn u64s(t: &Table, name: &str) -> Vec<u64> {
        t.array(name).map(|a| a.values_u64()).unwrap_or_default()
    }

    fn set(t: &mut Table, array: Array) {
        let a = t.arrays.iter_mut().find(|a| a.name == array.name).expect("array present");
        *a = array;
    }

    fn set_param(t: &mut Table, name: &str, value: i64) {
        t.header.params.iter_mut().find(|p| p.name == name).expect("parameter present").value = value;
    }

    /// Whether the runtime's public constructor (and, for LDBN, its
    /// validation) accepts the table's arrays, as a user's table at run
    /// time: the other side of the build's check.
    fn runtime_accepts(t: &Table) -> bool {
        let bytes = |n: &str| u64s(t, n).into_iter().map(|v| v as u8).collect::<Vec<u8>>();
        let p = |n: &str| t.param(n).unwrap_or(-1);
        match t.header.sampler.name() {
            "ldbn" => {
                let e = t.array("entries").map(|a| a.data.clone()).unwrap_or_default();
                bluegrid::ldbn::Ldbn::new(bluegrid::ldbn::Entries::Nibbles(&e), p("t") as u32, p("m") as u32)
                    .is_ok_and(|l| l.validate().is_ok())
            }
            "aa" => {
                let (base, d): (Vec<u16>, Vec<i16>) = (
                    u64s(t, "bucket_base").into_iter().map(|v| v as u16).collect(),
                    u64s(t, "displacements").into_iter().map(|v| v as i16).collect(),
                );
                let (th, thr) = (u64s(t, "thresholds"), u64s(t, "bucket_thr"));
                let tables = bluegrid::aa::AaTables {
                    thresholds: &th,
                    bucket_bits: p("bucket_bits") as u32,
                    bucket_base: &base,
                    bucket_thr: &thr,
                    displacements: &d,
                };
                bluegrid::aa::Aa::new(u64s(t, "alpha_half")[0], tables).is_ok()
            }
            _ if t.array("kids").is_some() => {
                let points: Vec<u32> = u64s(t, "points").into_iter().map(|v| v as u32).collect();
                let (col, torus, kids) = (bytes("column_ids"), bytes("torus_ids"), bytes("kids"));
                let (order, visit) = (u64s(t, "order"), u64s(t, "visit"));
                let tables = bluegrid::art::ArtTables {
                    column_ids: &col,
                    torus_ids: &torus,
                    kids: &kids,
                    points: &points,
                    order: &order,
                    visit: &visit,
                };
                bluegrid::art::Art::new(tables).is_ok()
            }
            _ => {
                let loc: Vec<u16> = u64s(t, "locations").into_iter().map(|v| v as u16).collect();
                bluegrid::art::MultiClass::new(&bytes("column_ids"), p("ids") as usize, p("classes") as u32, &loc)
                    .is_ok()
            }
        }
    }

    /// build.rs's check and the runtime's constructor accept exactly the
    /// same tables: the shipped ones and crafted breaks of each, among
    /// them a nearly rational α with consistent buckets (which the build
    /// used to pass and the `const` constructor then refused at compile
    /// time) and an ART set without visit orders (which the build used to
    /// refuse and the constructor takes).
    #[test]
    fn the_build_and_the_constructors_accept_the_same_tables() {
        let mut cases: Vec<(String, Table)> = Vec::new();
        let mut add = |name: &str, t: Table| cases.push((name.to_string(), t));

        let ldbn = super::shipped_table("ldbn-balanced64").unwrap();
        add("ldbn shipped", ldbn.clone());
        let mut t = ldbn.clone();
        t.arrays[0].data.swap(0, 1);
        add("ldbn two entries swapped", t);
        let mut t = ldbn.clone();
        set_param(&mut t, "m", 32);
        add("ldbn m = 32", t);
        let mut t = ldbn.clone();
        set_param(&mut t, "t", 48);
        add("ldbn t = 48", t);

        let aa = super::shipped_table("aa-fpo").unwrap();
        add("aa shipped", aa.clone());
        // α rounded up to a multiple of 1/1000, its buckets rebuilt: every
        // table is consistent, but α is a fraction of denominator ≤ 1000.
        let a = u64s(&aa, "alpha_half")[0];
        let unit = (1u128 << 63) / 1000;
        let near = (((a as u128).div_ceil(unit)) * unit) as u64;
        let th = u64s(&aa, "thresholds");
        let (b, base, thr) = super::checks::aa_buckets(&th, near - (1 << 63)).unwrap();
        let mut t = aa.clone();
        set(&mut t, Array::from_u64("alpha_half", vec![1], &[near]));
        set_param(&mut t, "bucket_bits", b as i64);
        let dims = |n: usize| vec![n as u32];
        set(&mut t, Array::from_u16("bucket_base", dims(base.len()), &base));
        set(&mut t, Array::from_u64("bucket_thr", dims(thr.len()), &thr));
        add("aa nearly rational alpha", t);
        let mut t = aa.clone();
        let mut th2 = th.clone();
        th2.swap(0, 1);
        set(&mut t, Array::from_u64("thresholds", dims(th2.len()), &th2));
        add("aa thresholds out of order", t);

        let art = super::shipped_table("art-lloydfpo").unwrap();
        add("art shipped", art.clone());
        let mut t = art.clone();
        set(&mut t, Array::from_u64("visit", vec![0], &[]));
        add("art without visit orders", t);
        let mut t = art.clone();
        let mut kids = u64s(&art, "kids").into_iter().map(|v| v as u8).collect::<Vec<u8>>();
        kids[3] = art.param("ids").unwrap() as u8;
        set(&mut t, Array::from_u8("kids", dims(kids.len()), &kids));
        add("art kid ID out of range", t);
        let mut t = art.clone();
        let mut order = u64s(&art, "order");
        order[0] = (order[0] & !0xff) | ((order[0] & 15) << 4) | ((order[0] >> 4) & 15);
        set(&mut t, Array::from_u64("order", dims(order.len()), &order));
        add("art rank 0 not the point's child", t);

        let mc = super::shipped_table("art-multiclass").unwrap();
        add("multiclass shipped", mc.clone());
        let mut t = mc.clone();
        set_param(&mut t, "classes", 9);
        add("multiclass 9 classes", t);

        for (name, t) in &cases {
            let build = super::checks::check(t);
            assert_eq!(build.is_ok(), runtime_accepts(t), "{name}: build says {build:?}");
        }
        // Each break is refused (the shipped tables and the one without
        // visit orders are not).
        let refused: Vec<&str> =
            cases.iter().filter(|(_, t)| super::checks::check(t).is_err()).map(|(n, _)| n.as_str()).collect();
        assert_eq!(refused.len(), cases.len() - 5, "{refused:?}");
        assert!(super::checks::check(&cases.iter().find(|(n, _)| n == "aa nearly rational alpha").unwrap().1)
            .unwrap_err()
            .contains("fraction"));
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
