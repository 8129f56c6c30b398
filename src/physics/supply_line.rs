//! The supply node of a linear joint: from the power pack through a check valve (the
//! pump takes no flow back) and the line into the volume before the servovalve (the
//! supply passive jack's volume with it). When the passive jack retracts with the valve
//! drawing less than it expels, the node has nowhere to put the fluid: the compensation
//! is a gas accumulator on the node (compliance V_acc p_acc / p^2 above its precharge)
//! and a relief valve to the tank as the last resort.

use super::orifice::orifice;

crate::element_params! {
    /// The supply line's parameters (`supply.*`).
    pub struct SupplyLineParams = "supply" {
        q_nom: "Q_nom", "m3/s", 2.5e-3, [1e-9, 1.0], fixed, "Flow of check valve and line at dp_nom (150 L/min)";
        dp_nom: "dp_nom", "Pa", 2e5, [1e2, 1e9], fixed, "Pressure drop of check valve and line at Q_nom";
        p_crack: "p_crack", "Pa", 0.5e5, [1.0, 1e8], fixed, "The check valve opens fully over this pressure difference";
        v_line: "V_line", "m3", 1e-4, [1e-9, 10.0], fixed, "Volume between the check valve and the servovalve, passive jack excluded";
        v_acc: "V_acc", "m3", 1e-3, [0.0, 10.0], fixed, "Compensation: accumulator gas volume at its precharge (0 = none)";
        p_acc: "p_acc", "Pa", 140e5, [1e5, 1e9], fixed, "Compensation: accumulator precharge pressure";
        p_relief: "p_relief", "Pa", 250e5, [1e5, 1e10], fixed, "Compensation: relief valve cracking pressure (to tank; 1e10 = none)";
        dp_relief: "dp_relief", "Pa", 5e5, [1.0, 1e8], fixed, "Relief valve: it opens fully over this pressure rise";
        g_relief: "G_relief", "m3/(s.Pa)", 1e-9, [0.0, 1e-3], fixed, "Relief valve: flow per pressure above full opening";
    }
}

impl SupplyLineParams {
    /// Flow from the pump into the node, and d/dp_S, d/dp_Sv: the orifice law through
    /// an opening that rises from 0 over p_crack (C1 at the closed check valve).
    #[inline(always)]
    pub fn inflow(&self, p_s: f64, p_sv: f64) -> (f64, f64, f64) {
        let dp = p_s - p_sv;
        if dp <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let k = self.q_nom / self.dp_nom.sqrt();
        let (open, d_open) = if dp < self.p_crack { (dp / self.p_crack, 1.0 / self.p_crack) } else { (1.0, 0.0) };
        let (g, dg) = orifice(dp, self.p_crack);
        let d = k * (d_open * g + open * dg);
        (k * open * g, d, -d)
    }

    /// Relief flow to the tank and d/dp_Sv: quadratic over its opening, then linear.
    #[inline(always)]
    pub fn relief(&self, p_sv: f64) -> (f64, f64) {
        let e = p_sv - self.p_relief;
        if e <= 0.0 || self.g_relief == 0.0 {
            (0.0, 0.0)
        } else if e < self.dp_relief {
            (self.g_relief * e * e / (2.0 * self.dp_relief), self.g_relief * e / self.dp_relief)
        } else {
            (self.g_relief * (e - 0.5 * self.dp_relief), self.g_relief)
        }
    }

    /// The accumulator's compliance dV_fluid/dp and its derivative (0 at or below precharge).
    #[inline(always)]
    pub fn accumulator_compliance(&self, p_sv: f64) -> (f64, f64) {
        if self.v_acc == 0.0 || p_sv <= self.p_acc {
            return (0.0, 0.0);
        }
        let c = self.v_acc * self.p_acc / (p_sv * p_sv);
        (c, -2.0 * c / p_sv)
    }

    /// Fluid held in the accumulator at p_Sv (isothermal gas).
    pub fn accumulator_fluid(&self, p_sv: f64) -> f64 {
        if p_sv <= self.p_acc { 0.0 } else { self.v_acc * (1.0 - self.p_acc / p_sv) }
    }
}
