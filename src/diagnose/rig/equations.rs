//! Where a joint rig's mismatch is, and in which equation: equation-level residuals computed
//! from the measured signals (the momentum balance: torque on the rotary joint, force on the
//! linear one; chamber A and B continuity), each compared with the part of it that sensor
//! noise explains; spans that exceed it are reported with the equation and the operating
//! regime. Written once over `RigJoint`: a joint gives its rates, inertia, chamber volumes
//! and regime words.

use super::model;
use super::{JointRig, MismatchWindow, RigJoint};
use crate::diagnose::locate::spans;
use crate::joints::flow_rotary::FlowJointParams as Params;
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

/// Half-width of the smoothing kernel, in samples (25 = 50 ms at 1 kHz).
const HALF_WIDTH: usize = 25;
/// Half-width of the velocity estimate fed to the model's right-hand side.
const VELOCITY_HALF_WIDTH: usize = 1;
/// Equation residuals beyond this many noise sigmas count as exceeding (attribution, plots).
pub const THRESHOLD: f64 = 4.0;
/// A span is flagged where the 50 ms RMS of a prediction error exceeds this many sigmas
/// (white noise: 1 +- 0.1).
const PREDICTION_THRESHOLD: f64 = 2.0;
/// Spans shorter than this (samples) are ignored; closer than this are merged.
const MIN_SPAN: usize = 30;

/// A Hann kernel and its first and second time derivatives, so that
/// d/dt (K*x) = K1*x exactly for the smoothed signal and the model terms
/// can be smoothed by the same K (no filter bias between the two sides).
struct Kernel {
    k0: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    m: usize,
}

impl Kernel {
    fn new(m: usize, dt: f64) -> Kernel {
        let a = std::f64::consts::PI / (m as f64 + 1.0);
        let offsets: Vec<f64> = (0..=2 * m).map(|i| i as f64 - m as f64).collect();
        let raw: Vec<f64> = offsets.iter().map(|&i| 1.0 + (a * i).cos()).collect();
        let norm: f64 = raw.iter().sum();
        let k0: Vec<f64> = raw.iter().map(|v| v / norm).collect();
        let mut k1: Vec<f64> = offsets.iter().map(|&i| a * (a * i).sin() / norm).collect();
        let mut k2: Vec<f64> = offsets.iter().map(|&i| -a * a * (a * i).cos() / norm).collect();
        // The sampled second derivative of the kernel does not sum to zero exactly; it must, to ignore constants.
        let dc = k2.iter().sum::<f64>() / k2.len() as f64;
        k2.iter_mut().for_each(|k| *k -= dc);
        // Exact on ramps and parabolas despite the discretisation.
        let s1: f64 = k1.iter().zip(&offsets).map(|(k, i)| k * i).sum();
        let s2: f64 = k2.iter().zip(&offsets).map(|(k, i)| k * i * i).sum::<f64>() / 2.0;
        k1.iter_mut().for_each(|k| *k /= s1 * dt);
        k2.iter_mut().for_each(|k| *k /= s2 * dt * dt);
        Kernel { k0, k1, k2, m }
    }

    fn apply(&self, kernel: &[f64], x: &[f64]) -> Vec<f64> {
        let m = self.m;
        (0..x.len())
            .map(|k| if k < m || k + m >= x.len() { f64::NAN } else { kernel.iter().zip(&x[k - m..=k + m]).map(|(a, b)| a * b).sum() })
            .collect()
    }
}

/// Equation residuals (momentum balance in N.m or N, continuity A and B in m3/s).
pub struct EquationResiduals {
    pub mechanics: Vec<f64>,
    pub chamber_a: Vec<f64>,
    pub chamber_b: Vec<f64>,
    /// Smoothed states: position (theta or x), velocity, p_A, p_B and the spool position, for regimes.
    pub position: Vec<f64>,
    pub velocity: Vec<f64>,
    pub p_a: Vec<f64>,
    pub p_b: Vec<f64>,
    pub x: Vec<f64>,
}

