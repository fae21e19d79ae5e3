//! `sweep`: the whole job over a sweep's cases (grid, random, Latin hypercube), in parallel on
//! every core (rayon), one row of figures per case, and the distribution of each result with
//! the inputs that move it most (Spearman's ρ). Writing the rows (Parquet, CSV) is the face's.

use crate::{Context, Error, Result, Study};
use edrill::explore::{self, JobFigures, PHASE_KINDS};
use edrill_scenario::sweep::{Case, Cell, Sweep};
use rayon::prelude::*;
use serde::Serialize;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// One case's results.
#[derive(Debug, Clone)]
pub struct SweepRow {
    /// The case's number in the whole sweep, 1-based.
    pub case: usize,
    /// Its inputs, one per parameter.
    pub inputs: Vec<Cell>,
    /// Its job's figures.
    pub figures: JobFigures,
}

/// The job of one case, simulated on its battery.
fn run_case(sweep: &Sweep, case: &Case) -> Result<SweepRow> {
    let study = Study::new(sweep.scenario(case)?);
    let (job, result) = (study.simulate(&mut crate::Quiet))
        .context_with(|| format!("case {} ({})", case.number, sweep.describe(case)))?;
    Ok(SweepRow {
        case: case.number,
        inputs: sweep
            .parameters
            .iter()
            .zip(&case.values)
            .map(|(p, v)| p.cell(v))
            .collect(),
        figures: JobFigures::of(&job, &result),
    })
}

/// The cases of shard `shard` = (i, n), 1-based: the cases i, i+n, i+2n, …
pub fn shard_cases(sweep: &Sweep, shard: (usize, usize)) -> Vec<&Case> {
    sweep
        .cases
        .iter()
        .filter(|c| (c.number - 1) % shard.1 == shard.0 - 1)
        .collect()
}

/// Runs `cases` in parallel, `done` called after each with the number finished. Every case is
/// validated before any runs: a bad one is refused at once (the lowest-numbered), nothing run.
/// Once `done` answers [`ControlFlow::Break`] no further case starts, and the sweep ends with
/// [`Error::Interrupted`].
pub fn run_cases(
    sweep: &Sweep,
    cases: &[&Case],
    done: &(dyn Fn(usize) -> ControlFlow<()> + Sync),
) -> Result<Vec<SweepRow>> {
    if let Some((_, e)) = cases
        .par_iter()
        .filter_map(|c| sweep.scenario(c).err().map(|e| (c.number, e)))
        .min_by_key(|(number, _)| *number)
    {
        return Err(e.into());
    }
    let finished = AtomicUsize::new(0);
    let stopped = AtomicBool::new(false);
    let rows: Vec<Option<Result<SweepRow>>> = cases
        .par_iter()
        .map(|c| {
            if stopped.load(Ordering::Relaxed) {
                return None;
            }
            let row = run_case(sweep, c);
            if done(finished.fetch_add(1, Ordering::Relaxed) + 1).is_break() {
                stopped.store(true, Ordering::Relaxed);
            }
            Some(row)
        })
        .collect();
    if stopped.load(Ordering::Relaxed) {
        return Err(Error::Interrupted {
            done: finished.load(Ordering::Relaxed),
            total: cases.len(),
        });
    }
    rows.into_iter().flatten().collect()
}

/// A result column: name, unit, and its value in a row.
pub type Getter = fn(&JobFigures) -> Option<f64>;

/// The result columns of a sweep: name, unit and the value in a row.
pub fn results() -> Vec<(&'static str, &'static str, Getter)> {
    vec![
        ("duration_h", "h", |f| Some(f.duration / 3600.0)),
        ("energy_kwh", "kWh", |f| Some(f.energy / 3.6e6)),
        ("mean_power_kw", "kW", |f| Some(f.mean_power / 1e3)),
        ("peak_power_kw", "kW", |f| Some(f.peak_power / 1e3)),
        ("lowest_soc_pct", "%", |f| {
            f.lowest_state_of_charge.map(|x| 100.0 * x)
        }),
        ("final_soc_pct", "%", |f| {
            f.final_state_of_charge.map(|x| 100.0 * x)
        }),
        ("rotary_use_pct", "%", |f| Some(100.0 * f.limit_use.rotary)),
        ("mast_use_pct", "%", |f| Some(100.0 * f.limit_use.mast)),
        ("pump_use_pct", "%", |f| Some(100.0 * f.limit_use.pump)),
    ]
}

/// The energy-per-phase columns' names, in [`PHASE_KINDS`]' order.
pub const PHASE_COLUMNS: [&str; 7] = [
    "installation_kwh",
    "pilot_bore_kwh",
    "tool_change_kwh",
    "reaming_kwh",
    "trip_in_kwh",
    "pullback_kwh",
    "uninstall_kwh",
];

const _: () = assert!(PHASE_COLUMNS.len() == PHASE_KINDS.len());

/// A column's values, one per row.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Values {
    /// Whole numbers (the case's number).
    Count(Vec<u64>),
    /// Numbers, none where a case has no value.
    Number(Vec<Option<f64>>),
    /// Text, none where a case has no value.
    Text(Vec<Option<String>>),
}

