//! The end stops: a stiff spring-damper beyond either end of the stroke.

crate::element_params! {
    /// The end stops' parameters (`stop.*`).
    pub struct EndStopParams = "stop" {
        k: "k", "N.m/rad", 1e6, [0.0, 1e12], fixed, "End-stop stiffness";
        d: "d", "N.m.s/rad", 1e4, [0.0, 1e9], fixed, "End-stop damping";
        cushion: "cushion", "rad", 0.0, [0.0, 1.0], fixed, "Extension: the stops engage this far before each end of stroke (0 = at the ends, spec v1)";
    }
}

impl EndStopParams {
    /// Torque of the stops for angle `theta` inside [min, max], with d/dtheta and d/domega.
    #[inline(always)]
    pub fn torque(&self, theta: f64, omega: f64, min: f64, max: f64) -> (f64, [f64; 2]) {
        let (min, max) = (min + self.cushion, max - self.cushion);
        if theta > max {
            (-self.k * (theta - max) - self.d * omega, [-self.k, -self.d])
        } else if theta < min {
            (-self.k * (theta - min) - self.d * omega, [-self.k, -self.d])
        } else {
            (0.0, [0.0, 0.0])
        }
    }
}
