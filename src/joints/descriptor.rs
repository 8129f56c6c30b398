//! A joint's descriptor: what makes a configurable joint that joint, in one impl per joint
//! (beside its rows, [`JointModel`]): its FMU's name and instance magic, its presets, the
//! checks of a configuration and of a step, the words of a failure, the running joint it
//! builds, and what `simulate` reads of an input table. The FMI layer, `simulate`, `api`,
//! `package` and the CLI reach every joint through this trait and [`super::registry`].

use super::model::JointModel;
use super::continuous::AsContinuous;
use super::Running;
use crate::physics::ParamError;
use crate::variables::VariableTable;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fmt::Debug;

pub trait JointDescriptor: JointModel + Clone + PartialEq + Debug + Default + Serialize + DeserializeOwned {
    /// The running joint it builds: one `Joint<A, N>`, or an enum over its assemblies.
    type Running: Running<Self, Self::Outputs> + AsContinuous + Clone + PartialEq + Debug + Serialize + DeserializeOwned;
    /// The FMU's modelName and modelIdentifier (the binary's name inside the FMU).
    const IDENTIFIER: &'static str;
    /// modelDescription's description.
    const DESCRIPTION: &'static str;
    /// The first 8 bytes of an FMU instance of this joint.
    const INSTANCE_MAGIC: u64;
    /// Its presets; the first is the default.
    const PRESETS: &'static [&'static str];
    /// The input variables `simulate` reads from a table's columns besides time.
    const INPUT_COLUMNS: &'static [&'static str];

    /// Its variables, built once (`static TABLE: VariableTable<Self> = VariableTable::new()`).
    fn table() -> &'static VariableTable<Self>;
    /// The preset `name` (supply included), or None if it is not this joint's.
    fn preset(name: &str) -> Option<Self>;
    /// Whether the variable `name` is written into a preset's parameter file (.ssv) besides the supply.
    fn in_preset_file(name: &str) -> bool;
    /// Every check of a configuration before it runs, shared by the FMU, the CLI and the diagnosis.
    fn validate(&self) -> Result<(), ParamError>;
    /// What a step of length `h` needs of the inputs held now.
    fn check_step(&self, h: f64) -> Result<(), ParamError>;
    /// The running joint in its initial state at `t0`.
    fn build(&self, rtol: f64, t0: f64) -> Result<Self::Running, ParamError>;
    /// What most likely made the model unsolvable where an integration stopped, at the
    /// states `names` = `states` (besides states no longer finite, which every joint reports).
    fn failure_causes(&self, names: &[&str], states: &[f64]) -> Vec<String>;
    /// The body of the FMU's documentation/index.html below its title, given its variables and
    /// its presets as HTML.
    fn documentation(variable_rows: &str, preset_items: &str) -> String;

    /// What the inputs held now need besides their ranges (a supply above the tank, say): the
    /// input to blame and why, in the words of a file check.
    fn check_inputs(&self) -> Result<(), (&'static str, String)>;
    /// The command column an input table must have, and why (empty: the joint has one command).
    fn command_column(&self) -> (&'static str, String);

    /// A preset by name among this joint's, or the error that lists them.
    fn preset_named(name: &str) -> Result<Self, String> {
        Self::preset(name).ok_or_else(|| format!("unknown preset '{name}'; known presets: {}", Self::PRESETS.join(", ")))
    }

    /// Where a failed integration stopped and what most likely made the model unsolvable:
    /// the states, the inputs and the causes found (the CLI and the FMU's fmi2Discard alike).
    fn explain_failure(&self, joint: &dyn Running<Self, Self::Outputs>) -> String {
        let point = joint.checkpoint();
        let (names, states) = (joint.state_names(), point.states());
        super::model::failure_context(names, states, &self.inputs_in_words(), self.failure_causes(names, states))
    }

    /// The inputs held now, "u = 0.5, tau_ext = 10 N.m, ...", from their rows.
    fn inputs_in_words(&self) -> String {
        let show = crate::table::show;
        let words: Vec<String> = Self::variables_named(Self::INPUT_COLUMNS)
            .iter()
            .map(|v| {
                let value = show(v.number(self).expect("an input is a number"));
                if crate::variables::has_unit(v.unit) { format!("{} = {value} {}", v.name, v.unit) } else { format!("{} = {value}", v.name) }
            })
            .collect();
        words.join(", ")
    }

    fn outputs_finite(joint: &Self::Running) -> bool {
        Self::first_non_finite(&joint.outputs()).is_none()
    }
}
