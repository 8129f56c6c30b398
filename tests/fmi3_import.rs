//! The FMI 3.0 FMU loaded by the `fmi` crate (its `fmi3` feature): it unzips
//! WaterJoint3.fmu, parses its modelDescription with its own FMI 3.0 schema, dlopens
//! binaries/x86_64-linux/WaterJoint.so and resolves every fmi3* symbol. Co-Simulation
//! replays `maestro_sine_gravity` within the spec's bounds at 1e-8; Model Exchange,
//! integrated here by RK4, follows Co-Simulation; with Event Mode and early return a step
//! that meets the end stop ends there, and the master handles the event and goes on.

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::FmiImport;
use fmi::EventFlags;

mod common;
use common::{package_fmu, TempDir};

/// `line` without the attribute `name="..."`.
fn without_attribute(line: &str, name: &str) -> String {
    let key = format!(" {name}=\"");
    match line.find(&key) {
        Some(start) => {
            let end = start + key.len() + line[start + key.len()..].find('"').expect("a closing quote") + 1;
            format!("{}{}", &line[..start], &line[end..])
        }
        None => line.to_string(),
    }
}

/// The packaged WaterJoint3.fmu as the `fmi` crate 0.8 reads it. Its FMI 3.0 schema (strict
/// about attributes) departs from fmi3ModelDescription.xsd, which fmpy validates against: it
/// names `<BaseUnit>`'s ampere exponent `a` (xsd: `A`) and knows no `unit`, `displayUnit` or
/// `nominal` on a `<Float64>` variable. The crate is handed a copy whose description is
/// changed in just that; the binary and everything else are as packaged.
fn import(dir: &std::path::Path) -> Fmi3Import {
    use std::io::{Read, Write};
    let fmi2 = package_fmu(dir);
    let fmu3 = fmi2.with_file_name("WaterJoint3.fmu");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu3).unwrap()).unwrap();
    let for_crate = fmi2.with_file_name("WaterJoint3-for-the-fmi-crate.fmu");
    let mut out = zip::ZipWriter::new(std::fs::File::create(&for_crate).unwrap());
    for k in 0..archive.len() {
        let mut entry = archive.by_index(k).unwrap();
        let name = entry.name().unwrap().to_string();
        let mut data = vec![];
        entry.read_to_end(&mut data).unwrap();
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(data).unwrap();
            assert!(xml.contains(" A=\"1\""), "the ampere exponent the crate misreads");
            let renamed: Vec<String> = xml
                .lines()
                .map(|l| match l.trim_start() {
                    t if t.starts_with("<BaseUnit") => l.replace(" A=\"", " a=\""),
                    t if t.starts_with("<Float64 ") => ["unit", "displayUnit", "nominal"].iter().fold(l.to_string(), |l, a| without_attribute(&l, a)),
                    _ => l.to_string(),
                })
                .collect();
            data = renamed.join("\n").into_bytes();
        }
        out.start_file(name, zip::write::SimpleFileOptions::default()).unwrap();
        out.write_all(&data).unwrap();
    }
    out.finish().unwrap();
    let import: Fmi3Import = fmi::import::from_path(&for_crate).expect("the fmi crate imports the FMI 3.0 FMU");
    assert_eq!(import.model_description().fmi_version, "3.0");
    import
}

fn vr(import: &Fmi3Import, name: &str) -> u32 {
    import.model_description().model_variables.find_by_name(name).unwrap_or_else(|| panic!("variable {name}")).value_reference()
}

