//! The binary end to end: exit codes, JSON keys, files written.

mod common;
use common::*;

#[test]
fn default_job_runs_without_arguments() {
    let out = edrill(&[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out.stdout.is_empty());
}

#[test]
fn torque_drag_json_has_the_documented_keys() {
    let v = json(&["torque-drag", "--json"]);
    for key in [
        "rig_axial_force_n",
        "rig_torque_nm",
        "friction_power_mast_w",
        "friction_power_rotary_w",
    ] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}");
    }
    let stations = v["stations"].as_array().expect("stations");
    assert!(stations.len() > 100);
    for key in ["s_m", "axial_force_n", "torque_nm", "normal_force_n_per_m"] {
        assert!(stations[0][key].as_f64().is_some(), "{key}");
    }
    // Pulling out: the rig carries at least the tool's pull.
    assert!(v["rig_axial_force_n"].as_f64().unwrap() > 20e3);
}

#[test]
fn every_example_checks_and_bad_files_exit_2_with_location() {
    let dir = std::env::temp_dir().join(format!("edrill-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let list = String::from_utf8(edrill(&["example"]).stdout).unwrap();
    for name in ["reference", "pilot", "sections-3d", "survey"] {
        assert!(list.contains(name));
        let text = edrill(&["example", name]).stdout;
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, &text).unwrap();
        let out = edrill(&["check", path.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let bad = dir.join("bad.toml");
    let text = String::from_utf8(edrill(&["example", "reference"]).stdout).unwrap();
    std::fs::write(&bad, text.replace("\"80 rpm\"", "\"80 bar\"")).unwrap();
    let out = edrill(&["check", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml:") && err.contains("operation.rotary_speed"),
        "{err}"
    );
    assert!(err.contains("expected a rotary speed"), "{err}");
    // A failing verdict exits with 1, prints the verdict and every failure with its change,
    // and its JSON is whole.
    let tight = dir.join("tight.toml");
    let text = String::from_utf8(edrill(&["example", "crossing"]).stdout).unwrap();
    let text = text
        .replace(
            r#"pilot = { diameter = "114 mm""#,
            r#"pilot = { diameter = "80 mm""#,
        )
        .replace(r#"exit_zone = "20 m""#, "");
    std::fs::write(&tight, text).unwrap();
    let out = edrill(&["check", tight.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("verdict: FAIL"), "{said}");
    assert!(said.contains("FAIL  frac-out   pilot 80 mm"), "{said}");
    assert!(said.contains("change: a narrow annulus"), "{said}");
    for command in ["check", "frac-out"] {
        let out = edrill(&[command, tight.to_str().unwrap(), "--json"]);
        assert_eq!(out.status.code(), Some(1), "{command}");
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["verdict"], "fail", "{command}");
    }
    // A passing one exits with 0 and says so.
    let out = edrill(&["plan", tight.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).ends_with("verdict: PASS\n"));
}

#[test]
fn csv_and_svg_are_written() {
    let (table, plot) = csv_and_svg("td", &["torque-drag"]);
    assert!(table.starts_with("s_m,axial_force_n,torque_nm,normal_force_n_per_m"));
    assert!(plot.contains("<svg"));
}

#[test]
fn run_json_has_the_documented_keys_and_phases_add_up() {
    let v = json(&["run", "--json"]);
    for key in ["duration_h", "energy_kwh", "mean_power_kw", "peak_power_kw"] {
        assert!(
            v[key].as_f64().is_some_and(|x| x.is_finite() && x > 0.0),
            "{key}"
        );
    }
    let phases = v["phases"].as_array().expect("phases");
    let names: Vec<&str> = phases.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "installation",
            "pilot-bore",
            "tool-change",
            "reaming",
            "trip-in",
            "tool-change",
            "pullback",
            "uninstall"
        ]
    );
    let sum: f64 = phases
        .iter()
        .map(|p| p["energy_kwh"].as_f64().unwrap())
        .sum();
    assert!((sum - v["energy_kwh"].as_f64().unwrap()).abs() < 1e-9 * sum);
    for p in phases {
        for key in ["duration_h", "energy_kwh", "mean_power_kw", "peak_power_kw"] {
            assert!(p[key].as_f64().is_some(), "{key}");
        }
    }
}

#[test]
fn run_writes_its_outputs() {
    let dir = std::env::temp_dir().join(format!("edrill-run-{}", std::process::id()));
    let out = edrill(&["run", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["power.csv", "phases.csv", "power.svg", "mast.svg"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let header = std::fs::read_to_string(dir.join("power.csv")).unwrap();
    assert!(header.starts_with("t_s,phase,activity,tool_position_m,mast_position_m"));
}

#[test]
fn every_command_s_help_has_an_example_that_names_the_command() {
    let commands = [
        "check",
        "example",
        "run",
        "torque-drag",
        "track",
        "envelope",
        "battery",
        "compare",
        "torsion",
        "fmu",
        "plan",
        "pullback",
        "sweep",
        "optimize",
        "frac-out",
        "calibrate",
        "calibrations",
        "report",
        "schema",
        "serve",
        "design",
        "new",
    ];
    for command in commands {
        let out = common::edrill(&[command, "--help"]);
        assert!(out.status.success(), "{command} --help");
        let help = String::from_utf8_lossy(&out.stdout);
        let examples = help
            .split_once("Examples:")
            .unwrap_or_else(|| panic!("{command} --help has no example:\n{help}"))
            .1;
        assert!(
            examples.contains(&format!("edrill {command}"))
                || (command == "run" && examples.contains("edrill\n")),
            "{command}: {examples}"
        );
    }
}

#[test]
fn the_schemas_in_docs_are_the_binarys() {
    // docs/schema holds `edrill schema --out`'s files: a report type that changes without
    // `edrill schema --out docs/schema` fails here (scripts/check_schemas.py checks the real
    // outputs against them).
    let docs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/schema");
    let dir = std::env::temp_dir().join(format!("edrill-schema-{}", std::process::id()));
    let out = common::edrill(&["schema", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let listed = String::from_utf8_lossy(&common::edrill(&["schema"]).stdout).to_string();
    for command in listed.lines() {
        let name = format!("{command}.schema.json");
        let made = std::fs::read_to_string(dir.join(&name)).unwrap();
        let kept = std::fs::read_to_string(docs.join(&name))
            .unwrap_or_else(|e| panic!("docs/schema/{name}: {e}"));
        assert_eq!(
            made, kept,
            "docs/schema/{name} is stale: edrill schema --out docs/schema"
        );
    }
    let unknown = common::edrill(&["schema", "nope"]);
    assert!(!unknown.status.success());
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("frac-out"));
}

#[test]
fn a_contractor_goes_from_an_empty_folder_to_a_checked_crossing_and_its_report() {
    let dir = std::env::temp_dir().join(format!("edrill-new-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let road = dir.join("road.toml");
    let road_arg = road.to_str().unwrap();
    let new = [
        "new",
        "--length",
        "150 m",
        "--depth",
        "4 m",
        "--pipe",
        "PE4710 160 SDR11",
        "--soil",
        "stiff-clay",
        "--quiet",
        "--out",
        road_arg,
    ];
    let out = edrill(&new);
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        said.contains("wrote ") && said.contains("verdict: PASS WITH WARNINGS"),
        "{said}"
    );
    assert!(
        said.contains("pilot 121 mm, reams 203 mm, 254 mm, bend radius 90 m"),
        "{said}"
    );
    // The file is there and its own check, job and report agree.
    let check = edrill(&["check", road_arg, "--quiet"]);
    assert!(check.status.success());
    assert!(String::from_utf8_lossy(&check.stdout).contains("verdict: PASS WITH WARNINGS"));
    let run = edrill(&["run", road_arg, "--quiet"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let html = dir.join("road.html");
    let report = edrill(&[
        "report",
        road_arg,
        "--quiet",
        "--out",
        html.to_str().unwrap(),
    ]);
    assert!(
        report.status.success(),
        "{}",
        String::from_utf8_lossy(&report.stderr)
    );
    // A second `new` over the file is refused, and the file is left as it was.
    let before = std::fs::read_to_string(&road).unwrap();
    let again = edrill(&new);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&road).unwrap(), before);
    // Without --out the scenario goes to stdout, the verdict to stderr.
    let out = edrill(&new[..new.len() - 2]);
    assert_eq!(String::from_utf8_lossy(&out.stdout), before);
    assert!(String::from_utf8_lossy(&out.stderr).contains("verdict:"));
    // Misspelt words are refused naming the option, with exit 2 and no file.
    let bad = dir.join("bad.toml");
    let mut words = new.to_vec();
    words[8] = "stif-clay";
    *words.last_mut().unwrap() = bad.to_str().unwrap();
    let out = edrill(&words);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("command line: field `--soil`")
            && err.contains("did you mean \"stiff-clay\"?"),
        "{err}"
    );
    assert!(!bad.exists());
    // A crossing that fails is written all the same, and the exit code says so.
    words[8] = "very-soft-clay";
    let out = edrill(&words);
    assert_eq!(out.status.code(), Some(1));
    assert!(bad.exists());
    assert!(String::from_utf8_lossy(&out.stdout).contains("FAIL  frac-out"));
}

/// `edrill design` in 3 shards kept with `--out` and merged with `--merge` reports what the
/// unsharded run reports (its job runs aside: each shard runs the jobs' needs once); a folder
/// missing a shard, a shard of another search, and a shard without `--out` are refused.
#[test]
fn design_shards_merge_into_the_unsharded_search() {
    let whole = json(&["design", "--json", "--quiet"]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for i in 1..=3 {
        let shard = format!("{i}/3");
        let o = edrill(&["design", "--shard", &shard, "--out", out, "--quiet"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = json(&["design", "--merge", out, "--json", "--quiet"]);
    for key in [
        "chosen",
        "feasible",
        "pruned",
        "failures",
        "combinations",
        "candidates_run",
        "shard",
    ] {
        assert_eq!(merged[key], whole[key], "{key}");
    }
    assert_eq!(
        merged["jobs_run"].as_u64().unwrap(),
        whole["jobs_run"].as_u64().unwrap() + 2
    );
    // The shipped catalogue's assembled drives: one chosen with its continuous rating, one cut
    // by its heating, others by a drive that matches or beats them.
    let rotary = &whole["chosen"][0]["rotary"];
    assert!(
        rotary["continuous_effort"].as_f64().unwrap() > 0.0,
        "{rotary}"
    );
    let pruned = whole["pruned"].as_array().unwrap();
    assert!(
        pruned
            .iter()
            .any(|p| p["why"].as_str().unwrap().contains("(heating)"))
    );
    assert!(pruned.iter().any(|p| p["beaten_by"].is_string()));
    let refused = |args: &[&str], words: &str| {
        let o = edrill(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(words), "{args:?}: {err}");
    };
    refused(&["design", "--merge", out, "--brute-force"], "not of");
    std::fs::remove_file(dir.path().join("design-0002-of-0003.json")).unwrap();
    refused(&["design", "--merge", out], "are not 1 to 3");
    refused(&["design", "--shard", "2/3"], "give --out DIR");
    refused(&["design", "--shard", "4/3", "--out", out], "1 ≤ i ≤ n");
}
