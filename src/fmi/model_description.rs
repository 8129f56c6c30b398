//! modelDescription.xml, generated from the model's variables table, and the GUID
//! derived from it (so a change of any variable changes the GUID).

use super::continuous_states::{DERIVATIVE_VR_BASE, STATE_VR_BASE};
use super::logging::LOG_CATEGORIES;
use super::variables::guid_of;
use crate::joints::continuous::{dependencies, AsContinuous};
use crate::joints::registry::{self, JointVisitor};
use crate::joints::JointDescriptor;
use crate::variables::{has_unit, Causality, ValueType, Variability, Variable, UNITS};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use std::io::Cursor;

const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// The default (first registered) joint's model description with its GUID.
pub fn xml() -> String {
    struct First;
    impl JointVisitor for First {
        type Answer = String;
        fn visit<D: JointDescriptor>(&mut self) -> Option<String> {
            Some(xml_of::<D>())
        }
    }
    registry::find(&mut First).expect("a registered joint")
}

/// The default (first registered) joint's GUID.
pub fn guid() -> &'static str {
    struct First;
    impl JointVisitor for First {
        type Answer = &'static str;
        fn visit<D: JointDescriptor>(&mut self) -> Option<&'static str> {
            Some(guid_of::<D>())
        }
    }
    registry::find(&mut First).expect("a registered joint")
}

/// Model `M`'s description with its GUID.
pub fn xml_of<M: JointDescriptor>() -> String {
    write_description::<M>(M::table(), guid_of::<M>())
}

/// The variables of `model` with its values as their start values: a calibrated FMU's.
pub fn variables_starting_at<M: JointDescriptor>(model: &M) -> Vec<Variable<M, M::Outputs>> {
    M::variables()
        .into_iter()
        .map(|mut v| {
            if v.start.is_some() {
                v.start = v.number(model).or(v.start);
            }
            v
        })
        .collect()
}

/// The description of an FMU that starts at `model`'s values, with its GUID.
pub fn xml_starting_at<M: JointDescriptor>(model: &M) -> (String, String) {
    let vars = variables_starting_at(model);
    let guid = guid_for::<M>(&vars);
    (write_description::<M>(&vars, &guid), guid)
}

/// The GUID of a variables table: a hash of its description.
pub fn guid_for<M: JointDescriptor>(vars: &[Variable<M, M::Outputs>]) -> String {
    hash_guid(&write_description::<M>(vars, GUID_PLACEHOLDER))
}

pub(super) fn number(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-3 || v.abs() >= 1e7) { format!("{v:e}") } else { format!("{v}") }
}

pub(super) fn element(name: &str, attrs: &[(&str, String)]) -> BytesStart<'static> {
    let mut e = BytesStart::new(name.to_string());
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    e
}

/// UnitDefinitions: the units the variables and the continuous states use (both standards).
pub(super) fn unit_definitions<M: JointDescriptor>(vars: &[Variable<M, M::Outputs>]) -> Vec<Event<'static>> {
    let layout = <M::Running as AsContinuous>::LAYOUT;
    let mut events = vec![Event::Start(element("UnitDefinitions", &[]))];
    let used = |name: &str| vars.iter().any(|v| v.unit == name) || layout.variables.iter().any(|(_, unit)| *unit == name);
    for unit in UNITS.iter().filter(|u| used(u.name)) {
        events.push(Event::Start(element("Unit", &[("name", unit.name.into())])));
        let mut exps: Vec<(&str, String)> = [("kg", unit.kg), ("m", unit.m), ("s", unit.s), ("A", unit.a), ("rad", unit.rad)]
            .into_iter()
            .filter(|(_, e)| *e != 0)
            .map(|(k, e)| (k, e.to_string()))
            .collect();
        if unit.factor != 1.0 {
            exps.push(("factor", number(unit.factor)));
        }
        events.push(Event::Empty(element("BaseUnit", &exps)));
        for (name, factor) in unit.display {
            events.push(Event::Empty(element("DisplayUnit", &[("name", (*name).into()), ("factor", number(*factor))])));
        }
        events.push(Event::End(BytesEnd::new("Unit")));
    }
    events.push(Event::End(BytesEnd::new("UnitDefinitions")));
    events
}

