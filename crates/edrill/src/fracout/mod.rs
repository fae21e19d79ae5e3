//! Hydrofracture (frac-out) of the drilling fluid along the bore: the Delft cavity-expansion
//! limit pressure of the soil against the annular pressure of each phase.
//!
//! # Limit pressure (Luger & Hergarden 1988, as applied by Bennett & Wallin 2008, *Step by step
//! evaluation of hydrofracture risks for HDD projects*, ASCE Pipelines 2008; REFERENCES.md)
//! With σ'₀ the effective vertical stress and u the pore pressure at the bore, R_o the hole's
//! radius and R_p,max the largest plastic radius allowed:
//! ```text
//! drained (c, φ > 0):  P_max = u + (P'_f + c·cot φ)·[(R_o/R_p,max)² + Q]^(−sin φ/(1 + sin φ)) − c·cot φ
//!                      P'_f = σ'₀(1 + sin φ) + c·cos φ,   Q = (σ'₀ sin φ + c cos φ)/G
//! undrained (φ = 0):   P_max = σ₀ + c_u·[1 − ln((R_o/R_p,max)² + c_u/G)]
//! ```
//! σ₀ = σ'₀ + u the total stress around the cavity. The method takes the ground's stress as
//! isotropic, σ'₀ = σ'_v; a layer's `K₀` (`σ'_h = K₀·σ'_v`, 1 by default, the method as
//! published) gives the mean of the stresses in the plane across the bore instead,
//! `σ'₀ = σ'_v·(1 + K₀)/2` ([`in_plane_stress`]): a normally consolidated sand (Jaky's
//! `K₀ ≈ 1 − sin φ`, 0.47 at 32°) holds less, an overconsolidated clay (K₀ > 1) more.
//! The undrained form is the drained one's limit as
//! φ → 0 (expand `X^(−sin φ/(1+sin φ)) = 1 − sin φ·ln X + O(φ²)` against `c·cot φ ~ c/φ`; the
//! tests check it numerically). R_p,max is 2/3 of the cover in cohesive (undrained) layers and
//! 1/2 in granular (drained) ones, as the issue and Bennett & Wallin use. Stresses: σ_v the
//! sum of the layers' unit weights over the cover (plus a water column where the groundwater
//! stands above the ground), `u = γ_w·(z − z_w)` below the water table, zero above.
//!
//! # What the forms are checked against
//! - each other: the undrained form is the drained one's limit as φ → 0;
//! - the classical limit pressures of a cylindrical cavity in an infinite medium, which the
//!   Delft forms reach as R_p,max → ∞ (the cavity free to yield without bound): undrained,
//!   `σ₀ + c_u·(1 + ln(G/c_u))` (Gibson & Anderson 1961, the pressuremeter's limit pressure);
//!   drained, `u + (σ'₀ + c·cot φ)·F'_q − c·cot φ` with `F'_q = (1 + sin φ)·(I_r·sec φ)^(sin φ/(1 + sin φ))`
//!   and the rigidity index `I_r = G/(c + σ'₀·tan φ)` (Vesić 1972, J. Soil Mech. Found. Div.
//!   ASCE 98(SM3), cylindrical cavity, no volume change; `F'_c = (F'_q − 1)·cot φ`). Both were
//!   recalled, not read from the papers here.
//!
//! Bennett & Wallin's (2008) worked examples were **not** found: the paper is indexed
//! publicly (ASCE Pipelines 2008) but only its abstract could be read, and no other published
//! Delft example with its numbers (inputs and result) was found, so no published example is
//! tested. Note that one source states the R_p,max factors the other way round (1/2 of the
//! cover in clay, 2/3 in sand: Goerz et al., *A new perspective in hydro fracture evaluation*,
//! NASTT No-Dig 2019, abstract); the factors here are REFERENCES.md's and the issue's, unchecked.
//!
//! # Where it does not apply
//! Where the plastic radius could not exceed the hole's (`R_p,max ≤ R_o`, near the entry and
//! the exit) the method says nothing: those stations have no limit pressure (`None`).
//!
//! # A job's check
//! [`job_phases`] gives the check's stations and each phase's annular pressures from a job:
//! stations about every bore step along a plan's profile ([`stations_from_plan`]; the cover is
//! the depth below the ground), and for the pilot bore, each ream and the pullback its flow
//! ([`crate::mission::Pass::flow`]) through the holes of [`crate::mission::returns`] (the job's
//! pump pressure uses the same holes), the annular pressure by
//! [`crate::hydraulics::return_path::annular_profile`] with the tool at `positions` places.
//! Phases are named `pilot 80 mm`, `ream 1 200 mm`, …, `pullback`.
//!
//! The returns carry the cut ground: the soil the tool excavates (`Q_c = A_cut·v`, the bit's
//! face in the pilot, the ring between this hole and the one before in a ream or pullback) mixed
//! with the pump's flow `Q`, without slip, weighs
//! `ρ_r = (ρ_f·Q + ρ_s·Q_c)/(Q + Q_c)`, `ρ_s` the bulk density of the layer at the bore's
//! deepest cover (its unit weight over g). At `Q = 4·Q_c` in a 2 000 kg/m³ clay, a 1 100 kg/m³
//! mud returns at 1 280 kg/m³. The annular pressure (its static head and its friction) is the
//! returns'; their rheology is the mud's.
//!
//! # Failing zones and end zones
//! Stations in a phase whose factor is below the required one, side by side, make a failing
//! zone ([`FailingZone`]), with its likely causes ([`FracCause`], edrill's own reading, not a
//! standard's): a narrow annulus (the hole under [`NARROW_ANNULUS_RATIO`] × what is in it), a
//! shallow cover (under [`SHALLOW_COVER_SHARE`] of the crossing's deepest), else the returns'
//! pressure itself. Near the entry and the exit the cover goes to nil and every bore fails;
//! practice contains the returns at the pit there instead, so the user may set end zones
//! ([`EndZones`], measured length from each end) where the check is shown but not applied.
//!
//! Left out: cuttings that settle (a cuttings bed) or slip behind the flow, their effect on the
//! rheology, the cuttings' layer by layer along the bore, the tensile-strength (rock) model,
//! layered plastic zones (the layer at the bore's
//! depth is used for the whole zone), drained/undrained choice by loading rate, pore pressure
//! build-up in the cavity.

