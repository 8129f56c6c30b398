//! The linear joint's candidate physics: the rotary rig's ids where the physics is the same
//! (dry friction, valve null bias and overlap, leakage across the piston, entrained air, an
//! unmodelled payload), and Table 4's other two terms, viscous friction and a constant force.
//! Typical sizes: the passive jack's friction (seed 000 Table 4), the two tests' offsets
//! apart, a valve offset as large as Fig. 20's asymmetry suggests.

use crate::diagnose::pipeline::EffectParam;
use crate::joints::linear::LinearParams as Params;

crate::candidate_effects! {
    /// A candidate effect of the linear joint on its rig.
    pub enum LinearEffect on Params {
        CoulombFriction = "coulomb_friction", "dry (Coulomb) friction of the moving section other than the model's: friction.F_c (the Stribeck peak F_s moves with it)": [
            EffectParam { name: "F_c", unit: "N", step: 5.0, lower: 0.0, upper: 1e5, neutral: |b| b.friction.f_c, starts: &[|n, _| n], typical: |b| b.friction.f_c + 524.0, apply: |b, v, out| {
                out.friction.f_s = v + (b.friction.f_s - b.friction.f_c);
                out.friction.f_c = v;
            } },
        ];
        ViscousFriction = "viscous_friction", "viscous friction of the moving section other than the model's: friction.b_v": [
            EffectParam { name: "b_v", unit: "N.s/m", step: 50.0, lower: 0.0, upper: 1e6, neutral: |b| b.friction.b_v, starts: &[|n, _| n], typical: |b| b.friction.b_v + 4000.0, apply: |_, v, out| out.friction.b_v = v },
        ];
        ForceOffset = "force_offset", "a constant force resisting extension (Table 4's offset), added to load.F_offset": [
            EffectParam { name: "dF", unit: "N", step: 5.0, lower: -1e5, upper: 1e5, neutral: |_| 0.0, starts: &[|n, _| n], typical: |_| 683.0, apply: |b, v, out| out.load.f_offset = b.load.f_offset + v },
        ];
        InternalLeakage = "internal_leakage", "extra laminar leakage across the piston from the high- to the low-pressure chamber (C_L adds to cylinder.C_L)": [
            EffectParam { name: "C_L", unit: "m3/(s.Pa)", step: 1e-14, lower: -1e-9, upper: 1e-9, neutral: |_| 0.0, starts: &[|n, b| n + b.cylinder.c_l], typical: |_| 2e-12, apply: |b, v, out| out.cylinder.c_l = b.cylinder.c_l + v },
        ];
        ValveOffset = "valve_offset", "a null bias of the servovalve: flow at zero command": [
            EffectParam { name: "u0", unit: "1", step: 1e-4, lower: -0.5, upper: 0.5, neutral: |b| b.valve.u_0, starts: &[|n, _| n], typical: |_| 0.02, apply: |_, v, out| out.valve.u_0 = v },
        ];
        ValveOverlap = "valve_overlap", "spool overlap: a dead band around null where the valve passes no metered flow": [
            EffectParam { name: "x_d", unit: "1", step: 1e-4, lower: 0.0, upper: 0.5, neutral: |b| b.valve.x_d, starts: &[|n, _| n.max(0.01), |n, _| n.max(0.05)], typical: |_| 0.03, apply: |_, v, out| out.valve.x_d = v },
        ];
        EntrainedAir = "entrained_air", "entrained air: an effective bulk modulus that falls at low pressure": [
            EffectParam { name: "alpha", unit: "1", step: 1e-4, lower: 0.0, upper: 0.5, neutral: |b| b.fluid.alpha_air, starts: &[|n, _| n.max(0.01), |n, _| n.max(0.05)], typical: |_| 0.03, apply: |_, v, out| out.fluid.alpha_air = v },
        ];
        // The moving mass stays positive: the presets' 50 kg less 45.
        GravityLoad = "gravity_load", "an unmodelled payload: extra moving mass dm, its weight along the axis at load.incline": [
            EffectParam { name: "dm", unit: "kg", step: 0.5, lower: -45.0, upper: 1e4, neutral: |_| 0.0, starts: &[|n, _| n], typical: |_| 30.0, apply: |b, v, out| out.load.m = b.load.m + v },
        ];
    }
}
