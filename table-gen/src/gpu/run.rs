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

/// The compute kernel appended to a module: `head` is the job's first 32
/// bytes (a window struct, or a tile and padding), `point` the WGSL of
/// point q with r = q·mul mod 2³². For windows, point q is stratum or tile
/// (r mod k, r div k), k the window's width; mul = 1 is the order of
/// `table-gen points`, an odd mul spreads n points over a window of up to
/// 2³² cells (the tests at the extremes).
fn kernel(head: &str, point: &str) -> String {
    format!(
        "
struct Job {{
{head}
    n: u32,
    k: u32,
    stride: u32,
    mul: u32,
    seed: u32,
}}
@group(0) @binding(1) var<uniform> job: Job;
@group(0) @binding(2) var<storage, read_write> points_out: array<vec2<f32>>;

@compute @workgroup_size(64)
fn points(@builtin(global_invocation_id) gid: vec3<u32>) {{
    var q = gid.x;
    loop {{
        if q >= job.n {{
            break;
        }}
        let r = q * job.mul;
        points_out[q] = {point};
        q += job.stride;
    }}
}}
"
    )
}

/// The AA kernels, one per entry point. The row walks take segments of
/// `col0` scan columns: segment s = row0 + q (q < n) is columns
/// [(s mod m)·col0, +col0) of row s div m, m segments a row. `points`
/// writes segment q's hits, (rel, its f32 unit point), from slot
/// `row_base[q]` on; `counts` writes its hit count to `row_base[q]`.
/// `grid` (random access) writes slot q as scan point (c mod k,
/// row0 + c div k), c = col0 + q: a hit, or MISS.
const AA_KERNEL: &str = "
struct Job {
    window: AaWindow,
    n: u32,
    k: u32,
    stride: u32,
    row0: u32,
    col0: u32,
}
@group(0) @binding(1) var<uniform> job: Job;
@group(0) @binding(2) var<storage, read_write> points_out: array<vec4<u32>>;
@group(0) @binding(3) var<storage, read_write> row_base: array<u32>;

const MISS: u32 = 0x80000000u;

fn hit_slot(s: AaSample) -> vec4<u32> {
    return vec4<u32>(bitcast<vec2<u32>>(s.value), bitcast<vec2<u32>>(aa_window_unit(job.window, s.value)));
}

// The first set point of segment q, and the column where the segment ends.
fn segment(q: u32) -> AaRow {
    let m = (job.k + job.col0 - 1u) / job.col0;
    let s = job.row0 + q;
    return aa_row_start_at(job.window, s / m, (s % m) * job.col0);
}

fn segment_end(q: u32) -> u32 {
    let m = (job.k + job.col0 - 1u) / job.col0;
    return min(((job.row0 + q) % m) * job.col0 + job.col0, job.k);
}

@compute @workgroup_size(64)
fn counts(@builtin(global_invocation_id) gid: vec3<u32>) {
    var q = gid.x;
    loop {
        if q >= job.n {
            break;
        }
        var c = 0u;
        var r = segment(q);
        let end = segment_end(q);
        loop {
            if r.gx >= end {
                break;
            }
            if aa_row_hit(job.window, r).hit {
                c += 1u;
            }
            r = aa_row_next(job.window, r);
        }
        row_base[q] = c;
        q += job.stride;
    }
}

@compute @workgroup_size(64)
fn points(@builtin(global_invocation_id) gid: vec3<u32>) {
    var q = gid.x;
    loop {
        if q >= job.n {
            break;
        }
        var o = row_base[q];
        var r = segment(q);
        let end = segment_end(q);
        loop {
            if r.gx >= end {
                break;
            }
            let s = aa_row_hit(job.window, r);
            if s.hit {
                points_out[o] = hit_slot(s);
                o += 1u;
            }
            r = aa_row_next(job.window, r);
        }
        q += job.stride;
    }
}

@compute @workgroup_size(64)
fn grid(@builtin(global_invocation_id) gid: vec3<u32>) {
    var q = gid.x;
    loop {
        if q >= job.n {
            break;
        }
        let c = job.col0 + q;
        let s = aa_window_rel(job.window, c % job.k, job.row0 + c / job.k);
        points_out[q] = select(vec4<u32>(MISS, 0u, 0u, 0u), hit_slot(s), s.hit);
        q += job.stride;
    }
}
";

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

/// The compiled sampler of one LDBN profile, of ART's uniform or
/// progressive sampling or of an AA pattern, with buffers for up to
/// `capacity` points (for AA, scan slots).
pub struct Kernel {
    kind: Kind,
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
    _table: wgpu::Buffer,
    job: wgpu::Buffer,
    out: wgpu::Buffer,
    read: wgpu::Buffer,
    capacity: u32,
    /// AA's other passes and its per-row buffer.
    aa: Option<AaPasses>,
}

