//! Rig synthesis: the rig's parts chosen from a catalogue for a season of jobs. Not in the
//! paper, whose authors sized the rig by hand from its envelopes and one job (Table I).
//!
//! A candidate rig is one rotary drive, one mast drive, one mud pump (with its drive), a pack of
//! `n` modules of one kind and one charger. It is **feasible** when every job of the season
//! finishes on it ([`crate::mission`], quasi-static or as its scenario says), within the longest
//! duration allowed, with the pack never below the lowest state of charge allowed and never past
//! its modules' continuous C-rates (`C·n·E_module` per hour, discharging and charging), and the
//! parts within the largest mass. A drive margin `m` asks every drive and the pump to do each
//! job with `1 − m` of what they can give: the job is run on the parts derated by `1 − m`
//! (efforts, and the pump's flow, pressure and power), so a rig that finishes has that margin at
//! every step.
//!
//! The objectives are the parts' price, their mass and the season's energy (each job's energy
//! times its count), one or more: with one the best rig (ties broken by the others in this
//! order), with more the Pareto front (the rigs no other feasible rig matches or beats on every
//! objective).
//!
//! The search, exact against the brute force of every combination (tested):
//! - **parts pruned by the envelopes first**: each job is run once on an unlimited rig, which
//!   gives what it needs at every step (rotary torque at its speed, mast force at its speed,
//!   flow, pressure and shaft power); a part that falls short of a step any job needs is cut
//!   before any job runs on it (the needs do not depend on the drives: the quasi-static loads
//!   follow the commanded speeds);
//! - **the smallest pack that does**: feasibility grows with the number of modules (a larger
//!   pack of the same modules never empties sooner, the jobs' durations and energies do not
//!   depend on it) while price and mass grow, so for each drive set, module and charger only the
//!   smallest feasible count can be best or on the front; it is found by bisection;
//! - **drives matched or beaten cut too**: of two drives for the same place that both meet
//!   every need, the one no cheaper, no lighter, no more efficient and with no smaller no-load
//!   loss can never do better (the jobs' loads do not depend on the drive, and its energy only
//!   falls with a better efficiency), so it is cut.
//!
//! Drives are bought whole, or assembled from a motor, an inverter and a gear unit of the
//! catalogue (every combination, [`Catalogue::assembled`], derated for the [`Site`] by
//! [`crate::rig::parts`]). An assembled drive runs the job on its peak curve, and its winding's
//! heating over each job ([`Drive::heating`]) must stay within its continuous rating: a
//! [`Use`] like any other limit.
//!
//! Left out: combinations that share a motor between drives, a season's calendar (charging
//! between jobs), the tracks and their traction motors, an optimiser or a branch-and-bound for
//! catalogues the exact cuts leave too large (they shard instead).

use crate::Error;
use crate::battery::{Charger, Pack, SocCounter};
use crate::hydraulics::Pump;
use crate::mission::{Ending, Job, JobResult, ProfileStep};
use crate::rig::{Drive, DriveCurve, GearUnit, Gearbox, Inverter, Motor, RatedCurve, Site};
use std::collections::BTreeMap;
use std::ops::ControlFlow;

/// A part of the catalogue: what it is, its mass and its price.
#[derive(Debug, Clone, PartialEq)]
pub struct Part<T> {
    /// Its name in the catalogue.
    pub name: String,
    /// The part itself.
    pub item: T,
    /// kg.
    pub mass: f64,
    /// In the catalogue's currency.
    pub price: f64,
    /// Where its figures come from.
    pub source: String,
}

/// A mud pump and the drive that turns it.
#[derive(Debug, Clone, PartialEq)]
pub struct PumpSet {
    /// The pump's limits and efficiency.
    pub pump: Pump,
    /// Its drive (for the electrical input).
    pub drive: Drive,
}

/// A battery module: a pack is `count` of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Module {
    /// Its name in the catalogue.
    pub name: String,
    /// Nominal energy, J.
    pub energy: f64,
    /// kg.
    pub mass: f64,
    /// In the catalogue's currency.
    pub price: f64,
    /// The most modules a pack may hold.
    pub max_count: usize,
    /// Its continuous discharge and charge limits, C (`None`: the job's pack's).
    pub c_rates: Option<(f64, f64)>,
    /// Where its figures come from.
    pub source: String,
}

