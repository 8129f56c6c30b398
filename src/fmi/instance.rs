//! One FMU instance: the FMI 2.0 Co-Simulation state machine, value access by
//! value reference, stepping, FMU states and logging. Safe Rust; the C entry
//! points in `exports.rs` only check pointers and convert arguments.

use super::types::*;
use super::var_table::{
    self, Causality, Kind, Role, Var, Variability, COUPLING_MOTION, COUPLING_TORQUE, LOG_CATEGORIES, OUTPUT_NAMES,
    VALVE_FLOW, VALVE_PRESSURE,
};
use crate::joint::{Joint, Motion, DEFAULT_TOLERANCE};
use crate::physics::{InitialState, Inputs, Params, Supply, PARAMS};
use crate::plant::{Plant, N_OUTPUTS};
use crate::pressure_valve::{PressureJoint, PvParams};
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::atomic::{AtomicPtr, Ordering};

// The variables table lists every output the running joint gives, in the same order.
const _: () = assert!(OUTPUT_NAMES.len() == N_OUTPUTS);

/// Every variable, built once from the variables table (immutable, shared by all instances).
pub static VARIABLES: Variables = Variables { table: AtomicPtr::new(std::ptr::null_mut()) };

/// The lazily built variables table. Unlike a `LazyLock`, it is freed when the shared
/// library is unloaded (`dlclose`, as fmpy does after fmi2FreeInstance) or the process
/// ends, so that loading and unloading the FMU repeatedly leaks nothing.
pub struct Variables {
    table: AtomicPtr<Vec<Var>>,
}

impl std::ops::Deref for Variables {
    type Target = Vec<Var>;

    fn deref(&self) -> &Vec<Var> {
        let current = self.table.load(Ordering::Acquire);
        if !current.is_null() {
            // SAFETY: set below from Box::into_raw, freed only when the library is unloaded.
            return unsafe { &*current };
        }
        let built = Box::into_raw(Box::new(var_table::variables(PARAMS)));
        match self.table.compare_exchange(std::ptr::null_mut(), built, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => unsafe { &*built },
            Err(other) => {
                // Another thread was first: use its table, drop ours.
                drop(unsafe { Box::from_raw(built) });
                unsafe { &*other }
            }
        }
    }
}

/// Frees the variables table; the ELF loader runs it at dlclose and at exit. No FMI call
/// can be in progress then (the importer has freed its instances before unloading).
#[cfg(target_os = "linux")]
extern "C" fn free_variables_table() {
    let table = VARIABLES.table.swap(std::ptr::null_mut(), Ordering::AcqRel);
    if !table.is_null() {
        drop(unsafe { Box::from_raw(table) });
    }
}

#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".fini_array")]
static FREE_VARIABLES_TABLE: extern "C" fn() = free_variables_table;

fn find_var(kind: Kind, vr: u32) -> Option<&'static Var> {
    VARIABLES.iter().find(|v| v.kind == kind && v.vr == vr)
}

