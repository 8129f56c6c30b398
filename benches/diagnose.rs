//! Wall time of one diagnosis of a 12 s, 1 kHz recording (target: at most 5 s on this
//! 2-core machine), including the model search and the closure: a clean recording, a single
//! effect, a pair and physics outside the library. Best and median of 5 runs per case, the
//! cases interleaved, with the CPU time of the same runs (wall time moves 2-4x with the
//! machine's load).

use std::time::Instant;
use waterjoint::diagnose::recording_reader::RigRecording;
use waterjoint::diagnose::rig::generator::{record_rig, Physics, Scenario};
use waterjoint::diagnose::rig::{diagnose, effects::RotaryEffect, Settings};
use waterjoint::joints::flow_rotary::FlowRotary;

/// CPU time of this process, user and system [s].
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let fields: Vec<&str> = stat.rsplit_once(')').map_or("", |(_, rest)| rest).split_whitespace().collect();
    let ticks = |i: usize| fields.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
    (ticks(11) + ticks(12)) / 100.0
}

fn main() {
    let (base, supply) = FlowRotary::preset("maestro_water").unwrap();
    let dir = std::env::temp_dir().join(format!("waterjoint-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let clean = Scenario::clean(11, 12.0);
    let cases = [
        ("none", "none", clean.clone()),
        ("valve_offset", "valve_offset", Scenario { effects: vec![(RotaryEffect::ValveOffset, vec![0.03])], ..clean.clone() }),
        (
            "leakage+offset",
            "internal_leakage+valve_offset",
            Scenario { effects: vec![(RotaryEffect::InternalLeakage, vec![2e-12]), (RotaryEffect::ValveOffset, vec![0.03])], ..clean.clone() },
        ),
        ("seal_friction", "unexplained", Scenario { physics: vec![(Physics::SealFriction, Physics::SealFriction.typical())], ..clean.clone() }),
    ];
    let recordings: Vec<RigRecording> = cases
        .iter()
        .map(|(name, _, scenario)| {
            let (table, _) = record_rig(&base, scenario).unwrap();
            let path = dir.join(format!("{name}.csv"));
            table.write(&path).unwrap();
            RigRecording::read(&path).unwrap()
        })
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("diagnose, 12 s at 1 kHz, {threads} threads; 5 runs per case, interleaved");
    let mut times: Vec<Vec<(f64, f64)>> = vec![vec![]; cases.len()];
    for _ in 0..5 {
        for (i, rec) in recordings.iter().enumerate() {
            let (start, cpu) = (Instant::now(), cpu_seconds());
            let d = diagnose(rec, &base, supply, &Settings::default());
            let same = |a: &str, b: &str| {
                let (mut a, mut b): (Vec<&str>, Vec<&str>) = (a.split('+').collect(), b.split('+').collect());
                a.sort();
                b.sort();
                a == b
            };
            assert!(same(&d.verdict, cases[i].1), "{}: verdict {}", cases[i].0, d.verdict);
            times[i].push((start.elapsed().as_secs_f64(), cpu_seconds() - cpu));
        }
    }
    for ((name, _, _), t) in cases.iter().zip(&mut times) {
        t.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut cpu: Vec<f64> = t.iter().map(|x| x.1).collect();
        cpu.sort_by(f64::total_cmp);
        println!("{name:<15} wall best {:.2} s, median {:.2} s (max {:.2}); CPU median {:.2} s; target <= 5 s wall", t[0].0, t[2].0, t[4].0, cpu[2]);
    }
    std::fs::remove_dir_all(&dir).ok();
}
