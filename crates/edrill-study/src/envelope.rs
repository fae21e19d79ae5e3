//! `envelope`: the feasible (rotary speed, advance speed) region for each thrust and string
//! length, its best point and the constraint that binds there ([`edrill::envelope`]).

use crate::{Error, Progress, Result, Study, Warning};
use edrill::envelope::{Constraint, OperatingEnvelope, PointLoads};
use edrill::units::{Dimension, parse_as, to_rpm};
use serde::Serialize;

/// One envelope: a thrust and a string length, its best point and what binds there.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct EnvelopeCase {
    /// The thrust on the tool face, N; `None`: the bit-rock law sets it at each point.
    pub thrust_n: Option<f64>,
    /// String in the hole, m.
    pub string_length_m: f64,
    /// Feasible grid points.
    pub feasible_points: usize,
    /// All grid points.
    pub grid_points: usize,
    /// The best point's advance, m/min.
    pub best_advance_m_per_min: Option<f64>,
    /// The best point's rotary speed, rpm.
    pub best_rotary_rpm: Option<f64>,
    /// What binds at the best point.
    pub binding_constraint: Option<Constraint>,
    /// The rotary speeds at which the best advance is feasible, rpm.
    pub best_rotary_range_rpm: Option<(f64, f64)>,
    /// The best point's loads, SI.
    pub best: Option<PointLoads>,
}

/// What `edrill envelope --json` prints; each field's name ends in its unit.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct EnvelopeReport {
    /// The scenario's name.
    pub scenario: String,
    /// The soil's name.
    pub soil: String,
    /// Its specific energy, kWh/m³.
    pub specific_energy_kwh_per_m3: f64,
    /// The tool's diameter, m.
    pub tool_diameter_m: f64,
    /// Which rig.
    pub rig: &'static str,
    /// One per thrust and length, thrust by thrust.
    pub cases: Vec<EnvelopeCase>,
    /// The scenario's warnings.
    pub warnings: Vec<Warning>,
}

/// The envelopes of a scenario: the report and the model's envelopes its figure draws.
#[derive(Debug, Clone)]
pub struct EnvelopeStudy {
    /// What `edrill envelope --json` prints.
    pub report: EnvelopeReport,
    /// One per thrust and length, thrust by thrust.
    pub envelopes: Vec<OperatingEnvelope>,
    /// The thrusts, N.
    pub thrusts: Vec<f64>,
    /// Whether the thrusts are set (the paper's law) rather than the bit-rock law's.
    pub set_thrust: bool,
}

/// Quantities as an option gives them (`"20 kN"`), none negative.
fn quantities(texts: &[String], dim: Dimension, example: &str, what: &str) -> Result<Vec<f64>> {
    texts
        .iter()
        .map(|t| {
            let v = parse_as(t.trim(), dim, example)
                .map_err(|e| Error::invalid(format!("--{what} {t:?}"), e.to_string()))?;
            if v < 0.0 {
                return Err(Error::invalid(
                    format!("--{what} {t:?}"),
                    "must not be negative",
                ));
            }
            Ok(v)
        })
        .collect()
}

impl Study {
    /// The scenario's envelopes for `thrust` and `length` (quantities as text, `"20 kN"`;
    /// empty: the scenario's `[envelope]`), telling `progress` the share done.
    pub fn envelope(
        &self,
        thrust: &[String],
        length: &[String],
        progress: &mut dyn Progress,
    ) -> Result<EnvelopeStudy> {
        let s = &self.scenario;
        let power = s.power.as_ref().ok_or_else(|| {
            Error::missing(
                &s.name,
                "the scenario has no [tool] section; the envelope needs a tool, a soil and a \
                 pump (see `edrill example reference`)",
            )
        })?;
        let set_thrust = power.law.uses_set_thrust();
        let thrusts = if thrust.is_empty() {
            power.envelope.thrusts.clone()
        } else if !set_thrust {
            return Err(Error::invalid(
                "--thrust",
                "the scenario's bit-rock law ([cutting] law = \"bit_rock\") sets the thrust at \
                 each point from the depth of cut",
            ));
        } else {
            quantities(thrust, Dimension::FORCE, "20 kN", "thrust")?
        };
        let lengths = if length.is_empty() {
            power.envelope.lengths.clone()
        } else {
            quantities(length, Dimension::LENGTH, "200 m", "length")?
        };
        let envelopes: Vec<OperatingEnvelope> = s
            .envelopes_observed(Some(&thrusts), Some(&lengths), &mut |f| progress.advance(f))
            .ok_or_else(|| Error::missing(&s.name, "the scenario has no [tool] section"))??;
        let cases = envelopes
            .iter()
            .map(|e| EnvelopeCase {
                thrust_n: set_thrust.then_some(e.thrust),
                string_length_m: e.string_length,
                feasible_points: e.feasible_count(),
                grid_points: e.status.len(),
                best_advance_m_per_min: e.best.map(|b| b.loads.advance * 60.0),
                best_rotary_rpm: e.best.map(|b| to_rpm(b.loads.rotary_speed)),
                binding_constraint: e.best.map(|b| b.binding),
                best_rotary_range_rpm: e
                    .best
                    .map(|b| (to_rpm(b.rotary_range.0), to_rpm(b.rotary_range.1))),
                best: e.best.map(|b| b.loads),
            })
            .collect();
        let report = EnvelopeReport {
            scenario: s.name.clone(),
            soil: power.soil.name.clone(),
            specific_energy_kwh_per_m3: power.soil.specific_energy / 3.6e6,
            tool_diameter_m: power.tool.face.diameter(),
            rig: "rotary, mast and pump drives of the scenario",
            cases,
            warnings: self.warnings.clone(),
        };
        Ok(EnvelopeStudy {
            report,
            envelopes,
            thrusts,
            set_thrust,
        })
    }
}
