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
