//! The WGSL samplers (LDBN with and without a table, ART uniform and progressive, AA) run through wgpu (Vulkan) on the first adapter:
//! `table-gen gpu-points`, the GPU-vs-CPU tests and the GPU benchmark.
//!
//! Every failure (no adapter, a shader that does not compile, a buffer
//! that cannot be made) is an error in one line, never a panic: wgpu's
//! errors are caught with error scopes.

use super::{wgsl, Source};
use bluegrid::aa::AaWindow;
use bluegrid::art::ArtWindow;
use bluegrid::ldbn::Window;
use std::borrow::Cow;

mod kernel;
pub use kernel::*;

/// The compute kernel appended to a module: `head` is the job's first 32
/// bytes (a window struct, or a tile and padding), `point` the WGSL of
/// point q with r = q·mul mod 2³². For windows, point q is stratum or tile
/// (r mod k, r div k), k the window's width; mul = 1 is the order of
/// `table-gen points`, an odd mul spreads n points over a window of up to
/// 2³² cells (the tests at the extremes).
fn kernel(head: &str, point: &str) -> String {
    format!("\n{}", include_str!("wgsl/kernel.wgsl").replace("HEAD", head).replace("POINT", point))
}

/// The AA kernels, one per entry point. The row walks take segments of
/// `col0` scan columns: segment s = row0 + q (q < n) is columns
/// [(s mod m)·col0, +col0) of row s div m, m segments a row. `points`
/// writes segment q's hits, (rel, its f32 unit point), from slot
/// `row_base[q]` on; `counts` writes its hit count to `row_base[q]`.
/// `grid` (random access) writes slot q as scan point (c mod k,
/// row0 + c div k), c = col0 + q: a hit, or MISS.
const AA_KERNEL: &str = concat!("\n", include_str!("wgsl/aa_kernel.wgsl"));

/// The first word of an AA slot without a sample (no position in a window
/// is negative).
const MISS: u32 = 0x8000_0000;

/// A sample an AA kernel found: its position relative to the window origin
/// (2⁻¹² grid steps) and its point in the window's [0, 1)² as f32.
pub type AaHit = ([i32; 2], [f32; 2]);

const GROUP: u32 = 64;
/// Words of a job's uniform buffer: the 8-word head, n, k, the stride,
/// mul and a last word (AA's first column, ldbn-hashed's seed), padded to
/// 16 bytes.
const JOB_WORDS: usize = 16;
const MAX_GROUPS: u32 = 65_535;

/// A device on the first adapter wgpu finds.
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
}

impl Gpu {
    /// The first adapter (Vulkan), or a one-line reason there is none.
    pub fn new() -> Result<Gpu, String> {
        let instance =
            wgpu::Instance::new(&wgpu::InstanceDescriptor { backends: wgpu::Backends::VULKAN, ..Default::default() });
        let adapter =
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default())).map_err(|e| {
                format!(
                    "no GPU adapter ({e}); on Debian, apt-get install mesa-vulkan-drivers libvulkan1 gives lavapipe"
                )
            })?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("bluegrid"),
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| format!("{}: no device ({e})", info.name))?;
        Ok(Gpu { device, queue, info })
    }

    /// The adapter's name, driver and backend, in one line.
    pub fn describe(&self) -> String {
        let i = &self.info;
        format!("{} ({:?}, {} {}, {:?})", i.name, i.device_type, i.driver, i.driver_info, i.backend)
    }

    /// Whether the adapter is a CPU rasteriser (lavapipe, llvmpipe).
    pub fn is_cpu(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }

    /// Runs `f` under validation and out-of-memory error scopes.
    fn scoped<T>(&self, what: &str, f: impl FnOnce() -> T) -> Result<T, String> {
        self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let v = f();
        let validation = pollster::block_on(self.device.pop_error_scope());
        let memory = pollster::block_on(self.device.pop_error_scope());
        match validation.or(memory) {
            None => Ok(v),
            Some(e) => Err(format!("{what}: {}", e.to_string().replace('\n', " "))),
        }
    }
}

