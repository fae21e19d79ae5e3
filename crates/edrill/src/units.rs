//! Quantities with units: parsing `"73 mm"`, `"35 bar"`, `"10 kWh/m3"` into SI `f64`.
//!
//! A unit expression is a product of unit symbols, each with an optional integer power
//! (`m3`, `m^3`, `s-1`), separated by spaces, `*` or `·`, with at most one `/` (everything after it
//! is in the denominator). Each symbol has a scale to SI and a dimension over length, mass, time
//! and plane angle. Angle is kept as its own dimension so that `"12 m"` is refused where an angle
//! is expected; `rpm` is rev/min, i.e. angle per time.
//!
//! Electric current and temperature are dimensions too, for the cells of a battery pack (`Ah`,
//! `V`, `mΩ`, `F`, `J/K`, `W/K`); a temperature is a difference (`K`): an absolute temperature in
//! °C is affine and read where it is needed.
//!
//! Left out: affine units, prefixes on arbitrary symbols (each prefixed symbol is
//! listed), and the field-unit `ppg` ambiguity of mud weight (`ppg` is US gallons).

use crate::Error;
use std::fmt;

/// Exponents of length, mass, time, plane angle, electric current and temperature.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dimension {
    /// Exponent of length (m).
    pub length: i8,
    /// Exponent of mass (kg).
    pub mass: i8,
    /// Exponent of time (s).
    pub time: i8,
    /// Exponent of plane angle (rad).
    pub angle: i8,
    /// Exponent of electric current (A).
    pub current: i8,
    /// Exponent of temperature (K; differences only: an absolute °C is affine).
    pub temperature: i8,
}

impl Dimension {
    /// The dimension with these exponents of length, mass, time and angle.
    pub const fn new(length: i8, mass: i8, time: i8, angle: i8) -> Self {
        Self::electrical(length, mass, time, angle, 0, 0)
    }

    /// The dimension with these exponents of length, mass, time, angle, current and
    /// temperature.
    pub const fn electrical(
        length: i8,
        mass: i8,
        time: i8,
        angle: i8,
        current: i8,
        temperature: i8,
    ) -> Self {
        Self {
            length,
            mass,
            time,
            angle,
            current,
            temperature,
        }
    }
    /// Dimensionless (ratios, fractions, `%`).
    pub const NONE: Self = Self::new(0, 0, 0, 0);
    /// Length, m.
    pub const LENGTH: Self = Self::new(1, 0, 0, 0);
    /// Mass, kg.
    pub const MASS: Self = Self::new(0, 1, 0, 0);
    /// Time, s.
    pub const TIME: Self = Self::new(0, 0, 1, 0);
    /// Plane angle, rad.
    pub const ANGLE: Self = Self::new(0, 0, 0, 1);
    /// Area, m².
    pub const AREA: Self = Self::new(2, 0, 0, 0);
    /// Speed, m/s.
    pub const SPEED: Self = Self::new(1, 0, -1, 0);
    /// Angular speed, rad/s (`rpm` is one).
    pub const ANGULAR_SPEED: Self = Self::new(0, 0, -1, 1);
    /// Force, N.
    pub const FORCE: Self = Self::new(1, 1, -2, 0);
    /// Force per length, N/m (weight per metre of a string or pipe).
    pub const FORCE_PER_LENGTH: Self = Self::new(0, 1, -2, 0);
    /// Torque, N·m (same dimension as energy).
    pub const TORQUE: Self = Self::new(2, 1, -2, 0);
    /// Energy, J (same dimension as torque).
    pub const ENERGY: Self = Self::new(2, 1, -2, 0);
    /// Power, W.
    pub const POWER: Self = Self::new(2, 1, -3, 0);
    /// Pressure, stress and specific energy (J/m³ = Pa).
    pub const PRESSURE: Self = Self::new(-1, 1, -2, 0);
    /// Density, kg/m³.
    pub const DENSITY: Self = Self::new(-3, 1, 0, 0);
    /// Volumetric flow rate, m³/s.
    pub const FLOW_RATE: Self = Self::new(3, 0, -1, 0);
    /// Dynamic viscosity, Pa·s.
    pub const VISCOSITY: Self = Self::new(-1, 1, -1, 0);
    /// Mass moment of inertia, kg·m².
    pub const INERTIA: Self = Self::new(2, 1, 0, 0);
    /// Pressure per length, Pa/m (hydraulic gradient, Bekker k_φ for n = 1 ...).
    pub const PRESSURE_PER_LENGTH: Self = Self::new(-2, 1, -2, 0);
    /// Rotational damping, N·m·s/rad.
    pub const ROTARY_DAMPING: Self = Self::new(2, 1, -1, -1);
    /// Torsional stiffness, N·m/rad.
    pub const ROTARY_STIFFNESS: Self = Self::new(2, 1, -2, -1);
    /// Electric current, A.
    pub const CURRENT: Self = Self::electrical(0, 0, 0, 0, 1, 0);
    /// Electric charge, C = A·s (`Ah` is one).
    pub const CHARGE: Self = Self::electrical(0, 0, 1, 0, 1, 0);
    /// Voltage, V = W/A.
    pub const VOLTAGE: Self = Self::electrical(2, 1, -3, 0, -1, 0);
    /// Electric resistance, Ω = V/A.
    pub const RESISTANCE: Self = Self::electrical(2, 1, -3, 0, -2, 0);
    /// Capacitance, F = C/V.
    pub const CAPACITANCE: Self = Self::electrical(-2, -1, 4, 0, 2, 0);
    /// Heat capacity, J/K.
    pub const HEAT_CAPACITY: Self = Self::electrical(2, 1, -2, 0, 0, -1);
    /// Thermal conductance, W/K.
    pub const THERMAL_CONDUCTANCE: Self = Self::electrical(2, 1, -3, 0, 0, -1);

