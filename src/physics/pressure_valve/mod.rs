//! The nonlinear model of seed 000 eqs. 2-24: pure functions of parameters, inputs and state.
//!
//! Sign conventions (chosen so that every feedback in the seed's text is negative; the
//! seed's own signs are partly garbled, see docs/pressure-valve.md):
//! - x_f > 0 closes the nozzle of pilot chamber ' and opens that of chamber '';
//! - P' pushes the spool towards +x_s, P'' towards -x_s (force A_1 (P' - P''));
//! - x_s > 0 opens supply -> port 1 and port 2 -> return;
//! - the load-pressure feedback acts as -A_2 (P_1 - P_2): port 1's feedback piston sits at
//!   the spool's +x end, next to pilot chamber '', and port 2's next to chamber '.

pub mod params;

pub use params::{maestro_chamber_volume, PvParams, DEAD_VOLUME_FRACTIONS, LEAKY_C_FB};

use crate::integrator::OdeSystem;
use crate::physics::chamber::continuity;
use crate::physics::orifice::orifice;

pub const N: usize = 8;
pub const X_F: usize = 0;
pub const V_F: usize = 1;
pub const P_R: usize = 2; // P'  (right pilot chamber)
pub const P_L: usize = 3; // P'' (left pilot chamber)
pub const X_S: usize = 4;
pub const V_S: usize = 5;
pub const P_1: usize = 6;
pub const P_2: usize = 7;
pub const STATE_NAMES: [&str; N] = ["x_f", "v_f", "P'", "P''", "x_s", "v_s", "P_1", "P_2"];

pub type State = [f64; N];

/// Inputs held over an interval.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PvInputs {
    /// Torque-motor current [A].
    pub current: f64,
    /// External force on the spool, +x_s [N] (0 in operation; +-f_stiction for the threshold).
    pub f_ext: f64,
}

/// Flows and forces of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PvFlows {
    /// Supply orifice flows into ' and '' [m3/s].
    pub q_or: [f64; 2],
    /// Nozzle flows out of ' and '' [m3/s].
    pub q_noz: [f64; 2],
    /// Annular spool leakage out of ' and '' to return [m3/s].
    pub q_sl: [f64; 2],
    /// Leakage outlet 2 -> ' and outlet 1 -> '' [m3/s].
    pub q_op: [f64; 2],
    /// Metering flows Q_1S, Q_1R, Q_2S, Q_2R [m3/s].
    pub q_1s: f64,
    pub q_1r: f64,
    pub q_2s: f64,
    pub q_2r: f64,
    /// Cross-vane (chamber 1 -> 2) leakage Q_F [m3/s].
    pub q_f: f64,
    /// Outlet orifice flows to return (open ports) [m3/s].
    pub q_out: [f64; 2],
    /// Steady and transient flow forces (opposing +x_s) [N].
    pub f_ss: f64,
    pub f_tr: f64,
    /// Viscous friction on the spool [N].
    pub f_v: f64,
}

impl PvFlows {
    /// Total flow drawn from the supply [m3/s].
    pub fn supply(&self) -> f64 {
        self.q_or[0] + self.q_or[1] + self.q_1s + self.q_2s
    }
}

/// Smooth opening of an edge that opens with +x and is sealed by the clearance
/// otherwise: h(x) = (x + sqrt(x^2 + c^2)) / 2, and h'(x).
#[inline]
fn soft_open(x: f64, c: f64) -> (f64, f64) {
    let r = (x * x + c * c).sqrt();
    (0.5 * (x + r), 0.5 * (1.0 + x / r))
}

/// Combined leakage/orifice opening of eqs. 18-21 for an edge that opens with +x:
/// x_o + x when opening, x_o^2 / (x_o - k x) when closing.
#[inline]
fn edge_open(x: f64, x_o: f64, k: f64) -> f64 {
    if x >= 0.0 {
        x_o + x
    } else {
        x_o * x_o / (x_o - k * x)
    }
}

/// sign(dp) sqrt(|dp|), laminar near zero (the crate's C1 orifice law).
#[inline]
fn sq(dp: f64, p_tr: f64) -> f64 {
    orifice(dp, p_tr).0
}

