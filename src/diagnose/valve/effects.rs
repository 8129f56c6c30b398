//! Physics the pressure servovalve's baseline model may be missing on its bench.

use crate::diagnose::pipeline::{self, EffectParam, EffectRow};
use crate::physics::pressure_valve::PvParams;

/// Physics the baseline valve model may be missing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValveEffect {
    /// Leakage from the outlets toward the pilot chambers along the feedback pistons.
    PilotLeakage,
    /// A null bias of the torque motor.
    CurrentOffset,
    /// A weaker (or stronger) torque motor than designed.
    MotorGain,
}

/// Bounds of a parameter; the finite-difference step is 1e-4 of their span.
const fn p(name: &'static str, unit: &'static str, lower: f64, upper: f64) -> EffectParam {
    EffectParam::new(name, unit, 1e-4 * (upper - lower), lower, upper)
}

/// One parameter each (the design's value is at a bound or inside).
impl pipeline::Effect for ValveEffect {
    const TABLE: &'static [EffectRow<ValveEffect>] = &[
        EffectRow {
            effect: ValveEffect::PilotLeakage,
            id: "pilot_leakage",
            describe: "leakage from the outlets toward the pilot chambers along the feedback pistons (clearance c_fb)",
            params: &[p("c_fb", "m", 2e-6, 15e-6)],
        },
        EffectRow {
            effect: ValveEffect::CurrentOffset,
            id: "current_offset",
            describe: "null bias of the torque motor, a current i_0 added to the command",
            params: &[p("i_0", "mA", -3.0, 3.0)],
        },
        EffectRow {
            effect: ValveEffect::MotorGain,
            id: "torque_motor_gain",
            describe: "torque-motor force per current differs from the design (ratio k_g / k_g,design)",
            params: &[p("k_g_ratio", "1", 0.3, 1.5)],
        },
    ];
}

impl ValveEffect {
    pub const ALL: [ValveEffect; 3] = [ValveEffect::PilotLeakage, ValveEffect::CurrentOffset, ValveEffect::MotorGain];

    /// The effect's one parameter.
    pub fn param(self) -> EffectParam {
        pipeline::Effect::params(self)[0]
    }

    /// A typical magnitude, for generated recordings.
    pub fn typical(self) -> f64 {
        match self {
            ValveEffect::PilotLeakage => 6.5e-6,
            ValveEffect::CurrentOffset => 0.5,
            ValveEffect::MotorGain => 0.8,
        }
    }

    /// The value at which the effect leaves `base` as it is.
    pub fn neutral(self, base: &PvParams) -> f64 {
        match self {
            ValveEffect::PilotLeakage => base.c_fb,
            ValveEffect::CurrentOffset => base.i_0 * 1e3,
            ValveEffect::MotorGain => 1.0,
        }
    }

    /// Starting points of the fit.
    pub fn starts(self) -> &'static [f64] {
        match self {
            ValveEffect::PilotLeakage => &[5e-6],
            ValveEffect::CurrentOffset => &[0.0],
            ValveEffect::MotorGain => &[0.9],
        }
    }

    /// `base` with this effect at `value`.
    pub fn apply(self, base: &PvParams, value: f64) -> PvParams {
        let mut p = base.clone();
        match self {
            ValveEffect::PilotLeakage => p.c_fb = value,
            ValveEffect::CurrentOffset => p.i_0 = value * 1e-3,
            ValveEffect::MotorGain => p.k_g *= value,
        }
        p
    }
}

