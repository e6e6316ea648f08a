//! bluegrid on a GPU: the WGSL module of each LDBN table ([`wgsl`]), and
//! (feature `gpu`) a wgpu compute kernel that runs it (`run`).

#[cfg(feature = "gpu")]
pub mod run;
pub mod wgsl;
