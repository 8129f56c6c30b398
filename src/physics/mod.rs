//! The joint's physics (spec v1): pure functions of parameters, inputs and state.
//! No FMI, no I/O, no integration here.

mod params;

pub use params::{param_index, Bound, ParamError, ParamInfo, Params, Supply, PARAMS, PRESETS};

use serde::{Deserialize, Serialize};

/// Number of states: x_v, v_v, p_A, p_B, theta, omega.
pub const N_STATES: usize = 6;
pub const X_V: usize = 0;
pub const V_V: usize = 1;
pub const P_A: usize = 2;
pub const P_B: usize = 3;
pub const THETA: usize = 4;
pub const OMEGA: usize = 5;
pub const STATE_NAMES: [&str; N_STATES] = ["x_v", "v_v", "p_A", "p_B", "theta", "omega"];

pub type StateVec = [f64; N_STATES];
pub type Jacobian = [[f64; N_STATES]; N_STATES];

/// Inputs, held constant over an integration interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    pub u: f64,
    pub tau_ext: f64,
    pub p_s: f64,
    pub p_t: f64,
}

impl Inputs {
    pub fn new(u: f64, tau_ext: f64, supply: Supply) -> Self {
        Inputs { u, tau_ext, p_s: supply.p_s, p_t: supply.p_t }
    }
}

/// Everything the model reports besides its states.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Outputs {
    pub theta: f64,
    pub omega: f64,
    pub p_a: f64,
    pub p_b: f64,
    pub x_v: f64,
    pub tau_hyd: f64,
    pub tau_fric: f64,
    /// Net valve flow into chamber A (Q_PA - Q_AT).
    pub q_a: f64,
    /// Net valve flow into chamber B (Q_PB - Q_BT).
    pub q_b: f64,
    /// Flow drawn from supply (Q_PA + Q_PB).
    pub q_s: f64,
    /// Flow returned to tank (Q_AT + Q_BT).
    pub q_t: f64,
    /// Cross-vane leakage from A to B.
    pub q_l: f64,
}

pub const OUTPUT_NAMES: [&str; 12] =
    ["theta", "omega", "p_A", "p_B", "x_v", "tau_hyd", "tau_fric", "Q_A", "Q_B", "Q_S", "Q_T", "Q_L"];

impl Outputs {
    pub fn values(&self) -> [f64; 12] {
        [
            self.theta, self.omega, self.p_a, self.p_b, self.x_v, self.tau_hyd, self.tau_fric, self.q_a,
            self.q_b, self.q_s, self.q_t, self.q_l,
        ]
    }
}

/// Orifice law g(dp) with its derivative: turbulent above p_tr, laminar below,
/// joined by the C1 Lagrange blend of Conrad & Roli eq. 1.
#[inline]
pub fn orifice(dp: f64, p_tr: f64) -> (f64, f64) {
    let a = dp.abs();
    if a >= p_tr {
        let r = a.sqrt();
        (dp.signum() * r, 0.5 / r)
    } else {
        let k = 1.0 / (2.0 * p_tr * p_tr.sqrt());
        (dp * (3.0 * p_tr - a) * k, (3.0 * p_tr - 2.0 * a) * k)
    }
}

/// Effective opening after the overlap dead band, with d(opening)/dx.
#[inline]
fn opening(x: f64, x_d: f64) -> (f64, f64) {
    if x > x_d {
        (x - x_d, 1.0)
    } else if x < -x_d {
        (x + x_d, 1.0)
    } else {
        (0.0, 0.0)
    }
}

/// Effective bulk modulus with entrained air (isothermal gas of volume fraction
/// alpha_air at 1 bar), with d(beta_eff)/dp. Equal to beta when alpha_air = 0.
#[inline]
pub(crate) fn bulk_modulus(p: &Params, pressure: f64) -> (f64, f64) {
    if p.alpha_air == 0.0 {
        return (p.beta, 0.0);
    }
    const P_ATM: f64 = 1e5;
    let pr = pressure.max(p.p_vap);
    let compliance = 1.0 / p.beta + p.alpha_air * P_ATM / (pr * pr);
    let d_compliance = if pressure > p.p_vap { -2.0 * p.alpha_air * P_ATM / (pr * pr * pr) } else { 0.0 };
    (1.0 / compliance, -d_compliance / (compliance * compliance))
}