    fn mul(self, other: Self, power: i8) -> Self {
        Self::electrical(
            self.length + other.length * power,
            self.mass + other.mass * power,
            self.time + other.time * power,
            self.angle + other.angle * power,
            self.current + other.current * power,
            self.temperature + other.temperature * power,
        )
    }

    /// A name an engineer recognises, for error messages.
    pub fn describe(self) -> String {
        let known: [(Self, &str); 26] = [
            (Self::NONE, "a plain number"),
            (Self::LENGTH, "a length"),
            (Self::MASS, "a mass"),
            (Self::TIME, "a time"),
            (Self::ANGLE, "an angle"),
            (Self::AREA, "an area"),
            (Self::SPEED, "a speed"),
            (Self::ANGULAR_SPEED, "a rotary speed"),
            (Self::FORCE, "a force"),
            (Self::FORCE_PER_LENGTH, "a force per length"),
            (Self::TORQUE, "a torque or energy"),
            (Self::POWER, "a power"),
            (Self::PRESSURE, "a pressure or specific energy"),
            (Self::DENSITY, "a density"),
            (Self::FLOW_RATE, "a flow rate"),
            (Self::VISCOSITY, "a dynamic viscosity"),
            (Self::INERTIA, "a rotational inertia"),
            (Self::ROTARY_DAMPING, "a rotary damping"),
            (Self::ROTARY_STIFFNESS, "a torsional stiffness"),
            (Self::CURRENT, "a current"),
            (Self::CHARGE, "a charge"),
            (Self::VOLTAGE, "a voltage"),
            (Self::RESISTANCE, "a resistance"),
            (Self::CAPACITANCE, "a capacitance"),
            (Self::HEAT_CAPACITY, "a heat capacity"),
            (Self::THERMAL_CONDUCTANCE, "a thermal conductance"),
        ];
        known
            .iter()
            .find(|(d, _)| *d == self)
            .map(|(_, n)| (*n).to_string())
            .unwrap_or_else(|| format!("a quantity of dimension {self}"))
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        for (sym, e) in [
            ("m", self.length),
            ("kg", self.mass),
            ("s", self.time),
            ("rad", self.angle),
            ("A", self.current),
            ("K", self.temperature),
        ] {
            match e {
                0 => {}
                1 => parts.push(sym.to_string()),
                _ => parts.push(format!("{sym}^{e}")),
            }
        }
        if parts.is_empty() {
            write!(f, "1")
        } else {
            write!(f, "{}", parts.join("·"))
        }
    }
}

