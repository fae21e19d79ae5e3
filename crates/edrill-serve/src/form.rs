//! The scenario as a form: its fields listed from its TOML text, and one field set in the text
//! with the file's layout and comments kept (`toml_edit`).
//!
//! `POST /api/form` answers every value of the text, in order: its dotted path (as a sweep or
//! Python's `Scenario.set` names it, `job.reaming[0].advance`), its section, the value as typed
//! (a string's content, else its TOML), its kind, its line and its trailing comment (the files'
//! hints: `# or "water" (ballast)`). `POST /api/set` writes one value: into a string field the
//! text as typed (`"4 m"`, `"4 furlong"`: the scenario's check then says what is wrong, at that
//! field); into any other, the text read as a TOML value when it is one.
//!
//! Left out: adding or removing a field or a section (the TOML pane does that).

use crate::api::{ApiError, Body};
use axum::Json;
use axum::http::StatusCode;
use edrill_scenario::sweep::{Segment, segments};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use toml_edit::{DocumentMut, Item};

/// One value of the scenario.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Field {
    /// The dotted path (`bore.design.depth`).
    pub path: String,
    /// The section it is listed under (`bore`, `soil.layers[1]`).
    pub section: String,
    /// The value as typed: a string's content, any other value's TOML.
    pub value: String,
    /// `string`, `integer`, `float`, `boolean`, `array` or `datetime`.
    pub kind: &'static str,
    /// Its 1-based line in the text.
    pub line: usize,
    /// Its trailing comment, without the `#`.
    pub comment: String,
}

fn not_toml(e: impl std::fmt::Display) -> ApiError {
    ApiError::new(
        StatusCode::UNPROCESSABLE_ENTITY,
        "scenario",
        format!("not TOML: {e}"),
    )
}

/// Every value of `text`, in the text's order.
pub fn fields_of(text: &str) -> Result<Vec<Field>, ApiError> {
    let doc = toml_edit::Document::parse(text).map_err(not_toml)?;
    let mut out = Vec::new();
    walk_table(doc.as_table(), "", "", &mut out, &Source { text });
    out.sort_by_key(|f| f.line);
    Ok(out)
}

/// The text's line of a span, and the text a span holds.
struct Source<'a> {
    text: &'a str,
}

impl Source<'_> {
    fn line(&self, span: Option<std::ops::Range<usize>>) -> usize {
        span.map_or(0, |s| {
            self.text[..s.start.min(self.text.len())]
                .matches('\n')
                .count()
                + 1
        })
    }

    fn raw(&self, raw: &toml_edit::RawString) -> String {
        raw.as_str()
            .or_else(|| raw.span().and_then(|r| self.text.get(r)))
            .unwrap_or_default()
            .to_string()
    }
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn walk_table(
    table: &dyn toml_edit::TableLike,
    prefix: &str,
    section: &str,
    out: &mut Vec<Field>,
    src: &Source,
) {
    for (key, item) in table.iter() {
        let path = join(prefix, key);
        match item {
            Item::Table(t) => walk_table(t, &path, &path, out, src),
            Item::ArrayOfTables(a) => {
                for (i, t) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    walk_table(t, &p, &p, out, src);
                }
            }
            Item::Value(v) => walk_value(v, &path, section, out, src),
            Item::None => {}
        }
    }
}

fn walk_value(
    value: &toml_edit::Value,
    path: &str,
    section: &str,
    out: &mut Vec<Field>,
    src: &Source,
) {
    use toml_edit::Value as V;
    match value {
        V::InlineTable(t) => {
            for (key, v) in t.iter() {
                walk_value(v, &join(path, key), section, out, src);
            }
        }
        V::Array(a) if !a.is_empty() && a.iter().all(|v| v.is_inline_table()) => {
            for (i, v) in a.iter().enumerate() {
                walk_value(v, &format!("{path}[{i}]"), section, out, src);
            }
        }
        v => {
            let (shown, kind) = match v {
                V::String(s) => (s.value().clone(), "string"),
                V::Integer(_) => (v.to_string(), "integer"),
                V::Float(_) => (v.to_string(), "float"),
                V::Boolean(_) => (v.to_string(), "boolean"),
                V::Datetime(_) => (v.to_string(), "datetime"),
                V::Array(_) | V::InlineTable(_) => (v.to_string(), "array"),
            };
            let comment = v.decor().suffix().map(|s| src.raw(s)).unwrap_or_default();
            let comment = comment.trim().trim_start_matches('#').trim().to_string();
            out.push(Field {
                path: path.to_string(),
                section: section.to_string(),
                value: shown.trim().to_string(),
                kind,
                line: src.line(v.span()),
                comment,
            });
        }
    }
}

/// `text` with the value at `path` set from `typed` (see the module's doc), its layout kept.
pub fn set_in(text: &str, path: &str, typed: &str) -> Result<String, ApiError> {
    let refuse = |m: String| {
        ApiError::new(
            StatusCode::UNPROCESSABLE_ENTITY,
            "invalid",
            format!("{path}: {m}"),
        )
    };
    let mut doc: DocumentMut = text.parse().map_err(not_toml)?;
    let segs = segments(path).ok_or_else(|| {
        refuse("not a scenario path: keys joined by dots, e.g. `job.reaming[0].advance`".into())
    })?;
    let target = find(doc.as_item_mut(), &segs)
        .ok_or_else(|| refuse("no such value in the scenario (add it in the TOML text)".into()))?;
    let mut new = match (&*target, typed.parse::<toml_edit::Value>()) {
        (toml_edit::Value::String(_), _) | (_, Err(_)) => toml_edit::Value::from(typed),
        (_, Ok(v)) => v,
    };
    *new.decor_mut() = target.decor().clone();
    *target = new;
    Ok(doc.to_string())
}

