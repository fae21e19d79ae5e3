//! `plan`: the rod-by-rod plan of the scenario's bore, its cover under the ground and its
//! clearances to utilities ([`edrill::bore::plan`]).

use crate::{Result, Study, Warning};
use edrill::bore::plan::{Plan, plan};
use serde::Serialize;

/// What `edrill plan --json` prints; each field's name ends in its unit.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PlanReport {
    /// The scenario's name.
    pub scenario: String,
    /// One rod's length, m.
    pub rod_length_m: f64,
    /// The rods' smallest allowed bend radius, m.
    pub min_bend_radius_m: f64,
    /// The hole's diameter, m.
    pub hole_diameter_m: f64,
    /// Rods bent tighter than they allow.
    pub rods_too_tight: usize,
    /// Utilities passed closer than their clearance.
    pub clearances_short: usize,
    /// The scenario's warnings.
    pub warnings: Vec<Warning>,
    /// The worst finding.
    pub verdict: crate::check::Verdict,
    /// The bends' and the clearances' findings, and the warnings.
    pub findings: Vec<crate::check::Finding>,
    /// The rows and clearances.
    #[serde(flatten)]
    pub plan: Plan,
    /// With `--as-built`: the drilled bore against the plan (the rows above are the drilled
    /// bore's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub as_built: Option<crate::as_built::AsBuiltReport>,
}

impl Study {
    /// The rod-by-rod plan of the scenario's bore, its cover and clearances.
    pub fn plan(&self) -> Result<PlanReport> {
        let s = &self.scenario;
        let input = s.plan_input();
        let result = plan(&input)?;
        let mut report = PlanReport {
            scenario: s.name.clone(),
            rod_length_m: input.rod_length,
            min_bend_radius_m: input.min_bend_radius,
            hole_diameter_m: input.hole_diameter,
            rods_too_tight: result.rods.iter().filter(|r| r.too_tight).count(),
            clearances_short: result.clearances.iter().filter(|c| c.short).count(),
            warnings: self.warnings.clone(),
            plan: result,
            as_built: None,
            verdict: crate::check::Verdict::Pass,
            findings: vec![],
        };
        report.findings = crate::check::plan_findings(&report);
        report.verdict = crate::check::Verdict::of(&report.findings);
        Ok(report)
    }
}
