//! The job simulation: bookkeeping, Figure 15/16 shapes as assertions, interruptions.

use super::state::{Activity, PhaseKind};
use super::*;
use crate::bore::HddDesign;
use crate::cutting::ToolFace;
use crate::units::rpm;
use approx::assert_relative_eq;

fn ream(se_kwh: f64) -> Pass {
    Pass {
        kind: PhaseKind::Reaming,
        tool: ToolFace::Reamer {
            diameter: 0.2,
            pilot_diameter: 0.08,
        },
        specific_energy: se_kwh * 3.6e6,
        tool_efficiency: 0.35,
        advance: 0.01,
        rotary_speed: rpm(80.0),
        thrust: 20e3,
        flow_factor: 4.0,
        flow: None,
        pipe: None,
    }
}

fn rods() -> crate::rods::Rods {
    crate::rods::Rods::from_tube(3.0, 0.073, 0.054, crate::rods::STEEL).unwrap()
}

/// The first `length` metres of the reference crossing, as a path of its own.
fn first_metres(length: f64) -> BorePath {
    let stations = HddDesign::reference_crossing()
        .path()
        .unwrap()
        .stations(1.0, length)
        .unwrap();
    BorePath::from_nodes(
        stations
            .iter()
            .map(|st| crate::bore::Node {
                s: st.s,
                inclination: st.inclination,
                azimuth: st.azimuth,
            })
            .collect(),
    )
    .unwrap()
}

fn job(phases: Vec<Phase>) -> Job {
    Job {
        path: HddDesign::reference_crossing().path().unwrap(),
        step: 1.0,
        string: DrillString::new(rods(), 1100.0, 0.3, 0.5, crate::friction::Model::SoftString)
            .unwrap(),
        phases,
        rig: crate::rig::Rig::reference(),
        pressure: crate::hydraulics::PressureModel::Linear {
            base_pressure: 10e5,
            loss_per_metre: 0.15e5,
        },
        traction_efficiency: 0.85,
        string_model: StringModel::QuasiStatic,
        handling: Handling::default(),
        auxiliaries: 1000.0,
        control_step: 1.0,
    }
}

fn stroke_runs(samples: &[ProfileStep]) -> Vec<&[ProfileStep]> {
    samples
        .chunk_by(|a, b| (a.activity == Activity::Stroke) == (b.activity == Activity::Stroke))
        .filter(|run| run[0].activity == Activity::Stroke)
        .collect()
}

#[test]
fn reaming_shows_figure_15_and_16() {
    let j = job(vec![Phase::Drilling(ream(10.0))]);
    let r = j.simulate(None).unwrap();
    assert_eq!(r.ending, Ending::Finished);
    let length = j.path.length();
    let rods = (length / 3.0).ceil() as usize;
    // One stroke per rod, one handling cycle between strokes: one dip per rod removed.
    let strokes = stroke_runs(&r.samples);
    assert_eq!(strokes.len(), rods);
    assert_eq!(r.phases[0].rods_handled, rods - 1);
    // Duration: the pulling time plus the handling cycles (closed form, 1e-9 relative).
    let cycle = 15.0 + 30.0 + 3.0 / 0.3 + 15.0;
    assert_relative_eq!(
        r.duration(),
        length / 0.01 + (rods - 1) as f64 * cycle,
        max_relative = 1e-9
    );
    // Figure 16: the mast runs a sawtooth, front to back on each stroke.
    for s in &strokes[..rods - 1] {
        assert_relative_eq!(s[0].mast_position, 3.0, epsilon = 1e-9);
        assert!(
            s.windows(2)
                .all(|w| w[1].mast_position < w[0].mast_position)
        );
    }
    // Figure 15: the pump falls strongly as the tool comes back (pressure ∝ string length), the
    // rotary is nearly flat and slightly falling.
    let mean = |run: &[ProfileStep], f: fn(&ProfileStep) -> f64| {
        run.iter().map(f).sum::<f64>() / run.len() as f64
    };
    let pump: Vec<f64> = strokes.iter().map(|s| mean(s, |x| x.power.pump)).collect();
    let rotary: Vec<f64> = strokes
        .iter()
        .map(|s| mean(s, |x| x.power.rotary))
        .collect();
    assert!(
        pump.windows(2).all(|w| w[1] < w[0]),
        "pump power falls stroke after stroke"
    );
    assert!(
        pump[0] > 2.5 * pump[rods - 2],
        "pump falls strongly: {} → {}",
        pump[0],
        pump[rods - 2]
    );
    assert!(
        rotary.windows(2).all(|w| w[1] <= w[0] + 1e-9),
        "rotary never rises"
    );
    assert!(
        rotary[rods - 2] > 0.95 * rotary[0],
        "rotary nearly flat: {} → {}",
        rotary[0],
        rotary[rods - 2]
    );
    // The dips: no pump flow and much less power while a rod is handled.
    let stroke_power = mean(strokes[0], |x| x.power.total());
    for s in r
        .samples
        .iter()
        .filter(|s| matches!(s.activity, Activity::Handling(_)))
    {
        assert_eq!(s.power.pump, 0.0);
        assert!(s.power.total() < 0.4 * stroke_power);
    }
}

