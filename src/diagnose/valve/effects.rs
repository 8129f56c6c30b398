//! Physics the pressure servovalve's baseline model may be missing on its bench: one
//! parameter each (the design's value at a bound or inside), its finite-difference step 1e-4
//! of its bounds' span.

use crate::diagnose::pipeline::{Effect as _, EffectParam};
use crate::physics::pressure_valve::PvParams;

crate::candidate_effects! {
    /// Physics the baseline valve model may be missing.
    pub enum ValveEffect on PvParams {
        /// Leakage from the outlets toward the pilot chambers along the feedback pistons.
        PilotLeakage = "pilot_leakage", "leakage from the outlets toward the pilot chambers along the feedback pistons (clearance c_fb)": [
            EffectParam { name: "c_fb", unit: "m", step: 1e-4 * (15e-6 - 2e-6), lower: 2e-6, upper: 15e-6, neutral: |b| b.c_fb, starts: &[|_, _| 5e-6], typical: |_| 6.5e-6, apply: |_, v, out| out.c_fb = v },
        ];
        /// A null bias of the torque motor.
        CurrentOffset = "current_offset", "null bias of the torque motor, a current i_0 added to the command": [
            EffectParam { name: "i_0", unit: "mA", step: 1e-4 * (3.0 - -3.0), lower: -3.0, upper: 3.0, neutral: |b| b.i_0 * 1e3, starts: &[|_, _| 0.0], typical: |_| 0.5, apply: |_, v, out| out.i_0 = v * 1e-3 },
        ];
        /// A weaker (or stronger) torque motor than designed.
        MotorGain = "torque_motor_gain", "torque-motor force per current differs from the design (ratio k_g / k_g,design)": [
            EffectParam { name: "k_g_ratio", unit: "1", step: 1e-4 * (1.5 - 0.3), lower: 0.3, upper: 1.5, neutral: |_| 1.0, starts: &[|_, _| 0.9], typical: |_| 0.8, apply: |_, v, out| out.k_g *= v },
        ];
    }
}

impl ValveEffect {
    /// The effect's one parameter.
    pub fn param(self) -> &'static EffectParam<PvParams> {
        &self.params()[0]
    }

    /// `base` with this effect at `value`.
    pub fn applied(self, base: &PvParams, value: f64) -> PvParams {
        let mut out = base.clone();
        self.apply(base, &[value], &mut out);
        out
    }
}
