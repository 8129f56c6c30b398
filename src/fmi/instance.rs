//! One FMU instance: the calls' semantics on the model's variables and its running
//! joint. Safe Rust; the C entry points in `exports.rs` check pointers and the state
//! machine, then call these.

use super::logging::{Logger, CAT_ALL, CAT_EVENTS};
use super::model::FmuModel;
use super::saved_state::{ModelData, Snapshot};
use super::state_machine::{Call, Phase};
use super::types::*;
use super::variables::{find, unknown_vr};
use crate::joints::{Running, DEFAULT_TOLERANCE};
use crate::variables::{Access, Causality, Kind, Variability, Variable};
use std::any::Any;

/// An instance of model `M`. repr(C): the magic (the model's) is the first 8 bytes, all
/// that the entry points read of a pointer before they trust it.
#[repr(C)]
pub struct Instance<M: FmuModel> {
    magic: u64,
    pub logger: Logger,
    pub phase: Phase,
    pub model: ModelData<M>,
}

fn start_values<M: FmuModel>() -> ModelData<M> {
    ModelData {
        model: M::default(),
        tolerance: DEFAULT_TOLERANCE,
        start_time: 0.0,
        joint: None,
        last_successful_time: 0.0,
        no_restore_before: None,
        continuous: Default::default(),
    }
}

impl<M: FmuModel> Instance<M> {
    pub fn new(name: String, logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment, logging_on: bool) -> Self {
        Instance { magic: M::INSTANCE_MAGIC, logger: Logger::new(name, logger, environment, logging_on), phase: Phase::Instantiated, model: start_values() }
    }

    pub fn is_valid(&self) -> bool {
        self.magic == M::INSTANCE_MAGIC
    }

    /// Makes the instance unrecognisable to the entry points (before it is freed).
    pub(crate) fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// Logs an error and moves the instance to the error state, as FMI 2.0 prescribes.
    pub fn fail(&mut self, call: Call, message: impl AsRef<str>) -> Status {
        self.logger.log_status(Status::Error, &format!("{}: {}", call.name(), message.as_ref()));
        if self.phase != Phase::Fatal {
            self.phase = Phase::Error;
        }
        Status::Error
    }

    pub fn fatal(&mut self, call: Call, message: impl AsRef<str>) -> Status {
        self.logger.log_status(Status::Fatal, &format!("{}: {}", call.name(), message.as_ref()));
        self.phase = Phase::Fatal;
        Status::Fatal
    }

    /// Checks the call against its allowed-state mask. An illegal call returns
    /// fmi2Error and moves the instance to Error; in Fatal it returns fmi2Fatal
    /// (the instance stays Fatal: only fmi2FreeInstance is left).
    pub fn allowed(&mut self, call: Call) -> Result<(), Status> {
        if self.logger.enabled(CAT_ALL) {
            self.logger.log(Status::Ok, CAT_ALL, &format!("{} in state {:?}", call.name(), self.phase));
        }
        if call.allowed_in(self.phase) {
            Ok(())
        } else if self.phase == Phase::Fatal {
            Err(self.fatal(call, "illegal call sequence: not allowed in state Fatal; the instance must be freed"))
        } else {
            Err(self.fail(call, format!("illegal call sequence: not allowed in state {:?}", self.phase)))
        }
    }

    /// A status inquiry the FMU cannot answer: fmi2Discard, as FMI 2.0 prescribes for
    /// fmi2GetXXXStatus; the instance's state does not change.
    pub fn status_unavailable(&self, call: Call, message: &str) -> Status {
        self.logger.log_status(Status::Discard, &format!("{}: {message}", call.name()));
        Status::Discard
    }

