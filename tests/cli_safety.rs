//! Nothing lost, nothing absurd accepted (issue #15): outputs that would destroy inputs,
//! stale report files, supplies and inputs out of range, unbounded work, integrator
//! failures without a cause, and column messages for the wrong kind of recording.

use std::path::{Path, PathBuf};
use std::process::Command;
use tempfile::TempDir;

fn waterjoint(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_waterjoint")).args(args).output().unwrap();
    let text = String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    (out.status.code().unwrap_or(-1), text)
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn write(dir: &Path, name: &str, content: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, content).unwrap();
    path
}

/// Exit 2, a message with every `expected` piece, and `kept` files unchanged.
fn refused(args: &[&str], expected: &[&str], kept: &[(&Path, &str)]) {
    let (code, text) = waterjoint(args);
    assert_eq!(code, 2, "{args:?}: {text}");
    for e in expected {
        assert!(text.contains(e), "{args:?}: expected '{e}' in: {text}");
    }
    for (path, content) in kept {
        assert_eq!(std::fs::read_to_string(path).unwrap(), *content, "{args:?} changed {}", path.display());
    }
}

const INPUT: &str = "time,u\n0,0\n0.01,0.1\n0.02,0.1\n";

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

#[test]
fn record_refuses_truth_onto_the_recording() {
    let dir = TempDir::new().unwrap();
    let rec = dir.path().join("r.csv");
    let dotted = format!("{}/./r.csv", s(dir.path()));
    refused(&["record", "--duration", "1", "--out", s(&rec), "--truth", s(&rec)], &["--truth", "--out", "r.csv", "same file"], &[]);
    refused(&["record", "--duration", "1", "--out", s(&rec), "--truth", &dotted], &["same file"], &[]);
    assert!(!rec.exists(), "refused before any work");
    std::fs::write(&rec, "old").unwrap();
    refused(&["record", "--duration", "1", "--out", s(&rec), "--truth", s(&rec)], &["same file"], &[(&rec, "old")]);
}

#[test]
fn an_output_that_is_an_input_is_refused() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let input = write(d, "in.csv", INPUT);
    let kept = [(input.as_path(), INPUT)];
    refused(&["simulate", "--input", s(&input), "--out", s(&input)], &["--out", "--input", "in.csv", "same file"], &kept);
    let dotted = format!("{}/sub/../in.csv", s(d));
    std::fs::create_dir(d.join("sub")).unwrap();
    refused(&["simulate", "--input", s(&input), "--out", &dotted], &["same file"], &kept);
    std::os::unix::fs::symlink(&input, d.join("link.csv")).unwrap();
    refused(&["simulate", "--input", s(&d.join("link.csv")), "--out", s(&input)], &["same file"], &kept);
    std::fs::hard_link(&input, d.join("hard.csv")).unwrap();
    refused(&["simulate", "--input", s(&input), "--out", s(&d.join("hard.csv"))], &["same file"], &kept);

    // diagnose: --json onto the recording, a report directory holding the recording or the JSON
    let rec = write(d, "rec.csv", INPUT);
    let rec_kept = [(rec.as_path(), INPUT)];
    refused(&["diagnose", s(&rec), "--json", s(&rec)], &["--json", "the recording", "same file"], &rec_kept);
    refused(&["diagnose", s(&rec), "--report", s(d)], &["--report", "contains the recording"], &rec_kept);
    refused(&["diagnose", s(&rec), "--report", s(&d.join("sub")), "--json", s(&d.join("sub/d.json"))], &["contains --json"], &rec_kept);

    // package: the FMU onto the library it ships
    let library = write(d, "lib.so", "not a library");
    refused(&["package", "--library", s(&library), "--out", s(&library)], &["--out", "--library", "same file"], &[(&library, "not a library")]);
}

#[test]
fn outputs_keep_permissions_and_links() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let input = write(d, "in.csv", INPUT);
    let real = write(d, "real.csv", "old");
    std::os::unix::fs::symlink(&real, d.join("out.csv")).unwrap();
    let (code, text) = waterjoint(&["simulate", "--input", s(&input), "--out", s(&d.join("out.csv"))]);
    assert_eq!(code, 0, "{text}");
    assert!(std::fs::symlink_metadata(d.join("out.csv")).unwrap().file_type().is_symlink(), "the link stays a link");
    assert!(std::fs::read_to_string(&real).unwrap().starts_with("time,theta"));
    use std::os::unix::fs::PermissionsExt;
    assert_eq!(std::fs::metadata(&real).unwrap().permissions().mode() & 0o044, 0o044, "readable as File::create makes it");
    assert_eq!(names(d), ["in.csv", "out.csv", "real.csv"], "no temporary left");
    // A device cannot be replaced: it is written directly.
    let (code, text) = waterjoint(&["simulate", "--input", s(&input), "--out", "/dev/stdout"]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("time,theta,omega"), "{text}");
}

