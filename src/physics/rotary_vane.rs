//! The rotary vane actuator: two chambers whose volumes move with the vane angle, the
//! displacement flow D*omega, laminar cross-vane leakage, and the hydraulic torque.

crate::element_params! {
    /// The vane actuator's parameters (`actuator.*`).
    pub struct VaneParams = "actuator" {
        d: "D", "m3/rad", 6.2e-5, [1e-9, 1.0], fixed, "Vane displacement";
        theta_min: "theta_min", "rad", -2.35619449, [-100.0, 0.0], fixed, "Lower end of stroke (theta is 0 at mid stroke or inside the stroke)";
        theta_max: "theta_max", "rad", 2.35619449, [0.0, 100.0], fixed, "Upper end of stroke; above theta_min";
        v_0: "V_0", "m3", 3.0e-5, [1e-12, 10.0], fixed, "Dead volume per chamber";
        c_l: "C_L", "m3/(s.Pa)", 5.0e-13, [0.0, 1e-6], fixed, "Cross-vane laminar leakage coefficient";
    }
}

impl VaneParams {
    /// Chamber volumes (A, B) at angle theta; dV_A/dtheta = D, dV_B/dtheta = -D.
    #[inline]
    pub fn volumes(&self, theta: f64) -> (f64, f64) {
        (self.v_0 + self.d * (theta - self.theta_min), self.v_0 + self.d * (self.theta_max - theta))
    }

    /// Angles beyond which a chamber volume would vanish.
    pub fn volume_limits(&self) -> (f64, f64) {
        (self.theta_min - self.v_0 / self.d, self.theta_max + self.v_0 / self.d)
    }

    /// Cross-vane leakage A -> B.
    #[inline]
    pub fn leakage(&self, p_a: f64, p_b: f64) -> f64 {
        self.c_l * (p_a - p_b)
    }

    /// Net inflows of chambers A and B for the valve flows `q_a`, `q_b` at speed omega.
    #[inline]
    pub fn chamber_inflows(&self, q_a: f64, q_b: f64, p_a: f64, p_b: f64, omega: f64) -> (f64, f64) {
        let q_l = self.leakage(p_a, p_b);
        (q_a - self.d * omega - q_l, q_b + self.d * omega + q_l)
    }

    #[inline]
    pub fn torque(&self, p_a: f64, p_b: f64) -> f64 {
        self.d * (p_a - p_b)
    }
}
