//! The diagnosis report plots each signal in the unit its recording gives it in (the
//! header's brackets or `--column`'s), and labels it so: a recording in deg is plotted in
//! deg, not in rad; one in mm in mm; a gauge pressure as the gauge reads it.

use std::path::Path;
use std::process::Command;

const PSI: f64 = 6894.757293168361;
const AMBIENT: f64 = 101_325.0;

fn waterjoint(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_waterjoint")).args(args).output().expect("run waterjoint");
    assert!(out.status.success(), "waterjoint {}: {}", args.join(" "), String::from_utf8_lossy(&out.stderr));
}

/// The SI recording `from` with some columns given in other units: (column, its new
/// header, SI value to reading). Returns each rewritten column's readings.
fn rewrite(from: &Path, to: &Path, columns: &[(&str, &str, fn(f64) -> f64)]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(from).unwrap();
    let mut lines = text.lines();
    let mut header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let index: Vec<usize> = columns.iter().map(|(name, ..)| header.iter().position(|h| h == name).expect("column recorded")).collect();
    for (&i, (_, new, _)) in index.iter().zip(columns) {
        header[i] = new.to_string();
    }
    let mut out = header.join(",") + "\n";
    let mut readings = vec![vec![]; columns.len()];
    for line in lines {
        let mut cells: Vec<String> = line.split(',').map(String::from).collect();
        for (k, (&i, (.., convert))) in index.iter().zip(columns).enumerate() {
            let reading = convert(cells[i].parse().unwrap());
            readings[k].push(reading);
            cells[i] = format!("{reading:e}");
        }
        out += &(cells.join(",") + "\n");
    }
    std::fs::write(to, out).unwrap();
    readings
}

/// Column `name` of a recording.
fn column(path: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let i = lines.next().unwrap().split(',').position(|h| h == name).expect("column recorded");
    lines.map(|line| line.split(',').nth(i).unwrap().parse().unwrap()).collect()
}

/// The panels of a report figure: each panel's title and its y-axis tick values.
fn panels(svg: &Path) -> Vec<(String, Vec<f64>)> {
    let svg = std::fs::read_to_string(svg).unwrap();
    let mut panels: Vec<(String, Vec<f64>)> = vec![];
    for element in svg.split("<text ").skip(1) {
        let (attributes, rest) = element.split_once('>').unwrap();
        let text = rest.split("</text>").next().unwrap().trim();
        if text.contains("]: ") {
            panels.push((text.to_string(), vec![]));
        } else if attributes.contains("text-anchor=\"end\"") {
            panels.last_mut().expect("a title before the ticks").1.push(text.parse().expect("a tick value"));
        }
    }
    panels
}

/// The panel of `signal` is titled in `unit`, and its axis spans the readings (in that unit).
fn assert_plotted_in(panels: &[(String, Vec<f64>)], signal: &str, unit: &str, readings: &[f64]) {
    let title = format!("{signal} [{unit}]: ");
    let (_, ticks) = panels.iter().find(|(t, _)| t.starts_with(&title)).unwrap_or_else(|| panic!("no panel titled '{title}...' in {:?}", panels.iter().map(|p| &p.0).collect::<Vec<_>>()));
    let (lo, hi) = readings.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let (t_lo, t_hi) = ticks.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let range = hi - lo;
    assert!(range > 0.0, "{signal} does not vary");
    assert!(t_hi - t_lo >= 0.5 * range, "{signal}: axis ticks {ticks:?} span less than half the readings' range [{lo}, {hi}] {unit}");
    assert!(t_lo >= lo - range && t_hi <= hi + range, "{signal}: axis ticks {ticks:?} lie outside the readings' range [{lo}, {hi}] {unit}");
}

#[test]
fn a_rotary_recording_in_deg_and_barg_is_plotted_in_deg_and_barg() {
    let dir = tempfile::tempdir().unwrap();
    let (si, given, report) = (dir.path().join("si.csv"), dir.path().join("deg.csv"), dir.path().join("report"));
    waterjoint(&["record", "--preset", "maestro_water", "--duration", "4", "--seed", "7", "--out", si.to_str().unwrap()]);
    let readings = rewrite(&si, &given, &[("theta", "theta[deg]", f64::to_degrees), ("p_A", "p_A[barg]", |p| (p - AMBIENT) * 1e-5)]);
    waterjoint(&["diagnose", given.to_str().unwrap(), "--report", report.to_str().unwrap()]);
    let signals = panels(&report.join("signals.svg"));
    assert_plotted_in(&signals, "theta", "deg", &readings[0]);
    assert_plotted_in(&signals, "p_A", "barg", &readings[1]);
    // a column without a unit keeps the default: pressures in bar (absolute)
    assert!(signals.iter().any(|(t, _)| t.starts_with("p_B [bar]: ")));
    let errors = panels(&report.join("before_after.svg"));
    assert!(errors.iter().any(|(t, _)| t.starts_with("theta [deg]: ")), "{errors:?}");
    assert!(std::fs::read_to_string(report.join("index.html")).unwrap().contains("signals.svg"));
}

#[test]
fn an_si_rotary_recording_is_plotted_in_rad_and_bar() {
    let dir = tempfile::tempdir().unwrap();
    let (si, report) = (dir.path().join("si.csv"), dir.path().join("report"));
    waterjoint(&["record", "--preset", "maestro_water", "--duration", "4", "--seed", "7", "--out", si.to_str().unwrap()]);
    waterjoint(&["diagnose", si.to_str().unwrap(), "--report", report.to_str().unwrap()]);
    let signals = panels(&report.join("signals.svg"));
    assert_plotted_in(&signals, "theta", "rad", &column(&si, "theta"));
    assert!(signals.iter().any(|(t, _)| t.starts_with("p_A [bar]: ")));
}

#[test]
fn a_linear_recording_in_mm_and_psi_is_plotted_in_mm_and_psi() {
    let dir = tempfile::tempdir().unwrap();
    let (si, given, report) = (dir.path().join("si.csv"), dir.path().join("mm.csv"), dir.path().join("report"));
    waterjoint(&["record", "--preset", "cea_linear_with_passive", "--duration", "4", "--seed", "7", "--out", si.to_str().unwrap()]);
    // the length's unit from the --column flag, the pressure's from the header
    let readings = rewrite(&si, &given, &[("x", "Weg", |x| x * 1e3), ("p_B", "p_B[psi]", |p| p / PSI)]);
    waterjoint(&["diagnose", given.to_str().unwrap(), "--preset", "cea_linear_with_passive", "--column", "x=Weg[mm]", "--report", report.to_str().unwrap()]);
    let signals = panels(&report.join("signals.svg"));
    assert_plotted_in(&signals, "x", "mm", &readings[0]);
    assert_plotted_in(&signals, "p_B", "psi", &readings[1]);
}