    pub fn unsupported(&mut self, call: Call, why: &str) -> Status {
        self.fail(call, format!("not supported: {why}"))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        match self.logger.set_categories(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(Call::SetDebugLogging, e),
        }
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status {
        const CALL: Call = Call::SetupExperiment;
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                return self.fail(CALL, format!("tolerance {tol} must be in (0, 1)"));
            }
        }
        if !start_time.is_finite() {
            return self.fail(CALL, format!("startTime {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.fail(CALL, format!("stopTime {stop} must be finite and >= startTime {start_time}"));
            }
        }
        if let Some(tol) = tolerance {
            self.model.tolerance = tol;
        }
        self.model.start_time = start_time;
        self.model.last_successful_time = start_time;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.phase = Phase::InitializationMode;
        self.logger.log(Status::Ok, CAT_EVENTS, "entered initialization mode");
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        const CALL: Call = Call::ExitInitializationMode;
        let m = &self.model;
        match m.model.build(m.tolerance, m.start_time) {
            Ok(joint) => {
                if !M::outputs_finite(&joint) {
                    return self.fail(CALL, format!("the start values and parameters give a non-finite output at t = {} s", m.start_time));
                }
                self.model.joint = Some(joint);
                self.model.last_successful_time = self.model.start_time;
                self.phase = Phase::StepComplete;
                if self.is_model_exchange() {
                    self.start_model_exchange();
                }
                let message = format!("initialised at t = {} s, tolerance {}", self.model.start_time, self.model.tolerance);
                self.logger.log(Status::Ok, CAT_EVENTS, &message);
                Status::Ok
            }
            Err(e) => self.fail(CALL, e.to_string()),
        }
    }

    pub fn terminate(&mut self) -> Status {
        self.phase = Phase::Terminated;
        // The work counters, for benches/fmu_step_bench.c (a master sees no other way to them).
        if let Some(joint) = &self.model.joint {
            let s = joint.stats();
            let message = format!(
                "integrator statistics: accepted={} rejected={} rhs={} jacobians={} factorizations={} solves={}",
                s.accepted, s.rejected, s.rhs_evals, s.jac_evals, s.factorizations, s.solves
            );
            self.logger.log(Status::Ok, CAT_EVENTS, &message);
        }
        self.logger.log(Status::Ok, CAT_EVENTS, "terminated");
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        let model_exchange = self.is_model_exchange();
        self.model = start_values();
        self.model.continuous.model_exchange = model_exchange;
        self.phase = Phase::Instantiated;
        self.logger.log(Status::Ok, CAT_EVENTS, "reset to start values");
        Status::Ok
    }