/// The parts one can buy.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Catalogue {
    /// Rotary drives bought whole, at the spindle.
    pub rotary: Vec<Part<Drive>>,
    /// Mast drives bought whole, at the carriage.
    pub mast: Vec<Part<Drive>>,
    /// Motors, for drives assembled from parts.
    pub motors: Vec<Part<Motor>>,
    /// Their inverters.
    pub inverters: Vec<Part<Inverter>>,
    /// Gear units for the rotary.
    pub rotary_gears: Vec<Part<GearUnit>>,
    /// Gear units (rack and pinion) for the mast.
    pub mast_gears: Vec<Part<GearUnit>>,
    /// Assembled drives left out because a part of theirs is not rated for the site (filled by
    /// [`Catalogue::assembled`]).
    pub unfit: Vec<Pruned>,
    /// Mud pumps with their drives.
    pub pumps: Vec<Part<PumpSet>>,
    /// Battery modules.
    pub modules: Vec<Module>,
    /// Chargers (the site's supply while anchored).
    pub chargers: Vec<Part<Charger>>,
}

impl Catalogue {
    /// This catalogue with every motor, inverter and gear unit assembled into rotary and mast
    /// drives at `site` (after those bought whole), named `motor + inverter + gear unit`, their
    /// masses and prices summed; the parts lists then empty (so assembling again changes
    /// nothing). A motor or an inverter whose derating does not reach the site leaves its
    /// drives out, in [`Catalogue::unfit`] with the reason; a part's bad value is an error.
    pub fn assembled(&self, site: &Site) -> Result<Catalogue, Error> {
        let mut c = Catalogue {
            motors: Vec::new(),
            inverters: Vec::new(),
            rotary_gears: Vec::new(),
            mast_gears: Vec::new(),
            ..self.clone()
        };
        let mut unfit = Vec::new();
        for (kind, gears, into) in [
            ("rotary", &self.rotary_gears, &mut c.rotary),
            ("mast", &self.mast_gears, &mut c.mast),
        ] {
            for g in gears {
                for m in &self.motors {
                    for i in &self.inverters {
                        let name = format!("{} + {} + {}", m.name, i.name, g.name);
                        let rated = m
                            .item
                            .cooling
                            .derating(site)
                            .and_then(|_| crate::rig::parts::inverter_derating(site));
                        if let Err(why) = rated {
                            unfit.push(Pruned {
                                kind: kind.to_string(),
                                name,
                                why: format!("not rated for the site: {why}"),
                                beaten_by: None,
                            });
                            continue;
                        }
                        let item = crate::rig::assemble(&m.item, &i.item, &g.item, site)
                            .map_err(|e| e.context(name.clone()))?;
                        into.push(Part {
                            item,
                            mass: m.mass + i.mass + g.mass,
                            price: m.price + i.price + g.price,
                            source: format!(
                                "motor: {}; inverter: {}; gear: {}",
                                m.source, i.source, g.source
                            ),
                            name,
                        });
                    }
                }
            }
        }
        c.unfit.extend(unfit);
        Ok(c)
    }
}

/// One job of the season.
#[derive(Debug, Clone)]
pub struct SeasonJob {
    /// Its name (the scenario's).
    pub name: String,
    /// The job, whose rig the candidates replace.
    pub job: Job,
    /// Its pack, whose chemistry, depth of discharge and efficiencies every size keeps.
    pub pack: Pack,
    /// How many of it a season holds.
    pub count: f64,
}

/// What a rig must meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// The longest a job may take, s.
    pub max_duration: Option<f64>,
    /// The lowest state of charge a job may leave the pack at, 0 to 1.
    pub min_state_of_charge: f64,
    /// Each drive and the pump do every job with `1 − margin` of what they can give.
    pub drive_margin: f64,
    /// The heaviest the parts may be, kg.
    pub max_mass: Option<f64>,
    /// The largest supply the sites offer, W: a larger charger is not a candidate.
    pub max_charger: Option<f64>,
    /// Where the rig works: the assembled drives' parts are derated for it.
    pub site: Site,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_duration: None,
            min_state_of_charge: 0.0,
            drive_margin: 0.0,
            max_mass: None,
            max_charger: None,
            site: Site::default(),
        }
    }
}

/// What the search minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Objective {
    /// The parts' price.
    Cost,
    /// The parts' mass.
    Mass,
    /// The season's energy.
    Energy,
}

