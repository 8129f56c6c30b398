//! The linear joint of seed 000 §5 on its rig as a bench of the diagnosis pipeline: closed-loop
//! recordings of x (the cable potentiometer) and p_A, p_B (and v when recorded), multiple
//! shooting over 0.4 s windows, nuisance beta, eight candidate effects (the rotary
//! rig's ids where the physics is the same, and Table 4's viscous friction and constant
//! force). The result, its words and its report are the rotary rig's (`rig::Diagnosis`).

pub mod effects;
pub mod generator;
pub mod shooting;

use super::evidence::Rule;
use super::pipeline::{self, measure, Bench, Part, Plan, Signal, MAX_EFFECTS};
use super::recording_reader::LinearRecording;
use super::rig::equations::{flagged_spans, missed};
use super::rig::shooting::spool_states;
use super::rig::{self, Concluded, Diagnosis, MismatchWindow, Settings};
use crate::joints::linear::{LinearAssembly, LinearParams as Params};
use crate::joints::rotary::Supply;
use crate::least_squares::Solution;
use effects::LinearEffect;
use shooting::LinearShooting;
use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

/// Names of the nuisance parameters: the bulk modulus beta (as the rotary rig's). The moving
/// mass is not one: a linear rig's moving parts are weighed, and load.m sets the inertia and
/// the weight together, so a mass recalibration would be the very candidate `gravity_load`
/// (an unmodelled payload) and leave it no interval of its own.
pub const NUISANCE: &[&str] = &["beta"];
const NUISANCE_UNITS: &[(&str, &str)] = &[("beta", "Pa")];
/// Relative band of its recalibration, as the rotary rig's.
pub const NUISANCE_BETA: f64 = 0.15;

pub fn nuisance(p: &Params) -> [f64; 1] {
    [p.fluid.beta]
}

pub fn set_nuisance(p: &mut Params, values: &[f64]) {
    p.fluid.beta = values[0];
}

/// The spool's dynamics: natural frequency [Hz], damping ratio and null bias of the command.
pub fn spool_dynamics(p: &Params) -> [f64; 3] {
    [p.valve.f_n, p.valve.zeta, p.valve.u_0]
}

/// Index into the state vector of a measured signal.
pub fn state_index(signal: &str) -> usize {
    match signal {
        "x" => LinearAssembly::X,
        "v" => LinearAssembly::V,
        "p_A" => LinearAssembly::P_A,
        "p_B" => LinearAssembly::P_B,
        other => unreachable!("no state for signal {other}"),
    }
}

/// The linear joint's rig with its recording.
pub struct LinearRig<'a> {
    pub rec: &'a LinearRecording,
    pub base: Params,
    pub supply: Supply,
    pub settings: Settings,
    signals: Vec<Signal>,
    states: Vec<usize>,
    split: usize,
    parts: [Vec<(usize, usize)>; 2],
    base_spool: OnceLock<Arc<Vec<[f64; 2]>>>,
}

