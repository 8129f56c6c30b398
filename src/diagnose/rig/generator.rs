//! Test-rig-like recordings from the model with concealed effects: the closed-loop
//! position controller of the rig at 1 kHz, random moves with holds, reversals and several
//! speeds, sensor noise and quantisation, and nuisance deviations of J and beta. Besides
//! library effects (one or several at once), a recording may hold physics outside the
//! library and set-up errors (`faults`). Nothing in the CSV names any of them.

mod faults;

pub use faults::{check_physics, Physics, PhysicsParam, SetupError, LINEAR_V_C, X_ZERO_ERROR};

use super::effects::RotaryEffect;
use super::closure::{held_after, Term};
use super::model::{ClosedParams, Simulation};
use super::RigJoint;
use crate::diagnose::recording_reader::Rotary;
use crate::diagnose::pipeline::Effect as _;
use crate::diagnose::sensors::{quantise, PRESSURE_FULL_SCALE, PRESSURE_NOISE, PRESSURE_QUANTUM, SAMPLE_TIME};
use crate::joints::flow_rotary::{FlowJointParams as Params, FlowRotary};
use crate::joints::rotary::{Supply, PRESETS};
use crate::table::Table;
use faults::RigPhysics;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;
use std::collections::{BTreeMap, VecDeque};

const RESOLVER_QUANTUM: f64 = 2.0 * std::f64::consts::PI / 65536.0;
const RESOLVER_NOISE: f64 = 2e-5;
/// Integration tolerance of the "rig": tighter than the diagnosis uses.
const RIG_TOLERANCE: f64 = 1e-8;
/// The recorder's sample times [s]: the rates the diagnosis accepts that a logger beside a
/// 1 kHz controller gives.
pub const SAMPLE_TIME_RANGE: [f64; 2] = [5e-4, 1e-2];

/// What a generated recording holds besides the rig's baseline; `E` is the bench's effects
/// (the rotary joint's by default, `linear::effects::LinearEffect` for the linear joint).
#[derive(Debug, Clone)]
pub struct Scenario<E = RotaryEffect> {
    /// Library effects with their parameter values (in the order of `params()`).
    pub effects: Vec<(E, Vec<f64>)>,
    /// Physics outside the library, with values in the order of `Physics::params()`.
    pub physics: Vec<(Physics, Vec<f64>)>,
    /// Set-up errors of the recording (`OtherRig` is applied by `record_preset`).
    pub setup: Vec<SetupError>,
    pub seed: u64,
    pub duration: f64,
    /// The recorder's sample time [s]; the controller runs at 1 kHz, or at the recorder's rate
    /// if slower, unless `logger.loop_time` says otherwise.
    pub sample_time: f64,
    /// How the recorder departs from sampling every `sample_time` in step with the controller.
    pub logger: Logger,
}

impl<E> Scenario<E> {
    /// No effect, 1 kHz.
    pub fn clean(seed: u64, duration: f64) -> Scenario<E> {
        Scenario { effects: vec![], physics: vec![], setup: vec![], seed, duration, sample_time: SAMPLE_TIME, logger: Logger::default() }
    }
}

/// A rig's data logger as it is (`waterjoint record --jitter --lost --second-step
/// --loop-time`); the default samples every step in step with the controller.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Logger {
    /// Each sample's instant lies off its nominal one by up to this fraction of the step
    /// (uniformly; 0.2 for +-20 %).
    pub jitter: f64,
    /// The share of rows lost, at random.
    pub lost: f64,
    /// The sample time from half-way through the recording on [s], where the rate changes.
    pub second_step: Option<f64>,
    /// The controller's period when it is not the one `sample_time` implies [s]: a 1 kHz loop
    /// logged every 10 ms has `sample_time` 0.01 and `loop_time` 0.001.
    pub loop_time: Option<f64>,
}

/// Largest jitter and share of lost rows a generated recording takes.
pub const LOGGER_LIMITS: [f64; 2] = [0.3, 0.2];