/// A candidate rig: an index into each list of the catalogue and the pack's module count.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct Choice {
    /// Into [`Catalogue::rotary`].
    pub rotary: usize,
    /// Into [`Catalogue::mast`].
    pub mast: usize,
    /// Into [`Catalogue::pumps`].
    pub pump: usize,
    /// Into [`Catalogue::modules`].
    pub module: usize,
    /// Modules in the pack.
    pub count: usize,
    /// Into [`Catalogue::chargers`].
    pub charger: usize,
}

/// How close a job came to each limit: the peak of need over capacity (1 = at the limit), on
/// the parts as bought (not derated).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Use {
    /// Rotary torque over the envelope's at that speed.
    pub rotary: f64,
    /// Mast force over the envelope's at that speed.
    pub mast: f64,
    /// Flow over the pump's largest.
    pub pump_flow: f64,
    /// Pressure over the pump's largest.
    pub pump_pressure: f64,
    /// Shaft power over the pump's largest.
    pub pump_power: f64,
    /// The rotary motor's hottest over its continuous rating's temperature rise
    /// ([`Drive::heating`]; 0 for a drive without one).
    #[serde(default)]
    pub rotary_heating: f64,
    /// The mast motor's, likewise.
    #[serde(default)]
    pub mast_heating: f64,
}

impl Use {
    /// The closest limit: its name and its use.
    pub fn binding(&self) -> (&'static str, f64) {
        [
            ("rotary", self.rotary),
            ("mast", self.mast),
            ("pump flow", self.pump_flow),
            ("pump pressure", self.pump_pressure),
            ("pump power", self.pump_power),
            ("rotary heating", self.rotary_heating),
            ("mast heating", self.mast_heating),
        ]
        .into_iter()
        .fold(
            ("rotary", f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        )
    }
}

/// One job on one candidate.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JobOutcome {
    /// The job's name.
    pub name: String,
    /// Why the candidate does not do it; `None`: it does.
    pub failure: Option<String>,
    /// The job's duration, s.
    pub duration: f64,
    /// Its energy, J.
    pub energy: f64,
    /// The pack's lowest state of charge.
    pub lowest_state_of_charge: Option<f64>,
    /// How close it came to each limit.
    pub peak_use: Use,
}

/// A candidate that does every job.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Feasible {
    /// Its parts.
    pub choice: Choice,
    /// The parts' price.
    pub cost: f64,
    /// The parts' mass, kg.
    pub mass: f64,
    /// The season's energy, J.
    pub energy: f64,
    /// Each job on it.
    pub jobs: Vec<JobOutcome>,
}

impl Feasible {
    fn value(&self, o: Objective) -> f64 {
        match o {
            Objective::Cost => self.cost,
            Objective::Mass => self.mass,
            Objective::Energy => self.energy,
        }
    }
}

/// A part cut before any job ran on it: by the envelopes, by another that matches or beats
/// it, or as not rated for the site.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pruned {
    /// `rotary`, `mast` or `pump`.
    pub kind: String,
    /// The part's name.
    pub name: String,
    /// Why it was cut, in words.
    pub why: String,
    /// The part that matches or beats it, when that is why.
    #[serde(default)]
    pub beaten_by: Option<String>,
}

/// The search's answer (of one shard, or of all of them merged).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Design {
    /// The best rig (one objective) or the Pareto front, best first by the first objective.
    pub chosen: Vec<Feasible>,
    /// Every feasible candidate the search ran (with the bisection: the smallest pack of each
    /// drive set, module and charger).
    pub candidates: Vec<Feasible>,
    /// This search's shard: `(i, n)`, the groups `i, i + n, …` (1-based) of drive set, module
    /// and charger.
    pub shard: (usize, usize),
    /// Combinations in the catalogue (every count of every module).
    pub combinations: usize,
    /// Candidates whose jobs ran.
    pub candidates_run: usize,
    /// Job simulations run (the requirement runs included).
    pub jobs_run: usize,
    /// Parts cut by the envelopes.
    pub pruned: Vec<Pruned>,
    /// The candidates that ran and failed, by reason.
    pub failures: BTreeMap<String, usize>,
}

