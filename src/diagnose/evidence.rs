//! The evidence rule: when a fitted model with more effects is better than one with fewer,
//! when a model leaves nothing but noise, and the 95 % interval of a fitted parameter. One rule for every
//! bench; a bench sets its thresholds (`Rule`), calibrated on its generated recordings.

/// Chi-squares (residuals in units of their noise) of one model on the two parts.
#[derive(Debug, Clone, Copy)]
pub struct Chi2 {
    pub train: f64,
    pub n_train: usize,
    pub heldout: f64,
    pub n_heldout: usize,
}

impl Chi2 {
    /// Chi-square per value on the fitted and on the held-out part (white noise: 1).
    pub fn per_value(&self) -> [f64; 2] {
        [self.train / self.n_train as f64, self.heldout / self.n_heldout as f64]
    }
}

/// What the held-out chi-square must fall by at least a fraction of.
#[derive(Debug, Clone, Copy)]
pub enum Reference {
    /// The baseline's held-out chi-square in excess of the noise (its number of values).
    Excess,
    /// The baseline's whole held-out chi-square.
    Total,
}

/// How candidates are ranked, best first.
#[derive(Debug, Clone, Copy)]
pub enum Rank {
    HeldoutDelta,
    DeltaBic,
}

/// The thresholds of the evidence rule.
#[derive(Debug, Clone, Copy)]
pub struct Rule {
    /// Delta BIC a candidate must stay below.
    pub max_delta_bic: f64,
    /// The held-out chi-square must fall by more than `heldout_gain` of `reference`
    /// and by more than `min_heldout_drop`.
    pub heldout_gain: f64,
    pub reference: Reference,
    pub min_heldout_drop: f64,
    /// Divide chi-square changes by the misfit that no candidate removes (the best model's
    /// chi-square per value, at least 1), so unexplained structure weakens all evidence alike.
    pub misfit_inflation: bool,
    /// A model explains the recording when its chi-square per value is below these on the
    /// fitted and the held-out part; without them every significant candidate does.
    pub explained: Option<[f64; 2]>,
    /// A model explains the recording only where, besides, every signal's held-out chi-square
    /// per value lies within this many standard deviations of its noise-only distribution
    /// (`noise_bound`): a remainder significantly above the noise is not "nothing but noise",
    /// however small per value.
    pub remainder_z: Option<f64>,
    /// Another set of effects that explains the recording is an alternative to the verdict's
    /// when its delta BIC is within this of the verdict's (without: whenever it explains).
    pub ambiguous_within: Option<f64>,
    pub rank: Rank,
}

/// The evidence for one candidate against the baseline.
#[derive(Debug, Clone, Copy)]
pub struct Evidence {
    pub delta_aic: f64,
    pub delta_bic: f64,
    /// Held-out chi-square change (negative: better than the baseline).
    pub heldout_delta: f64,
    pub heldout_ratio: f64,
    pub chi2_per_value: [f64; 2],
    pub significant: bool,
    pub explains: bool,
}

impl Rule {
    /// The thresholds every bench starts from: delta BIC below -10 and the held-out chi-square
    /// down by 20 % of the baseline's excess over noise; a bench overrides what its
    /// calibration needs.
    pub const DEFAULT: Rule = Rule {
        max_delta_bic: -10.0,
        heldout_gain: 0.2,
        reference: Reference::Excess,
        min_heldout_drop: 0.0,
        misfit_inflation: false,
        explained: None,
        remainder_z: None,
        ambiguous_within: None,
        rank: Rank::HeldoutDelta,
    };

    /// A model with these chi-squares per value (fitted, held out) leaves nothing but noise.
    pub fn explains(&self, chi2_per_value: [f64; 2]) -> bool {
        self.explained.is_none_or(|[train, heldout]| chi2_per_value[0] < train && chi2_per_value[1] < heldout)
    }

    /// Misfit factor on chi-square changes, from the best fit among all models.
    pub fn misfit(&self, best_train_chi2_per_value: f64) -> f64 {
        if self.misfit_inflation { best_train_chi2_per_value.max(1.0) } else { 1.0 }
    }

    /// Evidence of a candidate with `k` parameters.
    pub fn weigh(&self, candidate: Chi2, baseline: Chi2, k: usize, misfit: f64) -> Evidence {
        let k = k as f64;
        let delta_chi2 = (candidate.train - baseline.train) / misfit;
        let delta_bic = delta_chi2 + k * (baseline.n_train as f64).ln();
        let heldout_delta = candidate.heldout - baseline.heldout;
        let reference = match self.reference {
            Reference::Excess => (baseline.heldout - candidate.n_heldout as f64).max(0.0),
            Reference::Total => baseline.heldout,
        };
        let significant = delta_bic < self.max_delta_bic && -heldout_delta > self.heldout_gain * reference && -heldout_delta > self.min_heldout_drop;
        Evidence {
            delta_aic: delta_chi2 + 2.0 * k,
            delta_bic,
            heldout_delta,
            heldout_ratio: candidate.heldout / baseline.heldout,
            chi2_per_value: candidate.per_value(),
            significant,
            explains: self.explains(candidate.per_value()),
        }
    }

