//! The FMI 3.0 calls over the same states as FMI 2.0 (`state_machine::Phase`: Step Mode is
//! `StepComplete`, a discarded step `StepFailed`; Event Mode serves Model Exchange and, with
//! `eventModeUsed`, Co-Simulation), each with its mask and the interfaces it belongs to.

use super::state_machine::{mask, FmiCall, Phase, Standard};

/// The value types of FMI 3.0's get/set calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3Type {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

/// Which interface's instances a call serves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Interfaces {
    Both,
    ModelExchange,
    CoSimulation,
}

/// Every FMI 3.0 call that acts on an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call3 {
    SetDebugLogging,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    Get(Fmi3Type),
    Set(Fmi3Type),
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeserializeFmuState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    /// The clock calls (fmi3GetIntervalDecimal, ...): the FMUs have no clocks.
    Clock(&'static str),
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
}

/// `fmi3Get<T>` and `fmi3Set<T>` by type.
macro_rules! typed_names {
    ($get:expr, $t:expr ; $($variant:ident),*) => {
        match ($get, $t) {
            $((true, Fmi3Type::$variant) => concat!("fmi3Get", stringify!($variant)),
              (false, Fmi3Type::$variant) => concat!("fmi3Set", stringify!($variant)),)*
        }
    };
}

impl Call3 {
    fn interfaces(self) -> Interfaces {
        use Call3::*;
        match self {
            EnterContinuousTimeMode | CompletedIntegratorStep | SetTime | SetContinuousStates | GetContinuousStateDerivatives | GetEventIndicators
            | GetContinuousStates | GetNominalsOfContinuousStates | GetNumberOfEventIndicators | GetNumberOfContinuousStates => Interfaces::ModelExchange,
            EnterStepMode | GetOutputDerivatives | DoStep => Interfaces::CoSimulation,
            _ => Interfaces::Both,
        }
    }

    /// The states in which the call is allowed (on an instance of its interfaces).
    pub const fn mask(self) -> u32 {
        use Call3::*;
        match self {
            SetDebugLogging | Reset | Clock(_) | GetNumberOfVariableDependencies | GetVariableDependencies => mask::ANY_BUT_FATAL,
            EnterInitializationMode => mask::INSTANTIATED,
            ExitInitializationMode => mask::INIT,
            // Co-Simulation only with eventModeUsed (the instance checks)
            EnterEventMode => mask::CONTINUOUS | mask::STEP_COMPLETE,
            Terminate => mask::STEP_COMPLETE | mask::STEP_FAILED | mask::ME_RUNNING,
            // FMI 3.0 also lets the start values be read before initialisation
            Get(_) => mask::GET | mask::INSTANTIATED,
            Set(_) => mask::SET,
            GetFmuState => mask::GET_FMU_STATE,
            SetFmuState | SerializedFmuStateSize | SerializeFmuState | DeserializeFmuState => mask::FMU_STATE,
            FreeFmuState => mask::ANY,
            GetDirectionalDerivative | GetAdjointDerivative => mask::DIRECTIONAL,
            EnterConfigurationMode => mask::INSTANTIATED | mask::STEP_COMPLETE | mask::EVENT,
            // never in Configuration Mode: the FMUs have no structural parameters
            ExitConfigurationMode => 0,
            UpdateDiscreteStates => mask::EVENT,
            EnterContinuousTimeMode => mask::EVENT,
            CompletedIntegratorStep | SetContinuousStates => mask::CONTINUOUS,
            SetTime => mask::ME_RUNNING,
            GetContinuousStateDerivatives => mask::DERIVATIVES | mask::INIT,
            GetEventIndicators | GetContinuousStates => mask::STATES_AND_INDICATORS,
            GetNominalsOfContinuousStates => mask::NOMINALS | mask::INIT,
            GetNumberOfEventIndicators | GetNumberOfContinuousStates => mask::ANY_BUT_FATAL,
            EnterStepMode => mask::EVENT,
            GetOutputDerivatives => mask::OUTPUT_DERIVATIVES,
            DoStep => mask::STEP_COMPLETE,
        }
    }
}

impl FmiCall for Call3 {
    const STANDARD: Standard = Standard::Fmi3;

    fn name(self) -> &'static str {
        use Call3::*;
        match self {
            SetDebugLogging => "fmi3SetDebugLogging",
            EnterInitializationMode => "fmi3EnterInitializationMode",
            ExitInitializationMode => "fmi3ExitInitializationMode",
            EnterEventMode => "fmi3EnterEventMode",
            Terminate => "fmi3Terminate",
            Reset => "fmi3Reset",
            Get(t) => typed_names!(true, t ; Float32, Float64, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Boolean, String, Binary, Clock),
            Set(t) => typed_names!(false, t ; Float32, Float64, Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Boolean, String, Binary, Clock),
            GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            GetVariableDependencies => "fmi3GetVariableDependencies",
            GetFmuState => "fmi3GetFMUState",
            SetFmuState => "fmi3SetFMUState",
            FreeFmuState => "fmi3FreeFMUState",
            SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            SerializeFmuState => "fmi3SerializeFMUState",
            DeserializeFmuState => "fmi3DeserializeFMUState",
            GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            GetAdjointDerivative => "fmi3GetAdjointDerivative",
            EnterConfigurationMode => "fmi3EnterConfigurationMode",
            ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Clock(name) => name,
            UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            SetTime => "fmi3SetTime",
            SetContinuousStates => "fmi3SetContinuousStates",
            GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            GetEventIndicators => "fmi3GetEventIndicators",
            GetContinuousStates => "fmi3GetContinuousStates",
            GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            EnterStepMode => "fmi3EnterStepMode",
            GetOutputDerivatives => "fmi3GetOutputDerivatives",
            DoStep => "fmi3DoStep",
        }
    }

    fn allowed(self, phase: Phase, model_exchange: bool) -> bool {
        let interface = match self.interfaces() {
            Interfaces::Both => true,
            Interfaces::ModelExchange => model_exchange,
            Interfaces::CoSimulation => !model_exchange,
        };
        interface && self.mask() & phase.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_call_of_the_other_interface_is_refused_in_every_state() {
        for phase in [Phase::Instantiated, Phase::InitializationMode, Phase::EventMode, Phase::ContinuousTimeMode, Phase::StepComplete] {
            assert!(!Call3::DoStep.allowed(phase, true));
            assert!(!Call3::SetContinuousStates.allowed(phase, false));
        }
        assert!(Call3::DoStep.allowed(Phase::StepComplete, false));
        assert_eq!(Call3::Get(Fmi3Type::Float64).name(), "fmi3GetFloat64");
        assert_eq!(Call3::Set(Fmi3Type::Boolean).name(), "fmi3SetBoolean");
    }
}