    /// Outputs now: of the running joint, or, during initialisation, of the initial state.
    /// They may be non-finite (absurd but finite start values or parameters):
    /// `output_beyond_states` refuses such a value, naming it, rather than hand it over.
    fn outputs(&self) -> Result<M::Outputs, String> {
        match &self.model.joint {
            Some(joint) => Ok(joint.outputs()),
            None => self.model.model.build(self.model.tolerance, self.model.start_time).map(|joint| joint.outputs()).map_err(|e| e.to_string()),
        }
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        // The outputs that are states first; all of them only if a variable asked for is
        // not among those (NaN there): a master that reads the states each step does not
        // pay for the valve's and the load's evaluation.
        let of_states = self.model.joint.as_ref().map(|joint| joint.state_outputs());
        let mut all = None;
        let table = M::table();
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            let Some(v) = table.find(Kind::Real, vr) else {
                match self.continuous_value(vr) {
                    Some(Ok(value)) => {
                        *out = value;
                        continue;
                    }
                    Some(Err(e)) => return self.fail(Call::GetReal, format!("value reference {vr}: {e}")),
                    None => return self.fail(Call::GetReal, unknown_vr::<M>("Real", vr)),
                }
            };
            *out = match &v.access {
                Access::Real { get, .. } => get(&self.model.model),
                Access::Output { get } => match of_states.as_ref().map_or(f64::NAN, get) {
                    value if value.is_finite() => value,
                    value => match self.output_beyond_states(&mut all, v, *get, value) {
                        Ok(value) => value,
                        Err(status) => return status,
                    },
                },
                Access::Integer { .. } | Access::Boolean { .. } => unreachable!("found as Real"),
            };
        }
        Status::Ok
    }

    /// An output that `state_outputs` left NaN, from all the outputs (evaluated once per
    /// call, in `all`), or the error for a non-finite value: the values returned are
    /// checked, not every output.
    #[cold]
    fn output_beyond_states(&mut self, all: &mut Option<M::Outputs>, v: &Variable<M, M::Outputs>, get: fn(&M::Outputs) -> f64, of_states: f64) -> Result<f64, Status> {
        const CALL: Call = Call::GetReal;
        let mut value = of_states;
        if value.is_nan() {
            let computed = match all {
                Some(o) => o,
                None => match self.outputs() {
                    Ok(o) => all.insert(o),
                    Err(e) => return Err(self.fail(CALL, format!("{}: cannot evaluate the outputs: {e}", v.name))),
                },
            };
            value = get(computed);
        }
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.fail(CALL, format!("{}: cannot evaluate the outputs: output {} = {value} is not finite", v.name, v.name)))
        }
    }

    /// Checks that `v` may be set now to `value`: a fixed parameter only before
    /// initialisation; a value that takes effect at once (input, tunable parameter) only
    /// inside its declared range. Ranges of the others are checked at initialisation.
    fn settable(&self, v: &Variable<M, M::Outputs>, value: f64) -> Result<(), String> {
        if v.causality == Causality::Output {
            return Err(format!("{} is an output and cannot be set", v.name));
        }
        let running = matches!(self.phase, Phase::StepComplete | Phase::EventMode | Phase::ContinuousTimeMode);
        if running && v.causality == Causality::Parameter && v.variability == Variability::Fixed {
            return Err(format!("{} is a fixed parameter and cannot be set after initialisation", v.name));
        }
        if self.phase == Phase::ContinuousTimeMode && v.causality == Causality::Parameter {
            return Err(format!("{} is a parameter: in Continuous-Time Mode only inputs can be set", v.name));
        }
        if !value.is_finite() {
            return Err(format!("{} = {value} is not finite", v.name));
        }
        if (v.causality == Causality::Input || running) && !v.admits(value) {
            return Err(v.out_of_range(value).to_string());
        }
        Ok(())
    }

    /// Sets all values or none: every value is checked before any is written.
    fn set_values(&mut self, call: Call, kind: Kind, type_name: &str, vrs: &[u32], values: &[f64]) -> Status {
        let table = M::table();
        for (&vr, &value) in vrs.iter().zip(values) {
            let Some(v) = table.find(kind, vr) else {
                return self.fail(call, unknown_vr::<M>(type_name, vr));
            };
            if let Err(e) = self.settable(v, value) {
                return self.fail(call, e);
            }
            if kind == Kind::Integer && !v.admits(value) {
                return self.fail(call, v.out_of_range(value).to_string());
            }
        }
        let mut parameters = false;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = table.find(kind, vr).expect("checked above");
            parameters |= v.causality == Causality::Parameter;
            match &v.access {
                Access::Real { set, .. } => set(&mut self.model.model, value),
                Access::Integer { set, .. } => set(&mut self.model.model, value as i32),
                Access::Boolean { set, .. } => set(&mut self.model.model, value != 0.0),
                Access::Output { .. } => unreachable!("refused by settable"),
            }
        }
        if let Some(joint) = &mut self.model.joint {
            joint.hold(&self.model.model, parameters);
        }
        Status::Ok
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_values(Call::SetReal, Kind::Real, "Real", vrs, values)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[Fmi2Integer]) -> Status {
        let values: Vec<f64> = values.iter().map(|&v| v as f64).collect();
        self.set_values(Call::SetInteger, Kind::Integer, "Integer", vrs, &values)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[Fmi2Boolean]) -> Status {
        let values: Vec<f64> = values.iter().map(|&v| if v != FMI2_FALSE { 1.0 } else { 0.0 }).collect();
        self.set_values(Call::SetBoolean, Kind::Boolean, "Boolean", vrs, &values)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [Fmi2Integer]) -> Status {
        for (k, &vr) in vrs.iter().enumerate() {
            match find::<M>(Kind::Integer, vr).map(|v| &v.access) {
                Some(Access::Integer { get, .. }) => values[k] = get(&self.model.model),
                _ => return self.fail(Call::GetInteger, unknown_vr::<M>("Integer", vr)),
            }
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [Fmi2Boolean]) -> Status {
        for (k, &vr) in vrs.iter().enumerate() {
            match find::<M>(Kind::Boolean, vr).map(|v| &v.access) {
                Some(Access::Boolean { get, .. }) => values[k] = if get(&self.model.model) { FMI2_TRUE } else { FMI2_FALSE },
                _ => return self.fail(Call::GetBoolean, unknown_vr::<M>("Boolean", vr)),
            }
        }
        Status::Ok
    }

    /// The model has no String variables: every reference is unknown.
    pub fn no_such_variables(&mut self, call: Call, vrs: &[u32]) -> Status {
        match vrs.first() {
            Some(&vr) => self.fail(call, format!("{} (the model has no String variables)", unknown_vr::<M>("String", vr))),
            None => Status::Ok,
        }
    }

    pub fn do_step(&mut self, current: f64, h: f64, no_set_prior: bool) -> Status {
        const CALL: Call = Call::DoStep;
        let time = self.model.time();
        if !(h.is_finite() && h > 0.0) {
            return self.fail(CALL, format!("communicationStepSize {h} must be finite and > 0"));
        }
        if !current.is_finite() || (current - time).abs() > 1e-9 * time.abs().max(1.0) {
            return self.fail(CALL, format!("currentCommunicationPoint {current} differs from the FMU's time {time}"));
        }
        if let Err(e) = self.model.model.check_step(h) {
            return self.fail(CALL, e.to_string());
        }
        if no_set_prior {
            self.model.no_restore_before = Some(current);
        }
        let ModelData { model, joint, .. } = &mut self.model;
        let Some(joint) = joint.as_mut() else {
            return self.fatal(CALL, "internal error: no integrator state in StepComplete; the instance must be freed");
        };
        let before = joint.checkpoint();
        let failure = match joint.advance_to(current + h) {
            Ok(()) if joint.checkpoint().states().iter().all(|v| v.is_finite()) => None,
            Ok(()) => Some("the state became non-finite".to_string()),
            Err(e) => Some(e.to_string()),
        };
        let Some(why) = failure else {
            self.model.last_successful_time = joint.time();
            return Status::Ok;
        };
        let context = model.explain_failure(joint);
        if !joint.checkpoint().states().iter().all(|v| v.is_finite()) || !M::outputs_finite(joint) {
            // Never leave a non-finite state behind: go back to the start of this step.
            joint.rollback(&before);
        }
        let reached = joint.time();
        self.model.last_successful_time = reached;
        self.phase = Phase::StepFailed;
        let message = format!(
            "{}: cannot reach t = {} s: {why}; the state is kept at the last good point t = {reached} s (fmi2LastSuccessfulTime)\n{context}",
            CALL.name(),
            current + h
        );
        self.logger.log_status(Status::Discard, &message);
        Status::Discard
    }

    pub fn last_successful_time(&self) -> f64 {
        self.model.last_successful_time
    }

    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot { phase: self.phase, model: self.model.clone() }
    }

    pub fn restore(&mut self, snapshot: &Snapshot<M>) -> Status {
        if snapshot.model.continuous.model_exchange != self.is_model_exchange() {
            return self.fail(Call::SetFmuState, "the state is one of this FMU's other interface (Co-Simulation or Model Exchange)");
        }
        let mut status = Status::Ok;
        if let Some(limit) = self.model.no_restore_before {
            if snapshot.model.time() < limit {
                status = Status::Warning;
                self.logger.log_status(status, &format!(
                    "fmi2SetFMUstate: restoring t = {} s although doStep was told noSetFMUStatePriorToCurrentPoint at t = {limit} s",
                    snapshot.model.time()
                ));
            }
        }
        let model_exchange = self.is_model_exchange();
        self.model = snapshot.model.clone();
        self.model.continuous.model_exchange = model_exchange;
        self.phase = snapshot.phase;
        self.logger.log(Status::Ok, CAT_EVENTS, &format!("FMU state restored at t = {} s", self.model.time()));
        status
    }
}

