//! A drive assembled from the parts one buys: a motor, its inverter and a gear unit, derated
//! for the site. Not in the paper, which gives its drives whole (Table I); the rules below are
//! the makers' published ones.
//!
//! At the motor shaft, the drive's peak curve gives `min(T_peak, T_gear)` up to the speed where
//! its power `min(T_peak·ω_base, P_inv,peak·k_inv·η_motor)` takes over, up to
//! `min(ω_max, ω_gear,max)`; its continuous (S1) curve gives `min(k_m·T_rated, T_gear)` with the
//! power `min(k_m·T_rated·ω_base, P_inv·k_inv·η_motor)` ([`crate::rig::Thermal`]). `T_gear` is
//! the gear unit's rated output effort over `i·η_gb`, a hard limit; the inverter's powers are
//! at its output (to the motor). The motor's peak curve keeps its continuous base speed (peak
//! power = `T_peak·ω_base`), as data sheets that give one base speed imply. The efficiency is
//! `η_motor·η_inv`.
//!
//! Site derating (factors ≤ 1; none at or below 1000 m and 40 °C, IEC 60034-1's rated
//! conditions):
//! - the motor's continuous torque, `k_m`: Bosch Rexroth MS2N motors' tables (project planning
//!   manual, Tables 15-17: self-cooled 60 K, self-cooled 100 K or fan-cooled, water-cooled),
//!   bilinear between 1000-3000 m and 40-60 °C; its peak torque is not derated (a current
//!   limit, not a thermal one);
//! - the inverter's powers, `k_inv`: 1 % per 100 m from 1000 to 4000 m (ABB ACQ580 hardware
//!   manual, "Altitude derating"); above 40 °C its rating is not in that source, so such a
//!   site is refused.
//!
//! At standstill, below the motor's stall speed, its continuous torque is a share of its rated
//! one (Parker GVM: 70 % of the low-speed current below 3 rpm, PVD3668 §3.1.5).
//!
//! Left out: an efficiency map over the torque-speed plane (constant efficiencies), the
//! inverter's voltage limit on the top speed, and derating of the gear unit.

use crate::Error;
use crate::error::{fraction, positive};
use crate::rig::{Drive, DriveCurve, Gearbox, RatedCurve, Thermal, drives::TYPICAL_NO_LOAD_SHARE};

/// How a motor is cooled: which derating table applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Cooling {
    /// Self-cooled (natural convection), 60 K winding rise (Rexroth Table 15).
    SelfCooled,
    /// Self-cooled at 100 K, or cooled by its fan (Rexroth Table 16).
    FanCooled,
    /// Water-cooled (Rexroth Table 17).
    WaterCooled,
}

/// Altitudes of the derating tables' rows, m.
const ALTITUDES: [f64; 5] = [1000.0, 1500.0, 2000.0, 2500.0, 3000.0];
/// Ambient temperatures of their columns, °C.
const AMBIENTS: [f64; 5] = [40.0, 45.0, 50.0, 55.0, 60.0];

impl Cooling {
    fn table(self) -> [[f64; 5]; 5] {
        match self {
            Cooling::SelfCooled => [
                [1.00, 0.94, 0.88, 0.83, 0.78],
                [0.97, 0.91, 0.85, 0.81, 0.76],
                [0.94, 0.88, 0.83, 0.78, 0.73],
                [0.90, 0.85, 0.79, 0.75, 0.70],
                [0.86, 0.81, 0.76, 0.71, 0.67],
            ],
            Cooling::FanCooled => [
                [1.00, 0.96, 0.92, 0.88, 0.85],
                [0.97, 0.93, 0.89, 0.85, 0.82],
                [0.94, 0.90, 0.86, 0.83, 0.80],
                [0.90, 0.86, 0.83, 0.79, 0.77],
                [0.86, 0.83, 0.79, 0.76, 0.73],
            ],
            Cooling::WaterCooled => [
                [1.00, 0.96, 0.92, 0.88, 0.85],
                [0.99, 0.95, 0.91, 0.87, 0.84],
                [0.97, 0.93, 0.89, 0.85, 0.82],
                [0.96, 0.92, 0.88, 0.84, 0.81],
                [0.95, 0.91, 0.87, 0.83, 0.80],
            ],
        }
    }