const G0: f64 = 9.806_65;
const FT: f64 = 0.3048;
const INCH: f64 = 0.0254;
const LBF: f64 = 4.448_221_615_260_5;
const US_GAL: f64 = 3.785_411_784e-3;
const REV: f64 = std::f64::consts::TAU;

/// Unit symbols: (symbol, scale to SI, dimension).
const UNITS: &[(&str, f64, Dimension)] = &[
    // length
    ("m", 1.0, Dimension::LENGTH),
    ("mm", 1e-3, Dimension::LENGTH),
    ("cm", 1e-2, Dimension::LENGTH),
    ("dm", 0.1, Dimension::LENGTH),
    ("km", 1e3, Dimension::LENGTH),
    ("ft", FT, Dimension::LENGTH),
    ("in", INCH, Dimension::LENGTH),
    ("yd", 0.9144, Dimension::LENGTH),
    // mass
    ("kg", 1.0, Dimension::MASS),
    ("g", 1e-3, Dimension::MASS),
    ("t", 1e3, Dimension::MASS),
    ("lb", 0.453_592_37, Dimension::MASS),
    // time
    ("s", 1.0, Dimension::TIME),
    ("ms", 1e-3, Dimension::TIME),
    ("min", 60.0, Dimension::TIME),
    ("h", 3600.0, Dimension::TIME),
    ("day", 86400.0, Dimension::TIME),
    // angle
    ("rad", 1.0, Dimension::ANGLE),
    ("deg", std::f64::consts::PI / 180.0, Dimension::ANGLE),
    ("°", std::f64::consts::PI / 180.0, Dimension::ANGLE),
    ("rev", REV, Dimension::ANGLE),
    // rotary speed
    ("rpm", REV / 60.0, Dimension::ANGULAR_SPEED),
    // frequency (cycles per second: no angle dimension)
    ("Hz", 1.0, Dimension::new(0, 0, -1, 0)),
    // force
    ("N", 1.0, Dimension::FORCE),
    ("kN", 1e3, Dimension::FORCE),
    ("MN", 1e6, Dimension::FORCE),
    ("daN", 10.0, Dimension::FORCE),
    // WITS's metric hook load and weight on bit (KDN).
    ("kdaN", 1e4, Dimension::FORCE),
    ("lbf", LBF, Dimension::FORCE),
    ("klbf", 1e3 * LBF, Dimension::FORCE),
    ("kgf", G0, Dimension::FORCE),
    ("tf", 1e3 * G0, Dimension::FORCE),
    // pressure
    ("Pa", 1.0, Dimension::PRESSURE),
    ("kPa", 1e3, Dimension::PRESSURE),
    ("MPa", 1e6, Dimension::PRESSURE),
    ("GPa", 1e9, Dimension::PRESSURE),
    ("bar", 1e5, Dimension::PRESSURE),
    ("mbar", 1e2, Dimension::PRESSURE),
    ("psi", LBF / (INCH * INCH), Dimension::PRESSURE),
    ("ksi", 1e3 * LBF / (INCH * INCH), Dimension::PRESSURE),
    // energy
    ("J", 1.0, Dimension::ENERGY),
    ("kJ", 1e3, Dimension::ENERGY),
    ("MJ", 1e6, Dimension::ENERGY),
    ("Wh", 3600.0, Dimension::ENERGY),
    ("kWh", 3.6e6, Dimension::ENERGY),
    ("MWh", 3.6e9, Dimension::ENERGY),
    // power
    ("W", 1.0, Dimension::POWER),
    ("kW", 1e3, Dimension::POWER),
    ("MW", 1e6, Dimension::POWER),
    ("hp", 745.699_871_582_270_2, Dimension::POWER),
    // volume and flow
    ("L", 1e-3, Dimension::new(3, 0, 0, 0)),
    ("l", 1e-3, Dimension::new(3, 0, 0, 0)),
    ("gal", US_GAL, Dimension::new(3, 0, 0, 0)),
    ("bbl", 0.158_987_294_928, Dimension::new(3, 0, 0, 0)),
    ("gpm", US_GAL / 60.0, Dimension::FLOW_RATE),
    ("lpm", 1e-3 / 60.0, Dimension::FLOW_RATE),
    // viscosity
    ("P", 0.1, Dimension::VISCOSITY),
    ("cP", 1e-3, Dimension::VISCOSITY),
    // density shorthands
    ("ppg", 0.453_592_37 / US_GAL, Dimension::DENSITY),
    ("sg", 1000.0, Dimension::DENSITY),
    // electrical (the cells of an equivalent-circuit pack)
    ("A", 1.0, Dimension::CURRENT),
    ("mA", 1e-3, Dimension::CURRENT),
    ("kA", 1e3, Dimension::CURRENT),
    ("C", 1.0, Dimension::CHARGE),
    ("Ah", 3600.0, Dimension::CHARGE),
    ("mAh", 3.6, Dimension::CHARGE),
    ("V", 1.0, Dimension::VOLTAGE),
    ("mV", 1e-3, Dimension::VOLTAGE),
    ("kV", 1e3, Dimension::VOLTAGE),
    ("Ohm", 1.0, Dimension::RESISTANCE),
    ("ohm", 1.0, Dimension::RESISTANCE),
    ("Ω", 1.0, Dimension::RESISTANCE),
    ("mOhm", 1e-3, Dimension::RESISTANCE),
    ("mohm", 1e-3, Dimension::RESISTANCE),
    ("mΩ", 1e-3, Dimension::RESISTANCE),
    ("F", 1.0, Dimension::CAPACITANCE),
    ("mF", 1e-3, Dimension::CAPACITANCE),
    ("kF", 1e3, Dimension::CAPACITANCE),
    // temperature difference (J/K, W/K; an absolute temperature in °C is affine: not here)
    ("K", 1.0, Dimension::electrical(0, 0, 0, 0, 0, 1)),
    // dimensionless
    ("%", 0.01, Dimension::NONE),
];

