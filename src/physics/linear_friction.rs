//! Friction of a linear joint in the form of seed 000 Table 4: viscous and dry (Coulomb)
//! friction, with an optional Stribeck peak at low speed; sign(v) regularised by
//! tanh(v / v_reg). Table 4's constant offset is a load force (`load.F_offset`), not friction.

use super::friction::dry_viscous;

crate::element_params! {
    /// The primary jack's and guide's friction (`friction.*`; Table 4 without passive jack).
    pub struct LinearFrictionParams = "friction" {
        b_v: "b_v", "N.s/m", 20600.0, [0.0, 1e9], fixed, "Viscous friction coefficient (seed 000 Table 4)";
        f_c: "F_c", "N", 214.0, [0.0, 1e9], fixed, "Dry (Coulomb) friction force (seed 000 Table 4)";
        f_s: "F_s", "N", 214.0, [0.0, 1e9], fixed, "Static (Stribeck peak) friction force; F_s = F_c: no Stribeck effect";
        v_s: "v_s", "m/s", 0.01, [1e-9, 1e6], fixed, "Stribeck velocity";
        v_reg: "v_reg", "m/s", 1e-3, [1e-9, 1e6], fixed, "Regularisation velocity of sign(v)";
    }
}

impl LinearFrictionParams {
    /// Friction force against v and d(force)/dv.
    #[inline(always)]
    pub fn force(&self, v: f64) -> (f64, f64) {
        dry_viscous(self.b_v, self.f_c, self.f_s, self.v_s, self.v_reg, v)
    }
}
