//! The envelope against hand-computed limits, direct torque & drag runs and invariants.

use super::*;
use crate::cutting::efficiency_map::illustrative_points;
use crate::cutting::{BitContact, BitRock, EfficiencyMap, drilling_power, split_at_thrust};
use crate::rig::{Drive, DriveCurve, Gearbox, RatedCurve};
use crate::units::{rpm, to_rpm};
use approx::assert_relative_eq;
use proptest::prelude::*;

fn string(length: f64) -> StringInHole {
    StringInHole::along(&reference::path(), length, 3.0).unwrap()
}

fn run(cut: &Cut, rig: &Rig, length: f64, grid: &Grid) -> OperatingEnvelope {
    operating_envelope(
        cut,
        rig,
        &reference::pressure(),
        reference::friction(),
        &string(length),
        grid,
    )
    .unwrap()
}

/// SE·A/η − P: the rotary's cutting power per unit advance at constant η, W/(m/s).
fn rotary_power_per_advance() -> f64 {
    let area = std::f64::consts::PI / 4.0 * (0.2f64.powi(2) - 0.08f64.powi(2));
    3.6e7 * area / 0.35 - 20e3
}

#[test]
fn paper_reaming_case_with_the_reference_rig() {
    // Hand limit at L = 0 (no friction): the constant-power rotary gives
    // v_max = P_rated/(SE·A/η − P) = 28 274.3/2 694 336 = 0.010 494 m/s = 0.6296 m/min; the
    // reference pump (200 L/min) would allow 3.33e-3/(4·0.02639) = 1.89 m/min, so the rotary
    // binds, not the pump. The grid's best must lie within one step (0.006 m/min) below.
    let cut = reference::cut();
    let rig = Rig::reference();
    let grid = reference::grid();
    let step = (grid.advance_max - grid.advance_min) / (grid.advance_points - 1) as f64;
    let v_hand = 9000.0 * rpm(30.0) / rotary_power_per_advance();
    assert_relative_eq!(v_hand * 60.0, 0.6296, max_relative = 1e-3);
    let short = run(&cut, &rig, 0.0, &grid).best.unwrap();
    assert!(short.loads.advance <= v_hand && short.loads.advance > v_hand - step);
    assert_eq!(short.binding, Constraint::RotaryPower);
    // No friction: every speed of the tool window inside the constant-power range reaches it;
    // the tie goes to the lowest, the tool's minimum (40 rpm) within one ω step (0.955 rpm).
    assert!((to_rpm(short.rotary_range.0) - 40.0).abs() < 0.96);
    assert!((to_rpm(short.rotary_range.1) - 150.0).abs() < 0.96);
    assert!((to_rpm(short.loads.rotary_speed) - 40.0).abs() < 0.96);

    // L = 200 m: the wall takes M_f ω more from the rotary, so v falls and the best ω is the
    // lowest allowed; v_max = (P_rated − M_f ω)/(SE·A/η − P) with the best point's own M_f.
    let long = run(&cut, &rig, 200.0, &grid).best.unwrap();
    assert_eq!(long.binding, Constraint::RotaryPower);
    assert!(long.loads.advance < short.loads.advance + 1e-12);
    assert!((to_rpm(long.loads.rotary_speed) - 40.0).abs() < 0.96);
    let w = long.loads.rotary_speed;
    let v_long = (9000.0 * rpm(30.0) - long.loads.friction_torque * w) / rotary_power_per_advance();
    assert!(long.loads.advance <= v_long && long.loads.advance > v_long - step);
    assert!(long.loads.friction_torque > 50.0 && long.loads.mast_force > 20e3);
}

