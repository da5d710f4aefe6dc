//! `rdmv_plant.fmu`: the plant crate behind the shared FMI layer. Thin glue: it
//! maps value references (from the description table) to `rdmv_plant::Plant`. The FMU's
//! shared library is the one-line crate `rdmv-plant-lib`.
//!
//! Both interfaces: Co-Simulation (the plant's own Euler or RK4 substeps, [`Model`]) and Model
//! Exchange ([`ContinuousModel`]: the importer's solver integrates the 17 states of
//! `rdmv_model::state::STATE_VARIABLES` with the plant's right-hand side; the start of each
//! noise period t0 + kT is a time event; the validity domain's boundaries are event indicators,
//! and reaching one, or a step past one, ends the run with `terminateSimulation` and the reason).
pub mod description;

use description as table;
use fmi2::{ContinuousModel, EventUpdate, Log, Model, Severity, StepOutcome, Values};
use model_description::ModelDescription;
use rdmv_plant::{Case, Initial, Integrator, Plant, PlantErrorKind, PlantParams, NX, OUTPUTS};
use std::sync::OnceLock;

/// Value references, resolved once by name from the table.
struct Vrs {
    inputs: [usize; 7],
    /// In `OUTPUTS` order; `None` for outputs the FMU does not expose (`time`).
    outputs: Vec<Option<usize>>,
    case: usize,
    seed: usize,
    integrator: usize,
    /// The independent variable (the layer keeps it at the start time in initialization mode).
    time: usize,
    /// The continuous states' variables, their derivatives' and the boundary indicators'.
    states: [usize; NX],
    derivatives: [usize; NX],
    indicators: [usize; 5],
}

fn vrs() -> &'static Vrs {
    static V: OnceLock<Vrs> = OnceLock::new();
    table::value_references(&V, PlantFmu::description, |md, vr| Vrs {
        inputs: table::INPUTS.map(|(n, _, _)| vr(n)),
        outputs: OUTPUTS.iter().map(|o| md.variable(o.name).map(|v| v.value_reference as usize)).collect(),
        case: vr("case"),
        seed: vr("seed"),
        integrator: vr("integrator"),
        time: vr("time"),
        states: rdmv_model::state::STATE_VARIABLES.map(|s| vr(s.name)),
        derivatives: rdmv_model::state::STATE_VARIABLES.map(|s| vr(&format!("der({})", s.name))),
        indicators: table::BOUNDARY_INDICATORS.map(|(n, _, _)| vr(n)),
    })
}

/// The plant FMU's model: `None` until initialization is done.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct PlantFmu {
    plant: Option<Plant>,
}

/// Builds the plant from the parameter values (refusing invalid ones).
fn build(values: &Values) -> Result<Plant, String> {
    let v = vrs();
    let md = PlantFmu::description();
    let mut params = PlantParams::from_fn(|name| values.number_of(md, name).expect("a parameter of the table"));
    params.integrator = Integrator::from_code(values.integer[v.integrator] as i64)?;
    let case = Case::from_code(values.integer[v.case] as i64)?;
    let seed = values.integer[v.seed];
    if seed < 0 {
        return Err(format!("seed = {seed} must be >= 0"));
    }
    let initial = Initial::from_params(&params);
    Plant::new(params, case, seed as u64, &initial).map_err(|e| e.message)
}

fn write_outputs(plant: &Plant, values: &mut Values) {
    let v = vrs();
    let out = plant.outputs().values();
    for (slot, x) in v.outputs.iter().zip(out) {
        if let Some(vr) = slot {
            values.real[*vr] = x;
        }
    }
    for (vr, x) in v.states.iter().zip(plant.state()) {
        values.real[*vr] = *x;
    }
    for (vr, z) in v.indicators.iter().zip(plant.boundary_indicators()) {
        values.real[*vr] = z;
    }
    let (tau2, tau3) = inputs(values);
    for (vr, d) in v.derivatives.iter().zip(plant.derivatives(tau2, tau3)) {
        values.real[*vr] = d;
    }
}

/// The control inputs (tau2, tau3) of eq. 27 as set.
fn inputs(values: &Values) -> ([f64; 3], [f64; 4]) {
    let u = vrs().inputs.map(|vr| values.real[vr]);
    ([u[0], u[1], u[2]], [u[3], u[4], u[5], u[6]])
}

/// An event update stops the run where the state is within this distance of a boundary of
/// the domain (rad for the link angles, m for the sinkage): an importer's solver locates the
/// root of an event indicator to its own tolerance, on either side.
pub const BOUNDARY_MARGIN: f64 = 1e-8;

