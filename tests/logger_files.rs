//! A rig logger's own files (issue 24, items 1-3): timestamps with jitter, lost rows and a
//! rate that changes, columns the diagnosis does not use or under a misspelt name, and a log
//! slower than the loop. Each gives the verdict of the recording as the generator made it,
//! and says what it found.

use std::path::{Path, PathBuf};
use waterjoint::api::{diagnose, Diagnosed};
use waterjoint::diagnose::recording_reader::{ReadOptions, RigRecording};
use waterjoint::diagnose::rig::effects::RotaryEffect as Effect;
use waterjoint::diagnose::rig::generator::{record_preset, Logger, Scenario};
use waterjoint::diagnose::rig::Diagnosis;
use waterjoint::diagnose::sampling::CommandHold;

const SEED: u64 = 24;
const PRESET: &str = "maestro_water";
const OFFSET: f64 = 0.03;

fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("waterjoint_logger_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A recording with a valve offset, logged by `logger` every `sample_time`.
fn recorded(dir: &Path, name: &str, sample_time: f64, logger: Logger) -> PathBuf {
    recorded_with(dir, name, vec![(Effect::ValveOffset, vec![OFFSET])], 8.0, sample_time, logger)
}

fn recorded_with(dir: &Path, name: &str, effects: Vec<(Effect, Vec<f64>)>, duration: f64, sample_time: f64, logger: Logger) -> PathBuf {
    let scenario = Scenario { effects, sample_time, logger, ..Scenario::clean(SEED, duration) };
    let (table, _) = record_preset(PRESET, &scenario).unwrap();
    let path = dir.join(format!("{name}.csv"));
    table.write(&path).unwrap();
    path
}

fn diagnosed(path: &Path, options: &ReadOptions) -> Diagnosis {
    match diagnose(&[path.to_path_buf()], options, Some(PRESET), &[], None).unwrap() {
        Diagnosed::Rig(d) => d,
        _ => panic!("a rig recording"),
    }
}

/// The verdict names the valve offset alone, its interval holding the true value.
fn names_the_offset(d: &Diagnosis, what: &str) {
    assert_eq!(d.verdict, "valve_offset", "{what}: {}", d.details.summary);
    let [lo, hi] = d.findings[0].ci95["u0"];
    assert!(lo <= OFFSET && OFFSET <= hi, "{what}: u0 in [{lo}, {hi}]");
}

#[test]
fn jitter_lost_rows_and_a_change_of_rate_keep_the_verdict() {
    let dir = workdir("sampling");
    let jittered = recorded(&dir, "jittered", 1e-3, Logger { jitter: 0.2, ..Logger::default() });
    let d = diagnosed(&jittered, &ReadOptions::default());
    names_the_offset(&d, "jitter");
    let s = &d.reading.sampling;
    assert!(s.gaps.is_empty() && s.jitter > 0.1e-3 && s.rates.len() == 1, "{s:?}");
    assert!(d.details.summary.contains("jitter 0.16"), "{}", d.details.summary);

    let lossy = recorded(&dir, "lossy", 1e-3, Logger { lost: 0.03, ..Logger::default() });
    let d = diagnosed(&lossy, &ReadOptions::default());
    names_the_offset(&d, "lost rows");
    let s = &d.reading.sampling;
    assert!(s.gaps.len() > 100 && s.jitter < 1e-9, "{s:?}");
    assert!(d.details.summary.contains("where rows were lost"), "{}", d.details.summary);

    let changed = recorded(&dir, "changed", 1e-3, Logger { second_step: Some(5e-4), ..Logger::default() });
    let d = diagnosed(&changed, &ReadOptions::default());
    names_the_offset(&d, "a change of rate");
    let rates = &d.reading.sampling.rates;
    assert!(rates.len() == 2 && (rates[1].step - 5e-4).abs() < 1e-9 && (rates[1].from - 4.0).abs() < 2e-3, "{rates:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The recording at `path` with its column `from` renamed `to` and the columns `extra`
/// (name, text of every value) appended.
fn rewritten(path: &Path, out: &Path, from: &str, to: &str, extra: &[(&str, &str)]) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(|c| if c == from { to } else { c }).collect::<Vec<_>>().join(",");
    let suffix: String = extra.iter().map(|(_, v)| format!(",{v}")).collect();
    let mut written = header + &extra.iter().map(|(n, _)| format!(",{n}")).collect::<String>() + "\n";
    for line in lines {
        written += &format!("{line}{suffix}\n");
    }
    std::fs::write(out, written).unwrap();
}

#[test]
fn columns_it_does_not_use_are_listed_and_a_misspelt_one_is_named() {
    let dir = workdir("columns");
    let path = recorded(&dir, "plain", 1e-3, Logger::default());
    let extra = dir.join("extra.csv");
    // An oil temperature, a pump flow and a status text: none is read, so none can refuse the file.
    rewritten(&path, &extra, "p_A", "pA", &[("T_oil[degC]", "41.5"), ("Q_pump", "1e-4"), ("status", "OK")]);
    let rec = RigRecording::read(&extra).unwrap();
    assert_eq!(rec.reading.ignored_columns, ["pA", "T_oil[degC]", "Q_pump", "status"]);
    assert_eq!(rec.reading.warnings.len(), 1, "{:?}", rec.reading.warnings);
    assert!(rec.reading.warnings[0].contains("is it p_A?") && rec.reading.warnings[0].contains("--column p_A=pA"), "{:?}", rec.reading.warnings);
    assert!(rec.p_a.is_none());
    // The map the warning names reads it as the recording it is.
    let d = diagnosed(&extra, &ReadOptions { columns: vec!["p_A=pA".into()], ..ReadOptions::default() });
    names_the_offset(&d, "extra columns, p_A mapped");
    assert_eq!(d.reading.ignored_columns, ["T_oil[degC]", "Q_pump", "status"]);
    assert!(d.warnings.is_empty(), "{:?}", d.warnings);
    assert!(d.details.summary.contains("Ignored columns (not used by the diagnosis): T_oil[degC], Q_pump, status."), "{}", d.details.summary);
    let json = serde_json::to_value(&d).unwrap();
    assert_eq!(json["ignored_columns"], serde_json::json!(["T_oil[degC]", "Q_pump", "status"]));
    assert_eq!(json["sampling"]["command_hold"], "zero-order");

    // A required column misspelt: the refusal names the column that is probably it.
    let misspelt = dir.join("misspelt.csv");
    rewritten(&path, &misspelt, "theta", "theta_", &[]);
    let e = RigRecording::read(&misspelt).unwrap_err().to_string();
    assert!(e.contains("missing required column 'theta'") && e.contains("is 'theta_' theta? map it with --column theta=theta_"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn repeated_and_backward_timestamps_are_refused_by_row() {
    let dir = workdir("time");
    let rows = |bad: f64| -> String { "time,u,theta\n".to_string() + &(0..2000).map(|k| format!("{},0,0\n", if k == 700 { bad } else { k as f64 / 1000.0 })).collect::<String>() };
    for (bad, expected) in [(0.699, ":702:1: time 0.699 does not increase: it repeats the previous row's"), (0.6985, ":702:1: time 0.6985 does not increase (previous 0.699)")] {
        let path = dir.join("bad.csv");
        std::fs::write(&path, rows(bad)).unwrap();
        let e = RigRecording::read(&path).unwrap_err().to_string();
        assert!(e.contains(expected), "{e}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_log_slower_than_the_loop_is_held_as_the_fit_says() {
    let dir = workdir("coarse");
    // The loop at the logger's 5 ms: each logged command is what the valve got, held.
    let own = diagnosed(&recorded(&dir, "own", 5e-3, Logger::default()), &ReadOptions::default());
    // A 1 kHz loop logged every 10 ms: the command changed between samples.
    let fast = diagnosed(&recorded_with(&dir, "fast", vec![], 12.0, 1e-2, Logger { loop_time: Some(1e-3), ..Logger::default() }), &ReadOptions::default());
    let (own_s, fast_s) = (&own.reading.sampling, &fast.reading.sampling);
    assert_eq!(own_s.command_hold, CommandHold::ZeroOrder, "{own_s:?}");
    assert_eq!(fast_s.command_hold, CommandHold::FirstOrder, "{fast_s:?}");
    let [zero, first] = fast_s.command_hold_fit.expect("fitted");
    assert!(first < 0.5 * zero, "{zero} {first}");
    assert!(fast.details.summary.contains("Command hold: first-order"), "{}", fast.details.summary);
    names_the_offset(&own, "the loop at the logger's rate");
    std::fs::remove_dir_all(&dir).unwrap();
}
