//! The FMI 3.0 view of the same table: its variables (the paper's vectors as arrays where
//! FMI 3.0 can say them), its `modelDescription.xml` and its instantiation token.
//!
//! Nothing here is a second table: every FMI 3.0 variable is one variable of
//! [`ModelDescription::variables`] or a run of consecutive ones, and its attributes are theirs.
//!
//! - **Arrays.** A run `v[1]`, `v[2]`, ..., `v[n]` (n >= 2, consecutive value references, the
//!   indices 1..n in order) becomes one 1-D array `v` with `<Dimension start="n"/>` when every
//!   element has the same base type, causality, variability, initial, unit, min and max: an FMI
//!   3.0 array has one of each. Where the elements differ (the weights `Q_l1[1..4]` on e_x, e_y in
//!   1/m2, on e_psi in 1/rad2, on a speed in s2/m2; `tau2_min[1..3]` in N, N, N.m), the run stays
//!   scalars under its FMI 2.0 names, which FMI 3.0's structured naming allows: an array without
//!   its units would say less than the scalars.
//! - **Value references.** An FMI 3.0 variable's value reference is that of its first element;
//!   the other elements' indices are not FMI 3.0 value references. A layer reads and writes the
//!   elements' slots in order.
//! - **Types.** Real is Float64, Integer is Int32, Boolean and String stay; a choice
//!   ([`Builder::parameter_integer_items`](crate::Builder::parameter_integer_items), an Integer in
//!   FMI 2.0 for the masters that ignore Enumerations) is an Enumeration of its own
//!   `EnumerationType` (`<name>Type`), accessed as Int64 (`fmi3GetInt64`/`fmi3SetInt64`), as is a
//!   declared [`Type::Enumeration`].
//! - **ModelStructure.** `Output` and `InitialUnknown` by value reference, the outputs with
//!   `dependencies=""` unless [`ModelDescription::direct_feedthrough`].
use crate::xml::{attr, bool_str, causality, initial, opt, real, variability, write_item, write_list};
use crate::{Causality, ModelDescription, Type, Variable};
use std::fmt::Write;
use std::ops::Range;

/// The FMI 3.0 type of a variable, and so the `fmi3Get*`/`fmi3Set*` pair that accesses it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Fmi3Type {
    /// `Float64` (FMI 2.0 Real): `fmi3GetFloat64`.
    Float64,
    /// `Int32` (FMI 2.0 Integer): `fmi3GetInt32`.
    Int32,
    /// `Boolean`: `fmi3GetBoolean`.
    Boolean,
    /// `String`: `fmi3GetString`.
    String,
    /// `Enumeration` (a choice, or an FMI 2.0 Enumeration), stored as Integer: `fmi3GetInt64`.
    Enumeration,
}

/// One FMI 3.0 variable: a scalar or a 1-D array over consecutive variables of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Fmi3Variable {
    /// Its name: the scalar's, or the array's (the elements' names without `[i]`).
    pub name: String,
    /// Its FMI 3.0 value reference: the index of its first element.
    pub value_reference: u32,
    /// Its FMI 3.0 type.
    pub ty: Fmi3Type,
    /// The indices of its elements in [`ModelDescription::variables`] (one for a scalar).
    pub elements: Range<usize>,
    /// `Some(n)`: a 1-D array of n elements; `None`: a scalar.
    pub dims: Option<usize>,
}

impl Fmi3Variable {
    /// Its first element: the variable whose causality, variability, initial, unit and range
    /// every element shares.
    pub fn first<'a>(&self, md: &'a ModelDescription) -> &'a Variable {
        &md.variables[self.elements.start]
    }
}

/// `name` split as `base[index]`, if it ends in one array index.
fn indexed(name: &str) -> Option<(&str, usize)> {
    let open = name.strip_suffix(']')?.rfind('[')?;
    let index = name[open + 1..name.len() - 1].parse().ok()?;
    Some((&name[..open], index))
}

impl ModelDescription {
    /// Whether variable `i` is a choice (an Enumeration in FMI 3.0).
    fn choice(&self, i: usize) -> Option<&crate::Choice> {
        self.choices.iter().find(|c| c.value_reference as usize == i)
    }

    fn fmi3_type(&self, i: usize) -> Fmi3Type {
        match &self.variables[i].ty {
            Type::Real { .. } => Fmi3Type::Float64,
            Type::Integer { .. } if self.choice(i).is_some() => Fmi3Type::Enumeration,
            Type::Integer { .. } => Fmi3Type::Int32,
            Type::Enumeration { .. } => Fmi3Type::Enumeration,
            Type::Boolean { .. } => Fmi3Type::Boolean,
            Type::String { .. } => Fmi3Type::String,
        }
    }

