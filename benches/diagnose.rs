//! Wall time of one diagnosis of a 12 s, 1 kHz recording (target: at most 10 s),
//! for a no-effect and an effect recording, median of 3 runs each.

use std::time::Instant;
use waterjoint::diagnose::recording_reader::RigRecording;
use waterjoint::diagnose::rig::{diagnose, effects::Effect, generator::record, Settings};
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
    std::fs::remove_dir_all(&dir).ok();
}
