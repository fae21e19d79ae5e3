//! A scenario rewritten with calibrated values: `[friction] mu`, `[soil] specific_energy`,
//! `[tool] efficiency` or `efficiency_points` (the tool's other efficiency keys removed), the
//! pump law's `[pump] base_pressure` and `pressure_per_metre`, and the
//! mud's `[pump.circuit] plastic_viscosity` and `yield_point` replaced in the scenario's own text
//! (its other lines and comments kept), then validated like any scenario.
//!
//! Each edited line carries a comment saying where its value came from. Left out: scenarios
//! whose tables are written inline (`soil = { ... }`, `circuit = { ... }`) or as dotted keys: the
//! rewrite only knows `[table]` headers (a mud in an inline circuit is not written, and said so),
//! and the validation refuses what it cannot place. The drives' efficiencies are not written:
//! the drives are presets or inline tables.

use crate::error::ScenarioError;
use crate::{Scenario, parse_str};
use std::path::Path;

/// Calibrated values to write (SI); `None` leaves the scenario's.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Calibrated {
    /// Wall friction `μ·β`: written as `mu = μ·β/β` with the scenario's β.
    pub mu_beta: Option<f64>,
    /// The soil's specific energy, Pa.
    pub specific_energy: Option<f64>,
    /// The tool's constant efficiency.
    pub efficiency: Option<f64>,
    /// The tool's efficiency at measured operating points (a map η(v, ω)), SI.
    pub efficiency_points: Option<Vec<edrill::cutting::EfficiencyPoint>>,
    /// The paper's pump law: the base pressure, Pa, and the loss per metre, Pa/m.
    pub pump_law: Option<(f64, f64)>,
    /// The mud's plastic viscosity, Pa·s, and yield point, Pa, each where fitted (circuit model).
    pub mud: (Option<f64>, Option<f64>),
    /// Where the values come from, for the comments (e.g. the log's name).
    pub source: String,
}

fn header(line: &str) -> Option<String> {
    let t = line.split('#').next().unwrap_or("").trim();
    t.starts_with('[')
        .then(|| t.trim_matches(|c| c == '[' || c == ']').trim().to_string())
}

fn key(line: &str) -> Option<&str> {
    let t = line.trim_start();
    if t.starts_with('#') {
        return None;
    }
    t.split_once('=').map(|(k, _)| k.trim().trim_matches('"'))
}