/// The first `bytes` of device buffer `src`, through the mappable `read`.
fn read_back(gpu: &Gpu, src: &wgpu::Buffer, read: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>, String> {
    if bytes == 0 {
        return Ok(Vec::new());
    }
    gpu.scoped("the points cannot be read back", || {
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(src, 0, read, 0, bytes);
        gpu.queue.submit([enc.finish()]);
    })?;
    let slice = read.slice(..bytes);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    gpu.device.poll(wgpu::PollType::Wait).map_err(|e| format!("the GPU did not finish: {e}"))?;
    rx.recv().map_err(|e| e.to_string())?.map_err(|e| format!("the points cannot be mapped: {e}"))?;
    let data = slice.get_mapped_range().to_vec();
    read.unmap();
    Ok(data)
}

/// Little-endian u32 words.
fn words(bytes: &[u8]) -> Vec<u32> {
    bytes.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
}

/// An AA slot: rel (two i32) and the unit point (two f32 bit patterns).
fn hit(slot: &[u8]) -> AaHit {
    let w = words(slot);
    ([w[0] as i32, w[1] as i32], [f32::from_bits(w[2]), f32::from_bits(w[3])])
}

/// Which kernel a [`Kernel`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Ldbn,
    LdbnHashed,
    ArtUniform,
    ArtProgressive,
    Aa,
}

impl Kind {
    /// Bytes per output slot: a vec2<f32>, or AA's vec4<u32>.
    fn slot_bytes(self) -> u64 {
        if self == Kind::Aa {
            16
        } else {
            8
        }
    }
}

/// Scan slots an AA kernel holds for `gpu-points`: 1 MiB × 16 bytes.
const AA_SLOTS: u32 = 1 << 20;

/// Points 0..n of `sampler` from `source` on the GPU (for AA, every sample
/// of the window), in `[0, 1)²`, and the adapter.
pub fn points(sampler: &str, source: Source, n: u32) -> Result<(Vec<[f64; 2]>, Gpu), String> {
    let gpu = Gpu::new()?;
    let points = match source {
        Source::AaWindow(w) => {
            let kernel = Kernel::new(&gpu, sampler, AA_SLOTS)?;
            kernel.run_aa(&gpu, &w)?.iter().map(|(r, _)| w.unit_f64([i64::from(r[0]), i64::from(r[1])])).collect()
        }
        Source::Window(w) => lookups(&gpu, sampler, n, |k| k.run(&gpu, &w, n, 1))?,
        Source::Hashed(w, seed) => lookups(&gpu, sampler, n, |k| k.run_hashed(&gpu, &w, seed, n, 1))?,
        Source::Tile(t) => lookups(&gpu, sampler, n, |k| k.run_art(&gpu, t, n, 1))?,
        Source::ArtWindow(w) => lookups(&gpu, sampler, n, |k| k.run_art_uniform(&gpu, &w, n, 1))?,
    };
    Ok((points, gpu))
}

/// Points 0..n of a lookup kernel (LDBN, ART) that `run` dispatches.
fn lookups(
    gpu: &Gpu,
    sampler: &str,
    n: u32,
    run: impl FnOnce(&Kernel) -> Result<(), String>,
) -> Result<Vec<[f64; 2]>, String> {
    let kernel = Kernel::new(gpu, sampler, n)?;
    run(&kernel)?;
    Ok(kernel.read(gpu, n)?.iter().map(|p| [f64::from(p[0]), f64::from(p[1])]).collect())
}

