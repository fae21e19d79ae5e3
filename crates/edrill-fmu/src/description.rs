//! The model description (`modelDescription.xml`, [FMI 2.0] section 2.2) of an FMU made from a
//! scenario: the variables of [`crate::variables::VARIABLES`] with the scenario's start values,
//! their units, and the model structure (every output depends on every input).

use crate::GUID;
use crate::instance::start_values;
use crate::variables::{Causality, Kind, VARIABLES};
use edrill::torsion::ReamingCase;
use std::fmt::Write;

/// The model identifier: the shared library is `binaries/linux64/edrill_fmu.so`.
pub const MODEL_IDENTIFIER: &str = "edrill_fmu";

/// The units, as SI base-unit exponents (kg, m, s, rad).
const UNITS: &[(&str, &str)] = &[
    ("m", r#"m="1""#),
    ("m/s", r#"m="1" s="-1""#),
    ("rad", r#"rad="1""#),
    ("rad/s", r#"s="-1" rad="1""#),
    ("N", r#"kg="1" m="1" s="-2""#),
    ("N.m", r#"kg="1" m="2" s="-2""#),
    ("W", r#"kg="1" m="2" s="-3""#),
    ("Pa", r#"kg="1" m="-1" s="-2""#),
    ("kg", r#"kg="1""#),
    ("kg.m2", r#"kg="1" m="2""#),
];

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `modelDescription.xml` for `case`, the reaming case of the scenario `name`.
pub fn model_description(name: &str, case: &ReamingCase) -> String {
    let starts = start_values(case);
    let mut xml = String::new();
    let _ = writeln!(xml, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        xml,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{GUID}" description="{}" generationTool="edrill {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        escape(name),
        escape(&format!(
            "The torsional and axial string of edrill torsion for the scenario {name}"
        )),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        xml,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    );
    xml.push_str("  <UnitDefinitions>\n");
    for (unit, base) in UNITS {
        let _ = writeln!(xml, r#"    <Unit name="{unit}"><BaseUnit {base}/></Unit>"#);
    }
    xml.push_str("  </UnitDefinitions>\n");
    xml.push_str(
        "  <LogCategories>\n    <Category name=\"logStatusError\" description=\"Refused calls and failed steps\"/>\n  </LogCategories>\n",
    );
    let _ = writeln!(
        xml,
        r#"  <DefaultExperiment startTime="0" stopTime="{}" stepSize="{}"/>"#,
        case.duration, case.output_interval
    );
    xml.push_str("  <ModelVariables>\n");
    let mut outputs = Vec::new();
    for (index, v) in VARIABLES.iter().enumerate() {
        let (causality, variability, initial) = match (v.causality, v.kind) {
            (Causality::Parameter, _) => ("parameter", "fixed", Some("exact")),
            (Causality::Input, _) => ("input", "continuous", None),
            (Causality::Output, Kind::Real) => ("output", "continuous", None),
            (Causality::Output, Kind::Integer) => ("output", "discrete", None),
        };
        if v.causality == Causality::Output {
            outputs.push(index + 1);
        }
        let _ = write!(
            xml,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{causality}" variability="{variability}""#,
            v.name,
            v.reference,
            escape(v.description)
        );
        if let Some(initial) = initial {
            let _ = write!(xml, r#" initial="{initial}""#);
        }
        xml.push('>');
        let start = starts.iter().find(|(s, _)| s.name == v.name).map(|s| s.1);
        let kind = match v.kind {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
        };
        let _ = write!(xml, "<{kind}");
        if let Some(unit) = v.unit {
            let _ = write!(xml, r#" unit="{unit}""#);
        }
        let number = |x: f64| match v.kind {
            Kind::Real => format!("{x:?}"),
            Kind::Integer => format!("{}", x as i64),
        };
        if let Some(m) = v.min {
            let _ = write!(xml, r#" min="{}""#, number(m));
        }
        if let Some(m) = v.max {
            let _ = write!(xml, r#" max="{}""#, number(m));
        }
        if let Some(s) = start {
            let _ = write!(xml, r#" start="{}""#, number(s));
        }
        xml.push_str("/></ScalarVariable>\n");
    }
    xml.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    for i in &outputs {
        let _ = writeln!(xml, r#"      <Unknown index="{i}"/>"#);
    }
    xml.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in &outputs {
        let _ = writeln!(xml, r#"      <Unknown index="{i}"/>"#);
    }
    xml.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    xml
}
