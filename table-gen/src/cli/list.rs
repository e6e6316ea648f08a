//! `table-gen list [--profiles | --gpu | --scatter]`: the names other
//! subcommands take, one a line, from the profile registry (Cargo.toml's
//! profile lines and `tables/*.bin`). CI's loops read it, so a profile added
//! there is covered without a line in CI.

use crate::table::registry::Layout;

/// Arguments of `table-gen list`.
#[derive(clap::Args, Default)]
pub struct ListArgs {
    /// The table profiles instead: `name layout default doc`, tab-separated.
    #[arg(long, conflicts_with_all = ["gpu", "scatter"])]
    profiles: bool,
    /// Only the samplers with a GPU path (`wgsl`, `gpu-points`).
    #[arg(long, conflicts_with = "scatter")]
    gpu: bool,
    /// Only the samplers `scatter` takes.
    #[arg(long)]
    scatter: bool,
}

/// Runs `table-gen list`.
pub fn run(a: ListArgs) -> Result<(), String> {
    if a.profiles {
        for e in crate::samplers::profiles::entries() {
            let layout = match e.layout {
                Layout::Ldbn => "ldbn",
                Layout::Aa => "aa",
                Layout::Art => "art",
                Layout::ArtPostOpt => "art-postopt",
                Layout::ArtMultiClass => "art-multiclass",
                Layout::PixelScreen => "pixel-screen",
            };
            println!("{}\t{layout}\t{}\t{}", e.feature.name, e.feature.default, e.feature.doc);
        }
        return Ok(());
    }
    let names = if a.gpu {
        crate::gpu::wgsl::samplers()
    } else if a.scatter {
        super::scatter::samplers()
    } else {
        crate::samplers::names()
    };
    for n in names {
        println!("{n}");
    }
    Ok(())
}
