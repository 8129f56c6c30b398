//! Rig recordings of the linear joint from the model with concealed effects, on the rotary
//! rig generator's clock, reference and scenario (`rig::generator`): a position loop at
//! 1 kHz on the cable potentiometer, ramps at 0.5 and 0.8 m/s and steps over the 1 m
//! stroke with holds between, the potentiometer's resolution and noise (the seed blames
//! its poor quality for the speed oscillations: the loop's rate term sees them), the 350 bar
//! chamber transducers, and a nuisance deviation of beta (the moving mass is weighed). Nothing in the CSV names them.

use super::effects::LinearEffect;
use crate::diagnose::recording_reader::Linear;
use crate::diagnose::rig::RigJoint;
use crate::diagnose::pipeline::Effect as _;
use crate::diagnose::rig::generator::{check_scenario, instants, logger_rng, reference, with_effects, Moves, RigTruth, Scenario};
use crate::diagnose::sensors::{quantise, PRESSURE_FULL_SCALE, PRESSURE_NOISE, PRESSURE_QUANTUM, SAMPLE_TIME};
use crate::joints::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint, LinearParams as Params, LINEAR_PRESETS};
use crate::joints::rotary::Supply;
use crate::table::Table;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::collections::BTreeMap;

/// The 1.5 m cable potentiometer read by a 12-bit converter: 0.37 mm steps.
pub const POT_RANGE: f64 = 1.5;
pub const POT_QUANTUM: f64 = POT_RANGE / 4096.0;
/// Its noise [m RMS]: wiper contact and cable vibration (engineering choice, docs/linear-joint.md).
pub const POT_NOISE: f64 = 0.2e-3;
/// Integration tolerance of the "rig": tighter than the diagnosis uses.
const RIG_TOLERANCE: f64 = 1e-8;

/// Holds of 0.3-1 s; targets anywhere in the 1 m of stroke between 0.1 and 1.1 m; ramps at
/// the seed's common 0.5 m/s, at its 0.8 m/s maximum, or steps (the valve saturates).
const MOVES: Moves = Moves { hold: 0.3..1.0, target: 0.1..1.1, speed: |rng| [0.5, 0.8, f64::INFINITY][rng.random_range(0..3)] };

/// The position loop: u = 8 (x_ref - x_m) + v_ref / 0.85 - 0.02 dx_m/dt, the rate taken
/// from successive potentiometer readings.
const KP: f64 = 8.0;
const V_FULL: f64 = 0.85;
const KD: f64 = 0.02;

/// Simulates the linear rig `base` with the scenario's library effects (the linear rig has
/// no out-of-library physics or set-up errors yet) and returns the recording
/// `time,u,x,p_A,p_B,p_S,p_T`.
pub fn record_linear(base: &Params, scenario: &Scenario<LinearEffect>) -> Result<(Table, RigTruth), String> {
    check_scenario(scenario)?;
    if !scenario.physics.is_empty() || !scenario.setup.is_empty() {
        return Err("the linear joint's rig records library effects only (no --physics or --setup yet)".into());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(scenario.seed);
    let mut params = base.clone();
    let nominal = Linear::nuisance(base);
    Linear::set_nuisance(&mut params, &[nominal[0] * rng.random_range(0.97..1.03)]);
    let supply = Supply { p_s: rng.random_range(200e5..212e5), p_t: 1e5 };
    let (params, effect_params) = with_effects::<Linear>(&params, &scenario.effects);
    params.validate().map_err(|e| e.to_string())?;
    let ids: Vec<&str> = scenario.effects.iter().map(|(e, _)| e.id()).collect();
    let mut truth = RigTruth {
        preset: None,
        recorded_preset: None,
        effect: if ids.is_empty() { "none".into() } else { ids.join("+") },
        effect_params,
        physics_params: BTreeMap::new(),
        note: String::new(),
        nuisance: Linear::NUISANCE.iter().zip(Linear::nuisance(&params)).map(|(n, v)| (n.name.to_string(), v)).collect(),
        seed: scenario.seed,
        duration: scenario.duration,
        sample_time: scenario.sample_time,
    };
    truth.nuisance.insert("p_S".into(), supply.p_s);

    let x_0 = rng.random_range(0.2..1.0);
    let reference = reference(&mut rng, scenario.duration, x_0, &MOVES);
    let inputs = LinearInputs { u: 0.0, f_ext: 0.0, p_s: supply.p_s, p_t: supply.p_t };
    let mut joint = LinearJoint::new(params, inputs, &LinearInitial { x: x_0, ..Default::default() }, RIG_TOLERANCE, 0.0).map_err(|e| e.to_string())?;
    let pot = Normal::new(0.0, POT_NOISE).expect("valid sigma");
    let transducer = Normal::new(0.0, PRESSURE_NOISE).expect("valid sigma");
    let columns = ["time", "u", "x", "p_A", "p_B", "p_S", "p_T"];
    let mut table = Table { columns: columns.iter().map(|c| c.to_string()).collect(), rows: Vec::with_capacity((scenario.duration / scenario.sample_time) as usize + 1) };
    let mut previous_x: Option<f64> = None;
    let mut u = 0.0;
    let mut logger_rng = logger_rng(scenario.seed);
    instants(reference.len(), scenario.sample_time, &scenario.logger, &mut logger_rng, |now, control_period| {
        joint.advance_to(now.t).map_err(|e| format!("linear rig simulation failed: {e}"))?;
        let y = joint.state.y;
        let x_m = quantise((y[LinearAssembly::X] + pot.sample(&mut rng)).clamp(0.0, POT_RANGE), POT_QUANTUM);
        if now.tick {
            let next = reference.get(now.reference + 1).copied().unwrap_or(reference[now.reference]);
            let v_ref = ((next - reference[now.reference]) / SAMPLE_TIME).clamp(-V_FULL, V_FULL);
            let rate = previous_x.map_or(0.0, |prev| (x_m - prev) / control_period);
            previous_x = Some(x_m);
            u = (KP * (reference[now.reference] - x_m) + v_ref / V_FULL - KD * rate).clamp(-1.0, 1.0);
        }
        if now.sample {
            let mut pressure = |p: f64| quantise((p + transducer.sample(&mut rng)).min(PRESSURE_FULL_SCALE), PRESSURE_QUANTUM);
            let (p_a, p_b) = (pressure(y[LinearAssembly::P_A]), pressure(y[LinearAssembly::P_B]));
            let (p_s, p_t) = (pressure(supply.p_s), pressure(supply.p_t));
            table.rows.push(vec![now.t, u, x_m, p_a, p_b, p_s, p_t]);
        }
        if now.tick {
            joint.inputs.u = u;
        }
        Ok(())
    })?;
    Ok((table, truth))
}

/// The rig of a linear `preset`; the truth names it.
pub fn record_linear_preset(preset: &str, scenario: &Scenario<LinearEffect>) -> Result<(Table, RigTruth), String> {
    let (base, _) = LinearAssembly::preset(preset).ok_or_else(|| format!("unknown preset '{preset}'; known linear presets: {}", LINEAR_PRESETS.join(", ")))?;
    let (table, mut truth) = record_linear(&base, scenario)?;
    truth.preset = Some(preset.to_string());
    Ok((table, truth))
}