impl Model for PlantFmu {
    fn description() -> &'static ModelDescription {
        static MD: OnceLock<ModelDescription> = OnceLock::new();
        MD.get_or_init(table::description)
    }

    fn new(_values: &Values) -> Self {
        PlantFmu { plant: None }
    }

    fn calculate(&mut self, values: &mut Values, _log: &mut dyn Log) -> Result<(), String> {
        // initial unknowns: the outputs at the initial state the parameters define, at the
        // start time (the current outputs of eq. 76 depend on it), as exit_initialization gives
        let mut plant = build(values)?;
        plant.start_at(values.real[vrs().time]).map_err(|e| e.message)?;
        write_outputs(&plant, values);
        Ok(())
    }

    fn exit_initialization(&mut self, values: &mut Values, start_time: f64, log: &mut dyn Log) -> Result<(), String> {
        let mut plant = build(values)?;
        plant.start_at(start_time).map_err(|e| e.message)?;
        write_outputs(&plant, values);
        log.log(
            Severity::Ok,
            "logPhysics",
            &format!(
                "plant ready: case {}, seed {}, integrator {:?}",
                plant.case().name(),
                plant.seed(),
                plant.params().integrator
            ),
        );
        // the inputs that hold the initial state (no current, no noise): the input start values
        // are the default sediment's, another sediment or start has its own
        let (t2, t3) = plant.equilibrium_inputs();
        log.log(
            Severity::Ok,
            "logPhysics",
            &format!(
                "trim of the initial state (sinkage {} m, link tension {:.4} N), the inputs that would hold it without current or noise (not the inputs set): tau2.FX = {:.4}, tau2.FY = {:.4}, tau2.TN = {:.4}, tau3.FX = {:.4}, tau3.FY = {:.4}, tau3.FZ = {:.4}, tau3.TN = {:.4}",
                plant.params().init_sinkage, plant.outputs().link_tension, t2[0], t2[1] + 0.0, t2[2] + 0.0, t3[0], t3[1] + 0.0, t3[2], t3[3] + 0.0
            ),
        );
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, log: &mut dyn Log) -> StepOutcome {
        let Some(plant) = self.plant.as_mut() else {
            return StepOutcome::Error("plant not initialized".into());
        };
        let (tau2, tau3) = inputs(values);
        match plant.step(tau2, tau3, h) {
            Ok(()) => {
                write_outputs(plant, values);
                StepOutcome::Ok
            }
            Err(e) => {
                // a detail of the model's own category: the layer logs the reason with the status it returns
                log.log(Severity::Ok, "logPhysics", &format!("step refused, state kept: {e}"));
                match e.kind {
                    // the trajectory left the model (link beyond max_link_angle, MRT buried,
                    // non-finite state): no step gets past it, the simulation ends here
                    PlantErrorKind::OutOfDomain => StepOutcome::Terminate(e.message),
                    // this step is refused (too long, ...): another one can go on
                    PlantErrorKind::StepRefused | PlantErrorKind::Invalid => StepOutcome::Discard(e.message),
                }
            }
        }
    }
}

impl PlantFmu {
    /// The plant, placed at time `t` (Model Exchange: the importer's solver owns the time).
    fn at(&mut self, t: f64) -> Result<&mut Plant, String> {
        let plant = self.plant.as_mut().ok_or("plant not initialized")?;
        let x = *plant.state();
        plant.place(x, t);
        Ok(plant)
    }
}

impl ContinuousModel for PlantFmu {
    fn get_states(&self, x: &mut [f64]) {
        if let Some(p) = &self.plant {
            x.copy_from_slice(p.state());
        }
    }

    fn set_states(&mut self, x: &[f64]) {
        if let Some(p) = self.plant.as_mut() {
            let t = p.time();
            p.place(std::array::from_fn(|i| x[i]), t);
        }
    }

    fn derivatives(&mut self, values: &Values, t: f64, dx: &mut [f64]) -> Result<(), String> {
        let (tau2, tau3) = inputs(values);
        dx.copy_from_slice(&self.at(t)?.derivatives(tau2, tau3));
        Ok(())
    }

    fn event_indicators(&mut self, _values: &Values, t: f64, z: &mut [f64]) -> Result<(), String> {
        z.copy_from_slice(&self.at(t)?.boundary_indicators());
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values, t: f64) -> Result<(), String> {
        write_outputs(self.at(t)?, values);
        Ok(())
    }

    fn update_discrete_states(&mut self, values: &mut Values, t: f64, log: &mut dyn Log) -> EventUpdate {
        let plant = match self.at(t) {
            Ok(p) => p,
            Err(e) => return EventUpdate { terminate: Some(e), ..EventUpdate::default() },
        };
        let mut update = EventUpdate::default();
        // at (or, to the solver's tolerance, on) a boundary of the domain: the run ends here
        if let Some(e) = plant.domain_error_within(BOUNDARY_MARGIN) {
            update.terminate = Some(e.message);
            return update;
        }
        let began = match plant.time_event() {
            Ok(b) => b,
            Err(e) => {
                update.terminate = Some(e.message);
                return update;
            }
        };
        if began && log.enabled(Severity::Ok, "logPhysics") {
            let (w2, w3) = plant.noise();
            log.log(
                Severity::Ok,
                "logPhysics",
                &format!("t = {t}: noise of the next period drawn: w2 = {w2:?}, w3 = {w3:?}"),
            );
        }
        update.next_event_time = Some(plant.next_time_event());
        write_outputs(plant, values);
        update
    }

    fn completed_integrator_step(&mut self, _values: &Values, t: f64) -> Option<String> {
        // a fixed-step solver may step past a boundary: the run ends at the step that did
        match self.at(t) {
            Ok(p) => p.domain_error_within(0.0).map(|e| e.message),
            Err(e) => Some(e),
        }
    }
}
