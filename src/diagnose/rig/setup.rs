//! Set-up checks before diagnosing: is the recording wired as the model reads it? A command
//! of the wrong sign, a position sensor counting the other way (or from another zero), or the
//! chamber sensors swapped each make one transformed copy of the recording satisfy the
//! model's equations far better than the recording as it is. Each finding is a warning saying
//! what to check; the recording is still diagnosed, and its verdict is "unexplained". Written
//! once over `RigJoint`: a joint gives its position sensor's wirings.

use super::equations::equation_residuals;
use super::{baseline_fit, JointRig, RigJoint, Settings};
use crate::diagnose::recording_reader::JointRecording;
use crate::joints::rotary::Supply;

/// A transformed copy must satisfy the equations this many times better (in the sum of
/// squared residuals over their noise) to count as the recording's true wiring.
pub const BETTER_BY: f64 = 4.0;

/// A copy (another wiring, another preset) that the equations alone do not tell decisively is
/// confirmed by the baseline fit: it must fit the recording this many times better (training
/// chi-square per value), and leave at most `FITS` per value.
pub const FITS_BETTER_BY: f64 = 4.0;
pub const FITS: f64 = 1.5;

/// Share of the moving samples where command and velocity agree in sign below which the
/// polarity is reported (a closed loop moves with its command: above 0.8 on good recordings).
const MIN_AGREEMENT: f64 = 0.3;

/// A way a recording may be wired otherwise than the model reads it: what it is, what to
/// check, and the copy of the recording wired as the model reads it.
pub struct Wiring<J: RigJoint> {
    pub what: String,
    pub check: &'static str,
    pub apply: Box<dyn Fn(&mut JointRecording<J>)>,
    /// The equations judged: all three, or only the continuities, each of which must fit
    /// better (a wiring that changes only the chamber volumes, as a position zero, leaves the
    /// momentum balance as it is, whose misfit would hide it, and moves both chambers' volumes;
    /// physics that changes one chamber's compliance, as entrained air, improves one at most).
    pub continuity_only: bool,
    /// How many times better the copy must fit (`BETTER_BY` unless the wiring says less).
    pub better_by: f64,
    /// The baseline fit must confirm it (`FITS_BETTER_BY`, `FITS`): where `better_by` is a
    /// small margin.
    pub confirmed_by_fit: bool,
}

/// The wirings every joint's rig may have wrong: the command's sign and the chamber
/// transducers; the joint adds its position sensor's (`RigJoint::position_wirings`).
fn wirings<J: RigJoint>(base: &J::Params) -> Vec<Wiring<J>> {
    let mut out: Vec<Wiring<J>> = vec![
        Wiring {
            what: "the valve command u has the wrong sign".into(),
            check: "the command's polarity at the valve amplifier and in the logger",
            apply: Box::new(|r| r.u.iter_mut().for_each(|u| *u = -*u)),
            continuity_only: false,
            better_by: BETTER_BY,
            confirmed_by_fit: false,
        },
        Wiring {
            what: "the chamber pressure sensors are swapped (p_A is chamber B's)".into(),
            check: "which transducer sits on which chamber port",
            apply: Box::new(|r| std::mem::swap(&mut r.p_a, &mut r.p_b)),
            continuity_only: false,
            better_by: BETTER_BY,
            confirmed_by_fit: false,
        },
    ];
    out.extend(J::position_wirings(base));
    out
}

/// Sums of squared equation residuals over their noise, over every judged sample: the
/// momentum balance, and both continuities.
fn equation_misfit<J: RigJoint>(rec: &JointRecording<J>, base: &J::Params, supply: Supply, settings: &Settings) -> Option<[f64; 3]> {
    let rig = JointRig::new(rec, base, supply, settings);
    let (eq, sigmas) = equation_residuals(&rig, base)?;
    let sum = |r: &[f64], s: f64| r.iter().filter(|x| x.is_finite()).map(|x| (x / s.max(1e-300)).powi(2)).sum::<f64>();
    Some([sum(&eq.mechanics, sigmas[0]), sum(&eq.chamber_a, sigmas[1]), sum(&eq.chamber_b, sigmas[2])])
}

/// How many times better the copy wired as `w` says fits the equations than the recording as
/// it is (0 where a continuity-only wiring leaves one chamber no better).
fn better<J: RigJoint>(w: &Wiring<J>, as_is: [f64; 3], copy: [f64; 3]) -> f64 {
    if !w.continuity_only {
        return as_is.iter().sum::<f64>() / copy.iter().sum::<f64>().max(1e-300);
    }
    if copy[1] >= as_is[1] || copy[2] >= as_is[2] {
        return 0.0;
    }
    (as_is[1] + as_is[2]) / (copy[1] + copy[2]).max(1e-300)
}

/// Share of the samples moving faster than 0.05 (rad or m)/s with |u| > 0.02 where u and
/// the velocity (from the position over 20 ms) have the same sign; None when too few move.
fn polarity_agreement<J: RigJoint>(rec: &JointRecording<J>) -> Option<f64> {
    let half = ((0.01 / rec.dt()).round() as usize).max(1);
    let n = rec.len();
    let (mut moving, mut agree) = (0usize, 0usize);
    for k in half..n.saturating_sub(half) {
        let velocity = (rec.position[k + half] - rec.position[k - half]) / (rec.time[k + half] - rec.time[k - half]);
        if velocity.abs() > 0.05 && rec.u[k].abs() > 0.02 {
            moving += 1;
            agree += (velocity * rec.u[k] > 0.0) as usize;
        }
    }
    (moving >= 200).then(|| agree as f64 / moving as f64)
}

/// The warnings of the set-up checks: empty when the recording is wired as the model reads it.
pub fn check<J: RigJoint>(rec: &JointRecording<J>, base: &J::Params, supply: Supply, settings: &Settings) -> Vec<String> {
    let Some(as_is) = equation_misfit(rec, base, supply, settings) else {
        // Without chamber pressures only the polarity of command against motion is checked.
        return match polarity_agreement(rec) {
            Some(a) if a < MIN_AGREEMENT => vec![format!(
                "set-up: the command and the motion have opposite signs in {:.0} % of the moving samples: either the valve command u has the wrong sign or the {} counts the other way; check the command's polarity and {}",
                100.0 * (1.0 - a),
                J::POSITION_SENSOR[0],
                J::POSITION_SENSOR[1]
            )],
            _ => vec![],
        };
    };
    // The wiring under which the equations fit best against its own margin, if it fits far
    // better than as recorded.
    let best = wirings::<J>(base)
        .into_iter()
        .filter_map(|w| {
            let mut copy = rec.clone();
            (w.apply)(&mut copy);
            let misfit = equation_misfit(&copy, base, supply, settings)?;
            let better = better(&w, as_is, misfit);
            Some((w, better, copy))
        })
        .max_by(|a, b| (a.1 / a.0.better_by).total_cmp(&(b.1 / b.0.better_by)));
    let confirmed = |w: &Wiring<J>, copy: &JointRecording<J>| {
        !w.confirmed_by_fit || {
            let fitted = baseline_fit(copy, base, supply, settings);
            fitted < FITS && fitted * FITS_BETTER_BY < baseline_fit(rec, base, supply, settings)
        }
    };
    best.filter(|(w, better, copy)| *better > w.better_by && confirmed(w, copy))
        .map(|(w, better, _)| (w, better))
        .map(|(w, better)| format!("set-up: {}: the model's equations fit the recording {better:.1}x better that way; check {}", w.what, w.check))
        .into_iter()
        .collect()
}
