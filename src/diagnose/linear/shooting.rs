//! Multiple shooting of the linear joint: its physics for the rig benches' windowed model
//! (`rig::shooting`). Each window is simulated from its own fitted initial state (x, v, p_A,
//! p_B; the supply node after the passive jack starts at the recorded supply, its transient
//! some milliseconds), the recorded command held between samples, the spool from the
//! once-simulated trajectory.

use super::effects::LinearEffect;
use super::LinearRig;
use crate::diagnose::recording_reader::Linear;
use crate::diagnose::rig::{Nuisance, RigJoint, WindowSimulation, Stopped};
use crate::joints::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint, LinearParams as Params};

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
                let failed = joint.advance_to(rec.time[k]).is_err();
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
