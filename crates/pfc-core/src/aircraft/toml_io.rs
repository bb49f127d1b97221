//! Reading and writing an [`AircraftDef`] as TOML (feature `toml`).
//!
//! A TOML error names the field the way [`AircraftDef::validate`] does, by its path from the
//! document root, then says what is wrong and on which line:
//!
//! ```text
//! surfaces[0].flap_fractoin: unknown field, did you mean 'flap_fraction'? (line 21)
//! engine: duplicate key 'engine' (line 11)
//! mass: invalid type: string "heavy", expected f32 (line 1)
//! ```
//!
//! The path of a field that fails to deserialize comes from `serde_path_to_error`. A duplicate key
//! fails earlier, while the document is parsed, before any field has a type: its path is found from
//! the table headers (`[engine]`, `[[surfaces]]`) that precede it. An unknown field or an unknown
//! enum value is matched against the names serde expected, and the closest one is suggested when
//! it is at most [`MAX_SUGGESTION_DISTANCE`] edits away and the edits are at most a third of the
//! name. A syntax error, which belongs to no field, keeps the path `line N`.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;
use core::ops::Range;

use toml::de::{DeTable, DeValue};

use super::{AircraftDef, DefinitionError};

/// Most edits (insertions, deletions, substitutions, swaps of two neighbours) between an unknown
/// name and a known one for the known one to be suggested. Two catches the usual slips (a doubled,
/// missing or swapped letter, `chordd`, `flap_fractoin`) without suggesting an unrelated word.
const MAX_SUGGESTION_DISTANCE: usize = 2;

/// The path of the document root in an error, where there is no field to name.
const ROOT_PATH: &str = "<toml>";

impl AircraftDef {
    /// Parse a TOML definition. Omitted fields take their defaults; an unknown field, a duplicate
    /// key or a value of the wrong type is an error that names the field by its path and gives the
    /// line (see the module docs). The result is not yet validated: call [`AircraftDef::validate`].
    ///
    /// ```
    /// use pfc_core::aircraft::AircraftDef;
    /// let e = AircraftDef::from_toml_str("[[surfaces]]\nchordd = 1.5\n").unwrap_err();
    /// assert_eq!(
    ///     e.to_string(),
    ///     "surfaces[0].chordd: unknown field, did you mean 'chord'? (line 2)"
    /// );
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Self, DefinitionError> {
        let (root, errors) = DeTable::parse_recoverable(text);
        if let Some(e) = errors.first() {
            return Err(parse_error(text, root.get_ref(), e));
        }
        serde_path_to_error::deserialize(toml::Deserializer::from(root))
            .map_err(|e| deserialize_error(text, &e))
    }

    /// This definition as TOML, which [`AircraftDef::from_toml_str`] reads back to the same value.
    ///
    /// Fails (path `<toml>`, with the serializer's reason) only where TOML cannot hold a value, e.g.
    /// a non-finite number the serializer refuses.
    pub fn to_toml_string(&self) -> Result<String, DefinitionError> {
        toml::to_string(self).map_err(|e| DefinitionError::new(ROOT_PATH, e.to_string()))
    }
}

/// The line (from 1) of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// `reason (line N)`, or the bare reason when the error has no position.
fn with_line(text: &str, reason: &str, span: Option<Range<usize>>) -> String {
    match span {
        Some(s) => format!("{reason} (line {})", line_of(text, s.start)),
        None => reason.to_string(),
    }
}

/// An error of the typed pass: the field's path, the reason (with a suggestion for an unknown
/// name), the line.
fn deserialize_error(
    text: &str,
    e: &serde_path_to_error::Error<toml::de::Error>,
) -> DefinitionError {
    let inner = e.inner();
    let message = inner.message().trim();
    let path = field_path(e.path());
    let reason = match unknown_name(message) {
        Some(unknown) => {
            // serde_path_to_error ends the path at an unknown key, so the reason does not repeat
            // it; an unknown enum value's path ends at its field, so the reason names the value.
            let what = match unknown.kind {
                Unknown::Field => String::from("unknown field"),
                Unknown::Variant => format!("unknown value '{}'", unknown.name),
            };
            match suggestion(unknown.name, &unknown.expected) {
                Some(best) => format!("{what}, did you mean '{best}'?"),
                None if unknown.expected.is_empty() => what,
                None => format!("{what}, expected one of {}", quoted(&unknown.expected)),
            }
        }
        None => message.to_string(),
    };
    DefinitionError::new(path, with_line(text, &reason, inner.span()))
}

