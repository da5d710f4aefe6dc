//! [`export_fmi2!`]: the `extern "C"` symbols of an FMU crate.

/// Defines, in the crate where it is expanded, every function of the FMI 2.0
/// co-simulation API (common functions included, model-exchange ones not) as
/// `#[no_mangle] pub unsafe extern "C"`, each a one-line call into
/// [`fmi2::api`](crate::api) / [`fmi2::snapshot`](crate::snapshot) for `$model`.
///
/// ```ignore
/// // lib.rs of an FMU crate (crate-type = ["cdylib", "rlib"])
/// fmi2::export_fmi2!(MyModel);
/// ```
///
/// Expand it once per shared library: the symbols are unprefixed (`fmi2DoStep`, ...).
///
/// An FMU with Model Exchange too (its model a [`ContinuousModel`](crate::ContinuousModel))
/// expands `export_fmi2!(MyModel, model_exchange)`: fmi2Instantiate then accepts
/// fmi2ModelExchange, and the ten Model Exchange functions
/// ([`MODEL_EXCHANGE_FUNCTIONS`](crate::MODEL_EXCHANGE_FUNCTIONS)) are exported as well.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::export_fmi2!(@common $model, None);
    };
    ($model:ty, model_exchange) => {
        $crate::export_fmi2!(@common $model, Some($crate::instance::Core::<$model>::new_continuous));
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod __fmi2_model_exchange_exports {
            #[allow(unused_imports)]
            use super::*;
            use $crate::ffi::*;
            use $crate::model_exchange as __me;
            type __M = $model;

            $crate::c_symbols! { __M;
                fmi2EnterEventMode(c: fmi2Component) -> fmi2Status => __me::enter_event_mode;
                fmi2NewDiscreteStates(
                    c: fmi2Component,
                    eventInfo: *mut fmi2EventInfo,
                ) -> fmi2Status => __me::new_discrete_states;
                fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status => __me::enter_continuous_time_mode;
                fmi2CompletedIntegratorStep(
                    c: fmi2Component,
                    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
                    enterEventMode: *mut fmi2Boolean,
                    terminateSimulation: *mut fmi2Boolean,
                ) -> fmi2Status => __me::completed_integrator_step;
                fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status => __me::set_time;
            }
            $crate::c_symbols! { __M; arrays(fmi2Real, fmi2Component) -> fmi2Status;
                fmi2SetContinuousStates(const) => __me::set_continuous_states;
                fmi2GetDerivatives(mut) => __me::get_derivatives;
                fmi2GetEventIndicators(mut) => __me::get_event_indicators;
                fmi2GetContinuousStates(mut) => __me::get_continuous_states;
                fmi2GetNominalsOfContinuousStates(mut) => __me::get_nominals_of_continuous_states;
            }
        }
        pub use __fmi2_model_exchange_exports::*;
    };
    (@common $model:ty, $model_exchange:expr) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod __fmi2_exports {
            #[allow(unused_imports)]
            use super::*;
            use ::std::os::raw::{c_char, c_int};
            use $crate::api as __a;
            use $crate::ffi::*;
            use $crate::snapshot as __s;
            type __M = $model;
            type VR = *const fmi2ValueReference;

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                __a::get_types_platform()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
                __a::get_version()
            }
            $crate::c_symbols! { __M;
                fmi2SetDebugLogging(
                    c: fmi2Component,
                    loggingOn: fmi2Boolean,
                    nCategories: usize,
                    categories: *const fmi2String,
                ) -> fmi2Status => __a::set_debug_logging;
                fmi2FreeInstance(c: fmi2Component) => __a::free_instance;
                fmi2SetupExperiment(
                    c: fmi2Component,
                    toleranceDefined: fmi2Boolean,
                    tolerance: fmi2Real,
                    startTime: fmi2Real,
                    stopTimeDefined: fmi2Boolean,
                    stopTime: fmi2Real,
                ) -> fmi2Status => __a::setup_experiment;
                fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status => __a::enter_initialization_mode;
                fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status => __a::exit_initialization_mode;
                fmi2Terminate(c: fmi2Component) -> fmi2Status => __a::terminate;
                fmi2Reset(c: fmi2Component) -> fmi2Status => __a::reset;
                fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => __s::get_fmu_state;
                fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status => __s::set_fmu_state;
                fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status => __s::free_fmu_state;
                fmi2SerializedFMUstateSize(
                    c: fmi2Component,
                    FMUstate: fmi2FMUstate,
                    size: *mut usize,
                ) -> fmi2Status => __s::serialized_fmu_state_size;
                fmi2SerializeFMUstate(
                    c: fmi2Component,
                    FMUstate: fmi2FMUstate,
                    serializedState: *mut fmi2Byte,
                    size: usize,
                ) -> fmi2Status => __s::serialize_fmu_state;
                fmi2DeSerializeFMUstate(
                    c: fmi2Component,
                    serializedState: *const fmi2Byte,
                    size: usize,
                    FMUstate: *mut fmi2FMUstate,
                ) -> fmi2Status => __s::deserialize_fmu_state;
                fmi2DoStep(
                    c: fmi2Component,
                    currentCommunicationPoint: fmi2Real,
                    communicationStepSize: fmi2Real,
                    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
                ) -> fmi2Status => __a::do_step;
                fmi2CancelStep(c: fmi2Component) -> fmi2Status => __a::cancel_step;
                fmi2GetStatus(c: fmi2Component, s: c_int, value: *mut fmi2Status) -> fmi2Status => __a::get_status;
                fmi2GetRealStatus(
                    c: fmi2Component,
                    s: c_int,
                    value: *mut fmi2Real,
                ) -> fmi2Status => __a::get_real_status;
                fmi2GetIntegerStatus(
                    c: fmi2Component,
                    s: c_int,
                    value: *mut fmi2Integer,
                ) -> fmi2Status => __a::get_integer_status;
                fmi2GetBooleanStatus(
                    c: fmi2Component,
                    s: c_int,
                    value: *mut fmi2Boolean,
                ) -> fmi2Status => __a::get_boolean_status;
                fmi2GetStringStatus(
                    c: fmi2Component,
                    s: c_int,
                    value: *mut fmi2String,
                ) -> fmi2Status => __a::get_string_status;
            }
            $crate::export_fmi2!(@values
                fmi2GetReal, fmi2SetReal: fmi2Real => get_real, set_real;
                fmi2GetInteger, fmi2SetInteger: fmi2Integer => get_integer, set_integer;
                fmi2GetBoolean, fmi2SetBoolean: fmi2Boolean => get_boolean, set_boolean;
                fmi2GetString, fmi2SetString: fmi2String => get_string, set_string;
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: c_int,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                __a::instantiate_as::<__M>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions,
                    visible,
                    loggingOn,
                    $model_exchange,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _vUnknown_ref: *const fmi2ValueReference,
                _nUnknown: usize,
                _vKnown_ref: *const fmi2ValueReference,
                _nKnown: usize,
                _dvKnown: *const fmi2Real,
                _dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                __a::get_directional_derivative::<__M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                __a::set_real_input_derivatives::<__M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                __a::get_real_output_derivatives::<__M>(c)
            }
        }
        pub use __fmi2_exports::*;
    };
    // the getter and the setter of each base type
    (@values $($get:ident, $set:ident: $t:ty => $gf:ident, $sf:ident;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $get(c: fmi2Component, vr: VR, nvr: usize, value: *mut $t) -> fmi2Status {
                __a::$gf::<__M>(c, vr, nvr, value)
            }
            #[no_mangle]
            pub unsafe extern "C" fn $set(c: fmi2Component, vr: VR, nvr: usize, value: *const $t) -> fmi2Status {
                __a::$sf::<__M>(c, vr, nvr, value)
            }
        )*
    };
}

/// Defines `#[no_mangle] pub unsafe extern "C"` functions, each the call of a layer function
/// for the model `$m` with the same arguments: `fmiXName(arg: Type, ..) -> Ret => path::function;`
/// defines the symbol `fmiXName` calling `path::function::<$m>(arg, ..)`. The symbol tables of
/// [`export_fmi2!`] and `fmi3::export_fmi3!` are written with it.
///
/// `arrays($real, $instance) -> $status;` then `fmiXName(mut) => path::function;` rows: the
/// functions of the signature `(instance, values: *mut $real, n: usize)` (`*const` for `const`),
/// the Model Exchange functions that pass an array of `n` reals.
#[macro_export]
macro_rules! c_symbols {
    ($m:ty; arrays($real:ty, $c:ty) -> $st:ty; $($name:ident($q:tt) => $($f:ident)::+;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name(instance: $c, values: *$q $real, n: usize) -> $st {
                $($f)::+::<$m>(instance, values, n)
            }
        )*
    };
    ($m:ty; $($name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $($f:ident)::+;)*) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $name($($arg: $ty),*) $(-> $ret)? {
                $($f)::+::<$m>($($arg),*)
            }
        )*
    };
}

/// The names of every function [`export_fmi2!`] defines (for tests and tools).
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
