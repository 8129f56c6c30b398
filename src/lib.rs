//! WaterJoint: a water-hydraulic robot joint (four-way servovalve driving a
//! rotary vane actuator) as a simulation component.

pub mod integrator;
pub mod least_squares;
pub mod joint;
pub mod physics;
pub mod plant;
pub mod pressure_valve;
pub mod simulate;
pub mod table;
pub mod cli;
pub mod diagnose;
pub mod fmi;
pub mod package;
pub mod param_info;
