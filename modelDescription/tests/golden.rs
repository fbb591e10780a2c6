//! Golden-file test: a small table rendered against `tests/golden/small.xml`, which was written by
//! hand from the FMI 2.0 standard's schema (element order, attribute names) and the importer pitfalls of `docs/interface.md`
//! (no xmlns:xsi, explicit `dependencies=""` on outputs); only the GUID is substituted.

use fmu_core::{
    Causality as C, DefaultExperiment, Initial as I, Kind, ModelDefinition, ModelInfo, Unit,
    Variability as V, Variable,
};
use model_description::{validate, ModelDescription, TableError};

#[allow(clippy::too_many_arguments)]
const fn v(
    name: &'static str,
    value_reference: u32,
    description: &'static str,
    causality: C,
    variability: V,
    initial: Option<I>,
    kind: Kind,
    dependencies: &'static [u32],
) -> Variable {
    Variable {
        name,
        value_reference,
        description,
        causality,
        variability,
        initial,
        kind,
        dependencies,
        derivative: None,
    }
}

static VARS: [Variable; 8] = [
    v(
        "beam.tipInertia",
        7,
        "J",
        C::Parameter,
        V::Fixed,
        Some(I::Exact),
        Kind::Real {
            start: Some(1.86e-4),
            unit: Some("kg.m2"),
            min: Some(0.0),
            max: None,
        },
        &[],
    ),
    v(
        "cart.acceleration",
        3,
        "",
        C::Input,
        V::Continuous,
        None,
        Kind::real(Some(0.0), None),
        &[],
    ),
    v(
        "base.force",
        4,
        "force",
        C::Output,
        V::Continuous,
        Some(I::Calculated),
        Kind::real(None, None),
        &[3],
    ),
    v(
        "beam.omega1",
        5,
        "",
        C::CalculatedParameter,
        V::Fixed,
        Some(I::Calculated),
        Kind::real(None, Some("rad/s")),
        &[],
    ),
    v(
        "beam.EI",
        6,
        "",
        C::Parameter,
        V::Fixed,
        Some(I::Exact),
        Kind::String {
            start: Some("0.29*(1+3*x)"),
        },
        &[],
    ),
    v(
        "tip.position",
        8,
        "",
        C::Output,
        V::Continuous,
        Some(I::Approx),
        Kind::real(Some(0.3), None),
        &[],
    ),
    v(
        "flag",
        9,
        "",
        C::Parameter,
        V::Tunable,
        Some(I::Exact),
        Kind::Boolean { start: Some(true) },
        &[],
    ),
    v(
        "model.modes",
        10,
        "",
        C::Parameter,
        V::Fixed,
        Some(I::Exact),
        Kind::Integer {
            start: Some(6),
            min: Some(1),
            max: None,
        },
        &[],
    ),
];

static UNITS: [Unit; 2] = [
    Unit::new("kg.m2", 1, 2, 0, 0),
    Unit::new("rad/s", 0, 0, -1, 1),
];

static DEF: ModelDefinition = ModelDefinition {
    info: ModelInfo {
        model_name: "Small",
        model_identifier: "Small",
        description: "A <small> & \"quoted\" table",
        author: "me",
        version: "1.2",
        generation_tool: "fmi2 (Rust)",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 4.0,
            step_size: 0.001,
        },
        can_handle_variable_communication_step_size: true,
        max_input_derivative_order: 1,
        max_output_derivative_order: 1,
        documentation_html: "",
    },
    units: &UNITS,
    variables: &VARS,
    arrays: &[],
};

#[test]
fn small_table_matches_the_golden_file() {
    let xml = ModelDescription::from_definition(&DEF)
        .unwrap()
        .to_xml()
        .unwrap();
    let golden = include_str!("golden/small.xml").replace("@GUID@", &DEF.guid());
    assert_eq!(xml, golden);
    assert!(!xml.contains("xmlns:xsi"));
    assert!(!xml.contains("canHandleMultipleSetPerTimeInstant"));
}

#[test]
fn inconsistent_tables_are_refused() {
    let check = |vars: Vec<Variable>, units: &'static [Unit]| {
        let vars: &'static [Variable] = Box::leak(vars.into_boxed_slice());
        validate(&ModelDefinition {
            variables: vars,
            units,
            ..DEF
        })
    };
    let mut dup = VARS.to_vec();
    dup[1].value_reference = 7;
    assert!(matches!(
        check(dup, &UNITS),
        Err(TableError::DuplicateValueReference { vr: 7, .. })
    ));
    assert_eq!(
        check(VARS.to_vec(), &[]),
        Err(TableError::UndeclaredUnit {
            name: "beam.tipInertia",
            unit: "kg.m2"
        })
    );
    let mut nostart = VARS.to_vec();
    nostart[1].kind = Kind::real(None, None);
    assert_eq!(
        check(nostart, &UNITS),
        Err(TableError::MissingStart("cart.acceleration"))
    );
    let mut calcstart = VARS.to_vec();
    calcstart[3].kind = Kind::real(Some(1.0), Some("rad/s"));
    assert_eq!(
        check(calcstart, &UNITS),
        Err(TableError::UnexpectedStart("beam.omega1"))
    );
    let mut baddep = VARS.to_vec();
    baddep[2].dependencies = &[7];
    assert_eq!(
        check(baddep, &UNITS),
        Err(TableError::UnknownDependency { vr: 7 })
    );
    let mut dupname = VARS.to_vec();
    dupname[7].name = "flag";
    assert_eq!(
        check(dupname, &UNITS),
        Err(TableError::DuplicateName("flag"))
    );
}

#[test]
fn decay_reference_model_renders() {
    let md = ModelDescription::from_definition(&decay_model::DEFINITION).unwrap();
    let outputs: Vec<usize> = md.model_structure.outputs.iter().map(|u| u.index).collect();
    // Decay's outputs are x, rate, steps, positive at XML indices 8 to 11 (after the six
    // parameters and the input u, index 7, on which rate depends).
    assert_eq!(outputs, vec![8, 9, 10, 11]);
    assert_eq!(md.model_structure.outputs[1].dependencies, Some(vec![7]));
    let iu: Vec<usize> = md
        .model_structure
        .initial_unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    assert_eq!(iu, vec![8, 9, 10, 11, 12]);
    let xml = md.to_xml().unwrap();
    assert!(xml.contains(r#"<String start="decay"/>"#));
    assert!(xml.contains(&format!("guid=\"{}\"", decay_model::DEFINITION.guid())));
}
