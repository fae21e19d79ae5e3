//! Errors that point at the file, line and field.

use std::fmt;
use std::ops::Range;

/// A refused scenario: where, which field, and what was expected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// The file (or the name of the embedded scenario).
    pub file: String,
    /// 1-based line; 0 when the error concerns the whole file.
    pub line: usize,
    /// 1-based column; 0 when unknown.
    pub column: usize,
    /// Dotted path of the field, e.g. `rods.outer_diameter`; empty when unknown.
    pub field: String,
    /// What was expected, in words.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
            if self.column > 0 {
                write!(f, ":{}", self.column)?;
            }
        }
        if self.field.is_empty() {
            write!(f, ": {}", self.message)
        } else {
            write!(f, ": field `{}`: {}", self.field, self.message)
        }
    }
}

impl std::error::Error for ScenarioError {}

/// A scenario's text, to turn byte spans into lines.
#[derive(Debug, Clone)]
pub struct Source<'a> {
    /// The file's name, for messages.
    pub name: &'a str,
    /// Its whole text.
    pub text: &'a str,
}

impl Source<'_> {
    /// (line, column), 1-based, of a byte offset.
    pub fn locate(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rfind('\n').map_or(offset, |i| offset - i - 1) + 1;
        (line, column)
    }

    /// An error at a span.
    pub fn error(
        &self,
        span: Range<usize>,
        field: &str,
        message: impl Into<String>,
    ) -> ScenarioError {
        let (line, column) = self.locate(span.start);
        ScenarioError {
            file: self.name.to_string(),
            line,
            column,
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// The dotted name of the table whose body holds `offset` (the nearest `[header]` above).
    pub fn table_at(&self, offset: usize) -> Option<String> {
        let offset = offset.min(self.text.len());
        self.text[..offset].lines().rev().find_map(|l| {
            let l = l.trim();
            l.starts_with('[')
                .then(|| l.trim_matches(|c| c == '[' || c == ']').trim().to_string())
        })
    }

    /// A key or a table given twice, named with its table.
    fn duplicate(&self, span: Range<usize>, text_at: &str) -> ScenarioError {
        let start = span.start.min(self.text.len());
        let line_start = self.text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line = self.text[line_start..].lines().next().unwrap_or("").trim();
        if line.starts_with('[') {
            let table = line
                .split('#')
                .next()
                .unwrap_or("")
                .trim()
                .trim_matches(|c| c == '[' || c == ']')
                .trim();
            return self.error(
                span,
                table,
                format!("duplicate table `[{table}]`: each table is given once"),
            );
        }
        let key = text_at.trim_matches('"');
        let field = match self.table_at(line_start) {
            Some(t) if !t.is_empty() => format!("{t}.{key}"),
            _ => key.to_string(),
        };
        self.error(
            span,
            &field,
            format!("duplicate key `{key}`: each key is given once in its table"),
        )
    }

    /// A TOML syntax or shape error, with the field named where it can be.
    pub fn from_toml(&self, e: &toml::de::Error) -> ScenarioError {
        let span = e.span().unwrap_or(0..0);
        let message = e.message().to_string();
        let key = message
            .strip_prefix("unknown field `")
            .or_else(|| message.strip_prefix("missing field `"))
            .and_then(|rest| rest.split('`').next())
            .map(str::to_string);
        let text_at = self.text.get(span.clone()).unwrap_or("").trim();
        if message.starts_with("duplicate key") {
            return self.duplicate(span, text_at);
        }
        let table = if text_at.starts_with('[') {
            Some(
                text_at
                    .trim_matches(|c| c == '[' || c == ']')
                    .trim()
                    .to_string(),
            )
        } else {
            self.table_at(span.start)
        };
        let field = match (table, key) {
            (Some(t), Some(k)) => format!("{t}.{k}"),
            (None, Some(k)) => k,
            (Some(t), None) => {
                // A bad value: name its key from the line it sits on.
                let line_start = self.text[..span.start].rfind('\n').map_or(0, |i| i + 1);
                let key = self.text[line_start..span.start]
                    .split('=')
                    .next()
                    .unwrap_or("")
                    .trim();
                if key.is_empty() || key.starts_with('[') {
                    t
                } else {
                    format!("{t}.{key}")
                }
            }
            // A bad value before any table: its key, from the line it sits on.
            (None, None) => {
                let line_start = self.text[..span.start.min(self.text.len())]
                    .rfind('\n')
                    .map_or(0, |i| i + 1);
                let before = &self.text[line_start..span.start.min(self.text.len())];
                match before.split_once('=') {
                    Some((key, _)) if !key.trim().is_empty() => key.trim().to_string(),
                    _ => String::new(),
                }
            }
        };
        let message = if message.starts_with("unknown field") {
            message.replacen("unknown field", "unknown key", 1)
        } else {
            message
        };
        self.error(span, &field, message)
    }
}
