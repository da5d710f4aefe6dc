//! What strict importers need of the FMI 3.0 layer: a step done with a warning returns fmi3OK
//! unless the FMU's layer parameter `fmi.warnings_as_status` is true (the warning logged either
//! way), and the FMU-state functions refuse a state passed where a pointer to one belongs (and
//! the reverse, and pointers that are no state) with fmi3Error and a log line, reading nothing
//! through the bad pointer.
use fmi2::testing::Misuse;
use fmi2::{Log, Model, Severity, StepOutcome, Values};
use fmi3::ffi::{fmi3FMUState, fmi3Status::*};
use fmi3::snapshot::*;
use fmi3::testing::Driver;
use model_description::{Builder, ModelDescription, Variability};
use std::sync::OnceLock;

/// Counts its steps; warns at every one while `warn` is true.
#[derive(Clone, serde::Serialize, serde::Deserialize)]
struct Warner {
    n: f64,
}

const WARN: usize = 0;
const N: usize = 1;

impl Model for Warner {
    fn description() -> &'static ModelDescription {
        static MD: OnceLock<ModelDescription> = OnceLock::new();
        MD.get_or_init(|| {
            let mut b = Builder::new("Warner", "warner", "warns at every step");
            assert_eq!(b.parameter_boolean("warn", true, "warn at every step", Variability::Tunable), WARN as u32);
            assert_eq!(b.output_real("n", "", "steps taken"), N as u32);
            b.time();
            fmi2::policy::declare(&mut b);
            b.build()
        })
    }
    fn new(_: &Values) -> Self {
        Warner { n: 0.0 }
    }
    fn exit_initialization(&mut self, v: &mut Values, _: f64, _: &mut dyn Log) -> Result<(), String> {
        v.real[N] = 0.0;
        Ok(())
    }
    fn do_step(&mut self, v: &mut Values, t: f64, _: f64, log: &mut dyn Log) -> StepOutcome {
        self.n += 1.0;
        v.real[N] = self.n;
        if v.boolean[WARN] {
            log.log(Severity::Warning, "logStatusWarning", &format!("a diagnostic at t = {t}"));
            return StepOutcome::Warning;
        }
        StepOutcome::Ok
    }
}

type D = Driver<Warner>;

#[test]
fn a_warning_returns_ok_by_default_and_warning_when_asked() {
    for as_status in [false, true] {
        let d = D::new(true).unwrap();
        assert_eq!(d.set_boolean(&[D::vr("fmi.warnings_as_status")], &[as_status]), fmi3OK);
        d.init(0.0);
        let s = d.step(0.0, 0.1);
        assert_eq!(s.status, if as_status { fmi3Warning } else { fmi3OK });
        assert_eq!(s.last_successful_time, 0.1, "the step was taken");
        let logs = d.logs();
        assert!(
            logs.iter().any(|r| r.status == fmi3Warning
                && r.category == "logStatusWarning"
                && r.message == "a diagnostic at t = 0"),
            "the message keeps its Warning status: {logs:#?}"
        );
        assert_eq!(d.get_float64(&[D::vr("n")]).unwrap(), [1.0]);
    }
    // the parameter is in the FMI 3.0 description as a fixed Boolean
    let xml = Warner::description().to_fmi3_xml();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let v = doc.descendants().find(|n| n.attribute("name") == Some("fmi.warnings_as_status")).unwrap();
    assert_eq!(
        (v.tag_name().name(), v.attribute("variability"), v.attribute("start")),
        ("Boolean", Some("fixed"), Some("false"))
    );
}

#[test]
fn fmu_state_pointer_confusions_are_refused_with_the_mistake_named() {
    let d = D::new(true).unwrap();
    d.init(0.0);
    assert_eq!(d.step(0.0, 0.1).status, fmi3OK);
    let mut s = d.get_state().unwrap();
    let bytes = d.serialize(s).unwrap();
    let as_pointer = s as *mut fmi3FMUState;
    let to_state = &mut s as *mut fmi3FMUState as fmi3FMUState;
    let named =
        "is an FMU state itself, where the standard passes a pointer to one (fmi3FMUState* FMUState: call with &state)";
    let not_live = "is not an FMU state of this FMU, or was freed (nothing was read through it";
    let mut size = 0usize;
    let mut buf = vec![0u8; bytes.len()];
    let (size_p, buf_p) = (&mut size as *mut usize, buf.as_mut_ptr());
    let cases: Vec<Misuse<_>> = vec![
        ("fmi3FreeFMUState", Box::new(|| unsafe { free_fmu_state::<Warner>(d.c, as_pointer) }), named),
        ("fmi3GetFMUState", Box::new(|| unsafe { get_fmu_state::<Warner>(d.c, as_pointer) }), named),
        (
            "fmi3DeserializeFMUState",
            Box::new(|| unsafe { deserialize_fmu_state::<Warner>(d.c, bytes.as_ptr(), bytes.len(), as_pointer) }),
            named,
        ),
        ("fmi3SetFMUState", Box::new(|| unsafe { set_fmu_state::<Warner>(d.c, to_state) }), not_live),
        (
            "fmi3SerializedFMUStateSize",
            Box::new(|| unsafe { serialized_fmu_state_size::<Warner>(d.c, to_state, size_p) }),
            not_live,
        ),
        (
            "fmi3SerializeFMUState",
            Box::new(|| unsafe { serialize_fmu_state::<Warner>(d.c, to_state, buf_p, bytes.len()) }),
            not_live,
        ),
        ("fmi3SetFMUState", Box::new(|| unsafe { set_fmu_state::<Warner>(d.c, 8 as fmi3FMUState) }), not_live),
    ];
    d.recorder().assert_each_refused(cases, |fname, _, _| {
        // untouched and live: the correct calls work (fmi3SetFMUState also leaves Terminated)
        assert_eq!(d.set_state(s), fmi3OK, "{fname}");
        assert_eq!(d.serialize(s).unwrap(), bytes, "{fname}");
    });
    assert_eq!(d.step(0.1, 0.1).status, fmi3OK);
    let stale = s;
    assert_eq!(d.free_state(s), fmi3OK);
    d.clear_logs();
    assert_eq!(d.set_state(stale), fmi3Error);
    assert!(d.logged(not_live), "{:#?}", d.logs());
}
