//! Unit tests of the XML writer, the GUID and the validator.
use crate::*;

fn sample() -> ModelDescription {
    let mut b = Builder::new("Sample", "sample", "A <sample> & \"test\" FMU");
    b.default_experiment(0.0, Some(5.0), 0.05).log_category("logSolver", "solver diagnostics");
    b.enumeration("Mode", &[("off", 1, "switched off"), ("on", 2, "")]);
    b.parameter_real("k", 2.5, "1/s", "rate", Variability::Fixed);
    b.parameter_integer("n", 3, "count", Variability::Tunable);
    b.parameter_boolean("flag", true, "a flag", Variability::Fixed);
    b.parameter_enum("mode", "Mode", 2, "mode");
    b.parameter_string("label", "a&b", "a label", Variability::Fixed);
    b.input_real("tau2.FX", 0.0, "N", "force");
    let y = b.output_real("mrt.x", "m", "position");
    b.range(y, -1e3, 1e3);
    b.output_integer("solver.status", "status");
    b.output_real_discrete("dmpc.cost", "1", "cost");
    b.calculated_parameter_real("w[1]", "N.m", "derived");
    b.local_real("x[2]", "kg.m2", "local");
    b.build()
}

fn parse(xml: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(xml).expect("well-formed XML")
}

/// The child elements of a Co-Simulation-only description's root with every list element present,
/// in the order both versions' schemas prescribe.
pub(crate) const CO_SIMULATION_ELEMENTS: [&str; 7] = [
    "CoSimulation",
    "UnitDefinitions",
    "TypeDefinitions",
    "LogCategories",
    "DefaultExperiment",
    "ModelVariables",
    "ModelStructure",
];

/// The names of `root`'s child elements, in document order.
pub(crate) fn top_level_elements<'a>(root: roxmltree::Node<'a, '_>) -> Vec<&'a str> {
    root.children().filter(|c| c.is_element()).map(|c| c.tag_name().name()).collect()
}

#[test]
fn xml_is_well_formed_and_complete() {
    let md = sample();
    let xml = md.to_xml();
    let doc = parse(&xml);
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "fmiModelDescription");
    assert_eq!(root.attribute("fmiVersion"), Some("2.0"));
    assert_eq!(root.attribute("guid"), Some(md.guid().as_str()));
    assert_eq!(root.attribute("description"), Some("A <sample> & \"test\" FMU"));
    assert_eq!(root.attribute("variableNamingConvention"), Some("structured"));
    assert_eq!(root.attribute("numberOfEventIndicators"), None);
    let child = |n: &str| root.children().find(|c| c.has_tag_name(n)).unwrap_or_else(|| panic!("{n}"));
    assert_eq!(top_level_elements(root), CO_SIMULATION_ELEMENTS);
    let cs = child("CoSimulation");
    assert_eq!(cs.attribute("modelIdentifier"), Some("sample"));
    assert_eq!(cs.attribute("canGetAndSetFMUstate"), Some("true"));
    assert_eq!(cs.attribute("providesDirectionalDerivative"), Some("false"));
    let de = child("DefaultExperiment");
    assert_eq!(de.attribute("stepSize"), Some("0.05"));
    assert_eq!(de.attribute("stopTime"), Some("5"));
    let nm = child("UnitDefinitions").children().find(|u| u.attribute("name") == Some("N.m")).unwrap();
    let bu = nm.children().find(|c| c.has_tag_name("BaseUnit")).unwrap();
    assert_eq!(
        (bu.attribute("kg"), bu.attribute("m"), bu.attribute("s"), bu.attribute("rad")),
        (Some("1"), Some("2"), Some("-2"), None)
    );
    let items: Vec<_> = child("TypeDefinitions")
        .descendants()
        .filter(|n| n.has_tag_name("Item"))
        .map(|n| (n.attribute("name").unwrap(), n.attribute("value").unwrap()))
        .collect();
    assert_eq!(items, [("off", "1"), ("on", "2")]);
    assert!(child("LogCategories").children().any(|c| c.attribute("name") == Some("logSolver")));
    let svs: Vec<_> = child("ModelVariables").children().filter(|c| c.has_tag_name("ScalarVariable")).collect();
    assert_eq!(svs.len(), md.variables.len());
    for (sv, v) in svs.iter().zip(&md.variables) {
        assert_eq!(sv.attribute("name"), Some(v.name.as_str()));
        assert_eq!(sv.attribute("valueReference"), Some(v.value_reference.to_string().as_str()));
    }
    let label = svs.iter().find(|s| s.attribute("name") == Some("label")).unwrap();
    assert_eq!(label.first_element_child().unwrap().attribute("start"), Some("a&b"));
    let mode = svs.iter().find(|s| s.attribute("name") == Some("mode")).unwrap().first_element_child().unwrap();
    assert_eq!(
        (mode.tag_name().name(), mode.attribute("declaredType"), mode.attribute("start")),
        ("Enumeration", Some("Mode"), Some("2"))
    );
    let x = svs.iter().find(|s| s.attribute("name") == Some("mrt.x")).unwrap();
    assert_eq!(x.attribute("initial"), Some("calculated"));
    let real = x.first_element_child().unwrap();
    assert_eq!(
        (real.attribute("start"), real.attribute("unit"), real.attribute("min")),
        (None, Some("m"), Some("-1000"))
    );
    let ms = child("ModelStructure");
    let idx = |n: &str| -> Vec<String> {
        ms.children()
            .find(|c| c.has_tag_name(n))
            .unwrap()
            .children()
            .filter(|c| c.is_element())
            .map(|c| c.attribute("index").unwrap().to_string())
            .collect()
    };
    // outputs: mrt.x (vr 6), solver.status (7), dmpc.cost (8): 1-based indices
    assert_eq!(idx("Outputs"), ["7", "8", "9"]);
    // plus the calculated parameter w[1] (vr 9)
    assert_eq!(idx("InitialUnknowns"), ["7", "8", "9", "10"]);
}

