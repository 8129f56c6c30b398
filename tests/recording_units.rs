//! A data logger's file as it comes (issue #14, item 6): header units, gauge pressures and
//! the logger's column names give the diagnosis of the same recording in SI units.

use std::path::{Path, PathBuf};
use std::process::Command;

const AMBIENT: f64 = 101_325.0;

fn waterjoint(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_waterjoint")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr)))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A recording the way a logger might write it: each SI column `name` becomes the header
/// `header` with its values `to_logger(si)`.
fn rewrite(si: &Path, out: &Path, columns: &[(&str, &str, fn(f64) -> f64)]) {
    let text = std::fs::read_to_string(si).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let plan: Vec<(&str, fn(f64) -> f64)> = header
        .iter()
        .map(|name| columns.iter().find(|c| c.0 == *name).map_or((*name, (|x| x) as fn(f64) -> f64), |c| (c.1, c.2)))
        .collect();
    let mut written = plan.iter().map(|p| p.0).collect::<Vec<_>>().join(",") + "\n";
    for line in lines {
        let row: Vec<String> = line.split(',').zip(&plan).map(|(v, p)| (p.1)(v.parse().unwrap()).to_string()).collect();
        written += &(row.join(",") + "\n");
    }
    std::fs::write(out, written).unwrap();
}

/// The verdict and the fitted parameters of its finding.
fn diagnosis(recording: &Path, extra: &[&str]) -> (String, Vec<(String, f64)>) {
    let json = recording.with_extension("json");
    let mut args = vec!["diagnose", s(recording), "--json", s(&json)];
    args.extend_from_slice(extra);
    let (code, text) = waterjoint(&args);
    assert_eq!(code, 0, "{text}");
    let result: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let verdict = result["verdict"].as_str().unwrap().to_string();
    let finding = result["findings"].as_array().unwrap().iter().find(|f| f["effect"] == verdict.as_str()).expect("the verdict's finding");
    // A rig finding names its parameters, a valve bench finding has one.
    let params = match finding["params"].as_object() {
        Some(params) => params.iter().map(|(k, v)| (k.clone(), v.as_f64().unwrap())).collect(),
        None => vec![(finding["param"].as_str().unwrap().to_string(), finding["value"].as_f64().unwrap())],
    };
    (verdict, params)
}

fn assert_same(reference: &(String, Vec<(String, f64)>), other: &(String, Vec<(String, f64)>), what: &str) {
    assert_eq!(reference.0, other.0, "{what}: verdict");
    assert_eq!(reference.1.len(), other.1.len(), "{what}: parameters");
    for ((name, a), (other_name, b)) in reference.1.iter().zip(&other.1) {
        assert_eq!(name, other_name);
        assert!((a - b).abs() <= 1e-6 * a.abs(), "{what}: {name} = {b}, in SI {a}");
    }
}

fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("waterjoint-units-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn recorded(dir: &Path) -> PathBuf {
    let si = dir.join("si.csv");
    let (code, text) = waterjoint(&["record", "--preset", "maestro_water", "--effect", "valve_offset", "--seed", "3", "--duration", "4", "--out", s(&si)]);
    assert_eq!(code, 0, "{text}");
    si
}

#[test]
fn a_loggers_units_gauge_pressures_and_names_diagnose_as_the_si_file() {
    let dir = workdir("same");
    let si = recorded(&dir);
    let reference = diagnosis(&si, &[]);
    assert_eq!(reference.0, "valve_offset");

    // Header units, every pressure gauge (--gauge), p_A in bar.
    let units = dir.join("units.csv");
    rewrite(&si, &units, &[
        ("time", "time[ms]", |t| t * 1e3),
        ("theta", "theta[deg]", f64::to_degrees),
        ("p_A", "p_A[bar]", |p| (p - AMBIENT) / 1e5),
        ("p_B", "p_B", |p| p - AMBIENT),
        ("p_S", "p_S[MPa]", |p| (p - AMBIENT) / 1e6),
        ("p_T", "p_T[psi]", |p| (p - AMBIENT) / 6894.757293168361),
    ]);
    assert_same(&reference, &diagnosis(&units, &["--gauge"]), "header units with --gauge");

    // The logger's names, mapped by --column, a unit in the map or in the header; one
    // column gauge by its unit, a different ambient for it.
    let named = dir.join("named.csv");
    rewrite(&si, &named, &[
        ("time", "Time", |t| t),
        ("u", "Cmd[%]", |u| u * 100.0),
        ("theta", "Angle", f64::to_degrees),
        ("p_A", "PressureA[bar(g)]", |p| (p - 95_000.0) / 1e5),
        ("p_S", "Supply", |p| p / 1e5),
    ]);
    let map = ["--column", "time=Time", "--column", "u=Cmd", "--column", "theta=Angle[deg]", "--column", "p_A=PressureA", "--column", "p_S=Supply[bara]"];
    let mut args = map.to_vec();
    args.extend(["--ambient", "95000"]);
    assert_same(&reference, &diagnosis(&named, &args), "--column with units");

    // Without the map the logger's names are refused, with the map that would read them.
    let (code, text) = waterjoint(&["diagnose", s(&named)]);
    assert_eq!(code, 2, "{text}");
    assert!(text.contains("named.csv:1:1: the first column must be 'time'") && text.contains("--column time=Time"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_pressure_valve_bench_recording_reads_with_units_too() {
    let dir = workdir("valve");
    let si = dir.join("bench.csv");
    let (code, text) = waterjoint(&["record", "--preset", "cea_pressure_valve", "--effect", "current_offset", "--seed", "3", "--duration", "3", "--out", s(&si)]);
    assert_eq!(code, 0, "{text}");
    let reference = diagnosis(&si, &[]);
    let units = dir.join("units.csv");
    rewrite(&si, &units, &[
        ("time", "t[ms]", |t| t * 1e3),
        ("i", "I[A]", |i| i / 1e3),
        ("p_1", "p_1[barg]", |p| (p - AMBIENT) / 1e5),
        ("p_2", "p_2[kPa]", |p| p / 1e3),
    ]);
    assert_same(&reference, &diagnosis(&units, &["--column", "time=t", "--column", "i=I"]), "bench units");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn wrong_units_and_column_maps_are_refused_by_name() {
    let dir = workdir("refused");
    let si = recorded(&dir);
    let refused = |header: (&str, &str), extra: &[&str], expected: &[&str]| {
        let bad = dir.join("bad.csv");
        rewrite(&si, &bad, &[(header.0, header.1, |x| x)]);
        let mut args = vec!["diagnose", s(&bad)];
        args.extend_from_slice(extra);
        let (code, text) = waterjoint(&args);
        assert_eq!(code, 2, "{text}");
        for e in expected {
            assert!(text.contains(e), "expected '{e}' in: {text}");
        }
    };
    refused(("theta", "theta[furlong]"), &[], &["bad.csv:1:3: column 'theta[furlong]': unknown unit 'furlong'; theta accepts rad, deg"]);
    refused(("theta", "theta[bar]"), &[], &["bad.csv:1:3: column 'theta[bar]': 'bar' is a pressure unit, but theta is an angle; theta accepts rad, deg"]);
    refused(("p_A", "p_A[deg]"), &[], &["'deg' is an angle unit, but p_A is a pressure; p_A accepts Pa, kPa, MPa, mbar, bar, psi"]);
    refused(("theta", "Angle"), &["--column", "angle=Angle"], &["--column 'angle=Angle': unknown target 'angle'; the targets are time, u, theta"]);
    refused(("theta", "Angle"), &["--column", "theta=Angel"], &["--column 'theta=Angel': no column 'Angel' in the header (time,u,Angle,"]);
    refused(("theta", "Angle"), &["--column", "theta=Angle", "--column", "omega=Angle"], &["--column 'omega=Angle': column 'Angle' is already mapped by --column 'theta=Angle'"]);
    refused(("theta", "Angle"), &["--column", "theta=Angle", "--column", "theta=u"], &["--column 'theta=u': theta is already mapped by --column 'theta=Angle'"]);
    refused(("theta", "Angle[deg]"), &["--column", "theta=Angle[rad]"], &["--column 'theta=Angle[rad]' gives the unit 'rad', the header 'Angle[deg]'"]);
    refused(("theta", "theta"), &["--ambient", "1.5"], &["--ambient 1.5: must be between 20000 and 120000 Pa"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
