//! The on-disk table format, defined once.
//!
//! The runtime crate's `build.rs` reads it (this file is its module
//! `build/format.rs`, shipped in the package) and table-gen writes it by
//! including the same file, so writer and reader cannot drift apart. It
//! therefore depends on nothing but `std` and `bincode` 2.
//!
//! A file is `MAGIC` (8 raw bytes) followed by a bincode-encoded [`Header`]
//! and then `payload_len` bytes of payload: a bincode-encoded `Vec<Array>`.
//! The header carries the format version, the sampler, the profile name, the
//! sampler's parameters and an FNV-1a 64 checksum that covers every header
//! field (encoded with the checksum set to 0) followed by the payload bytes,
//! so no byte of a file can change unnoticed.

use bincode::{Decode, Encode};
use std::fmt;

/// First eight bytes of every table file.
pub const MAGIC: [u8; 8] = *b"BLUEGRID";
/// Bumped whenever the layout of [`Header`] or [`Array`] changes, or what
/// the checksum covers (version 2: the header too, not only the payload).
pub const FORMAT_VERSION: u32 = 2;
/// Upper bound on any decoded allocation, so a corrupt length cannot
/// make build.rs allocate gigabytes.
const DECODE_LIMIT: usize = 1 << 30;

/// Which runtime sampler a table feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Encode, Decode)]
pub enum SamplerKind {
    /// Low-discrepancy blue noise (thesis ch. 4).
    Ldbn,
    /// Adaptive regular tiles (thesis ch. 5).
    Art,
    /// AA Patterns (thesis ch. 3).
    Aa,
    /// A pixel sampler's screen tile (issue 27; appended, so the other
    /// kinds keep their encoding).
    Pixel,
}

impl SamplerKind {
    /// Lower-case name used in file names, features and generated modules.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Ldbn => "ldbn",
            SamplerKind::Art => "art",
            SamplerKind::Aa => "aa",
            SamplerKind::Pixel => "pixel",
        }
    }

    /// Every kind.
    pub const ALL: [SamplerKind; 4] = [SamplerKind::Ldbn, SamplerKind::Art, SamplerKind::Aa, SamplerKind::Pixel];
}

/// Element type of an [`Array`]; data is stored little-endian.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Encode, Decode)]
pub enum ElemType {
    /// `u8`
    U8,
    /// `u16`
    U16,
    /// `u32`
    U32,
    /// `u64`
    U64,
    /// `i32`
    I32,
    /// `i16`
    I16,
}

impl ElemType {
    /// Size of one element in bytes.
    pub fn size(self) -> usize {
        match self {
            ElemType::U8 => 1,
            ElemType::U16 | ElemType::I16 => 2,
            ElemType::U32 | ElemType::I32 => 4,
            ElemType::U64 => 8,
        }
    }
    /// The Rust type name used by the code generator.
    pub fn rust_name(self) -> &'static str {
        match self {
            ElemType::U8 => "u8",
            ElemType::U16 => "u16",
            ElemType::U32 => "u32",
            ElemType::U64 => "u64",
            ElemType::I32 => "i32",
            ElemType::I16 => "i16",
        }
    }
}

/// One named parameter of a table (e.g. `t = 128`, `m = 16`).
#[derive(Clone, Debug, PartialEq, Eq, Encode, Decode)]
pub struct Param {
    /// Identifier, becomes an upper-case `pub const` in generated code.
    pub name: String,
    /// Value; every parameter bluegrid needs is an integer.
    pub value: i64,
}

/// File header.
#[derive(Clone, Debug, PartialEq, Eq, Encode, Decode)]
pub struct Header {
    /// [`FORMAT_VERSION`] of the writer.
    pub version: u32,
    /// Sampler the table belongs to.
    pub sampler: SamplerKind,
    /// Profile name, `[a-z0-9_]+`, e.g. `pushpull`.
    pub profile: String,
    /// Parameters, in a stable order.
    pub params: Vec<Param>,
    /// Exact number of payload bytes after the header.
    pub payload_len: u64,
    /// FNV-1a 64 of this header encoded with `checksum = 0`, followed by
    /// the payload bytes.
    pub checksum: u64,
}

/// One flat array of the payload, with its logical shape.
#[derive(Clone, Debug, PartialEq, Eq, Encode, Decode)]
pub struct Array {
    /// Identifier, becomes an upper-case `pub static` in generated code.
    pub name: String,
    /// Element type of `data`.
    pub elem: ElemType,
    /// Logical dimensions, outermost first; their product is the length.
    pub dims: Vec<u32>,
    /// Little-endian element bytes.
    pub data: Vec<u8>,
}

