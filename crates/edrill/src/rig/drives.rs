//! Electric drives: torque-speed envelopes of the rotary, mast and pump motors (paper sections
//! 2.4-2.6, Table I).
//!
//! An envelope gives constant torque (or force) up to the base speed, then constant power up to the
//! maximum speed: `T_max(ω) = T_rated` for `ω ≤ ω_base`, `P_rated/ω` above, zero past `ω_max`.
//! The paper's rotary, 9000 N·m at 30 rpm to 1500 N·m at 190 rpm, is close to such a curve
//! (28.3 kW at 30 rpm, 29.8 kW at 190 rpm).
//!
//! A [`Drive`] is a motor (its curve at the motor shaft, a [`DriveCurve`]: the constant-torque /
//! constant-power [`RatedCurve`] or a tabulated curve), a gearbox (ratio = motor speed per output
//! speed, in rad/rad or rad/m for the mast, and efficiency η_gb) and the motor-plus-inverter
//! efficiency η_m. At the output: `effort_max(u) = T_motor,max(i·u)·i·η_gb`. Electrical input for a
//! mechanical operating point `P = effort·speed`: `P/(η_gb η_m)` when motoring, `P·η_gb η_m` when
//! braking (negative: returned to the DC bus).
//!
//! A drive may carry a [`Thermal`] rating: its curve is then the motor's peak (short-time)
//! curve, and the continuous (S1) curve beneath it bounds how hot a duty makes the winding. The
//! winding is one thermal body heated by copper losses (∝ torque², so ∝ `u²` with `u` the
//! effort over the continuous effort at that speed) with time constant τ:
//! `θ' = (u² − θ)/τ`, θ = 1 being the temperature rise of the continuous rating
//! ([`Drive::heating`]). This is the exponentially weighted form of the data sheets' rule "RMS
//! torque within the continuous torque" (Parker GVM manual PVD3668, 2018, §3.1.3), which holds
//! only for duties much shorter than τ.
//!
//! Left out here: field weakening shapes other than constant power, iron losses apart from
//! copper losses in the heating, efficiency varying over the torque-speed plane (constant
//! efficiencies, as the paper does).

use crate::Error;

/// Torque-speed envelope at the output (after the gearbox), SI.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RatedCurve {
    /// Torque (N·m) or force (N) available up to the base speed.
    pub rated_effort: f64,
    /// Speed (rad/s or m/s) at which rated power is reached.
    pub base_speed: f64,
    /// Highest speed (rad/s or m/s).
    pub max_speed: f64,
}

/// Which part of a curve limits the effort at a speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum LimitKind {
    /// The rated torque or force (below the base speed).
    Effort,
    /// The rated power (between base and maximum speed).
    Power,
    /// Beyond the maximum speed.
    Speed,
}

impl RatedCurve {
    /// A constant-torque / constant-power curve: `rated_effort` (N·m or N) up to `base_speed`, constant power up to `max_speed` (rad/s or m/s); refuses non-positive values and a base above the maximum.
    pub fn new(rated_effort: f64, base_speed: f64, max_speed: f64) -> Result<Self, Error> {
        for (what, value) in [
            ("rated torque or force", rated_effort),
            ("base speed", base_speed),
            ("maximum speed", max_speed),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(Error::invalid(what, "be positive", value));
            }
        }
        if base_speed > max_speed {
            return Err(Error::BaseAboveMax {
                base: base_speed,
                max: max_speed,
            });
        }
        Ok(Self {
            rated_effort,
            base_speed,
            max_speed,
        })
    }

    /// Rated power `T_rated·ω_base`, W.
    pub fn rated_power(&self) -> f64 {
        self.rated_effort * self.base_speed
    }

    /// Largest torque or force at `speed` (its magnitude is used); zero beyond the maximum speed.
    pub fn max_effort(&self, speed: f64) -> f64 {
        let speed = speed.abs();
        if speed > self.max_speed {
            0.0
        } else if speed <= self.base_speed {
            self.rated_effort
        } else {
            self.rated_power() / speed
        }
    }
}

impl RatedCurve {
    /// Which limit applies at `speed` (magnitude).
    pub fn limit_kind(&self, speed: f64) -> LimitKind {
        let speed = speed.abs();
        if speed > self.max_speed {
            LimitKind::Speed
        } else if speed <= self.base_speed {
            LimitKind::Effort
        } else {
            LimitKind::Power
        }
    }
}

/// A curve tabulated as (speed, largest effort) pairs, linear in between, held at the first
/// effort below the first speed, zero beyond the last speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TabulatedCurve {
    speeds: Vec<f64>,
    efforts: Vec<f64>,
    /// Speed beyond which the effort falls (the end of the flat start), where power takes over.
    knee_speed: f64,
}

