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
pub mod reduced;

pub use params::{maestro_chamber_volume, PvParams, DEAD_VOLUME_FRACTIONS, LEAKY_C_FB};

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
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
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
    /// Partial derivatives of the net inflows Q' and Q'' of the pilot chambers (supply
    /// orifice - nozzle - annulus + outlet leak) in the chamber's own pressure, in x_f and in
    /// x_s [m3/(s.Pa), m2/s, m2/s].
    pub dq_pilot: [f64; 2],
    pub dq_pilot_xf: [f64; 2],
    pub dq_pilot_xs: [f64; 2],
    /// Partial derivatives of f_ss, Q_1S - Q_1R and Q_2S - Q_2R (rows) in x_s, P_1, P_2.
    pub d_load: [[f64; 3]; 3],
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

/// [`soft_open`] at x and at -x, sharing the root.
#[inline]
fn soft_open_both(x: f64, c: f64) -> ((f64, f64), (f64, f64)) {
    let r = (x * x + c * c).sqrt();
    let ratio = x / r;
    ((0.5 * (x + r), 0.5 * (1.0 + ratio)), (0.5 * (-x + r), 0.5 * (1.0 + -ratio)))
}

/// Combined leakage/orifice opening of eqs. 18-21 for an edge that opens with +x:
/// x_o + x when opening, x_o^2 / (x_o - k x) when closing.
/// x_o + x when opening, x_o^2 / (x_o - k x) when closing; and its derivative.
#[inline]
fn edge_open_d(x: f64, x_o: f64, k: f64) -> (f64, f64) {
    if x >= 0.0 {
        (x_o + x, 1.0)
    } else {
        let r = x_o / (x_o - k * x);
        (x_o * x_o / (x_o - k * x), k * r * r)
    }
}

/// sign(dp) sqrt(|dp|), laminar near zero (the crate's C1 orifice law).
#[inline]
fn sq(dp: f64, p_tr: f64) -> f64 {
    orifice(dp, p_tr).0
}

pub fn flows(p: &PvParams, y: &State) -> PvFlows {
    flows_with(p, &PvConsts::of(p), y)
}

fn flows_with(p: &PvParams, c: &PvConsts, y: &State) -> PvFlows {
    let mut fl = load_flows::<false>(p, c, y[X_S], y[V_S], y[P_1], y[P_2]);
    pilot_flows::<false>(p, c, y[X_F], y[X_S], y[P_R], y[P_L], y[P_1], y[P_2], &mut fl);
    fl
}

/// The coefficients of the equations that depend on the parameters alone: derived once per
/// right-hand side (or Jacobian) call instead of once per evaluation.
#[derive(Debug, Clone, Copy)]
pub struct PvConsts {
    /// sqrt(2/rho).
    k2: f64,
    /// Supply orifice C_do A_o sqrt(2/rho), nozzle curtain C_df pi D_n sqrt(2/rho).
    k_or: f64,
    k_noz: f64,
    /// Annular leak pi D_b C_r^3 / (12 mu), to be divided by the annulus length.
    g_sl: f64,
    g_op: f64,
    /// Metering edges C_d w sqrt(2/rho); steady and transient flow-force gains; viscous friction.
    kq: f64,
    kf: f64,
    kt: f64,
    c_visc: f64,
    pub a1: f64,
    pub a2: f64,
    pub a_n: f64,
    pub k_net: f64,
    /// For the reduced pilot stage: 1/A_1, 1/(k_f - k_m), both pilot chambers' volume at
    /// null 2 V_p0 and its reciprocal.
    pub inv_a1: f64,
    pub inv_k_net: f64,
    pub v_pilot: f64,
    pub inv_v_pilot: f64,
}

