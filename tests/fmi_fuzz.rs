//! The fuzz harness of `fuzz/` (cargo-fuzz, nightly) run on stable as a bounded,
//! deterministic random test: a seeded PRNG makes the inputs, so every run tries
//! the same few thousand call sequences, state byte strings and CSV files.
//! Set WJ_FUZZ_ITERATIONS to run more (WJ_FUZZ_BUDGET_SECONDS caps the time per
//! target); WJ_FUZZ_SEED to try other inputs. scripts/fuzz runs it longer, or runs
//! the cargo-fuzz targets with libFuzzer where a nightly toolchain is available.
//! `cargo test --release --test fmi_fuzz -- --nocapture` prints the execution counts.

#[path = "../fuzz/src/lib.rs"]
mod harness;
mod fmi_support;

use fmi_support::Rng;
use std::time::{Duration, Instant};

fn iterations(default: usize) -> usize {
    std::env::var("WJ_FUZZ_ITERATIONS").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn seed(salt: u64) -> u64 {
    std::env::var("WJ_FUZZ_SEED").ok().and_then(|v| v.parse().ok()).unwrap_or(0x5741_5445_524a_4f49) ^ salt
}

/// Runs `target` on inputs from `make` until `n` executions or the time budget; returns
/// the number of executions. A panic names the seed and the input number.
fn drive(name: &str, n: usize, budget: Duration, salt: u64, make: impl Fn(&mut Rng) -> Vec<u8>, target: fn(&[u8])) -> usize {
    let budget = std::env::var("WJ_FUZZ_BUDGET_SECONDS").ok().and_then(|v| v.parse().ok()).map_or(budget, Duration::from_secs);
    let seed = seed(salt);
    let mut rng = Rng(seed);
    let start = Instant::now();
    let mut done = 0;
    while done < n && start.elapsed() < budget {
        let input = make(&mut rng);
        if let Err(e) = std::panic::catch_unwind(|| target(&input)) {
            let what = e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()));
            panic!("{name}: input #{done} (seed {seed}) failed: {}\ninput: {input:?}", what.unwrap_or_default());
        }
        done += 1;
    }
    println!("{name}: {done} executions in {:.2} s (seed {seed})", start.elapsed().as_secs_f64());
    done
}

/// Random bytes of a random length, biased to short.
fn random_bytes(rng: &mut Rng, max: usize) -> Vec<u8> {
    let len = match rng.below(4) {
        0 => rng.below(16),
        1 => rng.below(64),
        _ => rng.below(max as u64 + 1),
    } as usize;
    rng.bytes(len)
}

#[test]
fn fuzz_fmi_call_sequences() {
    let n = iterations(10_000);
    let done = drive("fmi_calls", n, Duration::from_secs(20), 1, |rng| random_bytes(rng, 600), harness::fmi_calls);
    let stats = &harness::STATS;
    let get = |a: &std::sync::atomic::AtomicUsize| a.load(std::sync::atomic::Ordering::Relaxed);
    println!(
        "fmi_calls: {} FMI calls; fmi2DoStep: {} OK, {} discarded, {} refused",
        get(&stats.calls),
        get(&stats.steps_ok),
        get(&stats.steps_discarded),
        get(&stats.steps_refused)
    );
    assert!(get(&stats.steps_ok) * 10 > done, "the call sequences rarely get to step");
    assert!(done >= n.min(500), "too few executions ({done}) within the time budget");
}

#[test]
fn fuzz_state_deserializer() {
    let n = iterations(3_000);
    let valid = harness::valid_state().to_vec();
    const TOKENS: [&str; 16] = ["{", "}", "[", "]", ",", ":", "null", "true", "-1", "0", "1e308", "1e-320", "\"t\"", "\"phase\"", "\"StepComplete\"", "\"joint\""];
    let tokens = |rng: &mut Rng, v: &mut Vec<u8>| {
        for _ in 0..rng.below(8) {
            v.extend(TOKENS[rng.below(TOKENS.len() as u64) as usize].as_bytes());
        }
    };
    // The first byte picks the harness's mode (see harness::state_bytes).
    let make = move |rng: &mut Rng| -> Vec<u8> {
        match rng.below(5) {
            // Raw bytes.
            0 => {
                let mut v = vec![0u8];
                v.extend(random_bytes(rng, 200));
                v
            }
            // A valid state with a few bytes changed, maybe truncated, as raw bytes.
            1 => {
                let mut v = valid.clone();
                for _ in 0..=rng.below(4) {
                    let at = rng.below(v.len() as u64) as usize;
                    v[at] = rng.next_u64() as u8;
                }
                if rng.below(3) == 0 {
                    v.truncate(rng.below(v.len() as u64) as usize);
                }
                let mut input = vec![0u8];
                input.extend(v);
                input
            }
            // JSON-ish tokens, correctly framed.
            2 => {
                let mut v = vec![1u8];
                tokens(rng, &mut v);
                v
            }
            // Numbers of a valid payload replaced (reaches the consistency checks and the integrator).
            3 => {
                let mut v = vec![2u8];
                v.extend(rng.bytes(64));
                v
            }
            // Tokens spliced into a valid payload, re-framed.
            _ => {
                let mut v = vec![3u8];
                v.extend(rng.bytes(5));
                tokens(rng, &mut v);
                v
            }
        }
    };
    drive("state_bytes", n, Duration::from_secs(15), 2, make, |data| {
        if harness::state_bytes(data) {
            ACCEPTED.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
    });
    let accepted = ACCEPTED.load(std::sync::atomic::Ordering::Relaxed);
    println!("state_bytes: {accepted} inputs accepted, restored and stepped; the rest rejected with fmi2Error and a message");
    assert!(accepted > 0, "the driver never reaches the restore path");
}

static ACCEPTED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

#[test]
fn fuzz_csv_input() {
    let n = iterations(10_000);
    let make = |rng: &mut Rng| -> Vec<u8> {
        const TOKENS: [&str; 24] = [
            "time", "u", "tau_ext", "p_S", "p_T", "x", ",", ",", "\n", "\n", "\r\n", "0", "0.001", "1", "-1", "1e400", "nan", "inf",
            "\"", " ", "2e-3", "0.5", "", "\u{feff}",
        ];
        if rng.below(8) == 0 {
            return random_bytes(rng, 200);
        }
        let mut s = String::new();
        if rng.below(2) == 0 {
            s.push_str("time,u\n");
        }
        for _ in 0..rng.below(40) {
            s.push_str(TOKENS[rng.below(TOKENS.len() as u64) as usize]);
        }
        s.into_bytes()
    };
    drive("csv_input", n, Duration::from_secs(10), 3, make, harness::csv_input);
    harness::csv_cleanup();
}
