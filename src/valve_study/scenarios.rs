//! The scenarios of issue 7: pressure-gain curves, Bode plots per dead volume, the eq. 30
//! fit, with the figures in a [`Summary`]; [`run_scenarios`] also writes CSVs, SVG plots and
//! a Markdown table.

use super::analysis::{self, Eq30Fit, GainPoint, M3S_TO_LPM, PA_PER_A_TO_BAR_PER_MA};
use crate::physics::pressure_valve::{maestro_chamber_volume, PvParams, DEAD_VOLUME_FRACTIONS};
use nalgebra::Complex;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Outlet orifice area used for the open-port flow test (outlets vented to atmosphere) [m2].
pub const OPEN_PORT_AREA: f64 = 5e-5;
/// Fit band of the eq. 30 reduction [Hz].
pub const FIT_BAND: [f64; 2] = [1.0, 1000.0];

/// Sine amplitudes of the time-domain checks [A].
pub const SINE_SMALL: f64 = 0.02e-3;
pub const SINE_LARGE: f64 = 1.0e-3;

/// The linearisation against time simulations of the nonlinear model driven by sines.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SineCheck {
    pub f_hz: f64,
    /// |H| [bar/mA] and phase [deg] of the linearisation.
    pub linear_mag: f64,
    pub linear_phase_deg: f64,
    /// Nonlinear model, amplitude [`SINE_SMALL`].
    pub small_mag: f64,
    pub small_phase_deg: f64,
    /// Nonlinear model, amplitude [`SINE_LARGE`] (the spool leaves the linear part of the leakage law).
    pub large_mag: f64,
}

/// Frequency response of one dead-volume configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodeCase {
    /// Dead volume as a fraction of a Maestro chamber.
    pub fraction: f64,
    /// Dead volume per outlet [m3].
    pub v_dead: f64,
    /// Static small-signal gain [bar/mA].
    pub gain_bar_per_ma: f64,
    /// -3 dB bandwidth [Hz].
    pub bandwidth_hz: f64,
    /// Modes of the linearisation: (natural frequency [Hz], damping ratio).
    pub modes: Vec<(f64, f64)>,
    /// (f [Hz], |H| [bar/mA], phase [deg]).
    pub response: Vec<(f64, f64, f64)>,
}

/// The figures of the scenarios.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Blocked-port Delta p at +10 mA, design [bar].
    pub dp_10ma_design_bar: f64,
    /// Blocked-port Delta p at +10 mA, leaky prototype [bar].
    pub dp_10ma_leaky_bar: f64,
    /// Outlet-to-pilot leakage conductance, design and leaky [m3/(s.Pa)].
    pub g_outlet_pilot: [f64; 2],
    /// Feedback-piston clearance, design and leaky [m].
    pub c_fb: [f64; 2],
    /// Internal leakage at null, blocked ports [L/min].
    pub internal_leak_lpm: f64,
    /// Flow through an outlet vented to atmosphere at 10 mA [L/min].
    pub open_port_flow_lpm: f64,
    /// Threshold band from the spool's static friction at 5 mA [bar].
    pub resolution_bar: f64,
    /// Pressure-gain curves, design and leaky.
    pub gain_design: Vec<GainPoint>,
    pub gain_leaky: Vec<GainPoint>,
    /// Bode data per dead volume (design).
    pub bode: Vec<BodeCase>,
    /// Eq. 30 fit to the 75 % dead-volume response (Fig. 16's case).
    pub fit_75: Eq30Fit,
    /// Eq. 30 fits for every dead volume, in the order of `bode`.
    pub fits: Vec<Eq30Fit>,
    /// Sine checks of the linearisation at 75 % dead volume.
    pub sine_checks: Vec<SineCheck>,
    /// Files written by [`run_scenarios`].
    pub files: Vec<PathBuf>,
}

/// Currents of the pressure-gain curve [mA].
pub fn gain_currents() -> Vec<f64> {
    (0..=40).map(|k| -10.0 + 0.5 * k as f64).collect()
}

