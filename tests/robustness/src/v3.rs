//! The FMI 3.0 half of the harness: the three FMUs' libraries (the same files as the FMI 2.0
//! half's) loaded with `libloading` and called through their `fmi3*` symbols (a second symbol table, every
//! function of fmi3Functions.h: loading fails on a missing one, as fmpy's does), with a
//! recording `logMessage` (not variadic in FMI 3.0: no ABI shim).
#![allow(clippy::missing_safety_doc, clippy::type_complexity)]

use crate::{text, ClosedLoop, Instance, Kind, St, KINDS, OK, WARNING};
use model_description::{Fmi3Type, Fmi3Variable};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::c_char;
use std::sync::{Mutex, OnceLock};

pub type I = *mut c_void;
type Vr = *const u32;
type P = *const c_void;
type M = *mut c_void;

impl Kind {
    pub fn token(self) -> &'static CStr {
        static T: OnceLock<[CString; 3]> = OnceLock::new();
        &T.get_or_init(|| KINDS.map(|k| CString::new(k.description().fmi3_instantiation_token()).unwrap()))
            [self as usize]
    }

    pub fn api3(self) -> &'static Api3 {
        static APIS: OnceLock<[Api3; 3]> = OnceLock::new();
        &APIS.get_or_init(|| KINDS.map(Api3::load))[self as usize]
    }

    /// The FMI 3.0 variables of the description.
    pub fn vars3(self) -> &'static [Fmi3Variable] {
        static V: OnceLock<[Vec<Fmi3Variable>; 3]> = OnceLock::new();
        &V.get_or_init(|| KINDS.map(|k| k.description().fmi3_variables()))[self as usize]
    }

    /// The FMI 3.0 value references of one type, with their element counts.
    pub fn vrs3_of(self, ty: Fmi3Type) -> Vec<(u32, usize)> {
        self.vars3().iter().filter(|v| v.ty == ty).map(|v| (v.value_reference, v.elements.len())).collect()
    }

    /// The FMI 3.0 variable called `name`.
    pub fn var3(self, name: &str) -> &'static Fmi3Variable {
        self.vars3().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{self:?}: no FMI 3.0 variable {name}"))
    }
}

pub type LogCb = unsafe extern "C" fn(*mut c_void, St, *const c_char, *const c_char);

