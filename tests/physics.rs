//! Physics and integrator properties: Jacobian, conservation, symmetry,
//! validation, restart, failure reporting.

use waterjoint::integrator::{integrate_to, IntegrationError, IntegratorState, OdeSystem, Stats, Tolerances};
use waterjoint::joints::flow_rotary::{FlowJoint as Joint, FlowJointParams as Params, FlowRotary};
use waterjoint::joints::rotary::{RotaryInitial as InitialState, RotaryInputs as Inputs, Supply};
use waterjoint::joints::Assembly;
use waterjoint::physics::{ParamError, Parameters};

mod common;
use common::{central_jacobian, reversing_trace, Lcg};

const N_STATES: usize = FlowRotary::N;
const P_A: usize = FlowRotary::P_A;
const P_B: usize = FlowRotary::P_B;
const THETA: usize = FlowRotary::THETA;

fn maestro() -> (Params, Supply) {
    FlowRotary::preset("maestro_water").unwrap()
}

#[test]
fn analytic_jacobian_matches_finite_differences() {
    let mut rng = Lcg(7);
    let mut checked = 0;
    for case in 0..3000 {
        let (mut p, supply) = maestro();
        // Exercise the extensions too, half of the time.
        if case % 2 == 1 {
            p.fluid.alpha_air = 0.05;
            p.valve.x_d = 0.03;
            p.valve.u_0 = 0.02;
            p.friction.b_s = 40.0;
            p.load.m_y = 50.0;
        }
        let inp = Inputs { u: rng.uniform(-1.3, 1.3), tau_ext: rng.uniform(-500.0, 500.0), ..Inputs::new(0.0, 0.0, supply) };
        // Pressures span the laminar region near p_T / p_S; angles cover the stops.
        let pick_p = |rng: &mut Lcg| match (rng.uniform(0.0, 3.0)) as u32 {
            0 => supply.p_t + rng.uniform(-0.9e5, 0.9e5).abs(),
            1 => supply.p_s - rng.uniform(0.0, 0.9e5),
            _ => rng.uniform(5e5, 2e7),
        };
        let y = [
            rng.uniform(-1.2, 1.2),
            rng.uniform(-50.0, 50.0),
            pick_p(&mut rng),
            pick_p(&mut rng),
            rng.uniform(-2.5, 2.5),
            rng.uniform(-0.02, 0.02) * if case % 3 == 0 { 100.0 } else { 1.0 },
        ];
        let analytic = FlowRotary::rhs_and_jacobian(&p, &inp, &y).1;
        let numeric = central_jacobian(|y| FlowRotary::rhs(&p, &inp, y), &y, |j| j == P_A || j == P_B);
        // The integrator's LU relies on the leading states' rates not depending on the rest.
        let lead = <FlowRotary as Assembly<N_STATES>>::DECOUPLED_LEAD;
        for i in 0..lead {
            assert!(analytic[i][lead..].iter().chain(&numeric[i][lead..]).all(|&v| v == 0.0), "case {case}: row {i} depends on a later state");
        }
        for i in 0..N_STATES {
            // Scale of row i: the largest entry magnitude of the analytic row times the state scale.
            let row_scale: f64 = (0..N_STATES).map(|j| (analytic[i][j] * y[j].abs().max(1e-3)).abs()).fold(1e-12, f64::max);
            for j in 0..N_STATES {
                let diff = (analytic[i][j] - numeric[i][j]).abs() * y[j].abs().max(1e-3);
                // Kinks (clamps, orifice law at p_tr, stops, x = 0) make FD unreliable within h of them.
                let near_kink = (y[0].abs() - 1.0).abs() < 1e-3
                    || y[0].abs() < 1e-3
                    || (y[0].abs() - p.valve.x_d).abs() < 1e-3
                    || (y[THETA].abs() - p.actuator.theta_max).abs() < 1e-3;
                if near_kink {
                    continue;
                }
                assert!(diff <= 1e-4 * row_scale, "case {case}: d f{i}/d y{j}: analytic {} vs numeric {}", analytic[i][j], numeric[i][j]);
                checked += 1;
            }
        }
    }
    assert!(checked > 50_000, "only {checked} entries checked");
}

#[test]
fn closed_valve_without_leakage_holds_pressures() {
    let (mut p, supply) = maestro();
    p.valve.x_leak = 0.0;
    p.actuator.c_l = 0.0;
    p.load.m_x = 0.0;
    let init = InitialState { p_a: Some(150e5), p_b: Some(50e5), ..Default::default() };
    let mut joint = Joint::new(p.clone(), Inputs::new(0.0, 0.0, supply), &init, 1e-8, 0.0).unwrap();
    // Hold the vane: the external torque balances the hydraulic torque.
    joint.inputs.tau_ext = -p.actuator.d * (150e5 - 50e5);
    joint.advance_to(5.0).unwrap();
    let y = joint.state.y;
    assert_eq!(y[P_A], 150e5);
    assert_eq!(y[P_B], 50e5);
    assert_eq!(y[THETA], 0.0);
}

#[test]
fn opposite_commands_give_mirrored_trajectories() {
    let (mut p, supply) = maestro();
    p.load.m_x = 0.0;
    let run = |u: f64| reversing_trace(Joint::new(p.clone(), Inputs::new(0.0, 0.0, supply), &InitialState::default(), 1e-8, 0.0).unwrap(), u, |i| &mut i.u);
    let (plus, minus) = (run(0.4), run(-0.4));
    let mut max_theta: f64 = 0.0;
    for (a, b) in plus.iter().zip(&minus) {
        max_theta = max_theta.max(a[THETA].abs());
        assert!((a[THETA] + b[THETA]).abs() <= 1e-9 * a[THETA].abs().max(1e-3), "theta {} vs {}", a[THETA], b[THETA]);
        assert!((a[5] + b[5]).abs() <= 1e-8 * a[5].abs().max(1e-3));
        assert!((a[P_A] - b[P_B]).abs() <= 1e-9 * a[P_A]);
        assert!((a[P_B] - b[P_A]).abs() <= 1e-9 * a[P_B]);
    }
    assert!(max_theta > 0.1, "the joint barely moved: {max_theta}");
}

