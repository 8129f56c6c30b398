//! A closed-centre 4/3 on/off directional valve switched from a signed command: above the
//! dead band P -> A and B -> T, below it P -> B and A -> T, inside it centred with every port
//! closed (both lines locked). The switching time delays the command the valve acts on.

use serde::{Deserialize, Serialize};

crate::element_params! {
    /// The directional valve's parameters (`valve.*`).
    pub struct DirectionalValveParams = "valve" {
        u_deadband: "u_deadband", "1", 112.0, [0.0, 1e6], fixed, "Dead band of the command: |u| at or below it centres the valve";
        t_switch: "t_switch", "s", 0.0, [0.0, 1.0], fixed, "Switching time: the valve acts on the command this long ago";
    }
}

/// Where the spool sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ValvePosition {
    /// P -> A, B -> T.
    Extend,
    /// Every port closed.
    Centre,
    /// P -> B, A -> T.
    Retract,
}

impl DirectionalValveParams {
    /// The spool position for command `u` (already delayed by `t_switch`).
    pub fn position(&self, u: f64) -> ValvePosition {
        if u > self.u_deadband {
            ValvePosition::Extend
        } else if u < -self.u_deadband {
            ValvePosition::Retract
        } else {
            ValvePosition::Centre
        }
    }
}

impl ValvePosition {
    /// Line flows (into A, into B) for a pump delivering `q` from T to P.
    #[inline]
    pub fn line_flows(self, q: f64) -> (f64, f64) {
        match self {
            ValvePosition::Extend => (q, -q),
            ValvePosition::Retract => (-q, q),
            ValvePosition::Centre => (0.0, 0.0),
        }
    }

    /// +1 when P meets A, -1 when P meets B, 0 centred: the sign of the pump's rise p_A - p_B.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            ValvePosition::Extend => 1.0,
            ValvePosition::Retract => -1.0,
            ValvePosition::Centre => 0.0,
        }
    }
}