#[test]
fn a_small_pump_binds_as_in_the_paper() {
    // With a 60 L/min pump the flow caps the advance below the rotary's limit:
    // v = Q/(c_hidr A) = 1e-3/(4·0.026389) = 0.5684 m/min (within one grid step below).
    let cut = reference::cut();
    let mut rig = Rig::reference();
    rig.pump.max_flow = 60e-3 / 60.0;
    let grid = reference::grid();
    let step = (grid.advance_max - grid.advance_min) / (grid.advance_points - 1) as f64;
    let v_pump = 1e-3 / (4.0 * cut.tool.face.area().unwrap());
    for length in [0.0, 200.0] {
        let best = run(&cut, &rig, length, &grid).best.unwrap();
        assert_eq!(best.binding, Constraint::PumpFlow, "L = {length}");
        assert!(best.loads.advance <= v_pump && best.loads.advance > v_pump - step);
    }
}

#[test]
fn one_point_matches_the_separate_models() {
    // At 0.5 m/min, 60 rpm, L = 200 m the point's loads equal drilling_power + split_at_thrust
    // (1e-12) plus a direct rig_loads run (table interpolation: 1e-6 relative).
    let cut = reference::cut();
    let rig = Rig::reference();
    let pressure = reference::pressure();
    let s = string(200.0);
    let sweep = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s).unwrap();
    let (v, w) = (0.5 / 60.0, rpm(60.0));
    let p = sweep.point(v, w).unwrap();
    let area = cut.tool.face.area().unwrap();
    let split = split_at_thrust(drilling_power(3.6e7, area, v, 0.35).unwrap(), 20e3, v, w).unwrap();
    assert_relative_eq!(p.cutting_torque, split.torque, max_relative = 1e-12);
    assert_relative_eq!(p.k_power, split.k_power, max_relative = 1e-12);
    let (axial, friction) = sweep.string_loads_direct(v, w, 20e3);
    assert_relative_eq!(p.friction_torque, friction, max_relative = 1e-6);
    assert_relative_eq!(p.mast_force, axial, max_relative = 1e-6);
    assert_relative_eq!(
        p.rotary_torque,
        split.torque + friction,
        max_relative = 1e-6
    );
    // Pump: Q = 4·A·v; 40 bar at 200 m; shaft Q·Δp/0.85, through the drive with its
    // no-load 750 W.
    assert_relative_eq!(p.flow, 4.0 * area * v, max_relative = 1e-12);
    assert_relative_eq!(p.pressure.total, 40e5, max_relative = 1e-12);
    assert_relative_eq!(
        p.pump_electric,
        p.flow * 40e5 / 0.85 / (0.97 * 0.93) + 750.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        p.total_electric,
        p.rotary_electric + p.mast_electric + p.pump_electric,
        max_relative = 1e-12
    );
}

fn bit_rock_cut() -> Cut {
    Cut {
        law: CuttingLaw::BitRock(BitContact::default()),
        ..reference::cut()
    }
}

#[test]
fn bit_rock_point_is_the_law_carried_by_the_string() {
    // Under the bit–rock law the point's thrust and cutting torque are the law's at (v, ω)
    // (1e-12), their powers add up to SE·A·v/η (1e-12), and the string carries that thrust:
    // rig force and wall torque against a direct torque & drag run at the law's thrust (thrust
    // levels 3.75 kN apart, linear between them: 2e-3 relative).
    let cut = bit_rock_cut();
    let rig = Rig::reference();
    let pressure = reference::pressure();
    let s = string(200.0);
    let sweep = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s).unwrap();
    let law = BitRock::from_paper(cut.tool.face, 3.6e7, 0.35).unwrap();
    for (v_min, n) in [(0.35, 80.0), (0.5, 60.0), (0.9, 150.0), (0.2, 40.0)] {
        let (v, w) = (v_min / 60.0, rpm(n));
        let p = sweep.point(v, w).unwrap();
        let l = law.loads(v, w).unwrap();
        assert_relative_eq!(p.thrust, l.thrust, max_relative = 1e-12);
        assert_relative_eq!(p.cutting_torque, l.torque, max_relative = 1e-12);
        assert_relative_eq!(
            p.cutting_torque * w + p.thrust * v,
            p.drilling_power,
            max_relative = 1e-12
        );
        let (axial, friction) = sweep.string_loads_direct(v, w, l.thrust);
        assert_relative_eq!(p.mast_force, axial.abs(), max_relative = 2e-3);
        assert_relative_eq!(p.friction_torque, friction, max_relative = 2e-3);
    }
}

