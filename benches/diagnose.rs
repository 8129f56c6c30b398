//! Wall time of one diagnosis of a 12 s, 1 kHz recording (target: at most 10 s),
//! for a no-effect and an effect recording, median of 3 runs each; then two recordings of
//! physics beyond the library (a p_A transducer gain, pressure-loaded seals), the whole
//! diagnosis and the closure's share of it (target: the closure at most ~1.5 s).

use std::time::Instant;
use waterjoint::diagnose::recording_reader::RigRecording;
use waterjoint::diagnose::pipeline;
use waterjoint::diagnose::rig::closure::{self, Env, Equation, Feature, Term};
use waterjoint::diagnose::rig::generator::record_with;
use waterjoint::diagnose::rig::{diagnose, effects::Effect, generator::record, Rig, Settings};
use waterjoint::joints::flow_rotary::FlowRotary;

fn main() {
    let (base, supply) = FlowRotary::preset("maestro_water").unwrap();
    let dir = std::env::temp_dir().join(format!("waterjoint-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases: [(&str, Option<(Effect, Vec<f64>)>); 2] =
        [("none", None), ("valve_offset", Some((Effect::ValveOffset, vec![0.03])))];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("diagnose, 12 s at 1 kHz, {threads} threads");
    for (name, effect) in cases {
        let (table, _) = record(&base, effect.as_ref().map(|(e, v)| (*e, v.as_slice())), 11, 12.0).unwrap();
        let path = dir.join(format!("{name}.csv"));
        table.write(&path).unwrap();
        let rec = RigRecording::read(&path).unwrap();
        let mut times: Vec<f64> = (0..3)
            .map(|_| {
                let start = Instant::now();
                let d = diagnose(&rec, &base, supply, &Settings::default());
                assert_eq!(d.verdict, name);
                start.elapsed().as_secs_f64()
            })
            .collect();
        times.sort_by(f64::total_cmp);
        println!("{name:<14} median {:.2} s (min {:.2}, max {:.2}); target <= 10 s", times[1], times[0], times[2]);
    }

    let seals = Term {
        equation: Equation::Torque,
        features: vec![Feature::AbsDeltaPTanh],
        scales: vec![1.0],
        coefs: vec![-3e-6],
        env: Env { omega_reg: base.friction.omega_reg, p_s: 0.0, p_t: 0.0 },
        step: 0.0,
    };
    let (mut gain, _) = record(&base, None, 11, 12.0).unwrap();
    let p_a = gain.columns.iter().position(|c| c == "p_A").unwrap();
    gain.rows.iter_mut().for_each(|r| r[p_a] *= 1.06);
    let (seal_table, _) = record_with(&base, None, Some(seals), 12, 12.0).unwrap();
    for (name, table) in [("p_A gain +6 %", gain), ("seal friction", seal_table)] {
        let path = dir.join("beyond.csv");
        table.write(&path).unwrap();
        let rec = RigRecording::read(&path).unwrap();
        let (mut whole, mut share) = (vec![], vec![]);
        for _ in 0..3 {
            let start = Instant::now();
            let d = diagnose(&rec, &base, supply, &Settings::default());
            whole.push(start.elapsed().as_secs_f64());
            assert!(d.verdict == "unexplained" && d.closure.is_some());
            let rig = Rig::new(&rec, &base, supply, &Settings::default());
            let outcome = pipeline::run(&rig).unwrap();
            let start = Instant::now();
            assert!(closure::close(&rig, &outcome.model).is_some());
            share.push(start.elapsed().as_secs_f64());
        }
        for times in [&mut whole, &mut share] {
            times.sort_by(f64::total_cmp);
        }
        println!(
            "{name:<14} median {:.2} s (min {:.2}, max {:.2}), of which the closure {:.2} s (min {:.2}, max {:.2}); targets <= 5 s, closure <= 1.5 s",
            whole[1], whole[0], whole[2], share[1], share[0], share[2]
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
