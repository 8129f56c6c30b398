//! The joint driven by the pressure servovalve (valve_type 1): it holds the blocked-port
//! pressure gain on a held vane, and it turns a current into a torque on a free one.

use std::time::Instant;
use waterjoint::joints::pressure_rotary::{PressureJoint, PressureJointParams, PressureRotary};
use waterjoint::joints::rotary::{RotaryInitial, RotaryInputs, Supply};
use waterjoint::joints::Motion;
use waterjoint::physics::pressure_valve::PvParams;
use waterjoint::pressure_valve::analysis;

fn joint(valve: PvParams) -> PressureJoint {
    let supply = Supply { p_s: valve.p_s, p_t: valve.p_t };
    let params = PressureJointParams { valve, ..Default::default() };
    PressureJoint::new(params, RotaryInputs::new(0.0, 0.0, supply), &RotaryInitial::default(), 1e-6, 0.0).unwrap()
}

fn run(j: &mut PressureJoint, seconds: f64) {
    let steps = (seconds / 1e-3).round() as usize;
    for k in 1..=steps {
        j.advance_to(k as f64 * 1e-3).unwrap();
    }
}

#[test]
fn held_vane_reaches_the_blocked_port_pressure_gain() {
    for valve in [PvParams::design(), PvParams::leaky_prototype()] {
        let mut j = joint(valve.clone());
        // no cross-vane leakage: the chambers are then the blocked ports' dead volumes
        j.params.actuator.c_l = 0.0;
        j.motion = Some(Motion { position: 0.0, velocity: 0.0 });
        j.inputs.i_ma = 10.0;
        let t0 = Instant::now();
        run(&mut j, 1.0);
        let out = j.outputs();
        let (x_s, dp_pilot) = (out.x_s, out.dp_pilot);
        let dp = out.p_a - out.p_b;
        let expected = analysis::delta_p_at(&valve, 10e-3).unwrap();
        eprintln!("c_fb {:.1e}: dp {:.2} bar (blocked ports {:.2} bar), x_s {x_s:.2e} m, pilot {:.1} bar, 1 s in {:?}, {} steps",
            valve.c_fb, dp * 1e-5, expected * 1e-5, dp_pilot * 1e-5, t0.elapsed(), j.stats.accepted);
        assert!((dp - expected).abs() < 0.005 * expected, "held vane: {dp} Pa vs blocked-port {expected} Pa");
    }
}

#[test]
fn zero_current_keeps_a_balanced_joint_at_rest() {
    let mut j = joint(PvParams::design());
    let mut free = j.params.clone();
    free.load.m_x = 0.0;
    free.load.m_y = 0.0;
    j.params = free;
    run(&mut j, 0.5);
    let out = j.outputs();
    assert!(out.theta.abs() < 1e-6 && out.omega.abs() < 1e-5, "drifted: theta {} omega {}", out.theta, out.omega);
}

#[test]
fn current_sets_the_torque_the_load_must_overcome() {
    // A pressure valve is a torque source: the vane moves the way the external torque
    // loses or wins against D * dp(i). The flow the moving vane takes from the valve
    // lowers dp (and the flow it pushes back raises it) until the speed settles where the
    // hydraulic torque balances the load: between the load and D * dp(i).
    let valve = PvParams::design();
    let expected = waterjoint::physics::rotary_vane::VaneParams::default().d * analysis::delta_p_at(&valve, 5e-3).unwrap();
    for (load, direction) in [(-0.8, 1.0), (-1.2, -1.0)] {
        let mut j = joint(valve.clone());
        j.params.load.m_x = 0.0;
        j.params.load.m_y = 0.0;
        j.inputs.i_ma = 5.0;
        j.inputs.tau_ext = load * expected;
        run(&mut j, 1.0);
        let out = j.outputs();
        assert!(out.omega * direction > 0.05, "load {load}: omega {}", out.omega);
        let (lo, hi) = if direction > 0.0 { (-j.inputs.tau_ext, expected) } else { (expected, -j.inputs.tau_ext) };
        assert!(out.tau_hyd > lo && out.tau_hyd < hi, "load {load}: tau_hyd {} not in ({lo}, {hi})", out.tau_hyd);
    }
}

#[test]
fn chamber_pressure_rises_with_the_inverse_of_its_volume() {
    // Right after a current step, the valve's flow into a held chamber is the same at any
    // angle, so the pressure rises at a rate inversely proportional to port cavity + chamber.
    let valve = PvParams::design();
    let rise_at = |theta: f64| {
        let mut j = joint(valve.clone());
        j.params.actuator.c_l = 0.0;
        j.motion = Some(Motion { position: theta, velocity: 0.0 });
        j.inputs.i_ma = 8.0;
        let p0 = j.state.y[PressureRotary::P_A];
        j.advance_to(2e-3).unwrap();
        let out = j.outputs();
        let v_a = j.params.actuator.v_0 + j.params.actuator.d * (theta - j.params.actuator.theta_min);
        (out.p_a - p0, valve.v_port + v_a)
    };
    let (rise_low, volume_low) = rise_at(-2.0);
    let (rise_high, volume_high) = rise_at(2.0);
    let expected = volume_high / volume_low;
    let ratio = rise_low / rise_high;
    assert!(volume_high > 2.0 * volume_low, "the two angles must differ in volume: {volume_low} vs {volume_high}");
    assert!((ratio / expected - 1.0).abs() < 0.05, "rise ratio {ratio} vs inverse volume ratio {expected}");
}
