//! Physics of the EHA bench's pump-controlled cylinder: analytic Jacobian against central
//! differences, the piston's speed from the pump's displacement, the closed centre locking
//! both lines, and the preset as documented.

use waterjoint::joints::eha::{EhaAssembly as E, EhaInitial, EhaInputs, EhaJoint, EhaParams};
use waterjoint::joints::Assembly;
use waterjoint::physics::directional_valve::ValvePosition;
use waterjoint::physics::loading_device::LoadPhase;
use waterjoint::physics::Parameters;

mod common;
use common::{central_jacobian, Lcg};

const P_AMB: f64 = 1.01325e5;

fn inputs(n: f64, valve: ValvePosition, load: LoadPhase) -> EhaInputs {
    EhaInputs { n, valve, load, p_amb: P_AMB }
}

#[test]
fn analytic_jacobian_matches_central_differences() {
    let mut rng = Lcg(28);
    let mut checked = 0;
    for case in 0..3000 {
        let mut p = documented();
        if case % 2 == 1 {
            // the candidates' terms
            p.hose.k_wall = rng.uniform(0.0, 3e-8);
            p.fluid.alpha_air = rng.uniform(0.0, 0.02);
            p.friction.f_c = rng.uniform(0.0, 2e3);
            p.friction.f_s = p.friction.f_c;
            p.friction.b_v = rng.uniform(0.0, 5e4);
            p.cylinder.c_l = rng.uniform(0.0, 1e-12);
            p.pump.eta_v = rng.uniform(0.3, 1.0);
            p.load.x_free = rng.uniform(0.0, 4e-3);
            p.load.x_engage = rng.uniform(1e-3, 5e-3);
            p.load.f = rng.uniform(0.0, 1e4);
            p.load.f_ret = rng.uniform(-2e3, 1e3);
            p.load.tau_release = rng.uniform(0.0, 1.0);
        }
        let valve = [ValvePosition::Extend, ValvePosition::Centre, ValvePosition::Retract][case % 3];
        let load = if case % 5 < 3 { LoadPhase::Holding } else { LoadPhase::Released { t_released: rng.uniform(0.0, 2.0) } };
        let inp = inputs(rng.uniform(0.0, 2000.0), valve, load);
        let y = [
            P_AMB + rng.uniform(0.5e5, 80e5),
            P_AMB + rng.uniform(0.5e5, 80e5),
            rng.uniform(-2e-3, 0.076),
            rng.uniform(-0.03, 0.03),
            rng.uniform(-1e-7, 1.5e-4),
            rng.uniform(-1e-7, 1.5e-4),
        ];
        // kinks (stops, pump flow at 0, bladder seat, load engagement ends) make central
        // differences unreliable within h of them
        let ext = p.encoder.extension(y[E::X]);
        let near = |a: f64, b: f64, tol: f64| (a - b).abs() < tol;
        let sign = valve.sign();
        let q = p.pump.d * inp.n / 60.0 - p.pump.leakage_coefficient() * sign * (y[E::P_A] - y[E::P_B]);
        let near_kink = near(ext, 0.0, 1e-5)
            || near(ext, p.cylinder.stroke, 1e-5)
            || (sign != 0.0 && q.abs() < 1e-8)
            || y[E::VF_A].abs() < 1e-9
            || y[E::VF_B].abs() < 1e-9
            || near(y[E::X], p.load.x_free, 1e-5)
            || near(y[E::X], p.load.x_free + p.load.x_engage, 1e-5);
        if near_kink {
            continue;
        }
        let analytic = E::rhs_and_jacobian(&p, &inp, &y).1;
        let numeric = central_jacobian(|y| E::rhs(&p, &inp, y), &y, |j| j == E::P_A || j == E::P_B);
        for i in 0..E::N {
            let row_scale: f64 = (0..E::N).map(|j| (analytic[i][j] * y[j].abs().max(1e-6)).abs()).fold(1e-20, f64::max);
            for j in 0..E::N {
                let diff = (analytic[i][j] - numeric[i][j]).abs() * y[j].abs().max(1e-6);
                assert!(diff <= 1e-4 * row_scale, "case {case}: d f{i}/d y{j}: analytic {} vs numeric {} (y = {y:?})", analytic[i][j], numeric[i][j]);
                checked += 1;
            }
        }
    }
    assert!(checked > 50_000, "only {checked} entries checked");
}

