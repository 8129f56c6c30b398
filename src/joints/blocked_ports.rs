//! The pressure servovalve's test bench (seed 000 Fig. 11): the valve's eight states, each
//! outlet on its port cavity plus a dead volume, blocked, vented to the return (`a_out`,
//! open ports) or joined across (`a_f`). The valve analyses (`crate::valve_study`) and the
//! blocked-port diagnosis run it; the fluid is the valve's own.

use super::Assembly;
use crate::integrator::OdeSystem;
use crate::physics::chamber::continuity;
use crate::physics::pressure_valve::{self as valve, PvConsts, PvFlows, PvInputs, PvParams, P_1, P_2, P_L, P_R};
use crate::physics::ParamError;

/// The assembly: the valve element on its bench load.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockedPorts;

impl BlockedPorts {
    pub const N: usize = valve::N;
}

pub type BenchState = valve::State;

/// The bench with its inputs held: the valve's parameters with their coefficients. It is an
/// ODE for the crate's integrators as it stands, so the analyses choose their own tolerances.
#[derive(Clone, Copy)]
pub struct HeldBench<'a> {
    params: &'a PvParams,
    consts: PvConsts,
    pub inputs: PvInputs,
}

impl<'a> HeldBench<'a> {
    pub fn new(params: &'a PvParams, inputs: PvInputs) -> Self {
        HeldBench { params, consts: PvConsts::of(params), inputs }
    }

    pub fn params(&self) -> &'a PvParams {
        self.params
    }

    /// The same bench holding other inputs.
    pub fn holding(&self, inputs: PvInputs) -> Self {
        HeldBench { inputs, ..*self }
    }
}

/// Ports plus dead volumes (eqs. 14-17 and 22-23 combined, one pressure per side).
fn rhs(b: &HeldBench, y: &BenchState) -> BenchState {
    let p = b.params;
    let (rates, q_ports, fl) = valve::valve_rhs(p, &b.consts, &b.inputs, y);
    let (fluid, volume) = (p.pilot_fluid(), p.v_port + p.v_dead);
    let dp1 = continuity(&fluid, y[P_1], volume, q_ports[0] - fl.q_f - fl.q_out[0]).rate;
    let dp2 = continuity(&fluid, y[P_2], volume, q_ports[1] + fl.q_f - fl.q_out[1]).rate;
    let [d0, d1, d2, d3, d4, d5] = rates;
    [d0, d1, d2, d3, d4, d5, dp1, dp2]
}

/// Analytic: the valve's rows from `valve_jacobian`, the outlets' through their continuity.
/// It does not depend on the held inputs (they enter additively).
pub fn jacobian(b: &HeldBench, y: &BenchState) -> [BenchState; valve::N] {
    let p = b.params;
    let vj = valve::valve_jacobian(p, &b.consts, y);
    // the inflows, for the bulk modulus's pressure dependence
    let (_, q_ports, fl) = valve::valve_rhs(p, &b.consts, &b.inputs, y);
    let mut jac = [[0.0; valve::N]; valve::N];
    jac[..6].copy_from_slice(&vj.rates);
    let (fluid, volume) = (p.pilot_fluid(), p.v_port + p.v_dead);
    // the cross-vane flow leaves outlet 1 for outlet 2; each vent drains its own outlet
    for (port, state, cross) in [(0, P_1, -1.0), (1, P_2, 1.0)] {
        let k = continuity(&fluid, y[state], volume, q_ports[port] + cross * fl.q_f - fl.q_out[port]);
        let mut d_inflow = vj.q_ports[port];
        d_inflow[P_1] += cross * vj.q_f[0];
        d_inflow[P_2] += cross * vj.q_f[1];
        d_inflow[state] -= vj.q_out[port];
        jac[state] = d_inflow.map(|d| k.d_inflow * d);
        jac[state][state] += k.d_pressure;
    }
    jac
}

impl OdeSystem<{ BlockedPorts::N }> for HeldBench<'_> {
    fn rhs(&self, y: &BenchState) -> BenchState {
        rhs(self, y)
    }
    fn jacobian(&self, y: &BenchState) -> [BenchState; BlockedPorts::N] {
        jacobian(self, y)
    }
    fn project(&self, y: &mut BenchState) {
        for i in [P_R, P_L, P_1, P_2] {
            y[i] = y[i].max(1e3);
        }
    }
}

impl Assembly<{ BlockedPorts::N }> for BlockedPorts {
    type Params = PvParams;
    type Inputs = PvInputs;
    /// The state to start from (`physics::pressure_valve::null_guess` before the pilot
    /// pressures have settled, or a steady state).
    type Initial = BenchState;
    type Outputs = PvFlows;
    const STATE_NAMES: [&'static str; BlockedPorts::N] = valve::STATE_NAMES;
    // The spool is the bench's one moving part; no master imposes its motion.
    const POSITION: usize = valve::X_S;
    const VELOCITY: usize = valve::V_S;
    const INITIAL_STEP: f64 = 1e-6;

    fn validate(params: &PvParams, inputs: &PvInputs) -> Result<(), ParamError> {
        params.validate().map_err(ParamError::Invalid)?;
        for (name, value) in [("current", inputs.current), ("f_ext", inputs.f_ext)] {
            if !value.is_finite() {
                return Err(ParamError::OutOfRange { name: name.into(), value, allowed: "finite".into() });
            }
        }
        Ok(())
    }

    fn initial_state(_: &PvParams, _: &PvInputs, init: &BenchState) -> Result<BenchState, ParamError> {
        Ok(*init)
    }

    fn scales(params: &PvParams, _: &PvInputs) -> BenchState {
        valve::state_scales(params)
    }

    type Prepared<'a> = HeldBench<'a>;
    fn prepare<'a>(params: &'a PvParams, inputs: &PvInputs) -> HeldBench<'a> {
        HeldBench::new(params, *inputs)
    }

    fn rhs_prepared(b: &HeldBench, y: &BenchState) -> BenchState {
        rhs(b, y)
    }

    fn rhs_and_jacobian_prepared(b: &HeldBench, y: &BenchState) -> (BenchState, [BenchState; BlockedPorts::N]) {
        (rhs(b, y), jacobian(b, y))
    }

    fn project(params: &PvParams, y: &mut BenchState) {
        HeldBench::new(params, PvInputs::default()).project(y)
    }

    fn outputs(params: &PvParams, _: &PvInputs, y: &BenchState) -> PvFlows {
        valve::flows(params, y)
    }
}
