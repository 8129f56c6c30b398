//! `waterjoint record`'s families beyond one library effect: several effects at once,
//! physics outside the library, set-up errors and other sample rates. Each must change the
//! recording the way it claims, and only that way.

use waterjoint::diagnose::rig::effects::RotaryEffect;
use waterjoint::diagnose::rig::generator::{record_preset, Physics, RigTruth, Scenario, SetupError};
use waterjoint::table::Table;

const SEED: u64 = 17;
const DURATION: f64 = 3.0;
/// One pressure quantum (350 bar / 2^14) and the transducers' noise sigma [Pa].
const QUANTUM: f64 = 350e5 / 16384.0;
const NOISE: f64 = 0.15e5;

fn rec(preset: &str, scenario: Scenario) -> (Table, RigTruth) {
    record_preset(preset, &scenario).unwrap()
}

fn clean() -> (Table, RigTruth) {
    rec("maestro_water", Scenario::clean(SEED, DURATION))
}

fn with_physics(kind: Physics, values: Vec<f64>) -> (Table, RigTruth) {
    rec("maestro_water", Scenario { physics: vec![(kind, values)], ..Scenario::clean(SEED, DURATION) })
}

fn with_setup(error: SetupError) -> (Table, RigTruth) {
    rec("maestro_water", Scenario { setup: vec![error], ..Scenario::clean(SEED, DURATION) })
}

fn column(t: &Table, name: &str) -> Vec<f64> {
    let i = t.columns.iter().position(|c| c == name).unwrap();
    t.rows.iter().map(|r| r[i]).collect()
}