/// An instance of any model, as the C entry points see it (`model::resolve`). Saved states
/// travel as `dyn Any`: a state of another model is refused, never misread.
pub trait FmuInstance {
    fn phase(&self) -> Phase;
    /// Marks the instance Fatal without logging (when reporting itself failed).
    fn force_fatal(&mut self);
    fn is_valid(&self) -> bool;
    fn invalidate(&mut self);
    fn fail_with(&mut self, call: Call, message: &str) -> Status;
    fn fatal_with(&mut self, call: Call, message: &str) -> Status;
    fn allowed(&mut self, call: Call) -> Result<(), Status>;
    fn status_unavailable(&self, call: Call, message: &str) -> Status;
    fn unsupported(&mut self, call: Call, why: &str) -> Status;
    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status;
    fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status;
    fn enter_initialization_mode(&mut self) -> Status;
    fn exit_initialization_mode(&mut self) -> Status;
    fn terminate(&mut self) -> Status;
    fn reset(&mut self) -> Status;
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status;
    fn get_integer(&mut self, vrs: &[u32], values: &mut [Fmi2Integer]) -> Status;
    fn set_integer(&mut self, vrs: &[u32], values: &[Fmi2Integer]) -> Status;
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [Fmi2Boolean]) -> Status;
    fn set_boolean(&mut self, vrs: &[u32], values: &[Fmi2Boolean]) -> Status;
    fn no_such_variables(&mut self, call: Call, vrs: &[u32]) -> Status;
    fn do_step(&mut self, current: f64, h: f64, no_set_prior: bool) -> Status;
    fn last_successful_time(&self) -> f64;
    fn snapshot(&self) -> Box<dyn Any>;
    /// None: `snapshot` is a state of another model.
    fn restore(&mut self, snapshot: &dyn Any) -> Option<Status>;
    /// None: `snapshot` is a state of another model.
    fn state_bytes(&self, snapshot: &dyn Any) -> Option<Vec<u8>>;
    fn state_from_bytes(&self, bytes: &[u8]) -> Result<Box<dyn Any>, String>;
    fn set_model_exchange(&mut self);
    fn set_time(&mut self, t: f64) -> Status;
    fn set_continuous_states(&mut self, x: &[f64]) -> Status;
    fn get_continuous_states(&mut self, out: &mut [f64]) -> Status;
    fn get_derivatives(&mut self, out: &mut [f64]) -> Status;
    fn get_event_indicators(&mut self, out: &mut [f64]) -> Status;
    fn get_nominals(&mut self, out: &mut [f64]) -> Status;
    fn enter_event_mode(&mut self) -> Status;
    fn new_discrete_states(&mut self, info: &mut EventInfo) -> Status;
    fn enter_continuous_time_mode(&mut self) -> Status;
    fn completed_integrator_step(&mut self, no_set_prior: bool) -> (Status, bool, bool);
    fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], dv_known: &[f64], dv_unknown: &mut [f64]) -> Status;
}

