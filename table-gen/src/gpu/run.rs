//! The WGSL samplers (LDBN, ART progressive) run through wgpu (Vulkan) on the first adapter:
//! `table-gen gpu-points`, the GPU-vs-CPU tests and the GPU benchmark.
//!
//! Every failure (no adapter, a shader that does not compile, a buffer
//! that cannot be made) is an error in one line, never a panic: wgpu's
//! errors are caught with error scopes.

use super::{wgsl, Source};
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

const GROUP: u32 = 64;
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

/// The compiled sampler of one LDBN profile or of ART's progressive
/// sampling, with buffers for up to `capacity` points.
pub struct Kernel {
    kind: Kind,
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
    _table: wgpu::Buffer,
    job: wgpu::Buffer,
    out: wgpu::Buffer,
    read: wgpu::Buffer,
    capacity: u32,
}

impl Kernel {
    /// Compiles `sampler`'s module (one of [`wgsl::SAMPLERS`], validated
    /// by naga first) with its kernel and makes its buffers.
    pub fn new(gpu: &Gpu, sampler: &str, capacity: u32) -> Result<Kernel, String> {
        let profile = sampler;
        let kind = match sampler {
            "art" => Kind::ArtUniform,
            "art-progressive" => Kind::ArtProgressive,
            _ => Kind::Ldbn,
        };
        let mut source = wgsl::module(profile, wgsl::Binding::default(), &format!("table-gen gpu-points {profile}"))?;
        let table = wgsl::table_bytes(profile)?;
        source.push_str(&match kind {
            Kind::Ldbn => kernel("    window: LdbnWindow,", "ldbn_point(job.window, r % job.k, r / job.k)"),
            Kind::ArtUniform => kernel("    window: ArtWindow,", "art_uniform(job.window, r % job.k, r / job.k)"),
            Kind::ArtProgressive => kernel(
                "    tile: vec2<u32>,\n    unused: vec2<u32>,\n    unused4: vec4<u32>,",
                "art_progressive(job.tile, r)",
            ),
        });
        wgsl::validate(&source)?;
        let bytes = u64::from(capacity.max(1)) * 8;
        let max = u64::from(gpu.device.limits().max_storage_buffer_binding_size);
        if bytes > max {
            return Err(format!("{capacity} points need {bytes} bytes; {} binds at most {max}", gpu.info.name));
        }
        let d = &gpu.device;
        gpu.scoped("the kernel does not compile", || {
            let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(profile),
                source: wgpu::ShaderSource::Wgsl(Cow::Owned(source)),
            });
            d.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(profile),
                layout: None,
                module: &module,
                entry_point: Some("points"),
                compilation_options: Default::default(),
                cache: None,
            })
        })
        .and_then(|pipeline| {
            gpu.scoped("the point buffers cannot be made", || {
                let buffer = |label, size, usage| {
                    d.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(label),
                        size,
                        usage,
                        mapped_at_creation: false,
                    })
                };
                let words =
                    buffer("table", table.len() as u64, wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST);
                gpu.queue.write_buffer(&words, 0, &table);
                let job = buffer("job", 48, wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST);
                let out = buffer("points", bytes, wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
                let read = buffer("readback", bytes, wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
                let bind = d.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: None,
                    layout: &pipeline.get_bind_group_layout(0),
                    entries: &[
                        wgpu::BindGroupEntry { binding: 0, resource: words.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 1, resource: job.as_entire_binding() },
                        wgpu::BindGroupEntry { binding: 2, resource: out.as_entire_binding() },
                    ],
                });
                Kernel { kind, pipeline, bind, _table: words, job, out, read, capacity }
            })
        })
    }

    /// Computes points 0..n of the LDBN `window` into the device buffer
    /// and waits for the GPU: point q is point (r mod k, r div k) of the
    /// window, with r = q·`mul` (wrapping) and k its width.
    pub fn run(&self, gpu: &Gpu, window: &Window, n: u32, mul: u32) -> Result<(), String> {
        if self.kind != Kind::Ldbn {
            return Err("this kernel samples ART tiles, not LDBN windows".into());
        }
        let g = window
            .gpu()
            .ok_or("this window has no GPU form (shifted, or a side of 2^24 or more that is not a power of two)")?;
        self.dispatch(gpu, g.words(), n, window.size()[0], mul)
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

    fn dispatch(&self, gpu: &Gpu, head: [u32; 8], n: u32, k: u32, mul: u32) -> Result<(), String> {
        if n > self.capacity {
            return Err(format!("{n} points, but the kernel holds {}", self.capacity));
        }
        let groups = n.div_ceil(GROUP).clamp(1, MAX_GROUPS);
        let mut job = [0u32; 12];
        job[..8].copy_from_slice(&head);
        job[8..].copy_from_slice(&[n, k, groups * GROUP, mul]);
        let bytes: Vec<u8> = job.iter().flat_map(|w| w.to_le_bytes()).collect();
        gpu.scoped("the kernel failed", || {
            gpu.queue.write_buffer(&self.job, 0, &bytes);
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.pipeline);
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
        let n = n.min(self.capacity);
        let bytes = u64::from(n) * 8;
        if bytes == 0 {
            return Ok(Vec::new());
        }
        gpu.scoped("the points cannot be read back", || {
            let mut enc = gpu.device.create_command_encoder(&Default::default());
            enc.copy_buffer_to_buffer(&self.out, 0, &self.read, 0, bytes);
            gpu.queue.submit([enc.finish()]);
        })?;
        let slice = self.read.slice(..bytes);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        gpu.device.poll(wgpu::PollType::Wait).map_err(|e| format!("the GPU did not finish: {e}"))?;
        rx.recv().map_err(|e| e.to_string())?.map_err(|e| format!("the points cannot be mapped: {e}"))?;
        let points = {
            let data = slice.get_mapped_range();
            data.chunks_exact(8)
                .map(|c| {
                    let f = |k: usize| f32::from_le_bytes([c[k], c[k + 1], c[k + 2], c[k + 3]]);
                    [f(0), f(4)]
                })
                .collect()
        };
        self.read.unmap();
        Ok(points)
    }
}

/// Which kernel a [`Kernel`] runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Ldbn,
    ArtUniform,
    ArtProgressive,
}

/// Points 0..n of `sampler` from `source` on the GPU, and the adapter.
pub fn points(sampler: &str, source: Source, n: u32) -> Result<(Vec<[f32; 2]>, Gpu), String> {
    let gpu = Gpu::new()?;
    let kernel = Kernel::new(&gpu, sampler, n)?;
    match source {
        Source::Window(w) => kernel.run(&gpu, &w, n, 1)?,
        Source::Tile(t) => kernel.run_art(&gpu, t, n, 1)?,
        Source::ArtWindow(w) => kernel.run_art_uniform(&gpu, &w, n, 1)?,
    }
    Ok((kernel.read(&gpu, n)?, gpu))
}
