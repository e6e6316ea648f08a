//! Running a kernel: a window, a tile or an AA window per dispatch, and reading its points back.

use super::*;

impl Kernel {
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

    pub(super) fn run_window(&self, gpu: &Gpu, window: &Window, n: u32, mul: u32, seed: u32) -> Result<(), String> {
        let g = window
            .gpu()
            .ok_or("this window has no GPU form (shifted, or a side above 2^24 strata, which f32 cannot resolve)")?;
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
    pub(super) fn aa_job(&self, window: &AaWindow) -> Result<(&AaPasses, bluegrid::aa::gpu::GpuAaWindow), String> {
        let aa = self.aa.as_ref().ok_or("this kernel is not an AA pattern's")?;
        let g = window.gpu().ok_or(format!(
            "this window has no GPU form (a side above {} grid steps)",
            bluegrid::aa::gpu::GPU_MAX_SIDE
        ))?;
        Ok((aa, g))
    }

    pub(super) fn dispatch(&self, gpu: &Gpu, head: [u32; 8], n: u32, k: u32, mul: u32) -> Result<(), String> {
        if n > self.capacity {
            return Err(format!("{n} points, but the kernel holds {}", self.capacity));
        }
        self.dispatch_with(gpu, &self.pipeline, head, [n, k, mul, 0])
    }

    /// Runs `pipeline` on n invocations; the job is `head`, n, k, the
    /// stride, `mul` (AA: the first row) and `col0` (AA: the first column
    /// or segment width; ldbn-hashed: the seed).
    pub(super) fn dispatch_with(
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
    pub(super) fn read_bytes(&self, gpu: &Gpu, n: u32) -> Result<Vec<u8>, String> {
        read_back(gpu, &self.out, &self.read, u64::from(n.min(self.capacity)) * self.kind.slot_bytes())
    }
}