/// Why `vr` is not a variable of type `type_name`: unknown, or the variable(s) of
/// other types that have this value reference, named.
pub fn unknown_vr(type_name: &str, vr: u32) -> String {
    let others: Vec<String> = VARIABLES
        .iter()
        .filter(|v| v.vr == vr)
        .map(|v| {
            let kind = match v.kind {
                Kind::Real => "Real",
                Kind::Boolean => "Boolean",
                Kind::Integer => "Integer",
            };
            format!("{kind} '{}'", v.name)
        })
        .collect();
    if others.is_empty() {
        format!("unknown {type_name} value reference {vr}")
    } else {
        let article = if type_name.starts_with(['I', 'a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
        format!("value reference {vr} is not {article} {type_name} variable (it is {}): wrong type", others.join(", "))
    }
}

/// FMI 2.0 Co-Simulation states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

impl Phase {
    const fn bit(self) -> u32 {
        1 << self as u32
    }
}

/// Allowed-state masks, after the FMI 2.0 Co-Simulation state machine.
pub mod mask {
    use super::Phase::*;
    pub const INSTANTIATED: u32 = Instantiated.bit();
    pub const INIT: u32 = InitializationMode.bit();
    pub const STEP_COMPLETE: u32 = StepComplete.bit();
    pub const STEP_FAILED: u32 = StepFailed.bit();
    pub const TERMINATED: u32 = Terminated.bit();
    pub const ERROR: u32 = Error.bit();
    pub const FATAL: u32 = Fatal.bit();
    pub const ANY: u32 = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR | FATAL;
    pub const ANY_BUT_FATAL: u32 = ANY & !FATAL;
    pub const SETUP: u32 = INSTANTIATED;
    pub const ENTER_INIT: u32 = INSTANTIATED;
    pub const EXIT_INIT: u32 = INIT;
    pub const TERMINATE: u32 = STEP_COMPLETE | STEP_FAILED;
    pub const RESET: u32 = ANY_BUT_FATAL;
    /// In Error, values may still be inquired (for debugging), as FMI 2.0 allows.
    pub const GET: u32 = INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
    pub const SET: u32 = INSTANTIATED | INIT | STEP_COMPLETE;
    pub const DO_STEP: u32 = STEP_COMPLETE;
    /// Saving a state: only of a healthy instance (a state saved in Error could not be restored).
    pub const GET_FMU_STATE: u32 = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED;
    /// Restoring and (de)serializing: also in Error, since FMI 2.0 names fmi2SetFMUstate as the
    /// way to continue after an fmi2Error from a state saved before it.
    pub const FMU_STATE: u32 = GET_FMU_STATE | ERROR;
    /// Releasing memory is always allowed, also in Fatal (like fmi2FreeInstance).
    pub const FREE_FMU_STATE: u32 = ANY;
    pub const DIRECTIONAL: u32 = INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED;
    pub const INPUT_DERIVATIVES: u32 = INSTANTIATED | INIT | STEP_COMPLETE;
    pub const OUTPUT_DERIVATIVES: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
    pub const STATUS: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED;
    /// fmi2CancelStep needs a step in progress, which never exists (no asynchronous stepping).
    pub const CANCEL_STEP: u32 = 0;
}

/// The part of an instance that an FMU state saves and restores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelData {
    pub params: Params,
    pub inputs: Inputs,
    /// x_v_0, p_A_0, p_B_0, theta_0, omega_0
    pub initial: [f64; 5],
    pub explicit_start_pressures: bool,
    /// 0 = torque coupling, 1 = motion coupling (`var_table::COUPLING_*`).
    #[serde(default)]
    pub coupling: i32,
    /// theta_in, omega_in: the imposed motion, used in motion coupling.
    #[serde(default)]
    pub motion_in: [f64; 2],
    /// 0 = flow servovalve, 1 = pressure servovalve (`var_table::VALVE_*`).
    pub valve_type: i32,
    /// The pressure servovalve's parameters and its current input i [mA].
    pub valve: PvParams,
    pub current_ma: f64,
    pub tolerance: f64,
    pub start_time: f64,
    /// The running joint, from fmi2ExitInitializationMode on.
    pub joint: Option<Plant>,
    pub last_successful_time: f64,
    /// Set by doStep's noSetFMUStatePriorToCurrentPoint: the master promised not to go back before it.
    pub no_restore_before: Option<f64>,
}

impl ModelData {
    fn start_values() -> Self {
        let mut inputs = [0.0; 5];
        let mut initial = [0.0; 5];
        let mut explicit = false;
        let mut coupling = COUPLING_TORQUE;
        let mut motion_in = [0.0; 2];
        let mut params = Params::maestro_water();
        let mut valve_type = VALVE_FLOW;
        let mut valve = PvParams::design();
        for v in VARIABLES.iter() {
            let start = v.start.unwrap_or(0.0);
            match v.role {
                Role::Input(i) => inputs[i] = start,
                Role::Initial(i) => initial[i] = start,
                Role::Param(i) => *params.slot_index(i).expect("table index") = start,
                Role::ExplicitStartPressures => explicit = start != 0.0,
                Role::Coupling => coupling = start as i32,
                Role::MotionInput(i) => motion_in[i] = start,
                Role::ValveType => valve_type = start as i32,
                Role::ValveParam(i) => assert!(valve.fmu_set(i, start), "table index"),
                Role::Output(_) => {}
            }
        }
        ModelData {
            params,
            inputs: Inputs { u: inputs[0], tau_ext: inputs[1], p_s: inputs[2], p_t: inputs[3] },
            initial,
            explicit_start_pressures: explicit,
            coupling,
            motion_in,
            valve_type,
            valve,
            current_ma: inputs[4],
            tolerance: DEFAULT_TOLERANCE,
            start_time: 0.0,
            joint: None,
            last_successful_time: 0.0,
            no_restore_before: None,
        }
    }

    fn params(&self) -> &Params {
        self.joint.as_ref().map_or(&self.params, Plant::params)
    }

    fn supply(&self) -> Supply {
        Supply { p_s: self.inputs.p_s, p_t: self.inputs.p_t }
    }

    fn initial_state(&self) -> InitialState {
        let [x_v, p_a, p_b, theta, omega] = self.initial;
        let (p_a, p_b) = if self.explicit_start_pressures { (Some(p_a), Some(p_b)) } else { (None, None) };
        InitialState { x_v, p_a, p_b, theta, omega }
    }

    /// The imposed motion the next step starts from: `Some` in motion coupling.
    fn motion(&self) -> Option<Motion> {
        (self.coupling == COUPLING_MOTION).then(|| Motion { theta: self.motion_in[0], omega: self.motion_in[1] })
    }

    fn time(&self) -> f64 {
        self.joint.as_ref().map_or(self.start_time, Plant::time)
    }

    /// A joint of the chosen valve type in its initial state, holding the current inputs.
    fn new_plant(&self) -> Result<Plant, String> {
        let (params, supply, init) = (self.params.clone(), self.supply(), self.initial_state());
        let mut plant = match self.valve_type {
            VALVE_PRESSURE => Plant::Pressure(
                PressureJoint::new(params, self.valve.clone(), supply, &init, self.tolerance, self.start_time).map_err(|e| e.to_string())?,
            ),
            _ => Plant::Flow(Joint::new(params, supply, &init, self.tolerance, self.start_time).map_err(|e| e.to_string())?),
        };
        if matches!(plant, Plant::Flow(_)) {
            // the pressure valve's parameters are checked whichever valve runs, as the others are
            PvParams { p_s: supply.p_s, p_t: supply.p_t, ..self.valve.clone() }.validate()?;
        }
        plant.set_inputs(self.inputs, self.current_ma, self.motion());
        Ok(plant)
    }

    /// Outputs now: of the running joint, or, during initialisation, of the initial state.
    /// Never non-finite: an output that overflows (absurd but finite start values or
    /// parameters) is an error naming it, not a value handed to the importer.
    fn outputs(&self) -> Result<[f64; N_OUTPUTS], String> {
        let values = match &self.joint {
            Some(joint) => joint.outputs(),
            None => self.new_plant()?.outputs(),
        };
        match values.iter().position(|v| !v.is_finite()) {
            Some(i) => Err(format!("output {} = {} is not finite", OUTPUT_NAMES[i], values[i])),
            None => Ok(values),
        }
    }

    fn real(&self, v: &Var, outputs: &mut Option<[f64; N_OUTPUTS]>) -> Result<f64, String> {
        Ok(match v.role {
            Role::Input(i) => [self.inputs.u, self.inputs.tau_ext, self.inputs.p_s, self.inputs.p_t, self.current_ma][i],
            Role::Output(i) => {
                if outputs.is_none() {
                    *outputs = Some(self.outputs().map_err(|e| format!("cannot evaluate the outputs: {e}"))?);
                }
                outputs.expect("just computed")[i]
            }
            Role::Param(i) => self.params().get_index(i).expect("table index"),
            Role::Initial(i) => self.initial[i],
            Role::MotionInput(i) => self.motion_in[i],
            Role::ValveParam(i) => self.valve.fmu_get(i).expect("table index"),
            Role::ExplicitStartPressures | Role::Coupling | Role::ValveType => unreachable!("Boolean or Integer variable in the Real table"),
        })
    }

    fn set_real(&mut self, v: &Var, value: f64) {
        match v.role {
            Role::Input(0) => self.inputs.u = value,
            Role::Input(1) => self.inputs.tau_ext = value,
            Role::Input(2) => self.inputs.p_s = value,
            Role::Input(3) => self.inputs.p_t = value,
            Role::Input(_) => self.current_ma = value,
            Role::Param(i) => {
                *self.params.slot_index(i).expect("table index") = value;
                if let Some(joint) = &mut self.joint {
                    *joint.params_mut().slot_index(i).expect("table index") = value;
                }
            }
            Role::ValveParam(i) => assert!(self.valve.fmu_set(i, value), "table index"),
            Role::Initial(i) => self.initial[i] = value,
            Role::MotionInput(i) => self.motion_in[i] = value,
            Role::Output(_) | Role::ExplicitStartPressures | Role::Coupling | Role::ValveType => unreachable!("checked by the caller"),
        }
    }
}

/// A saved FMU state (fmi2FMUstate points to one of these).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    pub phase: Phase,
    pub model: ModelData,
}