symbol_table! {
    /// The `fmi3*` functions of one loaded library. Statuses are read as `c_int`.
    Api3 {
        get_version: b"fmi3GetVersion\0" => fn() -> *const c_char;
        set_debug_logging: b"fmi3SetDebugLogging\0" => fn(I, bool, usize, *const *const c_char) -> St;
        instantiate_me: b"fmi3InstantiateModelExchange\0" => fn(*const c_char, *const c_char, *const c_char, bool, bool, M, Option<LogCb>) -> I;
        instantiate_cs: b"fmi3InstantiateCoSimulation\0" => fn(*const c_char, *const c_char, *const c_char, bool, bool, bool, bool, Vr, usize, M, Option<LogCb>, P) -> I;
        instantiate_se: b"fmi3InstantiateScheduledExecution\0" => fn(*const c_char, *const c_char, *const c_char, bool, bool, M, Option<LogCb>, P, P, P) -> I;
        free_instance: b"fmi3FreeInstance\0" => fn(I);
        enter_initialization_mode: b"fmi3EnterInitializationMode\0" => fn(I, bool, f64, f64, bool, f64) -> St;
        exit_initialization_mode: b"fmi3ExitInitializationMode\0" => fn(I) -> St;
        enter_event_mode: b"fmi3EnterEventMode\0" => fn(I) -> St;
        terminate: b"fmi3Terminate\0" => fn(I) -> St;
        reset: b"fmi3Reset\0" => fn(I) -> St;
        get_float32: b"fmi3GetFloat32\0" => fn(I, Vr, usize, *mut f32, usize) -> St;
        get_float64: b"fmi3GetFloat64\0" => fn(I, Vr, usize, *mut f64, usize) -> St;
        get_int8: b"fmi3GetInt8\0" => fn(I, Vr, usize, *mut i8, usize) -> St;
        get_uint8: b"fmi3GetUInt8\0" => fn(I, Vr, usize, *mut u8, usize) -> St;
        get_int16: b"fmi3GetInt16\0" => fn(I, Vr, usize, *mut i16, usize) -> St;
        get_uint16: b"fmi3GetUInt16\0" => fn(I, Vr, usize, *mut u16, usize) -> St;
        get_int32: b"fmi3GetInt32\0" => fn(I, Vr, usize, *mut i32, usize) -> St;
        get_uint32: b"fmi3GetUInt32\0" => fn(I, Vr, usize, *mut u32, usize) -> St;
        get_int64: b"fmi3GetInt64\0" => fn(I, Vr, usize, *mut i64, usize) -> St;
        get_uint64: b"fmi3GetUInt64\0" => fn(I, Vr, usize, *mut u64, usize) -> St;
        get_boolean: b"fmi3GetBoolean\0" => fn(I, Vr, usize, *mut u8, usize) -> St;
        get_string: b"fmi3GetString\0" => fn(I, Vr, usize, *mut *const c_char, usize) -> St;
        get_binary: b"fmi3GetBinary\0" => fn(I, Vr, usize, *mut usize, *mut *const u8, usize) -> St;
        get_clock: b"fmi3GetClock\0" => fn(I, Vr, usize, *mut u8) -> St;
        set_float32: b"fmi3SetFloat32\0" => fn(I, Vr, usize, *const f32, usize) -> St;
        set_float64: b"fmi3SetFloat64\0" => fn(I, Vr, usize, *const f64, usize) -> St;
        set_int8: b"fmi3SetInt8\0" => fn(I, Vr, usize, *const i8, usize) -> St;
        set_uint8: b"fmi3SetUInt8\0" => fn(I, Vr, usize, *const u8, usize) -> St;
        set_int16: b"fmi3SetInt16\0" => fn(I, Vr, usize, *const i16, usize) -> St;
        set_uint16: b"fmi3SetUInt16\0" => fn(I, Vr, usize, *const u16, usize) -> St;
        set_int32: b"fmi3SetInt32\0" => fn(I, Vr, usize, *const i32, usize) -> St;
        set_uint32: b"fmi3SetUInt32\0" => fn(I, Vr, usize, *const u32, usize) -> St;
        set_int64: b"fmi3SetInt64\0" => fn(I, Vr, usize, *const i64, usize) -> St;
        set_uint64: b"fmi3SetUInt64\0" => fn(I, Vr, usize, *const u64, usize) -> St;
        set_boolean: b"fmi3SetBoolean\0" => fn(I, Vr, usize, *const u8, usize) -> St;
        set_string: b"fmi3SetString\0" => fn(I, Vr, usize, *const *const c_char, usize) -> St;
        set_binary: b"fmi3SetBinary\0" => fn(I, Vr, usize, *const usize, *const *const u8, usize) -> St;
        set_clock: b"fmi3SetClock\0" => fn(I, Vr, usize, *const u8) -> St;
        get_number_of_variable_dependencies: b"fmi3GetNumberOfVariableDependencies\0" => fn(I, u32, *mut usize) -> St;
        get_variable_dependencies: b"fmi3GetVariableDependencies\0" => fn(I, u32, *mut usize, *mut u32, *mut usize, *mut i32, usize) -> St;
        get_fmu_state: b"fmi3GetFMUState\0" => fn(I, *mut *mut c_void) -> St;
        set_fmu_state: b"fmi3SetFMUState\0" => fn(I, *mut c_void) -> St;
        free_fmu_state: b"fmi3FreeFMUState\0" => fn(I, *mut *mut c_void) -> St;
        serialized_fmu_state_size: b"fmi3SerializedFMUStateSize\0" => fn(I, *mut c_void, *mut usize) -> St;
        serialize_fmu_state: b"fmi3SerializeFMUState\0" => fn(I, *mut c_void, *mut u8, usize) -> St;
        deserialize_fmu_state: b"fmi3DeserializeFMUState\0" => fn(I, *const u8, usize, *mut *mut c_void) -> St;
        get_directional_derivative: b"fmi3GetDirectionalDerivative\0" => fn(I, Vr, usize, Vr, usize, *const f64, usize, *mut f64, usize) -> St;
        get_adjoint_derivative: b"fmi3GetAdjointDerivative\0" => fn(I, Vr, usize, Vr, usize, *const f64, usize, *mut f64, usize) -> St;
        enter_configuration_mode: b"fmi3EnterConfigurationMode\0" => fn(I) -> St;
        exit_configuration_mode: b"fmi3ExitConfigurationMode\0" => fn(I) -> St;
        get_interval_decimal: b"fmi3GetIntervalDecimal\0" => fn(I, Vr, usize, *mut f64, *mut i32) -> St;
        get_interval_fraction: b"fmi3GetIntervalFraction\0" => fn(I, Vr, usize, *mut u64, *mut u64, *mut i32) -> St;
        get_shift_decimal: b"fmi3GetShiftDecimal\0" => fn(I, Vr, usize, *mut f64) -> St;
        get_shift_fraction: b"fmi3GetShiftFraction\0" => fn(I, Vr, usize, *mut u64, *mut u64) -> St;
        set_interval_decimal: b"fmi3SetIntervalDecimal\0" => fn(I, Vr, usize, *const f64) -> St;
        set_interval_fraction: b"fmi3SetIntervalFraction\0" => fn(I, Vr, usize, *const u64, *const u64) -> St;
        set_shift_decimal: b"fmi3SetShiftDecimal\0" => fn(I, Vr, usize, *const f64) -> St;
        set_shift_fraction: b"fmi3SetShiftFraction\0" => fn(I, Vr, usize, *const u64, *const u64) -> St;
        evaluate_discrete_states: b"fmi3EvaluateDiscreteStates\0" => fn(I) -> St;
        update_discrete_states: b"fmi3UpdateDiscreteStates\0" => fn(I, *mut bool, *mut bool, *mut bool, *mut bool, *mut bool, *mut f64) -> St;
        enter_continuous_time_mode: b"fmi3EnterContinuousTimeMode\0" => fn(I) -> St;
        completed_integrator_step: b"fmi3CompletedIntegratorStep\0" => fn(I, bool, *mut bool, *mut bool) -> St;
        set_time: b"fmi3SetTime\0" => fn(I, f64) -> St;
        set_continuous_states: b"fmi3SetContinuousStates\0" => fn(I, *const f64, usize) -> St;
        get_continuous_state_derivatives: b"fmi3GetContinuousStateDerivatives\0" => fn(I, *mut f64, usize) -> St;
        get_event_indicators: b"fmi3GetEventIndicators\0" => fn(I, *mut f64, usize) -> St;
        get_continuous_states: b"fmi3GetContinuousStates\0" => fn(I, *mut f64, usize) -> St;
        get_nominals_of_continuous_states: b"fmi3GetNominalsOfContinuousStates\0" => fn(I, *mut f64, usize) -> St;
        get_number_of_event_indicators: b"fmi3GetNumberOfEventIndicators\0" => fn(I, *mut usize) -> St;
        get_number_of_continuous_states: b"fmi3GetNumberOfContinuousStates\0" => fn(I, *mut usize) -> St;
        enter_step_mode: b"fmi3EnterStepMode\0" => fn(I) -> St;
        get_output_derivatives: b"fmi3GetOutputDerivatives\0" => fn(I, Vr, usize, *const i32, *mut f64, usize) -> St;
        do_step: b"fmi3DoStep\0" => fn(I, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> St;
        activate_model_partition: b"fmi3ActivateModelPartition\0" => fn(I, u32, f64) -> St;
    }
}

/// One logged message.
#[derive(Debug, Clone)]
pub struct Rec3 {
    pub status: St,
    pub category: String,
    pub message: String,
}

/// What an instance gets as instanceEnvironment: its log.
#[derive(Default)]
pub struct Env3 {
    pub recs: Mutex<Vec<Rec3>>,
}

pub unsafe extern "C" fn recorder3(env: *mut c_void, status: St, category: *const c_char, message: *const c_char) {
    // never panic here: an unwind would cross the FMU's frames
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        let e = &*(env as *const Env3);
        e.recs.lock().unwrap_or_else(|p| p.into_inner()).push(Rec3 {
            status,
            category: text(category),
            message: text(message),
        });
    });
}

