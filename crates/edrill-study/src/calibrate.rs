//! `calibrate`: the soil's SE per layer, the wall friction μ·β, the pump law and the drive
//! efficiencies fitted to a drive log through the scenario's bore, string, tool and cutting
//! law ([`edrill::calibrate`]), with 95 % intervals (and, on request, bootstrap intervals).
//! Reading the log is the scenario crate's ([`edrill_scenario::drivelog`]); writing the values
//! into a scenario's text is too ([`edrill_scenario::calibrated`]).

use crate::{Context, Error, Result, Study, Warning, WarningKind};
use edrill::calibrate::DriveLog;
use edrill::calibrate::{
    Calibration, CalibrationInput, CutUnknowns, DriveCalibration, FitOptions, Parameter,
    ParameterKind, SampleKind, calibrate, calibrate_drives,
};
use edrill::cutting::ToolEfficiency;
use edrill::hydraulics::PressureModel;
use edrill::units::{Dimension, parse_as};
use serde::Serialize;

/// What of the cut to fit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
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

impl Fit {
    /// Every fit by its name (`se-over-eta`, …), as the command line and Python give it.
    pub const NAMES: [(&'static str, Fit); 5] = [
        ("se-over-eta", Fit::SeOverEta),
        ("se", Fit::Se),
        ("eta", Fit::Eta),
        ("se-and-eta", Fit::SeAndEta),
        ("eta-map", Fit::EtaMap),
    ];
}

impl std::str::FromStr for Fit {
    type Err = Error;
    fn from_str(name: &str) -> Result<Self> {
        Fit::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, f)| *f)
            .ok_or_else(|| {
                let names: Vec<&str> = Fit::NAMES.iter().map(|(n, _)| *n).collect();
                Error::invalid(
                    "--fit",
                    format!("{name:?}: expected one of {}", names.join(", ")),
                )
            })
    }
}

/// What `calibrate` is asked, as its options give it.
#[derive(Debug, Clone, Default)]
pub struct CalibrateOptions {
    /// What of the cut to fit.
    pub fit: Fit,
    /// The set thrust on the face while cutting, e.g. "20 kN" (default: the scenario's first
    /// `[envelope]` thrust).
    pub thrust: Option<String>,
    /// Fit only the samples from this time on, e.g. "5.8 h".
    pub from: Option<String>,
    /// Fit only the samples before this time.
    pub until: Option<String>,
    /// Percentile intervals from this many residual-bootstrap refits.
    pub bootstrap: Option<usize>,
    /// Seed of the bootstrap's resampling.
    pub seed: u64,
}

/// A fitted parameter as `--json` prints it.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ParameterRow {
    /// `mu_beta`, `se_over_eta[0]`, `specific_energy[0]`, `tool_efficiency`,
    /// `tool_efficiency[0]` (at an operating point), `base_pressure`, `pressure_per_metre`,
    /// `plastic_viscosity`, `yield_point`, `rotary_efficiency`, `mast_efficiency`,
    /// `pump_set_efficiency`.
    pub name: String,
    /// SI unit of the value: `1`, `Pa`, `Pa/m` or `Pa s`.
    pub unit: &'static str,
    /// The fitted value, in `unit`.
    pub value: f64,
    /// Its standard error.
    pub standard_error: f64,
    /// The 95 % interval's low end.
    pub low_95: f64,
    /// Its high end.
    pub high_95: f64,
    /// The residual bootstrap's percentile interval, with `--bootstrap`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap_low_95: Option<f64>,
    /// The bootstrap interval's high end.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bootstrap_high_95: Option<f64>,
}

/// What `edrill calibrate --json` prints.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CalibrationReport {
    /// The log's name.
    pub log: String,
    /// The scenario's name.
    pub scenario: String,
    /// The fitted parameters.
    pub parameters: Vec<ParameterRow>,
    /// Layers along the bore, m.
    pub layers: Vec<edrill::calibrate::Layer>,
    /// With `--fit eta-map`: the operating points (SI) whose `tool_efficiency[k]` is fitted.
    pub operating_points: Vec<edrill::calibrate::OperatingPoint>,
    /// With `--fit eta-map`: how well the map η(v, ω) fits the points' η, when fitted.
    pub efficiency_map: Option<edrill::cutting::FitReport>,
    /// The layers' boundaries along the bore, m.
    pub boundaries_m: Vec<f64>,
    /// Samples per kind, strokes, rod connections.
    pub samples: usize,
    /// Cutting samples.
    pub cutting: usize,
    /// Off-bottom rotation samples.
    pub off_bottom_rotation: usize,
    /// Pulls without cutting.
    pub pull_without_cutting: usize,
    /// Still samples.
    pub still: usize,
    /// Strokes.
    pub strokes: usize,
    /// Rod connections.
    pub rod_connections: usize,
    /// Runs where the pump's flow and pressure are steady.
    pub pump_steady_states: usize,
    /// Noise of the rig torque from the residuals, N·m.
    pub torque_noise_nm: f64,
    /// Noise of the rig force from the residuals, N.
    pub force_noise_n: f64,
    /// Noise of the pump pressure from the pump law's residuals, Pa.
    pub pressure_noise_pa: Option<f64>,
    /// The weighted residual variance s².
    pub residual_variance: f64,
    /// Degrees of freedom of the fit.
    pub degrees_of_freedom: usize,
    /// Pairs of parameters the log cannot tell apart.
    pub confounded: Vec<(String, String)>,
    /// What to look at in the fit.
    pub warnings: Vec<Warning>,
    /// Each fitted sample: logged and fitted torque (N·m) and force (N).
    pub residuals: Vec<edrill::calibrate::Residual>,
    /// Each steady-state sample of the pump law: logged and fitted pressure (Pa).
    pub pressure_residuals: Vec<edrill::calibrate::PressureResidual>,
}

