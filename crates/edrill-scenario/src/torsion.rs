//! The `[torsion]` section: the lumped torsional string, the tool, the friction law and the run
//! (`edrill torsion`). The string, fluid, bore, soil (specific energy), friction (μ, β, model) and
//! operation (advance, rotary speed, tool position; `kind = "pull"`) come from the rest of the
//! scenario.
//!
//! ```toml
//! [torsion]
//! elements = 5                  # n_d lumped elements, 1 to 200
//! reamer_diameter = "200 mm"    # the tool face: a reamer over the pilot hole
//! pilot_diameter = "80 mm"
//! tool_inertia = "0.3 kg m2"
//! damping_ratio = 0.05          # of the lowest mode, 0 to 10
//! efficiency = 0.35             # tool efficiency η
//! k_power = 0.01                # Teale split W_md/W_rd at the nominal point
//! law = "stribeck"              # coulomb | stribeck | karnopp | lugre
//! static_ratio = 1.25           # static/kinetic (stribeck, karnopp, lugre)
//! rotary_inertia = "10 kg m2"   # rotor and gearbox at the output
//! carriage_mass = "800 kg"
//! duration = "60 s"             # 0.01 s to 1 h
//! output_interval = "0.05 s"    # at most 10⁶ samples in the duration
//! axial_compliance = true       # each node also moves axially (n_d E A/L springs)
//! tool_mass = "60 kg"           # at the tool node of the axial chain
//! mud = true                    # Couette torque of a Bingham mud on the rotating string
//! mud_plastic_viscosity = "20 cP"
//! mud_yield_stress = "10 Pa"
//! soft_torque = false           # anti-stall (b): rotary PI tuned to absorb torsional waves
//! feed_back_off = false         # anti-stall (a): the mast backs off near the torque limit
//! feed_delay = "0 s"            # the rotary turns off bottom this long before the feed starts
//! ```
//! Every key is optional; the defaults are those of `edrill::torsion::ReamingCase::reference`.
//! The bounds and budgets are those of [`crate::limits`].

use crate::error::{ScenarioError, Source};
use crate::raw::*;
use crate::text::Sign;
use edrill::cutting::ToolFace;
use edrill::friction::laws::{Band, FrictionLaw};
use edrill::torsion::{BinghamMud, FeedBackOff, ReamingCase, StringDynamics};
use edrill::units::Dimension as D;
use toml::Spanned;

/// The validated `[torsion]` section, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct TorsionSpec {
    /// Lumped elements n_d.
    pub elements: usize,
    /// The reamer's face.
    pub face: ToolFace,
    /// kg·m².
    pub tool_inertia: f64,
    /// Damping ratio of the lowest torsional mode.
    pub damping_ratio: f64,
    /// The tool's efficiency η_tool.
    pub efficiency: f64,
    /// Teale split W_md/W_rd at the commanded point.
    pub k_power: f64,
    /// The wall's friction law.
    pub law: FrictionLaw,
    /// kg·m².
    pub rotary_inertia: f64,
    /// kg.
    pub carriage_mass: f64,
    /// s.
    pub duration: f64,
    /// s.
    pub output_interval: f64,
    /// The string's axial springs on.
    pub axial_compliance: bool,
    /// kg.
    pub tool_mass: f64,
    /// The mud's rheology (its annulus is set from the rods and the tool); `None`: no mud.
    pub mud: Option<BinghamMud>,
    /// Soft-torque rotary control on.
    pub soft_torque: bool,
    /// The mast's anti-stall back-off, when on.
    pub feed_back_off: Option<FeedBackOff>,
    /// s.
    pub feed_delay: f64,
}

