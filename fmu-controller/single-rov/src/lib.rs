//! `rdmv_single_rov_lmpc.fmu`: `rdmv_control::single_rov::SingleRovController` behind the
//! shared FMI layer. Timing as the RDMV controller FMUs (fmu-controller/src/lib.rs): samples at
//! `t0 + k*T_n`; a `fmi2DoStep(t, h)` whose communication point reaches the next sample instant
//! computes the input from the inputs set at `t` and holds it; on the grid the controller's
//! clock is the exact instant `t0 + k*T_n`. Off-grid points take the sample late (warned once);
//! a step longer than `T_n` skips the instants it cannot see (warned once). The FMU's shared
//! library is the one-line crate `cdylib/` (`rdmv-single-rov-lmpc-cdylib`).
pub mod description;

use description as table;
use fmi2::{Log, Model, Severity, StepOutcome, Values};
use model_description::ModelDescription;
use rdmv_single_rov::description::INPUTS;
use rdmv_control::single_rov::{Model as Learned, SingleRovController, SingleRovRef};
use rdmv_control::{ControlParams, Variant};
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
    V.get_or_init(|| {
        let md = SingleRovLmpcFmu::description();
        let vr = |n: &str| md.vr(n) as usize;
        Vrs {
            measured: STATE_VARS.map(|(n, _, _)| vr(n)),
            tau: INPUTS.map(|(n, _, _)| vr(n)),
            diag: table::DIAGNOSTICS.map(|(n, _, _)| vr(n)),
            int_diag: table::INT_DIAGNOSTICS.map(|(n, _)| vr(n)),
            variant: vr("variant"),
            z_amp: vr("ref.z_amp"),
            z_omega: vr("ref.z_omega"),
        }
    })
}

/// The controller FMU's model.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
pub struct SingleRovLmpcFmu {
    ctrl: Option<SingleRovController>,
    t0: f64,
    k_next: u64,
    samples: i32,
    skip_warned: bool,
    late_warned: bool,
}

/// The sample period T_n (Table 4; the controller's design uses the LMPC defaults).
fn t_n() -> f64 {
    ControlParams::defaults(Variant::Lmpc).t_n
}

fn build(values: &Values) -> Result<SingleRovController, String> {
    let v = vrs();
    let md = SingleRovLmpcFmu::description();
    let model = match values.integer[v.variant] {
        0 => Learned::Ki,
        1 => Learned::Nominal,
        k => return Err(format!("variant = {k} must be 0 (lmpc) or 1 (mpc)")),
    };
    let (z_amp, z_omega) = (values.real[v.z_amp], values.real[v.z_omega]);
    if !(z_amp.is_finite() && z_omega.is_finite()) {
        return Err(format!("ref.z_amp = {z_amp}, ref.z_omega = {z_omega} must be finite"));
    }
    let plant = PlantParams::from_fn(|n| values.number_of(md, &format!("model.{n}")).expect("a model parameter of the table"));
    debug_assert!(PLANT_PARAMS.iter().all(|p| md.variable(&format!("model.{}", p.name)).is_some()));
    plant.validate()?;
    Ok(SingleRovController::new(model, plant, SingleRovRef { z_amp, z_omega }))
}

fn write_reference(r: &SingleRovRef, t: f64, values: &mut Values) {
    let d = vrs().diag;
    values.real[d[0]] = r.z(t);
    values.real[d[1]] = r.psi(t);
}

impl Model for SingleRovLmpcFmu {
    fn description() -> &'static ModelDescription {
        static MD: OnceLock<ModelDescription> = OnceLock::new();
        MD.get_or_init(table::description)
    }

    fn new(_values: &Values) -> Self {
        SingleRovLmpcFmu { ctrl: None, t0: 0.0, k_next: 0, samples: 0, skip_warned: false, late_warned: false }
    }

    fn calculate(&mut self, values: &mut Values, _log: &mut dyn Log) -> Result<(), String> {
        let ctrl = build(values)?;
        write_reference(&ctrl.reference, self.t0, values);
        Ok(())
    }

    fn exit_initialization(&mut self, values: &mut Values, start_time: f64, log: &mut dyn Log) -> Result<(), String> {
        let ctrl = build(values)?;
        write_reference(&ctrl.reference, start_time, values);
        log.log(Severity::Ok, "logSolver", &format!("single-ROV controller ready ({:?}): sample period T_n = {} s", ctrl.model, t_n()));
        *self = SingleRovLmpcFmu { ctrl: Some(ctrl), t0: start_time, k_next: 0, samples: 0, skip_warned: false, late_warned: false };
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, t: f64, h: f64, log: &mut dyn Log) -> StepOutcome {
        let Some(ctrl) = self.ctrl.as_mut() else {
            return StepOutcome::Error("controller not initialized".into());
        };
        let ts = t_n();
        let eps = 1e-9 * ts;
        let t0 = self.t0;
        let sample_time = |k: u64| t0 + k as f64 * ts;
        let mut outcome = StepOutcome::Ok;
        if t + eps >= sample_time(self.k_next) {
            let x = vrs().measured.map(|vr| values.real[vr]);
            let k = ((t - t0) / ts).round().max(0.0) as u64;
            let on_grid = (t - sample_time(k)).abs() <= eps;
            let tk = if on_grid { sample_time(k) } else { t };
            if !on_grid && !self.late_warned {
                log.log(Severity::Warning, WARN, &format!("control sample of {} s taken late at the communication point t = {t} s (T_n = {ts} s; warned once)", sample_time(self.k_next)));
                self.late_warned = true;
                outcome = StepOutcome::Warning;
            }
            let fallbacks = ctrl.fallbacks;
            let tau = ctrl.step(tk, &x);
            if !tau.iter().all(|v| v.is_finite()) {
                return StepOutcome::Error(format!("control sample at t = {t}: non-finite input {tau:?}"));
            }
            if ctrl.fallbacks > fallbacks {
                log.log(Severity::Warning, WARN, &format!("t = {t}: QP failed, safe fallback input applied"));
                outcome = StepOutcome::Warning;
            }
            self.samples = self.samples.saturating_add(1);
            let v = vrs();
            for (vr, u) in v.tau.iter().zip(tau) {
                values.real[*vr] = u;
            }
            write_reference(&ctrl.reference, tk, values);
            values.integer[v.int_diag[0]] = ctrl.fallbacks.min(i32::MAX as u64) as i32;
            values.integer[v.int_diag[1]] = self.samples;
            self.k_next = ((t - t0) / ts + 1e-9).floor().max(0.0) as u64 + 1;
        }
        let t_end = t + h;
        let k_end = ((t_end - t0) / ts + 1e-9).floor().max(0.0) as u64;
        if k_end > self.k_next {
            if !self.skip_warned {
                log.log(Severity::Warning, WARN, &format!("communication step h = {h} s is longer than the sample period T_n = {ts} s: control samples skipped (warned once)"));
                self.skip_warned = true;
                outcome = StepOutcome::Warning;
            }
            self.k_next = k_end;
        }
        outcome
    }
}
