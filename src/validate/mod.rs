//! The checks every file surfnav reads shares (robot files, scenarios) and the navigation scene repeats: a
//! value's range, with the field it came from, and where in the TOML text a parse error is, as the TOML path
//! of the key (`navigation.kappa.surface`) and a line and column.
//!
//! Every error here is one line that names the field first, so that the caller can wrap it in its own error
//! type without rewording it.

use std::fmt;

use serde::de::DeserializeOwned;
use toml::de::{DeTable, DeValue};

/// A value out of its range: the field it came from and what is wrong, with the value found.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct FieldError {
    /// The field, as a path into the file (`links[2].mass`, `surface.semi_axes[1]`).
    pub field: String,
    /// What is wrong with it, and the value found.
    pub message: String,
}

impl FieldError {
    /// An error about `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        FieldError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// `value` if it is finite (TOML writes `nan` and `inf`, and serde takes them as any other float).
pub fn finite(field: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FieldError::new(
            field,
            format!("must be finite, got {value}"),
        ))
    }
}

/// Every element finite; the first that is not is named `field[k]`.
pub fn finite_all(field: &str, values: &[f64]) -> Result<(), FieldError> {
    values
        .iter()
        .enumerate()
        .try_for_each(|(k, &v)| finite(&format!("{field}[{k}]"), v).map(|_| ()))
}

/// `value` if it is finite and > 0: a size, a stiffness, a rate, a gain.
pub fn positive(field: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FieldError::new(
            field,
            format!("must be finite and > 0, got {value}"),
        ))
    }
}

/// Every element finite and > 0; the first that is not is named `field[k]`.
pub fn positive_all(field: &str, values: &[f64]) -> Result<(), FieldError> {
    values
        .iter()
        .enumerate()
        .try_for_each(|(k, &v)| positive(&format!("{field}[{k}]"), v).map(|_| ()))
}

/// `value` if it is finite and ≥ 0: a force, a margin, a waiting time.
pub fn non_negative(field: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(FieldError::new(
            field,
            format!("must be finite and >= 0, got {value}"),
        ))
    }
}

/// `value` if it is finite and ≥ `min`; `why` says where the bound comes from.
pub fn at_least(field: &str, value: f64, min: f64, why: &str) -> Result<f64, FieldError> {
    if value.is_finite() && value >= min {
        Ok(value)
    } else {
        Err(FieldError::new(
            field,
            format!("must be finite and >= {min} ({why}), got {value}"),
        ))
    }
}

/// A TOML text that does not parse, or does not have the expected keys and types (an unknown, missing or
/// duplicate key, a string for a number, an array of the wrong length).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TomlError {
    /// The TOML path of the key the error is about (`belt.delta`, `obstacles[1].center[2]`), when the
    /// position tells it.
    pub field: Option<String>,
    /// 1-based line (0 when the parser gave no position).
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// The parser's message, on one line.
    pub message: String,
}

impl fmt::Display for TomlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.field {
            Some(field) => write!(
                f,
                "{field}: {} (line {}, column {})",
                self.message, self.line, self.column
            ),
            None => write!(
                f,
                "line {}, column {}: {}",
                self.line, self.column, self.message
            ),
        }
    }
}

impl std::error::Error for TomlError {}

impl TomlError {
    /// The error `error` that parsing `text` gave, with its TOML path and position.
    pub fn new(text: &str, error: &toml::de::Error) -> Self {
        let message = error.message().trim().replace('\n', " ");
        let (line, column) = toml_error_position(text, error);
        // An empty span is the whole document (serde's position of a key missing from the root table).
        let at = error
            .span()
            .filter(|span| !span.is_empty())
            .map(|span| span.start.min(text.len()));
        let mut field = at.and_then(|at| toml_path_at(text, at));
        // serde reports a missing key at the table that lacks it.
        if let Some(key) = backticked(&message, "missing field `") {
            field = Some(join(field.as_deref().unwrap_or(""), key));
        }
        TomlError {
            field,
            line,
            column,
            message,
        }
    }
}

/// Parses `text` as a `T`; a parse error names the TOML path it is about.
pub fn from_toml<T: DeserializeOwned>(text: &str) -> Result<T, TomlError> {
    toml::from_str(text).map_err(|error| TomlError::new(text, &error))
}

/// The 1-based line and column (in characters) where a TOML error starts in `text`, (0, 0) when the parser
/// gave no position.
fn toml_error_position(text: &str, error: &toml::de::Error) -> (usize, usize) {
    match error.span() {
        Some(span) => {
            let before = &text[..floor_char_boundary(text, span.start)];
            let line_start = before.rfind('\n').map_or(0, |k| k + 1);
            (
                before.matches('\n').count() + 1,
                before[line_start..].chars().count() + 1,
            )
        }
        None => (0, 0),
    }
}

