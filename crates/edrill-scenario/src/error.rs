//! Errors that point at the file, line and field.

use std::fmt;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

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

/// The dotted name of a `[table]` or `[[array]]` header line, its comment aside.
fn header(line: &str) -> Option<String> {
    let line = line.split('#').next().unwrap_or("").trim();
    let name = line.trim_matches(|c| c == '[' || c == ']').trim();
    (line.starts_with('[') && !name.is_empty()).then(|| name.to_string())
}

/// serde's and toml's words as an engineer reads them: "unknown key" with the closest known
/// one, "a number" for `f64`.
fn in_words(message: &str) -> String {
    if let Some(rest) = message.strip_prefix("unknown field `") {
        let (key, expected) = rest.split_once('`').unwrap_or((rest, ""));
        let known: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
        let hint = edrill::units::closest(key, known.iter().copied())
            .map_or(String::new(), |k| format!(" (did you mean `{k}`?)"));
        return format!("unknown key `{key}`{expected}{hint}");
    }
    let mut words = message.to_string();
    for (rust, plain) in [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected usize", "expected a whole number"),
        ("expected u64", "expected a whole number"),
        ("expected u32", "expected a whole number"),
        ("expected i64", "expected a whole number"),
        ("expected a boolean", "expected true or false"),
    ] {
        words = words.replace(rust, plain);
    }
    words
}

/// A scenario's text, to turn byte spans into lines.
#[derive(Debug, Clone)]
pub struct Source<'a> {
    /// The file's name, for messages.
    pub name: &'a str,
    /// Its whole text.
    pub text: &'a str,
    /// The folder the files it names must lie in, when it is confined to one
    /// ([`crate::parse_within`]); `None` lets it name any file.
    pub within: Option<&'a Path>,
}

impl<'a> Source<'a> {
    /// A scenario's text, free to name any file.
    pub fn new(name: &'a str, text: &'a str) -> Self {
        Source {
            name,
            text,
            within: None,
        }
    }

    /// The path of a file the scenario names at `file` (its `field`), relative to `base_dir`;
    /// refused when the scenario is confined to a folder and the file lies outside it (an
    /// absolute path, a `..`, or a symbolic link out).
    pub fn named_file(
        &self,
        base_dir: Option<&Path>,
        file: &toml::Spanned<String>,
        field: &str,
    ) -> Result<PathBuf, ScenarioError> {
        let path = base_dir.unwrap_or(Path::new(".")).join(file.get_ref());
        let Some(dir) = self.within else {
            return Ok(path);
        };
        let named = Path::new(file.get_ref());
        let outside = || {
            self.error(
                file.span(),
                field,
                format!(
                    "{:?} is outside the folder served: name a file in it, by a path relative to it",
                    file.get_ref()
                ),
            )
        };
        if named.is_absolute()
            || named
                .components()
                .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
        {
            return Err(outside());
        }
        // A symbolic link is followed to where it leads; a missing file is refused where it
        // is read.
        if let (Ok(real), Ok(dir)) = (path.canonicalize(), dir.canonicalize())
            && !real.starts_with(dir)
        {
            return Err(outside());
        }
        Ok(path)
    }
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
        self.text[..offset].lines().rev().find_map(header)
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
        // An unknown table's own header line names it under its parent table.
        let line_start = self.text[..span.start.min(self.text.len())]
            .rfind('\n')
            .map_or(0, |i| i + 1);
        let line = self.text[line_start..].lines().next().unwrap_or("");
        let table = match header(line) {
            Some(h)
                if key
                    .as_deref()
                    .is_some_and(|k| h == k || h.ends_with(&format!(".{k}"))) =>
            {
                h.rsplit_once('.').map(|(parent, _)| parent.to_string())
            }
            _ => header(text_at).or_else(|| self.table_at(span.start)),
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
        let message = match message.strip_prefix("missing field `") {
            Some(rest) => {
                let key = rest.split('`').next().unwrap_or(rest);
                let within = field.rsplit_once('.').map(|(t, _)| t);
                match within {
                    Some(t) => {
                        format!("[{t}] needs `{key}` (`edrill example reference` shows one)")
                    }
                    None => format!(
                        "the scenario needs `{key}`: a [{key}] section or a `{key} = …` key \
                         (`edrill example reference` shows every section in use)"
                    ),
                }
            }
            None => in_words(&message),
        };
        self.error(span, &field, message)
    }
}
