//! The hoses of one line (valve port -> node -> cylinder port): the fluid volume they hold
//! and the extra compliance of their walls (or of whatever else on the line gives under
//! pressure), pressure-independent, per unit of that volume.

crate::element_params! {
    /// One line's hoses (`hose.*`); both lines are alike.
    pub struct HoseParams = "hose" {
        l_valve: "L_valve", "m", 2.0, [0.0, 100.0], fixed, "Hose from the valve port to the node";
        l_cyl: "L_cyl", "m", 1.0, [0.0, 100.0], fixed, "Hose from the node to the cylinder port";
        d: "d", "m", 0.005, [1e-4, 0.1], fixed, "Hose bore";
        k_wall: "k_wall", "1/Pa", 0.0, [0.0, 1e-6], fixed, "Extension: wall compliance per unit of hose volume (0 = rigid hoses, the documented model)";
    }
}

impl HoseParams {
    /// Fluid volume of one line's hoses.
    #[inline]
    pub fn volume(&self) -> f64 {
        std::f64::consts::PI * 0.25 * self.d * self.d * (self.l_valve + self.l_cyl)
    }

    /// Wall compliance dV/dp of one line [m3/Pa].
    #[inline]
    pub fn compliance(&self) -> f64 {
        self.k_wall * self.volume()
    }
}