/// Intermediate quantities of one evaluation, shared by the right-hand side,
/// the Jacobian and the outputs so they are computed once.
struct Eval {
    x: f64,
    dx_dxv: f64,
    q_pa: f64,
    q_at: f64,
    q_pb: f64,
    q_bt: f64,
    q_l: f64,
    tau_hyd: f64,
    lt: LoadTorques,
    // derivatives of the flows
    dq_pa: [f64; 2], // [d/dx, d/dp_A]
    dq_at: [f64; 2],
    dq_pb: [f64; 2], // [d/dx, d/dp_B]
    dq_bt: [f64; 2],
}

#[inline(always)]
fn evaluate(p: &Params, inp: &Inputs, y: &StateVec) -> Eval {
    let x_v = y[X_V];
    let (p_a, p_b, theta, omega) = (y[P_A], y[P_B], y[THETA], y[OMEGA]);

    let x = x_v.clamp(-1.0, 1.0);
    let dx_dxv = if x_v.abs() < 1.0 { 1.0 } else { 0.0 };
    let (xo, dxo) = opening(x, p.x_d);
    let k_v = p.q_rated / (p.dp_rated / 2.0).sqrt();
    let pos = if xo > 0.0 { (xo, dxo) } else { (0.0, 0.0) };
    let neg = if xo < 0.0 { (-xo, -dxo) } else { (0.0, 0.0) };
    let (a_pa, da_pa) = (pos.0 + p.x_leak, pos.1);
    let (a_bt, da_bt) = (pos.0 + p.x_leak, pos.1);
    let (a_at, da_at) = (neg.0 + p.x_leak, neg.1);
    let (a_pb, da_pb) = (neg.0 + p.x_leak, neg.1);

    let (g_pa, dg_pa) = orifice(inp.p_s - p_a, p.p_tr);
    let (g_at, dg_at) = orifice(p_a - inp.p_t, p.p_tr);
    let (g_pb, dg_pb) = orifice(inp.p_s - p_b, p.p_tr);
    let (g_bt, dg_bt) = orifice(p_b - inp.p_t, p.p_tr);

    let lt = load_torques(p, theta, omega);

    Eval {
        x,
        dx_dxv,
        q_pa: k_v * a_pa * g_pa,
        q_at: k_v * a_at * g_at,
        q_pb: k_v * a_pb * g_pb,
        q_bt: k_v * a_bt * g_bt,
        q_l: p.c_l * (p_a - p_b),
        tau_hyd: p.d * (p_a - p_b),
        dq_pa: [k_v * da_pa * g_pa, -k_v * a_pa * dg_pa],
        dq_at: [k_v * da_at * g_at, k_v * a_at * dg_at],
        dq_pb: [k_v * da_pb * g_pb, -k_v * a_pb * dg_pb],
        dq_bt: [k_v * da_bt * g_bt, k_v * a_bt * dg_bt],
        lt,
    }
}

/// The torques on the vane besides the hydraulic one (friction, gravity, end stops),
/// with their derivatives: shared by both valve types' joints.
pub(crate) struct LoadTorques {
    pub tau_f: f64,
    pub tau_g: f64,
    pub tau_stop: f64,
    pub dtau_f_domega: f64,
    pub dtau_g_dtheta: f64,
    pub dtau_stop: [f64; 2], // [d/dtheta, d/domega]
}

impl LoadTorques {
    /// Net torque accelerating the vane, for a hydraulic torque `tau_hyd`.
    pub fn net(&self, p: &Params, tau_hyd: f64, tau_ext: f64) -> f64 {
        tau_hyd - self.tau_f - self.tau_g - p.tau_offset + tau_ext + self.tau_stop
    }
}

