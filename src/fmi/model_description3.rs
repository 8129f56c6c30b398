//! The FMI 3.0 FMUs' modelDescription.xml, from the same rows as FMI 2.0's
//! (`model_description`): value references of `variables3`, the Integer switches that are
//! enumerations as Enumerations, `time` as the independent variable, the event indicators
//! as variables, ModelStructure by value reference; the instantiationToken a hash of it.

use super::continuous_states::{DERIVATIVE_VR_BASE, STATE_VR_BASE};
use super::model_description::{element, hash_guid, log_categories, number, unit_definitions};
use super::variables::instantiation_token_of;
use super::variables3::{indicator_names, vr3, INDICATOR_VR_BASE, TIME_VR};
use crate::joints::continuous::{dependencies, AsContinuous};
use crate::joints::JointDescriptor;
use crate::variables::{has_unit, Causality, ValueType, Variability, Variable, UNITS};
use quick_xml::events::{BytesDecl, BytesEnd, Event};
use quick_xml::Writer;
use std::io::Cursor;

const TOKEN_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// Joint `M`'s FMI 3.0 model description with its instantiationToken.
pub fn xml3_of<M: JointDescriptor>() -> String {
    write_description::<M>(M::table(), instantiation_token_of::<M>())
}

/// The instantiationToken of a variables table: a hash of its FMI 3.0 description.
pub fn token_for<M: JointDescriptor>(vars: &[Variable<M, M::Outputs>]) -> String {
    hash_guid(&write_description::<M>(vars, TOKEN_PLACEHOLDER))
}

fn yes(flag: bool) -> String {
    (if flag { "true" } else { "false" }).into()
}

