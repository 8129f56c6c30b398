//! Steady states, pressure-gain curve, small-signal frequency response, bandwidth and
//! the eq. 30 reduction of the pressure servovalve model.

use crate::integrator::{integrate_to, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::joints::blocked_ports::{self as bench, HeldBench};
use crate::physics::pressure_valve::{self as model, PvInputs, PvParams, State, N, P_1, P_2, X_S};
use crate::least_squares::{minimise, Block, LeastSquares, Options, Stop};
use nalgebra::{Complex, DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Pa/A -> bar/mA.
pub const PA_PER_A_TO_BAR_PER_MA: f64 = 1e-5 * 1e-3;
/// m3/s -> L/min.
pub const M3S_TO_LPM: f64 = 6e4;

fn tolerances(p: &PvParams) -> Tolerances<N> {
    let s = model::state_scales(p);
    Tolerances { rtol: 1e-6, atol: s.map(|v| v * 1e-7) }
}

/// Integrates from `y0` over `duration` with held inputs.
pub fn simulate(p: &PvParams, inp: PvInputs, y0: State, duration: f64) -> Result<State, String> {
    let sys = HeldBench::new(p, inp);
    let mut st = IntegratorState { t: 0.0, y: y0, h: 1e-6 };
    let mut stats = Stats::default();
    integrate_to(&sys, &mut st, duration, &tolerances(p), &mut stats).map_err(|e| e.to_string())?;
    Ok(st.y)
}

/// Time response to a current signal i(t), sampled every `dt`; returns (t, state) rows.
pub fn simulate_signal(
    p: &PvParams,
    y0: State,
    current: impl Fn(f64) -> f64,
    t_end: f64,
    dt: f64,
) -> Result<Vec<(f64, State)>, String> {
    let mut sys = HeldBench::new(p, PvInputs { current: current(0.0), f_ext: 0.0 });
    let mut st = IntegratorState { t: 0.0, y: y0, h: 1e-6 };
    let mut stats = Stats::default();
    let tol = tolerances(p);
    let n = (t_end / dt).round() as usize;
    let mut out = vec![(0.0, y0)];
    for k in 1..=n {
        let t = k as f64 * dt;
        // current sampled at the interval midpoint (zero-order hold of a fine grid)
        sys.inputs.current = current(t - 0.5 * dt);
        integrate_to(&sys, &mut st, t, &tol, &mut stats).map_err(|e| e.to_string())?;
        out.push((t, st.y));
    }
    Ok(out)
}

/// Newton polish of a steady state (rhs = 0), with the step limited in scaled units.
fn newton(p: &PvParams, inp: &PvInputs, mut y: State) -> Result<State, String> {
    let scales = model::state_scales(p);
    let sys = HeldBench::new(p, *inp);
    for _ in 0..40 {
        let (f, jac) = sys.rhs_and_jacobian(&y);
        let a = DMatrix::from_fn(N, N, |i, j| jac[i][j] * scales[j]);
        let b = DVector::from_fn(N, |i, _| -f[i]);
        let dz = a.lu().solve(&b).ok_or("singular Jacobian in the steady-state solve")?;
        let big = dz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let damp = if big > 0.05 { 0.05 / big } else { 1.0 };
        for j in 0..N {
            y[j] += damp * dz[j] * scales[j];
        }
        if big < 1e-9 {
            return Ok(y);
        }
    }
    Err("steady-state Newton did not converge".into())
}

/// Steady state for held inputs, from a guess: a pseudo-transient settle, then Newton.
pub fn steady_state(p: &PvParams, inp: PvInputs, guess: State, settle: f64) -> Result<State, String> {
    let y = simulate(p, inp, guess, settle)?;
    newton(p, &inp, y)
}

/// Steady state at null (zero current).
pub fn null_state(p: &PvParams) -> Result<State, String> {
    steady_state(p, PvInputs::default(), model::null_guess(p), 0.3)
}

/// Load pressure difference P_1 - P_2 [Pa].
pub fn delta_p(y: &State) -> f64 {
    y[P_1] - y[P_2]
}

/// One point of the pressure-gain curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GainPoint {
    pub current_ma: f64,
    pub delta_p_bar: f64,
    pub x_s_um: f64,
    pub pilot_dp_bar: f64,
}

/// Blocked-port pressure-gain curve: steady Delta p for currents `currents_ma` (continuation from null).
pub fn gain_curve(p: &PvParams, currents_ma: &[f64]) -> Result<Vec<GainPoint>, String> {
    let y0 = null_state(p)?;
    let mut out = Vec::with_capacity(currents_ma.len());
    // continuation outward from null in both directions
    let mut order: Vec<usize> = (0..currents_ma.len()).collect();
    order.sort_by(|&a, &b| currents_ma[a].abs().total_cmp(&currents_ma[b].abs()));
    let mut pos = y0;
    let mut neg = y0;
    let mut states = vec![y0; currents_ma.len()];
    for &k in &order {
        let i = currents_ma[k];
        let guess = if i >= 0.0 { pos } else { neg };
        let y = steady_state(p, PvInputs { current: i * 1e-3, f_ext: 0.0 }, guess, 0.1)?;
        if i >= 0.0 { pos = y } else { neg = y }
        states[k] = y;
    }
    for (k, y) in states.iter().enumerate() {
        out.push(GainPoint {
            current_ma: currents_ma[k],
            delta_p_bar: delta_p(y) * 1e-5,
            x_s_um: y[X_S] * 1e6,
            pilot_dp_bar: (y[model::P_R] - y[model::P_L]) * 1e-5,
        });
    }
    Ok(out)
}

/// Steady blocked-port Delta p [Pa] at a current [A].
pub fn delta_p_at(p: &PvParams, current: f64) -> Result<f64, String> {
    let y0 = null_state(p)?;
    // approach in a few steps for a robust continuation
    let mut y = y0;
    for k in 1..=4 {
        y = steady_state(p, PvInputs { current: current * k as f64 / 4.0, f_ext: 0.0 }, y, 0.1)?;
    }
    Ok(delta_p(&y))
}

/// Threshold / resolution [Pa]: the band of Delta p in which the spool's static friction
/// holds it, i.e. Delta p with +f_stiction minus Delta p with -f_stiction, at `current`.
pub fn resolution(p: &PvParams, current: f64) -> Result<f64, String> {
    let y0 = null_state(p)?;
    let mut y = y0;
    for k in 1..=4 {
        y = steady_state(p, PvInputs { current: current * k as f64 / 4.0, f_ext: 0.0 }, y, 0.1)?;
    }
    let plus = steady_state(p, PvInputs { current, f_ext: p.f_stiction }, y, 0.05)?;
    let minus = steady_state(p, PvInputs { current, f_ext: -p.f_stiction }, y, 0.05)?;
    Ok(delta_p(&plus) - delta_p(&minus))
}

/// Flow out of outlet 1 to the atmosphere with open ports [m3/s] at `current` [A].
pub fn open_port_flow(p: &PvParams, current: f64, a_out: f64) -> Result<f64, String> {
    let po = PvParams { a_out, ..p.clone() };
    let mut y = null_state(&po)?;
    for k in 1..=4 {
        y = steady_state(&po, PvInputs { current: current * k as f64 / 4.0, f_ext: 0.0 }, y, 0.1)?;
    }
    Ok(model::flows(&po, &y).q_out[0].abs())
}

/// Internal leakage at null with blocked ports: everything drawn from the supply [m3/s].
pub fn internal_leak(p: &PvParams) -> Result<f64, String> {
    let y = null_state(p)?;
    Ok(model::flows(p, &y).supply())
}

/// Small-signal linearisation around a steady state in scaled states z = dy / scale:
/// z' = A z + B di, d(Delta p) = C z.
pub struct Linear {
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
    pub c: DVector<f64>,
}

/// The current and f_ext enter the model additively, so the Jacobian at a state does not
/// depend on them: `y` may be the steady state of any current.
pub fn linearise(p: &PvParams, y: &State) -> Linear {
    let jac = bench::jacobian(&HeldBench::new(p, PvInputs::default()), y);
    let bcol = model::input_column(p);
    // in scaled states z = y / scale: the raw matrix spans twenty decades
    let s = model::state_scales(p);
    let mut c = DVector::zeros(N);
    c[P_1] = s[P_1];
    c[P_2] = -s[P_2];
    Linear {
        a: DMatrix::from_fn(N, N, |i, j| jac[i][j] * s[j] / s[i]),
        b: DVector::from_fn(N, |i, _| bcol[i] / s[i]),
        c,
    }
}

impl Linear {
    /// H(j 2 pi f) = C (j w I - A)^-1 B [Pa/A].
    pub fn response(&self, f_hz: f64) -> Complex<f64> {
        let w = 2.0 * PI * f_hz;
        let m = DMatrix::from_fn(N, N, |i, j| {
            let d = if i == j { Complex::new(0.0, w) } else { Complex::new(0.0, 0.0) };
            d - Complex::new(self.a[(i, j)], 0.0)
        });
        let b = DVector::from_fn(N, |i, _| Complex::new(self.b[i], 0.0));
        let x = m.lu().solve(&b).expect("regular (jwI - A)");
        (0..N).map(|i| x[i] * self.c[i]).sum()
    }

    /// Static gain -C A^-1 B [Pa/A].
    pub fn dc_gain(&self) -> f64 {
        let x = self.a.clone().lu().solve(&self.b).expect("regular A");
        -self.c.dot(&x)
    }

    /// Eigenvalues of A as (natural frequency [Hz], damping ratio) of the modes.
    pub fn modes(&self) -> Vec<(f64, f64)> {
        let eig = self.a.clone().complex_eigenvalues();
        let mut v: Vec<(f64, f64)> = eig
            .iter()
            .filter(|l| l.im >= 0.0)
            .map(|l| {
                let wn = l.norm();
                (wn / (2.0 * PI), -l.re / wn)
            })
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    }

    /// First frequency [Hz] where |H| falls 3 dB below its static value.
    pub fn bandwidth(&self) -> f64 {
        let h0 = self.dc_gain().abs();
        let target = h0 / 2f64.sqrt();
        let mut lo = 0.1f64;
        let n = 2000;
        for k in 1..=n {
            let f = 0.1 * (1e5f64).powf(k as f64 / n as f64);
            let m = self.response(f).norm();
            if m < target {
                let mut hi = f;
                for _ in 0..60 {
                    let mid = (lo * hi).sqrt();
                    if self.response(mid).norm() < target { hi = mid } else { lo = mid }
                }
                return (lo * hi).sqrt();
            }
            lo = f;
        }
        f64::INFINITY
    }
}

/// Log-spaced frequencies [Hz].
pub fn log_space(f0: f64, f1: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| f0 * (f1 / f0).powf(k as f64 / (n - 1) as f64)).collect()
}