/// One column of a sweep's table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Column {
    /// Its name: `case`, a parameter's scenario path, or a result's name.
    pub name: String,
    /// Its unit (`1` for a ratio), none for text and counts.
    pub unit: Option<String>,
    /// A row may have no value (a file's column is nullable).
    pub optional: bool,
    /// One value per row.
    pub values: Values,
}

/// The sweep's rows as columns, as its Parquet and CSV files hold them: `case`, one column per
/// parameter (a number in its unit, or text when a value is not a number), the [`results`],
/// `status`, `reason`, `reason_message`, `binding_limit` and the energy per kind of phase
/// ([`PHASE_COLUMNS`], kWh).
pub fn table(sweep: &Sweep, rows: &[SweepRow]) -> Vec<Column> {
    let column = |name: &str, unit: Option<&str>, optional, values| Column {
        name: name.into(),
        unit: unit.map(String::from),
        optional,
        values,
    };
    let text = |name: &str, optional, get: &dyn Fn(&SweepRow) -> Option<String>| {
        column(
            name,
            None,
            optional,
            Values::Text(rows.iter().map(get).collect()),
        )
    };
    let mut out = vec![column(
        "case",
        None,
        false,
        Values::Count(rows.iter().map(|r| r.case as u64).collect()),
    )];
    for (k, p) in sweep.parameters.iter().enumerate() {
        let numbers: Option<Vec<Option<f64>>> = (rows.iter())
            .map(|r| match r.inputs[k] {
                Cell::Number(x) => Some(Some(x)),
                Cell::Text(_) => None,
            })
            .collect();
        out.push(match numbers {
            Some(values) => {
                let unit = p.value_unit().unwrap_or_else(|| "1".into());
                column(&p.path, Some(&unit), false, Values::Number(values))
            }
            None => text(&p.path, false, &|r: &SweepRow| {
                Some(match &r.inputs[k] {
                    Cell::Number(x) => x.to_string(),
                    Cell::Text(s) => s.clone(),
                })
            }),
        });
    }
    for (name, unit, get) in results() {
        let values: Vec<Option<f64>> = rows.iter().map(|r| get(&r.figures)).collect();
        let optional = values.iter().any(Option::is_none);
        out.push(column(name, Some(unit), optional, Values::Number(values)));
    }
    out.push(text("status", false, &|r: &SweepRow| {
        Some(
            if r.figures.finished {
                "finished"
            } else {
                "interrupted"
            }
            .into(),
        )
    }));
    // A finished job has no reason: these two are optional whatever the rows.
    out.push(text("reason", true, &|r: &SweepRow| {
        r.figures.reason.map(String::from)
    }));
    out.push(text("reason_message", true, &|r: &SweepRow| {
        r.figures.reason_message.clone()
    }));
    out.push(text("binding_limit", false, &|r: &SweepRow| {
        Some(r.figures.limit_use.binding().into())
    }));
    for (k, name) in PHASE_COLUMNS.iter().enumerate() {
        let values = (rows.iter())
            .map(|r| Some(r.figures.energy_by_phase[k] / 3.6e6))
            .collect();
        out.push(column(name, Some("kWh"), false, Values::Number(values)));
    }
    out
}

/// One result's distribution over the finished jobs.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Distribution {
    /// The result's column name.
    pub result: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Finished jobs with a value.
    pub cases: usize,
    /// Mean.
    pub mean: f64,
    /// 5 % quantile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95 % quantile.
    pub p95: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Spearman's ρ of each numeric input with this result, strongest first.
    pub moved_by: Vec<(String, f64)>,
}

/// The sweep's summary: what `edrill sweep --json` prints, beside the files written.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SweepSummary<'a> {
    /// The sweep's name.
    pub sweep: &'a str,
    /// Its base scenario.
    pub scenario: &'a str,
    /// How the cases were drawn.
    pub sampling: &'static str,
    /// The seed.
    pub seed: u64,
    /// This shard, `i/n`.
    pub shard: String,
    /// Cases with a value.
    pub cases: usize,
    /// Cases whose job finished.
    pub finished: usize,
    /// Interrupted cases, by reason.
    pub interrupted: BTreeCount,
    /// Each result's distribution.
    pub results: Vec<Distribution>,
}

/// How many cases stopped for each reason.
pub type BTreeCount = std::collections::BTreeMap<&'static str, usize>;

