//! `rdmv_single_rov_lmpc.fmu`: `rdmv_control::single_rov::SingleRovController` behind the
//! shared FMI layer, sampled as the RDMV controller FMUs by the same adapter
//! ([`fmi2::Sampled`]: samples at `t0 + k*T_n`, held in between, late and skipped samples
//! warned once). The FMU's shared
//! library is the one-line crate `rdmv-single-rov-lmpc-lib`.
pub mod description;

use description as table;
use fmi2::{Log, SampledModel, Severity, StepOutcome, Values};
use model_description::ModelDescription;
use rdmv_control::single_rov::{Learned, SingleRovController, SingleRovRef};
use rdmv_model::coupling::single_rov::CONTROL_INPUTS as INPUTS;
use rdmv_model::coupling::single_rov::STATE_VARS;
use rdmv_model::{PlantParams, PLANT_PARAMS};
use std::sync::OnceLock;

const WARN: &str = fmi2::logging::LOG_STATUS_WARNING;

struct Vrs {
    measured: [usize; 6],
    tau: [usize; 4],
    diag: [usize; 2],
    int_diag: [usize; 2],
    variant: usize,
    z_amp: usize,
    z_omega: usize,
}

fn vrs() -> &'static Vrs {
    static V: OnceLock<Vrs> = OnceLock::new();
    rdmv_description::value_references(&V, <SingleRovSampled as SampledModel>::description, |_, vr| Vrs {
        measured: STATE_VARS.map(|(n, _, _)| vr(n)),
        tau: INPUTS.map(|(n, _, _)| vr(n)),
        diag: table::DIAGNOSTICS.map(|(n, _, _)| vr(n)),
        int_diag: table::INT_DIAGNOSTICS.map(|(n, _)| vr(n)),
        variant: vr("variant"),
        z_amp: vr("ref.z_amp"),
        z_omega: vr("ref.z_omega"),
    })
}

/// The single-ROV controller once initialized; the adapter [`fmi2::Sampled`] owns the clock,
/// the hold and the timing warnings.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct SingleRovSampled {
    ctrl: SingleRovController,
}

/// The controller FMU's model: the single-ROV controller behind the sample-and-hold adapter.
pub type SingleRovLmpcFmu = fmi2::Sampled<SingleRovSampled>;

fn build(values: &Values) -> Result<SingleRovController, String> {
    let v = vrs();
    let md = <SingleRovSampled as SampledModel>::description();
    let model = match values.integer[v.variant] {
        0 => Learned::Ki,
        1 => Learned::Nominal,
        k => return Err(format!("variant = {k} must be 0 (lmpc) or 1 (mpc)")),
    };
    let (z_amp, z_omega) = (values.real[v.z_amp], values.real[v.z_omega]);
    if !(z_amp.is_finite() && z_omega.is_finite()) {
        return Err(format!("ref.z_amp = {z_amp}, ref.z_omega = {z_omega} must be finite"));
    }
    let plant =
        PlantParams::from_fn(|n| values.number_of(md, &format!("model.{n}")).expect("a model parameter of the table"));
    debug_assert!(PLANT_PARAMS.iter().all(|p| md.variable(&format!("model.{}", p.name)).is_some()));
    plant.validate()?;
    Ok(SingleRovController::new(model, plant, SingleRovRef { z_amp, z_omega }))
}

fn write_reference(r: &SingleRovRef, t: f64, values: &mut Values) {
    let d = vrs().diag;
    values.real[d[0]] = r.z(t);
    values.real[d[1]] = r.psi(t);
}

impl SampledModel for SingleRovSampled {
    fn description() -> &'static ModelDescription {
        static MD: OnceLock<ModelDescription> = OnceLock::new();
        MD.get_or_init(table::description)
    }

    fn preview(values: &mut Values, start_time: f64, _log: &mut dyn Log) -> Result<(), String> {
        let ctrl = build(values)?;
        write_reference(&ctrl.reference, start_time, values);
        Ok(())
    }

    fn start(values: &mut Values, start_time: f64, log: &mut dyn Log) -> Result<Self, String> {
        let ctrl = build(values)?;
        write_reference(&ctrl.reference, start_time, values);
        log.log(
            Severity::Ok,
            "logSolver",
            &format!("single-ROV controller ready ({:?}): sample period T_n = {} s", ctrl.model, ctrl.period()),
        );
        Ok(SingleRovSampled { ctrl })
    }

    fn period(&self) -> f64 {
        self.ctrl.period()
    }

    fn sample(&mut self, tk: f64, t: f64, samples: i32, values: &mut Values, log: &mut dyn Log) -> StepOutcome {
        let ctrl = &mut self.ctrl;
        let x = vrs().measured.map(|vr| values.real[vr]);
        let fallbacks = ctrl.fallbacks;
        let tau = ctrl.step(tk, &x);
        if !tau.iter().all(|v| v.is_finite()) {
            return StepOutcome::Error(format!("control sample at t = {t}: non-finite input {tau:?}"));
        }
        let mut outcome = StepOutcome::Ok;
        if ctrl.fallbacks > fallbacks {
            log.log(Severity::Warning, WARN, &format!("t = {t}: QP failed, safe fallback input applied"));
            outcome = StepOutcome::Warning;
        }
        let v = vrs();
        for (vr, u) in v.tau.iter().zip(tau) {
            values.real[*vr] = u;
        }
        write_reference(&ctrl.reference, tk, values);
        values.integer[v.int_diag[0]] = ctrl.fallbacks.min(i32::MAX as u64) as i32;
        values.integer[v.int_diag[1]] = samples;
        outcome
    }
}
