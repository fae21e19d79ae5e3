//! `track`: the tracked undercarriage's sizing answers (gradeability, top speed, whether the
//! motors suffice, the transit) and one simulated manoeuvre ([`edrill::tracks`]).

use crate::{Result, Study};
use edrill::tracks::sizing::{Assessment, SlopeLimit, Transit, assess, transit};
use edrill::tracks::vehicle::TOP_SPEED_SPEC;
use edrill::tracks::{Manoeuvre, Simulation, SimulationOptions, simulate};
use edrill_scenario::tracks::TracksSpec;
use serde::Serialize;

/// What `edrill track --json` prints; each field's name ends in its unit.
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TrackReport {
    /// The scenario's name.
    pub scenario: String,
    /// The rig's mass on its tracks, t.
    pub vehicle_mass_t: f64,
    /// The terrain's name.
    pub soil: String,
    /// Where the terrain's values come from.
    pub soil_source: &'static str,
    /// The manoeuvre simulated.
    pub manoeuvre: String,
    /// Steepest slope the rig climbs, %.
    pub max_slope_percent: f64,
    /// What limits it.
    pub slope_limited_by: SlopeLimit,
    /// The soil's limit, % (`null`: no limit below the vertical).
    pub soil_limit_percent: Option<f64>,
    /// The motors' limit, %.
    pub motor_limit_percent: Option<f64>,
    /// Standing (tipping) limit, %.
    pub standing_limit_percent: Option<f64>,
    /// Top speed on the flat, km/h.
    pub top_speed_km_h: f64,
    /// The motors climb the 30 % of the specification.
    pub motors_climb_30_percent: bool,
    /// The motors reach the 5 km/h of the specification.
    pub motors_reach_5_km_h: bool,
    /// Motor torque needed for 30 %, N·m.
    pub motor_torque_needed_for_30_percent_nm: f64,
    /// Motor torque installed, N·m.
    pub motor_torque_installed_nm: f64,
    /// The motors pivot the rig.
    pub motors_pivot: bool,
    /// Motor torque needed to pivot, N·m.
    pub motor_torque_needed_for_pivot_nm: f64,
    /// The manoeuvre's peak power, kW.
    pub peak_power_kw: f64,
    /// Its mean power, kW.
    pub mean_power_kw: f64,
    /// Energy drawn, kWh.
    pub energy_kwh: f64,
    /// Energy regenerated, kWh.
    pub energy_regenerated_kwh: f64,
    /// How long it lasts, s.
    pub duration_s: f64,
    /// The rig rolled back.
    pub rolled_back: bool,
    /// The rig went faster than the motors' top speed.
    pub overspeed: bool,
    /// Distance travelled, m.
    pub distance_m: f64,
    /// Speed at the end, km/h.
    pub final_speed_km_h: f64,
    /// Share of the time at the motors' torque limit.
    pub torque_limited_fraction: f64,
    /// The transit's distance, m.
    pub transit_distance_m: f64,
    /// The transit's slope, %.
    pub transit_slope_percent: f64,
    /// The transit, when the rig can do it.
    pub transit: Option<Transit>,
    /// Why it cannot.
    pub transit_refused: Option<String>,
}

/// The undercarriage studied: its description, the manoeuvre, the simulation and the report.
#[derive(Debug, Clone)]
pub struct TrackStudy {
    /// The scenario's `[tracks]` (Table II's rig on dry sand without one).
    pub spec: TracksSpec,
    /// The manoeuvre simulated.
    pub manoeuvre: Manoeuvre,
    /// Its time series.
    pub simulation: Simulation,
    /// What `edrill track --json` prints.
    pub report: TrackReport,
}

impl Study {
    /// The undercarriage's sizing answers and the `manoeuvre` (the scenario's when `None`).
    pub fn track(&self, manoeuvre: Option<&str>) -> Result<TrackStudy> {
        let s = &self.scenario;
        let spec = s.tracks.clone().unwrap_or_default();
        let manoeuvre = spec.manoeuvre(manoeuvre)?;
        let assessment: Assessment = assess(&spec.vehicle, &spec.soil)?;
        let sim = simulate(
            &spec.vehicle,
            &spec.soil,
            &manoeuvre,
            &SimulationOptions::default(),
        )?;
        let (transit_result, transit_refused) = match transit(
            &spec.vehicle,
            &spec.soil,
            spec.climb_slope(),
            spec.transit_distance,
            TOP_SPEED_SPEC,
        ) {
            Ok(t) => (Some(t), None),
            Err(e) => (None, Some(e.to_string())),
        };
        let g = assessment.gradeability;
        let report = TrackReport {
            scenario: s.name.clone(),
            vehicle_mass_t: spec.vehicle.mass / 1e3,
            soil: spec.soil.name.clone(),
            soil_source: spec.soil.source,
            manoeuvre: manoeuvre.name.clone(),
            max_slope_percent: g.max_slope_percent,
            slope_limited_by: g.limit,
            soil_limit_percent: g.soil_limit_percent,
            motor_limit_percent: g.motor_limit_percent,
            standing_limit_percent: g.standing_limit_percent,
            top_speed_km_h: assessment.top_speed * 3.6,
            motors_climb_30_percent: assessment.climbs_max_slope,
            motors_reach_5_km_h: assessment.reaches_top_speed,
            motor_torque_needed_for_30_percent_nm: assessment.torque_needed_for_max_slope,
            motor_torque_installed_nm: assessment.torque_installed,
            motors_pivot: assessment.pivots,
            motor_torque_needed_for_pivot_nm: assessment.torque_needed_for_pivot,
            peak_power_kw: sim.peak_power / 1e3,
            mean_power_kw: sim.mean_power / 1e3,
            energy_kwh: sim.energy_drawn / 3.6e6,
            energy_regenerated_kwh: sim.energy_regenerated / 3.6e6,
            duration_s: sim.duration,
            rolled_back: sim.rolled_back,
            overspeed: sim.overspeed,
            distance_m: sim.distance,
            final_speed_km_h: sim.final_sample.speed * 3.6,
            torque_limited_fraction: sim.torque_limited_fraction,
            transit_distance_m: spec.transit_distance,
            transit_slope_percent: edrill::tracks::contact::angle_to_grade(spec.climb_slope()),
            transit: transit_result,
            transit_refused,
        };
        Ok(TrackStudy {
            spec,
            manoeuvre,
            simulation: sim,
            report,
        })
    }
}