#[inline(always)]
pub(crate) fn load_torques(p: &Params, theta: f64, omega: f64) -> LoadTorques {
    let s = (omega / p.omega_reg).tanh();
    let ds = (1.0 - s * s) / p.omega_reg;
    let e = (-omega.abs() / p.omega_s).exp();
    let de = -omega.signum() / p.omega_s * e;
    let coulomb = p.b_c + (p.b_s - p.b_c) * e;
    let tau_f = p.b_v * omega + s * coulomb;
    let dtau_f_domega = p.b_v + ds * coulomb + s * (p.b_s - p.b_c) * de;

    let (sin, cos) = theta.sin_cos();
    let tau_g = p.m_x * sin + p.m_y * cos;
    let dtau_g_dtheta = p.m_x * cos - p.m_y * sin;

    let (tau_stop, dtau_stop) = if theta > p.theta_max {
        (-p.k_stop * (theta - p.theta_max) - p.d_stop * omega, [-p.k_stop, -p.d_stop])
    } else if theta < p.theta_min {
        (-p.k_stop * (theta - p.theta_min) - p.d_stop * omega, [-p.k_stop, -p.d_stop])
    } else {
        (0.0, [0.0, 0.0])
    };
    LoadTorques { tau_f, tau_g, tau_stop, dtau_f_domega, dtau_g_dtheta, dtau_stop }
}

pub(crate) fn chamber_volumes(p: &Params, theta: f64) -> (f64, f64) {
    (p.v_0 + p.d * (theta - p.theta_min), p.v_0 + p.d * (p.theta_max - theta))
}

/// Net flows into the chambers (before compressibility).
fn net_flows(p: &Params, ev: &Eval, omega: f64) -> (f64, f64) {
    (ev.q_pa - ev.q_at - p.d * omega - ev.q_l, ev.q_pb - ev.q_bt + p.d * omega + ev.q_l)
}

/// Cavitation floor: a chamber at or below the vapour pressure cannot fall further.
#[inline]
pub(crate) fn floored(pressure: f64, rate: f64, p_vap: f64) -> bool {
    pressure <= p_vap && rate < 0.0
}

fn spool_command(p: &Params, inp: &Inputs) -> f64 {
    (inp.u + p.u_0).clamp(-1.0, 1.0)
}

/// Right-hand side dy/dt of the joint ODE.
pub fn rhs(p: &Params, inp: &Inputs, y: &StateVec) -> StateVec {
    rhs_of(p, inp, y, &evaluate(p, inp, y))
}

/// Analytic Jacobian d(rhs)/dy, row i = d(y_i')/dy.
pub fn jacobian(p: &Params, inp: &Inputs, y: &StateVec) -> Jacobian {
    jacobian_of(p, y, &evaluate(p, inp, y))
}

/// Both at once, sharing one evaluation of the model (the integrator needs both at each step start).
pub fn rhs_and_jacobian(p: &Params, inp: &Inputs, y: &StateVec) -> (StateVec, Jacobian) {
    let ev = evaluate(p, inp, y);
    (rhs_of(p, inp, y, &ev), jacobian_of(p, y, &ev))
}

#[inline(always)]
fn rhs_of(p: &Params, inp: &Inputs, y: &StateVec, ev: &Eval) -> StateVec {
    let wn = 2.0 * std::f64::consts::PI * p.f_n;
    let (v_a, v_b) = chamber_volumes(p, y[THETA]);
    let (net_a, net_b) = net_flows(p, ev, y[OMEGA]);
    let mut dp_a = bulk_modulus(p, y[P_A]).0 / v_a * net_a;
    let mut dp_b = bulk_modulus(p, y[P_B]).0 / v_b * net_b;
    if floored(y[P_A], dp_a, p.p_vap) {
        dp_a = 0.0;
    }
    if floored(y[P_B], dp_b, p.p_vap) {
        dp_b = 0.0;
    }
    let torque = ev.lt.net(p, ev.tau_hyd, inp.tau_ext);
    [
        y[V_V],
        wn * wn * (spool_command(p, inp) - y[X_V]) - 2.0 * p.zeta * wn * y[V_V],
        dp_a,
        dp_b,
        y[OMEGA],
        torque / p.j,
    ]
}

