//! Expression strings parsed with their spans: a problem inside a string points at its
//! place in the file, through escapes and line continuations.

use std::ops::Range;

use eom_sym::{Exprs, Id, SymError};
use toml::Spanned;

use super::Loader;
use crate::diag::{Diagnostic, line_col};
use crate::names::{RESERVED, nearest};
use crate::raw::Text;

/// How deeply function calls may nest in one expression of a model, its definitions
/// substituted (`sin(sin(…))`): far beyond any mechanism, and a bound on the derivations'
/// work (issue 16: 250 nested sines took half a minute to derive).
pub(crate) const MAX_CALL_DEPTH: usize = 64;

impl Loader<'_> {
    /// The byte offset in the file of byte `offset` of a string value's text, following
    /// escapes and line-ending backslashes.
    fn source_offset(&self, t: &Text, offset: usize) -> usize {
        let map = string_map(self.src, t.span(), t.get_ref(), false)
            .or_else(|| string_map(self.src, t.span(), t.get_ref(), true));
        match map {
            Some(map) => match map.binary_search_by_key(&offset, |p| p.0) {
                Ok(k) => map[k].1,
                Err(k) => map[k.saturating_sub(1)].1,
            },
            // Not a string as expected: take the text as written after one quote.
            None => (t.span().start + 1 + offset).min(t.span().end),
        }
    }

    /// Parses an expression string; problems become diagnostics pointing inside it.
    pub(super) fn expr(&mut self, t: &Text) -> Option<Id> {
        let defs = &self.defs;
        let result = self.sys.exprs.parse_with(t.get_ref(), &mut |ex: &mut Exprs, name: &str| {
            defs.get(name).copied().or_else(|| ex.lookup(name).map(|s| ex.sym(s)))
        });
        let e = match result {
            Ok(id) => {
                let depth = self.sys.exprs.call_depth(id);
                if depth > MAX_CALL_DEPTH {
                    self.diags.push(
                        Diagnostic::new(
                            format!(
                                "functions nest {depth} deep here, through the definitions it \
                                 uses (at most {MAX_CALL_DEPTH})"
                            ),
                            t.span(),
                        )
                        .help(
                            "each level multiplies the work of every derivative; no model \
                             of a mechanism nests sines this deep — introduce a coordinate \
                             or a parameter instead",
                        ),
                    );
                    return None;
                }
                self.spans.push((id, t.span()));
                return Some(id);
            }
            Err(e) => e,
        };
        let (message, span, help) = match e {
            SymError::UnknownSymbol { name, .. } if self.broken.contains(&name) => {
                return None; // its definition's error is reported
            }
            SymError::UnknownSymbol { name, span } => {
                let later = self.all_definitions.iter().find(|(n, _)| *n == name);
                let help = if self.current.as_deref() == Some(name.as_str()) {
                    format!("a definition cannot use itself: `{name}` is not known yet here")
                } else if let Some((_, at)) = later.filter(|_| !self.declared.contains_key(&name)) {
                    let (line, _) = line_col(self.src, at.start);
                    format!(
                        "`{name}` is defined below, at line {line}; a definition may only use \
                         names declared above it"
                    )
                } else if let Some(n) = nearest(&name, self.known.iter().map(String::as_str)) {
                    format!("did you mean `{n}`?")
                } else if self.body_names.contains(&name) {
                    format!(
                        "`{name}` is a body; expressions use parameters, coordinates, inputs and \
                         definitions"
                    )
                } else {
                    "declare it as a parameter, coordinate, input or definition".to_string()
                };
                (format!("unknown symbol `{name}`"), span, Some(help))
            }
            SymError::Parse { message, span } => {
                let help = message
                    .starts_with("unknown function")
                    .then(|| t.get_ref().get(span.clone()))
                    .flatten()
                    .and_then(|f| nearest(f, RESERVED.iter().copied()))
                    .map(|n| format!("did you mean `{n}`?"))
                    .or_else(|| {
                        t.get_ref().trim().is_empty().then(|| {
                            "the string is empty: write an expression of the parameters, \
                             coordinates, inputs and definitions"
                                .to_string()
                        })
                    });
                (self.locate_bytes(t, &message), span, help)
            }
            other => (other.to_string(), 0..t.get_ref().len(), None),
        };
        let start = self.source_offset(t, span.start);
        let end = self.source_offset(t, span.end).max(start + 1).min(t.span().end.max(start + 1));
        let mut d = Diagnostic::new(message, start..end);
        if let Some(h) = help {
            d = d.help(h);
        }
        self.diags.push(d);
        None
    }

    /// The parser names places as "at byte N" of the expression; in the file they are a
    /// line and a column.
    fn locate_bytes(&self, t: &Text, message: &str) -> String {
        const AT: &str = " at byte ";
        let Some(k) = message.find(AT) else { return message.to_string() };
        let rest = &message[k + AT.len()..];
        let digits = rest.len() - rest.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        let Ok(offset) = rest[..digits].parse::<usize>() else { return message.to_string() };
        let (line, col) = line_col(self.src, self.source_offset(t, offset));
        format!("{} at line {line}, column {col}{}", &message[..k], &rest[digits..])
    }

    /// A vector of exactly two expressions.
    pub(super) fn vector(&mut self, v: &Spanned<Vec<Text>>, what: &str) -> Option<[Id; 2]> {
        let items = v.get_ref();
        if items.len() != 2 {
            self.diags.push(
                Diagnostic::new(
                    format!(
                        "{what} must be a vector of 2 expressions [x, y], found {}",
                        items.len()
                    ),
                    v.span(),
                )
                .help(if items.len() == 3 {
                    "the model is planar: give the x and y components (a 3-vector needs a \
                     spatial model, whose gravity has three components)"
                } else {
                    "the model is planar: give the x and y components"
                }),
            );
            return None;
        }
        let x = self.expr(&items[0]);
        let y = self.expr(&items[1]);
        Some([x?, y?])
    }
}