    /// Sort key of a candidate: lower ranks first.
    pub fn rank_key(&self, e: &Evidence) -> f64 {
        match self.rank {
            Rank::HeldoutDelta => e.heldout_delta,
            Rank::DeltaBic => e.delta_bic,
        }
    }
}

/// The chi-square per value a signal's remainder of `values` residuals stays below, at `z`
/// standard deviations of its noise-only distribution, when it is sensor noise alone. Noise
/// of lag-1 autocorrelation `rho` (AR(1): its squares correlate as rho^2k) leaves a chi-square
/// per value of mean 1 and variance 2/n_eff, n_eff = values (1 - rho^2)/(1 + rho^2); the
/// noise's sigma, estimated from `sigma_samples` second differences, adds a relative variance
/// of about 3.9/sigma_samples to the ratio (squared second differences of white noise
/// correlate at lags 1 and 2 as 4/9 and 1/36: 2 (1 + 2 (16/36 + 1/36)) = 3.9). A systematic
/// remainder raises rho only as its share of the chi-square: 1.24 per value leaves rho near 0.2.
pub fn noise_bound(values: usize, rho: f64, sigma_samples: usize, z: f64) -> f64 {
    let rho2 = rho.clamp(-0.999, 0.999).powi(2);
    let n_eff = (values.max(1) as f64 * (1.0 - rho2) / (1.0 + rho2)).max(1.0);
    1.0 + z * (2.0 / n_eff + SIGMA_ESTIMATE_VARIANCE / sigma_samples.max(1) as f64).sqrt()
}

/// Relative variance of the squared-second-difference estimate of a noise variance, times its
/// number of samples (white Gaussian noise).
const SIGMA_ESTIMATE_VARIANCE: f64 = 3.9;

/// Per signal: lag-1 autocorrelation and mean square of the standardized residuals.
#[derive(Debug, Clone)]
pub struct Whiteness {
    pub rho: Vec<f64>,
    pub mean_square: Vec<f64>,
}

impl Whiteness {
    /// Of `blocks` of residuals that interleave `signals` signals sample by sample; the mean
    /// is taken out per block (a window's offset is not correlation).
    pub fn of(blocks: &[Vec<f64>], signals: usize) -> Whiteness {
        let (mut num, mut den, mut sq, mut count) = (vec![0.0; signals], vec![0.0; signals], vec![0.0; signals], vec![0usize; signals]);
        for r in blocks {
            for s in 0..signals {
                let series: Vec<f64> = r.iter().skip(s).step_by(signals).copied().collect();
                let m = series.iter().sum::<f64>() / series.len().max(1) as f64;
                num[s] += series.windows(2).map(|w| (w[1] - m) * (w[0] - m)).sum::<f64>();
                den[s] += series.iter().map(|x| (x - m) * (x - m)).sum::<f64>();
                sq[s] += series.iter().map(|x| x * x).sum::<f64>();
                count[s] += series.len();
            }
        }
        Whiteness {
            rho: (0..signals).map(|s| if den[s] > 0.0 { num[s] / den[s] } else { 0.0 }).collect(),
            mean_square: (0..signals).map(|s| sq[s] / count[s].max(1) as f64).collect(),
        }
    }

    /// Lag-1 autocorrelation pooled over the signals (0 for white residuals).
    pub fn pooled_rho(&self) -> f64 {
        self.rho.iter().sum::<f64>() / self.rho.len() as f64
    }

    /// Factor on a covariance for residuals that are not white unit noise: the variance above 1
    /// times (1 + rho)/(1 - rho). The worst signal counts, because a parameter's information
    /// may come from that one alone.
    pub fn inflation(&self) -> f64 {
        let variance = self.mean_square.iter().fold(1.0f64, |a, &b| a.max(b));
        let correlation = self.rho.iter().fold(1.0f64, |a, &r| a.max((1.0 + r) / (1.0 - r).max(1e-3)));
        variance * correlation
    }
}

