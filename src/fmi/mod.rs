//! FMI 2.0 and FMI 3.0 layer (Co-Simulation and Model Exchange), split by concern; the
//! `*3` modules are what FMI 3.0 adds over the same instance; it knows no physics, only each joint's
//! descriptor (`joints::JointDescriptor`: its variables table and its running joint; one
//! library serves every registered joint's FMU, the joint chosen by the GUID given to
//! fmi2Instantiate, [`served`]):
//! - [`state_machine`]: the states and each call's allowed-state mask;
//! - [`variables`]: the table, looked up by value reference; [`model_description`]: its XML and GUID;
//! - [`instance`]: the calls' semantics; [`saved_state`]: FMU states and their serialized form;
//! - [`logging`]: the importer's logger; [`exports`]: the C ABI, pointer checks and panic barrier.
//! - FMI 3.0: [`exports3`] (its C ABI), [`instance3`] (its value references, Event Mode and
//!   early return in Co-Simulation), [`state_machine3`], [`variables3`], [`model_description3`].

pub mod continuous_states;
pub mod exports;
pub mod exports3;
pub mod instance;
pub mod instance3;
pub mod logging;
pub mod model_description;
pub mod model_description3;
pub mod model_exchange;
pub mod saved_state;
pub mod served;
pub mod state_machine;
pub mod state_machine3;
pub mod types;
pub mod types3;
pub mod variables;
pub mod variables3;

pub use model_description::guid;
pub use variables::guid_of;
