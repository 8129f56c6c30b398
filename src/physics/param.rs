//! Parameter rows: each element declares its parameters beside its equations, one row
//! per parameter (name, unit, default, admissible range, description) bound to the
//! struct field it describes. Assemblies and the FMU compose these rows by prefix, so
//! name lookup, `--set`, get/set through the FMU, `modelDescription.xml` and the docs all
//! come from the rows, never from positions.

use std::fmt;

/// One parameter of an element: its description and the field it binds to.
#[derive(Clone, Copy)]
pub struct ParamRow<G> {
    /// Name inside the element; the full name is `prefix.name`.
    pub name: &'static str,
    pub unit: &'static str,
    /// Value in the element's default (preset `maestro_water`), in `unit`.
    pub default: f64,
    /// Inclusive admissible range, in `unit`: accepted at both ends, refused beyond.
    pub min: f64,
    pub max: f64,
    /// Tunable during a simulation (FMI variability "tunable"); the others are fixed.
    pub tunable: bool,
    pub description: &'static str,
    pub get: fn(&G) -> f64,
    pub set: fn(&mut G, f64),
}

impl<G> ParamRow<G> {
    /// A fixed (not tunable) parameter.
    #[allow(clippy::too_many_arguments)]
    pub const fn new(name: &'static str, unit: &'static str, default: f64, [min, max]: [f64; 2], description: &'static str, get: fn(&G) -> f64, set: fn(&mut G, f64)) -> Self {
        ParamRow { name, unit, default, min, max, tunable: false, description, get, set }
    }
}

/// A struct of parameters with its rows: an element's parameter group.
pub trait ParamGroup: Sized + 'static {
    /// Prefix of the full names (`friction` in `friction.b_c`).
    const PREFIX: &'static str;
    const ROWS: &'static [ParamRow<Self>];
}

/// Error raised by a parameter that is unknown or outside its range.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamError {
    Unknown(String),
    OutOfRange { name: String, value: f64, allowed: String },
    /// A set of parameters that is inconsistent as a whole.
    Invalid(String),
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::Unknown(name) => write!(f, "unknown parameter '{name}'"),
            ParamError::OutOfRange { name, value, allowed } => {
                write!(f, "parameter {name} = {value} is out of range: must be {allowed}")
            }
            ParamError::Invalid(why) => f.write_str(why),
        }
    }
}

impl std::error::Error for ParamError {}

/// A row of a composed parameter set `T` (an assembly's parameters, the FMU's model),
/// with its full name; get/set reach the element's field through the composition.
pub struct BoundRow<T> {
    pub name: String,
    pub unit: &'static str,
    pub default: f64,
    pub min: f64,
    pub max: f64,
    pub tunable: bool,
    pub description: &'static str,
    get: Box<dyn Fn(&T) -> f64 + Send + Sync>,
    set: Box<dyn Fn(&mut T, f64) + Send + Sync>,
}

impl<T: 'static> BoundRow<T> {
    pub fn get(&self, target: &T) -> f64 {
        (self.get)(target)
    }

    /// Sets the value if it is inside the row's range.
    pub fn set(&self, target: &mut T, value: f64) -> Result<(), ParamError> {
        if !self.admits(value) {
            return Err(self.out_of_range(value));
        }
        (self.set)(target, value);
        Ok(())
    }

    pub fn admits(&self, value: f64) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }

    pub fn out_of_range(&self, value: f64) -> ParamError {
        ParamError::OutOfRange { name: self.name.clone(), value, allowed: format!("in [{}, {}] {}", self.min, self.max, self.unit) }
    }

    /// The row's getter and unchecked setter (a model's variables table owns them).
    #[allow(clippy::type_complexity)]
    pub fn into_accessors(self) -> (Box<dyn Fn(&T) -> f64 + Send + Sync>, Box<dyn Fn(&mut T, f64) + Send + Sync>) {
        (self.get, self.set)
    }

    /// The rows of group `G` inside `T`, reached through `lens`/`lens_mut`.
    pub fn of_group<G: ParamGroup>(lens: fn(&T) -> &G, lens_mut: fn(&mut T) -> &mut G) -> impl Iterator<Item = BoundRow<T>> {
        G::ROWS.iter().map(move |row| {
            let (get, set) = (row.get, row.set);
            BoundRow {
                name: format!("{}.{}", G::PREFIX, row.name),
                unit: row.unit,
                default: row.default,
                min: row.min,
                max: row.max,
                tunable: row.tunable,
                description: row.description,
                get: Box::new(move |t| get(lens(t))),
                set: Box::new(move |t, v| set(lens_mut(t), v)),
            }
        })
    }

    /// This row moved into an outer struct `U` that holds a `T`.
    pub fn lift<U: 'static>(self, lens: fn(&U) -> &T, lens_mut: fn(&mut U) -> &mut T) -> BoundRow<U> {
        let (get, set) = (self.get, self.set);
        BoundRow {
            name: self.name,
            unit: self.unit,
            default: self.default,
            min: self.min,
            max: self.max,
            tunable: self.tunable,
            description: self.description,
            get: Box::new(move |u| get(lens(u))),
            set: Box::new(move |u, v| set(lens_mut(u), v)),
        }
    }
}

