//! Spec v1 conformance: the four reference vectors within the spec's bounds.

mod common;
use common::replay;

const VECTORS: [&str; 4] = ["iha_valve_step", "maestro_sine_gravity", "maestro_load_steps", "maestro_position_loop"];

/// Vectors that reach the cavitation floor get 10x the bounds (spec).
fn relaxation(name: &str) -> f64 {
    if matches!(name, "iha_valve_step" | "maestro_load_steps") { 10.0 } else { 1.0 }
}

#[test]
fn conformance_at_tight_tolerance() {
    for name in VECTORS {
        let e = replay(name, 1e-8);
        let k = relaxation(name);
        println!("{name} @1e-8: |dtheta| {:.3e} rad, |domega| {:.3e} rad/s, |dp| {:.3e} Pa", e.theta, e.omega, e.p);
        assert!(e.theta <= 1e-6 * k, "{name}: |dtheta| = {:e}", e.theta);
        assert!(e.omega <= 1e-5 * k, "{name}: |domega| = {:e}", e.omega);
        assert!(e.p <= 100.0 * k, "{name}: |dp| = {:e}", e.p);
    }
}

#[test]
fn conformance_at_default_tolerance() {
    for name in VECTORS {
        let e = replay(name, waterjoint::joints::DEFAULT_TOLERANCE);
        let k = relaxation(name);
        println!("{name} @1e-6: |dtheta| {:.3e} rad, |domega| {:.3e} rad/s, |dp| {:.3e} Pa", e.theta, e.omega, e.p);
        assert!(e.theta <= 1e-4 * k, "{name}: |dtheta| = {:e}", e.theta);
        assert!(e.p <= 1e4 * k, "{name}: |dp| = {:e}", e.p);
    }
}
