//! Shared helpers of the integration tests: the spec's conformance vectors, a reproducible
//! random generator, finite differences.
#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};
use std::process::Command;
use waterjoint::joints::JointDescriptor;
use waterjoint::joints::flow_rotary::FlowJoint as Joint;
use waterjoint::joints::rotary_model::RotaryModel;
use waterjoint::joints::{Assembly, JointModel};
use waterjoint::table::Table;

pub fn shared_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared")
}

pub const VECTOR_COLUMNS: &[&str] = &["time", "u", "tau_ext", "x_v", "p_A", "p_B", "theta", "omega", "tau_hyd"];

pub fn load_vector(name: &str) -> Table {
    let path = shared_dir().join("conformance").join(format!("{name}.csv"));
    Table::read(&path, VECTOR_COLUMNS, &[]).expect("conformance vector readable")
}

/// Preset and settings of each conformance vector, as the spec's table gives them.
pub fn vector_joint(name: &str, rtol: f64) -> Joint {
    let (preset, settings): (&str, &[(&str, f64)]) = match name {
        "iha_valve_step" => ("iha_tapwater", &[("theta_0", -1.5)]),
        "maestro_sine_gravity" => ("maestro_water", &[]),
        "maestro_load_steps" => ("maestro_water", &[("load.M_x", 0.0), ("theta_0", 0.5)]),
        "maestro_position_loop" => ("maestro_water", &[]),
        _ => panic!("unknown vector {name}"),
    };
    let mut model = RotaryModel::preset(preset).unwrap();
    for &(key, value) in settings {
        model.set(key, value).unwrap();
    }
    model.build_flow(rtol, 0.0).unwrap()
}

/// Position controller of `maestro_position_loop`.
pub fn position_loop_command(t: f64, theta: f64, omega: f64) -> f64 {
    let reference = if t < 0.2 - 1e-9 { 0.0 } else if t < 1.7 - 1e-9 { 2.0 } else { 1.0 };
    (2.0 * (reference - theta) - 0.05 * omega).clamp(-1.0, 1.0)
}

#[derive(Debug, Default, Clone, Copy)]
pub struct MaxErrors {
    pub theta: f64,
    pub omega: f64,
    pub p: f64,
}

/// Replays a vector at 1 ms steps (the position loop closed on the simulated
/// state) and returns the largest deviations from the reference.
pub fn replay(name: &str, rtol: f64) -> MaxErrors {
    let table = load_vector(name);
    let mut joint = vector_joint(name, rtol);
    let col = |c: &str| table.column_index(c).unwrap();
    let (iu, itau, ith, iom, ipa, ipb) = (col("u"), col("tau_ext"), col("theta"), col("omega"), col("p_A"), col("p_B"));
    let mut err = MaxErrors::default();
    for row in &table.rows {
        let t = row[0];
        joint.advance_to(t).expect("integration succeeds");
        let y = joint.outputs();
        err.theta = err.theta.max((y.theta - row[ith]).abs());
        err.omega = err.omega.max((y.omega - row[iom]).abs());
        err.p = err.p.max((y.p_a - row[ipa]).abs()).max((y.p_b - row[ipb]).abs());
        joint.inputs.u = if name == "maestro_position_loop" {
            position_loop_command(t, y.theta, y.omega)
        } else {
            row[iu]
        };
        joint.inputs.tau_ext = row[itau];
    }
    err
}

/// A directory under the system temp dir, removed when dropped.
pub struct TempDir(pub PathBuf);

impl TempDir {
    pub fn new(tag: &str) -> Self {
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos();
        let dir = std::env::temp_dir().join(format!("waterjoint-{tag}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("create temp dir");
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The cdylib of the profile under test. `cargo test` builds it next to the test
/// executable (target/<profile>/deps/) and does not copy it up to target/<profile>/
/// (only `cargo build` does, so that copy may be stale); prefer the fresh one.
pub fn cdylib() -> PathBuf {
    let test_dir = std::env::current_exe().expect("test executable path").parent().expect("deps dir").to_path_buf();
    let profile_dir = PathBuf::from(env!("CARGO_BIN_EXE_waterjoint")).parent().expect("target/<profile>").to_path_buf();
    let candidates = [test_dir.join("libwaterjoint.so"), profile_dir.join("libwaterjoint.so")];
    candidates.iter().find(|p| p.exists()).cloned().unwrap_or_else(|| {
        panic!("libwaterjoint.so not found in {candidates:?}: the crate's cdylib was not built")
    })
}

/// Packages the FMU with the `waterjoint package` subcommand of this profile's binary
/// and the cdylib next to it.
pub fn package_fmu(dir: &Path) -> PathBuf {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_waterjoint"));
    let library = cdylib();
    let out = dir.join("WaterJoint.fmu");
    let status = Command::new(&exe)
        .arg("package")
        .arg("--library")
        .arg(&library)
        .arg("--out")
        .arg(&out)
        .status()
        .expect("run waterjoint package");
    assert!(status.success(), "waterjoint package failed: {status}");
    assert!(out.exists(), "waterjoint package wrote no {}", out.display());
    out
}


/// The states every 1 ms over 1.5 s of `joint` under the valve command
/// `amplitude * sin(4 t)` (`command`: the command among its inputs): reversals that cross
/// friction's zero-velocity region, for the mirror-symmetry checks of both joints.
pub fn reversing_trace<A: Assembly<N>, const N: usize>(mut joint: waterjoint::joints::Joint<A, N>, amplitude: f64, command: fn(&mut A::Inputs) -> &mut f64) -> Vec<[f64; N]> {
    let mut trace = vec![];
    for k in 1..=1500 {
        *command(&mut joint.inputs) = amplitude * (k as f64 * 0.004).sin();
        joint.advance_to(k as f64 * 1e-3).unwrap();
        trace.push(joint.state.y);
    }
    trace
}

/// Small deterministic generator, so failures reproduce.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Central finite-difference Jacobian of `rhs` at `y`; a state's step is 1e-6 of its size,
/// at least 1e-3 Pa for the states `is_pressure` names and 1e-9 for the others.
pub fn central_jacobian<const N: usize>(rhs: impl Fn(&[f64; N]) -> [f64; N], y: &[f64; N], is_pressure: impl Fn(usize) -> bool) -> [[f64; N]; N] {
    let mut jac = [[0.0; N]; N];
    for j in 0..N {
        let h = 1e-6 * y[j].abs().max(if is_pressure(j) { 1e3 } else { 1e-3 });
        let (mut yp, mut ym) = (*y, *y);
        yp[j] += h;
        ym[j] -= h;
        let (fp, fm) = (rhs(&yp), rhs(&ym));
        for i in 0..N {
            jac[i][j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    jac
}
