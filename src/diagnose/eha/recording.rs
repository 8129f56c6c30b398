//! An EHA bench recording as its logger writes it: units in the header (`x[mm]`,
//! `p_A[barg]`), gauge pressures, extra columns read and left alone; and its moves, found
//! from the position reference (the README's nominal times are not those of the runs).

use std::path::Path;

/// The signals the bench uses, in SI (pressures absolute), sampled at `time`.
#[derive(Debug, Clone)]
pub struct EhaRecording {
    pub name: String,
    pub time: Vec<f64>,
    pub x_ref: Vec<f64>,
    pub x: Vec<f64>,
    pub p_a: Vec<f64>,
    pub p_b: Vec<f64>,
    /// Motor speed as logged [rpm].
    pub n: Vec<f64>,
    pub u: Vec<f64>,
    pub p_amb: f64,
}

/// The columns the bench reads, by name, with the units each may come in and their factor
/// and offset to SI; `ambient` marks a gauge unit.
struct Column {
    name: &'static str,
    units: &'static [(&'static str, f64, bool)],
}

const COLUMNS: [Column; 7] = [
    Column { name: "time", units: &[("s", 1.0, false)] },
    Column { name: "x_ref", units: &[("mm", 1e-3, false), ("m", 1.0, false)] },
    Column { name: "x", units: &[("mm", 1e-3, false), ("m", 1.0, false)] },
    Column { name: "p_A", units: &[("barg", 1e5, true), ("bar", 1e5, false), ("Pa", 1.0, false)] },
    Column { name: "p_B", units: &[("barg", 1e5, true), ("bar", 1e5, false), ("Pa", 1.0, false)] },
    Column { name: "n", units: &[("rpm", 1.0, false)] },
    Column { name: "u", units: &[("", 1.0, false), ("1", 1.0, false)] },
];

fn split_header(field: &str) -> (&str, &str) {
    match field.trim().split_once('[') {
        Some((name, unit)) => (name.trim(), unit.trim_end_matches(']').trim()),
        None => (field.trim(), ""),
    }
}

impl EhaRecording {
    /// Reads `path`; gauge units are taken against `p_amb`.
    pub fn read(path: &Path, p_amb: f64) -> Result<EhaRecording, String> {
        let shown = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header: Vec<(&str, &str)> = lines.next().ok_or_else(|| format!("{shown}: empty file"))?.split(',').map(split_header).collect();
        let mut picks = Vec::with_capacity(COLUMNS.len());
        for col in &COLUMNS {
            let index = header.iter().position(|(name, _)| *name == col.name).ok_or_else(|| {
                format!("{shown}: no column {}; an EHA bench recording has time[s], x_ref[mm], x[mm], p_A[barg], p_B[barg], n[rpm], u", col.name)
            })?;
            let unit = header[index].1;
            let &(_, factor, gauge) = col.units.iter().find(|(u, _, _)| *u == unit).ok_or_else(|| {
                let known: Vec<&str> = col.units.iter().map(|(u, _, _)| *u).collect();
                format!("{shown}: column {} in unit '{unit}'; known units: {}", col.name, known.join(", "))
            })?;
            picks.push((index, factor, if gauge { p_amb } else { 0.0 }));
        }
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); COLUMNS.len()];
        for (row, line) in lines.enumerate() {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != header.len() {
                return Err(format!("{shown}: row {} has {} fields, the header {}", row + 2, fields.len(), header.len()));
            }
            for (values, &(index, factor, offset)) in columns.iter_mut().zip(&picks) {
                let value: f64 = fields[index].trim().parse().map_err(|_| format!("{shown}: row {}: '{}' is not a number", row + 2, fields[index]))?;
                if !value.is_finite() {
                    return Err(format!("{shown}: row {}: {} is not finite", row + 2, fields[index]));
                }
                values.push(value * factor + offset);
            }
        }
        let [time, x_ref, x, p_a, p_b, n, u]: [Vec<f64>; 7] = columns.try_into().expect("seven columns");
        if time.len() < 1000 {
            return Err(format!("{shown}: {} rows; a run needs at least 1 s at 1 kHz", time.len()));
        }
        if let Some(k) = time.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(format!("{shown}: time does not increase at row {}", k + 3));
        }
        let name = path.file_stem().map_or_else(|| shown.to_string(), |s| s.to_string_lossy().into_owned());
        Ok(EhaRecording { name, time, x_ref, x, p_a, p_b, n, u, p_amb })
    }

    /// Sample interval (the logger's is constant).
    pub fn dt(&self) -> f64 {
        (self.time[self.time.len() - 1] - self.time[0]) / (self.time.len() - 1) as f64
    }

    /// The moves as runs of samples where the reference changes (a pause over 50 ms ends a
    /// run): ramp 1, return 1, ramp 2, return 2, as sample ranges [start, end].
    pub fn reference_runs(&self) -> Vec<(usize, usize)> {
        let gap = (0.05 / self.dt()).round() as usize;
        let mut runs: Vec<(usize, usize)> = vec![];
        for k in 1..self.x_ref.len() {
            if self.x_ref[k] != self.x_ref[k - 1] {
                match runs.last_mut() {
                    Some(last) if k - last.1 <= gap => last.1 = k,
                    _ => runs.push((k - 1, k)),
                }
            }
        }
        runs
    }

    /// The fitted part (first move: from the first ramp to the start of the second) and the
    /// held-out part (second move: from the start of the second ramp to 0.5 s after the
    /// reference is back, the piston lagging it), as sample ranges [start, end).
    pub fn parts(&self) -> Result<Parts, String> {
        let runs = self.reference_runs();
        if runs.len() != 4 {
            return Err(format!("{}: the position reference makes {} moves; an EHA bench run has 4 (ramp, return, ramp, return)", self.name, runs.len()));
        }
        let settle = (0.5 / self.dt()).round() as usize;
        let end = (runs[3].1 + settle).min(self.time.len());
        Ok(Parts { first: (runs[0].0, runs[2].0), held_out: (runs[2].0, end) })
    }
}

/// Sample ranges [start, end) of a run's fitted and held-out parts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parts {
    pub first: (usize, usize),
    pub held_out: (usize, usize),
}
