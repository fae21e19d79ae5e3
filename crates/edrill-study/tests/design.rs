//! `edrill design` against the brute force, against the job run on its own, and its refusals.

use edrill::design::Objective;
use edrill_scenario::design::{DesignSpec, parse, shipped_catalogue};
use edrill_study::{Quiet, Study};

fn example() -> DesignSpec {
    let e = edrill_scenario::study_example("design").unwrap();
    parse(e.name, e.text, None).unwrap()
}

/// A catalogue small enough for the brute force: two of each drive (one rotary too weak for
/// the reference ream with the margin), two pumps, one module up to 4, two chargers.
fn small() -> DesignSpec {
    let mut s = example();
    let c = &mut s.catalogue;
    keep(&["Table I rotary", "rotary 4 kN m"], &mut c.rotary);
    keep(&["Table I mast", "mast 80 kN"], &mut c.mast);
    keep(&["mud pump 200", "mud pump 120"], &mut c.pumps);
    c.modules.retain(|m| m.name.starts_with("LFP"));
    c.modules[0].max_count = 4;
    keep(&["no charger", "10 kW"], &mut c.chargers);
    s
}

fn keep<T>(names: &[&str], all: &mut Vec<edrill::design::Part<T>>) {
    all.retain(|p| names.iter().any(|n| p.name.starts_with(n)));
    assert_eq!(all.len(), names.len());
}

fn summary(
    r: &edrill_study::design::DesignReport,
) -> Vec<(String, String, String, usize, String, u64)> {
    r.chosen
        .iter()
        .map(|c| {
            (
                c.rotary.name.clone(),
                c.mast.name.clone(),
                c.pump.clone(),
                c.modules,
                c.charger.clone(),
                c.cost.round() as u64,
            )
        })
        .collect()
}

/// For one, two and three objectives, the pruned and bisected search chooses what the brute
/// force of every combination chooses (the same rigs, in the same order), with fewer job runs.
#[test]
fn the_search_gives_the_brute_forces_answer() {
    let mut s = small();
    s.limits.max_duration = Some(30.0 * 3600.0);
    for objectives in [
        vec![Objective::Cost],
        vec![Objective::Mass],
        vec![Objective::Energy],
        vec![Objective::Cost, Objective::Energy],
        vec![Objective::Mass, Objective::Cost, Objective::Energy],
    ] {
        s.objectives = objectives.clone();
        let fast = edrill_study::design::design(&s, false, &mut Quiet).unwrap();
        let brute = edrill_study::design::design(&s, true, &mut Quiet).unwrap();
        assert!(!fast.chosen.is_empty(), "{objectives:?}");
        assert_eq!(summary(&fast), summary(&brute), "{objectives:?}");
        assert_eq!(brute.combinations, 2 * 2 * 2 * 4 * 2);
        assert!(
            fast.jobs_run < brute.jobs_run,
            "{} vs {}",
            fast.jobs_run,
            brute.jobs_run
        );
        // The weak rotary is cut by its envelope, before any job ran on it.
        assert!(
            fast.pruned
                .iter()
                .any(|p| p.name.starts_with("rotary 4 kN m"))
        );
        assert!(brute.pruned.is_empty());
    }
}

