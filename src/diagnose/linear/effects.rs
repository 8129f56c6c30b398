//! The linear joint's candidate physics: the rotary rig's ids where the physics is the same
//! (dry friction, valve null bias and overlap, leakage across the piston, entrained air, an
//! unmodelled payload), and Table 4's other two terms, viscous friction and a constant force.

use crate::diagnose::pipeline::{self, EffectRow};
use crate::diagnose::rig::JointEffect;
use crate::joints::linear::LinearParams as Params;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum LinearEffect {
    CoulombFriction,
    ViscousFriction,
    ForceOffset,
    InternalLeakage,
    ValveOffset,
    ValveOverlap,
    EntrainedAir,
    GravityLoad,
}

use pipeline::EffectParam as P;

impl pipeline::Effect for LinearEffect {
    const TABLE: &'static [EffectRow<LinearEffect>] = &[
        EffectRow {
            effect: LinearEffect::CoulombFriction,
            id: "coulomb_friction",
            describe: "dry (Coulomb) friction of the moving section other than the model's: friction.F_c (the Stribeck peak F_s moves with it)",
            params: &[P::new("F_c", "N", 5.0, 0.0, 1e5)],
        },
        EffectRow {
            effect: LinearEffect::ViscousFriction,
            id: "viscous_friction",
            describe: "viscous friction of the moving section other than the model's: friction.b_v",
            params: &[P::new("b_v", "N.s/m", 50.0, 0.0, 1e6)],
        },
        EffectRow {
            effect: LinearEffect::ForceOffset,
            id: "force_offset",
            describe: "a constant force resisting extension (Table 4's offset), added to load.F_offset",
            params: &[P::new("dF", "N", 5.0, -1e5, 1e5)],
        },
        EffectRow {
            effect: LinearEffect::InternalLeakage,
            id: "internal_leakage",
            describe: "extra laminar leakage across the piston from the high- to the low-pressure chamber (C_L adds to cylinder.C_L)",
            params: &[P::new("C_L", "m3/(s.Pa)", 1e-14, -1e-9, 1e-9)],
        },
        EffectRow {
            effect: LinearEffect::ValveOffset,
            id: "valve_offset",
            describe: "a null bias of the servovalve: flow at zero command",
            params: &[P::new("u0", "1", 1e-4, -0.5, 0.5)],
        },
        EffectRow {
            effect: LinearEffect::ValveOverlap,
            id: "valve_overlap",
            describe: "spool overlap: a dead band around null where the valve passes no metered flow",
            params: &[P::new("x_d", "1", 1e-4, 0.0, 0.5)],
        },
        EffectRow {
            effect: LinearEffect::EntrainedAir,
            id: "entrained_air",
            describe: "entrained air: an effective bulk modulus that falls at low pressure",
            params: &[P::new("alpha", "1", 1e-4, 0.0, 0.5)],
        },
        EffectRow {
            effect: LinearEffect::GravityLoad,
            id: "gravity_load",
            describe: "an unmodelled payload: extra moving mass dm, its weight along the axis at load.incline",
            // the moving mass stays positive: the presets' 50 kg less 45
            params: &[P::new("dm", "kg", 0.5, -45.0, 1e4)],
        },
    ];
}

impl LinearEffect {
    pub const ALL: [LinearEffect; 8] = [
        LinearEffect::CoulombFriction,
        LinearEffect::ViscousFriction,
        LinearEffect::ForceOffset,
        LinearEffect::InternalLeakage,
        LinearEffect::ValveOffset,
        LinearEffect::ValveOverlap,
        LinearEffect::EntrainedAir,
        LinearEffect::GravityLoad,
    ];

    /// Typical magnitudes on `base`, used by `waterjoint record` when a parameter is not
    /// given: the passive jack's friction (seed 000 Table 4), the two tests' offsets apart, a
    /// valve offset as large as Fig. 20's asymmetry suggests.
    pub fn typical(self, base: &Params) -> Vec<f64> {
        match self {
            LinearEffect::CoulombFriction => vec![base.friction.f_c + 524.0],
            LinearEffect::ViscousFriction => vec![base.friction.b_v + 4000.0],
            LinearEffect::ForceOffset => vec![683.0],
            LinearEffect::InternalLeakage => vec![2e-12],
            LinearEffect::ValveOffset => vec![0.02],
            LinearEffect::ValveOverlap => vec![0.03],
            LinearEffect::EntrainedAir => vec![0.03],
            LinearEffect::GravityLoad => vec![30.0],
        }
    }
}

impl JointEffect<Params> for LinearEffect {
    /// Values of the effect's parameters that leave the model as it is.
    fn neutral(self, base: &Params) -> Vec<f64> {
        match self {
            LinearEffect::CoulombFriction => vec![base.friction.f_c],
            LinearEffect::ViscousFriction => vec![base.friction.b_v],
            LinearEffect::ForceOffset | LinearEffect::InternalLeakage | LinearEffect::GravityLoad => vec![0.0],
            LinearEffect::ValveOffset => vec![base.valve.u_0],
            LinearEffect::ValveOverlap => vec![base.valve.x_d],
            LinearEffect::EntrainedAir => vec![base.fluid.alpha_air],
        }
    }

    /// Starting points of a fit: the neutral values, pushed off a boundary where the
    /// effect's gradient vanishes there.
    fn starts(self, base: &Params) -> Vec<Vec<f64>> {
        let n = self.neutral(base);
        match self {
            LinearEffect::InternalLeakage => vec![vec![n[0] + base.cylinder.c_l]],
            LinearEffect::ValveOverlap => vec![vec![n[0].max(0.01)], vec![n[0].max(0.05)]],
            LinearEffect::EntrainedAir => vec![vec![n[0].max(0.01)], vec![n[0].max(0.05)]],
            _ => vec![n],
        }
    }

    /// Puts the effect's parameter values into a parameter set built on `base`.
    fn apply(self, base: &Params, values: &[f64], out: &mut Params) {
        let v = values[0];
        match self {
            LinearEffect::CoulombFriction => {
                out.friction.f_s = v + (base.friction.f_s - base.friction.f_c);
                out.friction.f_c = v;
            }
            LinearEffect::ViscousFriction => out.friction.b_v = v,
            LinearEffect::ForceOffset => out.load.f_offset = base.load.f_offset + v,
            LinearEffect::InternalLeakage => out.cylinder.c_l = base.cylinder.c_l + v,
            LinearEffect::ValveOffset => out.valve.u_0 = v,
            LinearEffect::ValveOverlap => out.valve.x_d = v,
            LinearEffect::EntrainedAir => out.fluid.alpha_air = v,
            LinearEffect::GravityLoad => out.load.m = base.load.m + v,
        }
    }
}