/// Parameters of eq. 30: H(s) = K (s^2/w1^2 + 2 m1 s/w1 + 1) / ((s^2/w2^2 + 2 m2 s/w2 + 1)(s^2/w3^2 + 2 m3 s/w3 + 1)),
/// with w_i = 2 pi f_i.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Eq30 {
    /// Static gain [bar/mA].
    pub k: f64,
    /// f1 (numerator), f2, f3 [Hz].
    pub f: [f64; 3],
    /// m1, m2, m3.
    pub m: [f64; 3],
}

impl Eq30 {
    pub fn eval(&self, f_hz: f64) -> Complex<f64> {
        let s = Complex::new(0.0, 2.0 * PI * f_hz);
        let q = |fi: f64, mi: f64| {
            let w = 2.0 * PI * fi;
            s * s / (w * w) + s * (2.0 * mi / w) + 1.0
        };
        q(self.f[0], self.m[0]) * self.k / (q(self.f[1], self.m[1]) * q(self.f[2], self.m[2]))
    }

    // Every factor is kept minimum phase (m_i > 0) and f_i > 0: logs of all seven.
    fn from_theta(t: &[f64; 7]) -> Self {
        Eq30 { k: t[0].exp(), f: [t[1].exp(), t[3].exp(), t[5].exp()], m: [t[2].exp(), t[4].exp(), t[6].exp()] }
    }

