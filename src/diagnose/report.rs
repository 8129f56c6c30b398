//! The one report writer: a Markdown page with SVG figures, written as report.md and
//! index.html. Each bench says what its page holds.

use super::recording_reader::{Conversion, RecordingKind, ReadOptions};
use crate::table::InputError;
use plotters::prelude::*;
use std::path::Path;

/// Every file a report (of either kind) writes: a report directory holding anything else
/// is not replaced.
pub const REPORT_FILES: &[&str] = &["index.html", "report.md", "signals.svg", "residuals.svg", "before_after.svg", "gain.svg"];

/// A signal's unit on the plots, as its recording gives it (header brackets or `--column`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlotUnit {
    pub signal: String,
    pub unit: String,
    /// From the unit's readings to the SI, absolute values the diagnosis works in.
    pub to_si: Conversion,
}

impl PlotUnit {
    /// The units `kind`'s recording at `path` gives its signals in.
    pub fn of_recording(kind: RecordingKind, path: &Path, options: &ReadOptions) -> Result<Vec<PlotUnit>, InputError> {
        Ok(kind.units_given(path, options)?.into_iter().map(|(signal, unit, to_si)| PlotUnit { signal, unit, to_si }).collect())
    }

    /// An SI, absolute value as a reading in this unit.
    pub fn reading(&self, si: f64) -> f64 {
        (si - self.to_si.offset) / self.to_si.scale
    }
}

fn plot_error(e: impl std::fmt::Display) -> String {
    format!("plot: {e}")
}

/// Stacked panels of (label, series) over time, with shaded spans and an optional vertical marker.
pub struct Panel<'a> {
    pub title: String,
    pub series: Vec<(&'a str, RGBColor, Vec<(f64, f64)>)>,
    pub spans: Vec<(f64, f64)>,
    pub hlines: Vec<f64>,
}

/// A figure of stacked panels over `x_desc` (time unless told), with an optional vertical marker.
pub struct Figure<'a> {
    pub file: &'static str,
    pub panels: Vec<Panel<'a>>,
    pub marker: Option<f64>,
    pub x_desc: &'static str,
}

fn draw(path: &Path, panels: &[Panel], marker: Option<f64>, x_desc: &str) -> Result<(), String> {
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

pub const MEASURED: RGBColor = RGBColor(150, 150, 150);
pub const BASELINE: RGBColor = RGBColor(200, 40, 40);
pub const AUGMENTED: RGBColor = RGBColor(30, 80, 200);

/// Every 4th sample is enough for a readable plot and keeps the SVGs small.
pub fn thin(time: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    time.iter().zip(values).step_by(4).map(|(&t, &v)| (t, v)).collect()
}

/// Writes `figures` and the page `md` (which links them) into `dir`.
pub fn write(dir: &Path, md: &str, figures: &[Figure]) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for f in figures {
        draw(&dir.join(f.file), &f.panels, f.marker, f.x_desc)?;
    }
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