#[test]
fn co_simulation_replays_maestro_sine_gravity_within_spec_bounds() {
    let tmp = TempDir::new("fmi3-cs");
    let import = import(&tmp.0);
    let (vr_u, vr_tau) = (vr(&import, "u"), vr(&import, "tau_ext"));
    let names = ["theta", "omega", "p_A", "p_B"];
    let vr_out: Vec<u32> = names.iter().map(|n| vr(&import, n)).collect();
    let mut inst = import.instantiate_cs("sine_gravity", false, false, false, false, &[]).expect("fmi3InstantiateCoSimulation");
    assert_eq!(inst.get_version(), "3.0");
    inst.enter_initialization_mode(Some(1e-8), 0.0, None).expect("fmi3EnterInitializationMode");
    inst.exit_initialization_mode().expect("fmi3ExitInitializationMode");

    let table = common::load_vector("maestro_sine_gravity");
    let col = |c: &str| table.columns.iter().position(|h| h == c).unwrap_or_else(|| panic!("column {c}"));
    let (it, iu, itau) = (col("time"), col("u"), col("tau_ext"));
    let bounds = [1e-6, 1e-5, 100.0, 100.0];
    let mut worst = [0.0f64; 4];
    let mut y = [0.0; 4];
    for (k, row) in table.rows.iter().enumerate() {
        if k > 0 {
            let prev = &table.rows[k - 1];
            inst.set_float64(&[vr_u, vr_tau], &[prev[iu], prev[itau]]).expect("fmi3SetFloat64");
            let (mut event, mut stop, mut early, mut last) = (false, false, false, 0.0);
            inst.do_step(prev[it], row[it] - prev[it], true, &mut event, &mut stop, &mut early, &mut last).expect("fmi3DoStep");
            assert!(!early && (last - row[it]).abs() < 1e-12, "no early return without earlyReturnAllowed");
        }
        inst.get_float64(&vr_out, &mut y).expect("fmi3GetFloat64");
        for j in 0..4 {
            worst[j] = worst[j].max((y[j] - row[col(names[j])]).abs());
        }
    }
    inst.terminate().expect("fmi3Terminate");
    println!("maestro_sine_gravity, FMI 3.0 CS via the fmi crate @1e-8: |dtheta| {:.3e}, |domega| {:.3e}, |dp_A| {:.3e}, |dp_B| {:.3e}", worst[0], worst[1], worst[2], worst[3]);
    for j in 0..4 {
        assert!(worst[j] <= bounds[j], "{}: {:e} > {:e}", names[j], worst[j], bounds[j]);
    }
}

#[test]
fn model_exchange_integrated_by_the_importer_follows_co_simulation() {
    let tmp = TempDir::new("fmi3-me");
    let import = import(&tmp.0);
    let (vr_u, vr_theta, vr_omega) = (vr(&import, "u"), vr(&import, "theta"), vr(&import, "omega"));
    let (u, t_end, h): (f64, f64, f64) = (0.3, 0.1, 1e-5);

    let mut me = import.instantiate_me("me", false, false).expect("fmi3InstantiateModelExchange");
    me.enter_initialization_mode(Some(1e-8), 0.0, None).unwrap();
    me.set_float64(&[vr_u], &[u]).unwrap();
    me.exit_initialization_mode().unwrap();
    let mut flags = EventFlags::default();
    me.update_discrete_states(&mut flags).unwrap();
    assert!(!flags.discrete_states_need_update && !flags.terminate_simulation);
    me.enter_continuous_time_mode().unwrap();
    let n = me.get_number_of_continuous_states().unwrap();
    let ni = me.get_number_of_event_indicators().unwrap();
    assert_eq!((n, ni), (13, 7));
    let mut x = vec![0.0; n];
    me.get_continuous_states(&mut x).unwrap();
    let derivative = |me: &mut fmi::fmi3::instance::InstanceME, t: f64, x: &[f64]| {
        me.set_time(t).unwrap();
        me.set_continuous_states(x).unwrap();
        let mut dx = vec![0.0; x.len()];
        me.get_continuous_state_derivatives(&mut dx).unwrap();
        dx
    };
    // classical RK4 below the chambers' stiffness (their eigenvalue is some 4e4 1/s)
    let steps = (t_end / h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = derivative(&mut me, t, &x);
        let k2 = derivative(&mut me, t + h / 2.0, &x.iter().zip(&k1).map(|(x, d)| x + h / 2.0 * d).collect::<Vec<_>>());
        let k3 = derivative(&mut me, t + h / 2.0, &x.iter().zip(&k2).map(|(x, d)| x + h / 2.0 * d).collect::<Vec<_>>());
        let k4 = derivative(&mut me, t + h, &x.iter().zip(&k3).map(|(x, d)| x + h * d).collect::<Vec<_>>());
        for i in 0..n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        let (mut enter_event, mut stop) = (false, false);
        me.completed_integrator_step(true, &mut enter_event, &mut stop).unwrap();
        assert!(!enter_event && !stop);
    }
    me.set_time(t_end).unwrap();
    me.set_continuous_states(&x).unwrap();
    let mut me_out = [0.0; 2];
    me.get_float64(&[vr_theta, vr_omega], &mut me_out).unwrap();
    me.terminate().unwrap();

    let mut cs = import.instantiate_cs("cs", false, false, false, false, &[]).unwrap();
    cs.enter_initialization_mode(Some(1e-10), 0.0, None).unwrap();
    cs.set_float64(&[vr_u], &[u]).unwrap();
    cs.exit_initialization_mode().unwrap();
    let (mut event, mut stop, mut early, mut last) = (false, false, false, 0.0);
    cs.do_step(0.0, t_end, true, &mut event, &mut stop, &mut early, &mut last).unwrap();
    let mut cs_out = [0.0; 2];
    cs.get_float64(&[vr_theta, vr_omega], &mut cs_out).unwrap();
    let (d_theta, d_omega) = ((me_out[0] - cs_out[0]).abs(), (me_out[1] - cs_out[1]).abs());
    println!("ME by RK4 at {h} s vs CS at 1e-10 after {t_end} s: |dtheta| {d_theta:.3e} rad, |domega| {d_omega:.3e} rad/s (theta {:.6})", cs_out[0]);
    // the spec's bounds at 1e-8
    assert!(cs_out[0] > 0.01, "the vane moved");
    assert!(d_theta <= 1e-6 && d_omega <= 1e-5);
}