impl TabulatedCurve {
    /// From (speed, effort) pairs with increasing speeds. A repeated speed with two efforts is a
    /// jump and is refused: a drive curve must be continuous.
    pub fn new(points: &[(f64, f64)]) -> Result<Self, Error> {
        if points.len() < 2 {
            return Err(Error::TooFewCurvePoints(points.len()));
        }
        for (i, &(speed, effort)) in points.iter().enumerate() {
            for (what, value) in [("speed", speed), ("effort", effort)] {
                if !(value >= 0.0 && value.is_finite()) {
                    return Err(Error::BadCurvePoint {
                        index: i + 1,
                        what,
                        value,
                    });
                }
            }
        }
        for (i, w) in points.windows(2).enumerate() {
            let ((s0, e0), (s1, e1)) = (w[0], w[1]);
            if s1 == s0 && e1 != e0 {
                return Err(Error::Discontinuous {
                    speed: s0,
                    below: e0,
                    above: e1,
                });
            }
            if s1 <= s0 {
                return Err(Error::CurveNotIncreasing {
                    index: i + 2,
                    speed: s1,
                    previous: s0,
                });
            }
        }
        let first = points[0].1;
        let knee = points
            .iter()
            .take_while(|p| p.1 >= first)
            .last()
            .map_or(points[0].0, |p| p.0);
        Ok(Self {
            speeds: points.iter().map(|p| p.0).collect(),
            efforts: points.iter().map(|p| p.1).collect(),
            knee_speed: knee,
        })
    }

    /// Largest `effort·speed` over the table's points, W.
    pub fn max_power(&self) -> f64 {
        self.speeds
            .iter()
            .zip(&self.efforts)
            .map(|(s, e)| s * e)
            .fold(0.0, f64::max)
    }

    /// Highest speed of the table (its last point), rad/s or m/s.
    pub fn max_speed(&self) -> f64 {
        *self.speeds.last().expect("at least two points")
    }

    /// Largest effort at `speed` (magnitude).
    pub fn max_effort(&self, speed: f64) -> f64 {
        let speed = speed.abs();
        if speed > self.max_speed() {
            return 0.0;
        }
        if speed <= self.speeds[0] {
            return self.efforts[0];
        }
        let k = self.speeds.partition_point(|&s| s < speed);
        let (s0, s1) = (self.speeds[k - 1], self.speeds[k]);
        let (e0, e1) = (self.efforts[k - 1], self.efforts[k]);
        e0 + (e1 - e0) * (speed - s0) / (s1 - s0)
    }

    /// Which limit applies at `speed` (magnitude): the flat start (effort), the falling part (power) or beyond the last speed.
    pub fn limit_kind(&self, speed: f64) -> LimitKind {
        let speed = speed.abs();
        if speed > self.max_speed() {
            LimitKind::Speed
        } else if speed <= self.knee_speed {
            LimitKind::Effort
        } else {
            LimitKind::Power
        }
    }

    fn scaled(&self, speed_factor: f64, effort_factor: f64) -> Self {
        Self {
            speeds: self.speeds.iter().map(|s| s * speed_factor).collect(),
            efforts: self.efforts.iter().map(|e| e * effort_factor).collect(),
            knee_speed: self.knee_speed * speed_factor,
        }
    }
}

/// A motor's largest effort against speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum DriveCurve {
    /// Constant torque up to the base speed, constant power up to the maximum speed.
    ConstantPower(RatedCurve),
    /// A tabulated (speed, largest effort) curve, linear in between.
    Tabulated(TabulatedCurve),
}

impl DriveCurve {
    /// Largest torque or force at `speed` (magnitude), zero beyond the maximum speed.
    pub fn max_effort(&self, speed: f64) -> f64 {
        match self {
            DriveCurve::ConstantPower(e) => e.max_effort(speed),
            DriveCurve::Tabulated(t) => t.max_effort(speed),
        }
    }

    /// Which limit applies at `speed` (magnitude).
    pub fn limit_kind(&self, speed: f64) -> LimitKind {
        match self {
            DriveCurve::ConstantPower(e) => e.limit_kind(speed),
            DriveCurve::Tabulated(t) => t.limit_kind(speed),
        }
    }

    /// Highest speed of the curve, rad/s (or m/s for a linear motor).
    pub fn max_speed(&self) -> f64 {
        match self {
            DriveCurve::ConstantPower(e) => e.max_speed,
            DriveCurve::Tabulated(t) => t.max_speed(),
        }
    }

    /// Largest power of the curve, W: the rated power, or the table's largest `effort·speed`.
    pub fn max_power(&self) -> f64 {
        match self {
            DriveCurve::ConstantPower(e) => e.rated_power(),
            DriveCurve::Tabulated(t) => t.max_power(),
        }
    }

