//! Parameters of the CEA water pressure-control servovalve (seed 000 §4.3) and of its
//! blocked-port test load. SI units throughout; the choices are explained in
//! docs/pressure-valve.md.

use crate::physics::param::{ParamGroup, ParamRow};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Every physical parameter of the pressure servovalve, in SI units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PvParams {
    // --- fluid and supply (WaterJoint spec v1) ---
    /// Effective bulk modulus [Pa].
    pub beta: f64,
    /// Density [kg/m3].
    pub rho: f64,
    /// Dynamic viscosity [Pa.s].
    pub mu: f64,
    /// Supply pressure, absolute [Pa].
    pub p_s: f64,
    /// Return (tank) pressure, absolute [Pa].
    pub p_t: f64,
    /// Laminar/turbulent transition pressure of every orifice law [Pa].
    pub p_tr: f64,

    // --- torque motor and armature-flapper, eq. 4 (referred to the nozzle) ---
    /// Effective mass of armature + flapper at the nozzle, J_p / L_n^2 [kg].
    pub m_f: f64,
    /// Damping at the nozzle, B_p / L_n^2 [N.s/m].
    pub b_f: f64,
    /// Flexure-tube (pivot) stiffness at the nozzle, K_p / L_n^2 [N/m].
    pub k_f: f64,
    /// Magnetic (negative) stiffness K_gf L_g / L_n [N/m]; K_f' = k_f - k_m.
    pub k_m: f64,
    /// Magnetic force per current K_gi L_g / L_n [N/A].
    pub k_g: f64,
    /// Null bias of the torque motor, as a current added to the command [A] (0 by design).
    #[serde(default)]
    pub i_0: f64,
    /// Rated current [A]: the servo-amplifier limits the command to +-i_rated in the joint
    /// (the valve analyses of this module drive the bare valve).
    #[serde(default = "rated_current")]
    pub i_rated: f64,

    // --- flapper-nozzle amplifier, eqs. 6-7 ---
    /// Nozzle diameter D_m [m] (curtain area pi D_m (x_fo -+ x_f), force area pi D_m^2/4).
    pub d_n: f64,
    /// Null flapper-nozzle gap x_fo [m].
    pub x_fo: f64,
    /// Nozzle discharge coefficient C_df.
    pub c_df: f64,
    /// Supply (fixed) orifice diameter [m].
    pub d_o: f64,
    /// Supply orifice discharge coefficient C_do.
    pub c_do: f64,
    /// Pilot chamber volume at null V'_0 = V''_0 [m3].
    pub v_p0: f64,
    /// Diameter D_b of the annulus through which each pilot chamber leaks to return [m].
    pub d_b: f64,
    /// Initial length L_lo of that annulus [m].
    pub l_lo: f64,
    /// Radial clearance C_r of spool and bore [m] (pilot leakage, viscous friction, flow-force correction).
    pub c_r: f64,

    // --- spool, eqs. 10-12 ---
    /// Spool mass [kg].
    pub m_s: f64,
    /// Spool diameter d_s [m]; the pilot area is A_1 = pi d_s^2 / 4.
    pub d_s: f64,
    /// Diameter of the load-pressure feedback pistons [m]; A_2 = pi d_fb^2 / 4.
    pub d_fb: f64,
    /// Stiffness of ONE centring spring K_S [N/m] (eq. 10 uses 2 K_S).
    pub k_s: f64,
    /// Length L_s of the spool's sliding contact for viscous friction [m].
    pub l_s: f64,
    /// Jet discharge coefficient C_dj.
    pub c_dj: f64,
    /// Velocity coefficient C_v (the seed's value 2 includes Merritt's factor 2).
    pub c_v: f64,
    /// Mean jet angle alpha [rad] (fixed at its maximum, 69 deg).
    pub alpha: f64,
    /// Damping length L_p of the transient flow force [m].
    pub l_p: f64,
    /// Static (dry) friction of the spool in its bore [N]; sets the threshold / resolution.
    pub f_stiction: f64,

    // --- controlled ports, eqs. 14-21 ---
    /// Area gradient (port width) w of each metering edge [m].
    pub w: f64,
    /// Discharge coefficient of the metering edges.
    pub c_d: f64,
    /// Leakage opening x_o of the combined leakage/orifice law [m].
    pub x_o: f64,
    /// Closing-edge coefficient k of eqs. 18-21 (1 makes the law C1 at null).
    pub k_edge: f64,
    /// Volume of each port cavity V_1F = V_2F at null, valve and drilled block [m3].
    pub v_port: f64,

    // --- leakage from the outlets toward the pilot area (the prototype's shortfall) ---
    /// Radial clearance of the feedback pistons [m].
    pub c_fb: f64,
    /// Sealing length of the feedback pistons between outlet and pilot chamber [m].
    pub l_fb: f64,

    // --- load: actuator chambers or dead volumes, eqs. 22-24 ---
    /// Dead volume connected to each outlet [m3].
    pub v_dead: f64,
    /// Cross-vane leakage area A_f of eq. 24 [m2] (0: separate dead volumes of the mock-up).
    pub a_f: f64,
    /// Area of an orifice from each outlet to the return [m2] (0: blocked ports; large: open ports).
    pub a_out: f64,
}

