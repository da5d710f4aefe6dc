//! Short methods that append variables in value-reference order.
//!
//! ```
//! use model_description::{Builder, Variability};
//! let mut b = Builder::new("Demo", "demo", "A demo FMU");
//! let k = b.parameter_real("k", 1.0, "1/s", "rate", Variability::Fixed);
//! let y = b.output_real("y", "m", "the output");
//! let md = b.build();
//! assert_eq!((md.vr("k"), md.vr("y")), (k, y));
//! ```
use crate::{
    si_unit, standard_log_categories, Causality, Choice, CoSimCapabilities, ContinuousState, DefaultExperiment,
    EnumType, Initial, LogCategory, ModelDescription, ModelExchange, Type, Unit, Variability, Variable,
};

/// The default `generationTool`: this crate and its version.
pub const GENERATION_TOOL: &str = concat!("model-description ", env!("CARGO_PKG_VERSION"));

/// The default GUID namespace name (see [`ModelDescription::guid`]).
pub const DEFAULT_GUID_NAMESPACE: &str = "urn:model-description:guid";

/// Builds a [`ModelDescription`]; each variable method returns the new
/// variable's value reference (= its index). Units used by a Real are declared
/// automatically when [`si_unit`] knows them; others need [`Builder::unit`].
pub struct Builder {
    md: ModelDescription,
}

impl Builder {
    /// A description with the standard log categories, the layer's default
    /// capabilities, no author or version (set them with [`Builder::author`] and
    /// [`Builder::version`]), this crate as the generator ([`Builder::generator`]) and no
    /// variables.
    pub fn new(model_name: &'static str, model_identifier: &'static str, description: &'static str) -> Self {
        Builder {
            md: ModelDescription {
                model_name,
                model_identifier,
                description,
                author: "",
                version: "",
                generation_tool: GENERATION_TOOL,
                guid_namespace: DEFAULT_GUID_NAMESPACE,
                units: Vec::new(),
                enum_types: Vec::new(),
                log_categories: standard_log_categories(),
                capabilities: CoSimCapabilities::default(),
                default_experiment: DefaultExperiment::default(),
                direct_feedthrough: false,
                variables: Vec::new(),
                choices: Vec::new(),
                model_exchange: None,
            },
        }
    }

    /// The `author` attribute.
    pub fn author(&mut self, author: &'static str) -> &mut Self {
        self.md.author = author;
        self
    }

    /// The FMU's `version` attribute.
    pub fn version(&mut self, version: &'static str) -> &mut Self {
        self.md.version = version;
        self
    }

    /// Who generates the description: the `generationTool` attribute (default
    /// [`GENERATION_TOOL`]) and the name whose UUID is the namespace of its GUIDs (default
    /// [`DEFAULT_GUID_NAMESPACE`], see [`ModelDescription::guid`]).
    pub fn generator(&mut self, tool: &'static str, guid_namespace: &'static str) -> &mut Self {
        (self.md.generation_tool, self.md.guid_namespace) = (tool, guid_namespace);
        self
    }

    /// The co-simulation capability flags (default: what the `fmi2` layer supports,
    /// [`CoSimCapabilities::default`]).
    pub fn capabilities(&mut self, c: CoSimCapabilities) -> &mut Self {
        self.md.capabilities = c;
        self
    }

    /// DefaultExperiment: start, optional stop, communication step size.
    pub fn default_experiment(&mut self, start: f64, stop: Option<f64>, step: f64) -> &mut Self {
        self.md.default_experiment =
            DefaultExperiment { start_time: start, stop_time: stop, tolerance: None, step_size: step };
        self
    }

    /// Whether outputs depend on inputs set at the same communication point (default false:
    /// see [`ModelDescription::direct_feedthrough`]).
    pub fn direct_feedthrough(&mut self, yes: bool) -> &mut Self {
        self.md.direct_feedthrough = yes;
        self
    }

    /// An extra log category, e.g. `("logSolver", "QP solver diagnostics")`.
    pub fn log_category(&mut self, name: &'static str, description: &'static str) -> &mut Self {
        self.md.log_categories.push(LogCategory { name, description });
        self
    }

    /// A unit `si_unit` does not know (or with another factor/offset).
    pub fn unit(&mut self, unit: Unit) -> &mut Self {
        self.md.units.retain(|u| u.name != unit.name);
        self.md.units.push(unit);
        self
    }

    /// An Enumeration type: items (name, value, description).
    pub fn enumeration(&mut self, name: &'static str, items: &[(&'static str, i32, &'static str)]) -> &mut Self {
        self.md.enum_types.push(EnumType { name, items: items.to_vec() });
        self
    }

    /// Appends any variable; its value reference is set to its index.
    pub fn add(
        &mut self,
        name: &str,
        description: &str,
        causality: Causality,
        variability: Variability,
        initial: Option<Initial>,
        ty: Type,
    ) -> u32 {
        if let Type::Real { unit: Some(u), .. } = &ty {
            self.declare_unit(u);
        }
        let vr = self.md.variables.len() as u32;
        self.md.variables.push(Variable {
            name: name.to_string(),
            value_reference: vr,
            description: description.to_string(),
            causality,
            variability,
            initial,
            ty,
        });
        vr
    }

