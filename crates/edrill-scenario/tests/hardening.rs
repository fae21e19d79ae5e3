//! Hardening (issue 16): each input the mutation fuzz found accepted by `check` and then
//! panicking, running away or giving NaN is now refused at its field, with the bound.

use edrill_scenario::{ScenarioError, example, parse_str};

/// The embedded example `name` with `from` replaced by `to` (which must occur).
fn mutated(name: &str, from: &str, to: &str) -> String {
    let text = example(name).expect("embedded").text;
    assert!(text.contains(from), "{name} has no {from:?}");
    text.replacen(from, to, 1)
}

/// The refusal of the mutated example: located, at `field`, its message containing `message`.
fn refused(name: &str, from: &str, to: &str, field: &str, message: &str) -> ScenarioError {
    let text = mutated(name, from, to);
    let e = parse_str(name, &text, None).expect_err("refused");
    assert_eq!(e.field, field, "{e}");
    assert!(e.line > 0, "{e}");
    assert!(e.message.contains(message), "{e}");
    e
}

#[test]
fn a_damping_ratio_of_1e300_is_refused_with_its_bound() {
    refused(
        "reaming-200m",
        "damping_ratio = 0.05",
        "damping_ratio = 1e300",
        "torsion.damping_ratio",
        "at most 10",
    );
}

#[test]
fn torsion_elements_over_the_budget_are_refused() {
    refused(
        "reaming-200m",
        "elements = 5",
        "elements = 100000",
        "torsion.elements",
        "at most 200",
    );
}

#[test]
fn a_bore_step_of_a_micrometre_is_refused_with_the_stations_it_needs() {
    let e = refused(
        "reference",
        "step = \"1 m\"",
        "step = \"1e-6 m\"",
        "bore.step",
        "torque & drag stations, more than the budget of 200000",
    );
    assert!(e.message.contains("raise bore.step"), "{e}");
}

#[test]
fn a_rod_of_a_millimetre_is_refused() {
    refused(
        "reference",
        "length = \"3 m\"",
        "length = \"0.001 m\"",
        "rods.length",
        "from 0.5 to 20 m",
    );
}

#[test]
fn a_millisecond_control_step_is_refused_with_the_steps_it_needs() {
    refused(
        "reference",
        "control_step = \"1 s\"",
        "control_step = \"1e-3 s\"",
        "job.control_step",
        "controller steps of 0.001 s, more than the budget",
    );
}

#[test]
fn a_pilot_advance_too_slow_or_too_fast_is_refused() {
    // Too slow: the job would never end; refused by the job's step budget.
    refused(
        "reference",
        "advance = \"0.9 m/min\"",
        "advance = \"1e-6 m/min\"",
        "job.control_step",
        "more than the budget",
    );
    refused(
        "reference",
        "advance = \"0.9 m/min\"",
        "advance = \"1e6 m/min\"",
        "job.pilot.advance",
        "at most 60 m/min",
    );
    refused(
        "reaming-200m",
        "advance = \"0.45 m/min\"",
        "advance = \"1e6 m/min\"",
        "operation.advance",
        "at most 60 m/min",
    );
}

#[test]
fn a_bore_of_1e300_m_is_refused() {
    refused(
        "survey",
        "[170, -10, 2]",
        "[1e300, -10, 2]",
        "bore",
        "longer than the 20000 m",
    );
    refused(
        "sections-3d",
        "{ straight = \"15 m\" }",
        "{ straight = \"1e300 m\" }",
        "bore",
        "longer than the 20000 m",
    );
}

#[test]
fn a_nanosecond_output_interval_is_refused_with_the_samples_it_needs() {
    let e = refused(
        "reaming-200m",
        "output_interval = \"0.05 s\"",
        "output_interval = \"1e-9 s\"",
        "torsion.output_interval",
        "samples, more than the budget of 1000000",
    );
    assert!(e.message.contains("raise torsion.output_interval"), "{e}");
}

#[test]
fn a_rod_diameter_of_1e150_mm_is_refused() {
    refused(
        "reference",
        "outer_diameter = \"73 mm\"",
        "outer_diameter = \"1e150 mm\"",
        "rods.outer_diameter",
        "at most 500 mm",
    );
}

#[test]
fn what_torsion_would_refuse_is_refused_by_check() {
    // "nominal advance must be positive, got 0": a pull in a soil with no advance.
    refused(
        "reaming-200m",
        "advance = \"0.45 m/min\"",
        "advance = \"0 m/min\"",
        "operation.advance",
        "needs an advance above zero",
    );
    // "buoyed weight must not be negative": a string that would float is refused at its
    // field (here the fluid as dense as the rods).
    refused(
        "reaming-200m",
        "density = \"1100 kg/m3\"",
        "density = \"7850 kg/m3\"",
        "fluid.density",
        "the string would float",
    );
}

#[test]
fn an_envelope_string_longer_than_the_bore_is_refused() {
    // "string length 300 m lies outside the bore path".
    refused(
        "reference",
        "lengths = [\"0 m\", \"200 m\"]",
        "lengths = [\"0 m\", \"300 m\"]",
        "envelope.lengths[1]",
        "beyond the end of the bore",
    );
}

#[test]
fn a_huge_file_is_refused_before_it_is_read_whole() {
    let zero = std::path::Path::new("/dev/zero");
    if !zero.exists() {
        eprintln!("no /dev/zero here: skipped");
        return;
    }
    let e = edrill_scenario::load(zero).expect_err("refused");
    assert!(e.message.contains("larger than 16 MiB"), "{e}");
}