/// The screen sampler's test kernel: for q < n, pixel (q mod width,
/// q div width), sample `index`, writes pair `dim`'s fixed point and f32
/// bits and 1D dimension `dim`'s f32 bits.
const SCREEN_KERNEL: &str = "
struct ScreenJob {
    state: ScreenState,
    index: u32,
    dim: u32,
    n: u32,
    width: u32,
}
@group(0) @binding(1) var<uniform> job: ScreenJob;
@group(0) @binding(2) var<storage, read_write> screen_out: array<vec4<u32>>;
@group(0) @binding(3) var<storage, read_write> screen_out_1d: array<u32>;
@group(0) @binding(6) var<storage, read_write> screen_out_joint: array<vec2<u32>>;

@compute @workgroup_size(64)
fn samples(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    var q = gid.x;
    loop {
        if q >= job.n {
            break;
        }
        let pixel = vec2<u32>(q % job.width, q / job.width);
        let v = screen_get_2d_fixed(job.state, pixel, job.index, job.dim);
        let f = screen_get_2d(job.state, pixel, job.index, job.dim);
        screen_out[q] = vec4<u32>(v.x, v.y, bitcast<u32>(f.x), bitcast<u32>(f.y));
        screen_out_1d[q] = bitcast<u32>(screen_get_1d(job.state, pixel, job.index, job.dim));
        screen_out_joint[q] = screen_get_joint_fixed(job.state, pixel, job.index, job.dim & 1u);
        q += groups.x * 64u;
    }
}
";

/// One GPU sample of a pixel: pair `dim`'s fixed point, its f32 values,
/// 1D dimension `dim`'s f32 and joint pair `dim` mod 2's fixed point.
pub type ScreenOut = ([u32; 2], [f32; 2], f32, [u32; 2]);

/// Sample `index` of pixels q = 0..n, pixel (q mod width, q div width),
/// of `sampler` over `tile` on the GPU: pair `dim` and 1D dimension `dim`.
pub fn screen_samples(
    gpu: &Gpu,
    tile: &bluegrid::pixel::ScreenTile<'_>,
    sampler: &bluegrid::pixel::ScreenSampler<'_>,
    [n, width]: [u32; 2],
    index: u32,
    dim: u32,
) -> Result<Vec<ScreenOut>, String> {
    let mut job: Vec<u32> = sampler.gpu_state().to_vec();
    job.extend([index, dim, n, width.max(1)]);
    let n1 = u64::from(n.max(1));
    let out = compute(
        gpu,
        SCREEN_KERNEL,
        "samples",
        &[(0, wgsl::screen_words(tile), false), (1, job, true)],
        &[(2, n1 * 16), (3, n1 * 4), (6, n1 * 8)],
        n,
    )?;
    let (v, v1, vj) = (&out[0], &out[1], &out[2]);
    Ok((0..n as usize)
        .map(|q| {
            let w = &v[4 * q..4 * q + 4];
            let joint = [vj[2 * q], vj[2 * q + 1]];
            ([w[0], w[1]], [f32::from_bits(w[2]), f32::from_bits(w[3])], f32::from_bits(v1[q]), joint)
        })
        .collect())
}

/// The warps' test kernel: for each fixed-point input, the disk, the two
/// hemispheres and the sphere of `bluegrid::warp::fixed`, as f32 bits.
const WARP_KERNEL: &str = "
@group(0) @binding(4) var<storage, read> warp_in: array<vec2<u32>>;
@group(0) @binding(5) var<storage, read_write> warp_out: array<u32>;

@compute @workgroup_size(64)
fn warps(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    var q = gid.x;
    loop {
        if q >= arrayLength(&warp_in) {
            break;
        }
        let u = warp_in[q];
        let d = warp_disk_concentric(u);
        let h = warp_hemisphere_uniform(u);
        let c = warp_hemisphere_cosine(u);
        let s = warp_sphere_uniform(u);
        let o = 12u * q;
        warp_out[o] = bitcast<u32>(d.x);
        warp_out[o + 1u] = bitcast<u32>(d.y);
        for (var k = 0u; k < 3u; k = k + 1u) {
            warp_out[o + 2u + k] = bitcast<u32>(h[k]);
            warp_out[o + 5u + k] = bitcast<u32>(c[k]);
            warp_out[o + 8u + k] = bitcast<u32>(s[k]);
        }
        q += groups.x * 64u;
    }
}
";

