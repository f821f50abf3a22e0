//! A tiny document model rendered to Markdown or LaTeX, so both formats say the same thing.

/// A piece of a document. Math is LaTeX in both formats.
#[derive(Debug, Clone)]
pub(crate) enum Block {
    Heading(String),
    /// Prose; `$…$` marks inline math.
    Para(String),
    /// Header cells and rows; cells may hold `$…$`.
    Table(Vec<String>, Vec<Vec<String>>),
    /// Displayed equations, one per line (aligned at `&` in LaTeX).
    Math(Vec<String>),
}

#[derive(Debug, Clone, Default)]
pub(crate) struct Document {
    pub title: String,
    pub blocks: Vec<Block>,
}

impl Document {
    pub(crate) fn heading(&mut self, s: impl Into<String>) {
        self.blocks.push(Block::Heading(s.into()));
    }
    pub(crate) fn para(&mut self, s: impl Into<String>) {
        self.blocks.push(Block::Para(s.into()));
    }
    pub(crate) fn math(&mut self, lines: Vec<String>) {
        if !lines.is_empty() {
            self.blocks.push(Block::Math(lines));
        }
    }
    pub(crate) fn table(&mut self, header: Vec<String>, rows: Vec<Vec<String>>) {
        self.blocks.push(Block::Table(header, rows));
    }

    pub(crate) fn to_markdown(&self) -> String {
        let mut out = format!("# {}\n", self.title);
        for b in &self.blocks {
            out.push('\n');
            match b {
                Block::Heading(h) => out.push_str(&format!("## {h}\n")),
                Block::Para(p) => out.push_str(&format!("{p}\n")),
                Block::Table(h, rows) => {
                    out.push_str(&format!("| {} |\n", h.join(" | ")));
                    out.push_str(&format!("|{}\n", "---|".repeat(h.len())));
                    for r in rows {
                        out.push_str(&format!("| {} |\n", r.join(" | ").replace('\n', " ")));
                    }
                }
                Block::Math(lines) => {
                    out.push_str("$$\n\\begin{aligned}\n");
                    out.push_str(&lines.join(" \\\\\n"));
                    out.push_str("\n\\end{aligned}\n$$\n");
                }
            }
        }
        out
    }

    pub(crate) fn to_latex(&self) -> String {
        let mut out = String::from(
            "\\documentclass{article}\n\\usepackage{amsmath}\n\\usepackage[margin=2cm]{geometry}\n\\allowdisplaybreaks\n",
        );
        out.push_str(&format!(
            "\\title{{{}}}\n\\date{{}}\n\\begin{{document}}\n\\maketitle\n",
            prose(&self.title)
        ));
        for b in &self.blocks {
            out.push('\n');
            match b {
                Block::Heading(h) => out.push_str(&format!("\\section*{{{}}}\n", prose(h))),
                Block::Para(p) => out.push_str(&format!("{}\n", prose(p))),
                Block::Table(h, rows) => {
                    // The last column holds prose (descriptions): let it wrap.
                    let spec =
                        format!("{}p{{0.45\\textwidth}}", "l".repeat(h.len().saturating_sub(1)));
                    out.push_str(&format!("\\begin{{tabular}}{{{spec}}}\n\\hline\n"));
                    out.push_str(&format!(
                        "{} \\\\\n\\hline\n",
                        h.iter().map(|c| prose(c)).collect::<Vec<_>>().join(" & ")
                    ));
                    for r in rows {
                        out.push_str(&format!(
                            "{} \\\\\n",
                            r.iter().map(|c| prose(c)).collect::<Vec<_>>().join(" & ")
                        ));
                    }
                    out.push_str("\\hline\n\\end{tabular}\n");
                }
                Block::Math(lines) => {
                    out.push_str("\\begin{align*}\n");
                    out.push_str(&lines.join(" \\\\\n"));
                    out.push_str("\n\\end{align*}\n");
                }
            }
        }
        out.push_str("\n\\end{document}\n");
        out
    }
}

/// Escapes LaTeX's special characters in plain text.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '−' => out.push('-'),
            _ => out.push(c),
        }
    }
    out
}

/// Prose with `$…$` math: text outside math escaped, math kept, backticks as `\texttt`.
fn prose(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in s.split('$').enumerate() {
        if i % 2 == 1 {
            out.push('$');
            out.push_str(part);
            out.push('$');
        } else {
            for (j, chunk) in part.split('`').enumerate() {
                if j % 2 == 1 {
                    out.push_str(&format!("\\texttt{{{}}}", escape(chunk)));
                } else {
                    out.push_str(&escape(chunk).replace("**", ""));
                }
            }
        }
    }
    out
}