/// The AA kernel's count and random-access passes, and the per-segment
/// counts (then first slots) with their readback.
struct AaPasses {
    counts: wgpu::ComputePipeline,
    grid: wgpu::ComputePipeline,
    rows: wgpu::Buffer,
    rows_read: wgpu::Buffer,
}

/// Row segments an AA row walk makes at most: about 2²⁰, the segments
/// being at least [`AA_MIN_SEGMENT`] columns and at least 1/2²⁰ of the scan
/// grid; one more per row for the rounding.
const AA_SEGMENTS: u64 = (1 << 20) + bluegrid::aa::gpu::GPU_MAX_SIDE + 2 * bluegrid::aa::MAX_MARGIN as u64;

/// The shortest row segment: many more walks than rows (3,000 rows at 2²⁰
/// points), each of a few set points (t·64 ≈ 20).
const AA_MIN_SEGMENT: u64 = 64;

impl Kernel {
    /// Compiles `sampler`'s module (one of [`wgsl::samplers`], validated
    /// by naga first) with its kernel and makes its buffers.
    pub fn new(gpu: &Gpu, sampler: &str, capacity: u32) -> Result<Kernel, String> {
        let profile = sampler;
        let kind = match sampler {
            "art" => Kind::ArtUniform,
            "art-progressive" => Kind::ArtProgressive,
            wgsl::HASHED => Kind::LdbnHashed,
            _ if wgsl::is_aa(sampler) => Kind::Aa,
            _ => Kind::Ldbn,
        };
        let mut source = wgsl::module(profile, wgsl::Binding::default(), &format!("table-gen gpu-points {profile}"))?;
        let table = wgsl::table_bytes(profile)?;
        source.push_str(&match kind {
            Kind::Ldbn => kernel("    window: LdbnWindow,", "ldbn_point(job.window, r % job.k, r / job.k)"),
            Kind::LdbnHashed => {
                kernel("    window: LdbnWindow,", "ldbn_hashed_point(job.window, job.seed, r % job.k, r / job.k)")
            }
            Kind::ArtUniform => kernel("    window: ArtWindow,", "art_uniform(job.window, r % job.k, r / job.k)"),
            Kind::ArtProgressive => kernel(
                "    tile: vec2<u32>,\n    unused: vec2<u32>,\n    unused4: vec4<u32>,",
                "art_progressive(job.tile, r)",
            ),
            Kind::Aa => AA_KERNEL.to_string(),
        });
        wgsl::validate(&source)?;
        let bytes = u64::from(capacity.max(1)) * kind.slot_bytes();
        let max = u64::from(gpu.device.limits().max_storage_buffer_binding_size);
        if bytes > max {
            return Err(format!("{capacity} points need {bytes} bytes; {} binds at most {max}", gpu.info.name));
        }
        let d = &gpu.device;
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        };
        let (pipeline, aa_pipelines) = gpu.scoped("the kernel does not compile", || {
            let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(profile),
                source: wgpu::ShaderSource::Wgsl(Cow::Owned(source)),
            });
            // AA's three entry points share one explicit layout (each uses
            // a part of it); the others take theirs from the shader.
            let layout = (kind == Kind::Aa).then(|| {
                use wgpu::BufferBindingType::{Storage, Uniform};
                let group = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("aa"),
                    entries: &[
                        entry(0, Storage { read_only: true }),
                        entry(1, Uniform),
                        entry(2, Storage { read_only: false }),
                        entry(3, Storage { read_only: false }),
                    ],
                });
                d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("aa"),
                    bind_group_layouts: &[&group],
                    push_constant_ranges: &[],
                })
            });
            let pipeline = |entry_point| {
                d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(profile),
                    layout: layout.as_ref(),
                    module: &module,
                    entry_point: Some(entry_point),
                    compilation_options: Default::default(),
                    cache: None,
                })
            };
            let aa = (kind == Kind::Aa).then(|| [pipeline("counts"), pipeline("grid")]);
            (pipeline("points"), aa)
        })?;
        gpu.scoped("the point buffers cannot be made", || {
            let buffer = |label, size, usage| {
                d.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false })
            };
            use wgpu::BufferUsages as U;
            // The table-free sampler binds no table (and a buffer may not
            // be empty).
            let words = buffer("table", table.len().max(4) as u64, U::STORAGE | U::COPY_DST);
            gpu.queue.write_buffer(&words, 0, &table);
            let job = buffer("job", 4 * JOB_WORDS as u64, U::UNIFORM | U::COPY_DST);
            let out = buffer("points", bytes, U::STORAGE | U::COPY_SRC);
            let read = buffer("readback", bytes, U::MAP_READ | U::COPY_DST);
            let aa = aa_pipelines.map(|[counts, grid]| AaPasses {
                counts,
                grid,
                rows: buffer("rows", 4 * AA_SEGMENTS, U::STORAGE | U::COPY_SRC | U::COPY_DST),
                rows_read: buffer("rows readback", 4 * AA_SEGMENTS, U::MAP_READ | U::COPY_DST),
            });
            let mut entries = vec![
                wgpu::BindGroupEntry { binding: 0, resource: words.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: job.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: out.as_entire_binding() },
            ];
            if kind == Kind::LdbnHashed {
                entries.remove(0);
            }
            if let Some(a) = &aa {
                entries.push(wgpu::BindGroupEntry { binding: 3, resource: a.rows.as_entire_binding() });
            }
            let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout: &pipeline.get_bind_group_layout(0),
                entries: &entries,
            });
            Kernel { kind, pipeline, bind, _table: words, job, out, read, capacity, aa }
        })
    }

    /// Computes points 0..n of the LDBN `window` into the device buffer
    /// and waits for the GPU: point q is point (r mod k, r div k) of the
    /// window, with r = q·`mul` (wrapping) and k its width.
    pub fn run(&self, gpu: &Gpu, window: &Window, n: u32, mul: u32) -> Result<(), String> {
        if self.kind != Kind::Ldbn {
            return Err("this kernel is not a tabled LDBN sampler's".into());
        }
        self.run_window(gpu, window, n, mul, 0)
    }

    /// [`Kernel::run`] for the table-free `ldbn-hashed` with hash seed
    /// `seed`.
    pub fn run_hashed(&self, gpu: &Gpu, window: &Window, seed: u32, n: u32, mul: u32) -> Result<(), String> {
        if self.kind != Kind::LdbnHashed {
            return Err("this kernel is not ldbn-hashed's".into());
        }
        self.run_window(gpu, window, n, mul, seed)
    }

    fn run_window(&self, gpu: &Gpu, window: &Window, n: u32, mul: u32, seed: u32) -> Result<(), String> {
        let g = window
            .gpu()
            .ok_or("this window has no GPU form (shifted, or a side of 2^24 or more that is not a power of two)")?;
        if n > self.capacity {
            return Err(format!("{n} points, but the kernel holds {}", self.capacity));
        }
        self.dispatch_with(gpu, &self.pipeline, g.words(), [n, window.size()[0], mul, seed])
    }

    /// Computes progressive samples q·`mul` (wrapping), q in 0..n, of ART
    /// tile `tile` and waits for the GPU.
    pub fn run_art(&self, gpu: &Gpu, tile: [u32; 2], n: u32, mul: u32) -> Result<(), String> {
        if self.kind != Kind::ArtProgressive {
            return Err("this kernel is not ART's progressive sampling".into());
        }
        self.dispatch(gpu, [tile[0], tile[1], 0, 0, 0, 0, 0, 0], n, 1, mul)
    }

    /// Computes ART's uniform sampling of `window` as [`Kernel::run`] does
    /// LDBN's: point q is tile (r mod k, r div k), r = q·`mul` (wrapping).
    pub fn run_art_uniform(&self, gpu: &Gpu, window: &ArtWindow, n: u32, mul: u32) -> Result<(), String> {
        if self.kind != Kind::ArtUniform {
            return Err("this kernel is not ART's uniform sampling".into());
        }
        let g =
            window.gpu().ok_or("this window has no GPU form (a side of 2^24 or more that is not a power of two)")?;
        self.dispatch(gpu, g.words(), n, window.size()[0], mul)
    }

    /// The samples of the AA `window`, in the order of `Aa::for_each`, by
    /// the row walk over segments of the scan rows: one pass counts each
    /// segment's samples, and a second writes them at the segments' prefix
    /// sums, in bands of segments whose samples fit the kernel; only the
    /// samples are read back.
    pub fn run_aa(&self, gpu: &Gpu, window: &AaWindow) -> Result<Vec<AaHit>, String> {
        let (aa, g) = self.aa_job(window)?;
        let [k, rows] = g.scan_size();
        let cells = u64::from(k) * u64::from(rows);
        let width = cells.div_ceil(1 << 20).max(AA_MIN_SEGMENT).min(u64::from(k)) as u32;
        let segments = rows * k.div_ceil(width);
        self.dispatch_with(gpu, &aa.counts, g.words(), [segments, k, 0, width])?;
        let counts = words(&read_back(gpu, &aa.rows, &aa.rows_read, 4 * u64::from(segments))?);
        let mut hits = Vec::new();
        let mut first = 0usize;
        while first < counts.len() {
            // The band: segments from `first` while their samples fit.
            let (mut end, mut base, mut bases) = (first, 0u32, Vec::new());
            while end < counts.len() && u64::from(base) + u64::from(counts[end]) <= u64::from(self.capacity) {
                bases.push(base);
                base += counts[end];
                end += 1;
            }
            if end == first {
                return Err(format!(
                    "a row segment holds {} samples, but the kernel holds {}",
                    counts[first], self.capacity
                ));
            }
            let bytes: Vec<u8> = bases.iter().flat_map(|b| b.to_le_bytes()).collect();
            gpu.queue.write_buffer(&aa.rows, 0, &bytes);
            self.dispatch_with(gpu, &self.pipeline, g.words(), [(end - first) as u32, k, first as u32, width])?;
            hits.extend(self.read_bytes(gpu, base)?.chunks_exact(16).map(hit));
            first = end;
        }
        Ok(hits)
    }

    /// The samples of the AA `window` by random access: one invocation per
    /// scan grid point, in runs of the kernel's slots, each read back and
    /// compacted in slot order. The same list as [`Kernel::run_aa`].
    pub fn run_aa_grid(&self, gpu: &Gpu, window: &AaWindow) -> Result<Vec<AaHit>, String> {
        let (aa, g) = self.aa_job(window)?;
        let [k, rows] = g.scan_size();
        let total = u64::from(k) * u64::from(rows);
        let mut hits = Vec::new();
        let mut at = 0u64;
        while at < total {
            let n = (total - at).min(u64::from(self.capacity)) as u32;
            let (row0, col0) = ((at / u64::from(k)) as u32, (at % u64::from(k)) as u32);
            self.dispatch_with(gpu, &aa.grid, g.words(), [n, k, row0, col0])?;
            hits.extend(self.read_bytes(gpu, n)?.chunks_exact(16).filter(|c| c[..4] != MISS.to_le_bytes()).map(hit));
            at += u64::from(n);
        }
        Ok(hits)
    }

    /// The AA passes and the window's GPU form, or why there are none.
    fn aa_job(&self, window: &AaWindow) -> Result<(&AaPasses, bluegrid::aa::gpu::GpuAaWindow), String> {
        let aa = self.aa.as_ref().ok_or("this kernel is not an AA pattern's")?;
        let g = window.gpu().ok_or(format!(
            "this window has no GPU form (a side above {} grid steps)",
            bluegrid::aa::gpu::GPU_MAX_SIDE
        ))?;
        Ok((aa, g))
    }

    fn dispatch(&self, gpu: &Gpu, head: [u32; 8], n: u32, k: u32, mul: u32) -> Result<(), String> {
        if n > self.capacity {
            return Err(format!("{n} points, but the kernel holds {}", self.capacity));
        }
        self.dispatch_with(gpu, &self.pipeline, head, [n, k, mul, 0])
    }

    /// Runs `pipeline` on n invocations; the job is `head`, n, k, the
    /// stride, `mul` (AA: the first row) and `col0` (AA: the first column
    /// or segment width; ldbn-hashed: the seed).
    fn dispatch_with(
        &self,
        gpu: &Gpu,
        pipeline: &wgpu::ComputePipeline,
        head: [u32; 8],
        [n, k, mul, col0]: [u32; 4],
    ) -> Result<(), String> {
        let groups = n.div_ceil(GROUP).clamp(1, MAX_GROUPS);
        let mut job = [0u32; JOB_WORDS];
        job[..8].copy_from_slice(&head);
        job[8..13].copy_from_slice(&[n, k, groups * GROUP, mul, col0]);
        let bytes: Vec<u8> = job.iter().flat_map(|w| w.to_le_bytes()).collect();
        gpu.scoped("the kernel failed", || {
            gpu.queue.write_buffer(&self.job, 0, &bytes);
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &self.bind, &[]);
                pass.dispatch_workgroups(groups, 1, 1);
            }
            gpu.queue.submit([enc.finish()]);
        })?;
        gpu.device.poll(wgpu::PollType::Wait).map_err(|e| format!("the GPU did not finish: {e}"))?;
        Ok(())
    }

    /// The first `n` points of the last run, copied back from the device.
    pub fn read(&self, gpu: &Gpu, n: u32) -> Result<Vec<[f32; 2]>, String> {
        if self.kind == Kind::Aa {
            return Err("an AA kernel's slots are read by run_aa".into());
        }
        Ok(self
            .read_bytes(gpu, n)?
            .chunks_exact(8)
            .map(|c| {
                let f = |k: usize| f32::from_le_bytes([c[k], c[k + 1], c[k + 2], c[k + 3]]);
                [f(0), f(4)]
            })
            .collect())
    }

    /// The first `n` slots of the last run, as bytes.
    fn read_bytes(&self, gpu: &Gpu, n: u32) -> Result<Vec<u8>, String> {
        read_back(gpu, &self.out, &self.read, u64::from(n.min(self.capacity)) * self.kind.slot_bytes())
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
