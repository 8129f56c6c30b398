//! FMI 2.0 Co-Simulation layer, split by concern; it knows no physics, only each joint's
//! descriptor (`joints::JointDescriptor`: its variables table and its running joint; one
//! library serves every registered joint's FMU, the joint chosen by the GUID given to
//! fmi2Instantiate, [`served`]):
//! - [`state_machine`]: the states and each call's allowed-state mask;
//! - [`variables`]: the table, looked up by value reference; [`model_description`]: its XML and GUID;
//! - [`instance`]: the calls' semantics; [`saved_state`]: FMU states and their serialized form;
//! - [`logging`]: the importer's logger; [`exports`]: the C ABI, pointer checks and panic barrier.

pub mod exports;
pub mod instance;
pub mod logging;
pub mod model_description;
pub mod saved_state;
pub mod served;
pub mod state_machine;
pub mod types;
pub mod variables;

pub use model_description::guid;
pub use variables::guid_of;