/// A drive with every effort times `factor`, its continuous ones too.
fn derated(d: &Drive, factor: f64) -> Drive {
    Drive {
        motor: d.motor.scaled(1.0, factor),
        thermal: d.thermal.as_ref().map(|t| crate::rig::Thermal {
            continuous: t.continuous.scaled(1.0, factor),
            ..t.clone()
        }),
        ..d.clone()
    }
}

fn derated_pump(p: &Pump, factor: f64) -> Pump {
    Pump {
        max_flow: p.max_flow * factor,
        max_pressure: p.max_pressure * factor,
        max_power: p.max_power * factor,
        ..*p
    }
}

/// A drive no job can overload (for the requirement runs).
fn unlimited() -> Drive {
    Drive::from_output(
        DriveCurve::ConstantPower(RatedCurve {
            rated_effort: 1e15,
            base_speed: 1e6,
            max_speed: 1e6,
        }),
        Gearbox {
            ratio: 1.0,
            efficiency: 1.0,
        },
        1.0,
    )
    .expect("valid")
}

/// Need over capacity at every step of `r`, for these parts.
fn peak_use(r: &JobResult, rotary: &Drive, mast: &Drive, pump: &Pump) -> Use {
    let ratio = |need: f64, capacity: f64| {
        if need <= 0.0 {
            0.0
        } else if capacity > 0.0 {
            need / capacity
        } else {
            f64::INFINITY
        }
    };
    let heating = |d: &Drive, effort: fn(&ProfileStep) -> (f64, f64)| {
        d.heating(r.samples.iter().map(|s| {
            let (e, v) = effort(s);
            (s.dt, e, v)
        }))
        .map_or(0.0, |h| h.peak)
    };
    let heat = Use {
        rotary_heating: heating(rotary, |s| (s.rig_torque, s.rotary_speed)),
        mast_heating: heating(mast, |s| (s.rig_force, s.axial_speed)),
        ..Use::default()
    };
    r.samples.iter().fold(heat, |u, s| Use {
        rotary: u.rotary.max(ratio(
            s.rig_torque.abs(),
            rotary.max_output_effort(s.rotary_speed.abs()),
        )),
        mast: u.mast.max(ratio(
            s.rig_force.abs(),
            mast.max_output_effort(s.axial_speed.abs()),
        )),
        pump_flow: u.pump_flow.max(ratio(s.flow, pump.max_flow)),
        pump_pressure: u
            .pump_pressure
            .max(ratio(s.pump_pressure, pump.max_pressure)),
        pump_power: u.pump_power.max(ratio(
            s.flow * s.pump_pressure / pump.efficiency,
            pump.max_power,
        )),
        ..u
    })
}

/// Of the drives `kept` (indices into `parts`, each meeting every need), those another kept
/// one matches or beats on price, mass, efficiency and no-load loss are cut (of equal ones, the
/// later): with that one in its place a rig is as feasible and no worse on any objective.
fn cut_matched_or_beaten(
    kind: &str,
    kept: &mut Vec<usize>,
    parts: &[Part<Drive>],
    pruned: &mut Vec<Pruned>,
) {
    let key = |d: &Part<Drive>| {
        [
            d.price,
            d.mass,
            -d.item.gearbox.efficiency * d.item.motor_efficiency,
            d.item.no_load_loss,
        ]
    };
    let all = kept.clone();
    kept.retain(|&a| {
        let ka = key(&parts[a]);
        let better = all.iter().find(|&&b| {
            let kb = key(&parts[b]);
            b != a && kb.iter().zip(&ka).all(|(x, y)| x <= y) && (kb != ka || b < a)
        });
        match better {
            Some(&b) => {
                pruned.push(Pruned {
                    kind: kind.to_string(),
                    name: parts[a].name.clone(),
                    why: format!(
                        "{} meets every need too, for no more price, mass or loss",
                        parts[b].name
                    ),
                    beaten_by: Some(parts[b].name.clone()),
                });
                false
            }
            None => true,
        }
    });
}

/// Above this use a part is short (a hair over 1, for the steps' rounding).
const SHORT: f64 = 1.0 + 1e-9;

/// How a search runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Search {
    /// Prune by the envelopes and bisect the pack; `false`: the brute force of every
    /// combination and every count.
    pub prune: bool,
    /// `(i, n)`: run the groups (drive set, module, charger) `i, i + n, …`, 1-based; `(1, 1)`
    /// all. The shards together are the whole search ([`merge`]).
    pub shard: (usize, usize),
}

