//! End-to-end: `edrill plan`, `edrill pullback`, `edrill frac-out`.

mod common;
use common::{csv_and_svg, edrill, json};

const CROSSING: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/crossing.toml");
const REFERENCE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenarios/reference.toml"
);

#[test]
fn plan_lists_every_rod_and_the_utilities() {
    // The crossing example: 3 m rods over the 200 m design, two utilities cleared.
    let v = json(&["plan", "--json", CROSSING]);
    let rods = v["rods"].as_array().unwrap();
    let last = rods.last().unwrap();
    assert_eq!(
        rods.len(),
        (last["s_m"].as_f64().unwrap() / 3.0).ceil() as usize
    );
    assert_eq!(rods[0]["rod"], 1);
    // The first rod lies on the 12° entry tangent: pitch 100·tan 12° (1e-9).
    let pitch = rods[0]["pitch_percent"].as_f64().unwrap();
    assert!(
        (pitch - 100.0 * 12f64.to_radians().tan()).abs() < 1e-9,
        "{pitch}"
    );
    let clearances = v["clearances"].as_array().unwrap();
    assert_eq!(clearances.len(), 2);
    assert!(clearances.iter().all(|c| c["short"] == false));
    assert_eq!(v["rods_too_tight"], 0);
    let (csv, svg) = csv_and_svg("plan", &["plan", CROSSING]);
    assert!(
        csv.starts_with("rod,s_m,pitch_percent,depth_m,cover_m"),
        "{csv}"
    );
    assert!(svg.contains("gas main") && svg.contains("top of sand"));
}

#[test]
fn pullback_gives_the_points_and_the_stresses() {
    let v = json(&["pullback", "--json"]);
    let points = v["points"].as_array().unwrap();
    let names: Vec<_> = points.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["A", "B", "C", "D"]);
    for p in points {
        let sum = p["tension_n"].as_f64().unwrap() + p["hydrokinetic_n"].as_f64().unwrap();
        assert!((p["pull_n"].as_f64().unwrap() - sum).abs() < 1e-6 * sum);
        assert_eq!(p["stresses"]["material"], "pe");
        assert!(p["stresses"]["safe_pull_stress_pa"].as_f64().unwrap() > 0.0);
        assert!(p["pass"].is_boolean());
    }
    assert!(v["peak_pull_n"].as_f64().unwrap() > 0.0);
    assert!(v["profile"].as_array().unwrap().len() > 2);
    assert!(v["rig"]["mast_capacity_n"].as_f64().unwrap() > 0.0);
    assert!(v["breakaway_link_n"].as_f64().unwrap() > v["peak_pull_n"].as_f64().unwrap());
    let out = edrill(&["pullback"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("ASTM F1962"));
}

#[test]
fn pullback_without_a_pipe_says_what_is_missing() {
    let out = edrill(&["pullback", REFERENCE]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("[crossing.pipe]"));
}

#[test]
fn frac_out_gives_the_lowest_factor_and_the_stations() {
    let v = json(&["frac-out", "--json"]);
    let min = v["min_safety_factor"].as_f64().unwrap();
    assert!(min > 0.0);
    assert!(v["min_at_s_m"].as_f64().is_some());
    let stations = v["stations"].as_array().unwrap();
    let phases: std::collections::BTreeSet<_> = stations
        .iter()
        .map(|s| s["phase"].as_str().unwrap())
        .collect();
    // Pilot, two reams and the pullback.
    assert_eq!(phases.len(), 4, "{phases:?}");
    for s in stations {
        for k in ["s_m", "depth_m", "annular_pressure_pa"] {
            assert!(s[k].as_f64().is_some(), "{k}");
        }
        if let (Some(a), Some(p), Some(f)) = (
            s["allowable_pressure_pa"].as_f64(),
            s["annular_pressure_pa"].as_f64(),
            s["safety_factor"].as_f64(),
        ) {
            assert!((f - a / p).abs() < 1e-9 * f);
            // The lowest factor is taken outside the end zones, where the pits hold the returns.
            if s["in_end_zone"] == false {
                assert!(f >= min - 1e-12);
            }
        }
    }
    let out = edrill(&["frac-out", REFERENCE]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("[[soil.layers]]"));
}