fn documented() -> EhaParams {
    E::preset("eha_bench").expect("the preset")
}

fn start(p: &EhaParams, inp: EhaInputs) -> EhaJoint {
    let init = EhaInitial { p_a: P_AMB + 5e5, p_b: P_AMB + 5e5, x: 0.0, v: 0.0 };
    EhaJoint::new(p.clone(), inp, &init, 1e-6, 0.0).expect("a valid joint")
}

/// Without leakage, the piston runs at the pump's flow over the cap area extending against a
/// load (the load keeps the line fed the high one, so its accumulator stays shut) and over
/// the annulus retracting: the displacement and the areas act as documented.
#[test]
fn piston_speed_is_the_pump_flow_over_the_area() {
    let mut p = documented();
    p.pump.eta_v = 1.0;
    p.load.f = 2000.0;
    let n = 1000.0;
    let q = p.pump.d * n / 60.0;
    for (valve, area) in [(ValvePosition::Extend, p.cylinder.a_a), (ValvePosition::Retract, p.cylinder.a_b)] {
        let mut joint = start(&p, inputs(0.0, ValvePosition::Centre, LoadPhase::Holding));
        if valve == ValvePosition::Retract {
            joint.state.y[E::X] = 0.03;
        }
        let load = if valve == ValvePosition::Extend { LoadPhase::Holding } else { LoadPhase::Released { t_released: 0.0 } };
        joint.inputs = inputs(n, valve, load);
        joint.advance_to(0.5).unwrap();
        let x0 = joint.state.y[E::X];
        joint.advance_to(1.0).unwrap();
        let speed = (joint.state.y[E::X] - x0).abs() / 0.5;
        let expected = q / area;
        assert!((speed - expected).abs() < 0.01 * expected, "{valve:?}: {speed} m/s against {expected} m/s");
    }
}

/// Centred, the valve locks both lines: a load on the rod raises p_A and the piston stays
/// (within the oil's compression), whatever the motor does.
#[test]
fn closed_centre_locks_the_lines() {
    let mut p = documented();
    p.load.f = 5000.0;
    let mut joint = start(&p, inputs(1500.0, ValvePosition::Centre, LoadPhase::Holding));
    joint.state.y[E::X] = 0.02;
    joint.advance_to(1.0).unwrap();
    let y = joint.state.y;
    let p_a_gauge = y[E::P_A] - P_AMB;
    let force = p.cylinder.a_a * p_a_gauge - p.cylinder.a_b * (y[E::P_B] - P_AMB);
    assert!((force - 5000.0).abs() < 20.0, "hydraulic force {force} N against the 5000 N load");
    assert!((y[E::X] - 0.02).abs() < 0.5e-3, "the piston moved to {} m", y[E::X]);
}

#[test]
fn preset_is_the_documented_rig() {
    let p = documented();
    p.validate().unwrap();
    assert_eq!((p.pump.d, p.pump.eta_v, p.pump.n_nom, p.pump.dp_nom), (1.6e-6, 0.92, 1500.0, 250e5));
    assert_eq!((p.cylinder.a_a, p.cylinder.a_b, p.cylinder.stroke, p.cylinder.v_0a), (19.635e-4, 16.49e-4, 0.075, 1e-6));
    assert_eq!((p.accumulator.v_c, p.accumulator.p_pre), (0.35e-3, 2e5));
    assert_eq!((p.valve.u_deadband, p.valve.t_switch), (112.0, 0.0));
    assert_eq!((p.friction.f_c, p.friction.b_v, p.cylinder.c_l, p.hose.k_wall), (0.0, 0.0, 0.0, 0.0));
    assert!((p.hose.volume() - 5.890e-5).abs() < 1e-8, "hose volume {}", p.hose.volume());
    assert_eq!(p.fluid.alpha_air, 0.001);
    // the documented leakage: 8 % of 1.6 cm3 at 1500 rpm lost over 250 bar
    assert!((p.pump.leakage_coefficient() - 1.28e-13).abs() < 1e-16);
    assert!(EhaParams::rows().iter().any(|r| r.name == "pump.D") && EhaParams::rows().iter().any(|r| r.name == "cylinder.A_B"));
    assert!(E::preset("no_such_rig").is_none());
}