/// Bytes of a serialized FMU state: magic, format version, payload length, payload (JSON), checksum.
const STATE_MAGIC: &[u8; 8] = b"WJFMUST\0";
/// Version 2: the running joint is of either valve type.
pub const STATE_FORMAT_VERSION: u32 = 2;

fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x100000001b3))
}

/// Frames a payload as serialized-state bytes of format `version`, with its length and
/// checksum (public so that tests and fuzzers can craft well-framed, bad payloads).
pub fn frame_state(version: u32, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 28);
    out.extend_from_slice(STATE_MAGIC);
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv64(payload).to_le_bytes());
    out
}

impl Snapshot {
    pub fn to_bytes(&self) -> Vec<u8> {
        frame_state(STATE_FORMAT_VERSION, &serde_json::to_vec(self).expect("a snapshot always serializes"))
    }

    pub fn from_bytes(bytes: &[u8]) -> Result<Snapshot, String> {
        let header = 8 + 4 + 8;
        if bytes.len() < header + 8 {
            return Err(format!("serialized state too short ({} bytes)", bytes.len()));
        }
        if &bytes[..8] != STATE_MAGIC {
            return Err("not a WaterJoint FMU state (bad magic)".into());
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != STATE_FORMAT_VERSION {
            return Err(format!("serialized state has format version {version}; this FMU reads version {STATE_FORMAT_VERSION}"));
        }
        let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        if len != (bytes.len() - header - 8) as u64 {
            return Err(format!("serialized state is truncated or padded: payload {len} bytes, {} present", bytes.len() - header - 8));
        }
        let payload = &bytes[header..bytes.len() - 8];
        let checksum = u64::from_le_bytes(bytes[bytes.len() - 8..].try_into().expect("8 bytes"));
        if checksum != fnv64(payload) {
            return Err("serialized state is corrupted (checksum mismatch)".into());
        }
        let snapshot: Snapshot = serde_json::from_slice(payload).map_err(|e| format!("serialized state unreadable: {e}"))?;
        snapshot.check()?;
        Ok(snapshot)
    }

    /// A restored state must be one this FMU could have produced.
    fn check(&self) -> Result<(), String> {
        let m = &self.model;
        // Before initialisation, parameters need only be finite (SetReal's rule): their ranges
        // are checked at fmi2ExitInitializationMode. After it, they were validated then.
        if m.joint.is_some() {
            m.params.validate().map_err(|e| e.to_string())?;
        } else if let Some(i) = (0..PARAMS.len()).find(|&i| !m.params.get_index(i).is_some_and(f64::is_finite)) {
            return Err(format!("serialized state has a non-finite parameter {}", PARAMS[i].name));
        }
        if !(COUPLING_TORQUE..=COUPLING_MOTION).contains(&m.coupling) {
            return Err(format!("serialized state has coupling {}; must be 0 (torque) or 1 (motion)", m.coupling));
        }
        if !(VALVE_FLOW..=VALVE_PRESSURE).contains(&m.valve_type) {
            return Err(format!("serialized state has valve_type {}; must be 0 (flow) or 1 (pressure)", m.valve_type));
        }
        if let Some(i) = (0..var_table::PRESSURE_VALVE_PARAMS.len()).find(|&i| !m.valve.fmu_get(i).is_some_and(f64::is_finite)) {
            return Err(format!("serialized state has a non-finite parameter {}", var_table::PRESSURE_VALVE_PARAMS[i].0));
        }
        let finite = m.initial.iter().chain(&m.motion_in).chain([&m.tolerance, &m.start_time, &m.last_successful_time]).all(|v| v.is_finite());
        let inputs = [m.inputs.u, m.inputs.tau_ext, m.inputs.p_s, m.inputs.p_t, m.current_ma];
        if !finite || !inputs.iter().all(|v| v.is_finite()) || !m.no_restore_before.is_none_or(f64::is_finite) {
            return Err("serialized state holds non-finite values".into());
        }
        let tolerance_ok = |tol: f64| tol > 0.0 && tol < 1.0;
        if !tolerance_ok(m.tolerance) {
            return Err(format!("serialized state has tolerance {} outside (0, 1)", m.tolerance));
        }
        if let Some(joint) = &m.joint {
            let (inputs, current) = joint.inputs();
            let values = joint.integrator_values();
            let inputs = [inputs.u, inputs.tau_ext, inputs.p_s, inputs.p_t, current.unwrap_or(0.0)];
            if !(values[1] > 0.0 && values.iter().chain(&inputs).all(|v| v.is_finite())) {
                return Err("serialized integrator state is not finite".into());
            }
            if !tolerance_ok(joint.rtol()) {
                return Err(format!("serialized integrator tolerance {} is outside (0, 1)", joint.rtol()));
            }
            joint.validate()?;
            if matches!(joint, Plant::Pressure(_)) != (m.valve_type == VALVE_PRESSURE) {
                return Err("serialized state is inconsistent (valve_type and running joint disagree)".into());
            }
            if joint.motion() != m.motion() {
                return Err("serialized state is inconsistent (coupling and imposed motion disagree)".into());
            }
            if !joint.outputs().iter().all(|v| v.is_finite()) {
                return Err("serialized integrator state gives non-finite outputs".into());
            }
        }
        if matches!(self.phase, Phase::Error | Phase::Fatal) {
            return Err("serialized state is in an error state".into());
        }
        if m.joint.is_some() != matches!(self.phase, Phase::StepComplete | Phase::StepFailed | Phase::Terminated) {
            return Err("serialized state is inconsistent (phase and integrator state disagree)".into());
        }
        Ok(())
    }
}

/// Sends one already formatted message to the importer's logger, if it has one.
pub fn log_raw(logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment, name: &str, status: Status, category: &str, message: &str) {
    let Some(logger) = logger else { return };
    let clean = |s: &str| CString::new(s.replace('\0', " ")).expect("NULs removed");
    let (name, category, message) = (clean(name), clean(category), clean(message));
    // The message goes through "%s" so that a '%' in it is never read as a format.
    unsafe { logger(environment, name.as_ptr(), status as i32, category.as_ptr(), c"%s".as_ptr(), message.as_ptr()) };
}

const INSTANCE_MAGIC: u64 = 0x5741_5445_524a_4f49; // "WATERJOI"

/// repr(C): the magic is the first 8 bytes, all that the entry points read of a pointer
/// before they trust it.
#[repr(C)]
pub struct Instance {
    magic: u64,
    pub name: String,
    logger: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
    /// Enabled log categories, in the order of `LOG_CATEGORIES`.
    categories: [bool; LOG_CATEGORIES.len()],
    pub phase: Phase,
    pub model: ModelData,
    pub resource_dir: Option<PathBuf>,
}

const CAT_EVENTS: usize = 0;
const CAT_ALL: usize = 5;

impl Instance {
    pub fn new(name: String, logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment, logging_on: bool, resource_dir: Option<PathBuf>) -> Self {
        let mut categories = [true; LOG_CATEGORIES.len()];
        categories[CAT_EVENTS] = logging_on;
        categories[CAT_ALL] = logging_on;
        Instance {
            magic: INSTANCE_MAGIC,
            name,
            logger,
            environment,
            categories,
            phase: Phase::Instantiated,
            model: ModelData::start_values(),
            resource_dir,
        }
    }

