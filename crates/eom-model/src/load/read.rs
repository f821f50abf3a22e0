//! Reading the TOML into the raw model: unknown keys reported and dropped, serde's errors
//! in the words of the model format.

use std::ops::Range;

use super::contacts::ContactType;
use super::joints::JointType;
use super::kinds::Kind;
use super::loads::LoadType;
use super::shapes::ShapeType;
use crate::diag::Diagnostic;
use crate::names::nearest;
use crate::raw::RawModel;

/// An unknown key of the file.
pub(super) struct UnknownKey {
    pub(super) diagnostic: Diagnostic,
    /// The known key it probably misspells.
    pub(super) near: Option<String>,
    /// The span of the table it is in.
    pub(super) table: Range<usize>,
}

/// Reads the TOML into the raw model. An unknown key is reported, dropped and the reading
/// tried again, so that a misspelt key does not hide the model's other problems.
pub(super) fn parse_raw(source: &str) -> Result<(RawModel, Vec<UnknownKey>), Vec<Diagnostic>> {
    use serde::Deserialize;
    let parse = || toml::de::DeTable::parse(source).map_err(|e| vec![toml_diagnostic(source, &e)]);
    // A well-formed model is read once, from the table itself; only a model with an error
    // is read again (from a new parse, as the first reading took the table) to find it.
    if let Ok(raw) = RawModel::deserialize(toml::de::Deserializer::from(parse()?)) {
        return Ok((raw, Vec::new()));
    }
    let mut table = parse()?;
    let mut unknown: Vec<UnknownKey> = Vec::new();
    loop {
        let e = match RawModel::deserialize(toml::de::Deserializer::from(table.clone())) {
            Ok(raw) => return Ok((raw, unknown)),
            Err(e) => e,
        };
        let span = e.span().unwrap_or(0..0);
        let root = table.span();
        let removed = if e.message().starts_with("unknown field") {
            remove_key(table.get_mut(), &span, None, root)
        } else {
            None
        };
        if let Some((name, table_span)) = removed {
            let before = source.get(..span.start).unwrap_or("").trim_end();
            let header = if before.ends_with("[[") {
                Some(("[[", "]]"))
            } else if before.ends_with('[') {
                Some(("[", "]"))
            } else {
                None
            };
            unknown.push(unknown_key(e.message(), span, name, table_span, header));
            continue;
        }
        let d = toml_diagnostic(source, &e);
        // A missing `torque` after an unknown `torqe` in the same table says it again.
        let missing = e.message().strip_prefix("missing field ").map(|k| k.trim_matches('`'));
        let repeated = unknown
            .iter()
            .any(|u| u.near.is_some() && u.near.as_deref() == missing && u.table == span);
        let mut diags: Vec<Diagnostic> = unknown.into_iter().map(|u| u.diagnostic).collect();
        if !repeated {
            diags.push(d);
        }
        diags.sort_by_key(|d| (d.span.start, d.span.end));
        return Err(diags);
    }
}

/// Removes the key whose name is at `span` from `table` (itself at `at`) or a table inside
/// it. Returns the name of the array of tables or table it was in (`None`: the top level)
/// and that table's span, or `None` if there is no such key.
fn remove_key(
    table: &mut toml::de::DeTable<'_>,
    span: &Range<usize>,
    name: Option<&str>,
    at: Range<usize>,
) -> Option<(Option<String>, Range<usize>)> {
    let found = table.iter().find(|(k, _)| k.span() == *span).map(|(k, _)| k.get_ref().to_string());
    if let Some(key) = found {
        table.remove(key.as_str());
        return Some((name.map(str::to_string), at));
    }
    for (k, v) in table.iter_mut() {
        let v_span = v.span();
        let inner = match v.get_mut() {
            toml::de::DeValue::Table(t) => remove_key(t, span, Some(k.get_ref()), v_span),
            toml::de::DeValue::Array(items) => items.iter_mut().find_map(|item| {
                let item_span = item.span();
                match item.get_mut() {
                    toml::de::DeValue::Table(t) => {
                        remove_key(t, span, Some(k.get_ref()), item_span)
                    }
                    _ => None,
                }
            }),
            _ => None,
        };
        if inner.is_some() {
            return inner;
        }
    }
    None
}

