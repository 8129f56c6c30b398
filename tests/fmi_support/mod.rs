//! Shared helpers of the in-process FMI tests (fmi_misuse, fmi_threads, fmi_memory,
//! fmi_fuzz): an instance driven through the exported `extern "C"` functions of the
//! rlib, with a logger that collects every message through componentEnvironment.
#![allow(dead_code)] // each test binary uses its own subset

use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;
use waterjoint::fmi::exports::*;
use waterjoint::fmi::state_machine::Phase;
use std::cell::Cell;
use waterjoint::fmi::types::*;
use waterjoint::fmi::guid_of;
use waterjoint::joints::JointDescriptor;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::RotaryModel;
use waterjoint::variables::Causality;

/// The FMU a test thread drives: WaterJoint (rotary) unless it selects WaterLinearJoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Model {
    Rotary,
    Linear,
}

thread_local! {
    static MODEL: Cell<Model> = const { Cell::new(Model::Rotary) };
}

/// Selects the model this thread's `Fmu::new`, `vr` and `guid` use.
pub fn use_model(model: Model) {
    MODEL.with(|m| m.set(model));
}

pub fn model() -> Model {
    MODEL.with(Cell::get)
}

/// The current model's GUID.
pub fn guid() -> &'static str {
    match model() {
        Model::Rotary => guid_of::<RotaryModel>(),
        Model::Linear => guid_of::<LinearModel>(),
    }
}

/// A rotary variable's name in the current model: the linear joint's counterpart where
/// the physics is the same (position, speed, external force, a tunable load force).
pub fn name(rotary: &str) -> &str {
    if model() == Model::Rotary {
        return rotary;
    }
    match rotary {
        "theta" => "x",
        "omega" => "v",
        "theta_0" => "x_0",
        "omega_0" => "v_0",
        "theta_in" => "x_in",
        "omega_in" => "v_in",
        "tau_ext" => "F_ext",
        "tau_hyd" => "F_hyd",
        "tau_fric" => "F_fric",
        "load.M_x" => "load.F_offset",
        other => other,
    }
}

/// A text with the rotary names replaced by the current model's (whole names only).
pub fn localize(text: &str) -> String {
    let is_name = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '.';
    let mut out = String::new();
    let mut word = String::new();
    for c in text.chars().chain(std::iter::once('\0')) {
        if is_name(c) {
            word.push(c);
            continue;
        }
        out.push_str(name(&word));
        word.clear();
        if c != '\0' {
            out.push(c);
        }
    }
    out
}

fn start_of<M: JointDescriptor>(name: &str) -> f64 {
    M::table().iter().find(|v| v.name == name).and_then(|v| v.start).unwrap_or_else(|| panic!("no start value of {name}"))
}

/// The start value of a variable of the current model, by its rotary name.
pub fn start(rotary: &str) -> f64 {
    match model() {
        Model::Rotary => start_of::<RotaryModel>(rotary),
        Model::Linear => start_of::<LinearModel>(name(rotary)),
    }
}

fn names_and_vrs<M: JointDescriptor>(outputs_only: bool) -> Vec<(String, u32)> {
    M::table().iter().filter(|v| !outputs_only || v.causality == Causality::Output).map(|v| (v.name.clone(), v.vr)).collect()
}

fn table(outputs_only: bool) -> Vec<(String, u32)> {
    match model() {
        Model::Rotary => names_and_vrs::<RotaryModel>(outputs_only),
        Model::Linear => names_and_vrs::<LinearModel>(outputs_only),
    }
}

/// One message the FMU sent to the logger.
#[derive(Debug, Clone)]
pub struct Msg {
    pub instance: String,
    pub status: c_int,
    pub category: String,
    pub text: String,
}

/// Where the logger puts messages; componentEnvironment points to one of these.
#[derive(Default)]
pub struct Sink {
    pub msgs: Mutex<Vec<Msg>>,
}

unsafe fn text(p: *const c_char) -> String {
    if p.is_null() { "<NULL>".into() } else { unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned() }
}

/// The logger, written as a non-variadic function because stable Rust cannot define a
/// C-variadic one. It is transmuted to `fmi2CallbackLogger` (variadic) below.
///
/// Why that is sound here: the FMU always calls the logger with exactly one variadic
/// argument, a `const char*`, after the format "%s" (see `instance::log_raw`). On the
/// System V x86-64 ABI (Linux), variadic and fixed integer/pointer arguments are passed
/// identically, in rdi, rsi, edx, rcx, r8, r9 in order; the only difference is that a
/// variadic caller also sets AL to the number of vector registers used, which a
/// non-variadic callee ignores. So this function receives (env, instanceName, status,
/// category, format, message) exactly as a variadic `(env, name, status, category, fmt, ...)`
/// would read them. (The same holds on AArch64 Linux; it would NOT hold on Apple arm64,
/// where variadic arguments go on the stack, hence the target guard on `logger_fn`.)
unsafe extern "C" fn collect(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    let sink = unsafe { &*(env as *const Sink) };
    let format = unsafe { text(format) };
    // Any other format would mean more (or other) variadic arguments than we read.
    let body = if format == "%s" { unsafe { text(message) } } else { format!("<unexpected format {format:?}>") };
    let msg = Msg { instance: unsafe { text(instance_name) }, status, category: unsafe { text(category) }, text: body };
    sink.msgs.lock().unwrap_or_else(|e| e.into_inner()).push(msg);
}

#[cfg(not(any(all(target_arch = "x86_64", not(windows)), all(target_arch = "aarch64", target_os = "linux"))))]
compile_error!("the non-variadic test logger matches the variadic fmi2CallbackLogger only on SysV x86-64 / AArch64 Linux");

