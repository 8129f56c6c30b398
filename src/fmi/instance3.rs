//! What FMI 3.0 adds to an instance's calls: its value references (`variables3`) onto the
//! FMI 2.0 semantics, Co-Simulation's Event Mode and early return at an event, the adjoint
//! derivatives. Everything else is `instance` and `model_exchange` as they are.

use super::instance::Instance;
use super::state_machine::Phase;
use super::types::*;
use super::variables3::{not_of_type, referenced, Referenced};
use crate::joints::continuous::AsContinuous;
use crate::joints::{JointDescriptor, Running};

/// What fmi3DoStep hands back besides its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    pub event_handling_needed: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// The time resolution of an event inside a step: the step's length times the tolerance.
fn event_resolution(h: f64, tolerance: f64, t: f64) -> f64 {
    (h * tolerance).max(4.0 * f64::EPSILON * t.abs())
}

impl<M: JointDescriptor> Instance<M> {
    pub fn enter_initialization_mode3(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status {
        match self.setup_experiment(tolerance, start_time, stop_time) {
            Status::Ok => self.enter_initialization_mode(),
            status => status,
        }
    }

    /// Co-Simulation with eventModeUsed starts in Event Mode, as Model Exchange does.
    pub fn exit_initialization_mode3(&mut self) -> Status {
        let status = self.exit_initialization_mode();
        if status == Status::Ok && !self.is_model_exchange() && self.co_simulation.event_mode_used {
            self.phase = Phase::EventMode;
        }
        status
    }

    pub fn enter_event_mode3(&mut self) -> Status {
        if !self.is_model_exchange() && !self.co_simulation.event_mode_used {
            return self.fail("the instance was instantiated with eventModeUsed = false");
        }
        self.enter_event_mode()
    }

    /// Nothing changes at an event of Co-Simulation (the floors are kept by the integrator,
    /// the stops are springs); Model Exchange clamps and latches the floors.
    pub fn update_discrete_states(&mut self) -> (Status, EventInfo) {
        let mut info = EventInfo {
            new_discrete_states_needed: FMI2_FALSE,
            terminate_simulation: FMI2_FALSE,
            nominals_of_continuous_states_changed: FMI2_FALSE,
            values_of_continuous_states_changed: FMI2_FALSE,
            next_event_time_defined: FMI2_FALSE,
            next_event_time: 0.0,
        };
        let status = if self.is_model_exchange() { self.new_discrete_states(&mut info) } else { Status::Ok };
        (status, info)
    }

    pub fn enter_step_mode(&mut self) -> Status {
        self.phase = Phase::StepComplete;
        Status::Ok
    }

    /// The event indicators now (latches as they are).
    fn indicators(&self, joint: &M::Running) -> Vec<f64> {
        let mut z = vec![0.0; <M::Running as AsContinuous>::LAYOUT.indicators()];
        joint.continuous().event_indicators(self.state.continuous.latches, &mut z);
        z
    }

    /// fmi3DoStep: FMI 2.0's step; with earlyReturnAllowed, a step in which an event
    /// indicator crosses from above zero to zero or below (a stop's cushion reached, a
    /// chamber onto its cavitation floor) ends at the crossing, found by bisection to
    /// [`event_resolution`] from the step's start (the same integration, cut shorter).
    pub fn do_step3(&mut self, current: f64, h: f64, no_set_prior: bool) -> (Status, StepOutcome) {
        let watch = self.co_simulation.early_return_allowed;
        let before = self.state.joint.as_ref().filter(|_| watch).map(|joint| (joint.checkpoint(), self.indicators(joint)));
        let status = self.do_step(current, h, no_set_prior);
        let mut outcome = StepOutcome { event_handling_needed: false, early_return: false, last_successful_time: self.last_successful_time() };
        let (true, Status::Ok, Some((start, z0))) = (watch, status, before) else {
            return (status, outcome);
        };
        let crossed = |instance: &Self| {
            let joint = instance.state.joint.as_ref().expect("running after a step");
            instance.indicators(joint).iter().zip(&z0).any(|(z, z0)| *z0 > 0.0 && *z <= 0.0)
        };
        if !crossed(self) {
            return (status, outcome);
        }
        let (mut lo, mut hi) = (current, current + h);
        let resolution = event_resolution(h, self.state.tolerance, hi);
        let advance = |instance: &mut Self, t: f64| {
            let joint = instance.state.joint.as_mut().expect("running after a step");
            joint.rollback(&start);
            joint.advance_to(t).is_ok()
        };
        while hi - lo > resolution {
            let mid = 0.5 * (lo + hi);
            if advance(self, mid) && crossed(self) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        if !advance(self, hi) {
            return (self.fail(format!("internal error: the step to the event at t = {hi} s failed where the longer one had not")), outcome);
        }
        self.state.last_successful_time = hi;
        self.logger.log(Status::Ok, super::logging::CAT_EVENTS, &format!("event at t = {hi} s: the step returns early"));
        outcome = StepOutcome { event_handling_needed: self.co_simulation.event_mode_used, early_return: hi < current + h, last_successful_time: hi };
        (status, outcome)
    }

    /// Each value reference as the FMI 2.0 reference of a type `wanted` accepts, or the error.
    fn fmi2_references(&mut self, wanted: &str, vrs: &[u32], accept: impl Fn(Referenced) -> Option<u32>) -> Result<Vec<u32>, Status> {
        let mut out = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            match referenced::<M>(vr).and_then(&accept) {
                Some(fmi2) => out.push(fmi2),
                None => return Err(self.fail(not_of_type::<M>(wanted, vr))),
            }
        }
        Ok(out)
    }

    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        // time and the indicators in place, the rest as Reals of FMI 2.0 in one call
        let mut reals = Vec::with_capacity(vrs.len());
        let mut places = Vec::with_capacity(vrs.len());
        for (k, &vr) in vrs.iter().enumerate() {
            match referenced::<M>(vr) {
                Some(Referenced::Real(fmi2)) => {
                    reals.push(fmi2);
                    places.push(k);
                }
                Some(Referenced::Time) => values[k] = self.state.time(),
                Some(Referenced::Indicator(i)) => {
                    let mut z = vec![0.0; <M::Running as AsContinuous>::LAYOUT.indicators()];
                    if let status @ (Status::Error | Status::Fatal) = self.get_event_indicators(&mut z) {
                        return status;
                    }
                    values[k] = z[i];
                }
                _ => return self.fail(not_of_type::<M>("Float64", vr)),
            }
        }
        let mut got = vec![0.0; reals.len()];
        let status = self.get_real(&reals, &mut got);
        for (place, value) in places.into_iter().zip(got) {
            values[place] = value;
        }
        status
    }

    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        // the states, derivatives, indicators and time are calculated: not settable
        let table = M::table();
        match self.fmi2_references("settable Float64", vrs, |r| match r {
            Referenced::Real(vr) if table.find(crate::variables::ValueType::Real, vr).is_some() => Some(vr),
            _ => None,
        }) {
            Ok(reals) => self.set_real(&reals, values),
            Err(status) => status,
        }
    }

    fn integers(&mut self, enumeration: bool, vrs: &[u32]) -> Result<Vec<u32>, Status> {
        let wanted = if enumeration { "Enumeration (fmi3GetInt64/fmi3SetInt64)" } else { "Int32" };
        self.fmi2_references(wanted, vrs, |r| match r {
            Referenced::Integer { vr, enumeration: e } if e == enumeration => Some(vr),
            _ => None,
        })
    }

    pub fn get_int32(&mut self, vrs: &[u32], values: &mut [i32]) -> Status {
        match self.integers(false, vrs) {
            Ok(ints) => self.get_integer(&ints, values),
            Err(status) => status,
        }
    }

    pub fn set_int32(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        match self.integers(false, vrs) {
            Ok(ints) => self.set_integer(&ints, values),
            Err(status) => status,
        }
    }

    /// Enumerations travel as Int64 in FMI 3.0.
    pub fn get_int64(&mut self, vrs: &[u32], values: &mut [i64]) -> Status {
        let ints = match self.integers(true, vrs) {
            Ok(ints) => ints,
            Err(status) => return status,
        };
        let mut got = vec![0; ints.len()];
        let status = self.get_integer(&ints, &mut got);
        for (out, value) in values.iter_mut().zip(got) {
            *out = value as i64;
        }
        status
    }

    pub fn set_int64(&mut self, vrs: &[u32], values: &[i64]) -> Status {
        let ints = match self.integers(true, vrs) {
            Ok(ints) => ints,
            Err(status) => return status,
        };
        let mut narrow = Vec::with_capacity(values.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            match i32::try_from(value) {
                Ok(v) => narrow.push(v),
                Err(_) => return self.fail(format!("value reference {vr}: {value} is not an item of its enumeration")),
            }
        }
        self.set_integer(&ints, &narrow)
    }

    fn booleans(&mut self, vrs: &[u32]) -> Result<Vec<u32>, Status> {
        self.fmi2_references("Boolean", vrs, |r| match r {
            Referenced::Boolean(vr) => Some(vr),
            _ => None,
        })
    }

    pub fn get_boolean3(&mut self, vrs: &[u32], values: &mut [u8]) -> Status {
        let bools = match self.booleans(vrs) {
            Ok(bools) => bools,
            Err(status) => return status,
        };
        let mut got = vec![FMI2_FALSE; bools.len()];
        let status = self.get_boolean(&bools, &mut got);
        for (out, value) in values.iter_mut().zip(got) {
            *out = (value != FMI2_FALSE) as u8;
        }
        status
    }

    pub fn set_boolean3(&mut self, vrs: &[u32], values: &[u8]) -> Status {
        match self.booleans(vrs) {
            Ok(bools) => self.set_boolean(&bools, &values.iter().map(|&v| if v != 0 { FMI2_TRUE } else { FMI2_FALSE }).collect::<Vec<_>>()),
            Err(status) => status,
        }
    }

    /// A type the FMUs have no variable of: every reference is refused.
    pub fn no_variables_of_type(&mut self, type_name: &str, vrs: &[u32]) -> Status {
        match vrs.first() {
            Some(&vr) => self.fail(format!("{} (the model has no {type_name} variables)", not_of_type::<M>(type_name, vr))),
            None => Status::Ok,
        }
    }

    /// seed^T J for J = d(unknowns)/d(knowns): one directional derivative per known.
    pub fn adjoint_derivative(&mut self, unknowns: &[u32], knowns: &[u32], seed: &[f64], sensitivity: &mut [f64]) -> Status {
        let mut column = vec![0.0; unknowns.len()];
        for (k, &known) in knowns.iter().enumerate() {
            match self.directional_derivative(unknowns, &[known], &[1.0], &mut column) {
                Status::Ok => sensitivity[k] = column.iter().zip(seed).map(|(j, s)| j * s).sum(),
                status => return status,
            }
        }
        Status::Ok
    }
}
