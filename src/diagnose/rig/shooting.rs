//! Multiple shooting: the recording is cut into short windows, each simulated
//! from its own fitted initial state (position, velocity, p_A, p_B) with the recorded
//! command, so closed-loop drift cannot build up. Global parameters (the nuisance and the
//! effects' parameters) are shared by all windows; the window states are the locals of the
//! crate's least squares (arrow structure). Written once for every joint's rig bench
//! (`RigJoint`): the joint gives its physics, this its windowed model.

use super::{JointRig, RigJoint, Stopped};
use crate::diagnose::pipeline::{Effect as _, Part};
use crate::integrator::{integrate_to, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::least_squares::{cores, par_map, Block, LeastSquares};
use nalgebra::DMatrix;
use std::sync::Arc;

/// Local unknowns of a window: its initial position, velocity, p_A, p_B.
const LOCALS: usize = 4;
const LOCAL_STEPS: [f64; LOCALS] = [1e-6, 1e-5, 100.0, 100.0];

/// A joint's rig model with `effects` (none: the baseline) over the shooting windows of `part`.
pub struct Shooting<'a, J: RigJoint> {
    pub rig: &'a JointRig<'a, J>,
    pub effects: Vec<J::Effect>,
    /// The part of the recording whose windows it simulates.
    pub part: Part,
    /// What the model carries beyond the effects, its coefficients the last globals.
    pub closure: J::Closure,
}

struct Spool {
    omega_n: f64,
    zeta: f64,
    command: f64,
}

impl OdeSystem<2> for Spool {
    fn rhs(&self, y: &[f64; 2]) -> [f64; 2] {
        [y[1], self.omega_n * self.omega_n * (self.command - y[0]) - 2.0 * self.zeta * self.omega_n * y[1]]
    }
    fn jacobian(&self, _y: &[f64; 2]) -> [[f64; 2]; 2] {
        [[0.0, 1.0], [-self.omega_n * self.omega_n, -2.0 * self.zeta * self.omega_n]]
    }
}

/// Spool position and velocity at every sample `time`, from rest, driven by the recorded
/// command `u` held between samples; `dynamics` is natural frequency [Hz], damping ratio and
/// null bias. The spool does not depend on the rest of the model, so it is simulated once per
/// parameter set (by every joint bench whose valve is the flow servovalve).
pub fn spool_states(time: &[f64], u: &[f64], dynamics: [f64; 3], rtol: f64) -> Vec<[f64; 2]> {
    let [f_n, zeta, u_0] = dynamics;
    let omega_n = 2.0 * std::f64::consts::PI * f_n;
    let tol = Tolerances { rtol, atol: [rtol, rtol * omega_n] };
    let mut state = IntegratorState { t: time[0], y: [0.0, 0.0], h: 1e-4 };
    let mut stats = Stats::default();
    let mut out = Vec::with_capacity(time.len());
    for k in 0..time.len() {
        out.push(state.y);
        if k + 1 < time.len() {
            let spool = Spool { omega_n, zeta, command: (u[k] + u_0).clamp(-1.0, 1.0) };
            // A linear ODE with a bounded input cannot fail to integrate.
            integrate_to(&spool, &mut state, time[k + 1], &tol, &mut stats).expect("spool integration");
        }
    }
    out
}

impl<'a, J: RigJoint> Shooting<'a, J> {
    /// The model with `effects` on `part`, without a closure.
    pub fn new(rig: &'a JointRig<'a, J>, effects: &[J::Effect], part: Part) -> Shooting<'a, J> {
        Shooting { rig, effects: effects.to_vec(), part, closure: J::Closure::default() }
    }

    fn windows(&self) -> &'a [(usize, usize)] {
        self.rig.windows(self.part)
    }
}