#[test]
fn a_second_report_leaves_nothing_stale() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let (joint, valve, report) = (d.join("joint.csv"), d.join("valve.csv"), d.join("report"));
    let (code, text) = waterjoint(&["record", "--duration", "2", "--seed", "3", "--out", s(&joint)]);
    assert_eq!(code, 0, "{text}");
    let (code, text) = waterjoint(&["record", "--preset", "cea_pressure_valve", "--duration", "3", "--out", s(&valve)]);
    assert_eq!(code, 0, "{text}");
    let (code, text) = waterjoint(&["diagnose", s(&joint), "--report", s(&report)]);
    assert_eq!(code, 0, "{text}");
    assert_eq!(names(&report), ["before_after.svg", "index.html", "report.md", "residuals.svg", "signals.svg"]);
    let (code, text) = waterjoint(&["diagnose", s(&valve), "--report", s(&report)]);
    assert_eq!(code, 0, "{text}");
    assert_eq!(names(&report), ["gain.svg", "index.html", "report.md", "signals.svg"], "the joint report's plots are gone");
    assert!(std::fs::read_to_string(report.join("report.md")).unwrap().contains("valve.csv"));
    assert_eq!(names(d), ["joint.csv", "report", "valve.csv"], "no temporary left");

    // A directory with files no report writes is not replaced.
    write(&report, "notes.txt", "mine");
    refused(&["diagnose", s(&joint), "--report", s(&report)], &["--report", "notes.txt", "new or empty directory"], &[(&report.join("notes.txt"), "mine")]);
}

#[test]
fn supply_columns_are_checked_row_by_row() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    for (name, content, expected) in [
        ("zero.csv", "time,u,p_S\n0,0,2e7\n0.01,0,0\n", ":3:3: p_S = 0 Pa is outside its range 1000..1e9 Pa"),
        ("below.csv", "time,u,p_S,p_T\n0,0,2e7,1e5\n0.01,0,5e4,1e5\n", ":3:3: p_S = 50000 Pa does not exceed p_T = 100000 Pa"),
        ("negative.csv", "time,u,p_S,p_T\n0,0,2e7,-1e5\n", ":2:4: p_T = -100000 Pa is outside its range 1..5e8 Pa"),
        ("vapour.csv", "time,u,p_T\n0,0,1e5\n0.01,0,1000\n", ":3:3: p_T = 1000 Pa is below the vapour pressure fluid.p_vap = 2300 Pa"),
        ("set.csv", "time,u,p_S\n0,0,2e7\n0.01,0,1e7\n", ":3:3: p_S = 1e7 Pa does not exceed p_T = 1.5e7 Pa"),
    ] {
        let input = write(d, name, content);
        let mut args = vec!["simulate", "--input", s(&input), "--out", "/dev/null/never"];
        if name == "set.csv" {
            args.extend(["--set", "p_T=1.5e7"]);
        }
        refused(&args, &[name, expected], &[]);
    }
}

#[test]
fn recorded_supply_below_tank_is_refused() {
    let dir = TempDir::new().unwrap();
    let rec = dir.path().join("rec.csv");
    let (code, text) = waterjoint(&["record", "--duration", "2", "--out", s(&rec)]);
    assert_eq!(code, 0, "{text}");
    let table = std::fs::read_to_string(&rec).unwrap();
    let edit = |row: usize, column: usize, value: &str| {
        let mut lines: Vec<String> = table.lines().map(String::from).collect();
        let mut fields: Vec<&str> = lines[row + 1].split(',').collect();
        fields[column] = value;
        lines[row + 1] = fields.join(",");
        lines.join("\n") + "\n"
    };
    // columns: time,u,theta,p_A,p_B,p_S,p_T
    let bad = write(dir.path(), "bad_supply.csv", &edit(700, 5, "0"));
    refused(&["diagnose", s(&bad)], &["bad_supply.csv:702:6: p_S = 0 Pa does not exceed p_T"], &[]);
    let bad = write(dir.path(), "bad_tank.csv", &edit(10, 6, "-50"));
    refused(&["diagnose", s(&bad)], &["bad_tank.csv:12:7: p_T = -50 Pa is below 0"], &[]);
    let bad = write(dir.path(), "bad_u.csv", &edit(20, 1, "1e308"));
    refused(&["diagnose", s(&bad)], &["bad_u.csv:22:2: u = 1e308 is outside its range"], &[]);
}

