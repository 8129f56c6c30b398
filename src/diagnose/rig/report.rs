//! The rig diagnosis in words and as a report page.

use super::effects::Effect;
use super::equations::THRESHOLD;
use super::Diagnosis;
use crate::diagnose::pipeline::UNEXPLAINED;
use crate::diagnose::pipeline::Effect as _;
use crate::diagnose::report::{thin, write, Figure, Panel, AUGMENTED, BASELINE, MEASURED};
use std::path::Path;

fn percent_drop(before: f64, after: f64) -> f64 {
    100.0 * (before - after) / before
}

/// Which physics is missing, where it acts and how large it is, in words.
/// Share of the recording above which the mismatch windows are said to be everywhere.
const EVERYWHERE: f64 = 0.75;

pub fn in_words(d: &Diagnosis) -> String {
    let mut s = String::new();
    let where_ = if d.mismatch_windows.is_empty() {
        "no time window where the prediction error exceeds the sensor noise".to_string()
    } else {
        // Time spent per equation and per regime word, largest first.
        let mut equations: Vec<(String, f64)> = vec![];
        let mut regimes: Vec<(String, f64)> = vec![];
        let add = |list: &mut Vec<(String, f64)>, key: &str, dt: f64| match list.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 += dt,
            None => list.push((key.to_string(), dt)),
        };
        for w in &d.mismatch_windows {
            let dt = w.t_end - w.t_start;
            add(&mut equations, &w.equation, dt);
            for r in w.regime.split(", ") {
                add(&mut regimes, r, dt);
            }
        }
        let by_time = |mut list: Vec<(String, f64)>| {
            list.sort_by(|a, b| b.1.total_cmp(&a.1));
            list.iter().map(|(k, t)| format!("{k} {t:.1} s")).collect::<Vec<_>>().join(", ")
        };
        let total: f64 = d.mismatch_windows.iter().map(|w| w.t_end - w.t_start).sum();
        let time = &d.details.traces.time;
        let duration = time.last().zip(time.first()).map_or(0.0, |(b, a)| b - a);
        // Windows over (nearly) all of it say where nothing in particular: "everywhere".
        let extent = if total >= EVERYWHERE * duration {
            format!("everywhere ({:.0} % of the recording)", 100.0 * total / duration)
        } else {
            format!("{} window(s), {total:.1} s in all", d.mismatch_windows.len())
        };
        format!("{extent}; by equation: {}; by regime: {}", by_time(equations), by_time(regimes))
    };
    // A finding is named only under a named verdict; "none" and "unexplained" name none.
    let named = d.findings.first().filter(|_| d.verdict != "none" && d.verdict != UNEXPLAINED);
    match named {
        Some(f) => {
            let effect = Effect::from_id(f.effect).expect("finding of a known effect");
            s += &format!("Missing physics: {} ({}).\n", f.effect, effect.describe());
            s += &format!("Where: {where_}.\n");
            s += "Size (95 % interval):";
            for (name, value) in &f.params {
                let [lo, hi] = f.ci95[name];
                s += &format!(" {name} = {value:.4e} [{lo:.4e}, {hi:.4e}];");
            }
            s += &format!("\nEvidence: delta AIC {:.1}, delta BIC {:.1} on the fitted part; on held-out data NRMSE", f.delta_aic, f.delta_bic);
            for (signal, before) in &f.heldout_nrmse_before {
                let after = f.heldout_nrmse_after[signal];
                s += &format!(" {signal} {before:.4} -> {after:.4} ({:+.0} %)", -percent_drop(*before, after));
            }
            s += ".\n";
        }
        None => {
            if d.verdict == UNEXPLAINED {
                s += &format!(
                    "No candidate explains the mismatch (baseline chi2 per sample {:.2}; {where_}).\n",
                    d.details.baseline_chi2_per_sample
                );
                if let Some(f) = d.findings.first().filter(|f| f.significant) {
                    s += &format!("The best candidate, {}, improves the held-out fit but leaves a mismatch, so it is not named.\n", f.effect);
                }
                if let Some(h) = &d.details.hint {
                    s += &format!("Data-driven hint for the engineer: {h}.\n");
                }
            } else {
                s += &format!(
                    "Nothing is missing: the baseline model, with J and beta recalibrated, explains the recording to within sensor noise (chi2 per sample {:.2}; {where_}).\n",
                    d.details.baseline_chi2_per_sample
                );
            }
        }
    }
    for w in &d.warnings {
        s += &format!("Warning: {w}\n");
    }
    match named {
        Some(f) => s += &format!(
            "Nuisance recalibration with it (not missing physics): J = {:.4} kg.m2, beta = {:.4e} Pa.\n",
            f.nuisance[0], f.nuisance[1]
        ),
        None => {
            let [j, dj] = d.details.nuisance["J"];
            let [b, db] = d.details.nuisance["beta"];
            s += &format!("Nuisance recalibration (not missing physics): J = {j:.4} +- {dj:.4} kg.m2, beta = {b:.4e} +- {db:.2e} Pa.\n");
        }
    }
    s
}