    fn declare_unit(&mut self, name: &'static str) {
        if !self.md.units.iter().any(|u| u.name == name) {
            if let Some(u) = si_unit(name) {
                self.md.units.push(u);
            }
        }
    }

    /// Sets min and max of a Real variable added before.
    pub fn range(&mut self, vr: u32, lo: f64, hi: f64) -> &mut Self {
        match &mut self.md.variables[vr as usize].ty {
            Type::Real { min, max, .. } => {
                *min = Some(lo);
                *max = Some(hi);
            }
            _ => panic!("range() on a non-Real variable"),
        }
        self
    }

    /// Sets min and/or max of a Real variable added before (`None` leaves that end open).
    pub fn bounds(&mut self, vr: u32, lo: Option<f64>, hi: Option<f64>) -> &mut Self {
        match &mut self.md.variables[vr as usize].ty {
            Type::Real { min, max, .. } => {
                *min = lo;
                *max = hi;
            }
            _ => panic!("bounds() on a non-Real variable"),
        }
        self
    }

    /// Sets min and max of an Integer variable added before.
    pub fn range_integer(&mut self, vr: u32, lo: i32, hi: i32) -> &mut Self {
        match &mut self.md.variables[vr as usize].ty {
            Type::Integer { min, max, .. } => {
                *min = Some(lo);
                *max = Some(hi);
            }
            _ => panic!("range_integer() on a non-Integer variable"),
        }
        self
    }

    /// A parameter: no initial attribute (exact, the default), the start value in `ty`.
    fn parameter(&mut self, name: &str, description: &str, variability: Variability, ty: Type) -> u32 {
        self.add(name, description, Causality::Parameter, variability, None, ty)
    }

    /// A variable the FMU computes (calculated parameter, output, local): initial calculated, no
    /// start value.
    fn calculated(
        &mut self,
        name: &str,
        description: &str,
        causality: Causality,
        variability: Variability,
        ty: Type,
    ) -> u32 {
        self.add(name, description, causality, variability, Some(Initial::Calculated), ty)
    }

    /// A Real parameter (initial exact). `unit` "" for none.
    pub fn parameter_real(
        &mut self,
        name: &str,
        start: f64,
        unit: &'static str,
        description: &str,
        variability: Variability,
    ) -> u32 {
        self.parameter(name, description, variability, real(Some(start), unit))
    }

    /// An Integer parameter (initial exact).
    pub fn parameter_integer(&mut self, name: &str, start: i32, description: &str, variability: Variability) -> u32 {
        self.parameter(name, description, variability, integer(Some(start)))
    }

    /// A fixed Integer parameter whose values name items (name, value, description): what an
    /// Enumeration says, for importers that ignore Enumerations (the FMI Library's masters).
    /// `min`/`max` span the values; the description lists them as `value = name (what)`, e.g.
    /// `"Disturbance case: 0 = NoOcdRan (no current), 1 = Ocd (current)"`.
    pub fn parameter_integer_items(
        &mut self,
        name: &str,
        start: i32,
        description: &str,
        items: &[(&str, i32, &str)],
    ) -> u32 {
        let list = items
            .iter()
            .map(|(n, v, d)| if d.is_empty() { format!("{v} = {n}") } else { format!("{v} = {n} ({d})") })
            .collect::<Vec<_>>();
        let vr =
            self.parameter_integer(name, start, &format!("{description}: {}", list.join(", ")), Variability::Fixed);
        let lo = items.iter().map(|i| i.1).min().unwrap_or(start);
        let hi = items.iter().map(|i| i.1).max().unwrap_or(start);
        self.range_integer(vr, lo, hi);
        let items = items.iter().map(|(n, v, d)| (n.to_string(), *v, d.to_string())).collect();
        self.md.choices.push(Choice { value_reference: vr, items });
        vr
    }

    /// A Boolean parameter (initial exact).
    pub fn parameter_boolean(&mut self, name: &str, start: bool, description: &str, variability: Variability) -> u32 {
        self.parameter(name, description, variability, Type::Boolean { start: Some(start) })
    }

    /// A String parameter (initial exact).
    pub fn parameter_string(&mut self, name: &str, start: &str, description: &str, variability: Variability) -> u32 {
        self.parameter(name, description, variability, Type::String { start: Some(start.to_string()) })
    }

    /// A fixed Enumeration parameter of type `declared_type` (declare it with
    /// [`Builder::enumeration`]).
    pub fn parameter_enum(&mut self, name: &str, declared_type: &'static str, start: i32, description: &str) -> u32 {
        let ty = Type::Enumeration { declared_type, start: Some(start) };
        self.parameter(name, description, Variability::Fixed, ty)
    }

    /// A calculated parameter (computed at initialization from parameters).
    pub fn calculated_parameter_real(&mut self, name: &str, unit: &'static str, description: &str) -> u32 {
        self.calculated(name, description, Causality::CalculatedParameter, Variability::Fixed, real(None, unit))
    }

