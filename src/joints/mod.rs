//! Joints: assemblies of elements over one state vector, and [`Joint`], the one type of
//! a joint being simulated (parameters, held inputs, integrator state), whatever its
//! assembly. The FMI layer, the CLI and the diagnosis drive joints through this type.

pub mod blocked_ports;
pub mod continuous;
pub mod descriptor;
pub mod eha;
pub mod eha_documentation;
pub mod eha_model;
pub mod flow_rotary;
pub mod linear;
mod linear_documentation;
pub mod linear_model;
pub mod model;
pub mod pressure_rotary;
pub mod registry;
pub mod rotary;
mod rotary_documentation;
pub mod rotary_model;

use crate::integrator::{self, IntegrationError, IntegratorState, Method, OdeSystem, Stats, Tolerances};
use crate::physics::ParamError;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::fmt::Debug;

pub use flow_rotary::{FlowJoint, FlowRotary};
pub use linear::{LinearAssembly, LinearJoint};
pub use descriptor::JointDescriptor;
pub use model::JointModel;
pub use pressure_rotary::{PressureJoint, PressureRotary};

pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// An assembly: how a joint's elements make one ODE over `N` states. Pure functions of
/// parameters, held inputs and state; the assembly holds no data of its own.
pub trait Assembly<const N: usize>: 'static {
    type Params: Clone + PartialEq + Debug + Serialize + DeserializeOwned;
    type Inputs: Copy + PartialEq + Debug + Serialize + DeserializeOwned;
    type Initial;
    type Outputs;
    const STATE_NAMES: [&'static str; N];
    /// The position and velocity states, which motion coupling imposes.
    const POSITION: usize;
    const VELOCITY: usize;
    /// First step tried from a fresh start.
    const INITIAL_STEP: f64;
    /// Leading states driven by no later one (`OdeSystem::DECOUPLED_LEAD`); 0: dense.
    const DECOUPLED_LEAD: usize = 0;

    /// Consistency of the parameters as a whole and with the inputs (ranges are the rows').
    fn validate(params: &Self::Params, inputs: &Self::Inputs) -> Result<(), ParamError>;
    fn initial_state(params: &Self::Params, inputs: &Self::Inputs, init: &Self::Initial) -> Result<[f64; N], ParamError>;
    /// Typical magnitudes of the states: absolute tolerance = rtol * scale.
    fn scales(params: &Self::Params, inputs: &Self::Inputs) -> [f64; N];
    /// What the evaluations need of the parameters and the held inputs, derived once per
    /// interval rather than at every evaluation.
    type Prepared<'a>;
    fn prepare<'a>(params: &'a Self::Params, inputs: &Self::Inputs) -> Self::Prepared<'a>;
    fn rhs_prepared(prepared: &Self::Prepared<'_>, y: &[f64; N]) -> [f64; N];
    fn rhs_and_jacobian_prepared(prepared: &Self::Prepared<'_>, y: &[f64; N]) -> ([f64; N], [[f64; N]; N]);
    fn rhs(params: &Self::Params, inputs: &Self::Inputs, y: &[f64; N]) -> [f64; N] {
        Self::rhs_prepared(&Self::prepare(params, inputs), y)
    }
    fn rhs_and_jacobian(params: &Self::Params, inputs: &Self::Inputs, y: &[f64; N]) -> ([f64; N], [[f64; N]; N]) {
        Self::rhs_and_jacobian_prepared(&Self::prepare(params, inputs), y)
    }
    /// Maps an accepted state back onto the admissible set (cavitation floors).
    fn project(params: &Self::Params, y: &mut [f64; N]);
    fn outputs(params: &Self::Params, inputs: &Self::Inputs, y: &[f64; N]) -> Self::Outputs;
    /// At least the outputs that are states, any other one may be NaN (not evaluated):
    /// what a master that reads only those needs, without evaluating the valve and the
    /// load. By default all of them.
    fn state_outputs(params: &Self::Params, inputs: &Self::Inputs, y: &[f64; N]) -> Self::Outputs {
        Self::outputs(params, inputs, y)
    }
}

/// What the FMU and the CLI need of a running joint of model `M` with outputs `O`,
/// whatever its assembly.
pub trait Running<M, O> {
    fn time(&self) -> f64;
    fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError>;
    fn outputs(&self) -> O;
    /// [`Assembly::state_outputs`]: at least the outputs that are states, others may be NaN.
    fn state_outputs(&self) -> O;
    /// Holds the inputs and imposed motion of `model`, and its (tunable) parameters
    /// when `parameters` says they changed.
    fn hold(&mut self, model: &M, parameters: bool);
    /// The integrator's time, step and states: a rollback point, without allocation.
    fn checkpoint(&self) -> Checkpoint;
    fn rollback(&mut self, point: &Checkpoint);
    fn stats(&self) -> Stats;
    /// A restored joint is one the model could have built: valid, finite, and (`physical`)
    /// its states inside their ranges.
    fn check(&self, model: &M, physical: bool) -> Result<(), String>;
    fn state_names(&self) -> &'static [&'static str];
}