#[test]
fn bit_rock_envelope_refuses_cuts_deeper_than_the_cutters() {
    // d = 2π v/ω beyond d_max = 30 mm is infeasible as "cutter exposure", the point one grid
    // step shallower at the same ω is not refused for it; the best point lies within the law.
    let cut = bit_rock_cut();
    let rig = Rig::reference();
    let pressure = reference::pressure();
    let s = string(200.0);
    let env = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s)
        .unwrap()
        .run(&reference::grid())
        .unwrap();
    let d_max = BitContact::default().max_depth_of_cut;
    let mut deep = 0;
    for (i, &v) in env.advance_speeds.iter().enumerate() {
        for (j, &w) in env.rotary_speeds.iter().enumerate() {
            let depth = std::f64::consts::TAU * v / w;
            if depth > d_max * 1.0001 {
                assert!(env.status_at(i, j).is_some());
            }
            if env.status_at(i, j) == Some(Constraint::DepthOfCut) {
                assert!(depth > d_max);
                deep += 1;
            }
        }
    }
    assert!(
        deep > 0,
        "the reference grid reaches past the exposure at low speed"
    );
    let best = env.best.expect("a feasible point");
    assert!(std::f64::consts::TAU * best.loads.advance / best.loads.rotary_speed <= d_max);
}

proptest! {
    #[test]
    fn slip_table_matches_direct_runs(v in 0.0001f64..0.05, w in 0.05f64..25.0) {
        // Cubic interpolation on 65 slip directions: relative 1e-5 of the direct run.
        let cut = reference::cut();
        let rig = Rig::reference();
        let pressure = reference::pressure();
        let s = string(150.0);
        let sweep = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s).unwrap();
        let (a, m) = sweep.string_loads(v, w, 20e3);
        let (a_ref, m_ref) = sweep.string_loads_direct(v, w, 20e3);
        prop_assert!((a - a_ref).abs() <= 1e-5 * a_ref.abs());
        prop_assert!((m - m_ref).abs() <= 1e-5 * m_ref.abs() + 1e-9);
    }
}

#[test]
fn pilot_bore_pushes_and_reaming_pulls() {
    // Pushing (pilot) with the thrust at the tool: the mast pushes P plus drag; reaming pulls P
    // plus drag. Both exceed P on a 150 m string.
    let mut cut = reference::cut();
    let rig = Rig::reference();
    let pressure = reference::pressure();
    let s = string(150.0);
    let pull = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s)
        .unwrap()
        .point(0.01, rpm(60.0))
        .unwrap();
    cut.operation = Operation::Pilot;
    let push = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s)
        .unwrap()
        .point(0.01, rpm(60.0))
        .unwrap();
    assert!(pull.mast_force > 20e3 && push.mast_force > 0.0);
    assert!(push.friction_torque > 0.0 && pull.friction_torque > 0.0);
}

#[test]
fn mapped_efficiency_is_used_and_flagged() {
    // Figure 9 analogue: the illustrative map in compact sandstone (SE 25 kWh/m³).
    let mut cut = reference::cut();
    cut.specific_energy = 25.0 * crate::soils::KWH_PER_M3;
    let map = EfficiencyMap::fit(&illustrative_points()).unwrap();
    cut.tool.efficiency = ToolEfficiency::Map(map.clone());
    let env = run(&cut, &Rig::reference(), 200.0, &reference::grid());
    let best = env.best.unwrap();
    let (v, w) = (best.loads.advance, best.loads.rotary_speed);
    assert_relative_eq!(
        best.loads.tool_efficiency,
        map.efficiency(v, w),
        max_relative = 1e-12
    );
    assert_eq!(best.loads.extrapolated, map.is_extrapolated(v, w));
    // η varies with ω now, so k_power and the torque limit depend on ω too.
    assert!(env.feasible_count() > 0);
}