pub fn logger_fn() -> Fmi2CallbackLogger {
    type Plain = unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);
    let plain: Plain = collect;
    // SAFETY: see `collect`: same calling convention for the arguments the FMU passes.
    Some(unsafe {
        std::mem::transmute::<Plain, unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, c_int, Fmi2String, Fmi2String, ...)>(
            plain,
        )
    })
}

/// Callbacks whose componentEnvironment is `sink`.
pub fn callbacks(sink: &Sink) -> CallbackFunctions {
    CallbackFunctions {
        logger: logger_fn(),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink as *const Sink as *mut c_void,
    }
}

/// The value reference of a variable of the current model, by its rotary name ([`name`]).
pub fn vr(rotary: &str) -> u32 {
    let wanted = name(rotary);
    table(false).into_iter().find(|v| v.0 == wanted).unwrap_or_else(|| panic!("no variable {wanted} in {:?}", model())).1
}

/// Real value references of all outputs.
pub fn output_vrs() -> Vec<u32> {
    table(true).into_iter().map(|v| v.1).collect()
}

pub const RESOURCES: &std::ffi::CStr = c"file:///tmp/waterjoint-test/resources";

/// An instance with its own log sink, freed on drop.
pub struct Fmu {
    pub sink: Box<Sink>,
    pub c: Fmi2Component,
}

// The component is only a handle: instances share nothing, and a test moves one to
// another thread only to use it there exclusively.
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn new(name: &str) -> Fmu {
        let sink = Box::new(Sink::default());
        let functions = callbacks(&sink);
        let name = std::ffi::CString::new(name).unwrap();
        let guid = std::ffi::CString::new(guid()).unwrap();
        let c = fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), RESOURCES.as_ptr(), &functions, 0, 0);
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", sink.msgs.lock().unwrap());
        Fmu { sink, c }
    }

    pub fn logs(&self) -> Vec<Msg> {
        self.sink.msgs.lock().unwrap().clone()
    }

    pub fn clear_logs(&self) {
        self.sink.msgs.lock().unwrap().clear();
    }

    /// The first logged message containing every one of `parts`.
    pub fn find_log(&self, parts: &[&str]) -> Option<Msg> {
        self.logs().into_iter().find(|m| parts.iter().all(|p| m.text.contains(p)))
    }

    pub fn phase(&self) -> Option<Phase> {
        phase_of(self.c)
    }

    pub fn setup(&mut self, tolerance: Option<f64>, start: f64) -> Status {
        fmi2SetupExperiment(self.c, tolerance.is_some() as i32, tolerance.unwrap_or(0.0), start, 0, 0.0)
    }

    pub fn enter(&mut self) -> Status {
        fmi2EnterInitializationMode(self.c)
    }

    pub fn exit(&mut self) -> Status {
        fmi2ExitInitializationMode(self.c)
    }

    /// setup (start 0, default tolerance), enter and exit initialisation mode, asserting OK.
    pub fn initialize(&mut self) {
        assert_eq!(self.setup(None, 0.0), Status::Ok);
        assert_eq!(self.enter(), Status::Ok);
        assert_eq!(self.exit(), Status::Ok, "{:?}", self.logs());
    }

    pub fn step(&mut self, t: f64, h: f64) -> Status {
        fmi2DoStep(self.c, t, h, FMI2_FALSE)
    }

    pub fn set_real(&mut self, pairs: &[(u32, f64)]) -> Status {
        let (vrs, vals): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
        fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
    }

    pub fn set(&mut self, name: &str, value: f64) -> Status {
        self.set_real(&[(vr(name), value)])
    }

    pub fn get_real(&mut self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let status = fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr());
        (status, out)
    }

    pub fn get(&mut self, name: &str) -> f64 {
        let (status, v) = self.get_real(&[vr(name)]);
        assert_eq!(status, Status::Ok, "GetReal {name}: {:?}", self.logs());
        v[0]
    }

    pub fn outputs(&mut self) -> Vec<f64> {
        let (status, v) = self.get_real(&output_vrs());
        assert_eq!(status, Status::Ok, "GetReal outputs: {:?}", self.logs());
        v
    }

    pub fn last_successful_time(&mut self) -> (Status, f64) {
        let mut t = f64::NAN;
        let status = fmi2GetRealStatus(self.c, FMI2_LAST_SUCCESSFUL_TIME, &mut t);
        (status, t)
    }

    pub fn get_state(&mut self) -> Fmi2FmuState {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(self.c, &mut s), Status::Ok, "{:?}", self.logs());
        s
    }

    pub fn free_state(&mut self, mut s: Fmi2FmuState) {
        assert_eq!(fmi2FreeFMUstate(self.c, &mut s), Status::Ok);
        assert!(s.is_null());
    }

    pub fn serialize(&mut self, s: Fmi2FmuState) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(self.c, s, &mut size), Status::Ok);
        let mut bytes = vec![0u8; size];
        assert_eq!(fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr() as *mut c_char, size), Status::Ok);
        bytes
    }

    /// Deserializes into a new FMU state; the status and the state (NULL on failure).
    pub fn deserialize(&mut self, bytes: &[u8]) -> (Status, Fmi2FmuState) {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        let status = fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s);
        (status, s)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        fmi2FreeInstance(self.c);
    }
}

/// Bit patterns, for bit-identical comparisons (NaN-safe).
pub fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// A small deterministic PRNG (SplitMix64), so that runs repeat exactly.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, n).
    pub fn below(&mut self, n: u64) -> u64 {
        self.next_u64() % n.max(1)
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next_u64() as u8).collect()
    }
}
