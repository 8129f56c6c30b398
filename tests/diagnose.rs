//! Diagnosis building blocks: the rig recordings, the candidate library, and one
//! end-to-end diagnosis.

use waterjoint::diagnose::pipeline::Effect;
use waterjoint::diagnose::recording_reader::RigRecording;
use waterjoint::diagnose::rig::effects::RotaryEffect;
use waterjoint::diagnose::valve::{bench_valve, effects::ValveEffect};
use waterjoint::diagnose::linear::effects::LinearEffect;
use waterjoint::joints::linear::LinearAssembly;
use waterjoint::diagnose::rig::generator::record;
use waterjoint::diagnose::rig::{diagnose, Settings};
use waterjoint::joints::flow_rotary::FlowRotary;

fn maestro() -> waterjoint::joints::flow_rotary::FlowJointParams {
    FlowRotary::preset("maestro_water").unwrap().0
}

#[test]
fn every_effect_is_off_at_its_neutral_values() {
    for preset in ["maestro_water", "iha_tapwater"] {
        let base = FlowRotary::preset(preset).unwrap().0;
        for &effect in RotaryEffect::ALL {
            let mut p = base.clone();
            effect.apply(&base, &effect.neutral(&base), &mut p);
            assert_eq!(p, base, "{} at neutral changes {preset}", effect.id());
            // And a typical magnitude does change the model.
            effect.apply(&base, &effect.typical(&base), &mut p);
            assert_ne!(p, base, "{} at typical values changes nothing", effect.id());
        }
        rows_are_consistent::<RotaryEffect>(&base);
    }
}

/// A bench's rows: one row per effect found by its id, parameter names unique in the bench,
/// every parameter of an effect with as many starts (at least one), its starts and typical
/// size inside its bounds.
fn rows_are_consistent<E: Effect + std::fmt::Debug>(base: &E::Params) {
    assert_eq!(E::ALL.len(), E::TABLE.len());
    let mut names = vec![];
    for &effect in E::ALL {
        assert_eq!(E::from_id(effect.id()), Some(effect));
        let params = effect.params();
        let starts = params[0].starts.len();
        assert!(starts >= 1, "{} has no start", effect.id());
        for p in params {
            assert_eq!(p.starts.len(), starts, "{}: {} has {} starts, its effect {starts}", effect.id(), p.name, p.starts.len());
            assert!(!names.contains(&p.name), "parameter {} twice", p.name);
            names.push(p.name);
        }
        for values in effect.starts(base).into_iter().chain([effect.typical(base)]) {
            for (v, p) in values.iter().zip(params) {
                assert!((p.lower..=p.upper).contains(v), "{}: {} = {v} outside its bounds", effect.id(), p.name);
            }
        }
    }
}

#[test]
fn every_bench_declares_consistent_effect_rows() {
    rows_are_consistent::<LinearEffect>(&LinearAssembly::preset(waterjoint::joints::linear::LINEAR_PRESETS[0]).expect("a linear preset").0);
    let valve = bench_valve();
    rows_are_consistent::<ValveEffect>(&valve);
    for &effect in ValveEffect::ALL {
        assert_eq!(effect.applied(&valve, effect.neutral(&valve)[0]), valve, "{} at neutral changes the bench valve", effect.id());
        assert_ne!(effect.applied(&valve, effect.typical(&valve)[0]), valve, "{} at its typical size changes nothing", effect.id());
    }
}

#[test]
fn recordings_are_reproducible_and_name_nothing() {
    let base = maestro();
    let (a, truth) = record(&base, Some((RotaryEffect::GravityLoad, &[200.0])), 4, 3.0).unwrap();
    let (b, _) = record(&base, Some((RotaryEffect::GravityLoad, &[200.0])), 4, 3.0).unwrap();
    let (c, _) = record(&base, Some((RotaryEffect::GravityLoad, &[200.0])), 5, 3.0).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert_eq!(a.columns, ["time", "u", "theta", "p_A", "p_B", "p_S", "p_T"]);
    assert_eq!(a.rows.len(), 3001);
    assert_eq!(truth.effect, "gravity_load");
    // Resolver quantisation: every angle is a multiple of 2 pi / 65536.
    let q = 2.0 * std::f64::consts::PI / 65536.0;
    assert!(a.rows.iter().all(|r| ((r[2] / q) - (r[2] / q).round()).abs() < 1e-6));
    // Nuisance within the rig's bands, supply within 60..210 bar.
    assert!((truth.nuisance["J"] / base.load.j - 1.0).abs() <= 0.02);
    assert!((truth.nuisance["beta"] / base.fluid.beta - 1.0).abs() <= 0.03);
    assert!((60e5..=210e5).contains(&truth.nuisance["p_S"]));
}

