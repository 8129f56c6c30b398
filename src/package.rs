//! Packaging: writes the FMU archives, FMI 2.0 and FMI 3.0 (modelDescription.xml, the
//! shared library, documentation and preset parameter files).

use crate::fmi::state_machine::Standard;
use crate::fmi::{model_description, model_description3};
use crate::joints::registry::{self, JointVisitor};
use crate::joints::JointDescriptor;
use crate::variables::{Causality, ValueType, Variability};
use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

/// The cdylib next to the running executable (cargo puts both in target/<profile>/).
pub fn default_library() -> Option<PathBuf> {
    let exe = std::env::current_exe().ok()?;
    Some(exe.parent()?.join("libwaterjoint.so"))
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A preset of joint `D` as an SSP parameter set (.ssv), which OMSimulator and other SSP
/// tools read: the supply and the parameters the joint puts in its preset files.
pub fn preset_ssv<D: JointDescriptor>(name: &str) -> Option<String> {
    let model = D::preset(name)?;
    Some(ssv::<D>(name, &model, D::in_preset_file))
}

/// The supply and the parameters `element` picks, by FMU name.
fn ssv<M: JointDescriptor>(name: &str, model: &M, element: impl Fn(&str) -> bool) -> String {
    let entries: Vec<(String, f64, &str)> = M::table()
        .iter()
        .filter(|v| v.name == "p_S" || v.name == "p_T" || element(&v.name))
        .map(|v| (v.name.clone(), v.number(model).expect("a Real parameter or input"), v.unit))
        .collect();
    crate::ssv::write(name, &entries)
}

/// The variables as HTML table rows.
fn variable_rows<M: JointDescriptor>() -> String {
    let mut rows = String::new();
    for v in M::table().iter() {
        let causality = match v.causality {
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Parameter => "parameter",
        };
        let variability = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        };
        let start = match (v.value_type(), v.start) {
            (ValueType::Boolean, Some(s)) => (if s != 0.0 { "true" } else { "false" }).to_string(),
            (ValueType::Integer, Some(s)) => format!("{}", s as i64),
            (_, Some(s)) => format!("{s:e}"),
            (_, None) => String::new(),
        };
        rows += &format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality}</td><td>{variability}</td><td>{}</td><td>{start}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.vr,
            escape(v.unit),
            escape(&v.description)
        );
    }
    rows
}

/// Joint `M`'s documentation/index.html: its identifier as the title, the body its descriptor writes.
fn documentation<M: JointDescriptor>() -> String {
    let id = M::IDENTIFIER;
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id} FMU</title>\n\
         <style>body{{font-family:sans-serif;max-width:70em;margin:auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 6px;text-align:left}}pre{{background:#f4f4f4;padding:8px}}</style></head>\n\
         <body>\n<h1>{id}</h1>\n{}</body></html>\n",
        M::documentation(&variable_rows::<M>(), &preset_items::<M>())
    )
}

/// The presets as HTML list items: what each changes from the first.
fn preset_items<M: JointDescriptor>() -> String {
    let mut presets = String::new();
    let base = M::preset(M::PRESETS[0]).expect("default preset");
    for name in M::PRESETS {
        let model = M::preset(name).expect("listed preset");
        let mut diffs = vec![];
        for v in M::table().iter() {
            if let (Some(a), Some(b)) = (v.number(&model), v.number(&base)) {
                if a != b {
                    diffs.push(format!("{} = {a:e}", v.name));
                }
            }
        }
        let what = if diffs.is_empty() { "the defaults".to_string() } else { diffs.join(", ") };
        presets += &format!("<li><code>{name}</code> (<code>resources/{name}.ssv</code>): {}</li>\n", escape(&what));
    }
    presets
}

/// Joint `D`'s FMU of `standard`: modelDescription, documentation and preset files around
/// the shared library at `library` (one library serves both standards), written to `out`;
/// its size in bytes.
pub fn write_fmu<D: JointDescriptor>(library: &Path, out: &Path, standard: Standard) -> Result<u64, String> {
    let presets = D::PRESETS.iter().map(|name| (format!("{name}.ssv"), preset_ssv::<D>(name).expect("listed preset"))).collect();
    let (description, binaries) = match standard {
        Standard::Fmi2 => (model_description::xml_of::<D>(), "linux64"),
        Standard::Fmi3 => (model_description3::xml3_of::<D>(), "x86_64-linux"),
    };
    let binary = format!("binaries/{binaries}/{}.so", D::IDENTIFIER);
    write_archive(library, out, description, &binary, documentation::<D>(), presets)
}

