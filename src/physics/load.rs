//! The load on the joint: inertia, gravity of the link (sin and cos terms) and a
//! constant torque offset.

crate::element_params! {
    /// The load's parameters (`load.*`).
    pub struct LoadParams = "load" {
        j: "J", "kg.m2", 10.0, [1e-9, 1e9], fixed, "Inertia of joint and link";
        m_x: "M_x", "N.m", 260.0, [-1e5, 1e5], tunable, "Gravity torque amplitude, sin(theta) term (1e5 N.m, some 80 times what the Maestro's vane holds, is what the end stops still hold: beyond, a solver fails)";
        m_y: "M_y", "N.m", 0.0, [-1e5, 1e5], tunable, "Gravity torque amplitude, cos(theta) term (range as M_x)";
        tau_offset: "tau_offset", "N.m", 0.0, [-1e5, 1e5], tunable, "Constant load torque offset (range as M_x)";
    }
}

impl LoadParams {
    /// Gravity torque and its derivative d/dtheta (no trigonometry for a balanced link).
    #[inline(always)]
    pub fn gravity(&self, theta: f64) -> (f64, f64) {
        if self.m_x == 0.0 && self.m_y == 0.0 {
            return (0.0, 0.0);
        }
        let (sin, cos) = theta.sin_cos();
        (self.m_x * sin + self.m_y * cos, self.m_x * cos - self.m_y * sin)
    }
}
