//! A joint's rig diagnosis (the rotary joint's or the linear joint's) in words and as a
//! report page.

use super::equations::THRESHOLD;
use super::{Diagnosis, Finding, MismatchWindow};
use std::collections::BTreeMap;
use crate::diagnose::pipeline::UNEXPLAINED;
use crate::diagnose::evidence::Rule;
use crate::diagnose::report::{thin, write, Figure, Panel, AUGMENTED, BASELINE, MEASURED};
use std::path::Path;

fn percent_drop(before: f64, after: f64) -> f64 {
    100.0 * (before - after) / before
}

/// Share of the recording above which windows are said to be everywhere.
const EVERYWHERE: f64 = 0.75;

fn duration(d: &Diagnosis) -> f64 {
    let time = &d.details.traces.time;
    time.last().zip(time.first()).map_or(0.0, |(b, a)| b - a)
}

/// Where a set of windows lies, in words: "everywhere" when it covers most of the recording,
/// else the count, total time and the first few.
fn extent(spans: &[(f64, f64)], duration: f64) -> String {
    let total: f64 = spans.iter().map(|(a, b)| b - a).sum();
    if spans.is_empty() {
        "nowhere".to_string()
    } else if total >= EVERYWHERE * duration {
        format!("everywhere ({:.0} % of the recording)", 100.0 * total / duration)
    } else {
        let first: Vec<String> = spans.iter().take(4).map(|(a, b)| format!("{a:.2}-{b:.2} s")).collect();
        let more = if spans.len() > 4 { ", ..." } else { "" };
        format!("{} window(s), {total:.1} s in all ({}{more})", spans.len(), first.join(", "))
    }
}

