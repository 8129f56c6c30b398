//! A model's interface as data: one row per variable, bound to the field it reads and
//! writes. The FMI layer (value references, modelDescription.xml, get/set), the FMU's
//! documentation and the CLI's `--set` are all generated from a model's rows.

use crate::physics::param::{BoundRow, ParamError};
use std::sync::atomic::{AtomicPtr, Ordering};
use std::sync::OnceLock;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

/// How a variable reaches its field in model `M`: Reals read and written as f64, Integers
/// as i32, Booleans as bool. Outputs are read from the model's current outputs `O`.
pub enum Access<M, O> {
    Real { get: Box<dyn Fn(&M) -> f64 + Send + Sync>, set: Box<dyn Fn(&mut M, f64) + Send + Sync> },
    Integer { get: fn(&M) -> i32, set: fn(&mut M, i32) },
    Boolean { get: fn(&M) -> bool, set: fn(&mut M, bool) },
    Output { get: fn(&O) -> f64 },
}

/// The FMI type of a variable: each has its own value-reference space.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
}

pub struct Variable<M, O> {
    pub name: String,
    /// Value reference: a Real row's is given by its group in the model's table
    /// (`joints::model`), an Integer's or a Boolean's by the row itself.
    pub vr: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub access: Access<M, O>,
    /// Start value (Integers and Booleans as numbers).
    pub start: Option<f64>,
    pub unit: &'static str,
    /// Inclusive admissible range: declared in modelDescription.xml and enforced.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub description: String,
    /// Inputs an output depends on directly at communication points.
    pub step_deps: Vec<&'static str>,
    /// Knowns an output depends on at initialisation.
    pub init_deps: Vec<&'static str>,
    /// An Integer switch that FMI 3.0 declares as an Enumeration (FMI 2.0: an Integer).
    pub enumeration: Option<Enumeration>,
}

/// An Integer switch's enumeration type: its name and items (name, value), from `integer_switch!`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Enumeration {
    pub type_name: &'static str,
    pub items: &'static [(&'static str, i32)],
}

impl<M: 'static, O> Variable<M, O> {
    pub fn value_type(&self) -> ValueType {
        match self.access {
            Access::Real { .. } | Access::Output { .. } => ValueType::Real,
            Access::Integer { .. } => ValueType::Integer,
            Access::Boolean { .. } => ValueType::Boolean,
        }
    }

    /// A parameter from an element's row, bound into model `M`.
    pub fn parameter(row: BoundRow<M>) -> Self {
        let nominal = (row.default != 0.0).then(|| row.default.abs());
        let (min, max) = (row.min.is_finite().then_some(row.min), row.max.is_finite().then_some(row.max));
        let (name, unit, default, tunable, description) = (row.name.clone(), row.unit, row.default, row.tunable, row.description);
        // before initialisation any finite value is accepted; the ranges are checked there
        let (get, set) = row.into_accessors();
        Variable {
            name,
            vr: 0,
            causality: Causality::Parameter,
            variability: if tunable { Variability::Tunable } else { Variability::Fixed },
            access: Access::Real { get, set },
            start: Some(default),
            unit,
            min,
            max,
            nominal,
            description: description.to_string(),
            step_deps: vec![],
            init_deps: vec![],
            enumeration: None,
        }
    }

    /// Whether `value` lies in the declared range.
    pub fn admits(&self, value: f64) -> bool {
        value.is_finite() && self.min.is_none_or(|m| value >= m) && self.max.is_none_or(|m| value <= m)
    }

    pub fn out_of_range(&self, value: f64) -> ParamError {
        let range = match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("in [{lo}, {hi}]"),
            (Some(lo), None) => format!(">= {lo}"),
            (None, Some(hi)) => format!("<= {hi}"),
            (None, None) => "finite".to_string(),
        };
        let unit = if has_unit(self.unit) { format!(" {}", self.unit) } else { String::new() };
        ParamError::OutOfRange { name: self.name.clone(), value, allowed: format!("{range}{unit}") }
    }

    /// A value from a file outside the declared range, in the words of a file check:
    /// "tau_ext = 1e308 N.m is outside its range -1e6..1e6 N.m".
    pub fn outside_range(&self, value: f64) -> String {
        let unit = if has_unit(self.unit) { format!(" {}", self.unit) } else { String::new() };
        let show = crate::table::show;
        let (lo, hi) = (self.min.unwrap_or(f64::NEG_INFINITY), self.max.unwrap_or(f64::INFINITY));
        format!("{} = {}{unit} is outside its range {}..{}{unit}", self.name, show(value), show(lo), show(hi))
    }

    /// Sets a non-output variable from a number, range-checked (`--set NAME=VALUE`).
    pub fn set_number(&self, model: &mut M, value: f64) -> Result<(), ParamError> {
        if !self.admits(value) {
            return Err(self.out_of_range(value));
        }
        match &self.access {
            Access::Real { set, .. } => set(model, value),
            Access::Integer { set, .. } if value.fract() == 0.0 => set(model, value as i32),
            Access::Integer { .. } => return Err(ParamError::OutOfRange { name: self.name.clone(), value, allowed: "an integer".into() }),
            Access::Boolean { set, .. } if value == 0.0 || value == 1.0 => set(model, value == 1.0),
            Access::Boolean { .. } => return Err(ParamError::OutOfRange { name: self.name.clone(), value, allowed: "0 or 1".into() }),
            Access::Output { .. } => return Err(ParamError::Invalid(format!("{} is an output and cannot be set", self.name))),
        }
        Ok(())
    }

    /// The value as a number (outputs excepted).
    pub fn number(&self, model: &M) -> Option<f64> {
        match &self.access {
            Access::Real { get, .. } => Some(get(model)),
            Access::Integer { get, .. } => Some(get(model) as f64),
            Access::Boolean { get, .. } => Some(if get(model) { 1.0 } else { 0.0 }),
            Access::Output { .. } => None,
        }
    }
}

