//! `modelDescription.xml`: the document both versions share (FMI 2.0 here, what FMI 3.0 says
//! otherwise in `fmi3.rs`) and the GUID derived from it.
use crate::{BaseUnit, Causality, Initial, ModelDescription, Type, Variability};
use std::fmt::Write;

impl ModelDescription {
    /// The GUID: a v5 UUID over the canonical XML without its guid attribute, in the
    /// namespace that is the v5 UUID (URL namespace) of [`ModelDescription::guid_namespace`],
    /// formatted `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`. Any change of the
    /// description changes it; the same description always gives the same one.
    pub fn guid(&self) -> String {
        self.uuid_of(&self.write_xml(None))
    }

    /// The v5 UUID of `content` in the namespace of [`ModelDescription::guid_namespace`].
    pub(crate) fn uuid_of(&self, content: &str) -> String {
        let namespace = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_URL, self.guid_namespace.as_bytes());
        uuid::Uuid::new_v5(&namespace, content.as_bytes()).braced().to_string()
    }

    /// The `modelDescription.xml` text: deterministic (no timestamps), escaped.
    pub fn to_xml(&self) -> String {
        self.write_xml(Some(&self.guid()))
    }

    pub(crate) fn write_xml(&self, guid: Option<&str>) -> String {
        self.write_document(false, guid)
    }

    /// The whole document of FMI 3.0 (`fmi3`) or FMI 2.0, its elements in the schema's order;
    /// `token`: the GUID or instantiation token, left out when `None` (the text it is derived from).
    pub(crate) fn write_document(&self, fmi3: bool, token: Option<&str>) -> String {
        let mut x = String::with_capacity(4096 + 300 * self.variables.len());
        self.write_header(&mut x, fmi3, token);
        self.write_model_exchange(&mut x, fmi3);
        self.write_cosim(&mut x, fmi3);
        self.write_units(&mut x);
        if fmi3 {
            self.write_fmi3_types(&mut x);
        } else {
            self.write_types(&mut x);
        }
        self.write_log_categories(&mut x, fmi3);
        self.write_default_experiment(&mut x);
        if fmi3 {
            let vars = self.fmi3_variables();
            self.write_fmi3_variables(&mut x, &vars);
            self.write_fmi3_structure(&mut x, &vars);
        } else {
            self.write_variables(&mut x);
            self.write_structure(&mut x);
        }
        x.push_str("</fmiModelDescription>\n");
        x
    }

    /// The XML declaration and the fmiModelDescription start tag: the FMI version, the FMU's
    /// identity (`guid` in FMI 2.0, `instantiationToken` in 3.0, left out when `None`) and the
    /// common attributes.
    fn write_header(&self, x: &mut String, fmi3: bool, token: Option<&str>) {
        x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        x.push_str("<fmiModelDescription");
        attr(x, "fmiVersion", if fmi3 { "3.0" } else { "2.0" });
        attr(x, "modelName", self.model_name);
        if let Some(g) = token {
            attr(x, if fmi3 { "instantiationToken" } else { "guid" }, g);
        }
        attr(x, "description", self.description);
        for (name, value) in [("author", self.author), ("version", self.version)] {
            if !value.is_empty() {
                attr(x, name, value);
            }
        }
        attr(x, "generationTool", self.generation_tool);
        attr(x, "variableNamingConvention", "structured");
        if let (Some(me), false) = (&self.model_exchange, fmi3) {
            // FMI 2.0 counts the event indicators here; FMI 3.0 lists them in ModelStructure
            attr(x, "numberOfEventIndicators", &me.event_indicators.len().to_string());
        }
        x.push_str(">\n");
    }

    /// The ModelExchange element, if the FMU has one (before CoSimulation, as the schema orders
    /// them).
    fn write_model_exchange(&self, x: &mut String, fmi3: bool) {
        let Some(me) = &self.model_exchange else { return };
        let needs_tool = ("needsExecutionTool", bool_str(self.capabilities.needs_execution_tool));
        if fmi3 {
            let last = [
                ("needsCompletedIntegratorStep", bool_str(me.needs_completed_integrator_step)),
                ("providesEvaluateDiscreteStates", "false"),
            ];
            self.write_interface(x, "ModelExchange", true, &[needs_tool], &last);
        } else {
            // FMI 2.0 says it the other way round (FMI 3.0: needsCompletedIntegratorStep)
            let first =
                [("completedIntegratorStepNotNeeded", bool_str(!me.needs_completed_integrator_step)), needs_tool];
            self.write_interface(x, "ModelExchange", false, &first, &[]);
        }
    }

    /// The CoSimulation element.
    fn write_cosim(&self, x: &mut String, fmi3: bool) {
        let c = &self.capabilities;
        let needs_tool = ("needsExecutionTool", bool_str(c.needs_execution_tool));
        let variable_step =
            ("canHandleVariableCommunicationStepSize", bool_str(c.can_handle_variable_communication_step_size));
        let order = c.max_output_derivative_order.to_string();
        let order = ("maxOutputDerivativeOrder", order.as_str());
        if fmi3 {
            let last = [
                variable_step,
                order,
                // the fmi3 layer returns early (earlyReturn = true) from a step that ends the
                // simulation, where the importer allows it
                ("mightReturnEarlyFromDoStep", "true"),
                ("providesIntermediateUpdate", "false"),
                ("canReturnEarlyAfterIntermediateUpdate", "false"),
                ("hasEventMode", "false"),
            ];
            self.write_interface(x, "CoSimulation", true, &[needs_tool], &last);
        } else {
            let first = [
                needs_tool,
                variable_step,
                ("canInterpolateInputs", bool_str(c.can_interpolate_inputs)),
                order,
                ("canRunAsynchronuously", bool_str(c.can_run_asynchronuously)),
            ];
            self.write_interface(x, "CoSimulation", false, &first, &[]);
        }
    }

    /// A ModelExchange or CoSimulation element: its modelIdentifier, the attributes `first`,
    /// the capability flags both elements carry (as FMI 3.0 (`fmi3`) or FMI 2.0 names them),
    /// then the attributes `last`.
    fn write_interface(
        &self,
        x: &mut String,
        element: &str,
        fmi3: bool,
        first: &[(&str, &str)],
        last: &[(&str, &str)],
    ) {
        let _ = write!(x, "  <{element}");
        attr(x, "modelIdentifier", self.model_identifier);
        let c = &self.capabilities;
        // (FMI 2.0 name, FMI 3.0 name, value): FMI 2.0 ends both elements with these flags,
        // FMI 3.0 starts both with them after needsExecutionTool; "" where a version has none
        let once = "canBeInstantiatedOnlyOncePerProcess";
        let shared = [
            (once, once, c.can_be_instantiated_only_once_per_process),
            ("canNotUseMemoryManagementFunctions", "", c.can_not_use_memory_management_functions),
            ("canGetAndSetFMUstate", "canGetAndSetFMUState", c.can_get_and_set_fmu_state),
            ("canSerializeFMUstate", "canSerializeFMUState", c.can_serialize_fmu_state),
            ("providesDirectionalDerivative", "providesDirectionalDerivatives", c.provides_directional_derivative),
            ("", "providesAdjointDerivatives", false),
            ("", "providesPerElementDependencies", false),
        ];
        let shared = shared.map(|(fmi2_name, fmi3_name, v)| (if fmi3 { fmi3_name } else { fmi2_name }, bool_str(v)));
        for (n, v) in first.iter().chain(shared.iter().filter(|(n, _)| !n.is_empty())).chain(last) {
            attr(x, n, v);
        }
        x.push_str("/>\n");
    }

    /// The `derivative` attribute of a state derivative (the state's index, 1-based, in FMI
    /// 2.0; its value reference in FMI 3.0) and the `nominal` of a continuous state.
    pub(crate) fn write_state_attributes(&self, x: &mut String, vr: u32, fmi3: bool) {
        if let Some(s) = self.state_of_derivative(vr) {
            let of = if fmi3 { s.state } else { s.state + 1 };
            attr(x, "derivative", &of.to_string());
        }
        if let Some(n) = self.continuous_state(vr).and_then(|s| s.nominal) {
            attr(x, "nominal", &real(n));
        }
    }

    /// LogCategories (the same element in FMI 2.0 and 3.0 but for the status names).
    pub(crate) fn write_log_categories(&self, x: &mut String, fmi3: bool) {
        write_list(x, "LogCategories", &self.log_categories, |x, c| {
            x.push_str("    <Category");
            attr(x, "name", c.name);
            let description = if fmi3 { crate::defaults::fmi3_category_description(c) } else { c.description };
            attr(x, "description", description);
            x.push_str("/>\n");
        });
    }

    /// DefaultExperiment (the same element in FMI 2.0 and 3.0).
    pub(crate) fn write_default_experiment(&self, x: &mut String) {
        let de = &self.default_experiment;
        x.push_str("  <DefaultExperiment");
        attr(x, "startTime", &real(de.start_time));
        if let Some(t) = de.stop_time {
            attr(x, "stopTime", &real(t));
        }
        if let Some(t) = de.tolerance {
            attr(x, "tolerance", &real(t));
        }
        attr(x, "stepSize", &real(de.step_size));
        x.push_str("/>\n");
    }

    /// UnitDefinitions (the same element in FMI 2.0 and 3.0).
    pub(crate) fn write_units(&self, x: &mut String) {
        write_list(x, "UnitDefinitions", &self.units, |x, u| {
            x.push_str("    <Unit");
            attr(x, "name", u.name);
            x.push_str(">\n      <BaseUnit");
            let BaseUnit { kg, m, s, a, k, mol, cd, rad } = u.base;
            for (n, e) in [("kg", kg), ("m", m), ("s", s), ("A", a), ("K", k), ("mol", mol), ("cd", cd), ("rad", rad)] {
                if e != 0 {
                    attr(x, n, &e.to_string());
                }
            }
            if u.factor != 1.0 {
                attr(x, "factor", &real(u.factor));
            }
            if u.offset != 0.0 {
                attr(x, "offset", &real(u.offset));
            }
            x.push_str("/>\n    </Unit>\n");
        });
    }

    /// The FMI 2.0 TypeDefinitions: each declared Enumeration type as a SimpleType.
    fn write_types(&self, x: &mut String) {
        write_list(x, "TypeDefinitions", &self.enum_types, |x, e| {
            x.push_str("    <SimpleType");
            attr(x, "name", e.name);
            x.push_str(">\n      <Enumeration>\n");
            for (n, v, d) in &e.items {
                write_item(x, "        ", n, *v, d);
            }
            x.push_str("      </Enumeration>\n    </SimpleType>\n");
        });
    }

    fn write_variables(&self, x: &mut String) {
        x.push_str("  <ModelVariables>\n");
        for (i, v) in self.variables.iter().enumerate() {
            let _ = writeln!(x, "    <!-- index {} -->", i + 1);
            x.push_str("    <ScalarVariable");
            attr(x, "name", &v.name);
            attr(x, "valueReference", &v.value_reference.to_string());
            if !v.description.is_empty() {
                attr(x, "description", &v.description);
            }
            attr(x, "causality", causality(v.causality));
            attr(x, "variability", variability(v.variability));
            if let Some(i) = v.initial {
                attr(x, "initial", initial(i));
            }
            x.push_str(">\n      ");
            match &v.ty {
                Type::Real { start, unit, min, max } => {
                    x.push_str("<Real");
                    if let Some(u) = unit {
                        attr(x, "unit", u);
                    }
                    opt(x, "min", min.map(real));
                    opt(x, "max", max.map(real));
                    opt(x, "start", start.map(real));
                    self.write_state_attributes(x, v.value_reference, false);
                }
                Type::Integer { start, min, max } => {
                    x.push_str("<Integer");
                    opt(x, "min", min.map(|v| v.to_string()));
                    opt(x, "max", max.map(|v| v.to_string()));
                    opt(x, "start", start.map(|v| v.to_string()));
                }
                Type::Boolean { start } => {
                    x.push_str("<Boolean");
                    opt(x, "start", start.map(|b| bool_str(b).to_string()));
                }
                Type::String { start } => {
                    x.push_str("<String");
                    opt(x, "start", start.clone());
                }
                Type::Enumeration { declared_type, start } => {
                    x.push_str("<Enumeration");
                    attr(x, "declaredType", declared_type);
                    opt(x, "start", start.map(|v| v.to_string()));
                }
            }
            x.push_str("/>\n    </ScalarVariable>\n");
        }
        x.push_str("  </ModelVariables>\n");
    }

    fn write_structure(&self, x: &mut String) {
        x.push_str("  <ModelStructure>\n");
        let index = |v: &crate::Variable| v.value_reference as usize + 1;
        let outputs: Vec<usize> = self.outputs().map(index).collect();
        if !outputs.is_empty() {
            x.push_str("    <Outputs>\n");
            // no direct feedthrough: an output depends on none of the inputs set at the same
            // communication point (FMI 2.0, 2.2.8: an empty list)
            let deps = if self.direct_feedthrough { "" } else { " dependencies=\"\"" };
            for i in outputs {
                let _ = writeln!(x, "      <Unknown index=\"{i}\"{deps}/>");
            }
            x.push_str("    </Outputs>\n");
        }
        if let Some(me) = self.model_exchange.as_ref().filter(|me| !me.states.is_empty()) {
            // a derivative may depend on every state and input: no dependencies attribute
            x.push_str("    <Derivatives>\n");
            for s in &me.states {
                let _ = writeln!(x, "      <Unknown index=\"{}\"/>", s.derivative + 1);
            }
            x.push_str("    </Derivatives>\n");
        }
        let initial: Vec<usize> = self.initial_unknowns().map(index).collect();
        if !initial.is_empty() {
            x.push_str("    <InitialUnknowns>\n");
            for i in initial {
                let _ = writeln!(x, "      <Unknown index=\"{i}\"/>");
            }
            x.push_str("    </InitialUnknowns>\n");
        }
        x.push_str("  </ModelStructure>\n");
    }
}