/// Joint `D`'s FMI 2.0 FMU starting at `model` (a calibration's values): its
/// modelDescription's start values and GUID are `model`'s, and resources/calibration.ssv
/// holds the values the library applies when it is instantiated with that GUID; the size in bytes.
pub fn write_calibrated_fmu<D: JointDescriptor>(library: &Path, out: &Path, model: &D, name: &str) -> Result<u64, String> {
    let base = D::default();
    let changed: Vec<(String, f64, &str)> = D::table()
        .iter()
        .filter_map(|v| {
            let (value, default) = (v.number(model)?, v.number(&base)?);
            (v.start.is_some() && value != default).then(|| (v.name.clone(), value, v.unit))
        })
        .collect();
    let mut presets: Vec<(String, String)> = D::PRESETS.iter().map(|p| (format!("{p}.ssv"), preset_ssv::<D>(p).expect("listed preset"))).collect();
    presets.push((crate::ssv::CALIBRATION_FILE.to_string(), crate::ssv::write(name, &changed)));
    let binary = format!("binaries/linux64/{}.so", D::IDENTIFIER);
    write_archive(library, out, model_description::xml_starting_at(model).0, &binary, documentation::<D>(), presets)
}

/// Every registered joint's FMU identifier, in registry order (the default joint's first).
pub fn identifiers() -> Vec<&'static str> {
    struct Identifiers(Vec<&'static str>);
    impl JointVisitor for Identifiers {
        type Answer = ();
        fn visit<D: JointDescriptor>(&mut self) -> Option<()> {
            self.0.push(D::IDENTIFIER);
            None
        }
    }
    let mut all = Identifiers(vec![]);
    registry::for_each(&mut all);
    all.0
}

/// Writes every registered joint's FMUs, FMI 2.0 and FMI 3.0, at the paths `out_of` gives
/// them; the paths and sizes written. Stops at the first failure.
pub fn write_all(library: &Path, out_of: impl Fn(&'static str, Standard) -> PathBuf) -> Result<Vec<(PathBuf, u64)>, String> {
    struct Write<'a, F> {
        library: &'a Path,
        out_of: F,
        written: Vec<(PathBuf, u64)>,
    }
    impl<F: Fn(&'static str, Standard) -> PathBuf> JointVisitor for Write<'_, F> {
        type Answer = String;
        fn visit<D: JointDescriptor>(&mut self) -> Option<String> {
            for standard in [Standard::Fmi2, Standard::Fmi3] {
                let out = (self.out_of)(D::IDENTIFIER, standard);
                match write_fmu::<D>(self.library, &out, standard) {
                    Ok(size) => self.written.push((out, size)),
                    Err(e) => return Some(e),
                }
            }
            None
        }
    }
    let mut write = Write { library, out_of, written: vec![] };
    match registry::find(&mut write) {
        Some(e) => Err(e),
        None => Ok(write.written),
    }
}

/// The archive: `description`, the library at `binary_path`, `documentation` and the
/// `resources` files (name, text).
fn write_archive(library: &Path, out: &Path, description: String, binary_path: &str, documentation: String, resources: Vec<(String, String)>) -> Result<u64, String> {
    let binary = std::fs::read(library).map_err(|e| format!("cannot read {}: {e} (run cargo build --release first)", library.display()))?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file = crate::atomic_file::AtomicFile::create(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("modelDescription.xml".into(), description.into_bytes()),
        (binary_path.to_string(), binary),
        ("documentation/index.html".into(), documentation.into_bytes()),
    ];
    for (name, text) in resources {
        entries.push((format!("resources/{name}"), text.into_bytes()));
    }
    for (name, data) in entries {
        zip.start_file(name.as_str(), options).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&data).map_err(|e| format!("zip {name}: {e}"))?;
    }
    let mut file = zip.finish().map_err(|e| format!("cannot finish {}: {e}", out.display()))?;
    let size = file.stream_position().map_err(|e| e.to_string())?;
    file.commit().map_err(|e| format!("cannot write {}: {e} ({} is left as it was)", out.display(), out.display()))?;
    Ok(size)
}
