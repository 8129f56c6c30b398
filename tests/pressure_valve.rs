//! The CEA pressure-control servovalve (seed 000 §4): requirements of §4.1, the prototype's
//! leakage shortfall of §4.2-4.3, Fig. 12's bandwidths and the eq. 30 reduction.

use waterjoint::joints::blocked_ports::BlockedPorts;
use waterjoint::joints::Assembly;
use waterjoint::physics::pressure_valve::*;
use waterjoint::physics::pressure_valve::{self as model, PvInputs};
use waterjoint::valve_study::analysis::{self, M3S_TO_LPM, PA_PER_A_TO_BAR_PER_MA};
use waterjoint::valve_study::scenarios::{self, OPEN_PORT_AREA};
use waterjoint::valve_study::*;

fn bar(pa: f64) -> f64 {
    pa * 1e-5
}

#[test]
fn design_gives_210_bar_at_10_ma_both_ways() {
    let p = PvParams::design();
    let up = bar(analysis::delta_p_at(&p, 10e-3).unwrap());
    let down = bar(analysis::delta_p_at(&p, -10e-3).unwrap());
    assert!((up - 210.0).abs() <= 0.05 * 210.0, "design: {up:.1} bar at +10 mA");
    assert!((up + down).abs() < 0.5, "not antisymmetric: {up:.2} vs {down:.2} bar");
}

#[test]
fn outlet_to_pilot_leakage_caps_the_prototype_near_150_bar() {
    let leaky = PvParams::leaky_prototype();
    let dp = bar(analysis::delta_p_at(&leaky, 10e-3).unwrap());
    assert!((dp - 150.0).abs() <= 0.10 * 150.0, "leaky prototype: {dp:.1} bar at 10 mA");
    // it is the leakage that does it: the same valve with the design clearance reaches 210 bar
    assert!(leaky.g_outlet_pilot() > 20.0 * PvParams::design().g_outlet_pilot());
    // and more leakage caps it further (monotone in the clearance)
    let worse = PvParams { c_fb: 9e-6, ..PvParams::design() };
    let dp_worse = bar(analysis::delta_p_at(&worse, 10e-3).unwrap());
    assert!(dp_worse < dp - 10.0, "9 um: {dp_worse:.1} bar vs 6.5 um: {dp:.1} bar");
}

#[test]
fn gain_curve_is_monotone_and_odd() {
    for p in [PvParams::design(), PvParams::leaky_prototype()] {
        let g = analysis::gain_curve(&p, &scenarios::gain_currents()).unwrap();
        assert_eq!(g.len(), 41);
        for w in g.windows(2) {
            assert!(w[1].delta_p_bar > w[0].delta_p_bar, "not increasing at {} mA", w[1].current_ma);
        }
        for (a, b) in g.iter().zip(g.iter().rev()) {
            assert!((a.delta_p_bar + b.delta_p_bar).abs() < 0.5);
        }
        // no blocked-port pressure difference beyond the supply
        assert!(g.iter().all(|pt| pt.delta_p_bar.abs() <= bar(p.p_s - p.p_t) + 1e-6));
    }
}

#[test]
fn bandwidth_above_20_hz_and_falling_with_dead_volume() {
    let freqs = analysis::log_space(1.0, 2000.0, 50);
    let mut last = f64::INFINITY;
    for frac in DEAD_VOLUME_FRACTIONS {
        let case = scenarios::bode_case(frac, &freqs).unwrap();
        assert!(case.bandwidth_hz > 20.0, "{frac}: {:.1} Hz", case.bandwidth_hz);
        assert!(case.bandwidth_hz < last, "{frac}: {:.1} Hz not below {last:.1} Hz", case.bandwidth_hz);
        // the static gain does not depend on the dead volume
        assert!((case.gain_bar_per_ma - 21.65).abs() < 0.5, "{frac}: K = {}", case.gain_bar_per_ma);
        last = case.bandwidth_hz;
    }
    // 75 % of a Maestro chamber is the slowest, and a real slow-down (Fig. 12)
    assert!(last < 60.0, "75 %: {last:.1} Hz");
}

