//! A saved FMU state and its serialized form: a framed, checksummed, self-describing
//! document (magic, format version, payload length, JSON payload, checksum), so that
//! tools can read and check it and a state of another format is refused, never misread.

use super::model_exchange::ContinuousTime;
use super::state_machine::{Phase, Standard};
use crate::joints::{JointDescriptor, Running};
use serde::{Deserialize, Serialize};

/// The part of an instance that an FMU state saves and restores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct InstanceState<M: JointDescriptor> {
    /// Every variable's value: parameters, inputs, start values, switches.
    pub model: M,
    pub tolerance: f64,
    pub start_time: f64,
    /// The running joint, from fmi2ExitInitializationMode on.
    pub joint: Option<M::Running>,
    pub last_successful_time: f64,
    /// Set by doStep's noSetFMUStatePriorToCurrentPoint: the master promised not to go back before it.
    pub no_restore_before: Option<f64>,
    /// Model Exchange's state vector and event latches.
    pub continuous: ContinuousTime,
}

impl<M: JointDescriptor> InstanceState<M> {
    pub fn time(&self) -> f64 {
        self.joint.as_ref().map_or(self.start_time, |j| j.time())
    }
}

/// A saved FMU state (fmi2FMUstate points to one of these).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Snapshot<M: JointDescriptor> {
    pub phase: Phase,
    /// "model" in the serialized form (format 3).
    #[serde(rename = "model")]
    pub state: InstanceState<M>,
}

const STATE_MAGIC: &[u8; 8] = b"WJFMUST\0";
/// The FMI 3.0 FMUs' tag: the same document, refused by the other standard's FMU.
const STATE_MAGIC_FMI3: &[u8; 8] = b"WJFMU3S\0";

const fn state_magic(standard: Standard) -> &'static [u8; 8] {
    match standard {
        Standard::Fmi2 => STATE_MAGIC,
        Standard::Fmi3 => STATE_MAGIC_FMI3,
    }
}
/// Version 4: Model Exchange's state vector and event latches (version 3: the model as
/// element groups and the running joint as one generic joint type).
pub const STATE_FORMAT_VERSION: u32 = 4;

fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x100000001b3))
}

/// Frames a payload as an FMI 2.0 FMU's serialized-state bytes of format `version`, with
/// its length and checksum (public so that tests and fuzzers can craft well-framed, bad payloads).
pub fn frame_state(version: u32, payload: &[u8]) -> Vec<u8> {
    frame_state_of(Standard::Fmi2, version, payload)
}

/// [`frame_state`] with the tag of `standard`'s FMUs.
pub fn frame_state_of(standard: Standard, version: u32, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 28);
    out.extend_from_slice(state_magic(standard));
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    out.extend_from_slice(&fnv64(payload).to_le_bytes());
    out
}

/// The payload of framed bytes of `standard`'s FMUs, checked: magic, version, length, checksum.
fn unframe(bytes: &[u8], standard: Standard) -> Result<&[u8], String> {
    let header = 8 + 4 + 8;
    if bytes.len() < header + 8 {
        return Err(format!("serialized state too short ({} bytes)", bytes.len()));
    }
    if &bytes[..8] != state_magic(standard) {
        let other = match standard {
            Standard::Fmi2 => Standard::Fmi3,
            Standard::Fmi3 => Standard::Fmi2,
        };
        if &bytes[..8] == state_magic(other) {
            return Err(format!("this is a state of the {} FMU; this FMU is {} and reads only its own states", other.name(), standard.name()));
        }
        return Err("not a WaterJoint FMU state (bad magic)".into());
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version != STATE_FORMAT_VERSION {
        return Err(format!("serialized state has format version {version}; this FMU reads version {STATE_FORMAT_VERSION}"));
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    if len != (bytes.len() - header - 8) as u64 {
        return Err(format!("serialized state is truncated or padded: payload {len} bytes, {} present", bytes.len() - header - 8));
    }
    let payload = &bytes[header..bytes.len() - 8];
    let checksum = u64::from_le_bytes(bytes[bytes.len() - 8..].try_into().expect("8 bytes"));
    if checksum != fnv64(payload) {
        return Err("serialized state is corrupted (checksum mismatch)".into());
    }
    Ok(payload)
}

impl<M: JointDescriptor> Snapshot<M> {
    /// The serialized form of the FMI 2.0 FMU.
    pub fn to_bytes(&self) -> Vec<u8> {
        self.to_bytes_of(Standard::Fmi2)
    }

    /// The serialized form of `standard`'s FMU.
    pub fn to_bytes_of(&self, standard: Standard) -> Vec<u8> {
        frame_state_of(standard, STATE_FORMAT_VERSION, &serde_json::to_vec(self).expect("a snapshot always serializes"))
    }

    /// A state of this model written by the FMI 2.0 FMU.
    pub fn from_bytes(bytes: &[u8]) -> Result<Snapshot<M>, String> {
        Self::from_bytes_of(bytes, Standard::Fmi2)
    }

    /// A state of this model written by `standard`'s FMU; a state of another model is
    /// unreadable as this one, a state of the other standard's FMU refused.
    pub fn from_bytes_of(bytes: &[u8], standard: Standard) -> Result<Snapshot<M>, String> {
        let snapshot: Snapshot<M> = serde_json::from_slice(unframe(bytes, standard)?).map_err(|e| format!("serialized state unreadable: {e}"))?;
        snapshot.check(standard)?;
        Ok(snapshot)
    }

    /// A restored state must be one this FMU could have produced.
    fn check(&self, standard: Standard) -> Result<(), String> {
        let m = &self.state;
        let finite = [m.tolerance, m.start_time, m.last_successful_time].iter().all(|v| v.is_finite());
        if !finite || !m.no_restore_before.is_none_or(f64::is_finite) {
            return Err("serialized state holds non-finite values".into());
        }
        if !(m.tolerance > 0.0 && m.tolerance < 1.0) {
            return Err(format!("serialized state has tolerance {} outside (0, 1)", m.tolerance));
        }
        // Before initialisation each value need only be finite (SetReal's rule); after it,
        // the whole model was validated when the joint was built.
        for v in M::variables() {
            if let Some(value) = v.number(&m.model).filter(|v| !v.is_finite()) {
                return Err(format!("serialized state has a non-finite {} = {value}", v.name));
            }
        }
        if let Some(joint) = &m.joint {
            m.model.validate().map_err(|e| format!("serialized state: {e}"))?;
            // Model Exchange's states are the importer's, set by fmi2/3SetContinuousStates: finite
            // is all that asks of them (a solver may step past a floor before the event)
            joint.check(&m.model, !m.continuous.model_exchange).map_err(|e| format!("serialized state: {e}"))?;
            if !M::outputs_finite(joint) {
                return Err("serialized integrator state gives non-finite outputs".into());
            }
        }
        if matches!(self.phase, Phase::Error | Phase::Fatal) {
            return Err("serialized state is in an error state".into());
        }
        m.continuous.check::<M>(self.phase, standard)?;
        let running = [Phase::StepComplete, Phase::StepFailed, Phase::Terminated, Phase::EventMode, Phase::ContinuousTimeMode];
        if m.joint.is_some() != running.contains(&self.phase) {
            return Err("serialized state is inconsistent (phase and integrator state disagree)".into());
        }
        Ok(())
    }
}