#[test]
fn refusals_are_located() {
    let mut cut = reference::cut();
    cut.specific_energy = -1.0;
    let rig = Rig::reference();
    let pressure = reference::pressure();
    let s = string(0.0);
    let err = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s)
        .err()
        .unwrap();
    assert_eq!(
        err.to_string(),
        "specific energy (Pa) must be positive, got -1"
    );
    let cut = reference::cut();
    let mut grid = reference::grid();
    grid.rotary_min = 0.0;
    let err =
        operating_envelope(&cut, &rig, &pressure, reference::friction(), &s, &grid).unwrap_err();
    assert!(err.to_string().starts_with("grid rotary speed"), "{err}");
    let err = StringInHole::along(&reference::path(), 500.0, 3.0).unwrap_err();
    assert!(err.to_string().contains("outside the bore path"), "{err}");
}

#[derive(Debug, Clone, Copy)]
enum Tighten {
    PumpFlow,
    PumpPressure,
    PumpPower,
    RotaryTorque,
    RotarySpeed,
    MastForce,
    KPower,
    ToolMin,
    ToolMax,
}

fn tightened(cut: &Cut, rig: &Rig, which: Tighten, factor: f64) -> (Cut, Rig) {
    let (mut cut, mut rig) = (cut.clone(), rig.clone());
    let scale_curve = |d: &Drive, effort: f64, speed: f64| {
        let DriveCurve::ConstantPower(e) = &d.motor else {
            unreachable!("presets are constant power")
        };
        let e = RatedCurve {
            rated_effort: e.rated_effort * effort,
            base_speed: (e.base_speed).min(e.max_speed * speed),
            max_speed: e.max_speed * speed,
        };
        Drive {
            motor: DriveCurve::ConstantPower(e),
            gearbox: Gearbox { ..d.gearbox },
            ..d.clone()
        }
    };
    match which {
        Tighten::PumpFlow => rig.pump.max_flow *= factor,
        Tighten::PumpPressure => rig.pump.max_pressure *= factor,
        Tighten::PumpPower => rig.pump.max_power *= factor,
        Tighten::RotaryTorque => rig.rotary = scale_curve(&rig.rotary, factor, 1.0),
        Tighten::RotarySpeed => rig.rotary = scale_curve(&rig.rotary, 1.0, factor),
        Tighten::MastForce => rig.mast = scale_curve(&rig.mast, factor, 1.0),
        Tighten::KPower => cut.max_k_power *= factor,
        Tighten::ToolMin => {
            let t = &mut cut.tool;
            t.min_rotary_speed += (t.max_rotary_speed - t.min_rotary_speed) * (1.0 - factor);
        }
        Tighten::ToolMax => {
            let t = &mut cut.tool;
            t.max_rotary_speed -= (t.max_rotary_speed - t.min_rotary_speed) * (1.0 - factor);
        }
    }
    (cut, rig)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn tightening_a_limit_never_grows_the_feasible_region(
        which in prop_oneof![
            Just(Tighten::PumpFlow), Just(Tighten::PumpPressure), Just(Tighten::PumpPower),
            Just(Tighten::RotaryTorque), Just(Tighten::RotarySpeed), Just(Tighten::MastForce),
            Just(Tighten::KPower), Just(Tighten::ToolMin), Just(Tighten::ToolMax)],
        factor in 0.05f64..1.0,
        thrust in 0.0f64..60e3,
        length in 0.0f64..200.0,
        mapped in any::<bool>(),
    ) {
        let mut cut = reference::cut();
        cut.thrust = thrust;
        // A pump small enough to matter, k bound near the actual k so that it can bind.
        let mut rig = Rig::reference();
        rig.pump.max_flow = 80e-3 / 60.0;
        cut.max_k_power = 0.02;
        if mapped {
            cut.tool.efficiency =
                ToolEfficiency::Map(EfficiencyMap::fit(&illustrative_points()).unwrap());
        }
        let grid = Grid { advance_points: 30, rotary_points: 30, ..reference::grid() };
        let base = run(&cut, &rig, length, &grid);
        let (cut2, rig2) = tightened(&cut, &rig, which, factor);
        let tight = run(&cut2, &rig2, length, &grid);
        for (a, b) in base.status.iter().zip(tight.status.iter()) {
            prop_assert!(!(a.is_some() && b.is_none()), "{which:?} × {factor} grew the region");
        }
        prop_assert!(tight.feasible_count() <= base.feasible_count());
    }
}

