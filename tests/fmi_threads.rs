//! Instances share nothing: many in one process are independent, and instances
//! stepped concurrently from several threads give bit-identical results to the same
//! instances stepped alone.

mod fmi_support;

use fmi_support::*;
use std::sync::Barrier;
use waterjoint::fmi::types::*;

const H: f64 = 1e-3;
const STEPS: usize = 300;

/// Configuration `i`: a different load, valve and command for every instance.
fn configure(i: usize) -> Fmu {
    let mut f = Fmu::new(&format!("joint{i}"));
    let x = i as f64;
    assert_eq!(f.set("load.M_x", 100.0 + 20.0 * x), Status::Ok);
    assert_eq!(f.set("valve.f_n", 50.0 + 5.0 * x), Status::Ok);
    assert_eq!(f.set("theta_0", -0.5 + 0.1 * x), Status::Ok);
    f.initialize();
    f
}

fn command(i: usize, k: usize) -> f64 {
    let t = k as f64 * H;
    (0.2 + 0.05 * i as f64) * (2.0 * std::f64::consts::PI * (1.0 + i as f64) * t).sin()
}

/// One step of instance `i`: set the command, step, read the outputs (bits).
fn step(f: &mut Fmu, i: usize, k: usize) -> Vec<u64> {
    assert_eq!(f.set("u", command(i, k)), Status::Ok);
    assert_eq!(f.step(k as f64 * H, H), Status::Ok, "instance {i} step {k}: {:?}", f.logs());
    bits(&f.outputs())
}

fn alone(i: usize) -> Vec<Vec<u64>> {
    let mut f = configure(i);
    (0..STEPS).map(|k| step(&mut f, i, k)).collect()
}

#[test]
fn many_instances_in_one_process_are_independent() {
    const N: usize = 24;
    let reference: Vec<_> = (0..N).map(alone).collect();
    // All alive at once, stepped round-robin, in an order that changes every step.
    let mut fmus: Vec<Fmu> = (0..N).map(configure).collect();
    let mut traces = vec![Vec::new(); N];
    for k in 0..STEPS {
        for j in 0..N {
            let i = (j * 7 + k) % N;
            traces[i].push(step(&mut fmus[i], i, k));
        }
        if k == STEPS / 2 {
            // Freeing and creating other instances meanwhile changes nothing either.
            for extra in 0..5 {
                let mut g = configure(extra);
                step(&mut g, extra, 0);
            }
        }
    }
    for i in 0..N {
        assert!(traces[i] == reference[i], "instance {i} differs when it shares the process with others");
    }
    // And the configurations really differ from each other.
    assert_ne!(reference[0], reference[1]);
}

#[test]
fn instances_stepped_concurrently_match_stepped_alone() {
    const THREADS: usize = 4;
    const PER_THREAD: usize = 3;
    let n = THREADS * PER_THREAD;
    let reference: Vec<_> = (0..n).map(alone).collect();
    for round in 0..3 {
        let barrier = Barrier::new(THREADS);
        let traces: Vec<Vec<Vec<Vec<u64>>>> = std::thread::scope(|s| {
            let handles: Vec<_> = (0..THREADS)
                .map(|t| {
                    let barrier = &barrier;
                    s.spawn(move || {
                        let ids: Vec<usize> = (0..PER_THREAD).map(|j| t * PER_THREAD + j).collect();
                        let mut fmus: Vec<Fmu> = ids.iter().map(|&i| configure(i)).collect();
                        let mut traces = vec![Vec::new(); PER_THREAD];
                        barrier.wait();
                        for k in 0..STEPS {
                            for (j, &i) in ids.iter().enumerate() {
                                traces[j].push(step(&mut fmus[j], i, k));
                            }
                            if k % 50 == round {
                                std::thread::yield_now();
                            }
                        }
                        traces
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().expect("thread")).collect()
        });
        for (t, per_thread) in traces.iter().enumerate() {
            for (j, trace) in per_thread.iter().enumerate() {
                let i = t * PER_THREAD + j;
                assert!(*trace == reference[i], "round {round}: instance {i} on thread {t} differs from its run alone");
            }
        }
    }
}

/// An instance created on one thread and stepped on others in turn (the FMI contract
/// allows any thread as long as calls to one instance do not overlap).
#[test]
fn an_instance_may_move_between_threads() {
    let reference = alone(2);
    let mut f = configure(2);
    let mut trace = Vec::new();
    for chunk in 0..6 {
        let (g, part) = std::thread::spawn(move || {
            let part: Vec<_> = (chunk * 50..(chunk + 1) * 50).map(|k| step(&mut f, 2, k)).collect();
            (f, part)
        })
        .join()
        .unwrap();
        f = g;
        trace.extend(part);
    }
    assert!(trace == reference);
}