    /// The factor on the motor's continuous torque at `site` (see the module doc); refused
    /// above 3000 m or 60 °C, beyond the tables.
    pub fn derating(self, site: &Site) -> Result<f64, Error> {
        let ambient = site.ambient_temperature - crate::units::ZERO_CELSIUS;
        if !(site.altitude <= ALTITUDES[4]) {
            return Err(Error::invalid(
                "site altitude for a motor's derating (m)",
                "be at most 3000 m (the end of its table)",
                site.altitude,
            ));
        }
        if !(ambient <= AMBIENTS[4]) {
            return Err(Error::invalid(
                "site ambient temperature for a motor's derating (°C)",
                "be at most 60 °C (the end of its table)",
                ambient,
            ));
        }
        // Rows and columns as fractional indices, held at the rated conditions below them.
        let index = |x: f64, at: &[f64; 5]| ((x - at[0]) / (at[1] - at[0])).clamp(0.0, 4.0);
        let (r, c) = (index(site.altitude, &ALTITUDES), index(ambient, &AMBIENTS));
        let t = self.table();
        let (r0, c0) = ((r.floor() as usize).min(3), (c.floor() as usize).min(3));
        let (fr, fc) = (r - r0 as f64, c - c0 as f64);
        let row = |i: usize| t[i][c0] + (t[i][c0 + 1] - t[i][c0]) * fc;
        Ok(row(r0) + (row(r0 + 1) - row(r0)) * fr)
    }
}

/// The inverter's factor on its powers at `site` (see the module doc).
pub fn inverter_derating(site: &Site) -> Result<f64, Error> {
    let ambient = site.ambient_temperature - crate::units::ZERO_CELSIUS;
    if !(ambient <= 40.0) {
        return Err(Error::invalid(
            "site ambient temperature for an inverter (°C)",
            "be at most 40 °C (its derating above is the maker's to give)",
            ambient,
        ));
    }
    if !(site.altitude <= 4000.0) {
        return Err(Error::invalid(
            "site altitude for an inverter (m)",
            "be at most 4000 m",
            site.altitude,
        ));
    }
    Ok(1.0 - 0.01 * ((site.altitude - 1000.0) / 100.0).max(0.0))
}

/// Where the rig works.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Site {
    /// Above sea level, m.
    pub altitude: f64,
    /// The air's temperature, K.
    pub ambient_temperature: f64,
}

impl Default for Site {
    /// Sea level at 20 °C: within every part's rated conditions.
    fn default() -> Self {
        Site {
            altitude: 0.0,
            ambient_temperature: crate::units::ZERO_CELSIUS + 20.0,
        }
    }
}

/// An electric motor as its data sheet gives it, at its shaft.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Motor {
    /// Continuous (S1) torque up to the base speed, N·m.
    pub rated_torque: f64,
    /// Peak (short-time) torque, N·m.
    pub peak_torque: f64,
    /// Where constant power begins, rad/s.
    pub base_speed: f64,
    /// Highest speed, rad/s.
    pub max_speed: f64,
    /// Shaft power over electrical input, (0, 1].
    pub efficiency: f64,
    /// The winding's thermal time constant, s.
    pub time_constant: f64,
    /// Which derating table applies.
    pub cooling: Cooling,
    /// Below this speed (rad/s) the continuous torque is `stall_share` of the rated one.
    pub stall_speed: f64,
    /// That share, (0, 1].
    pub stall_share: f64,
    /// Its losses at no load, W (`None`: 2.5 % of its continuous power, as
    /// [`Drive::typical_no_load_loss`]).
    pub no_load_loss: Option<f64>,
}

/// A motor inverter: its powers at its output, to the motor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Inverter {
    /// Continuous, W.
    pub rated_power: f64,
    /// Short-time (its overload), W.
    pub peak_power: f64,
    /// Output over input, (0, 1].
    pub efficiency: f64,
}

/// A gearbox (or the mast's rack and pinion) with its rating.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GearUnit {
    /// Its ratio and efficiency.
    pub gearbox: Gearbox,
    /// The largest torque (N·m) or force (N) at its output.
    pub max_output_effort: f64,
    /// The fastest its input may turn, rad/s.
    pub max_input_speed: f64,
}