/// The output arguments of one fmi3DoStep.
#[derive(Debug, Clone, Copy)]
pub struct Step3 {
    pub status: St,
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// One FMI 3.0 instance and its log. Freed on drop.
pub struct Inst3 {
    pub kind: Kind,
    pub api: &'static Api3,
    pub c: I,
    pub env: Box<Env3>,
}

unsafe impl Send for Inst3 {}

impl Instance for Inst3 {
    type Record = Rec3;

    /// fmi3InstantiateCoSimulation with valid arguments; `None` if it returns NULL.
    fn new(kind: Kind, name: &str, logging_on: bool) -> Option<Inst3> {
        let api = kind.api3();
        let env = Box::<Env3>::default();
        let name = CString::new(name).unwrap();
        let c = unsafe {
            (api.instantiate_cs)(
                name.as_ptr(),
                kind.token().as_ptr(),
                c"/tmp/resources/".as_ptr(),
                false,
                logging_on,
                false,
                false,
                std::ptr::null(),
                0,
                &*env as *const Env3 as *mut c_void,
                Some(recorder3),
                std::ptr::null(),
            )
        };
        (!c.is_null()).then(|| Inst3 { kind, api, c, env })
    }

    /// Enter and exit initialization.
    fn init(&self, t0: f64) -> St {
        unsafe {
            let s = (self.api.enter_initialization_mode)(self.c, false, 0.0, t0, false, 0.0);
            if s > WARNING {
                return s;
            }
            (self.api.exit_initialization_mode)(self.c)
        }
    }

