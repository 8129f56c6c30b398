//! Fuzz harness of the WaterJoint FMU: interprets arbitrary bytes as
//! (1) a sequence of FMI calls with values, (2) serialized FMU-state bytes,
//! (3) a CSV input file. Used by the cargo-fuzz targets in `fuzz_targets/` and,
//! with a seeded PRNG instead of libFuzzer, by `tests/fmi_fuzz.rs` (which includes
//! this file with `#[path]`), so the same code runs on stable in `cargo test`.
//!
//! A crash, or any of these invariants broken, is a finding (the harness panics):
//! - no entry point ever reports fmi2Fatal (the harness injects no panics, so Fatal
//!   would be a caught internal panic);
//! - fmi2Error leaves the instance in Error; only Ok/Warning/Discard/Error are returned;
//! - values returned with fmi2OK by fmi2GetReal for outputs are finite;
//! - a state that was serialized deserializes again, to the same bytes;
//! - the CSV reader either rejects a file with a located message or returns a table
//!   of finite values with a strictly increasing first column.

#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, c_int, c_void, CStr};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::cell::Cell;
use std::sync::OnceLock;
use waterjoint::fmi::exports::*;
use waterjoint::fmi::saved_state::{Snapshot, STATE_FORMAT_VERSION};
use waterjoint::fmi::state_machine::Phase;
use waterjoint::fmi::types::*;
use waterjoint::fmi::guid_of;
use waterjoint::joints::JointDescriptor;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::RotaryModel;
use waterjoint::variables::{Causality, Variability};

thread_local! {
    /// The model of this execution: false WaterJoint, true WaterLinearJoint (the input picks it).
    static LINEAR: Cell<bool> = const { Cell::new(false) };
}

fn linear() -> bool {
    LINEAR.with(Cell::get)
}

fn select_model(linear: bool) {
    LINEAR.with(|m| m.set(linear));
}

/// What the harness needs of a variable, for either model.
pub struct VarInfo {
    vr: u32,
    start: Option<f64>,
    nominal: Option<f64>,
    has_min: bool,
    /// An input or a tunable parameter: usually legal while stepping.
    plausible: bool,
    output: bool,
}

fn summary<M: JointDescriptor>() -> Vec<VarInfo> {
    M::table()
        .iter()
        .map(|v| VarInfo {
            vr: v.vr,
            start: v.start,
            nominal: v.nominal,
            has_min: v.min.is_some(),
            plausible: v.causality == Causality::Input || v.variability == Variability::Tunable,
            output: v.causality == Causality::Output,
        })
        .collect()
}

/// The current model's variables.
fn variables() -> &'static [VarInfo] {
    static ROTARY: OnceLock<Vec<VarInfo>> = OnceLock::new();
    static LINEAR_VARS: OnceLock<Vec<VarInfo>> = OnceLock::new();
    if linear() { LINEAR_VARS.get_or_init(summary::<LinearModel>) } else { ROTARY.get_or_init(summary::<RotaryModel>) }
}

