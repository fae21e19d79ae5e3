use super::*;
use edrill::mission::Phase;

fn sweep(text: &str) -> R<Sweep> {
    parse("sweep.toml", text, None)
}

fn refused(text: &str) -> ScenarioError {
    sweep(text).expect_err("refused")
}

/// The first reaming pass's advance of a case's job, m/min.
fn ream_advance(s: &Scenario) -> f64 {
    let job = s.job().unwrap();
    job.phases
        .iter()
        .find_map(|p| match p {
            Phase::Drilling(pass) if pass.kind == edrill::mission::state::PhaseKind::Reaming => {
                Some(pass.advance * 60.0)
            }
            _ => None,
        })
        .unwrap()
}

const GRID: &str = r#"
scenario = "reference"

[[parameter]]
path = "battery.pack"
unit = "kWh"
values = [150, 250]

[[parameter]]
path = "job.reaming[0].advance"
values = ["0.3 m/min", "0.35 m/min", "0.4 m/min"]
"#;

#[test]
fn a_grid_gives_every_combination_first_parameter_slowest_and_sets_each_path() {
    let s = sweep(GRID).unwrap();
    assert_eq!(s.cases.len(), 6);
    assert_eq!(s.parameters[0].line, 7);
    assert_eq!(s.parameters[1].value_unit().as_deref(), Some("m/min"));
    let expected = [
        (150.0, 0.3),
        (150.0, 0.35),
        (150.0, 0.4),
        (250.0, 0.3),
        (250.0, 0.35),
        (250.0, 0.4),
    ];
    for (case, (pack, advance)) in s.cases.iter().zip(expected) {
        let scenario = s.scenario(case).unwrap();
        // Tolerance 1e-12 relative: a value set is the value read back.
        assert!((scenario.battery.pack.nominal_energy / 3.6e6 - pack).abs() < 1e-9);
        assert!((ream_advance(&scenario) - advance).abs() < 1e-12);
        assert_eq!(s.parameters[1].cell(&case.values[1]), Cell::Number(advance));
        assert_eq!(s.parameters[0].cell(&case.values[0]), Cell::Number(pack));
    }
}

#[test]
fn a_latin_hypercube_is_reproducible_and_writes_numbers_in_the_unit() {
    let text = r#"
scenario = "reference"
sampling = "latin-hypercube"
cases = 40
seed = 7
[[parameter]]
path = "soil.specific_energy"
unit = "kWh/m3"
lognormal = { mean = 10, sd = 3, min = 2 }
[[parameter]]
path = "friction.mu"
uniform = { min = 0.2, max = 0.4 }
"#;
    let a = sweep(text).unwrap();
    assert_eq!(a.cases, sweep(text).unwrap().cases);
    assert_ne!(
        a.cases,
        sweep(&text.replace("seed = 7", "seed = 8")).unwrap().cases
    );
    let mut strata = vec![0; 40];
    for case in &a.cases {
        let Cell::Number(mu) = a.parameters[1].cell(&case.values[1]) else {
            panic!()
        };
        strata[((mu - 0.2) / 0.2 * 40.0) as usize] += 1;
        let Cell::Number(se) = a.parameters[0].cell(&case.values[0]) else {
            panic!()
        };
        assert!(se >= 2.0);
        // The scenario reads the value written (1e-9 relative).
        let s = a.scenario(case).unwrap();
        let soil = s.soil.as_ref().unwrap();
        assert!((soil.specific_energy / 3.6e6 - se).abs() < 1e-9 * se);
    }
    assert!(strata.iter().all(|&n| n == 1), "{strata:?}");
}

#[test]
fn a_bad_value_in_a_case_names_the_sweep_line_the_case_and_the_field() {
    let text = r#"
scenario = "reference"
[[parameter]]
path = "battery.pack"
values = ["200 kWh"]
[[parameter]]
path = "friction.mu"
values = [0.3, -0.5]
"#;
    let s = sweep(text).unwrap();
    assert!(s.scenario(&s.cases[0]).is_ok());
    let e = s.scenario(&s.cases[1]).unwrap_err();
    assert_eq!(
        (e.file.as_str(), e.line, e.field.as_str()),
        ("sweep.toml", 8, "friction.mu")
    );
    assert!(
        e.message.contains("case 2") && e.message.contains("friction.mu = -0.5"),
        "{e}"
    );
}