/// LogCategories (both standards).
pub(super) fn log_categories() -> Vec<Event<'static>> {
    let mut events = vec![Event::Start(element("LogCategories", &[]))];
    for (name, description) in LOG_CATEGORIES {
        events.push(Event::Empty(element("Category", &[("name", (*name).into()), ("description", (*description).into())])));
    }
    events.push(Event::End(BytesEnd::new("LogCategories")));
    events
}

fn write_description<M: JointDescriptor>(vars: &[Variable<M, M::Outputs>], guid: &str) -> String {
    let layout = <M::Running as AsContinuous>::LAYOUT;
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    let mut put = |ev: Event| w.write_event(ev).expect("writing to memory");
    put(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    put(Event::Start(element(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", M::IDENTIFIER.into()),
            ("guid", guid.into()),
            ("description", M::DESCRIPTION.into()),
            ("author", "WaterJoint".into()),
            ("version", env!("CARGO_PKG_VERSION").into()),
            ("generationTool", "WaterJoint".into()),
            ("variableNamingConvention", "structured".into()),
            ("numberOfEventIndicators", layout.indicators().to_string()),
        ],
    )));
    put(Event::Empty(element(
        "ModelExchange",
        &[
            ("modelIdentifier", M::IDENTIFIER.into()),
            ("completedIntegratorStepNotNeeded", "true".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "true".into()),
        ],
    )));
    put(Event::Empty(element(
        "CoSimulation",
        &[
            ("modelIdentifier", M::IDENTIFIER.into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "false".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "true".into()),
        ],
    )));

    for event in unit_definitions::<M>(vars) {
        put(event);
    }
    for event in log_categories() {
        put(event);
    }

    put(Event::Empty(element(
        "DefaultExperiment",
        &[("startTime", "0".into()), ("stopTime", "10".into()), ("tolerance", "1e-6".into()), ("stepSize", "0.001".into())],
    )));

    put(Event::Start(element("ModelVariables", &[])));
    for v in vars {
        let mut attrs = vec![("name", v.name.clone()), ("valueReference", v.vr.to_string())];
        attrs.push(("description", v.description.clone()));
        attrs.push(("causality", match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }.into()));
        attrs.push(("variability", match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        }.into()));
        put(Event::Start(element("ScalarVariable", &attrs)));
        let mut type_attrs: Vec<(&str, String)> = vec![];
        match v.value_type() {
            ValueType::Real => {
                if has_unit(v.unit) {
                    type_attrs.push(("unit", v.unit.into()));
                    if let Some(display) = UNITS.iter().find(|u| u.name == v.unit).and_then(|u| u.display.first()) {
                        type_attrs.push(("displayUnit", display.0.into()));
                    }
                }
                if let Some(start) = v.start {
                    type_attrs.push(("start", number(start)));
                }
                if let Some(min) = v.min {
                    type_attrs.push(("min", number(min)));
                }
                if let Some(max) = v.max {
                    type_attrs.push(("max", number(max)));
                }
                if let Some(nominal) = v.nominal {
                    type_attrs.push(("nominal", number(nominal)));
                }
                put(Event::Empty(element("Real", &type_attrs)));
            }
            ValueType::Boolean => {
                let start = v.start.map(|s| if s != 0.0 { "true" } else { "false" });
                put(Event::Empty(element("Boolean", &start.map(|s| vec![("start", s.to_string())]).unwrap_or_default())));
            }
            ValueType::Integer => {
                let int = |x: f64| (x as i64).to_string();
                for (key, value) in [("start", v.start), ("min", v.min), ("max", v.max)] {
                    if let Some(x) = value {
                        type_attrs.push((key, int(x)));
                    }
                }
                put(Event::Empty(element("Integer", &type_attrs)));
            }
        }
        put(Event::End(BytesEnd::new("ScalarVariable")));
    }
    // The continuous states and their derivatives, after every other variable.
    for (k, (name, unit)) in layout.variables.iter().enumerate() {
        let description = format!("Continuous state {} of Model Exchange (0 and constant in a configuration without it)", layout.states[k]);
        let attrs = [
            ("name", name.to_string()),
            ("valueReference", (STATE_VR_BASE + k as u32).to_string()),
            ("description", description),
            ("causality", "local".into()),
            ("variability", "continuous".into()),
            ("initial", "calculated".into()),
        ];
        put(Event::Start(element("ScalarVariable", &attrs)));
        let declared = UNITS.iter().any(|u| u.name == *unit);
        put(Event::Empty(element("Real", &if declared { vec![("unit", unit.to_string())] } else { vec![] })));
        put(Event::End(BytesEnd::new("ScalarVariable")));
    }
    for (k, (name, _)) in layout.variables.iter().enumerate() {
        let attrs = [
            ("name", format!("der({name})")),
            ("valueReference", (DERIVATIVE_VR_BASE + k as u32).to_string()),
            ("description", format!("Time derivative of {name} (fmi2GetDerivatives)")),
            ("causality", "local".into()),
            ("variability", "continuous".into()),
            ("initial", "calculated".into()),
        ];
        put(Event::Start(element("ScalarVariable", &attrs)));
        put(Event::Empty(element("Real", &[("derivative", (vars.len() + k + 1).to_string())])));
        put(Event::End(BytesEnd::new("ScalarVariable")));
    }
    put(Event::End(BytesEnd::new("ModelVariables")));

    // ScalarVariable indices are 1-based positions in ModelVariables.
    let index_of = |name: &str| vars.iter().position(|v| v.name == name).unwrap_or_else(|| panic!("unknown variable {name}")) + 1;
    let deps = |names: &[&str]| {
        let mut idx: Vec<usize> = names.iter().map(|n| index_of(n)).collect();
        idx.sort_unstable();
        idx.dedup();
        idx.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
    };
    let n = layout.states.len();
    let (state_index, derivative_index) = (|k: usize| vars.len() + k + 1, |k: usize| vars.len() + n + k + 1);
    put(Event::Start(element("ModelStructure", &[])));
    for (section, init) in [("Outputs", false), ("Derivatives", false), ("InitialUnknowns", true)] {
        put(Event::Start(element(section, &[])));
        if section != "Derivatives" {
            for v in vars.iter().filter(|v| v.causality == Causality::Output) {
                let list = if init { &v.init_deps } else { &v.step_deps };
                put(Event::Empty(element("Unknown", &[("index", index_of(&v.name).to_string()), ("dependencies", deps(list))])));
            }
        }
        if section == "Derivatives" {
            let inputs = <M::Running as AsContinuous>::INPUTS;
            for (k, columns) in dependencies::<M::Running>(200).into_iter().enumerate() {
                let mut indices: Vec<usize> = columns.into_iter().map(|c| if c < n { state_index(c) } else { index_of(inputs[c - n]) }).collect();
                indices.sort_unstable();
                let list = indices.iter().map(usize::to_string).collect::<Vec<_>>().join(" ");
                put(Event::Empty(element("Unknown", &[("index", derivative_index(k).to_string()), ("dependencies", list)])));
            }
        }
        if init {
            // the states start from the start values, their derivatives from those and the inputs
            for k in (0..n).map(state_index).chain((0..n).map(derivative_index)) {
                put(Event::Empty(element("Unknown", &[("index", k.to_string())])));
            }
        }
        put(Event::End(BytesEnd::new(section)));
    }
    put(Event::End(BytesEnd::new("ModelStructure")));
    put(Event::End(BytesEnd::new("fmiModelDescription")));
    String::from_utf8(w.into_inner().into_inner()).expect("XML is UTF-8")
}

/// 128-bit FNV-1a of the description, formatted as a GUID.
pub fn hash_guid(text: &str) -> String {
    let mut hash: u128 = 0x6c62272e07bb014262b821756295c58d;
    for byte in text.bytes() {
        hash ^= byte as u128;
        hash = hash.wrapping_mul(0x0000000001000000000000000000013B);
    }
    let h = format!("{hash:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &h[0..8], &h[8..12], &h[12..16], &h[16..20], &h[20..32])
}