#[test]
fn run_warns_of_each_phase_below_the_required_frac_out_factor() {
    // `edrill run` on the crossing example with the required factor set just above the
    // check's lowest factor (its phase warned of, with that factor) and just below it (none).
    let v = json(&["frac-out", "--json", CROSSING]);
    let min = v["min_safety_factor"].as_f64().unwrap();
    let phase = v["min_phase"].as_str().unwrap().to_string();
    let text = std::fs::read_to_string(CROSSING).unwrap();
    let dir = std::env::temp_dir().join(format!("edrill-fracout-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let warned = |required: f64| {
        let file = dir.join(format!("crossing-{required}.toml"));
        let changed = text.replacen(
            "required_safety_factor = 2.0",
            &format!("required_safety_factor = {required:?}"),
            1,
        );
        assert_ne!(changed, text);
        std::fs::write(&file, changed).unwrap();
        // The job's verdict: a failing frac-out zone is a warning of the job, not its failure.
        let out = edrill(&["run", file.to_str().unwrap()]);
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter(|l| l.starts_with("  warn  frac-out"))
            .map(str::to_string)
            .collect::<Vec<_>>()
    };
    let above = warned(min * 1.001);
    assert_eq!(above.len(), 1, "{above:?}");
    assert!(
        above[0].contains(&phase) && above[0].contains(&format!("{min:.2}")),
        "{above:?}"
    );
    assert!(warned(min * 0.999).is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_bore_as_drilled_is_checked_from_the_locators_rod_log() {
    // The pilot of the crossing example read rod by rod: the plan's own pitches (to 0.1 %, as
    // a locator shows them) give back the plan; a driller who steered rods 15-22 four percent
    // steeper and rods 23-30 four percent shallower drilled a bore that is deeper (by about
    // 8 · 3 m · 4 % ≈ 0.9 m) and bent tighter. Its pullback is F1962's on the drilled profile,
    // the pipe bent at the drilled bore's tightest bend.
    let dir = std::env::temp_dir().join(format!("edrill-as-built-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan = json(&["plan", "--json", CROSSING]);
    let rods = plan["rods"].as_array().unwrap();
    let log = |name: &str, shift: &dyn Fn(usize) -> f64| {
        let mut text = String::from("rod,pitch_percent\n");
        for r in rods {
            let k = r["rod"].as_u64().unwrap() as usize;
            let p = r["pitch_percent"].as_f64().unwrap() + shift(k);
            text += &format!("{k},{p:.1}\n");
        }
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.display().to_string()
    };
    let true_log = log("true.csv", &|_| 0.0);
    let steered = log("steered.csv", &|k| match k {
        15..=22 => 4.0,
        23..=30 => -4.0,
        _ => 0.0,
    });
    let planned = json(&["pullback", "--json", CROSSING]);
    let peak = |v: &serde_json::Value| v["peak_pull_n"].as_f64().unwrap();
    // On the plan's own readings: within 0.1 m of the plan everywhere, and F1962's pull within
    // 1 % of the plan's (the 3 m rods resolve its tangent points to a rod).
    let v = json(&["plan", "--json", CROSSING, "--as-built", &true_log]);
    let b = &v["as_built"];
    assert_eq!(b["rods"].as_u64().unwrap() as usize, rods.len());
    assert!(b["max_depth_offset_m"].as_f64().unwrap().abs() < 0.1, "{b}");
    let same = json(&["pullback", "--json", CROSSING, "--as-built", &true_log]);
    assert!((peak(&same) / peak(&planned) - 1.0).abs() < 0.01);
    // Steered: about 0.9 m deeper at rod 22 (0.8 to 1.0 m), a bend tighter than the plan's
    // 150 m (the rods that steer back bend past the rods' own limit: the plan fails, exit 1),
    // and the pull on the drilled bore.
    let out = edrill(&["plan", "--json", CROSSING, "--as-built", &steered]);
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(
        v["findings"].to_string().contains("rods 15, 23, 31"),
        "{}",
        v["findings"]
    );
    let b = &v["as_built"];
    let at_22 = b["deviations"][21]["depth_offset_m"].as_f64().unwrap();
    assert!((0.8..1.0).contains(&at_22), "{at_22}");
    let tightest = b["tightest_bend_m"].as_f64().unwrap();
    assert!(tightest < 140.0, "{tightest}");
    let drilled = json(&["pullback", "--json", CROSSING, "--as-built", &steered]);
    assert!((drilled["bend_radius_m"].as_f64().unwrap() - tightest).abs() < 1e-9);
    assert_ne!(peak(&drilled), peak(&planned));
    // The plan's rod table is the drilled bore's: rod 22 deeper than planned.
    let planned_22 = rods[21]["depth_m"].as_f64().unwrap();
    assert!((v["rods"][21]["depth_m"].as_f64().unwrap() - planned_22 - at_22).abs() < 1e-6);
    // A bad rod log is refused at its line and field.
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "rod,pitch_percent\n1,20\n3,19\n").unwrap();
    let out = edrill(&["pullback", CROSSING, "--as-built", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv:3: field `rod`"), "{err}");
}
