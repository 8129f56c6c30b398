//! The FMI 3.0 C entry points (Co-Simulation and Model Exchange) over the same instances as
//! FMI 2.0's: each checks its pointers and counts, then runs through `exports::serve` (its
//! call's mask, the panic barrier) the instance's safe code. One library exports both
//! standards' symbols; an instance answers only its own standard's calls.

#![allow(non_snake_case)] // the FMI function names are fixed by the standard
#![allow(clippy::not_unsafe_ptr_arg_deref)] // as in exports.rs: pointers checked before use
#![allow(clippy::too_many_arguments)] // the signatures are the standard's

use super::exports::{dispatch_by_magic, fmu_state, on_instance, serve, slice, slice_mut, string};
use super::instance::{CoSimulationOptions, Instance};
use super::logging::{log_raw3, Callback};
use super::served::{instantiate, served};
use super::state_machine::Standard;
use super::state_machine3::{Call3, Fmi3Type};
use super::types::Status;
use super::types3::*;
use crate::joints::continuous::AsContinuous;
use crate::joints::JointDescriptor;
use std::ffi::{c_char, c_void, CStr};
use std::panic::catch_unwind;

const VERSION: &CStr = c"3.0";

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

/// Both instantiation calls: checks, the joint of the token, the interface's options.
fn instantiate3(
    call: &str,
    instance_name: Fmi3String,
    token: Fmi3String,
    logging_on: bool,
    environment: Fmi3InstanceEnvironment,
    logger: Fmi3LogMessageCallback,
    model_exchange: bool,
    options: CoSimulationOptions,
) -> Fmi3Instance {
    let result = catch_unwind(|| {
        let refuse = |message: String| {
            log_raw3(logger, environment, Status::Error, "logStatusError", &format!("{call}: {message}"));
            std::ptr::null_mut()
        };
        let name = unsafe { string(instance_name) }.unwrap_or_default();
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        let Some(token) = (unsafe { string(token) }) else {
            return refuse(format!("instantiationToken is NULL; this library's models have the tokens {}", served(Standard::Fmi3)));
        };
        // resourcePath is not needed: the presets in resources/ are for the importer.
        let c = instantiate(&token, name, Callback::Fmi3(logger), environment, logging_on, None)
            .unwrap_or_else(|| refuse(format!("instantiationToken {token:?} does not match this FMU's (this library's models: {})", served(Standard::Fmi3))));
        if !c.is_null() {
            fn configure<M: JointDescriptor>(c: Fmi3Instance, (model_exchange, options): (bool, CoSimulationOptions), _: impl FnOnce(())) {
                // SAFETY: just created by instantiate as this joint's instance.
                let instance = unsafe { &mut *(c as *mut Instance<M>) };
                if model_exchange {
                    instance.set_model_exchange();
                }
                instance.co_simulation = options;
            }
            crate::each_joint!(dispatch_by_magic!(c, (model_exchange, options), configure, (), |_unused| ()))
        }
        c
    });
    result.unwrap_or_else(|_| {
        let _ = catch_unwind(|| log_raw3(logger, environment, Status::Fatal, "logStatusFatal", &format!("{call}: internal error (panic)")));
        std::ptr::null_mut()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange(
    instance_name: Fmi3String,
    token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    logger: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    instantiate3("fmi3InstantiateModelExchange", instance_name, token, logging_on, environment, logger, true, CoSimulationOptions::default())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: Fmi3String,
    token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    _n_required_intermediate_variables: usize,
    environment: Fmi3InstanceEnvironment,
    logger: Fmi3LogMessageCallback,
    // providesIntermediateUpdate is false: the callback is never called
    _intermediate_update: *const c_void,
) -> Fmi3Instance {
    let options = CoSimulationOptions { event_mode_used, early_return_allowed };
    instantiate3("fmi3InstantiateCoSimulation", instance_name, token, logging_on, environment, logger, false, options)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: Fmi3String,
    _token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    logger: Fmi3LogMessageCallback,
    _clock_update: *const c_void,
    _lock_preemption: *const c_void,
    _unlock_preemption: *const c_void,
) -> Fmi3Instance {
    let _ = catch_unwind(|| {
        log_raw3(logger, environment, Status::Error, "logStatusError", "fmi3InstantiateScheduledExecution: the FMUs do not support Scheduled Execution")
    });
    std::ptr::null_mut()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
    // the same instances as FMI 2.0's: freed the same way
    super::exports::fmi2FreeInstance(c)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetDebugLogging(c: Fmi3Instance, logging_on: Fmi3Boolean, n: usize, categories: *const Fmi3String) -> Status {
    on_instance!(c, Call3::SetDebugLogging, |inst| {
        let Some(ptrs) = (unsafe { slice(categories, n) }) else {
            return inst.fail("categories is NULL with nCategories > 0");
        };
        let mut names = Vec::with_capacity(n);
        for &p in ptrs {
            match unsafe { string(p) } {
                Some(s) => names.push(s),
                None => return inst.fail("a category name is NULL"),
            }
        }
        inst.set_debug_logging(logging_on, &names)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    c: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Status {
    on_instance!(c, Call3::EnterInitializationMode, |inst| {
        inst.enter_initialization_mode3(tolerance_defined.then_some(tolerance), start_time, stop_time_defined.then_some(stop_time))
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Status {
    on_instance!(c, Call3::ExitInitializationMode, |inst| inst.exit_initialization_mode3())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Status {
    on_instance!(c, Call3::EnterEventMode, |inst| inst.enter_event_mode3())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(c: Fmi3Instance) -> Status {
    on_instance!(c, Call3::Terminate, |inst| inst.terminate())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(c: Fmi3Instance) -> Status {
    on_instance!(c, Call3::Reset, |inst| {
        let options = inst.co_simulation;
        let status = inst.reset();
        inst.co_simulation = options;
        status
    })
}

/// The typed get/set calls: both arrays checked (scalars only: nValues = nValueReferences),
/// then `$body` on the slices.
macro_rules! values_call3 {
    ($c:expr, $call:expr, $vr:expr, $n:expr, $values:expr, $n_values:expr, |$inst:ident, $vrs:pat_param, $vals:pat_param| $body:expr) => {{
        let (vr, n, values, n_values) = ($vr, $n, $values, $n_values);
        on_instance!($c, $call, |$inst| {
            if n_values != n {
                return $inst.fail(format!("nValues = {n_values} differs from nValueReferences = {n}: every variable is a scalar"));
            }
            match unsafe { (slice(vr, n), slice_mut(values, n)) } {
                (Some($vrs), Some($vals)) => $body,
                _ => $inst.fail("valueReferences or values is NULL with nValueReferences > 0"),
            }
        })
    }};
}

/// fmi3Get<T>/fmi3Set<T> of the types the FMUs have variables of.
macro_rules! typed_access {
    ($get:ident, $set:ident, $type:ident, $t:ty, $get_body:ident, $set_body:ident) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $get(c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, values: *mut $t, n_values: usize) -> Status {
            values_call3!(c, Call3::Get(Fmi3Type::$type), vr, n, values, n_values, |inst, vrs, vals| inst.$get_body(vrs, vals))
        }

        #[unsafe(no_mangle)]
        pub extern "C" fn $set(c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, values: *const $t, n_values: usize) -> Status {
            values_call3!(c, Call3::Set(Fmi3Type::$type), vr, n, values as *mut $t, n_values, |inst, vrs, vals| inst.$set_body(vrs, vals))
        }
    };
}

typed_access!(fmi3GetFloat64, fmi3SetFloat64, Float64, f64, get_float64, set_float64);
typed_access!(fmi3GetInt32, fmi3SetInt32, Int32, i32, get_int32, set_int32);
typed_access!(fmi3GetInt64, fmi3SetInt64, Int64, i64, get_int64, set_int64);
typed_access!(fmi3GetBoolean, fmi3SetBoolean, Boolean, Fmi3BooleanValue, get_boolean3, set_boolean3);

/// fmi3Get<T>/fmi3Set<T> of the types the FMUs have no variables of: every reference is refused.
macro_rules! no_variables {
    ($get:ident, $set:ident, $type:ident, $t:ty) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $get(c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, values: *mut $t, n_values: usize) -> Status {
            values_call3!(c, Call3::Get(Fmi3Type::$type), vr, n, values, n_values, |inst, vrs, _| inst.no_variables_of_type(stringify!($type), vrs))
        }

        #[unsafe(no_mangle)]
        pub extern "C" fn $set(c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, values: *const $t, n_values: usize) -> Status {
            values_call3!(c, Call3::Set(Fmi3Type::$type), vr, n, values as *mut $t, n_values, |inst, vrs, _| inst.no_variables_of_type(stringify!($type), vrs))
        }
    };
}

no_variables!(fmi3GetFloat32, fmi3SetFloat32, Float32, f32);
no_variables!(fmi3GetInt8, fmi3SetInt8, Int8, i8);
no_variables!(fmi3GetUInt8, fmi3SetUInt8, UInt8, u8);
no_variables!(fmi3GetInt16, fmi3SetInt16, Int16, i16);
no_variables!(fmi3GetUInt16, fmi3SetUInt16, UInt16, u16);
no_variables!(fmi3GetUInt32, fmi3SetUInt32, UInt32, u32);
no_variables!(fmi3GetUInt64, fmi3SetUInt64, UInt64, u64);
no_variables!(fmi3GetString, fmi3SetString, String, Fmi3String);

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetBinary(c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, _sizes: *mut usize, values: *mut *const u8, n_values: usize) -> Status {
    values_call3!(c, Call3::Get(Fmi3Type::Binary), vr, n, values, n_values, |inst, vrs, _| inst.no_variables_of_type("Binary", vrs))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetBinary(c: Fmi3Instance, vr: *const Fmi3ValueReference, n: usize, _sizes: *const usize, values: *const *const u8, n_values: usize) -> Status {
    values_call3!(c, Call3::Set(Fmi3Type::Binary), vr, n, values as *mut *const u8, n_values, |inst, vrs, _| inst.no_variables_of_type("Binary", vrs))
}

/// A call of clocks or configuration, which the FMUs do not have.
fn no_such_feature(c: Fmi3Instance, call: Call3, why: &'static str) -> Status {
    on_instance!(c, call, |inst| inst.unsupported(why))
}

const NO_CLOCKS: &str = "the FMUs have no clocks";

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetClock(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _values: *mut bool) -> Status {
    no_such_feature(c, Call3::Get(Fmi3Type::Clock), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetClock(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _values: *const bool) -> Status {
    no_such_feature(c, Call3::Set(Fmi3Type::Clock), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetIntervalDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _intervals: *mut f64, _qualifiers: *mut i32) -> Status {
    no_such_feature(c, Call3::Clock("fmi3GetIntervalDecimal"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetIntervalFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut i32) -> Status {
    no_such_feature(c, Call3::Clock("fmi3GetIntervalFraction"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetShiftDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _shifts: *mut f64) -> Status {
    no_such_feature(c, Call3::Clock("fmi3GetShiftDecimal"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetShiftFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _counters: *mut u64, _resolutions: *mut u64) -> Status {
    no_such_feature(c, Call3::Clock("fmi3GetShiftFraction"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetIntervalDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _intervals: *const f64) -> Status {
    no_such_feature(c, Call3::Clock("fmi3SetIntervalDecimal"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetIntervalFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _counters: *const u64, _resolutions: *const u64) -> Status {
    no_such_feature(c, Call3::Clock("fmi3SetIntervalFraction"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetShiftDecimal(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _shifts: *const f64) -> Status {
    no_such_feature(c, Call3::Clock("fmi3SetShiftDecimal"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetShiftFraction(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _counters: *const u64, _resolutions: *const u64) -> Status {
    no_such_feature(c, Call3::Clock("fmi3SetShiftFraction"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EvaluateDiscreteStates(c: Fmi3Instance) -> Status {
    no_such_feature(c, Call3::Clock("fmi3EvaluateDiscreteStates"), NO_CLOCKS)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ActivateModelPartition(c: Fmi3Instance, _clock: Fmi3ValueReference, _time: f64) -> Status {
    no_such_feature(c, Call3::Clock("fmi3ActivateModelPartition"), "the FMUs do not support Scheduled Execution")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterConfigurationMode(c: Fmi3Instance) -> Status {
    no_such_feature(c, Call3::EnterConfigurationMode, "the FMUs have no structural parameters")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitConfigurationMode(c: Fmi3Instance) -> Status {
    no_such_feature(c, Call3::ExitConfigurationMode, "the FMUs have no structural parameters")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetNumberOfVariableDependencies(c: Fmi3Instance, _vr: Fmi3ValueReference, _n: *mut usize) -> Status {
    no_such_feature(c, Call3::GetNumberOfVariableDependencies, "the dependencies are in modelDescription.xml's ModelStructure")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVariableDependencies(
    c: Fmi3Instance,
    _dependent: Fmi3ValueReference,
    _element_indices_of_dependent: *mut usize,
    _independents: *mut Fmi3ValueReference,
    _element_indices_of_independents: *mut usize,
    _kinds: *mut i32,
    _n: usize,
) -> Status {
    no_such_feature(c, Call3::GetVariableDependencies, "the dependencies are in modelDescription.xml's ModelStructure")
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetFMUState(c: Fmi3Instance, state: *mut *mut c_void) -> Status {
    on_instance!(c, Call3::GetFmuState, |inst| fmu_state::get(inst, state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetFMUState(c: Fmi3Instance, state: *mut c_void) -> Status {
    on_instance!(c, Call3::SetFmuState, |inst| fmu_state::set(inst, state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3FreeFMUState(c: Fmi3Instance, state: *mut *mut c_void) -> Status {
    on_instance!(c, Call3::FreeFmuState, |inst| fmu_state::free(inst, state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SerializedFMUStateSize(c: Fmi3Instance, state: *mut c_void, size: *mut usize) -> Status {
    on_instance!(c, Call3::SerializedFmuStateSize, |inst| fmu_state::size(inst, state, size))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SerializeFMUState(c: Fmi3Instance, state: *mut c_void, bytes: *mut u8, size: usize) -> Status {
    on_instance!(c, Call3::SerializeFmuState, |inst| fmu_state::serialize(inst, state, bytes, size))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3DeserializeFMUState(c: Fmi3Instance, bytes: *const u8, size: usize, state: *mut *mut c_void) -> Status {
    on_instance!(c, Call3::DeserializeFmuState, |inst| fmu_state::deserialize(inst, bytes, size, state))
}

/// fmi3GetDirectionalDerivative (`adjoint` false) and fmi3GetAdjointDerivative: the four
/// arrays checked (nSeed = nKnowns and nSensitivity = nUnknowns for the directional
/// derivative, the other way round for the adjoint), then the instance's.
fn derivative_call(
    c: Fmi3Instance,
    adjoint: bool,
    (unknowns, n_unknowns): (*const Fmi3ValueReference, usize),
    (knowns, n_knowns): (*const Fmi3ValueReference, usize),
    (seed, n_seed): (*const f64, usize),
    (sensitivity, n_sensitivity): (*mut f64, usize),
) -> Status {
    let call = if adjoint { Call3::GetAdjointDerivative } else { Call3::GetDirectionalDerivative };
    on_instance!(c, call, |inst| {
        let (seed_expected, sensitivity_expected) = if adjoint { (n_unknowns, n_knowns) } else { (n_knowns, n_unknowns) };
        if n_seed != seed_expected || n_sensitivity != sensitivity_expected {
            return inst.fail(format!("nSeed = {n_seed} and nSensitivity = {n_sensitivity}; expected {seed_expected} and {sensitivity_expected}"));
        }
        match unsafe { (slice(unknowns, n_unknowns), slice(knowns, n_knowns), slice(seed, n_seed), slice_mut(sensitivity, n_sensitivity)) } {
            (Some(u), Some(k), Some(s), Some(out)) if adjoint => inst.adjoint_derivative(u, k, s, out),
            (Some(u), Some(k), Some(s), Some(out)) => inst.directional_derivative(u, k, s, out),
            _ => inst.fail("unknowns, knowns, seed or sensitivity is NULL with a count > 0"),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetDirectionalDerivative(
    c: Fmi3Instance,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status {
    derivative_call(c, false, (unknowns, n_unknowns), (knowns, n_knowns), (seed, n_seed), (sensitivity, n_sensitivity))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetAdjointDerivative(
    c: Fmi3Instance,
    unknowns: *const Fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const Fmi3ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status {
    derivative_call(c, true, (unknowns, n_unknowns), (knowns, n_knowns), (seed, n_seed), (sensitivity, n_sensitivity))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3UpdateDiscreteStates(
    c: Fmi3Instance,
    discrete_states_need_update: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    nominals_changed: *mut Fmi3Boolean,
    values_changed: *mut Fmi3Boolean,
    next_event_time_defined: *mut Fmi3Boolean,
    next_event_time: *mut f64,
) -> Status {
    on_instance!(c, Call3::UpdateDiscreteStates, |inst| {
        let outputs = [discrete_states_need_update, terminate_simulation, nominals_changed, values_changed, next_event_time_defined];
        if outputs.iter().any(|p| p.is_null()) || next_event_time.is_null() {
            return inst.fail("an output argument is NULL");
        }
        let (status, info) = inst.update_discrete_states();
        let flags = [info.new_discrete_states_needed, info.terminate_simulation, info.nominals_of_continuous_states_changed, info.values_of_continuous_states_changed, info.next_event_time_defined];
        // SAFETY: non-NULL, the importer's outputs.
        unsafe {
            for (out, flag) in outputs.into_iter().zip(flags) {
                *out = flag != 0;
            }
            *next_event_time = info.next_event_time;
        }
        status
    })
}

// ---- Model Exchange ----

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Status {
    on_instance!(c, Call3::EnterContinuousTimeMode, |inst| inst.enter_continuous_time_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3CompletedIntegratorStep(c: Fmi3Instance, no_set_prior: Fmi3Boolean, enter_event_mode: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean) -> Status {
    on_instance!(c, Call3::CompletedIntegratorStep, |inst| {
        if enter_event_mode.is_null() || terminate.is_null() {
            return inst.fail("enterEventMode or terminateSimulation is NULL");
        }
        let (status, event, stop) = inst.completed_integrator_step(no_set_prior);
        // SAFETY: non-NULL, the importer's two fmi3Booleans.
        unsafe {
            *enter_event_mode = event;
            *terminate = stop;
        }
        status
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetTime(c: Fmi3Instance, time: f64) -> Status {
    on_instance!(c, Call3::SetTime, |inst| inst.set_time(time))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetContinuousStates(c: Fmi3Instance, x: *const f64, nx: usize) -> Status {
    on_instance!(c, Call3::SetContinuousStates, |inst| match unsafe { slice(x, nx) } {
        Some(x) => inst.set_continuous_states(x),
        None => inst.fail("continuousStates is NULL with nContinuousStates > 0"),
    })
}

/// The ME inquiries that fill an array of n values.
macro_rules! me_array_getter3 {
    ($name:ident, $call:expr, $method:ident, $what:literal) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(c: Fmi3Instance, out: *mut f64, n: usize) -> Status {
            on_instance!(c, $call, |inst| match unsafe { slice_mut(out, n) } {
                Some(out) => inst.$method(out),
                None => inst.fail(concat!($what, " is NULL with a count > 0")),
            })
        }
    };
}

me_array_getter3!(fmi3GetContinuousStateDerivatives, Call3::GetContinuousStateDerivatives, get_derivatives, "derivatives");
me_array_getter3!(fmi3GetEventIndicators, Call3::GetEventIndicators, get_event_indicators, "eventIndicators");
me_array_getter3!(fmi3GetContinuousStates, Call3::GetContinuousStates, get_continuous_states, "continuousStates");
me_array_getter3!(fmi3GetNominalsOfContinuousStates, Call3::GetNominalsOfContinuousStates, get_nominals, "nominals");

/// The number of states or indicators of the instance's joint.
fn count_of(c: Fmi3Instance, call: Call3, out: *mut usize, count: fn(&crate::joints::continuous::Layout) -> usize) -> Status {
    fn layout_of<M: JointDescriptor>(_: &Instance<M>) -> &'static crate::joints::continuous::Layout {
        <M::Running as AsContinuous>::LAYOUT
    }
    on_instance!(c, call, |inst| {
        if out.is_null() {
            return inst.fail("the count pointer is NULL");
        }
        // SAFETY: non-NULL, the importer's size_t.
        unsafe { *out = count(layout_of(inst)) };
        Status::Ok
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetNumberOfEventIndicators(c: Fmi3Instance, n: *mut usize) -> Status {
    count_of(c, Call3::GetNumberOfEventIndicators, n, |layout| layout.indicators())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetNumberOfContinuousStates(c: Fmi3Instance, n: *mut usize) -> Status {
    count_of(c, Call3::GetNumberOfContinuousStates, n, |layout| layout.states.len())
}

// ---- Co-Simulation ----

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterStepMode(c: Fmi3Instance) -> Status {
    on_instance!(c, Call3::EnterStepMode, |inst| inst.enter_step_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetOutputDerivatives(c: Fmi3Instance, _vr: *const Fmi3ValueReference, _n: usize, _orders: *const i32, _values: *mut f64, _n_values: usize) -> Status {
    on_instance!(c, Call3::GetOutputDerivatives, |inst| inst.unsupported("maxOutputDerivativeOrder is 0"))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3DoStep(
    c: Fmi3Instance,
    current: f64,
    h: f64,
    no_set_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut f64,
) -> Status {
    on_instance!(c, Call3::DoStep, |inst| {
        if event_handling_needed.is_null() || terminate_simulation.is_null() || early_return.is_null() || last_successful_time.is_null() {
            return inst.fail("eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime is NULL");
        }
        let (status, outcome) = inst.do_step3(current, h, no_set_prior);
        // SAFETY: non-NULL, the importer's outputs.
        unsafe {
            *event_handling_needed = outcome.event_handling_needed;
            *terminate_simulation = false;
            *early_return = outcome.early_return;
            *last_successful_time = outcome.last_successful_time;
        }
        status
    })
}