/// Reads values from the fuzz input; past its end everything is zero.
pub struct Input<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Input<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Input { data, pos: 0 }
    }
    pub fn is_empty(&self) -> bool {
        self.pos >= self.data.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        (self.u32() as u64) << 32 | self.u32() as u64
    }
    pub fn rest(&mut self) -> &'a [u8] {
        let rest = self.data.get(self.pos..).unwrap_or(&[]);
        self.pos = self.data.len();
        rest
    }
    pub fn bytes(&mut self, n: usize) -> &'a [u8] {
        let start = self.pos.min(self.data.len());
        let end = (start + n).min(self.data.len());
        self.pos = end;
        &self.data[start..end]
    }

    /// A value: mostly "interesting" ones (specials, extremes, start values), else raw bits.
    pub fn f64(&mut self) -> f64 {
        const SPECIAL: [f64; 24] = [
            0.0, -0.0, 1.0, -1.0, 0.5, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN, f64::MIN_POSITIVE,
            1e-300, 5e-324, 1e300, -1e300, 1e-9, 1e-3, 1e5, 211e5, 2.3e3, 1e9, 3.0, -3.0, 1e30,
        ];
        match self.u8() % 4 {
            0 => SPECIAL[self.u8() as usize % SPECIAL.len()],
            1 => f64::from_bits(self.u64()),
            2 => (self.u32() as i32) as f64 / 1000.0,
            _ => {
                // A variable's start value, scaled a little.
                let vars = variables();
                let v = &vars[self.u8() as usize % vars.len()];
                v.start.unwrap_or(0.0) * [1.0, 0.5, 2.0, -1.0][self.u8() as usize % 4]
            }
        }
    }

    /// A value reference: mostly a real one, sometimes anything.
    pub fn vr(&mut self) -> u32 {
        let vars = variables();
        if self.u8() % 8 == 0 { self.u32() } else { vars[self.u8() as usize % vars.len()].vr }
    }

    /// A (vr, value) that is usually legal while stepping: an input or a tunable
    /// parameter, near its start value.
    pub fn plausible(&mut self) -> (u32, f64) {
        let candidates: Vec<_> = variables().iter().filter(|v| v.plausible).collect();
        let v = candidates[self.u8() as usize % candidates.len()];
        let start = v.start.unwrap_or(0.0);
        let scale = if start == 0.0 { v.nominal.unwrap_or(1.0) } else { start };
        let factor = (self.u8() as f64 - 128.0) / 64.0; // -2 .. 2
        (v.vr, if v.has_min { start * (1.0 + factor.abs() / 4.0) } else { scale * factor })
    }

    /// A step size: mostly small and positive, sometimes invalid.
    pub fn step(&mut self) -> f64 {
        match self.u8() % 8 {
            0 => self.f64().clamp(-1.0, 0.05),
            1 => 0.0,
            2 => -1e-3,
            _ => [1e-6, 1e-4, 1e-3, 2.5e-3, 1e-2, 0.05][self.u8() as usize % 6],
        }
    }
}

/// Counts messages; checks that each is well formed. Non-variadic, transmuted to the
/// variadic fmi2CallbackLogger: sound on SysV x86-64 (and AArch64 Linux) because the FMU
/// passes exactly one `const char*` after the "%s" format, in the same register as a fixed
/// argument (see tests/fmi_support/mod.rs).
unsafe extern "C" fn count_messages(
    env: *mut c_void,
    name: *const c_char,
    _status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    assert!(!name.is_null() && !category.is_null() && !format.is_null() && !message.is_null(), "logger got a NULL string");
    assert_eq!(unsafe { CStr::from_ptr(format) }, c"%s", "the FMU always logs through %s");
    let _ = unsafe { CStr::from_ptr(message) }.to_bytes().len();
    if !env.is_null() {
        unsafe { &*(env as *const AtomicUsize) }.fetch_add(1, Ordering::Relaxed);
    }
}

pub fn logger() -> Fmi2CallbackLogger {
    type Plain = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);
    let plain: Plain = count_messages;
    Some(unsafe {
        std::mem::transmute::<Plain, unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, c_int, Fmi2String, Fmi2String, ...)>(plain)
    })
}

fn instantiate(messages: &AtomicUsize, logging_on: bool) -> Fmi2Component {
    let functions = CallbackFunctions {
        logger: logger(),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: messages as *const AtomicUsize as *mut c_void,
    };
    let guid = std::ffi::CString::new(if linear() { guid_of::<LinearModel>() } else { guid_of::<RotaryModel>() }).unwrap();
    let c = fmi2Instantiate(c"fuzz".as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), c"file:///tmp/fuzz".as_ptr(), &functions, 0, logging_on as i32);
    assert!(!c.is_null(), "instantiate with valid arguments");
    c
}

/// Checks the invariants that hold after every call.
fn after_call(c: Fmi2Component, call: &str, status: Status) {
    let phase = phase_of(c).expect("instance alive");
    assert_ne!(status, Status::Fatal, "{call} returned fmi2Fatal: an internal panic was caught");
    assert_ne!(phase, Phase::Fatal, "{call} left the instance Fatal");
    assert!(matches!(status, Status::Ok | Status::Warning | Status::Discard | Status::Error), "{call}: {status:?}");
    if status == Status::Error {
        assert_eq!(phase, Phase::Error, "{call} returned fmi2Error but left the instance in {phase:?}");
    }
    if status == Status::Discard && call == "fmi2DoStep" {
        assert_eq!(phase, Phase::StepFailed);
    }
}

fn output_vrs() -> Vec<u32> {
    variables().iter().filter(|v| v.output).map(|v| v.vr).collect()
}

