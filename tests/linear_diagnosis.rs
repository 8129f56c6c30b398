//! The linear joint's diagnosis bench on generated rig recordings (`waterjoint record --preset
//! cea_linear_*`): Table 4 identified with its intervals, the passive jack against the model
//! without it (the other preset, its friction identified), a valve offset named, set-up errors
//! warned, physics outside the library unexplained. Run with `--nocapture` for the table.

use waterjoint::diagnose::linear::{self, effects::LinearEffect};
use waterjoint::diagnose::pipeline::{self, Effect as _};
use waterjoint::diagnose::recording_reader::{LinearRecording, ReadOptions};
use waterjoint::diagnose::rig::generator::{Physics, RigTruth, Scenario, SetupError};
use waterjoint::diagnose::rig::{Diagnosis, Settings};
use waterjoint::joints::linear::{LinearAssembly, LinearParams};

/// Seconds recorded for the identification, and for the model search (a few seconds of
/// CI each): enough for every move kind (holds, ramps at 0.5 and 0.8 m/s, steps).
const IDENTIFIED: f64 = 8.0;
const SEARCHED: f64 = 4.0;

fn preset(name: &str) -> LinearParams {
    LinearAssembly::preset(name).expect("a linear preset").0
}

/// A recording of the rig `recorded` with `effects`, read back as the diagnosis reads it.
fn recording(recorded: &str, effects: Vec<(LinearEffect, Vec<f64>)>, seed: u64, duration: f64) -> (LinearRecording, RigTruth) {
    let scenario = Scenario { effects, ..Scenario::clean(seed, duration) };
    let (table, truth) = linear::generator::record_linear_preset(recorded, &scenario).expect("recorded");
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("rec.csv");
    table.write(&path).expect("written");
    let rec = LinearRecording::read_with(&path, &ReadOptions::default(), 1.2).expect("read");
    (rec, truth)
}

fn diagnosed(rec: &LinearRecording, against: &str) -> Diagnosis {
    let base = preset(against);
    linear::diagnose(rec, &base, waterjoint::joints::linear::LINEAR_SUPPLY, &Settings::default())
}

/// Value and 95 % interval of `param` of `effect` among the final model's findings.
fn named(d: &Diagnosis, effect: &str, param: &str) -> (f64, [f64; 2]) {
    let f = d.findings.iter().find(|f| f.in_model && f.effect == effect).unwrap_or_else(|| panic!("{effect} not in the model: {}", d.details.summary));
    (f.params[param], f.ci95[param])
}

#[test]
fn table_4_is_identified_with_intervals_from_both_presets() {
    // seed 000 Table 4: viscous [N/(m/s)], dry [N], offset [N]
    let seed_values = [("cea_linear_with_passive", 21, [24_600.0, 738.0, 305.0]), ("cea_linear_without_passive", 22, [20_600.0, 214.0, -378.0])];
    let mut failures = vec![];
    println!("| test | | viscous friction [N/(m/s)] | dry friction [N] | offset [N] |\n|---|---|---|---|---|");
    for (name, seed, truth) in seed_values {
        let (rec, _) = recording(name, vec![], seed, IDENTIFIED);
        let estimates = linear::identify_table4(&rec, &preset(name), waterjoint::joints::linear::LINEAR_SUPPLY, &Settings::default()).expect("identified");
        let ids: Vec<&str> = estimates.iter().map(|e| e.effect.id()).collect();
        assert_eq!(ids, ["viscous_friction", "coulomb_friction", "force_offset"]);
        let mut row = format!("| {name} | identified (95 %) |");
        for (e, truth) in estimates.iter().zip(truth) {
            let p = e.effect.params()[0].name;
            let (value, [lo, hi]) = (e.params[p], e.ci95[p]);
            row += &format!(" {value:.1} [{lo:.1}, {hi:.1}] |");
            // near the truth: within 2 % of the viscous friction's, 10 N of the forces
            let near = if p == "b_v" { 0.02 * truth } else { 10.0 };
            if !(lo <= truth && truth <= hi) || (value - truth).abs() >= near {
                failures.push(format!("{name}: {p} = {value} [{lo}, {hi}], the seed's {truth}"));
            }
        }
        println!("| {name} | seed 000 | {} | {} | {} |\n{row}", truth[0], truth[1], truth[2]);
    }
    assert!(failures.is_empty(), "{failures:?}");
}

#[test]
fn the_passive_jack_against_the_model_without_it_is_the_other_preset_and_its_friction_is_identified() {
    let (rec, truth) = recording("cea_linear_with_passive", vec![], 51, SEARCHED);
    let d = diagnosed(&rec, "cea_linear_without_passive");
    println!("{}", d.details.summary);
    // The set-up check names the other preset: no library verdict, no search.
    assert_eq!(d.verdict, "unexplained", "{}", d.details.summary);
    assert!(d.warnings.iter().any(|w| w.starts_with("set-up") && w.contains("cea_linear_with_passive")), "{:?}", d.warnings);
    assert!(d.effects.is_empty(), "{:?}", d.effects);
    // What the passive jack adds, identified against the model without it (the three effects
    // fitted jointly): its friction, and the constant force that its pressure force at the
    // recorded supply leaves beside the other test's offset.
    let (with, without) = (preset("cea_linear_with_passive"), preset("cea_linear_without_passive"));
    let bench = linear::LinearRig::new(&rec, &without, waterjoint::joints::linear::LINEAR_SUPPLY, &Settings::default());
    let fitted = pipeline::fit(&bench, &[LinearEffect::ViscousFriction, LinearEffect::CoulombFriction, LinearEffect::ForceOffset]).expect("fitted");
    let estimates = fitted.estimates(&bench);
    let added_force = linear::table4_offset(&with) - linear::table4_offset(&without) + with.passive.a_s * (with_supply() - truth.nuisance["p_S"]);
    for (e, expected) in estimates.iter().zip([without.friction.b_v + with.passive.b_v, without.friction.f_c + with.passive.f_c, added_force]) {
        let param = e.effect.params()[0].name;
        let (value, [lo, hi]) = (e.params[param], e.ci95[param]);
        println!("{}: {param} = {value:.1} [{lo:.1}, {hi:.1}], the passive jack's {expected:.1}", e.effect.id());
        assert!(lo <= expected && expected <= hi, "{}: {param} = {value} [{lo}, {hi}] leaves out {expected}", e.effect.id());
    }
}