/// The distribution of each result over the finished jobs of `rows` and the inputs that move
/// it most; the interrupted are counted apart, by their reason (a job stopped early is short and
/// cheap, and would pull every statistic down).
pub fn summary<'a>(sweep: &'a Sweep, rows: &[SweepRow], shard: (usize, usize)) -> SweepSummary<'a> {
    let mut interrupted = BTreeCount::new();
    for r in rows {
        if let Some(why) = r.figures.reason {
            *interrupted.entry(why).or_default() += 1;
        }
    }
    let inputs: Vec<(String, Vec<f64>)> = sweep
        .parameters
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            rows.iter()
                .map(|r| match r.inputs[k] {
                    Cell::Number(x) => Some(x),
                    Cell::Text(_) => None,
                })
                .collect::<Option<Vec<f64>>>()
                .map(|x| (p.path.clone(), x))
        })
        .collect();
    let results = results()
        .into_iter()
        .filter_map(|(name, unit, get)| {
            let pairs: Vec<(usize, f64)> = rows
                .iter()
                .enumerate()
                .filter(|(_, r)| r.figures.finished)
                .filter_map(|(i, r)| get(&r.figures).map(|v| (i, v)))
                .collect();
            let mut sorted: Vec<f64> = pairs.iter().map(|p| p.1).collect();
            if sorted.is_empty() {
                return None;
            }
            sorted.sort_by(f64::total_cmp);
            let (lo, hi) = (sorted[0], sorted[sorted.len() - 1]);
            // A result that does not move (but for rounding) is moved by nothing.
            let moves = hi - lo > 1e-9 * lo.abs().max(hi.abs());
            let y: Vec<f64> = pairs.iter().map(|p| p.1).collect();
            let mut moved_by: Vec<(String, f64)> = inputs
                .iter()
                .filter(|_| moves)
                .filter_map(|(path, x)| {
                    let x: Vec<f64> = pairs.iter().map(|p| x[p.0]).collect();
                    explore::spearman(&x, &y).map(|rho| (path.clone(), rho))
                })
                .collect();
            moved_by.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
            Some(Distribution {
                result: name,
                unit,
                cases: sorted.len(),
                mean: sorted.iter().sum::<f64>() / sorted.len() as f64,
                p5: explore::quantile(&sorted, 0.05),
                p50: explore::quantile(&sorted, 0.5),
                p95: explore::quantile(&sorted, 0.95),
                min: sorted[0],
                max: sorted[sorted.len() - 1],
                moved_by,
            })
        })
        .collect();
    SweepSummary {
        sweep: &sweep.name,
        scenario: &sweep.base_name,
        sampling: sweep.sampling_name(),
        seed: sweep.seed,
        shard: format!("{}/{}", shard.0, shard.1),
        cases: rows.len(),
        finished: rows.iter().filter(|r| r.figures.finished).count(),
        interrupted,
        results,
    }
}

/// What `edrill sweep --json` prints: the summary and the files written.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SweepOutput<'a> {
    /// The summary.
    #[serde(flatten)]
    pub summary: SweepSummary<'a>,
    /// The files written, with their paths.
    pub files: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use edrill::explore::LimitUse;

    fn row(case: usize, hours: f64, reason: Option<&'static str>) -> SweepRow {
        SweepRow {
            case,
            inputs: vec![Cell::Number(case as f64)],
            figures: JobFigures {
                duration: hours * 3600.0,
                energy: 10.0 * hours * 3.6e6,
                mean_power: 10e3,
                peak_power: 20e3,
                lowest_state_of_charge: Some(0.5),
                final_state_of_charge: Some(0.5),
                finished: reason.is_none(),
                reason,
                reason_message: reason.map(String::from),
                limit_use: LimitUse::default(),
                energy_by_phase: [0.0; 7],
            },
        }
    }

    #[test]
    fn the_statistics_are_of_the_finished_jobs_and_the_interrupted_are_counted_apart() {
        let sweep = edrill_scenario::sweep::parse(
            "sweep.toml",
            "scenario = \"reference\"\n[[parameter]]\npath = \"friction.mu\"\nvalues = [0.1, 0.2, 0.3, 0.4, 0.5]\n",
            None,
        )
        .unwrap();
        // Two jobs stopped early (1 h and 2 h) beside three finished ones of 10, 20 and 30 h:
        // the interrupted would make the minimum 1 h and the 5 % quantile 1.2 h.
        let rows = [
            row(1, 10.0, None),
            row(2, 1.0, Some("rotary-limit")),
            row(3, 20.0, None),
            row(4, 2.0, Some("battery-empty")),
            row(5, 30.0, None),
        ];
        let s = summary(&sweep, &rows, (1, 1));
        assert_eq!((s.cases, s.finished), (5, 3));
        assert_eq!(
            s.interrupted.into_iter().collect::<Vec<_>>(),
            [("battery-empty", 1), ("rotary-limit", 1)]
        );
        let d = s.results.iter().find(|d| d.result == "duration_h").unwrap();
        // Type-7 quantiles of 10, 20, 30 h, exact but for rounding (1e-12).
        assert_eq!((d.cases, d.min, d.max), (3, 10.0, 30.0));
        assert!(
            (d.p5 - 11.0).abs() < 1e-12 && (d.mean - 20.0).abs() < 1e-12,
            "{d:?}"
        );
        // Over the finished, the duration grows with the input: ρ = +1 (1e-12).
        assert!((d.moved_by[0].1 - 1.0).abs() < 1e-12, "{:?}", d.moved_by);
        let soc = s
            .results
            .iter()
            .find(|d| d.result == "lowest_soc_pct")
            .unwrap();
        assert_eq!((soc.unit, soc.mean), ("%", 50.0));
    }
}