/// (t, h, y) of the integrator, for up to [`Checkpoint::CAPACITY`] states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checkpoint {
    pub t: f64,
    pub h: f64,
    pub y: [f64; Checkpoint::CAPACITY],
    pub n: usize,
}

impl Checkpoint {
    pub const CAPACITY: usize = 10;

    pub fn states(&self) -> &[f64] {
        &self.y[..self.n]
    }
}

impl<A: Assembly<N>, const N: usize> Joint<A, N> {
    /// The integrator's (t, h, y) as a checkpoint.
    pub fn checkpoint(&self) -> Checkpoint {
        let mut y = [0.0; Checkpoint::CAPACITY];
        y[..N].copy_from_slice(&self.state.y);
        Checkpoint { t: self.state.t, h: self.state.h, y, n: N }
    }

    pub fn rollback(&mut self, point: &Checkpoint) {
        let y = point.y[..N].try_into().expect("a checkpoint of this joint");
        self.state = IntegratorState { t: point.t, y, h: point.h };
    }

    /// Time, step and states valid and finite (part of a restored state's check).
    pub fn check_integrator_state(&self) -> Result<(), String> {
        let s = &self.state;
        if !(s.h > 0.0 && s.t.is_finite() && s.h.is_finite()) {
            return Err(format!("integrator time {} or step {} is not valid", s.t, s.h));
        }
        for (name, value) in A::STATE_NAMES.iter().zip(s.y) {
            if !value.is_finite() {
                return Err(format!("state {name} = {value} is not finite"));
            }
        }
        Ok(())
    }
}

/// Motion coupling: the position and speed imposed from outside (an arm model integrates
/// the mechanics); over a step the speed is held and the position advances with it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    pub position: f64,
    pub velocity: f64,
}

/// The assembly with its inputs held: what the integrator sees over one interval.
struct Held<'a, A: Assembly<N>, const N: usize> {
    prepared: A::Prepared<'a>,
    params: &'a A::Params,
    /// Motion coupling: the held speed; the mechanics are not integrated.
    imposed_velocity: Option<f64>,
}

impl<A: Assembly<N>, const N: usize> Held<'_, A, N> {
    fn impose(&self, f: &mut [f64; N]) {
        if let Some(v) = self.imposed_velocity {
            f[A::POSITION] = v;
            f[A::VELOCITY] = 0.0;
        }
    }
}