impl Array {
    /// An array of `u8`.
    pub fn from_u8(name: &str, dims: Vec<u32>, values: &[u8]) -> Array {
        Array { name: name.into(), elem: ElemType::U8, dims, data: values.to_vec() }
    }
    /// An array of `u16`.
    pub fn from_u16(name: &str, dims: Vec<u32>, values: &[u16]) -> Array {
        let data = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        Array { name: name.into(), elem: ElemType::U16, dims, data }
    }
    /// An array of `u32`.
    pub fn from_u32(name: &str, dims: Vec<u32>, values: &[u32]) -> Array {
        let data = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        Array { name: name.into(), elem: ElemType::U32, dims, data }
    }
    /// An array of `u64`.
    pub fn from_u64(name: &str, dims: Vec<u32>, values: &[u64]) -> Array {
        let data = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        Array { name: name.into(), elem: ElemType::U64, dims, data }
    }
    /// An array of `i32`.
    pub fn from_i32(name: &str, dims: Vec<u32>, values: &[i32]) -> Array {
        let data = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        Array { name: name.into(), elem: ElemType::I32, dims, data }
    }
    /// An array of `i16`.
    pub fn from_i16(name: &str, dims: Vec<u32>, values: &[i16]) -> Array {
        let data = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        Array { name: name.into(), elem: ElemType::I16, dims, data }
    }
    /// Number of elements the dimensions promise.
    pub fn len(&self) -> Option<usize> {
        self.dims.iter().try_fold(1usize, |acc, &d| acc.checked_mul(d as usize))
    }
    /// True when the array holds no element.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Elements widened to `u64` (`i16`/`i32` sign-extended then reinterpreted).
    pub fn values_u64(&self) -> Vec<u64> {
        let size = self.elem.size();
        self.data
            .chunks_exact(size)
            .map(|c| match self.elem {
                ElemType::U8 => c[0] as u64,
                ElemType::U16 => u16::from_le_bytes([c[0], c[1]]) as u64,
                ElemType::U32 => u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as u64,
                ElemType::I32 => i32::from_le_bytes([c[0], c[1], c[2], c[3]]) as i64 as u64,
                ElemType::I16 => i16::from_le_bytes([c[0], c[1]]) as i64 as u64,
                ElemType::U64 => u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]),
            })
            .collect()
    }
}

/// A decoded, structurally valid table file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table {
    /// The header as stored.
    pub header: Header,
    /// The payload arrays.
    pub arrays: Vec<Array>,
}

impl Table {
    /// Value of parameter `name`, if present.
    pub fn param(&self, name: &str) -> Option<i64> {
        self.header.params.iter().find(|p| p.name == name).map(|p| p.value)
    }
    /// Array called `name`, if present.
    pub fn array(&self, name: &str) -> Option<&Array> {
        self.arrays.iter().find(|a| a.name == name)
    }
    /// `<sampler>-<profile>`: the file stem and the Cargo feature name.
    pub fn id(&self) -> String {
        format!("{}-{}", self.header.sampler.name(), self.header.profile)
    }
}

/// Everything that can be wrong with a table file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FormatError {
    /// The file does not start with [`MAGIC`].
    BadMagic,
    /// The header could not be decoded (truncated or garbage).
    BadHeader(String),
    /// Written by another format version.
    WrongVersion {
        /// Version in the file.
        found: u32,
        /// Version this reader understands.
        expected: u32,
    },
    /// Fewer or more payload bytes than the header promises.
    WrongSize {
        /// `payload_len` from the header.
        expected: u64,
        /// Bytes actually present after the header.
        found: u64,
    },
    /// The FNV-1a 64 of the header and payload does not match the header's
    /// checksum.
    BadChecksum {
        /// Checksum in the header.
        expected: u64,
        /// Checksum of the bytes present.
        found: u64,
    },
    /// The payload could not be decoded.
    BadPayload(String),
    /// A name is not a valid identifier, or a shape does not match the data.
    Invalid(String),
}

impl fmt::Display for FormatError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FormatError::BadMagic => write!(f, "not a bluegrid table (bad magic)"),
            FormatError::BadHeader(e) => write!(f, "corrupt or truncated header: {e}"),
            FormatError::WrongVersion { found, expected } => {
                write!(f, "format version {found}, this build reads version {expected}; regenerate the table")
            }
            FormatError::WrongSize { expected, found } => write!(
                f,
                "wrong size: header promises {expected} payload bytes, file holds {found} (truncated or padded)"
            ),
            FormatError::BadChecksum { expected, found } => {
                write!(f, "checksum mismatch: header says {expected:#018x}, header and payload hash to {found:#018x} (corrupt)")
            }
            FormatError::BadPayload(e) => write!(f, "corrupt payload: {e}"),
            FormatError::Invalid(e) => write!(f, "invalid table: {e}"),
        }
    }
}

