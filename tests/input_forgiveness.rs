//! Input as users bring it (issue 26, item 4): a spreadsheet export read as such, an empty
//! file called empty, a misspelt `--set` name with its likely target, gauge pressures without
//! `--gauge` with the hint, and `simulate` taking the header units `diagnose` takes.

mod common;
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("waterjoint-input-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Exit code, stdout and stderr.
fn waterjoint(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_waterjoint")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn practice() -> PathBuf {
    common::data_dir().join("recordings").join("practice").join("case_00.csv")
}

/// The practice recording with each line rewritten by `line`.
fn rewritten(dir: &Path, name: &str, line: impl Fn(usize, &str) -> String) -> PathBuf {
    let text = std::fs::read_to_string(practice()).unwrap();
    let out: Vec<String> = text.lines().enumerate().map(|(k, l)| line(k, l)).collect();
    let path = dir.join(name);
    std::fs::write(&path, out.join("\n") + "\n").unwrap();
    path
}

#[test]
fn a_spreadsheet_export_is_read_and_said_so() {
    let dir = temp_dir("spreadsheet");
    let excel = rewritten(&dir, "excel.csv", |_, l| l.replace(',', ";").replace('.', ","));
    let (code, words, stderr) = waterjoint(&["diagnose", excel.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(words.contains("Read as a spreadsheet export: ';' between the columns, ',' as the decimal mark."), "{words}");
    let (_, plain, _) = waterjoint(&["diagnose", practice().to_str().unwrap()]);
    let verdict = |w: &str| w.lines().next().unwrap_or_default().to_string();
    assert_eq!(verdict(&words), verdict(&plain), "the same verdict as the plain CSV");
}

#[test]
fn an_empty_file_is_called_empty() {
    let dir = temp_dir("empty");
    for (name, text) in [("empty.csv", ""), ("blank.csv", "\n  \n")] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        for command in [vec!["diagnose", path.to_str().unwrap()], vec!["simulate", "--preset", "maestro_water", "--input", path.to_str().unwrap(), "--out", dir.join("o.csv").to_str().unwrap()]] {
            let (code, _, stderr) = waterjoint(&command);
            assert_eq!(code, 2, "{stderr}");
            assert!(stderr.contains("empty file: no header and no data"), "{command:?}: {stderr}");
        }
    }
}

#[test]
fn a_misspelt_set_name_gets_its_likely_target() {
    let (code, _, stderr) = waterjoint(&["diagnose", practice().to_str().unwrap(), "--set", "load.j=0.1"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("unknown parameter 'load.j'; did you mean load.J?"), "{stderr}");
    let (_, _, stderr) = waterjoint(&["diagnose", practice().to_str().unwrap(), "--set", "nothing.like.this=1"]);
    assert!(!stderr.contains("did you mean"), "{stderr}");
}

#[test]
fn gauge_pressures_without_the_flag_get_the_hint() {
    let dir = temp_dir("gauge");
    let header = std::fs::read_to_string(practice()).unwrap().lines().next().unwrap().to_string();
    let pressure: Vec<bool> = header.split(',').map(|c| c.starts_with("p_")).collect();
    let gauge = rewritten(&dir, "gauge.csv", |k, l| {
        if k == 0 {
            return l.to_string();
        }
        let fields: Vec<String> = l.split(',').zip(&pressure).map(|(v, &p)| if p { format!("{}", v.parse::<f64>().unwrap() - 101325.0) } else { v.to_string() }).collect();
        fields.join(",")
    });
    let (code, _, stderr) = waterjoint(&["diagnose", gauge.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("is below 0") && stderr.contains("pass --gauge") && stderr.contains("p_T[barg]"), "{stderr}");
    let (code, _, stderr) = waterjoint(&["diagnose", gauge.to_str().unwrap(), "--gauge"]);
    assert_eq!(code, 0, "with --gauge it reads: {stderr}");
}

#[test]
fn simulate_takes_the_header_units_diagnose_takes() {
    let dir = temp_dir("units");
    let (si, units) = (dir.join("si.csv"), dir.join("units.csv"));
    std::fs::write(&si, "time,u,p_S,p_T\n0,0,21000000,100000\n0.005,0.2,21000000,100000\n0.01,0.2,21000000,100000\n").unwrap();
    std::fs::write(&units, "time[ms],u,p_S[bar],p_T[bar]\n0,0,210,1\n5,0.2,210,1\n10,0.2,210,1\n").unwrap();
    let mut outputs = vec![];
    for input in [&si, &units] {
        let out = input.with_extension("out.csv");
        let (code, _, stderr) = waterjoint(&["simulate", "--preset", "maestro_water", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{stderr}");
        outputs.push(std::fs::read_to_string(out).unwrap());
    }
    assert_eq!(outputs[0], outputs[1], "ms and bar in the header are read as s and Pa");
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "time,u,p_S[xyz]\n0,0,1\n").unwrap();
    let (code, _, stderr) = waterjoint(&["simulate", "--preset", "maestro_water", "--input", bad.to_str().unwrap(), "--out", dir.join("o.csv").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("unknown unit 'xyz'; p_S accepts Pa"), "{stderr}");
}