#[test]
fn circulation_model_makes_the_pump_pressure_bind_on_a_tight_annulus() {
    // Returns up the 80 mm pilot hole around 73 mm rods with a bentonite mud, a 50 bar pump: the
    // pressure grows with the flow (about 60 bar at 0.62 m/min over 200 m) and caps the advance
    // before the rotary does. The best point respects the pump's limits and reports the annular
    // pressure at the tool.
    use crate::hydraulics::{Circuit, Fluid};
    let cut = reference::cut();
    let mut rig = Rig::reference();
    rig.pump.max_pressure = 50e5;
    let pressure = PressureModel::Circuit {
        fluid: Fluid::bentonite_mud(),
        circuit: Circuit {
            rods_inner_diameter: 0.054,
            rods_outer_diameter: 0.073,
            hole_diameter: 0.08,
            nozzle_area: 1e-4,
            discharge_coefficient: 0.95,
            surface_loss: 2e5,
        },
    };
    let s = string(200.0);
    let env = operating_envelope(
        &cut,
        &rig,
        &pressure,
        reference::friction(),
        &s,
        &reference::grid(),
    )
    .unwrap();
    let best = env.best.unwrap();
    assert!(
        matches!(
            best.binding,
            Constraint::PumpPressure | Constraint::PumpPower
        ),
        "{:?}",
        best.binding
    );
    let p = best.loads.pressure;
    assert!(p.total <= rig.pump.max_pressure);
    assert!(rig.pump.power(best.loads.flow, p.total) <= rig.pump.max_power);
    let hydrostatic = 1100.0 * crate::units::GRAVITY * s.tool_depth;
    assert!(p.annular_at_tool.unwrap() > hydrostatic && p.annulus > 0.0);
    // The same sweep at L = 0 has no rods to lose pressure in: the rotary binds again.
    let short = operating_envelope(
        &cut,
        &rig,
        &pressure,
        reference::friction(),
        &string(0.0),
        &reference::grid(),
    )
    .unwrap();
    assert_eq!(short.best.unwrap().binding, Constraint::RotaryPower);
}

#[test]
fn thrust_beyond_the_mast_rating_leaves_nothing_feasible() {
    // 130 kN on the reamer face needs more than the mast's 120 kN at any speed.
    let mut cut = reference::cut();
    cut.thrust = 130e3;
    let env = run(&cut, &Rig::reference(), 100.0, &reference::grid());
    assert_eq!(env.feasible_count(), 0);
    assert!(env.best.is_none());
    assert!(env.status.contains(&Some(Constraint::MastForce)));
}

#[test]
fn an_observed_sweep_reports_each_row_and_gives_the_same_envelope() {
    // One report per advance row, rising from 0 by 1/rows, and the envelope unchanged.
    let (cut, rig, pressure) = (reference::cut(), Rig::reference(), reference::pressure());
    let s = string(100.0);
    let sweep = Sweep::new(&cut, &rig, &pressure, reference::friction(), &s).unwrap();
    let grid = Grid {
        advance_points: 7,
        rotary_points: 5,
        ..reference::grid()
    };
    let mut shares = Vec::new();
    let observed = sweep
        .run_observed(&grid, &mut |f| {
            shares.push(f);
            std::ops::ControlFlow::Continue(())
        })
        .unwrap();
    assert_eq!(observed, sweep.run(&grid).unwrap());
    let expected: Vec<f64> = (0..7).map(|i| i as f64 / 7.0).collect();
    assert_eq!(shares, expected);
}