    pub fn is_valid(&self) -> bool {
        self.magic == INSTANCE_MAGIC
    }

    pub fn log(&self, status: Status, category: usize, message: &str) {
        if self.categories[category] {
            log_raw(self.logger, self.environment, &self.name, status, LOG_CATEGORIES[category].0, message);
        }
    }

    fn log_status(&self, status: Status, message: &str) {
        let category = match status {
            Status::Ok | Status::Pending => CAT_ALL,
            Status::Warning => 1,
            Status::Discard => 2,
            Status::Error => 3,
            Status::Fatal => 4,
        };
        self.log(status, category, message);
    }

    /// Logs an error and moves the instance to the error state, as FMI 2.0 prescribes.
    pub fn fail(&mut self, call: &str, message: impl AsRef<str>) -> Status {
        self.log_status(Status::Error, &format!("{call}: {}", message.as_ref()));
        if self.phase != Phase::Fatal {
            self.phase = Phase::Error;
        }
        Status::Error
    }

    pub fn fatal(&mut self, call: &str, message: impl AsRef<str>) -> Status {
        self.log_status(Status::Fatal, &format!("{call}: {}", message.as_ref()));
        self.phase = Phase::Fatal;
        Status::Fatal
    }

    /// Checks the call against its allowed-state mask. An illegal call returns
    /// fmi2Error and moves the instance to Error; in Fatal it returns fmi2Fatal
    /// (the instance stays Fatal: only fmi2FreeInstance is left).
    pub fn allowed(&mut self, call: &str, allowed: u32) -> Result<(), Status> {
        if self.categories[CAT_ALL] {
            self.log(Status::Ok, CAT_ALL, &format!("{call} in state {:?}", self.phase));
        }
        if allowed & self.phase.bit() != 0 {
            Ok(())
        } else if self.phase == Phase::Fatal {
            Err(self.fatal(call, "illegal call sequence: not allowed in state Fatal; the instance must be freed"))
        } else {
            Err(self.fail(call, format!("illegal call sequence: not allowed in state {:?}", self.phase)))
        }
    }