impl Default for Search {
    fn default() -> Self {
        Search {
            prune: true,
            shard: (1, 1),
        }
    }
}

/// The candidates' search (see the module doc). `observer` is told the share of candidates
/// done and may stop it.
pub fn design(
    season: &[SeasonJob],
    catalogue: &Catalogue,
    limits: &Limits,
    objectives: &[Objective],
    search: Search,
    observer: &mut dyn FnMut(f64) -> ControlFlow<()>,
) -> Result<Design, Error> {
    let catalogue = &catalogue.assembled(&limits.site)?;
    validate(season, catalogue, limits, objectives)?;
    let (shard, shards) = search.shard;
    if !(shards >= 1 && (1..=shards).contains(&shard)) {
        return Err(Error::invalid("shard", "be 1 ≤ i ≤ n", shard as f64));
    }
    let prune = search.prune;
    let keep = 1.0 - limits.drive_margin;
    let mut jobs_run = 0;
    let mut pruned = catalogue.unfit.clone();
    let (mut rotary, mut mast, mut pumps): (Vec<usize>, Vec<usize>, Vec<usize>) = (
        (0..catalogue.rotary.len()).collect(),
        (0..catalogue.mast.len()).collect(),
        (0..catalogue.pumps.len()).collect(),
    );
    if prune {
        let mut needs = Vec::with_capacity(season.len());
        for j in season {
            let mut free = j.job.clone();
            free.rig.rotary = unlimited();
            free.rig.mast = unlimited();
            free.rig.pump = Pump {
                max_flow: 1e9,
                max_pressure: 1e15,
                max_power: 1e15,
                ..free.rig.pump
            };
            jobs_run += 1;
            // A run that fails even so needs at least what it reached: pruning stays sound.
            if let Ok(r) = free.simulate(None) {
                needs.push((j.name.as_str(), r));
            }
        }
        let mut cut =
            |kind: &'static str, name: &str, use_of: &dyn Fn(&JobResult) -> (f64, &'static str)| {
                for (job, r) in &needs {
                    let (u, what) = use_of(r);
                    if u > SHORT {
                        pruned.push(Pruned {
                            kind: kind.to_string(),
                            name: name.to_string(),
                            why: format!(
                                "{job} needs {:.0} % of its {what}{}",
                                100.0 * u,
                                if keep < 1.0 {
                                    format!(" with the {:.0} % margin", 100.0 * limits.drive_margin)
                                } else {
                                    String::new()
                                }
                            ),
                            beaten_by: None,
                        });
                        return false;
                    }
                }
                true
            };
        let none = Pump {
            max_flow: f64::INFINITY,
            max_pressure: f64::INFINITY,
            max_power: f64::INFINITY,
            efficiency: 1.0,
        };
        let free = unlimited();
        rotary.retain(|&i| {
            let p = &catalogue.rotary[i];
            let d = derated(&p.item, keep);
            cut("rotary", &p.name, &|r| {
                let u = peak_use(r, &d, &free, &none);
                if u.rotary_heating > u.rotary {
                    (u.rotary_heating, "motor's continuous rating (heating)")
                } else {
                    (u.rotary, "rotary torque")
                }
            })
        });
        mast.retain(|&i| {
            let p = &catalogue.mast[i];
            let d = derated(&p.item, keep);
            cut("mast", &p.name, &|r| {
                let u = peak_use(r, &free, &d, &none);
                if u.mast_heating > u.mast {
                    (u.mast_heating, "motor's continuous rating (heating)")
                } else {
                    (u.mast, "mast force")
                }
            })
        });
        pumps.retain(|&i| {
            let p = &catalogue.pumps[i];
            let pump = derated_pump(&p.item.pump, keep);
            cut("pump", &p.name, &|r| {
                let u = peak_use(r, &free, &free, &pump);
                let (what, v) = [
                    ("flow", u.pump_flow),
                    ("pressure", u.pump_pressure),
                    ("power", u.pump_power),
                ]
                .into_iter()
                .fold(("flow", 0.0), |a, b| if b.1 > a.1 { b } else { a });
                (
                    v,
                    match what {
                        "flow" => "pump flow",
                        "pressure" => "pump pressure",
                        _ => "pump power",
                    },
                )
            })
        });
        for (kind, kept, parts) in [
            ("rotary", &mut rotary, &catalogue.rotary),
            ("mast", &mut mast, &catalogue.mast),
        ] {
            cut_matched_or_beaten(kind, kept, parts, &mut pruned);
        }
    }
    let combinations = catalogue.rotary.len()
        * catalogue.mast.len()
        * catalogue.pumps.len()
        * catalogue.chargers.len()
        * catalogue.modules.iter().map(|m| m.max_count).sum::<usize>();
    let chargers: Vec<usize> = (0..catalogue.chargers.len())
        .filter(|&c| {
            limits
                .max_charger
                .is_none_or(|max| catalogue.chargers[c].item.power <= max)
        })
        .collect();
    if chargers.is_empty() {
        return Err(Error::NoPart("charger within the sites' supply"));
    }
    let mut groups = Vec::new();
    for &r in &rotary {
        for &m in &mast {
            for &p in &pumps {
                for k in 0..catalogue.modules.len() {
                    for &c in &chargers {
                        groups.push((r, m, p, k, c));
                    }
                }
            }
        }
    }
    let groups: Vec<_> = groups
        .into_iter()
        .enumerate()
        .filter(|(g, _)| g % shards == shard - 1)
        .map(|(_, g)| g)
        .collect();
    let total = groups.len();
    let mut feasible = Vec::new();
    let mut failures: BTreeMap<String, usize> = BTreeMap::new();
    let mut candidates_run = 0;
    for (g, &(r, m, p, k, c)) in groups.iter().enumerate() {
        if observer(g as f64 / total.max(1) as f64).is_break() {
            return Err(Error::SearchStopped { done: g, total });
        }
        let choice = |count| Choice {
            rotary: r,
            mast: m,
            pump: p,
            module: k,
            count,
            charger: c,
        };
        let mut run = |count: usize| {
            let (out, ran) = evaluate(season, catalogue, limits, choice(count));
            jobs_run += ran;
            candidates_run += usize::from(ran > 0);
            out
        };
        let max = catalogue.modules[k].max_count;
        if prune {
            // The smallest feasible count, by bisection over 1..=max.
            let (mut lo, mut hi) = (1, max);
            let mut best: Option<Feasible> = None;
            let mut last_failure = None;
            while lo <= hi {
                let mid = (lo + hi) / 2;
                match run(mid) {
                    Ok(f) => {
                        best = Some(f);
                        hi = mid - 1;
                    }
                    Err(why) => {
                        last_failure = Some(why);
                        lo = mid + 1;
                    }
                }
            }
            match best {
                Some(f) => feasible.push(f),
                None => {
                    *failures
                        .entry(last_failure.unwrap_or_default())
                        .or_default() += 1
                }
            }
        } else {
            for count in 1..=max {
                match run(count) {
                    Ok(f) => feasible.push(f),
                    Err(why) => *failures.entry(why).or_default() += 1,
                }
            }
        }
    }
    let _ = observer(1.0);
    Ok(Design {
        chosen: choose(&feasible, objectives),
        candidates: feasible,
        shard: search.shard,
        combinations,
        candidates_run,
        jobs_run,
        pruned,
        failures,
    })
}