#[test]
fn xml_has_no_outputs_element_without_outputs() {
    let mut b = Builder::new("P", "p", "");
    b.parameter_real("k", 1.0, "", "", Variability::Fixed);
    let xml = b.build().to_xml();
    let doc = parse(&xml);
    assert!(!doc.descendants().any(|n| n.has_tag_name("Outputs") || n.has_tag_name("InitialUnknowns")));
    assert!(!doc.descendants().any(|n| n.has_tag_name("UnitDefinitions")));
}

#[test]
fn reals_round_trip_through_xml() {
    for v in [0.1, 1.0 / 3.0, 1e-9, -2.5e20, 123456.789, 0.0, 6.02214076e23, 1e-5, 9.999e15] {
        let mut b = Builder::new("P", "p", "");
        b.parameter_real("k", v, "", "", Variability::Fixed);
        let xml = b.build().to_xml();
        let doc = parse(&xml);
        let s = doc.descendants().find(|n| n.has_tag_name("Real")).unwrap().attribute("start").unwrap();
        assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
    }
}

#[test]
fn guid_is_deterministic_and_content_sensitive() {
    let a = sample();
    assert_eq!(a.guid(), sample().guid());
    assert_eq!(a.to_xml(), sample().to_xml());
    let g = a.guid();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    let mut changed = a.clone();
    changed.variables[0].description.push('!');
    assert_ne!(changed.guid(), g);
    let mut changed = a.clone();
    changed.default_experiment.step_size = 0.1;
    assert_ne!(changed.guid(), g);
    let mut changed = a.clone();
    if let Type::Real { start, .. } = &mut changed.variables[0].ty {
        *start = Some(2.6);
    }
    assert_ne!(changed.guid(), g);
}

#[test]
fn identity_is_the_producers() {
    let doc_of = |md: &ModelDescription| {
        let xml = md.to_xml();
        let doc = parse(&xml);
        let root = doc.root_element();
        ["author", "version", "generationTool"].map(|a| root.attribute(a).map(str::to_string))
    };
    let plain = sample();
    assert_eq!(doc_of(&plain), [None, None, Some(GENERATION_TOOL.to_string())]);
    let mut b = Builder::new("Sample", "sample", "");
    b.author("someone").version("2.1").generator("tool 1", DEFAULT_GUID_NAMESPACE);
    assert_eq!(doc_of(&b.build()), [Some("someone".into()), Some("2.1".into()), Some("tool 1".into())]);
    // the namespace changes the GUID, not the XML without it
    let mut other = plain.clone();
    other.guid_namespace = "urn:someone-else";
    assert_ne!(other.guid(), plain.guid());
    assert_eq!(other.write_xml(None), plain.write_xml(None));
}

#[test]
fn lookups() {
    let md = sample();
    assert_eq!(md.vr("mrt.x"), 6);
    assert_eq!(md.variable("tau2.FX").unwrap().base_type(), BaseType::Real);
    assert_eq!(md.variable("mode").unwrap().base_type(), BaseType::Integer);
    assert!(md.variable("nope").is_none());
}

#[test]
#[should_panic(expected = "no variable `nope`")]
fn vr_panics_with_the_name() {
    sample().vr("nope");
}

/// Applies `f` to a valid description and returns the validator's messages.
fn errors(f: impl FnOnce(&mut ModelDescription)) -> Vec<String> {
    let mut md = sample();
    assert_eq!(md.validate(), Ok(()));
    f(&mut md);
    md.validate().expect_err("validate should refuse")
}

