//! The pressure servovalve in the FMU (valve_type = 1): the current input i drives the
//! same joint model as `pressure_valve::PressureJoint`, states save and restore exactly,
//! and the variables table's defaults are the valve's design.

mod fmi_support;

use fmi_support::*;
use waterjoint::fmi::exports::*;
use waterjoint::fmi::types::*;
use waterjoint::joints::rotary_model::{COUPLING_VR, PILOT_MODEL_VR, VALVE_TYPE_VR, PilotModel, RotaryCoupling, ValveType};
use waterjoint::physics::ParamGroup;
use waterjoint::physics::pressure_valve::PvParams;
use waterjoint::valve_study::analysis;

const H: f64 = 1e-3;

fn set_int(f: &mut Fmu, vr: u32, value: i32) {
    assert_eq!(fmi2SetInteger(f.c, &vr, 1, &value), Status::Ok);
}

/// An initialised pressure-valve FMU, the vane held at theta = 0 when `held`, and no
/// cross-vane leakage (so that the chambers are the blocked ports of the valve's test).
fn pressure_fmu(name: &str, held: bool, settings: &[(&str, f64)]) -> Fmu {
    pressure_fmu_with(name, None, held, settings)
}

/// [`pressure_fmu`] with `pvalve.pilot_model` set (`None`: its default).
fn pressure_fmu_with(name: &str, pilot_model: Option<i32>, held: bool, settings: &[(&str, f64)]) -> Fmu {
    let mut f = Fmu::new(name);
    assert_eq!(f.setup(Some(1e-6), 0.0), Status::Ok);
    set_int(&mut f, VALVE_TYPE_VR, ValveType::Pressure as i32);
    if let Some(pilot) = pilot_model {
        set_int(&mut f, PILOT_MODEL_VR, pilot);
    }
    if held {
        set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32);
    }
    assert_eq!(f.set("actuator.C_L", 0.0), Status::Ok);
    for &(name, value) in settings {
        assert_eq!(f.set(name, value), Status::Ok, "{name}");
    }
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.exit(), Status::Ok);
    f
}

fn run(f: &mut Fmu, from: usize, steps: usize) {
    for k in from..from + steps {
        assert_eq!(f.step(k as f64 * H, H), Status::Ok, "step {k}");
    }
}

#[test]
fn current_input_gives_the_blocked_port_pressure_gain() {
    let cases = [(None, PvParams::design()), (Some(6.5e-6), PvParams::leaky_prototype())];
    for ((c_fb, expected), pilot) in cases.iter().flat_map(|case| [PilotModel::Full as i32, PilotModel::Reduced as i32].map(|pilot| (case.clone(), pilot))) {
        let settings: Vec<(&str, f64)> = c_fb.map(|c| ("pvalve.c_fb", c)).into_iter().collect();
        let mut f = pressure_fmu_with("pv_gain", Some(pilot), true, &settings);
        assert_eq!(f.set("i", 10.0), Status::Ok);
        run(&mut f, 0, 1000);
        let dp = f.get("p_A") - f.get("p_B");
        let want = analysis::delta_p_at(&expected, 10e-3).unwrap();
        assert!((dp - want).abs() < 0.005 * want, "c_fb {c_fb:?}, pilot model {pilot}: FMU {dp} Pa, valve model {want} Pa");
        assert!(f.get("x_s") > 0.0 && f.get("dp_pilot") > 0.0, "the spool and pilot must be deflected for +10 mA");
        assert_eq!(f.get("x_v"), 0.0, "x_v belongs to the flow servovalve");
    }
}