impl dyn FmuInstance + '_ {
    pub fn fail(&mut self, call: Call, message: impl AsRef<str>) -> Status {
        self.fail_with(call, message.as_ref())
    }

    pub fn fatal(&mut self, call: Call, message: impl AsRef<str>) -> Status {
        self.fatal_with(call, message.as_ref())
    }
}

impl<M: FmuModel> FmuInstance for Instance<M> {
    fn phase(&self) -> Phase {
        self.phase
    }
    fn force_fatal(&mut self) {
        self.phase = Phase::Fatal;
    }
    fn is_valid(&self) -> bool {
        Instance::is_valid(self)
    }
    fn invalidate(&mut self) {
        Instance::invalidate(self)
    }
    fn fail_with(&mut self, call: Call, message: &str) -> Status {
        self.fail(call, message)
    }
    fn fatal_with(&mut self, call: Call, message: &str) -> Status {
        self.fatal(call, message)
    }
    fn allowed(&mut self, call: Call) -> Result<(), Status> {
        Instance::allowed(self, call)
    }
    fn status_unavailable(&self, call: Call, message: &str) -> Status {
        Instance::status_unavailable(self, call, message)
    }
    fn unsupported(&mut self, call: Call, why: &str) -> Status {
        Instance::unsupported(self, call, why)
    }
    fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        Instance::set_debug_logging(self, on, categories)
    }
    fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status {
        Instance::setup_experiment(self, tolerance, start_time, stop_time)
    }
    fn enter_initialization_mode(&mut self) -> Status {
        Instance::enter_initialization_mode(self)
    }
    fn exit_initialization_mode(&mut self) -> Status {
        Instance::exit_initialization_mode(self)
    }
    fn terminate(&mut self) -> Status {
        Instance::terminate(self)
    }
    fn reset(&mut self) -> Status {
        Instance::reset(self)
    }
    fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        Instance::get_real(self, vrs, values)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        Instance::set_real(self, vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32], values: &mut [Fmi2Integer]) -> Status {
        Instance::get_integer(self, vrs, values)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[Fmi2Integer]) -> Status {
        Instance::set_integer(self, vrs, values)
    }
    fn get_boolean(&mut self, vrs: &[u32], values: &mut [Fmi2Boolean]) -> Status {
        Instance::get_boolean(self, vrs, values)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[Fmi2Boolean]) -> Status {
        Instance::set_boolean(self, vrs, values)
    }
    fn no_such_variables(&mut self, call: Call, vrs: &[u32]) -> Status {
        Instance::no_such_variables(self, call, vrs)
    }
    fn do_step(&mut self, current: f64, h: f64, no_set_prior: bool) -> Status {
        Instance::do_step(self, current, h, no_set_prior)
    }
    fn last_successful_time(&self) -> f64 {
        Instance::last_successful_time(self)
    }
    fn snapshot(&self) -> Box<dyn Any> {
        Box::new(Instance::snapshot(self))
    }
    fn restore(&mut self, snapshot: &dyn Any) -> Option<Status> {
        snapshot.downcast_ref::<Snapshot<M>>().map(|s| Instance::restore(self, s))
    }
    fn state_bytes(&self, snapshot: &dyn Any) -> Option<Vec<u8>> {
        snapshot.downcast_ref::<Snapshot<M>>().map(Snapshot::to_bytes)
    }
    fn state_from_bytes(&self, bytes: &[u8]) -> Result<Box<dyn Any>, String> {
        Snapshot::<M>::from_bytes(bytes).map(|s| Box::new(s) as Box<dyn Any>)
    }
    fn set_model_exchange(&mut self) {
        Instance::set_model_exchange(self)
    }
    fn set_time(&mut self, t: f64) -> Status {
        Instance::set_time(self, t)
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        Instance::set_continuous_states(self, x)
    }
    fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        Instance::get_continuous_states(self, out)
    }
    fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        Instance::get_derivatives(self, out)
    }
    fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        Instance::get_event_indicators(self, out)
    }
    fn get_nominals(&mut self, out: &mut [f64]) -> Status {
        Instance::get_nominals(self, out)
    }
    fn enter_event_mode(&mut self) -> Status {
        Instance::enter_event_mode(self)
    }
    fn new_discrete_states(&mut self, info: &mut EventInfo) -> Status {
        Instance::new_discrete_states(self, info)
    }
    fn enter_continuous_time_mode(&mut self) -> Status {
        Instance::enter_continuous_time_mode(self)
    }
    fn completed_integrator_step(&mut self, no_set_prior: bool) -> (Status, bool, bool) {
        Instance::completed_integrator_step(self, no_set_prior)
    }
    fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], dv_known: &[f64], dv_unknown: &mut [f64]) -> Status {
        Instance::directional_derivative(self, unknowns, knowns, dv_known, dv_unknown)
    }
}