/// A list element (UnitDefinitions, TypeDefinitions, LogCategories): left out without
/// `items`, else its start tag, each item as `write_item` writes it, and its end tag.
pub(crate) fn write_list<T>(
    x: &mut String,
    element: &str,
    items: impl IntoIterator<Item = T>,
    mut write_item: impl FnMut(&mut String, T),
) {
    let mut items = items.into_iter().peekable();
    if items.peek().is_none() {
        return;
    }
    let _ = writeln!(x, "  <{element}>");
    for item in items {
        write_item(x, item);
    }
    let _ = writeln!(x, "  </{element}>");
}

/// An enumeration's `Item`, `indent` in: its name, value and description (left out when empty).
pub(crate) fn write_item(x: &mut String, indent: &str, name: &str, value: i32, description: &str) {
    x.push_str(indent);
    x.push_str("<Item");
    attr(x, "name", name);
    attr(x, "value", &value.to_string());
    if !description.is_empty() {
        attr(x, "description", description);
    }
    x.push_str("/>\n");
}

pub(crate) fn attr(x: &mut String, name: &str, value: &str) {
    x.push(' ');
    x.push_str(name);
    x.push_str("=\"");
    escape_into(x, value);
    x.push('"');
}

pub(crate) fn opt(x: &mut String, name: &str, value: Option<String>) {
    if let Some(v) = value {
        attr(x, name, &v);
    }
}

/// XML attribute escaping; control characters other than tab/newline are
/// not representable in XML 1.0 and are dropped.
fn escape_into(x: &mut String, s: &str) {
    for c in s.chars() {
        match c {
            '&' => x.push_str("&amp;"),
            '<' => x.push_str("&lt;"),
            '>' => x.push_str("&gt;"),
            '"' => x.push_str("&quot;"),
            '\'' => x.push_str("&apos;"),
            '\n' => x.push_str("&#10;"),
            '\t' => x.push_str("&#9;"),
            '\r' => x.push_str("&#13;"),
            c if (c as u32) < 0x20 => {}
            c => x.push(c),
        }
    }
}

/// An xs:double that parses back to the same f64 (shortest round-trip form).
pub(crate) fn real(v: f64) -> String {
    if v.is_nan() {
        "NaN".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "INF".into()
        } else {
            "-INF".into()
        }
    } else {
        let a = v.abs();
        if a != 0.0 && !(1e-5..1e16).contains(&a) {
            format!("{v:e}")
        } else {
            format!("{v}")
        }
    }
}

pub(crate) fn bool_str(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

pub(crate) fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

pub(crate) fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub(crate) fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}