/// 95 % interval of a fitted value: the wider of the model-based variance times the
/// whiteness inflation and the cluster-robust variance.
pub fn interval(value: f64, variance: f64, robust_variance: f64, inflation: f64) -> [f64; 2] {
    let sd = (variance * inflation).max(robust_variance).sqrt();
    [value - 1.96 * sd, value + 1.96 * sd]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rig's thresholds; variants below switch on the valve bench's extras.
    const RULE: Rule = <crate::diagnose::rig::Rig<'static> as crate::diagnose::pipeline::Bench>::RULE;

    fn chi2(train: f64, heldout: f64) -> Chi2 {
        Chi2 { train, n_train: 1000, heldout, n_heldout: 500 }
    }

    #[test]
    fn delta_bic_penalises_each_parameter_by_ln_n() {
        let e = RULE.weigh(chi2(900.0, 500.0), chi2(1000.0, 600.0), 2, 1.0);
        assert!((e.delta_bic - (-100.0 + 2.0 * 1000f64.ln())).abs() < 1e-12);
        assert!((e.delta_aic - (-96.0)).abs() < 1e-12);
        assert_eq!(e.heldout_delta, -100.0);
    }

    #[test]
    fn significance_needs_every_threshold() {
        let baseline = chi2(2000.0, 1500.0);
        assert!(RULE.weigh(chi2(1000.0, 600.0), baseline, 1, 1.0).significant);
        // delta BIC not low enough
        assert!(!RULE.weigh(chi2(1995.0, 600.0), baseline, 1, 1.0).significant);
        // held-out drop below 20 % of the baseline's excess over noise (1000)
        assert!(!RULE.weigh(chi2(1000.0, 1350.0), baseline, 1, 1.0).significant);
        // held-out drop below the absolute floor, though 20 % of a small excess
        assert!(!RULE.weigh(chi2(1000.0, 505.0), chi2(2000.0, 520.0), 1, 1.0).significant);
        // the misfit inflation shrinks the chi-square change
        let inflated = Rule { misfit_inflation: true, ..RULE };
        assert!(!inflated.weigh(chi2(1900.0, 600.0), baseline, 1, inflated.misfit(20.0)).significant);
        assert_eq!(RULE.misfit(20.0), 1.0);
    }

    #[test]
    fn explaining_needs_both_parts_near_noise() {
        let strict = Rule { explained: Some([1.1, 1.5]), ..RULE };
        assert!(strict.explains([1.05, 1.4]));
        assert!(!strict.explains([1.2, 1.0]));
        assert!(!strict.explains([1.0, 1.6]));
        assert!(Rule::DEFAULT.explains([100.0, 100.0]));
        let good = RULE.weigh(chi2(1000.0, 520.0), chi2(2000.0, 1500.0), 1, 1.0);
        assert!(good.significant && good.explains);
        let leaves_a_mismatch = RULE.weigh(chi2(1600.0, 1200.0), chi2(4000.0, 3000.0), 1, 1.0);
        assert!(leaves_a_mismatch.significant && !leaves_a_mismatch.explains);
    }

    #[test]
    fn noise_bound_narrows_with_values_and_widens_with_correlation() {
        // 4000 white values, sigma from 12000: 1 + 4 sqrt(2/4000 + 3.9/12000) = 1.115.
        let white = noise_bound(4000, 0.0, 12000, 4.0);
        assert!((white - 1.0 - 4.0 * (2.0f64 / 4000.0 + 3.9 / 12000.0).sqrt()).abs() < 1e-12);
        assert!(noise_bound(40000, 0.0, 120000, 4.0) < white);
        assert!(noise_bound(4000, 0.8, 12000, 4.0) > white);
        // The case: 1.24 per value at thousands of held-out values is not noise.
        assert!(1.24 > noise_bound(4000, 0.2, 12000, 4.0));
        // White noise's chi-square per value over 4000 values: its spread is sqrt(2/4000).
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let normal = rand_distr::Normal::<f64>::new(0.0, 1.0).unwrap();
        use rand::SeedableRng;
        use rand_distr::Distribution;
        let exceed = (0..200).filter(|_| (0..4000).map(|_| normal.sample(&mut rng).powi(2)).sum::<f64>() / 4000.0 > noise_bound(4000, 0.0, usize::MAX, 3.0)).count();
        assert!(exceed <= 2, "{exceed} of 200 noise-only remainders above the 3-sigma bound");
    }

    #[test]
    fn ranking_follows_the_rule() {
        let baseline = chi2(2000.0, 1500.0);
        let a = RULE.weigh(chi2(1000.0, 900.0), baseline, 1, 1.0);
        let b = RULE.weigh(chi2(1500.0, 600.0), baseline, 1, 1.0);
        assert!(RULE.rank_key(&b) < RULE.rank_key(&a));
        let by_bic = Rule { rank: Rank::DeltaBic, ..RULE };
        assert!(by_bic.rank_key(&a) < by_bic.rank_key(&b));
    }

    #[test]
    fn whiteness_and_interval() {
        // Alternating residuals of one signal: rho near -1, no inflation below 1; a random walk-like
        // pair of signals: the correlated one sets the inflation.
        let alternating: Vec<f64> = (0..100).map(|k| if k % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let w = Whiteness::of(&[alternating], 1);
        assert!(w.rho[0] < -0.95 && w.inflation() == 1.0);
        let smooth: Vec<f64> = (0..200).flat_map(|k| [((k / 20) % 2) as f64 * 2.0 - 1.0, 0.0]).collect();
        let w = Whiteness::of(&[smooth], 2);
        assert!(w.rho[0] > 0.8 && w.rho[1] == 0.0);
        assert!((w.inflation() - (1.0 + w.rho[0]) / (1.0 - w.rho[0])).abs() < 1e-12);
        let [lo, hi] = interval(1.0, 0.01, 0.0, 4.0);
        assert!((lo - (1.0 - 1.96 * 0.2)).abs() < 1e-12 && (hi - (1.0 + 1.96 * 0.2)).abs() < 1e-12);
        assert_eq!(interval(1.0, 0.01, 1.0, 4.0), [1.0 - 1.96, 1.0 + 1.96]);
    }
}