/// Whether a call is allowed now, so that the harness's own checks do not move the
/// instance to Error by calling in the wrong state.
fn phase_in(c: Fmi2Component, phases: &[Phase]) -> bool {
    phase_of(c).is_some_and(|p| phases.contains(&p))
}

fn check_outputs(c: Fmi2Component) {
    use Phase::*;
    if !phase_in(c, &[InitializationMode, StepComplete, StepFailed, Terminated, Error]) {
        return;
    }
    let vrs = output_vrs();
    let mut values = vec![0.0; vrs.len()];
    if fmi2GetReal(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) == Status::Ok {
        assert!(values.iter().all(|v| v.is_finite()), "outputs returned with fmi2OK are not finite: {values:?}");
    }
}

/// The FMU's current time, from fmi2LastSuccessfulTime when it can be had.
fn time_of(c: Fmi2Component) -> f64 {
    if !phase_in(c, &[Phase::StepComplete, Phase::StepFailed, Phase::Terminated]) {
        return 0.0;
    }
    let mut t = 0.0;
    if fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) == Status::Ok { t } else { 0.0 }
}

/// Round trip of a state through its bytes: must deserialize, to the same bytes.
fn check_round_trip(c: Fmi2Component, state: Fmi2FmuState) -> Option<Vec<u8>> {
    let mut size = 0;
    if fmi2SerializedFMUstateSize(c, state, &mut size) != Status::Ok {
        return None;
    }
    let mut bytes = vec![0u8; size];
    assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr() as *mut c_char, size), Status::Ok);
    fn again<M: JointDescriptor>(bytes: &[u8]) -> Vec<u8> {
        Snapshot::<M>::from_bytes(bytes).unwrap_or_else(|e| panic!("a state this FMU serialized does not deserialize: {e}")).to_bytes()
    }
    let again = if linear() { again::<LinearModel>(&bytes) } else { again::<RotaryModel>(&bytes) };
    assert_eq!(again, bytes, "round trip changes the bytes");
    Some(bytes)
}

const MAX_CALLS: usize = 48;

/// What the call sequences reached, over all executions in this process.
pub struct Stats {
    pub calls: AtomicUsize,
    pub steps_ok: AtomicUsize,
    pub steps_discarded: AtomicUsize,
    pub steps_refused: AtomicUsize,
}

pub static STATS: Stats = Stats {
    calls: AtomicUsize::new(0),
    steps_ok: AtomicUsize::new(0),
    steps_discarded: AtomicUsize::new(0),
    steps_refused: AtomicUsize::new(0),
};

fn count_step(status: Status) {
    let counter = match status {
        Status::Ok => &STATS.steps_ok,
        Status::Discard => &STATS.steps_discarded,
        _ => &STATS.steps_refused,
    };
    counter.fetch_add(1, Ordering::Relaxed);
}

/// A legal call that moves the instance on: Instantiated -> (setup, enter) -> Init ->
/// (exit) -> StepComplete -> (step); from the end states, reset. Returns its status.
fn advance(c: Fmi2Component, input: &mut Input) -> Status {
    match phase_of(c).expect("instance alive") {
        Phase::Instantiated => {
            let tol = [1e-4, 1e-6, 1e-8][input.u8() as usize % 3];
            let status = fmi2SetupExperiment(c, 1, tol, 0.0, 0, 0.0);
            after_call(c, "fmi2SetupExperiment", status);
            if status != Status::Ok {
                return status;
            }
            fmi2EnterInitializationMode(c)
        }
        Phase::InitializationMode => fmi2ExitInitializationMode(c),
        Phase::StepComplete => {
            let status = fmi2DoStep(c, time_of(c), [1e-3, 1e-2][input.u8() as usize % 2], 0);
            count_step(status);
            status
        }
        _ => fmi2Reset(c),
    }
}
const MAX_STATES: usize = 3;

