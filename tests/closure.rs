//! Physics beyond the library, modelled: recordings whose mismatch no library effect
//! describes get a closure term in the right equation that lowers the held-out chi-square;
//! a clean recording gets none.

use waterjoint::diagnose::recording_reader::RigRecording;
use waterjoint::diagnose::rig::closure::{Env, Equation, Feature, Term};
use waterjoint::diagnose::rig::generator::{record, record_with, Scenario};
use waterjoint::diagnose::rig::{diagnose, Diagnosis, Settings};
use waterjoint::joints::flow_rotary::{FlowJointParams, FlowRotary};
use waterjoint::table::Table;

fn maestro() -> (FlowJointParams, waterjoint::joints::rotary::Supply) {
    FlowRotary::preset("maestro_water").unwrap()
}

fn diagnosed(table: &Table, name: &str) -> Diagnosis {
    let path = std::env::temp_dir().join(format!("waterjoint-closure-{name}-{}.csv", std::process::id()));
    table.write(&path).unwrap();
    let rec = RigRecording::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    let (base, supply) = maestro();
    let d = diagnose(&rec, &base, supply, &Settings::default());
    println!("{name}: {}", d.details.summary);
    d
}

/// Held-out chi-square per value summed over the signals, before and after the closure.
fn heldout_drop(d: &Diagnosis) -> f64 {
    let c = d.closure.as_ref().expect("a closure");
    let before: f64 = c.heldout_chi2_before.values().sum();
    let after: f64 = c.heldout_chi2_after.values().sum();
    1.0 - after / before
}

#[test]
fn a_pressure_transducer_gain_error_is_closed_in_its_sensor_equation() {
    let (base, _) = maestro();
    let gain = 0.06;
    let (mut table, _) = record(&base, None, 11, 12.0).unwrap();
    let column = table.columns.iter().position(|c| c == "p_A").unwrap();
    table.rows.iter_mut().for_each(|r| r[column] *= 1.0 + gain);
    let d = diagnosed(&table, "gain");
    assert_eq!(d.verdict, "unexplained");
    let c = d.closure.as_ref().expect("a closure");
    assert!(c.equation.starts_with("p_A,measured"), "{}", c.equation);
    let term = c.terms.iter().find(|t| t.feature == "p_A").expect("a gain term");
    assert!(term.ci95[0] <= gain && gain <= term.ci95[1], "gain {gain} outside {:?}", term.ci95);
    assert!(c.reading.contains("gain error of the p_A sensor"), "{}", c.reading);
    assert!(heldout_drop(&d) >= 0.5, "held-out chi2 {:?} -> {:?}", c.heldout_chi2_before, c.heldout_chi2_after);
}

#[test]
fn seal_friction_growing_with_load_is_closed_in_the_torque_balance() {
    // Pressure-loaded seals: a friction torque mu*|p_A - p_B| against the motion, which the
    // library's friction (Coulomb and Stribeck, of constant size) cannot express.
    let (base, _) = maestro();
    let mu = 3e-6;
    let env = Env { omega_reg: base.friction.omega_reg, p_s: 0.0, p_t: 0.0 };
    let seals = Term { equation: Equation::Torque, features: vec![Feature::AbsDeltaPTanh], scales: vec![1.0], coefs: vec![-mu], env, step: 0.0 };
    let (table, _) = record_with(&base, &Scenario::clean(12, 12.0), Some(seals)).unwrap();
    let d = diagnosed(&table, "seals");
    assert_eq!(d.verdict, "unexplained");
    let c = d.closure.as_ref().expect("a closure");
    assert!(c.equation.starts_with("J*domega/dt"), "{}", c.equation);
    let term = c.terms.iter().find(|t| t.feature == Feature::AbsDeltaPTanh.name()).expect("a seal term");
    assert!(term.ci95[0] <= -mu && -mu <= term.ci95[1], "-mu {} outside {:?}", -mu, term.ci95);
    assert!(c.reading.contains("pressure-loaded seals"), "{}", c.reading);
    assert!(heldout_drop(&d) >= 0.5, "held-out chi2 {:?} -> {:?}", c.heldout_chi2_before, c.heldout_chi2_after);
}

#[test]
fn a_clean_recording_gets_no_closure() {
    let (base, _) = maestro();
    let (table, _) = record(&base, None, 13, 12.0).unwrap();
    let d = diagnosed(&table, "clean");
    assert_eq!(d.verdict, "none");
    assert!(d.closure.is_none());
    let json = serde_json::to_value(&d).unwrap();
    assert!(json["closure"].is_null(), "closure serialised as null");
}