/// A field's path as TOML spells it: `surfaces[0].chord`, [`ROOT_PATH`] for the document itself.
fn field_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path.iter() {
        let key = match segment {
            Segment::Seq { index } => {
                out.push_str(&format!("[{index}]"));
                continue;
            }
            Segment::Map { key } => toml_key(key),
            Segment::Enum { variant } => toml_key(variant),
            Segment::Unknown => String::from("?"),
        };
        if !out.is_empty() {
            out.push('.');
        }
        out.push_str(&key);
    }
    if out.is_empty() {
        out.push_str(ROOT_PATH);
    }
    out
}

/// A key as a path names it: bare when TOML would write it bare (`chord`), quoted otherwise, so
/// that an empty key is `""` rather than nothing (`"" = 2` gave the path `""`, printed as an error
/// that named no field; found by the fuzzer, `fuzz/regressions/toml_definition/`).
fn toml_key(key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        key.to_string()
    } else {
        format!("{key:?}")
    }
}

/// An error of the parse: a duplicate key named with its path, or a syntax error at `line N`.
fn parse_error(text: &str, root: &DeTable<'_>, e: &toml::de::Error) -> DefinitionError {
    let message = e.message().trim();
    match e.span() {
        Some(span) if message == "duplicate key" => {
            let key = unquote(&text[span.clone()]);
            let path = duplicate_key_path(text, root, &span, &key);
            DefinitionError::new(
                path,
                with_line(text, &format!("duplicate key '{key}'"), Some(span)),
            )
        }
        Some(span) => DefinitionError::new(format!("line {}", line_of(text, span.start)), message),
        None => DefinitionError::new(ROOT_PATH, message),
    }
}

/// The path of a duplicate key at `span`: the header itself when the key is a table header's
/// (`[engine]` twice), else the key under the last header before it.
fn duplicate_key_path(text: &str, root: &DeTable<'_>, span: &Range<usize>, key: &str) -> String {
    let mut headers = Vec::new();
    collect_headers(text, root, "", &mut headers);
    let header = headers
        .iter()
        .filter(|(s, _)| s.start <= span.start)
        .max_by_key(|(s, path)| (s.start, path.len()));
    match header {
        Some((s, path)) if span.start < s.end => path.clone(),
        Some((_, path)) => format!("{path}.{}", dotted_key(text, span, key)),
        None => dotted_key(text, span, key),
    }
}

/// The whole dotted key (`engine.max_rpm = …`) ending at `span`, or the bare key where the line
/// holds more than a key before it (an inline table).
fn dotted_key(text: &str, span: &Range<usize>, key: &str) -> String {
    let line_start = text[..span.start].rfind('\n').map_or(0, |i| i + 1);
    let before = text[line_start..span.end].trim();
    if before.contains(['=', '{', ',', '[']) {
        return toml_key(key);
    }
    before
        .split('.')
        .map(|k| toml_key(&unquote(k.trim())))
        .collect::<Vec<_>>()
        .join(".")
}

/// Every table header of the document (`[a.b]`, each `[[a]]`), with its span and its path.
fn collect_headers(
    text: &str,
    table: &DeTable<'_>,
    prefix: &str,
    out: &mut Vec<(Range<usize>, String)>,
) {
    for (k, v) in table.iter() {
        let key = toml_key(k.get_ref());
        let path = if prefix.is_empty() {
            key
        } else {
            format!("{prefix}.{key}")
        };
        match v.get_ref() {
            DeValue::Table(t) => {
                if text[v.span()].starts_with('[') {
                    out.push((v.span(), path.clone()));
                }
                collect_headers(text, t, &path, out);
            }
            DeValue::Array(a) => {
                for (i, item) in a.iter().enumerate() {
                    if let DeValue::Table(t) = item.get_ref()
                        && text[item.span()].starts_with("[[")
                    {
                        let path = format!("{path}[{i}]");
                        out.push((item.span(), path.clone()));
                        collect_headers(text, t, &path, out);
                    }
                }
            }
            _ => {}
        }
    }
}