#[test]
fn rated_current_caps_the_leaky_prototype_near_150_bar() {
    // The amplifier limits i to +-i_rated (10 mA): past it the design stays at its 205 bar and
    // the prototype at its 152 bar, the seed's "limited at 150 bar". A larger rating lifts the cap.
    let dp_at = |settings: &[(&str, f64)]| {
        let mut f = pressure_fmu("pv_cap", true, settings);
        assert_eq!(f.set("i", 15.0), Status::Ok);
        run(&mut f, 0, 1000);
        f.get("p_A") - f.get("p_B")
    };
    let design = dp_at(&[]);
    let leaky = dp_at(&[("pvalve.c_fb", 6.5e-6)]);
    let leaky_unlimited = dp_at(&[("pvalve.c_fb", 6.5e-6), ("pvalve.i_rated", 20.0)]);
    let at_rated = |valve: &PvParams| analysis::delta_p_at(valve, 10e-3).unwrap();
    assert!((design - at_rated(&PvParams::design())).abs() < 0.005 * design, "design at 15 mA: {design}");
    assert!((leaky - at_rated(&PvParams::leaky_prototype())).abs() < 0.005 * leaky, "prototype at 15 mA: {leaky}");
    assert!((leaky - 150e5).abs() < 0.1 * 150e5, "prototype capped at {} bar", leaky * 1e-5);
    let beyond = analysis::delta_p_at(&PvParams::leaky_prototype(), 15e-3).unwrap();
    assert!((leaky_unlimited - beyond).abs() < 0.005 * beyond && leaky_unlimited > 1.3 * leaky, "unlimited: {leaky_unlimited}");
}

#[test]
fn u_does_nothing_to_a_pressure_valve_and_i_nothing_to_a_flow_valve() {
    let mut p = pressure_fmu("pv_u", true, &[]);
    assert_eq!(p.set("u", 0.8), Status::Ok);
    run(&mut p, 0, 200);
    assert!((p.get("p_A") - p.get("p_B")).abs() < 1.0, "u moved the pressure valve");

    let mut flow = Fmu::new("flow_i");
    flow.initialize();
    assert_eq!(flow.set("i", 10.0), Status::Ok);
    run(&mut flow, 0, 200);
    assert!(flow.get("theta").abs() < 1e-9 && flow.get("x_s") == 0.0, "i moved the flow valve");
}

#[test]
fn free_vane_turns_towards_the_commanded_torque_and_restores_bit_identically() {
    for pilot in [PilotModel::Full as i32, PilotModel::Reduced as i32] {
        free_vane_restores(pilot);
    }
}

fn free_vane_restores(pilot: i32) {
    let mut f = pressure_fmu_with("pv_free", Some(pilot), false, &[("load.M_x", 0.0)]);
    assert_eq!(f.set("i", 3.0), Status::Ok);
    run(&mut f, 0, 100);
    let saved = f.get_state();
    run(&mut f, 100, 200);
    let after = f.outputs();
    assert!(f.get("omega") > 0.0 && f.get("tau_hyd") > 0.0, "+3 mA must drive the vane to +theta");
    let bytes = f.serialize(saved);
    // the restored state must bring its own current back
    assert_eq!(f.set("i", -3.0), Status::Ok);
    let (status, restored) = f.deserialize(&bytes);
    assert_eq!(status, Status::Ok);
    assert_eq!(fmi2SetFMUstate(f.c, restored), Status::Ok);
    assert_eq!(f.get("i"), 3.0);
    run(&mut f, 100, 200);
    assert_eq!(bits(&f.outputs()), bits(&after), "pilot model {pilot}: restore-then-step differs");
    f.free_state(saved);
    f.free_state(restored);
}

