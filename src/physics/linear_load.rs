//! The moving section of a linear joint: its mass, gravity along the axis at an
//! inclination, and a constant force (Table 4's offset).

/// Standard gravity [m/s2].
pub const G: f64 = 9.80665;

crate::element_params! {
    /// The moving mass's parameters (`load.*`).
    pub struct LinearLoadParams = "load" {
        m: "m", "kg", 50.0, [1e-6, 1e6], fixed, "Moving mass: primary jack rod, carriage, passive jacks' moving tubes and payload";
        incline: "incline", "rad", 0.0, [-1.5707963267948966, 1.5707963267948966], tunable, "Inclination of the axis: 0 horizontal, +pi/2 extending straight up (gravity m g sin(incline) resists extension)";
        // Table 4's offset (305 N) is what the chamber pressures saw; the passive jacks'
        // pressure force at 211/1 bar (A_S p_S + A_R p_T = 2397.7 N, extending) is added
        // so that the bench shows that offset (docs/linear-joint.md).
        f_offset: "F_offset", "N", 305.0 + 1.131e-4 * (211e5 + 1e5), [-1e9, 1e9], tunable, "Constant force resisting extension (seed 000 Table 4 offset, plus the passive jacks' pressure force at the nominal supply)";
    }
}

impl LinearLoadParams {
    /// Gravity force along the axis, resisting extension (no trigonometry when horizontal).
    #[inline(always)]
    pub fn gravity(&self) -> f64 {
        if self.incline == 0.0 { 0.0 } else { self.m * G * self.incline.sin() }
    }
}
