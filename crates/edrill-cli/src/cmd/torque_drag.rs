//! `edrill torque-drag [FILE]`: loads along the string and at the rig.

use crate::output::{print_json, write_csv};
use crate::plot::{Panel, Series, panels};
use anyhow::Result;
use edrill::friction::{StationLoad, TorqueDrag, torque_drag};
use edrill::units::to_rpm;
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args, Default)]
#[command(
    after_help = "CSV: one row per station (s, axial force, torque, normal force). SVG: force, torque and normal force along the bore."
)]
pub struct Args {
    /// Scenario file (TOML); default: the embedded reference job.
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub out: crate::output::Outputs,
}

#[derive(Serialize)]
struct Report<'a> {
    scenario: &'a str,
    model: edrill::friction::Model,
    motion: edrill_scenario::Motion,
    string_length_m: f64,
    rig_axial_force_n: f64,
    rig_torque_nm: f64,
    rig_drag_force_n: f64,
    rig_friction_torque_nm: f64,
    friction_power_mast_w: f64,
    friction_power_rotary_w: f64,
    mast_power_w: f64,
    rotary_power_w: f64,
    max_normal_force_n_per_m: f64,
    warnings: &'a [String],
    stations: &'a [StationLoad],
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let s = super::scenario(args.file.as_deref())?;
    let input = s.torque_drag_input();
    let geometry = s.string_geometry()?;
    let TorqueDrag { stations, rig } = torque_drag(&geometry, &input);
    let report = Report {
        scenario: &s.name,
        model: input.string.model,
        motion: s.operation.motion,
        string_length_m: geometry.length(),
        rig_axial_force_n: rig.axial_force,
        rig_torque_nm: rig.torque,
        rig_drag_force_n: rig.drag_force,
        rig_friction_torque_nm: rig.friction_torque,
        friction_power_mast_w: rig.friction_power_mast,
        friction_power_rotary_w: rig.friction_power_rotary,
        mast_power_w: rig.axial_force * input.axial_speed,
        rotary_power_w: rig.torque * input.rotary_speed,
        max_normal_force_n_per_m: stations
            .iter()
            .map(|st| st.normal_force_n_per_m)
            .fold(0.0, f64::max),
        warnings: &s.warnings,
        stations: &stations,
    };
    if let Some(path) = &args.out.csv {
        write_csv(path, &stations)?;
    }
    if let Some(path) = &args.out.svg {
        let series = |label: &str, f: fn(&StationLoad) -> f64| Series {
            label: label.to_string(),
            points: stations.iter().map(|st| (st.s_m, f(st))).collect(),
        };
        panels(
            path,
            &format!("Torque & drag: {}", s.name),
            "measured length from the rig [m]",
            &[
                Panel {
                    y_label: "axial force [kN]".into(),
                    series: vec![series("tension (+) / compression (−)", |st| {
                        st.axial_force_n / 1e3
                    })],
                },
                Panel {
                    y_label: "torque [kN·m]".into(),
                    series: vec![series("torque", |st| st.torque_nm / 1e3)],
                },
                Panel {
                    y_label: "normal force [N/m]".into(),
                    series: vec![series("wall normal force", |st| st.normal_force_n_per_m)],
                },
            ],
        )?;
    }
    if args.out.json {
        return print_json(&report);
    }
    let op = &s.operation;
    writeln!(
        out,
        "{} — torque & drag ({:?} model)",
        s.name, input.string.model
    )?;
    writeln!(
        out,
        "  string {:.1} m in the hole, {:?} at {:.2} m/min, {:.0} rpm; tool: {:.1} kN, {:.0} N·m",
        report.string_length_m,
        op.motion,
        op.advance * 60.0,
        to_rpm(op.rotary_speed),
        op.tool_force / 1e3,
        op.tool_torque
    )?;
    writeln!(out, "  at the rig:")?;
    writeln!(
        out,
        "    axial force   {:>10.2} kN   (tension +; drag {:.2} kN)",
        rig.axial_force / 1e3,
        rig.drag_force / 1e3
    )?;
    writeln!(
        out,
        "    torque        {:>10.1} N·m  (wall friction {:.1} N·m)",
        rig.torque, rig.friction_torque
    )?;
    writeln!(
        out,
        "    mast power    {:>10.2} kW   (lost to friction W_mf {:.3} kW)",
        report.mast_power_w / 1e3,
        rig.friction_power_mast / 1e3
    )?;
    writeln!(
        out,
        "    rotary power  {:>10.2} kW   (lost to friction W_rf {:.3} kW)",
        report.rotary_power_w / 1e3,
        rig.friction_power_rotary / 1e3
    )?;
    writeln!(
        out,
        "  peak wall normal force {:.1} N/m",
        report.max_normal_force_n_per_m
    )?;
    Ok(())
}