    /// The same curve with speeds times `speed_factor` and efforts times `effort_factor`.
    pub fn scaled(&self, speed_factor: f64, effort_factor: f64) -> Self {
        match self {
            DriveCurve::ConstantPower(e) => DriveCurve::ConstantPower(RatedCurve {
                rated_effort: e.rated_effort * effort_factor,
                base_speed: e.base_speed * speed_factor,
                max_speed: e.max_speed * speed_factor,
            }),
            DriveCurve::Tabulated(t) => {
                DriveCurve::Tabulated(t.scaled(speed_factor, effort_factor))
            }
        }
    }
}

/// A speed reducer.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Gearbox {
    /// Motor speed per output speed (rad/rad, or rad/m for a linear output).
    pub ratio: f64,
    /// Mechanical efficiency η_gb.
    pub efficiency: f64,
}

/// A motor, its gearbox and the motor-plus-inverter efficiency.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Drive {
    /// Curve at the motor shaft (N·m against rad/s).
    pub motor: DriveCurve,
    /// The gearbox between motor and output (ratio i, efficiency η_gb).
    pub gearbox: Gearbox,
    /// Electrical-to-shaft efficiency of motor and inverter η_m.
    pub motor_efficiency: f64,
    /// Loss while the drive delivers power, on top of `P/(η_gb·η_m)`, W: the motor's iron,
    /// friction and windage losses and the inverter's own, taken constant at any load (the
    /// no-load loss of IEC 60034-2-1's separation of losses); none at standstill.
    pub no_load_loss: f64,
    /// The continuous rating beneath `motor` (then the peak curve), if the drive has one.
    pub thermal: Option<Thermal>,
}

/// A motor's continuous (S1) rating beneath its peak curve, and how fast its winding heats.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Thermal {
    /// Continuous curve at the motor shaft (N·m against rad/s).
    pub continuous: DriveCurve,
    /// The winding's thermal time constant τ, s.
    pub time_constant: f64,
    /// Below this motor speed (rad/s) the continuous torque is `stall_share` of the curve's:
    /// at standstill one phase carries the peak of the current all the time.
    pub stall_speed: f64,
    /// The share of the continuous torque allowed below `stall_speed`, (0, 1].
    pub stall_share: f64,
}

/// The hottest a duty makes a drive's winding.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Heating {
    /// The highest θ: the temperature rise over the continuous rating's (1 = at the rating).
    pub peak: f64,
    /// When it was reached, s from the duty's start.
    pub at: f64,
}

/// The no-load loss of a drive as a share of its rated output power, when its data sheet does
/// not give one ([`Drive::typical_no_load_loss`]). An estimate: the constant losses of an IE3
/// induction motor of 10-50 kW are about a third of its rated losses (η 92-94 %: 2-2.7 % of
/// its rating), and an inverter's own a few tenths of a percent.
pub const TYPICAL_NO_LOAD_SHARE: f64 = 0.025;

/// A drive at one operating point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct DrivePoint {
    /// Output power `effort·speed`, W.
    pub output_power: f64,
    /// Motor shaft torque, N·m.
    pub motor_torque: f64,
    /// Motor speed, rad/s.
    pub motor_speed: f64,
    /// Electrical input, W (negative when braking).
    pub electrical_power: f64,
    /// `|effort|/effort_max(speed)` (∞ beyond the maximum speed).
    pub utilisation: f64,
}

fn unit_interval(what: &'static str, value: f64) -> Result<(), Error> {
    if value > 0.0 && value <= 1.0 {
        Ok(())
    } else {
        Err(Error::invalid(what, "lie in (0, 1]", value))
    }
}

impl Drive {
    /// A drive from a motor curve, a gearbox and the motor-plus-inverter efficiency η_m; refuses a non-positive ratio and efficiencies outside (0, 1].
    pub fn new(motor: DriveCurve, gearbox: Gearbox, motor_efficiency: f64) -> Result<Self, Error> {
        if !(gearbox.ratio > 0.0 && gearbox.ratio.is_finite()) {
            return Err(Error::invalid("gear ratio", "be positive", gearbox.ratio));
        }
        unit_interval("gearbox efficiency", gearbox.efficiency)?;
        unit_interval("motor efficiency", motor_efficiency)?;
        Ok(Self {
            motor,
            gearbox,
            motor_efficiency,
            no_load_loss: 0.0,
            thermal: None,
        })
    }

    /// The same drive with a continuous rating beneath its curve (refused unless τ is positive
    /// and finite and the stall share in (0, 1]).
    pub fn with_thermal(self, thermal: Thermal) -> Result<Self, Error> {
        crate::error::positive("thermal time constant (s)", thermal.time_constant)?;
        unit_interval("stall share of the continuous torque", thermal.stall_share)?;
        crate::error::non_negative("stall speed (rad/s)", thermal.stall_speed)?;
        Ok(Self {
            thermal: Some(thermal),
            ..self
        })
    }

