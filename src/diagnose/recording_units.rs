//! A data logger's file as it comes: units in the header (`theta[deg]`, `p_A[barg]`),
//! gauge pressures and the logger's own column names, turned into the names and the SI,
//! absolute values the recording checks and the diagnosis take.

/// Standard atmosphere [Pa], added to gauge readings unless told otherwise.
pub const DEFAULT_AMBIENT: f64 = 101_325.0;

/// How to read a logger's recording (`diagnose --gauge --ambient --column`).
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// Pressure columns not marked gauge or absolute by their unit are gauge.
    pub gauge: bool,
    /// Ambient pressure added to gauge readings [Pa].
    pub ambient: f64,
    /// `TARGET=SOURCE[unit]`: the header's column SOURCE is the recording's TARGET.
    pub columns: Vec<String>,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions { gauge: false, ambient: DEFAULT_AMBIENT, columns: Vec::new() }
    }
}

/// Raw to SI: `raw * scale + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conversion {
    pub scale: f64,
    pub offset: f64,
}

impl Conversion {
    const SI: Conversion = Conversion { scale: 1.0, offset: 0.0 };

    pub fn apply(self, raw: f64) -> f64 {
        raw * self.scale + self.offset
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Dimension {
    Time,
    Command,
    Angle,
    AngularSpeed,
    Pressure,
    Torque,
    Current,
    Length,
    Speed,
    Force,
    /// A motor's speed as logged, in rpm.
    MotorSpeed,
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// Each dimension's units and their factors to the SI unit the diagnosis uses (the
/// current's is mA, the command's normalised).
type Units = &'static [(&'static str, f64)];

const UNITS: &[(Dimension, &str, Units)] = &[
    (Dimension::Time, "a time", &[("s", 1.0), ("ms", 1e-3), ("us", 1e-6)]),
    (Dimension::Command, "a normalised command", &[("1", 1.0), ("%", 1e-2)]),
    (Dimension::Angle, "an angle", &[("rad", 1.0), ("deg", DEG)]),
    (Dimension::AngularSpeed, "an angular speed", &[("rad/s", 1.0), ("deg/s", DEG), ("rpm", 2.0 * std::f64::consts::PI / 60.0)]),
    (Dimension::Pressure, "a pressure", &[("Pa", 1.0), ("kPa", 1e3), ("MPa", 1e6), ("mbar", 1e2), ("bar", 1e5), ("psi", 6894.757293168361)]),
    (Dimension::Torque, "a torque", &[("N.m", 1.0), ("Nm", 1.0), ("kN.m", 1e3), ("kNm", 1e3)]),
    (Dimension::Current, "a current", &[("mA", 1.0), ("A", 1e3)]),
    (Dimension::Length, "a length", &[("m", 1.0), ("mm", 1e-3), ("cm", 1e-2)]),
    (Dimension::Speed, "a speed", &[("m/s", 1.0), ("mm/s", 1e-3)]),
    (Dimension::Force, "a force", &[("N", 1.0), ("kN", 1e3), ("daN", 10.0)]),
    (Dimension::MotorSpeed, "a motor speed", &[("rpm", 1.0), ("1/min", 1.0)]),
];

fn dimension(column: &str) -> Dimension {
    match column {
        "time" => Dimension::Time,
        "u" => Dimension::Command,
        "theta" => Dimension::Angle,
        "omega" => Dimension::AngularSpeed,
        "tau_ext" => Dimension::Torque,
        "i" => Dimension::Current,
        "x" | "x_in" => Dimension::Length,
        "v" | "v_in" => Dimension::Speed,
        "F_ext" => Dimension::Force,
        "theta_in" => Dimension::Angle,
        "omega_in" => Dimension::AngularSpeed,
        "n" => Dimension::MotorSpeed,
        _ => Dimension::Pressure,
    }
}

fn units_of(d: Dimension) -> (&'static str, Units) {
    UNITS.iter().find(|(dim, ..)| *dim == d).map(|(_, what, units)| (*what, *units)).expect("every dimension has units")
}

/// `name[unit]` into its name and unit (None without brackets).
fn split_unit(raw: &str) -> (&str, Option<&str>) {
    match raw.strip_suffix(']').and_then(|r| r.split_once('[')) {
        Some((name, unit)) => (name.trim(), Some(unit.trim())),
        None => (raw.trim(), None),
    }
}

/// A pressure unit with its gauge mark: `barg`/`bar(g)` gauge, `bara`/`bar(a)` absolute.
fn pressure_unit(unit: &str) -> Option<(f64, Option<bool>)> {
    let (_, units) = units_of(Dimension::Pressure);
    let factor = |u: &str| units.iter().find(|(name, _)| *name == u).map(|(_, f)| *f);
    if let Some(f) = factor(unit) {
        return Some((f, None));
    }
    [("(g)", true), ("g", true), ("(a)", false), ("a", false)]
        .into_iter()
        .find_map(|(mark, gauge)| unit.strip_suffix(mark).and_then(factor).map(|f| (f, Some(gauge))))
}

/// The conversion of column `name` given in `unit` (None: SI, absolute unless `--gauge`).
fn conversion(name: &str, unit: Option<&str>, options: &ReadOptions) -> Result<Conversion, String> {
    let d = dimension(name);
    let (what, units) = units_of(d);
    let gauge_offset = |gauge: Option<bool>| if gauge.unwrap_or(options.gauge) { options.ambient } else { 0.0 };
    let Some(unit) = unit else {
        return Ok(Conversion { scale: 1.0, offset: if d == Dimension::Pressure { gauge_offset(None) } else { 0.0 } });
    };
    let found = if d == Dimension::Pressure {
        pressure_unit(unit).map(|(scale, gauge)| Conversion { scale, offset: gauge_offset(gauge) })
    } else {
        units.iter().find(|(u, _)| *u == unit).map(|&(_, scale)| Conversion { scale, offset: 0.0 })
    };
    found.ok_or_else(|| {
        let accepted: Vec<&str> = units.iter().map(|(u, _)| *u).collect();
        let gauge_note = if d == Dimension::Pressure { " (a suffix g or (g) marks gauge, a or (a) absolute)" } else { "" };
        let other = UNITS.iter().find(|(dim, _, us)| *dim != d && (us.iter().any(|(u, _)| *u == unit) || (*dim == Dimension::Pressure && pressure_unit(unit).is_some())));
        let problem = match other {
            Some((_, other_what, _)) => format!("'{unit}' is {other_what} unit, but {name} is {what}"),
            None => format!("unknown unit '{unit}'"),
        };
        format!("{problem}; {name} accepts {}{gauge_note}", accepted.join(", "))
    })
}

/// The expected name of each header column and the unit it is given in (the header's
/// brackets or `--column`'s; None: SI), `--column` applied. Err: 1-based column (0: the
/// header as a whole) and message.
fn declared<'a>(header: &[&'a str], known: &[&str], options: &'a ReadOptions) -> Result<Vec<(&'a str, Option<&'a str>)>, (usize, String)> {
    // (target, source name, its unit, the flag as given), one per --column.
    let mut map: Vec<(&str, &str, Option<&str>, &str)> = Vec::new();
    for text in &options.columns {
        let (target, source) = text.split_once('=').ok_or_else(|| (0, format!("--column '{text}': expected TARGET=SOURCE")))?;
        let (target, (source, unit)) = (target.trim(), split_unit(source));
        if !known.contains(&target) {
            return Err((0, format!("--column '{text}': unknown target '{target}'; the targets are {}", known.join(", "))));
        }
        if let Some(other) = map.iter().find(|m| m.0 == target) {
            return Err((0, format!("--column '{text}': {target} is already mapped by --column '{}'", other.3)));
        }
        if let Some(other) = map.iter().find(|m| m.1 == source) {
            return Err((0, format!("--column '{text}': column '{source}' is already mapped by --column '{}'", other.3)));
        }
        if !header.iter().any(|raw| split_unit(raw).0 == source) {
            return Err((0, format!("--column '{text}': no column '{source}' in the header ({})", header.join(","))));
        }
        map.push((target, source, unit, text));
    }
    header
        .iter()
        .enumerate()
        .map(|(i, raw)| {
            let (base, header_unit) = split_unit(raw);
            match map.iter().find(|m| m.1 == base) {
                Some(&(_, _, Some(flag_unit), text)) if header_unit.is_some_and(|u| u != flag_unit) => {
                    Err((i + 1, format!("--column '{text}' gives the unit '{flag_unit}', the header '{raw}': they must agree")))
                }
                Some(&(target, _, flag_unit, _)) => Ok((target, flag_unit.or(header_unit))),
                None => Ok((base, header_unit)),
            }
        })
        .collect()
}

