//! Multiple shooting: the recording is cut into short windows, each simulated
//! from its own fitted initial state (theta, omega, p_A, p_B) with the recorded
//! command, so closed-loop drift cannot build up. Global parameters (nuisance
//! J, beta and an effect's parameters) are shared by all windows and fitted by
//! Levenberg–Marquardt on the arrow-structured normal equations.

use super::effects::Effect;
use super::recording::Recording;
use crate::integrator::{integrate_to, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::joints::flow_rotary::{FlowJoint, FlowJointParams as Params, FlowRotary};
use crate::joints::rotary::{RotaryInitial, RotaryInputs, Supply};

const THETA: usize = FlowRotary::THETA;
const OMEGA: usize = FlowRotary::OMEGA;
const P_A: usize = FlowRotary::P_A;
const P_B: usize = FlowRotary::P_B;
use nalgebra::{DMatrix, DVector};

/// A measured signal the windows are compared with.
#[derive(Debug, Clone)]
pub struct Signal {
    pub name: &'static str,
    /// Index into the state vector.
    pub state: usize,
    pub values: Vec<f64>,
    pub sigma: f64,
}

/// Relative band of the nuisance recalibration of J and beta.
pub const NUISANCE_J: f64 = 0.10;
pub const NUISANCE_BETA: f64 = 0.15;
/// LM stops when an iteration lowers chi-square by less than this (in units of sigma^2):
/// a change of 1 is one standard deviation of a parameter, so this leaves ~0.1 sigma.
const CHI2_TOLERANCE: f64 = 0.02;

/// Local unknowns of a window: its initial theta, omega, p_A, p_B.
pub type Local = [f64; 4];
const LOCAL_STEPS: Local = [1e-6, 1e-5, 100.0, 100.0];

#[derive(Clone)]
pub struct Problem<'a> {
    pub rec: &'a Recording,
    pub base: Params,
    pub supply: Supply,
    pub effect: Option<Effect>,
    pub signals: &'a [Signal],
    pub windows: Vec<(usize, usize)>,
    pub rtol: f64,
    /// Spool trajectory of the base parameters, shared by every parameter set with the same valve dynamics.
    pub base_spool: std::sync::OnceLock<std::sync::Arc<Vec<[f64; 2]>>>,
}

/// A fitted model: global values, per-window locals, and the fit's statistics.
#[derive(Debug, Clone)]
pub struct Fit {
    pub globals: Vec<f64>,
    pub locals: Vec<Local>,
    pub chi2: f64,
    pub n_residuals: usize,
    /// Covariance of the globals (unscaled: residuals are in units of sensor sigma).
    pub covariance: DMatrix<f64>,
    /// Cluster-robust covariance of the globals, windows as clusters.
    pub robust_covariance: DMatrix<f64>,
    pub iterations: usize,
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

/// Spool position and velocity at every sample, from rest, driven by the recorded command.
/// The spool does not depend on the rest of the model, so it is simulated once per parameter set.
pub fn spool_states(rec: &Recording, params: &Params, rtol: f64) -> Vec<[f64; 2]> {
    let omega_n = 2.0 * std::f64::consts::PI * params.valve.f_n;
    let tol = Tolerances { rtol, atol: [rtol, rtol * omega_n] };
    let mut state = IntegratorState { t: rec.time[0], y: [0.0, 0.0], h: 1e-4 };
    let mut stats = Stats::default();
    let mut out = Vec::with_capacity(rec.len());
    for k in 0..rec.len() {
        out.push(state.y);
        if k + 1 < rec.len() {
            let spool = Spool { omega_n, zeta: params.valve.zeta, command: (rec.u[k] + params.valve.u_0).clamp(-1.0, 1.0) };
            // A linear ODE with a bounded input cannot fail to integrate.
            integrate_to(&spool, &mut state, rec.time[k + 1], &tol, &mut stats).expect("spool integration");
        }
    }
    out
}

impl Problem<'_> {
    pub fn n_globals(&self) -> usize {
        2 + self.effect.map_or(0, |e| e.params().len())
    }

    /// Global parameter vector [J, beta, effect...] of the unmodified base.
    pub fn neutral_globals(&self) -> Vec<f64> {
        let mut g = vec![self.base.load.j, self.base.fluid.beta];
        if let Some(e) = self.effect {
            g.extend(e.neutral(&self.base));
        }
        g
    }