fn equations_at<J: RigJoint>(rig: &JointRig<J>, params: &J::Params, position: &[f64], p_a: &[f64], p_b: &[f64], floor_margin: f64) -> EquationResiduals {
    let rec = rig.rec;
    let dt = rec.dt();
    let kernel = Kernel::new(HALF_WIDTH, dt);
    let narrow = Kernel::new(VELOCITY_HALF_WIDTH, dt);
    let spool = rig.spool(params);
    let velocity_raw = narrow.apply(&narrow.k1, position);
    let n = rec.len();
    let (mut f_velocity, mut f_pa, mut f_pb) = (vec![f64::NAN; n], vec![f64::NAN; n], vec![f64::NAN; n]);
    for k in 0..n {
        if velocity_raw[k].is_nan() {
            continue;
        }
        let load = rec.load.as_ref().map_or(0.0, |t| t[k]);
        [f_velocity[k], f_pa[k], f_pb[k]] = J::rates(params, rig.supply, rec.u[k], load, spool[k], [position[k], velocity_raw[k], p_a[k], p_b[k]]);
    }
    // NaNs at the ends propagate through the kernel, which is what we want there.
    let smooth = |v: &[f64]| kernel.apply(&kernel.k0, v);
    let acceleration = kernel.apply(&kernel.k2, position);
    let (dpa, dpb) = (kernel.apply(&kernel.k1, p_a), kernel.apply(&kernel.k1, p_b));
    let (s_velocity, s_pa, s_pb) = (smooth(&f_velocity), smooth(&f_pa), smooth(&f_pb));
    let position_s = smooth(position);
    let (p_a_s, p_b_s) = (smooth(p_a), smooth(p_b));
    let (inertia, p_vap) = (J::inertia(params), J::vapour_pressure(params));
    // At the cavitation floor continuity is an inequality, and noise around the floor biases
    // the residual: a chamber within `floor_margin` of the vapour pressure is not judged.
    let judged = |p: f64, r: f64| if p > p_vap + floor_margin { r } else { f64::NAN };
    let continuity = |k: usize| J::continuity_residuals(params, position_s[k], [p_a_s[k], p_b_s[k]], [dpa[k], dpb[k]], [s_pa[k], s_pb[k]]);
    EquationResiduals {
        mechanics: (0..n).map(|k| inertia * (acceleration[k] - s_velocity[k])).collect(),
        chamber_a: (0..n).map(|k| judged(p_a_s[k], continuity(k)[0])).collect(),
        chamber_b: (0..n).map(|k| judged(p_b_s[k], continuity(k)[1])).collect(),
        velocity: kernel.apply(&kernel.k1, position),
        p_a: p_a_s,
        p_b: p_b_s,
        x: spool.iter().map(|s| s[0].clamp(-1.0, 1.0)).collect(),
        position: position_s,
    }
}

fn std_dev(v: impl Iterator<Item = f64>) -> f64 {
    let values: Vec<f64> = v.filter(|x| x.is_finite()).collect();
    let m = values.iter().sum::<f64>() / values.len().max(1) as f64;
    (values.iter().map(|x| (x - m).powi(2)).sum::<f64>() / values.len().max(1) as f64).sqrt()
}

