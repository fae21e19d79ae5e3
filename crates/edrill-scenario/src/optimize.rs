//! Optimisation files: a base scenario, the settings to choose (scenario paths between bounds)
//! and what to minimise, for `edrill optimize`.
//!
//! ```toml
//! scenario = "reference"
//! objective = "duration"            # duration (default) | energy | cost
//! # cost = { per_hour = 180, per_kwh = 0.3 }   # for objective = "cost", in any one currency
//! max_evaluations = 200             # points the search evaluates, the start included; default 200
//! margin = "10 %"                   # of every drive's and the pump's limit kept free; default 10 %
//!
//! [[variable]]
//! path = "job.reaming[0].advance"
//! unit = "m/min"
//! min = 0.1
//! max = 1.0                         # the search starts from the base scenario's own value
//! ```
//!
//! The variables are a sweep's parameters, uniform between their bounds
//! ([`crate::sweep::Sweep`]); each point the optimiser evaluates is a case of it, validated like
//! a scenario. The start is the base's own value of each variable (or `start`), which must lie
//! within its bounds. A path may set every pass at once (`job.reaming[*].advance`).

use crate::error::{ScenarioError, Source};
use crate::sweep::{self, Levels, Parameter, Sweep, segments};
use edrill::explore::Distribution;
use edrill::units::parse_quantity;
use serde::Deserialize;
use std::path::Path;
use toml::{Spanned, Value};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOptimization {
    scenario: Spanned<String>,
    objective: Option<Spanned<String>>,
    cost: Option<Spanned<RawCost>>,
    max_evaluations: Option<Spanned<i64>>,
    margin: Option<Spanned<Value>>,
    #[serde(default, rename = "variable")]
    variables: Vec<Spanned<RawVariable>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[derive(Clone, Copy)]
struct RawCost {
    per_hour: f64,
    per_kwh: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariable {
    path: Spanned<String>,
    unit: Option<Spanned<String>>,
    min: Spanned<f64>,
    max: Spanned<f64>,
    start: Option<Spanned<f64>>,
}

/// What the optimiser minimises.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// The job's duration.
    Duration,
    /// The energy it draws.
    Energy,
    /// `per_hour · hours + per_kwh · kWh`.
    Cost {
        /// Cost of an hour of the job.
        per_hour: f64,
        /// Cost of a kWh drawn.
        per_kwh: f64,
    },
}

impl Objective {
    /// The objective of a job of `duration` s that drew `energy` J.
    pub fn of(&self, duration: f64, energy: f64) -> f64 {
        let (h, kwh) = (duration / 3600.0, energy / 3.6e6);
        match *self {
            Self::Duration => h,
            Self::Energy => kwh,
            Self::Cost { per_hour, per_kwh } => per_hour * h + per_kwh * kwh,
        }
    }

    /// Its name and unit, e.g. `("duration", "h")`.
    pub fn label(&self) -> (&'static str, &'static str) {
        match self {
            Self::Duration => ("duration", "h"),
            Self::Energy => ("energy", "kWh"),
            Self::Cost { .. } => ("cost", "currency"),
        }
    }
}

/// A validated optimisation.
#[derive(Debug, Clone)]
pub struct Optimization {
    /// The variables as a sweep's parameters (no cases): [`Sweep::case_at`] gives a point's.
    pub problem: Sweep,
    /// What to minimise.
    pub objective: Objective,
    /// The most points to evaluate (each a job), the start included.
    pub max_evaluations: usize,
    /// The share of each limit (rotary, mast, pump) a feasible job leaves free, in [0, 1).
    pub margin: f64,
    /// The start in the unit cube: the base's own settings.
    pub start: Vec<f64>,
    /// Each variable's `(min, max)`, in its unit.
    pub bounds: Vec<(f64, f64)>,
}

type R<T> = Result<T, ScenarioError>;

/// The share of each limit an optimum leaves free unless the file says otherwise.
pub const DEFAULT_MARGIN: f64 = 0.1;

/// Read and validate an optimisation file.
pub fn load(path: &Path) -> R<Optimization> {
    let (name, text) = crate::read_text(path)?;
    parse(&name, &text, path.parent())
}

/// The value at `path` in `table`, if there is one (through `[*]`, the one every element has).
fn get<'a>(table: &'a toml::Table, path: &[sweep::Segment]) -> Option<&'a Value> {
    fn at<'a>(here: &'a Value, path: &[sweep::Segment]) -> Option<&'a Value> {
        let Some((first, rest)) = path.split_first() else {
            return Some(here);
        };
        match (first, here) {
            (sweep::Segment::Key(k), Value::Table(t)) => at(t.get(k)?, rest),
            (sweep::Segment::Index(i), Value::Array(a)) => at(a.get(*i)?, rest),
            (sweep::Segment::Each, Value::Array(a)) => {
                let all: Option<Vec<&Value>> = a.iter().map(|v| at(v, rest)).collect();
                let all = all?;
                let first = *all.first()?;
                all.iter().all(|v| *v == first).then_some(first)
            }
            _ => None,
        }
    }
    let (sweep::Segment::Key(k), rest) = path.split_first()? else {
        return None;
    };
    at(table.get(k)?, rest)
}

