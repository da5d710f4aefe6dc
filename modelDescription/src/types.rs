//! The typed description of an FMU: the one table from which both its value
//! references and its `modelDescription.xml` come (FMI 2.0 standard, section 2.2).

/// `causality` attribute of a ScalarVariable (FMI 2.0, 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// `variability` attribute of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// `initial` attribute of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// The base type of a variable and its start value (if any).
#[derive(Debug, Clone, PartialEq)]
pub enum Type {
    /// `Real`, with an optional unit name (declared in [`ModelDescription::units`]).
    Real { start: Option<f64>, unit: Option<&'static str>, min: Option<f64>, max: Option<f64> },
    Integer { start: Option<i32>, min: Option<i32>, max: Option<i32> },
    Boolean { start: Option<bool> },
    String { start: Option<String> },
    /// `Enumeration`, its values stored as Integer; `declared_type` names an [`EnumType`].
    Enumeration { declared_type: &'static str, start: Option<i32> },
}

/// The FMI base type a value reference lives in (Enumeration is accessed as Integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

/// One ScalarVariable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    /// Unique over the whole description (all types share one numbering).
    pub value_reference: u32,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub ty: Type,
}

/// A unit of UnitDefinitions: exponents of the SI base units, factor and offset.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: BaseUnit,
    pub factor: f64,
    pub offset: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BaseUnit {
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub k: i32,
    pub mol: i32,
    pub cd: i32,
    pub rad: i32,
}

/// An Enumeration type of TypeDefinitions.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumType {
    pub name: &'static str,
    /// (name, value, description)
    pub items: Vec<(&'static str, i32, &'static str)>,
}

/// A log category of LogCategories.
#[derive(Debug, Clone, PartialEq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// Co-simulation capability flags (FMI 2.0, 4.3.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoSimCapabilities {
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

/// DefaultExperiment element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: f64,
}

/// The whole description of one FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub generation_tool: &'static str,
    /// The GUID is a v5 UUID of the XML in the namespace that is the v5 UUID (URL namespace)
    /// of this string: the FMUs of one producer share it. Not written to the XML.
    pub guid_namespace: &'static str,
    pub units: Vec<Unit>,
    pub enum_types: Vec<EnumType>,
    pub log_categories: Vec<LogCategory>,
    pub capabilities: CoSimCapabilities,
    pub default_experiment: DefaultExperiment,
    /// In value-reference order: `variables[i].value_reference == i`.
    pub variables: Vec<Variable>,
}
