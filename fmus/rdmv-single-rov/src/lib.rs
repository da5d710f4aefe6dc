//! `rdmv_single_rov.fmu`: `rdmv_plant::single_rov::SingleRovPlant` behind the shared FMI layer.
//! Thin glue: value references from the table by name; a communication step is a whole number
//! of disturbance periods T (the plant's period grid, as the controller samples it). The FMU's
//! shared library is the one-line crate `rdmv-single-rov-lib`.
pub mod description;

use description as table;
use fmi2::{ContinuousModel, EventUpdate, Log, Model, Severity, StepOutcome, Values};
use model_description::ModelDescription;
use rdmv_plant::single_rov::{SingleRovPlant, STATE_VARS};
use rdmv_plant::{Case, PlantParams};
use std::sync::OnceLock;

struct Vrs {
    inputs: [usize; 4],
    outputs: [usize; 6],
    case: usize,
    seed: usize,
    z0: usize,
    psi0: usize,
}

fn vrs() -> &'static Vrs {
    static V: OnceLock<Vrs> = OnceLock::new();
    fmu_plant::description::value_references(&V, SingleRovFmu::description, |_, vr| Vrs {
        inputs: table::INPUTS.map(|(n, _, _)| vr(n)),
        outputs: STATE_VARS.map(|(n, _, _)| vr(n)),
        case: vr("case"),
        seed: vr("seed"),
        z0: vr("z0"),
        psi0: vr("psi0"),
    })
}

/// A step spans at most this many periods T (50,000 s at T = 0.05 s): a longer one is discarded.
const MAX_PERIODS_PER_STEP: f64 = 1e6;
/// At most this many Euler substeps per period T (a tiny `substep` would hang the host).
const MAX_SUBSTEPS: f64 = 1e5;
/// Communication points must lie on the period grid within this fraction of T.
const GRID_TOL: f64 = 1e-9;

/// The plant FMU's model: `None` until initialization is done. Model Exchange: the start time
/// and the number of noise periods begun since, the grid t0 + kT of the time events.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SingleRovFmu {
    plant: Option<SingleRovPlant>,
    t0: f64,
    periods: u64,
}

fn build(values: &Values, start_time: f64) -> Result<SingleRovPlant, String> {
    let v = vrs();
    let md = SingleRovFmu::description();
    let params = PlantParams::from_fn(|name| values.number_of(md, name).expect("a parameter of the table"));
    params.validate()?;
    if params.t_period / params.substep > MAX_SUBSTEPS {
        return Err(format!(
            "T / substep = {} / {} exceeds {MAX_SUBSTEPS:e} substeps per period",
            params.t_period, params.substep
        ));
    }
    let case = Case::from_code(values.integer[v.case] as i64)?;
    let seed = values.integer[v.seed];
    if seed < 0 {
        return Err(format!("seed = {seed} must be >= 0"));
    }
    if !(start_time / params.t_period).abs().lt(&((1u64 << 50) as f64)) {
        return Err(format!("start time {start_time} s is beyond 2^50 disturbance periods"));
    }
    let x0 = [0.0, 0.0, 0.0, 0.0, values.real[v.z0], values.real[v.psi0]];
    let mut plant = SingleRovPlant::new(params, case, seed as u64, x0);
    plant.t = start_time;
    Ok(plant)
}

fn write_outputs(plant: &SingleRovPlant, values: &mut Values) {
    for (vr, x) in vrs().outputs.iter().zip(plant.x) {
        values.real[*vr] = x;
    }
}