#[test]
fn every_operating_point_is_stable() {
    for frac in DEAD_VOLUME_FRACTIONS {
        for p in [PvParams::design(), PvParams::leaky_prototype()] {
            let p = PvParams { v_dead: frac * maestro_chamber_volume(), ..p };
            let mut y = analysis::null_state(&p).unwrap();
            for i_ma in [0.0, 5.0, 10.0] {
                y = analysis::steady_state(&p, PvInputs { current: i_ma * 1e-3, f_ext: 0.0 }, y, 0.05).unwrap();
                for (f, zeta) in analysis::linearise(&p, &y).modes() {
                    assert!(zeta > 0.0, "{frac}, {i_ma} mA: mode {f:.1} Hz has damping {zeta}");
                }
            }
        }
    }
}

#[test]
fn resolution_within_2_bar() {
    let p = PvParams::design();
    let r = bar(analysis::resolution(&p, 5e-3).unwrap());
    assert!(r > 0.0 && r <= 2.0, "resolution {r:.3} bar");
    // it follows the spool's static friction: 3x the friction, 3x the band
    let sticky = PvParams { f_stiction: 3.0 * p.f_stiction, ..p };
    let r3 = bar(analysis::resolution(&sticky, 5e-3).unwrap());
    assert!((r3 / r - 3.0).abs() < 0.1, "{r3} vs {r}");
}

#[test]
fn open_port_flow_and_internal_leak() {
    let p = PvParams::design();
    let q_open = analysis::open_port_flow(&p, 10e-3, OPEN_PORT_AREA).unwrap() * M3S_TO_LPM;
    assert!(q_open >= 6.0, "open-port flow {q_open:.2} L/min");
    let leak = analysis::internal_leak(&p).unwrap() * M3S_TO_LPM;
    assert!((leak - 1.0).abs() <= 0.2, "internal leak {leak:.3} L/min");
}

#[test]
fn eq30_reduction_fits_the_nonlinear_model() {
    let freqs = analysis::log_space(1.0, 2000.0, 60);
    let case = scenarios::bode_case(0.75, &freqs).unwrap();
    let fit = scenarios::fit_case(&case).unwrap();
    assert!(fit.rms_error < 0.01, "RMS error {:.4}", fit.rms_error);
    assert!(fit.max_error < 0.02, "max error {:.4}", fit.max_error);
    assert!((fit.tf.k - case.gain_bar_per_ma).abs() < 0.01 * case.gain_bar_per_ma);
    // the slow pair is the compression of the dead volume, the fast one the pilot stage
    assert!(fit.tf.f[1] > 0.5 * case.bandwidth_hz && fit.tf.f[1] < 3.0 * case.bandwidth_hz, "{:?}", fit.tf);
    assert!(fit.tf.f[2] > 300.0 && fit.tf.f[2] < 1500.0, "{:?}", fit.tf);
    // the fit is not trivially good: a single second-order lag misses the pilot stage
    let one_pole_pair = Eq30 { f: [f64::INFINITY, fit.tf.f[1], 1e9], m: [0.0, fit.tf.m[1], 0.5], ..fit.tf };
    let worst = freqs
        .iter()
        .filter(|&&f| f <= scenarios::FIT_BAND[1])
        .map(|&f| {
            let p = PvParams { v_dead: case.v_dead, ..PvParams::design() };
            let y = analysis::null_state(&p).unwrap();
            let h = analysis::linearise(&p, &y).response(f) * PA_PER_A_TO_BAR_PER_MA;
            (one_pole_pair.eval(f) - h).norm() / case.gain_bar_per_ma
        })
        .fold(0.0, f64::max);
    assert!(worst > 10.0 * fit.max_error, "{worst} vs {}", fit.max_error);
}

#[test]
fn linearisation_matches_nonlinear_sine_response() {
    let p = PvParams { v_dead: 0.75 * maestro_chamber_volume(), ..PvParams::design() };
    let y = analysis::null_state(&p).unwrap();
    let lin = analysis::linearise(&p, &y);
    let f = 20.0;
    let (amp, phase) = analysis::sine_response(&p, y, f, scenarios::SINE_SMALL, 6).unwrap();
    let h = lin.response(f);
    assert!((amp / h.norm() - 1.0).abs() < 0.03, "{amp} vs {}", h.norm());
    assert!((phase - h.arg().to_degrees()).abs() < 2.0, "{phase} vs {}", h.arg().to_degrees());
}