#[test]
fn validation_names_parameter_and_range() {
    let (p, supply) = maestro();
    for (name, bad) in [("actuator.D", 0.0), ("fluid.beta", -1.0), ("load.J", f64::NAN), ("valve.x_leak", -0.1), ("friction.omega_reg", 0.0)] {
        let mut q = p.clone();
        let err = q.set(name, bad).unwrap_err();
        let text = err.to_string();
        assert!(text.contains(name) && text.contains("must be"), "{text}");
        // Bypassing set(), validate() must catch the same value.
        let row = Params::rows().into_iter().find(|r| r.name == name).unwrap();
        match name {
            "actuator.D" => q.actuator.d = bad,
            "fluid.beta" => q.fluid.beta = bad,
            "load.J" => q.load.j = bad,
            "valve.x_leak" => q.valve.x_leak = bad,
            _ => q.friction.omega_reg = bad,
        }
        assert!(!row.admits(row.get(&q)), "the field bound to {name} holds the bad value");
        assert!(matches!(q.validate(), Err(ParamError::OutOfRange { name: n, .. }) if n == name));
    }
    let mut q = p.clone();
    q.actuator.theta_min = 3.0;
    assert!(q.validate().unwrap_err().to_string().contains("actuator.theta_min"));
    assert!(matches!(p.clone().set("valve.nope", 1.0), Err(ParamError::Unknown(_))));
    let bad_supply = Supply { p_s: 1e5, p_t: 2e5 };
    assert!(bad_supply.validate(p.fluid.p_vap).unwrap_err().to_string().contains("p_S"));
    let bad_tank = Supply { p_s: 1e7, p_t: 1e3 };
    assert!(bad_tank.validate(p.fluid.p_vap).unwrap_err().to_string().contains("p_T"));
    assert!(Joint::new(p.clone(), Inputs::new(0.0, 0.0, supply), &InitialState::default(), 0.0, 0.0).is_err());
}

#[test]
fn restart_from_saved_state_is_bit_identical() {
    let (p, supply) = maestro();
    let drive = |joint: &mut Joint, from: usize, to: usize| {
        for k in from..to {
            joint.inputs.u = 0.8 * (k as f64 * 0.003).sin();
            joint.advance_to((k + 1) as f64 * 1e-3).unwrap();
        }
    };
    let mut straight = Joint::new(p, Inputs::new(0.0, 0.0, supply), &InitialState::default(), 1e-6, 0.0).unwrap();
    let mut resumed = straight.clone();
    drive(&mut straight, 0, 2000);
    drive(&mut resumed, 0, 1000);
    let saved = serde_json::to_string(&resumed).unwrap();
    let mut resumed: Joint = serde_json::from_str(&saved).unwrap();
    drive(&mut resumed, 1000, 2000);
    assert_eq!(straight.state.y.map(f64::to_bits), resumed.state.y.map(f64::to_bits));
    assert_eq!(straight.state.h.to_bits(), resumed.state.h.to_bits());
}

/// y' = y^2 from y = 1 blows up at t = 1.
struct BlowUp;
impl OdeSystem<1> for BlowUp {
    fn rhs(&self, y: &[f64; 1]) -> [f64; 1] {
        [y[0] * y[0]]
    }
    fn jacobian(&self, y: &[f64; 1]) -> [[f64; 1]; 1] {
        [[2.0 * y[0]]]
    }
}

#[test]
fn failure_is_an_error_at_a_finite_state() {
    let mut state = IntegratorState { t: 0.0, y: [1.0], h: 1e-3 };
    let tol = Tolerances { rtol: 1e-6, atol: [1e-6] };
    let result = integrate_to(&BlowUp, &mut state, 2.0, &tol, &mut Stats::default());
    assert!(matches!(result, Err(IntegrationError::StepSizeUnderflow { .. } | IntegrationError::TooManySteps { .. })), "{result:?}");
    assert!(state.y[0].is_finite() && (state.t - 1.0).abs() < 1e-3, "stopped at t = {}, y = {}", state.t, state.y[0]);
}

#[test]
fn end_stop_and_cavitation_are_crossed_without_stalling() {
    // Full valve opening drives the vane into its stop; then reversal.
    let (p, supply) = maestro();
    let mut joint = Joint::new(p.clone(), Inputs::new(0.0, 0.0, supply), &InitialState::default(), 1e-6, 0.0).unwrap();
    joint.inputs.u = 1.0;
    joint.advance_to(3.0).unwrap();
    assert!(joint.state.y[THETA] > p.actuator.theta_max, "vane should press into the stop");
    assert!(joint.state.y[THETA] < p.actuator.theta_max + 0.01);
    joint.inputs.u = -1.0;
    joint.advance_to(4.0).unwrap();
    assert!(joint.state.y[THETA] < p.actuator.theta_max);
    assert!(joint.stats.accepted < 100_000, "stalled: {} steps", joint.stats.accepted);
    assert!(joint.state.y[P_A] >= p.fluid.p_vap && joint.state.y[P_B] >= p.fluid.p_vap);
}