/// (1) Random FMI call sequences with random values, on either FMU's model.
pub fn fmi_calls(data: &[u8]) {
    let mut input = Input::new(data);
    let messages = AtomicUsize::new(0);
    let mode = input.u8();
    select_model(mode & 4 != 0);
    let c = instantiate(&messages, mode % 2 == 0);
    if mode % 4 >= 2 {
        // Start from StepComplete half of the time, so that sequences get somewhere.
        advance(c, &mut input);
        advance(c, &mut input);
    }
    let mut states: Vec<Fmi2FmuState> = Vec::new();
    let mut serialized: Vec<Vec<u8>> = Vec::new();
    let outputs = output_vrs();

    for _ in 0..MAX_CALLS {
        if input.is_empty() {
            break;
        }
        let op = input.u8() % 40;
        STATS.calls.fetch_add(1, Ordering::Relaxed);
        let (call, status): (&str, Status) = match op {
            30..=39 => ("advance", advance(c, &mut input)),
            0 => ("fmi2SetupExperiment", {
                let tol_defined = input.u8() % 2;
                let tol = if input.u8() % 2 == 0 { [1e-4, 1e-6, 1e-8, 1e-10][input.u8() as usize % 4] } else { input.f64() };
                let start = if input.u8() % 3 == 0 { input.f64() } else { 0.0 };
                fmi2SetupExperiment(c, tol_defined as i32, tol, start, (input.u8() % 2) as i32, input.f64())
            }),
            1 => ("fmi2EnterInitializationMode", fmi2EnterInitializationMode(c)),
            2 | 3 => ("fmi2ExitInitializationMode", fmi2ExitInitializationMode(c)),
            4..=8 => ("fmi2DoStep", {
                let now = time_of(c);
                let current = if input.u8() % 8 == 0 { input.f64() } else { now };
                let status = fmi2DoStep(c, current, input.step(), (input.u8() % 2) as i32);
                count_step(status);
                status
            }),
            9..=12 => ("fmi2SetReal", {
                let n = input.u8() as usize % 4;
                let pairs: Vec<(u32, f64)> =
                    (0..n).map(|_| if input.u8() % 4 != 0 { input.plausible() } else { (input.vr(), input.f64()) }).collect();
                let (vrs, values): (Vec<u32>, Vec<f64>) = pairs.into_iter().unzip();
                let (vp, xp) = if input.u8() % 16 == 0 { (null(), null()) } else { (vrs.as_ptr(), values.as_ptr()) };
                fmi2SetReal(c, vp, n, xp)
            }),
            13 | 14 => ("fmi2GetReal", {
                let n = input.u8() as usize % 5;
                let vrs: Vec<u32> = (0..n).map(|_| if input.u8() % 2 == 0 { outputs[input.u8() as usize % outputs.len()] } else { input.vr() }).collect();
                let mut values = vec![0.0; n];
                let status = fmi2GetReal(c, vrs.as_ptr(), n, values.as_mut_ptr());
                if status == Status::Ok {
                    for (vr, v) in vrs.iter().zip(&values) {
                        if outputs.contains(vr) {
                            assert!(v.is_finite(), "output {vr} = {v} returned with fmi2OK");
                        }
                    }
                }
                status
            }),
            15 => ("fmi2SetBoolean", {
                let vr = input.vr();
                let value = input.u32() as i32;
                fmi2SetBoolean(c, &vr, 1, &value)
            }),
            16 => ("fmi2GetBoolean", {
                let vr = input.vr();
                let mut value = 0;
                fmi2GetBoolean(c, &vr, 1, &mut value)
            }),
            17 => ("fmi2SetInteger", {
                let vr = input.vr();
                fmi2SetInteger(c, &vr, (input.u8() % 2) as usize, &0)
            }),
            18 => ("fmi2Terminate", fmi2Terminate(c)),
            19 => ("fmi2Reset", fmi2Reset(c)),
            20 => ("fmi2GetFMUstate", {
                if states.len() < MAX_STATES || input.u8() % 2 == 0 {
                    let mut s = if input.u8() % 2 == 0 { states.pop().unwrap_or(null_mut()) } else { null_mut() };
                    let status = fmi2GetFMUstate(c, &mut s);
                    if !s.is_null() {
                        states.push(s);
                    }
                    if states.len() > MAX_STATES {
                        let mut s = states.remove(0);
                        fmi2FreeFMUstate(c, &mut s);
                    }
                    status
                } else {
                    Status::Ok
                }
            }),
            21 => ("fmi2SetFMUstate", match states.is_empty() {
                true => fmi2SetFMUstate(c, null_mut()),
                false => fmi2SetFMUstate(c, states[input.u8() as usize % states.len()]),
            }),
            22 => ("fmi2FreeFMUstate", {
                let mut s = if states.is_empty() { null_mut() } else { states.swap_remove(input.u8() as usize % states.len()) };
                fmi2FreeFMUstate(c, &mut s)
            }),
            23 => ("fmi2SerializeFMUstate", match states.last() {
                Some(&s) => match check_round_trip(c, s) {
                    Some(bytes) => {
                        serialized.push(bytes);
                        if serialized.len() > MAX_STATES {
                            serialized.remove(0);
                        }
                        Status::Ok
                    }
                    None => Status::Error,
                },
                None => Status::Ok,
            }),
            24 => ("fmi2DeSerializeFMUstate", {
                // A serialized state, maybe mutated, or raw input bytes.
                let mut bytes = match serialized.last() {
                    Some(b) if input.u8() % 4 != 0 => b.clone(),
                    _ => input.bytes(64).to_vec(),
                };
                if !bytes.is_empty() && input.u8() % 2 == 0 {
                    let at = input.u32() as usize % bytes.len();
                    bytes[at] ^= input.u8() | 1;
                }
                let mut s = null_mut();
                let status = fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s);
                if !s.is_null() {
                    states.push(s);
                }
                status
            }),
            25 => ("fmi2GetRealStatus", {
                let mut t = 0.0;
                fmi2GetRealStatus(c, (input.u8() % 5) as c_int, &mut t)
            }),
            26 => ("fmi2GetStatus", {
                let mut st = Status::Ok;
                fmi2GetStatus(c, (input.u8() % 5) as c_int, &mut st)
            }),
            27 => ("fmi2SetDebugLogging", {
                let names = [c"logAll".as_ptr(), c"logEvents".as_ptr(), c"nonsense".as_ptr()];
                fmi2SetDebugLogging(c, (input.u8() % 2) as i32, input.u8() as usize % 4, names.as_ptr())
            }),
            28 => ("fmi2CancelStep", fmi2CancelStep(c)),
            _ => ("fmi2GetBooleanStatus", {
                let mut b = 0;
                fmi2GetBooleanStatus(c, (input.u8() % 5) as c_int, &mut b)
            }),
        };
        after_call(c, call, status);
        if input.u8() % 4 == 0 {
            check_outputs(c);
        }
    }
    for mut s in states {
        assert_eq!(fmi2FreeFMUstate(c, &mut s), Status::Ok);
    }
    fmi2FreeInstance(c);
}

