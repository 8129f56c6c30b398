//! A fixed-displacement pump turned at a measured shaft speed: its ideal flow is the
//! displacement times the speed, less a laminar leakage from its outlet to its inlet that
//! rises with the pressure difference (the Simscape analytical pump: the leakage coefficient
//! follows from the volumetric efficiency at a nominal speed and pressure rise).

crate::element_params! {
    /// The pump's parameters (`pump.*`); defaults are the EHA bench's documented pump.
    pub struct PumpParams = "pump" {
        d: "D", "m3/rev", 1.6e-6, [1e-9, 1e-3], fixed, "Displacement per revolution of the logged shaft speed";
        speed_gain: "speed_gain", "1", 1.0, [0.1, 10.0], fixed, "True shaft speed per logged speed (only D * speed_gain acts on the flow)";
        eta_v: "eta_v", "1", 0.92, [0.0, 1.0], fixed, "Volumetric efficiency at n_nom and dp_nom (sets the leakage)";
        n_nom: "n_nom", "rpm", 1500.0, [1.0, 1e5], fixed, "Nominal speed of the efficiency point";
        dp_nom: "dp_nom", "Pa", 250e5, [1e3, 1e9], fixed, "Nominal pressure rise of the efficiency point";
    }
}

impl PumpParams {
    /// Laminar leakage coefficient outlet -> inlet [m3/(s.Pa)]: the flow lost at the
    /// efficiency point over its pressure rise.
    #[inline]
    pub fn leakage_coefficient(&self) -> f64 {
        (1.0 - self.eta_v) * self.d * self.n_nom / 60.0 / self.dp_nom
    }

    /// Delivered flow at logged speed `n` [rpm] against the rise `dp` (outlet - inlet), with
    /// d/d(dp); never negative: the pump does not run backwards on its own leakage.
    #[inline]
    pub fn flow(&self, n: f64, dp: f64) -> (f64, f64) {
        let k = self.leakage_coefficient();
        let q = self.d * self.speed_gain * n / 60.0 - k * dp;
        if q > 0.0 { (q, -k) } else { (0.0, 0.0) }
    }
}
