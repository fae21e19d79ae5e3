//! The data files a scenario names, parsed into plain numbers before any validation: a bore
//! survey (`md,inclination,azimuth`) and a tool-efficiency map
//! (`advance_m_per_min,rotary_rpm,efficiency`). Both are CSV with a header, `#` comments and
//! blank lines allowed; a refusal names the file, the line and the column. The model crate takes
//! the points, never the file.

use crate::error::ScenarioError;
use edrill::cutting::EfficiencyPoint;
use edrill::units::rpm;

type R<T> = Result<T, ScenarioError>;

/// A CSV data file's reader: a header, fields trimmed, `#` comments; and its refusal at a line
/// and field of the file `name`.
pub(crate) fn csv_reader<'a>(
    name: &'a str,
    text: &'a str,
) -> (
    csv::Reader<&'a [u8]>,
    impl Fn(usize, &str, String) -> ScenarioError + 'a,
) {
    let err = move |line: usize, field: &str, message: String| ScenarioError {
        file: name.to_string(),
        line,
        column: 0,
        field: field.to_string(),
        message,
    };
    let reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    (reader, err)
}

/// Rows of finite numbers under the exact header `columns`, in the file's units.
fn table<const N: usize>(name: &str, text: &str, columns: [&str; N]) -> R<Vec<([f64; N], usize)>> {
    let (mut reader, err) = csv_reader(name, text);
    let headers = reader
        .headers()
        .map_err(|e| err(1, "", e.to_string()))?
        .clone();
    if headers.iter().collect::<Vec<_>>() != columns {
        let line = headers.position().map_or(1, |p| p.line() as usize);
        return Err(err(
            line,
            "",
            format!(
                "the header must be `{}`, found `{}`",
                columns.join(","),
                headers.iter().collect::<Vec<_>>().join(",")
            ),
        ));
    }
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
        let mut values = [0.0; N];
        for (k, column) in columns.iter().enumerate() {
            let cell = record.get(k).unwrap_or("");
            values[k] = cell
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    err(
                        line,
                        column,
                        format!("expected a finite number, found {cell:?}"),
                    )
                })?;
        }
        out.push((values, line));
    }
    Ok(out)
}

/// A survey file: `[md, inclination, azimuth]` per station, in the units the scenario states.
pub(crate) fn survey(name: &str, text: &str) -> R<Vec<[f64; 3]>> {
    Ok(table(name, text, ["md", "inclination", "azimuth"])?
        .into_iter()
        .map(|(row, _)| row)
        .collect())
}

/// An efficiency-map file: the measured points in SI, each efficiency in (0, 1].
pub(crate) fn efficiency_points(name: &str, text: &str) -> R<Vec<EfficiencyPoint>> {
    table(
        name,
        text,
        ["advance_m_per_min", "rotary_rpm", "efficiency"],
    )?
    .into_iter()
    .map(|([advance, speed, efficiency], line)| {
        if efficiency > 0.0 && efficiency <= 1.0 {
            Ok(EfficiencyPoint {
                advance: advance / 60.0,
                rotary_speed: rpm(speed),
                efficiency,
            })
        } else {
            Err(ScenarioError {
                file: name.to_string(),
                line,
                column: 0,
                field: "efficiency".into(),
                message: format!("efficiency {efficiency} must lie in (0, 1]"),
            })
        }
    })
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use edrill::cutting::efficiency_map::illustrative_points;

    const SHIPPED: &str = include_str!("../../../scenarios/efficiency_map_illustrative.csv");

    #[test]
    fn the_shipped_map_file_holds_the_illustrative_points() {
        // Exact: the same decimal numbers scaled by the same factors.
        assert_eq!(
            efficiency_points("map.csv", SHIPPED).unwrap(),
            illustrative_points()
        );
    }

    #[test]
    fn bad_rows_are_refused_at_their_line_and_column() {
        let e = efficiency_points(
            "m.csv",
            "advance_m_per_min,rotary_rpm,efficiency\n0.2,40,0.3\n0.2,80,1.5\n",
        )
        .unwrap_err();
        assert_eq!(
            (e.file.as_str(), e.line, e.field.as_str()),
            ("m.csv", 3, "efficiency")
        );
        assert!(e.message.contains("must lie in (0, 1]"), "{}", e.message);
        let e = efficiency_points(
            "m.csv",
            "# note\nadvance_m_per_min,rotary_rpm,efficiency\n0.2,x,0.3\n",
        )
        .unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "rotary_rpm"));
        let e = survey("s.csv", "md,inc,azimuth\n0,0,0\n").unwrap_err();
        assert_eq!(e.line, 1);
        assert!(
            e.message.contains("md,inclination,azimuth"),
            "{}",
            e.message
        );
        let e = survey("s.csv", "md,inclination,azimuth\n0,0,0\n3,nan,0\n").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "inclination"));
    }
}