impl Default for TorsionSpec {
    fn default() -> Self {
        let case = ReamingCase::reference(5).expect("the paper case builds");
        let d = case.dynamics;
        Self {
            elements: d.elements,
            face: case.face,
            tool_inertia: d.tool_inertia,
            damping_ratio: d.damping_ratio,
            efficiency: case.efficiency,
            k_power: case.k_power,
            law: d.law,
            rotary_inertia: d.rotary_inertia,
            carriage_mass: d.carriage_mass,
            duration: case.duration,
            output_interval: case.output_interval,
            axial_compliance: d.axial_compliance,
            tool_mass: d.tool_mass,
            mud: d.mud,
            soft_torque: d.soft_torque,
            feed_back_off: d.feed_back_off,
            feed_delay: d.feed_delay,
        }
    }
}

type R<T> = Result<T, ScenarioError>;

/// Validates `[torsion]`; defaults when the section is absent.
pub(crate) fn resolve(src: &Source, raw: Option<&Spanned<RawTorsion>>) -> R<TorsionSpec> {
    let d = TorsionSpec::default();
    let Some(raw) = raw else { return Ok(d) };
    let t = raw.get_ref();
    let elements = match &t.elements {
        None => d.elements,
        Some(n) => {
            let v = *n.get_ref();
            if v < 1 {
                return Err(src.error(
                    n.span(),
                    "torsion.elements",
                    format!("{v}: the number of elements n_d must be at least 1"),
                ));
            }
            v as usize
        }
    };
    let (d_reamer, d_pilot) = match d.face {
        ToolFace::Reamer {
            diameter,
            pilot_diameter,
        } => (diameter, pilot_diameter),
        ToolFace::Pilot { diameter } => (diameter, 0.0),
    };
    let reamer = src.quantity_or(
        &t.reamer_diameter,
        "torsion.reamer_diameter",
        D::LENGTH,
        "200 mm",
        Sign::Positive,
        d_reamer,
    )?;
    let pilot = src.quantity_or(
        &t.pilot_diameter,
        "torsion.pilot_diameter",
        D::LENGTH,
        "80 mm",
        Sign::NonNegative,
        d_pilot,
    )?;
    let face = if pilot > 0.0 {
        if pilot >= reamer {
            let span = t
                .pilot_diameter
                .as_ref()
                .or(t.reamer_diameter.as_ref())
                .map_or(raw.span(), |q| q.span());
            return Err(src.error(
                span,
                "torsion.pilot_diameter",
                format!(
                    "the pilot hole ({:.0} mm) must be smaller than the reamer ({:.0} mm)",
                    pilot * 1e3,
                    reamer * 1e3
                ),
            ));
        }
        ToolFace::Reamer {
            diameter: reamer,
            pilot_diameter: pilot,
        }
    } else {
        ToolFace::Pilot { diameter: reamer }
    };
    let tool_inertia = src.quantity_or(
        &t.tool_inertia,
        "torsion.tool_inertia",
        D::INERTIA,
        "0.3 kg m2",
        Sign::NonNegative,
        d.tool_inertia,
    )?;
    let damping_ratio = src.number_where(
        &t.damping_ratio,
        "torsion.damping_ratio",
        |v| v >= 0.0,
        "must not be negative (damping ratio of the lowest mode)",
        d.damping_ratio,
    )?;
    let efficiency = src.number_where(
        &t.efficiency,
        "torsion.efficiency",
        |v| v > 0.0 && v <= 1.0,
        "must lie in (0, 1]",
        d.efficiency,
    )?;
    let k_power = src.number_where(
        &t.k_power,
        "torsion.k_power",
        |v| v >= 0.0,
        "must not be negative",
        d.k_power,
    )?;
    let static_ratio = src.number_where(
        &t.static_ratio,
        "torsion.static_ratio",
        |v| v >= 1.0,
        "must be at least 1 (static ≥ kinetic)",
        d.law.static_ratio(),
    )?;
    let law = match &t.law {
        None => match d.law {
            FrictionLaw::Stribeck {
                stribeck_speed,
                band_speed,
                viscous,
                ..
            } => FrictionLaw::Stribeck {
                static_ratio,
                stribeck_speed,
                band_speed,
                viscous,
            },
            other => other,
        },
        Some(name) => match src.choice(
            name,
            "torsion.law",
            &["coulomb", "stribeck", "karnopp", "lugre"],
        )? {
            "coulomb" => FrictionLaw::Coulomb {
                band: Band::Tanh,
                band_speed: 1e-3,
            },
            "stribeck" => FrictionLaw::Stribeck {
                static_ratio,
                stribeck_speed: 0.05,
                band_speed: 1e-3,
                viscous: 0.0,
            },
            "karnopp" => FrictionLaw::Karnopp {
                static_ratio,
                band_speed: 1e-3,
                relaxation_time: 1e-3,
            },
            _ => FrictionLaw::LuGre {
                static_ratio,
                stribeck_speed: 0.05,
                bristle_deflection: 1e-3,
                bristle_damping_time: 1e-3,
                viscous: 0.0,
            },
        },
    };
    let rotary_inertia = src.quantity_or(
        &t.rotary_inertia,
        "torsion.rotary_inertia",
        D::INERTIA,
        "10 kg m2",
        Sign::Positive,
        d.rotary_inertia,
    )?;
    let carriage_mass = src.quantity_or(
        &t.carriage_mass,
        "torsion.carriage_mass",
        D::MASS,
        "800 kg",
        Sign::NonNegative,
        d.carriage_mass,
    )?;
    let duration = src.quantity_or(
        &t.duration,
        "torsion.duration",
        D::TIME,
        "60 s",
        Sign::Positive,
        d.duration,
    )?;
    let output_interval = src.quantity_or(
        &t.output_interval,
        "torsion.output_interval",
        D::TIME,
        "0.05 s",
        Sign::Positive,
        d.output_interval,
    )?;
    let tool_mass = src.quantity_or(
        &t.tool_mass,
        "torsion.tool_mass",
        D::MASS,
        "60 kg",
        Sign::NonNegative,
        d.tool_mass,
    )?;
    let base_mud = d.mud.unwrap_or(BinghamMud::bentonite(0.073, 0.08));
    let mud = if t.mud.unwrap_or(d.mud.is_some()) {
        Some(BinghamMud {
            plastic_viscosity: src.quantity_or(
                &t.mud_plastic_viscosity,
                "torsion.mud_plastic_viscosity",
                D::VISCOSITY,
                "20 cP",
                Sign::Positive,
                base_mud.plastic_viscosity,
            )?,
            yield_stress: src.quantity_or(
                &t.mud_yield_stress,
                "torsion.mud_yield_stress",
                D::PRESSURE,
                "10 Pa",
                Sign::NonNegative,
                base_mud.yield_stress,
            )?,
            ..base_mud
        })
    } else {
        None
    };
    Ok(TorsionSpec {
        elements,
        face,
        tool_inertia,
        damping_ratio,
        efficiency,
        k_power,
        law,
        rotary_inertia,
        carriage_mass,
        duration,
        output_interval,
        axial_compliance: t.axial_compliance.unwrap_or(d.axial_compliance),
        tool_mass,
        mud,
        soft_torque: t.soft_torque.unwrap_or(d.soft_torque),
        feed_back_off: match t.feed_back_off {
            Some(true) => Some(FeedBackOff::reference()),
            Some(false) => None,
            None => d.feed_back_off,
        },
        feed_delay: src.quantity_or(
            &t.feed_delay,
            "torsion.feed_delay",
            D::TIME,
            "10 s",
            Sign::NonNegative,
            d.feed_delay,
        )?,
    })
}

