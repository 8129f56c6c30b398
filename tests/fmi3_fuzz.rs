//! Random FMI 3.0 call sequences on both interfaces and both joints, and mutated serialized
//! states, from a seeded PRNG (the same inputs every run; WJ_FUZZ_SEED for others,
//! WJ_FUZZ_ITERATIONS for more). Invariants, as for FMI 2.0 (`fmi_fuzz.rs`): no call ever
//! returns fmi3Fatal (a caught panic) or leaves the instance Fatal; fmi3Error leaves it in
//! Error; outputs, states and derivatives returned with fmi3OK are finite; a state the FMU
//! serialized deserializes again to the same bytes; a mutated state is refused or restored,
//! never a crash. `cargo test --release --test fmi3_fuzz -- --nocapture` prints the counts.

mod fmi3_support;
mod fmi_support;

use fmi3_support::*;
use fmi_support::Rng;
use std::ffi::c_void;
use std::ptr::null_mut;
use waterjoint::fmi::exports3::*;
use waterjoint::fmi::state_machine::Phase;
use waterjoint::fmi::types::Status;

fn iterations(default: usize) -> usize {
    std::env::var("WJ_FUZZ_ITERATIONS").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn seed(salt: u64) -> u64 {
    std::env::var("WJ_FUZZ_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x5741_5445_524a_3033) ^ salt
}

/// A value: specials, extremes, or ordinary.
fn value(rng: &mut Rng) -> f64 {
    const SPECIAL: [f64; 14] = [0.0, -0.0, 1.0, -1.0, 0.3, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300, -1e300, 1e-9, 1e5, 211e5, 1e9];
    match rng.below(3) {
        0 => SPECIAL[rng.below(SPECIAL.len() as u64) as usize],
        1 => f64::from_bits(rng.next_u64()),
        _ => rng.range(-2.0, 2.0),
    }
}

/// A value reference: an input, an output, a state, a derivative, an indicator, time, a
/// switch, or anything.
fn reference(rng: &mut Rng, joint: Joint) -> u32 {
    match rng.below(8) {
        0 => vr(joint, "u"),
        1 => vr(joint, "coupling"),
        2 => vr(joint, "explicit_start_pressures"),
        3 => 1000 + rng.below(14) as u32,
        4 => 1100 + rng.below(14) as u32,
        5 => 1200 + rng.below(8) as u32,
        6 => outputs(joint)[rng.below(outputs(joint).len() as u64) as usize],
        _ => rng.next_u64() as u32 % 4000,
    }
}

#[derive(Default)]
struct Counts {
    calls: usize,
    steps_ok: usize,
    early_returns: usize,
    continuous_evaluations: usize,
}

fn check(f: &Fmu3, call: &str, status: Status) {
    let phase = f.phase();
    assert_ne!(status, Status::Fatal, "{call} returned fmi3Fatal: a caught panic");
    assert_ne!(phase, Phase::Fatal, "{call} left the instance Fatal");
    if status == Status::Error {
        assert_eq!(phase, Phase::Error, "{call} returned fmi3Error but left the instance in {phase:?}");
    }
}

/// A serialized state of `f`, checked to deserialize to the same bytes.
fn round_trip(f: &Fmu3) -> Option<Vec<u8>> {
    let mut state = null_mut();
    if fmi3GetFMUState(f.c, &mut state) != Status::Ok {
        return None;
    }
    let mut size = 0;
    assert_eq!(fmi3SerializedFMUStateSize(f.c, state, &mut size), Status::Ok);
    let mut bytes = vec![0u8; size];
    assert_eq!(fmi3SerializeFMUState(f.c, state, bytes.as_mut_ptr(), size), Status::Ok);
    let mut again: *mut c_void = null_mut();
    let before = f.message_count();
    let status = fmi3DeserializeFMUState(f.c, bytes.as_ptr(), size, &mut again);
    assert_eq!(status, Status::Ok, "a state the FMU serialized deserializes: {:?}", f.messages(before));
    let mut size_again = 0;
    assert_eq!(fmi3SerializedFMUStateSize(f.c, again, &mut size_again), Status::Ok);
    let mut bytes_again = vec![0u8; size_again];
    assert_eq!(fmi3SerializeFMUState(f.c, again, bytes_again.as_mut_ptr(), size_again), Status::Ok);
    assert_eq!(bytes, bytes_again, "the round trip changes the bytes");
    assert_eq!(fmi3FreeFMUState(f.c, &mut state), Status::Ok);
    assert_eq!(fmi3FreeFMUState(f.c, &mut again), Status::Ok);
    Some(bytes)
}

fn one_sequence(rng: &mut Rng, counts: &mut Counts) {
    let joint = if rng.below(2) == 0 { Joint::Rotary } else { Joint::Linear };
    let mut f = match rng.below(3) {
        0 => Fmu3::model_exchange(joint),
        1 => Fmu3::co_simulation(joint, true, true),
        _ => Fmu3::co_simulation(joint, false, false),
    };
    let mut n_states = 0;
    assert_eq!(fmi3GetNumberOfContinuousStates(f.c, &mut n_states), if f.model_exchange { Status::Ok } else { Status::Error });
    if !f.model_exchange {
        // that refusal moved the instance to Error: start over
        assert_eq!(fmi3Reset(f.c), Status::Ok);
        n_states = 14;
    }
    let mut time = 0.0;
    let mut saved: Option<Vec<u8>> = None;
    for _ in 0..40 {
        counts.calls += 1;
        // mostly the call that moves the instance on, else any
        let pick = if rng.below(3) == 0 { rng.below(20) } else { 100 };
        let (call, status) = match pick {
            100 => ("advance", advance(&mut f, &mut time, counts)),
            0 => ("fmi3SetFloat64", {
                let (r, v) = (reference(rng, joint), value(rng));
                fmi3SetFloat64(f.c, &r, 1, &v, 1)
            }),
            1 => ("fmi3GetFloat64", {
                let vrs = outputs(joint);
                let mut out = vec![0.0; vrs.len()];
                let status = fmi3GetFloat64(f.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len());
                if status == Status::Ok {
                    assert!(out.iter().all(|v| v.is_finite()), "outputs returned with fmi3OK are not finite: {out:?}");
                }
                status
            }),
            2 => ("fmi3SetInt64", {
                let (r, v) = (reference(rng, joint), rng.below(4) as i64 - 1);
                fmi3SetInt64(f.c, &r, 1, &v, 1)
            }),
            3 => ("fmi3SetBoolean", {
                let (r, v) = (reference(rng, joint), rng.next_u64() as u8);
                fmi3SetBoolean(f.c, &r, 1, &v, 1)
            }),
            4 => ("fmi3EnterEventMode", fmi3EnterEventMode(f.c)),
            5 => ("fmi3EnterStepMode", fmi3EnterStepMode(f.c)),
            6 => ("fmi3EnterContinuousTimeMode", fmi3EnterContinuousTimeMode(f.c)),
            7 => ("fmi3DoStep", f.step(time, value(rng).abs().min(0.05)).0),
            8 => ("fmi3Terminate", fmi3Terminate(f.c)),
            9 => ("fmi3Reset", fmi3Reset(f.c)),
            10 => ("fmi3SetContinuousStates", {
                let x: Vec<f64> = (0..n_states).map(|_| value(rng)).collect();
                fmi3SetContinuousStates(f.c, x.as_ptr(), x.len())
            }),
            11 => ("fmi3GetContinuousStateDerivatives", {
                let mut dx = vec![0.0; n_states];
                let status = fmi3GetContinuousStateDerivatives(f.c, dx.as_mut_ptr(), dx.len());
                if status == Status::Ok {
                    counts.continuous_evaluations += 1;
                    assert!(dx.iter().all(|v| v.is_finite()), "derivatives returned with fmi3OK are not finite");
                }
                status
            }),
            12 => ("fmi3SetTime", fmi3SetTime(f.c, value(rng))),
            13 => ("fmi3GetFMUState+serialize", {
                if let Some(bytes) = round_trip(&f) {
                    saved = Some(bytes);
                }
                Status::Ok
            }),
            14 => ("fmi3DeserializeFMUState+set", match &saved {
                Some(bytes) => {
                    let mut state: *mut c_void = null_mut();
                    let status = fmi3DeserializeFMUState(f.c, bytes.as_ptr(), bytes.len(), &mut state);
                    let status = if status == Status::Ok { fmi3SetFMUState(f.c, state) } else { status };
                    if !state.is_null() {
                        fmi3FreeFMUState(f.c, &mut state);
                    }
                    status
                }
                None => Status::Ok,
            }),
            15 => ("fmi3GetDirectionalDerivative", {
                let (unknown, known, mut out) = (reference(rng, joint), reference(rng, joint), 0.0);
                fmi3GetDirectionalDerivative(f.c, &unknown, 1, &known, 1, &1.0, 1, &mut out, 1)
            }),
            16 => ("fmi3GetAdjointDerivative", {
                let (unknown, known, mut out) = (reference(rng, joint), reference(rng, joint), 0.0);
                fmi3GetAdjointDerivative(f.c, &unknown, 1, &known, 1, &1.0, 1, &mut out, 1)
            }),
            17 => ("fmi3EnterInitializationMode", fmi3EnterInitializationMode(f.c, rng.below(2) == 0, value(rng), 0.0, false, 0.0)),
            18 => ("fmi3ExitInitializationMode", fmi3ExitInitializationMode(f.c)),
            _ => ("fmi3UpdateDiscreteStates", {
                let (mut a, mut b, mut c, mut d, mut e, mut t) = (false, false, false, false, false, 0.0);
                fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t)
            }),
        };
        check(&f, call, status);
        if pick == 7 && status == Status::Ok {
            let mut t = 0.0;
            fmi3GetFloat64(f.c, &1300, 1, &mut t, 1);
            time = t;
        }
        if matches!(f.phase(), Phase::Instantiated) {
            time = 0.0;
        }
    }
}

/// The legal call that moves the instance on; the step's time is the FMU's own.
fn advance(f: &mut Fmu3, time: &mut f64, counts: &mut Counts) -> Status {
    match f.phase() {
        Phase::Instantiated => fmi3EnterInitializationMode(f.c, true, 1e-6, 0.0, false, 0.0),
        Phase::InitializationMode => fmi3ExitInitializationMode(f.c),
        Phase::EventMode => {
            let (mut a, mut b, mut c, mut d, mut e, mut t) = (false, false, false, false, false, 0.0);
            let status = fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t);
            if status != Status::Ok {
                return status;
            }
            if f.model_exchange { fmi3EnterContinuousTimeMode(f.c) } else { fmi3EnterStepMode(f.c) }
        }
        Phase::StepComplete => {
            let (status, event, early, last) = f.step(*time, 1e-3);
            if status == Status::Ok {
                counts.steps_ok += 1;
                counts.early_returns += early as usize;
                *time = last;
                if event {
                    return fmi3EnterEventMode(f.c);
                }
            }
            status
        }
        Phase::ContinuousTimeMode => {
            let mut dx = [0.0; 14];
            let n = if f.joint == Joint::Rotary { 13 } else { 7 };
            let status = fmi3GetContinuousStateDerivatives(f.c, dx.as_mut_ptr(), n);
            counts.continuous_evaluations += (status == Status::Ok) as usize;
            status
        }
        _ => fmi3Reset(f.c),
    }
}

