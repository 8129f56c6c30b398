//! FMI 3.0 C types (fmi3PlatformTypes.h, fmi3FunctionTypes.h). fmi3Status has the values of
//! fmi2Status (without Pending, which this FMU never returns), so `types::Status` serves both.

use std::ffi::{c_char, c_void};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3InstanceEnvironment = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3String = *const c_char;
/// C99 `bool`: one byte. By value and written by the FMU as Rust's `bool` (the C ABI passes
/// 0 or 1); arrays the importer fills are read as bytes ([`Fmi3BooleanValue`]), any non-zero
/// true, so that no byte the importer left there is taken for an invalid `bool`.
pub type Fmi3Boolean = bool;
pub type Fmi3BooleanValue = u8;

pub type Fmi3LogMessageCallback = Option<unsafe extern "C" fn(Fmi3InstanceEnvironment, super::types::Status, Fmi3String, Fmi3String)>;
