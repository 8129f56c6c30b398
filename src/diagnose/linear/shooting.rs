//! Multiple shooting of the linear joint: its physics for the rig benches' windowed model
//! (`rig::shooting`). Each window is simulated from its own fitted initial state (x, v, p_A,
//! p_B; the supply node after the passive jack starts at the recorded supply, its transient
//! some milliseconds), the recorded command held between samples, the spool from the
//! once-simulated trajectory.

use super::effects::LinearEffect;
use super::LinearRig;
use crate::diagnose::pipeline::Fitted;
use crate::diagnose::recording_reader::Linear;
use crate::diagnose::rig::closure::Closure;
use crate::diagnose::rig::equations::EquationResiduals;
use crate::diagnose::rig::setup::{Wiring, BETTER_BY, FITS, FITS_BETTER_BY};
use crate::diagnose::rig::{baseline_fit, Nuisance, RigJoint, WindowSimulation, Stopped};
use crate::joints::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint, LinearParams as Params};
use crate::joints::rotary::Supply;
use crate::joints::Assembly;
use crate::physics::chamber;

/// A span within this of a head [m] is "near a head" (the end stop and the dead volumes).
const NEAR_HEAD: f64 = 0.05;
/// Mean spool opening above which a span draws on the supply node (its line drop matters).
const WIDE_OPEN: f64 = 0.5;
/// Zero errors of the position sensor the set-up check tries [m], and how many times better
/// the continuities must fit with one: a zero error changes only the chamber volumes (0.1 m
/// is a tenth to a half of chamber A's), so its copy fits 1.5 times better where the other
/// copies of a sound recording fit 1.1 times worse or more (generated recordings).
const ZERO_ERRORS: [f64; 6] = [-0.2, -0.1, -0.05, 0.05, 0.1, 0.2];
const ZERO_BETTER_BY: f64 = 1.3;

impl RigJoint for Linear {
    type Params = Params;
    type Effect = LinearEffect;
    type Model = Params;
    type Closure = ();
    /// The bulk modulus beta (within 15 %, as the rotary rig's). The moving mass is not a
    /// nuisance: a linear rig's moving parts are weighed, and load.m sets the inertia and the
    /// weight together, so a mass recalibration would be the very candidate `gravity_load` (an
    /// unmodelled payload) and leave it no interval of its own.
    const NUISANCE: &'static [Nuisance] = &[Nuisance { name: "beta", unit: "Pa", band: 0.15, scale: 1e6 }];

    fn nuisance(p: &Params) -> Vec<f64> {
        vec![p.fluid.beta]
    }

    fn set_nuisance(p: &mut Params, values: &[f64]) {
        p.fluid.beta = values[0];
    }

    fn spool_dynamics(p: &Params) -> [f64; 3] {
        [p.valve.f_n, p.valve.zeta, p.valve.u_0]
    }

    fn state_index(signal: &str) -> usize {
        match signal {
            "x" => LinearAssembly::X,
            "v" => LinearAssembly::V,
            "p_A" => LinearAssembly::P_A,
            "p_B" => LinearAssembly::P_B,
            other => unreachable!("no state for signal {other}"),
        }
    }

    fn closure_steps(_: &()) -> Vec<f64> {
        vec![]
    }

    fn model(params: Params, _: &(), _: &[f64]) -> Params {
        params
    }

    fn params(model: &Params) -> &Params {
        model
    }

    fn closure_name(_: &()) -> Option<String> {
        None
    }

