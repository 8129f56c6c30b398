//! FMI 2.0 Co-Simulation layer: the variables table, instances and the C ABI.

pub mod exports;
pub mod instance;
pub mod types;
pub mod var_table;

include!(concat!(env!("OUT_DIR"), "/guid.rs"));
