//! What a real rig adds to a generated recording beyond the candidate library: physics the
//! library does not model (`Physics`, `waterjoint record --physics`) and errors in setting
//! the recording up (`SetupError`, `--setup`). None of these is a candidate: the honest
//! verdict on such a recording is "unexplained", and the library must not be grown to match.

/// A parameter of an out-of-library physics: name (as `--param NAME=VALUE`), unit, admissible range.
pub struct PhysicsParam {
    pub name: &'static str,
    pub unit: &'static str,
    pub lower: f64,
    pub upper: f64,
}

const fn p(name: &'static str, unit: &'static str, lower: f64, upper: f64) -> PhysicsParam {
    PhysicsParam { name, unit, lower, upper }
}

/// Regularising speed of the generator's position-dependent friction: wide enough that the
/// torque, held over each 1 ms controller tick, cannot chatter (J / (b_pos / OMEGA_C) >> 1 ms).
const OMEGA_C: f64 = 0.02;

/// Regularising speed [m/s] of the linear generator's pressure-loaded seal friction, for the
/// same reason: its force, held over each 1 ms tick, cannot chatter (m / (F / V_C) >> 1 ms
/// for 1000 N on 50 kg).
pub const LINEAR_V_C: f64 = 0.05;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Physics {
    PressureGain,
    PressureOffset,
    PressureDrift,
    SupplyResistance,
    GainAsymmetry,
    DeadTime,
    PositionFriction,
    SealFriction,
    /// The linear rig's (`linear::generator`): friction of the section's seals loaded by the
    /// load pressure, a spring along the stroke, viscous friction drifting over the test
    /// (seals warming), a Stribeck peak of the passive jack's seals (stick-slip).
    LoadedSealFriction,
    PositionSpring,
    FrictionDrift,
    StickSlip,
}

impl Physics {
    pub const ALL: [Physics; 12] = [
        Physics::PressureGain,
        Physics::PressureOffset,
        Physics::PressureDrift,
        Physics::SupplyResistance,
        Physics::GainAsymmetry,
        Physics::DeadTime,
        Physics::PositionFriction,
        Physics::SealFriction,
        Physics::LoadedSealFriction,
        Physics::PositionSpring,
        Physics::FrictionDrift,
        Physics::StickSlip,
    ];

    /// The linear rig's physics; the others are the rotary rig's.
    pub fn linear(self) -> bool {
        matches!(self, Physics::LoadedSealFriction | Physics::PositionSpring | Physics::FrictionDrift | Physics::StickSlip)
    }