/// The drive of `motor` fed by `inverter` through `gear` at `site` (see the module doc).
pub fn assemble(
    motor: &Motor,
    inverter: &Inverter,
    gear: &GearUnit,
    site: &Site,
) -> Result<Drive, Error> {
    for (what, v) in [
        ("motor rated torque (N m)", motor.rated_torque),
        ("motor base speed (rad/s)", motor.base_speed),
        ("motor maximum speed (rad/s)", motor.max_speed),
        ("motor thermal time constant (s)", motor.time_constant),
        ("inverter rated power (W)", inverter.rated_power),
        ("gear unit's largest output effort", gear.max_output_effort),
        (
            "gear unit's largest input speed (rad/s)",
            gear.max_input_speed,
        ),
    ] {
        positive(what, v)?;
    }
    if !(motor.peak_torque >= motor.rated_torque && motor.peak_torque.is_finite()) {
        return Err(Error::invalid(
            "motor peak torque (N m)",
            "be at least its rated torque",
            motor.peak_torque,
        ));
    }
    if !(inverter.peak_power >= inverter.rated_power && inverter.peak_power.is_finite()) {
        return Err(Error::invalid(
            "inverter peak power (W)",
            "be at least its rated power",
            inverter.peak_power,
        ));
    }
    if motor.max_speed < motor.base_speed {
        return Err(Error::BaseAboveMax {
            base: motor.base_speed,
            max: motor.max_speed,
        });
    }
    fraction("motor efficiency", motor.efficiency)?;
    fraction("inverter efficiency", inverter.efficiency)?;
    let (k_motor, k_inverter) = (motor.cooling.derating(site)?, inverter_derating(site)?);
    let geared = gear.max_output_effort / (gear.gearbox.ratio * gear.gearbox.efficiency);
    let top = motor.max_speed.min(gear.max_input_speed);
    let curve = |torque: f64, power: f64| -> Result<DriveCurve, Error> {
        let torque = torque.min(geared);
        let power = power.min(torque * top);
        Ok(DriveCurve::ConstantPower(RatedCurve::new(
            torque,
            power / torque,
            top,
        )?))
    };
    let peak = curve(
        motor.peak_torque,
        (motor.peak_torque * motor.base_speed)
            .min(inverter.peak_power * k_inverter * motor.efficiency),
    )?;
    let rated = k_motor * motor.rated_torque;
    let continuous = curve(
        rated,
        (rated * motor.base_speed).min(inverter.rated_power * k_inverter * motor.efficiency),
    )?;
    let continuous_power = continuous.max_power() * gear.gearbox.efficiency;
    Drive::new(peak, gear.gearbox, motor.efficiency * inverter.efficiency)?
        .with_no_load_loss(
            motor
                .no_load_loss
                .unwrap_or(TYPICAL_NO_LOAD_SHARE * continuous_power),
        )?
        .with_thermal(Thermal {
            continuous,
            time_constant: motor.time_constant,
            stall_speed: motor.stall_speed,
            stall_share: motor.stall_share,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::ZERO_CELSIUS;
    use crate::units::rpm;
    use approx::assert_relative_eq;

    fn site(altitude: f64, celsius: f64) -> Site {
        Site {
            altitude,
            ambient_temperature: ZERO_CELSIUS + celsius,
        }
    }

    /// The tables at their nodes as the sources print them (Rexroth MS2N Tables 15-17: e.g.
    /// fan-cooled at 2000 m and 50 °C 0.86; ABB: 1 % per 100 m), bilinear between (the mean of
    /// four nodes at a cell's centre), 1 at rated conditions and below, never rising with
    /// altitude or heat; refused past the tables.
    #[test]
    fn site_derating_follows_the_published_tables() {
        let f = |c: Cooling, a, t| c.derating(&site(a, t)).unwrap();
        assert_eq!(f(Cooling::FanCooled, 2000.0, 50.0), 0.86);
        assert_eq!(f(Cooling::SelfCooled, 3000.0, 60.0), 0.67);
        assert_eq!(f(Cooling::WaterCooled, 1500.0, 45.0), 0.95);
        assert_eq!(f(Cooling::SelfCooled, 2500.0, 45.0), 0.85);
        assert_relative_eq!(
            f(Cooling::FanCooled, 1250.0, 42.5),
            (1.00 + 0.96 + 0.97 + 0.93) / 4.0,
            max_relative = 1e-12
        );
        for c in [
            Cooling::SelfCooled,
            Cooling::FanCooled,
            Cooling::WaterCooled,
        ] {
            assert_eq!(f(c, 0.0, -20.0), 1.0);
            assert_eq!(f(c, 1000.0, 40.0), 1.0);
            let mut last = 1.0;
            for k in 0..=40 {
                let v = f(c, 1000.0 + 50.0 * k as f64, 40.0 + 0.5 * k as f64);
                assert!(v <= last + 1e-15, "{c:?} {k}");
                last = v;
            }
            assert!(c.derating(&site(3100.0, 20.0)).is_err());
            assert!(c.derating(&site(500.0, 61.0)).is_err());
        }
        assert_eq!(inverter_derating(&site(800.0, 40.0)).unwrap(), 1.0);
        assert_relative_eq!(inverter_derating(&site(2500.0, 25.0)).unwrap(), 0.85);
        assert!(inverter_derating(&site(0.0, 45.0)).is_err());
        assert!(inverter_derating(&site(4500.0, 20.0)).is_err());
    }

    fn motor(rated: f64, peak: f64) -> Motor {
        Motor {
            rated_torque: rated,
            peak_torque: peak,
            base_speed: rpm(1500.0),
            max_speed: rpm(4500.0),
            efficiency: 0.95,
            time_constant: 2400.0,
            cooling: Cooling::FanCooled,
            stall_speed: rpm(3.0),
            stall_share: 0.7,
            no_load_loss: None,
        }
    }

    const INVERTER: Inverter = Inverter {
        rated_power: 30e3,
        peak_power: 45e3,
        efficiency: 0.98,
    };

    fn gear() -> GearUnit {
        GearUnit {
            gearbox: Gearbox {
                ratio: 25.0,
                efficiency: 0.95,
            },
            max_output_effort: 10e3,
            max_input_speed: rpm(5000.0),
        }
    }

    /// 200 N·m (400 peak), 1500-4500 rpm, on a 30/45 kW inverter and a 25:1 gearbox (η 0.95,
    /// 10 kN·m), worked by hand: peak 400·25·0.95 = 9500 N·m to the inverter's
    /// 45 kW·0.95 = 42.75 kW at the shaft; continuous 4750 N·m to 30·0.95 = 28.5 kW; top speed
    /// 4500/25 = 180 rpm; efficiency 0.95·0.98; no-load loss 2.5 % of 28.5·0.95 kW. At 2000 m
    /// and 35 °C the continuous torque is 0.94 of it and the inverter's powers 0.90.
    #[test]
    fn an_assembled_drive_is_its_parts_worked_by_hand() {
        let d = assemble(&motor(200.0, 400.0), &INVERTER, &gear(), &Site::default()).unwrap();
        let low = rpm(10.0);
        assert_relative_eq!(d.max_output_effort(low), 9500.0, max_relative = 1e-12);
        let fast = rpm(150.0);
        assert_relative_eq!(
            d.max_output_effort(fast) * fast,
            42.75e3 * 0.95,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            d.continuous_output_effort(low).unwrap(),
            4750.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            d.continuous_output_effort(fast).unwrap() * fast,
            28.5e3 * 0.95,
            max_relative = 1e-12
        );
        assert_relative_eq!(d.max_output_speed(), rpm(180.0), max_relative = 1e-12);
        assert_relative_eq!(d.motor_efficiency, 0.95 * 0.98);
        assert_relative_eq!(d.no_load_loss, 0.025 * 28.5e3 * 0.95, max_relative = 1e-12);
        // Below 3 rpm at the motor (0.12 rpm at the spindle): 0.7 of the continuous torque.
        assert_relative_eq!(
            d.continuous_output_effort(rpm(0.1)).unwrap(),
            0.7 * 4750.0,
            max_relative = 1e-12
        );
        let high = assemble(
            &motor(200.0, 400.0),
            &INVERTER,
            &gear(),
            &site(2000.0, 35.0),
        )
        .unwrap();
        assert_relative_eq!(
            high.continuous_output_effort(low).unwrap(),
            0.94 * 4750.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            high.max_output_effort(fast) * fast,
            0.9 * 42.75e3 * 0.95,
            max_relative = 1e-12
        );
        // The peak torque is a current limit: not derated.
        assert_relative_eq!(high.max_output_effort(low), 9500.0, max_relative = 1e-12);
        // A stronger motor meets the gear unit's rating: 10 kN·m, not 550·25·0.95.
        let capped = assemble(&motor(300.0, 550.0), &INVERTER, &gear(), &Site::default()).unwrap();
        assert_relative_eq!(capped.max_output_effort(low), 10e3, max_relative = 1e-12);
    }

    #[test]
    fn bad_parts_are_refused() {
        let s = Site::default();
        assert!(assemble(&motor(200.0, 150.0), &INVERTER, &gear(), &s).is_err());
        assert!(assemble(&motor(f64::NAN, 400.0), &INVERTER, &gear(), &s).is_err());
        let mut m = motor(200.0, 400.0);
        m.max_speed = rpm(1000.0);
        assert!(assemble(&m, &INVERTER, &gear(), &s).is_err());
        let weak = Inverter {
            peak_power: 10e3,
            ..INVERTER
        };
        assert!(assemble(&motor(200.0, 400.0), &weak, &gear(), &s).is_err());
        let mut g = gear();
        g.gearbox.efficiency = 1.2;
        assert!(assemble(&motor(200.0, 400.0), &INVERTER, &g, &s).is_err());
        assert!(assemble(&motor(200.0, 400.0), &INVERTER, &gear(), &site(0.0, 45.0)).is_err());
    }
}
