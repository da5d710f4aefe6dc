//! The FMI 2.0 getters and setters: value references checked for existence, type and permission, then copied.

use crate::access::{lookup, may_set};
use crate::ffi::*;
use crate::guard::guard;
use crate::instance::{slice, slice_mut, Instance};
use crate::layer::LayerInstance;
use crate::logging::{cstring, Emit};
use crate::model::{Model, Values};
use crate::state::{self, Mask};
use model_description::{BaseType, Type, Variable};
use std::ffi::CStr;

/// Checks every value reference of a get for existence and base type.
fn check_vrs<M: Model>(inst: &Instance<M>, vrs: &[fmi2ValueReference], ty: BaseType) -> Result<(), String> {
    for (k, vr) in vrs.iter().enumerate() {
        lookup(inst.core.md, *vr, ty).map_err(|e| format!("vr[{k}]: {e}"))?;
    }
    Ok(())
}

/// Checks every value reference of a set: existence, base type, permission.
fn check_set<M: Model>(inst: &Instance<M>, vrs: &[fmi2ValueReference], ty: BaseType) -> Result<(), String> {
    for (k, vr) in vrs.iter().enumerate() {
        let v = lookup(inst.core.md, *vr, ty).map_err(|e| format!("vr[{k}]: {e}"))?;
        may_set(v, inst.state).map_err(|e| format!("vr[{k}]: {e}"))?;
    }
    Ok(())
}

/// `Ok` if `x` lies in the variable's declared `[min, max]` (FMI 2.0, 2.2.7: a value outside
/// is not allowed), else the refusal quoting the value given.
fn in_range<T: PartialOrd + Copy + std::fmt::Display>(
    k: usize,
    v: &Variable,
    x: T,
    min: Option<T>,
    max: Option<T>,
) -> Result<(), String> {
    let below = min.is_some_and(|m| x < m);
    let above = max.is_some_and(|m| x > m);
    if below || above {
        let end = |e: Option<T>| e.map_or_else(|| "none".to_string(), |e| e.to_string());
        return Err(format!(
            "value[{k}] = {x} for \"{}\" (vr {}) is outside its declared range min = {}, max = {}; value unchanged",
            v.name,
            v.value_reference,
            end(min),
            end(max)
        ));
    }
    Ok(())
}

macro_rules! getter {
    ($name:ident, $fname:literal, $cty:ty, $base:ident, $field:ident, $conv:expr) => {
        #[doc = concat!("`", $fname, "`: the values of `nvr` variables of this base type (in initialization mode")]
        #[doc = "computed first by [`Model::calculate`] if anything was set since)."]
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $cty,
        ) -> fmi2Status {
            guard::<M>(c, $fname, state::GET, |inst| {
                inst.log.call(|| format!("{}(nvr={nvr})", $fname));
                let vrs = slice(vr, nvr, "vr")?;
                let out = slice_mut(value, nvr, "value")?;
                check_vrs(inst, vrs, BaseType::$base)?;
                inst.refresh()?;
                for (o, r) in out.iter_mut().zip(vrs) {
                    *o = $conv(&inst.core.values.$field[*r as usize]);
                }
                Ok(fmi2Status::fmi2OK)
            })
        }
    };
}

getter!(get_real, "fmi2GetReal", fmi2Real, Real, real, |v: &f64| *v);
getter!(get_integer, "fmi2GetInteger", fmi2Integer, Integer, integer, |v: &i32| *v);
getter!(get_boolean, "fmi2GetBoolean", fmi2Boolean, Boolean, boolean, |v: &bool| *v as fmi2Boolean);

