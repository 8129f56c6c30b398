//! The FMU's variables: one table that gives value references, the
//! modelDescription.xml (build.rs includes this file) and the get/set code.
//! It depends only on `crate::param_info`, which build.rs provides too.

use crate::param_info::{Bound, ParamInfo};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Boolean,
    Integer,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

/// What a variable maps to inside the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Index into [u, tau_ext, p_S, p_T, i].
    Input(usize),
    /// Index into `physics::OUTPUT_NAMES`.
    Output(usize),
    /// Index into `physics::PARAMS`.
    Param(usize),
    /// Index into `physics::INITIAL_NAMES`.
    Initial(usize),
    /// Boolean: start from p_A_0/p_B_0 instead of the null-valve balance.
    ExplicitStartPressures,
    /// Integer: 0 = torque coupling (the FMU integrates the mechanics), 1 = motion coupling.
    Coupling,
    /// Index into [theta_in, omega_in]: the imposed motion of motion coupling.
    MotionInput(usize),
    /// Integer: 0 = flow servovalve (spec v1), 1 = CEA pressure servovalve.
    ValveType,
    /// Index into `PRESSURE_VALVE_PARAMS`.
    ValveParam(usize),
}

/// Values of the `coupling` parameter.
pub const COUPLING_TORQUE: i32 = 0;
pub const COUPLING_MOTION: i32 = 1;
/// Values of the `valve_type` parameter.
pub const VALVE_FLOW: i32 = 0;
pub const VALVE_PRESSURE: i32 = 1;

#[derive(Debug, Clone, PartialEq)]
pub struct Var {
    pub name: &'static str,
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub role: Role,
    /// Start value; Booleans use 0/1, Integers their value.
    pub start: Option<f64>,
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub description: &'static str,
    /// Inputs an output depends on directly at communication points.
    pub step_deps: Vec<&'static str>,
    /// Knowns an output depends on at initialisation.
    pub init_deps: Vec<&'static str>,
}

pub const INPUT_VR_BASE: u32 = 0;
pub const OUTPUT_VR_BASE: u32 = 10;
pub const INITIAL_VR_BASE: u32 = 30;
pub const PARAM_VR_BASE: u32 = 100;
pub const EXPLICIT_START_PRESSURES_VR: u32 = 0;
/// The Integer `coupling` (Integers have their own value-reference space, as Booleans).
pub const COUPLING_VR: u32 = 0;
pub const MOTION_INPUT_VR_BASE: u32 = 50;
pub const VALVE_TYPE_VR: u32 = 1;
pub const VALVE_PARAM_VR_BASE: u32 = 300;

/// (name, unit, nominal, description) of the motion-coupling inputs.
const MOTION_INPUTS: [(&str, &str, f64, &str); 2] = [
    ("theta_in", "rad", 1.0, "Imposed vane angle at the start of each step; used only when coupling = 1 (motion)"),
    ("omega_in", "rad/s", 1.0, "Imposed angular velocity, held over each step; used only when coupling = 1 (motion)"),
];

/// (name, unit, start, min, nominal, description)
const INPUTS: [(&str, &str, f64, Option<f64>, f64, &str); 5] = [
    ("u", "1", 0.0, None, 1.0, "Flow servovalve command, normalised; saturates at +-1; used only when valve_type = 0"),
    ("tau_ext", "N.m", 0.0, None, 100.0, "External torque on the joint"),
    ("p_S", "Pa", 211e5, Some(0.0), 1e7, "Supply pressure (absolute); must exceed p_T"),
    ("p_T", "Pa", 1e5, Some(0.0), 1e5, "Tank pressure (absolute); at least fluid.p_vap"),
    ("i", "mA", 0.0, None, 10.0, "Torque-motor current of the pressure servovalve (210 bar at 10 mA); used only when valve_type = 1"),
];

/// (name, unit, default, bound, description) of the pressure servovalve's parameters in
/// the FMU, in the order `PvParams::fmu_get`/`fmu_set` use; the defaults are
/// `PvParams::design()` (a test checks). The valve's other values are its design's.
pub const PRESSURE_VALVE_PARAMS: [(&str, &str, f64, Bound, &str); 6] = [
    ("pvalve.k_g", "N/A", 130.0, Bound::Positive, "Torque-motor force per current, referred to the nozzle; used only when valve_type = 1"),
    ("pvalve.i_0", "mA", 0.0, Bound::Finite, "Null bias of the torque motor, as a current added to i; used only when valve_type = 1"),
    (
        "pvalve.c_fb",
        "m",
        2e-6,
        Bound::NonNegative,
        "Radial clearance of the load-pressure feedback pistons: the outlet-to-pilot leakage grows with its cube \
         (the prototype's 6.5e-6 m limits it to about 150 bar at 10 mA); used only when valve_type = 1",
    ),
    ("pvalve.x_o", "m", 11e-6, Bound::Positive, "Leakage opening of the metering edges at null (sets the internal leak); used only when valve_type = 1"),
    ("pvalve.V_port", "m3", 1e-5, Bound::Positive, "Volume of each port cavity (valve and drilled block), in series with its chamber; used only when valve_type = 1"),
    ("pvalve.i_rated", "mA", 10.0, Bound::Positive, "Rated current: the servo-amplifier limits i to +-i_rated, as u saturates at +-1; used only when valve_type = 1"),
];