/// The GPU's warps of `inputs`: per input, the disk (2 values), the uniform
/// and cosine hemispheres and the sphere (3 each), as `bluegrid::warp::fixed`
/// computes them on the CPU.
pub fn warps(gpu: &Gpu, inputs: &[[u32; 2]]) -> Result<Vec<[f32; 11]>, String> {
    let n = inputs.len() as u32;
    let words: Vec<u32> = inputs.iter().flatten().copied().collect();
    let out = compute(gpu, WARP_KERNEL, "warps", &[(4, words, false)], &[(5, u64::from(n.max(1)) * 48)], n)?;
    Ok(out[0].chunks_exact(12).take(inputs.len()).map(|w| core::array::from_fn(|k| f32::from_bits(w[k]))).collect())
}

/// Runs `kernel`'s entry `entry` (appended to the screen module)
/// over `n` items: `inputs` are (binding, words, uniform?), `outputs`
/// (binding, bytes); returns each output's words.
fn compute(
    gpu: &Gpu,
    kernel: &str,
    entry: &str,
    inputs: &[(u32, Vec<u32>, bool)],
    outputs: &[(u32, u64)],
    n: u32,
) -> Result<Vec<Vec<u32>>, String> {
    let mut source = wgsl::module(wgsl::SCREEN, wgsl::Binding::default(), "table-gen's GPU test")?;
    source.push_str(kernel);
    wgsl::validate(&source)?;
    let d = &gpu.device;
    let pipeline = gpu.scoped("the test kernel does not compile", || {
        let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(entry),
            source: wgpu::ShaderSource::Wgsl(Cow::Owned(source)),
        });
        d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: None,
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        })
    })?;
    let le = |w: &[u32]| w.iter().flat_map(|w| w.to_le_bytes()).collect::<Vec<u8>>();
    let buffers = gpu.scoped("the test buffers cannot be made", || {
        use wgpu::BufferUsages as U;
        let buffer = |size: u64, usage| {
            d.create_buffer(&wgpu::BufferDescriptor {
                label: Some(entry),
                size: size.max(4),
                usage,
                mapped_at_creation: false,
            })
        };
        let ins: Vec<(u32, wgpu::Buffer)> = inputs
            .iter()
            .map(|(b, words, uniform)| {
                let usage = if *uniform { U::UNIFORM } else { U::STORAGE };
                let buf = buffer(4 * words.len() as u64, usage | U::COPY_DST);
                gpu.queue.write_buffer(&buf, 0, &le(words));
                (*b, buf)
            })
            .collect();
        let outs: Vec<(u32, wgpu::Buffer, wgpu::Buffer, u64)> = outputs
            .iter()
            .map(|&(b, bytes)| {
                (b, buffer(bytes, U::STORAGE | U::COPY_SRC), buffer(bytes, U::MAP_READ | U::COPY_DST), bytes)
            })
            .collect();
        let mut entries: Vec<wgpu::BindGroupEntry<'_>> = ins
            .iter()
            .map(|(b, buf)| wgpu::BindGroupEntry { binding: *b, resource: buf.as_entire_binding() })
            .collect();
        entries.extend(
            outs.iter().map(|(b, buf, _, _)| wgpu::BindGroupEntry { binding: *b, resource: buf.as_entire_binding() }),
        );
        let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        let mut enc = d.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(n.div_ceil(GROUP).clamp(1, MAX_GROUPS), 1, 1);
        }
        gpu.queue.submit([enc.finish()]);
        outs
    })?;
    buffers.iter().map(|(_, out, read, bytes)| Ok(words(&read_back(gpu, out, read, *bytes)?))).collect()
}
