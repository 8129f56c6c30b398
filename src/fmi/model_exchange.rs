//! FMI 2.0 Model Exchange and the directional derivatives of both interfaces: the
//! importer's solver integrates the running joint's continuous-time view
//! (`joints::continuous`) over the FMU's fixed state vector; events are the cavitation
//! floors (a chamber clamped onto its floor and latched) and the end stops.

use super::continuous_states::continuous_variable;
use super::instance::Instance;
use super::logging::CAT_EVENTS;
use super::state_machine::{Phase, Standard};
use super::types::*;
use crate::joints::continuous::{AsContinuous, Layout, NotEvaluable};
use crate::joints::Running;
use crate::joints::JointDescriptor;
use crate::variables::{Access, Causality, ValueType};
use serde::{Deserialize, Serialize};

/// What Model Exchange adds to an instance's saved data: the interface it was instantiated
/// for, the importer's state vector (the running joint's states in their slots, the other
/// slots as last set) and the latches of the floors.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ContinuousTime {
    pub model_exchange: bool,
    pub x: Vec<f64>,
    pub latches: u32,
}

impl ContinuousTime {
    /// A restored part is one this FMU could have produced in `phase`.
    pub fn check<M: JointDescriptor>(&self, phase: Phase, standard: Standard) -> Result<(), String> {
        let layout = <M::Running as AsContinuous>::LAYOUT;
        if !(self.x.is_empty() || self.x.len() == layout.states.len()) {
            return Err(format!("serialized state has {} continuous states; the model has {}", self.x.len(), layout.states.len()));
        }
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err("serialized state has a non-finite continuous state".into());
        }
        if self.latches >> layout.floors.len() != 0 {
            return Err(format!("serialized state latches floors {:#x}; the model has {}", self.latches, layout.floors.len()));
        }
        // FMI 3.0 Co-Simulation has an Event Mode too
        let me_phase = match standard {
            Standard::Fmi2 => matches!(phase, Phase::EventMode | Phase::ContinuousTimeMode),
            Standard::Fmi3 => phase == Phase::ContinuousTimeMode,
        };
        let cs_phase = matches!(phase, Phase::StepComplete | Phase::StepFailed);
        if (me_phase && !self.model_exchange) || (cs_phase && self.model_exchange) {
            return Err(format!("serialized state is in {phase:?}, a state of the other interface"));
        }
        Ok(())
    }
}

fn layout<M: JointDescriptor>() -> &'static Layout {
    <M::Running as AsContinuous>::LAYOUT
}

impl<M: JointDescriptor> Instance<M> {
    pub fn is_model_exchange(&self) -> bool {
        self.state.continuous.model_exchange
    }

    pub fn set_model_exchange(&mut self) {
        self.state.continuous.model_exchange = true;
    }

    /// After fmi2ExitInitializationMode built the joint: Model Exchange starts in Event Mode
    /// with the joint's states in the importer's vector.
    pub(super) fn start_model_exchange(&mut self) {
        let n = layout::<M>().states.len();
        let mut x = vec![0.0; n];
        if let Some(joint) = &self.state.joint {
            joint.continuous().get_states(&mut x);
        }
        self.state.continuous.x = x;
        self.state.continuous.latches = 0;
        self.phase = Phase::EventMode;
    }

