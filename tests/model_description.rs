//! The committed model_description/*.xml are the ones the variables tables generate, so a
//! review sees every change of an FMU's interface: modelDescription.xml (WaterJoint.fmu)
//! WaterLinearJoint.xml and WaterEhaRig.xml, and the FMI 3.0 FMUs' WaterJoint3.xml,
//! WaterLinearJoint3.xml and WaterEhaRig3.xml. Regenerate with
//! `WATERJOINT_BLESS=1 cargo test --release --test model_description`.

use waterjoint::fmi::model_description::xml_of;
use waterjoint::fmi::model_description3::xml3_of;
use waterjoint::fmi::variables::instantiation_token_of;
use waterjoint::fmi::guid_of;
use waterjoint::joints::JointDescriptor;
use waterjoint::joints::eha_model::EhaModel;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::RotaryModel;

fn check_committed<M: JointDescriptor>(file: &str) {
    let generated = xml_of::<M>();
    compare_committed(file, &generated);
    assert!(generated.contains(&format!("guid=\"{}\"", guid_of::<M>())));
    assert!(generated.contains(&format!("modelIdentifier=\"{}\"", M::IDENTIFIER)));
}

fn compare_committed(file: &str, generated: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("model_description").join(file);
    if std::env::var_os("WATERJOINT_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(committed == generated, "{} is stale: regenerate it with WATERJOINT_BLESS=1 cargo test --release --test model_description", path.display());
}

fn check_committed3<M: JointDescriptor>(file: &str) {
    let generated = xml3_of::<M>();
    compare_committed(file, &generated);
    assert!(generated.contains(&format!("instantiationToken=\"{}\"", instantiation_token_of::<M>())));
    assert_ne!(instantiation_token_of::<M>(), guid_of::<M>(), "each standard's FMU has its own token");
    // one value-reference space across every type
    let mut vrs: Vec<u32> = generated
        .lines()
        .filter(|l| l.trim_start().starts_with("<Float64 ") || l.trim_start().starts_with("<Int32 ") || l.trim_start().starts_with("<Boolean ") || l.trim_start().starts_with("<Enumeration "))
        .map(|l| l.split("valueReference=\"").nth(1).and_then(|r| r.split('"').next()).expect("a valueReference").parse().unwrap())
        .collect();
    let count = vrs.len();
    vrs.sort_unstable();
    vrs.dedup();
    assert_eq!(vrs.len(), count, "value references repeat across types in {file}");
}

#[test]
fn committed_fmi3_model_descriptions_are_current() {
    check_committed3::<RotaryModel>("WaterJoint3.xml");
    check_committed3::<LinearModel>("WaterLinearJoint3.xml");
    check_committed3::<EhaModel>("WaterEhaRig3.xml");
}

#[test]
fn committed_model_description_is_current() {
    assert_eq!(waterjoint::fmi::model_description::xml(), xml_of::<RotaryModel>());
    check_committed::<RotaryModel>("modelDescription.xml");
}

#[test]
fn committed_linear_model_description_is_current() {
    check_committed::<LinearModel>("WaterLinearJoint.xml");
}

#[test]
fn committed_eha_model_description_is_current() {
    check_committed::<EhaModel>("WaterEhaRig.xml");
}

#[test]
fn the_fmus_have_distinct_guids() {
    let guids = [guid_of::<RotaryModel>(), guid_of::<LinearModel>(), guid_of::<EhaModel>()];
    for (k, guid) in guids.iter().enumerate() {
        assert!(!guids[..k].contains(guid), "{guid} twice");
    }
}