/// `unknown field `x`, expected one of `a`, `b`` from serde, as a diagnostic that names the
/// table and suggests the nearest key (`header`: the brackets when the key names a table).
fn unknown_key(
    message: &str,
    span: Range<usize>,
    table: Option<String>,
    table_span: Range<usize>,
    header: Option<(&str, &str)>,
) -> UnknownKey {
    let mut quoted = message.split('`').skip(1).step_by(2);
    let key = quoted.next().unwrap_or("");
    let known: Vec<&str> = quoted.collect();
    let (place, keys) = match &table {
        None => (" at the top level".to_string(), "the top-level keys".to_string()),
        Some(t) => (format!(" in [[{t}]]"), format!("the keys of [[{t}]]")),
    };
    let near = nearest(key, known.iter().copied()).or_else(|| {
        // `body` for `bodies`
        let stem = key.trim_end_matches('y');
        known.iter().copied().find(|k| stem.len() >= 3 && k.starts_with(stem) && k.ends_with('s'))
    });
    let list = known.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
    let help = match near {
        Some(n) => {
            let (open, close) = header.unwrap_or(("", ""));
            format!("did you mean `{open}{n}{close}`? {keys} are {list}")
        }
        None if known.is_empty() => "this table takes no keys".to_string(),
        None => format!("{keys} are {list}"),
    };
    let message = match header {
        Some((open, close)) => format!("unknown table `{open}{key}{close}`"),
        None => format!("unknown key `{key}`{place}"),
    };
    UnknownKey {
        diagnostic: Diagnostic::new(message, span).help(help),
        near: near.map(str::to_string),
        table: table_span,
    }
}

/// A TOML syntax error or a serde error, with the wording of the model format.
fn toml_diagnostic(source: &str, e: &toml::de::Error) -> Diagnostic {
    let span = e.span().unwrap_or(0..0);
    let message = e.message().trim();
    let written = source.get(span.clone()).unwrap_or("").trim();
    if let Some(key) = message.strip_prefix("missing field ") {
        let key = key.trim_matches('`');
        let help = match key {
            "name" if span.start == 0 => {
                "add `name = \"...\"` at the top: an identifier in snake_case, e.g. `wheel_rod`"
                    .to_string()
            }
            "type" => {
                let types = match written {
                    "[[joints]]" => JointType::names(),
                    "[[contacts]]" => ContactType::names(),
                    "[[shapes]]" => ShapeType::names(),
                    _ => LoadType::names(),
                };
                format!("add `type = \"...\"`: one of {}", types.join(", "))
            }
            "value" => "add `value = ...`: a parameter's value is a finite number, a \
                        definition's an expression string"
                .to_string(),
            _ => add_key_help(key),
        };
        let what = if span.start == 0 { "the model has no" } else { "missing key" };
        return Diagnostic::new(format!("{what} `{key}`"), span).help(help);
    }
    if message == "duplicate key" {
        return Diagnostic::new(format!("duplicate key `{written}`"), span)
            .help("a key may be given only once in a table");
    }
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        let (found, expected) = rest.rsplit_once(", expected ").unwrap_or((rest, ""));
        let found = match found {
            "map" => "a table",
            "sequence" => "an array",
            other => other,
        };
        let scalar = !written.starts_with(['[', '{', '"', '\'']);
        let (expected, help) = match expected {
            "a string" if scalar && written == "0" => {
                ("an expression string", Some("expressions are strings: write `\"0\"`".to_string()))
            }
            "a string" if scalar => (
                "an expression string",
                Some(format!(
                    "expressions are strings: write `\"{written}\"`, or better the name of a \
                     parameter that has this value and a unit"
                )),
            ),
            "a string" => ("an expression string", None),
            "f64" => {
                let unquoted = written.trim_matches(['"', '\'']);
                let help = if unquoted.parse::<f64>().is_ok() {
                    format!("write the number without quotes: `{unquoted}`")
                } else {
                    "a parameter's value is a number in SI units; an expression of other names \
                     goes in a [[definitions]] table"
                        .to_string()
                };
                ("a number", Some(help))
            }
            "a sequence" if found == "a table" => (
                "an array of tables",
                Some(format!(
                    "write `[{written}]`, with double brackets: a model has a list of these"
                )),
            ),
            "a sequence" => (
                "an array",
                Some(
                    "write the vector as an array of two expression strings, e.g. \
                     `[\"0\", \"-g\"]`"
                        .to_string(),
                ),
            ),
            other => (other, None),
        };
        let d = Diagnostic::new(format!("invalid type: {found}, expected {expected}"), span);
        return match help {
            Some(h) => d.help(h),
            None => d,
        };
    }
    Diagnostic::new(message.to_string(), span)
}

/// The hint for a table that lacks `key`, when there is nothing more to say of it.
pub(super) fn add_key_help(key: &str) -> String {
    format!("add `{key} = ...`; see models/README.md for the keys each table takes")
}