#[test]
fn an_early_return_at_the_end_stop_reaches_the_master() {
    let tmp = TempDir::new("fmi3-early");
    let import = import(&tmp.0);
    let (vr_theta0, vr_u, vr_stop) = (vr(&import, "theta_0"), vr(&import, "u"), vr(&import, "indicator.upper_stop"));
    let mut cs = import.instantiate_cs("early", false, false, true, true, &[]).unwrap();
    cs.enter_initialization_mode(Some(1e-8), 0.0, None).unwrap();
    cs.set_float64(&[vr_theta0, vr_u], &[2.0, 1.0]).unwrap();
    cs.exit_initialization_mode().unwrap();
    let mut flags = EventFlags::default();
    cs.update_discrete_states(&mut flags).unwrap();
    cs.enter_step_mode().unwrap();
    let (h, mut t, mut events): (f64, f64, Vec<(f64, f64)>) = (1e-3, 0.0, vec![]);
    while t < 0.3 - 1e-12 {
        let next = ((t / h).floor() + 1.0) * h;
        let (mut event, mut stop, mut early, mut last) = (false, false, false, 0.0);
        cs.do_step(t, next - t, true, &mut event, &mut stop, &mut early, &mut last).unwrap();
        if early {
            assert!(event, "an early return at an event asks for Event Mode");
            let mut z = [0.0];
            cs.get_float64(&[vr_stop], &mut z).unwrap();
            events.push((last, z[0]));
            cs.enter_event_mode().unwrap();
            cs.update_discrete_states(&mut flags).unwrap();
            cs.enter_step_mode().unwrap();
        }
        t = last;
    }
    println!("early returns (t, upper-stop indicator): {events:?}");
    assert_eq!(events.len(), 1, "the vane meets its stop once");
    let (t_event, z) = events[0];
    assert!(t_event > 0.0 && (t_event / h - (t_event / h).round()).abs() > 1e-6, "the step ended between communication points");
    assert!(z <= 0.0 && z > -1e-9, "the indicator is at its zero: {z}");
    cs.terminate().unwrap();
}