#[test]
fn energy_bookkeeping_adds_up() {
    let site = SiteMove {
        distance: 100.0,
        traction: Traction::Given {
            speed: 0.8,
            power: 8000.0,
        },
        anchoring_time: 600.0,
        anchoring_power: 3000.0,
    };
    let pilot = Pass {
        kind: PhaseKind::PilotBore,
        tool: ToolFace::Pilot { diameter: 0.08 },
        advance: 2.0 / 60.0,
        rotary_speed: rpm(100.0),
        ..ream(10.0)
    };
    let j = job(vec![
        Phase::Installation(site.clone()),
        Phase::Drilling(pilot),
        Phase::ToolChange(1800.0),
        Phase::Drilling(ream(10.0)),
        Phase::Uninstall(site),
    ]);
    let r = j.simulate(None).unwrap();
    assert_eq!(r.ending, Ending::Finished);
    assert_eq!(r.phases.len(), 5);
    // Phase energies sum to the integral of the power series; durations to the job's.
    let integral: f64 = r.samples.iter().map(|s| s.power.total() * s.dt).sum();
    assert_relative_eq!(r.energy(), integral, max_relative = 1e-12);
    assert_relative_eq!(
        r.energy_by_consumer().total(),
        integral,
        max_relative = 1e-12
    );
    let durations: f64 = r.phases.iter().map(|p| p.duration).sum();
    assert_relative_eq!(durations, r.duration(), max_relative = 1e-12);
    // A timed phase by hand: the tool change draws auxiliaries + loader for 30 min.
    assert_relative_eq!(
        r.phases[2].energy,
        (1000.0 + 1500.0) * 1800.0,
        max_relative = 1e-12
    );
    // Installation: tracking 125 s at 8 kW/0.85 + 1 kW, then 600 s at 1 + 3 kW.
    let install = (8000.0 / 0.85 + 1000.0) * 125.0 + 4000.0 * 600.0;
    assert_relative_eq!(r.phases[0].energy, install, max_relative = 1e-9);
    // Mean, peak and hourly figures are consistent.
    for p in &r.phases {
        assert!(p.peak_power >= p.mean_power);
        assert!(p.max_hourly_energy <= p.energy + 1e-6);
        assert!(p.max_hourly_energy <= p.peak_power * 3600.0 + 1e-6);
    }
    // The pilot adds as many rods as the reaming removes.
    assert_eq!(r.phases[1].rods_handled, r.phases[3].rods_handled);
}

struct Tank {
    energy: f64,
    capacity: f64,
}

impl EnergySource for Tank {
    fn draw(&mut self, power: f64, dt: f64, _anchored: bool) -> Option<f64> {
        self.energy -= power * dt;
        (self.energy > 0.0).then_some(self.energy / self.capacity)
    }
}

#[test]
fn an_empty_battery_ends_the_job_cleanly() {
    let j = job(vec![Phase::Drilling(ream(10.0))]);
    let full = j.simulate(None).unwrap();
    let mut tank = Tank {
        energy: 0.5 * full.energy(),
        capacity: 0.5 * full.energy(),
    };
    let r = j.simulate(Some(&mut tank)).unwrap();
    assert_eq!(r.ending, Ending::Interrupted(Interruption::BatteryEmpty));
    // It ran out when half the job's energy was drawn (within one step's energy).
    let drawn: f64 = r.samples.iter().map(|s| s.power.total() * s.dt).sum();
    assert!((drawn - 0.5 * full.energy()).abs() < 50e3, "{drawn}");
    assert!(
        r.samples
            .iter()
            .all(|s| s.state_of_charge.is_some() || s.t == r.samples.last().unwrap().t)
    );
}

#[test]
fn a_blocked_tool_ends_the_job_with_the_reason() {
    // SE 30 kWh/m³ at 0.6 m/min needs ~81 kW at the tool: far beyond the 28 kW rotary.
    let j = job(vec![Phase::Drilling(ream(30.0))]);
    let r = j.simulate(None).unwrap();
    match &r.ending {
        Ending::Interrupted(Interruption::RotaryLimit {
            needed_nm,
            available_nm,
            ..
        }) => assert!(needed_nm > available_nm),
        other => panic!("{other:?}"),
    }
    assert!(r.samples.iter().all(|s| s.power.total().is_finite()));
}

