//! Sensor noise estimated from the data itself.

/// Standard deviation of white measurement noise on a sampled signal, from its
/// second differences (which cancel the smooth signal). The largest 2 % are
/// trimmed so transients do not count as noise; the factor undoes the trimming
/// bias for Gaussian noise. A plain MAD would fail on quantised signals, whose
/// second differences are mostly exactly zero.
pub fn white_noise_sigma(x: &[f64]) -> f64 {
    let mut d2: Vec<f64> = x.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).powi(2)).collect();
    if d2.is_empty() {
        return 0.0;
    }
    d2.sort_by(f64::total_cmp);
    let keep = ((d2.len() as f64) * 0.98).ceil() as usize;
    let mean = d2[..keep].iter().sum::<f64>() / keep as f64;
    // E[z^2 | |z| < 2.326] = 0.873 for a standard normal z.
    (mean / 0.873 / 6.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    #[test]
    fn recovers_sigma_under_a_smooth_signal() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let noise = Normal::new(0.0, 0.15e5).unwrap();
        let x: Vec<f64> = (0..12000).map(|k| 1e7 + 3e6 * (k as f64 * 1e-3).sin() + noise.sample(&mut rng)).collect();
        let s = white_noise_sigma(&x);
        assert!((s / 0.15e5 - 1.0).abs() < 0.05, "sigma {s}");
    }

    #[test]
    fn quantised_signal_gives_its_total_noise() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let q = 2.0 * std::f64::consts::PI / 65536.0;
        let noise = Normal::new(0.0, 2e-5).unwrap();
        let x: Vec<f64> = (0..12000).map(|k| ((0.3 * (k as f64 * 1e-3).sin() + noise.sample(&mut rng)) / q).round() * q).collect();
        let expected = (4e-10 + q * q / 12.0).sqrt();
        let s = white_noise_sigma(&x);
        assert!((s / expected - 1.0).abs() < 0.15, "sigma {s} vs {expected}");
    }
}
