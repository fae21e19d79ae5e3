//! `edrill design`: the rig's parts chosen from the catalogue for a season of jobs
//! ([`edrill::design`]), reported with each chosen rig's parts, its price, mass and season's
//! energy, each job on it with its closest limit, the parts the envelopes cut and why the other
//! candidates failed.

use crate::{Error, Progress, Result};
use edrill::battery::KWH;
use edrill::design::{Catalogue, Design, Feasible, Objective};
use edrill::units::to_rpm;
use edrill_scenario::design::DesignSpec;
use serde::Serialize;

/// A drive as chosen.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DriveChoice {
    /// Its name in the catalogue.
    pub name: String,
    /// Rated effort at the output (N·m for the rotary, N for the mast; an assembled drive's
    /// peak); `None` for a tabulated curve (the catalogue's are constant-power).
    pub rated_effort: Option<f64>,
    /// An assembled drive's continuous effort at the output below its base speed (its
    /// standstill share aside); `None` for a drive bought whole.
    pub continuous_effort: Option<f64>,
    /// Its continuous power at the output, kW.
    pub continuous_power_kw: Option<f64>,
    /// Top speed at the output (rpm for the rotary, m/s for the mast).
    pub max_speed: f64,
    /// Rated power at the output, kW; `None` for a tabulated curve.
    pub rated_power_kw: Option<f64>,
    /// Where its figures come from.
    pub source: String,
}

/// A chosen rig.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RigChoice {
    /// The rotary drive.
    pub rotary: DriveChoice,
    /// The mast drive.
    pub mast: DriveChoice,
    /// The mud pump's name.
    pub pump: String,
    /// Its largest flow, L/min.
    pub pump_max_flow_l_per_min: f64,
    /// Its largest pressure, bar.
    pub pump_max_pressure_bar: f64,
    /// Its largest shaft power, kW.
    pub pump_max_power_kw: f64,
    /// The battery module's name.
    pub module: String,
    /// Modules in the pack.
    pub modules: usize,
    /// The pack's nominal energy, kWh.
    pub pack_kwh: f64,
    /// The charger's name.
    pub charger: String,
    /// Its power, kW.
    pub charger_kw: f64,
    /// The parts' price.
    pub cost: f64,
    /// The parts' mass, kg.
    pub mass_kg: f64,
    /// The season's energy, kWh.
    pub season_energy_kwh: f64,
    /// Each job on this rig.
    pub jobs: Vec<JobOnRig>,
}

/// One job on a chosen rig.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct JobOnRig {
    /// The job's scenario name.
    pub name: String,
    /// Its duration, h.
    pub duration_h: f64,
    /// Its energy, kWh.
    pub energy_kwh: f64,
    /// The pack's lowest state of charge.
    pub lowest_state_of_charge: Option<f64>,
    /// The closest limit: `rotary`, `mast`, `pump flow`, `pump pressure` or `pump power`.
    pub closest_limit: String,
    /// Its peak use, need over capacity of the part as bought (1 = at its limit).
    pub closest_use: f64,
    /// Peak use of every limit.
    pub peak_use: edrill::design::Use,
}

/// A part cut by the envelopes before any job ran on it.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PrunedPart {
    /// `rotary`, `mast` or `pump`.
    pub kind: String,
    /// Its name.
    pub name: String,
    /// Why: what it falls short of, the part that matches or beats it, or the site.
    pub why: String,
    /// The part that matches or beats it, when that is why.
    pub beaten_by: Option<String>,
}

/// Candidates that failed, by reason.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Failure {
    /// The first job the candidate failed and why.
    pub reason: String,
    /// How many candidates (a drive set, a module and a charger; with the smallest counts
    /// searched) failed so.
    pub candidates: usize,
}

/// What `edrill design --json` prints.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DesignReport {
    /// The design file's name.
    pub name: String,
    /// What was minimised, in order.
    pub objectives: Vec<Objective>,
    /// The best rig, or the Pareto front (several objectives), best first by the first.
    pub chosen: Vec<RigChoice>,
    /// Combinations in the catalogue.
    pub combinations: usize,
    /// Candidates whose jobs ran.
    pub candidates_run: usize,
    /// Job simulations run.
    pub jobs_run: usize,
    /// Feasible candidates found.
    pub feasible: usize,
    /// Whether the search ran every combination (`--brute-force`).
    pub brute_force: bool,
    /// The shard reported, `[i, n]` (`[1, 1]`: the whole search, run or merged).
    pub shard: (usize, usize),
    /// Parts the envelopes cut.
    pub pruned: Vec<PrunedPart>,
    /// Why the other candidates failed.
    pub failures: Vec<Failure>,
}

