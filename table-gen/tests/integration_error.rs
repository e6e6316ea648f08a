//! Error-vs-N slopes the thesis and the literature predict for the disk.

use table_gen::analysis::integration::{error_study, Integrand};
use table_gen::analysis::peers;

#[test]
fn white_noise_variance_decays_as_one_over_n() {
    let (_, slope) = error_study(peers::white, &[64, 256, 1024, 4096], 256, Integrand::Disk);
    assert!((slope + 1.0).abs() < 0.15, "white noise slope {slope}");
}

#[test]
fn jittered_variance_decays_as_n_to_the_minus_one_and_a_half() {
    let gen = |n, s| peers::jitter(n, s).unwrap();
    let (_, slope) = error_study(gen, &[64, 256, 1024, 4096], 256, Integrand::Disk);
    assert!((slope + 1.5).abs() < 0.15, "jittered slope {slope}");
}

#[test]
fn error_study_is_bit_reproducible() {
    let run = || error_study(peers::white, &[64, 256], 64, Integrand::Gaussian);
    let (a, sa) = run();
    let (b, sb) = run();
    assert_eq!(sa.to_bits(), sb.to_bits());
    assert!(a.iter().zip(&b).all(|(x, y)| x.mse.to_bits() == y.mse.to_bits()));
}
