//! What the rotary joints share: the vane actuator with its load (inertia, gravity,
//! friction, end stops) behind either valve, their inputs, outputs, start values and
//! the presets.

use crate::physics::chamber::FluidParams;
use crate::physics::end_stop::EndStopParams;
use crate::physics::friction::FrictionParams;
use crate::physics::load::LoadParams;
use crate::physics::param::{BoundRow, ParamError, ParamGroup, Parameters};
use crate::physics::rotary_vane::VaneParams;
use serde::{Deserialize, Serialize};

/// A rotary joint's parameters: a valve `V` and the vane actuator with its load.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RotaryParams<V> {
    pub valve: V,
    pub actuator: VaneParams,
    pub fluid: FluidParams,
    pub load: LoadParams,
    pub friction: FrictionParams,
    pub stop: EndStopParams,
}

impl<V: ParamGroup> Parameters for RotaryParams<V> {
    fn rows() -> Vec<BoundRow<Self>> {
        let mut rows: Vec<BoundRow<Self>> = BoundRow::of_group(|p: &Self| &p.valve, |p| &mut p.valve).collect();
        rows.extend(BoundRow::of_group(|p: &Self| &p.actuator, |p| &mut p.actuator));
        rows.extend(BoundRow::of_group(|p: &Self| &p.fluid, |p| &mut p.fluid));
        rows.extend(BoundRow::of_group(|p: &Self| &p.load, |p| &mut p.load));
        rows.extend(BoundRow::of_group(|p: &Self| &p.friction, |p| &mut p.friction));
        rows.extend(BoundRow::of_group(|p: &Self| &p.stop, |p| &mut p.stop));
        rows
    }
}

impl<V: ParamGroup> RotaryParams<V> {
    /// Every row in range and the stroke consistent.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        self.check_stroke()
    }

    /// The stroke's ends in order (the cross-check the rows' ranges cannot make).
    pub fn check_stroke(&self) -> Result<(), ParamError> {
        let a = &self.actuator;
        if a.theta_min >= a.theta_max {
            return Err(ParamError::OutOfRange {
                name: "actuator.theta_min".into(),
                value: a.theta_min,
                allowed: format!("< actuator.theta_max = {}", a.theta_max),
            });
        }
        Ok(())
    }
}

/// Supply and tank pressures (absolute).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Supply {
    pub p_s: f64,
    pub p_t: f64,
}

impl Supply {
    /// p_S > p_T >= p_vap, both finite.
    pub fn validate(&self, p_vap: f64) -> Result<(), ParamError> {
        let out = |name: &str, value: f64, allowed: String| Err(ParamError::OutOfRange { name: name.into(), value, allowed });
        if !self.p_t.is_finite() || self.p_t < p_vap {
            return out("p_T", self.p_t, format!("finite and >= fluid.p_vap = {p_vap}"));
        }
        if !self.p_s.is_finite() || self.p_s <= self.p_t {
            return out("p_S", self.p_s, format!("finite and > p_T = {}", self.p_t));
        }
        Ok(())
    }
}

/// Inputs of a rotary joint, held over an interval. `u` reaches only the flow
/// servovalve, `i_ma` only the pressure servovalve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotaryInputs {
    pub u: f64,
    /// Torque-motor current [mA].
    pub i_ma: f64,
    pub tau_ext: f64,
    pub p_s: f64,
    pub p_t: f64,
}

impl RotaryInputs {
    pub fn new(u: f64, tau_ext: f64, supply: Supply) -> Self {
        RotaryInputs { u, i_ma: 0.0, tau_ext, p_s: supply.p_s, p_t: supply.p_t }
    }

    pub fn supply(&self) -> Supply {
        Supply { p_s: self.p_s, p_t: self.p_t }
    }

    pub fn with_supply(self, supply: Supply) -> Self {
        RotaryInputs { p_s: supply.p_s, p_t: supply.p_t, ..self }
    }
}

/// Start values; `None` pressures mean the null-valve balance (p_S + p_T)/2.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RotaryInitial {
    /// Spool position of the flow servovalve.
    pub x_v: f64,
    pub p_a: Option<f64>,
    pub p_b: Option<f64>,
    pub theta: f64,
    pub omega: f64,
}

