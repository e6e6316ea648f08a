//! The table file format and the code generator, on fixtures written by the
//! real encoder: every way a file can be broken must be refused by name.

use table_gen::table::codegen::{feature_env, generate, Source};
use table_gen::table::format::{
    decode, encode, fnv1a64, Array, FormatError, Param, SamplerKind, FORMAT_VERSION, MAGIC,
};

fn fixture() -> Vec<u8> {
    let perm: Vec<u8> = (0..64u8).map(|i| (i * 5) % 16).collect();
    encode(
        SamplerKind::Ldbn,
        "fixture",
        vec![Param { name: "t".into(), value: 8 }, Param { name: "m".into(), value: 16 }],
        vec![
            Array::from_u8("perm_x", vec![8, 8], &perm),
            Array::from_u32("offsets", vec![3], &[0, 0x8000_0000, u32::MAX]),
            Array::from_i32("signed", vec![2], &[-5, 7]),
        ],
    )
    .unwrap()
}

#[test]
fn round_trip() {
    let t = decode(&fixture()).unwrap();
    assert_eq!(t.header.version, FORMAT_VERSION);
    assert_eq!(t.id(), "ldbn-fixture");
    assert_eq!(t.param("m"), Some(16));
    assert_eq!(t.array("offsets").unwrap().values_u64(), vec![0, 0x8000_0000, u32::MAX as u64]);
    assert_eq!(t.array("signed").unwrap().values_u64(), vec![(-5i64) as u64, 7]);
    // Deterministic bytes: the same table encodes identically.
    assert_eq!(fixture(), fixture());
}

#[test]
fn bad_magic() {
    let mut f = fixture();
    f[0] = b'X';
    assert_eq!(decode(&f).unwrap_err(), FormatError::BadMagic);
    assert_eq!(decode(b"").unwrap_err(), FormatError::BadMagic);
}

#[test]
fn truncated_anywhere() {
    let f = fixture();
    for cut in MAGIC.len()..f.len() {
        let e = decode(&f[..cut]).unwrap_err();
        assert!(matches!(e, FormatError::BadHeader(_) | FormatError::WrongSize { .. }), "cut at {cut}: {e:?}");
    }
}

#[test]
fn padded_is_wrong_size() {
    let mut f = fixture();
    f.push(0);
    assert!(matches!(decode(&f).unwrap_err(), FormatError::WrongSize { .. }));
}

#[test]
fn corrupt_payload_fails_checksum() {
    let mut f = fixture();
    let last = f.len() - 1;
    f[last] ^= 0x01;
    let e = decode(&f).unwrap_err();
    assert!(matches!(e, FormatError::BadChecksum { .. }), "{e:?}");
    assert!(e.to_string().contains("checksum mismatch"));
}

#[test]
fn wrong_version() {
    // Version is the first header field: a varint right after the magic.
    let mut f = fixture();
    assert_eq!(f[MAGIC.len()], FORMAT_VERSION as u8);
    f[MAGIC.len()] = (FORMAT_VERSION + 1) as u8;
    assert_eq!(
        decode(&f).unwrap_err(),
        FormatError::WrongVersion { found: FORMAT_VERSION + 1, expected: FORMAT_VERSION }
    );
}

#[test]
fn shape_must_match_data() {
    let e = encode(SamplerKind::Art, "x", vec![], vec![Array::from_u16("a", vec![2, 3], &[1, 2, 3])]).unwrap_err();
    assert!(e.to_string().contains("need 12 bytes, data has 6"), "{e}");
    let e = encode(SamplerKind::Art, "Bad-Name", vec![], vec![]).unwrap_err();
    assert!(matches!(e, FormatError::Invalid(_)));
    let dup = vec![Array::from_u8("a", vec![1], &[1]), Array::from_u8("a", vec![1], &[2])];
    assert!(encode(SamplerKind::Aa, "x", vec![], dup).unwrap_err().to_string().contains("twice"));
}

#[test]
fn checksum_is_fnv1a() {
    // Published FNV-1a 64 test vectors.
    assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
}