impl PvConsts {
    pub fn of(p: &PvParams) -> Self {
        let k2 = (2.0 / p.rho).sqrt();
        PvConsts {
            k2,
            k_or: p.c_do * p.a_o() * k2,
            k_noz: p.c_df * std::f64::consts::PI * p.d_n,
            g_sl: std::f64::consts::PI * p.d_b * p.c_r.powi(3),
            g_op: p.g_outlet_pilot(),
            kq: p.c_d * p.w * k2,
            kf: p.c_dj * p.c_v * p.w * p.alpha.cos(),
            kt: p.l_p * p.c_dj * p.w * (2.0 * p.rho).sqrt(),
            c_visc: p.mu * std::f64::consts::PI * p.d_s * p.l_s / p.c_r,
            a1: p.a1(),
            a2: p.a2(),
            a_n: p.a_n(),
            k_net: p.k_f_net(),
            inv_a1: 1.0 / p.a1(),
            inv_k_net: 1.0 / p.k_f_net(),
            v_pilot: 2.0 * p.v_p0,
            inv_v_pilot: 1.0 / (2.0 * p.v_p0),
        }
    }
}

/// The flows of the flapper-nozzle amplifier (eq. 7) into `fl`: supply orifices, nozzle
/// curtains, annular leaks and the outlet-to-pilot leakage; with `DERIVATIVES` also
/// `dq_pilot*` (else they are left alone).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn pilot_flows<const DERIVATIVES: bool>(p: &PvParams, c: &PvConsts, x_f: f64, x_s: f64, pr: f64, pl: f64, p1: f64, p2: f64, fl: &mut PvFlows) {
    let (or_r, or_l) = (orifice(p.p_s - pr, p.p_tr), orifice(p.p_s - pl, p.p_tr));
    fl.q_or = [c.k_or * or_r.0, c.k_or * or_l.0];
    let gap_eps = 0.02 * p.x_fo;
    let (gap_r, dgap_r) = soft_open(p.x_fo - x_f, gap_eps);
    let (gap_l, dgap_l) = soft_open(p.x_fo + x_f, gap_eps);
    let (noz_r, noz_l) = (orifice(pr - p.p_t, p.p_tr), orifice(pl - p.p_t, p.p_tr));
    let (k_noz_r, k_noz_l) = (c.k_noz * gap_r * c.k2, c.k_noz * gap_l * c.k2);
    fl.q_noz = [k_noz_r * noz_r.0, k_noz_l * noz_l.0];
    // the annulus length is clamped at a tenth of its null length
    let (len_min, len_r, len_l) = (0.1 * p.l_lo, p.l_lo - x_s, p.l_lo + x_s);
    let g_annulus = |len: f64| c.g_sl / (12.0 * p.mu * len.max(len_min));
    let (g_sl_r, g_sl_l) = (g_annulus(len_r), g_annulus(len_l));
    fl.q_sl = [g_sl_r * (pr - p.p_t), g_sl_l * (pl - p.p_t)];
    fl.q_op = [c.g_op * (p2 - pr), c.g_op * (p1 - pl)];
    if !DERIVATIVES {
        return;
    }
    fl.dq_pilot = [
        -c.k_or * or_r.1 - k_noz_r * noz_r.1 - g_sl_r - c.g_op,
        -c.k_or * or_l.1 - k_noz_l * noz_l.1 - g_sl_l - c.g_op,
    ];
    // x_f closes the nozzle of ' and opens that of ''
    let k_flap = c.k_noz * c.k2;
    fl.dq_pilot_xf = [k_flap * dgap_r * noz_r.0, -k_flap * dgap_l * noz_l.0];
    let dg = |g: f64, len: f64| if len > len_min { g / len } else { 0.0 };
    fl.dq_pilot_xs = [-dg(g_sl_r, len_r) * (pr - p.p_t), dg(g_sl_l, len_l) * (pl - p.p_t)];
}