/// Residuals and the noise level of each, from one Monte Carlo pass with
/// synthetic sensor noise of the measured size.
pub fn equation_residuals<J: RigJoint>(rig: &JointRig<J>, params: &J::Params) -> Option<(EquationResiduals, [f64; 3])> {
    let rec = rig.rec;
    let (p_a, p_b) = (rec.p_a.as_ref()?, rec.p_b.as_ref()?);
    let sigma = |name: &str| rig.signals.iter().find(|s| s.name == name).map_or(0.0, |s| s.sigma);
    let floor_margin = 5.0 * sigma("p_A").max(sigma("p_B"));
    let base = equations_at(rig, params, &rec.position, p_a, p_b, floor_margin);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed);
    let mut noisy = |v: &[f64], s: f64| {
        let normal = Normal::new(0.0, s.max(1e-300)).expect("finite sigma");
        v.iter().map(|x| x + normal.sample(&mut rng)).collect::<Vec<f64>>()
    };
    let (position, pa, pb) = (noisy(&rec.position, sigma(J::COLUMNS.position)), noisy(p_a, sigma("p_A")), noisy(p_b, sigma("p_B")));
    let perturbed = equations_at(rig, params, &position, &pa, &pb, floor_margin);
    let spread = |a: &[f64], b: &[f64]| std_dev(a.iter().zip(b).map(|(x, y)| x - y));
    let sigmas = [
        spread(&base.mechanics, &perturbed.mechanics),
        spread(&base.chamber_a, &perturbed.chamber_a),
        spread(&base.chamber_b, &perturbed.chamber_b),
    ];
    Some((base, sigmas))
}

/// Operating regime of samples [a, b), in words: the motion (`RigJoint::MOTION`), the valve
/// near null, a low chamber pressure, a high load, and the joint's own words
/// (`RigJoint::regime_words`).
fn regime<J: RigJoint>(eq: &EquationResiduals, params: &J::Params, p_s: f64, a: usize, b: usize) -> String {
    let span = a..b;
    let mean = |v: &[f64]| v[span.clone()].iter().filter(|x| x.is_finite()).sum::<f64>() / (b - a) as f64;
    let mean_abs = |v: &[f64]| v[span.clone()].iter().filter(|x| x.is_finite()).map(|x| x.abs()).sum::<f64>() / (b - a) as f64;
    let mut words = vec![];
    let speed = mean_abs(&eq.velocity);
    let reverses = eq.velocity[span.clone()].windows(2).any(|w| w[0] * w[1] < 0.0 && (w[0] - w[1]).abs() > 0.0);
    let [positive, negative, at_rest] = J::MOTION;
    if reverses {
        words.push("velocity reversal");
    } else if speed < AT_REST {
        words.push(at_rest);
    } else if mean(&eq.velocity) > 0.0 {
        words.push(positive);
    } else {
        words.push(negative);
    }
    if mean_abs(&eq.x) < 0.05 {
        words.push("valve near null");
    }
    let p_min = eq.p_a[span.clone()].iter().chain(&eq.p_b[span.clone()]).filter(|x| x.is_finite()).fold(f64::INFINITY, |m, &x| m.min(x));
    if p_min < 0.15 * p_s {
        words.push("low chamber pressure");
    }
    let load = eq.p_a[span.clone()].iter().zip(&eq.p_b[span.clone()]).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (x - y).abs()).sum::<f64>() / (b - a) as f64;
    if load > 0.4 * p_s {
        words.push("high load");
    }
    words.extend(J::regime_words(params, eq, span));
    words.join(", ")
}

/// Mean speed (rad/s or m/s, from the smoothed position) below which a span is at rest: some
/// sensor quanta per 100 ms on either joint.
const AT_REST: f64 = 0.02;

/// Equation a span belongs to: the one whose residual exceeds its noise most;
/// both chambers at once with opposite signs is a flow path shared by both (the valve).
fn equation<J: RigJoint>(z: &[Vec<f64>; 3], a: usize, b: usize) -> &'static str {
    let energy = |s: usize| z[s][a..b].iter().filter(|x| x.is_finite()).map(|x| x * x).sum::<f64>();
    let e = [energy(0), energy(1), energy(2)];
    let corr = {
        let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
        for k in a..b {
            let (x, y) = (z[1][k], z[2][k]);
            if x.is_finite() && y.is_finite() {
                sab += x * y;
                saa += x * x;
                sbb += y * y;
            }
        }
        sab / (saa * sbb).sqrt().max(1e-300)
    };
    let n = (b - a) as f64;
    let exceeds = |s: usize| e[s] / n > THRESHOLD * THRESHOLD;
    if exceeds(1) && exceeds(2) && corr < -0.5 && e[0] < e[1].max(e[2]) {
        return "valve";
    }
    match (0..3).max_by(|&i, &j| e[i].total_cmp(&e[j])).expect("three equations") {
        0 => J::MECHANICS,
        1 => "chamber A continuity",
        _ => "chamber B continuity",
    }
}