    /// Whether variable `j` can be an element of the same FMI 3.0 array as `i`: the same type,
    /// causality, variability, initial, unit and range.
    fn same_array_attributes(&self, i: usize, j: usize) -> bool {
        let (a, b) = (&self.variables[i], &self.variables[j]);
        let range = match (&a.ty, &b.ty) {
            (Type::Real { unit: ua, min: la, max: ha, .. }, Type::Real { unit: ub, min: lb, max: hb, .. }) => {
                ua == ub && la.map(f64::to_bits) == lb.map(f64::to_bits) && ha.map(f64::to_bits) == hb.map(f64::to_bits)
            }
            (Type::Integer { min: la, max: ha, .. }, Type::Integer { min: lb, max: hb, .. }) => la == lb && ha == hb,
            (Type::Boolean { .. }, Type::Boolean { .. }) | (Type::String { .. }, Type::String { .. }) => true,
            _ => false,
        };
        range
            && a.causality == b.causality
            && a.variability == b.variability
            && a.initial == b.initial
            && self.choice(i).is_none()
            && self.choice(j).is_none()
            && a.causality != Causality::Independent
    }

    /// The FMI 3.0 variables, in value-reference order (see the module documentation).
    pub fn fmi3_variables(&self) -> Vec<Fmi3Variable> {
        let n = self.variables.len();
        let mut out = Vec::with_capacity(n);
        let mut i = 0;
        while i < n {
            if let Some((base, 1)) = indexed(&self.variables[i].name) {
                // the run base[1], base[2], ... from i, taken whole or not at all: one whose
                // elements differ, or whose base names another variable too, stays scalars
                let end =
                    (i + 1..n).find(|&j| indexed(&self.variables[j].name) != Some((base, j - i + 1))).unwrap_or(n);
                let elsewhere = self.variables[..i]
                    .iter()
                    .chain(&self.variables[end..])
                    .any(|v| indexed(&v.name).is_some_and(|(b, _)| b == base));
                if end - i >= 2 && !elsewhere && (i + 1..end).all(|j| self.same_array_attributes(i, j)) {
                    out.push(Fmi3Variable {
                        name: base.to_string(),
                        value_reference: i as u32,
                        ty: self.fmi3_type(i),
                        elements: i..end,
                        dims: Some(end - i),
                    });
                    i = end;
                    continue;
                }
            }
            out.push(Fmi3Variable {
                name: self.variables[i].name.clone(),
                value_reference: i as u32,
                ty: self.fmi3_type(i),
                elements: i..i + 1,
                dims: None,
            });
            i += 1;
        }
        out
    }

    /// The instantiation token: a v5 UUID over the FMI 3.0 XML without it, in the namespace
    /// of [`ModelDescription::guid_namespace`] (as [`ModelDescription::guid`] for FMI 2.0).
    pub fn fmi3_instantiation_token(&self) -> String {
        self.uuid_of(&self.write_document(true, None))
    }

    /// The FMI 3.0 `modelDescription.xml`: deterministic, escaped.
    pub fn to_fmi3_xml(&self) -> String {
        self.write_document(true, Some(&self.fmi3_instantiation_token()))
    }

    /// The EnumerationTypes: one per choice (`<name>Type`) and each declared Enumeration type.
    pub(crate) fn write_fmi3_types(&self, x: &mut String) {
        let declared = self.enum_types.iter().map(|e| {
            (e.name.to_string(), e.items.iter().map(|(n, v, d)| (n.to_string(), *v, d.to_string())).collect::<Vec<_>>())
        });
        let choices = self
            .choices
            .iter()
            .map(|c| (choice_type(&self.variables[c.value_reference as usize].name), c.items.clone()));
        write_list(x, "TypeDefinitions", choices.chain(declared), |x, (name, items)| {
            x.push_str("    <EnumerationType");
            attr(x, "name", &name);
            x.push_str(">\n");
            for (n, v, d) in items {
                write_item(x, "      ", &n, v, &d);
            }
            x.push_str("    </EnumerationType>\n");
        });
    }

    /// ModelVariables: each FMI 3.0 variable of `vars`.
    pub(crate) fn write_fmi3_variables(&self, x: &mut String, vars: &[Fmi3Variable]) {
        x.push_str("  <ModelVariables>\n");
        for v in vars {
            self.write_fmi3_variable(x, v);
        }
        x.push_str("  </ModelVariables>\n");
    }

