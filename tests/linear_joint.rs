//! Physics of the linear joint (seed 000 §5): analytic Jacobian, mass conservation with the
//! valve closed (passive-jack volume and accumulator included), mirror symmetry, the
//! supply-side compensation, the valve's speed saturation, presets and validation.

use waterjoint::joints::JointDescriptor;
use waterjoint::joints::linear::{LinearAssembly as L, LinearInitial, LinearInputs, LinearJoint, LinearParams, LINEAR_PRESETS};
use waterjoint::joints::{Assembly, Joint, Motion};
use waterjoint::physics::Parameters;

mod common;
use common::{central_jacobian, reversing_trace, Lcg};

const N: usize = L::N;

fn preset(name: &str) -> (LinearParams, LinearInputs) {
    let (p, s) = L::preset(name).unwrap();
    (p, LinearInputs { u: 0.0, f_ext: 0.0, p_s: s.p_s, p_t: s.p_t })
}

fn is_pressure(j: usize) -> bool {
    j == L::P_A || j == L::P_B || j == L::P_SV
}

#[test]
fn analytic_jacobian_matches_finite_differences() {
    let mut rng = Lcg(11);
    let mut checked = 0;
    for case in 0..4000 {
        let (mut p, mut inp) = preset(LINEAR_PRESETS[case % 2]);
        if case % 4 >= 2 {
            // the extensions and the other branches: entrained air, overlap, null bias,
            // Stribeck peak, inclination, relief
            p.fluid.alpha_air = 0.03;
            p.valve.x_d = 0.03;
            p.valve.u_0 = 0.02;
            p.friction.f_s = 600.0;
            p.load.incline = 0.4;
            p.supply.p_relief = 215e5;
        }
        inp.u = rng.uniform(-1.3, 1.3);
        inp.f_ext = rng.uniform(-5e3, 5e3);
        let pick_p = |rng: &mut Lcg| match rng.uniform(0.0, 4.0) as u32 {
            0 => inp.p_t + rng.uniform(0.0, 0.9e5),
            1 => inp.p_s - rng.uniform(-0.9e5, 0.9e5),
            2 => rng.uniform(215e5, 300e5),
            _ => rng.uniform(5e5, 2e7),
        };
        let stroke = p.cylinder.stroke;
        let y = [
            rng.uniform(-1.2, 1.2),
            rng.uniform(-50.0, 50.0),
            pick_p(&mut rng),
            pick_p(&mut rng),
            pick_p(&mut rng),
            rng.uniform(-0.01, stroke + 0.01),
            rng.uniform(-0.02, 0.02) * if case % 3 == 0 { 50.0 } else { 1.0 },
        ];
        // kinks (clamps, land openings, stops, check valve and relief openings, the
        // accumulator's precharge) make central differences unreliable within h of them
        let near = |a: f64, b: f64, tol: f64| (a - b).abs() < tol;
        let dp_in = inp.p_s - y[L::P_SV];
        let near_kink = near(y[0].abs(), 1.0, 1e-3)
            || y[0].abs() < 1e-3
            || near(y[0].abs(), p.valve.x_d, 1e-3)
            || near(y[L::X], 0.0, 1e-3)
            || near(y[L::X], stroke, 1e-3)
            || near(dp_in, 0.0, 50.0)
            || near(dp_in, p.supply.p_crack, 50.0)
            || near(y[L::P_SV], p.supply.p_relief, 50.0)
            || near(y[L::P_SV], p.supply.p_relief + p.supply.dp_relief, 50.0)
            || near(y[L::P_SV], p.supply.p_acc, 50.0);
        if near_kink {
            continue;
        }
        let analytic = L::rhs_and_jacobian(&p, &inp, &y).1;
        let numeric = central_jacobian(|y| L::rhs(&p, &inp, y), &y, is_pressure);
        for i in 0..N {
            let row_scale: f64 = (0..N).map(|j| (analytic[i][j] * y[j].abs().max(1e-3)).abs()).fold(1e-12, f64::max);
            for j in 0..N {
                let diff = (analytic[i][j] - numeric[i][j]).abs() * y[j].abs().max(1e-3);
                assert!(diff <= 1e-4 * row_scale, "case {case}: d f{i}/d y{j}: analytic {} vs numeric {} (y = {y:?})", analytic[i][j], numeric[i][j]);
                checked += 1;
            }
        }
    }
    assert!(checked > 100_000, "only {checked} entries checked");
}

