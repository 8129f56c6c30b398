//! The single-rod (differential) cylinder of a linear joint: cap chamber A (area A_A) and
//! rod chamber B (annulus A_B) whose volumes move with the extension x (0 at full
//! retraction), the displacement flows, laminar cross-piston leakage and the hydraulic force.

crate::element_params! {
    /// The primary jack's parameters (`cylinder.*`).
    pub struct CylinderParams = "cylinder" {
        a_a: "A_A", "m2", 1.9635e-3, [1e-8, 1.0], fixed, "Cap-side piston area (50 mm bore)";
        a_b: "A_B", "m2", 1.4726e-3, [1e-8, 1.0], fixed, "Rod-side annulus area (50 mm bore, 25 mm rod)";
        stroke: "stroke", "m", 1.2, [1e-3, 100.0], fixed, "Stroke: x runs from 0 (fully retracted) to stroke";
        v_0a: "V_0A", "m3", 1.0e-4, [1e-9, 10.0], fixed, "Dead volume of the cap chamber and its line to the valve";
        v_0b: "V_0B", "m3", 1.0e-4, [1e-9, 10.0], fixed, "Dead volume of the rod chamber and its line to the valve";
        c_l: "C_L", "m3/(s.Pa)", 1.0e-13, [0.0, 1e-6], fixed, "Cross-piston laminar leakage coefficient (A to B)";
    }
}

impl CylinderParams {
    /// Chamber volumes (A, B) at extension x; dV_A/dx = A_A, dV_B/dx = -A_B.
    #[inline]
    pub fn volumes(&self, x: f64) -> (f64, f64) {
        (self.v_0a + self.a_a * x, self.v_0b + self.a_b * (self.stroke - x))
    }

    /// Extensions beyond which a chamber volume would vanish.
    pub fn volume_limits(&self) -> (f64, f64) {
        (-self.v_0a / self.a_a, self.stroke + self.v_0b / self.a_b)
    }

    /// Cross-piston leakage A -> B.
    #[inline]
    pub fn leakage(&self, p_a: f64, p_b: f64) -> f64 {
        self.c_l * (p_a - p_b)
    }

    /// Net inflows of chambers A and B for the valve flows `q_a`, `q_b` at speed v.
    #[inline]
    pub fn chamber_inflows(&self, q_a: f64, q_b: f64, p_a: f64, p_b: f64, v: f64) -> (f64, f64) {
        let q_l = self.leakage(p_a, p_b);
        (q_a - self.a_a * v - q_l, q_b + self.a_b * v + q_l)
    }

    /// Force on the rod, positive extending.
    #[inline]
    pub fn force(&self, p_a: f64, p_b: f64) -> f64 {
        self.a_a * p_a - self.a_b * p_b
    }
}