/// A unit used by the variables: name, SI base-unit exponents kg, m, s, A, rad, the factor
/// to the base units, and display units (name, factor).
pub struct UnitDef {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub rad: i32,
    pub factor: f64,
    pub display: &'static [(&'static str, f64)],
}

const DEG_PER_RAD: f64 = 57.295779513082320876798;

pub const UNITS: &[UnitDef] = &[
    UnitDef { name: "Pa", kg: 1, m: -1, s: -2, a: 0, rad: 0, factor: 1.0, display: &[("bar", 1e-5)] },
    UnitDef { name: "m3/s", kg: 0, m: 3, s: -1, a: 0, rad: 0, factor: 1.0, display: &[("L/min", 60000.0)] },
    UnitDef { name: "rad", kg: 0, m: 0, s: 0, a: 0, rad: 1, factor: 1.0, display: &[("deg", DEG_PER_RAD)] },
    UnitDef { name: "rad/s", kg: 0, m: 0, s: -1, a: 0, rad: 1, factor: 1.0, display: &[("deg/s", DEG_PER_RAD), ("rpm", 30.0 / std::f64::consts::PI)] },
    UnitDef { name: "N.m", kg: 1, m: 2, s: -2, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "Hz", kg: 0, m: 0, s: -1, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "m3", kg: 0, m: 3, s: 0, a: 0, rad: 0, factor: 1.0, display: &[("L", 1000.0)] },
    UnitDef { name: "m3/rad", kg: 0, m: 3, s: 0, a: 0, rad: -1, factor: 1.0, display: &[("cm3/rad", 1e6)] },
    UnitDef { name: "m3/(s.Pa)", kg: -1, m: 4, s: 1, a: 0, rad: 0, factor: 1.0, display: &[("(L/min)/bar", 6e9)] },
    UnitDef { name: "kg.m2", kg: 1, m: 2, s: 0, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "N.m.s/rad", kg: 1, m: 2, s: -1, a: 0, rad: -1, factor: 1.0, display: &[] },
    UnitDef { name: "mA", kg: 0, m: 0, s: 0, a: 1, rad: 0, factor: 1e-3, display: &[] },
    UnitDef { name: "m", kg: 0, m: 1, s: 0, a: 0, rad: 0, factor: 1.0, display: &[("um", 1e6)] },
    UnitDef { name: "N/A", kg: 1, m: 1, s: -2, a: -1, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "N.m/rad", kg: 1, m: 2, s: -2, a: 0, rad: -1, factor: 1.0, display: &[] },
    UnitDef { name: "m2", kg: 0, m: 2, s: 0, a: 0, rad: 0, factor: 1.0, display: &[("cm2", 1e4)] },
    UnitDef { name: "m/s", kg: 0, m: 1, s: -1, a: 0, rad: 0, factor: 1.0, display: &[("mm/s", 1e3)] },
    UnitDef { name: "N", kg: 1, m: 1, s: -2, a: 0, rad: 0, factor: 1.0, display: &[("kN", 1e-3)] },
    UnitDef { name: "N.s/m", kg: 1, m: 0, s: -1, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "N/m", kg: 1, m: 0, s: -2, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "kg", kg: 1, m: 0, s: 0, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "s", kg: 0, m: 0, s: 1, a: 0, rad: 0, factor: 1.0, display: &[("ms", 1e3)] },
    UnitDef { name: "1/Pa", kg: -1, m: 1, s: 2, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "rpm", kg: 0, m: 0, s: -1, a: 0, rad: 1, factor: std::f64::consts::PI / 30.0, display: &[] },
    UnitDef { name: "m3/rev", kg: 0, m: 3, s: 0, a: 0, rad: -1, factor: 1.0 / std::f64::consts::TAU, display: &[("cm3/rev", 1e6)] },
];