    /// Largest continuous effort at the output at output speed `speed`, when the drive has a
    /// continuous rating.
    pub fn continuous_output_effort(&self, speed: f64) -> Option<f64> {
        let th = self.thermal.as_ref()?;
        let motor_speed = (speed * self.gearbox.ratio).abs();
        let stall = if motor_speed < th.stall_speed {
            th.stall_share
        } else {
            1.0
        };
        Some(
            th.continuous.max_effort(motor_speed)
                * stall
                * self.gearbox.ratio
                * self.gearbox.efficiency,
        )
    }

    /// The winding's heating over a duty of `(dt, effort, speed)` steps at the output, each
    /// held for its `dt` s, from cold (θ = 0): `θ ← u² + (θ − u²)·e^(−dt/τ)`, exact for a
    /// step held constant. `None` without a continuous rating; an effort where the continuous
    /// effort is 0 heats without bound (θ = ∞).
    pub fn heating(&self, duty: impl IntoIterator<Item = (f64, f64, f64)>) -> Option<Heating> {
        let tau = self.thermal.as_ref()?.time_constant;
        let (mut theta, mut t) = (0.0_f64, 0.0);
        let mut hottest = Heating { peak: 0.0, at: 0.0 };
        for (dt, effort, speed) in duty {
            let limit = self.continuous_output_effort(speed)?;
            let u2 = if effort == 0.0 {
                0.0
            } else if limit > 0.0 {
                (effort / limit).powi(2)
            } else {
                f64::INFINITY
            };
            theta = if u2.is_infinite() {
                f64::INFINITY
            } else {
                u2 + (theta - u2) * (-dt / tau).exp()
            };
            t += dt;
            if theta > hottest.peak {
                hottest = Heating { peak: theta, at: t };
            }
        }
        Some(hottest)
    }

    /// The same drive with a no-load loss of `loss` W (refused unless finite and ≥ 0).
    pub fn with_no_load_loss(self, loss: f64) -> Result<Self, Error> {
        if !(loss >= 0.0 && loss.is_finite()) {
            return Err(Error::invalid(
                "no-load loss (W)",
                "be finite and ≥ 0",
                loss,
            ));
        }
        Ok(Self {
            no_load_loss: loss,
            ..self
        })
    }

    /// Largest output power, W: the motor curve's through the gearbox.
    pub fn rated_output_power(&self) -> f64 {
        self.motor.max_power() * self.gearbox.efficiency
    }

    /// [`TYPICAL_NO_LOAD_SHARE`] of the rated output power, W.
    pub fn typical_no_load_loss(&self) -> f64 {
        TYPICAL_NO_LOAD_SHARE * self.rated_output_power()
    }

    /// The same drive with [`Drive::typical_no_load_loss`] (the presets': rotary 0.71 kW,
    /// mast 0.63 kW, pump 0.75 kW).
    pub fn with_typical_no_load_loss(self) -> Self {
        Self {
            no_load_loss: self.typical_no_load_loss(),
            ..self
        }
    }

    /// Electrical input while the drive delivers `output` W, as a job draws it:
    /// `output/(η_gb·η_m)` plus the no-load loss; nothing when it delivers nothing (a drive
    /// driven backwards brakes into a resistor).
    pub fn input_power(&self, output: f64) -> f64 {
        if output > 0.0 {
            output / (self.gearbox.efficiency * self.motor_efficiency) + self.no_load_loss
        } else {
            0.0
        }
    }

    /// A drive whose curve at the output is `output`: the motor curve is derived through the
    /// gearbox (speeds times the ratio, efforts over ratio·η_gb).
    pub fn from_output(
        output: DriveCurve,
        gearbox: Gearbox,
        motor_efficiency: f64,
    ) -> Result<Self, Error> {
        let motor = output.scaled(gearbox.ratio, 1.0 / (gearbox.ratio * gearbox.efficiency));
        Self::new(motor, gearbox, motor_efficiency)
    }

    /// Largest effort at the output at output speed `speed`.
    #[inline]
    pub fn max_output_effort(&self, speed: f64) -> f64 {
        self.motor.max_effort(speed * self.gearbox.ratio)
            * self.gearbox.ratio
            * self.gearbox.efficiency
    }

    /// Which limit applies at output speed `speed`.
    pub fn limit_kind(&self, speed: f64) -> LimitKind {
        self.motor.limit_kind(speed * self.gearbox.ratio)
    }