/// (name, unit, nominal, description): `physics::OUTPUT_NAMES`, then the pressure servovalve's.
const OUTPUTS: [(&str, &str, f64, &str); 14] = [
    ("theta", "rad", 1.0, "Vane angle, 0 at mid stroke"),
    ("omega", "rad/s", 1.0, "Angular velocity"),
    ("p_A", "Pa", 1e7, "Pressure in chamber A (absolute)"),
    ("p_B", "Pa", 1e7, "Pressure in chamber B (absolute)"),
    ("x_v", "1", 1.0, "Flow servovalve: spool position seen by the metering edges, clamped to +-1 (0 when valve_type = 1)"),
    ("tau_hyd", "N.m", 100.0, "Hydraulic torque D*(p_A - p_B)"),
    ("tau_fric", "N.m", 10.0, "Friction torque"),
    ("Q_A", "m3/s", 1e-4, "Net valve flow into chamber A"),
    ("Q_B", "m3/s", 1e-4, "Net valve flow into chamber B"),
    ("Q_S", "m3/s", 1e-4, "Flow drawn from supply"),
    ("Q_T", "m3/s", 1e-4, "Flow returned to tank"),
    ("Q_L", "m3/s", 1e-5, "Cross-vane leakage flow from A to B"),
    ("x_s", "m", 1e-5, "Pressure servovalve: spool displacement (0 when valve_type = 0)"),
    ("dp_pilot", "Pa", 1e7, "Pressure servovalve: pilot pressure difference P' - P'' (0 when valve_type = 0)"),
];

/// Names of the outputs, in value-reference order.
pub const OUTPUT_NAMES: [&str; 14] = {
    let mut names = [""; 14];
    let mut i = 0;
    while i < 14 {
        names[i] = OUTPUTS[i].0;
        i += 1;
    }
    names
};

/// (name, unit, start, nominal, description), in the order of `physics::INITIAL_NAMES`.
const INITIALS: [(&str, &str, f64, f64, &str); 5] = [
    ("x_v_0", "1", 0.0, 1.0, "Initial spool position"),
    ("p_A_0", "Pa", 106e5, 1e7, "Initial pressure in chamber A, used when explicit_start_pressures is true"),
    ("p_B_0", "Pa", 106e5, 1e7, "Initial pressure in chamber B, used when explicit_start_pressures is true"),
    ("theta_0", "rad", 0.0, 1.0, "Initial vane angle"),
    ("omega_0", "rad/s", 0.0, 1.0, "Initial angular velocity"),
];

const START_P_A: [&str; 4] = ["p_S", "p_T", "p_A_0", "explicit_start_pressures"];
const START_P_B: [&str; 4] = ["p_S", "p_T", "p_B_0", "explicit_start_pressures"];
const VALVE: [&str; 6] = ["x_v_0", "valve.Q_rated", "valve.dp_rated", "valve.x_leak", "valve.p_tr", "valve.x_d"];
/// What the pressure servovalve's flows depend on at the start (pilot stage at its balance).
const PRESSURE_VALVE: [&str; 3] = ["valve_type", "pvalve.c_fb", "pvalve.x_o"];
const FRICTION: [&str; 6] =
    ["omega_0", "friction.b_v", "friction.b_c", "friction.b_s", "friction.omega_s", "friction.omega_reg"];

