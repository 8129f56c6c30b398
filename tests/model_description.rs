//! The committed model_description/*.xml are the ones the variables tables generate, so a
//! review sees every change of an FMU's interface: modelDescription.xml (WaterJoint.fmu)
//! WaterLinearJoint.xml and WaterEhaRig.xml. Regenerate with
//! `WATERJOINT_BLESS=1 cargo test --release --test model_description`.

use waterjoint::fmi::model_description::xml_of;
use waterjoint::fmi::guid_of;
use waterjoint::joints::JointDescriptor;
use waterjoint::joints::eha_model::EhaModel;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::RotaryModel;

fn check_committed<M: JointDescriptor>(file: &str) {
    let generated = xml_of::<M>();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("model_description").join(file);
    if std::env::var_os("WATERJOINT_BLESS").is_some() {
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(committed == generated, "{} is stale: regenerate it with WATERJOINT_BLESS=1 cargo test --release --test model_description", path.display());
    assert!(generated.contains(&format!("guid=\"{}\"", guid_of::<M>())));
    assert!(generated.contains(&format!("modelIdentifier=\"{}\"", M::IDENTIFIER)));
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