    /// The constant-torque/constant-power envelope at the output, when the motor has one.
    pub fn output_envelope(&self) -> Option<RatedCurve> {
        // The presets give Table I's curves exactly, without the round trip through the ratio.
        for (preset, exact) in [
            (Self::reference_rotary(), RatedCurve::reference_rotary()),
            (Self::reference_mast(), RatedCurve::reference_mast()),
        ] {
            if *self == preset {
                return Some(exact);
            }
        }
        match &self.motor {
            DriveCurve::ConstantPower(e) => Some(RatedCurve {
                rated_effort: e.rated_effort * self.gearbox.ratio * self.gearbox.efficiency,
                base_speed: e.base_speed / self.gearbox.ratio,
                max_speed: e.max_speed / self.gearbox.ratio,
            }),
            DriveCurve::Tabulated(_) => None,
        }
    }

    /// Highest output speed.
    pub fn max_output_speed(&self) -> f64 {
        self.motor.max_speed() / self.gearbox.ratio
    }

    /// Electrical input for output `effort` at output `speed`: [`Drive::input_power`]
    /// motoring, `P η_gb η_m` braking (regenerated), W.
    #[inline]
    pub fn electrical_power(&self, effort: f64, speed: f64) -> f64 {
        let p = effort * speed;
        if p >= 0.0 {
            self.input_power(p)
        } else {
            p * self.gearbox.efficiency * self.motor_efficiency
        }
    }

    /// The full operating point at output `effort` and `speed`.
    pub fn operating_point(&self, effort: f64, speed: f64) -> DrivePoint {
        let p = effort * speed;
        let i = self.gearbox.ratio;
        let eta = self.gearbox.efficiency;
        let motor_torque = if p >= 0.0 {
            effort / (i * eta)
        } else {
            effort * eta / i
        };
        let limit = self.max_output_effort(speed);
        DrivePoint {
            output_power: p,
            motor_torque,
            motor_speed: speed * i,
            electrical_power: self.electrical_power(effort, speed),
            utilisation: if limit > 0.0 {
                effort.abs() / limit
            } else {
                f64::INFINITY
            },
        }
    }

    /// The paper's rotary (Table I) at the output, through a 25:1 gearbox (η 0.95) from a motor
    /// of 379 N·m, 750-4750 rpm; motor and inverter η 0.93. Gearbox and motor are illustrative:
    /// the paper shows its choice (Figure 5) without data.
    pub fn reference_rotary() -> Self {
        Self::from_output(
            DriveCurve::ConstantPower(RatedCurve::reference_rotary()),
            Gearbox {
                ratio: 25.0,
                efficiency: 0.95,
            },
            0.93,
        )
        .map(Self::with_typical_no_load_loss)
        .expect("valid preset")
    }

    /// The paper's mast (Table I) as a 25 kW constant-power drive (120 kN to 0.21 m/s, 30 kN at
    /// 0.83 m/s, see [`RatedCurve::reference_mast`]), through a rack and gear train of 180 rad/m (0.83 m/s at
    /// 1427 rpm), η 0.92; motor and inverter η 0.93 (illustrative).
    pub fn reference_mast() -> Self {
        Self::from_output(
            DriveCurve::ConstantPower(RatedCurve::reference_mast()),
            Gearbox {
                ratio: 180.0,
                efficiency: 0.92,
            },
            0.93,
        )
        .map(Self::with_typical_no_load_loss)
        .expect("valid preset")
    }

    /// The reference pump's drive: 30 kW at the pump crank, constant torque to 500 rpm, through a
    /// 3:1 belt (η 0.97) from a 1500 rpm motor; motor and inverter η 0.93 (illustrative).
    pub fn reference_pump() -> Self {
        let base = crate::units::rpm(500.0);
        Self::from_output(
            DriveCurve::ConstantPower(RatedCurve {
                rated_effort: 30e3 / base,
                base_speed: base,
                max_speed: base,
            }),
            Gearbox {
                ratio: 3.0,
                efficiency: 0.97,
            },
            0.93,
        )
        .map(Self::with_typical_no_load_loss)
        .expect("valid preset")
    }
}

/// Rated power of the reference mast, W (see [`RatedCurve::reference_mast`]).
pub const REFERENCE_MAST_POWER: f64 = 25e3;

impl RatedCurve {
    /// The paper's rotary (Table I): 9000 N·m up to 30 rpm, constant power to 190 rpm.
    pub fn reference_rotary() -> RatedCurve {
        RatedCurve {
            rated_effort: 9000.0,
            base_speed: crate::units::rpm(30.0),
            max_speed: crate::units::rpm(190.0),
        }
    }