/// A valid serialized state of the current model, made once: the base that state-byte
/// inputs mutate.
pub fn valid_state() -> &'static [u8] {
    static ROTARY: OnceLock<Vec<u8>> = OnceLock::new();
    static LINEAR_STATE: OnceLock<Vec<u8>> = OnceLock::new();
    let cell = if linear() { &LINEAR_STATE } else { &ROTARY };
    cell.get_or_init(|| {
        let messages = AtomicUsize::new(0);
        let c = instantiate(&messages, false);
        let u = 0.4;
        assert_eq!(fmi2SetReal(c, &0, 1, &u), Status::Ok);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-2, 0), Status::Ok);
        let mut s = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), Status::Ok);
        let bytes = check_round_trip(c, s).expect("serializable");
        fmi2FreeFMUstate(c, &mut s);
        fmi2FreeInstance(c);
        bytes
    })
}

/// Byte ranges of the numbers in a JSON text.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = (b[i] == b'-' || b[i].is_ascii_digit()) && (i == 0 || matches!(b[i - 1], b':' | b',' | b'['));
        if starts {
            let j = (i + 1..b.len()).find(|&j| !matches!(b[j], b'0'..=b'9' | b'.' | b'e' | b'E' | b'+' | b'-')).unwrap_or(b.len());
            spans.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    spans
}

