//! Static description of a model parameter. Shared verbatim with build.rs
//! (which includes this file), so it depends on nothing but core.

/// Admissible range of a parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    Positive,
    NonNegative,
    Finite,
}

impl Bound {
    pub fn admits(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Bound::Positive => value > 0.0,
                Bound::NonNegative => value >= 0.0,
                Bound::Finite => true,
            }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Bound::Positive => "finite and > 0",
            Bound::NonNegative => "finite and >= 0",
            Bound::Finite => "finite",
        }
    }
}

/// Static description of one parameter, as listed in `src/param_list.rs`.
#[derive(Debug, Clone, Copy)]
pub struct ParamInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub default: f64,
    pub bound: Bound,
    /// Tunable during a simulation (FMI variability "tunable"); the others are fixed.
    pub tunable: bool,
    pub description: &'static str,
}