impl PvParams {
    /// The design: parameters chosen to meet the seed's §4.1 requirements.
    pub fn design() -> Self {
        PvParams {
            beta: 1.5e9,
            rho: 998.0,
            mu: 1.0e-3,
            p_s: 211e5,
            p_t: 1e5,
            p_tr: 0.5e5,

            m_f: 2.5e-3,
            b_f: 8.0,
            k_f: 8.0e4,
            k_m: 3.0e4,
            k_g: 130.0,
            i_0: 0.0,
            i_rated: rated_current(),

            d_n: 0.3e-3,
            x_fo: 30e-6,
            c_df: 0.61,
            d_o: 0.19e-3,
            c_do: 0.61,
            v_p0: 0.2e-6,
            d_b: 4.0e-3,
            l_lo: 4.0e-3,
            c_r: 3.0e-6,

            m_s: 3.0e-3,
            d_s: 4.0e-3,
            d_fb: 2.53e-3,
            k_s: 1.75e5,
            l_s: 12e-3,
            c_dj: 0.61,
            c_v: 2.0,
            alpha: 69f64.to_radians(),
            l_p: 5e-3,
            f_stiction: 0.2,

            w: 6.0e-3,
            c_d: 0.61,
            x_o: 11e-6,
            k_edge: 1.0,
            v_port: 1.0e-5,

            c_fb: 2.0e-6,
            l_fb: 3.0e-3,

            v_dead: 0.0,
            a_f: 0.0,
            a_out: 0.0,
        }
    }

    /// The prototype as built: the outlet-to-pilot leakage the design underestimated
    /// (feedback-piston clearance 6.5 um instead of 2 um, i.e. about 34 times the conductance).
    pub fn leaky_prototype() -> Self {
        PvParams { c_fb: LEAKY_C_FB, ..Self::design() }
    }

    /// Pilot (spool end) area A_1 [m2].
    pub fn a1(&self) -> f64 {
        PI * self.d_s * self.d_s / 4.0
    }

    /// Load-pressure feedback area A_2 [m2].
    pub fn a2(&self) -> f64 {
        PI * self.d_fb * self.d_fb / 4.0
    }

    /// Nozzle cross section A_n [m2].
    pub fn a_n(&self) -> f64 {
        PI * self.d_n * self.d_n / 4.0
    }

    /// Supply orifice area A_o [m2].
    pub fn a_o(&self) -> f64 {
        PI * self.d_o * self.d_o / 4.0
    }

    /// Laminar conductance of the leakage from each outlet to the adjacent pilot
    /// chamber [m3/(s.Pa)]: annulus pi d_fb c^3 / (12 mu l).
    pub fn g_outlet_pilot(&self) -> f64 {
        PI * self.d_fb * self.c_fb.powi(3) / (12.0 * self.mu * self.l_fb)
    }

    /// A parameter the FMU exposes, by its index in `fmi::var_table::PRESSURE_VALVE_PARAMS`
    /// (in that table's units: i_0 in mA).
    /// The fluid of the pilot chambers and ports: the valve's own bulk modulus, no air; the
    /// floor at 0 Pa is never reached (the states are projected onto 1 kPa or p_vap).
    pub fn pilot_fluid(&self) -> crate::physics::chamber::FluidParams {
        crate::physics::chamber::FluidParams { beta: self.beta, p_vap: 0.0, alpha_air: 0.0 }
    }

    pub fn k_f_net(&self) -> f64 {
        self.k_f - self.k_m
    }