/// Bode data of the design with a dead volume.
pub fn bode_case(fraction: f64, freqs: &[f64]) -> Result<BodeCase, String> {
    let v_dead = fraction * maestro_chamber_volume();
    let p = PvParams { v_dead, ..PvParams::design() };
    let y = analysis::null_state(&p)?;
    let lin = analysis::linearise(&p, &y);
    let response = freqs
        .iter()
        .map(|&f| {
            let h = lin.response(f) * PA_PER_A_TO_BAR_PER_MA;
            (f, h.norm(), h.arg().to_degrees())
        })
        .collect::<Vec<_>>();
    Ok(BodeCase {
        fraction,
        v_dead,
        gain_bar_per_ma: lin.dc_gain() * PA_PER_A_TO_BAR_PER_MA,
        bandwidth_hz: lin.bandwidth(),
        modes: lin.modes(),
        response: unwrap_phase(response),
    })
}

fn unwrap_phase(mut r: Vec<(f64, f64, f64)>) -> Vec<(f64, f64, f64)> {
    let mut offset = 0.0;
    for k in 1..r.len() {
        let prev = r[k - 1].2;
        let mut cur = r[k].2 + offset;
        while cur - prev > 180.0 {
            cur -= 360.0;
            offset -= 360.0;
        }
        while cur - prev < -180.0 {
            cur += 360.0;
            offset += 360.0;
        }
        r[k].2 = cur;
    }
    r
}

/// Eq. 30 fit to a dead-volume case over [`FIT_BAND`].
pub fn fit_case(case: &BodeCase) -> Result<Eq30Fit, String> {
    let p = PvParams { v_dead: case.v_dead, ..PvParams::design() };
    let y = analysis::null_state(&p)?;
    let lin = analysis::linearise(&p, &y);
    let freqs = analysis::log_space(FIT_BAND[0], FIT_BAND[1], 120);
    let data: Vec<Complex<f64>> = freqs.iter().map(|&f| lin.response(f) * PA_PER_A_TO_BAR_PER_MA).collect();
    Ok(analysis::fit_eq30(&freqs, &data, case.bandwidth_hz))
}

/// All figures, without writing files (sine checks included when `sine_checks`).
pub fn summarize_with(sine_checks: bool) -> Result<Summary, String> {
    let design = PvParams::design();
    let leaky = PvParams::leaky_prototype();
    design.validate()?;
    leaky.validate()?;
    let currents = gain_currents();
    let gain_design = analysis::gain_curve(&design, &currents)?;
    let gain_leaky = analysis::gain_curve(&leaky, &currents)?;
    let at10 = |g: &[GainPoint]| g.iter().find(|p| (p.current_ma - 10.0).abs() < 1e-9).map(|p| p.delta_p_bar).unwrap();
    let freqs = analysis::log_space(1.0, 5000.0, 300);
    let mut bode = vec![];
    let mut fits = vec![];
    for &frac in &DEAD_VOLUME_FRACTIONS {
        let case = bode_case(frac, &freqs)?;
        fits.push(fit_case(&case)?);
        bode.push(case);
    }
    let fit_75 = fits[3].clone();
    let mut checks = vec![];
    if sine_checks {
        let p = PvParams { v_dead: bode[3].v_dead, ..PvParams::design() };
        let y = analysis::null_state(&p)?;
        let lin = analysis::linearise(&p, &y);
        for f in [5.0, 20.0, 50.0, 150.0] {
            let (amp, ph) = analysis::sine_response(&p, y, f, SINE_SMALL, 8)?;
            let (amp_l, _) = analysis::sine_response(&p, y, f, SINE_LARGE, 8)?;
            let h = lin.response(f);
            checks.push(SineCheck {
                f_hz: f,
                linear_mag: h.norm() * PA_PER_A_TO_BAR_PER_MA,
                linear_phase_deg: h.arg().to_degrees(),
                small_mag: amp * PA_PER_A_TO_BAR_PER_MA,
                small_phase_deg: ph,
                large_mag: amp_l * PA_PER_A_TO_BAR_PER_MA,
            });
        }
    }
    Ok(Summary {
        dp_10ma_design_bar: at10(&gain_design),
        dp_10ma_leaky_bar: at10(&gain_leaky),
        g_outlet_pilot: [design.g_outlet_pilot(), leaky.g_outlet_pilot()],
        c_fb: [design.c_fb, leaky.c_fb],
        internal_leak_lpm: analysis::internal_leak(&design)? * M3S_TO_LPM,
        open_port_flow_lpm: analysis::open_port_flow(&design, 10e-3, OPEN_PORT_AREA)? * M3S_TO_LPM,
        resolution_bar: analysis::resolution(&design, 5e-3)? * 1e-5,
        gain_design,
        gain_leaky,
        bode,
        fit_75,
        fits,
        sine_checks: checks,
        files: vec![],
    })
}

