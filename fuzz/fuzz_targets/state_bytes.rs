#![no_main]
//! cargo-fuzz target: see waterjoint_fuzz::state_bytes.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    waterjoint_fuzz::state_bytes(data);
});
