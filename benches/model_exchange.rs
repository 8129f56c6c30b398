//! Model Exchange's cost through the FMU's C entry points (in-process), for both FMUs at
//! their defaults in Continuous-Time Mode: ns per fmi2GetDerivatives, per full Jacobian
//! from fmi2GetDirectionalDerivative (one call per column: states and inputs), and per the
//! same Jacobian by central differences of fmi2GetDerivatives through the same API (what an
//! importer does without directional derivatives). Median of interleaved repetitions.
//! `cargo bench --bench model_exchange`.

use std::time::Instant;
use waterjoint::fmi::continuous_states::{DERIVATIVE_VR_BASE, STATE_VR_BASE};
use waterjoint::fmi::exports::*;
use waterjoint::fmi::types::*;
use waterjoint::fmi::guid_of;
use waterjoint::joints::JointDescriptor;
use waterjoint::joints::continuous::AsContinuous;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::RotaryModel;
use waterjoint::variables::Causality;

const REPEATS: usize = 9;
const CALLS: usize = 2000;

unsafe extern "C" fn quiet(_: Fmi2ComponentEnvironment, _: Fmi2String, _: i32, _: Fmi2String, _: Fmi2String) {}

/// An instance of `M` in Continuous-Time Mode at its defaults.
fn continuous_time<M: JointDescriptor>() -> Fmi2Component {
    type Plain = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, i32, Fmi2String, Fmi2String);
    // SAFETY: the FMU calls the logger with one variadic argument, which `quiet` ignores.
    let logger = Some(unsafe { std::mem::transmute::<Plain, unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, i32, Fmi2String, Fmi2String, ...)>(quiet) });
    let functions = CallbackFunctions { logger, allocate_memory: None, free_memory: None, step_finished: None, component_environment: std::ptr::null_mut() };
    let guid = std::ffi::CString::new(guid_of::<M>()).unwrap();
    let c = fmi2Instantiate(c"bench".as_ptr(), FMI2_MODEL_EXCHANGE, guid.as_ptr(), std::ptr::null(), &functions, 0, 0);
    assert!(!c.is_null());
    assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
    assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
    let mut info = EventInfo { new_discrete_states_needed: 0, terminate_simulation: 0, nominals_of_continuous_states_changed: 0, values_of_continuous_states_changed: 0, next_event_time_defined: 0, next_event_time: 0.0 };
    assert_eq!(fmi2NewDiscreteStates(c, &mut info), Status::Ok);
    assert_eq!(fmi2EnterContinuousTimeMode(c), Status::Ok);
    c
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench<M: JointDescriptor>() {
    let c = continuous_time::<M>();
    let n = <M::Running as AsContinuous>::LAYOUT.states.len();
    let inputs: Vec<u32> = M::variables().iter().filter(|v| v.causality == Causality::Input).map(|v| v.vr).collect();
    let knowns: Vec<u32> = (0..n as u32).map(|k| STATE_VR_BASE + k).chain(inputs.iter().copied()).collect();
    let unknowns: Vec<u32> = (0..n as u32).map(|k| DERIVATIVE_VR_BASE + k).collect();
    let (mut x, mut dx, mut column) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    assert_eq!(fmi2GetContinuousStates(c, x.as_mut_ptr(), n), Status::Ok);
    let mut nominals = vec![0.0; n];
    assert_eq!(fmi2GetNominalsOfContinuousStates(c, nominals.as_mut_ptr(), n), Status::Ok);
    let (mut derivatives, mut directional, mut differences) = (vec![], vec![], vec![]);
    for _ in 0..REPEATS {
        let start = Instant::now();
        for _ in 0..CALLS {
            assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), n), Status::Ok);
        }
        derivatives.push(start.elapsed().as_nanos() as f64 / CALLS as f64);

        let start = Instant::now();
        for _ in 0..CALLS / 10 {
            for known in &knowns {
                let status = fmi2GetDirectionalDerivative(c, unknowns.as_ptr(), n, known, 1, &1.0, column.as_mut_ptr());
                assert_eq!(status, Status::Ok);
            }
        }
        directional.push(start.elapsed().as_nanos() as f64 / (CALLS / 10) as f64);

        // the same Jacobian's state columns by central differences through the API (the
        // input columns would need fmi2SetReal as well: left out, in the differences' favour)
        let start = Instant::now();
        for _ in 0..CALLS / 10 {
            for j in 0..n {
                let h = 1e-6 * x[j].abs().max(nominals[j]);
                let mut shifted = x.clone();
                shifted[j] = x[j] + h;
                assert_eq!(fmi2SetContinuousStates(c, shifted.as_ptr(), n), Status::Ok);
                assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), n), Status::Ok);
                shifted[j] = x[j] - h;
                assert_eq!(fmi2SetContinuousStates(c, shifted.as_ptr(), n), Status::Ok);
                assert_eq!(fmi2GetDerivatives(c, column.as_mut_ptr(), n), Status::Ok);
            }
            assert_eq!(fmi2SetContinuousStates(c, x.as_ptr(), n), Status::Ok);
        }
        differences.push(start.elapsed().as_nanos() as f64 / (CALLS / 10) as f64);
    }
    println!(
        "{}: {n} states, {} inputs: fmi2GetDerivatives {:.0} ns; Jacobian from directional derivatives {:.0} ns ({} calls); state columns by central differences {:.0} ns ({} calls)",
        M::IDENTIFIER,
        inputs.len(),
        median(derivatives),
        median(directional),
        knowns.len(),
        median(differences),
        4 * n
    );
    fmi2Terminate(c);
    fmi2FreeInstance(c);
}

fn main() {
    bench::<RotaryModel>();
    bench::<LinearModel>();
}