use crate::Error;
use crate::bore::plan::Plan;
use crate::hydraulics::Fluid;
use crate::hydraulics::return_path::{PhaseReturns, annular_profile};
use crate::mission::Phase;
use crate::mission::returns::pass_holes;
use crate::mission::state::PhaseKind;
use crate::units::GRAVITY;

/// Unit weight of water γ_w, N/m³.
pub const WATER_UNIT_WEIGHT: f64 = 1000.0 * GRAVITY;

/// How a layer is analysed.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Strength {
    /// Cohesive, undrained: strength c_u, Pa.
    Undrained {
        /// Undrained shear strength c_u, Pa.
        undrained_strength: f64,
    },
    /// Granular or c-φ, drained: cohesion c (Pa, may be 0) and friction angle φ (rad, > 0).
    Drained {
        /// Cohesion c, Pa (may be 0).
        cohesion: f64,
        /// Friction angle φ, rad (> 0).
        friction_angle: f64,
    },
}

/// One soil layer, from its top down to the next layer's top.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SoilLayer {
    /// Name of the layer (for output only).
    pub name: String,
    /// Depth of its top below the ground, m (the first layer's is 0).
    pub top_depth: f64,
    /// Total unit weight γ, N/m³.
    pub unit_weight: f64,
    /// Shear strength: undrained (c_u) or drained (c, φ); selects the Delft formula.
    pub strength: Strength,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Coefficient of earth pressure at rest `K₀ = σ'_h/σ'_v` (1: the isotropic stress the
    /// Delft method assumes).
    pub k0: f64,
}