pub fn flows(p: &PvParams, y: &State) -> PvFlows {
    let (x_f, x_s, v_s) = (y[X_F], y[X_S], y[V_S]);
    let (pr, pl, p1, p2) = (y[P_R], y[P_L], y[P_1], y[P_2]);
    let k2 = (2.0 / p.rho).sqrt();

    // flapper-nozzle amplifier (eq. 7): supply orifice, nozzle curtain, annular leak
    let q_or = [
        p.c_do * p.a_o() * k2 * sq(p.p_s - pr, p.p_tr),
        p.c_do * p.a_o() * k2 * sq(p.p_s - pl, p.p_tr),
    ];
    let gap_eps = 0.02 * p.x_fo;
    let gap_r = soft_open(p.x_fo - x_f, gap_eps).0;
    let gap_l = soft_open(p.x_fo + x_f, gap_eps).0;
    let q_noz = [
        p.c_df * std::f64::consts::PI * p.d_n * gap_r * k2 * sq(pr - p.p_t, p.p_tr),
        p.c_df * std::f64::consts::PI * p.d_n * gap_l * k2 * sq(pl - p.p_t, p.p_tr),
    ];
    let g_annulus = |len: f64| std::f64::consts::PI * p.d_b * p.c_r.powi(3) / (12.0 * p.mu * len.max(0.1 * p.l_lo));
    let q_sl = [g_annulus(p.l_lo - x_s) * (pr - p.p_t), g_annulus(p.l_lo + x_s) * (pl - p.p_t)];
    let g_op = p.g_outlet_pilot();
    let q_op = [g_op * (p2 - pr), g_op * (p1 - pl)];

    // metering edges (eqs. 18-21), K = C_d w sqrt(2/rho)
    let kq = p.c_d * p.w * k2;
    let q_1s = kq * sq(p.p_s - p1, p.p_tr) * edge_open(x_s, p.x_o, p.k_edge);
    let q_1r = kq * sq(p1 - p.p_t, p.p_tr) * edge_open(-x_s, p.x_o, p.k_edge);
    let q_2s = kq * sq(p.p_s - p2, p.p_tr) * edge_open(-x_s, p.x_o, p.k_edge);
    let q_2r = kq * sq(p2 - p.p_t, p.p_tr) * edge_open(x_s, p.x_o, p.k_edge);

    // cross-vane leakage (eq. 24) and outlet orifices
    let q_f = p.c_df * p.a_f * k2 * sq(p1 - p2, p.p_tr);
    let q_out = [p.c_d * p.a_out * k2 * sq(p1 - p.p_t, p.p_tr), p.c_d * p.a_out * k2 * sq(p2 - p.p_t, p.p_tr)];

    // flow forces (eq. 12), smooth per-edge form of the clearance correction
    let (h_pos, dh_pos) = soft_open(x_s, p.c_r);
    let (h_neg, dh_neg) = soft_open(-x_s, p.c_r);
    let kf = p.c_dj * p.c_v * p.w * p.alpha.cos();
    let dp_1s = (p.p_s - p1).max(0.0);
    let dp_1r = (p1 - p.p_t).max(0.0);
    let dp_2s = (p.p_s - p2).max(0.0);
    let dp_2r = (p2 - p.p_t).max(0.0);
    let f_ss = kf * ((dp_1s + dp_2r) * h_pos - (dp_1r + dp_2s) * h_neg);
    let kt = p.l_p * p.c_dj * p.w * (2.0 * p.rho).sqrt();
    let s = |dp: f64| sq(dp, p.p_tr).max(0.0);
    // port 1's edges damp, port 2's anti-damp (eq. 12's sign pattern)
    let f_tr = kt * v_s * ((s(dp_1s) * dh_pos + s(dp_1r) * dh_neg) - (s(dp_2r) * dh_pos + s(dp_2s) * dh_neg));
    let f_v = p.mu * std::f64::consts::PI * p.d_s * p.l_s / p.c_r * v_s;

    PvFlows { q_or, q_noz, q_sl, q_op, q_1s, q_1r, q_2s, q_2r, q_f, q_out, f_ss, f_tr, f_v }
}

/// Derivatives of the valve's own states (flapper, pilot chambers, spool) and the net
/// flows it delivers into ports 1 and 2 (metering edges, outlet-to-pilot leakage and the
/// feedback pistons' displacement), for the port pressures in `y`. The load (dead volumes
/// or an actuator) adds its own flows and compressibility.
pub fn valve_rhs(p: &PvParams, inp: &PvInputs, y: &State) -> ([f64; 6], [f64; 2], PvFlows) {
    let fl = flows(p, y);
    let (a1, a2) = (p.a1(), p.a2());
    let (x_f, v_f, x_s, v_s) = (y[X_F], y[V_F], y[X_S], y[V_S]);
    let (pr, pl, p1, p2) = (y[P_R], y[P_L], y[P_1], y[P_2]);

    // armature-flapper (eq. 4): M_f x'' + B_f x' + (K_f - K_m) x = A_n (P'' - P') + K_g (i + i_0)
    let a_f = (p.a_n() * (pl - pr) + p.k_g * (inp.current + p.i_0) - p.k_f_net() * x_f - p.b_f * v_f) / p.m_f;

    // pilot chambers (eq. 6): V' = V0 + A1 x_s grows as the spool moves +x
    let v_r = (p.v_p0 + a1 * x_s).max(0.05 * p.v_p0);
    let v_l = (p.v_p0 - a1 * x_s).max(0.05 * p.v_p0);
    let fluid = p.pilot_fluid();
    let dpr = continuity(&fluid, pr, v_r, fl.q_or[0] - fl.q_noz[0] - fl.q_sl[0] + fl.q_op[0] - a1 * v_s).rate;
    let dpl = continuity(&fluid, pl, v_l, fl.q_or[1] - fl.q_noz[1] - fl.q_sl[1] + fl.q_op[1] + a1 * v_s).rate;

    // spool (eq. 10), feedback with the stabilising sign
    let a_s = (a1 * (pr - pl) - a2 * (p1 - p2) - 2.0 * p.k_s * x_s - fl.f_v - fl.f_ss - fl.f_tr + inp.f_ext) / p.m_s;

    // ports (eqs. 14-17): the feedback piston of port 1 displaces A2 x_s' into port 1
    let q_ports = [fl.q_1s - fl.q_1r - fl.q_op[1] + a2 * v_s, fl.q_2s - fl.q_2r - fl.q_op[0] - a2 * v_s];
    ([v_f, a_f, dpr, dpl, v_s, a_s], q_ports, fl)
}

