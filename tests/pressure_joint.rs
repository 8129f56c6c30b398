//! The joint driven by the pressure servovalve (valve_type 1): it holds the blocked-port
//! pressure gain on a held vane, and it turns a current into a torque on a free one.

use std::time::Instant;
use waterjoint::joints::pressure_rotary::{PressureJoint, PressureJointParams, PressureRotary, ReducedPressureJoint};
use waterjoint::joints::rotary::{RotaryInitial, RotaryInputs, Supply};
use waterjoint::joints::Motion;
use waterjoint::physics::pressure_valve::PvParams;
use waterjoint::valve_study::analysis;

fn joint(valve: PvParams) -> PressureJoint {
    let supply = Supply { p_s: valve.p_s, p_t: valve.p_t };
    let params = PressureJointParams { valve, ..Default::default() };
    PressureJoint::new(params, RotaryInputs::new(0.0, 0.0, supply), &RotaryInitial::default(), 1e-6, 0.0).unwrap()
}

fn reduced(valve: PvParams) -> ReducedPressureJoint {
    let supply = Supply { p_s: valve.p_s, p_t: valve.p_t };
    let params = PressureJointParams { valve, ..Default::default() };
    ReducedPressureJoint::new(params, RotaryInputs::new(0.0, 0.0, supply), &RotaryInitial::default(), 1e-6, 0.0).unwrap()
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

/// The reduced pilot stage's analytic Jacobian against central differences of its
/// right-hand side, over states on both sides of null, currents up to the rated one and
/// chamber pressures across the supply range.
#[test]
fn reduced_jacobian_matches_central_differences() {
    use waterjoint::joints::pressure_rotary::PressureRotaryReduced as R;
    use waterjoint::joints::Assembly;
    let valve = PvParams::leaky_prototype();
    let mut params = PressureJointParams { valve, ..Default::default() };
    params.fluid.alpha_air = 0.02;
    let supply = Supply { p_s: 211e5, p_t: 1e5 };
    let mut seed = 12345u64;
    let mut uniform = |lo: f64, hi: f64| {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
    };
    let scales = [1e5, 1e-6, 1e5, 1e5, 1e-3, 1e-3];
    let mut worst = 0.0f64;
    for _ in 0..500 {
        let inputs = RotaryInputs { i_ma: uniform(-10.0, 10.0), tau_ext: uniform(-300.0, 300.0), ..RotaryInputs::new(0.0, 0.0, supply) };
        let y = [uniform(40e5, 170e5), uniform(-3e-5, 3e-5), uniform(5e5, 205e5), uniform(5e5, 205e5), uniform(-1.0, 1.0), uniform(-0.5, 0.5)];
        let analytic = R::rhs_and_jacobian(&params, &inputs, &y).1;
        for j in 0..R::N {
            let h = 1e-4 * scales[j];
            let (mut yp, mut ym) = (y, y);
            yp[j] += h;
            ym[j] -= h;
            let (fp, fm) = (R::rhs(&params, &inputs, &yp), R::rhs(&params, &inputs, &ym));
            for i in 0..R::N {
                let row_scale: f64 = (0..R::N).map(|k| (analytic[i][k] * scales[k]).abs()).fold(1e-30, f64::max);
                let numeric = (fp[i] - fm[i]) / (2.0 * h);
                let error = (analytic[i][j] - numeric).abs() * scales[j] / row_scale;
                assert!(error < 1e-5, "d f{i} / d y{j} at {y:?}, i = {} mA: analytic {} vs central {numeric}", inputs.i_ma, analytic[i][j]);
                worst = worst.max(error);
            }
        }
    }
    eprintln!("worst scaled Jacobian error {worst:.1e}");
}

#[test]
fn reduced_pilot_stage_keeps_the_blocked_port_figures() {
    for valve in [PvParams::design(), PvParams::leaky_prototype()] {
        let mut j = reduced(valve.clone());
        j.params.actuator.c_l = 0.0;
        j.motion = Some(Motion { position: 0.0, velocity: 0.0 });
        j.inputs.i_ma = 10.0;
        for k in 1..=1000 {
            j.advance_to(k as f64 * 1e-3).unwrap();
        }
        let out = j.outputs();
        let dp = out.p_a - out.p_b;
        let expected = analysis::delta_p_at(&valve, 10e-3).unwrap();
        eprintln!("reduced, c_fb {:.1e}: dp {:.2} bar (full model's blocked ports {:.2} bar)", valve.c_fb, dp * 1e-5, expected * 1e-5);
        assert!((dp - expected).abs() < 0.005 * expected, "reduced: {dp} Pa vs blocked-port {expected} Pa");
    }
}

/// The reduced pilot stage against the full one on the benchmark's current
/// (i = 5 sin 2 pi t + 2 sin 14 pi t mA, held per 1 ms step), on the free Maestro vane
/// and on the held one (blocked ports): the error docs/pressure-valve.md states.
#[test]
fn reduced_pilot_stage_follows_the_full_one_on_a_changing_current() {
    for (valve, held) in [(PvParams::design(), false), (PvParams::design(), true), (PvParams::leaky_prototype(), true)] {
        let mut full = joint(valve.clone());
        let mut red = reduced(valve.clone());
        if held {
            for motion in [&mut full.motion, &mut red.motion] {
                *motion = Some(Motion { position: 0.0, velocity: 0.0 });
            }
        }
        let (mut worst_dp, mut worst_theta, mut span_dp, mut span_theta) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            let i = 5.0 * (2.0 * std::f64::consts::PI * t).sin() + 2.0 * (14.0 * std::f64::consts::PI * t).sin();
            full.inputs.i_ma = i;
            red.inputs.i_ma = i;
            full.advance_to(t + 1e-3).unwrap();
            red.advance_to(t + 1e-3).unwrap();
            let (a, b) = (full.outputs(), red.outputs());
            worst_dp = worst_dp.max(((a.p_a - a.p_b) - (b.p_a - b.p_b)).abs());
            worst_theta = worst_theta.max((a.theta - b.theta).abs());
            span_dp = span_dp.max((a.p_a - a.p_b).abs());
            span_theta = span_theta.max(a.theta.abs());
        }
        eprintln!("c_fb {:.1e}, held {held}: max |d(p_A - p_B)| {:.3} bar of {:.1} bar, max |d theta| {:.2e} rad of {:.3} rad",
            valve.c_fb, worst_dp * 1e-5, span_dp * 1e-5, worst_theta, span_theta);
        assert!(worst_dp < 0.02 * span_dp, "pressure difference off by {worst_dp} Pa of {span_dp} Pa");
        assert!(worst_theta <= 0.01 * span_theta.max(1e-3), "angle off by {worst_theta} rad of {span_theta} rad");
    }
}