#[test]
fn bad_jobs_are_refused() {
    assert_eq!(job(vec![]).simulate(None), Err(MissionError::Empty));
    let mut j = job(vec![Phase::ToolChange(10.0)]);
    j.control_step = 0.0;
    assert!(matches!(
        j.simulate(None),
        Err(MissionError::NotPositive { .. })
    ));
    let j = job(vec![Phase::Drilling(Pass {
        advance: 0.0,
        ..ream(10.0)
    })]);
    assert!(matches!(
        j.simulate(None),
        Err(MissionError::BadPhase { phase: 0, .. })
    ));
    let j = job(vec![Phase::ToolChange(-1.0)]);
    assert!(matches!(
        j.simulate(None),
        Err(MissionError::BadPhase { .. })
    ));
}

#[test]
fn pipe_pull_adds_to_the_rig_force_as_it_goes_in() {
    use crate::pullback::{PipeFill, ProductPipe, PullbackGeometry, PullbackInput};
    let design = HddDesign::reference_crossing();
    let pull = Pullback::new(PullbackInput {
        geometry: PullbackGeometry::from_design(&design, 10.0).unwrap(),
        pipe: ProductPipe {
            outer_diameter: 0.16,
            inner_diameter: 0.131,
            weight_in_air: 66.0,
            fill: PipeFill::Empty,
        },
        fluid_density: 1100.0,
        hole_diameter: 0.2,
        ground_friction: 0.1,
        borehole_friction: 0.3,
        hydrokinetic_pressure: crate::pullback::HYDROKINETIC_PRESSURE,
    })
    .unwrap();
    let pullback = Pass {
        kind: PhaseKind::Pullback,
        specific_energy: 0.0,
        advance: 2.0 / 60.0,
        // Within the pump's flow limit (4 would ask 211 L/min of a 200 L/min pump).
        flow_factor: 2.0,
        pipe: Some(pull),
        ..ream(10.0)
    };
    let plain = job(vec![Phase::Drilling(Pass {
        pipe: None,
        ..pullback.clone()
    })])
    .simulate(None)
    .unwrap();
    let piped = job(vec![Phase::Drilling(pullback)]).simulate(None).unwrap();
    // Both run (a step over the pump's flow limit would end them before any stroke).
    assert_eq!(plain.ending, Ending::Finished);
    assert_eq!(piped.ending, Ending::Finished);
    let j_length = || HddDesign::reference_crossing().path().unwrap().length();
    let last_stroke = |r: &JobResult| {
        *r.samples
            .iter()
            .rev()
            .find(|s| s.activity == Activity::Stroke)
            .unwrap()
    };
    let (a, b) = (last_stroke(&plain), last_stroke(&piped));
    // The pipe's F1962 pull at that point adds to the tool force; at the rig the soft-string
    // carries it with capstan friction, so the rig sees at least the pull itself.
    let pulled_in = j_length() - b.tool_position;
    let expected = pull.pull_at(pulled_in).unwrap();
    assert!(expected > 0.0);
    assert!(
        b.rig_force - a.rig_force >= 0.99 * expected,
        "{} vs {} (pull {expected})",
        b.rig_force,
        a.rig_force
    );
}

#[test]
fn the_packs_charge_follows_the_same_power_series() {
    use crate::battery::{Charger, Pack, SocCounter};
    // Lossless 500 kWh pack, no charger: stored energy falls by exactly Σ P·dt (1e-9 relative).
    let j = job(vec![Phase::Drilling(ream(10.0))]);
    let pack = Pack::lossless(500.0 * 3.6e6);
    let mut counter = SocCounter::new(&pack, Charger::NONE, 1.0).unwrap();
    let r = j.simulate(Some(&mut counter)).unwrap();
    assert_eq!(r.ending, Ending::Finished);
    let drawn: f64 = r.samples.iter().map(|s| s.power.total() * s.dt).sum();
    assert_relative_eq!(
        pack.capacity() - counter.stored_energy(),
        drawn,
        max_relative = 1e-9
    );
    let last = r.samples.last().unwrap().state_of_charge.unwrap();
    assert_relative_eq!(last, 1.0 - drawn / pack.capacity(), max_relative = 1e-9);
    // A charger larger than every load never lets the charge fall.
    let mut topped = SocCounter::new(&pack, Charger::new(60e3).unwrap(), 0.5).unwrap();
    let r = j.simulate(Some(&mut topped)).unwrap();
    let soc: Vec<f64> = r.samples.iter().filter_map(|s| s.state_of_charge).collect();
    assert!(soc.windows(2).all(|w| w[1] >= w[0] - 1e-12));
}