impl Logger {
    /// Jitter and lost share within `LOGGER_LIMITS`, steps within `SAMPLE_TIME_RANGE`.
    pub fn check(&self) -> Result<(), String> {
        let [jitter, lost] = LOGGER_LIMITS;
        if !(0.0..=jitter).contains(&self.jitter) {
            return Err(format!("jitter {}: must be between 0 and {jitter} of the step", self.jitter));
        }
        if !(0.0..=lost).contains(&self.lost) {
            return Err(format!("lost share {}: must be between 0 and {lost}", self.lost));
        }
        let [lo, hi] = SAMPLE_TIME_RANGE;
        for (what, step) in [("second step", self.second_step), ("loop time", self.loop_time)] {
            if let Some(step) = step.filter(|s| !(*s >= lo && *s <= hi)) {
                return Err(format!("{what} {step} s: must be between {lo} and {hi} s"));
            }
        }
        Ok(())
    }
}

/// What was recorded and what was concealed (written only to a separate truth file).
#[derive(Debug, Clone, Serialize)]
pub struct RigTruth {
    /// The preset the user names for the diagnosis (set by `record_preset`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// The preset whose rig was actually recorded, where not `preset` (set-up error `other_rig`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub recorded_preset: Option<String>,
    /// The right verdict: library effect ids joined by `+` in the order given, `none`, or
    /// `unexplained` where physics outside the library or a set-up error is in the recording.
    pub effect: String,
    /// The library effects' parameters.
    pub effect_params: BTreeMap<String, f64>,
    /// The out-of-library physics' parameters.
    pub physics_params: BTreeMap<String, f64>,
    /// What besides library effects is in the recording, in words ("" if nothing).
    pub note: String,
    pub nuisance: BTreeMap<String, f64>,
    pub seed: u64,
    pub duration: f64,
    pub sample_time: f64,
}

/// The moves of a generated rig's position reference: holds of `hold` s, then ramps to
/// targets drawn from `target` at speeds drawn by `speed` (infinite: a step).
pub struct Moves {
    pub hold: std::ops::Range<f64>,
    pub target: std::ops::Range<f64>,
    pub speed: fn(&mut ChaCha8Rng) -> f64,
}

/// The rotary rig's moves [rad, rad/s].
const ROTARY_MOVES: Moves = Moves { hold: 0.3..1.5, target: -1.6..1.6, speed: |rng| rng.random_range(0.15..0.75) };

/// Position reference at the controller's rate: holds, then ramps to random targets at random speeds.
pub fn reference(rng: &mut ChaCha8Rng, duration: f64, start: f64, moves: &Moves) -> Vec<f64> {
    let n = (duration / SAMPLE_TIME).round() as usize + 1;
    let mut out = Vec::with_capacity(n);
    let mut position = start;
    while out.len() < n {
        let hold = rng.random_range(moves.hold.clone());
        for _ in 0..(hold / SAMPLE_TIME) as usize {
            out.push(position);
        }
        let target: f64 = rng.random_range(moves.target.clone());
        let speed: f64 = (moves.speed)(rng);
        let steps = ((target - position).abs() / speed / SAMPLE_TIME).ceil().max(1.0) as usize;
        for k in 1..=steps {
            out.push(position + (target - position) * k as f64 / steps as f64);
        }
        position = target;
    }
    out.truncate(n);
    out
}

/// One instant of a generated recording: a controller tick, a recorder sample or both.
pub struct Instant {
    /// Time [s], as k * step of the recorder (at a sample) or of the controller: the recorded
    /// column exactly as a logger of that rate writes it.
    pub t: f64,
    /// Index of the reference value in force.
    pub reference: usize,
    pub tick: bool,
    pub sample: bool,
}