/// A key as written, without its quotes.
fn unquote(key: &str) -> String {
    key.trim().trim_matches(['"', '\'']).to_string()
}

/// serde's `unknown field `x`, expected one of `a`, `b`` (or `unknown variant …`), taken apart.
struct UnknownName<'a> {
    kind: Unknown,
    name: &'a str,
    expected: Vec<&'a str>,
}

/// What serde did not know.
enum Unknown {
    Field,
    Variant,
}

fn unknown_name(message: &str) -> Option<UnknownName<'_>> {
    let (kind, rest) = if let Some(rest) = message.strip_prefix("unknown field `") {
        (Unknown::Field, rest)
    } else {
        (Unknown::Variant, message.strip_prefix("unknown variant `")?)
    };
    let (name, rest) = rest.split_once('`')?;
    // The expected names are the back-quoted words after the name (none: "there are no fields").
    let expected = rest.split('`').skip(1).step_by(2).collect();
    Some(UnknownName {
        kind,
        name,
        expected,
    })
}

/// `'a', 'b', 'c'`.
fn quoted(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The known name closest to `unknown`, if it is close: at most [`MAX_SUGGESTION_DISTANCE`] edits
/// and at most a third of the unknown name's length (so that a short name is not "corrected" into
/// an unrelated one). The first of equally close names wins.
fn suggestion<'a>(unknown: &str, known: &[&'a str]) -> Option<&'a str> {
    let len = unknown.chars().count();
    known
        .iter()
        .map(|k| (edit_distance(unknown, k), *k))
        .filter(|&(d, _)| d <= MAX_SUGGESTION_DISTANCE && 3 * d <= len)
        .min_by_key(|&(d, _)| d)
        .map(|(_, k)| k)
}

/// The optimal-string-alignment distance: Levenshtein's insertions, deletions and substitutions,
/// plus the swap of two neighbouring characters as one edit.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // d[i][j]: distance between a[..i] and b[..j]; three rows are enough for the swap.
    let mut before: Vec<usize> = Vec::new();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut row = alloc::vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            row[j] = (prev[j] + 1).min(row[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                row[j] = row[j].min(before[j - 2] + 1);
            }
        }
        before = core::mem::replace(&mut prev, row);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use alloc::string::ToString;

    use super::{edit_distance, suggestion};

    #[test]
    fn edit_distance_counts_a_swap_as_one_edit() {
        assert_eq!(edit_distance("flap_fractoin", "flap_fraction"), 1);
        assert_eq!(edit_distance("chordd", "chord"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
    }

    #[test]
    fn an_empty_or_odd_key_is_quoted_in_the_path() {
        use crate::aircraft::AircraftDef;
        let e = AircraftDef::from_toml_str("\"\" = 2\n").unwrap_err();
        assert_eq!(e.path, "\"\"");
        assert!(
            e.reason
                .starts_with("unknown field, expected one of 'name'"),
            "{e}"
        );
        let e = AircraftDef::from_toml_str("[engine]\n\"max rpm\" = 1.0\n").unwrap_err();
        assert_eq!(e.path, "engine.\"max rpm\"");
        let e = AircraftDef::from_toml_str("\"\" = 1\n\"\" = 2\n").unwrap_err();
        assert_eq!(e.to_string(), "\"\": duplicate key '' (line 2)");
        // Bare keys read as before.
        let e = AircraftDef::from_toml_str("[[surfaces]]\nchordd = 1.5\n").unwrap_err();
        assert_eq!(e.path, "surfaces[0].chordd");
    }

    #[test]
    fn only_close_names_are_suggested() {
        let known = ["chord", "span", "name"];
        assert_eq!(suggestion("chordd", &known), Some("chord"));
        assert_eq!(suggestion("spam", &known), Some("span"));
        assert_eq!(suggestion("id", &known), None, "2 edits in 2 letters");
        assert_eq!(suggestion("wingspan", &known), None);
    }
}
