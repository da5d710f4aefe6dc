//! The FMI 3.0 getters and setters: value references resolved to elements, checked whole, then copied.

use crate::ffi::*;
use crate::instance::{guard, Instance};
use crate::layout::type_name;
use crate::state::{self, MachineState, Mask};
use fmi2::access::may_set_named;
use fmi2::instance::{slice, slice_mut};
use fmi2::layer::LayerInstance;
use fmi2::logging::cstring;
use fmi2::logging::Emit;
use fmi2::{Model, Values};
use model_description::Fmi3Type;
use model_description::{Type, Variable};
use std::ffi::CStr;

/// The element ranges of `vrs`, checked to be FMI 3.0 value references of the accessor's type,
/// and the number of values they cover.
fn resolve<M: Model>(
    inst: &Instance<M>,
    vrs: &[fmi3ValueReference],
    accepts: fn(&Fmi3Type) -> bool,
    accessor: &str,
) -> Result<(Vec<std::ops::Range<usize>>, usize), String> {
    let mut ranges = Vec::with_capacity(vrs.len());
    let mut total = 0;
    for (k, vr) in vrs.iter().enumerate() {
        let v = inst.layout.variable(*vr).map_err(|e| format!("valueReferences[{k}]: {e}"))?;
        if !accepts(&v.ty) {
            return Err(format!(
                "valueReferences[{k}] = {vr} is \"{}\" of type {}, not accessed with {accessor}",
                v.name,
                type_name(&v.ty)
            ));
        }
        total += v.elements.len();
        ranges.push(v.elements.clone());
    }
    Ok((ranges, total))
}

fn check_count(n_values: usize, nvr: usize, total: usize) -> Result<(), String> {
    if n_values != total {
        return Err(format!("nValues = {n_values}, but the {nvr} value reference(s) cover {total} value(s)"));
    }
    Ok(())
}

/// The indices in `Values` of the elements the `nvr` value references at `vr` cover, checked
/// to be of the accessor's type and to number `nValues`.
///
/// # Safety
/// `vr` NULL or `nvr` readable value references.
unsafe fn elements<M: Model>(
    inst: &Instance<M>,
    fname: &str,
    (vr, nvr): (*const fmi3ValueReference, usize),
    n_values: usize,
    accepts: fn(&Fmi3Type) -> bool,
) -> Result<Vec<usize>, String> {
    let vrs = slice(vr, nvr, "valueReferences")?;
    let (ranges, total) = resolve(inst, vrs, accepts, fname)?;
    check_count(n_values, nvr, total)?;
    Ok(ranges.into_iter().flatten().collect())
}

/// A getter: resolve, check nValues, refresh in initialization mode, copy element by element.
unsafe fn get_values<M: Model, T>(
    c: fmi3Instance,
    fname: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    accepts: fn(&Fmi3Type) -> bool,
    read: impl Fn(&mut Instance<M>, &[usize], &mut [T]),
) -> fmi3Status {
    guard::<M>(c, fname, state::GET, |inst| {
        inst.log.call(|| format!("{fname}(nValueReferences={nvr}, nValues={n_values})"));
        let idx = elements(inst, fname, (vr, nvr), n_values, accepts)?;
        let out = slice_mut(values, n_values, "values")
            .map_err(|_| format!("argument values is NULL but nValues = {n_values}"))?;
        inst.refresh()?;
        read(inst, &idx, out);
        Ok(fmi3Status::fmi3OK)
    })
}

/// A setter: resolve, check nValues, check every element (permission in the state, then
/// `check`), then write all: nothing is written if anything is refused.
unsafe fn set_values<M: Model, T: Copy>(
    c: fmi3Instance,
    fname: &'static str,
    mask: Mask,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    accepts: fn(&Fmi3Type) -> bool,
    check: impl Fn(&Instance<M>, usize, &Variable, T) -> Result<(), String>,
    write: impl Fn(&mut Values, usize, T),
) -> fmi3Status {
    guard::<M>(c, fname, mask, |inst| {
        inst.log.call(|| format!("{fname}(nValueReferences={nvr}, nValues={n_values})"));
        let idx = elements(inst, fname, (vr, nvr), n_values, accepts)?;
        let vals = slice(values, n_values, "values")
            .map_err(|_| format!("argument values is NULL but nValues = {n_values}"))?;
        let (s2, name) = (inst.state.fmi2_equivalent(), inst.state.name());
        for (j, (i, x)) in idx.iter().zip(vals).enumerate() {
            let v = &inst.core.md.variables[*i];
            may_set_named(v, s2, name).map_err(|e| format!("values[{j}]: {e}"))?;
            check(inst, j, v, *x)?;
        }
        for (i, x) in idx.iter().zip(vals) {
            write(&mut inst.core.values, *i, *x);
        }
        inst.core.dirty = true;
        Ok(fmi3Status::fmi3OK)
    })
}