#[test]
fn a_file_with_a_non_utf8_byte_is_refused_at_its_line() {
    let dir = std::env::temp_dir().join(format!("edrill-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    let mut bytes = example("reference").unwrap().text.as_bytes().to_vec();
    let third_line = bytes
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .nth(1)
        .unwrap()
        .0;
    bytes.insert(third_line + 3, 0xff);
    std::fs::write(&path, bytes).unwrap();
    let e = edrill_scenario::load(&path).expect_err("refused");
    assert_eq!((e.line, e.column), (3, 3), "{e}");
    assert!(e.message.contains("not UTF-8"), "{e}");
}

#[test]
fn the_job_step_estimate_is_close_to_the_steps_the_reference_job_takes() {
    // Within 5 % of the fixed stepping's count, and above the adaptive one's.
    let e = example("reference").unwrap();
    let s = parse_str(e.name, e.text, None).unwrap();
    let job = s.job().unwrap();
    let fixed = edrill::mission::Job {
        stepping: edrill::mission::Stepping::Fixed,
        ..job.clone()
    };
    let steps = fixed.simulate(None).unwrap().samples.len() as f64;
    let estimate = edrill_scenario::limits::estimated_job_steps(&job);
    assert!(
        (estimate - steps).abs() < 0.05 * steps,
        "estimate {estimate}, steps {steps}"
    );
    let adaptive = job.simulate(None).unwrap().samples.len() as f64;
    assert!(
        adaptive < estimate,
        "adaptive {adaptive}, estimate {estimate}"
    );
}

#[test]
fn a_pass_that_cuts_without_turning_is_refused_by_check() {
    // Found by the mutation test: "-0 rpm" passed as "zero or positive", then the job refused.
    for speed in ["0 rpm", "-0 rpm"] {
        refused(
            "reference",
            "rotary_speed = \"100 rpm\"",
            &format!("rotary_speed = \"{speed}\""),
            "job.pilot.rotary_speed",
            "a pass that cuts needs the tool to turn",
        );
    }
}

#[test]
fn a_duplicate_key_or_table_is_refused_with_its_name() {
    let e = refused(
        "reference",
        "length = \"3 m\"\n",
        "length = \"3 m\"\nlength = \"3 m\"\n",
        "rods.length",
        "duplicate key `length`",
    );
    assert!(e.line > 1, "{e}");
    refused(
        "reference",
        "[fluid]\n",
        "[fluid]\n[fluid]\n",
        "fluid",
        "duplicate table `[fluid]`",
    );
}

#[test]
fn a_bad_value_before_any_table_names_its_key() {
    let text = example("reference").unwrap().text;
    let first = text.lines().find(|l| l.starts_with("name = ")).unwrap();
    let e = parse_str("t", &text.replacen(first, "name = true", 1), None).expect_err("refused");
    assert_eq!(e.field, "name", "{e}");
}

#[test]
fn survey_stations_a_hair_apart_with_the_inclination_reversed_are_refused() {
    // Once a "radius 0.0 m" warning, then 1.5e14 N/m of normal force.
    refused(
        "survey",
        "[170, -10, 2]",
        "[150.0000000001, 6, 2]",
        "bore",
        "tighter than the 1 m any drill rod allows",
    );
}

#[test]
fn a_survey_file_that_never_ends_is_refused() {
    if !std::path::Path::new("/dev/zero").exists() {
        eprintln!("no /dev/zero here: skipped");
        return;
    }
    let text = example("survey").unwrap().text;
    let start = text.find("\nsurvey = {").unwrap() + 1;
    let end = start + text[start..].find("] }").unwrap() + 3;
    let text = format!(
        "{}survey = {{ file = \"/dev/zero\" }}{}",
        &text[..start],
        &text[end..]
    );
    let e = parse_str("t", &text, None).expect_err("refused");
    assert_eq!(e.field, "bore.survey.file", "{e}");
    assert!(e.message.contains("larger than 16 MiB"), "{e}");
}

#[test]
fn a_rotary_speed_of_1e20_rpm_is_refused() {
    // Found by the mutation test: accepted, then the torsion solver never finished.
    refused(
        "blockage",
        "rotary_speed = \"80 rpm\"",
        "rotary_speed = \"1e20 rpm\"",
        "operation.rotary_speed",
        "at most 1000 rpm",
    );
    refused(
        "reference",
        "rotary_speed = \"100 rpm\"",
        "rotary_speed = \"1e20 rpm\"",
        "job.pilot.rotary_speed",
        "at most 1000 rpm",
    );
}

#[test]
fn a_pilot_hole_narrower_than_the_rods_is_refused_when_mud_fills_it() {
    // Found by the mutation test: "annular gap must be positive" from `edrill torsion`.
    refused(
        "reaming-200m",
        "pilot_diameter = \"80 mm\"",
        "pilot_diameter = \"1e-300 mm\"",
        "torsion.pilot_diameter",
        "must be wider than the rods",
    );
}

#[test]
fn a_torsion_run_of_no_duration_is_refused() {
    // Found by the mutation test: "1e-300 s" passed check, then the solver failed at t = 0.
    refused(
        "reaming-200m",
        "duration = \"60 s\"",
        "duration = \"1e-300 s\"",
        "torsion.duration",
        "from 0.01 to 3600 s",
    );
}

#[test]
fn a_tool_efficiency_of_1e_300_is_refused_with_its_bound() {
    // Found by the mutation test at 4000 cases: it passed `check`, then the torsion solver
    // failed ("too many nonlinear solver failures").
    refused(
        "reaming-200m",
        "efficiency = 0.35",
        "efficiency = 1e-300",
        "torsion.efficiency",
        "lowest tool efficiency",
    );
    refused(
        "reference",
        "efficiency = 0.35",
        "efficiency = 0.001",
        "tool.efficiency",
        "lowest tool efficiency",
    );
}