/// All figures, without writing files.
pub fn summarize() -> Result<Summary, String> {
    summarize_with(false)
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

fn plot_error(e: impl std::fmt::Display) -> String {
    format!("plot: {e}")
}

const COLORS: [RGBColor; 4] = [RGBColor(0, 90, 181), RGBColor(220, 50, 32), RGBColor(0, 140, 70), RGBColor(150, 60, 170)];

fn plot_gain(path: &Path, s: &Summary) -> Result<(), String> {
    let root = SVGBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Blocked-port pressure gain (seed 000 §4.2)", ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(-10.5f64..10.5, -230f64..230.0)
        .map_err(plot_error)?;
    chart.configure_mesh().x_desc("current i [mA]").y_desc("P1 - P2 [bar]").draw().map_err(plot_error)?;
    for (k, (label, g)) in [
        (format!("design ({:.0} bar at 10 mA)", s.dp_10ma_design_bar), &s.gain_design),
        (format!("leaky prototype ({:.0} bar at 10 mA)", s.dp_10ma_leaky_bar), &s.gain_leaky),
    ]
    .into_iter()
    .enumerate()
    {
        let c = COLORS[k];
        chart
            .draw_series(LineSeries::new(g.iter().map(|p| (p.current_ma, p.delta_p_bar)), c.stroke_width(2)))
            .map_err(plot_error)?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    for h in [-210.0, -150.0, 150.0, 210.0] {
        chart.draw_series(std::iter::once(PathElement::new(vec![(-10.5, h), (10.5, h)], RGBColor(170, 170, 170)))).map_err(plot_error)?;
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.85)).border_style(BLACK).draw().map_err(plot_error)?;
    root.present().map_err(plot_error)
}

/// A labelled Bode curve: (f [Hz], |H|, phase [deg]) points.
type Curve = (String, Vec<(f64, f64, f64)>);

/// Bode magnitude (dB, normalised to the static gain k0) and phase.
fn plot_bode(path: &Path, title: &str, series: &[Curve], k0: f64) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 760)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_error)?;
    let (top, bottom) = root.split_vertically(400);
    let f0 = series.iter().flat_map(|s| s.1.iter().map(|p| p.0)).fold(f64::INFINITY, f64::min);
    let f1 = series.iter().flat_map(|s| s.1.iter().map(|p| p.0)).fold(0.0, f64::max);
    let mut mag = ChartBuilder::on(&top)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d((f0..f1).log_scale(), -80f64..10.0)
        .map_err(plot_error)?;
    mag.configure_mesh().x_desc("frequency [Hz]").y_desc("|dp/di| / K [dB]").draw().map_err(plot_error)?;
    mag.draw_series(std::iter::once(PathElement::new(vec![(f0, -3.0), (f1, -3.0)], RGBColor(170, 170, 170)))).map_err(plot_error)?;
    for (k, (label, r)) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        mag.draw_series(LineSeries::new(r.iter().map(|p| (p.0, 20.0 * (p.1 / k0).log10())), c.stroke_width(2)))
            .map_err(plot_error)?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    mag.configure_series_labels().position(SeriesLabelPosition::LowerLeft).background_style(WHITE.mix(0.85)).border_style(BLACK).draw().map_err(plot_error)?;
    let pmin = series.iter().flat_map(|s| s.1.iter().map(|p| p.2)).fold(0.0, f64::min).max(-540.0);
    let mut ph = ChartBuilder::on(&bottom)
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d((f0..f1).log_scale(), (pmin - 10.0)..20f64)
        .map_err(plot_error)?;
    ph.configure_mesh().x_desc("frequency [Hz]").y_desc("phase [deg]").draw().map_err(plot_error)?;
    for (k, (_, r)) in series.iter().enumerate() {
        let c = COLORS[k % COLORS.len()];
        ph.draw_series(LineSeries::new(r.iter().map(|p| (p.0, p.2)), c.stroke_width(2))).map_err(plot_error)?;
    }
    root.present().map_err(plot_error)
}