/// `Ok` if `x` lies in `[min, max]` (a value outside is not allowed), else the refusal
/// quoting the value given.
fn in_range<T: PartialOrd + Copy + std::fmt::Display>(
    j: usize,
    v: &Variable,
    x: T,
    min: Option<T>,
    max: Option<T>,
) -> Result<(), String> {
    if min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
        let end = |e: Option<T>| e.map_or_else(|| "none".to_string(), |e| e.to_string());
        return Err(format!(
            "values[{j}] = {x} for \"{}\" is outside its declared range min = {}, max = {}; value unchanged",
            v.name,
            end(min),
            end(max)
        ));
    }
    Ok(())
}

fn is_float64(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Float64)
}
fn is_int32(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Int32)
}
fn is_enumeration(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Enumeration)
}
fn is_boolean(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::Boolean)
}
fn is_string(t: &Fmi3Type) -> bool {
    matches!(t, Fmi3Type::String)
}

/// Defines a getter of one FMI 3.0 type: [`get_values`] over the variables `accepts` takes,
/// each element read from `Values::$field` and converted losslessly (`From`).
macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $cty:ty, $accepts:ident, $field:ident) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *mut $cty,
            n: usize,
        ) -> fmi3Status {
            get_values::<M, _>(c, $fname, vr, nvr, values, n, $accepts, |inst, idx, out| {
                for (o, i) in out.iter_mut().zip(idx) {
                    *o = <$cty>::from(inst.core.values.$field[*i]);
                }
            })
        }
    };
}

getter!(
    /// `fmi3GetFloat64` (in initialization mode computed first by [`Model::calculate`] if
    /// anything was set since).
    get_float64, "fmi3GetFloat64", fmi3Float64, is_float64, real
);
getter!(
    /// `fmi3GetInt32`.
    get_int32, "fmi3GetInt32", fmi3Int32, is_int32, integer
);
getter!(
    /// `fmi3GetInt64`: the Enumeration variables (FMI 3.0 accesses them as Int64).
    get_int64, "fmi3GetInt64", fmi3Int64, is_enumeration, integer
);
getter!(
    /// `fmi3GetBoolean`.
    get_boolean, "fmi3GetBoolean", fmi3Boolean, is_boolean, boolean
);

/// `fmi3GetString`: the returned pointers stay valid until the next `fmi3GetString` (or
/// `fmi3Reset`/`fmi3FreeInstance`) of this instance.
pub unsafe fn get_string<M: Model>(
    c: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n: usize,
) -> fmi3Status {
    get_values::<M, _>(c, "fmi3GetString", vr, nvr, values, n, is_string, |inst, idx, out| {
        inst.core.strings = idx.iter().map(|i| cstring(&inst.core.values.string[*i])).collect();
        for (o, s) in out.iter_mut().zip(&inst.core.strings) {
            *o = s.as_ptr();
        }
    })
}

/// Defines the setter of one FMI 3.0 type: [`set_values`] over the variables `accepts` takes,
/// each element checked by `check`, then written by `write`.
macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $cty:ty, $mask:expr, $accepts:ident, $check:expr, $write:expr) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: *const $cty,
            n: usize,
        ) -> fmi3Status {
            set_values::<M, _>(c, $fname, $mask, vr, nvr, values, n, $accepts, $check, $write)
        }
    };
}