    fn write_fmi3_variable(&self, x: &mut String, fv: &Fmi3Variable) {
        let v = fv.first(self);
        let elements = &self.variables[fv.elements.clone()];
        let element = match fv.ty {
            Fmi3Type::Float64 => "Float64",
            Fmi3Type::Int32 => "Int32",
            Fmi3Type::Boolean => "Boolean",
            Fmi3Type::String => "String",
            Fmi3Type::Enumeration => "Enumeration",
        };
        let _ = write!(x, "    <{element}");
        attr(x, "name", &fv.name);
        attr(x, "valueReference", &fv.value_reference.to_string());
        let description = array_description(elements);
        if !description.is_empty() {
            attr(x, "description", &description);
        }
        attr(x, "causality", causality(v.causality));
        attr(x, "variability", variability(v.variability));
        if let Some(i) = v.initial {
            attr(x, "initial", initial(i));
        }
        // start values of the elements, space-separated (an array's list)
        let starts = |f: &dyn Fn(&Type) -> Option<String>| -> Option<String> {
            let all: Option<Vec<String>> = elements.iter().map(|e| f(&e.ty)).collect();
            all.map(|s| s.join(" "))
        };
        let mut string_starts = None;
        match &v.ty {
            Type::Real { unit, min, max, .. } => {
                if let Some(u) = unit {
                    attr(x, "unit", u);
                }
                opt(x, "min", min.map(real));
                opt(x, "max", max.map(real));
                opt(x, "start", starts(&|t| if let Type::Real { start, .. } = t { start.map(real) } else { None }));
                if fv.dims.is_none() {
                    self.write_state_attributes(x, v.value_reference, true);
                }
            }
            Type::Integer { min, max, .. } => {
                if self.choice(fv.elements.start).is_some() {
                    attr(x, "declaredType", &choice_type(&v.name));
                }
                opt(x, "min", min.map(|m| m.to_string()));
                opt(x, "max", max.map(|m| m.to_string()));
                opt(
                    x,
                    "start",
                    starts(&|t| if let Type::Integer { start, .. } = t { start.map(|s| s.to_string()) } else { None }),
                );
            }
            Type::Enumeration { declared_type, .. } => {
                attr(x, "declaredType", declared_type);
                opt(
                    x,
                    "start",
                    starts(&|t| {
                        if let Type::Enumeration { start, .. } = t {
                            start.map(|s| s.to_string())
                        } else {
                            None
                        }
                    }),
                );
            }
            Type::Boolean { .. } => {
                opt(
                    x,
                    "start",
                    starts(&|t| {
                        if let Type::Boolean { start } = t {
                            start.map(|b| bool_str(b).to_string())
                        } else {
                            None
                        }
                    }),
                );
            }
            Type::String { .. } => {
                let all: Option<Vec<String>> = elements
                    .iter()
                    .map(|e| if let Type::String { start } = &e.ty { start.clone() } else { None })
                    .collect();
                string_starts = all;
            }
        }
        if fv.dims.is_none() && string_starts.is_none() {
            x.push_str("/>\n");
            return;
        }
        x.push_str(">\n");
        if let Some(n) = fv.dims {
            let _ = writeln!(x, "      <Dimension start=\"{n}\"/>");
        }
        for s in string_starts.unwrap_or_default() {
            x.push_str("      <Start");
            attr(x, "value", &s);
            x.push_str("/>\n");
        }
        let _ = writeln!(x, "    </{element}>");
    }

    pub(crate) fn write_fmi3_structure(&self, x: &mut String, vars: &[Fmi3Variable]) {
        x.push_str("  <ModelStructure>\n");
        let deps = if self.direct_feedthrough { "" } else { " dependencies=\"\"" };
        for v in vars.iter().filter(|v| v.first(self).causality == Causality::Output) {
            let _ = writeln!(x, "    <Output valueReference=\"{}\"{deps}/>", v.value_reference);
        }
        if let Some(me) = &self.model_exchange {
            for s in &me.states {
                let _ = writeln!(x, "    <ContinuousStateDerivative valueReference=\"{}\"/>", s.derivative);
            }
        }
        // the same set as FMI 2.0's InitialUnknowns, named by each FMI 3.0 variable's first element
        let initial: std::collections::HashSet<u32> = self.initial_unknowns().map(|v| v.value_reference).collect();
        for v in vars.iter().filter(|v| initial.contains(&v.value_reference)) {
            let _ = writeln!(x, "    <InitialUnknown valueReference=\"{}\"/>", v.value_reference);
        }
        if let Some(me) = &self.model_exchange {
            for z in &me.event_indicators {
                let _ = writeln!(x, "    <EventIndicator valueReference=\"{z}\"/>");
            }
        }
        x.push_str("  </ModelStructure>\n");
    }
}