    /// The running joint, or during initialisation (and before it) the one the model builds now.
    fn joint_now(&self) -> Result<std::borrow::Cow<'_, M::Running>, String> {
        match &self.state.joint {
            Some(joint) => Ok(std::borrow::Cow::Borrowed(joint)),
            None => self.state.model.build(self.state.tolerance, self.state.start_time).map(std::borrow::Cow::Owned).map_err(|e| e.to_string()),
        }
    }

    fn running(&mut self) -> Result<&mut M::Running, Status> {
        match self.state.joint {
            Some(ref mut joint) => Ok(joint),
            None => Err(self.fatal("internal error: no running joint after initialisation; the instance must be freed")),
        }
    }

    fn check_count(&mut self, what: &str, given: usize, expected: usize) -> Result<(), Status> {
        if given == expected {
            Ok(())
        } else {
            Err(self.fail(format!("{what} = {given}; the model has {expected}")))
        }
    }

    pub fn set_time(&mut self, t: f64) -> Status {
        if !t.is_finite() {
            return self.fail(format!("time {t} is not finite"));
        }
        match self.running() {
            Ok(joint) => joint.continuous_mut().set_time(t),
            Err(status) => return status,
        }
        Status::Ok
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        if let Err(status) = self.check_count("nx", x.len(), layout::<M>().states.len()) {
            return status;
        }
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            return self.fail(format!("state {} = {} is not finite", layout::<M>().variables[k].0, x[k]));
        }
        match self.running() {
            Ok(joint) => joint.continuous_mut().set_states(x),
            Err(status) => return status,
        }
        self.state.continuous.x.copy_from_slice(x);
        Status::Ok
    }

    /// The importer's vector with the running joint's states in their slots.
    fn states_into(&self, joint: &M::Running, out: &mut [f64]) {
        let stored = &self.state.continuous.x;
        if stored.len() == out.len() {
            out.copy_from_slice(stored);
        } else {
            out.fill(0.0);
        }
        joint.continuous().get_states(out);
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        if let Err(status) = self.check_count("nx", out.len(), layout::<M>().states.len()) {
            return status;
        }
        match self.joint_now() {
            Ok(joint) => {
                self.states_into(&joint, out);
                Status::Ok
            }
            Err(e) => self.fail(e),
        }
    }

    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        if let Err(status) = self.check_count("nx", out.len(), layout::<M>().states.len()) {
            return status;
        }
        // during initialisation (FMI 3.0 allows it), of the joint the start values build
        let result = match self.joint_now() {
            Ok(joint) => joint.continuous().derivatives(out),
            Err(e) => return self.fail(e),
        };
        match result {
            Ok(()) => Status::Ok,
            // fmi2Discard: the importer retries a shorter step
            Err(NotEvaluable(why)) => self.status_unavailable(&format!("the model cannot be evaluated here: {why}")),
        }
    }

    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        if let Err(status) = self.check_count("ni", out.len(), layout::<M>().indicators()) {
            return status;
        }
        let latches = self.state.continuous.latches;
        match self.joint_now() {
            Ok(joint) => {
                joint.continuous().event_indicators(latches, out);
                Status::Ok
            }
            Err(e) => self.fail(e),
        }
    }

    /// The nominals of the joint the parameters build now (1 where it cannot be built yet).
    pub fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        if let Err(status) = self.check_count("nx", out.len(), layout::<M>().states.len()) {
            return status;
        }
        match self.joint_now() {
            Ok(joint) => joint.continuous().nominals(out),
            Err(_) => out.fill(1.0),
        }
        Status::Ok
    }

    pub fn enter_event_mode(&mut self) -> Status {
        self.phase = Phase::EventMode;
        Status::Ok
    }

    /// The clamp of a chamber that crossed its floor, the release of one risen past the
    /// hysteresis; no time events, no iteration needed.
    pub fn new_discrete_states(&mut self, info: &mut EventInfo) -> Status {
        let mut latches = self.state.continuous.latches;
        let changed = match self.running() {
            Ok(joint) => joint.continuous_mut().update_at_event(&mut latches),
            Err(status) => return status,
        };
        if latches != self.state.continuous.latches {
            let t = self.state.time();
            self.logger.log(Status::Ok, CAT_EVENTS, &format!("event at t = {t} s: floor latches {:#x} -> {latches:#x}", self.state.continuous.latches));
        }
        self.state.continuous.latches = latches;
        let joint = self.state.joint.as_ref().expect("running");
        let mut x = std::mem::take(&mut self.state.continuous.x);
        self.states_into(joint, &mut x);
        self.state.continuous.x = x;
        *info = EventInfo {
            new_discrete_states_needed: FMI2_FALSE,
            terminate_simulation: FMI2_FALSE,
            nominals_of_continuous_states_changed: FMI2_FALSE,
            values_of_continuous_states_changed: if changed { FMI2_TRUE } else { FMI2_FALSE },
            next_event_time_defined: FMI2_FALSE,
            next_event_time: 0.0,
        };
        Status::Ok
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.phase = Phase::ContinuousTimeMode;
        Status::Ok
    }

    /// Nothing to do at an accepted step (completedIntegratorStepNotNeeded): no event is asked for.
    pub fn completed_integrator_step(&mut self, no_set_prior: bool) -> (Status, bool, bool) {
        if no_set_prior {
            self.state.no_restore_before = Some(self.state.time());
        }
        (Status::Ok, false, false)
    }

    /// d(unknowns)/d(knowns) times `dv_known`: derivatives from the joint's Jacobian (in the
    /// states and inputs), outputs by central differences of the outputs.
    pub fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], dv_known: &[f64], dv_unknown: &mut [f64]) -> Status {
        let layout = layout::<M>();
        let n = layout.states.len();
        let inputs = <M::Running as AsContinuous>::INPUTS;
        let table = M::table();
        // each known as its Jacobian column: a state, or an input by its place in the columns
        let mut columns = Vec::with_capacity(knowns.len());
        for &vr in knowns {
            let column = match continuous_variable(vr, n) {
                Some(Ok(k)) => Some(k),
                _ => table
                    .find(ValueType::Real, vr)
                    .filter(|v| v.causality == Causality::Input)
                    .and_then(|v| inputs.iter().position(|name| *name == v.name))
                    .map(|j| n + j),
            };
            match column {
                Some(c) => columns.push(c),
                None => return self.fail(format!("known value reference {vr} is neither a continuous state nor an input")),
            }
        }
        let joint = match self.joint_now() {
            Ok(joint) => joint.into_owned(),
            Err(e) => return self.fail(e),
        };
        let width = n + inputs.len();
        let mut jacobian = None;
        for (&vr, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            *out = match continuous_variable(vr, n) {
                Some(Err(row)) => {
                    let jac = match &jacobian {
                        Some(jac) => jac,
                        None => {
                            let mut jac = vec![0.0; n * width];
                            if let Err(NotEvaluable(why)) = joint.continuous().jacobian(&mut jac) {
                                return self.fail(format!("the model cannot be evaluated here: {why}"));
                            }
                            jacobian.insert(jac)
                        }
                    };
                    columns.iter().zip(dv_known).map(|(&c, dv)| jac[row * width + c] * dv).sum()
                }
                _ => match table.find(ValueType::Real, vr).map(|v| &v.access) {
                    Some(Access::Output { get }) => {
                        let get = *get;
                        let mut sum = 0.0;
                        for (&c, &dv) in columns.iter().zip(dv_known) {
                            if dv != 0.0 {
                                sum += dv * self.output_slope(&joint, get, c);
                            }
                        }
                        sum
                    }
                    _ => return self.fail(format!("unknown value reference {vr} is neither a state derivative nor an output")),
                },
            };
        }
        Status::Ok
    }

    /// d(output)/d(column c) by central differences, through the model's own setters.
    fn output_slope(&self, joint: &M::Running, get: fn(&M::Outputs) -> f64, column: usize) -> f64 {
        let layout = layout::<M>();
        let n = layout.states.len();
        let evaluate = |shift: f64| {
            let (mut model, mut joint) = (self.state.model.clone(), joint.clone());
            let mut x = vec![0.0; n];
            self.states_into(&joint, &mut x);
            if column < n {
                x[column] += shift;
                joint.continuous_mut().set_states(&x);
            } else {
                let name = <M::Running as AsContinuous>::INPUTS[column - n];
                let v = M::table().vars.iter().find(|v| v.name == name).expect("an input of the model");
                if let Access::Real { get, set } = &v.access {
                    let value = get(&model) + shift;
                    set(&mut model, value);
                }
                joint.hold(&model, false);
            }
            get(&joint.outputs())
        };
        let scale = {
            let mut x = vec![0.0; n];
            let mut nominals = vec![0.0; n];
            self.states_into(joint, &mut x);
            joint.continuous().nominals(&mut nominals);
            if column < n { x[column].abs().max(nominals[column]) } else { 1.0 }
        };
        let h = 1e-6 * scale;
        (evaluate(h) - evaluate(-h)) / (2.0 * h)
    }

    /// A state or derivative for fmi2GetReal, by its value reference; None for any other.
    pub(super) fn continuous_value(&self, vr: u32) -> Option<Result<f64, String>> {
        let n = layout::<M>().states.len();
        let which = continuous_variable(vr, n)?;
        Some(self.joint_now().and_then(|joint| {
            let mut values = vec![0.0; n];
            let k = match which {
                Ok(k) => {
                    self.states_into(&joint, &mut values);
                    k
                }
                Err(k) => {
                    joint.continuous().derivatives(&mut values).map_err(|NotEvaluable(why)| why)?;
                    k
                }
            };
            Ok(values[k])
        }))
    }
}