/// Runs every scenario, writes into `out_dir`:
/// `gain_curve.csv`, `gain_curve.svg`, `bode.csv`, `bode.svg`, `eq30_fit.csv`, `eq30_fit_75.svg`,
/// `summary.json` and `README.md` (the table of figures). Returns the figures.
pub fn run_scenarios(out_dir: &Path) -> Result<Summary, String> {
    std::fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    let mut s = summarize_with(true)?;
    let mut files = vec![];
    let write = |name: &str, text: &str, files: &mut Vec<PathBuf>| -> Result<(), String> {
        let path = out_dir.join(name);
        std::fs::write(&path, text).map_err(io(&path))?;
        files.push(path);
        Ok(())
    };

    let mut csv = String::from("current_mA,dp_design_bar,dp_leaky_bar,x_s_design_um,x_s_leaky_um,pilot_dp_design_bar,pilot_dp_leaky_bar\n");
    for (a, b) in s.gain_design.iter().zip(&s.gain_leaky) {
        writeln!(csv, "{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}", a.current_ma, a.delta_p_bar, b.delta_p_bar, a.x_s_um, b.x_s_um, a.pilot_dp_bar, b.pilot_dp_bar).unwrap();
    }
    write("gain_curve.csv", &csv, &mut files)?;

    let mut csv = String::from("fraction,v_dead_m3,f_Hz,mag_bar_per_mA,phase_deg\n");
    for c in &s.bode {
        for (f, m, ph) in &c.response {
            writeln!(csv, "{},{:.6e},{:.6},{:.6e},{:.4}", c.fraction, c.v_dead, f, m, ph).unwrap();
        }
    }
    write("bode.csv", &csv, &mut files)?;

    let mut csv = String::from("fraction,f_Hz,model_mag,model_phase_deg,fit_mag,fit_phase_deg\n");
    for (c, fit) in s.bode.iter().zip(&s.fits) {
        let fitted: Vec<(f64, f64, f64)> = c.response.iter().map(|&(f, _, _)| {
            let h = fit.tf.eval(f);
            (f, h.norm(), h.arg().to_degrees())
        }).collect();
        for ((f, m, ph), (_, fm, fph)) in c.response.iter().zip(unwrap_phase(fitted)) {
            writeln!(csv, "{},{:.6},{:.6e},{:.4},{:.6e},{:.4}", c.fraction, f, m, ph, fm, fph).unwrap();
        }
    }
    write("eq30_fit.csv", &csv, &mut files)?;

    let path = out_dir.join("gain_curve.svg");
    plot_gain(&path, &s)?;
    files.push(path);

    let k0 = s.bode[0].gain_bar_per_ma;
    let series: Vec<Curve> = s
        .bode
        .iter()
        .map(|c| (format!("{:.0} % dead volume: {:.0} Hz", c.fraction * 100.0, c.bandwidth_hz), c.response.clone()))
        .collect();
    let path = out_dir.join("bode.svg");
    plot_bode(&path, "Blocked-port dp/i for connected dead volumes (cf. seed Fig. 12)", &series, k0)?;
    files.push(path);

    let c75 = &s.bode[3];
    let fitted: Vec<(f64, f64, f64)> = c75.response.iter().map(|&(f, _, _)| {
        let h = s.fit_75.tf.eval(f);
        (f, h.norm(), h.arg().to_degrees())
    }).collect();
    let path = out_dir.join("eq30_fit_75.svg");
    plot_bode(
        &path,
        "75 % dead volume: nonlinear model (linearised) vs eq. 30 (cf. seed Fig. 16)",
        &[("model".into(), c75.response.clone()), ("eq. 30 fit".into(), unwrap_phase(fitted))],
        c75.gain_bar_per_ma,
    )?;
    files.push(path);

    let mut json_s = s.clone();
    json_s.files = files.clone();
    let readme = markdown(&s);
    write("README.md", &readme, &mut files)?;
    let json = serde_json::to_string_pretty(&json_s).map_err(|e| e.to_string())?;
    write("summary.json", &json, &mut files)?;
    s.files = files;
    Ok(s)
}

