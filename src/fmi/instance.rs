//! One FMU instance: the calls' semantics on the model's variables and its running
//! joint. Safe Rust; the C entry points in `exports.rs` check pointers and the state
//! machine, then call these.

use super::logging::{Callback, Logger, CAT_ALL, CAT_EVENTS};
use super::saved_state::{InstanceState, Snapshot};
use super::state_machine::{FmiCall, Phase, Standard};
use super::types::*;
use super::variables::{find, unknown_vr};
use crate::joints::{JointDescriptor, Running, DEFAULT_TOLERANCE};
use crate::variables::{Access, Causality, ValueType, Variability, Variable};
use std::any::Any;

/// An instance of joint `M`. repr(C): the magic (the joint's) is the first 8 bytes, all
/// that the entry points read of a pointer before they trust it.
#[repr(C)]
pub struct Instance<M: JointDescriptor> {
    magic: u64,
    /// The name of the call being served: set by the entry point's dispatch once the call
    /// is allowed, so that its body's messages name it without naming it again.
    call: &'static str,
    /// The standard it was instantiated through; calls of the other are refused.
    pub standard: Standard,
    pub logger: Logger,
    pub phase: Phase,
    pub state: InstanceState<M>,
    /// The values the instance starts from and fmi2Reset returns to: the model's defaults,
    /// or a calibrated FMU's (resources/calibration.ssv).
    start: M,
    /// What fmi3InstantiateCoSimulation asked for (not part of an FMU state).
    pub co_simulation: CoSimulationOptions,
}

/// FMI 3.0 Co-Simulation's options: Event Mode and early return at an event.
#[derive(Debug, Clone, Copy, Default)]
pub struct CoSimulationOptions {
    pub event_mode_used: bool,
    pub early_return_allowed: bool,
}

fn start_values<M: JointDescriptor>(start: &M) -> InstanceState<M> {
    InstanceState {
        model: start.clone(),
        tolerance: DEFAULT_TOLERANCE,
        start_time: 0.0,
        joint: None,
        last_successful_time: 0.0,
        no_restore_before: None,
        continuous: Default::default(),
    }
}

impl<M: JointDescriptor> Instance<M> {
    pub fn new(name: String, logger: Callback, environment: Fmi2ComponentEnvironment, logging_on: bool, start: M) -> Self {
        let standard = match logger {
            Callback::Fmi2(_) => Standard::Fmi2,
            Callback::Fmi3(_) => Standard::Fmi3,
        };
        Instance {
            magic: M::INSTANCE_MAGIC,
            call: "instantiate",
            standard,
            logger: Logger::new(name, logger, environment, logging_on),
            phase: Phase::Instantiated,
            state: start_values(&start),
            start,
            co_simulation: CoSimulationOptions::default(),
        }
    }