/// Where each character of a string value is in the file: pairs (byte offset in `value`,
/// byte offset in `src`) in order, ending with the end of `value` at the closing quote.
/// `None` unless reading the TOML string at `span` this way gives exactly `value`
/// (`crlf`: whether a line break `\r\n` in a multi-line string reads as `\n`).
fn string_map(
    src: &str,
    span: Range<usize>,
    value: &str,
    crlf: bool,
) -> Option<Vec<(usize, usize)>> {
    let raw = src.get(span.clone())?;
    let open = ["\"\"\"", "'''", "\"", "'"].into_iter().find(|q| raw.starts_with(q))?;
    let (basic, multiline) = (open.starts_with('"'), open.len() == 3);
    let end = span.end.checked_sub(open.len())?;
    let mut i = span.start + open.len();
    if multiline {
        if src.get(i..)?.starts_with("\r\n") {
            i += 2;
        } else if src.get(i..)?.starts_with('\n') {
            i += 1;
        }
    }
    let mut map = Vec::new();
    let mut out = String::new();
    while i < end {
        let rest = src.get(i..end)?;
        let c = rest.chars().next()?;
        let (ch, len) = if basic && c == '\\' {
            let after = &rest[1..];
            let spaces = after.trim_start_matches([' ', '\t']);
            if multiline && (spaces.starts_with('\n') || spaces.starts_with("\r\n")) {
                // A line-ending backslash: it and the whitespace after it are not in the value.
                i += rest.len() - after.trim_start_matches([' ', '\t', '\r', '\n']).len();
                continue;
            }
            let hex = |n: usize| -> Option<(char, usize)> {
                let code = u32::from_str_radix(after.get(1..1 + n)?, 16).ok()?;
                Some((char::from_u32(code)?, 2 + n))
            };
            match after.chars().next()? {
                'b' => ('\u{8}', 2),
                't' => ('\t', 2),
                'n' => ('\n', 2),
                'f' => ('\u{c}', 2),
                'r' => ('\r', 2),
                'e' => ('\u{1b}', 2),
                '"' => ('"', 2),
                '\\' => ('\\', 2),
                'x' => hex(2)?,
                'u' => hex(4)?,
                'U' => hex(8)?,
                _ => return None,
            }
        } else if multiline && crlf && rest.starts_with("\r\n") {
            ('\n', 2)
        } else {
            (c, c.len_utf8())
        };
        map.push((out.len(), i));
        out.push(ch);
        i += len;
    }
    map.push((out.len(), end));
    (out == value).then_some(map)
}

#[cfg(test)]
mod tests {
    use crate::load::load_str;

    /// A model whose first position is `x`, with line breaks `eol`.
    fn model(x: &str, eol: &str) -> String {
        let text = format!(
            "name = \"p\"\n[[parameters]]\nname = \"l\"\nvalue = 1\n\
             [[coordinates]]\nname = \"phi\"\n\
             [[bodies]]\nname = \"bob\"\nmass = \"l\"\nposition = [{x}, \"l\"]\n"
        );
        text.replace('\n', eol)
    }

    /// The caret of the one diagnostic lands on the `$` in the file.
    #[track_caller]
    fn caret_on_dollar(x: &str) {
        for eol in ["\n", "\r\n"] {
            let source = model(x, eol);
            let err = load_str(&source, "f.toml").expect_err("`$` is not an expression");
            assert_eq!(err.diagnostics.len(), 1, "{err}");
            let d = &err.diagnostics[0];
            assert_eq!(d.message, "unexpected character `$`", "{err}");
            assert_eq!(
                d.span.start,
                source.find('$').expect("a `$`"),
                "{x:?} with {eol:?}:\n{err}"
            );
        }
    }

    #[test]
    fn carets_inside_strings() {
        caret_on_dollar(r#""l*sin(phi) $""#);
        caret_on_dollar(r#"'l*sin(phi) $'"#);
        caret_on_dollar(r#""l*\u0073in(phi) $""#);
        caret_on_dollar(r#""l*\U00000073in(\t phi) $""#);
        caret_on_dollar(r#""l*sin(phi)\t\u0020 $""#);
        caret_on_dollar("\"\"\"\nl*sin(phi)\n  + $\"\"\"");
        caret_on_dollar("'''\nl*sin(phi)\n  + $'''");
        caret_on_dollar("\"\"\"l*\\\n     sin(phi) \\  \n\n  + $\"\"\"");
        caret_on_dollar("\"\"\"l*\\u0073in(phi)\n\\t+ $\"\"\"");
    }

    #[test]
    fn places_named_by_line_and_column() {
        let source = model("\"\"\"\nl*sin(\nphi + 1\"\"\"", "\n");
        let err = load_str(&source, "f.toml").expect_err("unclosed");
        assert!(
            err.diagnostics[0].message.contains("opened at line 11, column 6"),
            "{}",
            err.diagnostics[0].message
        );
    }
}