    fn theta(&self) -> [f64; 7] {
        [self.k.ln(), self.f[0].ln(), self.m[0].ln(), self.f[1].ln(), self.m[1].ln(), self.f[2].ln(), self.m[2].ln()]
    }
}

/// A fitted numerator zero pair above this multiple of the band's upper edge is reported as
/// f1 = infinity (numerator 1 within the band; serialised as null in JSON).
pub const NUMERATOR_LIMIT: f64 = 100.0;

/// Result of the eq. 30 fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Eq30Fit {
    pub tf: Eq30,
    /// RMS over the fit band of |H_fit - H| / |H(0)|.
    pub rms_error: f64,
    /// Largest |H_fit - H| / |H(0)| over the fit band.
    pub max_error: f64,
    /// Fit band [Hz].
    pub band: [f64; 2],
}

fn residuals(tf: &Eq30, freqs: &[f64], data: &[Complex<f64>], scale: f64) -> DVector<f64> {
    let mut r = DVector::zeros(2 * freqs.len());
    for (k, (&f, &h)) in freqs.iter().zip(data).enumerate() {
        let e = (tf.eval(f) - h) / scale;
        r[2 * k] = e.re;
        r[2 * k + 1] = e.im;
    }
    r
}

/// Levenberg-Marquardt least squares on the complex response (relative to the static gain),
/// in log parameters (K, f_i and m_i all positive: a minimum-phase reduction); multi-start
/// over frequency seeds.
pub fn fit_eq30(freqs: &[f64], data_bar_per_ma: &[Complex<f64>], bandwidth_hz: f64) -> Eq30Fit {
    let k0 = data_bar_per_ma[0].norm();
    let scale = k0;
    let mut best: Option<(f64, Eq30)> = None;
    for &a in &[0.6, 1.0, 1.6] {
        for &b in &[3.0, 6.0, 12.0] {
            for &c in &[0.7, 1.5, 3.0, 10.0] {
                let f2 = a * bandwidth_hz;
                let f3 = b * bandwidth_hz;
                let start = Eq30 { k: k0, f: [c * f2, f2, f3], m: [0.5, 0.5, 0.5] };
                let (cost, tf) = lm(start, freqs, data_bar_per_ma, scale);
                if best.as_ref().is_none_or(|(bc, _)| cost < *bc) {
                    best = Some((cost, tf));
                }
            }
        }
    }
    let (_, mut tf) = best.expect("at least one start");
    let f_top = freqs[freqs.len() - 1];
    if tf.f[0] > NUMERATOR_LIMIT * f_top {
        // the zero pair has left the band: the numerator is 1 there (f1 -> infinity)
        tf.f[0] = f64::INFINITY;
        tf.m[0] = 0.0;
    }
    let r = residuals(&tf, freqs, data_bar_per_ma, scale);
    let n = freqs.len();
    let mut sum = 0.0;
    let mut max = 0.0f64;
    for k in 0..n {
        let e2 = r[2 * k].powi(2) + r[2 * k + 1].powi(2);
        sum += e2;
        max = max.max(e2.sqrt());
    }
    Eq30Fit { tf, rms_error: (sum / n as f64).sqrt(), max_error: max, band: [freqs[0], freqs[n - 1]] }
}

