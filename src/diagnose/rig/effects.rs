//! The rotary rig's library of candidate physics: each a parametrised extension of the
//! baseline model, off by default, fitted on top of the nuisance parameters. One row per
//! effect; each parameter says where it acts in the joint's parameters (`apply`).

use crate::diagnose::pipeline::EffectParam;
use crate::joints::flow_rotary::FlowJointParams as Params;

crate::candidate_effects! {
    /// A candidate effect of the rotary joint on its rig.
    pub enum RotaryEffect on Params {
        CoulombFriction = "coulomb_friction", "Coulomb and Stribeck friction in the vane seals (torque against motion, peaking at low speed)": [
            EffectParam { name: "b_c", unit: "N.m", step: 0.5, lower: 0.0, upper: 1e4, neutral: |b| b.friction.b_c, starts: &[|n, _| n.max(10.0), |n, _| n.max(30.0)], typical: |_| 30.0, apply: |_, v, out| out.friction.b_c = v },
            EffectParam { name: "b_s", unit: "N.m", step: 0.5, lower: 0.0, upper: 1e4, neutral: |b| b.friction.b_s, starts: &[|n, _| n.max(20.0), |n, _| n.max(60.0)], typical: |_| 50.0, apply: |_, v, out| out.friction.b_s = v },
            EffectParam { name: "omega_s", unit: "rad/s", step: 1e-3, lower: 1e-3, upper: 2.0, neutral: |b| b.friction.omega_s, starts: &[|_, _| 0.05, |_, _| 0.03], typical: |_| 0.04, apply: |_, v, out| out.friction.omega_s = v },
        ];
        InternalLeakage = "internal_leakage", "extra laminar leakage across the vane from the high- to the low-pressure chamber (C_L adds to actuator.C_L)": [
            EffectParam { name: "C_L", unit: "m3/(s.Pa)", step: 2e-14, lower: -1e-9, upper: 1e-9, neutral: |_| 0.0, starts: &[|n, b| n + b.actuator.c_l], typical: |_| 2e-12, apply: |b, v, out| out.actuator.c_l = b.actuator.c_l + v },
        ];
        ValveOffset = "valve_offset", "a null bias of the servovalve: flow at zero command": [
            EffectParam { name: "u0", unit: "1", step: 1e-4, lower: -0.5, upper: 0.5, neutral: |b| b.valve.u_0, starts: &[|_, _| 0.0], typical: |_| 0.03, apply: |_, v, out| out.valve.u_0 = v },
        ];
        ValveOverlap = "valve_overlap", "spool overlap: a dead band around null where the valve passes no metered flow": [
            EffectParam { name: "x_d", unit: "1", step: 1e-4, lower: 0.0, upper: 0.5, neutral: |b| b.valve.x_d, starts: &[|_, _| 0.01, |_, _| 0.05], typical: |_| 0.05, apply: |_, v, out| out.valve.x_d = v },
        ];
        EntrainedAir = "entrained_air", "entrained air: an effective bulk modulus that falls at low pressure": [
            EffectParam { name: "alpha", unit: "1", step: 1e-4, lower: 0.0, upper: 1.0, neutral: |b| b.fluid.alpha_air, starts: &[|_, _| 0.01, |_, _| 0.05], typical: |_| 0.05, apply: |_, v, out| out.fluid.alpha_air = v },
        ];
        GravityLoad = "gravity_load", "an unmodelled payload: extra gravity torque dM_x*sin(theta) on top of load.M_x": [
            EffectParam { name: "dM_x", unit: "N.m", step: 0.5, lower: -1e5, upper: 1e5, neutral: |_| 0.0, starts: &[|_, _| 0.0], typical: |_| 300.0, apply: |b, v, out| out.load.m_x = b.load.m_x + v },
        ];
    }
}