/// Samples where a model's window-wise prediction errs by more than the sensor noise explains:
/// the 50 ms RMS of some signal's prediction error / sigma (`shooting_z`) above the threshold.
pub fn missed(shooting_z: &[Vec<f64>]) -> Vec<bool> {
    let n = shooting_z.first().map_or(0, Vec::len);
    let half = HALF_WIDTH;
    (0..n)
        .map(|k| {
            if k < half || k + half >= n {
                return false;
            }
            shooting_z.iter().any(|zs| {
                let piece: Vec<f64> = zs[k - half..=k + half].iter().copied().filter(|x| x.is_finite()).collect();
                !piece.is_empty() && (piece.iter().map(|x| x * x).sum::<f64>() / piece.len() as f64).sqrt() > PREDICTION_THRESHOLD
            })
        })
        .collect()
}

/// Sample ranges of the runs of `flagged`: runs up to MIN_SPAN samples apart are one, spans of
/// fewer than MIN_SPAN samples are dropped (half a sample of margin against rounding of time).
pub fn flagged_spans(time: &[f64], flagged: &[bool]) -> Vec<(usize, usize)> {
    let dt = (time[time.len() - 1] - time[0]) / (time.len() - 1).max(1) as f64;
    spans(time, flagged, (MIN_SPAN as f64 + 0.5) * dt, (MIN_SPAN as f64 - 1.5) * dt)
}

/// Time spans where the model's window-wise prediction errs by more than the
/// sensor noise explains (`shooting_z`: prediction error / sigma per signal and
/// sample), each attributed to the equation whose residual is largest there.
/// Prediction errors decide where: they are white noise when the model is right,
/// even through fast transients that bias any derivative estimate.
pub fn attributed_windows<J: RigJoint>(rig: &JointRig<J>, params: &J::Params, shooting_z: &[Vec<f64>]) -> (Vec<MismatchWindow>, Option<(EquationResiduals, [f64; 3])>) {
    let Some((eq, sigmas)) = equation_residuals(rig, params) else { return (vec![], None) };
    let z = [
        eq.mechanics.iter().map(|r| r / sigmas[0]).collect::<Vec<f64>>(),
        eq.chamber_a.iter().map(|r| r / sigmas[1]).collect(),
        eq.chamber_b.iter().map(|r| r / sigmas[2]).collect(),
    ];
    let rec = rig.rec;
    let flagged = missed(shooting_z);
    let dt = rec.dt();
    let spans = flagged_spans(&rec.time, &flagged);
    // Long spans are cut where the operating regime or the dominant equation changes,
    // judged on 100 ms pieces, so each reported window has one regime.
    let piece = (0.1 / dt).round().max(1.0) as usize;
    let mut windows: Vec<MismatchWindow> = vec![];
    for (a, b) in spans {
        let mut start = a;
        while start < b {
            let end = if b - start < 2 * piece { b } else { start + piece };
            let window = MismatchWindow {
                t_start: rec.time[start],
                t_end: rec.time[end - 1],
                equation: equation::<J>(&z, start, end).to_string(),
                regime: regime::<J>(&eq, params, rig.supply.p_s, start, end),
            };
            match windows.last_mut() {
                Some(last) if last.equation == window.equation && last.regime == window.regime && (last.t_end - window.t_start).abs() < 2.0 * dt => {
                    last.t_end = window.t_end
                }
                _ => windows.push(window),
            }
            start = end;
        }
    }
    (windows, Some((eq, sigmas)))
}

