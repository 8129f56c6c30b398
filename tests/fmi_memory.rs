//! 10,000 instantiate/free cycles (and 10,000 full life cycles with FMU states)
//! without memory growth, measured as VmRSS from /proc/self/status.
//!
//! One test in this binary, so no other test allocates meanwhile.
//! `cargo test --release --test fmi_memory -- --nocapture` prints the figures.

mod fmi_support;

use fmi_support::*;
use std::ffi::{c_char, CString};
use waterjoint::fmi::exports::*;
use waterjoint::fmi::types::*;

const CYCLES: usize = 10_000;
/// Allowed RSS growth over 10,000 cycles: a leak of even 100 bytes per cycle is 1 MB.
const MAX_GROWTH_KB: i64 = 512;

fn rss_kb() -> i64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).expect("VmRSS line");
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// Instantiate and free, nothing else (the log sink stays alive throughout).
fn bare_cycle(sink: &Sink, name: &CString, guid: &CString) {
    let functions = callbacks(sink);
    let c = fmi2Instantiate(name.as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), RESOURCES.as_ptr(), &functions, 0, 0);
    assert!(!c.is_null());
    fmi2FreeInstance(c);
}

/// A whole life: instantiate, set, initialise, step, save/serialize/deserialize/restore
/// a state, provoke and log an error, reset, free.
fn full_cycle() {
    let mut f = Fmu::new("memory");
    assert_eq!(f.set("u", 0.3), Status::Ok);
    f.initialize();
    assert_eq!(f.step(0.0, 1e-3), Status::Ok);
    let _ = f.outputs();
    let state = f.get_state();
    let bytes = f.serialize(state);
    let (status, mut copy) = f.deserialize(&bytes);
    assert_eq!(status, Status::Ok);
    assert_eq!(fmi2SetFMUstate(f.c, copy), Status::Ok);
    assert_eq!(fmi2FreeFMUstate(f.c, &mut copy), Status::Ok);
    f.free_state(state);
    let (status, _) = f.deserialize(&bytes[..bytes.len() / 2]);
    assert_eq!(status, Status::Error);
    assert_eq!(fmi2Reset(f.c), Status::Ok);
    f.clear_logs();
    let mut n = 0usize;
    assert_eq!(fmi2SerializedFMUstateSize(f.c, std::ptr::null_mut(), &mut n), Status::Error);
    let _ = fmi2SerializeFMUstate(f.c, std::ptr::null_mut(), std::ptr::null_mut::<c_char>(), 0);
}

/// Both FMUs, one after the other (RSS is the process's: the runs must not overlap).
#[test]
fn instantiate_free_cycles_do_not_grow_memory() {
    cycles_do_not_grow_memory(Model::Rotary);
    cycles_do_not_grow_memory(Model::Linear);
}

fn cycles_do_not_grow_memory(model: Model) {
    use_model(model);
    let sink = Sink::default();
    let name = CString::new("cycle").unwrap();
    let guid = CString::new(guid()).unwrap();

    // Warm up: allocator arenas, the lazily built variables table.
    for _ in 0..1_000 {
        bare_cycle(&sink, &name, &guid);
        full_cycle();
    }

    let before = rss_kb();
    for _ in 0..CYCLES {
        bare_cycle(&sink, &name, &guid);
    }
    let after_bare = rss_kb();
    for _ in 0..CYCLES {
        full_cycle();
    }
    let after_full = rss_kb();
    println!("{model:?}: instantiate/free: {CYCLES} cycles, VmRSS {before} kB before, {after_bare} kB after ({:+} kB)", after_bare - before);
    println!(
        "{model:?}: full life cycle (init, step, FMU state get/serialize/deserialize/set/free, error, reset, free): {CYCLES} cycles, VmRSS {after_bare} kB before, {after_full} kB after ({:+} kB)",
        after_full - after_bare
    );
    assert!(after_bare - before <= MAX_GROWTH_KB, "instantiate/free grew RSS by {} kB", after_bare - before);
    assert!(after_full - after_bare <= MAX_GROWTH_KB, "full cycles grew RSS by {} kB", after_full - after_bare);
    assert!(sink.msgs.lock().unwrap().is_empty(), "bare cycles log nothing");
}