#[test]
fn the_dynamic_string_agrees_with_the_rigid_one_on_a_well_lubricated_ream() {
    // A 54 m string: two strokes run dynamic (down to MIN_DYNAMIC_STRING), the rest rigid. The
    // torsion model's mean rotary power lies within 5 % of the quasi-static one (spin-up
    // transients and small oscillations aside); the rod cycle is unchanged.
    let pass = Pass {
        advance: 0.45 / 60.0,
        ..ream(10.0)
    };
    let mut quasi = job(vec![Phase::Drilling(pass)]);
    quasi.path = first_metres(54.0);
    let mut dynamic = quasi.clone();
    dynamic.string_model = StringModel::Dynamic(StringDynamics::reference(3));
    let a = quasi.simulate(None).unwrap();
    let b = dynamic.simulate(None).unwrap();
    assert_eq!(b.ending, Ending::Finished);
    assert_eq!(stroke_runs(&a.samples).len(), stroke_runs(&b.samples).len());
    let mean = |r: &JobResult| {
        let s: Vec<&ProfileStep> = r
            .samples
            .iter()
            .filter(|s| s.activity == Activity::Stroke)
            .collect();
        s.iter().map(|x| x.power.rotary * x.dt).sum::<f64>() / s.iter().map(|x| x.dt).sum::<f64>()
    };
    let (pa, pb) = (mean(&a), mean(&b));
    assert!(
        (pb - pa).abs() < 0.05 * pa,
        "rigid {pa:.0} W, dynamic {pb:.0} W"
    );
}

#[test]
fn the_dynamic_string_reports_the_blockage() {
    let mut j = job(vec![Phase::Drilling(ream(30.0))]);
    j.string = j.string.with_friction(0.5, 1.0).unwrap();
    j.string_model = StringModel::Dynamic(StringDynamics::reference(3));
    let r = j.simulate(None).unwrap();
    match &r.ending {
        Ending::Interrupted(why @ Interruption::ToolStalled { windup_rad, .. }) => {
            assert!(*windup_rad > 1.0, "{why}");
            assert!(why.to_string().contains("tool stalled"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn zero_length_phases_are_skipped_not_read_as_an_empty_battery() {
    use crate::battery::{Charger, Pack, SocCounter};
    // A real pack refuses a step of no length; the job must not draw one.
    let still = SiteMove {
        distance: 0.0,
        traction: Traction::Given {
            speed: 0.8,
            power: 8000.0,
        },
        anchoring_time: 0.0,
        anchoring_power: 3000.0,
    };
    let j = job(vec![
        Phase::Installation(still.clone()),
        Phase::ToolChange(0.0),
        Phase::Drilling(ream(10.0)),
        Phase::ToolChange(0.0),
        Phase::Uninstall(still),
    ]);
    let pack = Pack::lossless(500.0 * 3.6e6);
    let mut counter = SocCounter::new(&pack, Charger::NONE, 1.0).unwrap();
    let r = j.simulate(Some(&mut counter)).unwrap();
    assert_eq!(r.ending, Ending::Finished);
    // Only the ream ran; the empty phases have no samples and no summary.
    assert!(r.samples.iter().all(|s| s.phase == 2 && s.dt > 0.0));
    assert_eq!(r.phases.len(), 1);
    assert!(r.final_state_of_charge().unwrap() > 0.5);
}

#[test]
fn a_step_over_a_limit_ends_the_job_before_its_energy_is_drawn() {
    use crate::battery::{Charger, Pack, SocCounter};
    // 1e6 kWh/m³: the first stroke step needs far more than the rotary gives, and far more
    // energy than a 200 kWh pack holds. The limit ends the job, not the battery.
    let j = job(vec![Phase::ToolChange(60.0), Phase::Drilling(ream(1e6))]);
    let pack = Pack::lossless(200.0 * 3.6e6);
    let mut counter = SocCounter::new(&pack, Charger::NONE, 1.0).unwrap();
    let r = j.simulate(Some(&mut counter)).unwrap();
    match &r.ending {
        Ending::Interrupted(
            Interruption::RotaryLimit { .. } | Interruption::CutNotSplit { .. },
        ) => {}
        other => panic!("{other:?}"),
    }
    // Nothing of the refused step was drawn: only the tool change's 60 s.
    let drawn = pack.capacity() - counter.stored_energy();
    assert_relative_eq!(drawn, (1000.0 + 1500.0) * 60.0, max_relative = 1e-9);
    assert!(r.samples.iter().all(|s| s.activity != Activity::Stroke));
    // Without a battery the same limit ends it the same way.
    assert_eq!(j.simulate(None).unwrap().ending, r.ending);
}
