//! LDBN and ART progressive sampling on whatever GPU adapter wgpu finds,
//! beside the CPU in the same run: 2²⁰ points of a 1024 × 1024 LDBN window
//! at a random origin, computed into a device buffer (and waited for), with
//! and without the copy back to the host, and `Ldbn::fill` of the same
//! window on one CPU core; the first 2²⁰ progressive samples of an ART
//! tile on the GPU and by `Art::fill_progressive` on one core; ART's
//! uniform sampling of a 1024 × 1024-tile window, GPU and one core; every
//! sample of an AA window expected to hold 2²⁰, GPU and one core.
//!
//! `cargo bench -p table-gen --features gpu --bench gpu`. On lavapipe the
//! "GPU" is this machine's CPU (LLVM-compiled, all cores): a figure for the
//! path, not for a GPU.

use bluegrid::art::ArtWindow;
use bluegrid::ldbn::{Window, BALANCED};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use table_gen::gpu::run::{Gpu, Kernel};
use table_gen::samplers::art::Loaded;

fn ldbn(c: &mut Criterion) {
    const N: u32 = 1 << 20;
    let w = Window::random(7, [1024, 1024]).expect("a valid window");
    let aw = ArtWindow::new(w.origin(), [1024, 1024]).expect("a valid window");
    let mut g = c.benchmark_group("gpu");
    g.throughput(Throughput::Elements(u64::from(N)));
    match Gpu::new() {
        Ok(gpu) => {
            eprintln!("adapter: {}", gpu.describe());
            let kernel = Kernel::new(&gpu, "ldbn", N).expect("the kernel compiles");
            let art = Kernel::new(&gpu, "art-progressive", N).expect("the kernel compiles");
            let label = if gpu.is_cpu() { "cpu_rasteriser" } else { "gpu" };
            g.bench_function(BenchmarkId::new(format!("{label}_art_progressive"), N), |b| {
                b.iter(|| art.run_art(&gpu, [3, 5], N, 1).expect("the kernel runs"))
            });
            let uniform = Kernel::new(&gpu, "art", N).expect("the kernel compiles");
            g.bench_function(BenchmarkId::new(format!("{label}_art_uniform"), N), |b| {
                b.iter(|| uniform.run_art_uniform(&gpu, &aw, N, 1).expect("the kernel runs"))
            });
            g.bench_function(BenchmarkId::new(format!("{label}_ldbn"), N), |b| {
                b.iter(|| kernel.run(&gpu, &w, N, 1).expect("the kernel runs"))
            });
            g.bench_function(BenchmarkId::new(format!("{label}_ldbn_and_read_back"), N), |b| {
                b.iter(|| {
                    kernel.run(&gpu, &w, N, 1).expect("the kernel runs");
                    kernel.read(&gpu, N).expect("the points come back")
                })
            });
        }
        Err(e) => eprintln!("skipping the GPU rows: {e}"),
    }
    let mut out = vec![[0f32; 2]; N as usize];
    g.bench_function(BenchmarkId::new("cpu_ldbn_fill_one_core", N), |b| b.iter(|| BALANCED.fill(&w, &mut out)));
    let tiles = Loaded::from_profile("lloydfpo").expect("the shipped ART table");
    let a = tiles.tiles().expect("a valid tile set");
    g.bench_function(BenchmarkId::new("cpu_art_fill_progressive_one_core", N), |b| {
        b.iter(|| a.fill_progressive([3, 5], &mut out))
    });
    g.bench_function(BenchmarkId::new("cpu_art_fill_uniform_one_core", N), |b| {
        b.iter(|| a.fill_uniform(&aw, &mut out))
    });
    g.finish();
}

/// AA Patterns (`aa-fpo`): every sample of a window expected to hold 2²⁰,
/// on the GPU and read back in scan order, by the row walk (a count pass
/// and a write pass per row, as `gpu-points` does) and by random access
/// (one invocation per scan grid point, ≈ 1/t² ≈ 10 per sample, compacted
/// on the host), and by `Aa::fill_unit_f32` on one core.
fn aa(c: &mut Criterion) {
    let l = table_gen::samplers::aa::Loaded::from_profile("fpo").expect("the shipped AA table");
    let p = l.pattern().expect("a valid pattern");
    let w = table_gen::samplers::aa_window(&p, 1 << 20, 7).expect("a valid window");
    let n = p.count(&w);
    let mut g = c.benchmark_group("gpu_aa");
    g.throughput(Throughput::Elements(n as u64));
    match Gpu::new() {
        Ok(gpu) => {
            let kernel = Kernel::new(&gpu, "aa-fpo", 1 << 22).expect("the kernel compiles");
            let label = if gpu.is_cpu() { "cpu_rasteriser" } else { "gpu" };
            g.bench_function(BenchmarkId::new(format!("{label}_aa_fpo_row_walk_read_back"), n), |b| {
                b.iter(|| kernel.run_aa(&gpu, &w).expect("the kernel runs"))
            });
            g.bench_function(BenchmarkId::new(format!("{label}_aa_fpo_random_access_read_back"), n), |b| {
                b.iter(|| kernel.run_aa_grid(&gpu, &w).expect("the kernel runs"))
            });
        }
        Err(e) => eprintln!("skipping the GPU rows: {e}"),
    }
    let mut out = vec![[0f32; 2]; n];
    g.bench_function(BenchmarkId::new("cpu_aa_fpo_fill_unit_f32_one_core", n), |b| {
        b.iter(|| p.fill_unit_f32(&w, &mut out))
    });
    g.finish();
}

criterion_group!(benches, ldbn, aa);
criterion_main!(benches);