    /// A continuous Real input with its start value.
    pub fn input_real(&mut self, name: &str, start: f64, unit: &'static str, description: &str) -> u32 {
        self.add(name, description, Causality::Input, Variability::Continuous, None, real(Some(start), unit))
    }

    /// A discrete Integer input with its start value.
    pub fn input_integer(&mut self, name: &str, start: i32, description: &str) -> u32 {
        self.add(name, description, Causality::Input, Variability::Discrete, None, integer(Some(start)))
    }

    /// A discrete Boolean input with its start value.
    pub fn input_boolean(&mut self, name: &str, start: bool, description: &str) -> u32 {
        self.add(name, description, Causality::Input, Variability::Discrete, None, Type::Boolean { start: Some(start) })
    }

    /// The independent variable `time` (s), which the layer keeps at the current time. FMI 3.0
    /// requires one in every description; FMI 2.0 allows none.
    pub fn time(&mut self) -> u32 {
        self.add("time", "Simulation time", Causality::Independent, Variability::Continuous, None, real(None, "s"))
    }

    /// A continuous Real output, initial calculated.
    pub fn output_real(&mut self, name: &str, unit: &'static str, description: &str) -> u32 {
        self.calculated(name, description, Causality::Output, Variability::Continuous, real(None, unit))
    }

    /// A discrete Real output (changes only at communication points), initial calculated.
    pub fn output_real_discrete(&mut self, name: &str, unit: &'static str, description: &str) -> u32 {
        self.calculated(name, description, Causality::Output, Variability::Discrete, real(None, unit))
    }

    /// A discrete Integer output, initial calculated.
    pub fn output_integer(&mut self, name: &str, description: &str) -> u32 {
        self.calculated(name, description, Causality::Output, Variability::Discrete, integer(None))
    }

    /// A discrete Boolean output, initial calculated.
    pub fn output_boolean(&mut self, name: &str, description: &str) -> u32 {
        self.calculated(name, description, Causality::Output, Variability::Discrete, Type::Boolean { start: None })
    }

    /// A continuous Real local (internal, readable), initial calculated.
    pub fn local_real(&mut self, name: &str, unit: &'static str, description: &str) -> u32 {
        self.calculated(name, description, Causality::Local, Variability::Continuous, real(None, unit))
    }

    /// A discrete Integer local, initial calculated.
    pub fn local_integer(&mut self, name: &str, description: &str) -> u32 {
        self.calculated(name, description, Causality::Local, Variability::Discrete, integer(None))
    }

    /// The value reference of the variable `name` added before (panics naming it if none is).
    pub fn variable_vr(&self, name: &str) -> u32 {
        self.md.vr(name)
    }

    /// Declares the Model Exchange interface (beside Co-Simulation), with no states yet:
    /// `needsCompletedIntegratorStep` as given. Called by [`Builder::continuous_state`] and
    /// [`Builder::event_indicator`] too (with `false` if not called before).
    pub fn model_exchange(&mut self, needs_completed_integrator_step: bool) -> &mut Self {
        self.md.model_exchange.get_or_insert_with(ModelExchange::default).needs_completed_integrator_step =
            needs_completed_integrator_step;
        self
    }

    /// Makes the Real variable `state` (added before) a continuous state: adds its derivative,
    /// a local continuous Real `der(<name>)` in `derivative_unit` (initial calculated), and
    /// returns the derivative's value reference. `nominal`: the state's order of magnitude
    /// where it is far from 1. The state vector's order is the order of these calls.
    pub fn continuous_state(
        &mut self,
        state: u32,
        derivative_unit: &'static str,
        description: &str,
        nominal: Option<f64>,
    ) -> u32 {
        let name = format!("der({})", self.md.variables[state as usize].name);
        let derivative = self.local_real(&name, derivative_unit, description);
        let me = self.md.model_exchange.get_or_insert_with(ModelExchange::default);
        me.states.push(ContinuousState { state, derivative, nominal });
        derivative
    }

    /// An event indicator: a local continuous Real (initial calculated) whose sign change is a
    /// state event; returns its value reference.
    pub fn event_indicator(&mut self, name: &str, unit: &'static str, description: &str) -> u32 {
        let vr = self.local_real(name, unit, description);
        self.md.model_exchange.get_or_insert_with(ModelExchange::default).event_indicators.push(vr);
        vr
    }

    /// The description; panics with every rule broken (tables are code: a
    /// broken one is a bug that the tables' unit tests catch).
    pub fn build(self) -> ModelDescription {
        let id = self.md.model_identifier;
        match self.try_build() {
            Ok(md) => md,
            Err(e) => panic!("model description `{id}` is invalid:\n  {}", e.join("\n  ")),
        }
    }

    /// The description, or every rule broken.
    pub fn try_build(self) -> Result<ModelDescription, Vec<String>> {
        self.md.validate().map(|()| self.md)
    }
}

/// A Real in `unit` ("" for none) with no range.
fn real(start: Option<f64>, unit: &'static str) -> Type {
    Type::Real { start, unit: (!unit.is_empty()).then_some(unit), min: None, max: None }
}

/// An Integer with no range.
fn integer(start: Option<i32>) -> Type {
    Type::Integer { start, min: None, max: None }
}
