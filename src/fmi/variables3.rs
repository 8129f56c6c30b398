//! FMI 3.0's value references: one space for every type, laid over FMI 2.0's per-type
//! spaces. Float64 keeps FMI 2.0's Real references (parameters, inputs, outputs, the
//! continuous states at 1000 and their derivatives at 1100); above them the event
//! indicators and `time`, then the Integer switches and the Booleans in blocks of their own.

use super::continuous_states::continuous_variable;
use crate::joints::continuous::AsContinuous;
use crate::joints::JointDescriptor;
use crate::variables::{ValueType, Variable};

pub const INDICATOR_VR_BASE: u32 = 1200;
pub const TIME_VR: u32 = 1300;
pub const INTEGER_VR_BASE: u32 = 2000;
pub const BOOLEAN_VR_BASE: u32 = 3000;

/// A row's FMI 3.0 value reference.
pub fn vr3<M: 'static, O>(v: &Variable<M, O>) -> u32 {
    match v.value_type() {
        ValueType::Real => v.vr,
        ValueType::Integer => INTEGER_VR_BASE + v.vr,
        ValueType::Boolean => BOOLEAN_VR_BASE + v.vr,
    }
}

/// What an FMI 3.0 value reference of joint `M` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Referenced {
    /// A Float64 of FMI 2.0's Real space (a row, a state or a derivative), by that reference.
    Real(u32),
    /// A row of FMI 2.0's Integer space: an Int32, or an Enumeration (`enumeration`).
    Integer { vr: u32, enumeration: bool },
    Boolean(u32),
    Indicator(usize),
    Time,
}

impl Referenced {
    /// Its FMI 3.0 type's name, for messages.
    pub fn type_name(self) -> &'static str {
        match self {
            Referenced::Real(_) | Referenced::Indicator(_) | Referenced::Time => "Float64",
            Referenced::Integer { enumeration: true, .. } => "Enumeration",
            Referenced::Integer { enumeration: false, .. } => "Int32",
            Referenced::Boolean(_) => "Boolean",
        }
    }
}

/// The variable of joint `M` behind FMI 3.0 value reference `vr`, or None if it names none.
pub fn referenced<M: JointDescriptor>(vr: u32) -> Option<Referenced> {
    let layout = <M::Running as AsContinuous>::LAYOUT;
    let n = layout.states.len() as u32;
    let table = M::table();
    if vr == TIME_VR {
        return Some(Referenced::Time);
    }
    if (INDICATOR_VR_BASE..INDICATOR_VR_BASE + layout.indicators() as u32).contains(&vr) {
        return Some(Referenced::Indicator((vr - INDICATOR_VR_BASE) as usize));
    }
    if vr >= BOOLEAN_VR_BASE {
        return table.find(ValueType::Boolean, vr - BOOLEAN_VR_BASE).map(|_| Referenced::Boolean(vr - BOOLEAN_VR_BASE));
    }
    if vr >= INTEGER_VR_BASE {
        let fmi2 = vr - INTEGER_VR_BASE;
        return table.find(ValueType::Integer, fmi2).map(|v| Referenced::Integer { vr: fmi2, enumeration: v.enumeration.is_some() });
    }
    (continuous_variable(vr, n as usize).is_some() || table.find(ValueType::Real, vr).is_some()).then_some(Referenced::Real(vr))
}

/// Why `vr` is not a variable of FMI 3.0 type `wanted`: unknown, or the variable it is.
pub fn not_of_type<M: JointDescriptor>(wanted: &str, vr: u32) -> String {
    match referenced::<M>(vr) {
        None => format!("unknown value reference {vr}"),
        Some(found) => format!("value reference {vr} is not a {wanted} variable (it is {} '{}'): wrong type", found.type_name(), name_of::<M>(vr)),
    }
}

/// The name of the variable behind an FMI 3.0 value reference (for messages).
pub fn name_of<M: JointDescriptor>(vr: u32) -> String {
    let layout = <M::Running as AsContinuous>::LAYOUT;
    let n = layout.states.len();
    match referenced::<M>(vr) {
        None => String::new(),
        Some(Referenced::Time) => "time".into(),
        Some(Referenced::Indicator(k)) => indicator_names(layout)[k].clone(),
        Some(Referenced::Real(vr)) => match continuous_variable(vr, n) {
            Some(Ok(k)) => layout.variables[k].0.to_string(),
            Some(Err(k)) => format!("der({})", layout.variables[k].0),
            None => M::table().find(ValueType::Real, vr).map(|v| v.name.clone()).unwrap_or_default(),
        },
        Some(Referenced::Integer { vr, .. }) => M::table().find(ValueType::Integer, vr).map(|v| v.name.clone()).unwrap_or_default(),
        Some(Referenced::Boolean(vr)) => M::table().find(ValueType::Boolean, vr).map(|v| v.name.clone()).unwrap_or_default(),
    }
}

/// The event indicators' variable names: one per cavitation floor, then the two end stops.
pub fn indicator_names(layout: &crate::joints::continuous::Layout) -> Vec<String> {
    let state = |k: usize| layout.variables[k].0.trim_start_matches("state.").to_string();
    let mut names: Vec<String> = layout.floors.iter().map(|&k| format!("indicator.floor_{}", state(k))).collect();
    names.push("indicator.lower_stop".into());
    names.push("indicator.upper_stop".into());
    names
}
