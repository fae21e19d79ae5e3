//! `edrill plan [FILE]`: the rod-by-rod plan, cover and clearances to utilities.

use crate::output::{print_json, write_csv};
use anyhow::Result;
use edrill::bore::plan::{ClearanceCheck, RodRow};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args, Default)]
#[command(
    after_help = "CSV: one row per rod (number, measured length, pitch, depth, cover, horizontal distance, pitch change, flag, the depth a walkover locator displays and where its locate line falls). SVG: the profile (ground, bore, utilities, soil layers).\n\nExamples:\n  edrill plan crossing.toml --svg profile.svg"
)]
pub struct Args {
    /// Scenario file (TOML); default: the embedded reference job.
    pub file: Option<PathBuf>,
    /// The locator's rod log (CSV: pitch_percent or pitch_deg per rod, optionally rod,
    /// length_m, depth_m, azimuth_deg): check the bore as it was drilled.
    #[arg(long, value_name = "LOG")]
    pub as_built: Option<PathBuf>,
    #[command(flatten)]
    pub out: crate::output::Outputs,
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let study = super::study(args.file.as_deref())?;
    let (study, as_built) = super::as_built(study, args.as_built.as_deref())?;
    let s = study.scenario();
    let input = s.plan_input();
    let mut report = study.plan()?;
    report.as_built = as_built;
    let result = &report.plan;
    if let Some(path) = &args.out.csv {
        write_csv(path, &result.rods)?;
    }
    if args.out.wants_figure() {
        args.out
            .write_figure(&edrill_report::figures::profile_figure(s, &report))?;
    }
    if args.out.json {
        print_json(&report)?;
        return super::conclude(None, report.verdict, &report.findings, false);
    }
    writeln!(
        out,
        "{} — rod-by-rod plan ({:.2} m rods; the rods bend down to a {:.1} m radius)",
        s.name, input.rod_length, input.min_bend_radius
    )?;
    writeln!(
        out,
        "  {:>4} {:>9} {:>9} {:>8} {:>8} {:>8} {:>10} {:>9} {:>9}",
        "rod", "s [m]", "dist [m]", "depth", "cover", "locator", "pitch [%]", "Δ [%]", "max Δ [%]"
    )?;
    for RodRow {
        rod,
        s_m,
        horizontal_m,
        depth_m,
        cover_m,
        pitch_percent,
        pitch_change_percent,
        max_pitch_change_percent,
        too_tight,
        locator_depth_m,
        ..
    } in &result.rods
    {
        let locator = locator_depth_m.map_or("—".into(), |d| format!("{d:.2}"));
        writeln!(
            out,
            "  {rod:>4} {s_m:>9.2} {horizontal_m:>9.2} {depth_m:>8.2} {cover_m:>8.2} {locator:>8} \
             {pitch_percent:>10.2} {pitch_change_percent:>9.2} {max_pitch_change_percent:>9.2}{}",
            if *too_tight { "  TOO TIGHT" } else { "" }
        )?;
    }
    for ClearanceCheck {
        name,
        clearance_m,
        required_clearance_m,
        s_m,
        short,
        ..
    } in &result.clearances
    {
        writeln!(
            out,
            "  {name}: clearance {clearance_m:.2} m at s = {s_m:.1} m (required \
             {required_clearance_m:.2} m){}",
            if *short { "  SHORT" } else { "" }
        )?;
    }
    if let Some(b) = &report.as_built {
        writeln!(
            out,
            "\nAs built ({}, {} rods, {:.1} m drilled against {:.1} m planned): the rows above are \
             the drilled bore's; against the plan at each rod's end",
            b.log, b.rods, b.drilled_length_m, b.planned_length_m
        )?;
        writeln!(
            out,
            "  {:>4} {:>9} {:>10} {:>8} {:>9} {:>10} {:>10} {:>9} {:>10}",
            "rod",
            "s [m]",
            "pitch [%]",
            "depth",
            "planned",
            "Δ depth",
            "Δ dist",
            "lateral",
            "R [m]"
        )?;
        for d in &b.deviations {
            let radius = d.bend_radius_m.map_or("—".into(), |r| format!("{r:.0}"));
            writeln!(
                out,
                "  {:>4} {:>9.2} {:>10.2} {:>8.2} {:>9.2} {:>+10.2} {:>+10.2} {:>9.2} {radius:>10}",
                d.rod,
                d.s_m,
                d.pitch_percent,
                d.depth_m,
                d.planned_depth_m,
                d.depth_offset_m,
                d.horizontal_offset_m,
                d.lateral_offset_m
            )?;
        }
        let pipe = b
            .pipe_min_bend_radius_m
            .map_or(String::new(), |r| format!(", the pipe's {r:.0} m"));
        writeln!(
            out,
            "  largest depth deviation {:+.2} m, lateral {:.2} m; tightest bend over {} rods {} \
             (the rods allow {:.0} m{pipe})",
            b.max_depth_offset_m,
            b.max_lateral_offset_m,
            b.bend_span_rods,
            b.tightest_bend_m
                .map_or("none".into(), |r| format!("{r:.0} m")),
            b.rods_min_bend_radius_m
        )?;
    }
    super::conclude(Some(&mut out), report.verdict, &report.findings, false)
}
