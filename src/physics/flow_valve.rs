//! The four-way flow servovalve of spec v1: a second-order spool driven by the command,
//! four metering lands (P->A, A->T, P->B, B->T) with the orifice law, a leakage opening on
//! every land, and the switchable extensions null bias `u_0` and overlap `x_d`.

use super::orifice::orifice;

crate::element_params! {
    /// The flow servovalve's parameters (`valve.*`).
    pub struct FlowValveParams = "valve" {
        q_rated: "Q_rated", "m3/s", 5.5e-3 / 60.0, [1e-9, 1.0], fixed, "Rated flow of the servovalve at dp_rated (5.5 L/min)";
        dp_rated: "dp_rated", "Pa", 70e5, [1e3, 1e9], fixed, "Rated pressure drop over both lands";
        f_n: "f_n", "Hz", 80.0, [1e-2, 1e5], fixed, "Spool natural frequency";
        zeta: "zeta", "1", 0.7, [1e-3, 100.0], fixed, "Spool damping ratio";
        x_leak: "x_leak", "1", 0.025, [0.0, 1.0], fixed, "Leakage opening of every land, normalised";
        p_tr: "p_tr", "Pa", 1e5, [1.0, 1e8], fixed, "Laminar/turbulent transition pressure of the orifice law";
        u_0: "u_0", "1", 0.0, [-1.0, 1.0], tunable, "Extension: valve null bias added to the command (0 = baseline)";
        x_d: "x_d", "1", 0.0, [0.0, 0.9], fixed, "Extension: spool overlap dead band, normalised (0 = baseline)";
    }
}

impl FlowValveParams {
    pub fn omega_n(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.f_n
    }

    /// The spool's target: command plus null bias, saturated at +-1.
    pub fn spool_command(&self, u: f64) -> f64 {
        (u + self.u_0).clamp(-1.0, 1.0)
    }

    /// d(x_v, v_v)/dt of the spool; its Jacobian is [`Self::spool_jacobian`].
    #[inline]
    pub fn spool_rates(&self, u: f64, x_v: f64, v_v: f64) -> [f64; 2] {
        let wn = self.omega_n();
        [v_v, wn * wn * (self.spool_command(u) - x_v) - 2.0 * self.zeta * wn * v_v]
    }

    /// d(spool_rates[1])/du: the spool's acceleration per command, 0 where it saturates.
    pub fn spool_command_gain(&self, u: f64) -> f64 {
        let wn = self.omega_n();
        if (u + self.u_0).abs() < 1.0 { wn * wn } else { 0.0 }
    }

    /// d(spool_rates)/d(x_v, v_v): constant.
    pub fn spool_jacobian(&self) -> [[f64; 2]; 2] {
        let wn = self.omega_n();
        [[0.0, 1.0], [-wn * wn, -2.0 * self.zeta * wn]]
    }
}

/// The flows through the four lands at one spool position, with their partial derivatives.
#[derive(Debug, Clone, Copy)]
pub struct MeteredFlows {
    /// Spool position seen by the metering edges (clamped to +-1).
    pub x: f64,
    pub q_pa: f64,
    pub q_at: f64,
    pub q_pb: f64,
    pub q_bt: f64,
    /// d(q_pa - q_at)/dx_v and d(q_pa - q_at)/dp_A.
    pub dq_a: [f64; 2],
    /// d(q_pb - q_bt)/dx_v and d(q_pb - q_bt)/dp_B.
    pub dq_b: [f64; 2],
    /// d(q_pa - q_at)/dp_S and d(q_pb - q_bt)/dp_S: for a supply pressure that is a state.
    pub dq_a_dps: f64,
    pub dq_b_dps: f64,
    /// d(q_pa - q_at)/dp_T and d(q_pb - q_bt)/dp_T: for the tank pressure as an input.
    pub dq_a_dpt: f64,
    pub dq_b_dpt: f64,
    /// d(q_pa + q_pb)/d(x_v, p_S, p_A, p_B): the flow drawn from the supply.
    pub dq_s: [f64; 4],
}

impl MeteredFlows {
    /// Net valve flows into chambers A and B.
    pub fn net(&self) -> (f64, f64) {
        (self.q_pa - self.q_at, self.q_pb - self.q_bt)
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

/// Flows of the lands for spool state `x_v` between supply `p_s`, tank `p_t` and the ports.
#[inline(always)]
pub fn metered_flows(p: &FlowValveParams, x_v: f64, p_s: f64, p_t: f64, p_a: f64, p_b: f64) -> MeteredFlows {
    let x = x_v.clamp(-1.0, 1.0);
    let dx_dxv = if x_v.abs() < 1.0 { 1.0 } else { 0.0 };
    let (xo, dxo) = opening(x, p.x_d);
    let k_v = p.q_rated / (p.dp_rated / 2.0).sqrt();
    let pos = if xo > 0.0 { (xo, dxo) } else { (0.0, 0.0) };
    let neg = if xo < 0.0 { (-xo, -dxo) } else { (0.0, 0.0) };
    // P->A and B->T open with +x, A->T and P->B with -x.
    let (a_pa, da_pa) = (pos.0 + p.x_leak, pos.1);
    let (a_bt, da_bt) = (pos.0 + p.x_leak, pos.1);
    let (a_at, da_at) = (neg.0 + p.x_leak, neg.1);
    let (a_pb, da_pb) = (neg.0 + p.x_leak, neg.1);

    let (g_pa, dg_pa) = orifice(p_s - p_a, p.p_tr);
    let (g_at, dg_at) = orifice(p_a - p_t, p.p_tr);
    let (g_pb, dg_pb) = orifice(p_s - p_b, p.p_tr);
    let (g_bt, dg_bt) = orifice(p_b - p_t, p.p_tr);

    MeteredFlows {
        x,
        q_pa: k_v * a_pa * g_pa,
        q_at: k_v * a_at * g_at,
        q_pb: k_v * a_pb * g_pb,
        q_bt: k_v * a_bt * g_bt,
        dq_a: [(k_v * da_pa * g_pa - k_v * da_at * g_at) * dx_dxv, -k_v * a_pa * dg_pa - k_v * a_at * dg_at],
        dq_b: [(k_v * da_pb * g_pb - k_v * da_bt * g_bt) * dx_dxv, -k_v * a_pb * dg_pb - k_v * a_bt * dg_bt],
        dq_a_dps: k_v * a_pa * dg_pa,
        dq_b_dps: k_v * a_pb * dg_pb,
        dq_a_dpt: k_v * a_at * dg_at,
        dq_b_dpt: k_v * a_bt * dg_bt,
        dq_s: [k_v * (da_pa * g_pa + da_pb * g_pb) * dx_dxv, k_v * (a_pa * dg_pa + a_pb * dg_pb), -k_v * a_pa * dg_pa, -k_v * a_pb * dg_pb],
    }
}
