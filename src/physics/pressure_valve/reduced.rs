//! The reduced pilot stage (`pvalve.pilot_model` = 1): a singular-perturbation reduction
//! of eqs. 2-13 for digital-twin speed. What is fast becomes quasi-static:
//! - the armature-flapper (698 Hz): m_f, b_f -> 0, so x_f follows its force balance;
//! - the spool's inertia on the hydraulic spring of the pilot chambers (4.8 kHz): m_s -> 0
//!   with the differential pilot pressure incompressible, so the spool's force balance gives
//!   P' - P'' and the pilot chambers' flow difference moves the spool.
//! The common pilot pressure (P' + P'')/2 (295 Hz, damping ratio 1) and the spool position
//! stay states. Every equation is closed-form: no iteration inside the right-hand side.
//! The static figures are the full model's (the equilibria are the same equations); the
//! measured error on trajectories is in docs/pressure-valve.md.

use super::{load_flows, pilot_flows, PvConsts, PvFlows, PvInputs, PvParams};
use crate::physics::chamber::continuity;

/// One evaluation of the reduced valve.
pub struct ReducedValve {
    /// d/dt of the common pilot pressure (P' + P'')/2 and of the spool position.
    pub dp_common: f64,
    pub v_s: f64,
    /// Net flows the valve delivers into ports 1 and 2 (as `valve_rhs`).
    pub q_ports: [f64; 2],
    /// The quasi-static flapper position and pilot pressures P', P''.
    pub x_f: f64,
    pub p_pilot: [f64; 2],
    /// Partial derivatives of `dp_common`, `v_s`, `q_ports[0]`, `q_ports[1]` (rows) in
    /// `p_common`, `x_s`, `p1`, `p2` (columns).
    pub jacobian: [[f64; 4]; 4],
}

/// The reduced valve at common pilot pressure `p_common`, spool position `x_s` and port
/// pressures `p1`, `p2`; its flows and forces go to `fl`. Its `jacobian` is computed
/// only with `JACOBIAN` (else 0).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn reduced_valve<const JACOBIAN: bool>(p: &PvParams, c: &PvConsts, inp: &PvInputs, p_common: f64, x_s: f64, p1: f64, p2: f64, fl: &mut PvFlows) -> ReducedValve {
    let (a1, a2, inv_a1) = (c.a1, c.a2, c.inv_a1);
    // the speed-dependent spool forces (viscous, transient flow force) vanish with m_s:
    // they act on the 4.8 kHz mode only
    *fl = load_flows::<JACOBIAN>(p, c, x_s, 0.0, p1, p2);
    // massless spool (eq. 10): A_1 (P' - P'') balances feedback, springs and steady flow force
    let dp_pilot = (a2 * (p1 - p2) + 2.0 * p.k_s * x_s + fl.f_ss - inp.f_ext) * inv_a1;
    let (pr, pl) = (p_common + 0.5 * dp_pilot, p_common - 0.5 * dp_pilot);
    // quasi-static flapper (eq. 4)
    let x_f = (c.a_n * (pl - pr) + p.k_g * (inp.current + p.i_0)) * c.inv_k_net;
    pilot_flows::<JACOBIAN>(p, c, x_f, x_s, pr, pl, p1, p2, fl);
    let q_r = fl.q_or[0] - fl.q_noz[0] - fl.q_sl[0] + fl.q_op[0];
    let q_l = fl.q_or[1] - fl.q_noz[1] - fl.q_sl[1] + fl.q_op[1];
    // both chambers follow the common pressure: (V' + V'') = 2 V_p0 takes the sum of their
    // inflows, and chamber ' passes the rest on to the spool (eq. 6)
    let common = continuity(&p.pilot_fluid(), p_common, c.v_pilot, q_r + q_l);
    let share_r = (p.v_p0 + a1 * x_s).max(0.05 * p.v_p0) * c.inv_v_pilot;
    let v_s = (q_r - share_r * (q_r + q_l)) * inv_a1;
    let q_ports = [fl.q_1s - fl.q_1r - fl.q_op[1] + a2 * v_s, fl.q_2s - fl.q_2r - fl.q_op[0] - a2 * v_s];

    let mut jacobian = [[0.0; 4]; 4];
    if !JACOBIAN {
        return ReducedValve { dp_common: common.rate, v_s, q_ports, x_f, p_pilot: [pr, pl], jacobian };
    }
    // the chain rule through the same steps, for the columns p_common, x_s, p1, p2
    let d_share_xs = if p.v_p0 + a1 * x_s > 0.05 * p.v_p0 { a1 * c.inv_v_pilot } else { 0.0 };
    let [[fss_xs, fss_p1, fss_p2], [m1_xs, m1_p1, _], [m2_xs, _, m2_p2]] = fl.d_load;
    let d_dp_pilot = [0.0, (2.0 * p.k_s + fss_xs) * inv_a1, (a2 + fss_p1) * inv_a1, (-a2 + fss_p2) * inv_a1];
    for k in 0..4 {
        let unit = |j: usize| if j == k { 1.0 } else { 0.0 };
        let (d_pc, d_xs, d_p1, d_p2) = (unit(0), unit(1), unit(2), unit(3));
        let d_pr = d_pc + 0.5 * d_dp_pilot[k];
        let d_pl = d_pc - 0.5 * d_dp_pilot[k];
        let d_xf = -c.a_n * d_dp_pilot[k] * c.inv_k_net;
        let d_qr = fl.dq_pilot[0] * d_pr + fl.dq_pilot_xf[0] * d_xf + fl.dq_pilot_xs[0] * d_xs + c.g_op * d_p2;
        let d_ql = fl.dq_pilot[1] * d_pl + fl.dq_pilot_xf[1] * d_xf + fl.dq_pilot_xs[1] * d_xs + c.g_op * d_p1;
        let d_vs = (d_qr - share_r * (d_qr + d_ql) - d_share_xs * d_xs * (q_r + q_l)) * inv_a1;
        let d_m1 = m1_xs * d_xs + m1_p1 * d_p1;
        let d_m2 = m2_xs * d_xs + m2_p2 * d_p2;
        jacobian[0][k] = common.d_inflow * (d_qr + d_ql) + common.d_pressure * d_pc;
        jacobian[1][k] = d_vs;
        jacobian[2][k] = d_m1 - c.g_op * (d_p1 - d_pl) + a2 * d_vs;
        jacobian[3][k] = d_m2 - c.g_op * (d_p2 - d_pr) - a2 * d_vs;
    }
    ReducedValve { dp_common: common.rate, v_s, q_ports, x_f, p_pilot: [pr, pl], jacobian }
}