/// Units that are dimensionless and carry no unit attribute.
pub fn has_unit(unit: &str) -> bool {
    !unit.is_empty() && unit != "1"
}

/// Row constructors shared by the models' tables.
impl<M: 'static, O> Variable<M, O> {
    /// A bare Real with its accessors; the other fields filled by the caller.
    pub fn real(name: &str, vr: u32, causality: Causality, variability: Variability, get: fn(&M) -> f64, set: fn(&mut M, f64)) -> Self {
        Variable {
            name: name.to_string(),
            vr,
            causality,
            variability,
            access: Access::Real { get: Box::new(get), set: Box::new(set) },
            start: None,
            unit: "",
            min: None,
            max: None,
            nominal: None,
            description: String::new(),
            step_deps: vec![],
            init_deps: vec![],
            enumeration: None,
        }
    }

    /// An input (continuous) or a start value (fixed parameter):
    /// (name, unit, start, [min, max], nominal, description).
    pub fn value(
        (name, unit, start, [min, max], nominal, description): (&str, &'static str, f64, [f64; 2], f64, &str),
        causality: Causality,
        get: fn(&M) -> f64,
        set: fn(&mut M, f64),
    ) -> Self {
        let variability = if causality == Causality::Input { Variability::Continuous } else { Variability::Fixed };
        Variable {
            unit,
            start: Some(start),
            min: Some(min),
            max: Some(max),
            nominal: Some(nominal),
            description: description.to_string(),
            ..Self::real(name, 0, causality, variability, get, set)
        }
    }

    /// An Integer switch: a fixed parameter, its values `first..=last`, starting at `start`.
    pub fn switch(name: &str, vr: u32, [first, last]: [i32; 2], start: i32, get: fn(&M) -> i32, set: fn(&mut M, i32), description: &str) -> Self {
        Variable {
            access: Access::Integer { get, set },
            start: Some(start as f64),
            min: Some(first as f64),
            max: Some(last as f64),
            description: description.to_string(),
            ..Self::real(name, vr, Causality::Parameter, Variability::Fixed, |_| 0.0, |_, _| {})
        }
    }

    /// The switch as an enumeration in FMI 3.0.
    pub fn enumerated(self, enumeration: Enumeration) -> Self {
        Variable { enumeration: Some(enumeration), ..self }
    }

    /// A Boolean fixed parameter, false at the start.
    pub fn flag(name: &str, vr: u32, get: fn(&M) -> bool, set: fn(&mut M, bool), description: &str) -> Self {
        Variable {
            access: Access::Boolean { get, set },
            start: Some(0.0),
            description: description.to_string(),
            ..Self::real(name, vr, Causality::Parameter, Variability::Fixed, |_| 0.0, |_, _| {})
        }
    }

    /// An output with its direct (step) and initial dependencies.
    pub fn output(name: &str, unit: &'static str, nominal: f64, description: &str, get: fn(&O) -> f64, step_deps: Vec<&'static str>, init_deps: Vec<&'static str>) -> Self {
        Variable {
            name: name.to_string(),
            vr: 0,
            causality: Causality::Output,
            variability: Variability::Continuous,
            access: Access::Output { get },
            start: None,
            unit,
            min: None,
            max: None,
            nominal: Some(nominal),
            description: description.to_string(),
            step_deps,
            init_deps,
            enumeration: None,
        }
    }
}

impl ValueType {
    pub const fn name(self) -> &'static str {
        match self {
            ValueType::Real => "Real",
            ValueType::Integer => "Integer",
            ValueType::Boolean => "Boolean",
        }
    }

    const fn slot(self) -> usize {
        self as usize
    }
}

/// A model's variables, in modelDescription order, and per type the position of each value
/// reference (a lookup per value of every fmi2Get/Set call: no scan). The GUID is the FMI
/// layer's, computed once from the variables.
pub struct Table<M, O> {
    pub vars: Vec<Variable<M, O>>,
    pub guid: OnceLock<String>,
    /// The FMI 3.0 FMU's instantiationToken, likewise.
    pub instantiation_token: OnceLock<String>,
    by_vr: [Vec<Option<usize>>; 3],
}