impl<J: RigJoint> Shooting<'_, J> {
    fn global_steps(&self, g: &[f64]) -> Vec<f64> {
        let mut steps: Vec<f64> = J::NUISANCE.iter().zip(g).map(|(n, v)| 1e-5 * v.abs().max(n.scale)).collect();
        steps.extend(self.effects.iter().flat_map(|e| e.params().iter().map(|p| p.step)));
        steps.extend(J::closure_steps(&self.closure));
        steps
    }

    /// Parameters of the globals `g`.
    pub fn params_of(&self, g: &[f64]) -> J::Params {
        let mut p = self.rig.base.clone();
        J::set_nuisance(&mut p, g);
        let mut at = J::NUISANCE.len();
        for &e in &self.effects {
            let n = e.params().len();
            e.apply(&self.rig.base, &g[at..at + n], &mut p);
            at += n;
        }
        p
    }

    /// The model of the globals `g` and its spool trajectory.
    pub(crate) fn model_of(&self, g: &[f64]) -> (J::Model, Arc<Vec<[f64; 2]>>) {
        let model = J::model(self.params_of(g), &self.closure, g);
        let spool = self.rig.spool(J::params(&model));
        (model, spool)
    }

    fn window_len(&self, w: usize) -> usize {
        let (a, b) = self.windows()[w];
        (b - a) * self.rig.signals.len()
    }

    /// Initial guesses of the locals from the data: a line through the position at the window
    /// start, the pressures' means there.
    pub fn guess_locals(&self) -> Vec<Vec<f64>> {
        let rec = self.rig.rec;
        let balance = 0.5 * (self.rig.supply.p_s + self.rig.supply.p_t);
        self.windows()
            .iter()
            .map(|&(a, b)| {
                let [intercept, slope] = line_at_start(&rec.position, a, b, rec.dt());
                vec![intercept, slope, mean_at_start(rec.p_a.as_deref(), a, b, balance), mean_at_start(rec.p_b.as_deref(), a, b, balance)]
            })
            .collect()
    }

    /// The model in words: its effects (or "baseline") and its closure.
    fn name(&self) -> String {
        let effects = if self.effects.is_empty() { "baseline".to_string() } else { self.effects.iter().map(|e| e.id()).collect::<Vec<_>>().join("+") };
        match J::closure_name(&self.closure) {
            Some(closure) => format!("model {effects} with a closure term in the {closure}"),
            None => format!("model {effects}"),
        }
    }

    /// Simulates window `w` within its step budget (one over it is noted); false if it
    /// stopped short.
    fn simulate_window(&self, model: &J::Model, spool: &[[f64; 2]], w: usize, local: &[f64], visit: &mut dyn FnMut(usize, &dyn Fn(usize) -> f64)) -> bool {
        let simulated = J::simulate(self.rig, model, spool, self.windows()[w], local, self.rig.budgets(self.part)[w], visit);
        self.rig.note_steps(simulated.steps);
        if simulated.stopped == Some(Stopped::OverBudget) {
            self.rig.note_over_budget(self.name());
        }
        simulated.stopped.is_none()
    }

    /// Writes (prediction - measurement)/sigma of window `w`; false if the simulation stopped short.
    fn window_residuals(&self, model: &J::Model, spool: &[[f64; 2]], w: usize, local: &[f64], out: &mut [f64]) -> bool {
        let a = self.windows()[w].0;
        let (signals, states) = (&self.rig.signals, &self.rig.states);
        let ns = signals.len();
        self.simulate_window(model, spool, w, local, &mut |k, measured| {
            for (s, signal) in signals.iter().enumerate() {
                out[(k - a) * ns + s] = (measured(states[s]) - signal.values[k]) / signal.sigma;
            }
        })
    }

    /// Predicted signals at every sample of the windows (NaN elsewhere and after a failure).
    pub fn predictions(&self, g: &[f64], locals: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let (model, spool) = self.model_of(g);
        let mut out = vec![vec![f64::NAN; self.rig.rec.len()]; self.rig.signals.len()];
        for (w, local) in locals.iter().enumerate() {
            self.simulate_window(&model, &spool, w, local, &mut |k, measured| {
                for (s, o) in out.iter_mut().enumerate() {
                    o[k] = measured(self.rig.states[s]);
                }
            });
        }
        out
    }
}

/// Value and slope at sample `a` of the least-squares line through the first 25 samples of
/// `values` in [a, b) sampled every `dt`: a window's initial position and speed.
pub fn line_at_start(values: &[f64], a: usize, b: usize, dt: f64) -> [f64; 2] {
    let n = 25.min(b - a);
    let (mut st, mut stt, mut sy, mut sty) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let t = k as f64 * dt;
        st += t;
        stt += t * t;
        sy += values[a + k];
        sty += t * values[a + k];
    }
    let nf = n as f64;
    let slope = (nf * sty - st * sy) / (nf * stt - st * st);
    [(sy - slope * st) / nf, slope]
}

/// Mean of the first 5 samples of `values` in [a, b), or `fallback` where not recorded.
pub fn mean_at_start(values: Option<&[f64]>, a: usize, b: usize, fallback: f64) -> f64 {
    values.map_or(fallback, |v| v[a..a + 5.min(b - a)].iter().sum::<f64>() / 5.0f64.min((b - a) as f64))
}