#[test]
fn work_is_bounded_before_it_starts() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let out = d.join("out.csv");
    let long = write(d, "long.csv", "time,u\n0,0\n1e7,0.1\n");
    refused(&["simulate", "--input", s(&long), "--out", s(&out)], &["spans 1e7 s", "limit of 100000 s", "--max-time"], &[]);
    let huge = write(d, "huge.csv", "time,u\n0,0\n1e308,0.1\n");
    refused(&["simulate", "--input", s(&huge), "--out", s(&out)], &["spans 1e308 s"], &[]);
    refused(&["simulate", "--input", s(&long), "--out", s(&out), "--max-time", "1e8"], &["1e10 rows", "limit of 1e7 rows", "--max-rows"], &[]);
    let input = write(d, "in.csv", INPUT);
    refused(&["simulate", "--input", s(&input), "--out", s(&out), "--max-rows", "20"], &["21 rows", "limit of 20 rows"], &[]);
    assert!(!out.exists());
    let (code, text) = waterjoint(&["simulate", "--input", s(&input), "--out", s(&out), "--max-rows", "21"]);
    assert_eq!(code, 0, "{text}");
    for step in ["0", "-1", "NaN", "1e-300", "1e300", "inf"] {
        refused(&["simulate", "--input", s(&input), "--out", s(&out), "--step", step], &[&format!("--step {step}: must be between 1e-9 and 1e6 s")], &[]);
    }
    for tolerance in ["0", "-1", "NaN", "1e-300", "1e300"] {
        refused(&["simulate", "--input", s(&input), "--out", s(&out), "--tolerance", tolerance], &[&format!("--tolerance {tolerance}: must be between 1e-12 and 0.1")], &[]);
    }
    refused(&["simulate", "--input", s(&input), "--out", s(&out), "--max-rows", "0"], &["--max-rows 0"], &[]);
}

#[test]
fn inputs_outside_their_range_are_refused() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    for (name, content, expected) in [
        ("tau.csv", "time,u,tau_ext\n0,0,0\n0.01,0,1e308\n", ":3:3: tau_ext = 1e308 N.m is outside its range -1e6..1e6 N.m"),
        ("u.csv", "time,u\n0,0\n0.01,-50\n", ":3:2: u = -50 is outside its range -10..10"),
        ("inf.csv", "time,u\n0,0\n0.01,inf\n", ":3:2: value in column 'u' is not finite"),
        ("nan.csv", "time,u\n0,NaN\n", ":2:2: value in column 'u' is not finite"),
        ("crlf.csv", "time,u\r\n0,0\r\n0.01,x\r\n", ":3:2: 'x' in column 'u' is not a number"),
    ] {
        let input = write(d, name, content);
        refused(&["simulate", "--input", s(&input), "--out", s(&d.join("out.csv"))], &[name, expected], &[]);
    }
}

#[test]
fn a_pipe_is_read_as_input() {
    let dir = TempDir::new().unwrap();
    let fifo = dir.path().join("in.fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let writer = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::write(fifo, INPUT).unwrap())
    };
    let out = dir.path().join("out.csv");
    let (code, text) = waterjoint(&["simulate", "--input", s(&fifo), "--out", s(&out)]);
    writer.join().unwrap();
    assert_eq!(code, 0, "{text}");
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 22);
}