/// The instants of a recording of `reference_len` reference values at the recorder's
/// `sample_time`, in order, each handed to `at` with the controller's period [s].
/// Instants are whole nanoseconds, so ticks and samples meet exactly. A recorder slower than
/// 1 kHz runs with a controller of its own rate (every command applied is then in the
/// recording, as on a rig whose logger records the controller's output) unless `logger`
/// gives the loop's own period. A logger with jitter is the loop's own: the controller runs
/// at each of its (jittered) instants, lost rows included, so each command starts at its
/// row's timestamp. The jitter and the lost rows draw from `rng`.
pub fn instants(reference_len: usize, sample_time: f64, logger: &Logger, rng: &mut ChaCha8Rng, mut at: impl FnMut(&Instant, f64) -> Result<(), String>) -> Result<(), String> {
    let ns = |seconds: f64| (seconds * 1e9).round() as u64;
    let reference_ns = ns(SAMPLE_TIME);
    let end_ns = (reference_len as u64 - 1) * reference_ns;
    let samples = sample_instants(end_ns, sample_time, logger, rng);
    if logger.jitter > 0.0 && logger.loop_time.is_none() {
        let control_period = sample_time.max(SAMPLE_TIME);
        for &(now_ns, t, lost) in &samples {
            at(&Instant { t, reference: (now_ns / reference_ns) as usize, tick: true, sample: !lost }, control_period)?;
        }
        return Ok(());
    }
    let samples: Vec<(u64, f64)> = samples.into_iter().filter(|s| !s.2).map(|(n, t, _)| (n, t)).collect();
    let tick_ns = logger.loop_time.map_or(reference_ns.max(ns(sample_time)), ns);
    let control_period = tick_ns as f64 * 1e-9;
    let (mut tick, mut sample) = (0u64, 0usize);
    while tick * tick_ns <= end_ns || sample < samples.len() {
        let next_sample = samples.get(sample).map_or(u64::MAX, |s| s.0);
        let now_ns = (tick * tick_ns).min(next_sample);
        let (is_tick, is_sample) = (tick * tick_ns == now_ns, next_sample == now_ns);
        let t = if is_sample { samples[sample].1 } else { tick as f64 * control_period };
        at(&Instant { t, reference: (now_ns / reference_ns) as usize, tick: is_tick, sample: is_sample }, control_period)?;
        sample += is_sample as usize;
        tick += is_tick as u64;
    }
    Ok(())
}

/// The recorder's sample instants up to `end_ns`: in nanoseconds, as its time column writes
/// them (sample k of a plain logger at exactly k * `sample_time`) and whether the row is lost;
/// each off its nominal instant by the logger's jitter, the step changed half-way.
fn sample_instants(end_ns: u64, sample_time: f64, logger: &Logger, rng: &mut ChaCha8Rng) -> Vec<(u64, f64, bool)> {
    let ns = |seconds: f64| (seconds * 1e9).round() as u64;
    let plain = *logger == Logger { loop_time: logger.loop_time, ..Logger::default() };
    let mut out: Vec<(u64, f64, bool)> = vec![];
    let (mut nominal, mut k) = (0u64, 0u64);
    while nominal <= end_ns {
        let step = match logger.second_step {
            Some(second) if 2 * nominal >= end_ns => second,
            _ => sample_time,
        };
        if plain {
            out.push((nominal, k as f64 * sample_time, false));
        } else {
            let off = (logger.jitter * step * 1e9 * rng.random_range(-1.0..=1.0)).round() as i64;
            let at = (nominal as i64 + off).clamp(0, end_ns as i64) as u64;
            let lost = k > 0 && rng.random_bool(logger.lost);
            if out.last().is_none_or(|&(previous, ..)| at > previous) {
                out.push((at, at as f64 * 1e-9, lost));
            }
        }
        nominal += ns(step);
        k += 1;
    }
    out
}

/// Simulates `duration` s of the rig with one library effect (if any) at `values`, at 1 kHz.
pub fn record(base: &Params, effect: Option<(RotaryEffect, &[f64])>, seed: u64, duration: f64) -> Result<(Table, RigTruth), String> {
    let scenario = Scenario { effects: effect.map(|(e, v)| (e, v.to_vec())).into_iter().collect(), ..Scenario::clean(seed, duration) };
    record_rig(base, &scenario)
}

/// The rig of `preset`, or of the other preset under set-up error `other_rig`; the truth
/// names both.
pub fn record_preset(preset: &str, scenario: &Scenario) -> Result<(Table, RigTruth), String> {
    let recorded = if scenario.setup.contains(&SetupError::OtherRig) {
        PRESETS.iter().copied().find(|&p| p != preset).expect("two rig presets")
    } else {
        preset
    };
    if FlowRotary::preset(preset).is_none() {
        return Err(format!("unknown preset '{preset}'; known presets: {}", PRESETS.join(", ")));
    }
    let (base, _) = FlowRotary::preset(recorded).expect("a preset of PRESETS");
    let (table, mut truth) = record_rig(&base, scenario)?;
    truth.preset = Some(preset.to_string());
    truth.recorded_preset = (recorded != preset).then(|| recorded.to_string());
    Ok((table, truth))
}

/// The draws of a recording's logger (jitter, lost rows), apart from the rig's: a logger's
/// departures change nothing else of a recording of the same seed.
pub fn logger_rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed ^ 0x6c6f_6767_6572)
}