    const MECHANICS: &'static str = "force balance";
    const MOTION: [&'static str; 3] = ["extending", "retracting", "at rest"];
    const POSITION_SENSOR: [&'static str; 2] = ["position sensor", "the potentiometer's wiring"];

    fn rates(p: &Params, supply: Supply, u: f64, f_ext: f64, spool: [f64; 2], [x, v, p_a, p_b]: [f64; 4]) -> [f64; 3] {
        // The supply node after the passive jack is not measured: at the recorded supply.
        let inputs = LinearInputs { u, f_ext, p_s: supply.p_s, p_t: supply.p_t };
        let f = LinearAssembly::rhs(p, &inputs, &[spool[0], spool[1], p_a, p_b, supply.p_s, x, v]);
        [f[LinearAssembly::V], f[LinearAssembly::P_A], f[LinearAssembly::P_B]]
    }

    fn inertia(p: &Params) -> f64 {
        p.load.m
    }

    fn vapour_pressure(p: &Params) -> f64 {
        p.fluid.p_vap
    }

    fn continuity_residuals(p: &Params, x: f64, pressures: [f64; 2], measured_rates: [f64; 2], model_rates: [f64; 2]) -> [f64; 2] {
        let (v_a, v_b) = p.cylinder.volumes(x);
        [
            chamber::flow_residual(&p.fluid, pressures[0], v_a, measured_rates[0], model_rates[0]),
            chamber::flow_residual(&p.fluid, pressures[1], v_b, measured_rates[1], model_rates[1]),
        ]
    }

    fn regime_words(p: &Params, eq: &EquationResiduals, span: std::ops::Range<usize>) -> Vec<&'static str> {
        let mut words = vec![];
        let stroke = p.cylinder.stroke;
        if eq.position[span.clone()].iter().any(|&x| x < NEAR_HEAD || x > stroke - NEAR_HEAD) {
            words.push("near a head");
        }
        let opening = eq.x[span.clone()].iter().map(|x| x.abs()).sum::<f64>() / span.len().max(1) as f64;
        if opening > WIDE_OPEN {
            words.push("valve wide open (supply node)");
        }
        words
    }

    fn position_wirings(p: &Params) -> Vec<Wiring<Linear>> {
        let stroke = p.cylinder.stroke;
        let mut out = vec![Wiring {
            what: "the position sensor counts from the other head (x reversed)".into(),
            check: "the potentiometer's wiring and the sign of x (and v) in the logger",
            apply: Box::new(move |r| {
                r.position.iter_mut().for_each(|x| *x = stroke - *x);
                if let Some(v) = &mut r.velocity {
                    v.iter_mut().for_each(|v| *v = -*v);
                }
            }),
            continuity_only: false,
            better_by: BETTER_BY,
            confirmed_by_fit: false,
        }];
        out.extend(ZERO_ERRORS.iter().map(|&dx| Wiring {
            what: format!("the position sensor's zero is off: x reads {:.2} m {} than the section's position", dx.abs(), if dx > 0.0 { "less" } else { "more" }),
            check: "the potentiometer's zero (x = 0 at full retraction) in the logger",
            apply: Box::new(move |r: &mut crate::diagnose::recording_reader::JointRecording<Linear>| r.position.iter_mut().for_each(|x| *x += dx)),
            continuity_only: true,
            better_by: ZERO_BETTER_BY,
            confirmed_by_fit: true,
        }));
        out
    }

    /// The rig with the passive jack recorded against the preset without it (or the other way
    /// round) fits the library's friction and offset as effects: the other preset's baseline
    /// fitting the recording far better, and about to the noise, names it first.
    fn preset_warnings(rig: &LinearRig<'_>) -> Vec<String> {
        let with = rig.base.passive.a_s > 0.0;
        let [own, other] = if with { ["cea_linear_with_passive", "cea_linear_without_passive"] } else { ["cea_linear_without_passive", "cea_linear_with_passive"] };
        let Some((other_params, _)) = LinearAssembly::preset(other) else { return vec![] };
        let fit = |base: &Params| baseline_fit(rig.rec, base, rig.supply, &rig.settings);
        // The own preset's fit only where the other's fits at all: most recordings need one fit.
        let other_fit = fit(&other_params);
        if other_fit >= FITS {
            return vec![];
        }
        let own_fit = fit(&rig.base);
        if other_fit * FITS_BETTER_BY < own_fit {
            vec![format!(
                "set-up: the recording fits the {other} rig's model {:.0}x better than this preset's (baseline chi2 per value {other_fit:.2} against {own_fit:.2}): was it recorded {} the passive jack? check the preset named (here {own}'s parameters)",
                own_fit / other_fit,
                if with { "without" } else { "with" }
            )]
        } else {
            vec![]
        }
    }

    /// No closure term for the linear joint yet.
    fn close(_: &LinearRig<'_>, _: &Fitted<LinearEffect>) -> Option<Closure> {
        None
    }

    fn hint(_: &EquationResiduals, _: &[f64; 3], _: &Params) -> Option<String> {
        None
    }

    fn simulate(
        rig: &LinearRig<'_>,
        params: &Params,
        spool: &[[f64; 2]],
        (a, b): (usize, usize),
        local: &[f64],
        budget: u64,
        visit: &mut dyn FnMut(usize, &dyn Fn(usize) -> f64),
    ) -> WindowSimulation {
        let rec = rig.rec;
        let supply = rig.supply;
        let init = LinearInitial { x_v: spool[a][0], p_a: Some(local[2]), p_b: Some(local[3]), p_sv: Some(supply.p_s), x: local[0], v: local[1] };
        let inputs = LinearInputs { u: 0.0, f_ext: 0.0, p_s: supply.p_s, p_t: supply.p_t };
        let Ok(mut joint) = LinearJoint::new(params.clone(), inputs, &init, rig.settings.rtol, rec.time[a]) else {
            return WindowSimulation { steps: 0, stopped: Some(Stopped::Failed) };
        };
        joint.state.y[LinearAssembly::V_V] = spool[a][1];
        let steps = |joint: &LinearJoint| joint.stats.accepted + joint.stats.rejected;
        for k in a..b {
            if k > a {
                let failed = match rig.settings.hold.pieces(&rec.time, &rec.u, k - 1) {
                    None => joint.advance_to(rec.time[k]).is_err(),
                    Some(pieces) => pieces.into_iter().any(|(end, u)| {
                        joint.inputs.u = u;
                        joint.advance_to(end).is_err()
                    }),
                };
                let over = steps(&joint) > budget;
                if failed || over {
                    return WindowSimulation { steps: steps(&joint), stopped: Some(if failed { Stopped::Failed } else { Stopped::OverBudget }) };
                }
            }
            visit(k, &|index| joint.state.y[index]);
            joint.inputs.u = rec.u[k];
            joint.inputs.f_ext = rec.load.as_ref().map_or(0.0, |f| f[k]);
        }
        WindowSimulation { steps: steps(&joint), stopped: None }
    }
}