fn validate(
    season: &[SeasonJob],
    catalogue: &Catalogue,
    limits: &Limits,
    objectives: &[Objective],
) -> Result<(), Error> {
    for (kind, n) in [
        ("rotary drive", catalogue.rotary.len()),
        ("mast drive", catalogue.mast.len()),
        ("pump", catalogue.pumps.len()),
        ("battery module", catalogue.modules.len()),
        ("charger", catalogue.chargers.len()),
    ] {
        if n == 0 {
            return Err(Error::NoPart(kind));
        }
    }
    if season.is_empty() {
        return Err(Error::NothingToDesign("no job"));
    }
    if objectives.is_empty() {
        return Err(Error::NothingToDesign("no objective"));
    }
    let invalid = |what: &'static str, value, expected: &str| {
        Err(Error::invalid(what, format!("be {expected}"), value))
    };
    if !(0.0..1.0).contains(&limits.drive_margin) {
        return invalid("drive margin", limits.drive_margin, "from 0 to less than 1");
    }
    if !(0.0..=1.0).contains(&limits.min_state_of_charge) {
        return invalid(
            "lowest state of charge",
            limits.min_state_of_charge,
            "from 0 to 1",
        );
    }
    for j in season {
        if !(j.count.is_finite() && j.count > 0.0) {
            return invalid("a job's count", j.count, "a positive number");
        }
    }
    for m in &catalogue.modules {
        if m.max_count == 0 {
            return invalid("a module's largest count", 0.0, "at least 1");
        }
        if let Some((d, c)) = m.c_rates {
            for (what, v) in [
                ("a module's discharge C-rate", d),
                ("a module's charge C-rate", c),
            ] {
                if !(v > 0.0) {
                    return invalid(what, v, "positive (infinite: no limit)");
                }
            }
        }
    }
    Ok(())
}