/// The scenario's sample time in range, its logger's departures in range, no id twice, each
/// effect with its parameters.
pub fn check_scenario<E: crate::diagnose::pipeline::Effect>(s: &Scenario<E>) -> Result<(), String> {
    let [lo, hi] = SAMPLE_TIME_RANGE;
    if !(s.sample_time >= lo && s.sample_time <= hi) {
        return Err(format!("sample time {} s: must be between {lo} and {hi} s", s.sample_time));
    }
    s.logger.check()?;
    let ids: Vec<&str> = s.effects.iter().map(|(e, _)| e.id()).chain(s.physics.iter().map(|(k, _)| k.id())).chain(s.setup.iter().map(|k| k.id())).collect();
    if let Some(twice) = ids.iter().enumerate().find_map(|(i, id)| ids[..i].contains(id).then_some(id)) {
        return Err(format!("{twice} is given twice"));
    }
    for (e, values) in &s.effects {
        if values.len() != e.params().len() {
            return Err(format!("effect {} takes {} parameters", e.id(), e.params().len()));
        }
    }
    Ok(())
}

/// `nominal` with library `effects` applied (as a joint's rig bench applies them), and their
/// parameter values by name.
pub fn with_effects<J: RigJoint>(nominal: &J::Params, effects: &[(J::Effect, Vec<f64>)]) -> (J::Params, BTreeMap<String, f64>) {
    let mut params = nominal.clone();
    let mut values_by_name = BTreeMap::new();
    for (e, values) in effects {
        e.apply(nominal, values, &mut params);
        values_by_name.extend(e.params().iter().zip(values).map(|(p, v)| (p.name.to_string(), *v)));
    }
    (params, values_by_name)
}

/// The truth of a joint's generated recording: the right verdict (`unexplained` with physics
/// outside the library or a set-up error), what is in it, the nuisance of `params` as
/// recorded, and the supply `p_s`; the presets are the caller's.
pub fn scenario_truth<J: RigJoint>(scenario: &Scenario<J::Effect>, effect_params: BTreeMap<String, f64>, params: &J::Params, p_s: f64) -> RigTruth {
    let mut notes: Vec<String> = scenario.physics.iter().map(|(k, v)| k.note(v)).collect();
    notes.extend(scenario.setup.iter().map(|s| s.note().to_string()));
    let ids: Vec<&str> = scenario.effects.iter().map(|(e, _)| e.id()).collect();
    let effect = match (notes.is_empty(), ids.is_empty()) {
        (false, _) => "unexplained".to_string(),
        (true, true) => "none".to_string(),
        (true, false) => ids.join("+"),
    };
    let mut nuisance: BTreeMap<String, f64> = J::NUISANCE.iter().zip(J::nuisance(params)).map(|(n, v)| (n.name.to_string(), v)).collect();
    nuisance.insert("p_S".into(), p_s);
    RigTruth {
        preset: None,
        recorded_preset: None,
        effect,
        effect_params,
        physics_params: scenario.physics.iter().flat_map(|(k, v)| k.params().iter().zip(v).map(|(p, v)| (p.name.to_string(), *v))).collect(),
        note: notes.join("; "),
        nuisance,
        seed: scenario.seed,
        duration: scenario.duration,
        sample_time: scenario.sample_time,
    }
}

/// Simulates the rig `base` with everything `scenario` holds and returns the recording.
/// The random draws do not depend on the scenario, so two scenarios with one seed share
/// nuisance, supply, reference and sensor noise: a sensor fault or a set-up error changes
/// nothing but the columns it claims to.
pub fn record_rig(base: &Params, scenario: &Scenario) -> Result<(Table, RigTruth), String> {
    record_with(base, scenario, None)
}

