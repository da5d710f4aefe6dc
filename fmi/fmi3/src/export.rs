//! [`export_fmi3!`]: the `extern "C"` symbols of an FMI 3.0 FMU crate.

/// Defines, in the crate where it is expanded, every function of fmi3Functions.h (FMI 3.0.2)
/// as `#[no_mangle] pub unsafe extern "C"`, each a one-line call into
/// [`fmi3::api`](crate::api) / [`fmi3::snapshot`](crate::snapshot) for `$model` (any
/// [`fmi2::Model`], the FMI 2.0 FMU's own).
///
/// The FMU is Co-Simulation only, yet the Model Exchange and Scheduled Execution functions are
/// exported too: fmpy's `FMU3Slave` (0.3.32) binds every `fmi3*` function of the header when it
/// loads the library, and fails on a missing one. Their instantiation functions return NULL
/// with a log line, the others fmi3Error with a log line ("not a Co-Simulation function").
/// Nothing else is exported.
///
/// ```ignore
/// // lib.rs of an FMU's library crate (crate-type = ["cdylib", "rlib"]): both versions
/// fmi2::export_fmi2!(my_fmu::MyModel);
/// fmi3::export_fmi3!(my_fmu::MyModel);
/// ```
///
/// Expand it once per shared library: the symbols are unprefixed (`fmi3DoStep`, ...), none of
/// them an `fmi2*` name, so it links beside `fmi2::export_fmi2!`.
///
/// An FMU with Model Exchange too (its model an [`fmi2::ContinuousModel`]) expands
/// `export_fmi3!(MyModel, model_exchange)`: the same 75 symbols, the Model Exchange ones
/// ([`crate::model_exchange`]) then instantiating and running Model Exchange instances.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::export_fmi3!(@common $model, $crate::model_exchange::co_simulation_only);
    };
    ($model:ty, model_exchange) => {
        $crate::export_fmi3!(@common $model, $crate::model_exchange);
    };
    (@common $model:ty, $me:path) => {
        #[allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments, unused_variables)]
        mod __fmi3_exports {
            #[allow(unused_imports)]
            use super::*;
            use ::std::os::raw::c_char;
            use $crate::api as __a;
            use $me as __me;
            use $crate::ffi::*;
            use $crate::snapshot as __s;
            use $crate::state as __st;
            type __M = $model;
            type VR = *const fmi3ValueReference;

            const ME: &str = "Model Exchange";
            const NO_CLOCKS: &str = "Clock";
            const NO_DEPENDENCIES: &str =
                "providesPerElementDependencies = false: the ModelStructure declares the dependencies";

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
                __a::get_version()
            }
            $crate::__fmi2::c_symbols! { __M;
                fmi3SetDebugLogging(
                    instance: fmi3Instance,
                    loggingOn: fmi3Boolean,
                    nCategories: usize,
                    categories: *const fmi3String,
                ) -> fmi3Status => __a::set_debug_logging;
                fmi3InstantiateModelExchange(
                    instanceName: fmi3String,
                    instantiationToken: fmi3String,
                    resourcePath: fmi3String,
                    visible: fmi3Boolean,
                    loggingOn: fmi3Boolean,
                    instanceEnvironment: fmi3InstanceEnvironment,
                    logMessage: Option<fmi3LogMessageCallback>,
                ) -> fmi3Instance => __me::instantiate_model_exchange;
                fmi3InstantiateCoSimulation(
                    instanceName: fmi3String,
                    instantiationToken: fmi3String,
                    resourcePath: fmi3String,
                    visible: fmi3Boolean,
                    loggingOn: fmi3Boolean,
                    eventModeUsed: fmi3Boolean,
                    earlyReturnAllowed: fmi3Boolean,
                    requiredIntermediateVariables: VR,
                    nRequiredIntermediateVariables: usize,
                    instanceEnvironment: fmi3InstanceEnvironment,
                    logMessage: Option<fmi3LogMessageCallback>,
                    intermediateUpdate: Option<fmi3IntermediateUpdateCallback>,
                ) -> fmi3Instance => __a::instantiate_co_simulation;
                fmi3FreeInstance(instance: fmi3Instance) => __a::free_instance;
                fmi3EnterInitializationMode(
                    instance: fmi3Instance,
                    toleranceDefined: fmi3Boolean,
                    tolerance: fmi3Float64,
                    startTime: fmi3Float64,
                    stopTimeDefined: fmi3Boolean,
                    stopTime: fmi3Float64,
                ) -> fmi3Status => __a::enter_initialization_mode;
                fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status => __a::exit_initialization_mode;
                fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status => __me::enter_event_mode;
                fmi3Terminate(instance: fmi3Instance) -> fmi3Status => __a::terminate;
                fmi3Reset(instance: fmi3Instance) -> fmi3Status => __a::reset;
                fmi3GetFMUState(
                    instance: fmi3Instance,
                    FMUState: *mut fmi3FMUState,
                ) -> fmi3Status => __s::get_fmu_state;
                fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status => __s::set_fmu_state;
                fmi3FreeFMUState(
                    instance: fmi3Instance,
                    FMUState: *mut fmi3FMUState,
                ) -> fmi3Status => __s::free_fmu_state;
                fmi3SerializedFMUStateSize(
                    instance: fmi3Instance,
                    FMUState: fmi3FMUState,
                    size: *mut usize,
                ) -> fmi3Status => __s::serialized_fmu_state_size;
                fmi3SerializeFMUState(
                    instance: fmi3Instance,
                    FMUState: fmi3FMUState,
                    serializedState: *mut fmi3Byte,
                    size: usize,
                ) -> fmi3Status => __s::serialize_fmu_state;
                fmi3DeserializeFMUState(
                    instance: fmi3Instance,
                    serializedState: *const fmi3Byte,
                    size: usize,
                    FMUState: *mut fmi3FMUState,
                ) -> fmi3Status => __s::deserialize_fmu_state;
                fmi3UpdateDiscreteStates(
                    instance: fmi3Instance,
                    discreteStatesNeedUpdate: *mut fmi3Boolean,
                    terminateSimulation: *mut fmi3Boolean,
                    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                    nextEventTimeDefined: *mut fmi3Boolean,
                    nextEventTime: *mut fmi3Float64,
                ) -> fmi3Status => __me::update_discrete_states;
                fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status => __me::enter_continuous_time_mode;
                fmi3CompletedIntegratorStep(
                    instance: fmi3Instance,
                    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                    enterEventMode: *mut fmi3Boolean,
                    terminateSimulation: *mut fmi3Boolean,
                ) -> fmi3Status => __me::completed_integrator_step;
                fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status => __me::set_time;
                fmi3GetNumberOfEventIndicators(
                    instance: fmi3Instance,
                    nEventIndicators: *mut usize,
                ) -> fmi3Status => __me::get_number_of_event_indicators;
                fmi3GetNumberOfContinuousStates(
                    instance: fmi3Instance,
                    nContinuousStates: *mut usize,
                ) -> fmi3Status => __me::get_number_of_continuous_states;
                fmi3DoStep(
                    instance: fmi3Instance,
                    currentCommunicationPoint: fmi3Float64,
                    communicationStepSize: fmi3Float64,
                    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                    eventHandlingNeeded: *mut fmi3Boolean,
                    terminateSimulation: *mut fmi3Boolean,
                    earlyReturn: *mut fmi3Boolean,
                    lastSuccessfulTime: *mut fmi3Float64,
                ) -> fmi3Status => __a::do_step;
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: Option<fmi3LogMessageCallback>,
                clockUpdate: Option<fmi3ClockUpdateCallback>,
                lockPreemption: Option<fmi3LockPreemptionCallback>,
                unlockPreemption: Option<fmi3UnlockPreemptionCallback>,
            ) -> fmi3Instance {
                __a::instantiate_other::<__M>(
                    "fmi3InstantiateScheduledExecution",
                    "Scheduled Execution",
                    instanceEnvironment,
                    logMessage,
                )
            }
            // getters
            // setters
            // FMU state
            // Model Exchange (refused by a Co-Simulation-only FMU)
            // Co-Simulation
            $crate::__fmi2::c_symbols! { __M; arrays(fmi3Float64, fmi3Instance) -> fmi3Status;
                fmi3SetContinuousStates(const) => __me::set_continuous_states;
                fmi3GetContinuousStateDerivatives(mut) => __me::get_continuous_state_derivatives;
                fmi3GetEventIndicators(mut) => __me::get_event_indicators;
                fmi3GetContinuousStates(mut) => __me::get_continuous_states;
                fmi3GetNominalsOfContinuousStates(mut) => __me::get_nominals_of_continuous_states;
            }

            // the accessors of the types the variables have
            $crate::export_fmi3!(@values
                fmi3GetFloat64: fmi3Float64 => get_float64, fmi3SetFloat64: fmi3Float64 => set_float64;
                fmi3GetInt32: fmi3Int32 => get_int32, fmi3SetInt32: fmi3Int32 => set_int32;
                fmi3GetInt64: fmi3Int64 => get_int64, fmi3SetInt64: fmi3Int64 => set_int64;
                fmi3GetBoolean: fmi3Boolean => get_boolean, fmi3SetBoolean: fmi3BooleanByte => set_boolean;
                fmi3GetString: fmi3String => get_string, fmi3SetString: fmi3String => set_string;
            );

            // the accessors of types no variable has: refused naming the variable's type
            $crate::export_fmi3!(@no_such_value_type
                fmi3GetFloat32, fmi3SetFloat32: fmi3Float32 => "Float32";
                fmi3GetInt8, fmi3SetInt8: fmi3Int8 => "Int8";
                fmi3GetUInt8, fmi3SetUInt8: fmi3UInt8 => "UInt8";
                fmi3GetInt16, fmi3SetInt16: fmi3Int16 => "Int16";
                fmi3GetUInt16, fmi3SetUInt16: fmi3UInt16 => "UInt16";
                fmi3GetUInt32, fmi3SetUInt32: fmi3UInt32 => "UInt32";
                fmi3GetUInt64, fmi3SetUInt64: fmi3UInt64 => "UInt64";
            );
            $crate::export_fmi3!(@no_such_type
                GET {
                    fmi3GetBinary(valueSizes: *mut usize, values: *mut fmi3Binary, nValues: usize) => "Binary";
                }
                GET_CLOCK {
                    fmi3GetClock(values: *mut fmi3Clock) => NO_CLOCKS;
                    fmi3GetIntervalDecimal(
                        intervals: *mut fmi3Float64,
                        qualifiers: *mut fmi3IntervalQualifier,
                    ) => NO_CLOCKS;
                    fmi3GetIntervalFraction(
                        counters: *mut fmi3UInt64,
                        resolutions: *mut fmi3UInt64,
                        qualifiers: *mut fmi3IntervalQualifier,
                    ) => NO_CLOCKS;
                    fmi3GetShiftDecimal(shifts: *mut fmi3Float64) => NO_CLOCKS;
                    fmi3GetShiftFraction(counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) => NO_CLOCKS;
                }
                SET {
                    fmi3SetBinary(valueSizes: *const usize, values: *const fmi3Binary, nValues: usize) => "Binary";
                }
                SET_CLOCK {
                    fmi3SetClock(values: *const fmi3Clock) => NO_CLOCKS;
                    fmi3SetIntervalDecimal(intervals: *const fmi3Float64) => NO_CLOCKS;
                    fmi3SetIntervalFraction(counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => NO_CLOCKS;
                    fmi3SetShiftDecimal(shifts: *const fmi3Float64) => NO_CLOCKS;
                    fmi3SetShiftFraction(counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) => NO_CLOCKS;
                }
            );

            // functions behind capability flags that are false, and of other interfaces
            $crate::export_fmi3!(@unsupported
                fmi3GetNumberOfVariableDependencies(
                    valueReference: fmi3ValueReference,
                    nDependencies: *mut usize,
                ) in VARIABLE_DEPENDENCIES => NO_DEPENDENCIES;
                fmi3GetVariableDependencies(
                    dependent: fmi3ValueReference,
                    elementIndicesOfDependent: *mut usize,
                    independents: *mut fmi3ValueReference,
                    elementIndicesOfIndependents: *mut usize,
                    dependencyKinds: *mut fmi3DependencyKind,
                    nDependencies: usize,
                ) in VARIABLE_DEPENDENCIES => NO_DEPENDENCIES;
                fmi3GetDirectionalDerivative(
                    unknowns: VR,
                    nUnknowns: usize,
                    knowns: VR,
                    nKnowns: usize,
                    seed: *const fmi3Float64,
                    nSeed: usize,
                    sensitivity: *mut fmi3Float64,
                    nSensitivity: usize,
                ) in DERIVATIVES => "providesDirectionalDerivatives = false";
                fmi3GetAdjointDerivative(
                    unknowns: VR,
                    nUnknowns: usize,
                    knowns: VR,
                    nKnowns: usize,
                    seed: *const fmi3Float64,
                    nSeed: usize,
                    sensitivity: *mut fmi3Float64,
                    nSensitivity: usize,
                ) in DERIVATIVES => "providesAdjointDerivatives = false";
                fmi3EnterConfigurationMode() in ENTER_CONFIGURATION_MODE => "the FMU has no structural parameters";
                fmi3ExitConfigurationMode() in EXIT_CONFIGURATION_MODE => "the FMU has no structural parameters";
                fmi3EvaluateDiscreteStates() in DISCRETE_STATES => "hasEventMode = false: the FMU has no Event Mode";
                fmi3EnterStepMode(
                    ,
                ) in ENTER_STEP_MODE => "hasEventMode = false: fmi3ExitInitializationMode enters Step Mode";
                fmi3GetOutputDerivatives(
                    vr: VR,
                    nvr: usize,
                    orders: *const fmi3Int32,
                    values: *mut fmi3Float64,
                    nValues: usize,
                ) in GET_OUTPUT_DERIVATIVES => "maxOutputDerivativeOrder = 0";
                fmi3ActivateModelPartition(
                    clockReference: fmi3ValueReference,
                    activationTime: fmi3Float64,
                ) in OTHER_INTERFACE => "Scheduled Execution";
            );
        }
        pub use __fmi3_exports::*;
    };
    (@no_such_type $($mask:ident { $($name:ident($($arg:ident: $ty:ty),* $(,)?) => $what:expr;)* })*) => {
        $($(
            #[no_mangle]
            pub unsafe extern "C" fn $name(instance: fmi3Instance, vr: VR, nvr: usize, $($arg: $ty),*) -> fmi3Status {
                __a::no_such_type::<__M>(instance, stringify!($name), __st::$mask, vr, nvr, $what)
            }
        )*)*
    };
    (@values $($get:ident: $gt:ty => $gf:ident, $set:ident: $stt:ty => $sf:ident;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $get(
                instance: fmi3Instance,
                vr: VR,
                nvr: usize,
                values: *mut $gt,
                nValues: usize,
            ) -> fmi3Status {
                __a::$gf::<__M>(instance, vr, nvr, values, nValues)
            }
            #[no_mangle]
            pub unsafe extern "C" fn $set(
                instance: fmi3Instance,
                vr: VR,
                nvr: usize,
                values: *const $stt,
                nValues: usize,
            ) -> fmi3Status {
                __a::$sf::<__M>(instance, vr, nvr, values, nValues)
            }
        )*
    };
    (@no_such_value_type $($get:ident, $set:ident: $t:ty => $what:expr;)*) => {
        $crate::export_fmi3!(@no_such_type
            GET { $($get(values: *mut $t, nValues: usize) => $what;)* }
            SET { $($set(values: *const $t, nValues: usize) => $what;)* }
        );
    };
    (@unsupported $($name:ident($($arg:ident: $ty:ty),* $(,)?) in $mask:ident => $why:expr;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(instance: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
                __a::unsupported::<__M>(instance, stringify!($name), __st::$mask, $why)
            }
        )*
    };
}

/// The names of every function [`export_fmi3!`] defines, in the order of fmi3Functions.h
/// (for tests and tools).
pub const EXPORTED_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