/// The soil along the bore.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SoilProfile {
    /// Layers from the ground down, tops increasing (the first at 0 m).
    pub layers: Vec<SoilLayer>,
    /// Depth of the groundwater table below the ground, m (negative: standing water above it).
    pub groundwater_depth: f64,
}

fn check(
    ok: bool,
    index: usize,
    what: &'static str,
    expected: &'static str,
    value: f64,
) -> Result<(), Error> {
    if ok {
        Ok(())
    } else {
        Err(Error::invalid(
            format!("layer {index}: {what}"),
            format!("be {expected}"),
            value,
        ))
    }
}

impl SoilProfile {
    /// Checks the layers (at least one, the first at 0 m, tops increasing, properties in range).
    pub fn validate(&self) -> Result<(), Error> {
        if self.layers.is_empty() {
            return Err(Error::NoLayers);
        }
        if !self.groundwater_depth.is_finite() {
            return Err(Error::invalid(
                "groundwater depth",
                "be finite",
                self.groundwater_depth,
            ));
        }
        for (index, l) in self.layers.iter().enumerate() {
            if index == 0 && l.top_depth != 0.0 {
                return Err(Error::FirstLayerTop {
                    index,
                    value: l.top_depth,
                });
            }
            if index > 0 && !(l.top_depth > self.layers[index - 1].top_depth) {
                return Err(Error::LayerNotIncreasing {
                    index,
                    value: l.top_depth,
                    previous: self.layers[index - 1].top_depth,
                });
            }
            let pos = |v: f64| v > 0.0 && v.is_finite();
            check(
                pos(l.unit_weight),
                index,
                "unit weight",
                "positive",
                l.unit_weight,
            )?;
            check(
                pos(l.shear_modulus),
                index,
                "shear modulus",
                "positive",
                l.shear_modulus,
            )?;
            check(pos(l.k0), index, "K₀", "positive", l.k0)?;
            match l.strength {
                Strength::Undrained { undrained_strength } => check(
                    pos(undrained_strength),
                    index,
                    "undrained strength",
                    "positive",
                    undrained_strength,
                )?,
                Strength::Drained {
                    cohesion,
                    friction_angle,
                } => {
                    check(
                        cohesion >= 0.0 && cohesion.is_finite(),
                        index,
                        "cohesion",
                        "zero or positive",
                        cohesion,
                    )?;
                    check(
                        friction_angle > 0.0 && friction_angle < std::f64::consts::FRAC_PI_2,
                        index,
                        "friction angle (rad)",
                        "in (0°, 90°)",
                        friction_angle,
                    )?;
                }
            }
        }
        Ok(())
    }

    /// The layer at `depth` below the ground.
    pub fn layer_at(&self, depth: f64) -> &SoilLayer {
        let i = self.layers.partition_point(|l| l.top_depth <= depth).max(1) - 1;
        &self.layers[i]
    }

    /// (total vertical stress σ₀, pore pressure u) at `depth` below the ground, Pa.
    pub fn stresses(&self, depth: f64) -> (f64, f64) {
        let mut sigma = 0.0;
        for (i, l) in self.layers.iter().enumerate() {
            let bottom = self
                .layers
                .get(i + 1)
                .map_or(f64::INFINITY, |n| n.top_depth);
            let thickness = (depth.min(bottom) - l.top_depth).max(0.0);
            sigma += l.unit_weight * thickness;
        }
        let water_above = (-self.groundwater_depth).max(0.0);
        sigma += WATER_UNIT_WEIGHT * water_above;
        let u = WATER_UNIT_WEIGHT * (depth - self.groundwater_depth).max(0.0);
        (sigma, u)
    }
}

