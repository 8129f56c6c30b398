//! A joint being simulated: physics, held inputs and the integrator's state.

use crate::integrator::{self, IntegrationError, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::physics::{self, InitialState, Inputs, Outputs, ParamError, Params, StateVec, Supply, N_STATES, OMEGA, THETA};
use serde::{Deserialize, Serialize};

pub const DEFAULT_TOLERANCE: f64 = 1e-6;
/// First step tried from a fresh start.
const INITIAL_STEP: f64 = 1e-5;

/// The model with its inputs frozen: what the integrator sees over one interval.
struct HeldInputs<'a> {
    params: &'a Params,
    inputs: Inputs,
}

impl OdeSystem<N_STATES> for HeldInputs<'_> {
    fn rhs(&self, y: &StateVec) -> StateVec {
        physics::rhs(self.params, &self.inputs, y)
    }
    fn jacobian(&self, y: &StateVec) -> physics::Jacobian {
        physics::jacobian(self.params, &self.inputs, y)
    }
    fn rhs_and_jacobian(&self, y: &StateVec) -> (StateVec, physics::Jacobian) {
        physics::rhs_and_jacobian(self.params, &self.inputs, y)
    }
    fn project(&self, y: &mut StateVec) {
        physics::project(self.params, y)
    }
}

/// Motion coupling: the vane angle and speed are imposed from outside (an arm
/// model integrates the mechanics); over a step the speed is held and the angle
/// advances with it, while the chambers and the valve evolve as usual.
struct ImposedMotion<'a> {
    held: HeldInputs<'a>,
    omega: f64,
}

impl OdeSystem<N_STATES> for ImposedMotion<'_> {
    fn rhs(&self, y: &StateVec) -> StateVec {
        let mut f = self.held.rhs(y);
        f[THETA] = self.omega;
        f[OMEGA] = 0.0;
        f
    }
    fn jacobian(&self, y: &StateVec) -> physics::Jacobian {
        self.rhs_and_jacobian(y).1
    }
    fn rhs_and_jacobian(&self, y: &StateVec) -> (StateVec, physics::Jacobian) {
        let (mut f, mut jac) = self.held.rhs_and_jacobian(y);
        f[THETA] = self.omega;
        f[OMEGA] = 0.0;
        jac[THETA] = [0.0; N_STATES];
        jac[OMEGA] = [0.0; N_STATES];
        (f, jac)
    }
    fn project(&self, y: &mut StateVec) {
        self.held.project(y)
    }
}

/// The imposed angle and speed of motion coupling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    pub theta: f64,
    pub omega: f64,
}

/// Absolute tolerances: rtol times a nominal magnitude per state.
fn tolerances(params: &Params, rtol: f64) -> Tolerances<N_STATES> {
    let wn = 2.0 * std::f64::consts::PI * params.f_n;
    Tolerances { rtol, atol: [rtol, rtol * wn, rtol * 1e5, rtol * 1e5, rtol, rtol] }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    pub params: Params,
    pub inputs: Inputs,
    pub state: IntegratorState<N_STATES>,
    pub rtol: f64,
    pub stats: Stats,
    /// `Some` in motion coupling: the angle and speed the next step starts from.
    pub motion: Option<Motion>,
}

impl Joint {
    /// A joint at rest in its initial state, at time `t0`. Validates everything.
    pub fn new(
        params: Params,
        supply: Supply,
        init: &InitialState,
        rtol: f64,
        t0: f64,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        supply.validate(params.p_vap)?;
        if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
            return Err(ParamError::OutOfRange { name: "tolerance".into(), value: rtol, allowed: "in (0, 1)".into() });
        }
        let y = init.state(supply);
        for (name, value) in physics::STATE_NAMES.iter().zip(y) {
            if !value.is_finite() {
                return Err(ParamError::OutOfRange { name: format!("{name}_0"), value, allowed: "finite".into() });
            }
        }
        Ok(Joint {
            params,
            inputs: Inputs::new(0.0, 0.0, supply),
            state: IntegratorState { t: t0, y, h: INITIAL_STEP },
            rtol,
            stats: Stats::default(),
            motion: None,
        })
    }

    pub fn time(&self) -> f64 {
        self.state.t
    }

    /// Integrates with the current inputs held, to exactly `t_end`.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        let held = HeldInputs { params: &self.params, inputs: self.inputs };
        let tol = tolerances(&self.params, self.rtol);
        match self.motion {
            None => integrator::integrate_to(&held, &mut self.state, t_end, &tol, &mut self.stats),
            Some(motion) => {
                self.state.y[THETA] = motion.theta;
                self.state.y[OMEGA] = motion.omega;
                let system = ImposedMotion { held, omega: motion.omega };
                integrator::integrate_to(&system, &mut self.state, t_end, &tol, &mut self.stats)
            }
        }
    }

    pub fn outputs(&self) -> Outputs {
        physics::outputs(&self.params, &self.inputs, &self.state.y)
    }
}
