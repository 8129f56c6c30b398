//! Runs scripts/valgrind (a full simulation of the cdylib under valgrind memcheck,
//! failing on any byte definitely or indirectly lost) when valgrind is installed, so
//! that CI (`cargo test`) runs it where it can. Skips with a message otherwise.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn valgrind_memcheck_of_a_full_simulation() {
    if Command::new("valgrind").arg("--version").output().is_err() {
        println!("SKIPPED: valgrind is not installed");
        return;
    }
    // target/<profile>/deps/fmi_valgrind-* -> target/<profile>/libwaterjoint.so
    let exe = std::env::current_exe().unwrap();
    let lib: PathBuf = exe.parent().and_then(|d| d.parent()).unwrap().join("libwaterjoint.so");
    if !lib.exists() {
        println!("SKIPPED: {} not built", lib.display());
        return;
    }
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scripts/valgrind");
    let out = Command::new(&script).arg(&lib).output().expect("run scripts/valgrind");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    println!("{text}");
    assert!(out.status.success(), "scripts/valgrind failed:\n{text}");
    assert!(text.contains("0 bytes definitely lost") || text.contains("SKIPPED"), "{text}");
}