    /// A status inquiry the FMU cannot answer: fmi2Discard, as FMI 2.0 prescribes for
    /// fmi2GetXXXStatus; the instance's state does not change.
    pub fn status_unavailable(&self, call: &str, message: &str) -> Status {
        self.log_status(Status::Discard, &format!("{call}: {message}"));
        Status::Discard
    }

    /// Makes the instance unrecognisable to the entry points (before it is freed).
    pub(crate) fn invalidate(&mut self) {
        self.magic = 0;
    }

    pub fn unsupported(&mut self, call: &str, why: &str) -> Status {
        self.fail(call, format!("not supported: {why}"))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        if categories.is_empty() {
            self.categories = [on; LOG_CATEGORIES.len()];
            return Status::Ok;
        }
        for name in categories {
            match LOG_CATEGORIES.iter().position(|(c, _)| c == name) {
                Some(i) => self.categories[i] = on,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                    return self.fail("fmi2SetDebugLogging", format!("unknown log category '{name}'; known: {}", known.join(", ")));
                }
            }
        }
        Status::Ok
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>) -> Status {
        const CALL: &str = "fmi2SetupExperiment";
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
        self.log(Status::Ok, CAT_EVENTS, "entered initialization mode");
        Status::Ok
    }

    /// Checks what `Joint::new` cannot know about: the declared ranges of the start values.
    fn check_initial_values(&self) -> Result<(), String> {
        let m = &self.model;
        for v in VARIABLES.iter() {
            let Role::Initial(i) = v.role else { continue };
            let value = m.initial[i];
            if let Some(min) = v.min.filter(|&min| value < min) {
                return Err(format!("parameter {} = {value} is out of range: must be >= {min}", v.name));
            }
            let is_pressure = v.unit == "Pa";
            if is_pressure && m.explicit_start_pressures && value < m.params.p_vap {
                return Err(format!(
                    "parameter {} = {value} is out of range: must be >= fluid.p_vap = {} (explicit_start_pressures is true)",
                    v.name, m.params.p_vap
                ));
            }
        }
        Ok(())
    }

