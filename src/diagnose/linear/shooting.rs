//! Multiple shooting of the linear joint, as the rotary rig's (`rig::shooting`): each window
//! simulated from its own fitted initial state (x, v, p_A, p_B; the supply node after the
//! passive jack starts at the recorded supply, its transient some milliseconds), the
//! recorded command held between samples, the spool from the once-simulated trajectory.

use super::effects::LinearEffect;
use super::{nuisance, set_nuisance, LinearRig, NUISANCE, NUISANCE_BETA};
use crate::diagnose::pipeline::Effect as _;
use crate::diagnose::rig::shooting::{all_windows, forward_differences, line_at_start, mean_at_start, perturbations};
use crate::joints::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint, LinearParams as Params};
use crate::least_squares::{Block, LeastSquares};
use std::sync::Arc;

/// Local unknowns of a window: its initial x, v, p_A, p_B.
const LOCALS: usize = 4;
const LOCAL_STEPS: [f64; LOCALS] = [1e-6, 1e-5, 100.0, 100.0];

/// The linear rig's model with `effects` (none: the baseline) over shooting `windows`.
pub struct LinearShooting<'a> {
    pub rig: &'a LinearRig<'a>,
    pub effects: Vec<LinearEffect>,
    pub windows: &'a [(usize, usize)],
}

impl LinearShooting<'_> {
    fn global_steps(&self, g: &[f64]) -> Vec<f64> {
        let mut steps = vec![1e-5 * g[0].abs().max(1e6)];
        steps.extend(self.effects.iter().flat_map(|e| e.params().iter().map(|p| p.step)));
        steps
    }

    /// Parameters of the globals `g`.
    pub fn params_of(&self, g: &[f64]) -> Params {
        let mut p = self.rig.base.clone();
        set_nuisance(&mut p, g);
        let mut at = NUISANCE.len();
        for &e in &self.effects {
            let n = e.params().len();
            e.apply(&self.rig.base, &g[at..at + n], &mut p);
            at += n;
        }
        p
    }

    /// The model of the globals `g` and its spool trajectory.
    fn model_of(&self, g: &[f64]) -> (Params, Arc<Vec<[f64; 2]>>) {
        let params = self.params_of(g);
        let spool = self.rig.spool(&params);
        (params, spool)
    }

    /// Initial guesses of the locals from the data: a line through x, the pressures' means.
    pub fn guess_locals(&self) -> Vec<Vec<f64>> {
        let rec = self.rig.rec;
        let balance = 0.5 * (self.rig.supply.p_s + self.rig.supply.p_t);
        self.windows
            .iter()
            .map(|&(a, b)| {
                let [x, v] = line_at_start(&rec.x, a, b, rec.dt());
                vec![x, v, mean_at_start(rec.p_a.as_deref(), a, b, balance), mean_at_start(rec.p_b.as_deref(), a, b, balance)]
            })
            .collect()
    }

    /// Simulates window `w` from `local`, handing each sample's index and state to `visit`.
    /// Returns false if the joint could not start there or the integrator failed.
    fn simulate_window(&self, params: &Params, spool: &[[f64; 2]], w: usize, local: &[f64], mut visit: impl FnMut(usize, &[f64; LinearAssembly::N])) -> bool {
        let (a, b) = self.windows[w];
        let rec = self.rig.rec;
        let supply = self.rig.supply;
        let init = LinearInitial { x_v: spool[a][0], p_a: Some(local[2]), p_b: Some(local[3]), p_sv: Some(supply.p_s), x: local[0], v: local[1] };
        let inputs = LinearInputs { u: 0.0, f_ext: 0.0, p_s: supply.p_s, p_t: supply.p_t };
        let Ok(mut joint) = LinearJoint::new(params.clone(), inputs, &init, self.rig.settings.rtol, rec.time[a]) else {
            return false;
        };
        joint.state.y[LinearAssembly::V_V] = spool[a][1];
        for k in a..b {
            if k > a && joint.advance_to(rec.time[k]).is_err() {
                return false;
            }
            visit(k, &joint.state.y);
            joint.inputs.u = rec.u[k];
            joint.inputs.f_ext = rec.f_ext.as_ref().map_or(0.0, |f| f[k]);
        }
        true
    }

    /// Writes (prediction - measurement)/sigma of window `w`; false if the simulation failed.
    fn window_residuals(&self, params: &Params, spool: &[[f64; 2]], w: usize, local: &[f64], out: &mut [f64]) -> bool {
        let a = self.windows[w].0;
        let (signals, states) = (&self.rig.signals, &self.rig.states);
        let ns = signals.len();
        self.simulate_window(params, spool, w, local, |k, y| {
            for (s, signal) in signals.iter().enumerate() {
                out[(k - a) * ns + s] = (y[states[s]] - signal.values[k]) / signal.sigma;
            }
        })
    }

    fn window_len(&self, w: usize) -> usize {
        let (a, b) = self.windows[w];
        (b - a) * self.rig.signals.len()
    }

    /// Predicted signals at every sample of the windows (NaN elsewhere and after a failure).
    pub fn predictions(&self, g: &[f64], locals: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let params = self.params_of(g);
        let spool = self.rig.spool(&params);
        let mut out = vec![vec![f64::NAN; self.rig.rec.len()]; self.rig.signals.len()];
        for (w, local) in locals.iter().enumerate() {
            self.simulate_window(&params, &spool, w, local, |k, y| {
                for (s, o) in out.iter_mut().enumerate() {
                    o[k] = y[self.rig.states[s]];
                }
            });
        }
        out
    }
}

impl LeastSquares for LinearShooting<'_> {
    fn residuals(&self, g: &[f64], locals: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
        Ok(all_windows(locals, |w| self.window_len(w), &self.model_of(g), |(params, spool), w, local, out| self.window_residuals(params, spool, w, local, out)))
    }

    /// Forward differences, window by window on all cores; the spool is simulated once per
    /// perturbed parameter set, not per window.
    fn linearise(&self, g: &[f64], locals: &[Vec<f64>], r: &[Vec<f64>], free_globals: bool) -> Result<Vec<Block>, String> {
        let perturbed = if free_globals { perturbations(g, &self.global_steps(g), |g| self.model_of(g)) } else { vec![] };
        Ok(forward_differences(r, locals, &LOCAL_STEPS, &self.model_of(g), &perturbed, |(params, spool), w, local, out| self.window_residuals(params, spool, w, local, out)))
    }

    /// The nuisance stays within its band around the preset, the effects within their bounds.
    fn bound(&self, g: &mut [f64]) {
        let [beta] = nuisance(&self.rig.base);
        g[0] = g[0].clamp((1.0 - NUISANCE_BETA) * beta, (1.0 + NUISANCE_BETA) * beta);
        let params = self.effects.iter().flat_map(|e| e.params());
        for (v, p) in g[NUISANCE.len()..].iter_mut().zip(params) {
            *v = v.clamp(p.lower, p.upper);
        }
    }
}
