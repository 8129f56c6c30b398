//! A logger's timestamps as found: the nominal step (and where it changes), the jitter
//! around it, and the gaps where rows were lost. The simulations integrate each interval over
//! its own length; this only describes the sampling, for the words and the JSON, and tells
//! where a gap is long enough to cut the shooting windows.

use serde::Serialize;

/// Steps per block whose median is the nominal step there.
const BLOCK: usize = 100;
/// A step longer than this many nominal steps has rows lost: timestamps with a jitter of
/// ±20 % of the step make steps of 0.6-1.4 nominal ones, one lost row 1.6-2.4.
const GAP: f64 = 1.5;
/// Blocks whose nominal steps differ by less than this (relative) are one rate.
const SAME_RATE: f64 = 0.1;
/// Every step within 1 % of the mean: a uniform recording (read as uniform recordings
/// always have been: sample k at k mean steps).
const UNIFORM: f64 = 0.01;

/// A sampling rate in force from time `from` [s] on: its nominal step [s].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rate {
    pub from: f64,
    pub step: f64,
}

/// How a recording was sampled.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Sampling {
    /// Mean step [s]: duration over intervals.
    pub mean_step: f64,
    /// RMS deviation of the steps from the nominal step in force, gaps left out [s].
    pub jitter: f64,
    /// Where rows were lost: the last time before and the first after each gap [s].
    pub gaps: Vec<[f64; 2]>,
    /// The gaps' total duration [s].
    pub gap_total: f64,
    /// The nominal step, and each time it changes.
    pub rates: Vec<Rate>,
    /// How the simulations hold the recorded command between samples.
    pub command_hold: CommandHold,
    /// Where the hold was chosen by fitting (a log slower than the loop suspected): the
    /// baseline's chi-square per value on the fitted part with the zero-order and with the
    /// first-order hold.
    pub command_hold_fit: Option<[f64; 2]>,
    /// Every step within 1 % of the mean.
    #[serde(skip)]
    pub uniform: bool,
}

/// Median of a non-empty slice.
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    0.5 * (s[(n - 1) / 2] + s[n / 2])
}

impl Sampling {
    /// The sampling of a strictly increasing `time` column (at least two samples).
    pub fn of(time: &[f64]) -> Sampling {
        let steps: Vec<f64> = time.windows(2).map(|w| w[1] - w[0]).collect();
        let mean_step = (time[time.len() - 1] - time[0]) / steps.len() as f64;
        let uniform = steps.iter().all(|s| (s - mean_step).abs() <= UNIFORM * mean_step);
        let rates = if uniform { vec![Rate { from: time[0], step: mean_step }] } else { rates(time, &steps) };
        // The nominal step in force at each step.
        let mut nominal = Vec::with_capacity(steps.len());
        let mut r = 0;
        for &t in &time[..steps.len()] {
            while r + 1 < rates.len() && t >= rates[r + 1].from {
                r += 1;
            }
            nominal.push(rates[r].step);
        }
        let mut gaps = vec![];
        let (mut sum_sq, mut count) = (0.0, 0usize);
        for (i, (&step, &nominal)) in steps.iter().zip(&nominal).enumerate() {
            if step > GAP * nominal {
                gaps.push([time[i], time[i + 1]]);
            } else {
                sum_sq += (step - nominal).powi(2);
                count += 1;
            }
        }
        let gap_total = gaps.iter().fold(0.0, |total, [a, b]| total + (b - a));
        let jitter = (sum_sq / count.max(1) as f64).sqrt();
        Sampling { mean_step, jitter, gaps, gap_total, rates, command_hold: CommandHold::ZeroOrder, command_hold_fit: None, uniform }
    }

    /// The sampling in words, where it is not uniform or the command's hold was fitted.
    pub fn in_words(&self) -> Option<String> {
        let hold = self.command_hold_fit.map(|[zero, first]| {
            let chosen = match self.command_hold {
                CommandHold::ZeroOrder => "zero-order (each value from its sample to the next)",
                CommandHold::FirstOrder => "first-order (interpolated linearly between samples: the loop runs faster than it is logged)",
            };
            format!("Command hold: {chosen}, fitted: the baseline leaves chi2 per value {zero:.3} with the zero-order hold, {first:.3} with the first-order hold (the command changes at most samples and the valve moves within one sample).")
        });
        if self.uniform {
            return hold;
        }
        let ms = |s: f64| format!("{:.3} ms", s * 1e3);
        let mut s = format!("Sampling: mean step {}, jitter {} RMS", ms(self.mean_step), ms(self.jitter));
        for pair in self.rates.windows(2) {
            s += &format!(", the step changes from {} to {} at t = {:.3} s", ms(pair[0].step), ms(pair[1].step), pair[1].from);
        }
        if let Some(longest) = self.gaps.iter().max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0]))) {
            s += &format!(
                "; {} gap{} where rows were lost, {:.3} s in all (the longest {} at t = {:.3} s)",
                self.gaps.len(),
                if self.gaps.len() == 1 { "" } else { "s" },
                self.gap_total,
                ms(longest[1] - longest[0]),
                longest[0]
            );
        }
        s += ". Each interval is simulated over its own length.";
        Some(hold.map_or(s.clone(), |h| s + "\n" + &h))
    }
}

/// How the simulations hold the recorded command between two samples.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CommandHold {
    /// Each value from its own timestamp to the next: what a loop logged at its own rate applied.
    #[default]
    ZeroOrder,
    /// Interpolated linearly between samples: a loop faster than its log changed the command
    /// between them.
    FirstOrder,
}