/// A value in SI with its dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// The value in SI units.
    pub value: f64,
    /// Its dimension.
    pub dimension: Dimension,
}

/// Parse `"<number> <unit expression>"` into SI.
pub fn parse_quantity(text: &str) -> Result<Quantity, Error> {
    let trimmed = text.trim();
    let number_end = trimmed
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '+'
                || c == '-'
                || ((c == 'e' || c == 'E')
                    && i > 0
                    && trimmed[i + 1..]
                        .chars()
                        .next()
                        .is_some_and(|n| n.is_ascii_digit() || n == '-' || n == '+')))
        })
        .map(|(i, _)| i)
        .unwrap_or(trimmed.len());
    let (number, unit) = trimmed.split_at(number_end);
    let lower = trimmed.to_ascii_lowercase();
    if lower.starts_with("nan") || lower.starts_with("inf") || lower.starts_with("-inf") {
        return Err(Error::NotFiniteText(text.to_string()));
    }
    let value: f64 = number
        .parse()
        .map_err(|_| Error::NoNumber(text.to_string()))?;
    if !value.is_finite() {
        return Err(Error::NotFiniteText(text.to_string()));
    }
    let (scale, dimension) = parse_unit(unit, text)?;
    Ok(Quantity {
        value: value * scale,
        dimension,
    })
}

/// Parse a quantity and check its dimension; `example` is shown in the error.
pub fn parse_as(text: &str, expected: Dimension, example: &str) -> Result<f64, Error> {
    let q = parse_quantity(text)?;
    if q.dimension != expected {
        return Err(Error::WrongDimension {
            text: text.to_string(),
            found: q.dimension.describe(),
            expected: expected.describe(),
            example: example.to_string(),
        });
    }
    Ok(q.value)
}