impl<'a> LinearRig<'a> {
    /// Stages 1 and 2: a recording read and checked (`LinearRecording::read_with`), its noise.
    pub fn new(rec: &'a LinearRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> LinearRig<'a> {
        let mut signals = vec![measure("x", &rec.x, 0.0)];
        for (name, values) in [("v", &rec.v), ("p_A", &rec.p_a), ("p_B", &rec.p_b)] {
            if let Some(v) = values {
                signals.push(measure(name, v, 0.0));
            }
        }
        let n = rec.len();
        let split = ((n as f64) * settings.train_fraction) as usize;
        LinearRig {
            rec,
            base: base.clone(),
            supply: rig::supply_of(rec.p_s.as_deref(), rec.p_t.as_deref(), preset_supply),
            settings: settings.clone(),
            states: signals.iter().map(|s| state_index(s.name)).collect(),
            signals,
            split,
            parts: [rig::windows(0, split, settings.window), rig::windows(split, n, settings.window)],
            base_spool: OnceLock::new(),
        }
    }

    /// Spool trajectory for `params`, from the cache when the valve dynamics are the base's.
    pub fn spool(&self, params: &Params) -> Arc<Vec<[f64; 2]>> {
        let dynamics = spool_dynamics(params);
        if dynamics == spool_dynamics(&self.base) {
            self.base_spool.get_or_init(|| Arc::new(spool_states(&self.rec.time, &self.rec.u, dynamics, self.settings.rtol))).clone()
        } else {
            Arc::new(spool_states(&self.rec.time, &self.rec.u, dynamics, self.settings.rtol))
        }
    }

    fn windows(&self, part: Part) -> &[(usize, usize)] {
        &self.parts[(part == Part::Heldout) as usize]
    }

    fn nuisance_warnings(&self, fitted: &[f64]) -> Vec<String> {
        let ranges = [("beta", "Pa", NUISANCE_BETA)];
        rig::nuisance_warnings(&ranges, &nuisance(&self.base), fitted)
    }

    /// Where a model's window-wise predictions err beyond the noise (the rotary rig's test,
    /// `equations::missed`), cut as the rotary rig's into 100 ms pieces each attributed to the
    /// signal that errs most there (the linear bench has no equation residuals yet) and to the
    /// motion from the measured x (extending, retracting, holding); like pieces merged.
    fn missed_windows(&self, predicted: &[Vec<f64>]) -> Vec<MismatchWindow> {
        let z = rig::shooting_z(&self.signals, predicted);
        let time = &self.rec.time;
        let piece = (0.1 / self.rec.dt()).round().max(1.0) as usize;
        let mut windows: Vec<MismatchWindow> = vec![];
        for (a, b) in flagged_spans(time, &missed(&z)) {
            let mut start = a;
            while start < b {
                let end = if b - start < 2 * piece { b } else { start + piece };
                let window = self.window(&z, start, end);
                match windows.last_mut() {
                    Some(last) if last.equation == window.equation && last.regime == window.regime && last.t_end >= time[start - 1] => last.t_end = window.t_end,
                    _ => windows.push(window),
                }
                start = end;
            }
        }
        windows
    }

    /// Samples [a, b) as a mismatch window: the signal that errs most, the motion.
    fn window(&self, z: &[Vec<f64>], a: usize, b: usize) -> MismatchWindow {
        let time = &self.rec.time;
        let sum_sq = |zs: &[f64]| zs[a..b].iter().filter(|v| v.is_finite()).map(|v| v * v).sum::<f64>();
        let worst = (0..z.len()).max_by(|&i, &j| sum_sq(&z[i]).total_cmp(&sum_sq(&z[j]))).expect("a signal");
        let speed = (self.rec.x[b - 1] - self.rec.x[a]) / (time[b - 1] - time[a]).max(1e-9);
        let regime = match speed {
            s if s > HOLDING => "extending",
            s if s < -HOLDING => "retracting",
            _ => "holding",
        };
        MismatchWindow { t_start: time[a], t_end: time[b - 1], equation: format!("prediction of {}", self.signals[worst].name), regime: regime.into() }
    }
}

/// Mean speed [m/s] below which a window holds its position: some potentiometer quanta per 100 ms.
const HOLDING: f64 = 0.02;

impl Bench for LinearRig<'_> {
    type Effect = LinearEffect;
    type Model<'b>
        = LinearShooting<'b>
    where
        Self: 'b;
    /// The rotary rig's thresholds: chi-squares are in units of the measured noise, and a
    /// right model leaves 0.92-1.03 per value on generated linear recordings too.
    const RULE: Rule = <rig::Rig<'static> as Bench>::RULE;

    fn plan(&self) -> Plan {
        rig::shooting_plan(self.settings.max_iterations, MAX_EFFECTS)
    }

    fn signals(&self) -> &[Signal] {
        &self.signals
    }

    fn time(&self) -> &[f64] {
        &self.rec.time
    }

    fn split(&self) -> usize {
        self.split
    }

