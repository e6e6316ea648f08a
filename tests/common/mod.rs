//! Shared by the integration tests (each uses what it needs).
#![allow(dead_code)]

/// Cases of a slow property test: `full`, or an eighth of it (at least 8)
/// when `BLUEGRID_QUICK` is set, as CI's unoptimised build with overflow
/// checks sets it (the release run, the README's test command, runs them
/// all).
pub fn cases(full: u32) -> u32 {
    if quick() {
        (full / 8).max(8)
    } else {
        full
    }
}

/// Whether `BLUEGRID_QUICK` asks for the quick sizes of the slowest tests
/// (the same properties on smaller windows or fewer trials).
pub fn quick() -> bool {
    std::env::var_os("BLUEGRID_QUICK").is_some()
}
