//! The passive jacks of seed 000 §5: two telescopic jacks that carry the supply and the
//! return through the linear joint and move with it. A rod on one side of each piston
//! makes its fluid volume grow with the extension (dV/dx = A); by virtual work the same
//! area gives its pressure force p A, extending. The supply jack's volume is part of the
//! supply node after it (`supply_line`); the return jack's change goes to the tank, whose
//! air takes it. Their seals and long guides add friction to the moving section.

use super::friction::dry_viscous;

crate::element_params! {
    /// The passive jacks' parameters (`passive.*`); all 0 for the bench without them.
    pub struct PassiveJackParams = "passive" {
        a_s: "A_S", "m2", 1.131e-4, [0.0, 1.0], fixed, "Supply jack: volume change per extension, rod area (12 mm rod)";
        a_r: "A_R", "m2", 1.131e-4, [0.0, 1.0], fixed, "Return jack: volume change per extension, rod area (12 mm rod)";
        v_0: "V_0", "m3", 5.0e-5, [0.0, 10.0], fixed, "Supply jack's fluid volume at full retraction";
        b_v: "b_v", "N.s/m", 4000.0, [0.0, 1e9], fixed, "Viscous friction of both jacks (seed 000 Table 4: 24600 - 20600)";
        f_c: "F_c", "N", 524.0, [0.0, 1e9], fixed, "Dry friction of both jacks (seed 000 Table 4: 738 - 214)";
    }
}

impl PassiveJackParams {
    /// The supply jack's fluid volume at extension x; d/dx = A_S.
    #[inline]
    pub fn supply_volume(&self, x: f64) -> f64 {
        self.v_0 + self.a_s * x
    }

    /// Pressure force of both jacks on the moving section, extending, and d/dp_Sv.
    #[inline]
    pub fn force(&self, p_sv: f64, p_t: f64) -> (f64, f64) {
        (self.a_s * p_sv + self.a_r * p_t, self.a_s)
    }

    /// Friction force of both jacks against v, and d/dv (sign(v) regularised by `v_reg`).
    #[inline(always)]
    pub fn friction(&self, v: f64, v_reg: f64) -> (f64, f64) {
        dry_viscous(self.b_v, self.f_c, self.f_c, 1.0, v_reg, v)
    }

    /// Flow the return jack draws from the tank at speed v.
    #[inline]
    pub fn return_draw(&self, v: f64) -> f64 {
        self.a_r * v
    }
}