    pub fn exit_initialization_mode(&mut self) -> Status {
        if let Err(e) = self.check_initial_values() {
            return self.fail("fmi2ExitInitializationMode", e);
        }
        match self.model.new_plant() {
            Ok(joint) => {
                if let Some(i) = joint.outputs().iter().position(|v| !v.is_finite()) {
                    return self.fail(
                        "fmi2ExitInitializationMode",
                        format!("the start values and parameters give a non-finite output {} at t = {} s", OUTPUT_NAMES[i], self.model.start_time),
                    );
                }
                self.model.joint = Some(joint);
                self.model.last_successful_time = self.model.start_time;
                self.phase = Phase::StepComplete;
                self.log(Status::Ok, CAT_EVENTS, &format!("initialised at t = {} s, tolerance {}", self.model.start_time, self.model.tolerance));
                Status::Ok
            }
            Err(e) => self.fail("fmi2ExitInitializationMode", e),
        }
    }

    pub fn terminate(&mut self) -> Status {
        self.phase = Phase::Terminated;
        // The work counters, for benches/fmu_step_bench.c (a master sees no other way to them).
        if let Some(s) = self.model.joint.as_ref().map(|p| match p { Plant::Flow(j) => j.stats, Plant::Pressure(j) => j.stats }) {
            let line = format!("integrator statistics: accepted={} rejected={} rhs={} jacobians={} factorizations={} solves={}", s.accepted, s.rejected, s.rhs_evals, s.jac_evals, s.factorizations, s.solves);
            self.log(Status::Ok, CAT_EVENTS, &line);
        }
        self.log(Status::Ok, CAT_EVENTS, "terminated");
        Status::Ok
    }