    pub fn id(self) -> &'static str {
        match self {
            Physics::PressureGain => "pressure_gain",
            Physics::PressureOffset => "pressure_offset",
            Physics::PressureDrift => "pressure_drift",
            Physics::SupplyResistance => "supply_resistance",
            Physics::GainAsymmetry => "gain_asymmetry",
            Physics::DeadTime => "dead_time",
            Physics::PositionFriction => "position_friction",
            Physics::SealFriction => "seal_friction",
            Physics::LoadedSealFriction => "loaded_seal_friction",
            Physics::PositionSpring => "position_spring",
            Physics::FrictionDrift => "friction_drift",
            Physics::StickSlip => "stick_slip",
        }
    }

    pub fn from_id(id: &str) -> Option<Physics> {
        Physics::ALL.into_iter().find(|k| k.id() == id)
    }

    /// Parameter names are distinct from every library effect's, so one `--param` list serves all.
    pub fn params(self) -> &'static [PhysicsParam] {
        const GAIN: [PhysicsParam; 1] = [p("gain_A", "1", -0.5, 0.5)];
        const OFFSET: [PhysicsParam; 1] = [p("offset_B", "Pa", -50e5, 50e5)];
        const DRIFT: [PhysicsParam; 1] = [p("drift_A", "Pa/s", -5e5, 5e5)];
        const SUPPLY: [PhysicsParam; 1] = [p("R_supply", "Pa.s2/m6", 0.0, 1e17)];
        const ASYMMETRY: [PhysicsParam; 1] = [p("asym", "1", -0.9, 2.0)];
        const DELAY: [PhysicsParam; 1] = [p("delay", "s", 0.0, 0.05)];
        const POSITION: [PhysicsParam; 2] = [p("b_pos", "N.m", 0.0, 1e4), p("lambda", "rad", 0.01, 10.0)];
        const SEAL: [PhysicsParam; 1] = [p("c_seal", "N.m.s/(rad.Pa)", 0.0, 1e-2)];
        const LOADED_SEAL: [PhysicsParam; 1] = [p("k_seal", "N/Pa", 0.0, 1e-2)];
        const SPRING: [PhysicsParam; 2] = [p("k_spring", "N/m", -1e6, 1e6), p("x_spring", "m", -10.0, 10.0)];
        const DRIFT_B: [PhysicsParam; 1] = [p("b_drift", "N.s/m/s", -1e5, 1e5)];
        const STICK: [PhysicsParam; 2] = [p("F_stick", "N", 0.0, 1e5), p("v_stick", "m/s", 1e-4, 1.0)];
        match self {
            Physics::PressureGain => &GAIN,
            Physics::PressureOffset => &OFFSET,
            Physics::PressureDrift => &DRIFT,
            Physics::SupplyResistance => &SUPPLY,
            Physics::GainAsymmetry => &ASYMMETRY,
            Physics::DeadTime => &DELAY,
            Physics::PositionFriction => &POSITION,
            Physics::SealFriction => &SEAL,
            Physics::LoadedSealFriction => &LOADED_SEAL,
            Physics::PositionSpring => &SPRING,
            Physics::FrictionDrift => &DRIFT_B,
            Physics::StickSlip => &STICK,
        }
    }

    /// Magnitudes clearly visible above the sensor noise (0.15 bar, 2e-5 rad) on both presets.
    pub fn typical(self) -> Vec<f64> {
        match self {
            Physics::PressureGain => vec![0.05],
            Physics::PressureOffset => vec![3e5],
            Physics::PressureDrift => vec![0.5e5],
            // 20 bar lost in the supply line at 5e-5 m3/s (some 0.8 rad/s on maestro_water).
            Physics::SupplyResistance => vec![8e14],
            Physics::GainAsymmetry => vec![0.3],
            Physics::DeadTime => vec![0.008],
            Physics::PositionFriction => vec![40.0, 0.4],
            // 200 N.m.s/rad of extra viscous friction at 50 bar across the vane.
            Physics::SealFriction => vec![4e-5],
            // The linear rig (0.15 bar transducers, 0.2 mm potentiometer): 1000 N of seal
            // friction at 100 bar of load pressure; 2000 N/m about mid-stroke (1200 N at the
            // heads); the viscous friction growing by 200 N.s/m every second (a tenth of the
            // preset's in 10 s); a 1500 N Stribeck peak below 5 mm/s. Against the clean
            // recording of the same seed (seed 3, 12 s, both presets) they move p_A by 1.9-2.1,
            // 1.1, 1.8-1.9 and about 1 bar RMS (0.15 bar noise).
            Physics::LoadedSealFriction => vec![1e-4],
            Physics::PositionSpring => vec![2000.0, 0.6],
            Physics::FrictionDrift => vec![200.0],
            Physics::StickSlip => vec![1500.0, 0.005],
        }
    }

    /// What the truth file says about it, with its magnitudes.
    pub fn note(self, v: &[f64]) -> String {
        match self {
            Physics::PressureGain => format!("p_A transducer gain {:+.1} % (out of library)", 100.0 * v[0]),
            Physics::PressureOffset => format!("p_B transducer offset {:+.2} bar (out of library)", v[0] / 1e5),
            Physics::PressureDrift => format!("p_A transducer drift {:+.2} bar/s (out of library)", v[0] / 1e5),
            Physics::SupplyResistance => format!("supply line resistance: the P port sees p_S - {:.3e}*Q_S^2 (out of library)", v[0]),
            Physics::GainAsymmetry => format!("valve amplifier gain {:+.0} % for positive commands only (out of library)", 100.0 * v[0]),
            Physics::DeadTime => format!("command dead time {:.1} ms (out of library)", 1e3 * v[0]),
            Physics::PositionFriction => {
                format!("position-dependent friction {:.1}*(1+sin(2 pi theta/{:.3}))*tanh(omega/{OMEGA_C}) N.m (out of library)", v[0], v[1])
            }
            Physics::SealFriction => format!("pressure-loaded seal friction {:.3e}*|p_A-p_B|*omega N.m (out of library)", v[0]),
            Physics::LoadedSealFriction => format!("pressure-loaded seal friction {:.3e}*|p_A-p_B|*tanh(v/{LINEAR_V_C}) N (out of library)", v[0]),
            Physics::PositionSpring => format!("a spring along the stroke -{:.1}*(x - {:.3}) N (out of library)", v[0], v[1]),
            Physics::FrictionDrift => format!("viscous friction drifting by {:+.1} N.s/m per s (out of library)", v[0]),
            Physics::StickSlip => format!("stick-slip of the passive jack: a Stribeck peak of {:.0} N below {:.4} m/s (out of library)", v[0], v[1]),
        }
    }
}

