//! The packaged FMU loaded by an importer we did not write: the `fmi` crate
//! (crates.io, rust-fmi). It unzips the archive, parses modelDescription.xml with
//! its own schema, dlopens binaries/linux64/WaterJoint.so and calls the FMI 2.0
//! C API. We step `maestro_sine_gravity` at 1 ms with tolerance 1e-8 and compare
//! every row with the spec's bounds.
//!
//! The FMU is packaged fresh for every run into a temporary directory (never
//! into fmu/), from the cdylib that `cargo test` built for the profile it runs in
//! (target/<profile>/deps/libwaterjoint.so), so it always holds the code under test.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiStatus};

mod common;
use common::{package_fmu, TempDir};

#[test]
fn fmi_crate_replays_maestro_sine_gravity_within_spec_bounds() {
    let tmp = TempDir::new("fmi-import");
    let fmu_path = package_fmu(&tmp.0);

    let import: Fmi2Import = fmi::import::from_path(&fmu_path).expect("the fmi crate imports the FMU");
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    let cs = md.co_simulation.as_ref().expect("a CoSimulation element");
    assert_eq!(cs.model_identifier, "WaterJoint");
    let vr = |name: &str| md.model_variable_by_name(name).unwrap_or_else(|e| panic!("variable {name}: {e}")).value_reference;
    let (vr_u, vr_tau) = (vr("u"), vr("tau_ext"));
    let out_names = ["theta", "omega", "p_A", "p_B"];
    let vr_out: Vec<u32> = out_names.iter().map(|n| vr(n)).collect();

    let mut inst = import.instantiate_cs("sine_gravity", false, false).expect("fmi2Instantiate through the fmi crate");
    assert_eq!(Common::get_version(&inst), "2.0");
    assert_eq!(inst.get_types_platform(), "default");
    inst.setup_experiment(Some(1e-8), 0.0, None).expect("fmi2SetupExperiment");
    Common::enter_initialization_mode(&mut inst).expect("fmi2EnterInitializationMode");
    Common::exit_initialization_mode(&mut inst).expect("fmi2ExitInitializationMode");

    let table = common::load_vector("maestro_sine_gravity");
    let (header, rows) = (table.columns, table.rows);
    let col = |c: &str| header.iter().position(|h| h == c).unwrap_or_else(|| panic!("column {c}"));
    let (it, iu, itau) = (col("time"), col("u"), col("tau_ext"));
    let iref: Vec<usize> = out_names.iter().map(|n| col(n)).collect();
    // Spec v1: at tolerance 1e-8, |dtheta| <= 1e-6 rad, |domega| <= 1e-5 rad/s, |dp| <= 100 Pa at every row.
    let bounds = [1e-6, 1e-5, 100.0, 100.0];

    let mut max_err = [0.0f64; 4];
    let mut worst_row = [0usize; 4];
    let mut y = [0.0f64; 4];
    for (k, row) in rows.iter().enumerate() {
        if k > 0 {
            // Inputs of row k-1 held over [t_{k-1}, t_k).
            let prev = &rows[k - 1];
            inst.set_real(&[vr_u, vr_tau], &[prev[iu], prev[itau]]).expect("fmi2SetReal inputs");
            let t = prev[it];
            inst.do_step(t, row[it] - t, true).unwrap_or_else(|e| panic!("fmi2DoStep at t = {t}: {e}"));
        }
        inst.get_real(&vr_out, &mut y).expect("fmi2GetReal outputs");
        for j in 0..4 {
            assert!(y[j].is_finite(), "{} not finite at t = {}", out_names[j], row[it]);
            let e = (y[j] - row[iref[j]]).abs();
            if e > max_err[j] {
                max_err[j] = e;
                worst_row[j] = k;
            }
        }
    }
    let reached = inst.last_successful_time().expect("fmi2GetRealStatus(fmi2LastSuccessfulTime)");
    assert!((reached - rows.last().unwrap()[it]).abs() < 1e-9, "last successful time {reached}");
    Common::terminate(&mut inst).expect("fmi2Terminate");

    println!(
        "maestro_sine_gravity via the fmi crate @1e-8: |dtheta| {:.3e} rad, |domega| {:.3e} rad/s, |dp_A| {:.3e} Pa, |dp_B| {:.3e} Pa",
        max_err[0], max_err[1], max_err[2], max_err[3]
    );
    for j in 0..4 {
        assert!(
            max_err[j] <= bounds[j],
            "{}: max |error| {:e} > {:e} (row {}, t = {})",
            out_names[j],
            max_err[j],
            bounds[j],
            worst_row[j],
            rows[worst_row[j]][it]
        );
    }
}

#[test]
fn fmi_crate_instance_rejects_unknown_value_reference_and_survives_fmu_state_round_trip() {
    let tmp = TempDir::new("fmi-state");
    let fmu_path = package_fmu(&tmp.0);
    let import: Fmi2Import = fmi::import::from_path(&fmu_path).expect("import");
    let md = import.model_description();
    let vr = |name: &str| md.model_variable_by_name(name).unwrap().value_reference;
    let (vr_u, vr_theta) = (vr("u"), vr("theta"));

    let mut inst = import.instantiate_cs("state", false, false).expect("instantiate");
    inst.setup_experiment(Some(1e-8), 0.0, None).unwrap();
    Common::enter_initialization_mode(&mut inst).unwrap();
    Common::exit_initialization_mode(&mut inst).unwrap();
    inst.set_real(&[vr_u], &[0.3]).unwrap();
    let mut t = 0.0;
    for _ in 0..50 {
        inst.do_step(t, 1e-3, false).unwrap();
        t += 1e-3;
    }
    // Save, serialize, step on, restore the deserialized copy, step again: same trajectory.
    let saved = inst.get_fmu_state().expect("fmi2GetFMUstate");
    let bytes = inst.serialize_fmu_state(&saved).expect("fmi2SerializeFMUstate");
    assert!(!bytes.is_empty());
    let t_saved = t;
    let mut first = [0.0];
    for _ in 0..100 {
        inst.do_step(t, 1e-3, false).unwrap();
        t += 1e-3;
    }
    inst.get_real(&[vr_theta], &mut first).unwrap();
    let restored = inst.deserialize_fmu_state(&bytes).expect("fmi2DeSerializeFMUstate");
    inst.set_fmu_state(&restored).ok().expect("fmi2SetFMUstate");
    let mut t = t_saved;
    for _ in 0..100 {
        inst.do_step(t, 1e-3, false).unwrap();
        t += 1e-3;
    }
    let mut second = [0.0];
    inst.get_real(&[vr_theta], &mut second).unwrap();
    assert!(first[0].abs() > 1e-3, "the joint should have moved (theta = {})", first[0]);
    assert_eq!(first[0].to_bits(), second[0].to_bits(), "replay from a deserialized state differs: {} vs {}", first[0], second[0]);

    // An unknown value reference is an error, not a silent value.
    let mut v = [0.0];
    assert!(inst.get_real(&[999_999], &mut v).is_err(), "fmi2GetReal with an unknown value reference must fail");
}
