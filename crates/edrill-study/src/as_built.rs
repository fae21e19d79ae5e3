//! `--as-built LOG`: the scenario with its bore replaced by what the locator read rod by rod
//! ([`edrill::bore::as_built`]), so that the plan's cover and clearances, the pullback (F1962 on
//! the drilled profile, [`PullbackGeometry::from_stations`], the pipe bent at the drilled bore's
//! tightest bend) and the frac-out are checked on the bore that was really drilled; and the
//! drilled bore's deviation from the plan, rod by rod. Reading the log is the scenario crate's
//! ([`edrill_scenario::rodlog`]).

use crate::{Context, Result, Study};
use edrill::bore::as_built::{Deviation, RodReading, as_built_path, deviations, tightest_bend};
use edrill::pullback::PullbackGeometry;
use serde::Serialize;

/// Rods over which a bend radius is measured: about 10 m of 3 m rods, over which the product
/// pipe follows the hole (one rod's pitch, read to 0.1 %, makes a noisy single-rod radius).
pub const BEND_SPAN_RODS: usize = 3;

/// The drilled bore against the plan.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct AsBuiltReport {
    /// The rod log's name.
    pub log: String,
    /// Rods read.
    pub rods: usize,
    /// The drilled length, m.
    pub drilled_length_m: f64,
    /// The planned length, m.
    pub planned_length_m: f64,
    /// The largest deviation in depth from the plan (drilled less planned), m.
    pub max_depth_offset_m: f64,
    /// The largest distance in plan from the planned line, m.
    pub max_lateral_offset_m: f64,
    /// Rods over which each bend radius is measured.
    pub bend_span_rods: usize,
    /// The drilled bore's tightest bend over that span, m (none for a straight bore).
    pub tightest_bend_m: Option<f64>,
    /// The tightest bend the rods allow, m.
    pub rods_min_bend_radius_m: f64,
    /// The tightest bend recommended for the product pipe, m, when the scenario has one.
    pub pipe_min_bend_radius_m: Option<f64>,
    /// Rod by rod.
    pub deviations: Vec<Deviation>,
}

impl Study {
    /// The scenario as built from the rod log `readings` (named `shown`), and the drilled bore
    /// against the plan.
    pub fn as_built(&self, readings: &[RodReading], shown: &str) -> Result<(Study, AsBuiltReport)> {
        let s = &self.scenario;
        let planned = &s.bore.path;
        let at = || format!("{shown}: the as-built bore");
        let drilled = as_built_path(planned, readings).context_with(at)?;
        let rows = deviations(planned, &drilled, readings, BEND_SPAN_RODS).context_with(at)?;
        let tightest = tightest_bend(&drilled, BEND_SPAN_RODS).context_with(at)?;
        let mut t = s.clone();
        t.name = format!("{} as built ({shown})", s.name);
        t.bore.path = drilled;
        t.bore.design = None;
        let pipe_min = t
            .crossing
            .pullback
            .as_ref()
            .map(|p| p.check.pipe.min_bend_radius());
        if let Some(p) = t.crossing.pullback.as_mut() {
            let stations = (t.bore.path.stations(t.bore.step, f64::INFINITY)).context_with(at)?;
            let surface = p.check.pullback.geometry.surface_length;
            p.check.pullback.geometry =
                PullbackGeometry::from_stations(&stations, surface).context_with(at)?;
            if tightest.is_finite() {
                p.check.bend_radius = tightest;
            }
        }
        let max = |f: fn(&Deviation) -> f64| rows.iter().map(f).fold(0.0, |a: f64, b| a.max(b));
        let report = AsBuiltReport {
            log: shown.to_string(),
            rods: readings.len(),
            drilled_length_m: t.bore.path.length(),
            planned_length_m: planned.length(),
            max_depth_offset_m: (rows.iter().map(|d| d.depth_offset_m))
                .fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a }),
            max_lateral_offset_m: max(|d| d.lateral_offset_m),
            bend_span_rods: BEND_SPAN_RODS,
            tightest_bend_m: tightest.is_finite().then_some(tightest),
            rods_min_bend_radius_m: s.string.rods().min_bend_radius,
            pipe_min_bend_radius_m: pipe_min,
            deviations: rows,
        };
        Ok((Study::new(t), report))
    }
}
