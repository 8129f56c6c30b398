//! Analyses of CEA's pressure-control servovalve (seed 000 §4) on its own, on blocked or
//! open ports; the valve's equations are the element `crate::physics::pressure_valve`.
//!
//! - [`analysis`]: steady states, pressure-gain curve, linearisation, Bode, bandwidth, eq. 30 fit;
//! - [`scenarios`]: [`run_scenarios`] writes the CSVs, SVG plots and a Markdown table.
//!
//! Method and every choice the seed leaves open: docs/pressure-valve.md.

pub mod analysis;
pub mod scenarios;

pub use analysis::{Eq30, Eq30Fit, GainPoint};
pub use scenarios::{run_scenarios, summarize, Summary};
