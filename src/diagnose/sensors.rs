//! What generated recordings share: the sampling, the pressure transducers (the rig's and
//! the blocked-port bench's are the same 14-bit 350 bar type) and the concealed truth.

use serde::Serialize;
use std::collections::BTreeMap;

pub const SAMPLE_TIME: f64 = 1e-3;
pub const PRESSURE_FULL_SCALE: f64 = 350e5;
pub const PRESSURE_QUANTUM: f64 = PRESSURE_FULL_SCALE / 16384.0;
pub const PRESSURE_NOISE: f64 = 0.15e5;

/// What was recorded and what was concealed (written only to a separate truth file).
#[derive(Debug, Clone, Serialize)]
pub struct Truth {
    pub effect: String,
    pub effect_params: BTreeMap<String, f64>,
    pub nuisance: BTreeMap<String, f64>,
    pub seed: u64,
}

pub fn quantise(value: f64, quantum: f64) -> f64 {
    (value / quantum).round() * quantum
}