/// Residuals of every window of `model` from its `locals`, on all cores; `window` writes a
/// window's residuals (`len` of them) and says whether its simulation succeeded (a failed
/// one gets `FAILED`).
pub fn all_windows<M: Sync>(locals: &[Vec<f64>], len: impl Fn(usize) -> usize + Sync, model: &M, window: impl Fn(&M, usize, &[f64], &mut [f64]) -> bool + Sync) -> Vec<Vec<f64>> {
    par_map(locals.len(), cores(), |w| {
        let mut r = vec![0.0; len(w)];
        if !window(model, w, &locals[w], &mut r) {
            r.fill(FAILED);
        }
        r
    })
}

/// The model of `g` with each global in turn moved by its step, and that step.
pub fn perturbations<M>(g: &[f64], steps: &[f64], model: impl Fn(&[f64]) -> M) -> Vec<(M, f64)> {
    (0..g.len())
        .map(|i| {
            let mut gi = g.to_vec();
            gi[i] += steps[i];
            (model(&gi), steps[i])
        })
        .collect()
}

/// Forward-difference blocks of a multiple-shooting problem, window by window on all cores:
/// the columns of each window's locals (moved by `local_steps`) at the `nominal` model and
/// those of every `perturbed` model. `window` writes a window's residuals of a model from
/// its locals and says whether the simulation succeeded (a failed one leaves its column 0).
pub fn forward_differences<M: Sync>(
    r: &[Vec<f64>],
    locals: &[Vec<f64>],
    local_steps: &[f64],
    nominal: &M,
    perturbed: &[(M, f64)],
    window: impl Fn(&M, usize, &[f64], &mut [f64]) -> bool + Sync,
) -> Vec<Block> {
    par_map(r.len(), cores(), |w| {
        let r = &r[w];
        let n = r.len();
        let mut tmp = vec![0.0; n];
        let mut column = |m: &M, local: &[f64], step: f64, j: usize, out: &mut DMatrix<f64>| {
            if window(m, w, local, &mut tmp) {
                for k in 0..n {
                    out[(k, j)] = (tmp[k] - r[k]) / step;
                }
            }
        };
        let mut jl = DMatrix::zeros(n, local_steps.len());
        for (j, &step) in local_steps.iter().enumerate() {
            let mut l = locals[w].clone();
            l[j] += step;
            column(nominal, &l, step, j, &mut jl);
        }
        let mut jg = DMatrix::zeros(n, perturbed.len());
        for (i, (m, step)) in perturbed.iter().enumerate() {
            column(m, &locals[w], *step, i, &mut jg);
        }
        Block { r: r.clone(), jl, jg }
    })
}

/// Residuals of a window whose simulation failed: far worse than any fit.
pub const FAILED: f64 = 1e6;

impl<J: RigJoint> LeastSquares for Shooting<'_, J> {
    fn residuals(&self, g: &[f64], locals: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
        Ok(all_windows(locals, |w| self.window_len(w), &self.model_of(g), |(model, spool), w, local, out| self.window_residuals(model, spool, w, local, out)))
    }

    /// Forward differences, window by window on all cores; the spool is simulated once per
    /// perturbed parameter set, not per window.
    fn linearise(&self, g: &[f64], locals: &[Vec<f64>], r: &[Vec<f64>], free_globals: bool) -> Result<Vec<Block>, String> {
        let perturbed = if free_globals { perturbations(g, &self.global_steps(g), |g| self.model_of(g)) } else { vec![] };
        Ok(forward_differences(r, locals, &LOCAL_STEPS, &self.model_of(g), &perturbed, |(model, spool), w, local, out| self.window_residuals(model, spool, w, local, out)))
    }

    /// Nuisance recalibration stays within a plausible band around the preset: it must not be
    /// able to stand in for missing physics. The effects stay within their bounds.
    fn bound(&self, g: &mut [f64]) {
        for ((v, n), nominal) in g.iter_mut().zip(J::NUISANCE).zip(J::nuisance(&self.rig.base)) {
            *v = v.clamp((1.0 - n.band) * nominal, (1.0 + n.band) * nominal);
        }
        let params = self.effects.iter().flat_map(|e| e.params());
        for (v, p) in g[J::NUISANCE.len()..].iter_mut().zip(params) {
            *v = v.clamp(p.lower, p.upper);
        }
    }
}