/// Validate an optimisation's text; `base_dir` resolves the base scenario's file.
pub fn parse(name: &str, text: &str, base_dir: Option<&Path>) -> R<Optimization> {
    let src = Source::new(name, text);
    let raw: RawOptimization = toml::from_str(text).map_err(|e| src.from_toml(&e))?;
    let objective_span = raw.objective.as_ref().map_or(0..0, Spanned::span);
    let objective = match (
        raw.objective.as_ref().map(|o| o.get_ref().as_str()),
        &raw.cost,
    ) {
        (None | Some("duration"), None) => Objective::Duration,
        (Some("energy"), None) => Objective::Energy,
        (Some("cost"), Some(c)) => {
            let RawCost { per_hour, per_kwh } = *c.get_ref();
            let valid = |x: f64| x >= 0.0 && x.is_finite();
            if !(valid(per_hour) && valid(per_kwh)) || per_hour + per_kwh <= 0.0 {
                return Err(src.error(
                    c.span(),
                    "cost",
                    "per_hour and per_kwh must be finite, ≥ 0 and not both 0",
                ));
            }
            Objective::Cost { per_hour, per_kwh }
        }
        (Some("cost"), None) => {
            return Err(src.error(
                objective_span,
                "objective",
                "a cost needs cost = { per_hour, per_kwh }",
            ));
        }
        (None | Some("duration" | "energy"), Some(c)) => {
            return Err(src.error(c.span(), "cost", "cost is for objective = \"cost\""));
        }
        (Some(other), _) => {
            return Err(src.error(
                objective_span,
                "objective",
                format!("`{other}`: expected duration, energy or cost"),
            ));
        }
    };
    let max_evaluations = match &raw.max_evaluations {
        None => 200,
        Some(m) => usize::try_from(*m.get_ref())
            .ok()
            .filter(|n| (1..=100_000).contains(n))
            .ok_or_else(|| src.error(m.span(), "max_evaluations", "expected 1 to 100000"))?,
    };
    let margin = match &raw.margin {
        None => DEFAULT_MARGIN,
        Some(m) => {
            let x = match m.get_ref() {
                Value::Float(x) => Some(*x),
                Value::Integer(i) => Some(*i as f64),
                Value::String(s) => (s.trim().strip_suffix('%'))
                    .and_then(|n| n.trim().parse::<f64>().ok())
                    .map(|p| p / 100.0),
                _ => None,
            };
            x.filter(|x| (0.0..1.0).contains(x)).ok_or_else(|| {
                src.error(
                    m.span(),
                    "margin",
                    "expected a share of each limit kept free: a number in [0, 1) or a \
                     percentage such as \"10 %\"",
                )
            })?
        }
    };
    let (base_name, base, base_dir) =
        sweep::base_scenario(&src, &raw.scenario, base_dir, "the optimiser")?;
    if raw.variables.is_empty() {
        return Err(src.error(
            0..0,
            "variable",
            "no [[variable]]: name at least one setting",
        ));
    }
    let (mut parameters, mut start, mut bounds) = (Vec::new(), Vec::new(), Vec::new());
    for v in &raw.variables {
        let v = v.get_ref();
        let path = v.path.get_ref().clone();
        let Some(segs) = segments(&path) else {
            return Err(src.error(
                v.path.span(),
                "variable.path",
                format!("`{path}` is not a scenario path"),
            ));
        };
        if parameters.iter().any(|p: &Parameter| p.path == path) {
            return Err(src.error(
                v.path.span(),
                "variable.path",
                format!("`{path}` is given twice"),
            ));
        }
        let unit = v.unit.as_ref().map(|u| u.get_ref().trim().to_string());
        let (min, max) = (*v.min.get_ref(), *v.max.get_ref());
        let d = Distribution::uniform(min, max)
            .map_err(|e| src.error(v.max.span(), "variable.max", e.to_string()))?;
        // The start: `start`, else the base's own value, in the variable's unit.
        let own = match (&v.start, get(&base, &segs)) {
            (Some(s), _) => Some((*s.get_ref(), s.span())),
            (None, Some(Value::Float(x))) if unit.is_none() => Some((*x, v.path.span())),
            (None, Some(Value::Integer(i))) if unit.is_none() => Some((*i as f64, v.path.span())),
            (None, Some(Value::String(q))) => unit.as_ref().and_then(|u| {
                let (a, b) = (
                    parse_quantity(q).ok()?,
                    parse_quantity(&format!("1 {u}")).ok()?,
                );
                (a.dimension == b.dimension).then_some((a.value / b.value, v.path.span()))
            }),
            _ => None,
        };
        let Some((x0, span)) = own else {
            return Err(src.error(
                v.path.span(),
                "variable.start",
                format!(
                    "the base scenario has no one value of `{path}` in {}: give `start`",
                    unit.as_deref().unwrap_or("plain numbers")
                ),
            ));
        };
        if !(min..=max).contains(&x0) {
            return Err(src.error(
                span,
                "variable.start",
                format!("the start {x0} of `{path}` is outside [min, max] = [{min}, {max}]"),
            ));
        }
        start.push((x0 - min) / (max - min));
        bounds.push((min, max));
        parameters.push(Parameter {
            path,
            unit,
            line: src.locate(v.min.span().start).0,
            levels: Levels::Distribution(d),
        });
    }
    let problem = Sweep {
        name: name.to_string(),
        base_name,
        base,
        base_dir,
        sampling: None,
        seed: 0,
        parameters,
        cases: vec![],
    };
    problem.check_paths(&problem.case_at(0, &start).values)?;
    Ok(Optimization {
        problem,
        objective,
        max_evaluations,
        margin,
        start,
        bounds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(text: &str) -> ScenarioError {
        parse("opt.toml", text, None).expect_err("refused")
    }

    #[test]
    fn the_start_is_the_base_value_in_the_unit_cube() {
        let o = parse(
            "opt.toml",
            "scenario = \"reference\"\n[[variable]]\npath = \"job.reaming[0].advance\"\nunit = \"m/min\"\nmin = 0.1\nmax = 0.6\n[[variable]]\npath = \"friction.mu\"\nmin = 0.2\nmax = 0.4\n",
            None,
        )
        .unwrap();
        // The reference reams at 0.35 m/min with μ = 0.3 (1e-12).
        assert!(
            (o.start[0] - 0.5).abs() < 1e-12 && (o.start[1] - 0.5).abs() < 1e-12,
            "{:?}",
            o.start
        );
        assert_eq!(o.objective, Objective::Duration);
        let case = o.problem.case_at(1, &o.start);
        assert!(o.problem.scenario(&case).is_ok());
        assert_eq!(
            Objective::Cost {
                per_hour: 100.0,
                per_kwh: 0.5
            }
            .of(7200.0, 3.6e8),
            250.0
        );
    }

    #[test]
    fn a_margin_is_a_share_or_a_percentage_and_every_pass_can_be_one_variable() {
        let with = |extra: &str| {
            parse(
                "opt.toml",
                &format!(
                    "scenario = \"reference\"\n{extra}[[variable]]\npath = \"job.reaming[*].advance\"\nunit = \"m/min\"\nmin = 0.1\nmax = 0.6\n"
                ),
                None,
            )
            .unwrap()
        };
        assert_eq!(with("").margin, DEFAULT_MARGIN);
        assert_eq!(with("margin = 0.05\n").margin, 0.05);
        assert!((with("margin = \"15 %\"\n").margin - 0.15).abs() < 1e-15);
        // The reference's one ream advances at 0.35 m/min: the start is its value (1e-12).
        let o = with("");
        assert!((o.start[0] - 0.5).abs() < 1e-12, "{:?}", o.start);
        let s = o.problem.scenario(&o.problem.case_at(1, &[1.0])).unwrap();
        let reams: Vec<f64> = (s.job().unwrap().phases.iter())
            .filter_map(|p| match p {
                edrill::mission::Phase::Drilling(pass)
                    if pass.kind == edrill::mission::state::PhaseKind::Reaming =>
                {
                    Some(pass.advance)
                }
                _ => None,
            })
            .collect();
        // 0.6 m/min = 0.01 m/s (1e-12).
        assert!(!reams.is_empty() && reams.iter().all(|a| (a - 0.01).abs() < 1e-12));
    }

    #[test]
    fn bad_optimisations_are_refused_at_their_line_and_field() {
        for (text, line, field) in [
            (
                "scenario = \"reference\"\nobjective = \"speed\"\n",
                2,
                "objective",
            ),
            (
                "scenario = \"reference\"\nobjective = \"cost\"\n",
                2,
                "objective",
            ),
            (
                "scenario = \"reference\"\ncost = { per_hour = 1, per_kwh = 1 }\n",
                2,
                "cost",
            ),
            (
                "scenario = \"reference\"\n[[variable]]\npath = \"friction.mu\"\nmin = 0.4\nmax = 0.5\n",
                3,
                "variable.start",
            ),
            (
                "scenario = \"reference\"\n[[variable]]\npath = \"friction.mu\"\nmin = 0.4\nmax = 0.1\n",
                5,
                "variable.max",
            ),
            (
                "scenario = \"reference\"\n[[variable]]\npath = \"job.reaming[0].advance\"\nmin = 0.1\nmax = 1\n",
                3,
                "variable.start",
            ),
            (
                "scenario = \"reference\"\nmax_evaluations = 0\n",
                2,
                "max_evaluations",
            ),
            ("scenario = \"reference\"\n", 1, "variable"),
            ("scenario = \"reference\"\nmargin = 1\n", 2, "margin"),
            ("scenario = \"reference\"\nmargin = \"-5 %\"\n", 2, "margin"),
            ("scenario = \"reference\"\nmargin = \"10\"\n", 2, "margin"),
            (
                "scenario = \"reference\"\n[[variable]]\npath = \"job.pilot[*].advance\"\nunit = \"m/min\"\nmin = 0.1\nmax = 1\n",
                3,
                "variable.start",
            ),
        ] {
            let e = refused(text);
            assert_eq!((e.line, e.field.as_str()), (line, field), "{text}\n{e}");
        }
    }
}
