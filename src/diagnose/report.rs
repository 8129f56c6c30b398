//! The diagnosis in words, as JSON, and as a report with plots (SVG) in HTML and Markdown.

use super::effects::Effect;
use super::Diagnosis;
use plotters::prelude::*;
use std::path::Path;

/// Every file a report (of either kind) writes: a report directory holding anything else
/// is not replaced.
pub const REPORT_FILES: &[&str] = &["index.html", "report.md", "signals.svg", "residuals.svg", "before_after.svg", "gain.svg"];

fn percent_drop(before: f64, after: f64) -> f64 {
    100.0 * (before - after) / before
}

/// Which physics is missing, where it acts and how large it is, in words.
pub fn summary(d: &Diagnosis) -> String {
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
        format!(
            "{} window(s), {total:.1} s in all; by equation: {}; by regime: {}",
            d.mismatch_windows.len(),
            by_time(equations),
            by_time(regimes)
        )
    };
    match d.findings.first().filter(|_| d.verdict != "none") {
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
            if d.details.hint.is_some() || d.details.baseline_chi2_per_sample > super::UNEXPLAINED_CHI2 {
                s += &format!(
                    "No candidate explains the mismatch (baseline chi2 per sample {:.2}; {where_}).\n",
                    d.details.baseline_chi2_per_sample
                );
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
    match d.findings.first().filter(|_| d.verdict != "none") {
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

fn plot_error(e: impl std::fmt::Display) -> String {
    format!("plot: {e}")
}

/// Stacked panels of (label, series) over time, with shaded spans and an optional vertical marker.
struct Panel<'a> {
    title: String,
    series: Vec<(&'a str, RGBColor, Vec<(f64, f64)>)>,
    spans: Vec<(f64, f64)>,
    hlines: Vec<f64>,
}

fn draw(path: &Path, panels: &[Panel], marker: Option<f64>) -> Result<(), String> {
    draw_over(path, panels, marker, "time [s]")
}

/// `draw` with another quantity than time on the x axis.
fn draw_over(path: &Path, panels: &[Panel], marker: Option<f64>, x_desc: &str) -> Result<(), String> {
    let height = 260 * panels.len() as u32;
    let root = SVGBackend::new(path, (1100, height)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error)?;
    for (area, panel) in root.split_evenly((panels.len(), 1)).iter().zip(panels) {
        let points = panel.series.iter().flat_map(|s| s.2.iter()).filter(|p| p.1.is_finite());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
        for &(x, y) in points {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        for &h in &panel.hlines {
            y0 = y0.min(h);
            y1 = y1.max(h);
        }
        if !x0.is_finite() || !y0.is_finite() {
            continue;
        }
        let pad = 0.05 * (y1 - y0).max(1e-12);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_error)?;
        chart.configure_mesh().x_desc(x_desc).draw().map_err(plot_error)?;
        chart
            .draw_series(panel.spans.iter().map(|&(a, b)| Rectangle::new([(a, y0), (b, y1)], RED.mix(0.15).filled())))
            .map_err(plot_error)?;
        if let Some(t) = marker {
            chart.draw_series(std::iter::once(PathElement::new(vec![(t, y0), (t, y1)], BLACK))).map_err(plot_error)?;
        }
        for &h in &panel.hlines {
            chart.draw_series(std::iter::once(PathElement::new(vec![(x0, h), (x1, h)], RGBColor(120, 120, 120)))).map_err(plot_error)?;
        }
        for (label, color, data) in &panel.series {
            let color = *color;
            // Break lines at NaN (between shooting windows or where a series is absent).
            let mut segments: Vec<Vec<(f64, f64)>> = vec![vec![]];
            for &p in data {
                if p.1.is_finite() {
                    segments.last_mut().expect("one segment").push(p);
                } else if !segments.last().expect("one segment").is_empty() {
                    segments.push(vec![]);
                }
            }
            let mut first = true;
            for segment in segments.into_iter().filter(|s| s.len() > 1) {
                let drawn = chart.draw_series(LineSeries::new(segment, color)).map_err(plot_error)?;
                if first {
                    drawn.label(*label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
                    first = false;
                }
            }
        }
        chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(plot_error)?;
    }
    root.present().map_err(plot_error)
}

const MEASURED: RGBColor = RGBColor(150, 150, 150);
const BASELINE: RGBColor = RGBColor(200, 40, 40);
const AUGMENTED: RGBColor = RGBColor(30, 80, 200);

/// Every 4th sample is enough for a readable plot and keeps the SVGs small.
fn thin(time: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    time.iter().zip(values).step_by(4).map(|(&t, &v)| (t, v)).collect()
}

pub fn write_report(dir: &Path, d: &Diagnosis, recording_name: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let tr = &d.details.traces;
    let spans: Vec<(f64, f64)> = d.mismatch_windows.iter().map(|w| (w.t_start, w.t_end)).collect();
    let has_after = tr.signals.iter().any(|s| s.3.iter().any(|v| v.is_finite()));
    let label = d.verdict.as_str();

    let panels: Vec<Panel> = tr
        .signals
        .iter()
        .map(|(name, measured, before, after)| {
            let mut series = vec![("measured", MEASURED, thin(&tr.time, measured)), ("baseline model", BASELINE, thin(&tr.time, before))];
            if has_after {
                series.push((label, AUGMENTED, thin(&tr.time, after)));
            }
            Panel { title: format!("{name}: measured and window-wise predictions (held out after the black line)"), series, spans: spans.clone(), hlines: vec![] }
        })
        .collect();
    draw(&dir.join("signals.svg"), &panels, Some(d.details.split_time))?;

    if let Some(z) = &d.details.equation_z {
        let names = ["torque balance (mechanics)", "chamber A continuity", "chamber B continuity"];
        let panels: Vec<Panel> = names
            .iter()
            .zip(z)
            .map(|(name, values)| Panel {
                title: format!("{name}: residual / noise, mismatch windows shaded"),
                series: vec![("residual / noise", BASELINE, thin(&tr.time, values))],
                spans: spans.clone(),
                hlines: vec![-super::locate::THRESHOLD, super::locate::THRESHOLD],
            })
            .collect();
        draw(&dir.join("residuals.svg"), &panels, None)?;
    }

    let split = d.details.split_time;
    let heldout: Vec<usize> = (0..tr.time.len()).filter(|&k| tr.time[k] >= split).collect();
    let ho_time: Vec<f64> = heldout.iter().map(|&k| tr.time[k]).collect();
    let panels: Vec<Panel> = tr
        .signals
        .iter()
        .map(|(name, measured, before, after)| {
            let err = |pred: &[f64]| heldout.iter().map(|&k| pred[k] - measured[k]).collect::<Vec<f64>>();
            let mut series = vec![("baseline error", BASELINE, thin(&ho_time, &err(before)))];
            if has_after {
                series.push(("error with fitted effect", AUGMENTED, thin(&ho_time, &err(after))));
            }
            Panel { title: format!("{name}: held-out prediction error, before and after"), series, spans: vec![], hlines: vec![0.0] }
        })
        .collect();
    draw(&dir.join("before_after.svg"), &panels, None)?;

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
    write_md_and_html(dir, &md)
}

/// Writes report.md and the same as index.html.
fn write_md_and_html(dir: &Path, md: &str) -> Result<(), String> {
    std::fs::write(dir.join("report.md"), md).map_err(|e| format!("cannot write report.md: {e}"))?;
    let html = format!(
        "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>WaterJoint diagnosis</title>\
         <style>body{{font-family:sans-serif;max-width:75em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:3px 6px}}</style></head><body>\n{}\n</body></html>\n",
        markdown_to_html(md)
    );
    std::fs::write(dir.join("index.html"), html).map_err(|e| format!("cannot write index.html: {e}"))
}

fn markdown_to_html(md: &str) -> String {
    let parser = pulldown_cmark::Parser::new_ext(md, pulldown_cmark::Options::ENABLE_TABLES);
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, parser);
    html
}

/// The report of a pressure-servovalve (blocked-port) diagnosis.
pub fn write_valve_report(dir: &Path, d: &super::valve::ValveDiagnosis, recording_name: &str) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let tr = &d.traces;
    let bar = |v: &[f64]| v.iter().map(|x| x * 1e-5).collect::<Vec<f64>>();
    let spans: Vec<(f64, f64)> = d.mismatch_windows.iter().map(|w| (w[0], w[1])).collect();
    let named = d.verdict != "none";
    let mut dp_series = vec![("measured", MEASURED, thin(&tr.time, &bar(&tr.measured_dp))), ("baseline model", BASELINE, thin(&tr.time, &bar(&tr.baseline_dp)))];
    let partial = d.verdict == super::valve::UNEXPLAINED;
    let fitted_label = d.findings.first().map_or(String::new(), |f| if partial { format!("{} (best, partial)", f.effect) } else { f.effect.to_string() });
    let fitted_label = fitted_label.as_str();
    if named {
        dp_series.push((fitted_label, AUGMENTED, thin(&tr.time, &bar(&tr.fitted_dp))));
    }
    let error = |pred: &[f64]| pred.iter().zip(&tr.measured_dp).map(|(p, m)| (p - m) * 1e-5).collect::<Vec<f64>>();
    let mut err_series = vec![("baseline error", BASELINE, thin(&tr.time, &error(&tr.baseline_dp)))];
    if named {
        err_series.push(("error with fitted effect", AUGMENTED, thin(&tr.time, &error(&tr.fitted_dp))));
    }
    let panels = [
        Panel { title: "current i [mA]".into(), series: vec![("i", MEASURED, thin(&tr.time, &tr.current_ma))], spans: vec![], hlines: vec![] },
        Panel { title: "p_1 - p_2 [bar], mismatch windows shaded (held out after the black line)".into(), series: dp_series, spans: spans.clone(), hlines: vec![] },
        Panel { title: "prediction error of p_1 - p_2 [bar]".into(), series: err_series, spans, hlines: vec![0.0] },
    ];
    draw(&dir.join("signals.svg"), &panels, Some(d.split_time))?;
    // a line along the sweep, broken at every current step
    let over_current = |v: &[f64]| {
        let i = &tr.current_ma;
        (0..i.len()).map(|k| (i[k], if k > 0 && (i[k] - i[k - 1]).abs() > 0.5 { f64::NAN } else { v[k] * 1e-5 })).collect::<Vec<(f64, f64)>>()
    };
    let mut gain = vec![("measured", MEASURED, over_current(&tr.measured_dp)), ("baseline model", BASELINE, over_current(&tr.baseline_dp))];
    if named {
        gain.push((fitted_label, AUGMENTED, over_current(&tr.fitted_dp)));
    }
    let gain_panel = [Panel { title: "pressure gain: p_1 - p_2 [bar] against the current".into(), series: gain, spans: vec![], hlines: vec![] }];
    draw_over(&dir.join("gain.svg"), &gain_panel, None, "i [mA]")?;

    let mut md = format!("# WaterJoint diagnosis of `{recording_name}` (pressure servovalve, blocked ports)\n\n**Verdict: {}**\n\n", d.verdict);
    for line in d.summary.lines() {
        md += &format!("{line}\n\n");
    }
    md += "## Candidates, best first\n\n| effect | parameter (95 % interval) | bench compliance | delta BIC | held-out chi2 ratio | held-out NRMSE of p_1 - p_2 |\n|---|---|---|---|---|---|\n";
    for f in &d.findings {
        md += &format!(
            "| {} | {} = {:.4e} [{:.4e}, {:.4e}] {} | x{:.3} | {:.1} | {:.4} | {:.4} -> {:.4} |\n",
            f.effect, f.param, f.value, f.ci95[0], f.ci95[1], f.unit, f.compliance_scale, f.delta_bic, f.heldout_chi2_ratio, f.heldout_nrmse_before, f.heldout_nrmse_after
        );
    }
    md += "\n## Where the mismatch is\n\n| regime | samples | baseline RMS error / noise |\n|---|---|---|\n";
    for r in &d.regimes {
        md += &format!("| {} | {} | {:.1} |\n", r.regime, r.samples, r.rms_over_noise);
    }
    md += &format!(
        "\nSensor noise (from the data): p_1 {:.3} bar, p_2 {:.3} bar. Fitted on t < {:.2} s, held out after.\n\n",
        d.noise_pa[0] * 1e-5,
        d.noise_pa[1] * 1e-5,
        d.split_time
    );
    md += "## Plots\n\n![signals](signals.svg)\n\n![pressure gain](gain.svg)\n";
    write_md_and_html(dir, &md)
}