impl<M: 'static, O> Table<M, O> {
    fn new(vars: Vec<Variable<M, O>>) -> Table<M, O> {
        let mut by_vr: [Vec<Option<usize>>; 3] = Default::default();
        for (k, v) in vars.iter().enumerate() {
            let slots = &mut by_vr[v.value_type().slot()];
            let vr = v.vr as usize;
            if slots.len() <= vr {
                slots.resize(vr + 1, None);
            }
            assert!(slots[vr].is_none(), "value reference {vr} used twice in one type");
            slots[vr] = Some(k);
        }
        Table { vars, guid: OnceLock::new(), instantiation_token: OnceLock::new(), by_vr }
    }

    pub fn find(&self, value_type: ValueType, vr: u32) -> Option<&Variable<M, O>> {
        let k = (*self.by_vr[value_type.slot()].get(vr as usize)?)?;
        Some(&self.vars[k])
    }
}

impl<M, O> std::ops::Deref for Table<M, O> {
    type Target = [Variable<M, O>];
    fn deref(&self) -> &[Variable<M, O>] {
        &self.vars
    }
}

/// A lazily built table of a model's variables, one static per joint (its descriptor's
/// `table()`). Unlike a `LazyLock`, it is freed when the shared library is unloaded
/// (`dlclose`, as fmpy does after fmi2FreeInstance) or the process ends (the FMI layer's
/// `.fini_array` entry), so that loading and unloading the FMU repeatedly leaks nothing.
pub struct VariableTable<M: crate::joints::JointModel> {
    table: AtomicPtr<Table<M, M::Outputs>>,
}

impl<M: crate::joints::JointModel> Default for VariableTable<M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M: crate::joints::JointModel> VariableTable<M> {
    pub const fn new() -> Self {
        VariableTable { table: AtomicPtr::new(std::ptr::null_mut()) }
    }

    /// Frees the table; only when no call can be using it (library unload, exit).
    pub fn free(&self) {
        let table = self.table.swap(std::ptr::null_mut(), Ordering::AcqRel);
        if !table.is_null() {
            drop(unsafe { Box::from_raw(table) });
        }
    }

    #[cold]
    fn build(&self) -> &Table<M, M::Outputs> {
        let built = Box::into_raw(Box::new(Table::new(M::variables())));
        match self.table.compare_exchange(std::ptr::null_mut(), built, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => unsafe { &*built },
            Err(other) => {
                // Another thread was first: use its table, drop ours.
                drop(unsafe { Box::from_raw(built) });
                unsafe { &*other }
            }
        }
    }
}

impl<M: crate::joints::JointModel> std::ops::Deref for VariableTable<M> {
    type Target = Table<M, M::Outputs>;

    // Every variable look-up comes here: the built table's path is inlined, building is not.
    #[inline]
    fn deref(&self) -> &Table<M, M::Outputs> {
        let current = self.table.load(Ordering::Acquire);
        if !current.is_null() {
            // SAFETY: set in build from Box::into_raw, freed only when the library is unloaded.
            return unsafe { &*current };
        }
        self.build()
    }
}

/// An enum of an Integer switch (`valve_type`, `coupling`, ...): its variants inside the
/// crate, the FMI Integer on the wire and in saved states (`serde` as that integer), its
/// values consecutive from the first (the row's range, `WIRE_RANGE`).
#[macro_export]
macro_rules! integer_switch {
    ($(#[$meta:meta])* pub enum $name:ident { $($(#[$variant_meta:meta])* $variant:ident = $value:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
        #[serde(into = "i32", try_from = "i32")]
        pub enum $name {
            $($(#[$variant_meta])* $variant = $value),+
        }

        impl $name {
            const ALL: &'static [$name] = &[$($name::$variant),+];
            /// Its FMI 3.0 enumeration type: the variants by name.
            pub const ENUMERATION: $crate::variables::Enumeration =
                $crate::variables::Enumeration { type_name: stringify!($name), items: &[$((stringify!($variant), $value)),+] };
            /// The first and last value on the wire.
            pub const WIRE_RANGE: [i32; 2] = [Self::ALL[0] as i32, Self::ALL[Self::ALL.len() - 1] as i32];

            /// The variant of a value inside the row's range (the FMI layer and `--set` check it first).
            pub fn from_wire(value: i32) -> Self {
                Self::try_from(value).expect("a value checked against the switch's range")
            }
        }

        impl From<$name> for i32 {
            fn from(value: $name) -> i32 {
                value as i32
            }
        }

        impl TryFrom<i32> for $name {
            type Error = String;
            fn try_from(value: i32) -> Result<Self, String> {
                Self::ALL.iter().copied().find(|v| *v as i32 == value).ok_or_else(|| format!("{} {value} is not one of {:?}", stringify!($name), Self::WIRE_RANGE))
            }
        }
    };
}