/// The TOML path of the key or value at byte `at` of `text`: the deepest entry of the document whose key or
/// value covers it, else (a key the parser did not keep, such as the second of a duplicate pair) the table
/// the line is in, found from the headers above it, and the key written at `at`.
fn toml_path_at(text: &str, at: usize) -> Option<String> {
    let (root, _) = DeTable::parse_recoverable(text);
    path_in_table(root.get_ref(), at, "")
        .or_else(|| path_from_headers(text, at))
        .filter(|path| !path.is_empty())
}

fn path_in_table(table: &DeTable<'_>, at: usize, prefix: &str) -> Option<String> {
    table.iter().find_map(|(key, value)| {
        let path = join(prefix, key.get_ref());
        if key.span().contains(&at) {
            return Some(path);
        }
        path_in_value(value.get_ref(), value.span(), at, &path)
    })
}

/// A value's span covers its text (for a table with a header, only the header): deeper keys win.
fn path_in_value(
    value: &DeValue<'_>,
    span: std::ops::Range<usize>,
    at: usize,
    path: &str,
) -> Option<String> {
    let inner = match value {
        DeValue::Table(table) => path_in_table(table, at, path),
        DeValue::Array(array) => array.iter().enumerate().find_map(|(k, element)| {
            path_in_value(
                element.get_ref(),
                element.span(),
                at,
                &format!("{path}[{k}]"),
            )
        }),
        _ => None,
    };
    inner.or_else(|| span.contains(&at).then(|| path.to_owned()))
}

/// The path of byte `at` from the text alone: the last `[table]` header above it (or the header `at` is
/// in) and the bare key at `at`.
fn path_from_headers(text: &str, at: usize) -> Option<String> {
    let at = floor_char_boundary(text, at);
    let line_start = text[..at].rfind('\n').map_or(0, |k| k + 1);
    let line = text[line_start..].lines().next().unwrap_or("");
    if line.trim_start().starts_with('[') {
        return Some(header_path(line));
    }
    let table = text[..line_start]
        .lines()
        .rev()
        .find(|l| l.trim_start().starts_with('['))
        .map(header_path)
        .unwrap_or_default();
    let key: String = text[at..]
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == '-')
        .collect();
    Some(if key.is_empty() {
        table
    } else {
        join(&table, &key)
    })
}

/// `[a.b]` or `[[a]]` → `a.b`, `a` (a comment after the header dropped).
fn header_path(line: &str) -> String {
    let line = line.split('#').next().unwrap_or("");
    line.trim()
        .trim_start_matches('[')
        .trim_end_matches(']')
        .split('.')
        .map(|part| part.trim().trim_matches('"'))
        .collect::<Vec<_>>()
        .join(".")
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_owned()
    } else {
        format!("{prefix}.{key}")
    }
}

/// The text between `start` (which ends with a backtick) and the next backtick.
fn backticked<'a>(message: &'a str, start: &str) -> Option<&'a str> {
    message.strip_prefix(start)?.split('`').next()
}

