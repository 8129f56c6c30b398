//! What the FMI layer needs of a model, and the models this library serves. One shared
//! library is packaged as both FMUs; fmi2Instantiate picks the model whose GUID the
//! importer passes (each FMU's modelDescription carries its own), and every later call
//! finds the model again by the instance's first 8 bytes.

use super::instance::{FmuInstance, Instance};
use super::types::{Fmi2CallbackLogger, Fmi2Component, Fmi2ComponentEnvironment};
use super::variables::{Table, LINEAR_VARIABLES, VARIABLES};
use crate::joints::linear::LinearOutputs;
use crate::joints::linear_model::LinearModel;
use crate::joints::rotary::RotaryOutputs;
use crate::joints::rotary_model::{RotaryModel, RunningJoint};
use crate::joints::continuous::AsContinuous;
use crate::joints::{JointModel, LinearJoint, Running};
use crate::physics::ParamError;
use crate::variables::Variable;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fmt::Debug;

/// A model the FMU serves: its variables table and how its running joint is built,
/// stepped and checked. The FMI layer sees no more of it.
pub trait FmuModel: Clone + PartialEq + Debug + Default + Serialize + DeserializeOwned + 'static {
    type Outputs: Copy;
    type Joint: Running<Self, Self::Outputs> + AsContinuous + Clone + PartialEq + Debug + Serialize + DeserializeOwned;
    /// modelName and modelIdentifier (the binary's name inside the FMU).
    const IDENTIFIER: &'static str;
    /// modelDescription's description.
    const DESCRIPTION: &'static str;
    /// The first 8 bytes of an instance of this model.
    const INSTANCE_MAGIC: u64;

    fn variables() -> Vec<Variable<Self, Self::Outputs>>;
    /// The table, built once.
    fn table() -> &'static Table<Self>;
    /// Every check of a configuration before it runs.
    fn validate(&self) -> Result<(), ParamError>;
    /// What a step of length `h` needs of the inputs held now.
    fn check_step(&self, h: f64) -> Result<(), ParamError>;
    fn build(&self, rtol: f64, t0: f64) -> Result<Self::Joint, ParamError>;
    /// The states, inputs and likely causes of a failed step.
    fn explain_failure(&self, joint: &Self::Joint) -> String;
    fn first_non_finite(outputs: &Self::Outputs) -> Option<(&'static str, f64)>;

    fn outputs_finite(joint: &Self::Joint) -> bool {
        Self::first_non_finite(&joint.outputs()).is_none()
    }
}

impl FmuModel for RotaryModel {
    type Outputs = RotaryOutputs;
    type Joint = RunningJoint;
    const IDENTIFIER: &'static str = "WaterJoint";
    const DESCRIPTION: &'static str = "Water-hydraulic robot joint: a four-way flow servovalve (spec v1) or the CEA pressure servovalve (valve_type) driving a rotary vane actuator with its load";
    const INSTANCE_MAGIC: u64 = 0x5741_5445_524a_4f49; // "WATERJOI"

    fn variables() -> Vec<Variable<Self, RotaryOutputs>> {
        <RotaryModel as JointModel>::variables()
    }
    fn table() -> &'static Table<Self> {
        &VARIABLES
    }
    fn validate(&self) -> Result<(), ParamError> {
        RotaryModel::validate(self)
    }
    fn check_step(&self, h: f64) -> Result<(), ParamError> {
        RotaryModel::check_step(self, h)
    }
    fn build(&self, rtol: f64, t0: f64) -> Result<RunningJoint, ParamError> {
        RotaryModel::build(self, rtol, t0)
    }
    fn explain_failure(&self, joint: &RunningJoint) -> String {
        RotaryModel::explain_failure(self, joint.get(), self.start.theta_0)
    }
    fn first_non_finite(outputs: &RotaryOutputs) -> Option<(&'static str, f64)> {
        <RotaryModel as JointModel>::first_non_finite(outputs)
    }
}

impl FmuModel for LinearModel {
    type Outputs = LinearOutputs;
    type Joint = LinearJoint;
    const IDENTIFIER: &'static str = "WaterLinearJoint";
    const DESCRIPTION: &'static str = "Water-hydraulic linear joint (seed 000 §5): a flow servovalve fed through a passive jack drives a single-rod primary jack moving the joint's section";
    const INSTANCE_MAGIC: u64 = 0x5741_5445_524c_494e; // "WATERLIN"

    fn variables() -> Vec<Variable<Self, LinearOutputs>> {
        <LinearModel as JointModel>::variables()
    }
    fn table() -> &'static Table<Self> {
        &LINEAR_VARIABLES
    }
    fn validate(&self) -> Result<(), ParamError> {
        LinearModel::validate(self)
    }
    fn check_step(&self, h: f64) -> Result<(), ParamError> {
        LinearModel::check_step(self, h)
    }
    fn build(&self, rtol: f64, t0: f64) -> Result<LinearJoint, ParamError> {
        LinearModel::build(self, rtol, t0)
    }
    fn explain_failure(&self, joint: &LinearJoint) -> String {
        LinearModel::explain_failure(self, joint)
    }
    fn first_non_finite(outputs: &LinearOutputs) -> Option<(&'static str, f64)> {
        <LinearModel as JointModel>::first_non_finite(outputs)
    }
}

/// The identifiers and GUIDs of the models served, for messages.
pub fn served() -> String {
    format!("{} {}, {} {}", RotaryModel::IDENTIFIER, RotaryModel::table().guid, LinearModel::IDENTIFIER, LinearModel::table().guid)
}

/// A new instance of the model with this GUID, or None for a GUID of no model served.
pub fn instantiate(guid: &str, name: String, logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment, logging_on: bool) -> Option<Fmi2Component> {
    fn boxed<M: FmuModel>(name: String, logger: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment, logging_on: bool) -> Fmi2Component {
        Box::into_raw(Box::new(Instance::<M>::new(name, logger, environment, logging_on))) as Fmi2Component
    }
    if guid == RotaryModel::table().guid {
        Some(boxed::<RotaryModel>(name, logger, environment, logging_on))
    } else if guid == LinearModel::table().guid {
        Some(boxed::<LinearModel>(name, logger, environment, logging_on))
    } else {
        None
    }
}

/// The live instance behind a component, by its magic; None for NULL or anything else.
///
/// # Safety
/// A non-NULL `c` points to at least 8 readable bytes (the FMI contract: a component
/// returned by fmi2Instantiate and not yet freed).
pub unsafe fn resolve(c: Fmi2Component) -> Option<*mut dyn FmuInstance> {
    if c.is_null() {
        return None;
    }
    // SAFETY: the caller's contract; Instance is repr(C) with its magic first.
    match unsafe { *(c as *const u64) } {
        RotaryModel::INSTANCE_MAGIC => Some(c as *mut Instance<RotaryModel> as *mut dyn FmuInstance),
        LinearModel::INSTANCE_MAGIC => Some(c as *mut Instance<LinearModel> as *mut dyn FmuInstance),
        _ => None,
    }
}