fn write_description<M: JointDescriptor>(vars: &[Variable<M, M::Outputs>], token: &str) -> String {
    let layout = <M::Running as AsContinuous>::LAYOUT;
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    let mut put = |ev: Event| w.write_event(ev).expect("writing to memory");
    put(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    put(Event::Start(element(
        "fmiModelDescription",
        &[
            ("fmiVersion", "3.0".into()),
            ("modelName", M::IDENTIFIER.into()),
            ("instantiationToken", token.into()),
            ("description", M::DESCRIPTION.into()),
            ("author", "WaterJoint".into()),
            ("version", env!("CARGO_PKG_VERSION").into()),
            ("generationTool", "WaterJoint".into()),
            ("variableNamingConvention", "structured".into()),
        ],
    )));
    let common = |identifier: &str| {
        vec![
            ("modelIdentifier", identifier.to_string()),
            ("canBeInstantiatedOnlyOncePerProcess", yes(false)),
            ("canGetAndSetFMUState", yes(true)),
            ("canSerializeFMUState", yes(true)),
            ("providesDirectionalDerivatives", yes(true)),
            ("providesAdjointDerivatives", yes(true)),
        ]
    };
    let mut me = common(M::IDENTIFIER);
    me.push(("needsCompletedIntegratorStep", yes(false)));
    put(Event::Empty(element("ModelExchange", &me)));
    let mut cs = common(M::IDENTIFIER);
    cs.extend([
        ("canHandleVariableCommunicationStepSize", yes(true)),
        ("hasEventMode", yes(true)),
        ("mightReturnEarlyFromDoStep", yes(true)),
        ("canReturnEarlyAfterIntermediateUpdate", yes(false)),
        ("providesIntermediateUpdate", yes(false)),
    ]);
    put(Event::Empty(element("CoSimulation", &cs)));

    for event in unit_definitions::<M>(vars) {
        put(event);
    }
    let mut enumerations: Vec<_> = vars.iter().filter_map(|v| v.enumeration).collect();
    enumerations.dedup_by_key(|e| e.type_name);
    if !enumerations.is_empty() {
        put(Event::Start(element("TypeDefinitions", &[])));
        for e in &enumerations {
            put(Event::Start(element("EnumerationType", &[("name", e.type_name.into())])));
            for (name, value) in e.items {
                put(Event::Empty(element("Item", &[("name", (*name).into()), ("value", value.to_string())])));
            }
            put(Event::End(BytesEnd::new("EnumerationType")));
        }
        put(Event::End(BytesEnd::new("TypeDefinitions")));
    }
    for event in log_categories() {
        put(event);
    }
    put(Event::Empty(element(
        "DefaultExperiment",
        &[("startTime", "0".into()), ("stopTime", "10".into()), ("tolerance", "1e-6".into()), ("stepSize", "0.001".into())],
    )));

    put(Event::Start(element("ModelVariables", &[])));
    put(Event::Empty(element(
        "Float64",
        &[
            ("name", "time".into()),
            ("valueReference", TIME_VR.to_string()),
            ("description", "Simulation time".into()),
            ("causality", "independent".into()),
            ("variability", "continuous".into()),
        ],
    )));
    for v in vars {
        let mut attrs = vec![("name", v.name.clone()), ("valueReference", vr3(v).to_string()), ("description", v.description.clone())];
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
        let int = |x: f64| (x as i64).to_string();
        let tag = match (v.value_type(), v.enumeration) {
            (ValueType::Real, _) => {
                if has_unit(v.unit) {
                    attrs.push(("unit", v.unit.into()));
                    if let Some(display) = UNITS.iter().find(|u| u.name == v.unit).and_then(|u| u.display.first()) {
                        attrs.push(("displayUnit", display.0.into()));
                    }
                }
                for (key, value) in [("min", v.min), ("max", v.max), ("nominal", v.nominal), ("start", v.start)] {
                    if let Some(x) = value {
                        attrs.push((key, number(x)));
                    }
                }
                "Float64"
            }
            (ValueType::Boolean, _) => {
                if let Some(s) = v.start {
                    attrs.push(("start", yes(s != 0.0)));
                }
                "Boolean"
            }
            (ValueType::Integer, Some(e)) => {
                attrs.push(("declaredType", e.type_name.into()));
                if let Some(s) = v.start {
                    attrs.push(("start", int(s)));
                }
                "Enumeration"
            }
            (ValueType::Integer, None) => {
                for (key, value) in [("min", v.min), ("max", v.max), ("start", v.start)] {
                    if let Some(x) = value {
                        attrs.push((key, int(x)));
                    }
                }
                "Int32"
            }
        };
        put(Event::Empty(element(tag, &attrs)));
    }
    for (k, (name, unit)) in layout.variables.iter().enumerate() {
        let mut attrs = vec![
            ("name", name.to_string()),
            ("valueReference", (STATE_VR_BASE + k as u32).to_string()),
            ("description", format!("Continuous state {} of Model Exchange (0 and constant in a configuration without it)", layout.states[k])),
            ("causality", "local".into()),
            ("variability", "continuous".into()),
        ];
        if UNITS.iter().any(|u| u.name == *unit) {
            attrs.push(("unit", unit.to_string()));
        }
        put(Event::Empty(element("Float64", &attrs)));
    }
    for (k, (name, _)) in layout.variables.iter().enumerate() {
        let attrs = [
            ("name", format!("der({name})")),
            ("valueReference", (DERIVATIVE_VR_BASE + k as u32).to_string()),
            ("description", format!("Time derivative of {name} (fmi3GetContinuousStateDerivatives)")),
            ("causality", "local".into()),
            ("variability", "continuous".into()),
            ("derivative", (STATE_VR_BASE + k as u32).to_string()),
        ];
        put(Event::Empty(element("Float64", &attrs)));
    }
    for (k, name) in indicator_names(layout).into_iter().enumerate() {
        let what = if k < layout.floors.len() { "cavitation floor of a chamber: p - p_vap (p - p_vap (1 + 1e-2) while latched)" } else { "end stop: the distance to where its spring-damper acts" };
        let attrs = [
            ("name", name),
            ("valueReference", (INDICATOR_VR_BASE + k as u32).to_string()),
            ("description", format!("Event indicator of the {what}")),
            ("causality", "local".into()),
            ("variability", "continuous".into()),
        ];
        put(Event::Empty(element("Float64", &attrs)));
    }
    put(Event::End(BytesEnd::new("ModelVariables")));

    let vr_of = |name: &str| vr3(vars.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("unknown variable {name}")));
    let list = |mut vrs: Vec<u32>| {
        vrs.sort_unstable();
        vrs.dedup();
        vrs.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
    };
    let n = layout.states.len();
    put(Event::Start(element("ModelStructure", &[])));
    let outputs: Vec<_> = vars.iter().filter(|v| v.causality == Causality::Output).collect();
    for v in &outputs {
        let deps = list(v.step_deps.iter().map(|d| vr_of(d)).collect());
        put(Event::Empty(element("Output", &[("valueReference", vr3(*v).to_string()), ("dependencies", deps)])));
    }
    let inputs = <M::Running as AsContinuous>::INPUTS;
    let state_deps: Vec<String> = dependencies::<M::Running>(200)
        .into_iter()
        .map(|columns| list(columns.into_iter().map(|c| if c < n { STATE_VR_BASE + c as u32 } else { vr_of(inputs[c - n]) }).collect()))
        .collect();
    for (k, deps) in state_deps.iter().enumerate() {
        put(Event::Empty(element("ContinuousStateDerivative", &[("valueReference", (DERIVATIVE_VR_BASE + k as u32).to_string()), ("dependencies", deps.clone())])));
    }
    for v in &outputs {
        let deps = list(v.init_deps.iter().map(|d| vr_of(d)).collect());
        put(Event::Empty(element("InitialUnknown", &[("valueReference", vr3(*v).to_string()), ("dependencies", deps)])));
    }
    // the states start from the start values, their derivatives from those and the inputs
    for vr in (0..n as u32).map(|k| STATE_VR_BASE + k).chain((0..n as u32).map(|k| DERIVATIVE_VR_BASE + k)) {
        put(Event::Empty(element("InitialUnknown", &[("valueReference", vr.to_string())])));
    }
    for k in 0..layout.indicators() as u32 {
        put(Event::Empty(element("EventIndicator", &[("valueReference", (INDICATOR_VR_BASE + k).to_string())])));
    }
    put(Event::End(BytesEnd::new("ModelStructure")));
    put(Event::End(BytesEnd::new("fmiModelDescription")));
    String::from_utf8(w.into_inner().into_inner()).expect("XML is UTF-8")
}