impl TorsionSpec {
    /// The string's lumping, inertias, damping and law, for `edrill torsion` and the job's
    /// dynamic string alike.
    pub fn dynamics(&self) -> StringDynamics {
        StringDynamics {
            elements: self.elements,
            tool_inertia: self.tool_inertia,
            damping_ratio: self.damping_ratio,
            law: self.law,
            rotary_inertia: self.rotary_inertia,
            carriage_mass: self.carriage_mass,
            axial_compliance: self.axial_compliance,
            tool_mass: self.tool_mass,
            mud: self.mud,
            soft_torque: self.soft_torque,
            feed_back_off: self.feed_back_off,
            feed_delay: self.feed_delay,
            ..StringDynamics::reference(self.elements)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{ScenarioError, example, parse_str};

    const REFERENCE: &str = include_str!("../../../scenarios/pilot.toml");

    fn refuse(section: &str) -> (ScenarioError, usize) {
        let text = format!("{REFERENCE}\n[torsion]\n{section}\n");
        let line = text.lines().count();
        let e = parse_str("job.toml", &text, None).expect_err("must be refused");
        (e, line)
    }

    #[test]
    fn examples_build_torsion_cases() {
        for name in ["reaming-200m", "blockage"] {
            let e = example(name).unwrap();
            let s = parse_str(e.name, e.text, None).unwrap();
            let case = s.torsion_case().unwrap();
            assert_eq!(case.dynamics.elements, 5);
            assert!(case.input().is_ok());
        }
        let b = parse_str("b", example("blockage").unwrap().text, None).unwrap();
        // 30 kWh/m³ and 0.6 m/min as in the paper's Figure 17.
        assert_eq!(b.torsion_case().unwrap().specific_energy, 30.0 * 3.6e6);
        assert!((b.operation.advance - 0.01).abs() < 1e-12);
    }

    #[test]
    fn zero_elements_and_negative_values_are_refused_where_written() {
        let (e, line) = refuse("elements = 0");
        assert_eq!(
            e.to_string(),
            format!(
                "job.toml:{line}:12: field `torsion.elements`: 0: the number of elements n_d \
                 must be at least 1"
            )
        );
        let (e, line) = refuse("damping_ratio = -0.1");
        assert_eq!(e.field, "torsion.damping_ratio");
        assert_eq!(e.line, line);
        assert!(e.message.contains("must not be negative"), "{e}");
        let (e, _) = refuse("tool_inertia = \"-1 kg m2\"");
        assert_eq!(e.field, "torsion.tool_inertia");
        assert!(e.message.contains("zero or positive"), "{e}");
        let (e, _) = refuse("rotary_inertia = \"-10 kg m2\"");
        assert_eq!(e.field, "torsion.rotary_inertia");
        let (e, _) = refuse("law = \"magic\"");
        assert_eq!(e.field, "torsion.law");
        let (e, _) = refuse("springs = 3");
        assert_eq!(e.field, "torsion.springs");
    }

    #[test]
    fn anti_stall_and_feed_options_reach_the_case() {
        let text = example("reaming-200m").unwrap().text.replacen(
            "[torsion]\n",
            "[torsion]\nsoft_torque = true\nfeed_back_off = true\naxial_compliance = false\n\
             mud_plastic_viscosity = \"30 cP\"\ntool_mass = \"100 kg\"\n",
            1,
        );
        let s = parse_str("r", &text, None).unwrap();
        let case = s.torsion_case().unwrap();
        assert!(case.dynamics.soft_torque && !case.dynamics.axial_compliance);
        assert!(case.dynamics.feed_back_off.is_some());
        assert!((case.dynamics.mud.unwrap().plastic_viscosity - 0.03).abs() < 1e-15);
        assert_eq!(case.dynamics.tool_mass, 100.0);
        // Off by default where the paper had none.
        let d = parse_str("d", example("reaming-200m").unwrap().text, None).unwrap();
        let d = d.torsion_case().unwrap();
        assert!(!d.dynamics.soft_torque && d.dynamics.feed_back_off.is_none());
        let (e, line) = refuse("mud_yield_stress = \"-1 Pa\"");
        assert_eq!(
            (e.field.as_str(), e.line),
            ("torsion.mud_yield_stress", line)
        );
        let (e, _) = refuse("soft_torque = 3");
        assert!(e.to_string().contains("soft_torque"), "{e}");
    }

    #[test]
    fn the_pilot_scenario_is_not_a_reaming_case() {
        let s = parse_str("pilot", REFERENCE, None).unwrap();
        assert!(
            s.torsion_case()
                .unwrap_err()
                .to_string()
                .contains("reaming")
        );
    }
}