/// A composed parameter set: every row of every group it holds.
pub trait Parameters: Sized + 'static {
    fn rows() -> Vec<BoundRow<Self>>;

    /// Sets a parameter by its full name, range-checked.
    fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let row = Self::rows().into_iter().find(|r| r.name == name).ok_or_else(|| ParamError::Unknown(name.to_string()))?;
        row.set(self, value)
    }

    /// Every parameter inside its range.
    fn check_ranges(&self) -> Result<(), ParamError> {
        for row in Self::rows() {
            let value = row.get(self);
            if !row.admits(value) {
                return Err(row.out_of_range(value));
            }
        }
        Ok(())
    }
}

/// Declares an element's parameter struct and its rows in one place:
///
/// ```ignore
/// element_params! {
///     /// doc
///     pub struct FrictionParams = "friction" {
///         b_v: "b_v", "N.m.s/rad", 60.1, [0.0, 1e9], fixed, "Viscous friction coefficient";
///     }
/// }
/// ```
///
/// A row may show its field in milli-units (`"mA" (milli)`: the field holds amperes, the
/// row, its default and its range milliamperes). Fields an element keeps to itself (no row:
/// not a parameter of any joint) follow in `internal { /// doc  field: default; }`.
#[macro_export]
macro_rules! element_params {
    ($(#[$meta:meta])* pub struct $ty:ident = $prefix:literal {
        $($field:ident : $name:literal, $unit:literal $(($scale:ident))?, $default:expr, [$min:expr, $max:expr], $tun:ident, $desc:literal;)*
    } $(internal {
        $($(#[$imeta:meta])* $ifield:ident : $idefault:expr;)*
    })?) => {
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        $(#[$meta])*
        pub struct $ty {
            $(#[doc = $desc] pub $field: f64,)*
            $($($(#[$imeta])* pub $ifield: f64,)*)?
        }

        impl Default for $ty {
            fn default() -> Self {
                $ty {
                    $($field: $crate::element_params!(@field $($scale)?, $default),)*
                    $($($ifield: $idefault,)*)?
                }
            }
        }

        impl $crate::physics::param::ParamGroup for $ty {
            const PREFIX: &'static str = $prefix;
            const ROWS: &'static [$crate::physics::param::ParamRow<Self>] = &[
                $($crate::physics::param::ParamRow {
                    name: $name,
                    unit: $unit,
                    default: $default,
                    min: $min,
                    max: $max,
                    tunable: $crate::element_params!(@tunable $tun),
                    description: $desc,
                    get: |g: &Self| $crate::element_params!(@row $($scale)?, g.$field),
                    set: |g: &mut Self, v| g.$field = $crate::element_params!(@field $($scale)?, v),
                },)*
            ];
        }
    };
    (@tunable tunable) => { true };
    (@tunable fixed) => { false };
    // a row's value in the field's unit, and back
    (@field , $v:expr) => { $v };
    (@field milli, $v:expr) => { $v * 1e-3 };
    (@row , $v:expr) => { $v };
    (@row milli, $v:expr) => { $v * 1e3 };
}