#[test]
fn a_concealed_valve_offset_is_found_and_sized() {
    let base = maestro();
    let u0 = -0.025;
    let (table, _) = record(&base, Some((RotaryEffect::ValveOffset, &[u0])), 21, 12.0).unwrap();
    let path = std::env::temp_dir().join(format!("waterjoint-offset-{}.csv", std::process::id()));
    table.write(&path).unwrap();
    let rec = RigRecording::read(&path).unwrap();
    let d = diagnose(&rec, &base, FlowRotary::preset("maestro_water").unwrap().1, &Settings::default());
    assert_eq!(d.verdict, "valve_offset");
    let best = &d.findings[0];
    // One draw of a calibrated 95 % interval misses 1 time in 20; the coverage itself is
    // measured over many recordings by python_checks/evaluate_diagnosis.py. Here the
    // estimate must lie within 3.3 standard deviations (99.9 %) of the truth.
    let [lo, hi] = best.ci95["u0"];
    let sd = (hi - lo) / (2.0 * 1.96);
    let estimate = best.params["u0"];
    assert!((estimate - u0).abs() <= 3.3 * sd, "u0 {estimate} +- {sd} vs truth {u0}");
    assert!(sd < 1e-3 * u0.abs(), "interval too wide to be useful: sd {sd}");
    for (signal, before) in &best.heldout_nrmse_before {
        assert!(best.heldout_nrmse_after[signal] < 0.5 * before, "{signal} did not improve");
    }
    assert!(!d.mismatch_windows.is_empty());
    // A model that fits needs about the baseline's work: the step budget never bites on it.
    assert!(!d.warnings.iter().any(|w| w.contains("step budget")), "{:?}", d.warnings);
    std::fs::remove_file(path).ok();
}

/// A recording of another rig than the preset: the model does not fit, so the verdict is
/// "unexplained" (never "none", never a library effect), and the recalibration pushed to
/// its bound is said, not silent.
#[test]
fn a_recording_of_another_rig_is_unexplained_with_a_warning() {
    let (table, _) = record(&maestro(), None, 11, 12.0).unwrap();
    let path = std::env::temp_dir().join(format!("waterjoint-other-rig-{}.csv", std::process::id()));
    table.write(&path).unwrap();
    let rec = RigRecording::read(&path).unwrap();
    let (iha, supply) = FlowRotary::preset("iha_tapwater").unwrap();
    let d = diagnose(&rec, &iha, supply, &Settings::default());
    std::fs::remove_file(&path).ok();
    assert_eq!(d.verdict, "unexplained", "{}", d.details.summary);
    assert!(d.warnings.iter().any(|w| w.starts_with("J = ") && w.contains("end of its recalibration range")), "{:?}", d.warnings);
    assert!(d.details.summary.contains("Warning: J = "), "{}", d.details.summary);
    assert!(!d.details.summary.contains("Missing physics"), "{}", d.details.summary);
}

/// An iha recording diagnosed against maestro_water: its models are far from the recording and
/// the closure's are stiff there (the integrator allows 1e6 steps per sample), which took over
/// ten CPU minutes. The step budget judges such window simulations as not fitting, so the
/// diagnosis does a few times the work of the right preset's on the same recording, and says
/// what happened besides the wrong preset.
#[test]
fn the_wrong_preset_is_answered_within_bounded_work_and_says_so() {
    let (iha, iha_supply) = FlowRotary::preset("iha_tapwater").unwrap();
    let (maestro, maestro_supply) = FlowRotary::preset("maestro_water").unwrap();
    let (table, _) = record(&iha, Some((RotaryEffect::CoulombFriction, &RotaryEffect::CoulombFriction.typical(&iha))), 10, 12.0).unwrap();
    let path = std::env::temp_dir().join(format!("waterjoint-wrong-preset-{}.csv", std::process::id()));
    table.write(&path).unwrap();
    let rec = RigRecording::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    let right = diagnose(&rec, &iha, iha_supply, &Settings::default());
    let wrong = diagnose(&rec, &maestro, maestro_supply, &Settings::default());
    let (right_steps, wrong_steps) = (right.details.simulation_steps, wrong.details.simulation_steps);
    println!("integrator steps: right preset {right_steps}, wrong preset {wrong_steps}");
    assert!(!right.warnings.iter().any(|w| w.contains("step budget")), "{:?}", right.warnings);
    assert_eq!(wrong.verdict, "unexplained", "{}", wrong.details.summary);
    assert!(wrong.warnings.iter().any(|w| w.contains("right preset")), "{:?}", wrong.warnings);
    assert!(wrong.warnings.iter().any(|w| w.contains("exceeded its integrator step budget") && w.contains("judged as not fitting")), "{:?}", wrong.warnings);
    assert!(wrong.details.summary.contains("step budget"), "{}", wrong.details.summary);
    assert!(right_steps > 0 && wrong_steps < 10 * right_steps, "wrong preset {wrong_steps} steps, right preset {right_steps}");
}