/// The flows and forces of the spool's side (eqs. 12, 18-21, 24): metering edges,
/// cross-vane leakage, outlet orifices and the forces on the spool, with `DERIVATIVES`
/// also `d_load`; the pilot flows and the other derivatives are 0.
#[inline]
pub fn load_flows<const DERIVATIVES: bool>(p: &PvParams, c: &PvConsts, x_s: f64, v_s: f64, p1: f64, p2: f64) -> PvFlows {
    let (k2, kq) = (c.k2, c.kq);
    // metering edges (eqs. 18-21), K = C_d w sqrt(2/rho)
    let (o_1s, o_1r, o_2s, o_2r) = (orifice(p.p_s - p1, p.p_tr), orifice(p1 - p.p_t, p.p_tr), orifice(p.p_s - p2, p.p_tr), orifice(p2 - p.p_t, p.p_tr));
    let (s_1s, s_1r, s_2s, s_2r) = (o_1s.0, o_1r.0, o_2s.0, o_2r.0);
    let (e_pos, de_pos) = edge_open_d(x_s, p.x_o, p.k_edge);
    let (e_neg, de_neg) = edge_open_d(-x_s, p.x_o, p.k_edge);
    let q_1s = kq * s_1s * e_pos;
    let q_1r = kq * s_1r * e_neg;
    let q_2s = kq * s_2s * e_neg;
    let q_2r = kq * s_2r * e_pos;

    // cross-vane leakage (eq. 24) and outlet orifices: absent in the joint
    let q_f = if p.a_f == 0.0 { 0.0 } else { p.c_df * p.a_f * k2 * sq(p1 - p2, p.p_tr) };
    let q_out = if p.a_out == 0.0 {
        [0.0; 2]
    } else {
        [p.c_d * p.a_out * k2 * s_1r, p.c_d * p.a_out * k2 * s_2r]
    };

    // flow forces (eq. 12), smooth per-edge form of the clearance correction
    let ((h_pos, dh_pos), (h_neg, dh_neg)) = soft_open_both(x_s, p.c_r);
    let kf = c.kf;
    let dp_1s = (p.p_s - p1).max(0.0);
    let dp_1r = (p1 - p.p_t).max(0.0);
    let dp_2s = (p.p_s - p2).max(0.0);
    let dp_2r = (p2 - p.p_t).max(0.0);
    let f_ss = kf * ((dp_1s + dp_2r) * h_pos - (dp_1r + dp_2s) * h_neg);
    let step = |dp: f64| if dp > 0.0 { 1.0 } else { 0.0 };
    let d_load = if !DERIVATIVES {
        [[0.0; 3]; 3]
    } else {
        [
        [
            kf * ((dp_1s + dp_2r) * dh_pos + (dp_1r + dp_2s) * dh_neg),
            -kf * (step(dp_1s) * h_pos + step(dp_1r) * h_neg),
            kf * (step(dp_2r) * h_pos + step(dp_2s) * h_neg),
        ],
        [kq * (s_1s * de_pos + s_1r * de_neg), -kq * (o_1s.1 * e_pos + o_1r.1 * e_neg), 0.0],
        [-kq * (s_2s * de_neg + s_2r * de_pos), 0.0, -kq * (o_2s.1 * e_neg + o_2r.1 * e_pos)],
        ]
    };
    let kt = c.kt;
    // port 1's edges damp, port 2's anti-damp (eq. 12's sign pattern); sq(max(dp, 0)) = max(sq(dp), 0)
    let s = |root: f64| root.max(0.0);
    let f_tr = kt * v_s * ((s(s_1s) * dh_pos + s(s_1r) * dh_neg) - (s(s_2r) * dh_pos + s(s_2s) * dh_neg));
    let f_v = c.c_visc * v_s;

    PvFlows { q_or: [0.0; 2], q_noz: [0.0; 2], q_sl: [0.0; 2], q_op: [0.0; 2], dq_pilot: [0.0; 2], dq_pilot_xf: [0.0; 2], dq_pilot_xs: [0.0; 2], d_load, q_1s, q_1r, q_2s, q_2r, q_f, q_out, f_ss, f_tr, f_v }
}

