//! `edrill calibrate LOG --scenario FILE`: the soil's SE per layer, the wall friction μ·β, the
//! pump law and the drive efficiencies fitted to a drive log through the scenario's models, with
//! 95 % intervals.

use crate::output::{print_json, write_file};
use crate::plot::{Figure, Panel, Series};
use anyhow::{Context, Result, anyhow, bail};
use edrill::calibrate::{
    Calibration, CalibrationInput, CutUnknowns, DriveCalibration, FitOptions, Parameter,
    ParameterKind, SampleKind, calibrate, calibrate_drives,
};
use edrill::cutting::ToolEfficiency;
use edrill::hydraulics::PressureModel;
use edrill::units::{Dimension, parse_as};
use serde::Serialize;
use std::io::Write;
use std::path::PathBuf;

/// What of the cut to fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, Default)]
pub enum Fit {
    /// SE/η_tool per layer (η unknown).
    #[default]
    SeOverEta,
    /// SE per layer, with the scenario's constant η_tool.
    Se,
    /// One η_tool, with the scenario's soil SE.
    Eta,
    /// SE and η_tool both (reported as confounded: their quotient only).
    SeAndEta,
    /// η_tool at each operating point (advance and rotary speed) the log cuts at, with the
    /// scenario's soil SE, and the map η(v, ω) through them (six points or more).
    EtaMap,
}