/// The Delft limit pressure of `layer` with total stress σ₀ and pore pressure u (Pa), hole
/// radius `cavity_radius` and plastic radius `plastic_radius` (m), Pa. The formulas of the module
/// doc.
pub fn limit_pressure(
    strength: Strength,
    shear_modulus: f64,
    total_stress: f64,
    pore_pressure: f64,
    cavity_radius: f64,
    plastic_radius: f64,
) -> f64 {
    let ratio = (cavity_radius / plastic_radius).powi(2);
    match strength {
        Strength::Undrained {
            undrained_strength: cu,
        } => total_stress + cu * (1.0 - (ratio + cu / shear_modulus).ln()),
        Strength::Drained {
            cohesion: c,
            friction_angle: phi,
        } => {
            let (s, co) = phi.sin_cos();
            let effective = total_stress - pore_pressure;
            let c_cot = c * co / s;
            let pf = effective * (1.0 + s) + c * co;
            let q = (effective * s + c * co) / shear_modulus;
            pore_pressure + (pf + c_cot) * (ratio + q).powf(-s / (1.0 + s)) - c_cot
        }
    }
}

/// The total stress around a horizontal bore's cavity, Pa: the mean of the vertical and the
/// horizontal stresses in the plane across the bore, `u + σ'_v·(1 + K₀)/2` (σ'_v = σ_v − u).
pub fn in_plane_stress(vertical: f64, pore_pressure: f64, k0: f64) -> f64 {
    pore_pressure + (vertical - pore_pressure) * (1.0 + k0) / 2.0
}

/// R_p,max over the cover: 2/3 in cohesive (undrained) soil, 1/2 in granular (drained).
pub fn plastic_radius_ratio(strength: Strength) -> f64 {
    match strength {
        Strength::Undrained { .. } => 2.0 / 3.0,
        Strength::Drained { .. } => 0.5,
    }
}

/// Where the check is shown but not applied: measured lengths from the entry and from the exit
/// (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct EndZones {
    /// From the entry, m.
    pub entry_m: f64,
    /// From the exit (the last station), m.
    pub exit_m: f64,
}

impl EndZones {
    /// The check applies everywhere.
    pub const NONE: EndZones = EndZones {
        entry_m: 0.0,
        exit_m: 0.0,
    };
}

/// A hole under this many times the diameter of what is in it (rods, pipe) is read as a narrow
/// annulus.
pub const NARROW_ANNULUS_RATIO: f64 = 1.5;

/// A zone whose cover falls under this share of the crossing's deepest cover is read as
/// shallow.
pub const SHALLOW_COVER_SHARE: f64 = 0.5;

/// A likely cause of a failing zone (module doc).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FracCause {
    /// The hole is narrow around what is in it: the returns' friction is high.
    NarrowAnnulus {
        /// Diameter of the hole, mm.
        hole_mm: f64,
        /// Diameter of what is in it (rods or pipe), mm.
        inner_mm: f64,
    },
    /// The cover is shallow: the soil above holds little.
    ShallowCover {
        /// Lowest cover in the zone, m.
        min_cover_m: f64,
        /// Deepest cover of the crossing, m.
        deepest_cover_m: f64,
    },
    /// Neither: the returns' pressure itself (flow, mud, length to the outlet).
    Returns,
}

impl std::fmt::Display for FracCause {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match *self {
            FracCause::NarrowAnnulus { hole_mm, inner_mm } => write!(
                f,
                "a narrow annulus: the {hole_mm:.0} mm hole leaves {:.1} mm around the {inner_mm:.0} mm \
                 in it (a larger bit or reamer lowers the returns' pressure)",
                0.5 * (hole_mm - inner_mm)
            ),
            FracCause::ShallowCover {
                min_cover_m,
                deepest_cover_m,
            } => write!(
                f,
                "shallow cover: {min_cover_m:.1} m against {deepest_cover_m:.1} m at the deepest \
                 (deepen the profile there, or contain the returns at the pit and set an end zone)"
            ),
            FracCause::Returns => write!(
                f,
                "the returns' pressure: lower the flow or the mud's yield point, or open the hole"
            ),
        }
    }
}

