//! bluegrid on a GPU: the WGSL module of each LDBN table, of ART, AA and
//! the screen pixel sampler ([`wgsl`]), and
//! (feature `gpu`) a wgpu compute kernel that runs it (`run`).

#[cfg(feature = "gpu")]
pub mod run;
pub mod wgsl;

/// Where a GPU run takes its points from.
#[derive(Clone, Copy, Debug)]
pub enum Source {
    /// Points (q mod k, q div k) of an LDBN window k strata wide.
    Window(bluegrid::ldbn::Window),
    /// The same for `ldbn-hashed`, with its hash seed.
    Hashed(bluegrid::ldbn::Window, u32),
    /// Tiles (q mod k, q div k) of an ART window k tiles wide.
    ArtWindow(bluegrid::art::ArtWindow),
    /// Progressive samples 0, 1, … of an ART top-level tile.
    Tile([u32; 2]),
    /// Every sample of an AA window, in scan order.
    AaWindow(bluegrid::aa::AaWindow),
}