/// `text` with `table.key = value` set (the line replaced, inserted under the header, or the
/// table appended).
fn set(text: &str, table: &str, name: &str, value: &str, note: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let entry = format!("{name} = {value}    # {note}");
    match lines
        .iter()
        .position(|l| header(l).as_deref() == Some(table))
    {
        None => {
            lines.push(String::new());
            lines.push(format!("[{table}]"));
            lines.push(entry);
        }
        Some(h) => {
            let end = lines[h + 1..]
                .iter()
                .position(|l| header(l).is_some())
                .map_or(lines.len(), |p| h + 1 + p);
            match (h + 1..end).find(|&i| key(&lines[i]) == Some(name)) {
                Some(i) => lines[i] = entry,
                None => lines.insert(h + 1, entry),
            }
        }
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

/// `text` without `table.key` (its line, and the lines of a multi-line array it opens).
fn remove(text: &str, table: &str, name: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out: Vec<&str> = Vec::with_capacity(lines.len());
    let mut current = None;
    let mut open = 0i32;
    for line in lines {
        if open > 0 {
            open += depth(line);
            continue;
        }
        if let Some(h) = header(line) {
            current = Some(h);
        } else if current.as_deref() == Some(table) && key(line) == Some(name) {
            open = depth(line);
            continue;
        }
        out.push(line);
    }
    let mut text = out.join("\n");
    text.push('\n');
    text
}

/// Brackets a line opens less those it closes, outside its comment (brackets inside a string
/// value count too: the rewritten scenario's validation catches what that would break).
fn depth(line: &str) -> i32 {
    let code = line.split('#').next().unwrap_or("");
    code.matches('[').count() as i32 - code.matches(']').count() as i32
}

/// The scenario `text` (named `name`, files relative to `base_dir`) with `values` written in,
/// validated; returns the new text, its scenario, and what could not be written.
pub fn rewrite(
    name: &str,
    text: &str,
    base_dir: Option<&Path>,
    values: &Calibrated,
) -> Result<(String, Scenario, Vec<String>), ScenarioError> {
    let original = parse_str(name, text, base_dir)?;
    let note = format!("calibrated from {}", values.source);
    let mut out = text.to_string();
    if let Some(mb) = values.mu_beta {
        let beta = original.string.lubrication_factor();
        out = set(
            &out,
            "friction",
            "mu",
            &format!("{}", mb / beta),
            &format!("{note} (μ·β = {mb:.6}, β kept)"),
        );
    }
    if let Some(se) = values.specific_energy {
        out = set(
            &out,
            "soil",
            "specific_energy",
            &format!("\"{:.6} kWh/m3\"", se / 3.6e6),
            &note,
        );
    }
    let tool_keys = ["efficiency", "efficiency_map_file", "efficiency_points"];
    if let Some(eta) = values.efficiency {
        for k in &tool_keys[1..] {
            out = remove(&out, "tool", k);
        }
        out = set(&out, "tool", "efficiency", &format!("{eta:.6}"), &note);
    }
    if let Some(points) = &values.efficiency_points {
        for k in tool_keys {
            out = remove(&out, "tool", k);
        }
        let rows: Vec<String> = points
            .iter()
            .map(|p| {
                format!(
                    "{{ advance = \"{:.6} m/min\", rotary_speed = \"{:.4} rpm\", efficiency = {:.6} }}",
                    p.advance * 60.0,
                    edrill::units::to_rpm(p.rotary_speed),
                    p.efficiency
                )
            })
            .collect();
        let value = format!("[{}]", rows.join(", "));
        out = set(&out, "tool", "efficiency_points", &value, &note);
    }
    if let Some((base, per_metre)) = values.pump_law {
        let bar = |p: f64| format!("\"{:.6} bar\"", p / 1e5);
        out = set(&out, "pump", "base_pressure", &bar(base), &note);
        let per_metre = format!("\"{:.8} bar/m\"", per_metre / 1e5);
        out = set(&out, "pump", "pressure_per_metre", &per_metre, &note);
    }
    let mut left_out = Vec::new();
    if let (None, None) = values.mud {
    } else if out
        .lines()
        .any(|l| header(l).as_deref() == Some("pump.circuit"))
    {
        if let Some(mu) = values.mud.0 {
            let cp = format!("\"{:.6} cP\"", mu * 1e3);
            out = set(&out, "pump.circuit", "plastic_viscosity", &cp, &note);
        }
        if let Some(tau) = values.mud.1 {
            let pa = format!("\"{tau:.6} Pa\"");
            out = set(&out, "pump.circuit", "yield_point", &pa, &note);
        }
    } else {
        left_out.push(format!(
            "the mud is not written: the scenario's circuit is not a [pump.circuit] table (write{}{} in it)",
            values
                .mud
                .0
                .map_or(String::new(), |mu| format!(" plastic_viscosity = \"{:.4} cP\"", mu * 1e3)),
            values
                .mud
                .1
                .map_or(String::new(), |tau| format!(" yield_point = \"{tau:.4} Pa\"")),
        ));
    }
    let scenario = parse_str(name, &out, base_dir)?;
    Ok((out, scenario, left_out))
}

#[cfg(test)]
mod tests {
    use super::*;

    const REFERENCE: &str = include_str!("../../../scenarios/reference.toml");

    #[test]
    fn calibrated_values_replace_the_scenarios_and_validate() {
        // μ·β and SE read back within the written digits (1e-6 relative); the other lines kept.
        let (text, s, left_out) = rewrite(
            "reference.toml",
            REFERENCE,
            None,
            &Calibrated {
                mu_beta: Some(0.1234),
                specific_energy: Some(12.5 * 3.6e6),
                efficiency: Some(0.4),
                efficiency_points: None,
                pump_law: Some((18.5e5, 0.0123e5)),
                mud: (None, None),
                source: "log.csv".into(),
            },
        )
        .unwrap();
        assert!(left_out.is_empty());
        match s.rig.pressure {
            edrill::hydraulics::PressureModel::Linear {
                base_pressure,
                loss_per_metre,
            } => {
                assert!(
                    (base_pressure / 18.5e5 - 1.0).abs() < 1e-6,
                    "{base_pressure}"
                );
                assert!(
                    (loss_per_metre / 0.0123e5 - 1.0).abs() < 1e-6,
                    "{loss_per_metre}"
                );
            }
            other => panic!("{other:?}"),
        }
        let mb = s.string.friction_factor() * s.string.lubrication_factor();
        assert!((mb / 0.1234 - 1.0).abs() < 1e-6, "{mb}");
        assert!((s.soil.as_ref().unwrap().specific_energy / (12.5 * 3.6e6) - 1.0).abs() < 1e-6);
        assert_eq!(s.string.lubrication_factor(), 0.5);
        assert!(text.contains("# calibrated from log.csv"));
        assert_eq!(text.lines().count(), REFERENCE.lines().count());
        assert_eq!(
            text.matches("specific_energy = ").count(),
            REFERENCE.matches("specific_energy = ").count()
        );
    }

    #[test]
    fn efficiency_points_replace_the_tools_constant_or_its_multi_line_points() {
        // The map read back through the scenario is the map through the points (1e-5 at each:
        // the written digits of the speeds); the constant, or a multi-line array, is gone.
        let points = edrill::cutting::efficiency_map::illustrative_points();
        let values = Calibrated {
            efficiency_points: Some(points.clone()),
            source: "log.csv".into(),
            ..Default::default()
        };
        let rows: String = [
            (0.1, 40),
            (0.1, 80),
            (0.3, 40),
            (0.3, 80),
            (0.6, 60),
            (0.6, 100),
        ]
        .iter()
        .map(|(v, w)| {
            format!(
                "  {{ advance = \"{v} m/min\", rotary_speed = \"{w} rpm\", efficiency = 0.3 }},\n"
            )
        })
        .collect();
        let multi_line = REFERENCE.replace(
            "efficiency = 0.35 ",
            &format!("efficiency_points = [\n{rows}] #"),
        );
        assert_ne!(multi_line, REFERENCE);
        for text in [REFERENCE, multi_line.as_str()] {
            let (out, s, left_out) = rewrite("t.toml", text, None, &values).unwrap();
            assert!(left_out.is_empty());
            assert_eq!(out.matches("efficiency_points").count(), 1, "{out}");
            let Some(edrill::cutting::ToolEfficiency::Map(map)) =
                s.power.as_ref().map(|p| p.tool.efficiency.clone())
            else {
                panic!("no map in {out}")
            };
            let exact = edrill::cutting::EfficiencyMap::fit(&points).unwrap();
            for p in &points {
                let (eta, want) = (
                    map.efficiency(p.advance, p.rotary_speed),
                    exact.efficiency(p.advance, p.rotary_speed),
                );
                assert!((eta / want - 1.0).abs() < 1e-5, "{p:?}: {eta} {want}");
            }
        }
    }

    #[test]
    fn the_mud_is_written_into_a_circuit_table_and_left_out_of_an_inline_one() {
        let circuit = "hole_diameter = \"200 mm\"\nnozzle_area = \"2 cm2\"\nrheology = \"bingham\"\nplastic_viscosity = \"15 cP\"\nyield_point = \"10 Pa\"\nsurface_loss = \"2 bar\"";
        let linear: String = REFERENCE
            .lines()
            .filter(|l| !l.starts_with("base_pressure") && !l.starts_with("pressure_per_metre"))
            .map(|l| format!("{l}\n"))
            .collect();
        let table = format!("{linear}\n[pump.circuit]\n{circuit}\n");
        let inline = linear.replace(
            "[pump]",
            &format!("[pump]\ncircuit = {{ {} }}", circuit.replace('\n', ", ")),
        );
        let values = Calibrated {
            mud: (Some(0.0213), Some(7.5)),
            source: "log.csv".into(),
            ..Default::default()
        };
        let mud = |s: &Scenario| match s.rig.pressure {
            edrill::hydraulics::PressureModel::Circuit { fluid, .. } => fluid.rheology,
            other => panic!("{other:?}"),
        };
        let (_, s, left_out) = rewrite("t.toml", &table, None, &values).unwrap();
        assert!(left_out.is_empty(), "{left_out:?}");
        let edrill::hydraulics::Rheology::Bingham {
            plastic_viscosity,
            yield_point,
        } = mud(&s)
        else {
            panic!()
        };
        assert!((plastic_viscosity / 0.0213 - 1.0).abs() < 1e-6);
        assert!((yield_point / 7.5 - 1.0).abs() < 1e-6);
        let (text, s, left_out) = rewrite("t.toml", &inline, None, &values).unwrap();
        assert_eq!(text, inline);
        assert!(
            left_out[0].contains("plastic_viscosity = \"21.3000 cP\""),
            "{left_out:?}"
        );
        assert!(matches!(
            mud(&s),
            edrill::hydraulics::Rheology::Bingham { yield_point, .. } if yield_point == 10.0
        ));
    }

    #[test]
    fn a_missing_key_or_table_is_added() {
        let text = "name = \"x\"\n[bore]\ndesign = { entry_angle = \"12 deg\", exit_angle = \"10 deg\", depth = \"5 m\", length = \"100 m\", bend_radius = \"150 m\" }\n[rods]\nouter_diameter = \"73 mm\"\ninner_diameter = \"55 mm\"\nlength = \"3 m\"\nweight_per_length = \"200 N/m\"\n[friction]\nmu = 0.3\n";
        let out = set(text, "soil", "specific_energy", "\"8 kWh/m3\"", "n");
        assert!(
            out.ends_with("[soil]\nspecific_energy = \"8 kWh/m3\"    # n\n"),
            "{out}"
        );
        let out = set(text, "friction", "beta", "0.5", "n");
        assert!(
            out.contains("[friction]\nbeta = 0.5    # n\nmu = 0.3\n"),
            "{out}"
        );
    }
}