fn parse_unit(unit: &str, text: &str) -> Result<(f64, Dimension), Error> {
    let mut scale = 1.0;
    let mut dim = Dimension::NONE;
    let mut parts = unit.split('/');
    let numerator = parts.next().unwrap_or("");
    let denominator = parts.next();
    if parts.next().is_some() {
        return Err(Error::TwoSlashes(text.to_string()));
    }
    for (group, sign) in [(numerator, 1i8), (denominator.unwrap_or(""), -1i8)] {
        for token in group
            .split(|c: char| c.is_whitespace() || c == '*' || c == '·' || c == '.')
            .filter(|t| !t.is_empty())
        {
            let (symbol, power) = split_power(token);
            let &(_, s, d) =
                UNITS
                    .iter()
                    .find(|(n, _, _)| *n == symbol)
                    .ok_or_else(|| Error::UnknownUnit {
                        symbol: token.to_string(),
                        text: text.to_string(),
                        suggestion: closest(symbol, UNITS.iter().map(|u| u.0)),
                    })?;
            let p = power * sign;
            scale *= s.powi(p as i32);
            dim = dim.mul(d, p);
        }
    }
    Ok((scale, dim))
}

/// `m3` → (`m`, 3), `m^-1` → (`m`, -1), `m²` → (`m`, 2).
fn split_power(token: &str) -> (&str, i8) {
    for (sup, p) in [("²", 2), ("³", 3)] {
        if let Some(base) = token.strip_suffix(sup) {
            return (base, p);
        }
    }
    let body = token.trim_end_matches(|c: char| c.is_ascii_digit() || c == '-');
    let suffix = token[body.len()..].trim_start_matches('^');
    let body = body.trim_end_matches('^');
    match suffix.parse::<i8>() {
        Ok(p) if !suffix.is_empty() && !body.is_empty() => (body, p),
        _ => (token.trim_end_matches('^'), 1),
    }
}

/// The candidate closest to a misspelt `word`, for a refusal's "did you mean": the most
/// similar by the normalised Damerau–Levenshtein distance (strsim; a swap of two letters is one
/// edit), at 0.6 or more, case aside.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let word = word.to_lowercase();
    candidates
        .into_iter()
        .map(|c| {
            (
                strsim::normalized_damerau_levenshtein(&word, &c.to_lowercase()),
                c,
            )
        })
        .filter(|(score, _)| *score >= 0.6)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

/// rpm to rad/s.
pub fn rpm(value: f64) -> f64 {
    value * REV / 60.0
}

/// rad/s to rpm.
pub fn to_rpm(omega: f64) -> f64 {
    omega * 60.0 / REV
}

/// Standard gravity, m/s².
pub const GRAVITY: f64 = G0;

