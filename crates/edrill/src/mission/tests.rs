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
        strata: None,
        tool_efficiency: 0.35,
        advance: 0.01,
        rotary_speed: rpm(80.0),
        thrust: 20e3,
        law: crate::cutting::CuttingLaw::Paper,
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
        stepping: Stepping::Adaptive,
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
        turning: std::f64::consts::FRAC_PI_2,
        turn_radius: 8.0,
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
    // Installation: tracking 125 s and a quarter turn of 8 m radius (4π m at 0.8 m/s) at
    // 8 kW/0.85 + 1 kW, then 600 s at 1 + 3 kW.
    let turn = 4.0 * std::f64::consts::PI / 0.8;
    let install = (8000.0 / 0.85 + 1000.0) * (125.0 + turn) + 4000.0 * 600.0;
    assert_relative_eq!(r.phases[0].energy, install, max_relative = 1e-9);
    // Mean, peak and hourly figures are consistent.
    for p in &r.phases {
        assert!(p.peak_power >= p.mean_power);
        assert_eq!(p.busiest_hour_energy.is_some(), p.duration >= 3600.0);
        if let Some(e) = p.busiest_hour_energy {
            assert!(e <= p.energy + 1e-6);
            assert!(e <= p.peak_power * 3600.0 + 1e-6);
            assert!(e >= p.mean_power * 3600.0 - 1e-6);
        }
    }
    // The pilot adds as many rods as the reaming removes.
    assert_eq!(r.phases[1].rods_handled, r.phases[3].rods_handled);
    // Away from the tracks, the drives' electrical inputs and the auxiliaries are the whole
    // draw (1e-12), and each input is its output over the drive's efficiency, plus its no-load
    // loss while it delivers (the presets': 2.5 % of their ratings).
    let input = |d: &crate::rig::Drive, output: f64| {
        if output > 0.0 {
            output / (d.gearbox.efficiency * d.motor_efficiency) + d.no_load_loss
        } else {
            0.0
        }
    };
    assert_relative_eq!(j.rig.rotary.no_load_loss, 0.025 * 9000.0 * rpm(30.0));
    assert_relative_eq!(j.rig.mast.no_load_loss, 0.025 * 25e3);
    assert_relative_eq!(j.rig.pump_drive.no_load_loss, 0.025 * 30e3);
    let mut running = 0;
    for s in r
        .samples
        .iter()
        .filter(|s| !matches!(s.activity, Activity::Tracking | Activity::Positioning))
    {
        let d = s.power.drive_inputs(&j.rig);
        assert_relative_eq!(
            d.rotary + d.mast + d.pump + s.power.auxiliaries,
            s.power.total(),
            max_relative = 1e-12
        );
        let p = &s.power;
        assert_relative_eq!(
            d.rotary,
            input(&j.rig.rotary, p.rotary),
            max_relative = 1e-12
        );
        assert_relative_eq!(d.mast, input(&j.rig.mast, p.mast), max_relative = 1e-12);
        assert_relative_eq!(
            d.pump,
            input(&j.rig.pump_drive, p.pump),
            max_relative = 1e-12
        );
        running += usize::from(p.rotary > 0.0 && p.pump > 0.0);
    }
    assert!(
        running > 100,
        "{running} steps with the rotary and the pump running"
    );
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
    assert_eq!(job(vec![]).simulate(None), Err(Error::NoPhases));
    let mut j = job(vec![Phase::ToolChange(10.0)]);
    j.control_step = 0.0;
    assert!(matches!(j.simulate(None), Err(Error::Invalid { .. })));
    let j = job(vec![Phase::Drilling(Pass {
        advance: 0.0,
        ..ream(10.0)
    })]);
    assert!(matches!(
        j.simulate(None),
        Err(Error::BadPhase { phase: 0, .. })
    ));
    let j = job(vec![Phase::ToolChange(-1.0)]);
    let e = j.simulate(None).unwrap_err();
    assert!(matches!(e, Error::BadPhase { .. }));
    // The phase in words, as a driller says it.
    assert!(e.to_string().starts_with("phase 0 (tool change): "), "{e}");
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
fn the_bit_rock_job_is_the_papers_job_at_the_laws_thrust() {
    // Both laws spend SE·A·v/η at the tool; at the thrust the bit-rock law gives for the pass's
    // (v, ω), the paper's law gives the same torque, so the two jobs are the same (1e-9).
    use crate::cutting::{BitContact, BitRock, CuttingLaw};
    let contact = BitContact::default();
    let ream = ream(10.0);
    let law = BitRock::new(
        ream.tool,
        contact.params(ream.specific_energy, ream.tool_efficiency),
    )
    .unwrap();
    let thrust = law.loads(ream.advance, ream.rotary_speed).unwrap().thrust;
    assert!((thrust - 20e3).abs() > 1e3, "a thrust of its own: {thrust}");
    let bit_rock = job(vec![Phase::Drilling(Pass {
        law: CuttingLaw::BitRock(contact),
        thrust: f64::NAN, // not used by the bit-rock law
        ..ream.clone()
    })]);
    let paper = job(vec![Phase::Drilling(Pass { thrust, ..ream })]);
    let (a, b) = (
        bit_rock.simulate(None).unwrap(),
        paper.simulate(None).unwrap(),
    );
    assert_eq!(a.ending, Ending::Finished);
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_relative_eq!(
            x.rig_force,
            y.rig_force,
            max_relative = 1e-9,
            epsilon = 1e-6
        );
        assert_relative_eq!(
            x.rig_torque,
            y.rig_torque,
            max_relative = 1e-9,
            epsilon = 1e-6
        );
        assert_relative_eq!(x.power.total(), y.power.total(), max_relative = 1e-9);
    }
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
    // The profile logs the string's own speeds: the rotary's torque stays within the drive's
    // envelope at the speed it turns (1e-9), and its output, the mean over the step of the
    // model's `T·ω`, within the drive's rated power (1e-9). (The crossing's dynamic job, where the rotary slows into the stall, is
    // `the_crossings_dynamic_job_keeps_its_rotary_within_its_envelope` in the CLI's tests.)
    let strokes: Vec<&ProfileStep> = r
        .samples
        .iter()
        .filter(|s| s.activity == Activity::Stroke)
        .collect();
    for s in strokes {
        let limit = j.rig.rotary.max_output_effort(s.rotary_speed);
        assert!(
            s.rig_torque <= limit * (1.0 + 1e-9),
            "{} > {limit}",
            s.rig_torque
        );
        let rated = j.rig.rotary.rated_output_power();
        assert!(
            (0.0..=rated * (1.0 + 1e-9)).contains(&s.power.rotary),
            "{} W against {rated} W",
            s.power.rotary
        );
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
        turning: 0.0,
        turn_radius: 8.0,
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

/// The job with the fixed 1 s steps.
fn fixed(j: &Job) -> Job {
    Job {
        stepping: Stepping::Fixed,
        ..j.clone()
    }
}

fn pilot() -> Pass {
    Pass {
        kind: PhaseKind::PilotBore,
        tool: ToolFace::Pilot { diameter: 0.08 },
        advance: 2.0 / 60.0,
        rotary_speed: rpm(100.0),
        ..ream(10.0)
    }
}

/// A step of `dt` s at `power` W from `t`.
fn flat(t: f64, dt: f64, power: f64) -> ProfileStep {
    ProfileStep {
        t,
        dt,
        phase: 0,
        activity: Activity::Setup,
        tool_position: 0.0,
        mast_position: 0.0,
        axial_speed: 0.0,
        rotary_speed: 0.0,
        rig_force: 0.0,
        rig_torque: 0.0,
        pump_pressure: 0.0,
        flow: 0.0,
        power: Consumers {
            auxiliaries: power,
            ..Default::default()
        },
        peak_power: power,
        state_of_charge: None,
    }
}

#[test]
fn the_window_energy_is_the_largest_over_every_window_start() {
    // Steps of 0.3 s to 20 min at 0-30 kW (a fixed pseudo-random series), 12 h in all.
    let mut seed = 12345u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut run = Vec::new();
    let mut t = 100.0;
    while t < 100.0 + 12.0 * 3600.0 {
        let dt = if next() < 0.3 {
            0.3 + next()
        } else {
            1200.0 * next()
        };
        run.push(flat(t, dt, 30e3 * next()));
        t += dt;
    }
    let window = 3600.0;
    let exact = max_window_energy(&run, window).unwrap();
    // Brute force: the energy of the window starting every 0.25 s, by the overlap with every
    // step. It can miss the best start by 0.25 s, i.e. 0.25 s of the highest power at most.
    let energy_from = |a: f64| -> f64 {
        run.iter()
            .map(|s| {
                let overlap = (s.t + s.dt).min(a + window) - s.t.max(a);
                s.power.total() * overlap.max(0.0)
            })
            .sum()
    };
    let (start, end) = (run[0].t, t);
    let grid = 0.25;
    let brute = (0..)
        .map(|k| start + k as f64 * grid)
        .take_while(|a| a + window <= end)
        .map(energy_from)
        .fold(0.0, f64::max);
    assert!(exact >= brute - 1e-6, "{exact} J < {brute} J");
    assert!(exact - brute <= 30e3 * grid, "{exact} J vs {brute} J");
    // And it is a window's energy: the best window with an edge on a boundary (1e-9 relative).
    let edges = run
        .iter()
        .map(|s| s.t)
        .chain(run.iter().map(|s| s.t + s.dt - window))
        .filter(|&a| a >= start && a + window <= end);
    let on_edges = edges.map(energy_from).fold(0.0, f64::max);
    assert_relative_eq!(exact, on_edges, max_relative = 1e-9);
    // A run exactly as long as the window gives its whole energy; a shorter one has no such hour.
    let short = &run[..3];
    let total: f64 = short.iter().map(|s| s.power.total() * s.dt).sum();
    let span = short[2].t + short[2].dt - short[0].t;
    let whole = max_window_energy(short, span).unwrap();
    assert_relative_eq!(whole, total, max_relative = 1e-12);
    assert_eq!(max_window_energy(short, span * 1.01), None);
    assert_eq!(max_window_energy(&[], window), None);
}

#[test]
fn a_timed_activity_takes_one_step_for_its_whole_timer() {
    let site = SiteMove {
        distance: 100.0,
        traction: Traction::Given {
            speed: 0.8,
            power: 8000.0,
        },
        anchoring_time: 600.0,
        anchoring_power: 3000.0,
        turning: 0.0,
        turn_radius: 8.0,
    };
    let j = job(vec![Phase::Installation(site), Phase::ToolChange(1800.0)]);
    let a = j.simulate(None).unwrap();
    let f = fixed(&j).simulate(None).unwrap();
    // Tracking 125 s, anchoring 600 s, tool change 1800 s: three steps, against 2525 of 1 s.
    assert_eq!(a.samples.len(), 3);
    assert_eq!(f.samples.len(), 2525);
    // Constant power: the same energies and durations (1e-12 relative).
    for (p, q) in a.phases.iter().zip(&f.phases) {
        assert_relative_eq!(p.energy, q.energy, max_relative = 1e-12);
        assert_relative_eq!(p.duration, q.duration, max_relative = 1e-12);
        assert_eq!(p.busiest_hour_energy, None);
        assert_eq!(q.busiest_hour_energy, None);
    }
    // The battery's samples hold each step's power to the last second of it.
    let series = a.power_samples();
    assert_eq!(series.len(), 2 * 3 + 1);
    assert_eq!(series[1].time, 124.0);
    assert_eq!(series[1].load, series[0].load);
}

#[test]
fn adaptive_strokes_match_the_fixed_steps_within_0_1_percent() {
    let pipe_free_pullback = Pass {
        kind: PhaseKind::Pullback,
        specific_energy: 0.0,
        advance: 2.0 / 60.0,
        flow_factor: 2.0,
        ..ream(10.0)
    };
    let j = job(vec![
        Phase::Drilling(pilot()),
        Phase::ToolChange(1800.0),
        Phase::Drilling(ream(10.0)),
        Phase::ToolChange(1800.0),
        Phase::Drilling(pipe_free_pullback),
    ]);
    let a = j.simulate(None).unwrap();
    let f = fixed(&j).simulate(None).unwrap();
    assert_eq!(a.ending, Ending::Finished);
    assert_eq!(f.ending, Ending::Finished);
    assert!(a.samples.len() * 20 < f.samples.len());
    // Same strokes and rods; the same duration to round-off (the steps end where the strokes do).
    assert_eq!(stroke_runs(&a.samples).len(), stroke_runs(&f.samples).len());
    assert_relative_eq!(a.duration(), f.duration(), max_relative = 1e-12);
    let close = |x: f64, y: f64| assert_relative_eq!(x, y, max_relative = 1e-3);
    close(a.energy(), f.energy());
    close(a.peak_power(), f.peak_power());
    for (p, q) in a.phases.iter().zip(&f.phases) {
        assert_eq!(p.rods_handled, q.rods_handled);
        close(p.energy, q.energy);
        close(p.peak_power, q.peak_power);
        assert_eq!(
            p.busiest_hour_energy.is_some(),
            q.busiest_hour_energy.is_some()
        );
        if let (Some(x), Some(y)) = (p.busiest_hour_energy, q.busiest_hour_energy) {
            close(x, y);
        }
        close(p.energy_by_consumer.rotary, q.energy_by_consumer.rotary);
        close(p.energy_by_consumer.pump, q.energy_by_consumer.pump);
        close(p.energy_by_consumer.mast, q.energy_by_consumer.mast);
    }
}

/// The stroke the job ended in (its samples' phase and tool position at the end), and when.
fn end_of(r: &JobResult) -> (Activity, f64) {
    let last = r.samples.last().unwrap();
    (last.activity, r.duration())
}

#[test]
fn a_limit_met_mid_stroke_ends_both_steppings_alike() {
    // The pump's pressure (10 bar + 0.15 bar/m) reaches its limit with 100.4 m of string in
    // the hole, 1.4 m into a pilot stroke: the long step that would cross it is not taken.
    let mut j = job(vec![Phase::Drilling(pilot())]);
    j.rig.pump.max_pressure = 10e5 + 0.15e5 * 100.4;
    let a = j.simulate(None).unwrap();
    let f = fixed(&j).simulate(None).unwrap();
    for r in [&a, &f] {
        assert!(
            matches!(
                r.ending,
                Ending::Interrupted(Interruption::PumpLimit {
                    limit: crate::hydraulics::PumpLimit::Pressure,
                    ..
                })
            ),
            "{:?}",
            r.ending
        );
        assert_eq!(end_of(r).0, Activity::Stroke);
    }
    // The controller steps after the refused long step fall on the fixed run's times: the
    // same end to round-off (within one controller step is what is asked).
    assert!(
        (a.duration() - f.duration()).abs() <= 1e-6,
        "{} vs {}",
        a.duration(),
        f.duration()
    );
    let tool = |r: &JobResult| r.samples.last().unwrap().tool_position;
    assert!((tool(&a) - 100.4).abs() < 2.0 / 60.0 + 1e-9);
    assert_relative_eq!(a.energy(), f.energy(), max_relative = 1e-3);
}

#[test]
fn a_battery_that_empties_mid_stroke_ends_both_steppings_alike() {
    use crate::battery::{Charger, Pack, SocCounter};
    let j = job(vec![
        Phase::Drilling(pilot()),
        Phase::ToolChange(1800.0),
        Phase::Drilling(ream(10.0)),
    ]);
    // A pack that holds the energy drawn up to the middle of the 30th ream stroke.
    let f = fixed(&j).simulate(None).unwrap();
    let stroke = stroke_runs(&f.samples)
        .into_iter()
        .filter(|s| s[0].phase == 2)
        .nth(30)
        .unwrap();
    let middle = stroke[stroke.len() / 2].t;
    let usable: f64 = f
        .samples
        .iter()
        .take_while(|s| s.t < middle)
        .map(|s| s.power.total() * s.dt)
        .sum();
    let pack = Pack::lossless(usable);
    let run = |j: &Job| {
        let mut counter = SocCounter::new(&pack, Charger::NONE, 1.0).unwrap();
        j.simulate(Some(&mut counter)).unwrap()
    };
    let (a, f) = (run(&j), run(&fixed(&j)));
    for r in [&a, &f] {
        assert_eq!(r.ending, Ending::Interrupted(Interruption::BatteryEmpty));
        assert_eq!(end_of(r).0, Activity::Stroke);
        assert!(
            (r.duration() - middle).abs() <= 2.0,
            "{} vs {middle}",
            r.duration()
        );
    }
    // Within one controller step of each other.
    assert!(
        (a.duration() - f.duration()).abs() <= 1.0 + 1e-9,
        "{} vs {}",
        a.duration(),
        f.duration()
    );
    assert!(a.samples.len() * 20 < f.samples.len());
}

#[test]
fn a_battery_that_empties_in_a_timed_activity_ends_within_its_second() {
    use crate::battery::{Charger, Pack, SocCounter};
    // 2.5 kW for an hour's tool change from a 1000 s pack: out at 1000 s.
    let j = job(vec![Phase::ToolChange(3600.0)]);
    let pack = Pack::lossless(2500.0 * 1000.5);
    let run = |j: &Job| {
        let mut counter = SocCounter::new(&pack, Charger::NONE, 1.0).unwrap();
        j.simulate(Some(&mut counter)).unwrap()
    };
    let (a, f) = (run(&j), run(&fixed(&j)));
    assert_eq!(a.ending, Ending::Interrupted(Interruption::BatteryEmpty));
    assert_eq!(f.ending, a.ending);
    assert_eq!(a.duration(), f.duration());
    assert_eq!(a.duration(), 1001.0);
}

#[test]
fn an_equivalent_circuit_pack_that_empties_ends_both_steppings_alike() {
    use crate::battery::ecm::{AH, Chemistry, EcmPack, EcmState, PackLimit};
    // 16 × 12 LFP cells of 20 Ah (about 11 kWh usable), allowed 5 C: empty while reaming.
    let j = job(vec![
        Phase::ToolChange(600.0),
        Phase::Drilling(pilot()),
        Phase::Drilling(ream(10.0)),
    ]);
    let mut pack = EcmPack::typical(Chemistry::Lfp, 20.0 * AH, 16, 12).unwrap();
    pack.cell.max_discharge_c_rate = 5.0;
    let run = |j: &Job| {
        let mut state = EcmState::new(&pack, 0.0, 1.0).unwrap();
        let r = j.simulate(Some(&mut state)).unwrap();
        (r, state.run().soc)
    };
    let ((a, soc_a), (f, soc_f)) = (run(&j), run(&fixed(&j)));
    for r in [&a, &f] {
        match &r.ending {
            Ending::Interrupted(Interruption::PackLimit { limit, .. }) => {
                assert!(matches!(limit, PackLimit::Empty { .. }), "{limit}")
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(end_of(r).0, Activity::Stroke);
    }
    assert!(
        (a.duration() - f.duration()).abs() <= 1.0 + 1e-9,
        "{} vs {}",
        a.duration(),
        f.duration()
    );
    assert!((soc_a - soc_f).abs() < 1e-3);
    assert!(a.samples.len() * 10 < f.samples.len());
}

#[test]
fn an_observer_follows_the_job_and_can_stop_it() {
    // The progress an observer sees never goes back and reaches the job's end; answering
    // `Break` stops the job at the step it was told of, with that step's time.
    let j = job(vec![Phase::Drilling(ream(10.0))]);
    let full = j.simulate(None).unwrap();
    let mut seen: Vec<(f64, f64)> = Vec::new();
    j.simulate_observed(None, &mut |p| {
        seen.push((p.time, p.fraction()));
        ControlFlow::Continue(())
    })
    .unwrap();
    assert!(
        seen.windows(2)
            .all(|w| w[1].0 >= w[0].0 && w[1].1 >= w[0].1)
    );
    assert!(seen.last().unwrap().1 > 0.99, "{:?}", seen.last());
    let stop_at = seen[seen.len() / 2].0;
    let stopped = j.simulate_observed(None, &mut |p| {
        if p.time >= stop_at {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    match stopped {
        Err(Error::Cancelled { t }) => {
            assert_eq!(t, stop_at);
            assert!(t < full.duration());
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn an_observer_stops_a_dynamic_stroke_inside_its_integration() {
    // With the dynamic string the observer is also asked along each stroke's torsion run (the
    // same progress, repeated): answering `Break` there stops the job at that stroke's start,
    // before the stroke's first sample.
    let pass = Pass {
        advance: 0.45 / 60.0,
        ..ream(10.0)
    };
    let mut j = job(vec![Phase::Drilling(pass)]);
    j.path = first_metres(54.0);
    j.string_model = StringModel::Dynamic(StringDynamics::reference(3));
    let mut last: Option<JobProgress> = None;
    let mut repeats = 0;
    let stopped = j.simulate_observed(None, &mut |p| {
        if last == Some(p) {
            repeats += 1;
            if repeats == 5 {
                return ControlFlow::Break(());
            }
        }
        last = Some(p);
        ControlFlow::Continue(())
    });
    match stopped {
        Err(Error::Cancelled { t }) => assert_eq!(Some(t), last.map(|p| p.time)),
        other => panic!("{other:?}"),
    }
    assert_eq!(repeats, 5);
}

#[test]
fn the_drives_no_load_losses_cost_their_running_time_and_change_nothing_else() {
    // The same pilot and ream with the presets' no-load losses and without. Closed form: the
    // strokes run all three drives for L/v each pass; per rod, the rotary runs to break and
    // make a joint and the mast to return the carriage (1e-9). The outputs are unchanged.
    let plan = vec![
        Phase::Drilling(pilot()),
        Phase::ToolChange(1800.0),
        Phase::Drilling(ream(10.0)),
    ];
    let with = job(plan.clone());
    let mut without = job(plan);
    for d in [
        &mut without.rig.rotary,
        &mut without.rig.mast,
        &mut without.rig.pump_drive,
    ] {
        d.no_load_loss = 0.0;
    }
    let (a, b) = (
        with.simulate(None).unwrap(),
        without.simulate(None).unwrap(),
    );
    assert_eq!(a.samples.len(), b.samples.len());
    for (s, t) in a.samples.iter().zip(&b.samples) {
        assert_eq!(s.power.rotary, t.power.rotary);
        assert_eq!(s.power.mast, t.power.mast);
        assert_eq!(s.power.pump, t.power.pump);
    }
    let (rig, h) = (&with.rig, &with.handling);
    let all = rig.rotary.no_load_loss + rig.mast.no_load_loss + rig.pump_drive.no_load_loss;
    let length = with.path.length();
    let mut expected = 0.0;
    for (p, pass) in [(&a.phases[0], pilot()), (&a.phases[2], ream(10.0))] {
        let rods = p.rods_handled as f64;
        expected += length / pass.advance * all
            + rods * (h.break_time + h.make_time) * rig.rotary.no_load_loss
            + rods * 3.0 / h.mast_return_speed * rig.mast.no_load_loss;
    }
    assert_relative_eq!(a.energy() - b.energy(), expected, max_relative = 1e-9);
    assert_relative_eq!(a.phases[1].energy, b.phases[1].energy, max_relative = 1e-15);
}

fn trip_in() -> Pass {
    Pass {
        kind: PhaseKind::TripIn,
        tool: ToolFace::Pilot { diameter: 0.2 },
        specific_energy: 0.0,
        strata: None,
        tool_efficiency: 1.0,
        advance: 10.0 / 60.0,
        rotary_speed: rpm(20.0),
        thrust: 0.0,
        law: crate::cutting::CuttingLaw::Paper,
        flow_factor: 0.0,
        flow: Some(0.0),
        pipe: None,
    }
}

#[test]
fn a_trip_in_runs_the_rods_back_out_cutting_nothing_in_closed_form_time() {
    // After a ream the rods run out again, one added per stroke as in the pilot: as many rods
    // as the ream removed, in L/v plus a pilot's rod cycle per rod (1e-9), the pump off, the
    // tool at the exit; the rotary and the mast deliver only the string's drag.
    let j = job(vec![
        Phase::Drilling(ream(10.0)),
        Phase::Drilling(trip_in()),
    ]);
    let r = j.simulate(None).unwrap();
    assert_eq!(r.ending, Ending::Finished);
    let (ream_phase, trip) = (&r.phases[0], &r.phases[1]);
    assert_eq!(trip.kind, PhaseKind::TripIn);
    assert_eq!(trip.rods_handled, ream_phase.rods_handled);
    let h = &j.handling;
    let cycle = h.break_time + 3.0 / h.mast_return_speed + h.loader_time + h.make_time;
    assert_relative_eq!(
        trip.duration,
        j.path.length() / trip_in().advance + trip.rods_handled as f64 * cycle,
        max_relative = 1e-9
    );
    let samples: Vec<_> = r.samples.iter().filter(|s| s.phase == 1).collect();
    assert!(samples.iter().all(|s| s.power.pump == 0.0 && s.flow == 0.0));
    let last = samples.last().unwrap();
    assert_eq!(last.activity, Activity::Stroke);
    assert_relative_eq!(
        last.tool_position + trip_in().advance * last.dt,
        j.path.length(),
        max_relative = 1e-9
    );
    // The string's drag only: far below the ream's cut (the stroke's rotary power).
    let most = |p: usize| {
        (r.samples
            .iter()
            .filter(|s| s.phase == p && s.activity == Activity::Stroke))
        .map(|s| s.power.rotary)
        .fold(0.0, f64::max)
    };
    assert!(
        most(1) > 0.0 && most(1) < 0.2 * most(0),
        "{} {}",
        most(1),
        most(0)
    );
}

#[test]
fn turning_on_site_draws_the_undercarriages_own_turn_for_its_time() {
    // The positioning step is the tracks model's turn from rest at the asked speed: its time
    // and electrical energy exactly (1e-12, split by the traction efficiency); a turn costs
    // more than running straight as far (skid steering's turning resistance).
    use crate::tracks::{Command, Manoeuvre, TerrainSoil, Vehicle};
    let (vehicle, soil) = (
        Vehicle::reference(),
        TerrainSoil::preset("dry-sand").unwrap(),
    );
    let speed = 3.0 / 3.6;
    let site = SiteMove {
        distance: 0.0,
        traction: Traction::Undercarriage {
            vehicle: Box::new(vehicle.clone()),
            soil: soil.clone(),
            asked_speed: speed,
        },
        anchoring_time: 0.0,
        anchoring_power: 0.0,
        turning: std::f64::consts::FRAC_PI_2,
        turn_radius: 8.0,
    };
    let j = job(vec![Phase::Installation(site)]);
    let r = j.simulate(None).unwrap();
    let turn: Vec<_> = (r.samples.iter())
        .filter(|s| s.activity == Activity::Positioning)
        .collect();
    assert_eq!(turn.len(), 1);
    let arc = 4.0 * std::f64::consts::PI;
    let run = crate::tracks::simulate(
        &vehicle,
        &soil,
        &Manoeuvre {
            name: "turn".into(),
            command: Command::Turn { radius: 8.0, speed },
            slope: 0.0,
            duration: arc / speed + speed / 0.5,
            reference_acceleration: 0.5,
        },
        &Default::default(),
    )
    .unwrap();
    assert_relative_eq!(turn[0].dt, run.duration, max_relative = 1e-12);
    let p = &turn[0].power;
    assert_relative_eq!(
        (p.traction + p.drive_losses) * turn[0].dt,
        run.energy_drawn,
        max_relative = 1e-12
    );
    assert_relative_eq!(p.traction, 0.85 * (p.traction + p.drive_losses));
    // There and back, halved: one leg straight; the turn costs over 1.5 times it.
    let straight = crate::tracks::transit(&vehicle, &soil, 0.0, arc, speed).unwrap();
    assert!(run.energy_drawn > 1.5 * 0.5 * straight.energy_drawn);
    // A turn the tracks cannot make is refused with its cause.
    let tight = SiteMove {
        turn_radius: 0.5,
        ..match &j.phases[0] {
            Phase::Installation(m) => m.clone(),
            _ => unreachable!(),
        }
    };
    let e = job(vec![Phase::Installation(tight)]).simulate(None);
    assert!(e.is_err(), "{e:?}");
}

#[test]
fn a_layered_ground_costs_each_strata_se_over_the_length_the_tool_cuts_in_it() {
    // A ream of the reference crossing (4 m deep) under the paper's law (a set thrust: the wall's
    // drag does not depend on SE) in 10 kWh/m³ with 15 kWh/m³ below 3 m. Against the same ream
    // in 10 throughout, the job draws ΔSE·A·L/η_tool/(η_gb·η_m) more, L the bore's length below
    // 3 m (its two crossings by bisection): within 1e-3 (a controller step of 1 cm per crossing).
    let strata = crate::soils::Strata::new(&[(0.0, 10.0 * 3.6e6), (3.0, 15.0 * 3.6e6)]).unwrap();
    // At 0.3 m/min, within the rotary's limit in the harder stratum.
    let base = Pass {
        advance: 0.005,
        ..ream(10.0)
    };
    let layered = Pass {
        strata: Some(strata),
        ..base.clone()
    };
    let path = HddDesign::reference_crossing().path().unwrap();
    let crossing = |mut lo: f64, mut hi: f64| {
        let below = |s: f64| path.station_at(s).z >= 3.0;
        let deep_at_hi = below(hi);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if below(mid) == deep_at_hi {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let mid = 0.5 * path.length();
    let deep = crossing(mid, path.length()) - crossing(0.0, mid);
    assert!(deep > 100.0 && deep < 190.0, "{deep}");
    let r = &job(vec![]).rig.rotary;
    let area = ream(10.0).tool.area().unwrap();
    let expected = 5.0 * 3.6e6 * area * deep / 0.35 / (r.gearbox.efficiency * r.motor_efficiency);
    for stepping in [Stepping::Adaptive, Stepping::Fixed] {
        let run = |pass: Pass| {
            Job {
                stepping,
                ..job(vec![Phase::Drilling(pass)])
            }
            .simulate(None)
            .unwrap()
        };
        let (a, b) = (run(layered.clone()), run(base.clone()));
        assert_eq!(a.ending, Ending::Finished);
        assert_relative_eq!(a.energy() - b.energy(), expected, max_relative = 1e-3);
        // Only the rotary's cut changes (the pump's to the adaptive steps' 1e-6: the controller
        // steps at each crossing sample its pressure elsewhere).
        let by = |r: &JobResult| r.energy_by_consumer();
        assert_relative_eq!(by(&a).pump, by(&b).pump, max_relative = 1e-6);
    }
}
