//! The FMI 2.0 state machines of Co-Simulation and Model Exchange: the states, and each
//! call with the mask of states it is allowed in. An entry point names its call; the mask comes with it, so no
//! entry point can be given another's mask. FMI 3.0's calls are `state_machine3::Call3`, over
//! the same states.

use serde::{Deserialize, Serialize};

/// FMI 2.0 states: both interfaces' (Instantiated, InitializationMode, Terminated, Error,
/// Fatal), Co-Simulation's (StepComplete, StepFailed) and Model Exchange's (EventMode,
/// ContinuousTimeMode). An instance of one interface never reaches the other's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
    EventMode,
    ContinuousTimeMode,
}

impl Phase {
    pub const fn bit(self) -> u32 {
        1 << self as u32
    }
}

/// Allowed-state masks, after the FMI 2.0 state machines.
pub mod mask {
    use super::Phase::*;
    pub const EVENT: u32 = EventMode.bit();
    pub const CONTINUOUS: u32 = ContinuousTimeMode.bit();
    /// Model Exchange after initialisation.
    pub const ME_RUNNING: u32 = EVENT | CONTINUOUS;
    pub const INSTANTIATED: u32 = Instantiated.bit();
    pub const INIT: u32 = InitializationMode.bit();
    pub const STEP_COMPLETE: u32 = StepComplete.bit();
    pub const STEP_FAILED: u32 = StepFailed.bit();
    pub const TERMINATED: u32 = Terminated.bit();
    pub const ERROR: u32 = Error.bit();
    pub const FATAL: u32 = Fatal.bit();
    pub const ANY: u32 = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR | FATAL | ME_RUNNING;
    pub const ANY_BUT_FATAL: u32 = ANY & !FATAL;
    /// In Error, values may still be inquired (for debugging), as FMI 2.0 allows.
    pub const GET: u32 = INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR | ME_RUNNING;
    /// In Continuous-Time Mode only inputs (the instance refuses parameters there).
    pub const SET: u32 = INSTANTIATED | INIT | STEP_COMPLETE | ME_RUNNING;
    /// Saving a state: only of a healthy instance (a state saved in Error could not be restored).
    pub const GET_FMU_STATE: u32 = INSTANTIATED | INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ME_RUNNING;
    /// Restoring and (de)serializing: also in Error, since FMI 2.0 names fmi2SetFMUstate as the
    /// way to continue after an fmi2Error from a state saved before it.
    pub const FMU_STATE: u32 = GET_FMU_STATE | ERROR;
    pub const DIRECTIONAL: u32 = INIT | STEP_COMPLETE | STEP_FAILED | TERMINATED | ME_RUNNING;
    /// The Model Exchange inquiries, as the FMI 2.0 table has them.
    pub const STATES_AND_INDICATORS: u32 = INIT | ME_RUNNING | TERMINATED | ERROR;
    pub const DERIVATIVES: u32 = ME_RUNNING | TERMINATED | ERROR;
    pub const NOMINALS: u32 = INSTANTIATED | ME_RUNNING | TERMINATED | ERROR;
    pub const INPUT_DERIVATIVES: u32 = INSTANTIATED | INIT | STEP_COMPLETE;
    pub const OUTPUT_DERIVATIVES: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED | ERROR;
    pub const STATUS: u32 = STEP_COMPLETE | STEP_FAILED | TERMINATED;
}

/// The standard an instance was instantiated through: its calls, its logger, its FMU states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Standard {
    Fmi2,
    Fmi3,
}

impl Standard {
    pub const fn name(self) -> &'static str {
        match self {
            Standard::Fmi2 => "FMI 2.0",
            Standard::Fmi3 => "FMI 3.0",
        }
    }
}

/// A call of either standard: its name for messages and whether it may be made now.
pub trait FmiCall: Copy {
    const STANDARD: Standard;
    fn name(self) -> &'static str;
    /// Whether the call is allowed in `phase` on an instance of that interface.
    fn allowed(self, phase: Phase, model_exchange: bool) -> bool;
}

impl FmiCall for Call {
    const STANDARD: Standard = Standard::Fmi2;
    fn name(self) -> &'static str {
        Call::name(self)
    }
    fn allowed(self, phase: Phase, _model_exchange: bool) -> bool {
        self.allowed_in(phase)
    }
}

/// Every FMI 2.0 call that acts on an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    SetReal,
    GetInteger,
    SetInteger,
    GetBoolean,
    SetBoolean,
    GetString,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Call {
    pub const fn name(self) -> &'static str {
        use Call::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            SetReal => "fmi2SetReal",
            GetInteger => "fmi2GetInteger",
            SetInteger => "fmi2SetInteger",
            GetBoolean => "fmi2GetBoolean",
            SetBoolean => "fmi2SetBoolean",
            GetString => "fmi2GetString",
            SetString => "fmi2SetString",
            GetFmuState => "fmi2GetFMUstate",
            SetFmuState => "fmi2SetFMUstate",
            FreeFmuState => "fmi2FreeFMUstate",
            SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            SerializeFmuState => "fmi2SerializeFMUstate",
            DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
            EnterEventMode => "fmi2EnterEventMode",
            NewDiscreteStates => "fmi2NewDiscreteStates",
            EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            SetTime => "fmi2SetTime",
            SetContinuousStates => "fmi2SetContinuousStates",
            GetDerivatives => "fmi2GetDerivatives",
            GetEventIndicators => "fmi2GetEventIndicators",
            GetContinuousStates => "fmi2GetContinuousStates",
            GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
        }
    }

    /// The states in which the call is allowed.
    pub const fn mask(self) -> u32 {
        use Call::*;
        match self {
            SetDebugLogging | Reset => mask::ANY_BUT_FATAL,
            SetupExperiment | EnterInitializationMode => mask::INSTANTIATED,
            ExitInitializationMode => mask::INIT,
            Terminate => mask::STEP_COMPLETE | mask::STEP_FAILED | mask::ME_RUNNING,
            GetReal | GetInteger | GetBoolean | GetString => mask::GET,
            SetReal | SetInteger | SetBoolean | SetString => mask::SET,
            GetFmuState => mask::GET_FMU_STATE,
            SetFmuState | SerializedFmuStateSize | SerializeFmuState | DeSerializeFmuState => mask::FMU_STATE,
            // Releasing memory is always allowed, also in Fatal (like fmi2FreeInstance).
            FreeFmuState => mask::ANY,
            GetDirectionalDerivative => mask::DIRECTIONAL,
            SetRealInputDerivatives => mask::INPUT_DERIVATIVES,
            GetRealOutputDerivatives => mask::OUTPUT_DERIVATIVES,
            DoStep => mask::STEP_COMPLETE,
            // needs a step in progress, which never exists (no asynchronous stepping)
            CancelStep => 0,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => mask::STATUS,
            EnterEventMode | SetTime => mask::ME_RUNNING,
            NewDiscreteStates | EnterContinuousTimeMode => mask::EVENT,
            CompletedIntegratorStep | SetContinuousStates => mask::CONTINUOUS,
            GetEventIndicators | GetContinuousStates => mask::STATES_AND_INDICATORS,
            GetDerivatives => mask::DERIVATIVES,
            GetNominalsOfContinuousStates => mask::NOMINALS,
        }
    }

    pub const fn allowed_in(self, phase: Phase) -> bool {
        self.mask() & phase.bit() != 0
    }
}
