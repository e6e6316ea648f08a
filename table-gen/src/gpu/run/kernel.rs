//! A compiled sampler kernel and its buffers: one dispatch per batch, the AA passes, read-back.

use super::*;

mod dispatch;

/// The compiled sampler of one LDBN profile, of ART's uniform or
/// progressive sampling or of an AA pattern, with buffers for up to
/// `capacity` points (for AA, scan slots).
pub struct Kernel {
    pub(super) kind: Kind,
    pub(super) pipeline: wgpu::ComputePipeline,
    pub(super) bind: wgpu::BindGroup,
    pub(super) _table: wgpu::Buffer,
    pub(super) job: wgpu::Buffer,
    pub(super) out: wgpu::Buffer,
    pub(super) read: wgpu::Buffer,
    pub(super) capacity: u32,
    /// AA's other passes and its per-row buffer.
    pub(super) aa: Option<AaPasses>,
}

/// The AA kernel's count and random-access passes, and the per-segment
/// counts (then first slots) with their readback.
pub(super) struct AaPasses {
    pub(super) counts: wgpu::ComputePipeline,
    pub(super) grid: wgpu::ComputePipeline,
    pub(super) rows: wgpu::Buffer,
    pub(super) rows_read: wgpu::Buffer,
}

/// Row segments an AA row walk makes at most: about 2²⁰, the segments
/// being at least [`AA_MIN_SEGMENT`] columns and at least 1/2²⁰ of the scan
/// grid; one more per row for the rounding.
pub(super) const AA_SEGMENTS: u64 = (1 << 20) + bluegrid::aa::gpu::GPU_MAX_SIDE + 2 * bluegrid::aa::MAX_MARGIN as u64;

/// The shortest row segment: many more walks than rows (3,000 rows at 2²⁰
/// points), each of a few set points (t·64 ≈ 20).
pub(super) const AA_MIN_SEGMENT: u64 = 64;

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
}