fn drive(part: &edrill::design::Part<edrill::rig::Drive>, rotary: bool) -> DriveChoice {
    let env = part.item.output_envelope();
    let max = part.item.max_output_speed();
    DriveChoice {
        name: part.name.clone(),
        rated_effort: env.map(|e| e.rated_effort),
        continuous_effort: part.item.thermal.as_ref().map(|t| {
            t.continuous.max_effort(0.0) * part.item.gearbox.ratio * part.item.gearbox.efficiency
        }),
        continuous_power_kw: part
            .item
            .thermal
            .as_ref()
            .map(|t| t.continuous.max_power() * part.item.gearbox.efficiency / 1e3),
        max_speed: if rotary { to_rpm(max) } else { max },
        rated_power_kw: env.map(|e| e.rated_effort * e.base_speed / 1e3),
        source: part.source.clone(),
    }
}

fn rig(c: &Catalogue, f: &Feasible) -> RigChoice {
    let pump = &c.pumps[f.choice.pump];
    let module = &c.modules[f.choice.module];
    let charger = &c.chargers[f.choice.charger];
    RigChoice {
        rotary: drive(&c.rotary[f.choice.rotary], true),
        mast: drive(&c.mast[f.choice.mast], false),
        pump: pump.name.clone(),
        pump_max_flow_l_per_min: pump.item.pump.max_flow * 60e3,
        pump_max_pressure_bar: pump.item.pump.max_pressure / 1e5,
        pump_max_power_kw: pump.item.pump.max_power / 1e3,
        module: module.name.clone(),
        modules: f.choice.count,
        pack_kwh: f.choice.count as f64 * module.energy / KWH,
        charger: charger.name.clone(),
        charger_kw: charger.item.power / 1e3,
        cost: f.cost,
        mass_kg: f.mass,
        season_energy_kwh: f.energy / KWH,
        jobs: f
            .jobs
            .iter()
            .map(|j| {
                let (limit, u) = j.peak_use.binding();
                JobOnRig {
                    name: j.name.clone(),
                    duration_h: j.duration / 3600.0,
                    energy_kwh: j.energy / KWH,
                    lowest_state_of_charge: j.lowest_state_of_charge,
                    closest_limit: limit.to_string(),
                    closest_use: u,
                    peak_use: j.peak_use,
                }
            })
            .collect(),
    }
}

/// The search on a validated design file: pruned and bisected, or every combination
/// (`brute_force`).
pub fn design(
    spec: &DesignSpec,
    brute_force: bool,
    progress: &mut dyn Progress,
) -> Result<DesignReport> {
    let d = search(spec, brute_force, (1, 1), progress)?;
    Ok(report(spec, &d, brute_force))
}

/// One shard `(i, n)` of the search: the model's answer, to keep and [`merge`] with the others.
pub fn search(
    spec: &DesignSpec,
    brute_force: bool,
    shard: (usize, usize),
    progress: &mut dyn Progress,
) -> Result<Design> {
    edrill::design::design(
        &spec.season,
        &spec.catalogue,
        &spec.limits,
        &spec.objectives,
        edrill::design::Search {
            prune: !brute_force,
            shard,
        },
        &mut |f| progress.advance(f),
    )
    .map_err(Error::Model)
}

/// The shards of one search as the whole search (every shard once), reported.
pub fn merge(spec: &DesignSpec, shards: Vec<Design>, brute_force: bool) -> Result<DesignReport> {
    let whole = edrill::design::merge(shards, &spec.objectives)
        .map_err(|why| Error::invalid("--merge", why.to_string()))?;
    Ok(report(spec, &whole, brute_force))
}

/// What `edrill design --json` prints for a search's answer.
pub fn report(spec: &DesignSpec, d: &Design, brute_force: bool) -> DesignReport {
    DesignReport {
        name: spec.name.clone(),
        objectives: spec.objectives.clone(),
        chosen: d.chosen.iter().map(|f| rig(&spec.catalogue, f)).collect(),
        combinations: d.combinations,
        candidates_run: d.candidates_run,
        jobs_run: d.jobs_run,
        feasible: d.candidates.len(),
        brute_force,
        shard: d.shard,
        pruned: d
            .pruned
            .iter()
            .map(|p| PrunedPart {
                kind: p.kind.clone(),
                name: p.name.clone(),
                why: p.why.clone(),
                beaten_by: p.beaten_by.clone(),
            })
            .collect(),
        failures: d
            .failures
            .iter()
            .map(|(reason, &candidates)| Failure {
                reason: reason.clone(),
                candidates,
            })
            .collect(),
    }
}