/// Errors in setting up the recording: the rig ran as it should, the file says otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetupError {
    /// The recorded command has the wrong sign against what was applied.
    CommandSign,
    /// The angle column is reversed.
    ThetaSign,
    /// The p_A and p_B columns are swapped.
    SwappedChambers,
    /// Recorded on the other preset's rig than the one the user names.
    OtherRig,
    /// The linear rig's position column counts from the other head (x = stroke - x).
    XSign,
    /// The linear rig's position sensor zeroed `X_ZERO_ERROR` away from full retraction.
    XZero,
}

/// The zero error of set-up error `x_zero` [m]: the potentiometer reads x - 0.1.
pub const X_ZERO_ERROR: f64 = 0.1;

impl SetupError {
    pub const ALL: [SetupError; 6] = [SetupError::CommandSign, SetupError::ThetaSign, SetupError::SwappedChambers, SetupError::OtherRig, SetupError::XSign, SetupError::XZero];

    /// The set-up errors of a joint's rig: the command, the chambers and the other preset are
    /// every rig's; theta's sign the rotary rig's; x's sign and zero the linear rig's.
    pub fn of_joint(self, linear: bool) -> bool {
        match self {
            SetupError::ThetaSign => !linear,
            SetupError::XSign | SetupError::XZero => linear,
            _ => true,
        }
    }

    pub fn id(self) -> &'static str {
        match self {
            SetupError::CommandSign => "command_sign",
            SetupError::ThetaSign => "theta_sign",
            SetupError::SwappedChambers => "swapped_chambers",
            SetupError::OtherRig => "other_rig",
            SetupError::XSign => "x_sign",
            SetupError::XZero => "x_zero",
        }
    }

    pub fn from_id(id: &str) -> Option<SetupError> {
        SetupError::ALL.into_iter().find(|k| k.id() == id)
    }

    pub fn note(self) -> &'static str {
        match self {
            SetupError::CommandSign => "valve command column sign reversed (set-up error)",
            SetupError::ThetaSign => "theta column sign reversed (set-up error)",
            SetupError::SwappedChambers => "p_A and p_B columns swapped (set-up error)",
            SetupError::OtherRig => "recorded on another rig than the preset named (set-up error)",
            SetupError::XSign => "x column counted from full extension (set-up error)",
            SetupError::XZero => "position sensor zeroed 0.1 m out: x reads x - 0.1 m (set-up error)",
        }
    }
}

/// Each physics with as many values as it has parameters, each inside its range.
pub fn check_physics(physics: &[(Physics, Vec<f64>)]) -> Result<(), String> {
    for (kind, v) in physics {
        if v.len() != kind.params().len() {
            return Err(format!("physics {} takes {} parameters", kind.id(), kind.params().len()));
        }
        for (param, value) in kind.params().iter().zip(v) {
            if !(*value >= param.lower && *value <= param.upper) {
                return Err(format!("{} = {value}: must be within {} .. {} {}", param.name, param.lower, param.upper, param.unit));
            }
        }
    }
    Ok(())
}

/// Out-of-library physics merged into one set of magnitudes, neutral where not switched on.
#[derive(Debug, Clone, Default)]
pub struct RigPhysics {
    gain_a: f64,
    offset_b: f64,
    drift_a: f64,
    r_supply: f64,
    asymmetry: f64,
    delay_ticks: usize,
    b_pos: f64,
    lambda: f64,
    c_seal: f64,
}

impl RigPhysics {
    /// From `(kind, values)`, values in the order of `params()`; `tick` is the controller period [s].
    pub fn new(physics: &[(Physics, Vec<f64>)], tick: f64) -> Result<RigPhysics, String> {
        check_physics(physics)?;
        let mut r = RigPhysics { lambda: 1.0, ..RigPhysics::default() };
        for (kind, v) in physics {
            match kind {
                Physics::PressureGain => r.gain_a = v[0],
                Physics::PressureOffset => r.offset_b = v[0],
                Physics::PressureDrift => r.drift_a = v[0],
                Physics::SupplyResistance => r.r_supply = v[0],
                Physics::GainAsymmetry => r.asymmetry = v[0],
                Physics::DeadTime => r.delay_ticks = (v[0] / tick).round() as usize,
                Physics::PositionFriction => (r.b_pos, r.lambda) = (v[0], v[1]),
                Physics::SealFriction => r.c_seal = v[0],
                linear => return Err(format!("physics {} is the linear rig's (--preset cea_linear_*)", linear.id())),
            }
        }
        Ok(r)
    }

