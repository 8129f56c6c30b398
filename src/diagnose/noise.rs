//! Sensor noise estimated from the data itself.

/// Standard deviation of white measurement noise on a sampled signal, from its
/// second differences (which cancel the smooth signal). The largest 2 % are
/// trimmed so transients do not count as noise; the factor undoes the trimming
/// bias for Gaussian noise. A plain MAD would fail on quantised signals, whose
/// second differences are mostly exactly zero.
pub fn white_noise_sigma(x: &[f64]) -> f64 {
    trimmed_sigma(x.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).powi(2)).collect())
}

/// [`white_noise_sigma`] of a signal sampled at its own `time`s (`uniform`: every step the
/// mean one, as [`white_noise_sigma`] takes them): each sample against the line through its
/// neighbours, which cancels the smooth signal at any spacing, scaled to the variance a
/// second difference has (6 sigma^2 for equal steps).
pub fn white_noise_sigma_at(time: &[f64], x: &[f64], uniform: bool) -> f64 {
    if uniform {
        return white_noise_sigma(x);
    }
    let scaled = (1..x.len().saturating_sub(1)).map(|k| {
        let (before, after) = (time[k] - time[k - 1], time[k + 1] - time[k]);
        let (a, b) = (after / (before + after), before / (before + after));
        let residual = x[k] - a * x[k - 1] - b * x[k + 1];
        6.0 * residual * residual / (1.0 + a * a + b * b)
    });
    trimmed_sigma(scaled.collect())
}

/// Sigma from squared second differences (each of variance 6 sigma^2 for white noise), the
/// largest 2 % trimmed.
fn trimmed_sigma(mut d2: Vec<f64>) -> f64 {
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
    fn recovers_sigma_at_irregular_times() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let noise = Normal::new(0.0, 0.15e5).unwrap();
        // Steps of 0.6-1.4 ms: second differences would see the slope of the signal.
        let time: Vec<f64> = (0..12000).map(|k| k as f64 * 1e-3 + if k % 3 == 0 { 4e-4 } else { -1e-4 }).collect();
        let x: Vec<f64> = time.iter().map(|t| 1e7 + 3e6 * (30.0 * t).sin() + noise.sample(&mut rng)).collect();
        let s = white_noise_sigma_at(&time, &x, false);
        assert!((s / 0.15e5 - 1.0).abs() < 0.05, "sigma {s}");
        assert!(white_noise_sigma(&x) > 1.5 * s, "the uniform estimate is biased here, or the test shows nothing");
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
