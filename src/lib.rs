//! WaterJoint: a water-hydraulic robot joint (a servovalve driving a rotary vane
//! actuator with its load) as a simulation component. Layers, from the bottom
//! (docs/architecture.md): `physics` (elements) -> `joints` (assemblies, the one joint
//! type) -> `integrator` -> `fmi` and `diagnose` -> `api` -> `cli` (and the Python
//! binding, python/).

pub mod api;
pub mod atomic_file;
pub mod cli;
pub mod diagnose;
pub mod fmi;
pub mod integrator;
pub mod joints;
pub mod least_squares;
pub mod package;
pub mod physics;
pub mod valve_study;
pub mod simulate;
pub mod ssv;
pub mod variables;
pub mod table;