setter!(
    /// `fmi3SetFloat64`: checked whole (value references, type, nValues, permission, finite
    /// values, declared ranges) before anything is written.
    set_float64, "fmi3SetFloat64", fmi3Float64, state::SET_FLOAT64, is_float64,
    |_, j, v, x| {
        if !x.is_finite() {
            return Err(format!("values[{j}] = {x} for \"{}\" is not finite; value unchanged", v.name));
        }
        match v.ty {
            Type::Real { min, max, .. } => in_range(j, v, x, min, max),
            _ => Ok(()),
        }
    },
    |vals, i, x| vals.real[i] = x
);
setter!(
    /// `fmi3SetInt32`: checked whole (declared ranges included) before anything is written.
    set_int32, "fmi3SetInt32", fmi3Int32, state::SET, is_int32,
    |_, j, v, x| match v.ty {
        Type::Integer { min, max, .. } => in_range(j, v, x, min, max),
        _ => Ok(()),
    },
    |vals, i, x| vals.integer[i] = x
);
setter!(
    /// `fmi3SetInt64`: Enumerations; a value must be one of the type's items.
    set_int64, "fmi3SetInt64", fmi3Int64, state::SET, is_enumeration, enumeration_item,
    |vals, i, x| vals.integer[i] = x as i32
);
setter!(
    /// `fmi3SetBoolean`: checked whole before anything is written (any non-zero byte is true).
    set_boolean, "fmi3SetBoolean", fmi3BooleanByte, state::SET, is_boolean, |_, _, _, _| Ok(()),
    |vals, i, x| vals.boolean[i] = x != 0
);
setter!(
    /// `fmi3SetString`: checked whole (non-NULL UTF-8 strings) before anything is written: the
    /// texts are checked per element, then copied in the write.
    set_string, "fmi3SetString", fmi3String, state::SET, is_string,
    |_, j, v, p| match text(p) {
        Some(_) => Ok(()),
        None if p.is_null() => Err(format!("values[{j}] for \"{}\" is NULL", v.name)),
        None => Err(format!("values[{j}] for \"{}\" is not valid UTF-8", v.name)),
    },
    |vals, i, p| vals.string[i] = text(p).unwrap_or_default().to_string()
);

/// The UTF-8 text of a C string, `None` for NULL or invalid UTF-8.
///
/// # Safety
/// `p` NULL or a NUL-terminated string.
unsafe fn text<'a>(p: fmi3String) -> Option<&'a str> {
    (!p.is_null()).then(|| CStr::from_ptr(p).to_str().ok()).flatten()
}

/// An Enumeration value to set: one of the items of the variable's type (a choice's, an
/// Integer in FMI 2.0, or the declared Enumeration type's).
fn enumeration_item<M: Model>(inst: &Instance<M>, j: usize, v: &Variable, x: i64) -> Result<(), String> {
    let i = v.value_reference;
    let (type_name, items): (String, Vec<(String, i32)>) =
        match (&v.ty, inst.core.md.choices.iter().find(|c| c.value_reference == i)) {
            (_, Some(c)) => (format!("{}Type", v.name), c.items.iter().map(|(n, val, _)| (n.clone(), *val)).collect()),
            (Type::Enumeration { declared_type, .. }, None) => (
                declared_type.to_string(),
                inst.core
                    .md
                    .enum_types
                    .iter()
                    .find(|e| e.name == *declared_type)
                    .map(|e| e.items.iter().map(|(n, val, _)| (n.to_string(), *val)).collect())
                    .unwrap_or_default(),
            ),
            _ => return Ok(()),
        };
    if items.iter().any(|(_, val)| *val as i64 == x) {
        return Ok(());
    }
    let known: Vec<String> = items.iter().map(|(n, val)| format!("{val} = {n}")).collect();
    Err(format!(
        "values[{j}] = {x} for \"{}\" is not an item of {type_name} ({}); value unchanged",
        v.name,
        known.join(", ")
    ))
}

/// The accessors of types no variable of the FMU has (Float32, Int8 .. UInt64, Binary,
/// Clock), and Int64 on a non-Enumeration: state-checked; no value references is fmi3OK, any
/// value reference is refused naming its variable's type.
pub unsafe fn no_such_type<M: Model>(
    c: fmi3Instance,
    fname: &'static str,
    mask: Mask,
    vr: *const fmi3ValueReference,
    nvr: usize,
    accessed: &'static str,
) -> fmi3Status {
    guard::<M>(c, fname, mask, |inst| {
        inst.log.call(|| format!("{fname}(nValueReferences={nvr})"));
        let vrs = slice(vr, nvr, "valueReferences")?;
        if let Some((k, vr)) = vrs.iter().enumerate().next() {
            let v = inst.layout.variable(*vr).map_err(|e| format!("valueReferences[{k}]: {e}"))?;
            return Err(format!(
                "valueReferences[{k}] = {vr} is \"{}\" of type {}; the FMU has no {accessed} variables",
                v.name,
                type_name(&v.ty)
            ));
        }
        Ok(fmi3Status::fmi3OK)
    })
}
