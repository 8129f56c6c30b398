//! Rig recordings of the linear joint from the model with concealed effects, on the rotary
//! rig generator's clock, reference and scenario (`rig::generator`): a position loop at
//! 1 kHz on the cable potentiometer, ramps at 0.5 and 0.8 m/s and steps over the 1 m
//! stroke with holds between, the potentiometer's resolution and noise (the seed blames
//! its poor quality for the speed oscillations: the loop's rate term sees them), the 350 bar
//! chamber transducers, and a nuisance deviation of beta (the moving mass is weighed). Besides
//! library effects, physics outside the library (`--physics`: pressure-loaded seal friction,
//! a spring along the stroke, drifting viscous friction, stick-slip of the passive jack) and
//! set-up errors (`--setup`: the command's sign, swapped chamber transducers, the other
//! preset's rig, the position counted from the other head or zeroed elsewhere). Nothing in the
//! CSV names them.

use super::effects::LinearEffect;
use crate::diagnose::recording_reader::Linear;
use crate::diagnose::rig::RigJoint;
use crate::diagnose::rig::generator::{check_physics, check_scenario, instants, logger_rng, reference, scenario_truth, with_effects, Moves, Physics, RigTruth, Scenario, SetupError, LINEAR_V_C, X_ZERO_ERROR};
use crate::diagnose::sensors::{quantise, PRESSURE_FULL_SCALE, PRESSURE_NOISE, PRESSURE_QUANTUM, SAMPLE_TIME};
use crate::joints::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint, LinearParams as Params, LINEAR_PRESETS};
use crate::joints::rotary::Supply;
use crate::table::Table;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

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

/// The linear rig's physics outside the library, merged; neutral where not switched on.
#[derive(Debug, Clone, Copy, Default)]
struct LinearPhysics {
    k_seal: f64,
    k_spring: f64,
    x_spring: f64,
    b_drift: f64,
    f_stick: f64,
    v_stick: f64,
}

impl LinearPhysics {
    fn new(physics: &[(Physics, Vec<f64>)]) -> Result<LinearPhysics, String> {
        check_physics(physics)?;
        let mut r = LinearPhysics::default();
        for (kind, v) in physics {
            match kind {
                Physics::LoadedSealFriction => r.k_seal = v[0],
                Physics::PositionSpring => (r.k_spring, r.x_spring) = (v[0], v[1]),
                Physics::FrictionDrift => r.b_drift = v[0],
                Physics::StickSlip => (r.f_stick, r.v_stick) = (v[0], v[1]),
                rotary => return Err(format!("physics {} is the rotary rig's; the linear rig's: {}", rotary.id(), linear_ids())),
            }
        }
        Ok(r)
    }

    /// The force on the section [N, extending] at time `t` and the rig's true state, held
    /// over a controller tick: the seals loaded by |p_A - p_B| against the motion, the
    /// spring, the viscous friction's drift.
    fn force(&self, t: f64, y: &[f64; LinearAssembly::N]) -> f64 {
        let (x, v) = (y[LinearAssembly::X], y[LinearAssembly::V]);
        let load_pressure = (y[LinearAssembly::P_A] - y[LinearAssembly::P_B]).abs();
        -self.k_seal * load_pressure * (v / LINEAR_V_C).tanh() - self.k_spring * (x - self.x_spring) - self.b_drift * t * v
    }

    /// Stick-slip of the passive jack: a Stribeck peak on the section's friction law, which the
    /// model integrates (a force this sharp held over a tick would chatter), and which the
    /// library's dry friction leaves at the preset's (`coulomb_friction` keeps F_s - F_c).
    fn with_stick_slip(&self, mut p: Params) -> Params {
        if self.f_stick > 0.0 {
            p.friction.f_s += self.f_stick;
            p.friction.v_s = self.v_stick;
        }
        p
    }
}

fn linear_ids() -> String {
    Physics::ALL.iter().filter(|k| k.linear()).map(|k| k.id()).collect::<Vec<_>>().join(", ")
}

/// Simulates the linear rig `base` with everything the scenario holds and returns the
/// recording `time,u,x,p_A,p_B,p_S,p_T` (`other_rig` is applied by `record_linear_preset`).
/// The random draws do not depend on the scenario: a set-up error changes only the columns
/// it claims to.
pub fn record_linear(base: &Params, scenario: &Scenario<LinearEffect>) -> Result<(Table, RigTruth), String> {
    check_scenario(scenario)?;
    if let Some(other) = scenario.setup.iter().find(|s| !s.of_joint(true)) {
        return Err(format!("set-up error {} is the rotary rig's; the linear rig's: command_sign, swapped_chambers, other_rig, x_sign, x_zero", other.id()));
    }
    let physics = LinearPhysics::new(&scenario.physics)?;
    let mut rng = ChaCha8Rng::seed_from_u64(scenario.seed);
    let mut params = base.clone();
    let nominal = Linear::nuisance(base);
    Linear::set_nuisance(&mut params, &[nominal[0] * rng.random_range(0.97..1.03)]);
    let supply = Supply { p_s: rng.random_range(200e5..212e5), p_t: 1e5 };
    let (params, effect_params) = with_effects::<Linear>(&params, &scenario.effects);
    let params = physics.with_stick_slip(params);
    params.validate().map_err(|e| e.to_string())?;
    let truth = scenario_truth::<Linear>(scenario, effect_params, &params, supply.p_s);
    let setup = |e: SetupError| scenario.setup.contains(&e);
    let stroke = params.cylinder.stroke;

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
            let (p_a, p_b) = if setup(SetupError::SwappedChambers) { (p_b, p_a) } else { (p_a, p_b) };
            let u_column = if setup(SetupError::CommandSign) { -u } else { u };
            let x_column = match (setup(SetupError::XSign), setup(SetupError::XZero)) {
                (true, _) => stroke - x_m,
                (false, true) => x_m - X_ZERO_ERROR,
                _ => x_m,
            };
            table.rows.push(vec![now.t, u_column, x_column, p_a, p_b, p_s, p_t]);
        }
        if now.tick {
            joint.inputs.u = u;
            joint.inputs.f_ext = physics.force(now.t, &y);
        }
        Ok(())
    })?;
    Ok((table, truth))
}

/// The rig of a linear `preset`, or of the other preset under set-up error `other_rig` (with
/// and without the passive jack); the truth names both.
pub fn record_linear_preset(preset: &str, scenario: &Scenario<LinearEffect>) -> Result<(Table, RigTruth), String> {
    if LinearAssembly::preset(preset).is_none() {
        return Err(format!("unknown preset '{preset}'; known linear presets: {}", LINEAR_PRESETS.join(", ")));
    }
    let recorded = if scenario.setup.contains(&SetupError::OtherRig) { LINEAR_PRESETS.iter().copied().find(|&p| p != preset).expect("two linear presets") } else { preset };
    let (base, _) = LinearAssembly::preset(recorded).expect("a preset of LINEAR_PRESETS");
    let (table, mut truth) = record_linear(&base, scenario)?;
    truth.preset = Some(preset.to_string());
    truth.recorded_preset = (recorded != preset).then(|| recorded.to_string());
    Ok((table, truth))
}