/// Side-by-side stations of a phase below the required factor.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct FailingZone {
    /// Name of the phase.
    pub phase: String,
    /// Measured length of its first station, m.
    pub from_s_m: f64,
    /// Measured length of its last station, m.
    pub to_s_m: f64,
    /// Its lowest factor.
    pub min_safety_factor: f64,
    /// Measured length of the lowest factor, m.
    pub at_s_m: f64,
    /// Cover there, m.
    pub depth_m: f64,
    /// Annular pressure there, Pa.
    pub annular_pressure_pa: f64,
    /// Limit pressure there, Pa.
    pub allowable_pressure_pa: f64,
    /// Its likely causes, most specific first.
    pub causes: Vec<FracCause>,
}

/// A station of the check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FracStation {
    /// Measured length, m.
    pub s: f64,
    /// Cover: depth of the bore below the ground, m.
    pub cover: f64,
}

/// One phase's annular pressures at the stations.
#[derive(Debug, Clone, PartialEq)]
pub struct PhasePressures {
    /// Name of the phase (e.g. "pilot", "reaming").
    pub name: String,
    /// Radius of the hole in this phase, m.
    pub hole_radius: f64,
    /// Diameter of what is in the hole behind the tool (the rods, or the pipe in the
    /// pullback), m.
    pub inner_diameter: f64,
    /// Annular pressure at each station, Pa (gauge).
    pub annular: Vec<f64>,
    /// Density of the returns, the mud with the cut ground, kg/m³.
    pub returns_density: f64,
}

/// One row of the result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct FracRow {
    /// Name of the phase.
    pub phase: String,
    /// Measured length of the station from the entry, m.
    pub s_m: f64,
    /// Cover, m.
    pub depth_m: f64,
    /// Delft limit pressure, Pa (`None` where the method does not apply).
    pub allowable_pressure_pa: Option<f64>,
    /// Annular pressure of the phase at the station, Pa (gauge).
    pub annular_pressure_pa: f64,
    /// `allowable/annular` (`None` where either is missing or the annular pressure is below
    /// [`NIL_ANNULAR_PRESSURE`]).
    pub safety_factor: Option<f64>,
    /// In an end zone: shown, not applied.
    pub in_end_zone: bool,
}

/// A phase's lowest factor.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PhaseSummary {
    /// Name of the phase.
    pub phase: String,
    /// Lowest safety factor over the phase's stations outside the end zones (`None` where no
    /// station has one).
    pub min_safety_factor: Option<f64>,
    /// Measured length where it occurs, m.
    pub at_s_m: Option<f64>,
    /// Below the required factor.
    pub below_required: bool,
    /// Density of the returns, the mud with the cut ground, kg/m³.
    pub returns_density_kg_m3: f64,
    /// Why the phase has no factor where that is not the method's reach: `"no annular
    /// pressure"` when nothing flows (every station below [`NIL_ANNULAR_PRESSURE`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<&'static str>,
}

/// An annular pressure below this is taken as none (nothing flows), Pa: a factor of safety
/// against it would only measure rounding.
pub const NIL_ANNULAR_PRESSURE: f64 = 1.0;

/// The frac-out check.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct FracOut {
    /// Safety factor the check requires (allowable/annular).
    pub required_safety_factor: f64,
    /// Where the check is shown but not applied.
    pub end_zones: EndZones,
    /// Lowest safety factor over all phases and stations outside the end zones.
    pub min_safety_factor: Option<f64>,
    /// Measured length where it occurs, m.
    pub min_at_s_m: Option<f64>,
    /// Phase where it occurs.
    pub min_phase: Option<String>,
    /// Each phase's lowest factor.
    pub phases: Vec<PhaseSummary>,
    /// The zones below the required factor, phase by phase.
    pub failing_zones: Vec<FailingZone>,
    /// Every station of every phase.
    pub stations: Vec<FracRow>,
}

impl FracOut {
    /// Whether every phase reaches the required factor outside the end zones.
    pub fn passes(&self) -> bool {
        self.failing_zones.is_empty()
    }
}

