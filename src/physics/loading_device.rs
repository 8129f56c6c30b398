//! The loading device on the rod of the EHA bench, with the moving mass: a force resisting
//! extension that takes the rod after a free travel and engages over a further travel,
//! while the valve was last set to extend; after the valve first goes to retract it decays
//! with a release time towards a retraction force. The documented model's law is the
//! force from the moment the valve extends, released at once as the retraction starts.

use serde::{Deserialize, Serialize};

crate::element_params! {
    /// The loading device's and moving mass's parameters (`load.*`).
    pub struct LoadingDeviceParams = "load" {
        m: "m", "kg", 1.0, [1e-6, 1e6], fixed, "Moving mass (piston, rod and loading device)";
        d_rod: "d_rod", "N.s/m", 3000.0, [0.0, 1e7], fixed, "Damping of rod and device (not documented; the documented 1 kg on undamped oil springs rings at ~1.3 kHz, and 3000 N.s/m is 37 N at 12.5 mm/s)";
        f: "F", "N", 0.0, [-1e6, 1e6], tunable, "Load force resisting extension (the recording's load level)";
        x_free: "x_free", "m", -1.0, [-1.0, 0.1], fixed, "Extension: position where the device takes the rod (-1 m = from the start, the documented model)";
        x_engage: "x_engage", "m", 0.0, [0.0, 0.1], fixed, "Extension: travel over which the force builds up after x_free";
        f_ret: "F_ret", "N", 0.0, [-1e6, 1e6], tunable, "Extension: force resisting extension left once released (negative: the device pushes the retracting rod back)";
        tau_release: "tau_release", "s", 0.0, [0.0, 100.0], tunable, "Extension: release time of the load after the valve goes to retract (0 = at once)";
    }
}

/// What the device is doing: holding (the valve was last set to extend) or releasing since
/// `t_released` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum LoadPhase {
    Holding,
    Released { t_released: f64 },
}

impl LoadingDeviceParams {
    /// Engaged fraction at position x, with d/dx.
    #[inline]
    fn engagement(&self, x: f64) -> (f64, f64) {
        let e = x - self.x_free;
        if e <= 0.0 {
            (0.0, 0.0)
        } else if e >= self.x_engage {
            (1.0, 0.0)
        } else {
            (e / self.x_engage, 1.0 / self.x_engage)
        }
    }

    /// Force resisting extension at position x in `phase`, with d/dx.
    #[inline]
    pub fn force(&self, x: f64, phase: LoadPhase) -> (f64, f64) {
        let (e, de) = self.engagement(x);
        match phase {
            LoadPhase::Holding => (self.f * e, self.f * de),
            LoadPhase::Released { t_released } => {
                let left = if self.tau_release > 0.0 { (-t_released / self.tau_release).exp() } else { 0.0 };
                (self.f_ret + (self.f - self.f_ret) * e * left, (self.f - self.f_ret) * de * left)
            }
        }
    }
}