/// The catalogue's Table I drives are edrill's reference rig; on them, with the reference
/// scenario's own pump and a 4 × 50 kWh pack and the 10 kW charger (its 200 kWh and 10 kW), the
/// design's job is `edrill run`'s: the same energy (relative 1e-12) and the season's energy
/// 20 times it. The margin then comes from the job: the rotary's peak use is what `run` uses.
#[test]
fn table_is_rig_does_the_reference_job_as_run_does() {
    let mut s = example();
    s.limits = edrill::design::Limits::default();
    let c = &mut s.catalogue;
    c.rotary.retain(|p| p.name.starts_with("Table I"));
    c.mast.retain(|p| p.name.starts_with("Table I"));
    c.pumps.retain(|p| p.name.starts_with("mud pump 200"));
    c.modules.retain(|m| m.name.starts_with("LFP"));
    c.modules[0].max_count = 4;
    c.chargers.retain(|p| p.name.starts_with("10 kW"));
    // The same drives to 1e-12 (the catalogue's rpm and m/min parsed, the rig's in code).
    let reference = edrill::rig::Rig::reference();
    let same = |a: &edrill::rig::Drive, b: &edrill::rig::Drive| {
        let (x, y) = (a.output_envelope().unwrap(), b.output_envelope().unwrap());
        let close = |p: f64, q: f64| (p - q).abs() <= 1e-12 * q.abs();
        close(x.rated_effort, y.rated_effort)
            && close(x.base_speed, y.base_speed)
            && close(x.max_speed, y.max_speed)
            && a.gearbox == b.gearbox
            && a.motor_efficiency == b.motor_efficiency
    };
    assert!(same(&c.rotary[0].item, &reference.rotary));
    assert!(same(&c.mast[0].item, &reference.mast));
    assert!(same(&c.pumps[0].item.drive, &reference.pump_drive));
    assert_eq!(c.pumps[0].item.pump, reference.pump);
    // One module of 4 x 50 kWh: the only pack is the reference scenario's 200 kWh.
    s.catalogue.modules[0].energy *= 4.0;
    s.catalogue.modules[0].max_count = 1;
    let run = Study::example("reference")
        .unwrap()
        .run(&mut Quiet)
        .unwrap()
        .report;
    let d = edrill_study::design::design(&s, true, &mut Quiet).unwrap();
    let chosen = &d.chosen[0];
    assert_eq!(chosen.pack_kwh.round(), 200.0);
    let job = &chosen.jobs[0];
    assert!((job.energy_kwh - run.energy_kwh).abs() < 1e-12 * run.energy_kwh);
    assert!((chosen.season_energy_kwh - 20.0 * run.energy_kwh).abs() < 1e-9 * run.energy_kwh);
    assert!((job.duration_h - run.duration_h).abs() < 1e-12 * run.duration_h);
    assert_eq!(
        job.lowest_state_of_charge.map(|s| (s * 1e9).round()),
        run.lowest_state_of_charge.map(|s| (s * 1e9).round())
    );
    assert!(job.closest_use > 0.5 && job.closest_use <= 1.0, "{job:?}");
}

/// The search in 2 and 3 shards, merged, is the whole search: the same rigs chosen, the same
/// candidates, failures and parts cut; a shard missing or given twice is refused.
#[test]
fn shards_merged_are_the_whole_search() {
    let s = small();
    for brute in [false, true] {
        let whole = edrill_study::design::search(&s, brute, (1, 1), &mut Quiet).unwrap();
        for n in [2, 3] {
            let shards: Vec<_> = (1..=n)
                .map(|i| edrill_study::design::search(&s, brute, (i, n), &mut Quiet).unwrap())
                .collect();
            let merged = edrill::design::merge(shards.clone(), &s.objectives).unwrap();
            assert_eq!(merged.chosen, whole.chosen, "{n} shards, brute {brute}");
            let mut expected = whole.candidates.clone();
            expected.sort_by_key(|f| f.choice);
            assert_eq!(merged.candidates, expected);
            assert_eq!(merged.failures, whole.failures);
            assert_eq!(merged.pruned, whole.pruned);
            assert_eq!(merged.candidates_run, whole.candidates_run);
            let mut missing = shards.clone();
            missing.pop();
            assert!(edrill::design::merge(missing, &s.objectives).is_err());
            let mut twice = shards.clone();
            twice[0] = shards[1].clone();
            assert!(edrill::design::merge(twice, &s.objectives).is_err());
        }
    }
    assert!(edrill_study::design::search(&s, false, (3, 2), &mut Quiet).is_err());
}

/// Feasibility only grows with the pack: on every drive set, module and charger of the small
/// catalogue the brute force's feasible counts are an upper set (the bisection's premise).
#[test]
fn a_larger_pack_never_fails_where_a_smaller_one_does() {
    let mut s = small();
    s.limits.min_state_of_charge = 0.3;
    s.limits.max_mass = None;
    s.catalogue.chargers.retain(|c| c.name.starts_with("10 kW"));
    s.catalogue.rotary.retain(|p| p.name.starts_with("Table I"));
    s.catalogue.mast.retain(|p| p.name.starts_with("Table I"));
    s.catalogue
        .pumps
        .retain(|p| p.name.starts_with("mud pump 200"));
    s.catalogue.modules[0].max_count = 8;
    s.objectives = vec![Objective::Cost];
    let brute = edrill_study::design::design(&s, true, &mut Quiet).unwrap();
    let fast = edrill_study::design::design(&s, false, &mut Quiet).unwrap();
    assert_eq!(fast.chosen.len(), 1, "{:?}", brute.failures);
    assert!(
        fast.chosen[0].modules > 1,
        "the limit should need more than one module"
    );
    assert_eq!(summary(&fast), summary(&brute));
    assert_eq!(
        brute.feasible,
        8 - fast.chosen[0].modules + 1,
        "{:?}",
        brute.failures
    );
}