/// Sequentially thresholded least squares (as in SINDy): fit, drop terms whose
/// contribution is below `cut` of the residual's spread, refit.
fn stlsq(features: &[(&'static str, Vec<f64>)], target: &[f64], cut: f64) -> Vec<(&'static str, f64)> {
    let rows: Vec<usize> = (0..target.len()).filter(|&k| target[k].is_finite() && features.iter().all(|(_, f)| f[k].is_finite())).collect();
    if rows.len() < 100 {
        return vec![];
    }
    let spread = std_dev(rows.iter().map(|&k| target[k]));
    let mut active: Vec<usize> = (0..features.len()).collect();
    let mut coefficients = vec![];
    for _ in 0..5 {
        let a = nalgebra::DMatrix::from_fn(rows.len(), active.len(), |r, c| features[active[c]].1[rows[r]]);
        let b = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|&k| target[k]));
        let Ok(x) = a.clone().svd(true, true).solve(&b, 1e-12) else { return vec![] };
        let keep: Vec<usize> = (0..active.len())
            .filter(|&c| (x[c] * std_dev(rows.iter().map(|&k| features[active[c]].1[k]))).abs() > cut * spread)
            .collect();
        coefficients = keep.iter().map(|&c| (features[active[c]].0, x[c])).collect();
        if keep.len() == active.len() {
            break;
        }
        active = keep.iter().map(|&c| active[c]).collect();
        if active.is_empty() {
            break;
        }
    }
    coefficients
}

/// The best data-driven correction, as a hint when no candidate explains the mismatch.
pub fn sparse_hint(eq: &EquationResiduals, sigmas: &[f64; 3], params: &Params) -> String {
    let n = eq.position.len();
    let omega_reg = model::scales(params).omega_reg;
    let col = |f: &dyn Fn(usize) -> f64| (0..n).map(f).collect::<Vec<f64>>();
    let mechanics_features = vec![
        ("1", col(&|_| 1.0)),
        ("omega", eq.velocity.clone()),
        ("tanh(omega/omega_reg)", col(&|k| (eq.velocity[k] / omega_reg).tanh())),
        ("sin(theta)", col(&|k| eq.position[k].sin())),
        ("cos(theta)", col(&|k| eq.position[k].cos())),
        ("p_A - p_B", col(&|k| eq.p_a[k] - eq.p_b[k])),
    ];
    let flow_features = vec![
        ("1", col(&|_| 1.0)),
        ("x", eq.x.clone()),
        ("sign(x)", col(&|k| eq.x[k].signum())),
        ("p_A - p_B", col(&|k| eq.p_a[k] - eq.p_b[k])),
        ("omega", eq.velocity.clone()),
    ];
    let anti_flow: Vec<f64> = (0..n).map(|k| 0.5 * (eq.chamber_a[k] - eq.chamber_b[k])).collect();
    let format = |terms: Vec<(&str, f64)>| {
        if terms.is_empty() { "no sparse term".to_string() } else { terms.iter().map(|(name, c)| format!("{c:+.3e}*{name}")).collect::<Vec<_>>().join(" ") }
    };
    let mech_z = std_dev(eq.mechanics.iter().copied()) / sigmas[0];
    let flow_z = std_dev(anti_flow.iter().copied()) / (0.5 * (sigmas[1] * sigmas[1] + sigmas[2] * sigmas[2]).sqrt());
    format!(
        "torque-balance residual (N.m, {mech_z:.1}x noise) ~ {}; chamber flow residual (A-B)/2 (m3/s, {flow_z:.1}x noise) ~ {}",
        format(stlsq(&mechanics_features, &eq.mechanics, 0.1)),
        format(stlsq(&flow_features, &anti_flow, 0.1))
    )
}
