//! A derivation's Markdown (eom-report) as HTML for the page: math left as TeX in
//! `<span class="math">` / `<div class="math display">`, which the page typesets with the
//! KaTeX it is served; raw HTML in the Markdown (a model's descriptions) shown as text.

use pulldown_cmark::{CowStr, Event, Options, Parser, html};

/// The HTML of a Markdown document with `$…$` and `$$…$$` math.
pub fn markdown(md: &str) -> String {
    let parser = Parser::new_ext(md, Options::ENABLE_TABLES | Options::ENABLE_MATH).map(|e| {
        match e {
            Event::InlineMath(t) => {
                Event::Html(CowStr::from(format!("<span class=\"math\">{}</span>", escape(&t))))
            }
            Event::DisplayMath(t) => Event::Html(CowStr::from(format!(
                "<div class=\"math display\">{}</div>",
                escape(&t)
            ))),
            // A model file's text must never become markup.
            Event::Html(t) | Event::InlineHtml(t) => Event::Text(t),
            e => e,
        }
    });
    let mut out = String::new();
    html::push_html(&mut out, parser);
    out
}

/// Text for HTML element content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn math_stays_tex_and_html_stays_text() {
        let html = super::markdown(
            "# T\n\nA $\\dot{x} < 1$ and <script>x</script>.\n\n$$\n\\begin{aligned}\na &= b \\\\\nc &= d\n\\end{aligned}\n$$\n\n| a | b |\n|---|---|\n| $x$ | 1 |\n",
        );
        assert!(html.contains("<span class=\"math\">\\dot{x} &lt; 1</span>"), "{html}");
        assert!(html.contains("&lt;script&gt;"), "{html}");
        assert!(!html.contains("<script>"));
        assert!(html.contains("<div class=\"math display\">\n\\begin{aligned}"), "{html}");
        assert!(html.contains("<td><span class=\"math\">x</span></td>"), "{html}");
    }
}
