//! Draws 1,024 LDBN points beside 1,024 white-noise points, the picture a
//! new user wants first: `cargo run --release --example ldbn_vs_white`.
//! Writes `out/ldbn-vs-white.png` (left: LDBN, right: white noise).

mod common;

use bluegrid::ldbn::{Window, PUSHPULL};
use rand::{Rng, SeedableRng};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let window = Window::random(1, [32, 32])?;
    let mut ldbn = vec![[0.0f32; 2]; 1024];
    PUSHPULL.fill(&window, &mut ldbn)?;
    let mut rng = rand::rngs::SmallRng::seed_from_u64(1);
    let white: Vec<[f32; 2]> = (0..1024).map(|_| [rng.random(), rng.random()]).collect();

    let mut img = common::Panels::new(2, 512);
    for p in &ldbn {
        img.dot(0, p[0], p[1]);
    }
    for p in &white {
        img.dot(1, p[0], p[1]);
    }
    img.save("out/ldbn-vs-white.png")?;
    println!("wrote out/ldbn-vs-white.png (left: LDBN ldbn-pushpull, right: white noise)");
    Ok(())
}