/// ∫_{p0}^{p1} C(s) e^{s/beta} ds by Simpson's rule (C: the accumulator's compliance).
fn stored(p: &LinearParams, p0: f64, p1: f64) -> f64 {
    let n = 2000;
    let h = (p1 - p0) / n as f64;
    let f = |s: f64| p.supply.accumulator_compliance(s).0 * (s / p.fluid.beta).exp();
    let mut sum = f(p0) + f(p1);
    for k in 1..n {
        sum += f(p0 + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

/// With the valve closed (no leakage), the check valve shut and no relief, each node's
/// fluid is conserved while the section moves: with a constant bulk modulus the model's
/// continuity conserves V e^{p/beta} in a chamber, and V e^{p/beta} + ∫ C e^{p/beta} dp in
/// the supply node with its accumulator. The passive jack's volume moves with x.
#[test]
fn closed_valve_conserves_the_fluid_of_every_node() {
    for accumulator in [false, true] {
        let (mut p, mut inp) = preset("cea_linear_with_passive");
        p.valve.x_leak = 0.0;
        p.cylinder.c_l = 0.0;
        p.supply.p_relief = 1e10;
        if !accumulator {
            p.supply.v_acc = 0.0;
        }
        // the node well above the pump: the check valve stays shut
        const P_SV_0: f64 = 300e5;
        let init = LinearInitial { p_sv: Some(P_SV_0), x: 0.6, ..Default::default() };
        let mut joint: LinearJoint = Joint::new(p.clone(), inp, &init, 1e-9, 0.0).unwrap();
        let beta = p.fluid.beta;
        let invariants = |y: &[f64; N]| {
            let (v_a, v_b) = p.cylinder.volumes(y[L::X]);
            [
                v_a * (y[L::P_A] / beta).exp(),
                v_b * (y[L::P_B] / beta).exp(),
                p.supply_volume(y[L::X]) * (y[L::P_SV] / beta).exp() + stored(&p, P_SV_0, y[L::P_SV]),
            ]
        };
        let start = invariants(&joint.state.y);
        let (mut moved, mut dp_sv): (f64, f64) = (0.0, 0.0);
        for k in 1..=400 {
            // an external force back and forth: the section moves on the hydraulic spring
            inp.f_ext = 2e4 * (k as f64 * 0.05).sin();
            joint.inputs = inp;
            joint.advance_to(k as f64 * 1e-3).unwrap();
            let y = joint.state.y;
            moved = moved.max((y[L::X] - 0.6).abs());
            dp_sv = dp_sv.max((y[L::P_SV] - P_SV_0).abs());
            for (node, (now, then)) in invariants(&y).iter().zip(start).enumerate() {
                assert!((now - then).abs() <= 1e-9 * then, "accumulator {accumulator}, node {node}: {now} vs {then} at step {k}");
            }
        }
        assert!(moved > 5e-4, "the section barely moved: {moved} m");
        assert!(dp_sv > 1e3, "the supply node saw no pressure change: {dp_sv} Pa");
    }
}

/// With equal areas, no passive jacks, no gravity or offset, opposite commands mirror
/// the motion about mid-stroke and swap the chambers.
#[test]
fn equal_areas_give_mirrored_trajectories() {
    let (mut p, inp) = preset("cea_linear_without_passive");
    p.cylinder.a_b = p.cylinder.a_a;
    p.load.f_offset = 0.0;
    let mid = 0.5 * p.cylinder.stroke;
    let run = |u: f64| {
        let joint: LinearJoint = Joint::new(p.clone(), inp, &LinearInitial { x: mid, ..Default::default() }, 1e-8, 0.0).unwrap();
        reversing_trace(joint, u, |i| &mut i.u)
    };
    let (plus, minus) = (run(0.4), run(-0.4));
    let mut reach: f64 = 0.0;
    for (a, b) in plus.iter().zip(&minus) {
        reach = reach.max((a[L::X] - mid).abs());
        assert!((a[L::X] + b[L::X] - 2.0 * mid).abs() <= 1e-9, "x {} vs {}", a[L::X], b[L::X]);
        assert!((a[L::V] + b[L::V]).abs() <= 1e-7 * a[L::V].abs().max(1e-3), "v {} vs {}", a[L::V], b[L::V]);
        assert!((a[L::P_A] - b[L::P_B]).abs() <= 1e-8 * a[L::P_A], "p_A {} vs p_B {}", a[L::P_A], b[L::P_B]);
        assert!((a[L::P_SV] - b[L::P_SV]).abs() <= 1e-8 * a[L::P_SV], "p_Sv {} vs {}", a[L::P_SV], b[L::P_SV]);
    }
    assert!(reach > 0.1, "the joint barely moved: {reach} m");
}

/// The highest supply-node pressure while the joint retracts at 0.8 m/s for 0.9 s, moved
/// by the arm (motion coupling) with the valve commanded to retract.
fn peak_supply_on_retraction(p: &LinearParams) -> Result<f64, String> {
    let (_, mut inp) = preset("cea_linear_with_passive");
    inp.u = -1.0;
    let mut joint: LinearJoint = Joint::new(p.clone(), inp, &LinearInitial { x: 1.1, ..Default::default() }, 1e-6, 0.0).map_err(|e| e.to_string())?;
    let mut peak: f64 = 0.0;
    for k in 1..=900 {
        let t = k as f64 * 1e-3;
        joint.motion = Some(Motion { position: 1.1 - 0.8 * (t - 1e-3), velocity: -0.8 });
        joint.advance_to(t).map_err(|e| e.to_string())?;
        peak = peak.max(joint.state.y[L::P_SV]);
    }
    Ok(peak)
}

/// When the supply jack expels more than the valve draws (a passive jack larger than the
/// primary jack's annulus), the retraction has nowhere to put the fluid: without
/// compensation the supply node's pressure runs away, with the accumulator and relief it
/// stays bounded. With the preset's geometry the valve draws more than the jack expels.
#[test]
fn compensation_bounds_the_supply_pressure_on_fast_retraction() {
    let (mut p, inp) = preset("cea_linear_with_passive");
    let preset_peak = peak_supply_on_retraction(&p).unwrap();
    assert!(preset_peak <= inp.p_s * 1.001, "preset geometry: the valve draws more than the jack expels, yet p_Sv reached {preset_peak}");

    p.passive.a_s = 2.0 * p.cylinder.a_b;
    let compensated = peak_supply_on_retraction(&p).unwrap();
    assert!(compensated < 1.3 * inp.p_s, "with accumulator and relief p_Sv reached {compensated} Pa");
    p.supply.v_acc = 0.0;
    p.supply.p_relief = 1e10;
    match peak_supply_on_retraction(&p) {
        Ok(peak) => assert!(peak > 3.0 * inp.p_s, "without compensation p_Sv only reached {peak} Pa"),
        Err(e) => assert!(e.contains("step"), "{e}"),
    }
}

/// The time to the largest speed and that speed for a full command from near one end.
fn saturated_speed(name: &str, u: f64) -> f64 {
    let (p, mut inp) = preset(name);
    inp.u = u;
    let x0 = if u > 0.0 { 0.05 } else { p.cylinder.stroke - 0.05 };
    let mut joint: LinearJoint = Joint::new(p, inp, &LinearInitial { x: x0, ..Default::default() }, 1e-6, 0.0).unwrap();
    joint.advance_to(0.4).unwrap();
    joint.outputs().v
}

/// The servovalve preset saturates the extension near 0.8 m/s at 210 bar (seed 000 §5);
/// the retraction is slower (the annulus is 3/4 of the piston) and the passive jack's
/// friction costs a few percent.
#[test]
fn speed_saturates_near_0_8_m_per_s() {
    let with = saturated_speed("cea_linear_with_passive", 1.0);
    let without = saturated_speed("cea_linear_without_passive", 1.0);
    assert!((with - 0.8).abs() < 0.05, "extension with passive jack saturates at {with} m/s");
    assert!(without > with && without < 1.15 * with, "without passive jack {without} m/s vs {with} m/s");
    let back = saturated_speed("cea_linear_with_passive", -1.0);
    assert!(back < -0.5 && back > -with, "retraction saturates at {back} m/s");
}

#[test]
fn presets_carry_table_4() {
    let (with, inp) = preset("cea_linear_with_passive");
    let (without, _) = preset("cea_linear_without_passive");
    let total = |p: &LinearParams| (p.friction.b_v + p.passive.b_v, p.friction.f_c + p.passive.f_c);
    assert_eq!(total(&with), (24600.0, 738.0));
    assert_eq!(total(&without), (20600.0, 214.0));
    // the constant force the chamber pressures see at rest is Table 4's offset
    assert!((with.resisting_force_at_rest(inp.p_s, inp.p_t) - 305.0).abs() < 1e-6);
    assert!((without.resisting_force_at_rest(inp.p_s, inp.p_t) + 378.0).abs() < 1e-9);
    assert_eq!(without.supply_volume(1.0), without.supply.v_line);
    assert!(L::preset("nope").is_none());
}

#[test]
fn default_start_is_mid_stroke_at_rest() {
    for name in LINEAR_PRESETS {
        let (p, inp) = preset(name);
        let mid = 0.5 * p.cylinder.stroke;
        let mut joint: LinearJoint = Joint::new(p.clone(), inp, &LinearInitial { x: mid, ..Default::default() }, 1e-8, 0.0).unwrap();
        let a0 = L::rhs(&p, &inp, &joint.state.y)[L::V];
        assert!(a0.abs() < 1e-9, "{name}: starts accelerating at {a0} m/s2");
        // the null leakage of the valve lets it creep only slowly
        joint.advance_to(0.5).unwrap();
        assert!((joint.state.y[L::X] - mid).abs() < 5e-3, "{name}: drifted to {}", joint.state.y[L::X]);
    }
}

#[test]
fn validation_names_the_parameter() {
    let (mut p, inp) = preset("cea_linear_with_passive");
    p.cylinder.a_b = 2.0 * p.cylinder.a_a;
    let e = L::validate(&p, &inp).unwrap_err().to_string();
    assert!(e.contains("cylinder.A_B"), "{e}");
    let (mut p, _) = preset("cea_linear_with_passive");
    p.set("load.m", 0.0).unwrap_err();
    p.set("supply.V_acc", 2e-3).unwrap();
    assert_eq!(p.supply.v_acc, 2e-3);
    let mut bad = inp;
    bad.p_s = bad.p_t;
    assert!(L::validate(&p, &bad).unwrap_err().to_string().contains("p_S"));
}

#[test]
fn restart_from_saved_state_is_bit_identical() {
    let (p, mut inp) = preset("cea_linear_with_passive");
    inp.u = 0.7;
    let mut a: LinearJoint = Joint::new(p, inp, &LinearInitial { x: 0.6, ..Default::default() }, 1e-6, 0.0).unwrap();
    a.advance_to(0.1).unwrap();
    let saved = serde_json::to_string(&a).unwrap();
    a.advance_to(0.3).unwrap();
    let mut b: LinearJoint = serde_json::from_str(&saved).unwrap();
    b.advance_to(0.3).unwrap();
    assert_eq!(a.state.y, b.state.y);
    assert_eq!(a.state.h, b.state.h);
}

#[test]
fn the_models_start_values_are_the_default_preset() {
    use waterjoint::joints::linear_model::LinearModel;
    use waterjoint::joints::JointModel;
    let model = LinearModel::default();
    assert_eq!(model, LinearModel::preset(LINEAR_PRESETS[0]).unwrap());
    assert_eq!(model.params, L::preset(LINEAR_PRESETS[0]).unwrap().0);
    assert_eq!(model.start.x_0, 0.5 * model.params.cylinder.stroke, "the default start is mid-stroke");
    for v in LinearModel::variables() {
        if let (Some(start), Some(value)) = (v.start, v.number(&model)) {
            assert_eq!(start, value, "{}", v.name);
        }
    }
}