    /// Controller ticks between the command and the valve receiving it.
    pub fn delay_ticks(&self) -> usize {
        self.delay_ticks
    }

    /// What the valve receives for the command `u`.
    pub fn amplified(&self, u: f64) -> f64 {
        if u > 0.0 { (u * (1.0 + self.asymmetry)).min(1.0) } else { u }
    }

    /// Extra torque on the vane [N.m] at the true state: position-dependent and pressure-loaded friction.
    pub fn torque(&self, theta: f64, omega: f64, p_a: f64, p_b: f64) -> f64 {
        let position = self.b_pos * (1.0 + (2.0 * std::f64::consts::PI * theta / self.lambda).sin()) * (omega / OMEGA_C).tanh();
        -position - self.c_seal * (p_a - p_b).abs() * omega
    }

    pub fn has_supply_line(&self) -> bool {
        self.r_supply > 0.0
    }

    /// Pressure at the valve's P port: p = p_s - R*Q_S(p)*|Q_S(p)|, by bisection (the flow
    /// rises with p, so the root is unique) between the tank and the pump.
    pub fn port_pressure(&self, p_s: f64, p_t: f64, supply_flow: impl Fn(f64) -> f64) -> f64 {
        let f = |p: f64| {
            let q = supply_flow(p);
            p - p_s + self.r_supply * q * q.abs()
        };
        let (mut lo, mut hi) = (p_t + 1e3, p_s);
        if f(lo) >= 0.0 {
            return lo;
        }
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 { hi = mid } else { lo = mid }
        }
        0.5 * (lo + hi)
    }

    /// What the chamber transducers see (before their noise) at time `t`.
    pub fn sensed(&self, p_a: f64, p_b: f64, t: f64) -> (f64, f64) {
        ((1.0 + self.gain_a) * p_a + self.drift_a * t, p_b + self.offset_b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(kind: Physics, values: Vec<f64>) -> RigPhysics {
        RigPhysics::new(&[(kind, values)], 1e-3).unwrap()
    }

    #[test]
    fn neutral_without_physics() {
        let r = RigPhysics::new(&[], 1e-3).unwrap();
        assert_eq!((r.amplified(0.4), r.amplified(-0.4), r.delay_ticks()), (0.4, -0.4, 0));
        assert_eq!(r.torque(0.3, 0.5, 100e5, 20e5), 0.0);
        assert_eq!(r.sensed(80e5, 30e5, 5.0), (80e5, 30e5));
        assert!(!r.has_supply_line());
    }

    #[test]
    fn each_kind_acts_as_its_note_says() {
        assert_eq!(with(Physics::GainAsymmetry, vec![0.3]).amplified(0.5), 0.65);
        assert_eq!(with(Physics::GainAsymmetry, vec![0.3]).amplified(-0.5), -0.5);
        assert_eq!(with(Physics::DeadTime, vec![0.008]).delay_ticks(), 8);
        // Friction opposes motion; the seal's grows with |p_A - p_B|.
        let seal = with(Physics::SealFriction, vec![4e-5]);
        assert_eq!(seal.torque(0.0, 0.5, 60e5, 10e5), -4e-5 * 50e5 * 0.5);
        assert_eq!(seal.torque(0.0, 0.5, 10e5, 60e5), seal.torque(0.0, 0.5, 60e5, 10e5));
        let position = with(Physics::PositionFriction, vec![40.0, 0.4]);
        assert!(position.torque(0.1, 0.5, 0.0, 0.0) < -70.0 && position.torque(0.1, -0.5, 0.0, 0.0) > 70.0);
        assert!(position.torque(0.3, 0.5, 0.0, 0.0).abs() < 1e-9, "no friction at the ripple's trough");
        // The port pressure solves p = p_s - R q(p) |q(p)|, here with q rising as sqrt(p - 50 bar).
        let line = with(Physics::SupplyResistance, vec![8e14]);
        let q = |p: f64| 2e-5 * ((p - 50e5).max(0.0) / 1e5).sqrt();
        let port = line.port_pressure(150e5, 1e5, q);
        assert!((port - (150e5 - 8e14 * q(port) * q(port))).abs() < 1.0, "{port}");
        assert!(port < 140e5);
        assert!(RigPhysics::new(&[(Physics::PositionFriction, vec![40.0])], 1e-3).is_err());
    }
}
