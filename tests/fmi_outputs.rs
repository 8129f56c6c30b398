//! fmi2GetReal reads the outputs that are states without evaluating the others
//! (`Assembly::state_outputs`, the rest NaN). Every assembly's state outputs are its
//! outputs, and through both FMUs every output has the same value whether it is read
//! alone or with all the others, in any order.

mod fmi_support;

use fmi_support::*;
use waterjoint::joints::JointDescriptor;
use waterjoint::fmi::exports::*;
use waterjoint::fmi::types::*;
use waterjoint::joints::linear_model::{self, LinearModel};
use waterjoint::joints::rotary_model::{self, RotaryModel, PILOT_MODEL_VR, VALVE_TYPE_VR, PilotModel, ValveType};
use waterjoint::joints::Running;

const H: f64 = 1e-3;

/// Compares, at a few points of a run, each output read alone with the same output read
/// in one call with all of them, in the table's order and reversed.
fn outputs_agree(mut f: Fmu, command: &str, amplitude: f64) {
    let all = output_vrs();
    let mut reversed = all.clone();
    reversed.reverse();
    for k in 0..300 {
        let t = k as f64 * H;
        assert_eq!(f.set(command, amplitude * (2.0 * std::f64::consts::PI * 3.0 * t).sin()), Status::Ok);
        assert_eq!(f.step(t, H), Status::Ok, "step {k}");
        if k % 50 != 49 {
            continue;
        }
        let (status, together) = f.get_real(&all);
        assert_eq!(status, Status::Ok);
        let (status, backwards) = f.get_real(&reversed);
        assert_eq!(status, Status::Ok);
        for (i, &vr) in all.iter().enumerate() {
            let (status, alone) = f.get_real(&[vr]);
            assert_eq!(status, Status::Ok);
            assert!(alone[0].is_finite(), "{:?} vr {vr} at t = {t}: {}", model(), alone[0]);
            assert_eq!(alone[0].to_bits(), together[i].to_bits(), "{:?} vr {vr} at t = {t}: alone {} vs together {}", model(), alone[0], together[i]);
            assert_eq!(backwards[all.len() - 1 - i].to_bits(), together[i].to_bits(), "{:?} vr {vr}: order of the request", model());
        }
    }
}

fn started(f: &mut Fmu) {
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.exit(), Status::Ok);
}

#[test]
fn flow_valve_outputs_agree_read_alone_or_together() {
    let mut f = Fmu::new("outputs_flow");
    assert_eq!(f.setup(Some(1e-6), 0.0), Status::Ok);
    started(&mut f);
    outputs_agree(f, "u", 0.3);
}

#[test]
fn pressure_valve_outputs_agree_read_alone_or_together() {
    for pilot in [PilotModel::Full as i32, PilotModel::Reduced as i32] {
        let mut f = Fmu::new("outputs_pressure");
        assert_eq!(f.setup(Some(1e-6), 0.0), Status::Ok);
        for (vr, value) in [(VALVE_TYPE_VR, ValveType::Pressure as i32), (PILOT_MODEL_VR, pilot)] {
            assert_eq!(fmi2SetInteger(f.c, &vr, 1, &value), Status::Ok);
        }
        started(&mut f);
        outputs_agree(f, "i", 5.0);
    }
}

#[test]
fn linear_joint_outputs_agree_read_alone_or_together() {
    use_model(Model::Linear);
    let mut f = Fmu::new("outputs_linear");
    assert_eq!(f.setup(Some(1e-6), 0.0), Status::Ok);
    started(&mut f);
    outputs_agree(f, "u", 0.3);
}

/// Along a run with a changing command, each output of `state_outputs` is NaN or the
/// output itself, and the states are never NaN.
fn state_outputs_are_outputs<M, O>(joint: &mut dyn Running<M, O>, rows: &[waterjoint::joints::model::OutputRow<O>], states: &[&str], command: &mut dyn FnMut(&mut dyn Running<M, O>, f64)) {
    for k in 1..=300 {
        let t = k as f64 * H;
        command(joint, (2.0 * std::f64::consts::PI * 3.0 * t).sin());
        joint.advance_to(t).unwrap();
        let (all, of_states) = (joint.outputs(), joint.state_outputs());
        for &(name, _, _, _, get) in rows {
            let (value, cheap) = (get(&all), get(&of_states));
            assert!(!(cheap.is_nan() && states.contains(&name)), "{name} is a state but NaN at t = {t}");
            assert!(cheap.is_nan() || cheap.to_bits() == value.to_bits(), "{name} at t = {t}: {cheap} of the states, {value} of all");
        }
    }
}

#[test]
fn each_assembly_state_outputs_are_its_outputs() {
    const ROTARY_STATES: [&str; 4] = ["theta", "omega", "p_A", "p_B"];
    for (valve_type, pilot_model) in [(ValveType::Flow, PilotModel::Full), (ValveType::Pressure, PilotModel::Full), (ValveType::Pressure, PilotModel::Reduced)] {
        let model = RotaryModel { valve_type, pilot_model, ..RotaryModel::default() };
        let mut joint = model.build(1e-6, 0.0).unwrap();
        let mut command = |joint: &mut dyn Running<RotaryModel, _>, s: f64| {
            let mut held = model.clone();
            (held.inputs.u, held.inputs.i_ma) = (0.3 * s, 5.0 * s);
            joint.hold(&held, false);
        };
        state_outputs_are_outputs(&mut joint, &rotary_model::OUTPUTS, &ROTARY_STATES, &mut command);
    }
    let model = LinearModel::default();
    let mut joint = model.build(1e-6, 0.0).unwrap();
    let mut command = |joint: &mut dyn Running<LinearModel, _>, s: f64| {
        let mut held = model.clone();
        held.inputs.u = 0.3 * s;
        joint.hold(&held, false);
    };
    state_outputs_are_outputs(&mut joint, &linear_model::OUTPUTS, &["x", "v", "p_A", "p_B", "p_Sv"], &mut command);
}