    pub fn reset(&mut self) -> Status {
        self.model = ModelData::start_values();
        self.phase = Phase::Instantiated;
        self.log(Status::Ok, CAT_EVENTS, "reset to start values");
        Status::Ok
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Status {
        const CALL: &str = "fmi2GetReal";
        let mut outputs = None;
        for (k, &vr) in vrs.iter().enumerate() {
            let Some(v) = find_var(Kind::Real, vr) else {
                return self.fail(CALL, unknown_vr("Real", vr));
            };
            match self.model.real(v, &mut outputs) {
                Ok(x) => values[k] = x,
                Err(e) => return self.fail(CALL, format!("{}: {e}", v.name)),
            }
        }
        Status::Ok
    }

    /// Checks that `v` may be set now to `value`.
    fn settable(&self, v: &Var, value: f64) -> Result<(), String> {
        if v.causality == Causality::Output {
            return Err(format!("{} is an output and cannot be set", v.name));
        }
        if self.phase == Phase::StepComplete && v.causality == Causality::Parameter && v.variability == Variability::Fixed {
            return Err(format!("{} is a fixed parameter and cannot be set after initialisation", v.name));
        }
        if !value.is_finite() {
            return Err(format!("{} = {value} is not finite", v.name));
        }
        if v.causality == Causality::Input {
            // An input takes effect at once, so its declared range is checked at once.
            if let Some(min) = v.min.filter(|&min| value < min) {
                return Err(format!("input {} = {value} is out of range: must be >= {min}", v.name));
            }
            if let Some(max) = v.max.filter(|&max| value > max) {
                return Err(format!("input {} = {value} is out of range: must be <= {max}", v.name));
            }
        }
        if let (Role::Param(i), Phase::StepComplete) = (v.role, self.phase) {
            // A tunable parameter takes effect at once, so its range is checked at once.
            let bound = PARAMS[i].bound;
            if !bound.admits(value) {
                return Err(format!("parameter {} = {value} is out of range: must be {}", v.name, bound.describe()));
            }
        }
        Ok(())
    }

    /// Sets all values or none.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        const CALL: &str = "fmi2SetReal";
        let mut targets = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let Some(v) = find_var(Kind::Real, vr) else {
                return self.fail(CALL, unknown_vr("Real", vr));
            };
            if let Err(e) = self.settable(v, value) {
                return self.fail(CALL, e);
            }
            targets.push((v, value));
        }
        for (v, value) in targets {
            self.model.set_real(v, value);
        }
        let motion = self.model.motion();
        if let Some(joint) = &mut self.model.joint {
            joint.set_inputs(self.model.inputs, self.model.current_ma, motion);
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [Fmi2Boolean]) -> Status {
        for (k, &vr) in vrs.iter().enumerate() {
            match find_var(Kind::Boolean, vr).map(|v| v.role) {
                Some(Role::ExplicitStartPressures) => {
                    values[k] = if self.model.explicit_start_pressures { FMI2_TRUE } else { FMI2_FALSE }
                }
                _ => return self.fail("fmi2GetBoolean", unknown_vr("Boolean", vr)),
            }
        }
        Status::Ok
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[Fmi2Boolean]) -> Status {
        const CALL: &str = "fmi2SetBoolean";
        for &vr in vrs {
            let Some(v) = find_var(Kind::Boolean, vr) else {
                return self.fail(CALL, unknown_vr("Boolean", vr));
            };
            if self.phase == Phase::StepComplete {
                return self.fail(CALL, format!("{} is a fixed parameter and cannot be set after initialisation", v.name));
            }
        }
        for &value in values {
            self.model.explicit_start_pressures = value != FMI2_FALSE;
        }
        Status::Ok
    }

    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [Fmi2Integer]) -> Status {
        for (k, &vr) in vrs.iter().enumerate() {
            match find_var(Kind::Integer, vr).map(|v| v.role) {
                Some(Role::Coupling) => values[k] = self.model.coupling,
                Some(Role::ValveType) => values[k] = self.model.valve_type,
                _ => return self.fail("fmi2GetInteger", unknown_vr("Integer", vr)),
            }
        }
        Status::Ok
    }

    /// Sets all values or none. The Integers, `coupling` and `valve_type`, are fixed
    /// parameters: settable before fmi2ExitInitializationMode, and only to 0 or 1.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[Fmi2Integer]) -> Status {
        const CALL: &str = "fmi2SetInteger";
        let mut targets = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let Some(v) = find_var(Kind::Integer, vr) else {
                return self.fail(CALL, unknown_vr("Integer", vr));
            };
            if self.phase == Phase::StepComplete {
                return self.fail(CALL, format!("{} is a fixed parameter and cannot be set after initialisation", v.name));
            }
            let allowed = if v.role == Role::Coupling { "0 (torque) or 1 (motion)" } else { "0 (flow) or 1 (pressure)" };
            if !(0..=1).contains(&value) {
                return self.fail(CALL, format!("parameter {} = {value} is out of range: must be {allowed}", v.name));
            }
            targets.push((v.role, value));
        }
        for (role, value) in targets {
            match role {
                Role::Coupling => self.model.coupling = value,
                _ => self.model.valve_type = value,
            }
        }
        Status::Ok
    }

    /// The model has no String variables: every reference is unknown.
    pub fn no_such_variables(&mut self, call: &str, type_name: &str, vrs: &[u32]) -> Status {
        match vrs.first() {
            Some(&vr) => self.fail(call, format!("{} (the model has no {type_name} variables)", unknown_vr(type_name, vr))),
            None => Status::Ok,
        }
    }

    pub fn do_step(&mut self, current: f64, h: f64, no_set_prior: bool) -> Status {
        const CALL: &str = "fmi2DoStep";
        let time = self.model.time();
        if !(h.is_finite() && h > 0.0) {
            return self.fail(CALL, format!("communicationStepSize {h} must be finite and > 0"));
        }
        if !current.is_finite() || (current - time).abs() > 1e-9 * time.abs().max(1.0) {
            return self.fail(CALL, format!("currentCommunicationPoint {current} differs from the FMU's time {time}"));
        }
        if let Err(e) = self.model.supply().validate(self.model.params().p_vap) {
            return self.fail(CALL, e.to_string());
        }
        if let Some(motion) = self.model.motion() {
            // The imposed angle must keep both chambers' volumes positive over the step.
            let p = self.model.params();
            let end = motion.theta + h * motion.omega;
            let (lo, hi) = (p.theta_min - p.v_0 / p.d, p.theta_max + p.v_0 / p.d);
            if !(motion.theta > lo && motion.theta < hi && end > lo && end < hi) {
                return self.fail(
                    CALL,
                    format!(
                        "motion coupling: theta_in = {} rad with omega_in = {} rad/s leaves ({lo}, {hi}) rad within the step, where a chamber volume would vanish",
                        motion.theta, motion.omega
                    ),
                );
            }
        }
        if no_set_prior {
            self.model.no_restore_before = Some(current);
        }
        let Some(joint) = self.model.joint.as_mut() else {
            return self.fatal(CALL, "internal error: no integrator state in StepComplete; the instance must be freed");
        };
        let before = joint.clone();
        let finite = |joint: &Plant| joint.integrator_values().iter().chain(&joint.outputs()).all(|v| v.is_finite());
        let failure = match joint.advance_to(current + h) {
            Ok(()) if finite(joint) => None,
            Ok(()) => Some("the state or outputs became non-finite".to_string()),
            Err(e) => Some(e.to_string()),
        };
        let Some(why) = failure else {
            self.model.last_successful_time = joint.time();
            return Status::Ok;
        };
        if !finite(joint) {
            // Never leave a non-finite state behind: go back to the start of this step.
            *joint = before;
        }
        let reached = joint.time();
        self.model.last_successful_time = reached;
        self.phase = Phase::StepFailed;
        self.log_status(
            Status::Discard,
            &format!("{CALL}: cannot reach t = {} s: {why}; the state is kept at the last good point t = {reached} s (fmi2LastSuccessfulTime)", current + h),
        );
        Status::Discard
    }

    pub fn last_successful_time(&self) -> f64 {
        self.model.last_successful_time
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot { phase: self.phase, model: self.model.clone() }
    }

    pub fn restore(&mut self, snapshot: &Snapshot) -> Status {
        let mut status = Status::Ok;
        if let Some(limit) = self.model.no_restore_before {
            if snapshot.model.time() < limit {
                status = Status::Warning;
                self.log_status(status, &format!(
                    "fmi2SetFMUstate: restoring t = {} s although doStep was told noSetFMUStatePriorToCurrentPoint at t = {limit} s",
                    snapshot.model.time()
                ));
            }
        }
        self.model = snapshot.model.clone();
        self.phase = snapshot.phase;
        self.log(Status::Ok, CAT_EVENTS, &format!("FMU state restored at t = {} s", self.model.time()));
        status
    }
}