impl Model for SingleRovFmu {
    fn description() -> &'static ModelDescription {
        static MD: OnceLock<ModelDescription> = OnceLock::new();
        MD.get_or_init(table::description)
    }

    fn new(_values: &Values) -> Self {
        SingleRovFmu { plant: None, t0: 0.0, periods: 0 }
    }

    fn calculate(&mut self, values: &mut Values, _log: &mut dyn Log) -> Result<(), String> {
        let plant = build(values, 0.0)?;
        write_outputs(&plant, values);
        Ok(())
    }

    fn exit_initialization(&mut self, values: &mut Values, start_time: f64, log: &mut dyn Log) -> Result<(), String> {
        let plant = build(values, start_time)?;
        write_outputs(&plant, values);
        log.log(
            Severity::Ok,
            "logPhysics",
            &format!("single ROV ready: case {}, period T = {} s", plant.case.name(), plant.p.t_period),
        );
        self.plant = Some(plant);
        (self.t0, self.periods) = (start_time, 0);
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64, log: &mut dyn Log) -> StepOutcome {
        let Some(plant) = self.plant.as_mut() else {
            return StepOutcome::Error("plant not initialized".into());
        };
        let tp = plant.p.t_period;
        let periods = (h / tp).round();
        // a refused step (too long, off the period grid): another step goes on
        let refuse = |why: String, log: &mut dyn Log| {
            log.log(Severity::Ok, "logPhysics", &format!("step refused, state kept: {why}"));
            StepOutcome::Discard(why)
        };
        if periods > MAX_PERIODS_PER_STEP {
            return refuse(
                format!(
                    "step h = {h} s spans more than {MAX_PERIODS_PER_STEP:e} periods T = {tp} s; use shorter steps"
                ),
                log,
            );
        }
        if periods < 1.0 || (h - periods * tp).abs() > GRID_TOL * tp {
            return refuse(format!("step h = {h} s is not a whole number of disturbance periods T = {tp} s (the single ROV steps on its period grid)"), log);
        }
        let tau = vrs().inputs.map(|vr| values.real[vr]);
        let mut next = plant.clone();
        for _ in 0..periods as u64 {
            next.step(&tau);
        }
        if !next.is_finite() {
            // the period-grid trajectory does not depend on h: a shorter step only gets there
            // later, so the simulation cannot continue (fmi2Terminated = true)
            let why = format!("the state became non-finite with tau = {tau:?}");
            log.log(Severity::Ok, "logPhysics", &format!("step refused, state kept: {why}"));
            return StepOutcome::Terminate(why);
        }
        *plant = next;
        write_outputs(plant, values);
        StepOutcome::Ok
    }
}

impl SingleRovFmu {
    /// The plant at time `t` (Model Exchange: the importer's solver owns the time).
    fn at(&mut self, t: f64) -> Result<&mut SingleRovPlant, String> {
        let plant = self.plant.as_mut().ok_or("plant not initialized")?;
        plant.t = t;
        Ok(plant)
    }

    /// The start of the next noise period t0 + (k + 1) T.
    fn next_time_event(&self) -> Option<f64> {
        self.plant.as_ref().map(|p| self.t0 + (self.periods + 1) as f64 * p.p.t_period)
    }
}

/// Model Exchange: the six states `rov.*` under the right-hand side the Euler substeps
/// integrate; each period's noise drawn at the time event t0 + kT; a non-finite state ends the
/// run (the layer refuses non-finite states and discards non-finite derivatives).
impl ContinuousModel for SingleRovFmu {
    fn get_states(&self, x: &mut [f64]) {
        if let Some(p) = &self.plant {
            x.copy_from_slice(&p.x);
        }
    }

    fn set_states(&mut self, x: &[f64]) {
        if let Some(p) = self.plant.as_mut() {
            p.x.copy_from_slice(x);
        }
    }

    fn derivatives(&mut self, values: &Values, t: f64, dx: &mut [f64]) -> Result<(), String> {
        let tau = vrs().inputs.map(|vr| values.real[vr]);
        dx.copy_from_slice(&self.at(t)?.derivatives(&tau));
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values, t: f64) -> Result<(), String> {
        write_outputs(self.at(t)?, values);
        Ok(())
    }

    fn update_discrete_states(&mut self, values: &mut Values, t: f64, _log: &mut dyn Log) -> EventUpdate {
        let mut update = EventUpdate::default();
        let Ok(plant) = self.at(t) else {
            update.terminate = Some("plant not initialized".to_string());
            return update;
        };
        let tp = plant.p.t_period;
        let skipped = self.next_time_event().map_or(0.0, |n| (t - n) / tp);
        let representable = (t / tp).abs() < (1u64 << 50) as f64;
        if skipped.is_nan() || skipped > MAX_PERIODS_PER_STEP || !representable {
            // an importer that did not stop at the time events (drawing them all could take hours)
            update.terminate = Some(format!(
                "t = {t} s is {skipped:.0} disturbance periods past the next time event: the importer did not stop at \
                 the time events, the noise of the periods skipped is undefined"
            ));
            return update;
        }
        while self.next_time_event().is_some_and(|n| t >= n - GRID_TOL * tp) {
            self.periods += 1;
            if let Some(p) = self.plant.as_mut() {
                p.next_period();
            }
        }
        update.next_event_time = self.next_time_event();
        if let Some(p) = &self.plant {
            write_outputs(p, values);
        }
        update
    }
}