/// (2) Bytes through the state deserializer: raw, as a checksummed payload (so that the
/// JSON and consistency checks are reached), or as a mutated valid state. A state that
/// is accepted is restored and stepped.
/// Returns whether the state was accepted (for the test driver's statistics).
pub fn state_bytes(data: &[u8]) -> bool {
    let mut input = Input::new(data);
    select_model(data.len() % 2 == 1);
    let bytes: Vec<u8> = match input.u8() % 5 {
        0 => input.rest().to_vec(),
        1 => waterjoint::fmi::saved_state::frame_state(STATE_FORMAT_VERSION, input.rest()),
        2 => {
            // Replace numbers of a valid payload by other numbers: well-formed JSON with
            // values anywhere, which reaches the consistency checks and the integrator.
            let valid = valid_state();
            let mut text = String::from_utf8(valid[20..valid.len() - 8].to_vec()).expect("JSON payload");
            for _ in 0..=input.u8() % 4 {
                let numbers = number_spans(&text);
                let (a, b) = numbers[input.u32() as usize % numbers.len()];
                let x = input.f64();
                let replacement = match input.u8() % 4 {
                    0 => format!("{x:e}"),
                    1 => format!("{x}"),
                    2 => ["1e400", "-1e400", "-0", "1e-400", "18446744073709551616", "-1", "0.0", "null"][input.u8() as usize % 8].to_string(),
                    _ => format!("{}", input.u32()),
                };
                text.replace_range(a..b, &replacement);
            }
            waterjoint::fmi::saved_state::frame_state(STATE_FORMAT_VERSION, text.as_bytes())
        }
        _ => {
            // Splice the input into the payload of a valid state and fix the frame.
            let valid = valid_state();
            let payload = &valid[20..valid.len() - 8];
            let at = input.u32() as usize % (payload.len() + 1);
            let cut = input.u8() as usize % 16;
            let mut p = payload[..at].to_vec();
            p.extend_from_slice(input.rest());
            p.extend_from_slice(payload.get(at + cut..).unwrap_or(&[]));
            waterjoint::fmi::saved_state::frame_state(STATE_FORMAT_VERSION, &p)
        }
    };
    let messages = AtomicUsize::new(0);
    let c = instantiate(&messages, false);
    let mut s = null_mut();
    let status = fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s);
    after_call(c, "fmi2DeSerializeFMUstate", status);
    match status {
        Status::Ok => {
            assert!(!s.is_null());
            check_round_trip(c, s).expect("an accepted state serializes");
            let restored = fmi2SetFMUstate(c, s);
            after_call(c, "fmi2SetFMUstate", restored);
            for _ in 0..3 {
                let st = fmi2DoStep(c, time_of(c), 1e-3, 0);
                after_call(c, "fmi2DoStep", st);
                check_outputs(c);
                if st != Status::Ok {
                    break;
                }
            }
            assert_eq!(fmi2FreeFMUstate(c, &mut s), Status::Ok);
        }
        _ => {
            assert!(s.is_null(), "a rejected state must not be returned");
            assert!(messages.load(Ordering::Relaxed) > 0, "a rejected state is reported");
        }
    }
    fmi2FreeInstance(c);
    status == Status::Ok
}

/// A RAM-backed directory for the CSV files if there is one.
fn scratch_dir() -> std::path::PathBuf {
    let shm = std::path::Path::new("/dev/shm");
    if shm.is_dir() { shm.to_path_buf() } else { std::env::temp_dir() }
}

thread_local! {
    static CSV_PATH: std::path::PathBuf = scratch_dir().join(format!(
        "waterjoint-fuzz-{}-{:?}.csv",
        std::process::id(),
        std::thread::current().id()
    ));
}

/// Removes this thread's temporary CSV file.
pub fn csv_cleanup() {
    CSV_PATH.with(|path| {
        let _ = std::fs::remove_file(path);
    });
}

/// (3) Bytes as the CLI's CSV input file.
pub fn csv_input(data: &[u8]) {
    use waterjoint::simulate::INPUT_REQUIRED;
    use waterjoint::table::Table;
    CSV_PATH.with(|path| {
        std::fs::write(path, data).expect("write the temporary CSV");
        match Table::read(path, INPUT_REQUIRED, RotaryModel::INPUT_COLUMNS) {
            Ok(table) => {
                assert_eq!(table.columns.first().map(String::as_str), Some("time"));
                assert!(!table.rows.is_empty());
                for row in &table.rows {
                    assert_eq!(row.len(), table.columns.len());
                    assert!(row.iter().all(|v| v.is_finite()));
                }
                assert!(table.rows.windows(2).all(|w| w[0][0] < w[1][0]), "time strictly increasing");
            }
            Err(e) => {
                assert!(!e.message.is_empty());
                let _ = e.to_string();
            }
        }
    });
}
