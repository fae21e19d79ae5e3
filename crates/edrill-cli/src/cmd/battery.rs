//! `edrill battery [FILE] [--mean-load POWER] [--json]`: autonomy tables in the layout of the
//! paper's Tables IV and V (pack size × floating charge) and the smallest pack that carries the
//! job.
//!
//! Two bases: a constant mean load ([`mean_load_report`], `--mean-load` or the scenario's
//! `battery.mean_load`), or a simulated job's power series ([`job_report`], for the mission
//! simulation to call: each cell is then the time until the pack runs out with the job repeated).

use crate::output::print_json;
use anyhow::Result;
use edrill::battery::{HOUR, KWH};
use edrill::mission::Ending;
use edrill_study::battery::{
    BatteryOptions, BatteryReport, ChargingReport, EcmReport, SeasonReport, key,
};
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args, Default)]
#[command(
    after_help = "Examples:\n  edrill battery --json\n  edrill battery job.toml --mean-load \"25 kW\"\n  edrill battery job.toml --season 250 --rest-days 1"
)]
pub struct Args {
    /// Scenario file (TOML); default: the embedded reference job.
    pub file: Option<PathBuf>,
    /// Make the tables for this constant mean load instead of the job, e.g. "25 kW".
    #[arg(long, value_name = "POWER")]
    pub mean_load: Option<String>,
    /// Print a JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Age the `[battery] cells` pack over N working days of the job (BLAST-Lite models) and
    /// report its state of health, its end of life and the tables at that state of health.
    #[arg(long, value_name = "N")]
    pub season: Option<usize>,
    /// Rest days after each working day of the season.
    #[arg(long, value_name = "DAYS", default_value_t = 1)]
    pub rest_days: usize,
    /// End of life: the state of health below which the pack is worn out.
    #[arg(long, value_name = "FRACTION", default_value_t = 0.8)]
    pub end_of_life: f64,
    /// Site supply for the charging plan, e.g. "11 kW" (default: unlimited).
    #[arg(long, value_name = "POWER")]
    pub site_supply: Option<String>,
    /// No progress bar on stderr (it is hidden anyway when stderr is not a terminal).
    #[arg(long)]
    pub quiet: bool,
}

fn print_charging(out: &mut dyn Write, c: &ChargingReport) -> std::io::Result<()> {
    match c.smallest_charger_kw {
        Some(kw) => {
            write!(
                out,
                "  charging plan: the smallest charger with which the days repeat is {kw:.2} kW \
                 ({:.2} kW from the supply; overnight {:.1} h of the {:.1} h night)",
                c.supply_kw.unwrap_or(0.0),
                c.night_charging_h.unwrap_or(0.0),
                c.night_h
            )?;
            match c.supply_suffices {
                Some(true) => write!(out, ", within the site supply")?,
                Some(false) => write!(out, ", MORE than the site supply")?,
                None => {}
            }
            writeln!(out)?;
            if let Some(l) = c.generator_litres {
                writeln!(
                    out,
                    "    from a generator of the [compare] engine: {l:.1} L of fuel a night"
                )?;
            }
        }
        None if c.night_h <= 0.0 => writeln!(
            out,
            "  charging plan: the job lasts a day or more, leaving no night to charge in: no \
             charger lets the days repeat"
        )?,
        None => writeln!(
            out,
            "  charging plan: no charger up to the peak load lets the days repeat"
        )?,
    }
    Ok(())
}

fn print_season(out: &mut dyn Write, r: &SeasonReport) -> std::io::Result<()> {
    writeln!(
        out,
        "  season: {} working days with {} rest day(s) after each ({:.0} calendar days, {:.0} \
         equivalent full cycles): state of health {:.1} %, resistance ×{:.3}",
        r.working_days,
        r.rest_days,
        r.calendar_days,
        r.equivalent_full_cycles,
        r.final_state_of_health * 100.0,
        r.final_resistance_growth
    )?;
    match r.end_of_life_day {
        Some(d) => writeln!(
            out,
            "    end of life ({:.0} %) on calendar day {d:.0} ({:.1} years){}",
            r.end_of_life * 100.0,
            d / 365.0,
            if r.end_of_life_within_season {
                ""
            } else {
                ", the season's pattern continued"
            }
        )?,
        None => writeln!(
            out,
            "    end of life ({:.0} %) not reached within 30 years",
            r.end_of_life * 100.0
        )?,
    }
    if let Some(d) = r.job_fails_on_day {
        writeln!(
            out,
            "    the aged pack no longer carries the job from working day {d}"
        )?;
    }
    Ok(())
}

