//! The blocked-port diagnosis as a report page.

use super::{dp, ValveDiagnosis};
use crate::diagnose::pipeline::UNEXPLAINED;
use crate::diagnose::report::{thin, write, Figure, Panel, AUGMENTED, BASELINE, MEASURED};
use std::path::Path;

/// The report of a blocked-port diagnosis: the page, the signals and the gain curve.
pub fn write_valve_report(dir: &Path, d: &ValveDiagnosis, recording_name: &str) -> Result<(), String> {
    let tr = &d.traces;
    let [p_1, p_2] = [&tr.signals[0], &tr.signals[1]];
    let measured_dp = dp(&p_1.measured, &p_2.measured);
    let baseline_dp = dp(&p_1.baseline, &p_2.baseline);
    // What the verdict names (or the partial best), else the baseline.
    let fitted_dp = if p_1.best.iter().any(|v| v.is_finite()) { dp(&p_1.best, &p_2.best) } else { baseline_dp.clone() };
    let bar = |v: &[f64]| v.iter().map(|x| x * 1e-5).collect::<Vec<f64>>();
    let spans: Vec<(f64, f64)> = d.mismatch_windows.iter().map(|w| (w[0], w[1])).collect();
    let named = d.verdict != "none";
    let mut dp_series = vec![("measured", MEASURED, thin(&tr.time, &bar(&measured_dp))), ("baseline model", BASELINE, thin(&tr.time, &bar(&baseline_dp)))];
    let partial = d.verdict == UNEXPLAINED;
    let fitted_label = d.findings.first().map_or(String::new(), |f| if partial { format!("{} (best, partial)", f.effect) } else { f.effect.to_string() });
    let fitted_label = fitted_label.as_str();
    if named {
        dp_series.push((fitted_label, AUGMENTED, thin(&tr.time, &bar(&fitted_dp))));
    }
    let error = |pred: &[f64]| pred.iter().zip(&measured_dp).map(|(p, m)| (p - m) * 1e-5).collect::<Vec<f64>>();
    let mut err_series = vec![("baseline error", BASELINE, thin(&tr.time, &error(&baseline_dp)))];
    if named {
        err_series.push(("error with fitted effect", AUGMENTED, thin(&tr.time, &error(&fitted_dp))));
    }
    let panels = vec![
        Panel { title: "current i [mA]".into(), series: vec![("i", MEASURED, thin(&tr.time, &d.current_ma))], spans: vec![], hlines: vec![] },
        Panel { title: "p_1 - p_2 [bar], mismatch windows shaded (held out after the black line)".into(), series: dp_series, spans: spans.clone(), hlines: vec![] },
        Panel { title: "prediction error of p_1 - p_2 [bar]".into(), series: err_series, spans, hlines: vec![0.0] },
    ];
    let signals = Figure { file: "signals.svg", panels, marker: Some(d.split_time), x_desc: "time [s]" };
    // a line along the sweep, broken at every current step
    let over_current = |v: &[f64]| {
        let i = &d.current_ma;
        (0..i.len()).map(|k| (i[k], if k > 0 && (i[k] - i[k - 1]).abs() > 0.5 { f64::NAN } else { v[k] * 1e-5 })).collect::<Vec<(f64, f64)>>()
    };
    let mut gain = vec![("measured", MEASURED, over_current(&measured_dp)), ("baseline model", BASELINE, over_current(&baseline_dp))];
    if named {
        gain.push((fitted_label, AUGMENTED, over_current(&fitted_dp)));
    }
    let gain_panel = vec![Panel { title: "pressure gain: p_1 - p_2 [bar] against the current".into(), series: gain, spans: vec![], hlines: vec![] }];
    let gain = Figure { file: "gain.svg", panels: gain_panel, marker: None, x_desc: "i [mA]" };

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
    write(dir, &md, &[signals, gain])
}
