//! The library of candidate physics: each a parametrised extension of the
//! baseline model, off by default, fitted on top of the nuisance parameters.

use crate::diagnose::pipeline::{self, EffectRow};
use crate::diagnose::rig::JointEffect;
use crate::joints::flow_rotary::FlowJointParams as Params;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Effect {
    CoulombFriction,
    InternalLeakage,
    ValveOffset,
    ValveOverlap,
    EntrainedAir,
    GravityLoad,
}

use pipeline::EffectParam as P;

impl pipeline::Effect for Effect {
    const TABLE: &'static [EffectRow<Effect>] = &[
        EffectRow {
            effect: Effect::CoulombFriction,
            id: "coulomb_friction",
            describe: "Coulomb and Stribeck friction in the vane seals (torque against motion, peaking at low speed)",
            params: &[P::new("b_c", "N.m", 0.5, 0.0, 1e4), P::new("b_s", "N.m", 0.5, 0.0, 1e4), P::new("omega_s", "rad/s", 1e-3, 1e-3, 2.0)],
        },
        EffectRow {
            effect: Effect::InternalLeakage,
            id: "internal_leakage",
            describe: "extra laminar leakage across the vane from the high- to the low-pressure chamber (C_L adds to actuator.C_L)",
            params: &[P::new("C_L", "m3/(s.Pa)", 2e-14, -1e-9, 1e-9)],
        },
        EffectRow { effect: Effect::ValveOffset, id: "valve_offset", describe: "a null bias of the servovalve: flow at zero command", params: &[P::new("u0", "1", 1e-4, -0.5, 0.5)] },
        EffectRow {
            effect: Effect::ValveOverlap,
            id: "valve_overlap",
            describe: "spool overlap: a dead band around null where the valve passes no metered flow",
            params: &[P::new("x_d", "1", 1e-4, 0.0, 0.5)],
        },
        EffectRow {
            effect: Effect::EntrainedAir,
            id: "entrained_air",
            describe: "entrained air: an effective bulk modulus that falls at low pressure",
            params: &[P::new("alpha", "1", 1e-4, 0.0, 1.0)],
        },
        EffectRow {
            effect: Effect::GravityLoad,
            id: "gravity_load",
            describe: "an unmodelled payload: extra gravity torque dM_x*sin(theta) on top of load.M_x",
            params: &[P::new("dM_x", "N.m", 0.5, -1e5, 1e5)],
        },
    ];
}

impl Effect {
    pub const ALL: [Effect; 6] = [
        Effect::CoulombFriction,
        Effect::InternalLeakage,
        Effect::ValveOffset,
        Effect::ValveOverlap,
        Effect::EntrainedAir,
        Effect::GravityLoad,
    ];

    /// Typical magnitudes, used by `waterjoint record` when a parameter is not given.
    pub fn typical(self) -> Vec<f64> {
        match self {
            Effect::CoulombFriction => vec![30.0, 50.0, 0.04],
            Effect::InternalLeakage => vec![2e-12],
            Effect::ValveOffset => vec![0.03],
            Effect::ValveOverlap => vec![0.05],
            Effect::EntrainedAir => vec![0.05],
            Effect::GravityLoad => vec![300.0],
        }
    }
}

impl JointEffect<Params> for Effect {
    /// Values of the effect's parameters that leave the model as it is.
    fn neutral(self, base: &Params) -> Vec<f64> {
        match self {
            Effect::CoulombFriction => vec![base.friction.b_c, base.friction.b_s, base.friction.omega_s],
            Effect::InternalLeakage => vec![0.0],
            Effect::ValveOffset => vec![base.valve.u_0],
            Effect::ValveOverlap => vec![base.valve.x_d],
            Effect::EntrainedAir => vec![base.fluid.alpha_air],
            Effect::GravityLoad => vec![0.0],
        }
    }

    /// Starting points of a fit: neutral values pushed off the boundary where
    /// the effect's gradient vanishes there.
    fn starts(self, base: &Params) -> Vec<Vec<f64>> {
        let n = self.neutral(base);
        match self {
            Effect::CoulombFriction => vec![vec![n[0].max(10.0), n[1].max(20.0), 0.05], vec![n[0].max(30.0), n[1].max(60.0), 0.03]],
            Effect::InternalLeakage => vec![vec![n[0] + base.actuator.c_l]],
            Effect::ValveOffset => vec![vec![0.0]],
            Effect::ValveOverlap => vec![vec![0.01], vec![0.05]],
            Effect::EntrainedAir => vec![vec![0.01], vec![0.05]],
            Effect::GravityLoad => vec![vec![0.0]],
        }
    }

    /// Puts the effect's parameter values into a parameter set built on `base`.
    fn apply(self, base: &Params, values: &[f64], out: &mut Params) {
        match self {
            Effect::CoulombFriction => {
                out.friction.b_c = values[0];
                out.friction.b_s = values[1];
                out.friction.omega_s = values[2];
            }
            Effect::InternalLeakage => out.actuator.c_l = base.actuator.c_l + values[0],
            Effect::ValveOffset => out.valve.u_0 = values[0],
            Effect::ValveOverlap => out.valve.x_d = values[0],
            Effect::EntrainedAir => out.fluid.alpha_air = values[0],
            Effect::GravityLoad => out.load.m_x = base.load.m_x + values[0],
        }
    }
}
