//! Links the FMU's shared library so that it needs nothing beyond libc and libm. The
//! model description is generated at run time from the variables table
//! (src/fmi/model_description.rs), where the GUID comes from too.

/// Links the unwinder statically, so the FMU's library needs nothing beyond libc and libm:
/// a `libgcc_s.a` (a copy of gcc's static unwinder libgcc_eh.a) found before the shared libgcc_s.
fn link_unwinder_statically(out_dir: &std::path::Path) {
    let Ok(output) = std::process::Command::new("cc").arg("-print-file-name=libgcc_eh.a").output() else { return };
    let eh = std::path::PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    if !eh.is_absolute() || !eh.exists() {
        println!("cargo:warning=libgcc_eh.a not found; the library will depend on libgcc_s.so");
        return;
    }
    let dir = out_dir.join("static-unwind");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(&eh, dir.join("libgcc_s.a")).unwrap();
    println!("cargo:rustc-link-search=native={}", dir.display());
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let out_dir = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap());
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") && std::env::var("CARGO_CFG_TARGET_ENV").as_deref() == Ok("gnu") {
        link_unwinder_statically(&out_dir);
    }
}
