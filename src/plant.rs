//! A running joint of either valve type: what the FMU steps.

use crate::integrator::IntegrationError;
use crate::joint::{Joint, Motion};
use crate::physics::{Inputs, Params};
use crate::pressure_valve::PressureJoint;
use serde::{Deserialize, Serialize};

/// Number of outputs: `physics::OUTPUT_NAMES`, then the pressure servovalve's x_s and dp_pilot.
pub const N_OUTPUTS: usize = crate::physics::OUTPUT_NAMES.len() + 2;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Plant {
    /// The four-way flow servovalve of spec v1.
    Flow(Joint),
    /// The CEA pressure-control servovalve (seed 000 §4).
    Pressure(PressureJoint),
}

impl Plant {
    pub fn params(&self) -> &Params {
        match self {
            Plant::Flow(j) => &j.params,
            Plant::Pressure(j) => &j.params,
        }
    }

    pub fn params_mut(&mut self) -> &mut Params {
        match self {
            Plant::Flow(j) => &mut j.params,
            Plant::Pressure(j) => &mut j.params,
        }
    }

    pub fn time(&self) -> f64 {
        match self {
            Plant::Flow(j) => j.time(),
            Plant::Pressure(j) => j.time(),
        }
    }

    /// Holds new inputs (the current reaches only the pressure servovalve) and the imposed motion.
    pub fn set_inputs(&mut self, inputs: Inputs, current_ma: f64, motion: Option<Motion>) {
        match self {
            Plant::Flow(j) => {
                j.inputs = inputs;
                j.motion = motion;
            }
            Plant::Pressure(j) => {
                j.inputs = inputs;
                j.current_ma = current_ma;
                j.motion = motion;
            }
        }
    }

    pub fn inputs(&self) -> (Inputs, Option<f64>) {
        match self {
            Plant::Flow(j) => (j.inputs, None),
            Plant::Pressure(j) => (j.inputs, Some(j.current_ma)),
        }
    }

    pub fn motion(&self) -> Option<Motion> {
        match self {
            Plant::Flow(j) => j.motion,
            Plant::Pressure(j) => j.motion,
        }
    }

    pub fn rtol(&self) -> f64 {
        match self {
            Plant::Flow(j) => j.rtol,
            Plant::Pressure(j) => j.rtol,
        }
    }

    pub fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        match self {
            Plant::Flow(j) => j.advance_to(t_end),
            Plant::Pressure(j) => j.advance_to(t_end),
        }
    }

    /// The integrator's time, step and states.
    pub fn integrator_values(&self) -> Vec<f64> {
        let (t, h, y): (f64, f64, &[f64]) = match self {
            Plant::Flow(j) => (j.state.t, j.state.h, &j.state.y),
            Plant::Pressure(j) => (j.state.t, j.state.h, &j.state.y),
        };
        [t, h].into_iter().chain(y.iter().copied()).collect()
    }

    /// Every output, in value-reference order.
    pub fn outputs(&self) -> [f64; N_OUTPUTS] {
        let (outputs, extra) = match self {
            Plant::Flow(j) => (j.outputs(), [0.0; 2]),
            Plant::Pressure(j) => j.outputs(),
        };
        let mut all = [0.0; N_OUTPUTS];
        let n = crate::physics::OUTPUT_NAMES.len();
        all[..n].copy_from_slice(&outputs.values());
        all[n..].copy_from_slice(&extra);
        all
    }

    /// Checks every parameter of the plant.
    pub fn validate(&self) -> Result<(), String> {
        self.params().validate().map_err(|e| e.to_string())?;
        match self {
            Plant::Flow(_) => Ok(()),
            Plant::Pressure(j) => j.valve.validate(),
        }
    }
}
