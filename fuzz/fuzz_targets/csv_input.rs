#![no_main]
//! cargo-fuzz target: see waterjoint_fuzz::csv_input.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| waterjoint_fuzz::csv_input(data));
