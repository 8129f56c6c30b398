//! Test-rig-like recordings from the model with one concealed effect: the
//! closed-loop position controller of the rig, random moves with holds,
//! reversals and several speeds, sensor noise and quantisation, and nuisance
//! deviations of J and beta. Nothing in the CSV names the effect.

use super::effects::Effect;
use crate::joints::flow_rotary::{FlowJoint, FlowJointParams as Params, FlowRotary};
use crate::joints::rotary::{RotaryInitial, RotaryInputs, Supply};
use crate::table::Table;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;
use std::collections::BTreeMap;

pub const SAMPLE_TIME: f64 = 1e-3;
const RESOLVER_QUANTUM: f64 = 2.0 * std::f64::consts::PI / 65536.0;
const RESOLVER_NOISE: f64 = 2e-5;
pub(super) const PRESSURE_FULL_SCALE: f64 = 350e5;
pub(super) const PRESSURE_QUANTUM: f64 = PRESSURE_FULL_SCALE / 16384.0;
pub(super) const PRESSURE_NOISE: f64 = 0.15e5;
/// Integration tolerance of the "rig": tighter than the diagnosis uses.
const RIG_TOLERANCE: f64 = 1e-8;

/// What was recorded and what was concealed (written only to a separate truth file).
#[derive(Debug, Clone, Serialize)]
pub struct Truth {
    pub effect: String,
    pub effect_params: BTreeMap<String, f64>,
    pub nuisance: BTreeMap<String, f64>,
    pub seed: u64,
}

/// Position reference: holds, then ramps to random targets at random speeds.
fn reference(rng: &mut ChaCha8Rng, duration: f64, start: f64) -> Vec<f64> {
    let n = (duration / SAMPLE_TIME).round() as usize + 1;
    let mut out = Vec::with_capacity(n);
    let mut position = start;
    while out.len() < n {
        let hold = rng.random_range(0.3..1.5);
        for _ in 0..(hold / SAMPLE_TIME) as usize {
            out.push(position);
        }
        let target: f64 = rng.random_range(-1.6..1.6);
        let speed: f64 = rng.random_range(0.15..0.75);
        let steps = ((target - position).abs() / speed / SAMPLE_TIME).ceil().max(1.0) as usize;
        for k in 1..=steps {
            out.push(position + (target - position) * k as f64 / steps as f64);
        }
        position = target;
    }
    out.truncate(n);
    out
}

pub(super) fn quantise(value: f64, quantum: f64) -> f64 {
    (value / quantum).round() * quantum
}

/// Simulates 12 s of the rig with `effect` (if any) at `values`, returns the recording.
pub fn record(base: &Params, effect: Option<(Effect, &[f64])>, seed: u64, duration: f64) -> Result<(Table, Truth), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut params = base.clone();
    params.load.j *= rng.random_range(0.98..1.02);
    params.fluid.beta *= rng.random_range(0.97..1.03);
    let supply = Supply { p_s: rng.random_range(60e5..210e5), p_t: 1e5 };
    let mut truth = Truth { effect: "none".into(), effect_params: BTreeMap::new(), nuisance: BTreeMap::new(), seed };
    if let Some((e, values)) = effect {
        if values.len() != e.params().len() {
            return Err(format!("effect {} takes {} parameters", e.id(), e.params().len()));
        }
        let nominal = params.clone();
        e.apply(&nominal, values, &mut params);
        truth.effect = e.id().into();
        for (p, v) in e.params().iter().zip(values) {
            truth.effect_params.insert(p.name.into(), *v);
        }
    }
    params.validate().map_err(|e| e.to_string())?;
    truth.nuisance.insert("J".into(), params.load.j);
    truth.nuisance.insert("beta".into(), params.fluid.beta);
    truth.nuisance.insert("p_S".into(), supply.p_s);

    let theta_0 = rng.random_range(-0.5..0.5);
    let reference = reference(&mut rng, duration, theta_0);
    let init = RotaryInitial { theta: theta_0, ..Default::default() };
    let mut joint = FlowJoint::new(params, RotaryInputs::new(0.0, 0.0, supply), &init, RIG_TOLERANCE, 0.0).map_err(|e| e.to_string())?;
    let resolver = Normal::new(0.0, RESOLVER_NOISE).expect("valid sigma");
    let transducer = Normal::new(0.0, PRESSURE_NOISE).expect("valid sigma");
    let columns = ["time", "u", "theta", "p_A", "p_B", "p_S", "p_T"];
    let mut table = Table { columns: columns.iter().map(|c| c.to_string()).collect(), rows: Vec::with_capacity(reference.len()) };
    let mut previous_theta: Option<f64> = None;
    for (k, &r) in reference.iter().enumerate() {
        let t = k as f64 * SAMPLE_TIME;
        joint.advance_to(t).map_err(|e| format!("rig simulation failed: {e}"))?;
        let y = joint.state.y;
        let theta_m = quantise(y[FlowRotary::THETA] + resolver.sample(&mut rng), RESOLVER_QUANTUM);
        let mut pressure = |p: f64| quantise((p + transducer.sample(&mut rng)).min(PRESSURE_FULL_SCALE), PRESSURE_QUANTUM);
        let (p_a, p_b, p_s, p_t) = (pressure(y[FlowRotary::P_A]), pressure(y[FlowRotary::P_B]), pressure(supply.p_s), pressure(supply.p_t));
        let rate = previous_theta.map_or(0.0, |prev| (theta_m - prev) / SAMPLE_TIME);
        let u = (3.0 * (r - theta_m) - 0.08 * rate).clamp(-1.0, 1.0);
        previous_theta = Some(theta_m);
        joint.inputs.u = u;
        table.rows.push(vec![t, u, theta_m, p_a, p_b, p_s, p_t]);
    }
    Ok((table, truth))
}
