//! CEA pressure-control servovalve (seed 000 §4): nonlinear model, frequency responses, linear reduction.
//!
//! - [`params`]: the parameters ([`PvParams::design`] meets the seed's §4.1 requirements,
//!   [`PvParams::leaky_prototype`] has the outlet-to-pilot leakage that caps the prototype);
//! - [`model`]: eqs. 2-24 as pure functions (right-hand side, finite-difference Jacobian) and
//!   an [`crate::integrator::OdeSystem`] for RODAS4;
//! - [`analysis`]: steady states, pressure-gain curve, linearisation, Bode, bandwidth, eq. 30 fit;
//! - [`scenarios`]: [`run_scenarios`] writes the CSVs, SVG plots and a Markdown table.
//!
//! Method and every choice the seed leaves open: docs/pressure-valve.md.

pub mod analysis;
pub mod joint;
pub mod model;
pub mod params;
pub mod scenarios;

pub use analysis::{Eq30, Eq30Fit, GainPoint};
pub use joint::PressureJoint;
pub use model::{PvInputs, PvSystem};
pub use params::{maestro_chamber_volume, PvParams, DEAD_VOLUME_FRACTIONS, LEAKY_C_FB};
pub use scenarios::{run_scenarios, summarize, Summary};