/// The EnumerationType of a choice named `name`.
fn choice_type(name: &str) -> String {
    format!("{name}Type")
}

/// One description for an array's elements: theirs if they agree, else each after its index.
fn array_description(elements: &[Variable]) -> String {
    let first = &elements[0].description;
    if elements.iter().all(|e| &e.description == first) {
        return first.clone();
    }
    elements.iter().enumerate().map(|(i, e)| format!("[{}] {}", i + 1, e.description)).collect::<Vec<_>>().join("; ")
}

#[cfg(test)]
mod tests {
    use crate::tests::{top_level_elements, CO_SIMULATION_ELEMENTS};
    use crate::*;

    /// Vectors of every kind: homogeneous (an array), of mixed units (scalars), cut by
    /// another variable (scalars), a choice, a string, outputs and inputs.
    fn sample() -> ModelDescription {
        let mut b = Builder::new("Sample3", "sample3", "FMI 3.0 view");
        b.default_experiment(0.0, Some(5.0), 0.05);
        b.time();
        for (i, start) in [1.0, 2.0, 3.0].into_iter().enumerate() {
            let vr =
                b.parameter_real(&format!("R[{}]", i + 1), start, "", &format!("weight {}", i + 1), Variability::Fixed);
            b.bounds(vr, Some(0.0), None);
        }
        b.parameter_real("Q[1]", 1.0, "1/m2", "on x", Variability::Fixed);
        b.parameter_real("Q[2]", 1.0, "1/rad2", "on psi", Variability::Fixed);
        b.parameter_real("c[1]", 1.0, "m", "c", Variability::Fixed);
        b.parameter_real("other", 1.0, "m", "cuts the run", Variability::Fixed);
        b.parameter_real("c[2]", 1.0, "m", "c", Variability::Fixed);
        b.parameter_integer_items("case", 2, "Case", &[("A", 0, "first"), ("B", 2, "")]);
        b.parameter_integer("n", 3, "count", Variability::Fixed);
        b.parameter_boolean("flag[1]", true, "f", Variability::Fixed);
        b.parameter_boolean("flag[2]", false, "f", Variability::Fixed);
        b.parameter_string("label", "a&b", "a label", Variability::Fixed);
        b.input_real("u", 0.5, "N", "force");
        b.output_real("y[1]", "m", "position");
        b.output_real("y[2]", "m", "position");
        b.output_integer("status", "status");
        b.build()
    }

    #[test]
    fn arrays_only_where_the_elements_agree_and_value_references_are_first_elements() {
        let md = sample();
        let vars = md.fmi3_variables();
        let by_name = |n: &str| vars.iter().find(|v| v.name == n).unwrap_or_else(|| panic!("{n}"));
        let r = by_name("R");
        assert_eq!(
            (r.value_reference, r.elements.clone(), r.dims, r.ty),
            (md.vr("R[1]"), 1..4, Some(3), Fmi3Type::Float64)
        );
        let y = by_name("y");
        assert_eq!((y.value_reference, y.dims), (md.vr("y[1]"), Some(2)));
        assert_eq!(by_name("flag").dims, Some(2));
        // mixed units, and a run cut by another variable, stay scalars under their own names
        for n in ["Q[1]", "Q[2]", "c[1]", "c[2]"] {
            let v = by_name(n);
            assert_eq!((v.dims, v.elements.len(), v.value_reference), (None, 1, md.vr(n)));
        }
        assert_eq!(by_name("case").ty, Fmi3Type::Enumeration);
        assert_eq!(by_name("n").ty, Fmi3Type::Int32);
        assert_eq!(by_name("label").ty, Fmi3Type::String);
        // every variable of the table is an element of exactly one FMI 3.0 variable, in order
        let covered: Vec<usize> = vars.iter().flat_map(|v| v.elements.clone()).collect();
        assert_eq!(covered, (0..md.variables.len()).collect::<Vec<_>>());
        assert!(vars.iter().all(|v| v.value_reference as usize == v.elements.start));
    }