/// Runs every job on `choice`: the feasible candidate, or why not; and how many jobs ran.
fn evaluate(
    season: &[SeasonJob],
    catalogue: &Catalogue,
    limits: &Limits,
    choice: Choice,
) -> (Result<Feasible, String>, usize) {
    let keep = 1.0 - limits.drive_margin;
    let (rotary, mast, pump) = (
        &catalogue.rotary[choice.rotary],
        &catalogue.mast[choice.mast],
        &catalogue.pumps[choice.pump],
    );
    let (module, charger) = (
        &catalogue.modules[choice.module],
        &catalogue.chargers[choice.charger],
    );
    let n = choice.count as f64;
    let cost = rotary.price + mast.price + pump.price + n * module.price + charger.price;
    let mass = rotary.mass + mast.mass + pump.mass + n * module.mass + charger.mass;
    if let Some(max) = limits.max_mass
        && mass > max
    {
        return (Err(format!("heavier than {max:.0} kg")), 0);
    }
    let mut jobs = Vec::with_capacity(season.len());
    let mut energy = 0.0;
    for (ran, j) in season.iter().enumerate() {
        let mut job = j.job.clone();
        job.rig.rotary = derated(&rotary.item, keep);
        job.rig.mast = derated(&mast.item, keep);
        job.rig.pump = derated_pump(&pump.item.pump, keep);
        job.rig.pump_drive = pump.item.drive.clone();
        let mut pack = j.pack.with_nominal_energy(n * module.energy);
        if let Some((discharge, charge)) = module.c_rates {
            pack.max_discharge_c_rate = discharge;
            pack.max_charge_c_rate = charge;
        }
        let failed = |why: String| (Err(format!("{}: {why}", j.name)), ran + 1);
        let mut soc = match SocCounter::new(&pack, charger.item, 1.0) {
            Ok(s) => s,
            Err(e) => return failed(e.to_string()),
        };
        let r = match job.simulate(Some(&mut soc)) {
            Ok(r) => r,
            Err(e) => return failed(e.to_string()),
        };
        if let Ending::Interrupted(why) = &r.ending {
            return failed(crate::explore::reason_kind(why).to_string());
        }
        let run = soc.finish();
        if run.discharge_excess.is_some() {
            return failed("the pack past its discharge C-rate".to_string());
        }
        if run.charge_excess.is_some() {
            return failed("the pack past its charge C-rate".to_string());
        }
        let kept = peak_use(&r, &job.rig.rotary, &job.rig.mast, &job.rig.pump);
        for (what, heating) in [("rotary", kept.rotary_heating), ("mast", kept.mast_heating)] {
            if heating > SHORT {
                return failed(format!("the {what} motor past its continuous rating"));
            }
        }
        let lowest = r.lowest_state_of_charge();
        if let Some(max) = limits.max_duration
            && r.duration() > max
        {
            return failed(format!("longer than {:.1} h", max / 3600.0));
        }
        if lowest.is_some_and(|s| s < limits.min_state_of_charge) {
            return failed(format!(
                "the pack below {:.0} %",
                100.0 * limits.min_state_of_charge
            ));
        }
        energy += j.count * r.energy();
        jobs.push(JobOutcome {
            name: j.name.clone(),
            failure: None,
            duration: r.duration(),
            energy: r.energy(),
            lowest_state_of_charge: lowest,
            peak_use: peak_use(&r, &rotary.item, &mast.item, &pump.item.pump),
        });
    }
    let ran = jobs.len();
    (
        Ok(Feasible {
            choice,
            cost,
            mass,
            energy,
            jobs,
        }),
        ran,
    )
}

