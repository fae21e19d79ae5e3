//! The study API against the scenarios it is given: every command on every embedded example
//! answers (or refuses in words, never a panic), the job carries the frac-out check's warnings,
//! and a refusal keeps its location.

use edrill_study::{Error, Quiet, Study, WarningKind};

#[test]
fn every_quick_command_answers_on_every_example_with_finite_json() {
    for name in edrill_scenario::EXAMPLES.iter().map(|e| e.name) {
        let study = Study::example(name).unwrap();
        let mut outcomes: Vec<(&str, Result<serde_json::Value, Error>)> = vec![
            ("torque-drag", study.torque_drag().map(|r| json(&r))),
            ("plan", study.plan().map(|r| json(&r))),
            ("pullback", study.pullback().map(|r| json(&r))),
            ("frac-out", study.frac_out().map(|r| json(&r))),
            ("track", study.track(None).map(|r| json(&r.report))),
        ];
        if study.scenario().power.is_some() {
            let e = study
                .envelope(&[], &[], &mut Quiet)
                .map(|r| json(&r.report));
            outcomes.push(("envelope", e));
        }
        for (command, outcome) in outcomes {
            match outcome {
                // serde_json writes a NaN or an infinity as null: the report has none where a
                // number is expected, so every number it holds is finite.
                Ok(v) => assert!(all_finite(&v), "{name} {command}: {v}"),
                Err(e) => assert!(!e.to_string().is_empty(), "{name} {command}"),
            }
        }
    }
}

fn json<T: serde::Serialize>(v: &T) -> serde_json::Value {
    serde_json::to_value(v).expect("a report serialises")
}

fn all_finite(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(all_finite),
        serde_json::Value::Object(o) => o.values().all(all_finite),
        _ => true,
    }
}

#[test]
fn the_job_report_carries_the_frac_out_warnings_that_the_check_gives() {
    // The crossing's own frac-out check fails in the pilot (a tight annulus): the job's
    // report names it, as `edrill run` prints it, and as a frac-out warning.
    let study = Study::example("crossing").unwrap();
    let check = study.frac_out().unwrap();
    let failing: Vec<&str> = (check.result.phases.iter())
        .filter(|p| p.below_required)
        .map(|p| p.phase.as_str())
        .collect();
    assert!(!failing.is_empty(), "the crossing example fails its check");
    let job = study.run(&mut Quiet).unwrap();
    let frac: Vec<_> = (job.report.warnings.iter())
        .filter(|w| w.kind == WarningKind::FracOut)
        .collect();
    assert_eq!(frac.len(), failing.len());
    for (w, phase) in frac.iter().zip(&failing) {
        assert!(w.message.contains(phase), "{w} names {phase}");
    }
    // The reference job has no frac-out section: no such warning.
    let reference = Study::example("reference")
        .unwrap()
        .run(&mut Quiet)
        .unwrap();
    assert!(
        (reference.report.warnings.iter()).all(|w| w.kind != WarningKind::FracOut),
        "{:?}",
        reference.report.warnings
    );
}

#[test]
fn a_warning_serialises_as_its_sentence() {
    let study = Study::example("crossing").unwrap();
    let w = study.frac_out_warnings();
    let v = serde_json::to_value(&w).unwrap();
    assert_eq!(v[0].as_str(), Some(w[0].message.as_str()));
}

#[test]
fn a_refused_scenario_keeps_its_file_line_and_field() {
    let text = "name = \"x\"\n[rods]\nouter_diameter = \"73 kg\"\n";
    match Study::parse("x.toml", text, None) {
        Err(Error::Scenario(e)) => {
            assert_eq!(e.file, "x.toml");
            assert!(e.line > 0, "{e}");
            assert!(e.to_string().contains("x.toml:"), "{e}");
        }
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

#[test]
fn an_unknown_example_is_refused_with_the_list() {
    let e = Study::example("nope").unwrap_err().to_string();
    assert!(e.contains("reference") && e.contains("crossing"), "{e}");
}

#[test]
fn a_cancelled_job_stops_with_an_error() {
    let study = Study::example("reference").unwrap();
    let mut calls = 0;
    let stop = |_f: f64| {
        calls += 1;
        if calls > 3 {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    };
    let mut stop = stop;
    let e = study.run(&mut stop).unwrap_err();
    assert!(e.to_string().contains("cancel"), "{e}");
}

#[test]
fn a_string_shorter_than_one_rod_is_refused_by_the_torsion_study() {
    // A tool 1e-12 m in the hole gave natural frequencies above 10¹⁵ Hz; it is refused in words.
    let text = edrill_scenario::example("reaming-200m")
        .unwrap()
        .text
        .replace(
            "kind = \"pull\"",
            "kind = \"pull\"\ntool_position = \"1e-12 m\"",
        );
    assert!(text.contains("1e-12 m"));
    let study = Study::parse("short.toml", &text, None).unwrap();
    let e = study.torsion(&mut Quiet).unwrap_err().to_string();
    assert!(e.contains("at least one rod"), "{e}");
}