fn print_ecm(out: &mut dyn Write, e: &EcmReport) -> std::io::Result<()> {
    writeln!(
        out,
        "  equivalent-circuit pack: {} {}s{}p, {:.1} kWh nominal, the job {}",
        e.chemistry,
        e.series,
        e.parallel,
        e.nominal_kwh,
        match &e.job_ending {
            Ending::Finished => "finished".to_string(),
            Ending::Interrupted(why) => format!("was interrupted ({why})"),
        }
    )?;
    if let (Some(why), Some(at)) = (&e.pack_limit, e.pack_limit_at_h) {
        writeln!(out, "    the pack ended the job at {at:.2} h: {why}")?;
    }
    writeln!(
        out,
        "    SOC {:.0} % at the end (lowest {:.0} %); cell voltage {:.3}-{:.3} V (pack down to \
         {:.0} V); current up to {:.0} A out, {:.0} A in; cells up to {:.1} °C",
        e.final_soc * 100.0,
        e.min_soc * 100.0,
        e.min_cell_voltage_v,
        e.max_cell_voltage_v,
        e.min_pack_voltage_v,
        e.max_discharge_current_a,
        e.max_charge_current_a,
        e.max_temperature_c
    )?;
    writeln!(
        out,
        "    heat in the cells {:.2} kWh ({:.1} % of the energy drawn from the chemistry)",
        e.losses_kwh,
        e.loss_fraction * 100.0
    )?;
    if let Some(first) = &e.first_derating {
        writeln!(
            out,
            "    derated for {:.2} h, {:.2} kWh not delivered; first: {first}",
            e.derated_h, e.shortfall_kwh
        )?;
    }
    if e.cold_charge_h > 0.0 {
        writeln!(
            out,
            "    too cold to take charge for {:.2} h (below the cells' minimum charging temperature); the \
             charging plan below assumes they take it: warm the pack to charge it",
            e.cold_charge_h
        )?;
    }
    Ok(())
}

fn hours(cell: Option<f64>) -> String {
    match cell {
        None => "unbounded".to_string(),
        Some(s) => {
            let minutes = (s / 60.0).round() as u64;
            format!("{:.2} ({}:{:02})", s / HOUR, minutes / 60, minutes % 60)
        }
    }
}

/// The tables in the layout of Tables IV and V.
pub fn print(out: &mut dyn Write, report: &BatteryReport) -> std::io::Result<()> {
    let t = report.table();
    let p = &report.pack;
    match report.mean_load_kw {
        Some(kw) => writeln!(
            out,
            "{} — machine autonomy in hours (h:mm) at a mean load of {kw} kW",
            report.scenario
        )?,
        None => writeln!(
            out,
            "{} — machine autonomy in hours (h:mm), the job repeated",
            report.scenario
        )?,
    }
    let c_rate = |c: Option<f64>| c.map_or("no limit".to_string(), |c| format!("{c} C"));
    writeln!(
        out,
        "  pack: depth of discharge {:.0} %, state of health {:.0} %, efficiency charge {:.0} % / \
         discharge {:.0} %, discharge {}, charge {}",
        p.depth_of_discharge * 100.0,
        p.state_of_health * 100.0,
        p.charge_efficiency * 100.0,
        p.discharge_efficiency * 100.0,
        c_rate(p.max_discharge_c_rate),
        c_rate(p.max_charge_c_rate)
    )?;
    let header: Vec<String> = t
        .charge_powers
        .iter()
        .map(|&w| {
            if w == 0.0 {
                "no floating charge".to_string()
            } else {
                format!("{} kW floating charge", key(w / 1e3))
            }
        })
        .collect();
    write!(out, "  {:<10}", "battery")?;
    for h in &header {
        write!(out, "{h:>24}")?;
    }
    writeln!(out)?;
    for (energy, row) in t.pack_energies.iter().zip(&t.autonomy) {
        write!(out, "  {:<10}", format!("{} kWh", key(energy / KWH)))?;
        for cell in row {
            write!(out, "{:>24}", hours(*cell))?;
        }
        writeln!(out)?;
    }
    let charge = if report.charger_kw == 0.0 {
        "no floating charge".to_string()
    } else {
        format!("{} kW floating charge", key(report.charger_kw))
    };
    let job = match report.mean_load_kw {
        Some(kw) => format!("{:.1} h at {kw} kW", report.job_duration_h),
        None => format!("one pass of the job ({:.1} h)", report.job_duration_h),
    };
    match report.smallest_pack_kwh {
        Some(kwh) => writeln!(
            out,
            "  smallest pack for {job} with {charge}: {} kWh (lowest SOC {:.0} %)",
            key(kwh),
            report.smallest_pack_min_soc.unwrap_or(0.0) * 100.0
        )?,
        None => writeln!(out, "  no pack among the sizes carries {job} with {charge}")?,
    }
    Ok(())
}

pub fn run(args: &Args) -> Result<()> {
    let mut out = crate::output::stdout();
    let study = super::study(args.file.as_deref())?;
    let options = BatteryOptions {
        mean_load: args.mean_load.clone(),
        season: args.season,
        rest_days: args.rest_days,
        end_of_life: args.end_of_life,
        site_supply: args.site_supply.clone(),
    };
    let report = study.battery(&options, &mut super::Bar::new(args.quiet, "job"))?;
    if args.json {
        return print_json(&report);
    }
    print(&mut out, &report)?;
    if let Some(e) = &report.equivalent_circuit {
        print_ecm(&mut out, e)?;
    }
    if let Some(c) = &report.charging_plan {
        print_charging(&mut out, c)?;
    }
    if let Some(r) = &report.season {
        print_season(&mut out, r)?;
    }
    if report.basis == "mean load" && args.mean_load.is_none() {
        writeln!(
            out,
            "  (mean load from the scenario's battery.mean_load; --mean-load POWER to change it)"
        )?;
    }
    Ok(())
}
