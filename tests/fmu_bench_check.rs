//! benches/fmu_step_bench.c in its --check mode: the packaged FMU, driven through the
//! FMI 2.0 C ABI on the conformance and pressure-valve scenarios (full and reduced pilot stage), reports plausible
//! work counts through fmi2Terminate's log and meets the conformance bounds.

mod common;

use std::process::Command;

#[test]
fn c_bench_check_mode_finds_plausible_counts() {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    if Command::new(&cc).arg("--version").output().is_err() {
        println!("skipped: no C compiler ({cc}) to build benches/fmu_step_bench.c");
        return;
    }
    let dir = common::TempDir::new("bench-check");
    let fmu = common::package_fmu(&dir.0);
    let unzipped = dir.0.join("fmu");
    zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap().extract(&unzipped).unwrap();
    let exe = dir.0.join("fmu_step_bench");
    let source = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/fmu_step_bench.c");
    let built = Command::new(&cc).args(["-O2", "-o"]).arg(&exe).arg(&source).args(["-ldl", "-lm"]).status().unwrap();
    assert!(built.success(), "{cc} failed on {}", source.display());

    let out = Command::new(&exe)
        .arg("--check")
        .arg("--vectors")
        .arg(common::data_dir().join("conformance"))
        .arg(format!("fmu={}", unzipped.display()))
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "fmu_step_bench --check failed");
    assert_eq!(stdout.lines().filter(|l| l.contains(" fmu ")).count(), 12, "six scenarios at two tolerances");
}
