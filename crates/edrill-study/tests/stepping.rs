//! The adaptive job against the fixed 1 s steps it replaces ([`Stepping`]): every reported
//! figure of every embedded example with a job, on the grid and on its battery, within 0.1 %
//! (a state of charge within 0.1 % of the capacity), the same ending, and a job that stops
//! ending within one controller step of the fixed one. The mission's unit tests end jobs
//! mid-stroke on a limit and on an empty battery.

use edrill::mission::{Ending, Job, JobResult, Stepping};

/// Largest relative deviation allowed between the two steppings.
const TOLERANCE: f64 = 1e-3;

fn scenario(name: &str) -> edrill_scenario::Scenario {
    let e = edrill_scenario::example(name).expect("embedded");
    edrill_scenario::parse_str(e.name, e.text, None).expect("valid")
}

fn with(job: &Job, stepping: Stepping) -> Job {
    Job {
        stepping,
        ..job.clone()
    }
}

/// Every figure `edrill run` reports, by name.
fn figures(r: &JobResult) -> Vec<(String, f64)> {
    let mut out = vec![
        ("duration".to_string(), r.duration()),
        ("energy".into(), r.energy()),
        ("mean power".into(), r.mean_power()),
        ("peak power".into(), r.peak_power()),
        (
            "final SOC".into(),
            r.final_state_of_charge().unwrap_or(f64::NAN),
        ),
        (
            "lowest SOC".into(),
            r.lowest_state_of_charge().unwrap_or(f64::NAN),
        ),
    ];
    for (name, e) in r.energy_by_consumer().named() {
        out.push((format!("energy of {name}"), e));
    }
    for p in &r.phases {
        let at = |what: &str| format!("phase {} {what}", p.phase);
        out.extend([
            (at("start"), p.start),
            (at("duration"), p.duration),
            (at("energy"), p.energy),
            (at("mean power"), p.mean_power),
            (at("peak power"), p.peak_power),
            (at("busiest hour"), p.busiest_hour_energy.unwrap_or(0.0)),
            (at("rods"), p.rods_handled as f64),
        ]);
        for (name, e) in p.energy_by_consumer.named() {
            out.push((at(&format!("energy of {name}")), e));
        }
    }
    out
}

/// Relative deviation of `a` from the reference `f` (0 when both are missing, NaN).
fn deviation(a: f64, f: f64) -> f64 {
    if a == f || (a.is_nan() && f.is_nan()) {
        0.0
    } else {
        (a - f).abs() / f.abs().max(1e-300)
    }
}

#[test]
fn every_example_job_runs_adaptive_within_0_1_percent_of_the_fixed_steps() {
    // Per figure (the phases' together), the largest deviation over the examples.
    let mut worst: Vec<(String, f64)> = Vec::new();
    let mut checked = 0;
    for example in edrill_scenario::EXAMPLES {
        let s = scenario(example.name);
        let Some(job) = s.job() else { continue };
        assert_eq!(job.stepping, Stepping::Adaptive, "the default");
        for on_battery in [false, true] {
            let run = |stepping| {
                let mut pack = s.battery().expect("a pack");
                let source =
                    on_battery.then_some(&mut pack as &mut dyn edrill::mission::EnergySource);
                with(&job, stepping).simulate(source).expect("runs")
            };
            let (fixed, adaptive) = (run(Stepping::Fixed), run(Stepping::Adaptive));
            let case = format!("{} (battery: {on_battery})", example.name);
            assert_eq!(adaptive.ending, fixed.ending, "{case}");
            assert_eq!(adaptive.phases.len(), fixed.phases.len(), "{case}");
            let (a, f) = (figures(&adaptive), figures(&fixed));
            for ((name, x), (_, y)) in a.iter().zip(&f) {
                // A state of charge is a fraction of the capacity: 0.1 % of it (near empty, its
                // relative change means nothing).
                let d = if name.ends_with("SOC") && !(x.is_nan() && y.is_nan()) {
                    (x - y).abs()
                } else {
                    deviation(*x, *y)
                };
                assert!(
                    d <= TOLERANCE,
                    "{case}: {name} {x} adaptive against {y} fixed ({:.4} %)",
                    d * 100.0
                );
                let figure = match name.strip_prefix("phase ") {
                    Some(rest) => format!("phase {}", rest.split_once(' ').unwrap().1),
                    None => name.clone(),
                };
                match worst.iter_mut().find(|(n, _)| *n == figure) {
                    Some(w) => w.1 = w.1.max(d),
                    None => worst.push((figure, d)),
                }
            }
            // A job that stops ends within one controller step of the fixed one.
            if fixed.ending != Ending::Finished {
                let c = job.control_step;
                assert!(
                    (adaptive.duration() - fixed.duration()).abs() <= c + 1e-9,
                    "{case}"
                );
            }
            println!(
                "{case} {:?}: {} steps against {}",
                fixed.ending,
                adaptive.samples.len(),
                fixed.samples.len()
            );
            assert!(adaptive.samples.len() * 20 < fixed.samples.len(), "{case}");
            checked += 1;
        }
    }
    assert!(checked >= 4, "the reference and the crossing have jobs");
    for (figure, d) in &worst {
        println!("  {figure:<32} {:.5} %", d * 100.0);
    }
}