#[inline(always)]
fn jacobian_of(p: &Params, y: &StateVec, ev: &Eval) -> Jacobian {
    let wn = 2.0 * std::f64::consts::PI * p.f_n;
    let (v_a, v_b) = chamber_volumes(p, y[THETA]);
    let (net_a, net_b) = net_flows(p, ev, y[OMEGA]);
    let (beta_a, dbeta_a) = bulk_modulus(p, y[P_A]);
    let (beta_b, dbeta_b) = bulk_modulus(p, y[P_B]);
    let mut jac = [[0.0; N_STATES]; N_STATES];

    jac[X_V][V_V] = 1.0;
    jac[V_V][X_V] = -wn * wn;
    jac[V_V][V_V] = -2.0 * p.zeta * wn;

    if !floored(y[P_A], beta_a / v_a * net_a, p.p_vap) {
        let ka = beta_a / v_a;
        let row = &mut jac[P_A];
        row[X_V] = ka * (ev.dq_pa[0] - ev.dq_at[0]) * ev.dx_dxv;
        row[P_A] = ka * (ev.dq_pa[1] - ev.dq_at[1] - p.c_l) + dbeta_a / v_a * net_a;
        row[P_B] = ka * p.c_l;
        row[THETA] = -beta_a * p.d / (v_a * v_a) * net_a;
        row[OMEGA] = -ka * p.d;
    }
    if !floored(y[P_B], beta_b / v_b * net_b, p.p_vap) {
        let kb = beta_b / v_b;
        let row = &mut jac[P_B];
        row[X_V] = kb * (ev.dq_pb[0] - ev.dq_bt[0]) * ev.dx_dxv;
        row[P_A] = kb * p.c_l;
        row[P_B] = kb * (ev.dq_pb[1] - ev.dq_bt[1] - p.c_l) + dbeta_b / v_b * net_b;
        row[THETA] = beta_b * p.d / (v_b * v_b) * net_b;
        row[OMEGA] = kb * p.d;
    }

    jac[THETA][OMEGA] = 1.0;
    let row = &mut jac[OMEGA];
    row[P_A] = p.d / p.j;
    row[P_B] = -p.d / p.j;
    row[THETA] = (-ev.lt.dtau_g_dtheta + ev.lt.dtau_stop[0]) / p.j;
    row[OMEGA] = (-ev.lt.dtau_f_domega + ev.lt.dtau_stop[1]) / p.j;
    jac
}

/// Outputs at a state.
pub fn outputs(p: &Params, inp: &Inputs, y: &StateVec) -> Outputs {
    let ev = evaluate(p, inp, y);
    Outputs {
        theta: y[THETA],
        omega: y[OMEGA],
        p_a: y[P_A],
        p_b: y[P_B],
        x_v: ev.x,
        tau_hyd: ev.tau_hyd,
        tau_fric: ev.lt.tau_f,
        q_a: ev.q_pa - ev.q_at,
        q_b: ev.q_pb - ev.q_bt,
        q_s: ev.q_pa + ev.q_pb,
        q_t: ev.q_at + ev.q_bt,
        q_l: ev.q_l,
    }
}

/// Keeps a state physical after an integration step: no pressure below the floor.
pub fn project(p: &Params, y: &mut StateVec) {
    y[P_A] = y[P_A].max(p.p_vap);
    y[P_B] = y[P_B].max(p.p_vap);
}

/// Initial state of the joint; `None` pressures mean the null-valve balance (p_S + p_T)/2.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct InitialState {
    pub x_v: f64,
    pub p_a: Option<f64>,
    pub p_b: Option<f64>,
    pub theta: f64,
    pub omega: f64,
}

pub const INITIAL_NAMES: [&str; 5] = ["x_v_0", "p_A_0", "p_B_0", "theta_0", "omega_0"];

impl InitialState {
    pub fn state(&self, supply: Supply) -> StateVec {
        let balance = 0.5 * (supply.p_s + supply.p_t);
        [self.x_v, 0.0, self.p_a.unwrap_or(balance), self.p_b.unwrap_or(balance), self.theta, self.omega]
    }

    /// Sets an initial value by its name (`theta_0`, ...).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        if !value.is_finite() {
            return Err(ParamError::OutOfRange { name: name.into(), value, allowed: "finite".into() });
        }
        match name {
            "x_v_0" => self.x_v = value,
            "p_A_0" => self.p_a = Some(value),
            "p_B_0" => self.p_b = Some(value),
            "theta_0" => self.theta = value,
            "omega_0" => self.omega = value,
            _ => return Err(ParamError::Unknown(name.into())),
        }
        Ok(())
    }
}
