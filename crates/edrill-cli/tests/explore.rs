//! `edrill sweep` (shards, Parquet read back, CSV, determinism, refusals) and `edrill optimize`,
//! end to end.

mod common;
use arrow_array::{Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use common::edrill;
use edrill::explore::JobFigures;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::path::{Path, PathBuf};

/// A small grid on the reference job: 2 soils × 3 ream speeds, one with its battery emptied.
const SPEC: &str = r#"
scenario = "reference"
[[parameter]]
path = "soil.specific_energy"
unit = "kWh/m3"
values = [8, 14]
[[parameter]]
path = "job.reaming[0].advance"
values = ["0.3 m/min", "0.35 m/min", "0.6 m/min"]
[[parameter]]
path = "battery.pack"
values = ["150 kWh"]
"#;

fn folder(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("edrill-sweep-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_spec(dir: &Path, text: &str) -> String {
    let spec = dir.join("sweep.toml");
    std::fs::write(&spec, text).unwrap();
    spec.display().to_string()
}

fn sweep_ok(args: &[&str]) -> String {
    let out = edrill(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// A shard's file: its one batch, with the file's schema and metadata.
fn read(path: &Path) -> RecordBatch {
    let file = std::fs::File::open(path).unwrap();
    let builder = ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
    let schema = builder.schema().clone();
    let batches: Vec<RecordBatch> = builder.build().unwrap().map(Result::unwrap).collect();
    assert_eq!(batches.len(), 1);
    batches[0].clone().with_schema(schema).unwrap()
}

fn f64s(b: &RecordBatch, name: &str) -> Vec<Option<f64>> {
    let c = b
        .column_by_name(name)
        .unwrap_or_else(|| panic!("no column {name}"));
    let a = c.as_any().downcast_ref::<Float64Array>().unwrap();
    (0..a.len())
        .map(|i| (!a.is_null(i)).then(|| a.value(i)))
        .collect()
}

fn strings(b: &RecordBatch, name: &str) -> Vec<Option<String>> {
    let a = b
        .column_by_name(name)
        .unwrap()
        .as_any()
        .downcast_ref::<StringArray>()
        .unwrap();
    (0..a.len())
        .map(|i| (!a.is_null(i)).then(|| a.value(i).to_string()))
        .collect()
}

fn cases(b: &RecordBatch) -> Vec<u64> {
    let a = b
        .column_by_name("case")
        .unwrap()
        .as_any()
        .downcast_ref::<UInt64Array>()
        .unwrap();
    a.values().to_vec()
}

#[test]
fn parquet_rows_are_the_jobs_figures_and_the_shards_make_up_the_whole_run() {
    let dir = folder("shards");
    let spec = write_spec(&dir, SPEC);
    let whole = dir.join("whole");
    sweep_ok(&["sweep", &spec, "--quiet", "--out", whole.to_str().unwrap()]);
    let all = read(&whole.join("sweep-0001-of-0001.parquet"));
    assert_eq!(cases(&all), vec![1, 2, 3, 4, 5, 6]);

    // Read back, each row equals the job's figures computed here through the library
    // (1e-12 relative: the same computation).
    let sweep = edrill_scenario::sweep::load(Path::new(&spec)).unwrap();
    let (durations, energies) = (f64s(&all, "duration_h"), f64s(&all, "energy_kwh"));
    let (lowest, reaming) = (f64s(&all, "lowest_soc_pct"), f64s(&all, "reaming_kwh"));
    let status = strings(&all, "status");
    for (k, case) in sweep.cases.iter().enumerate() {
        let s = sweep.scenario(case).unwrap();
        let job = s.job().unwrap();
        let mut pack = s.battery().unwrap();
        let r = job.simulate(Some(&mut pack)).unwrap();
        let f = JobFigures::of(&job, &r);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
        assert!(close(durations[k].unwrap(), f.duration / 3600.0));
        assert!(close(energies[k].unwrap(), f.energy / 3.6e6));
        assert!(close(
            lowest[k].unwrap(),
            100.0 * f.lowest_state_of_charge.unwrap()
        ));
        assert!(close(reaming[k].unwrap(), f.energy_by_phase[3] / 3.6e6));
        assert_eq!(
            status[k].as_deref(),
            Some(if f.finished {
                "finished"
            } else {
                "interrupted"
            })
        );
    }
    assert_eq!(f64s(&all, "soil.specific_energy")[3], Some(14.0));
    assert_eq!(f64s(&all, "job.reaming[0].advance")[1], Some(0.35));
    let unit = all
        .schema()
        .field_with_name("job.reaming[0].advance")
        .unwrap()
        .metadata()["unit"]
        .clone();
    assert_eq!(unit, "m/min");
    assert_eq!(all.schema().metadata()["edrill.cases"], "6");
    // The grid runs both ways: some cases finish, some stop.
    assert!(status.iter().any(|s| s.as_deref() == Some("finished")));
    assert!(status.iter().any(|s| s.as_deref() == Some("interrupted")));

    // Three shards, by flag and by the cluster's variables: together, the whole run row for row.
    let parts = dir.join("parts");
    let p = parts.to_str().unwrap();
    sweep_ok(&["sweep", &spec, "--quiet", "--out", p, "--shard", "1/3"]);
    let k8s = std::process::Command::new(env!("CARGO_BIN_EXE_edrill"))
        .args(["sweep", &spec, "--quiet", "--out", p, "--shards", "3"])
        .env("JOB_COMPLETION_INDEX", "1")
        .output()
        .unwrap();
    assert!(
        k8s.status.success(),
        "{}",
        String::from_utf8_lossy(&k8s.stderr)
    );
    let slurm = std::process::Command::new(env!("CARGO_BIN_EXE_edrill"))
        .args(["sweep", &spec, "--quiet", "--out", p])
        .env_remove("JOB_COMPLETION_INDEX")
        .env("SLURM_ARRAY_TASK_ID", "3")
        .env("SLURM_ARRAY_TASK_MIN", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    assert!(
        slurm.status.success(),
        "{}",
        String::from_utf8_lossy(&slurm.stderr)
    );
    let mut rows: Vec<(u64, Vec<Option<f64>>, Option<String>)> = vec![];
    for i in 1..=3 {
        let b = read(&parts.join(format!("sweep-{i:04}-of-0003.parquet")));
        let names: Vec<String> = b
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect();
        assert_eq!(
            names,
            all.schema()
                .fields()
                .iter()
                .map(|f| f.name().clone())
                .collect::<Vec<_>>()
        );
        for (r, case) in cases(&b).into_iter().enumerate() {
            assert_eq!((case - 1) % 3, i - 1);
            let floats = names
                .iter()
                .filter(|n| {
                    b.schema().field_with_name(n).unwrap().data_type()
                        == &arrow_schema::DataType::Float64
                })
                .map(|n| f64s(&b, n)[r])
                .collect();
            rows.push((case, floats, strings(&b, "reason_message")[r].clone()));
        }
    }
    rows.sort_by_key(|r| r.0);
    let names: Vec<String> = all
        .schema()
        .fields()
        .iter()
        .map(|f| f.name().clone())
        .collect();
    for (k, (case, floats, message)) in rows.iter().enumerate() {
        assert_eq!(*case, k as u64 + 1);
        let whole_floats: Vec<Option<f64>> = names
            .iter()
            .filter(|n| {
                all.schema().field_with_name(n).unwrap().data_type()
                    == &arrow_schema::DataType::Float64
            })
            .map(|n| f64s(&all, n)[k])
            .collect();
        assert_eq!(floats, &whole_floats, "case {case}");
        assert_eq!(message, &strings(&all, "reason_message")[k]);
    }
}

#[test]
fn csv_holds_the_same_rows_and_a_seed_gives_the_same_cases() {
    let dir = folder("csv");
    let spec = write_spec(
        &dir,
        r#"
scenario = "reference"
sampling = "random"
cases = 3
seed = 11
[[parameter]]
path = "friction.mu"
normal = { mean = 0.3, sd = 0.05, min = 0.1 }
"#,
    );
    let (a, b) = (dir.join("a"), dir.join("b"));
    sweep_ok(&[
        "sweep",
        &spec,
        "--quiet",
        "--csv",
        "--out",
        a.to_str().unwrap(),
    ]);
    sweep_ok(&[
        "sweep",
        &spec,
        "--quiet",
        "--csv",
        "--out",
        b.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(a.join("sweep-0001-of-0001.csv")).unwrap();
    assert_eq!(
        text,
        std::fs::read_to_string(b.join("sweep-0001-of-0001.csv")).unwrap()
    );
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header = r.headers().unwrap().clone();
    assert_eq!(&header[0], "case");
    assert_eq!(&header[1], "friction.mu");
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 3);
    let mu: Vec<f64> = rows.iter().map(|r| r[1].parse().unwrap()).collect();
    assert!(mu.iter().all(|&m| m >= 0.1) && mu[0] != mu[1]);
}

#[test]
fn a_bad_case_is_refused_before_anything_runs_and_nothing_is_written() {
    let dir = folder("bad");
    let spec = write_spec(
        &dir,
        "scenario = \"reference\"\n[[parameter]]\npath = \"friction.mu\"\nvalues = [0.3, -1]\n",
    );
    let out_dir = dir.join("out");
    let out = edrill(&[
        "sweep",
        &spec,
        "--quiet",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("sweep.toml:4") && err.contains("case 2") && err.contains("friction.mu"),
        "{err}"
    );
    assert!(!out_dir.exists());
    let out = edrill(&["sweep", &spec, "--shard", "4/3"]);
    assert_eq!(out.status.code(), Some(2));
}

/// The reference job with its ream at `advance` (m/min): whether it finishes on its pack.
fn ream_finishes(advance: f64) -> bool {
    let e = edrill_scenario::example("reference").unwrap();
    let s = edrill_scenario::parse_str(e.name, e.text, None).unwrap();
    let mut job = s.job().unwrap();
    for p in &mut job.phases {
        if let edrill::mission::Phase::Drilling(pass) = p
            && pass.kind == edrill::mission::state::PhaseKind::Reaming
        {
            pass.advance = advance / 60.0;
        }
    }
    let mut pack = s.battery().unwrap();
    job.simulate(Some(&mut pack)).unwrap().ending == edrill::mission::Ending::Finished
}

#[test]
fn the_optimiser_finds_the_fastest_feasible_ream_that_bisection_finds() {
    // The shortest job at 80 rpm reams as fast as the limits let it: the boundary between the
    // jobs that finish and those a limit stops, found here by bisection on the job itself to
    // 1e-6 m/min. The optimiser's answer is within 0.5 % of it and on its feasible side.
    let (mut lo, mut hi) = (0.35, 1.2);
    assert!(ream_finishes(lo) && !ream_finishes(hi));
    while hi - lo > 1e-6 {
        let mid = 0.5 * (lo + hi);
        if ream_finishes(mid) {
            lo = mid
        } else {
            hi = mid
        }
    }
    let dir = folder("optimize");
    let spec = dir.join("opt.toml");
    std::fs::write(
        &spec,
        "scenario = \"reference\"\nmax_evaluations = 80\nmargin = 0\n[[variable]]\npath = \"job.reaming[0].advance\"\nunit = \"m/min\"\nmin = 0.1\nmax = 1.2\n",
    )
    .unwrap();
    let r = common::json(&["optimize", spec.to_str().unwrap(), "--json", "--quiet"]);
    let best = r["optimum"]["settings"][0][1].as_f64().unwrap();
    assert!(
        best <= hi,
        "{best} beyond the boundary's bracket [{lo}, {hi}]"
    );
    assert!((best - lo).abs() < 5e-3 * lo, "{best} against {lo}");
    assert!(ream_finishes(best));
    assert!(r["optimum"]["limit_use"]["rotary"].as_f64().unwrap() <= 1.0);
    assert!(r["improvement_percent"].as_f64().unwrap() > 0.0);
    assert_eq!(r["optimum"]["binding_limit"], "rotary");
    assert!(r["evaluations"].as_u64().unwrap() <= 80);
}

#[test]
fn the_optimiser_keeps_its_margin_spends_its_budget_and_flags_a_variable_at_its_bound() {
    let dir = folder("optimize-margin");
    let spec = dir.join("opt.toml");
    let run = |text: &str| {
        std::fs::write(&spec, text).unwrap();
        common::json(&["optimize", spec.to_str().unwrap(), "--json", "--quiet"])
    };
    // A 20 % margin: the fastest ream leaves a fifth of every limit free (exactly: no job
    // beyond 80 % of a limit is feasible), and the search spends no more than its 40 jobs.
    let r = run(
        "scenario = \"reference\"\nmax_evaluations = 40\nmargin = \"20 %\"\n[[variable]]\npath = \"job.reaming[*].advance\"\nunit = \"m/min\"\nmin = 0.1\nmax = 1.2\n",
    );
    let most = ["rotary", "mast", "pump"]
        .map(|k| r["optimum"]["limit_use"][k].as_f64().unwrap())
        .into_iter()
        .fold(0.0, f64::max);
    assert!(most <= 0.8 && most > 0.7, "{most}");
    assert_eq!(
        (r["evaluations"].as_u64(), r["max_evaluations"].as_u64()),
        (Some(40), Some(40))
    );
    assert_eq!(r["margin_percent"].as_f64(), Some(20.0));
    assert!(
        r["variables"][0]["at_bound"].is_null(),
        "{}",
        r["variables"]
    );
    // Bounded at 0.4 m/min, below what the rotary allows: the optimum is the bound, flagged.
    let r = run(
        "scenario = \"reference\"\n[[variable]]\npath = \"job.reaming[0].advance\"\nunit = \"m/min\"\nmin = 0.1\nmax = 0.4\n",
    );
    assert_eq!(r["variables"][0]["at_bound"], "max", "{}", r["variables"]);
    assert_eq!(r["variables"][0]["unit"], "m/min");
    let text = edrill(&["optimize", spec.to_str().unwrap(), "--quiet"]).stdout;
    let text = String::from_utf8(text).unwrap();
    assert!(
        text.contains("job.reaming[0].advance is at its max bound (0.4000 m/min)"),
        "{text}"
    );
}

#[test]
fn an_optimisation_that_cannot_start_is_refused() {
    let dir = folder("optimize-bad");
    let spec = dir.join("opt.toml");
    // At 1.2 m/min the rotary cannot turn the reamer: the start is not feasible.
    std::fs::write(
        &spec,
        "scenario = \"reference\"\n[[variable]]\npath = \"job.reaming[0].advance\"\nunit = \"m/min\"\nmin = 0.1\nmax = 1.5\nstart = 1.2\n",
    )
    .unwrap();
    let out = edrill(&["optimize", spec.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not feasible"));
}

#[test]
fn the_crossings_dynamic_job_keeps_its_rotary_within_its_envelope() {
    // The crossing's ream on the dynamic string stalls (the rotary slows while the string winds
    // up). The profile logs the rotary's own speed, so every stroke's torque lies within the
    // envelope at that speed (1e-9) and the limit use is at most 100 % (97.6 % with the
    // example's 114 mm pilot hole), not the 211 % that the pass's set speed's envelope gave.
    let e = edrill_scenario::example("crossing").unwrap();
    let text = e
        .text
        .replace("string = \"quasi-static\"", "string = \"dynamic\"");
    let s = edrill_scenario::parse_str("crossing-dynamic", &text, None).unwrap();
    let job = s.job().unwrap();
    let r = job.simulate(None).unwrap();
    assert!(matches!(
        r.ending,
        edrill::mission::Ending::Interrupted(edrill::mission::Interruption::ToolStalled { .. })
    ));
    let strokes: Vec<_> = r
        .samples
        .iter()
        .filter(|s| s.activity == edrill::mission::state::Activity::Stroke)
        .collect();
    let set = strokes[0].rotary_speed;
    assert!(
        strokes.iter().any(|s| s.rotary_speed < 0.5 * set),
        "the rotary slows"
    );
    for p in &strokes {
        let limit = job.rig.rotary.max_output_effort(p.rotary_speed);
        assert!(
            p.rig_torque <= limit * (1.0 + 1e-9),
            "{} > {limit}",
            p.rig_torque
        );
    }
    let use_ = JobFigures::of(&job, &r).limit_use.rotary;
    assert!(use_ > 0.9 && use_ <= 1.0 + 1e-9, "{use_}");
}
