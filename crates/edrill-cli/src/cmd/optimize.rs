//! `edrill optimize SPEC`: the settings that minimise the job's duration, energy or cost while
//! no limit binds and the pack carries the day, and the smallest pack and charger for them.

use crate::output::stdout;
use anyhow::Result;
use std::io::Write;
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(after_help = "\
A point is feasible when the job finishes on the scenario's pack (no drive or pump limit stops \
it, the pack does not run out) and leaves the file's `margin` (default 10 %) of every drive's and \
the pump's limit free. The search is argmin's Nelder-Mead simplex from the scenario's \
own settings, within each variable's [min, max], running at most `max_evaluations` jobs; the \
result is the best feasible point it evaluated. A variable that ends at one of its bounds is \
flagged: the bound, not the rig, stopped it there. At that point: the limits' use (load over limit, the largest over the strokes), the \
smallest of the [battery] sizes that carries the job from full, and the smallest charger with \
which the days repeat.\n\nExamples:\n  edrill optimize scenarios/optimize.toml --json")]
pub struct Args {
    /// Optimisation file (TOML): `scenario`, `objective`, `[[variable]]` tables.
    pub spec: PathBuf,
    /// Print a JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let o = edrill_scenario::optimize::load(&args.spec)?;
    let bar = crate::output::progress(o.max_evaluations, args.quiet, "optimize");
    let report =
        edrill_study::optimize::optimize(&o, &args.spec.display().to_string(), &mut |f: f64| {
            bar.set_position((f * o.max_evaluations as f64).round() as u64);
            std::ops::ControlFlow::Continue(())
        });
    bar.finish_and_clear();
    let report = report?;
    if args.json {
        return crate::output::print_json(&report);
    }
    let mut out = stdout();
    let r = &report;
    let unit = r.unit;
    writeln!(
        out,
        "{} on {}: minimise the {}, {} of {} points evaluated, {:.0} % of every limit kept free",
        r.optimisation, r.scenario, r.objective, r.evaluations, r.max_evaluations, r.margin_percent
    )?;
    let with_unit = |v: f64, unit: &Option<String>| match unit {
        Some(u) => format!("{v:.4} {u}"),
        None => format!("{v:.4}"),
    };
    for (name, p) in [("start", &r.start), ("optimum", &r.optimum)] {
        let settings: Vec<String> = (p.settings.iter().zip(&r.variables))
            .map(|((k, v), var)| format!("{k} = {}", with_unit(*v, &var.unit)))
            .collect();
        writeln!(
            out,
            "  {name:<8} {:.4} {unit}: {} ({:.2} h, {:.1} kWh; rotary {:.0} %, mast {:.0} %, pump {:.0} % of their limits)",
            p.objective,
            settings.join(", "),
            p.duration_h,
            p.energy_kwh,
            100.0 * p.limit_use.rotary,
            100.0 * p.limit_use.mast,
            100.0 * p.limit_use.pump,
        )?;
    }
    writeln!(
        out,
        "  {:.1} % lower than the scenario's own settings; closest limit at the optimum: {} \
         ({:.0} % of its limit)",
        r.improvement_percent,
        r.optimum.binding_limit,
        100.0 * r.optimum.limit_use.most(),
    )?;
    for v in &r.variables {
        if let Some(bound) = v.at_bound {
            let at = if bound == "min" { v.min } else { v.max };
            writeln!(
                out,
                "  {} is at its {bound} bound ({}): the bound, not the rig, stopped the search \
                 there; widen it to look further",
                v.path,
                with_unit(at, &v.unit)
            )?;
        }
    }
    match r.smallest_pack_kwh {
        Some(kwh) => writeln!(
            out,
            "  smallest pack of [battery] sizes that carries it: {kwh:.0} kWh"
        )?,
        None => writeln!(out, "  none of the [battery] sizes carries it from full")?,
    }
    match r.smallest_charger_kw {
        Some(kw) => writeln!(
            out,
            "  smallest charger with which the days repeat: {kw:.1} kW"
        )?,
        None => writeln!(
            out,
            "  no charger up to the peak load makes the days repeat"
        )?,
    }
    Ok(())
}