#[test]
fn table_defaults_are_the_valve_design() {
    let design = PvParams::design();
    for row in PvParams::ROWS {
        assert_eq!((row.get)(&design), row.default, "{}", row.name);
    }
    let mut f = Fmu::new("pv_defaults");
    assert_eq!(f.setup(None, 0.0), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    for row in PvParams::ROWS {
        assert_eq!(f.get(&format!("pvalve.{}", row.name)), row.default, "{} in initialisation mode", row.name);
    }
    assert_eq!(f.set("pvalve.i_0", 0.5), Status::Ok);
    assert_eq!(f.get("pvalve.i_0"), 0.5, "i_0 reads back in mA");
}

#[test]
fn unequal_start_pressures_start_the_pilot_stage_at_its_balance() {
    // Each pilot chamber is fed by the leakage from the outlet next to it: P'' from port 1
    // (chamber A), P' from port 2. With p_A > p_B, dp_pilot = P' - P'' starts negative, and
    // it is a balance: it hardly moves in the first microsecond. (The full pilot stage: the
    // reduced one has no pilot dynamics of its own, its dp_pilot is the spool's force balance.)
    let mut f = Fmu::new("pv_start");
    assert_eq!(f.setup(Some(1e-8), 0.0), Status::Ok);
    set_int(&mut f, VALVE_TYPE_VR, ValveType::Pressure as i32);
    set_int(&mut f, PILOT_MODEL_VR, PilotModel::Full as i32);
    set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32);
    assert_eq!(fmi2SetBoolean(f.c, &0, 1, &FMI2_TRUE), Status::Ok);
    assert_eq!(f.set("p_A_0", 150e5), Status::Ok);
    assert_eq!(f.set("p_B_0", 60e5), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    let during = f.get("dp_pilot");
    assert_eq!(f.exit(), Status::Ok);
    assert_eq!(f.get("dp_pilot"), during);
    assert!(during < -1e3, "dp_pilot {during} Pa: chamber '' (fed from the higher p_A) must start higher");
    assert_eq!(f.step(0.0, 1e-6), Status::Ok);
    let moved = f.get("dp_pilot") - during;
    assert!(moved.abs() < 0.1 * during.abs(), "dp_pilot moved {moved} Pa of {during} in 1 us: not a balance");
}

#[test]
fn a_state_whose_joint_contradicts_valve_type_is_refused() {
    use waterjoint::fmi::saved_state::{frame_state, STATE_FORMAT_VERSION};
    let mut f = Fmu::new("pv_mismatch");
    f.initialize();
    let state = f.get_state();
    let bytes = f.serialize(state);
    f.free_state(state);
    let payload = std::str::from_utf8(&bytes[20..bytes.len() - 8]).unwrap();
    assert!(payload.contains("\"valve_type\":0"));
    let forged = frame_state(STATE_FORMAT_VERSION, payload.replace("\"valve_type\":0", "\"valve_type\":1").as_bytes());
    let (status, _) = f.deserialize(&forged);
    assert_eq!(status, Status::Error);
    assert!(f.find_log(&["valve_type and running joint disagree"]).is_some(), "{:?}", f.logs());
}

#[test]
fn the_reduced_pilot_stage_is_the_default_and_a_state_must_match_it() {
    use waterjoint::fmi::saved_state::{frame_state, STATE_FORMAT_VERSION};
    let mut f = pressure_fmu("pv_pilot", true, &[]);
    let mut pilot = -1;
    assert_eq!(fmi2GetInteger(f.c, &PILOT_MODEL_VR, 1, &mut pilot), Status::Ok);
    assert_eq!(pilot, PilotModel::Reduced as i32);
    run(&mut f, 0, 10);
    let state = f.get_state();
    let bytes = f.serialize(state);
    f.free_state(state);
    let payload = std::str::from_utf8(&bytes[20..bytes.len() - 8]).unwrap();
    let field = format!("\"pilot_model\":{}", PilotModel::Reduced as i32);
    assert!(payload.contains(&field), "{payload}");
    // the reduced joint's states under a model that says full
    let forged = frame_state(STATE_FORMAT_VERSION, payload.replace(&field, &format!("\"pilot_model\":{}", PilotModel::Full as i32)).as_bytes());
    let (status, _) = f.deserialize(&forged);
    assert_eq!(status, Status::Error);
    assert!(f.find_log(&["pvalve.pilot_model"]).is_some(), "{:?}", f.logs());
}
