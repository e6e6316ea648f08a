struct Job {
HEAD
    n: u32,
    k: u32,
    stride: u32,
    mul: u32,
    seed: u32,
}
@group(0) @binding(1) var<uniform> job: Job;
@group(0) @binding(2) var<storage, read_write> points_out: array<vec2<f32>>;

@compute @workgroup_size(64)
fn points(@builtin(global_invocation_id) gid: vec3<u32>) {
    var q = gid.x;
    loop {
        if q >= job.n {
            break;
        }
        let r = q * job.mul;
        points_out[q] = POINT;
        q += job.stride;
    }
}
