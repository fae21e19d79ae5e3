//! Raw values as written in a scenario: quantity strings with their units, plain numbers.

use crate::error::{ScenarioError, Source};
use edrill::units::{Dimension, parse_as};
use serde::{Deserialize, Deserializer, de};
use std::fmt;
use toml::Spanned;

/// A quantity as written, e.g. `"73 mm"`.
#[derive(Debug, Clone, PartialEq)]
pub struct QuantityText(pub String);

impl<'de> Deserialize<'de> for QuantityText {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl de::Visitor<'_> for V {
            type Value = QuantityText;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                write!(f, "a quantity with its unit in quotes, e.g. \"73 mm\"")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(QuantityText(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Err(E::custom(format!(
                    "the number {v} has no unit: write it as a string with its unit, e.g. \"{v} m\""
                )))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Err(E::custom(format!(
                    "the number {v} has no unit: write it as a string with its unit, e.g. \"{v} m\""
                )))
            }
        }
        d.deserialize_any(V)
    }
}

/// A quantity field.
pub type Q = Spanned<QuantityText>;

/// The sign a field must have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sign {
    /// Any finite value.
    Any,
    /// Zero or positive.
    NonNegative,
    /// Strictly positive.
    Positive,
}

/// An angle given as a pitch in percent, as a locator shows it (`"21 %"`: atan(0.21)), rad;
/// `None` for any other text or dimension.
fn pitch_percent(text: &str, dimension: Dimension) -> Option<f64> {
    if dimension != Dimension::ANGLE {
        return None;
    }
    let number = text.trim().strip_suffix('%')?.trim();
    let pitch: f64 = number.parse().ok().filter(|p: &f64| p.is_finite())?;
    Some((pitch / 100.0).atan())
}

impl Source<'_> {
    /// A required quantity in SI.
    pub fn quantity(
        &self,
        q: &Q,
        field: &str,
        dimension: Dimension,
        example: &str,
        sign: Sign,
    ) -> Result<f64, ScenarioError> {
        quantity_value(&q.get_ref().0, dimension, example, sign)
            .map_err(|e| self.error(q.span(), field, e))
    }

    /// A position along the bore: a length from the entry, or `"end"` for the bore's end
    /// (`bore_length`), which follows the bore when it is reshaped.
    pub fn position(&self, q: &Q, field: &str, bore_length: f64) -> Result<f64, ScenarioError> {
        if q.get_ref().0.trim() == "end" {
            return Ok(bore_length);
        }
        quantity_value(
            &q.get_ref().0,
            Dimension::LENGTH,
            "200 m",
            Sign::NonNegative,
        )
        .map_err(|e| {
            self.error(
                q.span(),
                field,
                format!("{e}; expected a length from the entry (\"200 m\") or \"end\""),
            )
        })
    }

    /// An optional quantity, `default` when absent.
    pub fn quantity_or(
        &self,
        q: &Option<Q>,
        field: &str,
        dimension: Dimension,
        example: &str,
        sign: Sign,
        default: f64,
    ) -> Result<f64, ScenarioError> {
        q.as_ref().map_or(Ok(default), |q| {
            self.quantity(q, field, dimension, example, sign)
        })
    }

    /// A plain number (dimensionless), finite, of the given sign and at most `max`.
    pub fn number(
        &self,
        n: &Spanned<f64>,
        field: &str,
        sign: Sign,
        max: Option<f64>,
    ) -> Result<f64, ScenarioError> {
        let v = *n.get_ref();
        if !v.is_finite() {
            return Err(self.error(n.span(), field, format!("{v} is not a finite number")));
        }
        let v = self.check_sign(v, n.span(), field, sign, &v.to_string())?;
        if let Some(max) = max.filter(|&max| v > max) {
            return Err(self.error(
                n.span(),
                field,
                format!("{v} is larger than the largest allowed value {max}"),
            ));
        }
        Ok(v)
    }

    /// One of the `allowed` words; the refusal lists them.
    pub fn choice<'a>(
        &self,
        value: &'a Spanned<String>,
        field: &str,
        allowed: &[&str],
    ) -> Result<&'a str, ScenarioError> {
        let v = value.get_ref().as_str();
        if allowed.contains(&v) {
            Ok(v)
        } else {
            Err(self.error(
                value.span(),
                field,
                format!("{v:?} is not one of: {}", allowed.join(", ")),
            ))
        }
    }

    /// An optional plain number, `default` when absent; finite and `ok`, or refused with
    /// "`value` `expected`".
    pub fn number_where(
        &self,
        n: &Option<Spanned<f64>>,
        field: &str,
        ok: impl Fn(f64) -> bool,
        expected: &str,
        default: f64,
    ) -> Result<f64, ScenarioError> {
        let Some(n) = n else { return Ok(default) };
        let v = *n.get_ref();
        if v.is_finite() && ok(v) {
            Ok(v)
        } else {
            Err(self.error(n.span(), field, format!("{v} {expected}")))
        }
    }

    /// An optional fraction in (0, 1] (an efficiency, a share), `default` when absent.
    pub fn fraction(
        &self,
        n: &Option<Spanned<f64>>,
        field: &str,
        default: f64,
    ) -> Result<f64, ScenarioError> {
        self.number_where(
            n,
            field,
            |v| v > 0.0 && v <= 1.0,
            "must lie in (0, 1]",
            default,
        )
    }

    fn check_sign(
        &self,
        value: f64,
        span: std::ops::Range<usize>,
        field: &str,
        sign: Sign,
        text: &str,
    ) -> Result<f64, ScenarioError> {
        signed(value, sign, text).map_err(|e| self.error(span, field, e))
    }
}

/// A quantity's text in SI, of the given sign (the refusal in words, without a place).
pub(crate) fn quantity_value(
    text: &str,
    dimension: Dimension,
    example: &str,
    sign: Sign,
) -> Result<f64, String> {
    let value = match pitch_percent(text, dimension) {
        Some(angle) => angle,
        None => parse_as(text, dimension, example).map_err(|e| e.to_string())?,
    };
    signed(value, sign, text)
}

fn signed(value: f64, sign: Sign, text: &str) -> Result<f64, String> {
    let ok = match sign {
        Sign::Any => true,
        Sign::NonNegative => value >= 0.0,
        Sign::Positive => value > 0.0,
    };
    if ok {
        return Ok(value);
    }
    let want = if sign == Sign::Positive {
        "positive"
    } else {
        "zero or positive"
    };
    Err(format!("{text:?} must be {want}"))
}
