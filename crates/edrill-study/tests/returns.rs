//! The job's pump pressure while reaming with the circuit model: the returns split between the
//! two ends of the bore (`edrill::mission::returns`), as the frac-out check splits them.

use edrill::mission::state::{Activity, PhaseKind};
use std::f64::consts::PI;

/// A level 60 m bore, a Newtonian mud (Bingham with no yield) in a circuit, a pilot and one
/// ream, fixed steps (each step's pump pressure is the one at its start).
const LEVEL_REAM: &str = r#"
name = "level ream with a circuit"
[rods]
length = "3 m"
outer_diameter = "73 mm"
inner_diameter = "54 mm"
[fluid]
density = "1100 kg/m3"
[bore]
sections = [ { straight = "60 m", inclination = "0 deg" } ]
step = "1 m"
[soil]
specific_energy = "10 kWh/m3"
[friction]
mu = 0.3
beta = 0.5
[operation]
kind = "pull"
tool_position = "60 m"
advance = "0.45 m/min"
rotary_speed = "80 rpm"
[pump]
max_flow = "200 L/min"
max_pressure = "80 bar"
max_power = "30 kW"
efficiency = 0.85
flow_ratio = 4.0
circuit = { hole_diameter = "100 mm", nozzle_area = "2 cm2", rheology = "bingham",
            plastic_viscosity = "50 cP", yield_point = "0 Pa", surface_loss = "2 bar" }
[job]
pilot = { diameter = "100 mm", advance = "2 m/min", rotary_speed = "100 rpm", thrust = "15 kN" }
reaming = [ { diameter = "200 mm", advance = "0.45 m/min", rotary_speed = "80 rpm", thrust = "20 kN" } ]
stepping = "fixed"
"#;

#[test]
fn a_level_newtonian_ream_has_the_closed_form_pump_pressure() {
    // Laminar Newtonian: rods' bore 32 μ v̄/d² over the string in the hole s; nozzles
    // ρQ²/(2 C_d² A²) (C_d = 0.95, the default); the returns split between the 100 mm pilot hole
    // around the rods toward the rig (length s) and the 200 mm reamed hole around the rods
    // toward the far pit (length L − s), two slots with resistances R_i = 48 μ ℓ_i/(A_i ΔD_i²)
    // in parallel, so the annulus adds Q·R₁R₂/(R₁ + R₂); plus the 2 bar of the surface lines.
    // On a level bore no head enters. Every fixed step of the ream, relative 1e-9 (the split's
    // bisection stops at 1e-12 of Q).
    let scenario = edrill_scenario::parse_str("level", LEVEL_REAM, None).expect("valid");
    let job = scenario.job().expect("a job");
    let r = job.simulate(None).expect("runs");
    let (mu, rho, length) = (0.05, 1100.0, 60.0);
    let slot = |hole: f64, pipe: f64, l: f64| {
        let area = PI / 4.0 * (hole * hole - pipe * pipe);
        48.0 * mu * l / (area * (hole - pipe).powi(2))
    };
    let mut checked = 0;
    for s in &r.samples {
        let ream = matches!(
            job.phases[s.phase],
            edrill::mission::Phase::Drilling(ref p) if p.kind == PhaseKind::Reaming
        );
        if !ream || s.activity != Activity::Stroke {
            continue;
        }
        let (q, x) = (s.flow, s.tool_position);
        let d = 0.054;
        let rods = 32.0 * mu * (q / (PI / 4.0 * d * d)) / (d * d) * x;
        let nozzles = rho * q * q / (2.0 * (0.95f64 * 2e-4).powi(2));
        let (r1, r2) = (slot(0.1, 0.073, x), slot(0.2, 0.073, length - x));
        let annulus = if r1 + r2 > 0.0 {
            q * r1 * r2 / (r1 + r2)
        } else {
            0.0
        };
        let expected = 2e5 + rods + nozzles + annulus;
        assert!(
            (s.pump_pressure - expected).abs() <= 1e-9 * expected,
            "at {x} m: {} vs {expected}",
            s.pump_pressure
        );
        // Laminar indeed: Re = ρ v̄ d/μ in the rods well below 2000.
        assert!(rho * q / (PI / 4.0 * d * d) * d / mu < 1000.0);
        checked += 1;
    }
    assert!(checked > 50, "{checked} ream steps");
}