    fn step_status(&self, t: f64, h: f64) -> St {
        self.step(t, h).status
    }

    instance_of_table!(u8);
}

impl Inst3 {
    pub fn step(&self, t: f64, h: f64) -> Step3 {
        let (mut e, mut term, mut early, mut last) = (false, false, false, f64::NAN);
        let status = unsafe { (self.api.do_step)(self.c, t, h, true, &mut e, &mut term, &mut early, &mut last) };
        Step3 {
            status,
            event_handling_needed: e,
            terminate_simulation: term,
            early_return: early,
            last_successful_time: last,
        }
    }

    /// fmi3GetFloat64 of every element of `vrs`.
    pub fn get_float64(&self, vrs: &[u32]) -> (St, Vec<f64>) {
        let n = vrs
            .iter()
            .map(|vr| self.kind.vars3().iter().find(|v| v.value_reference == *vr).map_or(1, |v| v.elements.len()))
            .sum();
        let mut v = vec![0.0; n];
        let s = unsafe { (self.api.get_float64)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n) };
        (s, v)
    }

    pub fn set_float64(&self, vrs: &[u32], vals: &[f64]) -> St {
        unsafe { (self.api.set_float64)(self.c, vrs.as_ptr(), vrs.len(), vals.as_ptr(), vals.len()) }
    }

    /// The value of a choice or Integer parameter by name, through the accessor of its FMI 3.0
    /// type (Int64 for an Enumeration, Int32 else).
    pub fn set_integer_by_name(&self, name: &str, value: i64) -> St {
        let v = self.kind.var3(name);
        let vr = [v.value_reference];
        unsafe {
            match v.ty {
                Fmi3Type::Enumeration => (self.api.set_int64)(self.c, vr.as_ptr(), 1, [value].as_ptr(), 1),
                _ => (self.api.set_int32)(self.c, vr.as_ptr(), 1, [value as i32].as_ptr(), 1),
            }
        }
    }
}

impl Drop for Inst3 {
    fn drop(&mut self) {
        unsafe { (self.api.free_instance)(self.c) }
    }
}

/// The closed loop plant + controller through the FMI 3.0 ABI, as [`crate::Loop`] through the
/// FMI 2.0 one (Gauss-Seidel: the controller steps with the plant's outputs at t, then the
/// plant with its new inputs). The coupling is by the FMI 2.0 names' elements: a name is a
/// scalar FMI 3.0 variable or an element of an array, read and written through its array.
pub struct Loop3 {
    pub plant: Inst3,
    pub ctrl: Inst3,
    pub t: f64,
    pub h: f64,
    meas_plant: Vec<u32>,
    meas_idx_plant: Vec<usize>,
    meas_ctrl: Vec<u32>,
    meas_idx_ctrl: Vec<usize>,
    tau_ctrl: Vec<u32>,
    tau_idx_ctrl: Vec<usize>,
    tau_plant: Vec<u32>,
    tau_idx_plant: Vec<usize>,
}

/// The FMI 3.0 value references covering the FMI 2.0 variables `names` of `kind` (each array
/// once), and where each name's value lies in the values they read.
fn cover(kind: Kind, names: &[String]) -> (Vec<u32>, Vec<usize>) {
    let md = kind.description();
    let mut vrs: Vec<u32> = Vec::new();
    let mut offsets: Vec<(u32, usize)> = Vec::new();
    let mut idx = Vec::new();
    for n in names {
        let i = md.vr(n) as usize;
        let v = kind.vars3().iter().find(|v| v.elements.contains(&i)).expect("covered");
        if !vrs.contains(&v.value_reference) {
            let start = offsets.last().map_or(0, |(vr, off)| {
                off + kind.vars3().iter().find(|w| w.value_reference == *vr).unwrap().elements.len()
            });
            vrs.push(v.value_reference);
            offsets.push((v.value_reference, start));
        }
        let off = offsets.iter().find(|(vr, _)| *vr == v.value_reference).unwrap().1;
        idx.push(off + (i - v.elements.start));
    }
    (vrs, idx)
}