#[test]
fn null_is_a_symmetric_equilibrium() {
    let p = PvParams::design();
    let y = analysis::null_state(&p).unwrap();
    assert!(analysis::delta_p(&y).abs() < 1.0);
    assert!((y[model::P_R] - y[model::P_L]).abs() < 1.0);
    let f = BlockedPorts::rhs(&p, &PvInputs::default(), &y);
    let scales = model::state_scales(&p);
    for i in 0..model::N {
        assert!((f[i] / scales[i]).abs() < 1e-3, "{}: {}", model::STATE_NAMES[i], f[i]);
    }
    assert!(p.validate().is_ok());
    assert!(PvParams { d_fb: p.d_s, ..p.clone() }.validate().is_err());
    assert!(PvParams { x_o: -1.0, ..p }.validate().is_err());
}

/// The bench's analytic Jacobian against central differences of its right-hand side, at
/// random states on both sides of null (flapper and spool across their openings, pressures
/// across the supply range), on blocked ports, with open ports and with cross-vane leakage.
#[test]
fn bench_jacobian_matches_central_differences() {
    let design = PvParams { v_dead: 1e-5, ..PvParams::design() };
    let valves = [design.clone(), PvParams { a_out: OPEN_PORT_AREA, ..PvParams::leaky_prototype() }, PvParams { a_f: 2e-7, i_0: 1e-3, ..design }];
    let mut seed = 4242u64;
    let mut uniform = |lo: f64, hi: f64| {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
    };
    let (mut worst, mut checked) = (0.0f64, 0);
    for case in 0..1500 {
        let p = &valves[case % valves.len()];
        let inputs = PvInputs { current: uniform(-12e-3, 12e-3), f_ext: uniform(-0.3, 0.3) };
        // pressures off the kinks at p_T and p_S (flow-force and jet-root clamps)
        let pressure = |u: &mut dyn FnMut(f64, f64) -> f64| u(3e5, 205e5);
        let y = [
            uniform(-25e-6, 25e-6),
            uniform(-0.05, 0.05),
            pressure(&mut uniform),
            pressure(&mut uniform),
            uniform(-40e-6, 40e-6),
            uniform(-0.02, 0.02),
            pressure(&mut uniform),
            pressure(&mut uniform),
        ];
        let analytic = BlockedPorts::rhs_and_jacobian(p, &inputs, &y).1;
        let scales = model::state_scales(p);
        for j in 0..model::N {
            let h = 1e-5 * scales[j];
            let (mut yp, mut ym) = (y, y);
            yp[j] += h;
            ym[j] -= h;
            let (fp, fm) = (BlockedPorts::rhs(p, &inputs, &yp), BlockedPorts::rhs(p, &inputs, &ym));
            for i in 0..model::N {
                let row_scale: f64 = (0..model::N).map(|k| (analytic[i][k] * scales[k]).abs()).fold(1e-300, f64::max);
                let numeric = (fp[i] - fm[i]) / (2.0 * h);
                let error = (analytic[i][j] - numeric).abs() * scales[j] / row_scale;
                assert!(error < 1e-6, "case {case}: d f{i} / d y{j} at {y:?}: analytic {} vs central {numeric}", analytic[i][j]);
                worst = worst.max(error);
                checked += 1;
            }
        }
    }
    eprintln!("worst scaled Jacobian error {worst:.1e} over {checked} entries");
}

#[test]
fn run_scenarios_writes_figures() {
    let dir = std::env::temp_dir().join(format!("waterjoint_pv_{}", std::process::id()));
    let s = run_scenarios(&dir).unwrap();
    for name in ["gain_curve.csv", "gain_curve.svg", "bode.csv", "bode.svg", "eq30_fit.csv", "eq30_fit_75.svg", "README.md", "summary.json"] {
        let path = dir.join(name);
        assert!(path.exists() && std::fs::metadata(&path).unwrap().len() > 100, "{name}");
    }
    assert_eq!(s.bode.len(), 4);
    assert_eq!(s.sine_checks.len(), 4);
    let md = std::fs::read_to_string(dir.join("README.md")).unwrap();
    assert!(md.contains("210 bar for 10 mA"));
    println!("{md}");
    std::fs::remove_dir_all(&dir).ok();
}