#[test]
fn bad_design_files_are_refused_at_their_field() {
    let base = edrill_scenario::study_example("design").unwrap().text;
    for (from, to, field) in [
        (
            "minimize = [\"cost\"]",
            "minimize = [\"price\"]",
            "objective.minimize[0]",
        ),
        (
            "minimize = [\"cost\"]",
            "minimize = [\"cost\", \"cost\"]",
            "objective.minimize[1]",
        ),
        (
            "minimize = [\"cost\"]",
            "minimize = []",
            "objective.minimize",
        ),
        (
            "drive_margin = 0.05",
            "drive_margin = 1.5",
            "limits.drive_margin",
        ),
        (
            "min_state_of_charge = 0.1",
            "min_state_of_charge = -0.1",
            "limits.min_state_of_charge",
        ),
        (
            "max_mass = \"3 t\"",
            "max_mass = \"3 kW\"",
            "limits.max_mass",
        ),
        (
            "max_charger = \"10 kW\"",
            "max_charger = \"10 m\"",
            "limits.max_charger",
        ),
        ("count = 20", "count = -2", "jobs[0].count"),
        (
            "scenario = \"reference\"",
            "scenario = \"sections-3d\"",
            "jobs[0].scenario",
        ),
        (
            "scenario = \"reference\"",
            "scenario = \"nowhere.toml\"",
            "scenario",
        ),
        ("count = 20", "count = 20\nwheels = 4", "jobs"),
    ] {
        assert!(base.contains(from), "{from}");
        let e = parse("d.toml", &base.replacen(from, to, 1), None).unwrap_err();
        assert!(e.field.starts_with(field), "{to}: {e}");
        assert!(e.line > 0, "{to}: {e}");
    }
    let no_jobs = base
        .lines()
        .filter(|l| {
            !l.starts_with("[[jobs]]") && !l.starts_with("scenario") && !l.starts_with("count")
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(parse("d.toml", &no_jobs, None).unwrap_err().field, "jobs");
}

#[test]
fn bad_catalogues_are_refused_at_their_field() {
    let mut c = shipped_catalogue();
    let parts = edrill_scenario::design::PARTS;
    for (from, to, field) in [
        (
            "rated_effort = \"9000 N m\"",
            "rated_effort = \"9000 kN\"",
            "rotary[0].rated_effort",
        ),
        (
            "max_speed = \"190 rpm\"",
            "max_speed = \"20 rpm\"",
            "rotary[0].max_speed",
        ),
        (
            "max_modules = 8",
            "max_modules = 0",
            "battery[0].max_modules",
        ),
        (
            "gear_efficiency = 0.95",
            "gear_efficiency = 1.5",
            "rotary[0].gear_efficiency",
        ),
        ("price = 14000", "price = -1", "rotary[0].price"),
        (
            "max_flow = \"200 L/min\"",
            "max_flow = \"200 L\"",
            "pump[0].max_flow",
        ),
        (
            "peak_torque = \"250 N m\"",
            "peak_torque = \"50 N m\"",
            "motor[0].peak_torque",
        ),
        (
            "cooling = \"water-cooled\"",
            "cooling = \"oil\"",
            "motor[0].cooling",
        ),
        (
            "time_constant = \"20 min\"",
            "time_constant = \"20 kg\"",
            "motor[0].time_constant",
        ),
        (
            "peak_power = \"45 kW\"",
            "peak_power = \"20 kW\"",
            "inverter[0].peak_power",
        ),
        (
            "max_discharge_c_rate = 1.0",
            "max_discharge_c_rate = -1.0",
            "battery[0].max_discharge_c_rate",
        ),
        (
            "max_output = \"160 kN\"",
            "max_output = \"160 kN m\"",
            "mast_gear[0].max_output",
        ),
    ] {
        assert!(parts.contains(from), "{from}");
        let e =
            edrill_scenario::design::add_catalogue("p.toml", &parts.replacen(from, to, 1), &mut c)
                .unwrap_err();
        assert_eq!(e.field, field, "{to}: {e}");
        assert!(e.line > 0);
    }
    let e = edrill_scenario::design::add_catalogue("p.toml", "[[rotary]]\nname = \"x\"\n", &mut c)
        .unwrap_err();
    assert!(e.message.contains("rated_effort"), "{e}");
}

/// A catalogue with no part of a kind, a search stopped by its observer: refused in words.
#[test]
fn an_empty_catalogue_and_a_stop_are_said() {
    let mut s = small();
    s.catalogue.chargers.clear();
    let e = edrill_study::design::design(&s, false, &mut Quiet).unwrap_err();
    assert!(e.to_string().contains("no charger"), "{e}");
    // Only chargers above the sites' supply: none is a candidate.
    let mut s = small();
    s.catalogue.chargers.retain(|c| c.item.power > 1e3);
    s.limits.max_charger = Some(1e3);
    let e = edrill_study::design::design(&s, false, &mut Quiet).unwrap_err();
    assert!(e.to_string().contains("within the sites' supply"), "{e}");
    // A larger supply is never chosen above the limit.
    let mut s = small();
    s.limits.max_charger = Some(0.0);
    s.limits.min_state_of_charge = 0.0;
    s.limits.max_mass = None;
    s.catalogue.modules[0].max_count = 8;
    let r = edrill_study::design::design(&s, false, &mut Quiet).unwrap();
    assert!(!r.chosen.is_empty(), "{:?}", r.failures);
    assert!(
        r.chosen.iter().all(|c| c.charger_kw == 0.0),
        "{:?}",
        r.chosen
    );
    let s = small();
    let mut calls = 0;
    let e = edrill_study::design::design(&s, false, &mut |_: f64| {
        calls += 1;
        if calls > 1 {
            std::ops::ControlFlow::Break(())
        } else {
            std::ops::ControlFlow::Continue(())
        }
    })
    .unwrap_err();
    assert!(e.to_string().contains("stopped after 1 of"), "{e}");
}

/// Two motors on one inverter and one 25:1 gearbox (the catalogue text below), beside Table I's
/// rotary bought whole, with Table I's mast, the reference pump, up to 4 LFP modules and the
/// 10 kW charger; `site` derates them.
fn assembled(site: edrill::rig::Site) -> DesignSpec {
    let parts = r#"
[[motor]]
name = "hot 90 N m"
rated_torque = "90 N m"
peak_torque = "250 N m"
base_speed = "2200 rpm"
max_speed = "6000 rpm"
time_constant = "25 min"
mass = "60 kg"
price = 2500
source = "test"

[[motor]]
name = "cool 115 N m"
rated_torque = "115 N m"
peak_torque = "250 N m"
base_speed = "2200 rpm"
max_speed = "6000 rpm"
time_constant = "25 min"
mass = "68 kg"
price = 3000
source = "test"

[[inverter]]
name = "30 kW"
rated_power = "30 kW"
peak_power = "45 kW"
mass = "15 kg"
price = 2500
source = "test"

[[rotary_gear]]
name = "25:1"
ratio = 25.0
max_output = "10 kN m"
max_input_speed = "5000 rpm"
mass = "180 kg"
price = 3500
source = "test"
"#;
    let mut s = example();
    let mut own = edrill::design::Catalogue::default();
    edrill_scenario::design::add_catalogue("test parts", parts, &mut own).unwrap();
    let own = own.assembled(&site).unwrap();
    let c = &mut s.catalogue;
    keep(&["Table I rotary"], &mut c.rotary);
    c.rotary.extend(own.rotary);
    keep(&["Table I mast"], &mut c.mast);
    keep(&["mud pump 200"], &mut c.pumps);
    c.modules.retain(|m| m.name.starts_with("LFP"));
    c.modules[0].max_count = 4;
    keep(&["10 kW"], &mut c.chargers);
    s.limits.site = site;
    s
}

/// Drives assembled from parts are searched like drives bought whole: the search gives the
/// brute force's rig. The 90 N·m motor's peak (250 N·m) does the ream, but its winding would
/// pass its continuous rating over it: the search cuts it by its heating, and the brute force,
/// which runs it, finds it past its rating. The 115 N·m motor's rig is the cheapest. At 3000 m
/// (fan-cooled: 0.86 of its continuous torque) that motor is cut by heating too, and Table I's
/// rotary is chosen.
#[test]
fn assembled_drives_are_searched_like_whole_ones_and_their_heating_binds() {
    let s = assembled(edrill::rig::Site::default());
    let fast = edrill_study::design::design(&s, false, &mut Quiet).unwrap();
    let brute = edrill_study::design::design(&s, true, &mut Quiet).unwrap();
    assert_eq!(summary(&fast), summary(&brute));
    assert_eq!(brute.combinations, 3 * 4);
    let chosen = &fast.chosen[0].rotary;
    assert!(chosen.name.starts_with("cool 115 N m"), "{chosen:?}");
    assert!((chosen.continuous_effort.unwrap() - 115.0 * 25.0 * 0.95).abs() < 1e-9);
    let heating = fast.chosen[0].jobs[0].peak_use.rotary_heating;
    assert!(
        heating > 0.5 && heating < 1.0 / 0.95_f64.powi(2),
        "{heating}"
    );
    let cut = |r: &edrill_study::design::DesignReport, name: &str| {
        r.pruned
            .iter()
            .any(|p| p.name.starts_with(name) && p.why.contains("heating"))
    };
    assert!(cut(&fast, "hot 90 N m"), "{:?}", fast.pruned);
    assert!(
        brute
            .failures
            .iter()
            .any(|f| f.reason.contains("rotary motor past its continuous rating")),
        "{:?}",
        brute.failures
    );
    let high = assembled(edrill::rig::Site {
        altitude: 3000.0,
        ambient_temperature: 293.15,
    });
    let r = edrill_study::design::design(&high, false, &mut Quiet).unwrap();
    assert!(cut(&r, "cool 115 N m"), "{:?}", r.pruned);
    assert!(r.chosen[0].rotary.name.starts_with("Table I rotary"));
}

/// A site's bad value is refused at its field. A site beyond what a part's derating covers (an
/// inverter above 40 °C, a motor above 3000 m) leaves the drives assembled with it out of the
/// candidates, each said with the reason; the drives bought whole stay.
#[test]
fn a_site_beyond_the_derating_tables_leaves_its_assembled_drives_out() {
    let base = edrill_scenario::study_example("design").unwrap().text;
    for (site, field) in [
        ("altitude = \"high\"", "site.altitude"),
        ("altitude = \"-10 m\"", "site.altitude"),
        ("ambient_temperature = \"45 K\"", "site.ambient_temperature"),
        (
            "ambient_temperature = \"70 degC\"",
            "site.ambient_temperature",
        ),
    ] {
        let text = format!("{base}\n[site]\n{site}\n");
        let e = parse("d.toml", &text, None).unwrap_err();
        assert_eq!(e.field, field, "{site}: {e}");
        assert!(e.line > 0, "{e}");
    }
    let shipped = shipped_catalogue();
    let assembled = 4 * 2 * (2 + 1);
    assert_eq!(
        shipped.motors.len()
            * shipped.inverters.len()
            * (shipped.rotary_gears.len() + shipped.mast_gears.len()),
        assembled
    );
    for (site, why) in [
        ("ambient_temperature = \"45 degC\"", "inverter"),
        ("altitude = \"3500 m\"", "at most 3000 m"),
    ] {
        let s = parse("d.toml", &format!("{base}\n[site]\n{site}\n"), None).unwrap();
        assert_eq!(s.catalogue.unfit.len(), assembled, "{site}");
        assert!(
            s.catalogue.unfit.iter().all(|p| p.why.contains(why)),
            "{:?}",
            s.catalogue.unfit
        );
        assert_eq!(s.catalogue.rotary.len(), shipped.rotary.len());
        assert_eq!(s.catalogue.mast.len(), shipped.mast.len());
    }
    let ok = format!("{base}\n[site]\naltitude = \"1500 m\"\nambient_temperature = \"35 degC\"\n");
    let s = parse("d.toml", &ok, None).unwrap();
    assert_eq!(s.limits.site.altitude, 1500.0);
    assert!(s.catalogue.unfit.is_empty());
    assert_eq!(s.catalogue.rotary.len(), shipped.rotary.len() + 16);
}

/// Modules of 0.1 C continuous discharge (5 kW per 50 kWh): the pack must be large enough
/// for the job's peak as well as its energy. The search still gives the brute force's rig, the
/// brute force finds smaller packs past their C-rate, and the chosen pack is larger than
/// without the limit.
#[test]
fn a_modules_c_rate_sizes_the_pack_for_the_jobs_peak() {
    let mut s = small();
    s.objectives = vec![Objective::Cost];
    s.limits.max_mass = None;
    s.catalogue.modules[0].max_count = 8;
    let free = edrill_study::design::design(&s, false, &mut Quiet).unwrap();
    s.catalogue.modules[0].c_rates = Some((0.1, f64::INFINITY));
    let fast = edrill_study::design::design(&s, false, &mut Quiet).unwrap();
    let brute = edrill_study::design::design(&s, true, &mut Quiet).unwrap();
    assert_eq!(summary(&fast), summary(&brute));
    assert!(
        brute
            .failures
            .iter()
            .any(|f| f.reason.contains("past its discharge C-rate")),
        "{:?}",
        brute.failures
    );
    assert!(
        fast.chosen[0].modules > free.chosen[0].modules,
        "{} vs {}",
        fast.chosen[0].modules,
        free.chosen[0].modules
    );
    s.catalogue.modules[0].c_rates = Some((f64::NAN, 1.0));
    assert!(edrill_study::design::design(&s, false, &mut Quiet).is_err());
}