#[derive(clap::Args)]
#[command(after_help = "\
The log is CSV (columns named by channel and unit: t_s, tool_position_m, rotary_speed_rpm, \
rig_torque_nm, rig_force_kn, optional axial_speed_m_per_min, pump_pressure_bar, \
flow_l_per_min, rotary_kw ...; `edrill run --out`'s power.csv reads as one) or LAS 2.0 (.las). \
--mapping names a rig's own columns in a [log] section. One log is one pass (a pilot, or a ream). \
The fit: torque & drag with the scenario's string and bore, the paper's cut at the set thrust; \
Gauss-Newton (argmin), intervals from s²(JᵀWJ)⁻¹ and Student t. Where the log has them, the \
pump law (the scenario's form: base + per metre, or a Bingham mud's PV and YP through the \
circuit) is fitted to the pump's steady states, and each drive's efficiency to its electrical \
power (rotary_electrical_kw, mast_electrical_kw, pump_electrical_kw).\n\n\
--svg: measured and fitted rig torque and rig force against the tool position (cutting samples), \
and the pump pressure (steady states).")]
pub struct Args {
    /// The drive log (CSV or LAS 2.0).
    pub log: PathBuf,
    /// The scenario whose bore, string and tool the log was drilled with.
    #[arg(long)]
    pub scenario: PathBuf,
    /// A TOML file with a [log] section mapping channels to the log's columns and units.
    #[arg(long, value_name = "FILE")]
    pub mapping: Option<PathBuf>,
    /// What of the cut to fit.
    #[arg(long, value_enum, default_value_t = Fit::SeOverEta)]
    pub fit: Fit,
    /// The set thrust on the face while cutting (default: the scenario's first [envelope] thrust).
    #[arg(long, value_name = "FORCE")]
    pub thrust: Option<String>,
    /// Fit only the samples from this time on (e.g. "5.8 h"; one pass out of a whole job's log).
    #[arg(long, value_name = "TIME")]
    pub from: Option<String>,
    /// Fit only the samples before this time.
    #[arg(long, value_name = "TIME")]
    pub until: Option<String>,
    /// Also give each parameter a percentile interval from this many residual-bootstrap refits.
    #[arg(long, value_name = "N")]
    pub bootstrap: Option<usize>,
    /// Seed of the bootstrap's resampling.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Keep the calibration under this name in the library (`--library`).
    #[arg(long, value_name = "NAME")]
    pub save: Option<String>,
    /// The calibration library file (SQLite; made when missing).
    #[arg(long, value_name = "FILE", default_value = super::calibrations::DEFAULT_LIBRARY)]
    pub library: PathBuf,
    /// With --save: the site.
    #[arg(long, default_value = "")]
    pub site: String,
    /// With --save: the soil, in words.
    #[arg(long, default_value = "")]
    pub soil_description: String,
    /// With --save: the rig.
    #[arg(long, default_value = "")]
    pub rig: String,
    /// With --save: the tool (default: the scenario's [tool] diameter).
    #[arg(long)]
    pub tool: Option<String>,
    /// With --save: the log's date, YYYY-MM-DD (default: today, UTC).
    #[arg(long)]
    pub date: Option<String>,
    /// Print a JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Write the scenario with the fitted μ·β (μ = μ·β/β, β kept), SE (or η, or η's map) and
    /// pump law in place.
    #[arg(long, value_name = "FILE")]
    pub write_scenario: Option<PathBuf>,
    /// Plot measured against fitted torque, force and pump pressure along the bore as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// The same plot as PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

/// A fitted parameter as `--json` prints it.
#[derive(Serialize)]
pub struct ParameterRow {
    /// `mu_beta`, `se_over_eta[0]`, `specific_energy[0]`, `tool_efficiency`,
    /// `tool_efficiency[0]` (at an operating point), `base_pressure`, `pressure_per_metre`,
    /// `plastic_viscosity`, `yield_point`, `rotary_efficiency`, `mast_efficiency`,
    /// `pump_set_efficiency`.
    pub name: String,
    /// SI unit of the value: `1`, `Pa`, `Pa/m` or `Pa s`.
    pub unit: &'static str,
    pub value: f64,
    pub standard_error: f64,
    pub low_95: f64,
    pub high_95: f64,
    /// The residual bootstrap's percentile interval, with `--bootstrap`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap_low_95: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap_high_95: Option<f64>,
}

/// What `edrill calibrate --json` prints.
#[derive(Serialize)]
pub struct Report {
    pub log: String,
    pub scenario: String,
    pub parameters: Vec<ParameterRow>,
    /// Layers along the bore, m.
    pub layers: Vec<edrill::calibrate::Layer>,
    /// With `--fit eta-map`: the operating points (SI) whose `tool_efficiency[k]` is fitted.
    pub operating_points: Vec<edrill::calibrate::OperatingPoint>,
    /// With `--fit eta-map`: how well the map η(v, ω) fits the points' η, when fitted.
    pub efficiency_map: Option<edrill::cutting::FitReport>,
    pub boundaries_m: Vec<f64>,
    /// Samples per kind, strokes, rod connections.
    pub samples: usize,
    pub cutting: usize,
    pub off_bottom_rotation: usize,
    pub pull_without_cutting: usize,
    pub still: usize,
    pub strokes: usize,
    pub rod_connections: usize,
    /// Runs where the pump's flow and pressure are steady.
    pub pump_steady_states: usize,
    pub torque_noise_nm: f64,
    pub force_noise_n: f64,
    /// Noise of the pump pressure from the pump law's residuals, Pa.
    pub pressure_noise_pa: Option<f64>,
    pub residual_variance: f64,
    pub degrees_of_freedom: usize,
    pub confounded: Vec<(String, String)>,
    pub warnings: Vec<String>,
    /// Each fitted sample: logged and fitted torque (N·m) and force (N).
    pub residuals: Vec<edrill::calibrate::Residual>,
    /// Each steady-state sample of the pump law: logged and fitted pressure (Pa).
    pub pressure_residuals: Vec<edrill::calibrate::PressureResidual>,
}

fn report(log: &str, scenario: &str, n: usize, c: &Calibration, d: &DriveCalibration) -> Report {
    let seg = &c.segmentation;
    Report {
        log: log.to_string(),
        scenario: scenario.to_string(),
        parameters: c
            .parameters
            .iter()
            .chain(&d.parameters)
            .map(|p| ParameterRow {
                name: p.kind.name(),
                unit: p.kind.unit(),
                value: p.value,
                standard_error: p.standard_error,
                low_95: p.low,
                high_95: p.high,
                bootstrap_low_95: None,
                bootstrap_high_95: None,
            })
            .collect(),
        layers: c.layers.layers.clone(),
        operating_points: c.operating_points.clone(),
        efficiency_map: c.efficiency_map().and_then(Result::ok).map(|m| m.fit),
        boundaries_m: c.layers.boundaries.clone(),
        samples: n,
        cutting: seg.count(SampleKind::Cutting),
        off_bottom_rotation: seg.count(SampleKind::OffBottomRotation),
        pull_without_cutting: seg.count(SampleKind::PullWithoutCutting),
        still: seg.count(SampleKind::Still),
        strokes: seg.strokes.len(),
        rod_connections: seg.connections.len(),
        pump_steady_states: seg.pump_steady.len(),
        torque_noise_nm: c.torque_noise,
        force_noise_n: c.force_noise,
        pressure_noise_pa: d.pressure_noise,
        residual_variance: c.residual_variance,
        degrees_of_freedom: c.degrees_of_freedom,
        confounded: c.confounded.iter().chain(&d.confounded).cloned().collect(),
        warnings: c.warnings.iter().chain(&d.warnings).cloned().collect(),
        residuals: c.residuals.clone(),
        pressure_residuals: d.pressure_residuals.clone(),
    }
}

/// Measured against fitted rig torque and force along the bore (cutting samples), and the pump
/// pressure (steady states) where the pump law was fitted.
fn figure(c: &Calibration, d: &DriveCalibration, name: &str) -> Figure {
    let cut: Vec<_> = c
        .residuals
        .iter()
        .filter(|r| r.kind == SampleKind::Cutting)
        .collect();
    let line = |label: &str, f: &dyn Fn(&edrill::calibrate::Residual) -> f64| Series {
        label: label.into(),
        points: cut.iter().map(|r| (r.s, f(r))).collect(),
    };
    let mut panels = vec![
        Panel {
            y_label: "rig torque [kN m]".into(),
            series: vec![
                line("logged", &|r| r.torque / 1e3),
                line("fitted", &|r| r.fitted_torque / 1e3),
            ],
        },
        Panel {
            y_label: "rig force [kN]".into(),
            series: vec![
                line("logged", &|r| r.force / 1e3),
                line("fitted", &|r| r.fitted_force / 1e3),
            ],
        },
    ];
    if !d.pressure_residuals.is_empty() {
        let line = |label: &str, f: &dyn Fn(&edrill::calibrate::PressureResidual) -> f64| Series {
            label: label.into(),
            points: d.pressure_residuals.iter().map(|r| (r.s, f(r))).collect(),
        };
        panels.push(Panel {
            y_label: "pump pressure [bar]".into(),
            series: vec![
                line("logged", &|r| r.pressure / 1e5),
                line("fitted", &|r| r.fitted_pressure / 1e5),
            ],
        });
    }
    Figure::new(format!("Calibration: {name}"), "tool position [m]", panels)
}

/// How the summary shows a parameter: the factor from SI and the unit.
fn shown_unit(kind: ParameterKind) -> (f64, &'static str) {
    match kind {
        ParameterKind::SpecificEnergyOverEfficiency { .. }
        | ParameterKind::SpecificEnergy { .. } => (3.6e6, " kWh/m3"),
        ParameterKind::BasePressure => (1e5, " bar"),
        ParameterKind::PressurePerMetre => (1e5, " bar/m"),
        ParameterKind::PlasticViscosity => (1e-3, " cP"),
        ParameterKind::YieldPoint => (1.0, " Pa"),
        ParameterKind::WallFriction
        | ParameterKind::Efficiency
        | ParameterKind::PointEfficiency { .. }
        | ParameterKind::DriveEfficiency { .. } => (1.0, ""),
    }
}

/// Today's date (UTC) as `YYYY-MM-DD` (Hinnant's civil-from-days).
fn today() -> String {
    let days = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400) as i64;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The scenario's text with the calibration written in, validated, written whole.
fn write_scenario(
    args: &Args,
    s: &edrill_scenario::Scenario,
    c: &Calibration,
    d: &DriveCalibration,
    shown: &str,
    path: &std::path::Path,
) -> Result<()> {
    let text = std::fs::read_to_string(&args.scenario)
        .with_context(|| format!("cannot read {}", args.scenario.display()))?;
    // One soil in a scenario: the layers' values weighted by their cutting samples.
    let weighted = |pick: &dyn Fn(ParameterKind) -> Option<usize>| -> Option<f64> {
        let (sum, n) = c
            .parameters
            .iter()
            .fold((0.0, 0usize), |(sum, n), p| match pick(p.kind) {
                Some(layer) => {
                    let w = c.layers.layers.get(layer).map_or(1, |l| l.samples.max(1));
                    (sum + p.value * w as f64, n + w)
                }
                None => (sum, n),
            });
        (n > 0).then(|| sum / n as f64)
    };
    let eta = match s.power.as_ref().map(|p| &p.tool.efficiency) {
        Some(ToolEfficiency::Constant(eta)) => Some(*eta),
        _ => None,
    };
    let mut source = shown.to_string();
    let specific_energy = match args.fit {
        Fit::Se => weighted(&|k| match k {
            ParameterKind::SpecificEnergy { layer } => Some(layer),
            _ => None,
        }),
        Fit::SeOverEta | Fit::SeAndEta => {
            source.push_str(", SE/η fitted times the scenario's η");
            weighted(&|k| match k {
                ParameterKind::SpecificEnergyOverEfficiency { layer } => Some(layer),
                _ => None,
            })
            .zip(eta)
            .map(|(q, eta)| q * eta)
        }
        Fit::Eta | Fit::EtaMap => None,
    };
    if c.layers.layers.len() > 1 {
        eprintln!(
            "warning: {} layers found; the scenario takes one soil: its SE is their mean weighted by cutting samples",
            c.layers.layers.len()
        );
    }
    let mut mud = (None, None);
    let pump_law = match d.pressure_model {
        Some(PressureModel::Linear {
            base_pressure,
            loss_per_metre,
        }) => Some((base_pressure, loss_per_metre)),
        Some(PressureModel::Circuit { .. }) => {
            let value = |k| d.parameter(k).map(|p: &Parameter| p.value);
            mud = (
                value(ParameterKind::PlasticViscosity),
                value(ParameterKind::YieldPoint),
            );
            None
        }
        None => None,
    };
    let values = edrill_scenario::calibrated::Calibrated {
        mu_beta: c.parameter(ParameterKind::WallFriction).map(|p| p.value),
        specific_energy,
        efficiency: c.parameter(ParameterKind::Efficiency).map(|p| p.value),
        efficiency_points: match c.efficiency_map() {
            Some(Ok(_)) => Some(c.efficiency_points()),
            Some(Err(e)) => {
                eprintln!("warning: the tool's efficiency is not written: {e}");
                None
            }
            None => None,
        },
        pump_law,
        mud,
        source,
    };
    let (out, _, left_out) = edrill_scenario::calibrated::rewrite(
        &args.scenario.display().to_string(),
        &text,
        args.scenario.parent(),
        &values,
    )?;
    for note in left_out {
        eprintln!("warning: {note}");
    }
    if d.parameters
        .iter()
        .any(|p| matches!(p.kind, ParameterKind::DriveEfficiency { .. }))
    {
        eprintln!(
            "warning: the drives' efficiencies are reported, not written: the scenario's drives are presets or inline tables"
        );
    }
    write_file(path, |w| Ok(w.write_all(out.as_bytes())?))
}

pub fn run(args: &Args) -> Result<()> {
    let s = super::scenario(Some(&args.scenario))?;
    let log = edrill_scenario::drivelog::load_log(&args.log, args.mapping.as_deref())?;
    let time = |t: &Option<String>, name: &str, default: f64| -> Result<f64> {
        t.as_deref().map_or(Ok(default), |t| {
            parse_as(t, Dimension::TIME, "5.8 h").with_context(|| format!("--{name}"))
        })
    };
    let log = log.window(
        time(&args.from, "from", f64::NEG_INFINITY)?,
        time(&args.until, "until", f64::INFINITY)?,
    );
    let power = s.power.as_ref().ok_or_else(|| {
        anyhow!(
            "{}: the scenario has no [tool] section: the fit needs the tool's face",
            s.name
        )
    })?;
    let thrust = match &args.thrust {
        Some(t) => parse_as(t, Dimension::FORCE, "20 kN").with_context(|| "--thrust")?,
        None => power.envelope.thrusts.first().copied().unwrap_or(0.0),
    };
    let constant_eta = || match &power.tool.efficiency {
        ToolEfficiency::Constant(eta) => Ok(*eta),
        ToolEfficiency::Map(_) => Err(anyhow!(
            "--fit se needs a constant [tool] efficiency, the scenario has an efficiency map"
        )),
    };
    let unknowns = match args.fit {
        Fit::SeOverEta => CutUnknowns::SpecificEnergyOverEfficiency,
        Fit::Se => CutUnknowns::SpecificEnergy {
            efficiency: constant_eta()?,
        },
        Fit::Eta => CutUnknowns::Efficiency {
            specific_energy: power.soil.specific_energy,
        },
        Fit::SeAndEta => CutUnknowns::SpecificEnergyAndEfficiency,
        Fit::EtaMap => CutUnknowns::EfficiencyMap {
            specific_energy: power.soil.specific_energy,
        },
    };
    let stations = s
        .bore
        .path
        .stations(s.bore.step, f64::INFINITY)
        .map_err(|e| anyhow!("{}: {e}", s.name))?;
    let geometry = edrill::friction::StringGeometry::from_stations(&stations);
    let input = CalibrationInput {
        geometry: &geometry,
        string: s.string.friction(),
        face: power.tool.face,
        thrust,
        law: s.cutting,
        efficiency: match &power.tool.efficiency {
            ToolEfficiency::Constant(eta) => *eta,
            ToolEfficiency::Map(_) => edrill::cutting::DEFAULT_TOOL_EFFICIENCY,
        },
        unknowns,
    };
    let options = FitOptions::default();
    let c =
        calibrate(&log, &input, &options).map_err(|e| anyhow!("{}: {e}", args.log.display()))?;
    let drives = calibrate_drives(&log, &c.segmentation, &s.rig.pressure)
        .map_err(|e| anyhow!("{}: the pump law and the drives: {e}", args.log.display()))?;
    let boot = match args.bootstrap {
        Some(n) => {
            let fail = |e| anyhow!("{}: bootstrap: {e}", args.log.display());
            let mut b = edrill::calibrate::bootstrap(&log, &input, &options, &c, n, args.seed)
                .map_err(fail)?;
            b.extend(
                edrill::calibrate::bootstrap_drives(
                    &log,
                    &c.segmentation,
                    &s.rig.pressure,
                    &drives,
                    n,
                    args.seed,
                )
                .map_err(fail)?,
            );
            Some(b)
        }
        None => None,
    };
    let shown = args.log.display().to_string();
    let plots = crate::output::Outputs {
        svg: args.svg.clone(),
        png: args.png.clone(),
        ..Default::default()
    };
    if plots.wants_figure() {
        plots.write_figure(&figure(&c, &drives, &shown))?;
    }
    if let Some(path) = &args.write_scenario {
        write_scenario(args, &s, &c, &drives, &shown, path)?;
    }
    let mut r = report(&shown, &s.name, log.len(), &c, &drives);
    if let Some(b) = &boot {
        for (row, bi) in r.parameters.iter_mut().zip(b) {
            row.bootstrap_low_95 = Some(bi.low);
            row.bootstrap_high_95 = Some(bi.high);
        }
    }
    if let Some(name) = &args.save {
        let record = edrill_scenario::library::Record {
            name: name.clone(),
            site: args.site.clone(),
            soil: args.soil_description.clone(),
            rig: args.rig.clone(),
            tool: args
                .tool
                .clone()
                .unwrap_or_else(|| format!("{:.0} mm", 1e3 * power.tool.face.diameter())),
            date: args.date.clone().unwrap_or_else(today),
            log: shown.clone(),
            parameters: r
                .parameters
                .iter()
                .map(|p| edrill_scenario::library::StoredParameter {
                    name: p.name.clone(),
                    unit: p.unit.to_string(),
                    value: p.value,
                    standard_error: p.standard_error,
                    low_95: p.low_95,
                    high_95: p.high_95,
                })
                .collect(),
        };
        edrill_scenario::library::Library::open(&args.library)?.save(&record)?;
    }
    if args.json {
        return print_json(&r);
    }
    if r.cutting == 0 {
        bail!("{shown}: no cutting sample");
    }
    let mut out = crate::output::stdout();
    writeln!(out, "{shown} — calibrated on {}", s.name)?;
    writeln!(
        out,
        "  {} samples: {} cutting in {} strokes, {} off-bottom rotation, {} pulls without cutting, {} still ({} rod connections)",
        r.samples,
        r.cutting,
        r.strokes,
        r.off_bottom_rotation,
        r.pull_without_cutting,
        r.still,
        r.rod_connections
    )?;
    writeln!(
        out,
        "  noise: torque {:.1} N m, force {:.0} N{}; s² = {:.3} on {} degrees of freedom",
        r.torque_noise_nm,
        r.force_noise_n,
        r.pressure_noise_pa.map_or(String::new(), |p| format!(
            ", pump pressure {:.3} bar",
            p / 1e5
        )),
        r.residual_variance,
        r.degrees_of_freedom
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "  {:<20} {:>14} {:>30}",
        "parameter", "value", "95 % interval"
    )?;
    for (p, row) in c
        .parameters
        .iter()
        .chain(&drives.parameters)
        .zip(&r.parameters)
    {
        let (f, unit) = shown_unit(p.kind);
        let (v, lo, hi) = (p.value / f, p.low / f, p.high / f);
        let boot = match (row.bootstrap_low_95, row.bootstrap_high_95) {
            (Some(l), Some(h)) => format!("   bootstrap [{:.4}, {:.4}]", l / f, h / f),
            _ => String::new(),
        };
        writeln!(
            out,
            "  {:<20} {:>14} {:>30}{boot}",
            row.name,
            format!("{v:.4}{unit}"),
            format!("[{lo:.4}, {hi:.4}]{unit}")
        )?;
    }
    if !r.operating_points.is_empty() {
        writeln!(out)?;
        for (k, o) in r.operating_points.iter().enumerate() {
            writeln!(
                out,
                "  operating point {k}: {:.3} m/min, {:.1} rpm ({} cutting samples)",
                o.advance * 60.0,
                edrill::units::to_rpm(o.rotary_speed),
                o.samples
            )?;
        }
        if let Some(m) = &r.efficiency_map {
            writeln!(
                out,
                "  efficiency map η(v, ω) through the {} points: rms residual {:.4}, largest {:.4}",
                m.points, m.rms_residual, m.max_residual
            )?;
        }
    }
    if !r.layers.is_empty() {
        writeln!(out)?;
        for (i, l) in r.layers.iter().enumerate() {
            writeln!(
                out,
                "  layer {i}: {:.1} m to {:.1} m ({} cutting samples)",
                l.from, l.to, l.samples
            )?;
        }
    }
    for w in &r.warnings {
        writeln!(out, "  warning: {w}")?;
    }
    Ok(())
}
