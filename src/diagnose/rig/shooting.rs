//! Multiple shooting: the recording is cut into short windows, each simulated
//! from its own fitted initial state (theta, omega, p_A, p_B) with the recorded
//! command, so closed-loop drift cannot build up. Global parameters (nuisance
//! J, beta and an effect's parameters) are shared by all windows; the window
//! states are the locals of the crate's least squares (arrow structure).

use super::effects::Effect;
use crate::diagnose::pipeline::Effect as _;
use super::closure::{self, Term};
use super::model::{self, ClosedParams, Simulation};
use super::Rig;
use crate::integrator::{integrate_to, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::least_squares::{cores, par_map, Block, LeastSquares};
use crate::joints::flow_rotary::FlowJointParams as Params;
use nalgebra::DMatrix;
use std::sync::Arc;

/// Relative band of the nuisance recalibration of J and beta.
pub const NUISANCE_J: f64 = 0.10;
pub const NUISANCE_BETA: f64 = 0.15;

/// Local unknowns of a window: its initial theta, omega, p_A, p_B.
const LOCALS: usize = 4;
const LOCAL_STEPS: [f64; LOCALS] = [1e-6, 1e-5, 100.0, 100.0];

/// The rig's model with `effects` (none: the baseline) over shooting `windows`.
pub struct Shooting<'a> {
    pub rig: &'a Rig<'a>,
    pub effects: Vec<Effect>,
    pub windows: &'a [(usize, usize)],
    /// A closure term whose coefficients are the last globals (`closure.rs`).
    pub closure: Option<Term>,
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

impl Shooting<'_> {
    fn global_steps(&self, g: &[f64]) -> Vec<f64> {
        let mut steps = vec![1e-5 * g[0].abs().max(1e-3), 1e-5 * g[1].abs().max(1e6)];
        steps.extend(self.effects.iter().flat_map(|e| e.params().iter().map(|p| p.step)));
        if let Some(term) = &self.closure {
            steps.extend(term.coefs.iter().map(|_| term.step));
        }
        steps
    }

    /// The effects' parameter values among the globals `g`, each effect with its own.
    fn effect_values<'g>(&self, g: &'g [f64]) -> impl Iterator<Item = (Effect, &'g [f64])> + use<'_, 'g> {
        let mut at = model::NUISANCE.len();
        self.effects.iter().map(move |&e| {
            let n = e.params().len();
            at += n;
            (e, &g[at - n..at])
        })
    }

    /// Parameters of the globals `g`.
    pub fn params_of(&self, g: &[f64]) -> Params {
        let mut p = self.rig.base.clone();
        model::set_nuisance(&mut p, g);
        for (e, values) in self.effect_values(g) {
            e.apply(&self.rig.base, values, &mut p);
        }
        p
    }

    /// The model of the globals `g` and its spool trajectory.
    fn model_of(&self, g: &[f64]) -> (ClosedParams, Arc<Vec<[f64; 2]>>) {
        let params = self.closed_of(g);
        let spool = self.rig.spool(&params.joint);
        (params, spool)
    }

    /// The model of the globals `g`: parameters and the closure term with its coefficients.
    pub fn closed_of(&self, g: &[f64]) -> ClosedParams {
        let term = self.closure.as_ref().map(|t| Term { coefs: g[g.len() - t.coefs.len()..].to_vec(), ..t.clone() });
        ClosedParams { joint: self.params_of(g), term }
    }

    fn window_len(&self, w: usize) -> usize {
        let (a, b) = self.windows[w];
        (b - a) * self.rig.signals.len()
    }

    /// Initial guesses of the locals from the data: local polynomial fits at the window start.
    pub fn guess_locals(&self) -> Vec<Vec<f64>> {
        let rec = self.rig.rec;
        let balance = 0.5 * (self.rig.supply.p_s + self.rig.supply.p_t);
        self.windows
            .iter()
            .map(|&(a, b)| {
                let [intercept, slope] = line_at_start(&rec.theta, a, b, rec.dt());
                vec![intercept, slope, mean_at_start(rec.p_a.as_deref(), a, b, balance), mean_at_start(rec.p_b.as_deref(), a, b, balance)]
            })
            .collect()
    }

    /// Simulates window `w` from `local`, handing each sample's index and simulation to `visit`.
    /// Returns false if the integrator failed.
    fn simulate_window(&self, params: &ClosedParams, spool: &[[f64; 2]], w: usize, local: &[f64], mut visit: impl FnMut(usize, &Simulation)) -> bool {
        let (a, b) = self.windows[w];
        let rec = self.rig.rec;
        let Some(mut sim) = Simulation::from_state(params, self.rig.supply, spool[a], local, self.rig.settings.rtol, rec.time[a]) else {
            return false;
        };
        for k in a..b {
            if k > a && sim.advance_to(rec.time[k]).is_err() {
                return false;
            }
            visit(k, &sim);
            sim.hold(rec.u[k], rec.tau_ext.as_ref().map_or(0.0, |t| t[k]));
            if params.term.is_some() {
                sim.hold_context(closure::held_at(rec, k));
            }
        }
        true
    }

    /// Writes (prediction - measurement)/sigma of window `w`; false if the integrator failed.
    fn window_residuals(&self, params: &ClosedParams, spool: &[[f64; 2]], w: usize, local: &[f64], out: &mut [f64]) -> bool {
        let a = self.windows[w].0;
        let signals = &self.rig.signals;
        let states = &self.rig.states;
        let ns = signals.len();
        self.simulate_window(params, spool, w, local, |k, sim| {
            for (s, signal) in signals.iter().enumerate() {
                out[(k - a) * ns + s] = (sim.measured(states[s]) - signal.values[k]) / signal.sigma;
            }
        })
    }

    /// Predicted signals at every sample of the windows (NaN elsewhere and after a failure).
    pub fn predictions(&self, g: &[f64], locals: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let params = self.closed_of(g);
        let spool = self.rig.spool(&params.joint);
        let mut out = vec![vec![f64::NAN; self.rig.rec.len()]; self.rig.signals.len()];
        for (w, local) in locals.iter().enumerate() {
            self.simulate_window(&params, &spool, w, local, |k, sim| {
                for (s, o) in out.iter_mut().enumerate() {
                    o[k] = sim.measured(self.rig.states[s]);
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

impl LeastSquares for Shooting<'_> {
    fn residuals(&self, g: &[f64], locals: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
        Ok(all_windows(locals, |w| self.window_len(w), &self.model_of(g), |(params, spool), w, local, out| self.window_residuals(params, spool, w, local, out)))
    }

    /// Forward differences, window by window on all cores; the spool is simulated once per
    /// perturbed parameter set, not per window.
    fn linearise(&self, g: &[f64], locals: &[Vec<f64>], r: &[Vec<f64>], free_globals: bool) -> Result<Vec<Block>, String> {
        let perturbed = if free_globals { perturbations(g, &self.global_steps(g), |g| self.model_of(g)) } else { vec![] };
        Ok(forward_differences(r, locals, &LOCAL_STEPS, &self.model_of(g), &perturbed, |(params, spool), w, local, out| self.window_residuals(params, spool, w, local, out)))
    }

    /// Nuisance recalibration stays within a plausible band around the preset: it must not be
    /// able to stand in for missing physics.
    fn bound(&self, g: &mut [f64]) {
        let [j, beta] = model::nuisance(&self.rig.base);
        g[0] = g[0].clamp((1.0 - NUISANCE_J) * j, (1.0 + NUISANCE_J) * j);
        g[1] = g[1].clamp((1.0 - NUISANCE_BETA) * beta, (1.0 + NUISANCE_BETA) * beta);
        let params = self.effects.iter().flat_map(|e| e.params());
        for (v, p) in g[model::NUISANCE.len()..].iter_mut().zip(params) {
            *v = v.clamp(p.lower, p.upper);
        }
    }
}