/// Derivatives of the valve's own states (flapper, pilot chambers, spool) and the net
/// flows it delivers into ports 1 and 2 (metering edges, outlet-to-pilot leakage and the
/// feedback pistons' displacement), for the port pressures in `y`. The load (dead volumes
/// or an actuator) adds its own flows and compressibility.
pub fn valve_rhs(p: &PvParams, c: &PvConsts, inp: &PvInputs, y: &State) -> ([f64; 6], [f64; 2], PvFlows) {
    let fl = flows_with(p, c, y);
    let (a1, a2) = (c.a1, c.a2);
    let (x_f, v_f, x_s, v_s) = (y[X_F], y[V_F], y[X_S], y[V_S]);
    let (pr, pl, p1, p2) = (y[P_R], y[P_L], y[P_1], y[P_2]);

    // armature-flapper (eq. 4): M_f x'' + B_f x' + (K_f - K_m) x = A_n (P'' - P') + K_g (i + i_0)
    let a_f = (c.a_n * (pl - pr) + p.k_g * (inp.current + p.i_0) - c.k_net * x_f - p.b_f * v_f) / p.m_f;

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

/// d(rates)/d(current), the input column of the linearisation: the current enters only
/// the flapper equation, linearly.
pub fn input_column(p: &PvParams) -> State {
    let mut col = [0.0; N];
    col[V_F] = p.k_g / p.m_f;
    col
}

/// Partial derivatives, in the eight states, of what [`valve_rhs`] returns and of the
/// load-side flows of `PvFlows` (cross-vane and outlet vents). The inputs enter additively
/// (the current the flapper, f_ext the spool), so none of them depends on the inputs.
pub struct ValveJacobian {
    /// Rows of the valve's six rates (states X_F..V_S).
    pub rates: [State; 6],
    /// Rows of the net flows into ports 1 and 2.
    pub q_ports: [State; 2],
    /// Q_F in P_1 and in P_2.
    pub q_f: [f64; 2],
    /// Each outlet's vent flow in its own pressure (q_out[0] in P_1, q_out[1] in P_2).
    pub q_out: [f64; 2],
}

/// The chain rule through the steps of [`valve_rhs`] (a test compares it with central differences).
pub fn valve_jacobian(p: &PvParams, c: &PvConsts, y: &State) -> ValveJacobian {
    let (x_f, x_s, v_s) = (y[X_F], y[X_S], y[V_S]);
    let (pr, pl, p1, p2) = (y[P_R], y[P_L], y[P_1], y[P_2]);
    let mut fl = load_flows::<true>(p, c, x_s, v_s, p1, p2);
    pilot_flows::<true>(p, c, x_f, x_s, pr, pl, p1, p2, &mut fl);
    let (a1, a2, g_op) = (c.a1, c.a2, c.g_op);
    let mut rates = [[0.0; N]; 6];

    rates[X_F][V_F] = 1.0;
    let row = &mut rates[V_F];
    (row[X_F], row[V_F], row[P_R], row[P_L]) = (-c.k_net / p.m_f, -p.b_f / p.m_f, -c.a_n / p.m_f, c.a_n / p.m_f);

    // pilot chambers: each volume moves with the spool until its floor; chamber ' takes the
    // leak from port 2, chamber '' from port 1
    let fluid = p.pilot_fluid();
    let floor = 0.05 * p.v_p0;
    for (chamber, pressure, side, volume, p_leak) in [(0, P_R, -1.0, p.v_p0 + a1 * x_s, P_2), (1, P_L, 1.0, p.v_p0 - a1 * x_s, P_1)] {
        let inflow = fl.q_or[chamber] - fl.q_noz[chamber] - fl.q_sl[chamber] + fl.q_op[chamber] + side * a1 * v_s;
        let k = continuity(&fluid, y[pressure], volume.max(floor), inflow);
        let d_volume_xs = if volume > floor { -side * a1 } else { 0.0 };
        let row = &mut rates[pressure];
        row[X_F] = k.d_inflow * fl.dq_pilot_xf[chamber];
        row[pressure] = k.d_pressure + k.d_inflow * fl.dq_pilot[chamber];
        row[X_S] = k.d_inflow * fl.dq_pilot_xs[chamber] + k.d_volume * d_volume_xs;
        row[V_S] = k.d_inflow * side * a1;
        row[p_leak] = k.d_inflow * g_op;
    }

    rates[X_S][V_S] = 1.0;
    let [fss_xs, fss_p1, fss_p2] = fl.d_load[0];
    let [tr_xs, tr_vs, tr_p1, tr_p2] = transient_force_derivatives(p, c, x_s, v_s, p1, p2);
    let row = &mut rates[V_S];
    (row[P_R], row[P_L]) = (a1 / p.m_s, -a1 / p.m_s);
    row[X_S] = (-2.0 * p.k_s - fss_xs - tr_xs) / p.m_s;
    row[V_S] = (-c.c_visc - tr_vs) / p.m_s;
    row[P_1] = (-a2 - fss_p1 - tr_p1) / p.m_s;
    row[P_2] = (a2 - fss_p2 - tr_p2) / p.m_s;

    let mut q_ports = [[0.0; N]; 2];
    let [m1_xs, m1_p1, _] = fl.d_load[1];
    let [m2_xs, _, m2_p2] = fl.d_load[2];
    (q_ports[0][X_S], q_ports[0][P_1], q_ports[0][P_L], q_ports[0][V_S]) = (m1_xs, m1_p1 - g_op, g_op, a2);
    (q_ports[1][X_S], q_ports[1][P_2], q_ports[1][P_R], q_ports[1][V_S]) = (m2_xs, m2_p2 - g_op, g_op, -a2);

    let cross = p.c_df * p.a_f * c.k2 * orifice(p1 - p2, p.p_tr).1;
    let vent = p.c_d * p.a_out * c.k2;
    let q_out = [vent * orifice(p1 - p.p_t, p.p_tr).1, vent * orifice(p2 - p.p_t, p.p_tr).1];
    ValveJacobian { rates, q_ports, q_f: [cross, -cross], q_out }
}

/// Partial derivatives of the transient flow force `f_tr` of [`load_flows`] in x_s, v_s, P_1, P_2.
fn transient_force_derivatives(p: &PvParams, c: &PvConsts, x_s: f64, v_s: f64, p1: f64, p2: f64) -> [f64; 4] {
    // each edge's root max(sq(dp), 0) and its slope in dp
    let root = |dp: f64| match orifice(dp, p.p_tr) {
        (r, slope) if r > 0.0 => (r, slope),
        _ => (0.0, 0.0),
    };
    let (s_1s, s_1r, s_2s, s_2r) = (root(p.p_s - p1), root(p1 - p.p_t), root(p.p_s - p2), root(p2 - p.p_t));
    let ((_, dh_pos), (_, dh_neg)) = soft_open_both(x_s, p.c_r);
    // d(dh_pos)/dx_s = c^2 / (2 r^3) = -d(dh_neg)/dx_s
    let r = (x_s * x_s + p.c_r * p.c_r).sqrt();
    let curvature = 0.5 * p.c_r * p.c_r / (r * r * r);
    let bracket = (s_1s.0 * dh_pos + s_1r.0 * dh_neg) - (s_2r.0 * dh_pos + s_2s.0 * dh_neg);
    let d_xs = (s_1s.0 - s_1r.0 - s_2r.0 + s_2s.0) * curvature;
    let d_p1 = -s_1s.1 * dh_pos + s_1r.1 * dh_neg;
    let d_p2 = -s_2r.1 * dh_pos + s_2s.1 * dh_neg;
    [c.kt * v_s * d_xs, c.kt * bracket, c.kt * v_s * d_p1, c.kt * v_s * d_p2]
}

/// The state at null before the pilot pressures have settled: everything centred,
/// all chambers at the mid pressure.
pub fn null_guess(p: &PvParams) -> State {
    let mid = 0.5 * (p.p_s + p.p_t);
    [0.0, 0.0, mid, mid, 0.0, 0.0, mid, mid]
}