fn report(
    log: &str,
    scenario: &str,
    n: usize,
    c: &Calibration,
    d: &DriveCalibration,
) -> CalibrationReport {
    let seg = &c.segmentation;
    CalibrationReport {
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
        warnings: (c.warnings.iter().chain(&d.warnings))
            .map(|w| Warning {
                kind: WarningKind::Calibration,
                message: w.clone(),
            })
            .collect(),
        residuals: c.residuals.clone(),
        pressure_residuals: d.pressure_residuals.clone(),
    }
}

/// A calibration: the fits (for figures and the scenario's rewrite) and the report.
#[derive(Debug, Clone)]
pub struct CalibrationStudy {
    /// The cut and wall-friction fit.
    pub calibration: Calibration,
    /// The pump law and the drives' fit.
    pub drives: DriveCalibration,
    /// What `edrill calibrate --json` prints.
    pub report: CalibrationReport,
}

impl CalibrationStudy {
    /// The values to write into the scenario (`--write-scenario`): μ·β, one SE (the layers'
    /// mean weighted by their cutting samples; SE/η times the scenario's η), η or η's map, the
    /// pump law or the mud; with the warnings of what is not written.
    pub fn scenario_values(
        &self,
        study: &Study,
        fit: Fit,
        source: &str,
    ) -> (edrill_scenario::calibrated::Calibrated, Vec<String>) {
        let (c, d) = (&self.calibration, &self.drives);
        let s = study.scenario();
        let mut warnings = Vec::new();
        // One soil in a scenario: the layers' values weighted by their samples.
        let weighted = |pick: &dyn Fn(ParameterKind) -> Option<usize>| -> Option<f64> {
            let layers: Vec<(f64, usize)> = (c.parameters.iter())
                .filter_map(|p| pick(p.kind).map(|layer| (p.value, c.layer_samples(layer))))
                .collect();
            edrill::calibrate::one_soil(&layers)
        };
        let eta = match s.power.as_ref().map(|p| &p.tool.efficiency) {
            Some(ToolEfficiency::Constant(eta)) => Some(*eta),
            _ => None,
        };
        let mut source = source.to_string();
        let specific_energy = match fit {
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
            warnings.push(format!(
                "{} layers found; the scenario takes one soil: its SE is their mean weighted by \
                 their samples",
                c.layers.layers.len()
            ));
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
                    warnings.push(format!("the tool's efficiency is not written: {e}"));
                    None
                }
                None => None,
            },
            pump_law,
            mud,
            source,
        };
        if d.parameters
            .iter()
            .any(|p| matches!(p.kind, ParameterKind::DriveEfficiency { .. }))
        {
            warnings.push(
                "the drives' efficiencies are reported, not written: the scenario's drives are \
                 presets or inline tables"
                    .into(),
            );
        }
        (values, warnings)
    }
}

impl Study {
    /// Fits the scenario's models to `log` (named `shown` in messages).
    pub fn calibrate(
        &self,
        log: &DriveLog,
        shown: &str,
        options: &CalibrateOptions,
    ) -> Result<CalibrationStudy> {
        let s = &self.scenario;
        let time = |t: &Option<String>, name: &str, default: f64| -> Result<f64> {
            t.as_deref().map_or(Ok(default), |t| {
                parse_as(t, Dimension::TIME, "5.8 h").context_with(|| format!("--{name}"))
            })
        };
        let log = log.window(
            time(&options.from, "from", f64::NEG_INFINITY)?,
            time(&options.until, "until", f64::INFINITY)?,
        );
        let power = s.power.as_ref().ok_or_else(|| {
            Error::missing(
                &s.name,
                "the scenario has no [tool] section: the fit needs the tool's face",
            )
        })?;
        let thrust = match &options.thrust {
            Some(t) => parse_as(t, Dimension::FORCE, "20 kN").context_with(|| "--thrust".into())?,
            None => power.envelope.thrusts.first().copied().unwrap_or(0.0),
        };
        let constant_eta = || match &power.tool.efficiency {
            ToolEfficiency::Constant(eta) => Ok(*eta),
            ToolEfficiency::Map(_) => Err(Error::invalid(
                "--fit se",
                "a constant [tool] efficiency; the scenario has an efficiency map",
            )),
        };
        let unknowns = match options.fit {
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
        let stations =
            (s.bore.path.stations(s.bore.step, f64::INFINITY)).context_with(|| s.name.clone())?;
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
        let fit_options = FitOptions::default();
        let c = calibrate(&log, &input, &fit_options).context_with(|| shown.to_string())?;
        let drives = calibrate_drives(&log, &c.segmentation, &s.rig.pressure)
            .context_with(|| format!("{shown}: the pump law and the drives"))?;
        let mut report = report(shown, &s.name, log.len(), &c, &drives);
        if let Some(n) = options.bootstrap {
            let context = || format!("{shown}: bootstrap");
            let mut b =
                edrill::calibrate::bootstrap(&log, &input, &fit_options, &c, n, options.seed)
                    .context_with(context)?;
            b.extend(
                edrill::calibrate::bootstrap_drives(
                    &log,
                    &c.segmentation,
                    &s.rig.pressure,
                    &drives,
                    n,
                    options.seed,
                )
                .context_with(context)?,
            );
            for (row, bi) in report.parameters.iter_mut().zip(&b) {
                row.bootstrap_low_95 = Some(bi.low);
                row.bootstrap_high_95 = Some(bi.high);
            }
        }
        Ok(CalibrationStudy {
            calibration: c,
            drives,
            report,
        })
    }
}