/// The shards of one search ([`Search::shard`]) as the whole search: every shard `1..=n` once,
/// of the same `n`; its counts summed (each shard ran the requirement runs: they count `n`
/// times), its candidates together, chosen again.
pub fn merge(shards: Vec<Design>, objectives: &[Objective]) -> Result<Design, Error> {
    let n =
        (shards.first().map(|d| d.shard.1)).ok_or_else(|| Error::BadShards("no shard".into()))?;
    let mut seen: Vec<usize> = shards.iter().map(|d| d.shard.0).collect();
    seen.sort_unstable();
    if shards.iter().any(|d| d.shard.1 != n) || seen != (1..=n).collect::<Vec<_>>() {
        return Err(Error::BadShards(format!(
            "the shards {seen:?} are not 1 to {n} once each, of {n} shards"
        )));
    }
    let mut whole = Design {
        chosen: Vec::new(),
        candidates: Vec::new(),
        shard: (1, 1),
        combinations: shards[0].combinations,
        candidates_run: 0,
        jobs_run: 0,
        pruned: shards[0].pruned.clone(),
        failures: BTreeMap::new(),
    };
    for d in shards {
        if d.combinations != whole.combinations || d.pruned != whole.pruned {
            return Err(Error::BadShards(
                "the shards are of different searches (catalogue or jobs)".into(),
            ));
        }
        whole.candidates_run += d.candidates_run;
        whole.jobs_run += d.jobs_run;
        whole.candidates.extend(d.candidates);
        for (why, k) in d.failures {
            *whole.failures.entry(why).or_default() += k;
        }
    }
    whole.candidates.sort_by_key(|f| f.choice);
    whole.chosen = choose(&whole.candidates, objectives);
    Ok(whole)
}

/// The best (one objective) or the Pareto front (several), best first by the first objective.
pub fn choose(feasible: &[Feasible], objectives: &[Objective]) -> Vec<Feasible> {
    let order = |a: &Feasible, b: &Feasible| {
        let keys = |f: &Feasible| -> Vec<f64> {
            objectives
                .iter()
                .copied()
                .chain([Objective::Cost, Objective::Mass, Objective::Energy])
                .map(|o| f.value(o))
                .collect()
        };
        keys(a)
            .iter()
            .zip(keys(b))
            .map(|(x, y)| x.total_cmp(&y))
            .find(|o| o.is_ne())
            .unwrap_or_else(|| a.choice.cmp(&b.choice))
    };
    let mut chosen: Vec<Feasible> = if objectives.len() == 1 {
        feasible
            .iter()
            .min_by(|a, b| order(a, b))
            .cloned()
            .into_iter()
            .collect()
    } else {
        let values = |f: &Feasible| objectives.iter().map(|&o| f.value(o)).collect::<Vec<_>>();
        pareto_front(&feasible.iter().map(values).collect::<Vec<_>>())
            .into_iter()
            .map(|i| feasible[i].clone())
            .collect()
    };
    chosen.sort_by(order);
    chosen
}

/// The indices of the points no other point matches or beats on every coordinate while beating
/// it on one (minimising); of equal points, the first.
pub fn pareto_front(points: &[Vec<f64>]) -> Vec<usize> {
    let dominates = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
    };
    (0..points.len())
        .filter(|&i| {
            !points
                .iter()
                .enumerate()
                .any(|(j, q)| dominates(q, &points[i]) || (j < i && q == &points[i]))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Over 200 seeds of random points in 2 and 3 objectives: no point of the front is
    /// dominated by any point, and every point off the front is dominated by or equal to one
    /// on it.
    #[test]
    fn the_pareto_front_is_the_non_dominated_set() {
        for seed in 0..200u64 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let dims = 2 + (seed % 2) as usize;
            let points: Vec<Vec<f64>> = (0..40)
                .map(|_| (0..dims).map(|_| rng.random_range(0..8) as f64).collect())
                .collect();
            let front = pareto_front(&points);
            let dominates = |a: &[f64], b: &[f64]| {
                a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
            };
            assert!(!front.is_empty());
            for &i in &front {
                assert!(
                    points.iter().all(|q| !dominates(q, &points[i])),
                    "seed {seed}"
                );
            }
            for i in (0..points.len()).filter(|i| !front.contains(i)) {
                assert!(
                    front
                        .iter()
                        .any(|&f| dominates(&points[f], &points[i]) || points[f] == points[i]),
                    "seed {seed}: {i} is neither on the front nor beaten by it"
                );
            }
        }
    }
}