/// RMS of the difference of one column between two recordings.
fn rms_difference(a: &Table, b: &Table, name: &str) -> f64 {
    let (x, y) = (column(a, name), column(b, name));
    (x.iter().zip(&y).map(|(p, q)| (p - q).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
}

/// Columns that must be the clean recording's, bit for bit.
fn same_columns(a: &Table, b: &Table, names: &[&str]) {
    for name in names {
        assert_eq!(column(a, name), column(b, name), "{name} changed");
    }
}

#[test]
fn set_up_errors_change_exactly_their_columns() {
    let (base, _) = clean();
    let (t, truth) = with_setup(SetupError::ThetaSign);
    assert_eq!(column(&t, "theta"), column(&base, "theta").iter().map(|v| -v).collect::<Vec<_>>());
    same_columns(&t, &base, &["time", "u", "p_A", "p_B", "p_S", "p_T"]);
    assert_eq!((truth.effect.as_str(), truth.note.as_str()), ("unexplained", "theta column sign reversed (set-up error)"));

    let (t, truth) = with_setup(SetupError::CommandSign);
    assert_eq!(column(&t, "u"), column(&base, "u").iter().map(|v| -v).collect::<Vec<_>>());
    assert!(column(&base, "u").iter().any(|u| u.abs() > 0.05), "the clean command does move the valve");
    same_columns(&t, &base, &["time", "theta", "p_A", "p_B", "p_S", "p_T"]);
    assert!(truth.note.contains("command") && truth.effect == "unexplained");

    let (t, truth) = with_setup(SetupError::SwappedChambers);
    assert_eq!(column(&t, "p_A"), column(&base, "p_B"));
    assert_eq!(column(&t, "p_B"), column(&base, "p_A"));
    same_columns(&t, &base, &["time", "u", "theta", "p_S", "p_T"]);
    assert!(truth.note.contains("swapped") && truth.effect == "unexplained");
}

/// `other_rig`: the user names maestro_water, the rig recorded is iha_tapwater's, and the
/// recording is exactly a clean one of that rig.
#[test]
fn another_rig_is_recorded_on_the_other_preset_and_the_truth_says_so() {
    let (t, truth) = with_setup(SetupError::OtherRig);
    let (iha, iha_truth) = rec("iha_tapwater", Scenario::clean(SEED, DURATION));
    assert_eq!(t, iha);
    assert_ne!(t, clean().0);
    assert_eq!(truth.preset.as_deref(), Some("maestro_water"));
    assert_eq!(truth.recorded_preset.as_deref(), Some("iha_tapwater"));
    assert_eq!(truth.nuisance["J"], iha_truth.nuisance["J"]);
    assert_eq!(truth.effect, "unexplained");
    assert!(iha_truth.recorded_preset.is_none() && iha_truth.note.is_empty() && iha_truth.effect == "none");
}

#[test]
fn transducer_faults_scale_shift_or_drift_their_channel_only() {
    let (base, _) = clean();
    let (t, truth) = with_physics(Physics::PressureGain, vec![0.06]);
    same_columns(&t, &base, &["time", "u", "theta", "p_B", "p_S", "p_T"]);
    // Same noise draws: p_A = 1.06 p + n against p + n, so the ratio is 1.06 within noise and quantisation.
    for (g, c) in column(&t, "p_A").iter().zip(column(&base, "p_A")) {
        assert!((g - 1.06 * c).abs() <= 0.06 * 4.0 * NOISE + 2.0 * QUANTUM, "{g} vs 1.06 * {c}");
    }
    assert_eq!(truth.physics_params["gain_A"], 0.06);
    assert!(truth.effect_params.is_empty() && truth.note.contains("p_A transducer gain +6.0 %"), "{}", truth.note);

    let (t, truth) = with_physics(Physics::PressureOffset, vec![-4e5]);
    same_columns(&t, &base, &["time", "u", "theta", "p_A", "p_S", "p_T"]);
    for (o, c) in column(&t, "p_B").iter().zip(column(&base, "p_B")) {
        assert!((o - c + 4e5).abs() <= QUANTUM, "{o} vs {c} - 4 bar");
    }
    assert_eq!(truth.effect, "unexplained");

    let (t, _) = with_physics(Physics::PressureDrift, vec![1e5]);
    same_columns(&t, &base, &["time", "u", "theta", "p_B", "p_S", "p_T"]);
    for ((d, c), time) in column(&t, "p_A").iter().zip(column(&base, "p_A")).zip(column(&t, "time")) {
        assert!((d - c - 1e5 * time).abs() <= QUANTUM, "at {time} s: {d} vs {c} + 1 bar/s");
    }
}

/// Physics that acts on the rig's motion changes the angle and the pressures well beyond
/// the sensors' noise, while the recorded supply stays the pump's.
#[test]
fn rig_physics_changes_the_motion_beyond_the_noise() {
    let (base, _) = clean();
    for kind in [Physics::SupplyResistance, Physics::GainAsymmetry, Physics::DeadTime, Physics::PositionFriction, Physics::SealFriction] {
        let (t, truth) = with_physics(kind, kind.typical());
        let pressure = rms_difference(&t, &base, "p_A").max(rms_difference(&t, &base, "p_B"));
        let theta = rms_difference(&t, &base, "theta");
        assert!(pressure > 0.5 * NOISE || theta > 5.0 * 2e-5, "{}: p {pressure} Pa, theta {theta} rad", kind.id());
        assert_eq!(column(&t, "p_S"), column(&base, "p_S"), "{}: the pump's pressure is recorded", kind.id());
        assert_eq!(truth.effect, "unexplained");
        assert!(truth.note.contains("out of library"), "{}", truth.note);
    }
}

/// Supply-line resistance: while the valve draws flow the pressure at its P port is below
/// the pump's, so the higher chamber cannot reach the level the clean rig's does.
#[test]
fn a_supply_line_resistance_lowers_the_pressure_the_valve_can_deliver() {
    let scenario = |physics| Scenario { physics, ..Scenario::clean(SEED, 12.0) };
    let (base, _) = rec("maestro_water", scenario(vec![]));
    let (t, _) = rec("maestro_water", scenario(vec![(Physics::SupplyResistance, vec![4e15])]));
    let top = |t: &Table| column(t, "p_A").iter().zip(column(t, "p_B")).map(|(a, b)| a.max(b)).fold(f64::MIN, f64::max);
    assert!(top(&t) < top(&base) - 5e5, "{} vs {}", top(&t), top(&base));
}

#[test]
fn several_effects_are_all_in_the_recording_and_in_the_truth() {
    let scenario = |effects: Vec<(RotaryEffect, Vec<f64>)>| Scenario { effects, ..Scenario::clean(SEED, DURATION) };
    let coulomb = (RotaryEffect::CoulombFriction, vec![40.0, 70.0, 0.04]);
    let leakage = (RotaryEffect::InternalLeakage, vec![3e-12]);
    let (both, truth) = rec("maestro_water", scenario(vec![coulomb.clone(), leakage.clone()]));
    let (alone_c, _) = rec("maestro_water", scenario(vec![coulomb.clone()]));
    let (alone_l, _) = rec("maestro_water", scenario(vec![leakage.clone()]));
    for other in [&alone_c, &alone_l, &clean().0] {
        assert!(rms_difference(&both, other, "p_A") > 0.5 * NOISE, "{}", rms_difference(&both, other, "p_A"));
    }
    assert_eq!(truth.effect, "coulomb_friction+internal_leakage");
    assert_eq!(truth.effect_params.len(), 4);
    assert_eq!((truth.effect_params["b_c"], truth.effect_params["C_L"]), (40.0, 3e-12));
    let (_, reversed) = rec("maestro_water", scenario(vec![leakage.clone(), coulomb.clone()]));
    assert_eq!(reversed.effect, "internal_leakage+coulomb_friction", "in the order given");
    // Library effects together with physics outside the library: the honest verdict is "unexplained".
    let (_, mixed) = rec("maestro_water", Scenario { physics: vec![(Physics::DeadTime, vec![0.005])], ..scenario(vec![leakage]) });
    assert_eq!(mixed.effect, "unexplained");
    assert_eq!(mixed.effect_params["C_L"], 3e-12);
    assert_eq!(mixed.physics_params["delay"], 0.005);
}

/// Other sample rates: the controller stays at 1 kHz; the logger samples on its own grid
/// and records the command held at each instant.
#[test]
fn the_recorder_samples_at_its_own_rate() {
    for (sample_time, rows) in [(5e-4, 6001), (2e-3, 1501), (2.5e-3, 1201), (1e-2, 301)] {
        let (t, truth) = rec("iha_tapwater", Scenario { sample_time, ..Scenario::clean(SEED, DURATION) });
        assert_eq!(t.rows.len(), rows, "{sample_time}");
        assert_eq!(truth.sample_time, sample_time);
        let time = column(&t, "time");
        assert!(time.windows(2).all(|w| ((w[1] - w[0]) - sample_time).abs() < 1e-12), "{sample_time}");
        if sample_time < 1e-3 {
            // Half-way between two controller ticks the command is the one held since the last.
            let u = column(&t, "u");
            assert!((0..u.len() / 2).all(|k| u[2 * k + 1] == u[2 * k]));
            assert!(u.iter().any(|v| v.abs() > 0.05));
        }
    }
}

#[test]
fn bad_scenarios_are_refused_with_the_reason() {
    let twice = Scenario { effects: vec![(RotaryEffect::ValveOffset, vec![0.01]), (RotaryEffect::ValveOffset, vec![0.02])], ..Scenario::clean(SEED, DURATION) };
    assert!(record_preset("maestro_water", &twice).unwrap_err().contains("valve_offset is given twice"));
    let range = Scenario { physics: vec![(Physics::DeadTime, vec![0.5])], ..Scenario::clean(SEED, DURATION) };
    assert!(record_preset("maestro_water", &range).unwrap_err().contains("delay = 0.5"));
    let rate = Scenario { sample_time: 0.1, ..Scenario::clean(SEED, DURATION) };
    assert!(record_preset("maestro_water", &rate).unwrap_err().contains("sample time"));
    assert!(record_preset("no_rig", &Scenario::clean(SEED, DURATION)).unwrap_err().contains("unknown preset"));
}

fn waterjoint(args: &[&str]) -> (i32, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_waterjoint")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The command line: every flag repeatable, `--param` found by name among all that is given,
/// the truth file with the verdict a diagnosis should give; bad flags refused (exit 2) with the reason.
#[test]
fn the_command_line_records_families_and_refuses_what_it_cannot() {
    let dir = tempfile::tempdir().unwrap();
    let (out, truth) = (dir.path().join("r.csv"), dir.path().join("t.json"));
    let (o, t) = (out.to_str().unwrap(), truth.to_str().unwrap());
    let (code, text) = waterjoint(&[
        "record", "--effect", "valve_offset", "--effect", "gravity_load", "--param", "dM_x=150", "--physics", "seal_friction",
        "--param", "c_seal=2e-5", "--setup", "theta_sign", "--duration", "2", "--sample-time", "0.002", "--out", o, "--truth", t,
    ]);
    assert_eq!(code, 0, "{text}");
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&truth).unwrap()).unwrap();
    assert_eq!(written["effect"], "unexplained");
    assert_eq!(written["effect_params"]["dM_x"], 150.0);
    assert_eq!(written["effect_params"]["u0"], 0.03, "typical magnitude where no --param");
    assert_eq!(written["physics_params"]["c_seal"], 2e-5);
    assert!(written["note"].as_str().unwrap().contains("seal friction") && written["note"].as_str().unwrap().contains("theta column"));
    assert_eq!(written["sample_time"], 0.002);
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 1 + 1001);
    for (args, expected) in [
        (vec!["--physics", "magic"], "unknown physics 'magic'; known: pressure_gain"),
        (vec!["--setup", "upside_down"], "unknown set-up error 'upside_down'; known: command_sign"),
        (vec!["--effect", "valve_offset", "--param", "gain_A=0.1"], "--param 'gain_A=0.1': the effects and physics given take u0"),
        (vec!["--param", "u0=0.1"], "nothing given takes parameters"),
        (vec!["--sample-time", "0.0001"], "--sample-time 1e-4: must be between 5e-4 and 0.01 s"),
        (vec!["--physics", "pressure_gain", "--physics", "pressure_gain"], "pressure_gain is given twice"),
        (vec!["--preset", "cea_pressure_valve", "--setup", "theta_sign"], "takes one --effect"),
    ] {
        let mut full = vec!["record", "--duration", "1", "--out", o];
        full.extend(args);
        let (code, text) = waterjoint(&full);
        assert_eq!(code, 2, "{full:?}: {text}");
        assert!(text.contains(expected), "{full:?}: expected '{expected}' in {text}");
    }
}