/// The check at every station and phase, applied outside `end_zones`.
pub fn frac_out(
    soil: &SoilProfile,
    stations: &[FracStation],
    phases: &[PhasePressures],
    required_safety_factor: f64,
    end_zones: EndZones,
) -> Result<FracOut, Error> {
    soil.validate()?;
    for (what, v) in [
        ("entry zone", end_zones.entry_m),
        ("exit zone", end_zones.exit_m),
    ] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(Error::invalid(what, "be zero or positive", v));
        }
    }
    let last_s = stations.last().map_or(0.0, |st| st.s);
    let first_s = stations.first().map_or(0.0, |st| st.s);
    if end_zones.entry_m + end_zones.exit_m >= last_s - first_s && end_zones != EndZones::NONE {
        return Err(Error::invalid(
            "entry and exit zones together",
            "be shorter than the bore",
            end_zones.entry_m + end_zones.exit_m,
        ));
    }
    let in_end_zone = |s: f64| s < end_zones.entry_m || s > last_s - end_zones.exit_m;
    let deepest_cover = stations.iter().map(|st| st.cover).fold(0.0, f64::max);
    let mut failing_zones = Vec::new();
    if !(required_safety_factor > 0.0 && required_safety_factor.is_finite()) {
        return Err(Error::invalid(
            "required safety factor",
            "be positive",
            required_safety_factor,
        ));
    }
    let mut rows = Vec::new();
    let mut summaries = Vec::new();
    for phase in phases {
        if phase.annular.len() != stations.len() {
            return Err(Error::PressureCount {
                phase: phase.name.clone(),
                got: phase.annular.len(),
                stations: stations.len(),
            });
        }
        if !(phase.hole_radius > 0.0 && phase.hole_radius.is_finite()) {
            return Err(Error::invalid(
                "hole radius",
                "be positive",
                phase.hole_radius,
            ));
        }
        if !(phase.inner_diameter >= 0.0 && phase.inner_diameter.is_finite()) {
            return Err(Error::invalid(
                "diameter in the hole",
                "be zero or positive",
                phase.inner_diameter,
            ));
        }
        let first_row = rows.len();
        let mut min: Option<(f64, f64)> = None;
        for (st, &p) in stations.iter().zip(&phase.annular) {
            let depth = st.cover;
            let allowable = (depth > 0.0).then(|| {
                let layer = soil.layer_at(depth);
                let rp = plastic_radius_ratio(layer.strength) * depth;
                (rp > phase.hole_radius).then(|| {
                    let (sigma, u) = soil.stresses(depth);
                    limit_pressure(
                        layer.strength,
                        layer.shear_modulus,
                        in_plane_stress(sigma, u, layer.k0),
                        u,
                        phase.hole_radius,
                        rp,
                    )
                })
            });
            let allowable = allowable.flatten();
            let factor = allowable
                .filter(|_| p >= NIL_ANNULAR_PRESSURE)
                .map(|a| a / p);
            let in_end_zone = in_end_zone(st.s);
            if let Some(f) = factor
                && !in_end_zone
                && min.is_none_or(|(m, _)| f < m)
            {
                min = Some((f, st.s));
            }
            rows.push(FracRow {
                phase: phase.name.clone(),
                s_m: st.s,
                depth_m: depth,
                allowable_pressure_pa: allowable,
                annular_pressure_pa: p,
                safety_factor: factor,
                in_end_zone,
            });
        }
        failing_zones.extend(zones_of(
            phase,
            &rows[first_row..],
            required_safety_factor,
            deepest_cover,
        ));
        summaries.push(PhaseSummary {
            phase: phase.name.clone(),
            min_safety_factor: min.map(|m| m.0),
            at_s_m: min.map(|m| m.1),
            below_required: min.is_some_and(|m| m.0 < required_safety_factor),
            returns_density_kg_m3: phase.returns_density,
            note: (phase.annular.iter().all(|&p| p < NIL_ANNULAR_PRESSURE))
                .then_some("no annular pressure"),
        });
    }
    let worst = summaries
        .iter()
        .filter_map(|p| p.min_safety_factor.map(|f| (f, p)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    Ok(FracOut {
        required_safety_factor,
        end_zones,
        min_safety_factor: worst.map(|w| w.0),
        min_at_s_m: worst.and_then(|w| w.1.at_s_m),
        min_phase: worst.map(|w| w.1.phase.clone()),
        phases: summaries,
        failing_zones,
        stations: rows,
    })
}

/// A phase's failing zones from its rows (module doc).
fn zones_of(
    phase: &PhasePressures,
    rows: &[FracRow],
    required: f64,
    deepest_cover: f64,
) -> Vec<FailingZone> {
    let fails = |r: &FracRow| !r.in_end_zone && r.safety_factor.is_some_and(|f| f < required);
    let mut zones = Vec::new();
    let mut i = 0;
    while i < rows.len() {
        if !fails(&rows[i]) {
            i += 1;
            continue;
        }
        let start = i;
        while i < rows.len() && fails(&rows[i]) {
            i += 1;
        }
        let zone = &rows[start..i];
        let worst = zone
            .iter()
            .min_by(|a, b| {
                a.safety_factor
                    .unwrap()
                    .total_cmp(&b.safety_factor.unwrap())
            })
            .unwrap();
        let hole = 2.0 * phase.hole_radius;
        let min_cover = zone.iter().map(|r| r.depth_m).fold(f64::INFINITY, f64::min);
        let mut causes = Vec::new();
        if hole < NARROW_ANNULUS_RATIO * phase.inner_diameter {
            causes.push(FracCause::NarrowAnnulus {
                hole_mm: hole * 1e3,
                inner_mm: phase.inner_diameter * 1e3,
            });
        }
        if min_cover < SHALLOW_COVER_SHARE * deepest_cover {
            causes.push(FracCause::ShallowCover {
                min_cover_m: min_cover,
                deepest_cover_m: deepest_cover,
            });
        }
        if causes.is_empty() {
            causes.push(FracCause::Returns);
        }
        zones.push(FailingZone {
            phase: phase.name.clone(),
            from_s_m: zone[0].s_m,
            to_s_m: zone[zone.len() - 1].s_m,
            min_safety_factor: worst.safety_factor.unwrap(),
            at_s_m: worst.s_m,
            depth_m: worst.depth_m,
            annular_pressure_pa: worst.annular_pressure_pa,
            allowable_pressure_pa: worst.allowable_pressure_pa.unwrap(),
            causes,
        });
    }
    zones
}

/// A station of a job's check: where it lies along the bore and how deep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoreStation {
    /// Measured length from the entry, m.
    pub s: f64,
    /// Depth below the entry, m (positive down).
    pub depth: f64,
    /// Cover: depth below the ground, m.
    pub cover: f64,
}