/// 0 °C, K.
pub const ZERO_CELSIUS: f64 = 273.15;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn si(text: &str) -> f64 {
        parse_quantity(text).unwrap().value
    }

    #[test]
    fn common_units_convert_to_si() {
        // Exact conversion factors (NIST SP 811); tolerance: 1e-12 relative.
        let cases = [
            ("73 mm", 0.073),
            ("12 deg", 12f64.to_radians()),
            ("80 rpm", 80.0 * std::f64::consts::TAU / 60.0),
            ("35 bar", 35e5),
            ("10 kWh/m3", 3.6e7),
            ("200 N/m", 200.0),
            ("1 ft", 0.3048),
            ("2 in", 0.0508),
            ("1 lbf", 4.448_221_615_260_5),
            ("1 ft lbf", 1.355_817_948_331_400_4),
            ("1 ft·lbf", 1.355_817_948_331_400_4),
            ("1 psi", 6_894.757_293_168_361),
            ("1 gpm", 6.309_019_64e-5),
            ("0.6 m/min", 0.01),
            ("1100 kg/m3", 1100.0),
            ("1100 kg/m^3", 1100.0),
            ("1e3 N", 1000.0),
            ("5 km/h", 5.0 / 3.6),
            ("-3.5 kN", -3500.0),
            ("20 cP", 0.02),
            ("30 %", 0.3),
        ];
        for (text, expected) in cases {
            assert_relative_eq!(si(text), expected, max_relative = 1e-12);
        }
    }

    #[test]
    fn electrical_units_convert_to_si_with_their_dimensions() {
        // 1 Ah = 3600 C; 1 mΩ = 1e-3 V/A; 1 kF; 1 kJ/K; a W/K is a (J/K)/s. Relative 1e-12.
        let cases = [
            ("100 Ah", 3.6e5, Dimension::CHARGE),
            ("50000 mAh", 1.8e5, Dimension::CHARGE),
            ("3.2 V", 3.2, Dimension::VOLTAGE),
            ("0.5 mΩ", 5e-4, Dimension::RESISTANCE),
            ("2 mOhm", 2e-3, Dimension::RESISTANCE),
            ("1000000 F", 1e6, Dimension::CAPACITANCE),
            ("1 kF", 1e3, Dimension::CAPACITANCE),
            ("2 kJ/K", 2e3, Dimension::HEAT_CAPACITY),
            ("10 W/K", 10.0, Dimension::THERMAL_CONDUCTANCE),
            ("200 A", 200.0, Dimension::CURRENT),
        ];
        for (text, value, dimension) in cases {
            let q = parse_quantity(text).unwrap();
            assert_relative_eq!(q.value, value, max_relative = 1e-12);
            assert_eq!(q.dimension, dimension, "{text}");
        }
        // The derived forms agree: V·A is a power, V/A a resistance, A·s a charge.
        assert_eq!(parse_quantity("1 V A").unwrap().dimension, Dimension::POWER);
        assert_eq!(
            parse_quantity("1 V/A").unwrap().dimension,
            Dimension::RESISTANCE
        );
        assert_eq!(
            parse_quantity("1 A s").unwrap().dimension,
            Dimension::CHARGE
        );
        let e = parse_as("100 Ah", Dimension::VOLTAGE, "3.2 V").unwrap_err();
        assert!(e.to_string().contains("a charge"), "{e}");
    }

    #[test]
    fn a_misspelt_unit_or_name_gets_the_closest() {
        let e = parse_quantity("80 rmp").unwrap_err().to_string();
        assert!(e.contains("did you mean \"rpm\""), "{e}");
        assert_eq!(
            closest("claystne", ["claystone", "clay"]),
            Some("claystone")
        );
        assert_eq!(
            closest("bend_raduis", ["bend_radius", "depth"]),
            Some("bend_radius")
        );
        assert_eq!(closest("xyz", ["claystone", "depth"]), None);
    }

    #[test]
    fn dimensions_are_tracked() {
        assert_eq!(
            parse_quantity("3000 N m").unwrap().dimension,
            Dimension::TORQUE
        );
        assert_eq!(
            parse_quantity("10 kWh/m3").unwrap().dimension,
            Dimension::PRESSURE
        );
        assert_eq!(
            parse_quantity("80 rpm").unwrap().dimension,
            Dimension::ANGULAR_SPEED
        );
        assert_eq!(
            parse_quantity("300 L/min").unwrap().dimension,
            Dimension::FLOW_RATE
        );
        assert_eq!(parse_quantity("0.35").unwrap().dimension, Dimension::NONE);
    }

    #[test]
    fn refusals_say_what_is_wrong() {
        let e = parse_as("73 kg", Dimension::LENGTH, "73 mm").unwrap_err();
        assert_eq!(
            e.to_string(),
            "\"73 kg\" is a mass, expected a length (e.g. \"73 mm\")"
        );
        assert!(matches!(
            parse_quantity("NaN m"),
            Err(Error::NotFiniteText(_))
        ));
        assert!(matches!(
            parse_quantity("inf m"),
            Err(Error::NotFiniteText(_))
        ));
        assert!(matches!(
            parse_quantity("12 furlong"),
            Err(Error::UnknownUnit { .. })
        ));
        assert!(matches!(parse_quantity("mm"), Err(Error::NoNumber(_))));
        assert!(matches!(
            parse_quantity("1 m/s/s"),
            Err(Error::TwoSlashes(_))
        ));
    }
}
