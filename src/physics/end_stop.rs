//! The end stops: a stiff spring-damper beyond either end of the stroke, for a rotary
//! joint (`stop.*` in N.m/rad) or a linear one (`stop.*` in N/m).

crate::element_params! {
    /// The end stops' parameters (`stop.*`).
    pub struct EndStopParams = "stop" {
        k: "k", "N.m/rad", 1e6, [0.0, 1e12], fixed, "End-stop stiffness";
        d: "d", "N.m.s/rad", 1e4, [0.0, 1e9], fixed, "End-stop damping";
        cushion: "cushion", "rad", 0.0, [0.0, 1.0], fixed, "Extension: the stops engage this far before each end of stroke (0 = at the ends, spec v1)";
    }
}

crate::element_params! {
    /// A linear joint's end stops (`stop.*`): the cylinder's heads.
    pub struct LinearEndStopParams = "stop" {
        k: "k", "N/m", 1e8, [0.0, 1e13], fixed, "End-stop stiffness (steel head on a 50 mm rod)";
        d: "d", "N.s/m", 1e5, [0.0, 1e10], fixed, "End-stop damping";
    }
}

impl EndStopParams {
    /// Torque of the stops for angle `theta` inside [min, max], with d/dtheta and d/domega.
    #[inline(always)]
    pub fn torque(&self, theta: f64, omega: f64, min: f64, max: f64) -> (f64, [f64; 2]) {
        spring_damper(self.k, self.d, theta, omega, min + self.cushion, max - self.cushion)
    }
}

impl LinearEndStopParams {
    /// Force of the stops for extension `x` inside [0, stroke], with d/dx and d/dv.
    #[inline(always)]
    pub fn force(&self, x: f64, v: f64, stroke: f64) -> (f64, [f64; 2]) {
        spring_damper(self.k, self.d, x, v, 0.0, stroke)
    }
}

/// A spring-damper acting beyond [min, max], with its derivatives d/d(position, speed).
#[inline(always)]
fn spring_damper(k: f64, d: f64, position: f64, speed: f64, min: f64, max: f64) -> (f64, [f64; 2]) {
    if position > max {
        (-k * (position - max) - d * speed, [-k, -d])
    } else if position < min {
        (-k * (position - min) - d * speed, [-k, -d])
    } else {
        (0.0, [0.0, 0.0])
    }
}