#[test]
fn generated_code_is_reviewable() {
    let t = decode(&fixture()).unwrap();
    let code = generate(&[Source { path: "tables/ldbn-fixture.bin", table: &t }], |_| "REGEN".into());
    assert!(code.starts_with("// @generated"));
    assert!(code.contains("/// Regenerate with `REGEN`."));
    assert!(code.contains("pub mod ldbn_fixture {"));
    assert!(code.contains("pub const M: i64 = 16;"));
    assert!(code.contains("pub static PERM_X: [u8; 64] = ["));
    assert!(code.contains("pub static OFFSETS: [u32; 3] = [\n        0x00000000, 0x80000000, 0xffffffff,\n    ];"));
    assert!(code.contains("pub static SIGNED: [i32; 2] = [\n        -5, 7,\n    ];"));
    // 16 values a line.
    let line = code.lines().find(|l| l.trim_start().starts_with("0x00, 0x05")).unwrap();
    assert_eq!(line.matches("0x").count(), 16);
    assert!(code.contains("pub const COMPILED_TABLES: &[&str] = &[\"ldbn-fixture\"];"));
    assert_eq!(feature_env(&t), "CARGO_FEATURE_LDBN_FIXTURE");
    let empty = generate(&[], |_| String::new());
    assert!(empty.contains("pub const COMPILED_TABLES: &[&str] = &[];"));
}

/// An LDBN table file with the given parameters and nibble entries.
fn ldbn_file(t: i64, m: i64, entries: &[u8]) -> table_gen::table::format::Table {
    let params = vec![Param { name: "t".into(), value: t }, Param { name: "m".into(), value: m }];
    let bytes =
        encode(SamplerKind::Ldbn, "x", params, vec![Array::from_u8("entries", vec![entries.len() as u32], entries)])
            .unwrap();
    decode(&bytes).unwrap()
}

#[test]
fn ldbn_checks_refuse_what_the_runtime_cannot_use() {
    use table_gen::table::checks::check;
    // A valid 4×4, m = 2 table: L = X mod 2 along rows, Y mod 2 along columns.
    let good: Vec<u8> = (0..16u8).map(|i| (i % 4 % 2) | ((i / 4 % 2) << 4)).collect();
    assert_eq!(check(&ldbn_file(4, 2, &good)), Ok(()));
    assert!(check(&ldbn_file(6, 2, &[0; 36])).unwrap_err().contains("power of two"));
    assert!(check(&ldbn_file(4, 3, &good)).unwrap_err().contains("power of two"));
    assert!(check(&ldbn_file(4, 8, &good)).unwrap_err().contains("must not exceed"));
    assert!(check(&ldbn_file(4, 2, &good[..15])).unwrap_err().contains("16 bytes"));
    let mut bad = good.clone();
    bad[1] = bad[0]; // row 0: L_X = 0, 0 in the first chunk
    assert!(check(&ldbn_file(4, 2, &bad)).unwrap_err().contains("row 0"));
    let mut bad = good;
    bad[4] = bad[0]; // column 0: L_Y = 0, 0 in the first chunk
    assert!(check(&ldbn_file(4, 2, &bad)).unwrap_err().contains("column 0"));
}

/// Every byte of every shipped table is covered: changing any one of them
/// (the header's parameters included, e.g. byte 19 of `aa-fpo.bin`, its ID
/// count) is refused by the decoder or by the sampler's checks, so a
/// tampered file can never bake.
#[test]
fn every_byte_of_a_shipped_table_is_covered() {
    for id in ["aa-fpo16", "ldbn-pushpull", "aa-fpo"] {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tables").join(format!("{id}.bin"));
        let bytes = std::fs::read(&path).unwrap();
        assert!(decode(&bytes).is_ok());
        for at in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[at] ^= 0x01;
            let refused = match decode(&bad) {
                Err(_) => true,
                Ok(t) => table_gen::table::checks::check(&t).is_err(),
            };
            assert!(refused, "{id}: flipping byte {at} still bakes");
        }
    }
}