/// Right-hand side dy/dt of the valve on its blocked-port test load (dead volumes).
pub fn rhs(p: &PvParams, inp: &PvInputs, y: &State) -> State {
    let (valve, q_ports, fl) = valve_rhs(p, inp, y);
    // ports + dead volumes (eqs. 14-17 and 22-23 combined, one pressure per side)
    let (fluid, volume) = (p.pilot_fluid(), p.v_port + p.v_dead);
    let dp1 = continuity(&fluid, y[P_1], volume, q_ports[0] - fl.q_f - fl.q_out[0]).rate;
    let dp2 = continuity(&fluid, y[P_2], volume, q_ports[1] + fl.q_f - fl.q_out[1]).rate;
    let [d0, d1, d2, d3, d4, d5] = valve;
    [d0, d1, d2, d3, d4, d5, dp1, dp2]
}

/// Typical magnitudes of the states, for finite-difference steps and tolerances.
pub fn state_scales(p: &PvParams) -> State {
    let press = p.p_s - p.p_t;
    [p.x_fo, p.x_fo * 1e3, press, press, p.x_o * 10.0, p.x_o * 1e4, press, press]
}

/// Finite-difference Jacobian of `f` (row i = d f_i / dy), steps scaled by `scales`:
/// central differences, or forward ones from `f(y)` = `f0` (half the evaluations).
pub fn fd_jacobian<const M: usize>(f: impl Fn(&[f64; M]) -> [f64; M], y: &[f64; M], scales: &[f64; M], f0: Option<&[f64; M]>) -> [[f64; M]; M] {
    let mut jac = [[0.0; M]; M];
    for j in 0..M {
        let h = 1e-6 * scales[j].max(y[j].abs() * 1e-2);
        let mut yp = *y;
        yp[j] += h;
        let fp = f(&yp);
        let (fm, span) = match f0 {
            Some(f0) => (*f0, h),
            None => {
                let mut ym = *y;
                ym[j] -= h;
                (f(&ym), 2.0 * h)
            }
        };
        for i in 0..M {
            jac[i][j] = (fp[i] - fm[i]) / span;
        }
    }
    jac
}

/// Finite-difference Jacobian d(rhs)/dy of the blocked-port valve.
pub fn jacobian(p: &PvParams, inp: &PvInputs, y: &State) -> [[f64; N]; N] {
    fd_jacobian(|y| rhs(p, inp, y), y, &state_scales(p), None)
}

/// d(rhs)/d(current), the input column of the linearisation.
pub fn input_column(p: &PvParams, inp: &PvInputs, y: &State) -> State {
    let mut col = [0.0; N];
    col[V_F] = p.k_g / p.m_f; // the current enters only the flapper equation, linearly
    let _ = (inp, y);
    col
}

/// The valve as an ODE for the crate's RODAS4 integrator.
pub struct PvSystem<'a> {
    pub params: &'a PvParams,
    pub inputs: PvInputs,
}

impl OdeSystem<N> for PvSystem<'_> {
    fn rhs(&self, y: &State) -> State {
        rhs(self.params, &self.inputs, y)
    }
    fn jacobian(&self, y: &State) -> [[f64; N]; N] {
        jacobian(self.params, &self.inputs, y)
    }
    fn project(&self, y: &mut State) {
        for i in [P_R, P_L, P_1, P_2] {
            y[i] = y[i].max(1e3);
        }
    }
}

/// The state at null before the pilot pressures have settled: everything centred,
/// all chambers at the mid pressure.
pub fn null_guess(p: &PvParams) -> State {
    let mid = 0.5 * (p.p_s + p.p_t);
    [0.0, 0.0, mid, mid, 0.0, 0.0, mid, mid]
}
