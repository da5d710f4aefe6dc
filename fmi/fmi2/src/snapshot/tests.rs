//! The serialized payload of the FMI 2.0 snapshot against the layout of format version 2.

use super::*;
use crate::model::Values;

/// The payload as format version 2 writes it: one flat struct.
#[derive(Serialize)]
struct FlatV2 {
    state: State,
    values: Values,
    model: String,
    start_time: f64,
    time: f64,
    last_successful_time: f64,
    terminated: bool,
    dirty: bool,
    terminate_reason: Option<String>,
}

#[test]
fn the_payload_keeps_the_layout_of_format_version_2() {
    let values = Values {
        real: vec![1.5, f64::MIN_POSITIVE],
        integer: vec![-3, 7],
        boolean: vec![true, false],
        string: vec!["a".into(), "".into()],
    };
    let core = CoreSnapshot {
        values: values.clone(),
        model: "m".to_string(),
        start_time: 0.25,
        time: 1.0,
        last_successful_time: 0.75,
        dirty: false,
        terminate_reason: Some("why".into()),
    };
    let snap = Snapshot { state: State::StepFailed, core, terminated: true };
    let flat = FlatV2 {
        state: State::StepFailed,
        values,
        model: "m".to_string(),
        start_time: 0.25,
        time: 1.0,
        last_successful_time: 0.75,
        terminated: true,
        dirty: false,
        terminate_reason: Some("why".into()),
    };
    let bytes = postcard::to_stdvec(&snap).unwrap();
    assert_eq!(bytes, postcard::to_stdvec(&flat).unwrap());
    let back: Snapshot<String> = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(postcard::to_stdvec(&back).unwrap(), bytes);
}