fn var<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut Variable {
    md.variables.iter_mut().find(|v| v.name == name).unwrap()
}

fn assert_mentions(errs: &[String], what: &str) {
    assert!(errs.iter().any(|e| e.contains(what)), "expected `{what}` in {errs:?}");
}

#[test]
fn validate_catches_duplicate_names() {
    assert_mentions(&errors(|md| var(md, "n").name = "k".into()), "duplicate name");
}

#[test]
fn validate_catches_value_reference_not_index() {
    assert_mentions(&errors(|md| md.variables[2].value_reference = 7), "not its index");
    assert_mentions(&errors(|md| md.variables.swap(0, 1)), "not its index");
}

#[test]
fn validate_catches_illegal_combinations() {
    let illegal = [
        (Causality::Parameter, Variability::Continuous),
        (Causality::Parameter, Variability::Constant),
        (Causality::Input, Variability::Fixed),
        (Causality::Output, Variability::Tunable),
        (Causality::CalculatedParameter, Variability::Discrete),
        (Causality::Independent, Variability::Fixed),
    ];
    for (c, v) in illegal {
        assert_mentions(
            &errors(|md| {
                let x = var(md, "k");
                x.causality = c;
                x.variability = v;
            }),
            "illegal combination",
        );
    }
}

#[test]
fn validate_catches_illegal_initial() {
    assert_mentions(&errors(|md| var(md, "tau2.FX").initial = Some(Initial::Exact)), "not allowed");
    assert_mentions(&errors(|md| var(md, "k").initial = Some(Initial::Calculated)), "not allowed");
    assert_mentions(&errors(|md| var(md, "w[1]").initial = Some(Initial::Exact)), "not allowed");
}

#[test]
fn validate_catches_missing_and_forbidden_start() {
    let no_start = |md: &mut ModelDescription, n: &str| {
        if let Type::Real { start, .. } = &mut var(md, n).ty {
            *start = None;
        }
    };
    assert_mentions(&errors(|md| no_start(md, "tau2.FX")), "start value required");
    assert_mentions(&errors(|md| no_start(md, "k")), "start value required");
    assert_mentions(
        &errors(|md| {
            var(md, "mrt.x").initial = Some(Initial::Approx);
        }),
        "start value required",
    );
    assert_mentions(
        &errors(|md| {
            if let Type::Real { start, .. } = &mut var(md, "mrt.x").ty {
                *start = Some(1.0);
            }
        }),
        "start value not allowed",
    );
}

#[test]
fn validate_catches_undeclared_unit_and_enum() {
    assert_mentions(&errors(|md| md.units.retain(|u| u.name != "N")), "unit `N` not declared");
    assert_mentions(&errors(|md| md.enum_types.clear()), "type `Mode` not declared");
    assert_mentions(
        &errors(|md| {
            if let Type::Enumeration { start, .. } = &mut var(md, "mode").ty {
                *start = Some(9);
            }
        }),
        "not an item",
    );
}

#[test]
fn validate_catches_illegal_names() {
    for bad in ["1x", "tau2..FX", "x[0", "a b", "w[i]"] {
        assert_mentions(&errors(|md| var(md, "k").name = bad.into()), "structured name");
    }
}

#[test]
fn validate_catches_bad_values() {
    assert_mentions(
        &errors(|md| {
            if let Type::Real { start, .. } = &mut var(md, "k").ty {
                *start = Some(f64::NAN);
            }
        }),
        "non-finite",
    );
    assert_mentions(
        &errors(|md| {
            if let Type::Real { start, .. } = &mut var(md, "k").ty {
                *start = Some(f64::INFINITY);
            }
        }),
        "non-finite",
    );
    assert_mentions(
        &errors(|md| {
            if let Type::Real { start, min, .. } = &mut var(md, "k").ty {
                *start = Some(1.0);
                *min = Some(2.0);
            }
        }),
        "outside",
    );
    assert_mentions(&errors(|md| var(md, "n").variability = Variability::Continuous), "only Real");
    assert_mentions(&errors(|md| md.default_experiment.step_size = 0.0), "stepSize");
    assert_mentions(&errors(|md| md.model_identifier = "a-b"), "modelIdentifier");
}

#[test]
fn effective_initial_follows_the_standard_table() {
    let md = sample();
    let ei = |n: &str| md.variable(n).unwrap().effective_initial();
    assert_eq!(ei("k"), Some(Initial::Exact));
    assert_eq!(ei("tau2.FX"), None);
    assert_eq!(ei("mrt.x"), Some(Initial::Calculated));
    assert_eq!(ei("w[1]"), Some(Initial::Calculated));
}

#[test]
fn zz_dump_sample() {
    if let Ok(p) = std::env::var("DUMP_SAMPLE_XML") {
        std::fs::write(p, sample().to_xml()).unwrap();
    }
}