impl std::error::Error for FormatError {}

/// FNV-1a, 64 bit: tiny, deterministic, good enough to catch corruption.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn config() -> impl bincode::config::Config {
    bincode::config::standard().with_limit::<DECODE_LIMIT>()
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// Structural checks shared by writer and reader.
fn validate(header: &Header, arrays: &[Array]) -> Result<(), FormatError> {
    if !is_identifier(&header.profile) {
        return Err(FormatError::Invalid(format!("profile name {:?} must match [a-z][a-z0-9_]*", header.profile)));
    }
    for p in &header.params {
        if !is_identifier(&p.name) {
            return Err(FormatError::Invalid(format!("parameter name {:?} must match [a-z][a-z0-9_]*", p.name)));
        }
    }
    for (i, a) in arrays.iter().enumerate() {
        if !is_identifier(&a.name) {
            return Err(FormatError::Invalid(format!("array name {:?} must match [a-z][a-z0-9_]*", a.name)));
        }
        if arrays[..i].iter().any(|b| b.name == a.name) {
            return Err(FormatError::Invalid(format!("array {:?} appears twice", a.name)));
        }
        let len = a.len().ok_or_else(|| FormatError::Invalid(format!("array {:?}: dimensions overflow", a.name)))?;
        if len.checked_mul(a.elem.size()) != Some(a.data.len()) {
            return Err(FormatError::Invalid(format!(
                "array {:?}: dims {:?} of {} need {} bytes, data has {}",
                a.name,
                a.dims,
                a.elem.rust_name(),
                len.saturating_mul(a.elem.size()),
                a.data.len()
            )));
        }
    }
    Ok(())
}

/// The checksum of a header and its payload: FNV-1a 64 over the header
/// encoded with `checksum = 0`, then the payload.
fn checksum(header: &Header, payload: &[u8]) -> Result<u64, FormatError> {
    let zeroed = Header { checksum: 0, ..header.clone() };
    let mut bytes = bincode::encode_to_vec(&zeroed, config()).map_err(|e| FormatError::BadHeader(e.to_string()))?;
    bytes.extend_from_slice(payload);
    Ok(fnv1a64(&bytes))
}

/// Encodes a table file: magic, header (with length and checksum), payload.
pub fn encode(
    sampler: SamplerKind,
    profile: &str,
    params: Vec<Param>,
    arrays: Vec<Array>,
) -> Result<Vec<u8>, FormatError> {
    let payload = bincode::encode_to_vec(&arrays, config()).map_err(|e| FormatError::BadPayload(e.to_string()))?;
    let mut header = Header {
        version: FORMAT_VERSION,
        sampler,
        profile: profile.into(),
        params,
        payload_len: payload.len() as u64,
        checksum: 0,
    };
    header.checksum = checksum(&header, &payload)?;
    validate(&header, &arrays)?;
    let mut out = MAGIC.to_vec();
    out.extend(bincode::encode_to_vec(&header, config()).map_err(|e| FormatError::BadHeader(e.to_string()))?);
    out.extend(payload);
    Ok(out)
}

/// Decodes and validates a table file.
pub fn decode(bytes: &[u8]) -> Result<Table, FormatError> {
    let rest = bytes.strip_prefix(&MAGIC[..]).ok_or(FormatError::BadMagic)?;
    let (header, used): (Header, usize) =
        bincode::decode_from_slice(rest, config()).map_err(|e| FormatError::BadHeader(e.to_string()))?;
    if header.version != FORMAT_VERSION {
        return Err(FormatError::WrongVersion { found: header.version, expected: FORMAT_VERSION });
    }
    let payload = &rest[used..];
    if payload.len() as u64 != header.payload_len {
        return Err(FormatError::WrongSize { expected: header.payload_len, found: payload.len() as u64 });
    }
    let sum = checksum(&header, payload)?;
    if sum != header.checksum {
        return Err(FormatError::BadChecksum { expected: header.checksum, found: sum });
    }
    let (arrays, used): (Vec<Array>, usize) =
        bincode::decode_from_slice(payload, config()).map_err(|e| FormatError::BadPayload(e.to_string()))?;
    if used != payload.len() {
        return Err(FormatError::BadPayload(format!("{} trailing bytes", payload.len() - used)));
    }
    validate(&header, &arrays)?;
    Ok(Table { header, arrays })
}
