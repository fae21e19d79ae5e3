//! A locator's rod log read into [`edrill::bore::as_built::RodReading`]s: what the driller
//! wrote down (or the locator exported) rod by rod while the pilot was drilled.
//!
//! CSV with a header, `#` comments allowed, one rod per line in drilling order:
//! - the pitch at the rod's end, in the locator's convention (positive down): `pitch_percent`
//!   (`100·tan α`) or `pitch_deg`;
//! - optionally `rod` (the rod's number: 1, 2, … in order), `length_m` (else the scenario's
//!   `[rods]` length), `depth_m` (the depth the locator displayed) and `azimuth_deg` (clockwise
//!   from north; else the plan's).
//!
//! ```csv
//! rod,length_m,pitch_percent,depth_m
//! 1,3.0,19.5,0.6
//! 2,3.0,19.0,1.2
//! ```
//!
//! Refused, with the file, the line and the column: a missing or doubled pitch column, a cell
//! that is not a finite number, a pitch steeper than vertical, a rod numbered out of order, a
//! length not positive. Unknown columns are ignored.

use crate::error::ScenarioError;
use edrill::bore::as_built::RodReading;
use std::path::Path;

type R<T> = Result<T, ScenarioError>;

/// Read a rod log; `rod_length` is the scenario's rod length, for rows without their own.
pub fn load(path: &Path, rod_length: f64) -> R<Vec<RodReading>> {
    let (name, text) = crate::read_text(path)?;
    parse(&name, &text, rod_length)
}

/// Parse a rod log's text (module doc).
pub fn parse(name: &str, text: &str, rod_length: f64) -> R<Vec<RodReading>> {
    let (mut reader, err) = crate::files::csv_reader(name, text);
    let headers = reader
        .headers()
        .map_err(|e| err(1, "", e.to_string()))?
        .clone();
    let header_line = headers.position().map_or(1, |p| p.line() as usize);
    let column = |name: &str| headers.iter().position(|h| h.eq_ignore_ascii_case(name));
    let pitch = match (column("pitch_percent"), column("pitch_deg")) {
        (Some(k), None) => (k, true),
        (None, Some(k)) => (k, false),
        (Some(_), Some(_)) => {
            return Err(err(
                header_line,
                "pitch",
                "both pitch_percent and pitch_deg: keep one".into(),
            ));
        }
        (None, None) => {
            return Err(err(
                header_line,
                "pitch",
                format!(
                    "no pitch column: expected `pitch_percent` (100·tan of the angle, positive \
                     down) or `pitch_deg`, found `{}`",
                    headers.iter().collect::<Vec<_>>().join(",")
                ),
            ));
        }
    };
    let (rod, length_column, depth, azimuth) = (
        column("rod"),
        column("length_m"),
        column("depth_m"),
        column("azimuth_deg"),
    );
    let mut out = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            err(
                e.position().map_or(0, |p| p.line() as usize),
                "",
                e.to_string(),
            )
        })?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        let number = |k: Option<usize>| -> R<Option<f64>> {
            let Some(k) = k else { return Ok(None) };
            let cell = record.get(k).unwrap_or("");
            let field = &headers[k];
            match cell {
                "" => Ok(None),
                _ => cell
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .map(Some)
                    .ok_or_else(|| {
                        err(
                            line,
                            field,
                            format!("expected a finite number, found {cell:?}"),
                        )
                    }),
            }
        };
        let field = |k: Option<usize>| k.map_or("", |k| &headers[k]).to_string();
        if let Some(n) = number(rod)?
            && n != (out.len() + 1) as f64
        {
            return Err(err(
                line,
                &field(rod),
                format!(
                    "rod {n} where rod {} comes next: one rod per line, in order",
                    out.len() + 1
                ),
            ));
        }
        let p = number(Some(pitch.0))?
            .ok_or_else(|| err(line, &headers[pitch.0], "every rod needs its pitch".into()))?;
        let inclination = if pitch.1 {
            (p / 100.0).atan()
        } else {
            p.to_radians()
        };
        if inclination.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(err(
                line,
                &headers[pitch.0],
                format!("{p} is steeper than vertical"),
            ));
        }
        let length = number(length_column)?.unwrap_or(rod_length);
        if length <= 0.0 {
            return Err(err(
                line,
                &field(length_column),
                format!("a rod's length must be positive, got {length} m"),
            ));
        }
        out.push(RodReading {
            length,
            inclination,
            azimuth: number(azimuth)?.map(f64::to_radians),
            locator_depth: number(depth)?,
        });
    }
    if out.is_empty() {
        return Err(err(header_line, "", "the rod log has no rod".into()));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rod_log_is_read_in_percent_or_degrees_with_the_rods_default_length() {
        // 10 % is atan(0.1) (exact but for rounding, 1e-15); a row without its length takes
        // the scenario's.
        let r = parse(
            "rods.csv",
            "rod,length_m,pitch_percent,depth_m\n1,3,10,0.3\n2,,8,\n",
            4.5,
        )
        .unwrap();
        assert_eq!(r.len(), 2);
        assert!((r[0].inclination - 0.1f64.atan()).abs() < 1e-15);
        assert_eq!((r[0].length, r[1].length), (3.0, 4.5));
        assert_eq!((r[0].locator_depth, r[1].locator_depth), (Some(0.3), None));
        let d = parse("rods.csv", "pitch_deg,azimuth_deg\n-3,90\n", 3.0).unwrap();
        assert!((d[0].inclination + 3f64.to_radians()).abs() < 1e-15);
        assert!((d[0].azimuth.unwrap() - 90f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn bad_rod_logs_are_refused_at_their_line_and_column() {
        for (text, line, field) in [
            ("rod,depth_m\n1,2\n", 1, "pitch"),
            ("pitch_percent,pitch_deg\n1,1\n", 1, "pitch"),
            ("rod,pitch_percent\n1,10\n3,10\n", 3, "rod"),
            ("pitch_percent\n10\nsteep\n", 3, "pitch_percent"),
            ("pitch_deg\n95\n", 2, "pitch_deg"),
            ("pitch_percent,length_m\n10,0\n", 2, "length_m"),
            ("pitch_percent\n", 1, ""),
        ] {
            let e = parse("rods.csv", text, 3.0).unwrap_err();
            assert_eq!((e.line, e.field.as_str()), (line, field), "{text}: {e}");
        }
    }
}