#[test]
fn bad_sweep_files_are_refused_at_their_line_and_field() {
    let cases: [(&str, usize, &str, &str); 11] = [
        (
            "scenario = \"nowhere.toml\"\n[[parameter]]\npath = \"friction.mu\"\nvalues = [0.3]\n",
            1,
            "scenario",
            "neither an embedded example",
        ),
        (
            "scenario = \"reference\"\n[[parameter]]\npath = \"friction..mu\"\nvalues = [0.3]\n",
            3,
            "parameter.path",
            "not a scenario path",
        ),
        (
            "scenario = \"reference\"\n[[parameter]]\npath = \"friction.mu\"\nvalues = [0.3]\nrange = { from = 0.1, to = 0.2, steps = 2 }\n",
            5,
            "parameter.range",
            "both values and range",
        ),
        (
            "scenario = \"reference\"\n[[parameter]]\npath = \"friction.mu\"\nuniform = { min = 0.1, max = 0.2 }\n",
            4,
            "parameter.uniform",
            "a grid takes values or a range",
        ),
        (
            "scenario = \"reference\"\nsampling = \"random\"\ncases = 5\n[[parameter]]\npath = \"friction.mu\"\nrange = { from = 0.1, to = 0.2, steps = 3 }\n",
            6,
            "parameter.range",
            "a range is a grid's levels",
        ),
        (
            "scenario = \"reference\"\nsampling = \"random\"\n[[parameter]]\npath = \"friction.mu\"\nuniform = { min = 0.1, max = 0.2 }\n",
            2,
            "cases",
            "need `cases = N`",
        ),
        (
            "scenario = \"reference\"\nsampling = \"sobol\"\n",
            2,
            "sampling",
            "expected grid, random or latin-hypercube",
        ),
        (
            "scenario = \"reference\"\nsampling = \"random\"\ncases = 5\n[[parameter]]\npath = \"friction.mu\"\nnormal = { mean = 0.3, sd = 0 }\n",
            6,
            "parameter.normal",
            "sd must be positive",
        ),
        (
            "scenario = \"reference\"\n[[parameter]]\npath = \"job.reaming[3].advance\"\nvalues = [\"0.3 m/min\"]\n",
            4,
            "job.reaming[3].advance",
            "has 1 element(s)",
        ),
        (
            "scenario = \"reference\"\n[[parameter]]\npath = \"friction.mu\"\nvalues = [0.3]\n[[parameter]]\npath = \"friction.mu\"\nvalues = [0.4]\n",
            6,
            "parameter.path",
            "varied twice",
        ),
        (
            "scenario = \"reference\"\n[[parameter]]\npath = \"friction.mu\"\nvalue = [0.3]\n",
            4,
            "parameter.value",
            "unknown key",
        ),
    ];
    for (text, line, field, message) in cases {
        let e = refused(text);
        assert_eq!((e.line, e.field.as_str()), (line, field), "{text}\n{e}");
        assert!(e.message.contains(message), "{text}\n{e}");
    }
}

#[test]
fn the_base_may_be_a_file_beside_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let base = crate::example("reference").unwrap().text;
    std::fs::write(dir.path().join("job.toml"), base).unwrap();
    let text = "scenario = \"job.toml\"\n[[parameter]]\npath = \"friction.mu\"\nrange = { from = 0.2, to = 0.4, steps = 3 }\n";
    let s = parse("sweep.toml", text, Some(dir.path())).unwrap();
    assert_eq!(s.cases.len(), 3);
    let mu: Vec<_> = s
        .cases
        .iter()
        .map(|c| s.parameters[0].cell(&c.values[0]))
        .collect();
    assert_eq!(
        mu,
        vec![
            Cell::Number(0.2),
            Cell::Number(0.30000000000000004),
            Cell::Number(0.4)
        ]
    );
    assert!(s.scenario(&s.cases[2]).is_ok());
    assert!(s.base_name.ends_with("job.toml"));
}

#[test]
fn a_star_sets_every_element_of_an_array_and_refuses_an_empty_one() {
    let mut t: toml::Table =
        toml::from_str("reaming = [{ advance = 1 }, { advance = 2 }]\nnone = []\n").unwrap();
    set(
        &mut t,
        &segments("reaming[*].advance").unwrap(),
        Value::Integer(7),
    )
    .unwrap();
    let back: Vec<i64> = (t["reaming"].as_array().unwrap().iter())
        .map(|r| r["advance"].as_integer().unwrap())
        .collect();
    assert_eq!(back, [7, 7]);
    let e = set(
        &mut t,
        &segments("none[*].advance").unwrap(),
        Value::Integer(1),
    )
    .unwrap_err();
    assert!(e.contains("`none` has no element"), "{e}");
    assert_eq!(
        segments("a[*]"),
        Some(vec![Segment::Key("a".into()), Segment::Each])
    );
    assert_eq!(segments("a[x]"), None);
}
