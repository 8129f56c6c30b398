//! Diagnosis of the pressure servovalve on generated blocked-port recordings, with the
//! effect concealed: the pilot leakage must be found, nothing named when nothing is
//! missing, the truth inside the 95 % interval, and the held-out error down.
//! `cargo test --release --test valve_diagnosis -- --nocapture` prints the table.

mod common;

use common::TempDir;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use waterjoint::diagnose::pipeline::{Effect as _, UNEXPLAINED};
use waterjoint::diagnose::recording_reader::GainRecording;
use waterjoint::diagnose::valve::{bench_valve, diagnose_valve, effects::ValveEffect, generator::record_valve};

/// The concealed effect of case `k`: pilot leakage in half of them.
fn case(k: u64) -> Option<(ValveEffect, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(900 + k);
    match k % 6 {
        0 | 2 | 4 => Some((ValveEffect::PilotLeakage, rng.random_range(3.0e-6..9.0e-6))),
        1 => Some((ValveEffect::CurrentOffset, rng.random_range(0.15..1.5) * if rng.random_bool(0.5) { 1.0 } else { -1.0 })),
        3 => Some((ValveEffect::MotorGain, if rng.random_bool(0.5) { rng.random_range(0.6..0.9) } else { rng.random_range(1.1..1.3) })),
        _ => None,
    }
}

#[test]
fn concealed_effects_are_found_fitted_and_validated() {
    let dir = TempDir::new("valve_diagnosis");
    let cases = 18;
    let (mut right, mut false_positives, mut nones, mut covered, mut fitted, mut improved, mut leak_found, mut leaks) = (0, 0, 0, 0, 0, 0, 0, 0);
    println!("| seed | true effect | verdict | fitted (95 % CI) | truth in CI | held-out NRMSE of p_1 - p_2 |");
    println!("|---|---|---|---|---|---|");
    for k in 0..cases {
        let effect = case(k);
        let (table, truth) = record_valve(effect, 5000 + k, 12.0).unwrap();
        let path = dir.0.join(format!("case_{k}.csv"));
        table.write(&path).unwrap();
        let rec = GainRecording::read(&path).unwrap();
        let d = diagnose_valve(&rec, &bench_valve()).unwrap();
        let is_right = d.verdict == truth.effect;
        right += is_right as usize;
        let mut row = format!("| {} | {} {:?} | {}{} |", 5000 + k, truth.effect, truth.effect_params, d.verdict, if is_right { "" } else { " (WRONG)" });
        match effect {
            None => {
                nones += 1;
                false_positives += (d.verdict != "none") as usize;
                row += " - | n/a | n/a |";
            }
            Some((e, value)) => {
                if e == ValveEffect::PilotLeakage {
                    leaks += 1;
                    leak_found += is_right as usize;
                }
                let f = d.findings.iter().find(|f| f.effect == e.id()).unwrap();
                if is_right {
                    fitted += 1;
                    let inside = f.ci95[0] <= value && value <= f.ci95[1];
                    covered += inside as usize;
                    let better = f.heldout_nrmse_after <= 0.5 * f.heldout_nrmse_before;
                    improved += better as usize;
                    row += &format!(" {} = {:.4e} [{:.4e}, {:.4e}] | {} | {:.4} -> {:.4} |", f.param, f.value, f.ci95[0], f.ci95[1], if inside { "yes" } else { "NO" }, f.heldout_nrmse_before, f.heldout_nrmse_after);
                } else {
                    row += " - | n/a | n/a |";
                }
            }
        }
        println!("{row}");
    }
    println!("\nright verdicts {right}/{cases}; pilot leakage found {leak_found}/{leaks}; false positives {false_positives}/{nones}; truth in 95 % CI {covered}/{fitted}; held-out NRMSE halved {improved}/{fitted}");
    assert_eq!(leak_found, leaks, "the pilot leakage must be found in every recording that conceals it");
    assert_eq!(false_positives, 0, "an effect was named on a recording without one");
    assert!(right as f64 >= 0.9 * cases as f64, "right verdicts {right}/{cases}");
    assert!(covered as f64 >= 0.8 * fitted as f64, "truth inside the 95 % interval {covered}/{fitted}");
    assert_eq!(improved, fitted, "held-out NRMSE not halved in every detected case");
}

#[test]
fn a_mismatch_outside_the_candidates_is_called_unexplained() {
    // The bench valve's metering leakage opening differs from the model's by 45 %: no
    // candidate leaves only noise, so none may be named (a weaker torque motor fits best).
    let dir = TempDir::new("valve_unexplained");
    let (table, _) = record_valve(None, 21, 12.0).unwrap();
    let path = dir.0.join("rec.csv");
    table.write(&path).unwrap();
    let rec = GainRecording::read(&path).unwrap();
    for x_o in [16e-6, 8e-6] {
        let wrong = waterjoint::physics::pressure_valve::PvParams { x_o, ..bench_valve() };
        let d = diagnose_valve(&rec, &wrong).unwrap();
        assert_eq!(d.verdict, UNEXPLAINED, "x_o {x_o}: {}", d.summary);
        assert!(d.summary.contains("no set of candidates explains"), "{}", d.summary);
    }
    let right = diagnose_valve(&rec, &bench_valve()).unwrap();
    assert_eq!(right.verdict, "none", "{}", right.summary);
}

#[test]
fn bad_recordings_get_clear_errors() {
    let dir = TempDir::new("valve_bad_recordings");
    let (table, _) = record_valve(None, 1, 3.0).unwrap();
    let write = |name: &str, edit: &dyn Fn(&mut waterjoint::table::Table)| {
        let mut t = table.clone();
        edit(&mut t);
        let path = dir.0.join(name);
        t.write(&path).unwrap();
        (GainRecording::is_gain_recording(&path), GainRecording::read(&path).map(|_| ()).map_err(|e| e.to_string()))
    };
    let (is_gain, ok) = write("good.csv", &|_| {});
    assert!(is_gain && ok.is_ok(), "{ok:?}");
    let (_, bar) = write("bar.csv", &|t| t.rows.iter_mut().for_each(|r| r[2] *= 1e-5));
    assert!(bar.as_ref().unwrap_err().contains("this looks like bar"), "{bar:?}");
    let (_, amps) = write("microamps.csv", &|t| t.rows.iter_mut().for_each(|r| r[1] = 500.0));
    assert!(amps.as_ref().unwrap_err().contains("must be in mA"), "{amps:?}");
    let (_, short) = write("short.csv", &|t| t.rows.truncate(500));
    assert!(short.as_ref().unwrap_err().contains("at least 1000"), "{short:?}");
    let (is_gain, _) = write("joint.csv", &|t| t.columns[1] = "u".into());
    assert!(!is_gain, "a header without i is not a blocked-port recording");
    let (_, missing) = write("missing.csv", &|t| {
        t.columns.truncate(3);
        t.rows.iter_mut().for_each(|r| r.truncate(3));
    });
    assert!(missing.as_ref().unwrap_err().contains("p_2"), "{missing:?}");
    assert!(record_valve(Some((ValveEffect::PilotLeakage, 50e-6)), 1, 12.0).unwrap_err().contains("outside"));
}