impl RotaryInitial {
    pub fn pressures(&self, supply: Supply) -> (f64, f64) {
        let balance = 0.5 * (supply.p_s + supply.p_t);
        (self.p_a.unwrap_or(balance), self.p_b.unwrap_or(balance))
    }
}

/// Everything a rotary joint reports besides its states; each valve fills its own.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RotaryOutputs {
    pub theta: f64,
    pub omega: f64,
    pub p_a: f64,
    pub p_b: f64,
    /// Flow servovalve: spool position seen by the metering edges.
    pub x_v: f64,
    pub tau_hyd: f64,
    pub tau_fric: f64,
    /// Net valve flows into chambers A and B.
    pub q_a: f64,
    pub q_b: f64,
    /// Flow drawn from supply and returned to tank.
    pub q_s: f64,
    pub q_t: f64,
    /// Cross-vane leakage from A to B.
    pub q_l: f64,
    /// Pressure servovalve: spool displacement [m] and pilot pressure difference P' - P'' [Pa].
    pub x_s: f64,
    pub dp_pilot: f64,
}

impl RotaryOutputs {
    /// The outputs that are states of every rotary assembly; the others NaN (not evaluated).
    pub fn of_states(p_a: f64, p_b: f64, theta: f64, omega: f64) -> Self {
        let nan = f64::NAN;
        RotaryOutputs {
            theta,
            omega,
            p_a,
            p_b,
            x_v: nan,
            tau_hyd: nan,
            tau_fric: nan,
            q_a: nan,
            q_b: nan,
            q_s: nan,
            q_t: nan,
            q_l: nan,
            x_s: nan,
            dp_pilot: nan,
        }
    }
}

/// The vane's angular acceleration from the chamber pressures and the load torques, its
/// derivatives d/d(p_A, p_B, theta, omega), and the friction torque.
pub struct VaneMotion {
    pub acceleration: f64,
    pub d_acceleration: [f64; 4],
    pub tau_fric: f64,
}

/// Torque balance J omega' = tau_hyd - tau_f - tau_g - tau_offset + tau_ext + tau_stop.
#[inline(always)]
pub fn vane_motion<V>(p: &RotaryParams<V>, p_a: f64, p_b: f64, theta: f64, omega: f64, tau_ext: f64) -> VaneMotion {
    let (tau_f, dtau_f) = p.friction.torque(omega);
    let (tau_g, dtau_g) = p.load.gravity(theta);
    let (tau_stop, dtau_stop) = p.stop.torque(theta, omega, p.actuator.theta_min, p.actuator.theta_max);
    let torque = p.actuator.torque(p_a, p_b) - tau_f - tau_g - p.load.tau_offset + tau_ext + tau_stop;
    let (d, j) = (p.actuator.d, p.load.j);
    VaneMotion {
        acceleration: torque / j,
        d_acceleration: [d / j, -d / j, (-dtau_g + dtau_stop[0]) / j, (-dtau_f + dtau_stop[1]) / j],
        tau_fric: tau_f,
    }
}

/// Names of the presets of the rotary joints, the default first.
pub const PRESETS: &[&str] = &["maestro_water", "iha_tapwater"];

/// Applies the actuator and load part of a preset (the element defaults are
/// `maestro_water`) and its supply; false for an unknown name.
pub fn apply_preset<V>(name: &str, params: &mut RotaryParams<V>, supply: &mut Supply) -> bool {
    match name {
        "maestro_water" => true,
        "iha_tapwater" => {
            supply.p_s = 141e5;
            params.actuator.d = 7.5e-5;
            params.load.j = 31.2;
            params.load.m_x = 0.0;
            params.friction.b_v = 150.0;
            params.friction.b_c = 0.0;
            params.friction.b_s = 0.0;
            true
        }
        _ => false,
    }
}

/// The supply of every preset before `apply_preset`.
pub const DEFAULT_SUPPLY: Supply = Supply { p_s: 211e5, p_t: 1e5 };