    fn candidates(&self) -> &'static [LinearEffect] {
        &LinearEffect::ALL
    }

    fn nuisance_names(&self) -> &'static [&'static str] {
        NUISANCE
    }

    fn model(&self, effects: &[LinearEffect], part: Part) -> LinearShooting<'_> {
        LinearShooting { rig: self, effects: effects.to_vec(), windows: self.windows(part) }
    }

    fn nominal(&self) -> Vec<f64> {
        nuisance(&self.base).to_vec()
    }

    fn effect_starts(&self, effect: LinearEffect) -> Vec<Vec<f64>> {
        effect.starts(&self.base)
    }

    fn neutral(&self, effect: LinearEffect) -> Vec<f64> {
        effect.neutral(&self.base)
    }

    fn nuisance_at_bound(&self, nuisance: &[f64]) -> bool {
        !self.nuisance_warnings(nuisance).is_empty()
    }

    fn guess_locals(&self, part: Part) -> Vec<Vec<f64>> {
        self.model(&[], part).guess_locals()
    }

    fn predict(&self, model: &LinearShooting<'_>, solution: &Solution) -> Vec<Vec<f64>> {
        model.predictions(&solution.globals, &solution.locals)
    }

    fn nrmse(&self, residuals: &[Vec<f64>]) -> BTreeMap<String, f64> {
        rig::nrmse(&self.signals, self.windows(Part::Heldout), residuals)
    }
}

/// Diagnoses a linear rig recording against `base` (the preset's model, with
/// `preset_supply` where the recording has no supply pressures).
pub fn diagnose(rec: &LinearRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Diagnosis {
    let bench = LinearRig::new(rec, base, preset_supply, settings);
    let outcome = pipeline::run(&bench).expect("the linear rig's simulations report failure in their residuals");
    let baseline_pred: Vec<Vec<f64>> = outcome.traces.signals.iter().map(|t| t.baseline.clone()).collect();
    let mismatch_windows = bench.missed_windows(&baseline_pred);
    let remaining_windows = if outcome.model.effects.is_empty() {
        mismatch_windows.clone()
    } else {
        bench.missed_windows(&outcome.traces.signals.iter().map(|t| t.best.clone()).collect::<Vec<_>>())
    };
    let nuisance_warnings = bench.nuisance_warnings(outcome.model.tested.nuisance(NUISANCE.len()));
    let verdict = rig::settled_verdict(&outcome, &[], &nuisance_warnings, &mismatch_windows);
    let concluded = Concluded { verdict, warnings: nuisance_warnings, mismatch_windows, remaining_windows, closure: None, hint: None, equation_z: None, nuisance_units: NUISANCE_UNITS };
    rig::joint_diagnosis(&bench, outcome, concluded)
}

/// Table 4 by identification: viscous friction, dry friction and the constant force of a
/// recording, fitted jointly (with the nuisance) on a model of the rig without any friction
/// or constant force, as the seed identified them from the chamber pressures. Each value
/// with its 95 % interval, by the pipeline's fit and intervals.
pub fn identify_table4(rec: &LinearRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Result<Vec<pipeline::Estimate<LinearEffect>>, String> {
    let mut bare = base.clone();
    bare.friction.b_v = 0.0;
    bare.friction.f_s = (bare.friction.f_s - bare.friction.f_c).max(0.0);
    bare.friction.f_c = 0.0;
    bare.passive.b_v = 0.0;
    bare.passive.f_c = 0.0;
    // Table 4's offset is the constant force the chamber pressures see: the model keeps the
    // passive jacks' pressure force, so the offset identified is the seed's
    bare.load.f_offset = base.load.f_offset - table4_offset(base);
    let bench = LinearRig::new(rec, &bare, preset_supply, settings);
    let fitted = pipeline::fit(&bench, &[LinearEffect::ViscousFriction, LinearEffect::CoulombFriction, LinearEffect::ForceOffset])?;
    if !fitted.converged {
        return Err(format!("the identification did not converge in {} iterations", settings.max_iterations));
    }
    Ok(fitted.estimates(&bench))
}

/// Table 4's offset of a parameter set: the constant force resisting extension that the
/// primary jack's chamber pressures see at rest at the nominal supply, gravity excluded.
pub fn table4_offset(p: &Params) -> f64 {
    let s = crate::joints::linear::LINEAR_SUPPLY;
    p.resisting_force_at_rest(s.p_s, s.p_t) - p.load.gravity()
}
