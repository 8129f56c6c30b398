//! The packaged FMU as a file: its archive layout, the shared library's
//! dynamic dependencies (`ldd`) and its exported FMI 2.0 symbols (`nm -D`).
//!
//! The FMU is packaged fresh into a temporary directory (never into fmu/) by the
//! `waterjoint package` subcommand of the profile under test, from that profile's
//! cdylib (target/<profile>/deps/libwaterjoint.so, see `cdylib()`).

use std::collections::BTreeSet;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{package_fmu, TempDir};

/// Every FMI 2.0 common and co-simulation function (fmi2Functions.h), 34 in all.
const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Libraries the FMU's .so may need: the C library and its companions, and the loader.
const ALLOWED_LIBS: [&str; 6] = ["libc.so", "libm.so", "libpthread.so", "libdl.so", "ld-linux", "linux-vdso"];

/// Entry names of the archive.
fn entries(fmu: &Path) -> Vec<String> {
    let archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).expect("the FMU is a zip archive");
    archive.file_names().map(|n| n.expect("entry name is UTF-8").into_owned()).collect()
}

/// Extracts one entry of the archive to `dest`.
fn extract(fmu: &Path, name: &str, dest: &Path) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut entry = archive.by_name(name).unwrap_or_else(|e| panic!("{name} not in the FMU: {e}"));
    let mut data = Vec::new();
    entry.read_to_end(&mut data).unwrap();
    std::fs::write(dest, data).unwrap();
}

/// The FMU's shared library, extracted from a freshly packaged archive.
fn packaged_library(tmp: &TempDir) -> PathBuf {
    let fmu = package_fmu(&tmp.0);
    let so = tmp.0.join("WaterJoint.so");
    extract(&fmu, "binaries/linux64/WaterJoint.so", &so);
    so
}

fn run(tool: &str, args: &[&str], file: &Path) -> String {
    let output = Command::new(tool)
        .args(args)
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {tool} (binutils/libc-bin must be installed): {e}"));
    assert!(output.status.success(), "{tool} {args:?} {} failed: {}", file.display(), String::from_utf8_lossy(&output.stderr));
    String::from_utf8(output.stdout).expect("UTF-8 tool output")
}

#[test]
fn archive_holds_description_binary_documentation_and_presets() {
    let tmp = TempDir::new("fmu-layout");
    let fmu = package_fmu(&tmp.0);
    let names = entries(&fmu);
    for required in ["modelDescription.xml", "binaries/linux64/WaterJoint.so", "documentation/index.html"] {
        assert!(names.iter().any(|n| n == required), "{required} missing from the FMU; entries: {names:?}");
    }
    let presets: Vec<&String> = names.iter().filter(|n| n.starts_with("resources/") && n.ends_with(".ssv")).collect();
    for preset in ["resources/maestro_water.ssv", "resources/iha_tapwater.ssv"] {
        assert!(presets.iter().any(|n| *n == preset), "{preset} missing from the FMU; entries: {names:?}");
    }
    // No Windows path separators and no absolute paths in the archive.
    for n in &names {
        assert!(!n.contains('\\') && !n.starts_with('/'), "bad entry name {n:?}");
    }
    // modelDescription.xml is the one the build generated (same GUID as the library's).
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let mut xml = String::new();
    archive.by_name("modelDescription.xml").unwrap().read_to_string(&mut xml).unwrap();
    assert!(xml.contains("modelIdentifier=\"WaterJoint\""), "modelIdentifier is not WaterJoint");
    assert!(
        xml.contains(&format!("guid=\"{}\"", waterjoint::fmi::guid())),
        "the packaged modelDescription.xml does not carry the library's GUID {}",
        waterjoint::fmi::guid()
    );
    let size = std::fs::metadata(&fmu).unwrap().len();
    println!("FMU size: {size} bytes, entries: {names:?}");
}

#[test]
fn shared_library_needs_only_the_c_library() {
    let tmp = TempDir::new("fmu-ldd");
    let so = packaged_library(&tmp);
    let ldd = run("ldd", &[], &so);
    let mut offending = vec![];
    for line in ldd.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if line.contains("statically linked") {
            continue;
        }
        let lib = line.split_whitespace().next().unwrap_or("");
        let base = lib.rsplit('/').next().unwrap_or(lib);
        if !ALLOWED_LIBS.iter().any(|allowed| base.starts_with(allowed)) {
            offending.push(line.to_string());
        }
    }
    println!("ldd WaterJoint.so:\n{ldd}");
    assert!(offending.is_empty(), "WaterJoint.so depends on more than libc/libm/libpthread/libdl: {offending:?}");
    assert!(!ldd.contains("not found"), "unresolved dependency: {ldd}");
}

#[test]
fn shared_library_exports_every_fmi2_cs_function() {
    let tmp = TempDir::new("fmu-nm");
    let so = packaged_library(&tmp);
    let nm = run("nm", &["-D", "--defined-only"], &so);
    // Lines are "<address> <type> <name>"; exported functions have type T (text).
    let exported: BTreeSet<&str> = nm
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            (f.len() == 3 && f[1] == "T").then_some(f[2])
        })
        .collect();
    let missing: Vec<&str> = FMI2_CS_FUNCTIONS.iter().copied().filter(|f| !exported.contains(f)).collect();
    assert!(missing.is_empty(), "WaterJoint.so does not export {missing:?}");
    let unexpected: Vec<&&str> = exported.iter().filter(|s| s.starts_with("fmi2") && !FMI2_CS_FUNCTIONS.contains(s)).collect();
    println!("{} of {} FMI 2.0 CS functions exported; other fmi2* symbols: {unexpected:?}", FMI2_CS_FUNCTIONS.len() - missing.len(), FMI2_CS_FUNCTIONS.len());
    // The model-exchange functions are not part of a CS-only FMU; exporting them would be harmless,
    // but nothing else named fmi2* should leak.
    let me_only = [
        "fmi2EnterEventMode",
        "fmi2NewDiscreteStates",
        "fmi2EnterContinuousTimeMode",
        "fmi2CompletedIntegratorStep",
        "fmi2SetTime",
        "fmi2SetContinuousStates",
        "fmi2GetDerivatives",
        "fmi2GetEventIndicators",
        "fmi2GetContinuousStates",
        "fmi2GetNominalsOfContinuousStates",
    ];
    let stray: Vec<&&&str> = unexpected.iter().filter(|s| !me_only.contains(s)).collect();
    assert!(stray.is_empty(), "unknown fmi2* symbols exported: {stray:?}");
}
