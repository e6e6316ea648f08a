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
