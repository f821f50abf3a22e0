//! Text from a model file inside generated doc comments.
//!
//! rustdoc reads doc comments as Markdown: a unit written `[kg]` is an intra-doc link to
//! an item `kg` (a warning, an error under `-D warnings`), `<b>` is an HTML tag, a line
//! indented by four spaces is a Rust code block (a doctest), `https://…` a bare URL. A
//! title, description or unit from a model file is therefore escaped so that it shows as
//! written, and is valid, warning-free rustdoc in any crate, whatever it holds.

/// `text` (a title, description or unit from a model file) as Markdown that renders as
/// the text itself: Markdown's special characters escaped, no line indented (which would
/// make a code block), no control or bidirectional-override characters (which Rust
/// refuses in comments). Lines stay lines.
pub(crate) fn plain(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    for (k, line) in text.lines().enumerate() {
        if k > 0 {
            out.push('\n');
        }
        let line: String = line.chars().map(printable).collect();
        plain_line(line.trim(), &mut out);
    }
    out
}

/// A character that may stand in a comment: a tab becomes a space; other control
/// characters (a lone carriage return is refused in doc comments) and the bidirectional
/// overrides (denied by rustc's `text_direction_codepoint_in_comment`) become U+FFFD.
fn printable(c: char) -> char {
    match c {
        '\t' => ' ',
        '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}' | '\u{200E}' | '\u{200F}' => '\u{FFFD}',
        '\u{061C}' => '\u{FFFD}',
        c if c.is_control() => '\u{FFFD}',
        c => c,
    }
}

/// One trimmed line, escaped, appended to `out`.
fn plain_line(line: &str, out: &mut String) {
    let chars: Vec<char> = line.chars().collect();
    // What would start a block at the beginning of a line: a list item (`-`, `+`), a
    // setext heading's underline (`=`), an ordered list item (`1.` or `1)` before a
    // space or the end).
    let digits = chars.iter().take_while(|c| c.is_ascii_digit()).count();
    let list_number = digits > 0
        && digits <= 9
        && matches!(chars.get(digits), Some('.' | ')'))
        && chars.get(digits + 1).is_none_or(|c| *c == ' ');
    for (i, &c) in chars.iter().enumerate() {
        let escape = match c {
            // Emphasis, code, links, HTML and entities, strikethrough, tables, headings,
            // block quotes, and the backslash itself: anywhere.
            '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '&' | '~' | '|' | '#' => true,
            '-' | '+' | '=' => i == 0,
            '.' | ')' => list_number && i == digits,
            // `scheme://` would be a bare URL (rustdoc's `bare_urls`).
            ':' => chars.get(i + 1) == Some(&'/') && chars.get(i + 2) == Some(&'/'),
            _ => false,
        };
        if escape {
            out.push('\\');
        }
        out.push(c);
    }
}

#[cfg(test)]
mod tests {
    use super::plain;

    #[test]
    fn ordinary_text_is_unchanged() {
        for text in [
            "Mass of the rod",
            "Distance from the pivot to the pole's centre of mass",
            "Inclination of the pole from the vertical, counter-clockwise positive",
            "Pivot of the pole on the cart: the cart pushes the pole with (H, V)",
            "kg m^2",
            "m/s^2",
            "9.81 m/s^2 (standard gravity)",
            "x - y + z = 0",
            "Rotation φ of the wheel, θ̇ its rate",
        ] {
            assert_eq!(plain(text), text);
        }
    }

    #[test]
    fn markdown_is_escaped() {
        let cases = [
            ("Mass [kg]", r"Mass \[kg\]"),
            ("a <b> tag & &amp;", r"a \<b\> tag \& \&amp;"),
            ("`code` and *emphasis* and _this_", r"\`code\` and \*emphasis\* and \_this\_"),
            ("~~struck~~ | table |", r"\~\~struck\~\~ \| table \|"),
            ("# heading", r"\# heading"),
            ("> quote", r"\> quote"),
            ("- item", r"\- item"),
            ("+ item", r"\+ item"),
            ("===", r"\==="),
            ("1. first", r"1\. first"),
            ("12) twelfth", r"12\) twelfth"),
            ("2.", r"2\."),
            ("see https://example.com/x", r"see https\://example.com/x"),
            (r"a \ backslash", r"a \\ backslash"),
            ("[^1] footnote", r"\[^1\] footnote"),
        ];
        for (text, escaped) in cases {
            assert_eq!(plain(text), escaped, "{text}");
        }
    }

    #[test]
    fn lines_are_trimmed_and_cleaned() {
        // Indented by four spaces or a tab, a line would be a code block: a doctest.
        assert_eq!(plain("first\n    indented\n\tand tabbed  "), "first\nindented\nand tabbed");
        assert_eq!(plain("a\rb\u{0}c\u{1b}d"), "a\u{FFFD}b\u{FFFD}c\u{FFFD}d");
        assert_eq!(plain("x\u{202E}y\u{2066}z"), "x\u{FFFD}y\u{FFFD}z");
        assert_eq!(plain("a\r\nb"), "a\nb");
        assert_eq!(plain(""), "");
    }
}