#[test]
fn set_up_errors_are_warned_and_get_no_search() {
    for (setup, preset_named) in [
        (SetupError::CommandSign, "cea_linear_with_passive"),
        (SetupError::SwappedChambers, "cea_linear_without_passive"),
        (SetupError::OtherRig, "cea_linear_without_passive"),
        (SetupError::XSign, "cea_linear_with_passive"),
        (SetupError::XZero, "cea_linear_without_passive"),
    ] {
        let scenario = Scenario { setup: vec![setup], ..Scenario::clean(61, SEARCHED) };
        let rec = read_back(linear::generator::record_linear_preset(preset_named, &scenario).expect("recorded").0);
        let d = diagnosed(&rec, preset_named);
        assert_eq!(d.verdict, "unexplained", "{}: {}", setup.id(), d.details.summary);
        assert!(d.warnings.iter().any(|w| w.starts_with("set-up")), "{}: {:?}", setup.id(), d.warnings);
        assert!(d.effects.is_empty(), "{}: {:?}", setup.id(), d.effects);
    }
}

#[test]
fn physics_outside_the_library_is_unexplained_and_located_by_equation() {
    for physics in [Physics::LoadedSealFriction, Physics::PositionSpring, Physics::FrictionDrift, Physics::StickSlip] {
        let scenario = Scenario { physics: vec![(physics, physics.typical())], ..Scenario::clean(62, SEARCHED) };
        let rec = read_back(linear::generator::record_linear_preset("cea_linear_with_passive", &scenario).expect("recorded").0);
        let d = diagnosed(&rec, "cea_linear_with_passive");
        assert_eq!(d.verdict, "unexplained", "{}: {}", physics.id(), d.details.summary);
        assert!(d.warnings.is_empty(), "{}: {:?}", physics.id(), d.warnings);
        // Where the final model misses is named by an equation of the linear joint and a regime.
        let equations = ["force balance", "chamber A continuity", "chamber B continuity", "valve"];
        assert!(!d.remaining_windows.is_empty(), "{}", physics.id());
        assert!(d.remaining_windows.iter().all(|w| equations.contains(&w.equation.as_str())), "{:?}", d.remaining_windows);
        assert!(d.remaining.iter().any(|(s, v)| *v >= d.remaining_bound[s]), "{}: {:?} within {:?}", physics.id(), d.remaining, d.remaining_bound);
    }
}

/// A generated table read back as the diagnosis reads it.
fn read_back(table: waterjoint::table::Table) -> LinearRecording {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("rec.csv");
    table.write(&path).expect("written");
    LinearRecording::read_with(&path, &ReadOptions::default(), 1.2).expect("read")
}

fn with_supply() -> f64 {
    waterjoint::joints::linear::LINEAR_SUPPLY.p_s
}

#[test]
fn an_uncompensated_valve_offset_is_named() {
    let u0 = 0.015;
    let (rec, _) = recording("cea_linear_without_passive", vec![(LinearEffect::ValveOffset, vec![u0])], 52, SEARCHED);
    let d = diagnosed(&rec, "cea_linear_without_passive");
    assert_eq!(d.verdict, "valve_offset", "{}", d.details.summary);
    let (value, [lo, hi]) = named(&d, "valve_offset", "u0");
    assert!(lo <= u0 && u0 <= hi, "u0 = {value} [{lo}, {hi}]");
    // A model that fits needs about the baseline's work: the step budget never bites on it.
    assert!(!d.warnings.iter().any(|w| w.contains("step budget")), "{:?}", d.warnings);
    assert!(d.details.simulation_steps > 0);
}

#[test]
fn a_clean_recording_names_nothing() {
    let (rec, _) = recording("cea_linear_with_passive", vec![], 53, SEARCHED);
    let d = diagnosed(&rec, "cea_linear_with_passive");
    assert_eq!(d.verdict, "none", "{}", d.details.summary);
}

#[test]
fn every_effect_is_off_at_its_neutral_values_and_starts_inside_its_bounds() {
    for name in waterjoint::joints::linear::LINEAR_PRESETS {
        let base = preset(name);
        for &e in LinearEffect::ALL {
            let mut p = base.clone();
            e.apply(&base, &e.neutral(&base), &mut p);
            assert_eq!(p, base, "{name}: {} at its neutral values changes the model", e.id());
            for start in e.starts(&base).into_iter().chain([e.typical(&base)]) {
                for (v, param) in start.iter().zip(e.params()) {
                    assert!((param.lower..=param.upper).contains(v), "{name}: {} = {v} outside its bounds", param.name);
                }
                let mut q = base.clone();
                e.apply(&base, &start, &mut q);
                assert!(q.validate().is_ok(), "{name}: {} at {start:?} makes an invalid model", e.id());
            }
            assert_eq!(LinearEffect::from_id(e.id()), Some(e));
        }
    }
}
