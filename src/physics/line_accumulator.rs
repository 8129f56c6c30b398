//! A gas-charged accumulator on a line behind an on/off valve that opens when its line is
//! the low-pressure one (the other line's pressure is higher). The oil it holds is a state:
//! its gas follows the polytropic law above the precharge; below it the bladder sits on its
//! seat, a stiff spring that keeps the oil volume from going negative. The valve is a finite
//! conductance switched smoothly over `dp_switch` around equal line pressures, so that the
//! right-hand side stays continuous where the two lines' pressures cross at rest.

crate::element_params! {
    /// The line accumulators' parameters (`accumulator.*`); both are alike.
    pub struct LineAccumulatorParams = "accumulator" {
        v_c: "V_c", "m3", 0.35e-3, [1e-7, 1.0], fixed, "Gas volume at the precharge";
        p_pre: "p_pre", "Pa", 2e5, [0.0, 1e8], fixed, "Precharge pressure (gauge)";
        kappa: "kappa", "1", 1.4, [1.0, 1.67], fixed, "Polytropic index of the gas (not documented: adiabatic assumed)";
        g: "G", "m3/(s.Pa)", 2e-10, [1e-14, 1e-6], fixed, "Conductance of the on/off valve when open (not documented)";
        dp_switch: "dp_switch", "Pa", 0.1e5, [1.0, 1e7], fixed, "The on/off valve goes from shut to open over this difference of the line pressures";
    }
}

/// Stiffness of the bladder on its seat [Pa/m3]: 0.1 cm3 below empty costs 10 bar.
const SEAT: f64 = 1e13;

impl LineAccumulatorParams {
    /// Gas pressure (absolute) holding `v_f` of oil, ambient `p_amb`, with d/dv_f.
    #[inline]
    pub fn gas_pressure(&self, v_f: f64, p_amb: f64) -> (f64, f64) {
        let p0 = self.p_pre + p_amb;
        if v_f <= 0.0 {
            return (p0 + SEAT * v_f, SEAT);
        }
        let gas = (self.v_c - v_f).max(1e-3 * self.v_c);
        let p = p0 * (self.v_c / gas).powf(self.kappa);
        (p, self.kappa * p / gas)
    }

    /// Oil held in equilibrium with line pressure `p` (absolute).
    pub fn fluid_at(&self, p: f64, p_amb: f64) -> f64 {
        let p0 = self.p_pre + p_amb;
        if p <= p0 { (p - p0) / SEAT } else { self.v_c * (1.0 - (p0 / p).powf(1.0 / self.kappa)) }
    }

    /// Flow from the accumulator into its line at line pressure `p_line` with the other
    /// line at `p_other`, holding `v_f`; with d/d(p_line, p_other, v_f).
    #[inline]
    pub fn flow(&self, p_line: f64, p_other: f64, v_f: f64, p_amb: f64) -> (f64, [f64; 3]) {
        let z = (p_other - p_line) / self.dp_switch;
        let open = 1.0 / (1.0 + (-z).exp());
        let d_open = open * (1.0 - open) / self.dp_switch;
        let (p_gas, dp_gas) = self.gas_pressure(v_f, p_amb);
        let dp = p_gas - p_line;
        let q = self.g * open * dp;
        (q, [self.g * (-d_open * dp - open), self.g * d_open * dp, self.g * open * dp_gas])
    }
}