/// Where mismatch windows lie and, by time spent, in which equation and regime.
fn located(windows: &[MismatchWindow], duration: f64) -> String {
    if windows.is_empty() {
        return "no time window where the prediction error exceeds the sensor noise".to_string();
    }
    let mut equations: Vec<(String, f64)> = vec![];
    let mut regimes: Vec<(String, f64)> = vec![];
    let add = |list: &mut Vec<(String, f64)>, key: &str, dt: f64| match list.iter_mut().find(|(k, _)| k == key) {
        Some(entry) => entry.1 += dt,
        None => list.push((key.to_string(), dt)),
    };
    for w in windows {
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
    let spans: Vec<(f64, f64)> = windows.iter().map(|w| (w.t_start, w.t_end)).collect();
    format!("{}; by equation: {}; by regime: {}", extent(&spans, duration), by_time(equations), by_time(regimes))
}

fn per_signal(values: &BTreeMap<String, f64>) -> String {
    values.iter().map(|(s, v)| format!("{s} {v:.2}")).collect::<Vec<_>>().join(", ")
}

/// An effect of the final model: what it is, its size, where it acts, its evidence.
fn effect_in_words(f: &Finding, duration: f64) -> String {
    let mut s = format!("- {} ({}).\n  Size (95 % interval):", f.effect, f.description);
    for (name, value) in &f.params {
        let [lo, hi] = f.ci95[name];
        s += &format!(" {name} = {value:.4e} [{lo:.4e}, {hi:.4e}];");
    }
    let spans: Vec<(f64, f64)> = f.windows.iter().map(|w| (w.t_start, w.t_end)).collect();
    s += &format!("\n  Acts: {}.\n", extent(&spans, duration));
    s += &format!("  Evidence against the model without it: delta BIC {:.1}; held-out NRMSE", f.delta_bic);
    for (signal, before) in &f.heldout_nrmse_before {
        let after = f.heldout_nrmse_after[signal];
        s += &format!(" {signal} {before:.4} -> {after:.4} ({:+.0} %)", -percent_drop(*before, after));
    }
    s + ".\n"
}

/// The nuisance values `values` with their names and units, in words.
fn nuisance_in_words(d: &Diagnosis, values: impl Iterator<Item = String>) -> String {
    d.details.nuisance.iter().zip(values).map(|((name, unit, _), v)| format!("{name} = {v} {unit}")).collect::<Vec<_>>().join(", ")
}

/// The verdict in words, first; then the effects with their intervals, what remains, the
/// warnings and the nuisance recalibration; `rule` is the bench's evidence rule.
pub fn in_words(d: &Diagnosis, rule: Rule) -> String {
    let duration = duration(d);
    let [train, heldout] = rule.explained.expect("a joint bench's rule has thresholds");
    let threshold = format!("chi2 per value below {train} fitted and {heldout} held out on every signal, and held out within what noise alone leaves ({}); noise alone: 1", per_signal(&d.remaining_bound));
    let in_model: Vec<&Finding> = d.findings.iter().filter(|f| f.in_model).collect();
    let mut s = String::new();
    match d.verdict.as_str() {
        "none" => {
            s += &format!(
                "Nothing is missing: the baseline model, with its nuisance recalibrated, explains the recording to within sensor noise ({threshold}; baseline chi2 per sample {:.2}).\n",
                d.details.baseline_chi2_per_sample
            );
        }
        UNEXPLAINED => {
            s += if d.warnings.iter().any(|w| w.starts_with("set-up")) {
                "Unexplained: the recording is wired otherwise than the model reads it (see the warnings), so no model search is run on it; the candidates table shows what each effect alone would absorb.\n"
            } else if d.warnings.iter().any(|w| w.contains("right preset")) {
                "Unexplained: a mismatch remains that no set of library candidates removes; see the warnings first.\n"
            } else {
                "Unexplained: a mismatch remains that no set of library candidates removes.\n"
            };
            if !in_model.is_empty() {
                s += "What the retained effects explain (not named as the cause, since a mismatch remains):\n";
                for f in &in_model {
                    s += &effect_in_words(f, duration);
                }
            }
        }
        _ => {
            let names: Vec<&str> = in_model.iter().map(|f| f.effect).collect();
            s += &format!("Missing physics: {}. With {} the model leaves nothing but noise ({threshold}).\n", names.join(" and "), if names.len() > 1 { "them" } else { "it" });
            for f in &in_model {
                s += &effect_in_words(f, duration);
            }
            for other in &d.alternatives {
                s += &format!("Alternative: {other} explains the recording about as well; this recording cannot tell it from {}.\n", d.verdict);
            }
        }
    }
    s += &format!("Baseline mismatch: {}.\n", located(&d.mismatch_windows, duration));
    if d.verdict != "none" {
        s += &format!("What remains after the final model: held-out chi2 per value {} (noise alone stays below {})", per_signal(&d.remaining), per_signal(&d.remaining_bound));
        let significant: Vec<&str> = d.remaining.iter().filter(|(k, v)| d.remaining_bound.get(*k).is_some_and(|b| *v >= b)).map(|(k, _)| k.as_str()).collect();
        if !significant.is_empty() {
            s += &format!("; significantly above the noise on {}", significant.join(", "));
        }
        s += &if d.verdict == UNEXPLAINED { format!("; where: {}.\n", located(&d.remaining_windows, duration)) } else { " (noise).\n".to_string() };
    }
    if let Some(c) = &d.closure {
        let change = c.heldout_chi2_before.iter().map(|(k, b)| format!("{k} {b:.2} -> {:.2}", c.heldout_chi2_after[k])).collect::<Vec<_>>().join(", ");
        s += &format!("Closure (physics beyond the library, fitted inside the model): {}; {}; held-out chi2 per value {change}.\n", c.reading, c.equation);
    }
    if let Some(h) = &d.details.hint {
        s += &format!("Data-driven hint for the engineer: {h}.\n");
    }
    s += &d.reading.in_words();
    for w in &d.warnings {
        s += &format!("Warning: {w}\n");
    }
    match in_model.first() {
        Some(f) => s += &format!("Nuisance recalibration with the final model (not missing physics): {}.\n", nuisance_in_words(d, f.nuisance.iter().map(|v| format!("{v:.4e}")))),
        None => {
            let values = d.details.nuisance.iter().map(|(_, _, [v, half])| format!("{v:.4e} +- {half:.2e}"));
            s += &format!("Nuisance recalibration (not missing physics): {}.\n", nuisance_in_words(d, values));
        }
    }
    s
}

/// The report of a rig diagnosis: the page and its three figures, and a fourth of the closure when there is one.
pub fn write_report(dir: &Path, d: &Diagnosis, recording_name: &str) -> Result<(), String> {
    let tr = &d.details.traces;
    let spans: Vec<(f64, f64)> = d.mismatch_windows.iter().map(|w| (w.t_start, w.t_end)).collect();
    let has_after = tr.signals.iter().any(|s| s.best.iter().any(|v| v.is_finite()));
    let label = d.verdict.as_str();

    // In the unit the recording gives the signal in; else pressures in bar (absolute), as
    // engineers read them, and the rest in SI.
    let shown = |name: &str, v: &[f64]| -> (Vec<f64>, String) {
        if let Some(given) = d.details.plot_units.iter().find(|u| u.signal == name) {
            return (v.iter().map(|&x| given.reading(x)).collect(), given.unit.clone());
        }
        let unit = match name {
            "theta" => "rad",
            "omega" => "rad/s",
            "x" => "m",
            _ => "m/s",
        };
        if name.starts_with("p_") { (v.iter().map(|x| x * 1e-5).collect(), "bar".into()) } else { (v.to_vec(), unit.into()) }
    };
    let panels: Vec<Panel> = tr
        .signals
        .iter()
        .map(|s| {
            let (measured, unit) = shown(&s.name, &s.measured);
            let mut series = vec![("measured", MEASURED, thin(&tr.time, &measured)), ("baseline model", BASELINE, thin(&tr.time, &shown(&s.name, &s.baseline).0))];
            if has_after {
                series.push((label, AUGMENTED, thin(&tr.time, &shown(&s.name, &s.best).0)));
            }
            Panel { title: format!("{} [{unit}]: measured and window-wise predictions (held out after the black line)", s.name), series, spans: spans.clone(), hlines: vec![] }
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
            let (measured, unit) = shown(&s.name, &s.measured);
            let err = |pred: &[f64]| {
                let pred = shown(&s.name, pred).0;
                heldout.iter().map(|&k| pred[k] - measured[k]).collect::<Vec<f64>>()
            };
            let mut series = vec![("baseline error", BASELINE, thin(&ho_time, &err(&s.baseline)))];
            if has_after {
                series.push(("error with the final model", AUGMENTED, thin(&ho_time, &err(&s.best))));
            }
            Panel { title: format!("{} [{unit}]: held-out prediction error, before and after", s.name), series, spans: vec![], hlines: vec![0.0] }
        })
        .collect();
    figures.push(Figure { file: "before_after.svg", panels, marker: None, x_desc: "time [s]" });
    if let Some(c) = &d.closure {
        let panels: Vec<Panel> = tr
            .signals
            .iter()
            .zip(&c.predictions)
            .map(|(s, closed)| {
                let (measured, unit) = shown(&s.name, &s.measured);
                let err = |pred: &[f64]| {
                    let pred = shown(&s.name, pred).0;
                    heldout.iter().map(|&k| pred[k] - measured[k]).collect::<Vec<f64>>()
                };
                let without = if has_after { &s.best } else { &s.baseline };
                let series = vec![("error of the final model", BASELINE, thin(&ho_time, &err(without))), ("error with the closure", AUGMENTED, thin(&ho_time, &err(closed)))];
                Panel { title: format!("{} [{unit}]: held-out prediction error without and with the closure", s.name), series, spans: vec![], hlines: vec![0.0] }
            })
            .collect();
        figures.push(Figure { file: "closure.svg", panels, marker: None, x_desc: "time [s]" });
    }

    let mut md = format!("# WaterJoint diagnosis of `{recording_name}`\n\n**Verdict: {}**\n\n", d.verdict);
    for line in d.details.summary.lines() {
        md += &format!("{line}\n\n");
    }
    if let Some(h) = &d.details.hint {
        md += &format!("Hint (sparse regression of the residuals on physical features): `{h}`\n\n");
    }
    md += "## The model search\n\nForward selection with a joint refit of every retained effect, then a check that each is still needed; a step is kept when it is significant on the fitted part, better on held-out data with no signal worse beyond its noise, and its interval leaves out \"no effect\".\n\n| model | held-out chi2 per value | kept | why not |\n|---|---|---|---|\n";
    for step in &d.details.steps {
        md += &format!("| {} | {:.3} | {} | {} |\n", step.model, step.heldout_chi2_per_value, if step.kept { "yes" } else { "no" }, step.note);
    }
    md += "\n## Candidates\n\nThe final model's effects first (values from their joint fit, evidence against the model without each), then each other candidate alone on the baseline.\n\n| effect | in final model | significant | parameters (95 % interval) | delta AIC | delta BIC | held-out NRMSE before -> after |\n|---|---|---|---|---|---|---|\n";
    for f in &d.findings {
        let params: Vec<String> = f.params.iter().map(|(k, v)| format!("{k} = {v:.4e} [{:.4e}, {:.4e}]", f.ci95[k][0], f.ci95[k][1])).collect();
        let nrmse: Vec<String> = f.heldout_nrmse_before.iter().map(|(s, b)| format!("{s} {b:.4} -> {:.4}", f.heldout_nrmse_after[s])).collect();
        let yes = |b: bool| if b { "yes" } else { "no" };
        md += &format!("| {} | {} | {} | {} | {:.1} | {:.1} | {} |\n", f.effect, yes(f.in_model), yes(f.significant), params.join("; "), f.delta_aic, f.delta_bic, nrmse.join("; "));
    }
    let table = |windows: &[MismatchWindow]| {
        let mut t = "| from [s] | to [s] | equation | regime |\n|---|---|---|---|\n".to_string();
        for w in windows {
            t += &format!("| {:.3} | {:.3} | {} | {} |\n", w.t_start, w.t_end, w.equation, w.regime);
        }
        t
    };
    md += "\n## Where the baseline misses\n\n";
    md += &if d.mismatch_windows.is_empty() { "No window where the prediction error exceeds the sensor noise.\n".to_string() } else { table(&d.mismatch_windows) };
    if d.verdict != "none" {
        md += "\n## Where the final model still misses\n\n";
        md += &if d.remaining_windows.is_empty() { "No window where the prediction error exceeds the sensor noise.\n".to_string() } else { table(&d.remaining_windows) };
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
    md += "## Plots\n\n![signals](signals.svg)\n\n";
    if d.details.equation_z.is_some() {
        md += "![residuals](residuals.svg)\n\n";
    }
    md += "![before and after](before_after.svg)\n";
    if let Some(c) = &d.closure {
        md += &format!("\n## Closure: physics beyond the library\n\n`{}`\n\nReading: {}.\n\n![closure](closure.svg)\n", c.equation, c.reading);
    }
    write(dir, &md, &figures)
}