/// Each header column's expected name, the unit it is given in and its conversion to SI,
/// absolute: the header's brackets and `--column` applied. Columns not in `known` keep
/// their name and are left for the table's own checks. Err: 1-based column (0: the header
/// as a whole) and message.
fn columns<'a>(header: &[&'a str], known: &[&str], options: &'a ReadOptions) -> Result<Vec<(&'a str, Option<&'a str>, Conversion)>, (usize, String)> {
    let declared = declared(header, known, options)?;
    let convert = |(i, (name, unit)): (usize, (&'a str, Option<&'a str>))| {
        let c = if known.contains(&name) { conversion(name, unit, options).map_err(|m| (i + 1, format!("column '{}': {m}", header[i])))? } else { Conversion::SI };
        Ok((name, unit, c))
    };
    declared.into_iter().enumerate().map(convert).collect()
}

/// The expected name of each header column and its conversion to SI, absolute (see [`columns`]).
pub(crate) fn resolve(header: &[&str], known: &[&str], options: &ReadOptions) -> Result<(Vec<String>, Vec<Conversion>), (usize, String)> {
    Ok(columns(header, known, options)?.into_iter().map(|(name, _, c)| (name.to_string(), c)).unzip())
}

/// The known columns the header gives in a unit of their own (brackets or `--column`), by
/// expected name, with that unit and its conversion to SI: what a report plots them in.
pub(super) fn units_given(header: &[&str], known: &[&str], options: &ReadOptions) -> Result<Vec<(String, String, Conversion)>, (usize, String)> {
    let given = columns(header, known, options)?.into_iter().filter(|(name, ..)| known.contains(name));
    Ok(given.filter_map(|(name, unit, c)| Some((name.to_string(), unit?.to_string(), c))).collect())
}

/// The expected names of a header's columns, leniently (for telling the kind of a
/// recording; [`resolve`] then refuses what is wrong).
pub(super) fn expected_names(header: &[&str], options: &ReadOptions) -> Vec<String> {
    header
        .iter()
        .map(|raw| {
            let base = split_unit(raw).0;
            let mapped = options.columns.iter().filter_map(|c| c.split_once('=')).find(|(_, s)| split_unit(s).0 == base);
            mapped.map_or(base, |(target, _)| target.trim()).to_string()
        })
        .collect()
}
