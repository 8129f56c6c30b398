//! Blocked-port recordings of the bench with a concealed effect.

use super::effects::ValveEffect;
use super::{bench_valve, simulate_outlets, with_compliance, RIG_RTOL};
use crate::diagnose::pipeline::Effect as _;
use crate::diagnose::recording_reader::GainRecording;
use crate::diagnose::sensors::{quantise, Truth, PRESSURE_FULL_SCALE, PRESSURE_NOISE, PRESSURE_QUANTUM, SAMPLE_TIME};
use crate::table::Table;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::collections::BTreeMap;

/// Current command of the bench: rest, a slow sweep up and down to +-imax, then steps.
fn bench_current(rng: &mut ChaCha8Rng, duration: f64) -> Vec<f64> {
    let n = (duration / SAMPLE_TIME).round() as usize + 1;
    let imax: f64 = rng.random_range(11.0..13.0);
    let sweep = 0.35 * duration;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * SAMPLE_TIME;
        let phase = (t - 0.05 * duration) / sweep;
        let value = if phase < 0.0 || phase >= 2.0 {
            0.0
        } else {
            // one triangle period: 0 -> +imax -> 0 -> -imax -> 0
            let tri = 4.0 * phase / 2.0;
            imax * if tri < 1.0 { tri } else if tri < 3.0 { 2.0 - tri } else { tri - 4.0 }
        };
        out.push(value);
    }
    // steps over the last quarter-plus, mixed into the held-out part as well
    let steps_from = ((0.05 * duration + 2.0 * sweep) / SAMPLE_TIME) as usize;
    let mut k = steps_from.min(n);
    while k < n {
        let level: f64 = rng.random_range(-9.0..9.0);
        let hold = (rng.random_range(0.25..0.45) / SAMPLE_TIME) as usize;
        for v in out.iter_mut().skip(k).take(hold) {
            *v = (level * 10.0).round() / 10.0;
        }
        k += hold;
    }
    out
}

/// A blocked-port recording of the bench with `effect` at `value` concealed (or none):
/// sensor noise and quantisation, and the bench compliance off its nominal by up to 10 %.
pub fn record_valve(effect: Option<(ValveEffect, f64)>, seed: u64, duration: f64) -> Result<(Table, Truth), String> {
    if !(duration.is_finite() && duration >= 3.0) {
        return Err(format!("duration {duration} s: a bench recording needs at least 3 s"));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let compliance = rng.random_range(0.9..1.1);
    let mut valve = with_compliance(&bench_valve(), compliance);
    valve.p_s = rng.random_range(205e5..212e5);
    let mut truth = Truth { effect: "none".into(), effect_params: BTreeMap::new(), nuisance: BTreeMap::new(), seed };
    if let Some((e, value)) = effect {
        let p = e.param();
        if !(value >= p.lower && value <= p.upper) {
            return Err(format!("{} = {value} is outside [{}, {}] {}", p.name, p.lower, p.upper, p.unit));
        }
        valve = e.applied(&valve, value);
        truth.effect = e.id().into();
        truth.effect_params.insert(p.name.into(), value);
    }
    valve.validate()?;
    truth.nuisance.insert("compliance_scale".into(), compliance);
    truth.nuisance.insert("p_S".into(), valve.p_s);
    let current = bench_current(&mut rng, duration);
    let time: Vec<f64> = (0..current.len()).map(|k| k as f64 * SAMPLE_TIME).collect();
    let rec = GainRecording { time: time.clone(), current_ma: current.clone(), p_1: vec![], p_2: vec![], p_s: None, p_t: None };
    let [p_1, p_2] = simulate_outlets(&valve, &rec, 1, RIG_RTOL)?;
    let transducer = Normal::new(0.0, PRESSURE_NOISE).expect("valid sigma");
    let mut sensor = |p: f64| quantise((p + transducer.sample(&mut rng)).min(PRESSURE_FULL_SCALE), PRESSURE_QUANTUM);
    let rows = (0..time.len()).map(|k| vec![time[k], current[k], sensor(p_1[k]), sensor(p_2[k]), sensor(valve.p_s), sensor(valve.p_t)]).collect();
    let columns = ["time", "i", "p_1", "p_2", "p_S", "p_T"].iter().map(|c| c.to_string()).collect();
    Ok((Table { columns, rows }, truth))
}