/// The report of a rig diagnosis: the page and its three figures.
pub fn write_report(dir: &Path, d: &Diagnosis, recording_name: &str) -> Result<(), String> {
    let tr = &d.details.traces;
    let spans: Vec<(f64, f64)> = d.mismatch_windows.iter().map(|w| (w.t_start, w.t_end)).collect();
    let has_after = tr.signals.iter().any(|s| s.best.iter().any(|v| v.is_finite()));
    let label = d.verdict.as_str();

    let panels: Vec<Panel> = tr
        .signals
        .iter()
        .map(|s| {
            let mut series = vec![("measured", MEASURED, thin(&tr.time, &s.measured)), ("baseline model", BASELINE, thin(&tr.time, &s.baseline))];
            if has_after {
                series.push((label, AUGMENTED, thin(&tr.time, &s.best)));
            }
            Panel { title: format!("{}: measured and window-wise predictions (held out after the black line)", s.name), series, spans: spans.clone(), hlines: vec![] }
        })
        .collect();
    let mut figures = vec![Figure { file: "signals.svg", panels, marker: Some(d.details.split_time), x_desc: "time [s]" }];

    if let Some(z) = &d.details.equation_z {
        let names = ["torque balance (mechanics)", "chamber A continuity", "chamber B continuity"];
        let panels: Vec<Panel> = names
            .iter()
            .zip(z)
            .map(|(name, values)| Panel {
                title: format!("{name}: residual / noise, mismatch windows shaded"),
                series: vec![("residual / noise", BASELINE, thin(&tr.time, values))],
                spans: spans.clone(),
                hlines: vec![-THRESHOLD, THRESHOLD],
            })
            .collect();
        figures.push(Figure { file: "residuals.svg", panels, marker: None, x_desc: "time [s]" });
    }

    let split = d.details.split_time;
    let heldout: Vec<usize> = (0..tr.time.len()).filter(|&k| tr.time[k] >= split).collect();
    let ho_time: Vec<f64> = heldout.iter().map(|&k| tr.time[k]).collect();
    let panels: Vec<Panel> = tr
        .signals
        .iter()
        .map(|s| {
            let err = |pred: &[f64]| heldout.iter().map(|&k| pred[k] - s.measured[k]).collect::<Vec<f64>>();
            let mut series = vec![("baseline error", BASELINE, thin(&ho_time, &err(&s.baseline)))];
            if has_after {
                series.push(("error with fitted effect", AUGMENTED, thin(&ho_time, &err(&s.best))));
            }
            Panel { title: format!("{}: held-out prediction error, before and after", s.name), series, spans: vec![], hlines: vec![0.0] }
        })
        .collect();
    figures.push(Figure { file: "before_after.svg", panels, marker: None, x_desc: "time [s]" });

    let mut md = format!("# WaterJoint diagnosis of `{recording_name}`\n\n**Verdict: {}**\n\n", d.verdict);
    for line in d.details.summary.lines() {
        md += &format!("{line}\n\n");
    }
    if let Some(h) = &d.details.hint {
        md += &format!("Hint (sparse regression of the residuals on physical features): `{h}`\n\n");
    }
    md += "## Candidates, best first\n\n| effect | significant | parameters (95 % interval) | delta AIC | delta BIC | held-out NRMSE before -> after |\n|---|---|---|---|---|---|\n";
    for f in &d.findings {
        let params: Vec<String> = f.params.iter().map(|(k, v)| format!("{k} = {v:.4e} [{:.4e}, {:.4e}]", f.ci95[k][0], f.ci95[k][1])).collect();
        let nrmse: Vec<String> = f.heldout_nrmse_before.iter().map(|(s, b)| format!("{s} {b:.4} -> {:.4}", f.heldout_nrmse_after[s])).collect();
        md += &format!("| {} | {} | {} | {:.1} | {:.1} | {} |\n", f.effect, if f.significant { "yes" } else { "no" }, params.join("; "), f.delta_aic, f.delta_bic, nrmse.join("; "));
    }
    md += "\n## Where the mismatch is\n\n";
    if d.mismatch_windows.is_empty() {
        md += "No window where an equation residual exceeds the sensor noise.\n";
    } else {
        md += "| from [s] | to [s] | equation | regime |\n|---|---|---|---|\n";
        for w in &d.mismatch_windows {
            md += &format!("| {:.3} | {:.3} | {} | {} |\n", w.t_start, w.t_end, w.equation, w.regime);
        }
    }
    md += "\n## Noise and residual whiteness\n\n";
    for (signal, sigma) in &d.noise {
        md += &format!("- sensor noise of {signal}: sigma = {sigma:.3e} (SI units), estimated from the data\n");
    }
    md += &format!("- lag-1 autocorrelation of the standardized residuals: baseline {:.3}", d.details.whiteness_before);
    if let Some(after) = d.details.whiteness_after {
        md += &format!(", with {} {after:.3}", d.verdict);
    }
    md += " (white noise: 0)\n";
    md += &format!(
        "- fitted on t < {:.2} s, evaluated on the held-out t >= {:.2} s (blocked split)\n\n",
        d.details.split_time, d.details.split_time
    );
    md += "## Plots\n\n![signals](signals.svg)\n\n![residuals](residuals.svg)\n\n![before and after](before_after.svg)\n";
    write(dir, &md, &figures)
}