    /// The paper's mast (Table I): 120 kN and 0.83 m/s are two limits, the largest force and the
    /// largest carriage speed, not one operating point (held together they would make a 100 kW
    /// drive, over three times the rotary's 28 kW). edrill takes a constant-power drive of 25 kW,
    /// the size of the rotary: 120 kN up to its base speed 25 kW/120 kN = 0.21 m/s (12.5 m/min,
    /// faster than any drilling or pullback speed, so every drilling pass has the full force),
    /// then 25 kW/v, which still gives 30 kN at the top speed 0.83 m/s, enough to run back the
    /// carriage and a free string (its drag on a 200 m bore is a few kN).
    pub fn reference_mast() -> RatedCurve {
        RatedCurve {
            rated_effort: 120e3,
            base_speed: REFERENCE_MAST_POWER / 120e3,
            max_speed: 0.83,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A drive of 1000 N·m peak and 500 N·m continuous at the output (1:1, lossless), τ 600 s,
    /// its standstill share 0.7 below 0.5 rad/s.
    fn heated() -> Drive {
        let curve = |t: f64| DriveCurve::ConstantPower(RatedCurve::new(t, 10.0, 20.0).unwrap());
        Drive::new(
            curve(1000.0),
            Gearbox {
                ratio: 1.0,
                efficiency: 1.0,
            },
            1.0,
        )
        .unwrap()
        .with_thermal(Thermal {
            continuous: curve(500.0),
            time_constant: 600.0,
            stall_speed: 0.5,
            stall_share: 0.7,
        })
        .unwrap()
    }

    /// The winding's θ against the first-order closed form `u²(1 − e^(−t/τ))` (1e-12), the
    /// same whatever the steps (one of 900 s or 900 of 1 s), the time a 1.2× load takes to
    /// reach the rating `−τ·ln(1 − 1/u²)` (either side within 1 s), and the data sheets'
    /// RMS rule for a duty much shorter than τ (2 s off, 2 s at u: θ → u²/2, within 0.2 %).
    #[test]
    fn the_winding_heats_as_a_first_order_body_and_meets_the_rms_rule() {
        let d = heated();
        let (tau, u) = (600.0_f64, 1.2_f64);
        let effort = 500.0 * u;
        let one = d.heating([(900.0, effort, 5.0)]).unwrap();
        let closed = u * u * (1.0 - (-900.0 / tau).exp());
        assert_relative_eq!(one.peak, closed, max_relative = 1e-12);
        assert_relative_eq!(one.at, 900.0);
        let many = d.heating((0..900).map(|_| (1.0, effort, 5.0))).unwrap();
        assert_relative_eq!(many.peak, closed, max_relative = 1e-12);
        let reach = -tau * (1.0 - 1.0 / (u * u)).ln();
        assert!(d.heating([(reach - 1.0, effort, 5.0)]).unwrap().peak < 1.0);
        assert!(d.heating([(reach + 1.0, effort, 5.0)]).unwrap().peak > 1.0);
        // Off again: the winding cools, its peak stays where the load ended.
        let cooled = d
            .heating([(300.0, effort, 5.0), (600.0, 0.0, 0.0)])
            .unwrap();
        assert_relative_eq!(cooled.at, 300.0);
        let rms = d
            .heating((0..5000).flat_map(|_| [(2.0, 0.0, 5.0), (2.0, effort, 5.0)]))
            .unwrap();
        assert_relative_eq!(rms.peak, u * u / 2.0, max_relative = 2e-3);
        // The continuous power above the base speed: 500 N·m·10 rad/s / 15 rad/s.
        assert_relative_eq!(
            d.continuous_output_effort(15.0).unwrap(),
            500.0 * 10.0 / 15.0,
            max_relative = 1e-12
        );
        // A drive without a rating has no heating.
        assert!(
            Drive::reference_rotary()
                .heating([(1.0, 1.0, 1.0)])
                .is_none()
        );
    }

    /// At standstill (below the stall speed) the continuous torque is 0.7 of the rating: 500 N·m
    /// held there heats to 1/0.7² of what it does turning; past the top speed nothing is
    /// continuous and any effort is past the rating.
    #[test]
    fn a_stalled_motor_heats_faster_and_refusals_are_said() {
        let d = heated();
        let turning = d.heating([(1e5, 500.0, 1.0)]).unwrap().peak;
        let stalled = d.heating([(1e5, 500.0, 0.1)]).unwrap().peak;
        assert_relative_eq!(turning, 1.0, max_relative = 1e-12);
        assert_relative_eq!(stalled, 1.0 / 0.49, max_relative = 1e-12);
        assert!(d.heating([(1.0, 1.0, 25.0)]).unwrap().peak.is_infinite());
        let base = Drive::reference_rotary();
        let th = d.thermal.clone().unwrap();
        for bad in [
            Thermal {
                time_constant: 0.0,
                ..th.clone()
            },
            Thermal {
                stall_share: 1.5,
                ..th.clone()
            },
            Thermal {
                stall_speed: f64::NAN,
                ..th.clone()
            },
        ] {
            assert!(base.clone().with_thermal(bad).is_err());
        }
    }

    #[test]
    fn reference_rotary_reproduces_table_one() {
        let r = RatedCurve::reference_rotary();
        assert_relative_eq!(r.max_effort(crate::units::rpm(30.0)), 9000.0);
        // 9000·30/190 = 1421 N·m at 190 rpm; Table I says about 1500 (within 6 %).
        let at_190 = r.max_effort(crate::units::rpm(190.0));
        assert_relative_eq!(at_190, 9000.0 * 30.0 / 190.0, max_relative = 1e-12);
        assert!((at_190 - 1500.0).abs() / 1500.0 < 0.06);
        assert_eq!(r.max_effort(crate::units::rpm(191.0)), 0.0);
    }

    #[test]
    fn reference_mast_holds_both_table_one_limits_at_25_kw() {
        // 120 kN up to 25 kW/120 kN = 0.2083 m/s, 25 kW/0.83 = 30.1 kN at 0.83 m/s, nothing past
        // it (relative 1e-12); the rated power is 25 kW, not the 100 kW of 120 kN at 0.83 m/s.
        let m = RatedCurve::reference_mast();
        assert_relative_eq!(m.max_effort(0.2), 120e3, max_relative = 1e-12);
        assert_relative_eq!(m.base_speed, 0.208_333_333_333, max_relative = 1e-9);
        assert_relative_eq!(m.max_effort(0.83), 25e3 / 0.83, max_relative = 1e-12);
        assert_relative_eq!(m.rated_power(), 25e3, max_relative = 1e-12);
        assert_eq!(m.max_effort(0.84), 0.0);
        assert_eq!(m.limit_kind(0.5), LimitKind::Power);
        // Every drilling speed of the reference job (≤ 2 m/min) has the full force.
        assert_relative_eq!(m.max_effort(2.0 / 60.0), 120e3, max_relative = 1e-12);
    }

    #[test]
    fn the_no_load_loss_is_drawn_while_the_drive_delivers_and_only_then() {
        // The presets' 2.5 % of their ratings: 0.025·9000 N·m·30 rpm, 0.025·25 kW, 0.025·30 kW.
        let (r, m, p) = (
            Drive::reference_rotary(),
            Drive::reference_mast(),
            Drive::reference_pump(),
        );
        let rotary_rating = 9000.0 * crate::units::rpm(30.0);
        assert_relative_eq!(r.rated_output_power(), rotary_rating, max_relative = 1e-12);
        assert_relative_eq!(r.no_load_loss, 0.025 * rotary_rating, max_relative = 1e-12);
        assert_relative_eq!(m.no_load_loss, 625.0, max_relative = 1e-12);
        assert_relative_eq!(p.no_load_loss, 750.0, max_relative = 1e-12);
        // Input = P/(η_gb·η_m) + P₀ while delivering (by hand: 10 kW/(0.95·0.93) + 706.9 W),
        // nothing at no output or driven backwards, regeneration unchanged by P₀.
        assert_relative_eq!(
            r.input_power(10e3),
            10e3 / (0.95 * 0.93) + 0.025 * rotary_rating,
            max_relative = 1e-12
        );
        assert_eq!(r.input_power(0.0), 0.0);
        assert_eq!(r.input_power(-5e3), 0.0);
        let w = crate::units::rpm(80.0);
        assert_relative_eq!(r.electrical_power(1000.0, w), r.input_power(1000.0 * w));
        assert_relative_eq!(
            r.electrical_power(-1000.0, w),
            -1000.0 * w * 0.95 * 0.93,
            max_relative = 1e-12
        );
        // A drive built from its parts has none until given one; a bad one is refused.
        let bare = Drive::from_output(r.motor.scaled(1.0, 1.0), r.gearbox, 0.9).unwrap();
        assert_eq!(bare.no_load_loss, 0.0);
        assert_eq!(
            bare.clone().with_no_load_loss(500.0).unwrap().no_load_loss,
            500.0
        );
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let e = bare.clone().with_no_load_loss(bad).unwrap_err().to_string();
            assert!(e.contains("no-load loss"), "{e}");
        }
        // A tabulated curve's rating is its largest effort·speed.
        let t = TabulatedCurve::new(&[(0.0, 100.0), (10.0, 100.0), (20.0, 40.0)]).unwrap();
        assert_relative_eq!(t.max_power(), 1000.0);
    }

    #[test]
    fn envelope_is_continuous_at_base_speed() {
        let r = RatedCurve::reference_rotary();
        let below = r.max_effort(r.base_speed * (1.0 - 1e-12));
        let above = r.max_effort(r.base_speed * (1.0 + 1e-12));
        assert_relative_eq!(below, above, max_relative = 1e-9);
    }

    #[test]
    fn drive_output_reproduces_its_output_curve() {
        // from_output then max_output_effort recovers Table I (relative 1e-12) and is continuous
        // at the base speed.
        let d = Drive::reference_rotary();
        let r = RatedCurve::reference_rotary();
        for rpm in [10.0, 30.0, 80.0, 190.0, 191.0] {
            let w = crate::units::rpm(rpm);
            assert_relative_eq!(
                d.max_output_effort(w),
                r.max_effort(w),
                max_relative = 1e-12
            );
        }
        assert_relative_eq!(d.max_output_speed(), r.max_speed, max_relative = 1e-12);
        // Motor: 9000/(25·0.95) = 378.95 N·m at 750 rpm.
        let DriveCurve::ConstantPower(m) = &d.motor else {
            panic!("constant power preset")
        };
        assert_relative_eq!(m.rated_effort, 378.947, max_relative = 1e-5);
        assert_relative_eq!(m.base_speed, crate::units::rpm(750.0), max_relative = 1e-12);
        let b = d.max_output_effort(r.base_speed * (1.0 - 1e-12));
        let a = d.max_output_effort(r.base_speed * (1.0 + 1e-12));
        assert_relative_eq!(a, b, max_relative = 1e-9);
        assert_eq!(d.limit_kind(crate::units::rpm(20.0)), LimitKind::Effort);
        assert_eq!(d.limit_kind(crate::units::rpm(100.0)), LimitKind::Power);
        assert_eq!(d.limit_kind(crate::units::rpm(200.0)), LimitKind::Speed);
    }

    #[test]
    fn electrical_power_for_an_operating_point() {
        // Rotary 5000 N·m at 50 rpm: P = 26 180 W; input P/(0.95·0.93) = 29 632 W plus the
        // no-load 707 W (1e-4).
        let d = Drive::reference_rotary();
        let w = crate::units::rpm(50.0);
        let p = d.operating_point(5000.0, w);
        assert_relative_eq!(p.output_power, 26_179.9, max_relative = 1e-4);
        assert_relative_eq!(p.electrical_power, 29_632.0 + 706.86, max_relative = 1e-4);
        assert_relative_eq!(
            p.motor_torque * p.motor_speed * 0.95,
            p.output_power,
            max_relative = 1e-12
        );
        // Braking returns power, less the losses: −P·η_gb·η_m.
        assert_relative_eq!(
            d.electrical_power(-5000.0, w),
            -26_179.9 * 0.95 * 0.93,
            max_relative = 1e-4
        );
        // Losses are never negative: input ≥ output when motoring, |input| ≤ |output| braking.
        assert!(p.electrical_power >= p.output_power);
        // Utilisation of the preset at the same point: 5000/(28 274/5.236) = 0.926.
        assert_relative_eq!(
            p.utilisation,
            5000.0 / (9000.0 * 30.0 / 50.0),
            max_relative = 1e-12
        );
    }

    #[test]
    fn tabulated_curves_interpolate_and_refuse_jumps() {
        let t = TabulatedCurve::new(&[(0.0, 100.0), (10.0, 100.0), (20.0, 50.0)]).unwrap();
        assert_relative_eq!(t.max_effort(15.0), 75.0, max_relative = 1e-12);
        assert_relative_eq!(t.max_effort(5.0), 100.0, max_relative = 1e-12);
        assert_eq!(t.max_effort(21.0), 0.0);
        assert_eq!(t.limit_kind(5.0), LimitKind::Effort);
        assert_eq!(t.limit_kind(15.0), LimitKind::Power);
        let err = TabulatedCurve::new(&[(0.0, 100.0), (10.0, 100.0), (10.0, 60.0), (20.0, 50.0)])
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "drive curve is not continuous at speed 10: the effort jumps from 100 to 60"
        );
        assert!(matches!(
            TabulatedCurve::new(&[(0.0, 1.0), (5.0, 1.0), (3.0, 1.0)]),
            Err(Error::CurveNotIncreasing { index: 3, .. })
        ));
        assert!(matches!(
            TabulatedCurve::new(&[(0.0, -1.0), (5.0, 1.0)]),
            Err(Error::BadCurvePoint { index: 1, .. })
        ));
        // Through a gearbox: speeds divide, efforts multiply by i·η.
        let d = Drive::new(
            DriveCurve::Tabulated(t),
            Gearbox {
                ratio: 10.0,
                efficiency: 0.9,
            },
            0.95,
        )
        .unwrap();
        assert_relative_eq!(d.max_output_effort(1.5), 75.0 * 9.0, max_relative = 1e-12);
        assert!(matches!(
            Drive::new(
                DriveCurve::ConstantPower(RatedCurve::reference_mast()),
                Gearbox {
                    ratio: 1.0,
                    efficiency: 1.2
                },
                0.9
            ),
            Err(Error::Invalid { .. })
        ));
    }

    #[test]
    fn bad_envelopes_are_refused() {
        assert!(matches!(
            RatedCurve::new(-1.0, 1.0, 2.0),
            Err(Error::Invalid { .. })
        ));
        assert!(matches!(
            RatedCurve::new(1.0, 3.0, 2.0),
            Err(Error::BaseAboveMax { .. })
        ));
    }
}
