//! The pixel sampler from C: one call that rebuilds the sampler each time,
//! the handle made once, and Rust's own call, in one criterion run.

use bluegrid::ldbn::BALANCED;
use bluegrid::pixel::PixelSampler;
use bluegrid_c::*;
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

const CALLS: u32 = 1024;

fn pixel(c: &mut Criterion) {
    let mut g = c.benchmark_group("pixel_sample_2d_1920x1080_16spp");
    g.throughput(Throughput::Elements(CALLS as u64));
    let pixel_of = |k: u32| {
        let q = k.wrapping_mul(0x9e37_79b9);
        ([q % 1920, (q >> 16) % 1080], k % 16)
    };
    g.bench_function("c_one_call_rebuilds", |b| {
        b.iter(|| {
            let mut out = [0.0f32; 2];
            for k in 0..CALLS {
                let ([x, y], i) = pixel_of(k);
                let s = unsafe { bluegrid_pixel_sample_2d(0, 1920, 1080, 16, 1, 0, x, y, i, 1, out.as_mut_ptr()) };
                black_box((s, out));
            }
        })
    });
    let mut h = BluegridPixelSampler::default();
    assert_eq!(unsafe { bluegrid_pixel_sampler_init(&mut h, 0, 1920, 1080, 16, 1, 0) }, BluegridStatus::Ok);
    g.bench_function("c_handle", |b| {
        b.iter(|| {
            let mut out = [0.0f32; 2];
            for k in 0..CALLS {
                let ([x, y], i) = pixel_of(k);
                let s = unsafe { bluegrid_pixel_sampler_sample_2d(black_box(&h), x, y, i, 1, out.as_mut_ptr()) };
                black_box((s, out));
            }
        })
    });
    let s = PixelSampler::new(&BALANCED, [1920, 1080], 16, 1).unwrap();
    g.bench_function("rust", |b| {
        b.iter(|| {
            for k in 0..CALLS {
                let (p, i) = pixel_of(k);
                black_box(black_box(&s).sample_2d(p, i, 1).unwrap_or_default());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, pixel);
criterion_main!(benches);