/// The continuous states of the rotary FMU: those of every rotary assembly (the flow
/// servovalve's spool, the pressure servovalve's full and reduced pilot stages, the
/// chambers and the vane), each once.
pub mod states {
    pub const X_V: usize = 0;
    pub const V_V: usize = 1;
    pub const X_F: usize = 2;
    pub const V_F: usize = 3;
    pub const P_R: usize = 4;
    pub const P_L: usize = 5;
    pub const P_MEAN: usize = 6;
    pub const X_S: usize = 7;
    pub const V_S: usize = 8;
    pub const P_A: usize = 9;
    pub const P_B: usize = 10;
    pub const THETA: usize = 11;
    pub const OMEGA: usize = 12;
    pub const LAYOUT: crate::joints::continuous::Layout = crate::joints::continuous::Layout {
        states: &["x_v", "v_v", "x_f", "v_f", "P'", "P''", "P_mean", "x_s", "v_s", "p_A", "p_B", "theta", "omega"],
        variables: &[
            ("state.x_v", "1"),
            ("state.v_v", "1/s"),
            ("state.x_f", "m"),
            ("state.v_f", "m/s"),
            ("state.P_R", "Pa"),
            ("state.P_L", "Pa"),
            ("state.P_mean", "Pa"),
            ("state.x_s", "m"),
            ("state.v_s", "m/s"),
            ("state.p_A", "Pa"),
            ("state.p_B", "Pa"),
            ("state.theta", "rad"),
            ("state.omega", "rad/s"),
        ],
        floors: &[P_R, P_L, P_MEAN, P_A, P_B],
    };
}

/// The inputs of the rotary assemblies as numbers, in the order of the FMU's inputs.
pub const INPUTS: &[&str] = &["u", "tau_ext", "p_S", "p_T", "i"];

impl RotaryInputs {
    pub fn values(&self) -> [f64; crate::joints::continuous::MAX_INPUTS] {
        [self.u, self.tau_ext, self.p_s, self.p_t, self.i_ma]
    }

    pub fn from_values([u, tau_ext, p_s, p_t, i_ma]: &[f64; crate::joints::continuous::MAX_INPUTS]) -> Self {
        RotaryInputs { u: *u, i_ma: *i_ma, tau_ext: *tau_ext, p_s: *p_s, p_t: *p_t }
    }
}

impl<V> RotaryParams<V> {
    /// Nominals of the chambers and the vane: pressures about p_S, the angle about the
    /// stroke, the speed about `speed` (the valve's no-load speed).
    pub fn vane_nominals(&self, p_s: f64, speed: f64) -> [f64; 4] {
        let a = &self.actuator;
        [p_s, p_s, 0.5 * (a.theta_max - a.theta_min), speed]
    }

    /// Where the end stops engage.
    pub fn stops(&self) -> (f64, f64) {
        (self.actuator.theta_min + self.stop.cushion, self.actuator.theta_max - self.stop.cushion)
    }
}

impl crate::joints::continuous::AsContinuous for crate::joints::rotary_model::RunningJoint {
    const LAYOUT: &'static crate::joints::continuous::Layout = &states::LAYOUT;
    const INPUTS: &'static [&'static str] = &["u", "tau_ext", "p_S", "p_T", "i", "theta_in", "omega_in"];
    fn continuous(&self) -> &dyn crate::joints::continuous::ContinuousJoint {
        use crate::joints::rotary_model::RunningJoint as R;
        match self {
            R::Flow(j) => j,
            R::Pressure(j) => j,
            R::ReducedPressure(j) => j,
        }
    }
    fn continuous_mut(&mut self) -> &mut dyn crate::joints::continuous::ContinuousJoint {
        use crate::joints::rotary_model::RunningJoint as R;
        match self {
            R::Flow(j) => j,
            R::Pressure(j) => j,
            R::ReducedPressure(j) => j,
        }
    }
    fn configurations() -> Vec<Self> {
        use crate::joints::rotary_model::{PilotModel, RotaryCoupling, RotaryModel, ValveType};
        use crate::joints::JointDescriptor;
        let mut joints = vec![];
        for coupling in [RotaryCoupling::Torque, RotaryCoupling::Motion] {
            for (valve_type, pilot_model) in [(ValveType::Flow, PilotModel::Reduced), (ValveType::Pressure, PilotModel::Full), (ValveType::Pressure, PilotModel::Reduced)] {
                let model = RotaryModel { valve_type, pilot_model, coupling, ..RotaryModel::default() };
                joints.push(JointDescriptor::build(&model, 1e-6, 0.0).expect("the default model builds"));
            }
        }
        joints
    }
}