    /// The name of the call being served, for messages.
    pub fn call_name(&self) -> &'static str {
        self.call
    }

    pub fn is_valid(&self) -> bool {
        self.magic == M::INSTANCE_MAGIC
    }

    /// Makes the instance unrecognisable to the entry points (before it is freed).
    pub(crate) fn invalidate(&mut self) {
        self.magic = 0;
    }

    /// Marks the instance Fatal without logging (when reporting itself failed).
    pub fn force_fatal(&mut self) {
        self.phase = Phase::Fatal;
    }

    /// Logs an error of the call being served and moves the instance to the error state, as
    /// FMI 2.0 prescribes.
    pub fn fail(&mut self, message: impl AsRef<str>) -> Status {
        self.logger.log_status(Status::Error, &format!("{}: {}", self.call, message.as_ref()));
        if self.phase != Phase::Fatal {
            self.phase = Phase::Error;
        }
        Status::Error
    }

    pub fn fatal(&mut self, message: impl AsRef<str>) -> Status {
        self.logger.log_status(Status::Fatal, &format!("{}: {}", self.call, message.as_ref()));
        self.phase = Phase::Fatal;
        Status::Fatal
    }

    /// Takes `call` as the call being served and checks it against its allowed-state mask.
    /// An illegal call returns fmi2Error and moves the instance to Error; in Fatal it
    /// returns fmi2Fatal (the instance stays Fatal: only fmi2FreeInstance is left).
    pub fn allowed<C: FmiCall>(&mut self, call: C) -> Result<(), Status> {
        self.call = call.name();
        if self.logger.enabled(CAT_ALL) {
            self.logger.log(Status::Ok, CAT_ALL, &format!("{} in state {:?}", call.name(), self.phase));
        }
        if C::STANDARD != self.standard {
            let message = format!("an instance of {} takes no {} calls", self.standard.name(), C::STANDARD.name());
            return Err(if self.phase == Phase::Fatal { self.fatal(message) } else { self.fail(message) });
        }
        if call.allowed(self.phase, self.is_model_exchange()) {
            Ok(())
        } else if self.phase == Phase::Fatal {
            Err(self.fatal("illegal call sequence: not allowed in state Fatal; the instance must be freed"))
        } else {
            Err(self.fail(format!("illegal call sequence: not allowed in state {:?}", self.phase)))
        }
    }

    /// A status inquiry the FMU cannot answer: fmi2Discard, as FMI 2.0 prescribes for
    /// fmi2GetXXXStatus; the instance's state does not change.
    pub fn status_unavailable(&self, message: &str) -> Status {
        self.logger.log_status(Status::Discard, &format!("{}: {message}", self.call));
        Status::Discard
    }

    pub fn unsupported(&mut self, why: &str) -> Status {
        self.fail(format!("not supported: {why}"))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        match self.logger.set_categories(on, categories) {
            Ok(()) => Status::Ok,
            Err(e) => self.fail(e),
        }
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status {
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0 && tol < 1.0) {
                return self.fail(format!("tolerance {tol} must be in (0, 1)"));
            }
        }
        if !start_time.is_finite() {
            return self.fail(format!("startTime {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return self.fail(format!("stopTime {stop} must be finite and >= startTime {start_time}"));
            }
        }
        if let Some(tol) = tolerance {
            self.state.tolerance = tol;
        }
        self.state.start_time = start_time;
        self.state.last_successful_time = start_time;
        Status::Ok
    }

    pub fn enter_initialization_mode(&mut self) -> Status {
        self.phase = Phase::InitializationMode;
        self.logger.log(Status::Ok, CAT_EVENTS, "entered initialization mode");
        Status::Ok
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        let m = &self.state;
        match m.model.build(m.tolerance, m.start_time) {
            Ok(joint) => {
                if !M::outputs_finite(&joint) {
                    return self.fail(format!("the start values and parameters give a non-finite output at t = {} s", m.start_time));
                }
                self.state.joint = Some(joint);
                self.state.last_successful_time = self.state.start_time;
                self.phase = Phase::StepComplete;
                if self.is_model_exchange() {
                    self.start_model_exchange();
                }
                let message = format!("initialised at t = {} s, tolerance {}", self.state.start_time, self.state.tolerance);
                self.logger.log(Status::Ok, CAT_EVENTS, &message);
                Status::Ok
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    pub fn terminate(&mut self) -> Status {
        self.phase = Phase::Terminated;
        // The work counters, for benches/fmu_step_bench.c (a master sees no other way to them).
        if let Some(joint) = &self.state.joint {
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
        self.state = start_values(&self.start);
        self.state.continuous.model_exchange = model_exchange;
        self.phase = Phase::Instantiated;
        self.logger.log(Status::Ok, CAT_EVENTS, "reset to start values");
        Status::Ok
    }

    /// Outputs now: of the running joint, or, during initialisation, of the initial state.
    /// They may be non-finite (absurd but finite start values or parameters):
    /// `output_beyond_states` refuses such a value, naming it, rather than hand it over.
    fn outputs(&self) -> Result<M::Outputs, String> {
        match &self.state.joint {
            Some(joint) => Ok(joint.outputs()),
            None => self.state.model.build(self.state.tolerance, self.state.start_time).map(|joint| joint.outputs()).map_err(|e| e.to_string()),
        }
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        // The outputs that are states first; all of them only if a variable asked for is
        // not among those (NaN there): a master that reads the states each step does not
        // pay for the valve's and the load's evaluation.
        let of_states = self.state.joint.as_ref().map(|joint| joint.state_outputs());
        let mut all = None;
        let table = M::table();
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            let Some(v) = table.find(ValueType::Real, vr) else {
                match self.continuous_value(vr) {
                    Some(Ok(value)) => {
                        *out = value;
                        continue;
                    }
                    Some(Err(e)) => return self.fail(format!("value reference {vr}: {e}")),
                    None => return self.fail(unknown_vr::<M>("Real", vr)),
                }
            };
            *out = match &v.access {
                Access::Real { get, .. } => get(&self.state.model),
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
        let mut value = of_states;
        if value.is_nan() {
            let computed = match all {
                Some(o) => o,
                None => match self.outputs() {
                    Ok(o) => all.insert(o),
                    Err(e) => return Err(self.fail(format!("{}: cannot evaluate the outputs: {e}", v.name))),
                },
            };
            value = get(computed);
        }
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.fail(format!("{}: cannot evaluate the outputs: output {} = {value} is not finite", v.name, v.name)))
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
    fn set_values(&mut self, value_type: ValueType, vrs: &[u32], values: &[f64]) -> Status {
        let table = M::table();
        for (&vr, &value) in vrs.iter().zip(values) {
            let Some(v) = table.find(value_type, vr) else {
                return self.fail(unknown_vr::<M>(value_type.name(), vr));
            };
            if let Err(e) = self.settable(v, value) {
                return self.fail(e);
            }
            if value_type == ValueType::Integer && !v.admits(value) {
                return self.fail(v.out_of_range(value).to_string());
            }
        }
        let mut parameters = false;
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = table.find(value_type, vr).expect("checked above");
            parameters |= v.causality == Causality::Parameter;
            match &v.access {
                Access::Real { set, .. } => set(&mut self.state.model, value),
                Access::Integer { set, .. } => set(&mut self.state.model, value as i32),
                Access::Boolean { set, .. } => set(&mut self.state.model, value != 0.0),
                Access::Output { .. } => unreachable!("refused by settable"),
            }
        }
        if let Some(joint) = &mut self.state.joint {
            joint.hold(&self.state.model, parameters);
        }
        Status::Ok
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_values(ValueType::Real, vrs, values)
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[Fmi2Integer]) -> Status {
        let values: Vec<f64> = values.iter().map(|&v| v as f64).collect();
        self.set_values(ValueType::Integer, vrs, &values)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[Fmi2Boolean]) -> Status {
        let values: Vec<f64> = values.iter().map(|&v| if v != FMI2_FALSE { 1.0 } else { 0.0 }).collect();
        self.set_values(ValueType::Boolean, vrs, &values)
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [Fmi2Integer]) -> Status {
        for (k, &vr) in vrs.iter().enumerate() {
            match find::<M>(ValueType::Integer, vr).map(|v| &v.access) {
                Some(Access::Integer { get, .. }) => values[k] = get(&self.state.model),
                _ => return self.fail(unknown_vr::<M>("Integer", vr)),
            }
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [Fmi2Boolean]) -> Status {
        for (k, &vr) in vrs.iter().enumerate() {
            match find::<M>(ValueType::Boolean, vr).map(|v| &v.access) {
                Some(Access::Boolean { get, .. }) => values[k] = if get(&self.state.model) { FMI2_TRUE } else { FMI2_FALSE },
                _ => return self.fail(unknown_vr::<M>("Boolean", vr)),
            }
        }
        Status::Ok
    }

    /// The model has no String variables: every reference is unknown.
    pub fn no_such_variables(&mut self, vrs: &[u32]) -> Status {
        match vrs.first() {
            Some(&vr) => self.fail(format!("{} (the model has no String variables)", unknown_vr::<M>("String", vr))),
            None => Status::Ok,
        }
    }

    pub fn do_step(&mut self, current: f64, h: f64, no_set_prior: bool) -> Status {
        let time = self.state.time();
        if !(h.is_finite() && h > 0.0) {
            return self.fail(format!("communicationStepSize {h} must be finite and > 0"));
        }
        if !current.is_finite() || (current - time).abs() > 1e-9 * time.abs().max(1.0) {
            return self.fail(format!("currentCommunicationPoint {current} differs from the FMU's time {time}"));
        }
        if let Err(e) = self.state.model.check_step(h) {
            return self.fail(e.to_string());
        }
        if no_set_prior {
            self.state.no_restore_before = Some(current);
        }
        let InstanceState { model, joint, .. } = &mut self.state;
        let Some(joint) = joint.as_mut() else {
            return self.fatal("internal error: no integrator state in StepComplete; the instance must be freed");
        };
        let before = joint.checkpoint();
        let failure = match joint.advance_to(current + h) {
            Ok(()) if joint.checkpoint().states().iter().all(|v| v.is_finite()) => None,
            Ok(()) => Some("the state became non-finite".to_string()),
            Err(e) => Some(e.to_string()),
        };
        let Some(why) = failure else {
            self.state.last_successful_time = joint.time();
            return Status::Ok;
        };
        let context = model.explain_failure(joint);
        if !joint.checkpoint().states().iter().all(|v| v.is_finite()) || !M::outputs_finite(joint) {
            // Never leave a non-finite state behind: go back to the start of this step.
            joint.rollback(&before);
        }
        let reached = joint.time();
        self.state.last_successful_time = reached;
        self.phase = Phase::StepFailed;
        let message = format!(
            "{}: cannot reach t = {} s: {why}; the state is kept at the last good point t = {reached} s ({})\n{context}",
            self.call,
            current + h,
            match self.standard {
                Standard::Fmi2 => "fmi2LastSuccessfulTime",
                Standard::Fmi3 => "lastSuccessfulTime",
            }
        );
        self.logger.log_status(Status::Discard, &message);
        Status::Discard
    }

    pub fn last_successful_time(&self) -> f64 {
        self.state.last_successful_time
    }

    /// A saved state; it travels as `dyn Any` (see [`Instance::restore`]).
    pub fn snapshot(&self) -> Box<dyn Any> {
        Box::new(Snapshot { phase: self.phase, state: self.state.clone() })
    }

    /// Restores a saved state; None: `snapshot` is a state of another joint (refused, never misread).
    pub fn restore(&mut self, snapshot: &dyn Any) -> Option<Status> {
        snapshot.downcast_ref::<Snapshot<M>>().map(|s| self.restore_snapshot(s))
    }

    /// None: `snapshot` is a state of another joint.
    pub fn state_bytes(&self, snapshot: &dyn Any) -> Option<Vec<u8>> {
        snapshot.downcast_ref::<Snapshot<M>>().map(|s| s.to_bytes_of(self.standard))
    }

    pub fn state_from_bytes(&self, bytes: &[u8]) -> Result<Box<dyn Any>, String> {
        Snapshot::<M>::from_bytes_of(bytes, self.standard).map(|s| Box::new(s) as Box<dyn Any>)
    }

    fn restore_snapshot(&mut self, snapshot: &Snapshot<M>) -> Status {
        if snapshot.state.continuous.model_exchange != self.is_model_exchange() {
            return self.fail("the state is one of this FMU's other interface (Co-Simulation or Model Exchange)");
        }
        let mut status = Status::Ok;
        if let Some(limit) = self.state.no_restore_before {
            if snapshot.state.time() < limit {
                status = Status::Warning;
                self.logger.log_status(status, &format!(
                    "{}: restoring t = {} s although doStep was told noSetFMUStatePriorToCurrentPoint at t = {limit} s",
                    self.call,
                    snapshot.state.time()
                ));
            }
        }
        let model_exchange = self.is_model_exchange();
        self.state = snapshot.state.clone();
        self.state.continuous.model_exchange = model_exchange;
        self.phase = snapshot.phase;
        self.logger.log(Status::Ok, CAT_EVENTS, &format!("FMU state restored at t = {} s", self.state.time()));
        status
    }
}
