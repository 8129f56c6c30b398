//! Set-up checks before diagnosing: is the recording wired as the model reads it? A command
//! of the wrong sign, an angle sensor counting the other way, or the chamber sensors swapped
//! each make one transformed copy of the recording satisfy the model's equations far better
//! than the recording as it is. Each finding is a warning saying what to check; the
//! recording is still diagnosed, and its verdict is "unexplained".

use super::equations::equation_residuals;
use super::{Rig, Settings};
use crate::diagnose::recording_reader::RigRecording;
use crate::joints::flow_rotary::FlowJointParams as Params;
use crate::joints::rotary::Supply;

/// A transformed copy must satisfy the equations this many times better (in the sum of
/// squared residuals over their noise) to count as the recording's true wiring.
const BETTER_BY: f64 = 4.0;

/// Share of the moving samples where command and velocity agree in sign below which the
/// polarity is reported (a closed loop moves with its command: above 0.8 on good recordings).
const MIN_AGREEMENT: f64 = 0.3;

struct Wiring {
    what: &'static str,
    check: &'static str,
    apply: fn(&mut RigRecording),
}

const WIRINGS: [Wiring; 3] = [
    Wiring {
        what: "the valve command u has the wrong sign",
        check: "the command's polarity at the valve amplifier and in the logger",
        apply: |r| r.u.iter_mut().for_each(|u| *u = -*u),
    },
    Wiring {
        what: "the angle sensor counts the other way (theta reversed)",
        check: "the resolver's direction and the sign of theta (and omega) in the logger",
        apply: |r| {
            r.position.iter_mut().for_each(|t| *t = -*t);
            if let Some(omega) = &mut r.velocity {
                omega.iter_mut().for_each(|w| *w = -*w);
            }
        },
    },
    Wiring {
        what: "the chamber pressure sensors are swapped (p_A is chamber B's)",
        check: "which transducer sits on which chamber port",
        apply: |r| std::mem::swap(&mut r.p_a, &mut r.p_b),
    },
];

/// Sum of squared equation residuals over their noise, over every judged sample.
fn equation_misfit(rec: &RigRecording, base: &Params, supply: Supply, settings: &Settings) -> Option<f64> {
    let rig = Rig::new(rec, base, supply, settings);
    let (eq, sigmas) = equation_residuals(&rig, base)?;
    let sum = |r: &[f64], s: f64| r.iter().filter(|x| x.is_finite()).map(|x| (x / s.max(1e-300)).powi(2)).sum::<f64>();
    Some(sum(&eq.mechanics, sigmas[0]) + sum(&eq.chamber_a, sigmas[1]) + sum(&eq.chamber_b, sigmas[2]))
}

/// Share of the samples moving faster than 0.05 rad/s with |u| > 0.02 where u and the
/// velocity (from theta over 20 ms) have the same sign; None when too few move.
fn polarity_agreement(rec: &RigRecording) -> Option<f64> {
    let half = ((0.01 / rec.dt()).round() as usize).max(1);
    let n = rec.len();
    let (mut moving, mut agree) = (0usize, 0usize);
    for k in half..n.saturating_sub(half) {
        let omega = (rec.position[k + half] - rec.position[k - half]) / (rec.time[k + half] - rec.time[k - half]);
        if omega.abs() > 0.05 && rec.u[k].abs() > 0.02 {
            moving += 1;
            agree += (omega * rec.u[k] > 0.0) as usize;
        }
    }
    (moving >= 200).then(|| agree as f64 / moving as f64)
}

/// The warnings of the set-up checks: empty when the recording is wired as the model reads it.
pub fn check(rec: &RigRecording, base: &Params, supply: Supply, settings: &Settings) -> Vec<String> {
    let Some(as_is) = equation_misfit(rec, base, supply, settings) else {
        // Without chamber pressures only the polarity of command against motion is checked.
        return match polarity_agreement(rec) {
            Some(a) if a < MIN_AGREEMENT => vec![format!(
                "set-up: the command and the motion have opposite signs in {:.0} % of the moving samples: either the valve command u has the wrong sign or the angle sensor counts the other way; check the command's polarity and the resolver's direction",
                100.0 * (1.0 - a)
            )],
            _ => vec![],
        };
    };
    // The wiring under which the equations fit best, if it fits far better than as recorded.
    let best = WIRINGS
        .iter()
        .filter_map(|w| {
            let mut copy = rec.clone();
            (w.apply)(&mut copy);
            equation_misfit(&copy, base, supply, settings).map(|m| (w, m))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1));
    best.filter(|&(_, misfit)| misfit * BETTER_BY < as_is)
        .map(|(w, misfit)| {
            format!("set-up: {}: the model's equations fit the recording {:.0}x better that way; check {}", w.what, as_is / misfit.max(1e-300), w.check)
        })
        .into_iter()
        .collect()
}