impl ClosedLoop for Loop3 {
    fn new(ctrl: Kind, plant_seed: i32, logging_on: bool) -> Loop3 {
        let plant = Inst3::new(Kind::Plant, "plant", logging_on).expect("plant instantiates");
        let c = Inst3::new(ctrl, "ctrl", logging_on).expect("controller instantiates");
        assert_eq!(plant.set_integer_by_name("seed", plant_seed as i64), OK);
        let names = crate::rdmv_names();
        let (meas_plant, meas_idx_plant) = cover(Kind::Plant, &names.measured);
        let (meas_ctrl, meas_idx_ctrl) = cover(ctrl, &names.measured);
        let (tau_ctrl, tau_idx_ctrl) = cover(ctrl, &names.tau);
        let (tau_plant, tau_idx_plant) = cover(Kind::Plant, &names.tau);
        Loop3 {
            plant,
            ctrl: c,
            t: 0.0,
            h: 0.05,
            meas_plant,
            meas_idx_plant,
            meas_ctrl,
            meas_idx_ctrl,
            tau_ctrl,
            tau_idx_ctrl,
            tau_plant,
            tau_idx_plant,
        }
    }

    fn init(&mut self, t0: f64) {
        assert_eq!(self.plant.init(t0), OK);
        assert_eq!(self.ctrl.init(t0), OK);
        self.t = t0;
    }

    /// A terminateSimulation counts as Discard: the loop cannot go on.
    fn step(&mut self) -> St {
        Self::pass(
            &self.plant,
            &self.meas_plant,
            &self.meas_idx_plant,
            &self.ctrl,
            &self.meas_ctrl,
            &self.meas_idx_ctrl,
        );
        let sc = self.ctrl.step(self.t, self.h);
        if sc.status > WARNING || sc.terminate_simulation {
            return sc.status.max(crate::DISCARD);
        }
        Self::pass(&self.ctrl, &self.tau_ctrl, &self.tau_idx_ctrl, &self.plant, &self.tau_plant, &self.tau_idx_plant);
        let sp = self.plant.step(self.t, self.h);
        if sp.terminate_simulation {
            return crate::DISCARD;
        }
        if sp.status <= WARNING {
            self.t += self.h;
        }
        sc.status.max(sp.status)
    }

    /// Comparable with [`crate::Loop`]'s.
    fn snapshot(&self, skip_wall_clock: bool) -> Vec<f64> {
        let mut out = Vec::new();
        for inst in [&self.plant, &self.ctrl] {
            let md = inst.kind.description();
            let vrs: Vec<u32> = inst.kind.vrs3_of(Fmi3Type::Float64).iter().map(|(vr, _)| *vr).collect();
            let (s, vals) = inst.get_float64(&vrs);
            assert_eq!(s, OK);
            // the elements in table order, as the FMI 2.0 snapshot reads them
            let mut k = 0;
            for vr in &vrs {
                let v = inst.kind.vars3().iter().find(|v| v.value_reference == *vr).unwrap();
                for i in v.elements.clone() {
                    let keep =
                        inst.kind == Kind::Plant || !(skip_wall_clock && crate::is_wall_clock(&md.variables[i].name));
                    if keep {
                        out.push(vals[k]);
                    }
                    k += 1;
                }
            }
        }
        out
    }
}

impl Loop3 {
    /// Copies `names` from one instance's read to another's write (their element layouts).
    fn pass(from: &Inst3, from_vrs: &[u32], from_idx: &[usize], to: &Inst3, to_vrs: &[u32], to_idx: &[usize]) {
        let (s, vals) = from.get_float64(from_vrs);
        assert_eq!(s, OK);
        let (s, mut dst) = to.get_float64(to_vrs);
        assert_eq!(s, OK);
        for (f, t) in from_idx.iter().zip(to_idx) {
            dst[*t] = vals[*f];
        }
        assert_eq!(to.set_float64(to_vrs, &dst), OK, "{:#?}", to.recs_since(0));
    }
}
