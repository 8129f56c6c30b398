//! The EHA bench's candidate effects as rows: what such a rig may do differently from its
//! documentation, each with the parameters (rows of `EhaParams`, by name) it frees, their
//! bounds, start and step; and the conditions of a recording, refitted per recording.

use crate::joints::eha::EhaParams;
use crate::physics::Parameters;

/// One fitted parameter: a row of the bench's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeParam {
    pub name: &'static str,
    pub unit: &'static str,
    pub lower: f64,
    pub upper: f64,
    /// Where a fit starts when the baseline's value is the effect's neutral one.
    pub start: f64,
    /// Scale of the parameter (its finite-difference step is a small fraction of it).
    pub scale: f64,
}

const fn free(name: &'static str, unit: &'static str, lower: f64, upper: f64, start: f64, scale: f64) -> FreeParam {
    FreeParam { name, unit, lower, upper, start, scale }
}

/// One candidate effect.
#[derive(Debug)]
pub struct EhaEffect {
    pub id: &'static str,
    pub describe: &'static str,
    pub params: &'static [FreeParam],
}

pub const EFFECTS: &[EhaEffect] = &[
    EhaEffect { id: "flow_per_rev", describe: "flow per logged revolution differs (pump displacement or speed-sensor gain)", params: &[free("pump.D", "m3/rev", 0.8e-6, 2.4e-6, 1.6e-6, 0.1e-6)] },
    EhaEffect { id: "rod_area", describe: "rod-side annulus area differs (rod diameter)", params: &[free("cylinder.A_B", "m2", 10e-4, 19e-4, 16.49e-4, 1e-4)] },
    EhaEffect { id: "friction", describe: "Coulomb and viscous friction of the seals and the loading device", params: &[free("friction.F_c", "N", 0.0, 5e3, 1000.0, 300.0), free("friction.b_v", "N.s/m", 0.0, 2e5, 1e4, 1e4)] },
    EhaEffect { id: "line_compliance", describe: "a pressure-independent compliance on the lines (hose walls, structure)", params: &[free("hose.k_wall", "1/Pa", 0.0, 1e-7, 1e-8, 3e-9)] },
    EhaEffect { id: "pump_leakage", describe: "pump leakage (lower volumetric efficiency)", params: &[free("pump.eta_v", "1", 0.0, 1.0, 0.7, 0.05)] },
    EhaEffect { id: "cross_leakage", describe: "cross-piston leakage A to B", params: &[free("cylinder.C_L", "m3/(s.Pa)", 0.0, 1e-11, 3e-13, 1e-13)] },
    EhaEffect { id: "load_engagement", describe: "the loading device takes the rod after a free travel and engages over a further travel", params: &[free("load.x_free", "m", -2e-3, 8e-3, 1.5e-3, 0.5e-3), free("load.x_engage", "m", 0.0, 1e-2, 3e-3, 0.5e-3)] },
    EhaEffect { id: "valve_delay", describe: "the directional valve switches late", params: &[free("valve.t_switch", "s", 0.0, 0.2, 0.01, 0.005)] },
    EhaEffect { id: "entrained_air", describe: "more entrained air in the oil", params: &[free("fluid.alpha_air", "1", 0.0, 0.05, 0.005, 0.002)] },
    EhaEffect { id: "precharge", describe: "accumulator precharge differs", params: &[free("accumulator.p_pre", "Pa", 0.5e5, 10e5, 3e5, 0.5e5)] },
];

/// The recording's conditions, refitted on the first move of every recording: its load level
/// and how the device lets go on retraction.
pub const CONDITIONS: &[FreeParam] = &[
    free("load.F", "N", -3e3, 2e4, 3000.0, 1000.0),
    free("load.F_ret", "N", -5e3, 5e3, 0.0, 500.0),
    free("load.tau_release", "s", 0.0, 5.0, 0.2, 0.1),
];

/// The documented model's conditions where the recording's load level is not known: its
/// load force alone (released at once).
pub const BASELINE_CONDITIONS: &[FreeParam] = &[CONDITIONS[0]];

/// The documented load force [N] of a recording named `L<level>_...`. An interpretation of the
/// README, which labels levels 1-4 as 0/4000/6000/8000 N and lists loading pressures of
/// 20/30/40/50 bar (3927/5890/7854/9817 N): the reading consistent with a level 5 is level 1
/// unloaded and levels 2-5 at 20-50 bar.
pub fn documented_load(recording: &str) -> Option<f64> {
    let level: usize = recording.strip_prefix('L')?.split('_').next()?.parse().ok()?;
    [0.0, 3927.0, 5890.0, 7854.0, 9817.0].get(level.checked_sub(1)?).copied()
}

/// The effects a calibration frees unless told otherwise: those the first move of these runs
/// identifies (docs/real-recordings.md, "Which candidates").
pub const CALIBRATED: &[&str] = &["flow_per_rev", "rod_area", "friction", "line_compliance", "pump_leakage", "load_engagement"];

pub fn effect(id: &str) -> Option<&'static EhaEffect> {
    EFFECTS.iter().find(|e| e.id == id)
}

/// Sets parameter `name` of `p`; the Coulomb friction carries its static peak (no Stribeck).
pub fn set(p: &mut EhaParams, name: &str, value: f64) -> Result<(), String> {
    p.set(name, value).map_err(|e| e.to_string())?;
    if name == "friction.F_c" {
        p.friction.f_s = p.friction.f_c;
    }
    Ok(())
}

pub fn get(p: &EhaParams, name: &str) -> f64 {
    EhaParams::rows().into_iter().find(|r| r.name == name).map(|r| r.get(p)).expect("a row of the EHA bench")
}
