//! The physical elements, one module each: pure functions of their parameters, states
//! and port variables, returning values with their partial derivatives so that the
//! assembled Jacobians stay analytic. Each element declares its parameters beside its
//! equations ([`param`]). No FMI, no I/O, no integration here; the joints in
//! `crate::joints` assemble these.

pub mod param;

pub mod chamber;
pub mod cylinder;
pub mod directional_valve;
pub mod encoder;
pub mod end_stop;
pub mod flow_valve;
pub mod friction;
pub mod hose;
pub mod line_accumulator;
pub mod linear_friction;
pub mod linear_load;
pub mod load;
pub mod loading_device;
pub mod orifice;
pub mod passive_jack;
pub mod pump;
pub mod pressure_valve;
pub mod rotary_vane;
pub mod supply_line;

pub use param::{BoundRow, ParamError, ParamGroup, ParamRow, Parameters};