/// The eq. 30 fit as least squares in the log parameters (one block, no locals).
struct Eq30Problem<'a> {
    freqs: &'a [f64],
    data: &'a [Complex<f64>],
    scale: f64,
}

impl LeastSquares for Eq30Problem<'_> {
    fn residuals(&self, theta: &[f64], _: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
        let t: [f64; 7] = theta.try_into().expect("7 parameters");
        Ok(vec![residuals(&Eq30::from_theta(&t), self.freqs, self.data, self.scale).as_slice().to_vec()])
    }

    fn linearise(&self, theta: &[f64], l: &[Vec<f64>], r: &[Vec<f64>], free_globals: bool) -> Result<Vec<Block>, String> {
        let columns = if free_globals { theta.len() } else { 0 };
        let mut jg = DMatrix::zeros(r[0].len(), columns);
        for j in 0..columns {
            let h = 1e-6 * theta[j].abs().max(1e-2);
            let mut tp = theta.to_vec();
            tp[j] += h;
            let rp = DVector::from_vec(self.residuals(&tp, l)?.remove(0));
            jg.set_column(j, &((rp - DVector::from_column_slice(&r[0])) / h));
        }
        Ok(vec![Block { r: r[0].clone(), jl: DMatrix::zeros(r[0].len(), 0), jg }])
    }
}

fn lm(start: Eq30, freqs: &[f64], data: &[Complex<f64>], scale: f64) -> (f64, Eq30) {
    let options = Options { max_iterations: 300, lambda: 1e-2, lambda_down: 0.3, lambda_min: 1e-12, tries: 12, stop: Stop::Relative(1e-12) };
    let s = minimise(&Eq30Problem { freqs, data, scale }, start.theta().to_vec(), vec![vec![]], true, &options).expect("the eq. 30 residuals cannot fail");
    (s.chi2, Eq30::from_theta(&s.globals.try_into().expect("7 parameters")))
}

/// Amplitude [Pa/A] and phase [deg] of the Delta p response to a small current sine, by
/// time simulation of the nonlinear model around `y0` (last `periods_fit` of `periods` periods).
pub fn sine_response(p: &PvParams, y0: State, f_hz: f64, amp: f64, periods: usize) -> Result<(f64, f64), String> {
    let dt = 1.0 / (f_hz * 64.0);
    let t_end = periods as f64 / f_hz;
    let rows = simulate_signal(p, y0, |t| amp * (2.0 * PI * f_hz * t).sin(), t_end, dt)?;
    let dp0 = delta_p(&y0);
    let t_fit = t_end - 2.0 / f_hz;
    let (mut ss, mut sc, mut n) = (0.0, 0.0, 0.0);
    for (t, y) in rows.iter().filter(|(t, _)| *t > t_fit + 1e-12) {
        // the current over [t - dt, t] was sampled at t - dt/2: a held sine without delay
        let ph = 2.0 * PI * f_hz * t;
        let v = delta_p(y) - dp0;
        ss += v * ph.sin();
        sc += v * ph.cos();
        n += 1.0;
    }
    let (a_s, a_c) = (2.0 * ss / n, 2.0 * sc / n);
    Ok(((a_s * a_s + a_c * a_c).sqrt() / amp, a_c.atan2(a_s).to_degrees()))
}
