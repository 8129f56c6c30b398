#![no_main]
//! cargo-fuzz target: see waterjoint_fuzz::fmi_calls.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| waterjoint_fuzz::fmi_calls(data));
