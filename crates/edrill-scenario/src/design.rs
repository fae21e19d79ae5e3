//! The design file of `edrill design` and the parts catalogue, validated into the model's
//! [`edrill::design`] inputs. A refusal names the file, the line and the field.
//!
//! ```toml
//! name = "a rig for the season's road crossings"
//! catalogue = "my-parts.toml"   # optional, beside this file: its parts join the shipped ones
//!
//! [[jobs]]                      # the season: each job's scenario and how many of it
//! scenario = "reference"        # an embedded example, or a scenario file beside this one
//! count = 20
//!
//! [limits]                      # each optional
//! max_duration = "30 h"         # every job, from arriving to leaving
//! min_state_of_charge = 0.1     # the pack's lowest during every job
//! drive_margin = 0.05           # every drive and the pump keep 5 % of what they can give
//! max_mass = "3 t"              # the chosen parts
//! max_charger = "10 kW"         # the largest supply the sites offer while anchored
//!
//! [site]                        # each optional: where the rig works (derates assembled drives)
//! altitude = "1500 m"           # default 0 m
//! ambient_temperature = "35 degC"  # default 20 degC
//!
//! [objective]
//! minimize = ["cost"]           # cost, mass, energy; two or three: the Pareto front
//! ```
//!
//! The catalogue (`edrill example parts` prints the shipped one) lists `[[rotary]]` and
//! `[[mast]]` drives (at the output: `rated_effort` to `base_speed`, constant power to
//! `max_speed`; `gear_ratio`, `gear_efficiency`, `motor_efficiency`, `no_load_loss`),
//! `[[pump]]`s (`max_flow`, `max_pressure`, `max_power`, `efficiency`, `motor_efficiency`,
//! `no_load_loss`; a no-load loss not given is 2.5 % of the rating), `[[battery]]` modules
//! (`energy`, `max_modules`, `max_discharge_c_rate` and `max_charge_c_rate`: the job's pack's
//! when neither is given, no limit for the one not given) and `[[charger]]`s (`power`), each with its `name`, `mass`,
//! `price` and `source`. Drives can also be assembled from `[[motor]]`s (`rated_torque`,
//! `peak_torque`, `base_speed`, `max_speed`, `efficiency`, `time_constant`, `cooling` =
//! `self-cooled` | `fan-cooled` | `water-cooled`, `stall_speed`, `stall_share`,
//! `no_load_loss`), `[[inverter]]`s (`rated_power`, `peak_power`, `efficiency`) and
//! `[[rotary_gear]]` / `[[mast_gear]]` units (`ratio`, `efficiency`, `max_output`,
//! `max_input_speed`): every motor with every inverter on every gear unit is a candidate
//! ([`edrill::rig::parts`]).

use crate::error::{ScenarioError, Source};
use crate::text::{Q, Sign};
use edrill::battery::Charger;
use edrill::design::{Catalogue, Limits, Module, Objective, Part, PumpSet, SeasonJob};
use edrill::hydraulics::Pump;
use edrill::rig::{
    Cooling, Drive, DriveCurve, GearUnit, Gearbox, Inverter, Motor, RatedCurve, Site,
};
use edrill::units::Dimension as D;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

type R<T> = Result<T, ScenarioError>;

/// The shipped catalogue's text.
pub const PARTS: &str = include_str!("../../../scenarios/parts.toml");