impl<A: Assembly<N>, const N: usize> OdeSystem<N> for Held<'_, A, N> {
    // Imposed motion zeroes whole rows: the blocks stay.
    const DECOUPLED_LEAD: usize = A::DECOUPLED_LEAD;
    fn rhs(&self, y: &[f64; N]) -> [f64; N] {
        let mut f = A::rhs_prepared(&self.prepared, y);
        self.impose(&mut f);
        f
    }
    fn jacobian(&self, y: &[f64; N]) -> [[f64; N]; N] {
        self.rhs_and_jacobian(y).1
    }
    fn rhs_and_jacobian(&self, y: &[f64; N]) -> ([f64; N], [[f64; N]; N]) {
        // Changed in place: unpacking and repacking the pair copies the matrix.
        let mut out = A::rhs_and_jacobian_prepared(&self.prepared, y);
        if self.imposed_velocity.is_some() {
            self.impose(&mut out.0);
            out.1[A::POSITION] = [0.0; N];
            out.1[A::VELOCITY] = [0.0; N];
        }
        out
    }
    fn project(&self, y: &mut [f64; N]) {
        A::project(self.params, y)
    }
}

/// A joint being simulated: its assembly's parameters, the inputs held now, and the
/// integrator's state (all a restart needs: bit-identical continuation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Joint<A: Assembly<N>, const N: usize> {
    pub params: A::Params,
    pub inputs: A::Inputs,
    pub state: IntegratorState<N>,
    pub rtol: f64,
    pub stats: Stats,
    /// `Some` in motion coupling: the position and speed the next step starts from.
    pub motion: Option<Motion>,
}

pub fn check_tolerance(rtol: f64) -> Result<(), ParamError> {
    if rtol.is_finite() && rtol > 0.0 && rtol < 1.0 {
        Ok(())
    } else {
        Err(ParamError::OutOfRange { name: "tolerance".into(), value: rtol, allowed: "in (0, 1)".into() })
    }
}

impl<A: Assembly<N>, const N: usize> Joint<A, N> {
    /// A joint in its initial state at time `t0`, holding `inputs`. Validates everything.
    pub fn new(params: A::Params, inputs: A::Inputs, init: &A::Initial, rtol: f64, t0: f64) -> Result<Self, ParamError> {
        A::validate(&params, &inputs)?;
        check_tolerance(rtol)?;
        let y = A::initial_state(&params, &inputs, init)?;
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(ParamError::OutOfRange { name: format!("initial {}", A::STATE_NAMES[i]), value: y[i], allowed: "finite".into() });
        }
        Ok(Joint { params, inputs, state: IntegratorState { t: t0, y, h: A::INITIAL_STEP }, rtol, stats: Stats::default(), motion: None })
    }

    pub fn time(&self) -> f64 {
        self.state.t
    }

    /// Integrates with the current inputs held, to exactly `t_end`, by the method that
    /// suits the tolerance.
    // #[inline] (both): compiled in its caller's codegen unit, the running joint's. Where it
    // falls otherwise depends on how rustc splits the crate, and with the joints' common
    // model code in its own module it pulled the integrator into itself: 15-20 % slower steps.
    #[inline]
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        self.advance_with(Method::for_tolerance(self.rtol), t_end)
    }

    /// [`Joint::advance_to`] by a given method.
    #[inline]
    pub fn advance_with(&mut self, method: Method, t_end: f64) -> Result<(), IntegrationError> {
        if let Some(m) = self.motion {
            self.state.y[A::POSITION] = m.position;
            self.state.y[A::VELOCITY] = m.velocity;
        }
        let held = Held::<A, N> {
            prepared: A::prepare(&self.params, &self.inputs),
            params: &self.params,
            imposed_velocity: self.motion.map(|m| m.velocity),
        };
        let tol = Tolerances { rtol: self.rtol, atol: A::scales(&self.params, &self.inputs).map(|s| s * self.rtol) };
        integrator::integrate_with(method, &held, &mut self.state, t_end, &tol, &mut self.stats)
    }

    pub fn outputs(&self) -> A::Outputs {
        A::outputs(&self.params, &self.inputs, &self.state.y)
    }
}