/// The zero-order hold's pieces over a gap from sample `k` (None where the step is no gap):
/// the nominal step there is the median of the (up to) four steps around it.
fn lost_rows(time: &[f64], u: &[f64], k: usize) -> Option<Vec<(f64, f64)>> {
    let step = time[k + 1] - time[k];
    let around: Vec<f64> = (k.saturating_sub(2)..(k + 3).min(time.len() - 1)).filter(|&j| j != k).map(|j| time[j + 1] - time[j]).collect();
    let nominal = median(&around);
    if step <= GAP * nominal {
        return None;
    }
    let n = (step / nominal).round() as usize;
    let at = |j: usize| if j == n { time[k + 1] } else { time[k] + step * j as f64 / n as f64 };
    Some((0..n).map(|j| (at(j + 1), u[k] + (u[k + 1] - u[k]) * j as f64 / n as f64)).collect())
}

/// Longest piece of the staircase that a first-order hold is simulated as [s].
const PIECE: f64 = 5e-4;

impl CommandHold {
    /// The command `u` from sample `k` to `k + 1` as pieces (end time, value held up to it);
    /// None for `u[k]` held up to `time[k + 1]`. The first-order hold's pieces take the
    /// interpolated command at their middles. The zero-order hold holds `u[k]` over one
    /// nominal step of a gap (rows lost) and then the interpolated command step by step: the
    /// loop ran on and changed the command in the rows lost.
    pub fn pieces(self, time: &[f64], u: &[f64], k: usize) -> Option<Vec<(f64, f64)>> {
        if self == CommandHold::ZeroOrder {
            return lost_rows(time, u, k);
        }
        let (t0, step) = (time[k], time[k + 1] - time[k]);
        let n = (step / PIECE).ceil().max(1.0) as usize;
        let at = |j: usize| if j == n { time[k + 1] } else { t0 + step * j as f64 / n as f64 };
        Some((0..n).map(|j| (at(j + 1), u[k] + (u[k + 1] - u[k]) * (j as f64 + 0.5) / n as f64)).collect())
    }
}

/// The nominal steps of a non-uniform recording: block medians, a new rate where a block's
/// differs from the rate in force and the next block's agrees with it, the change put at the
/// step that best separates the two rates.
fn rates(time: &[f64], steps: &[f64]) -> Vec<Rate> {
    let blocks: Vec<(usize, f64)> = (0..steps.len()).step_by(BLOCK).map(|a| (a, median(&steps[a..(a + BLOCK).min(steps.len())]))).collect();
    let differ = |a: f64, b: f64| (a - b).abs() > SAME_RATE * b;
    let mut rates = vec![Rate { from: time[0], step: blocks[0].1 }];
    let mut last_change = 0;
    for b in 1..blocks.len() {
        let (current, new) = (rates.last().expect("one rate").step, blocks[b].1);
        let confirmed = blocks.get(b + 1).is_none_or(|next| !differ(next.1, new));
        if differ(new, current) && confirmed {
            // The change lies in the previous block or this one: where the steps before are
            // nearest the old rate and those after nearest the new one.
            let (lo, hi) = (blocks[b - 1].0.max(last_change), (blocks[b].0 + BLOCK).min(steps.len()));
            let cost = |i: usize| steps[lo..i].iter().map(|s| (s - current).abs()).sum::<f64>() + steps[i..hi].iter().map(|s| (s - new).abs()).sum::<f64>();
            let at = (lo..hi).min_by(|&i, &j| cost(i).total_cmp(&cost(j))).expect("a block has steps");
            rates.push(Rate { from: time[at], step: new });
            last_change = at;
        }
    }
    rates
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_jitter_the_lost_rows_and_the_change_of_rate() {
        // 1 ms steps with a +-0.1 ms jitter, rows 300 and 301 lost (a gap of 3.2 ms), then 2 ms from 2 s on.
        let mut time: Vec<f64> = (0..2000).filter(|k| *k != 300 && *k != 301).map(|k| k as f64 * 1e-3 + if k % 2 == 0 { 1e-4 } else { -1e-4 }).collect();
        time.extend((0..1000).map(|k| 2.0 + k as f64 * 2e-3));
        let s = Sampling::of(&time);
        assert!(!s.uniform);
        assert_eq!(s.gaps.len(), 1, "{:?}", s.gaps);
        assert!((s.gaps[0][1] - s.gaps[0][0] - 3.2e-3).abs() < 1e-9, "{:?}", s.gaps);
        assert_eq!(s.rates.len(), 2, "{:?}", s.rates);
        assert!((s.rates[1].step - 2e-3).abs() < 1e-9 && (s.rates[1].from - 2.0).abs() < 2e-3, "{:?}", s.rates);
        // Half the 1 ms steps are 0.8 ms, half 1.2: RMS 0.2 ms over two thirds of the steps.
        assert!(s.jitter > 0.15e-3 && s.jitter < 0.18e-3, "{}", s.jitter);
        let words = s.in_words().expect("not uniform");
        assert!(words.contains("from 1.000 ms to 2.000 ms") && words.contains("1 gap where rows were lost"), "{words}");
    }

    #[test]
    fn a_uniform_recording_says_nothing() {
        let time: Vec<f64> = (0..3000).map(|k| k as f64 * 1e-3).collect();
        let s = Sampling::of(&time);
        assert!(s.uniform && s.gaps.is_empty() && s.rates.len() == 1 && s.in_words().is_none());
    }
}
