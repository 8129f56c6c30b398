//! Friction in the vane seals: viscous, Coulomb and Stribeck, with sign(omega)
//! regularised by tanh(omega / omega_reg).

crate::element_params! {
    /// The friction's parameters (`friction.*`).
    pub struct FrictionParams = "friction" {
        b_v: "b_v", "N.m.s/rad", 60.1, [0.0, 1e9], fixed, "Viscous friction coefficient";
        b_c: "b_c", "N.m", 17.3, [0.0, 1e9], fixed, "Coulomb friction torque";
        b_s: "b_s", "N.m", 17.3, [0.0, 1e9], fixed, "Static (Stribeck peak) friction torque";
        omega_s: "omega_s", "rad/s", 0.05, [1e-9, 1e6], fixed, "Stribeck velocity";
        omega_reg: "omega_reg", "rad/s", 2e-3, [1e-9, 1e6], fixed, "Regularisation velocity of sign(omega)";
    }
}

impl FrictionParams {
    /// Friction torque against omega and d(torque)/d(omega). The exponential and the tanh
    /// are evaluated only where they act (Stribeck peak above Coulomb; any dry friction).
    #[inline(always)]
    pub fn torque(&self, omega: f64) -> (f64, f64) {
        if self.b_c == 0.0 && self.b_s == 0.0 {
            return (self.b_v * omega, self.b_v);
        }
        let s = (omega / self.omega_reg).tanh();
        let ds = (1.0 - s * s) / self.omega_reg;
        if self.b_s == self.b_c {
            return (self.b_v * omega + s * self.b_c, self.b_v + ds * self.b_c);
        }
        let e = (-omega.abs() / self.omega_s).exp();
        let de = -omega.signum() / self.omega_s * e;
        let coulomb = self.b_c + (self.b_s - self.b_c) * e;
        (self.b_v * omega + s * coulomb, self.b_v + ds * coulomb + s * (self.b_s - self.b_c) * de)
    }
}
