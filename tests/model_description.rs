//! The committed model_description/modelDescription.xml is the one the variables table
//! generates, so a review sees every change of the FMU's interface. Regenerate with
//! `WATERJOINT_BLESS=1 cargo test --release --test model_description`.

#[test]
fn committed_model_description_is_current() {
    let generated = waterjoint::fmi::model_description::xml();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("model_description/modelDescription.xml");
    if std::env::var_os("WATERJOINT_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(committed == generated, "{} is stale: regenerate it with WATERJOINT_BLESS=1 cargo test --release --test model_description", path.display());
    assert!(generated.contains(&format!("guid=\"{}\"", waterjoint::fmi::guid())));
}
