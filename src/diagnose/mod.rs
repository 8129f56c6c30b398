//! Mismatch diagnosis: locate where a recording and the model differ, name the
//! missing physics, fit it, and show the fit improve on held-out data.
//!
//! One pipeline (`pipeline`) runs the stages on any bench: the rotary joint on its
//! rig (`rig`) and the pressure servovalve on blocked ports (`valve`). What the stages
//! share is written once: reading (`recording_reader`), noise, the evidence rule
//! (`evidence`), mismatch windows (`locate`), the report writer (`report`), and the
//! crate's one least-squares solver (`crate::least_squares`). `docs/diagnosis.md`
//! describes the stages, the bench trait, and how to add a candidate or a bench.

pub mod eha;
pub mod evidence;
pub mod joint_bench;
pub mod linear;
pub mod locate;
pub mod noise;
pub mod pipeline;
pub mod recording_reader;
pub mod recording_units;
pub mod report;
pub mod rig;
pub mod sampling;
pub mod sensors;
pub mod valve;
