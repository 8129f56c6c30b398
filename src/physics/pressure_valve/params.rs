//! Parameters of the CEA water pressure-control servovalve (seed 000 §4.3) and of its
//! blocked-port test load. SI units throughout; the choices are explained in
//! docs/pressure-valve.md.

use std::f64::consts::PI;

crate::element_params! {
    /// Every physical parameter of the pressure servovalve, in SI units, at its design:
    /// the values chosen to meet the seed's §4.1 requirements. The rows are what a joint
    /// exposes (`pvalve.*`); the internal fields keep their design values. A saved state
    /// that predates a parameter takes its design value.
    #[serde(default)]
    pub struct PvParams = "pvalve" {
        k_g: "k_g", "N/A", 130.0, [1e-3, 1e6], fixed,
            "Torque-motor force per current, referred to the nozzle; used only when valve_type = 1";
        i_0: "i_0", "mA" (milli), 0.0, [-100.0, 100.0], fixed,
            "Null bias of the torque motor, as a current added to i; used only when valve_type = 1";
        c_fb: "c_fb", "m", 2e-6, [0.0, 1e-3], fixed,
            "Radial clearance of the load-pressure feedback pistons: the outlet-to-pilot leakage grows with its cube \
             (the prototype's 6.5e-6 m limits it to about 150 bar at 10 mA); used only when valve_type = 1";
        x_o: "x_o", "m", 11e-6, [1e-9, 1e-3], fixed,
            "Leakage opening of the metering edges at null (sets the internal leak); used only when valve_type = 1";
        v_port: "V_port", "m3", 1e-5, [1e-9, 1.0], fixed,
            "Volume of each port cavity (valve and drilled block), in series with its chamber; used only when valve_type = 1";
        i_rated: "i_rated", "mA" (milli), 10.0, [1e-3, 1e3], fixed,
            "Rated current: the servo-amplifier limits i to +-i_rated, as u saturates at +-1; used only when valve_type = 1";
    }
    internal {
        // --- fluid and supply (WaterJoint spec v1) ---
        /// Effective bulk modulus [Pa].
        beta: 1.5e9;
        /// Density [kg/m3].
        rho: 998.0;
        /// Dynamic viscosity [Pa.s].
        mu: 1.0e-3;
        /// Supply pressure, absolute [Pa].
        p_s: 211e5;
        /// Return (tank) pressure, absolute [Pa].
        p_t: 1e5;
        /// Laminar/turbulent transition pressure of every orifice law [Pa].
        p_tr: 0.5e5;

        // --- torque motor and armature-flapper, eq. 4 (referred to the nozzle; k_g, i_0 and
        // i_rated are rows) ---
        /// Effective mass of armature + flapper at the nozzle, J_p / L_n^2 [kg].
        m_f: 2.5e-3;
        /// Damping at the nozzle, B_p / L_n^2 [N.s/m].
        b_f: 8.0;
        /// Flexure-tube (pivot) stiffness at the nozzle, K_p / L_n^2 [N/m].
        k_f: 8.0e4;
        /// Magnetic (negative) stiffness K_gf L_g / L_n [N/m]; K_f' = k_f - k_m.
        k_m: 3.0e4;

        // --- flapper-nozzle amplifier, eqs. 6-7 ---
        /// Nozzle diameter D_m [m] (curtain area pi D_m (x_fo -+ x_f), force area pi D_m^2/4).
        d_n: 0.3e-3;
        /// Null flapper-nozzle gap x_fo [m].
        x_fo: 30e-6;
        /// Nozzle discharge coefficient C_df.
        c_df: 0.61;
        /// Supply (fixed) orifice diameter [m].
        d_o: 0.19e-3;
        /// Supply orifice discharge coefficient C_do.
        c_do: 0.61;
        /// Pilot chamber volume at null V'_0 = V''_0 [m3].
        v_p0: 0.2e-6;
        /// Diameter D_b of the annulus through which each pilot chamber leaks to return [m].
        d_b: 4.0e-3;
        /// Initial length L_lo of that annulus [m].
        l_lo: 4.0e-3;
        /// Radial clearance C_r of spool and bore [m] (pilot leakage, viscous friction, flow-force correction).
        c_r: 3.0e-6;

        // --- spool, eqs. 10-12 ---
        /// Spool mass [kg].
        m_s: 3.0e-3;
        /// Spool diameter d_s [m]; the pilot area is A_1 = pi d_s^2 / 4.
        d_s: 4.0e-3;
        /// Diameter of the load-pressure feedback pistons [m]; A_2 = pi d_fb^2 / 4.
        d_fb: 2.53e-3;
        /// Stiffness of ONE centring spring K_S [N/m] (eq. 10 uses 2 K_S).
        k_s: 1.75e5;
        /// Length L_s of the spool's sliding contact for viscous friction [m].
        l_s: 12e-3;
        /// Jet discharge coefficient C_dj.
        c_dj: 0.61;
        /// Velocity coefficient C_v (the seed's value 2 includes Merritt's factor 2).
        c_v: 2.0;
        /// Mean jet angle alpha [rad] (fixed at its maximum, 69 deg).
        alpha: 69f64.to_radians();
        /// Damping length L_p of the transient flow force [m].
        l_p: 5e-3;
        /// Static (dry) friction of the spool in its bore [N]; sets the threshold / resolution.
        f_stiction: 0.2;

        // --- controlled ports, eqs. 14-21 (x_o and V_port are rows) ---
        /// Area gradient (port width) w of each metering edge [m].
        w: 6.0e-3;
        /// Discharge coefficient of the metering edges.
        c_d: 0.61;
        /// Closing-edge coefficient k of eqs. 18-21 (1 makes the law C1 at null).
        k_edge: 1.0;

        // --- leakage from the outlets toward the pilot area (the prototype's shortfall; the
        // clearance c_fb is a row) ---
        /// Sealing length of the feedback pistons between outlet and pilot chamber [m].
        l_fb: 3.0e-3;

        // --- load: actuator chambers or dead volumes, eqs. 22-24 ---
        /// Dead volume connected to each outlet [m3].
        v_dead: 0.0;
        /// Cross-vane leakage area A_f of eq. 24 [m2] (0: separate dead volumes of the mock-up).
        a_f: 0.0;
        /// Area of an orifice from each outlet to the return [m2] (0: blocked ports; large: open ports).
        a_out: 0.0;
    }
}

impl PvParams {
    /// The design (the rows' and the internal fields' defaults).
    pub fn design() -> Self {
        Self::default()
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