    #[test]
    fn fmi3_xml_says_what_the_view_says() {
        let md = sample();
        let xml = md.to_fmi3_xml();
        let doc = roxmltree::Document::parse(&xml).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
        assert_eq!(root.attribute("instantiationToken"), Some(md.fmi3_instantiation_token().as_str()));
        assert_ne!(md.fmi3_instantiation_token(), md.guid(), "the FMI 3.0 FMU is another FMU");
        assert_eq!(top_level_elements(root), CO_SIMULATION_ELEMENTS);
        let cs = root.children().find(|c| c.has_tag_name("CoSimulation")).unwrap();
        assert_eq!(cs.attribute("canGetAndSetFMUState"), Some("true"));
        assert_eq!(cs.attribute("canSerializeFMUState"), Some("true"));
        assert_eq!(cs.attribute("hasEventMode"), Some("false"));
        assert_eq!(cs.attribute("mightReturnEarlyFromDoStep"), Some("true"));
        // the status categories name FMI 3.0's statuses, a model's own category is as given
        let cats = root.children().find(|c| c.has_tag_name("LogCategories")).unwrap();
        let cat = |n: &str| {
            cats.children()
                .find(|c| c.attribute("name") == Some(n))
                .and_then(|c| c.attribute("description"))
                .unwrap_or_else(|| panic!("{n}"))
        };
        assert_eq!(cat("logStatusWarning"), "Log messages with fmi3Warning status");
        assert_eq!(cat("logStatusError"), "Log messages with fmi3Error status");
        assert!(!xml.contains("fmi2"), "an FMI 2.0 name in the FMI 3.0 description");
        assert!(md.to_xml().contains("Log messages with fmi2Warning status"));
        let vars = root.children().find(|c| c.has_tag_name("ModelVariables")).unwrap();
        let var = |n: &str| vars.children().find(|c| c.attribute("name") == Some(n)).unwrap_or_else(|| panic!("{n}"));
        let r = var("R");
        assert_eq!(
            (r.tag_name().name(), r.attribute("start"), r.attribute("min")),
            ("Float64", Some("1 2 3"), Some("0"))
        );
        assert_eq!(r.children().find(|c| c.has_tag_name("Dimension")).and_then(|d| d.attribute("start")), Some("3"));
        assert_eq!(var("flag").attribute("start"), Some("true false"));
        assert_eq!(var("Q[2]").attribute("unit"), Some("1/rad2"));
        let case = var("case");
        assert_eq!(
            (case.tag_name().name(), case.attribute("declaredType"), case.attribute("start")),
            ("Enumeration", Some("caseType"), Some("2"))
        );
        let types = root.children().find(|c| c.has_tag_name("TypeDefinitions")).unwrap();
        let items: Vec<(&str, &str)> = types
            .descendants()
            .filter(|c| c.has_tag_name("Item"))
            .map(|i| (i.attribute("name").unwrap(), i.attribute("value").unwrap()))
            .collect();
        assert_eq!(items, [("A", "0"), ("B", "2")]);
        assert_eq!(var("n").tag_name().name(), "Int32");
        let label = var("label");
        assert_eq!(label.children().find(|c| c.has_tag_name("Start")).and_then(|s| s.attribute("value")), Some("a&b"));
        assert_eq!(var("time").attribute("causality"), Some("independent"));
        // ModelStructure: every output once, by value reference, with no dependency; the
        // initial unknowns are FMI 2.0's
        let ms = root.children().find(|c| c.has_tag_name("ModelStructure")).unwrap();
        let refs = |tag: &str| {
            ms.children()
                .filter(|c| c.has_tag_name(tag))
                .map(|c| c.attribute("valueReference").unwrap().parse::<u32>().unwrap())
                .collect::<Vec<_>>()
        };
        assert_eq!(refs("Output"), [md.vr("y[1]"), md.vr("status")]);
        assert!(ms.children().filter(|c| c.has_tag_name("Output")).all(|c| c.attribute("dependencies") == Some("")));
        assert_eq!(refs("InitialUnknown"), [md.vr("y[1]"), md.vr("status")]);
    }

    #[test]
    fn the_token_follows_the_content() {
        let a = sample();
        assert_eq!(a.fmi3_instantiation_token(), sample().fmi3_instantiation_token());
        assert_eq!(a.to_fmi3_xml(), sample().to_fmi3_xml());
        let mut b = sample();
        b.variables[1].description.push('!');
        assert_ne!(a.fmi3_instantiation_token(), b.fmi3_instantiation_token());
    }
}