/// The check's stations along `plan`'s profile: its points at least `step` m apart (less
/// 1e-9 m), the first and the last always kept.
pub fn stations_from_plan(plan: &Plan, step: f64) -> Vec<BoreStation> {
    let mut kept: Vec<BoreStation> = Vec::new();
    let last = plan.profile.len().saturating_sub(1);
    for (i, p) in plan.profile.iter().enumerate() {
        if kept.last().is_none_or(|k| p.s_m - k.s >= step - 1e-9) || i == last {
            kept.push(BoreStation {
                s: p.s_m,
                depth: p.depth_m,
                cover: p.ground_elevation_m + p.depth_m,
            });
        }
    }
    kept
}

/// What the check of a job needs (SI).
#[derive(Debug, Clone, Copy)]
pub struct JobCheckInput<'a> {
    /// The job's phases: its drilling passes give the flows and the holes.
    pub phases: &'a [Phase],
    /// Outer diameter of the rods, m.
    pub rods_diameter: f64,
    /// Outer diameter of the product pipe behind the pullback's reamer, m; `None`: the pipe
    /// the pass pulls, else the rods.
    pub pullback_pipe_diameter: Option<f64>,
    /// The drilling fluid in the returns.
    pub fluid: Fluid,
    /// Tool positions sampled per ream (at least 2).
    pub positions: usize,
    /// Stations from the entry to the far end ([`stations_from_plan`]).
    pub stations: &'a [BoreStation],
    /// The ground the bore crosses: its layer at the deepest cover gives the cuttings' density.
    pub soil: &'a SoilProfile,
}