/// `record_rig` with physics beyond the library besides: a closure term in one of the
/// model's equations (for tests of the closure, `closure.rs`).
pub fn record_with(base: &Params, scenario: &Scenario, beyond: Option<Term>) -> Result<(Table, RigTruth), String> {
    check_scenario(scenario)?;
    if let Some(other) = scenario.setup.iter().find(|s| !s.of_joint(false)) {
        return Err(format!("set-up error {} is the linear rig's (--preset cea_linear_*)", other.id()));
    }
    let physics = RigPhysics::new(&scenario.physics, scenario.logger.loop_time.unwrap_or(SAMPLE_TIME.max(scenario.sample_time)))?;
    let mut rng = ChaCha8Rng::seed_from_u64(scenario.seed);
    let mut params = base.clone();
    let nominal = Rotary::nuisance(base);
    Rotary::set_nuisance(&mut params, &[nominal[0] * rng.random_range(0.98..1.02), nominal[1] * rng.random_range(0.97..1.03)]);
    let supply = Supply { p_s: rng.random_range(60e5..210e5), p_t: 1e5 };
    let (params, effect_params) = with_effects::<Rotary>(&params, &scenario.effects);
    params.validate().map_err(|e| e.to_string())?;
    let truth = scenario_truth::<Rotary>(scenario, effect_params, &params, supply.p_s);

    let theta_0 = rng.random_range(-0.5..0.5);
    let reference = reference(&mut rng, scenario.duration, theta_0, &ROTARY_MOVES);
    let mut joint = Simulation::at_rest(ClosedParams { joint: params, term: beyond }, supply, theta_0, RIG_TOLERANCE)?;
    let resolver = Normal::new(0.0, RESOLVER_NOISE).expect("valid sigma");
    let transducer = Normal::new(0.0, PRESSURE_NOISE).expect("valid sigma");
    let columns = ["time", "u", "theta", "p_A", "p_B", "p_S", "p_T"];
    let setup = |s: SetupError| scenario.setup.contains(&s);
    let mut table = Table { columns: columns.iter().map(|c| c.to_string()).collect(), rows: Vec::with_capacity((scenario.duration / scenario.sample_time) as usize + 1) };
    let mut previous_theta: Option<f64> = None;
    let mut pending: VecDeque<f64> = std::iter::repeat_n(0.0, physics.delay_ticks()).collect();
    let mut commands = Vec::with_capacity(reference.len());
    let mut u = 0.0;
    let [theta_i, omega_i, p_a_i, p_b_i] = ["theta", "omega", "p_A", "p_B"].map(Rotary::state_index);
    let mut logger_rng = logger_rng(scenario.seed);
    instants(reference.len(), scenario.sample_time, &scenario.logger, &mut logger_rng, |now, control_period| {
        let t = now.t;
        let target = reference[now.reference];
        joint.advance_to(t).map_err(|e| format!("rig simulation failed: {e}"))?;
        let theta_m = quantise(joint.signal(theta_i) + resolver.sample(&mut rng), RESOLVER_QUANTUM);
        if now.sample {
            let mut pressure = |p: f64| quantise((p + transducer.sample(&mut rng)).min(PRESSURE_FULL_SCALE), PRESSURE_QUANTUM);
            let (sensed_a, sensed_b) = physics.sensed(joint.signal(p_a_i), joint.signal(p_b_i), t);
            let (p_a, p_b) = (pressure(sensed_a), pressure(sensed_b));
            let (p_s, p_t) = (pressure(supply.p_s), pressure(supply.p_t));
            if now.tick {
                u = controller(target, theta_m, &mut previous_theta, control_period);
            }
            let (p_a, p_b) = if setup(SetupError::SwappedChambers) { (p_b, p_a) } else { (p_a, p_b) };
            let u_column = if setup(SetupError::CommandSign) { -u } else { u };
            let theta_column = if setup(SetupError::ThetaSign) { -theta_m } else { theta_m };
            table.rows.push(vec![t, u_column, theta_column, p_a, p_b, p_s, p_t]);
        } else if now.tick {
            u = controller(target, theta_m, &mut previous_theta, control_period);
        }
        if now.tick {
            pending.push_back(physics.amplified(u));
            let applied = pending.pop_front().expect("one command per tick");
            let (theta, omega, p_a, p_b) = (joint.signal(theta_i), joint.signal(omega_i), joint.signal(p_a_i), joint.signal(p_b_i));
            joint.hold(applied, physics.torque(theta, omega, p_a, p_b));
            commands.push(applied);
            joint.hold_context(held_after(t, &commands, control_period));
            if physics.has_supply_line() {
                let port = physics.port_pressure(supply.p_s, supply.p_t, |p| joint.supply_flow(p));
                joint.set_supply_pressure(port);
            }
        }
        Ok(())
    })?;
    Ok((table, truth))
}

/// The rig's position controller on the measured angle, run every `period` s (1 ms on the rig).
fn controller(reference: f64, theta_m: f64, previous_theta: &mut Option<f64>, period: f64) -> f64 {
    let rate = previous_theta.map_or(0.0, |prev| (theta_m - prev) / period);
    *previous_theta = Some(theta_m);
    (3.0 * (reference - theta_m) - 0.08 * rate).clamp(-1.0, 1.0)
}