    pub fn global_names(&self) -> Vec<&'static str> {
        let mut names = vec!["J", "beta"];
        if let Some(e) = self.effect {
            names.extend(e.params().iter().map(|p| p.name));
        }
        names
    }

    fn global_steps(&self, g: &[f64]) -> Vec<f64> {
        let mut steps = vec![1e-5 * g[0].abs().max(1e-3), 1e-5 * g[1].abs().max(1e6)];
        if let Some(e) = self.effect {
            steps.extend(e.params().iter().map(|p| p.step));
        }
        steps
    }

    fn clamp_globals(&self, g: &mut [f64]) {
        // Nuisance recalibration stays within a plausible band around the preset:
        // it must not be able to stand in for missing physics.
        g[0] = g[0].clamp((1.0 - NUISANCE_J) * self.base.load.j, (1.0 + NUISANCE_J) * self.base.load.j);
        g[1] = g[1].clamp((1.0 - NUISANCE_BETA) * self.base.fluid.beta, (1.0 + NUISANCE_BETA) * self.base.fluid.beta);
        if let Some(e) = self.effect {
            for (v, p) in g[2..].iter_mut().zip(e.params()) {
                *v = v.clamp(p.lower, p.upper);
            }
        }
    }

    /// Spool trajectory for `params`, from the cache when the valve dynamics are the base's.
    pub fn spool(&self, params: &Params) -> std::sync::Arc<Vec<[f64; 2]>> {
        let same = |a: &Params, b: &Params| a.valve.u_0 == b.valve.u_0 && a.valve.f_n == b.valve.f_n && a.valve.zeta == b.valve.zeta;
        if same(params, &self.base) {
            self.base_spool.get_or_init(|| std::sync::Arc::new(spool_states(self.rec, &self.base, self.rtol))).clone()
        } else {
            std::sync::Arc::new(spool_states(self.rec, params, self.rtol))
        }
    }

    pub fn params_of(&self, g: &[f64]) -> Params {
        let mut p = self.base.clone();
        p.load.j = g[0];
        p.fluid.beta = g[1];
        if let Some(e) = self.effect {
            e.apply(&self.base, &g[2..], &mut p);
        }
        p
    }

    pub fn window_len(&self, w: usize) -> usize {
        let (a, b) = self.windows[w];
        (b - a) * self.signals.len()
    }

    /// Initial guesses of the locals from the data: local polynomial fits at the window start.
    pub fn guess_locals(&self) -> Vec<Local> {
        let rec = self.rec;
        let dt = rec.dt();
        self.windows
            .iter()
            .map(|&(a, b)| {
                let n = 25.min(b - a);
                // Least-squares line through the first n samples of theta.
                let (mut st, mut stt, mut sy, mut sty) = (0.0, 0.0, 0.0, 0.0);
                for k in 0..n {
                    let t = k as f64 * dt;
                    st += t;
                    stt += t * t;
                    sy += rec.theta[a + k];
                    sty += t * rec.theta[a + k];
                }
                let nf = n as f64;
                let slope = (nf * sty - st * sy) / (nf * stt - st * st);
                let intercept = (sy - slope * st) / nf;
                let mean = |v: &Option<Vec<f64>>, fallback: f64| v.as_ref().map_or(fallback, |v| v[a..a + 5.min(b - a)].iter().sum::<f64>() / 5.0f64.min((b - a) as f64));
                let balance = 0.5 * (self.supply.p_s + self.supply.p_t);
                [intercept, slope, mean(&rec.p_a, balance), mean(&rec.p_b, balance)]
            })
            .collect()
    }

    /// Simulates window `w` from `local` and writes (prediction - measurement)/sigma.
    /// Returns false if the integrator failed.
    pub fn window_residuals(&self, params: &Params, spool: &[[f64; 2]], w: usize, local: &Local, out: &mut [f64]) -> bool {
        let (a, b) = self.windows[w];
        let rec = self.rec;
        let init = RotaryInitial { x_v: spool[a][0], p_a: Some(local[2]), p_b: Some(local[3]), theta: local[0], omega: local[1] };
        let Ok(mut joint) = FlowJoint::new(params.clone(), RotaryInputs::new(0.0, 0.0, self.supply), &init, self.rtol, rec.time[a]) else {
            return false;
        };
        joint.state.y[1] = spool[a][1];
        let ns = self.signals.len();
        for k in a..b {
            if k > a && joint.advance_to(rec.time[k]).is_err() {
                return false;
            }
            let y = &joint.state.y;
            for (s, signal) in self.signals.iter().enumerate() {
                out[(k - a) * ns + s] = (y[signal.state] - signal.values[k]) / signal.sigma;
            }
            joint.inputs.u = rec.u[k];
            joint.inputs.tau_ext = rec.tau_ext.as_ref().map_or(0.0, |t| t[k]);
        }
        true
    }

    /// Predicted states of window `w` at its samples (for plots).
    pub fn window_prediction(&self, params: &Params, spool: &[[f64; 2]], w: usize, local: &Local) -> Vec<[f64; 6]> {
        let (a, b) = self.windows[w];
        let rec = self.rec;
        let init = RotaryInitial { x_v: spool[a][0], p_a: Some(local[2]), p_b: Some(local[3]), theta: local[0], omega: local[1] };
        let mut out = Vec::with_capacity(b - a);
        let Ok(mut joint) = FlowJoint::new(params.clone(), RotaryInputs::new(0.0, 0.0, self.supply), &init, self.rtol, rec.time[a]) else { return out };
        joint.state.y[1] = spool[a][1];
        for k in a..b {
            if k > a && joint.advance_to(rec.time[k]).is_err() {
                break;
            }
            out.push(joint.state.y);
            joint.inputs.u = rec.u[k];
            joint.inputs.tau_ext = rec.tau_ext.as_ref().map_or(0.0, |t| t[k]);
        }
        out
    }
}