/// The value at `segs` below `item`.
fn find<'a>(item: &'a mut Item, segs: &[Segment]) -> Option<&'a mut toml_edit::Value> {
    let Some((first, rest)) = segs.split_first() else {
        return item.as_value_mut();
    };
    match (first, item) {
        (Segment::Key(k), Item::Table(t)) => find(t.get_mut(k)?, rest),
        (Segment::Index(i), Item::ArrayOfTables(a)) => {
            let (Segment::Key(k), rest) = rest.split_first()? else {
                return None;
            };
            find(a.get_mut(*i)?.get_mut(k)?, rest)
        }
        (_, Item::Value(v)) => find_value(v, segs),
        _ => None,
    }
}

/// The value at `segs` inside `value` (an inline table or an array).
fn find_value<'a>(
    value: &'a mut toml_edit::Value,
    segs: &[Segment],
) -> Option<&'a mut toml_edit::Value> {
    let Some((first, rest)) = segs.split_first() else {
        return Some(value);
    };
    match (first, value) {
        (Segment::Key(k), toml_edit::Value::InlineTable(t)) => find_value(t.get_mut(k)?, rest),
        (Segment::Index(i), toml_edit::Value::Array(a)) => find_value(a.get_mut(*i)?, rest),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"  # the name\n\n[bore]\ndesign = { depth = \"4 m\", length = \"150 m\" }  # keep me\n\n[[soil.layers]]\ntop = \"0 m\"\n\n[[soil.layers]]\ntop = \"3 m\"\nweights = [1, 2]\n\n[job]\nreaming = [\n  { diameter = \"200 mm\" },\n  { diameter = \"250 mm\" },\n]\nstep = 3\n";

    #[test]
    fn every_value_is_listed_in_order_with_its_line_and_comment() {
        let f = fields_of(TEXT).unwrap();
        let paths: Vec<&str> = f.iter().map(|f| f.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "name",
                "bore.design.depth",
                "bore.design.length",
                "soil.layers[0].top",
                "soil.layers[1].top",
                "soil.layers[1].weights",
                "job.reaming[0].diameter",
                "job.reaming[1].diameter",
                "job.step"
            ]
        );
        assert_eq!(
            (f[0].line, f[0].comment.as_str(), f[0].value.as_str()),
            (1, "the name", "x")
        );
        assert_eq!(
            (f[1].line, f[1].section.as_str(), f[1].value.as_str()),
            (4, "bore", "4 m")
        );
        assert_eq!((f[4].line, f[4].section.as_str()), (10, "soil.layers[1]"));
        assert_eq!((f[5].kind, f[5].value.as_str()), ("array", "[1, 2]"));
        assert_eq!((f[8].kind, f[8].value.as_str()), ("integer", "3"));
    }

    #[test]
    fn a_set_changes_that_value_only_and_keeps_the_comments() {
        let out = set_in(TEXT, "bore.design.depth", "5.5 m").unwrap();
        assert_eq!(out, TEXT.replace("\"4 m\"", "\"5.5 m\""));
        let out = set_in(TEXT, "job.reaming[1].diameter", "300 mm").unwrap();
        assert_eq!(out, TEXT.replace("\"250 mm\"", "\"300 mm\""));
        let out = set_in(TEXT, "soil.layers[1].top", "2 m").unwrap();
        assert_eq!(out, TEXT.replace("\"3 m\"", "\"2 m\""));
        // A number stays a number when typed as one; a word into a number field is a string,
        // which the scenario's check then refuses at that field.
        assert_eq!(
            set_in(TEXT, "job.step", "4").unwrap(),
            TEXT.replace("step = 3", "step = 4")
        );
        assert_eq!(
            set_in(TEXT, "job.step", "four").unwrap(),
            TEXT.replace("step = 3", "step = \"four\"")
        );
        assert_eq!(
            set_in(TEXT, "name", "4").unwrap(),
            TEXT.replace("\"x\"", "\"4\"")
        );
        for (path, why) in [
            ("bore.design.radius", "no such value"),
            ("job.reaming[2].diameter", "no such value"),
            ("bore..x", "not a scenario path"),
            ("bore", "no such value"),
        ] {
            let e = set_in(TEXT, path, "1").unwrap_err();
            assert!(
                e.message.contains(why) && e.message.starts_with(path),
                "{path}: {e:?}"
            );
        }
        assert!(
            set_in("a = [", "a", "1")
                .unwrap_err()
                .message
                .starts_with("not TOML")
        );
    }
}

/// What `POST /api/form` is sent.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormRequest {
    /// The scenario's TOML text.
    pub scenario: String,
}

/// `POST /api/form`: `{"fields": [...]}`.
pub async fn fields(Body(r): Body<FormRequest>) -> Result<Json<Value>, ApiError> {
    Ok(Json(json!({ "fields": fields_of(&r.scenario)? })))
}

/// What `POST /api/set` is sent.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetRequest {
    /// The scenario's TOML text.
    pub scenario: String,
    /// The field's dotted path.
    pub path: String,
    /// The value as typed.
    pub value: String,
}

/// `POST /api/set`: `{"scenario": TEXT}`, the text with the value set.
pub async fn set(Body(r): Body<SetRequest>) -> Result<Json<Value>, ApiError> {
    Ok(Json(
        json!({ "scenario": set_in(&r.scenario, &r.path, &r.value)? }),
    ))
}
