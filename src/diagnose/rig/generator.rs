//! Test-rig-like recordings from the model with one concealed effect: the
//! closed-loop position controller of the rig, random moves with holds,
//! reversals and several speeds, sensor noise and quantisation, and nuisance
//! deviations of J and beta. Nothing in the CSV names the effect.

use super::effects::Effect;
use super::closure::{held_after, Term};
use super::model::{self, ClosedParams, Simulation};
use crate::diagnose::pipeline::Effect as _;
use crate::diagnose::sensors::{quantise, Truth, PRESSURE_FULL_SCALE, PRESSURE_NOISE, PRESSURE_QUANTUM, SAMPLE_TIME};
use crate::joints::flow_rotary::FlowJointParams as Params;
use crate::joints::rotary::Supply;
use crate::table::Table;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::collections::BTreeMap;

const RESOLVER_QUANTUM: f64 = 2.0 * std::f64::consts::PI / 65536.0;
const RESOLVER_NOISE: f64 = 2e-5;
/// Integration tolerance of the "rig": tighter than the diagnosis uses.
const RIG_TOLERANCE: f64 = 1e-8;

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

/// Simulates 12 s of the rig with `effect` (if any) at `values`, returns the recording.
pub fn record(base: &Params, effect: Option<(Effect, &[f64])>, seed: u64, duration: f64) -> Result<(Table, Truth), String> {
    record_with(base, effect, None, seed, duration)
}

/// `record` with physics beyond the library besides: a closure term in one of the model's
/// equations (for tests of the closure, `closure.rs`).
pub fn record_with(base: &Params, effect: Option<(Effect, &[f64])>, beyond: Option<Term>, seed: u64, duration: f64) -> Result<(Table, Truth), String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut params = base.clone();
    let [j, beta] = model::nuisance(base);
    model::set_nuisance(&mut params, &[j * rng.random_range(0.98..1.02), beta * rng.random_range(0.97..1.03)]);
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
    for (name, value) in model::NUISANCE.iter().zip(model::nuisance(&params)) {
        truth.nuisance.insert(name.to_string(), value);
    }
    truth.nuisance.insert("p_S".into(), supply.p_s);

    let theta_0 = rng.random_range(-0.5..0.5);
    let reference = reference(&mut rng, duration, theta_0);
    let mut joint = Simulation::at_rest(ClosedParams { joint: params, term: beyond }, supply, theta_0, RIG_TOLERANCE)?;
    let resolver = Normal::new(0.0, RESOLVER_NOISE).expect("valid sigma");
    let transducer = Normal::new(0.0, PRESSURE_NOISE).expect("valid sigma");
    let columns = ["time", "u", "theta", "p_A", "p_B", "p_S", "p_T"];
    let mut table = Table { columns: columns.iter().map(|c| c.to_string()).collect(), rows: Vec::with_capacity(reference.len()) };
    let mut previous_theta: Option<f64> = None;
    let mut commands = Vec::with_capacity(reference.len());
    for (k, &r) in reference.iter().enumerate() {
        let t = k as f64 * SAMPLE_TIME;
        joint.advance_to(t).map_err(|e| format!("rig simulation failed: {e}"))?;
        let theta_m = quantise(joint.signal(model::state_index("theta")) + resolver.sample(&mut rng), RESOLVER_QUANTUM);
        let mut pressure = |p: f64| quantise((p + transducer.sample(&mut rng)).min(PRESSURE_FULL_SCALE), PRESSURE_QUANTUM);
        let (p_a, p_b) = (pressure(joint.signal(model::state_index("p_A"))), pressure(joint.signal(model::state_index("p_B"))));
        let (p_s, p_t) = (pressure(supply.p_s), pressure(supply.p_t));
        let rate = previous_theta.map_or(0.0, |prev| (theta_m - prev) / SAMPLE_TIME);
        let u = (3.0 * (r - theta_m) - 0.08 * rate).clamp(-1.0, 1.0);
        previous_theta = Some(theta_m);
        joint.hold(u, 0.0);
        commands.push(u);
        joint.hold_context(held_after(t, &commands, SAMPLE_TIME));
        table.rows.push(vec![t, u, theta_m, p_a, p_b, p_s, p_t]);
    }
    Ok((table, truth))
}