/// Knowns each output depends on at initialisation (inputs, parameters, start values).
fn output_init_deps(name: &str) -> Vec<&'static str> {
    let cat = |parts: &[&[&'static str]]| parts.iter().flat_map(|p| p.iter().copied()).collect::<Vec<_>>();
    match name {
        "theta" => vec!["theta_0"],
        "omega" => vec!["omega_0"],
        "p_A" => START_P_A.to_vec(),
        "p_B" => START_P_B.to_vec(),
        "x_v" => vec!["x_v_0", "valve_type"],
        // p_A - p_B is 0 at the balance and p_A_0 - p_B_0 otherwise: the supply never enters.
        "tau_hyd" => vec!["p_A_0", "p_B_0", "explicit_start_pressures", "actuator.D"],
        "tau_fric" => FRICTION.to_vec(),
        "Q_A" => cat(&[&START_P_A, &VALVE, &PRESSURE_VALVE]),
        "Q_B" => cat(&[&START_P_B, &VALVE, &PRESSURE_VALVE]),
        "Q_S" | "Q_T" => cat(&[&START_P_A, &START_P_B, &VALVE, &PRESSURE_VALVE]),
        "Q_L" => vec!["p_A_0", "p_B_0", "explicit_start_pressures", "actuator.C_L"],
        // the spool starts centred; the pilot chambers at balances fed from the outlets
        "x_s" => vec![],
        "dp_pilot" => vec!["p_S", "p_T", "p_A_0", "p_B_0", "explicit_start_pressures", "valve_type", "pvalve.c_fb"],
        _ => unreachable!("no such output {name}"),
    }
}

/// Inputs each output depends on directly at communication points.
fn output_step_deps(name: &str) -> Vec<&'static str> {
    match name {
        "Q_A" | "Q_B" => vec!["p_S", "p_T"],
        "Q_S" => vec!["p_S"],
        "Q_T" => vec!["p_T"],
        _ => vec![],
    }
}

/// The `min` a parameter's bound declares (a positive bound excludes 0 itself; it is checked at initialisation).
fn declared_min(bound: Bound) -> Option<f64> {
    match bound {
        Bound::Positive | Bound::NonNegative => Some(0.0),
        Bound::Finite => None,
    }
}

/// Every variable of the FMU, in modelDescription order.
pub fn variables(params: &[ParamInfo]) -> Vec<Var> {
    let mut vars = Vec::new();
    for (i, &(name, unit, start, min, nominal, description)) in INPUTS.iter().enumerate() {
        vars.push(Var {
            name,
            vr: INPUT_VR_BASE + i as u32,
            kind: Kind::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            role: Role::Input(i),
            start: Some(start),
            unit,
            min,
            max: None,
            nominal: Some(nominal),
            description,
            step_deps: vec![],
            init_deps: vec![],
        });
    }
    for (i, &(name, unit, nominal, description)) in MOTION_INPUTS.iter().enumerate() {
        vars.push(Var {
            name,
            vr: MOTION_INPUT_VR_BASE + i as u32,
            kind: Kind::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            role: Role::MotionInput(i),
            start: Some(0.0),
            unit,
            min: None,
            max: None,
            nominal: Some(nominal),
            description,
            step_deps: vec![],
            init_deps: vec![],
        });
    }
    for (i, &(name, unit, nominal, description)) in OUTPUTS.iter().enumerate() {
        vars.push(Var {
            name,
            vr: OUTPUT_VR_BASE + i as u32,
            kind: Kind::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            role: Role::Output(i),
            start: None,
            unit,
            min: None,
            max: None,
            nominal: Some(nominal),
            description,
            step_deps: output_step_deps(name),
            init_deps: output_init_deps(name),
        });
    }
    vars.push(Var {
        name: "explicit_start_pressures",
        vr: EXPLICIT_START_PRESSURES_VR,
        kind: Kind::Boolean,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        role: Role::ExplicitStartPressures,
        start: Some(0.0),
        unit: "",
        min: None,
        max: None,
        nominal: None,
        description: "false: both chambers start at the null-valve balance (p_S+p_T)/2; true: at p_A_0 and p_B_0",
        step_deps: vec![],
        init_deps: vec![],
    });
    vars.push(Var {
        name: "valve_type",
        vr: VALVE_TYPE_VR,
        kind: Kind::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        role: Role::ValveType,
        start: Some(VALVE_FLOW as f64),
        unit: "",
        min: Some(VALVE_FLOW as f64),
        max: Some(VALVE_PRESSURE as f64),
        nominal: None,
        description: "0 = four-way flow servovalve (spec v1; command u); \
                      1 = CEA pressure-control servovalve (seed 000 4; command i in mA, parameters pvalve.*)",
        step_deps: vec![],
        init_deps: vec![],
    });
    vars.push(Var {
        name: "coupling",
        vr: COUPLING_VR,
        kind: Kind::Integer,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        role: Role::Coupling,
        start: Some(COUPLING_TORQUE as f64),
        unit: "",
        min: Some(COUPLING_TORQUE as f64),
        max: Some(COUPLING_MOTION as f64),
        nominal: None,
        description: "0 = torque coupling (the FMU integrates the joint mechanics; the arm supplies tau_ext); \
                      1 = motion coupling (the arm integrates the mechanics and supplies theta_in, omega_in; the FMU returns tau_hyd)",
        step_deps: vec![],
        init_deps: vec![],
    });
    for (i, &(name, unit, start, nominal, description)) in INITIALS.iter().enumerate() {
        let is_pressure = unit == "Pa";
        vars.push(Var {
            name,
            vr: INITIAL_VR_BASE + i as u32,
            kind: Kind::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            role: Role::Initial(i),
            start: Some(start),
            unit,
            min: if is_pressure { Some(0.0) } else { None },
            max: None,
            nominal: Some(nominal),
            description,
            step_deps: vec![],
            init_deps: vec![],
        });
    }
    for (i, p) in params.iter().enumerate() {
        vars.push(Var {
            name: p.name,
            vr: PARAM_VR_BASE + i as u32,
            kind: Kind::Real,
            causality: Causality::Parameter,
            variability: if p.tunable { Variability::Tunable } else { Variability::Fixed },
            role: Role::Param(i),
            start: Some(p.default),
            unit: p.unit,
            min: declared_min(p.bound),
            max: None,
            nominal: (p.default != 0.0).then(|| p.default.abs()),
            description: p.description,
            step_deps: vec![],
            init_deps: vec![],
        });
    }
    for (i, &(name, unit, default, bound, description)) in PRESSURE_VALVE_PARAMS.iter().enumerate() {
        vars.push(Var {
            name,
            vr: VALVE_PARAM_VR_BASE + i as u32,
            kind: Kind::Real,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            role: Role::ValveParam(i),
            start: Some(default),
            unit,
            min: declared_min(bound),
            max: None,
            nominal: (default != 0.0).then(|| default.abs()),
            description,
            step_deps: vec![],
            init_deps: vec![],
        });
    }
    vars
}