/// Residuals and Jacobians of one window.
struct Block {
    r: Vec<f64>,
    /// d r / d local, row-major n x 4.
    jl: Vec<[f64; 4]>,
    /// d r / d global, row-major n x G.
    jg: Vec<Vec<f64>>,
}

const FAILED: f64 = 1e6;

/// Runs `f` over the windows on all cores, keeping window order.
fn par_windows<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(n.max(1));
    let chunk = n.div_ceil(threads.max(1));
    std::thread::scope(|scope| {
        let f = &f;
        let handles: Vec<_> = (0..threads)
            .map(|t| scope.spawn(move || (t * chunk..((t + 1) * chunk).min(n)).map(f).collect::<Vec<T>>()))
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("window worker")).collect()
    })
}

impl Problem<'_> {
    fn residuals_all(&self, g: &[f64], locals: &[Local]) -> Vec<Vec<f64>> {
        let params = self.params_of(g);
        let spool = self.spool(&params);
        par_windows(self.windows.len(), |w| {
            let mut r = vec![0.0; self.window_len(w)];
            if !self.window_residuals(&params, &spool, w, &locals[w], &mut r) {
                r.fill(FAILED);
            }
            r
        })
    }

    fn blocks(&self, g: &[f64], locals: &[Local], fit_globals: bool) -> Vec<Block> {
        let params = self.params_of(g);
        let spool = self.spool(&params);
        let steps = self.global_steps(g);
        let perturbed: Vec<(Params, std::sync::Arc<Vec<[f64; 2]>>, f64)> = if fit_globals {
            (0..g.len())
                .map(|i| {
                    let mut gi = g.to_vec();
                    gi[i] += steps[i];
                    let pi = self.params_of(&gi);
                    let si = self.spool(&pi);
                    (pi, si, steps[i])
                })
                .collect()
        } else {
            vec![]
        };
        par_windows(self.windows.len(), |w| {
            let n = self.window_len(w);
            let mut r = vec![0.0; n];
            if !self.window_residuals(&params, &spool, w, &locals[w], &mut r) {
                r.fill(FAILED);
            }
            let mut jl = vec![[0.0; 4]; n];
            let mut tmp = vec![0.0; n];
            for j in 0..4 {
                let mut l = locals[w];
                l[j] += LOCAL_STEPS[j];
                let ok = self.window_residuals(&params, &spool, w, &l, &mut tmp);
                for k in 0..n {
                    jl[k][j] = if ok { (tmp[k] - r[k]) / LOCAL_STEPS[j] } else { 0.0 };
                }
            }
            let mut jg = vec![vec![0.0; perturbed.len()]; n];
            for (i, (pi, si, step)) in perturbed.iter().enumerate() {
                let ok = self.window_residuals(pi, si, w, &locals[w], &mut tmp);
                for k in 0..n {
                    jg[k][i] = if ok { (tmp[k] - r[k]) / step } else { 0.0 };
                }
            }
            Block { r, jl, jg }
        })
    }

    /// Levenberg–Marquardt over the globals (if `fit_globals`) and every window's locals.
    pub fn fit(&self, globals: Vec<f64>, locals: Vec<Local>, fit_globals: bool, max_iterations: usize) -> Fit {
        let ng = if fit_globals { globals.len() } else { 0 };
        let mut g = globals;
        let mut l = locals;
        let chi2_of = |res: &[Vec<f64>]| res.iter().flatten().map(|r| r * r).sum::<f64>();
        let mut chi2 = chi2_of(&self.residuals_all(&g, &l));
        let mut lambda = 1e-3;
        let mut iterations = 0;
        // Undamped Schur complement of the last linearisation: the globals' information matrix.
        let mut information = DMatrix::<f64>::zeros(ng, ng);
        let mut scores: Vec<DVector<f64>> = vec![];
        while iterations < max_iterations {
            iterations += 1;
            let blocks = self.blocks(&g, &l, fit_globals);
            // Normal equations: per window A_w = Jl'Jl (4x4), B_w = Jl'Jg (4xG), plus globals Jg'Jg.
            let mut agg = DMatrix::<f64>::zeros(ng, ng);
            let mut bg = DVector::<f64>::zeros(ng);
            let mut per_window = Vec::with_capacity(blocks.len());
            for block in &blocks {
                let n = block.r.len();
                let jl = DMatrix::from_fn(n, 4, |k, j| block.jl[k][j]);
                let jg = DMatrix::from_fn(n, ng, |k, i| block.jg[k][i]);
                let r = DVector::from_column_slice(&block.r);
                agg += jg.transpose() * &jg;
                bg += jg.transpose() * &r;
                per_window.push((jl.transpose() * &jl, jl.transpose() * &jg, jl.transpose() * &r));
            }
            information = agg.clone();
            scores.clear();
            for ((a, b, rl), block) in per_window.iter().zip(&blocks) {
                let ainv = a.clone().try_inverse().unwrap_or_else(|| DMatrix::zeros(4, 4));
                information -= b.transpose() * &ainv * b;
                // This window's gradient of chi2/2 in the globals, with its locals eliminated.
                let n = block.r.len();
                let jg = DMatrix::from_fn(n, ng, |k, i| block.jg[k][i]);
                scores.push(jg.transpose() * DVector::from_column_slice(&block.r) - b.transpose() * &ainv * rl);
            }
            let mut improved = false;
            for _ in 0..8 {
                // Marquardt damping on the diagonal; eliminate the locals (Schur complement).
                let damp = |m: &DMatrix<f64>| {
                    let mut d = m.clone();
                    for i in 0..d.nrows() {
                        d[(i, i)] += lambda * m[(i, i)].max(1e-12);
                    }
                    d
                };
                let mut s = damp(&agg);
                let mut rhs = bg.clone();
                let mut inverses = Vec::with_capacity(per_window.len());
                for (a, b, rl) in &per_window {
                    let ainv = damp(a).try_inverse().unwrap_or_else(|| DMatrix::zeros(4, 4));
                    s -= b.transpose() * &ainv * b;
                    rhs -= b.transpose() * &ainv * rl;
                    inverses.push(ainv);
                }
                let dg = if ng > 0 { s.lu().solve(&(-&rhs)).unwrap_or_else(|| DVector::zeros(ng)) } else { DVector::zeros(0) };
                let mut g_new = g.clone();
                for i in 0..ng {
                    g_new[i] += dg[i];
                }
                self.clamp_globals(&mut g_new);
                let l_new: Vec<Local> = per_window
                    .iter()
                    .zip(&inverses)
                    .zip(&l)
                    .map(|(((_, b, rl), ainv), lw)| {
                        let dl = -(ainv * (rl + b * &dg));
                        [lw[0] + dl[0], lw[1] + dl[1], lw[2] + dl[2], lw[3] + dl[3]]
                    })
                    .collect();
                let chi2_new = chi2_of(&self.residuals_all(&g_new, &l_new));
                if chi2_new < chi2 {
                    improved = chi2 - chi2_new > CHI2_TOLERANCE;
                    g = g_new;
                    l = l_new;
                    chi2 = chi2_new;
                    lambda = (lambda * 0.2).max(1e-9);
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        let (covariance, robust_covariance) = if ng > 0 {
            let inverse = information.try_inverse().unwrap_or_else(|| DMatrix::from_element(ng, ng, f64::INFINITY));
            // Cluster-robust (sandwich) covariance with the windows as clusters: honest when the
            // residuals within a window are correlated (resolver quantisation during holds).
            let clusters = scores.len() as f64;
            let meat = scores.iter().fold(DMatrix::<f64>::zeros(ng, ng), |m, s| m + s * s.transpose());
            let correction = clusters / (clusters - ng as f64).max(1.0);
            let robust = &inverse * meat * &inverse * correction;
            (inverse, robust)
        } else {
            (DMatrix::zeros(0, 0), DMatrix::zeros(0, 0))
        };
        let n_residuals = (0..self.windows.len()).map(|w| self.window_len(w)).sum();
        Fit { globals: g, locals: l, chi2, n_residuals, covariance, robust_covariance, iterations }
    }
}

/// Signals of a recording that the windows are compared with, with their noise.
pub fn signals(rec: &Recording, noise: &dyn Fn(&[f64]) -> f64) -> Vec<Signal> {
    let mut out = vec![Signal { name: "theta", state: THETA, values: rec.theta.clone(), sigma: noise(&rec.theta) }];
    for (name, state, values) in [("omega", OMEGA, &rec.omega), ("p_A", P_A, &rec.p_a), ("p_B", P_B, &rec.p_b)] {
        if let Some(v) = values {
            out.push(Signal { name, state, values: v.clone(), sigma: noise(v) });
        }
    }
    out
}