/// The returns' density, kg/m³: the pump's flow `q` of `fluid_density` with the cut ground's
/// `q_cut` of `cuttings_density`, mixed without slip.
pub fn returns_density(fluid_density: f64, q: f64, cuttings_density: f64, q_cut: f64) -> f64 {
    if q + q_cut > 0.0 {
        (fluid_density * q + cuttings_density * q_cut) / (q + q_cut)
    } else {
        fluid_density
    }
}

/// A job's check: its stations and every phase's annular pressures there.
#[derive(Debug, Clone, PartialEq)]
pub struct JobCheck {
    /// Stations of the check.
    pub stations: Vec<FracStation>,
    /// The annular pressures of the pilot bore, each ream and the pullback, in the job's order.
    pub phases: Vec<PhasePressures>,
    /// The returns of each of those phases (flow and holes), in the same order.
    pub returns: Vec<PhaseReturns>,
}

/// The stations and the phases' annular pressures of a job's check (module doc).
pub fn job_phases(input: &JobCheckInput) -> Result<JobCheck, Error> {
    let sz: Vec<(f64, f64)> = input.stations.iter().map(|p| (p.s, p.depth)).collect();
    let holes = pass_holes(input.phases, input.rods_diameter);
    let deepest = (input.stations.iter()).fold(0.0f64, |d, p| d.max(p.cover));
    let cuttings_density = input.soil.layer_at(deepest).unit_weight / GRAVITY;
    let mut phases = Vec::new();
    let mut returns = Vec::new();
    let mut reams = 0;
    for (phase, holes) in input.phases.iter().zip(holes) {
        let (Phase::Drilling(pass), Some(holes)) = (phase, holes) else {
            continue;
        };
        // A trip-in cuts nothing and circulates gently if at all: its pressures are not checked.
        if pass.kind == PhaseKind::TripIn {
            continue;
        }
        let flow = pass.flow()?;
        let d = pass.tool.diameter();
        let mut behind = holes.behind;
        let mut inner = holes.rods_diameter;
        let name = match pass.kind {
            PhaseKind::PilotBore => format!("pilot {:.0} mm", d * 1e3),
            PhaseKind::Reaming => {
                reams += 1;
                format!("ream {reams} {:.0} mm", d * 1e3)
            }
            _ => {
                let pipe = input
                    .pullback_pipe_diameter
                    .or(behind.map(|b| b.1))
                    .unwrap_or(input.rods_diameter);
                if pipe >= d {
                    return Err(Error::PipeDoesNotFit {
                        pipe_mm: pipe * 1e3,
                        hole_mm: d * 1e3,
                    });
                }
                behind = Some((d, pipe));
                inner = pipe;
                "pullback".to_string()
            }
        };
        let r = PhaseReturns {
            flow,
            rods_diameter: holes.rods_diameter,
            hole_to_rig: holes.hole_to_rig,
            behind,
            positions: input.positions,
        };
        let before = if pass.kind == PhaseKind::PilotBore {
            0.0
        } else {
            holes.hole_to_rig
        };
        let q_cut = std::f64::consts::PI / 4.0 * (d * d - before * before).max(0.0) * pass.advance;
        let laden = Fluid {
            density: returns_density(input.fluid.density, flow, cuttings_density, q_cut),
            ..input.fluid
        };
        let annular = annular_profile(&laden, &r, &sz).map_err(|e| e.context(name.clone()))?;
        phases.push(PhasePressures {
            name,
            hole_radius: 0.5 * d,
            inner_diameter: inner,
            annular,
            returns_density: laden.density,
        });
        returns.push(r);
    }
    Ok(JobCheck {
        stations: input
            .stations
            .iter()
            .map(|p| FracStation {
                s: p.s,
                cover: p.cover,
            })
            .collect(),
        phases,
        returns,
    })
}

#[cfg(test)]
mod tests;
