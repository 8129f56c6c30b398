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
    /// Friction torque against omega and d(torque)/d(omega).
    #[inline(always)]
    pub fn torque(&self, omega: f64) -> (f64, f64) {
        dry_viscous(self.b_v, self.b_c, self.b_s, self.omega_s, self.omega_reg, omega)
    }
}

/// Viscous, Coulomb and Stribeck friction against `speed` (rotary or linear: the units are
/// the caller's), with its derivative d/d(speed). The exponential and the tanh are
/// evaluated only where they act (Stribeck peak above Coulomb; any dry friction).
#[inline(always)]
pub fn dry_viscous(viscous: f64, coulomb: f64, stribeck_peak: f64, stribeck_speed: f64, regularisation: f64, speed: f64) -> (f64, f64) {
    if coulomb == 0.0 && stribeck_peak == 0.0 {
        return (viscous * speed, viscous);
    }
    let s = (speed / regularisation).tanh();
    let ds = (1.0 - s * s) / regularisation;
    if stribeck_peak == coulomb {
        return (viscous * speed + s * coulomb, viscous + ds * coulomb);
    }
    let e = (-speed.abs() / stribeck_speed).exp();
    let de = -speed.signum() / stribeck_speed * e;
    let dry = coulomb + (stribeck_peak - coulomb) * e;
    (viscous * speed + s * dry, viscous + ds * dry + s * (stribeck_peak - coulomb) * de)
}
