//! Model parameters, presets and their validation.

use serde::{Deserialize, Serialize};
use std::fmt;

pub use crate::param_info::{Bound, ParamInfo};

macro_rules! param_list {
    ($($field:ident : $name:literal, $unit:literal, $default:expr, $bound:ident, $tunable:literal, $desc:literal;)*) => {
        /// Every physical parameter of the joint, in SI units.
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct Params { $(pub $field: f64,)* }

        pub const PARAMS: &[ParamInfo] = &[
            $(ParamInfo { name: $name, unit: $unit, default: $default, bound: Bound::$bound, tunable: $tunable, description: $desc },)*
        ];

        impl Params {
            /// The defaults of preset `maestro_water`.
            pub fn maestro_water() -> Self { Params { $($field: $default,)* } }

            /// Value of parameter number `index` of [`PARAMS`].
            pub fn get_index(&self, index: usize) -> Option<f64> {
                let values = [$(self.$field,)*];
                values.get(index).copied()
            }

            /// Mutable slot of parameter number `index` of [`PARAMS`].
            pub fn slot_index(&mut self, index: usize) -> Option<&mut f64> {
                let slots = [$(&mut self.$field,)*];
                slots.into_iter().nth(index)
            }
        }
    };
}
include!("../param_list.rs");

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

pub fn param_index(name: &str) -> Option<usize> {
    PARAMS.iter().position(|p| p.name == name)
}

/// Names of the presets, the default first.
pub const PRESETS: &[&str] = &["maestro_water", "iha_tapwater"];

/// Input values that differ from the defaults in a preset (supply pressure).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Supply {
    pub p_s: f64,
    pub p_t: f64,
}

impl Params {
    pub fn get(&self, name: &str) -> Option<f64> {
        param_index(name).and_then(|i| self.get_index(i))
    }

    /// Sets a parameter by its spec name. The value is range-checked on its own;
    /// cross-parameter rules are checked by [`Params::validate`].
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let index = param_index(name).ok_or_else(|| ParamError::Unknown(name.to_string()))?;
        let info = &PARAMS[index];
        if !info.bound.admits(value) {
            return Err(ParamError::OutOfRange {
                name: name.to_string(),
                value,
                allowed: info.bound.describe().to_string(),
            });
        }
        *self.slot_index(index).expect("index from PARAMS") = value;
        Ok(())
    }

    /// Parameters and supply of a named preset.
    pub fn preset(name: &str) -> Option<(Params, Supply)> {
        let mut params = Params::maestro_water();
        let mut supply = Supply { p_s: 211e5, p_t: 1e5 };
        match name {
            "maestro_water" => {}
            "iha_tapwater" => {
                supply.p_s = 141e5;
                params.q_rated = 1.6e-4;
                params.f_n = 22.0;
                params.d = 7.5e-5;
                params.j = 31.2;
                params.m_x = 0.0;
                params.b_v = 150.0;
                params.b_c = 0.0;
                params.b_s = 0.0;
            }
            _ => return None,
        }
        Some((params, supply))
    }

    /// Checks every parameter against its range and the cross-parameter rules.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (index, info) in PARAMS.iter().enumerate() {
            let value = self.get_index(index).expect("index from PARAMS");
            if !info.bound.admits(value) {
                return Err(ParamError::OutOfRange {
                    name: info.name.to_string(),
                    value,
                    allowed: info.bound.describe().to_string(),
                });
            }
        }
        if self.theta_min >= self.theta_max {
            return Err(ParamError::OutOfRange {
                name: "actuator.theta_min".into(),
                value: self.theta_min,
                allowed: format!("< actuator.theta_max = {}", self.theta_max),
            });
        }
        Ok(())
    }
}

impl Supply {
    /// p_S > p_T >= p_vap, both finite.
    pub fn validate(&self, p_vap: f64) -> Result<(), ParamError> {
        let out = |name: &str, value: f64, allowed: String| {
            Err(ParamError::OutOfRange { name: name.into(), value, allowed })
        };
        if !self.p_t.is_finite() || self.p_t < p_vap {
            return out("p_T", self.p_t, format!("finite and >= fluid.p_vap = {p_vap}"));
        }
        if !self.p_s.is_finite() || self.p_s <= self.p_t {
            return out("p_S", self.p_s, format!("finite and > p_T = {}", self.p_t));
        }
        Ok(())
    }
}