#[test]
fn the_jobs_pump_pressure_in_a_ream_uses_the_frac_out_checks_returns() {
    // The crossing example with a pump circuit of the frac-out check's own mud (Bingham 15 cP,
    // 10 Pa) and fixed steps. At every fixed step of both reams and the pullback, the job's
    // pump pressure is the circuit's pressure with the returns the frac-out check computes for
    // that phase (its flow and holes, `fracout::job_phases`), the tool at the step's position:
    // relative 1e-9. The job's flow is the check's to 1e-12.
    let e = edrill_scenario::example("crossing").expect("embedded");
    let text = e
        .text
        .replacen(
            "base_pressure = \"20 bar\"",
            "circuit = { hole_diameter = \"80 mm\", nozzle_area = \"2 cm2\", rheology = \"bingham\", \
             plastic_viscosity = \"15 cP\", yield_point = \"10 Pa\", surface_loss = \"2 bar\" }\n#",
            1,
        )
        .replacen("pressure_per_metre", "# pressure_per_metre", 1)
        .replacen("control_step = \"1 s\"", "control_step = \"1 s\"\nstepping = \"fixed\"", 1);
    let scenario = edrill_scenario::parse_str("crossing-circuit", &text, None).expect("valid");
    assert!(matches!(
        scenario.rig.pressure,
        edrill::hydraulics::PressureModel::Circuit { .. }
    ));
    let check = scenario.frac_out_inputs().expect("frac-out inputs");
    let job = scenario.job().expect("a job");
    // The check's phases are the job's drilling passes, in order.
    let drilling: Vec<usize> = job
        .phases
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            // A trip-in is not checked (it cuts nothing and circulates gently if at all).
            matches!(p, edrill::mission::Phase::Drilling(pass)
                if pass.kind != edrill::mission::state::PhaseKind::TripIn)
        })
        .map(|(i, _)| i)
        .collect();
    assert_eq!(drilling.len(), check.returns.len());
    let r = job.simulate(None).expect("runs");
    let path = &job.path;
    let depth = |s: f64| path.stations(path.length(), s).unwrap().last().unwrap().z;
    let length = path.length();
    let mut checked = [0usize; 3];
    for s in &r.samples {
        let Some(k) = drilling.iter().position(|&i| i == s.phase) else {
            continue;
        };
        let edrill::mission::Phase::Drilling(pass) = &job.phases[s.phase] else {
            unreachable!()
        };
        if pass.kind == PhaseKind::PilotBore || s.activity != Activity::Stroke {
            continue;
        }
        let ret = &check.returns[k];
        let (hole, inside) = ret.behind.expect("a ream has two paths");
        let x = s.tool_position;
        let to_rig = edrill::hydraulics::return_path::ReturnPath {
            hole_diameter: ret.hole_to_rig,
            pipe_diameter: ret.rods_diameter,
            length: x,
            head: depth(x),
        };
        let to_exit = edrill::hydraulics::return_path::ReturnPath {
            hole_diameter: hole,
            pipe_diameter: inside,
            length: length - x,
            head: depth(x) - depth(length),
        };
        assert!((s.flow - ret.flow).abs() <= 1e-12 * ret.flow);
        let expected = edrill::hydraulics::return_path::pump_pressure(
            &scenario.rig.pressure,
            ret.flow,
            &to_rig,
            &to_exit,
        )
        .unwrap()
        .total;
        assert!(
            (s.pump_pressure - expected).abs() <= 1e-9 * expected,
            "phase {} at {x} m: {} vs {expected}",
            s.phase,
            s.pump_pressure
        );
        checked[match pass.kind {
            PhaseKind::Reaming if hole < 0.21 => 0,
            PhaseKind::Reaming => 1,
            _ => 2,
        }] += 1;
    }
    assert!(checked.iter().all(|&n| n > 50), "{checked:?}");
}