#[test]
fn diagnosis_checks_sampling_and_duration_first() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let rec = d.join("rec.csv");
    let (code, text) = waterjoint(&["record", "--duration", "2", "--out", s(&rec)]);
    assert_eq!(code, 0, "{text}");
    let table = std::fs::read_to_string(&rec).unwrap();
    let scaled = |factor: f64| {
        let mut lines = table.lines();
        let mut out = format!("{}\n", lines.next().unwrap());
        for line in lines {
            let (t, rest) = line.split_once(',').unwrap();
            out += &format!("{},{rest}\n", t.parse::<f64>().unwrap() * factor);
        }
        out
    };
    let ms = write(d, "ms.csv", &scaled(1000.0));
    refused(&["diagnose", s(&ms)], &["ms.csv:3:1: sampling interval 1 s: expected 0.1-10 ms; is the time column in ms?"], &[]);
    let us = write(d, "us.csv", &scaled(1e-3));
    refused(&["diagnose", s(&us)], &["sampling interval 1e-6 s: expected 0.1-10 ms; is the time column in s?"], &[]);
    let mut long = String::from("time,u,theta\n");
    for k in 0..=60_010 {
        long += &format!("{},0,0\n", k as f64 * 0.01);
    }
    let long = write(d, "long.csv", &long);
    refused(&["diagnose", s(&long)], &["long.csv:60003:1: time 600.01 s is more than 600 s after the start"], &[]);
    let short = write(d, "short.csv", &scaled(0.2));
    refused(&["diagnose", s(&short)], &["short.csv:", "lasts 0.4 s: a diagnosis needs at least 1 s"], &[]);
}

#[test]
fn integrator_failures_name_where_and_why() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let out = write(d, "out.csv", "old");
    let torque = write(d, "torque.csv", "time,u,tau_ext\n0,0,0\n0.1,0,1e6\n0.5,0,1e6\n");
    let (code, text) = waterjoint(&["simulate", "--input", s(&torque), "--out", s(&out)]);
    assert_eq!(code, 1, "{text}");
    for expected in ["step size underflow", "states: x_v = ", "theta = ", "inputs: u = 0, i = 0 mA, tau_ext = 1e6 N.m", "likely cause: tau_ext = 1e6 N.m is 768 times the largest torque", "left as it was"] {
        assert!(text.contains(expected), "expected '{expected}' in: {text}");
    }
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");

    // A start far beyond the end stop: refused up front, naming the value and the stops.
    let input = write(d, "in.csv", "time,u\n0,0\n0.5,0\n");
    refused(&["simulate", "--input", s(&input), "--out", s(&out), "--set", "theta_0=10"], &["theta_0 = 10", "inside the end stops [-2.35619449, 2.35619449] rad"], &[]);
}

#[test]
fn column_messages_fit_the_kind_of_recording() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let bench = write(d, "bench.csv", "time,i,p_1\n0,0,1e5\n");
    refused(&["diagnose", s(&bench)], &["bench.csv:1: missing required column 'p_2'", "pressure-valve bench recording"], &[]);
    let (_, text) = waterjoint(&["diagnose", s(&bench)]);
    assert!(!text.contains("unknown column"), "{text}");
    let bench = write(d, "bench2.csv", "time,i\n0,0\n");
    refused(&["diagnose", s(&bench)], &["missing required columns 'p_1', 'p_2'"], &[]);
    let joint = write(d, "joint.csv", "time,u,p_A\n0,0,1e5\n");
    refused(&["diagnose", s(&joint)], &["joint.csv:1: missing required column 'theta'", "joint rig recording"], &[]);
    // Another kind's column in a joint recording is one the diagnosis does not use: ignored.
    let mixed = write(d, "mixed.csv", "time,u,theta,i\n0,0,0,0\n");
    refused(&["diagnose", s(&mixed)], &["1 samples: a diagnosis needs at least 1000"], &[]);
    assert!(!waterjoint(&["diagnose", s(&mixed)]).1.contains("unknown column"));
}

#[test]
fn pressure_valve_figures_are_swapped_in() {
    let dir = TempDir::new().unwrap();
    let out = dir.path().join("pv");
    for _ in 0..2 {
        let (code, text) = waterjoint(&["pressure-valve", "--out", s(&out)]);
        assert_eq!(code, 0, "{text}");
    }
    let listed = ["README.md", "bode.csv", "bode.svg", "eq30_fit.csv", "eq30_fit_75.svg", "gain_curve.csv", "gain_curve.svg", "summary.json"];
    assert_eq!(names(&out), listed);
    assert_eq!(names(dir.path()), ["pv"], "no temporary left");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for file in summary["files"].as_array().unwrap() {
        assert!(Path::new(file.as_str().unwrap()).starts_with(&out), "{file} is not under {}", out.display());
    }
    write(&out, "mine.txt", "mine");
    refused(&["pressure-valve", "--out", s(&out)], &["mine.txt", "new or empty directory"], &[(&out.join("mine.txt"), "mine")]);
}