/// The Markdown table of figures.
pub fn markdown(s: &Summary) -> String {
    let mut m = String::from("# Pressure servovalve (seed 000 §4): figures\n\n");
    m += "| requirement (seed §4.1) | model | file |\n|---|---|---|\n";
    writeln!(m, "| 210 bar for 10 mA | design {:.1} bar; leaky prototype {:.1} bar (seed: 150 bar) | `gain_curve.svg`, `gain_curve.csv` |", s.dp_10ma_design_bar, s.dp_10ma_leaky_bar).unwrap();
    writeln!(m, "| resolution 2 bar | {:.2} bar (spool static friction band at 5 mA) | |", s.resolution_bar).unwrap();
    writeln!(m, "| >= 6 L/min on open ports | {:.1} L/min at 10 mA (seed prototype: 22 L/min) | |", s.open_port_flow_lpm).unwrap();
    writeln!(m, "| internal leak close to 1 L/min | {:.2} L/min at null (seed prototype: 1.2 L/min) | |", s.internal_leak_lpm).unwrap();
    let bws: Vec<String> = s.bode.iter().map(|c| format!("{:.0} %: {:.1} Hz", c.fraction * 100.0, c.bandwidth_hz)).collect();
    writeln!(m, "| bandwidth > 20 Hz with dead volumes | {} | `bode.svg`, `bode.csv` |", bws.join("; ")).unwrap();
    writeln!(
        m,
        "\nOutlet-to-pilot leakage: feedback-piston clearance {:.1} um (design) vs {:.1} um (prototype), conductance {:.2e} vs {:.2e} m3/(s.Pa).\n",
        s.c_fb[0] * 1e6,
        s.c_fb[1] * 1e6,
        s.g_outlet_pilot[0],
        s.g_outlet_pilot[1]
    )
    .unwrap();
    writeln!(m, "## Eq. 30 fits (band {} Hz - {} Hz; error = |H_fit - H| / K; f1 = inf: the zero pair left the band, numerator 1)\n", FIT_BAND[0], FIT_BAND[1]).unwrap();
    m += "| dead volume | K [bar/mA] | f1 [Hz] | m1 | f2 [Hz] | m2 | f3 [Hz] | m3 | RMS error | max error |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (c, f) in s.bode.iter().zip(&s.fits) {
        writeln!(
            m,
            "| {:.0} % | {:.3} | {:.1} | {:.3} | {:.1} | {:.3} | {:.1} | {:.3} | {:.2} % | {:.2} % |",
            c.fraction * 100.0,
            f.tf.k,
            f.tf.f[0],
            f.tf.m[0],
            f.tf.f[1],
            f.tf.m[1],
            f.tf.f[2],
            f.tf.m[2],
            100.0 * f.rms_error,
            100.0 * f.max_error
        )
        .unwrap();
    }
    if !s.sine_checks.is_empty() {
        m += "\n## Linearisation vs nonlinear sine response (75 % dead volume)\n\n| f [Hz] | linear [bar/mA] | nonlinear, 0.02 mA [bar/mA] | linear phase [deg] | nonlinear phase, 0.02 mA [deg] | nonlinear, 1 mA [bar/mA] |\n|---|---|---|---|---|---|\n";
        for c in &s.sine_checks {
            writeln!(m, "| {:.0} | {:.3} | {:.3} | {:.1} | {:.1} | {:.3} |", c.f_hz, c.linear_mag, c.small_mag, c.linear_phase_deg, c.small_phase_deg, c.large_mag).unwrap();
        }
    }
    m += "\n## Modes of the linearisation at null (f_n [Hz] / damping ratio)\n\n";
    for c in &s.bode {
        let modes: Vec<String> = c.modes.iter().map(|(f, z)| format!("{f:.1}/{z:.3}")).collect();
        writeln!(m, "- {:.0} %: {}", c.fraction * 100.0, modes.join(", ")).unwrap();
    }
    m += "\nFigures: `gain_curve.svg` (cf. seed §4.2), `bode.svg` (cf. Fig. 12), `eq30_fit_75.svg` (cf. Fig. 16). Method: docs/pressure-valve.md.\n";
    m
}