fn floor_char_boundary(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct File {
        name: String,
        belt: Belt,
        navigation: Navigation,
        #[serde(default)]
        obstacles: Vec<Obstacle>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Belt {
        delta: f64,
        eps_e: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Navigation {
        kappa: Kappa,
        c: [f64; 3],
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Kappa {
        approach: f64,
        surface: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Obstacle {
        center: [f64; 3],
        radius: f64,
    }

    const TEXT: &str = "name = \"x\"\n\
        [belt]\n\
        delta = 0.02\n\
        eps_e = 0.5   # a comment\n\
        [navigation]\n\
        kappa = { approach = 4.0, surface = 8.0 }\n\
        c = [1.0, 2.0, 3.0]\n\
        [[obstacles]]\n\
        center = [0.0, 0.0, 0.0]\n\
        radius = 1.0\n\
        [[obstacles]]\n\
        center = [0.0, 0.0, 0.0]\n\
        radius = 1.0\n";

    /// The error of `TEXT` with the first `from` replaced by `to`.
    fn error_of(from: &str, to: &str) -> TomlError {
        assert!(TEXT.contains(from), "fixture {from:?}");
        let text = TEXT.replacen(from, to, 1);
        let error = from_toml::<File>(&text).expect_err("should be refused");
        assert!(!error.to_string().contains('\n'), "{error}");
        error
    }

    #[test]
    fn the_fixture_parses() {
        let file: File = from_toml(TEXT).unwrap();
        assert_eq!(file.obstacles.len(), 2);
    }

    #[test]
    fn errors_name_their_toml_path() {
        for (from, to, field, message) in [
            (
                "eps_e = 0.5",
                "eps_e = 0.5\nbogus = 1",
                "belt.bogus",
                "unknown field `bogus`",
            ),
            (
                "eps_e = 0.5   # a comment\n",
                "",
                "belt.eps_e",
                "missing field `eps_e`",
            ),
            (
                "eps_e = 0.5",
                "eps_e = 0.5\ndelta = 3",
                "belt.delta",
                "duplicate key",
            ),
            (
                "surface = 8.0",
                "surface = \"8\"",
                "navigation.kappa.surface",
                "invalid type",
            ),
            (
                ", surface = 8.0",
                "",
                "navigation.kappa.surface",
                "missing field",
            ),
            (
                "surface = 8.0",
                "surface = 8.0, tracking = 1",
                "navigation.kappa.tracking",
                "unknown",
            ),
            (
                "c = [1.0, 2.0, 3.0]",
                "c = []",
                "navigation.c",
                "invalid length 0",
            ),
            (
                "c = [1.0, 2.0, 3.0]",
                "c = [1.0, \"a\", 3.0]",
                "navigation.c[1]",
                "invalid type",
            ),
            (
                "radius = 1.0\n",
                "",
                "obstacles[0].radius",
                "missing field `radius`",
            ),
            (
                "[belt]\ndelta = 0.02\neps_e = 0.5   # a comment\n",
                "",
                "belt",
                "missing field `belt`",
            ),
            ("name = \"x\"", "name = 3", "name", "invalid type: integer"),
            (
                "[navigation]",
                "[belt]\n[navigation]",
                "belt",
                "duplicate key",
            ),
        ] {
            let error = error_of(from, to);
            assert_eq!(error.field.as_deref(), Some(field), "{error}");
            assert!(error.message.contains(message), "{error}");
            assert!(
                error.to_string().starts_with(&format!("{field}: ")),
                "{error}"
            );
        }
    }

    #[test]
    fn positions_are_one_based_lines_and_character_columns() {
        let error = error_of("surface = 8.0", "surface = \"8\"");
        assert_eq!((error.line, error.column), (6, 37));
        // A syntax error with no key to name still has its position.
        let text = "this is = not [ a file";
        let error = from_toml::<File>(text).unwrap_err();
        assert_eq!(error.line, 1);
        assert!(error.to_string().contains("line 1, column "), "{error}");
    }

    proptest::proptest! {
        /// Any text, TOML-like or not and multi-byte included, gives a parsed file or a one-line error,
        /// never a panic (the path finder slices the text at the parser's byte offsets).
        #[test]
        fn any_text_gives_one_line(text in "[a-z_=\\[\\]{}\",.# \n0-9é€-]{0,80}") {
            if let Err(error) = from_toml::<File>(&text) {
                proptest::prop_assert!(!error.to_string().contains('\n'), "{}", error);
            }
        }

        /// An edit anywhere in a valid file: the same.
        #[test]
        fn any_edit_of_a_valid_file_gives_one_line(at in 0..TEXT.len(), insert in "[a-z=\\[\"\n€]{0,4}") {
            let mut at = at;
            while !TEXT.is_char_boundary(at) {
                at -= 1;
            }
            let text = format!("{}{insert}{}", &TEXT[..at], &TEXT[at..]);
            if let Err(error) = from_toml::<File>(&text) {
                proptest::prop_assert!(!error.to_string().contains('\n'), "{}", error);
            }
        }
    }

    #[test]
    fn ranges() {
        assert_eq!(finite("a", 1.5), Ok(1.5));
        assert_eq!(
            finite("a", f64::NAN).unwrap_err().to_string(),
            "a: must be finite, got NaN"
        );
        assert_eq!(
            finite_all("g", &[0.0, f64::NEG_INFINITY])
                .unwrap_err()
                .to_string(),
            "g[1]: must be finite, got -inf"
        );
        assert_eq!(
            positive_all("axes", &[1.0, 0.0, 2.0])
                .unwrap_err()
                .to_string(),
            "axes[1]: must be finite and > 0, got 0"
        );
        assert!(positive("r", f64::INFINITY).is_err());
        assert_eq!(non_negative("f", 0.0), Ok(0.0));
        assert_eq!(
            non_negative("f", -1.0).unwrap_err().to_string(),
            "f: must be finite and >= 0, got -1"
        );
        assert_eq!(
            at_least("kappa", 1.5, 2.0, "why").unwrap_err().to_string(),
            "kappa: must be finite and >= 2 (why), got 1.5"
        );
        assert_eq!(at_least("kappa", 2.0, 2.0, "why"), Ok(2.0));
    }
}