/// A validated design file.
#[derive(Debug, Clone)]
pub struct DesignSpec {
    /// Its name.
    pub name: String,
    /// The season's jobs.
    pub season: Vec<SeasonJob>,
    /// The shipped parts and the file's own, motors, inverters and gear units assembled into
    /// drives at the site ([`Catalogue::assembled`]).
    pub catalogue: Catalogue,
    /// What the rig must meet.
    pub limits: Limits,
    /// What to minimise.
    pub objectives: Vec<Objective>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    name: Option<String>,
    catalogue: Option<Spanned<String>>,
    jobs: Option<Vec<Spanned<RawJob>>>,
    limits: Option<RawLimits>,
    site: Option<RawSite>,
    objective: Option<RawObjective>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSite {
    altitude: Option<Q>,
    ambient_temperature: Option<Q>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawJob {
    scenario: Spanned<String>,
    count: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLimits {
    max_duration: Option<Q>,
    min_state_of_charge: Option<Spanned<f64>>,
    drive_margin: Option<Spanned<f64>>,
    max_mass: Option<Q>,
    max_charger: Option<Q>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObjective {
    minimize: Spanned<Vec<Spanned<String>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCatalogue {
    #[serde(default)]
    rotary: Vec<Spanned<RawDrive>>,
    #[serde(default)]
    mast: Vec<Spanned<RawDrive>>,
    #[serde(default)]
    pump: Vec<Spanned<RawPump>>,
    #[serde(default)]
    battery: Vec<Spanned<RawModule>>,
    #[serde(default)]
    charger: Vec<Spanned<RawCharger>>,
    #[serde(default)]
    motor: Vec<Spanned<RawMotor>>,
    #[serde(default)]
    inverter: Vec<Spanned<RawInverter>>,
    #[serde(default)]
    rotary_gear: Vec<Spanned<RawGear>>,
    #[serde(default)]
    mast_gear: Vec<Spanned<RawGear>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotor {
    name: String,
    rated_torque: Q,
    peak_torque: Option<Q>,
    base_speed: Q,
    max_speed: Q,
    efficiency: Option<Spanned<f64>>,
    time_constant: Q,
    cooling: Option<Spanned<String>>,
    stall_speed: Option<Q>,
    stall_share: Option<Spanned<f64>>,
    no_load_loss: Option<Q>,
    mass: Q,
    price: Spanned<f64>,
    source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInverter {
    name: String,
    rated_power: Q,
    peak_power: Option<Q>,
    efficiency: Option<Spanned<f64>>,
    mass: Q,
    price: Spanned<f64>,
    source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGear {
    name: String,
    ratio: Spanned<f64>,
    efficiency: Option<Spanned<f64>>,
    max_output: Q,
    max_input_speed: Q,
    mass: Q,
    price: Spanned<f64>,
    source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDrive {
    name: String,
    rated_effort: Q,
    base_speed: Q,
    max_speed: Q,
    gear_ratio: Spanned<f64>,
    gear_efficiency: Option<Spanned<f64>>,
    motor_efficiency: Option<Spanned<f64>>,
    no_load_loss: Option<Q>,
    mass: Q,
    price: Spanned<f64>,
    source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPump {
    name: String,
    max_flow: Q,
    max_pressure: Q,
    max_power: Q,
    efficiency: Option<Spanned<f64>>,
    motor_efficiency: Option<Spanned<f64>>,
    no_load_loss: Option<Q>,
    mass: Q,
    price: Spanned<f64>,
    source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawModule {
    name: String,
    energy: Q,
    max_modules: Spanned<i64>,
    max_discharge_c_rate: Option<Spanned<f64>>,
    max_charge_c_rate: Option<Spanned<f64>>,
    mass: Q,
    price: Spanned<f64>,
    source: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCharger {
    name: String,
    power: Q,
    mass: Q,
    price: Spanned<f64>,
    source: String,
}

/// A catalogue's text (`name` for messages) added to `into`.
pub fn add_catalogue(name: &str, text: &str, into: &mut Catalogue) -> R<()> {
    let src = Source::new(name, text);
    let raw: RawCatalogue = toml::from_str(text).map_err(|e| src.from_toml(&e))?;
    let money = |p: &Spanned<f64>, field: &str| src.number(p, field, Sign::NonNegative, None);
    // The part's no-load loss, or the typical share of its rating.
    let with_no_load_loss = |d: Drive, q: &Option<Q>, field: &str| -> R<Drive> {
        match q {
            None => Ok(d.with_typical_no_load_loss()),
            Some(q) => {
                let loss = src.quantity(q, field, D::POWER, "0.7 kW", Sign::NonNegative)?;
                d.with_no_load_loss(loss)
                    .map_err(|e| src.error(q.span(), field, e.to_string()))
            }
        }
    };
    let drive = |d: &Spanned<RawDrive>, kind: &str, i: usize, force: bool| -> R<Part<Drive>> {
        let f = |k: &str| format!("{kind}[{i}].{k}");
        let r = d.get_ref();
        let (effort_dim, effort_eg, speed_dim, speed_eg) = if force {
            (D::FORCE, "120 kN", D::SPEED, "12.5 m/min")
        } else {
            (D::TORQUE, "9000 N m", D::ANGULAR_SPEED, "30 rpm")
        };
        let rated_effort = src.quantity(
            &r.rated_effort,
            &f("rated_effort"),
            effort_dim,
            effort_eg,
            Sign::Positive,
        )?;
        let base_speed = src.quantity(
            &r.base_speed,
            &f("base_speed"),
            speed_dim,
            speed_eg,
            Sign::Positive,
        )?;
        let max_speed = src.quantity(
            &r.max_speed,
            &f("max_speed"),
            speed_dim,
            speed_eg,
            Sign::Positive,
        )?;
        if max_speed < base_speed {
            return Err(src.error(
                r.max_speed.span(),
                &f("max_speed"),
                "below the base speed: the drive gives its rated effort to the base speed, then constant power to the top speed",
            ));
        }
        let ratio = src.number(&r.gear_ratio, &f("gear_ratio"), Sign::Positive, None)?;
        let gear = src.fraction(&r.gear_efficiency, &f("gear_efficiency"), 0.95)?;
        let motor = src.fraction(&r.motor_efficiency, &f("motor_efficiency"), 0.93)?;
        let item = Drive::from_output(
            DriveCurve::ConstantPower(RatedCurve {
                rated_effort,
                base_speed,
                max_speed,
            }),
            Gearbox {
                ratio,
                efficiency: gear,
            },
            motor,
        )
        .map_err(|e| src.error(d.span(), &format!("{kind}[{i}]"), e.to_string()))?;
        let item = with_no_load_loss(item, &r.no_load_loss, &f("no_load_loss"))?;
        Ok(Part {
            name: r.name.clone(),
            item,
            mass: src.quantity(&r.mass, &f("mass"), D::MASS, "420 kg", Sign::NonNegative)?,
            price: money(&r.price, &f("price"))?,
            source: r.source.clone(),
        })
    };
    for (i, d) in raw.rotary.iter().enumerate() {
        into.rotary.push(drive(d, "rotary", i, false)?);
    }
    for (i, d) in raw.mast.iter().enumerate() {
        into.mast.push(drive(d, "mast", i, true)?);
    }
    for (i, p) in raw.pump.iter().enumerate() {
        let f = |k: &str| format!("pump[{i}].{k}");
        let r = p.get_ref();
        let max_power = src.quantity(
            &r.max_power,
            &f("max_power"),
            D::POWER,
            "30 kW",
            Sign::Positive,
        )?;
        let pump = Pump::new(
            src.quantity(
                &r.max_flow,
                &f("max_flow"),
                D::FLOW_RATE,
                "200 L/min",
                Sign::Positive,
            )?,
            src.quantity(
                &r.max_pressure,
                &f("max_pressure"),
                D::PRESSURE,
                "80 bar",
                Sign::Positive,
            )?,
            max_power,
            src.fraction(&r.efficiency, &f("efficiency"), 0.85)?,
        )
        .map_err(|e| src.error(p.span(), &format!("pump[{i}]"), e.to_string()))?;
        // The pump's drive: its power at the crank to 500 rpm through a 3:1 belt, as the
        // reference pump's (only its efficiencies reach the job).
        let crank = edrill::units::rpm(500.0);
        let drive = Drive::from_output(
            DriveCurve::ConstantPower(RatedCurve {
                rated_effort: max_power / crank,
                base_speed: crank,
                max_speed: crank,
            }),
            Gearbox {
                ratio: 3.0,
                efficiency: 0.97,
            },
            src.fraction(&r.motor_efficiency, &f("motor_efficiency"), 0.93)?,
        )
        .map_err(|e| src.error(p.span(), &format!("pump[{i}]"), e.to_string()))?;
        let drive = with_no_load_loss(drive, &r.no_load_loss, &f("no_load_loss"))?;
        into.pumps.push(Part {
            name: r.name.clone(),
            item: PumpSet { pump, drive },
            mass: src.quantity(&r.mass, &f("mass"), D::MASS, "300 kg", Sign::NonNegative)?,
            price: money(&r.price, &f("price"))?,
            source: r.source.clone(),
        });
    }
    for (i, m) in raw.battery.iter().enumerate() {
        let f = |k: &str| format!("battery[{i}].{k}");
        let r = m.get_ref();
        let count = *r.max_modules.get_ref();
        if !(1..=64).contains(&count) {
            return Err(src.error(
                r.max_modules.span(),
                &f("max_modules"),
                format!("{count}: expected a whole number from 1 to 64"),
            ));
        }
        into.modules.push(Module {
            name: r.name.clone(),
            energy: src.quantity(&r.energy, &f("energy"), D::ENERGY, "50 kWh", Sign::Positive)?,
            mass: src.quantity(&r.mass, &f("mass"), D::MASS, "400 kg", Sign::NonNegative)?,
            price: money(&r.price, &f("price"))?,
            max_count: count as usize,
            c_rates: match (&r.max_discharge_c_rate, &r.max_charge_c_rate) {
                (None, None) => None,
                (d, c) => {
                    let rate = |n: &Option<Spanned<f64>>, k: &str| match n {
                        None => Ok(f64::INFINITY),
                        Some(n) => src.number(n, &f(k), Sign::Positive, None),
                    };
                    Some((
                        rate(d, "max_discharge_c_rate")?,
                        rate(c, "max_charge_c_rate")?,
                    ))
                }
            },
            source: r.source.clone(),
        });
    }
    for (i, m) in raw.motor.iter().enumerate() {
        let f = |k: &str| format!("motor[{i}].{k}");
        let r = m.get_ref();
        let torque = |q: &Q, k: &str| src.quantity(q, &f(k), D::TORQUE, "380 N m", Sign::Positive);
        let speed =
            |q: &Q, k: &str| src.quantity(q, &f(k), D::ANGULAR_SPEED, "1500 rpm", Sign::Positive);
        let rated_torque = torque(&r.rated_torque, "rated_torque")?;
        let peak_torque = match &r.peak_torque {
            None => rated_torque,
            Some(q) => {
                let t = torque(q, "peak_torque")?;
                if t < rated_torque {
                    return Err(src.error(
                        q.span(),
                        &f("peak_torque"),
                        "below the rated torque: the peak is what the motor gives for a short time above it",
                    ));
                }
                t
            }
        };
        let base_speed = speed(&r.base_speed, "base_speed")?;
        let max_speed = speed(&r.max_speed, "max_speed")?;
        if max_speed < base_speed {
            return Err(src.error(r.max_speed.span(), &f("max_speed"), "below the base speed"));
        }
        let cooling = match &r.cooling {
            None => Cooling::FanCooled,
            Some(c) => match src.choice(
                c,
                &f("cooling"),
                &["self-cooled", "fan-cooled", "water-cooled"],
            )? {
                "self-cooled" => Cooling::SelfCooled,
                "fan-cooled" => Cooling::FanCooled,
                _ => Cooling::WaterCooled,
            },
        };
        into.motors.push(Part {
            name: r.name.clone(),
            item: Motor {
                rated_torque,
                peak_torque,
                base_speed,
                max_speed,
                efficiency: src.fraction(&r.efficiency, &f("efficiency"), 0.95)?,
                time_constant: src.quantity(
                    &r.time_constant,
                    &f("time_constant"),
                    D::TIME,
                    "30 min",
                    Sign::Positive,
                )?,
                cooling,
                stall_speed: src.quantity_or(
                    &r.stall_speed,
                    &f("stall_speed"),
                    D::ANGULAR_SPEED,
                    "3 rpm",
                    Sign::NonNegative,
                    0.0,
                )?,
                stall_share: src.fraction(&r.stall_share, &f("stall_share"), 1.0)?,
                no_load_loss: r
                    .no_load_loss
                    .as_ref()
                    .map(|q| {
                        src.quantity(q, &f("no_load_loss"), D::POWER, "0.5 kW", Sign::NonNegative)
                    })
                    .transpose()?,
            },
            mass: src.quantity(&r.mass, &f("mass"), D::MASS, "120 kg", Sign::NonNegative)?,
            price: money(&r.price, &f("price"))?,
            source: r.source.clone(),
        });
    }
    for (i, v) in raw.inverter.iter().enumerate() {
        let f = |k: &str| format!("inverter[{i}].{k}");
        let r = v.get_ref();
        let power = |q: &Q, k: &str| src.quantity(q, &f(k), D::POWER, "30 kW", Sign::Positive);
        let rated_power = power(&r.rated_power, "rated_power")?;
        let peak_power = match &r.peak_power {
            None => rated_power,
            Some(q) => {
                let p = power(q, "peak_power")?;
                if p < rated_power {
                    return Err(src.error(q.span(), &f("peak_power"), "below the rated power"));
                }
                p
            }
        };
        into.inverters.push(Part {
            name: r.name.clone(),
            item: Inverter {
                rated_power,
                peak_power,
                efficiency: src.fraction(&r.efficiency, &f("efficiency"), 0.98)?,
            },
            mass: src.quantity(&r.mass, &f("mass"), D::MASS, "20 kg", Sign::NonNegative)?,
            price: money(&r.price, &f("price"))?,
            source: r.source.clone(),
        });
    }
    for (kind, gears, into, force) in [
        (
            "rotary_gear",
            &raw.rotary_gear,
            &mut into.rotary_gears,
            false,
        ),
        ("mast_gear", &raw.mast_gear, &mut into.mast_gears, true),
    ] {
        for (i, g) in gears.iter().enumerate() {
            let f = |k: &str| format!("{kind}[{i}].{k}");
            let r = g.get_ref();
            let (dim, eg) = if force {
                (D::FORCE, "120 kN")
            } else {
                (D::TORQUE, "9000 N m")
            };
            into.push(Part {
                name: r.name.clone(),
                item: GearUnit {
                    gearbox: Gearbox {
                        ratio: src.number(&r.ratio, &f("ratio"), Sign::Positive, None)?,
                        efficiency: src.fraction(&r.efficiency, &f("efficiency"), 0.95)?,
                    },
                    max_output_effort: src.quantity(
                        &r.max_output,
                        &f("max_output"),
                        dim,
                        eg,
                        Sign::Positive,
                    )?,
                    max_input_speed: src.quantity(
                        &r.max_input_speed,
                        &f("max_input_speed"),
                        D::ANGULAR_SPEED,
                        "3000 rpm",
                        Sign::Positive,
                    )?,
                },
                mass: src.quantity(&r.mass, &f("mass"), D::MASS, "150 kg", Sign::NonNegative)?,
                price: money(&r.price, &f("price"))?,
                source: r.source.clone(),
            });
        }
    }
    for (i, c) in raw.charger.iter().enumerate() {
        let f = |k: &str| format!("charger[{i}].{k}");
        let r = c.get_ref();
        into.chargers.push(Part {
            name: r.name.clone(),
            item: Charger {
                power: src.quantity(&r.power, &f("power"), D::POWER, "10 kW", Sign::NonNegative)?,
            },
            mass: src.quantity(&r.mass, &f("mass"), D::MASS, "30 kg", Sign::NonNegative)?,
            price: money(&r.price, &f("price"))?,
            source: r.source.clone(),
        });
    }
    Ok(())
}

/// The shipped catalogue.
pub fn shipped_catalogue() -> Catalogue {
    let mut c = Catalogue::default();
    add_catalogue("parts.toml (shipped)", PARTS, &mut c).expect("the shipped catalogue is valid");
    c
}

/// Read and validate a design file.
pub fn load(path: &Path) -> R<DesignSpec> {
    let (name, text) = crate::read_text(path)?;
    parse(&name, &text, path.parent())
}

/// Validate a design file's text; `base_dir` resolves the files it names.
pub fn parse(name: &str, text: &str, base_dir: Option<&Path>) -> R<DesignSpec> {
    let src = Source::new(name, text);
    let raw: RawSpec = toml::from_str(text).map_err(|e| src.from_toml(&e))?;
    let mut catalogue = shipped_catalogue();
    if let Some(file) = &raw.catalogue {
        let path: PathBuf = base_dir.unwrap_or(Path::new(".")).join(file.get_ref());
        let text =
            crate::limits::read_text(&path).map_err(|m| src.error(file.span(), "catalogue", m))?;
        add_catalogue(&path.display().to_string(), &text, &mut catalogue)?;
    }
    let jobs = raw.jobs.as_deref().unwrap_or_default();
    if jobs.is_empty() {
        return Err(src.error(
            0..0,
            "jobs",
            "no [[jobs]]: give each job of the season, e.g. [[jobs]] scenario = \"reference\" count = 20",
        ));
    }
    let mut season = Vec::with_capacity(jobs.len());
    for (i, j) in jobs.iter().enumerate() {
        let r = j.get_ref();
        let (job_name, job_text, dir) = crate::sweep::base_text(&src, &r.scenario, base_dir)?;
        let scenario = crate::parse_str(&job_name, &job_text, dir.as_deref())?;
        let job = scenario.job().ok_or_else(|| {
            src.error(
                r.scenario.span(),
                &format!("jobs[{i}].scenario"),
                format!("`{job_name}` has no [job] section: a design runs the whole job"),
            )
        })?;
        if scenario.battery.cells.is_some() {
            return Err(src.error(
                r.scenario.span(),
                &format!("jobs[{i}].scenario"),
                format!("`{job_name}` gives its pack as cells: a design sizes a pack of modules (give `pack` in kWh)"),
            ));
        }
        let count = match &r.count {
            Some(c) => src.number(c, &format!("jobs[{i}].count"), Sign::Positive, None)?,
            None => 1.0,
        };
        season.push(edrill::design::SeasonJob {
            name: scenario.name.clone(),
            job,
            pack: scenario.battery.pack,
            count,
        });
    }
    let site = match &raw.site {
        None => Site::default(),
        Some(s) => Site {
            altitude: src.quantity_or(
                &s.altitude,
                "site.altitude",
                D::LENGTH,
                "1500 m",
                Sign::NonNegative,
                0.0,
            )?,
            ambient_temperature: {
                let t = crate::battery::temperature(
                    &src,
                    &s.ambient_temperature,
                    "site.ambient_temperature",
                    Site::default().ambient_temperature,
                )?;
                let celsius = t - edrill::units::ZERO_CELSIUS;
                if let Some(q) = &s.ambient_temperature
                    && !(-50.0..=60.0).contains(&celsius)
                {
                    return Err(src.error(
                        q.span(),
                        "site.ambient_temperature",
                        format!("{celsius:.1} °C is not a site's air temperature (-50 to 60 °C)"),
                    ));
                }
                t
            },
        },
    };
    // The parts assembled at the site (their values were checked above).
    let catalogue = catalogue
        .assembled(&site)
        .map_err(|e| src.error(0..0, "catalogue", e.to_string()))?;
    let limits = match &raw.limits {
        None => Limits {
            site,
            ..Limits::default()
        },
        Some(l) => Limits {
            max_duration: l
                .max_duration
                .as_ref()
                .map(|q| src.quantity(q, "limits.max_duration", D::TIME, "30 h", Sign::Positive))
                .transpose()?,
            min_state_of_charge: src.number_where(
                &l.min_state_of_charge,
                "limits.min_state_of_charge",
                |v| (0.0..=1.0).contains(&v),
                "is not a state of charge from 0 to 1",
                0.0,
            )?,
            drive_margin: src.number_where(
                &l.drive_margin,
                "limits.drive_margin",
                |v| (0.0..0.9).contains(&v),
                "is not a margin from 0 to 0.9 (a share of each drive's capacity kept)",
                0.0,
            )?,
            max_mass: l
                .max_mass
                .as_ref()
                .map(|q| src.quantity(q, "limits.max_mass", D::MASS, "3 t", Sign::Positive))
                .transpose()?,
            max_charger: l
                .max_charger
                .as_ref()
                .map(|q| {
                    src.quantity(
                        q,
                        "limits.max_charger",
                        D::POWER,
                        "10 kW",
                        Sign::NonNegative,
                    )
                })
                .transpose()?,
            site,
        },
    };
    let objectives = match &raw.objective {
        None => vec![Objective::Cost],
        Some(o) => {
            let mut out = Vec::new();
            for (i, w) in o.minimize.get_ref().iter().enumerate() {
                let field = format!("objective.minimize[{i}]");
                let o = match src.choice(w, &field, &["cost", "mass", "energy"])? {
                    "cost" => Objective::Cost,
                    "mass" => Objective::Mass,
                    _ => Objective::Energy,
                };
                if out.contains(&o) {
                    return Err(src.error(
                        w.span(),
                        &field,
                        format!("{:?} is given twice", w.get_ref()),
                    ));
                }
                out.push(o);
            }
            if out.is_empty() {
                return Err(src.error(
                    o.minimize.span(),
                    "objective.minimize",
                    "empty: name one or more of cost, mass, energy",
                ));
            }
            out
        }
    };
    Ok(DesignSpec {
        name: raw.name.unwrap_or_else(|| name.to_string()),
        season,
        catalogue,
        limits,
        objectives,
    })
}