#[test]
fn fuzz_fmi3_call_sequences() {
    let n = iterations(1_500);
    let mut rng = Rng(seed(1));
    let mut counts = Counts::default();
    for k in 0..n {
        let before = rng.0;
        if let Err(e) = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| one_sequence(&mut rng, &mut counts))) {
            let what = e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()));
            panic!("sequence #{k} (rng state {before}) failed: {}", what.unwrap_or_default());
        }
    }
    println!(
        "fmi3 call sequences: {n}, {} calls; fmi3DoStep {} OK ({} early returns); {} derivative evaluations",
        counts.calls, counts.steps_ok, counts.early_returns, counts.continuous_evaluations
    );
    assert!(counts.steps_ok > n, "the sequences rarely get to step");
    assert!(counts.continuous_evaluations > n / 4, "the sequences rarely get to Continuous-Time Mode");
}

#[test]
fn fuzz_fmi3_serialized_states() {
    let n = iterations(2_000);
    let mut rng = Rng(seed(2));
    let mut f = Fmu3::co_simulation(Joint::Rotary, false, false);
    f.initialise();
    for k in 0..5 {
        assert_eq!(f.step(k as f64 * 1e-3, 1e-3).0, Status::Ok);
    }
    let valid = round_trip(&f).expect("a state");
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..n {
        let mut bytes = valid.clone();
        for _ in 0..=rng.below(4) {
            let at = rng.below(bytes.len() as u64) as usize;
            bytes[at] = rng.next_u64() as u8;
        }
        if rng.below(3) == 0 {
            bytes.truncate(rng.below(bytes.len() as u64) as usize);
        }
        let mut state: *mut c_void = null_mut();
        let status = fmi3DeserializeFMUState(f.c, bytes.as_ptr(), bytes.len(), &mut state);
        check(&f, "fmi3DeserializeFMUState", status);
        if status == Status::Ok {
            accepted += 1;
            let restored = fmi3SetFMUState(f.c, state);
            check(&f, "fmi3SetFMUState", restored);
            fmi3FreeFMUState(f.c, &mut state);
        } else {
            refused += 1;
        }
        if f.phase() == Phase::Error {
            // back to a healthy instance from the valid state
            let mut state: *mut c_void = null_mut();
            assert_eq!(fmi3DeserializeFMUState(f.c, valid.as_ptr(), valid.len(), &mut state), Status::Ok);
            assert_eq!(fmi3SetFMUState(f.c, state), Status::Ok);
            fmi3FreeFMUState(f.c, &mut state);
        }
    }
    println!("fmi3 serialized states: {accepted} mutated states accepted, {refused} refused with fmi3Error");
    assert!(refused > n / 2, "the mutations are rarely caught");
}