    /// Checks that the parameters describe a physical valve.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("beta", self.beta),
            ("rho", self.rho),
            ("mu", self.mu),
            ("p_tr", self.p_tr),
            ("m_f", self.m_f),
            ("k_g", self.k_g),
            ("i_rated", self.i_rated),
            ("k_f - k_m", self.k_f_net()),
            ("d_n", self.d_n),
            ("x_fo", self.x_fo),
            ("d_o", self.d_o),
            ("v_p0", self.v_p0),
            ("l_lo", self.l_lo),
            ("c_r", self.c_r),
            ("m_s", self.m_s),
            ("d_s", self.d_s),
            ("w", self.w),
            ("x_o", self.x_o),
            ("k_edge", self.k_edge),
            ("l_fb", self.l_fb),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("pressure valve parameter {name} = {v} must be finite and > 0"));
            }
        }
        if !self.i_0.is_finite() {
            return Err(format!("pressure valve parameter i_0 = {} must be finite", self.i_0));
        }
        let non_negative = [
            ("b_f", self.b_f),
            ("k_s", self.k_s),
            ("d_fb", self.d_fb),
            ("c_fb", self.c_fb),
            ("f_stiction", self.f_stiction),
            ("v_dead", self.v_dead),
            ("a_f", self.a_f),
            ("a_out", self.a_out),
            ("v_port", self.v_port),
            ("l_p", self.l_p),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("pressure valve parameter {name} = {v} must be finite and >= 0"));
            }
        }
        if self.v_port + self.v_dead <= 0.0 {
            return Err("v_port + v_dead must be > 0".into());
        }
        if !(self.p_s > self.p_t && self.p_t > 0.0) {
            return Err(format!("need p_s > p_t > 0 (p_s = {}, p_t = {})", self.p_s, self.p_t));
        }
        if self.d_fb >= self.d_s {
            return Err("feedback piston must be smaller than the spool (d_fb < d_s)".into());
        }
        Ok(())
    }
}

/// The valve's rated current, 10 mA (seed 000 §4.1: 210 bar for 10 mA) [A].
fn rated_current() -> f64 {
    10e-3
}

/// Feedback-piston clearance of the leaky prototype [m].
pub const LEAKY_C_FB: f64 = 6.5e-6;

/// Volume of one Maestro actuator chamber, V_0 + D (theta_max - theta_min), from the
/// WaterJoint `maestro_water` preset [m3]. Dead volumes are fractions of it.
pub fn maestro_chamber_volume() -> f64 {
    let p = crate::physics::rotary_vane::VaneParams::default();
    p.v_0 + p.d * (p.theta_max - p.theta_min)
}

/// The dead-volume fractions of the seed's Fig. 12 study.
pub const DEAD_VOLUME_FRACTIONS: [f64; 4] = [0.0, 0.25, 0.50, 0.75];

/// The valve's parameters that a joint exposes (`pvalve.*`); its other values are its design's.
impl ParamGroup for PvParams {
    const PREFIX: &'static str = "pvalve";
    const ROWS: &'static [ParamRow<Self>] = &[
        ParamRow::new("k_g", "N/A", 130.0, [1e-3, 1e6], "Torque-motor force per current, referred to the nozzle; used only when valve_type = 1",
            |p| p.k_g, |p, v| p.k_g = v),
        ParamRow::new("i_0", "mA", 0.0, [-100.0, 100.0], "Null bias of the torque motor, as a current added to i; used only when valve_type = 1",
            |p| p.i_0 * 1e3, |p, v| p.i_0 = v * 1e-3),
        ParamRow::new("c_fb", "m", 2e-6, [0.0, 1e-3],
            "Radial clearance of the load-pressure feedback pistons: the outlet-to-pilot leakage grows with its cube \
             (the prototype's 6.5e-6 m limits it to about 150 bar at 10 mA); used only when valve_type = 1",
            |p| p.c_fb, |p, v| p.c_fb = v),
        ParamRow::new("x_o", "m", 11e-6, [1e-9, 1e-3], "Leakage opening of the metering edges at null (sets the internal leak); used only when valve_type = 1",
            |p| p.x_o, |p, v| p.x_o = v),
        ParamRow::new("V_port", "m3", 1e-5, [1e-9, 1.0],
            "Volume of each port cavity (valve and drilled block), in series with its chamber; used only when valve_type = 1",
            |p| p.v_port, |p, v| p.v_port = v),
        ParamRow::new("i_rated", "mA", 10.0, [1e-3, 1e3],
            "Rated current: the servo-amplifier limits i to +-i_rated, as u saturates at +-1; used only when valve_type = 1",
            |p| p.i_rated * 1e3, |p, v| p.i_rated = v * 1e-3),
    ];
}

impl Default for PvParams {
    fn default() -> Self {
        Self::design()
    }
}