/// `fmi2GetString`: the returned pointers stay valid until the next
/// `fmi2GetString` (or `fmi2Reset`/`fmi2FreeInstance`) of this instance.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    guard::<M>(c, "fmi2GetString", state::GET, |inst| {
        inst.log.call(|| format!("fmi2GetString(nvr={nvr})"));
        let vrs = slice(vr, nvr, "vr")?;
        let out = slice_mut(value, nvr, "value")?;
        check_vrs(inst, vrs, BaseType::String)?;
        inst.refresh()?;
        inst.core.strings = vrs.iter().map(|r| cstring(&inst.core.values.string[*r as usize])).collect();
        for (o, s) in out.iter_mut().zip(&inst.core.strings) {
            *o = s.as_ptr();
        }
        Ok(fmi2Status::fmi2OK)
    })
}

/// A setter: checked whole (value references, base type, permission in the state, then each
/// value by `check`, which gives what is written) before anything is written.
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: Model, T: Copy, V>(
    c: fmi2Component,
    fname: &'static str,
    mask: Mask,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    ty: BaseType,
    check: impl Fn(usize, fmi2ValueReference, &Variable, T) -> Result<V, String>,
    write: impl Fn(&mut Values, usize, V),
) -> fmi2Status {
    guard::<M>(c, fname, mask, |inst| {
        inst.log.call(|| format!("{fname}(nvr={nvr})"));
        let vrs = slice(vr, nvr, "vr")?;
        let vals = slice(value, nvr, "value")?;
        check_set(inst, vrs, ty)?;
        let mut checked = Vec::with_capacity(nvr);
        for (k, (r, x)) in vrs.iter().zip(vals).enumerate() {
            checked.push(check(k, *r, &inst.core.md.variables[*r as usize], *x)?);
        }
        for (r, x) in vrs.iter().zip(checked) {
            write(&mut inst.core.values, *r as usize, x);
        }
        inst.core.dirty = true;
        Ok(fmi2Status::fmi2OK)
    })
}

/// Defines the setter of one base type: [`set_values`] with the check of each value (which
/// gives the value written to `Values::$field`).
macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $cty:ty, $mask:expr, $base:ident, $field:ident, $check:expr) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $cty,
        ) -> fmi2Status {
            set_values::<M, _, _>(c, $fname, $mask, vr, nvr, value, BaseType::$base, $check, |vals, i, x| {
                vals.$field[i] = x
            })
        }
    };
}

setter!(
    /// `fmi2SetReal`: checked whole (value references, base type, permission, finite values)
    /// before anything is written.
    set_real, "fmi2SetReal", fmi2Real, state::SET_REAL, Real, real, real_value
);
setter!(
    /// `fmi2SetInteger`: checked whole before anything is written (also Enumerations).
    set_integer, "fmi2SetInteger", fmi2Integer, state::SET, Integer, integer, integer_value
);
setter!(
    /// `fmi2SetBoolean`: checked whole before anything is written.
    set_boolean, "fmi2SetBoolean", fmi2Boolean, state::SET, Boolean, boolean, |_, _, _, x| Ok(x != fmi2False)
);
setter!(
    /// `fmi2SetString`: checked whole (non-NULL UTF-8 strings) before anything is written.
    set_string, "fmi2SetString", fmi2String, state::SET, String, string, |k, _, _, p: fmi2String| {
        if p.is_null() {
            return Err(format!("value[{k}] is NULL"));
        }
        match CStr::from_ptr(p).to_str() {
            Ok(s) => Ok(s.to_string()),
            Err(_) => Err(format!("value[{k}] is not valid UTF-8")),
        }
    }
);

/// A Real to set: finite and in the declared range.
fn real_value(k: usize, r: fmi2ValueReference, v: &Variable, x: f64) -> Result<f64, String> {
    if !x.is_finite() {
        return Err(format!("value[{k}] = {x} for \"{}\" (vr {r}) is not finite; value unchanged", v.name));
    }
    if let Type::Real { min, max, .. } = v.ty {
        in_range(k, v, x, min, max)?;
    }
    Ok(x)
}

/// An Integer to set: in the declared range.
fn integer_value(k: usize, _: fmi2ValueReference, v: &Variable, x: i32) -> Result<i32, String> {
    if let Type::Integer { min, max, .. } = v.ty {
        in_range(k, v, x, min, max)?;
    }
    Ok(x)
}