/// A unit used by the variables: name, SI base-unit exponents kg, m, s, A, rad, the factor
/// to the base units, and display units (name, factor).
pub struct UnitDef {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub rad: i32,
    pub factor: f64,
    pub display: &'static [(&'static str, f64)],
}

const DEG_PER_RAD: f64 = 57.295779513082320876798;

pub const UNITS: &[UnitDef] = &[
    UnitDef { name: "Pa", kg: 1, m: -1, s: -2, a: 0, rad: 0, factor: 1.0, display: &[("bar", 1e-5)] },
    UnitDef { name: "m3/s", kg: 0, m: 3, s: -1, a: 0, rad: 0, factor: 1.0, display: &[("L/min", 60000.0)] },
    UnitDef { name: "rad", kg: 0, m: 0, s: 0, a: 0, rad: 1, factor: 1.0, display: &[("deg", DEG_PER_RAD)] },
    UnitDef { name: "rad/s", kg: 0, m: 0, s: -1, a: 0, rad: 1, factor: 1.0, display: &[("deg/s", DEG_PER_RAD), ("rpm", 30.0 / std::f64::consts::PI)] },
    UnitDef { name: "N.m", kg: 1, m: 2, s: -2, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "Hz", kg: 0, m: 0, s: -1, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "m3", kg: 0, m: 3, s: 0, a: 0, rad: 0, factor: 1.0, display: &[("L", 1000.0)] },
    UnitDef { name: "m3/rad", kg: 0, m: 3, s: 0, a: 0, rad: -1, factor: 1.0, display: &[("cm3/rad", 1e6)] },
    UnitDef { name: "m3/(s.Pa)", kg: -1, m: 4, s: 1, a: 0, rad: 0, factor: 1.0, display: &[("(L/min)/bar", 6e9)] },
    UnitDef { name: "kg.m2", kg: 1, m: 2, s: 0, a: 0, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "N.m.s/rad", kg: 1, m: 2, s: -1, a: 0, rad: -1, factor: 1.0, display: &[] },
    UnitDef { name: "mA", kg: 0, m: 0, s: 0, a: 1, rad: 0, factor: 1e-3, display: &[] },
    UnitDef { name: "m", kg: 0, m: 1, s: 0, a: 0, rad: 0, factor: 1.0, display: &[("um", 1e6)] },
    UnitDef { name: "N/A", kg: 1, m: 1, s: -2, a: -1, rad: 0, factor: 1.0, display: &[] },
    UnitDef { name: "N.m/rad", kg: 1, m: 2, s: -2, a: 0, rad: -1, factor: 1.0, display: &[] },
];

/// Units that are dimensionless and carry no unit attribute.
pub fn has_unit(unit: &str) -> bool {
    !unit.is_empty() && unit != "1"
}

/// Log categories the FMU reports under (see src/fmi/instance.rs).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Initialisation, reset, termination and state save/restore"),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusDiscard", "Steps the integrator could not complete (fmi2Discard)"),
    ("logStatusError", "Calls that return fmi2Error: bad arguments, illegal call sequence"),
    ("logStatusFatal", "Calls that return fmi2Fatal"),
    ("logAll", "Every call"),
];

