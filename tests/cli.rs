//! The `waterjoint simulate` command: reproduction of a conformance vector and
//! clear errors on malformed input.

mod common;
use std::path::PathBuf;
use std::process::Command;
use waterjoint::table::Table;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("waterjoint-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn waterjoint(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_waterjoint")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn simulate_reproduces_maestro_load_steps() {
    let dir = temp_dir("load-steps");
    let reference = common::load_vector("maestro_load_steps");
    let inputs = Table {
        columns: vec!["time".into(), "u".into(), "tau_ext".into()],
        rows: reference.rows.iter().map(|r| r[..3].to_vec()).collect(),
    };
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    inputs.write(&input).unwrap();
    let (code, stderr) = waterjoint(&[
        "simulate", "--preset", "maestro_water", "--input", input.to_str().unwrap(), "--out", output.to_str().unwrap(),
        "--set", "load.M_x=0", "--set", "theta_0=0.5",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let names: Vec<&str> = waterjoint::joints::rotary_model::OUTPUTS.iter().map(|o| o.0).collect();
    let result = Table::read(&output, &["time"], &names).unwrap();
    assert_eq!(result.rows.len(), reference.rows.len());
    let (mut d_theta, mut d_p): (f64, f64) = (0.0, 0.0);
    for (a, b) in result.rows.iter().zip(&reference.rows) {
        assert!((a[0] - b[0]).abs() < 1e-12);
        d_theta = d_theta.max((a[1] - b[6]).abs());
        d_p = d_p.max((a[3] - b[4]).abs()).max((a[4] - b[5]).abs());
    }
    // Default tolerance bounds, x10 for this vector that reaches the cavitation floor.
    assert!(d_theta <= 1e-3, "|dtheta| = {d_theta}");
    assert!(d_p <= 1e5, "|dp| = {d_p}");
}

#[test]
fn malformed_inputs_are_located_and_exit_2() {
    let dir = temp_dir("malformed");
    let cases: &[(&str, &str, &str)] = &[
        ("bad_header.csv", "time,valve\n0,0\n", ":1:2: unknown column 'valve'"),
        ("not_number.csv", "time,u\n0,0\n0.001,x1\n", ":3:2: 'x1' in column 'u' is not a number"),
        ("time_back.csv", "time,u\n0,0\n0.002,0\n0.001,0\n", ":4:1: time 0.001 does not increase"),
        ("missing_u.csv", "time,tau_ext\n0,0\n", ":1: missing required column 'u'"),
        ("short_row.csv", "time,u,tau_ext\n0,0,0\n0.001,0\n", ":3"),
        ("nan.csv", "time,u\n0,NaN\n", ":2:2: value in column 'u' is not finite"),
        ("empty.csv", "time,u\n", "no data rows"),
    ];
    for (file, content, expected) in cases {
        let path = dir.join(file);
        std::fs::write(&path, content).unwrap();
        let (code, stderr) =
            waterjoint(&["simulate", "--input", path.to_str().unwrap(), "--out", dir.join("o.csv").to_str().unwrap()]);
        assert_eq!(code, 2, "{file}: {stderr}");
        assert!(stderr.contains(expected) && stderr.contains(file), "{file}: {stderr}");
    }
    let good = dir.join("good.csv");
    std::fs::write(&good, "time,u\n0,0\n0.01,0.1\n").unwrap();
    let out = dir.join("o.csv");
    for (args, expected) in [
        (vec!["--set", "valve.nope=1"], "unknown parameter 'valve.nope'"),
        (vec!["--set", "actuator.D=-1"], "actuator.D = -1 is out of range"),
        (vec!["--set", "load.J"], "expected NAME=VALUE"),
        (vec!["--preset", "oil"], "unknown preset 'oil'"),
        (vec!["--step", "0"], "--step 0"),
    ] {
        let mut full = vec!["simulate", "--input", good.to_str().unwrap(), "--out", out.to_str().unwrap()];
        full.extend(args);
        let (code, stderr) = waterjoint(&full);
        assert_eq!(code, 2, "{stderr}");
        assert!(stderr.contains(expected), "{stderr}");
    }
}

/// `simulate --preset cea_linear_*`: the linear joint's columns in and out, the same run
/// as through `Joint` directly, and its own columns' checks.
#[test]
fn simulate_runs_the_linear_joint() {
    use waterjoint::joints::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint};
    use waterjoint::joints::Joint;
    let dir = temp_dir("linear");
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, "time,u,F_ext\n0,0,0\n0.1,1,0\n0.5,-0.5,2000\n0.8,0,0\n").unwrap();
    for preset in ["cea_linear_with_passive", "cea_linear_without_passive"] {
        let (code, stderr) = waterjoint(&["simulate", "--preset", preset, "--input", input.to_str().unwrap(), "--out", output.to_str().unwrap()]);
        assert_eq!(code, 0, "{stderr}");
        let names: Vec<&str> = waterjoint::joints::linear_model::OUTPUTS.iter().map(|o| o.0).collect();
        let result = Table::read(&output, &["time"], &names).unwrap();
        assert_eq!(result.rows.len(), 801);
        // the same inputs held through the joint itself, stopping at the same output times
        let (p, s) = LinearAssembly::preset(preset).unwrap();
        let inputs = LinearInputs { u: 0.0, f_ext: 0.0, p_s: s.p_s, p_t: s.p_t };
        let mut joint: LinearJoint = Joint::new(p, inputs, &LinearInitial { x: 0.6, ..Default::default() }, 1e-6, 0.0).unwrap();
        for k in 1..=800 {
            let t = k as f64 * 1e-3;
            joint.advance_to(t).unwrap();
            match k {
                100 => (joint.inputs.u, joint.inputs.f_ext) = (1.0, 0.0),
                500 => (joint.inputs.u, joint.inputs.f_ext) = (-0.5, 2000.0),
                800 => (joint.inputs.u, joint.inputs.f_ext) = (0.0, 0.0),
                _ => {}
            }
        }
        let last = result.rows.last().unwrap();
        assert_eq!(last[1], joint.state.y[LinearAssembly::X], "{preset}: x at 0.8 s");
        assert!(result.rows.iter().any(|r| r[2] > 0.7), "{preset}: the full command moves the joint at its saturated speed");
    }
    std::fs::write(&input, "time,u,tau_ext\n0,0,0\n").unwrap();
    let (code, stderr) = waterjoint(&["simulate", "--preset", "cea_linear_with_passive", "--input", input.to_str().unwrap(), "--out", output.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("unknown column 'tau_ext'") && stderr.contains("time,u,F_ext,p_S,p_T"), "{stderr}");
    std::fs::write(&input, "time,u,F_ext\n0,0,1e8\n").unwrap();
    let (code, stderr) = waterjoint(&["simulate", "--preset", "cea_linear_with_passive", "--input", input.to_str().unwrap(), "--out", output.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("F_ext = 1e8 N is outside its range"), "{stderr}");
    let (code, stderr) = waterjoint(&["simulate", "--preset", "cea_linear_with_passive", "--set", "x_0=5", "--input", input.to_str().unwrap(), "--out", output.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("x_0 = 5"), "{stderr}");
}

/// `record` and `diagnose` take the linear joint's presets: a recording with the simulate
/// CSV's names and units, diagnosed by the linear bench; a linear recording against a
/// rotary preset, a position in mm and rotary-only flags are refused by name.
#[test]
fn record_and_diagnose_take_the_linear_presets() {
    let dir = temp_dir("linear-record");
    let (rec, truth, json) = (dir.join("rec.csv"), dir.join("truth.json"), dir.join("diagnosis.json"));
    let rec_s = rec.to_str().unwrap();
    let (code, stderr) = waterjoint(&["record", "--preset", "cea_linear_without_passive", "--seed", "2", "--duration", "3", "--out", rec_s, "--truth", truth.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let table = Table::read(&rec, &["time", "u", "x", "p_A", "p_B", "p_S", "p_T"], &[]).unwrap();
    assert_eq!(table.rows.len(), 3001);
    let x = table.column("x").unwrap();
    assert!(x.iter().all(|v| (0.0..=1.2).contains(v)) && x.iter().any(|v| (v - x[0]).abs() > 0.1), "x in m, moving");
    assert!(table.column("p_A").unwrap().iter().all(|&p| p > 1e4 && p <= 350e5), "absolute pressures in Pa, at most the 350 bar full scale");
    let (code, stderr) = waterjoint(&["diagnose", "--preset", "cea_linear_without_passive", rec_s, "--json", json.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let result: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(result["verdict"], "none", "{result}");
    assert!(result["noise"]["x"].as_f64().unwrap() > 0.0);

    let (code, stderr) = waterjoint(&["diagnose", "--preset", "maestro_water", rec_s]);
    assert_eq!(code, 2);
    assert!(stderr.contains("linear joint recording") && stderr.contains("cea_linear_without_passive"), "{stderr}");
    let in_mm = dir.join("mm.csv");
    let text = std::fs::read_to_string(&rec).unwrap();
    let mut lines = text.lines();
    let mut mm = lines.next().unwrap().to_string() + "\n";
    for line in lines {
        let mut fields: Vec<String> = line.split(',').map(String::from).collect();
        fields[2] = format!("{}", fields[2].parse::<f64>().unwrap() * 1e3);
        mm += &(fields.join(",") + "\n");
    }
    std::fs::write(&in_mm, &mm).unwrap();
    let (code, stderr) = waterjoint(&["diagnose", "--preset", "cea_linear_without_passive", in_mm.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("x must be in m"), "{stderr}");
    // the header's unit converts it
    std::fs::write(&in_mm, mm.replacen("time,u,x,", "time,u,x[mm],", 1)).unwrap();
    let (code, stderr) = waterjoint(&["diagnose", "--preset", "cea_linear_without_passive", in_mm.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let (code, stderr) = waterjoint(&["record", "--preset", "cea_linear_with_passive", "--physics", "dead_time", "--out", rec_s]);
    assert_eq!(code, 2);
    assert!(stderr.contains("rotary rig's") && stderr.contains("loaded_seal_friction"), "{stderr}");
    let (code, stderr) = waterjoint(&["record", "--preset", "cea_linear_with_passive", "--effect", "pilot_leakage", "--out", rec_s]);
    assert_eq!(code, 2);
    assert!(stderr.contains("viscous_friction"), "{stderr}");
}
