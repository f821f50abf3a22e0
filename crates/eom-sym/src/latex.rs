//! LaTeX printer for reports: Greek letters and subscripts from the names, dots for time
//! derivatives, fractions, function powers `\sin^{2}\varphi`, minimal parentheses.

use num_traits::One;

use crate::{Exprs, Func, Id, Node, Rational, Symbol, SymbolKind};

/// Binding strength, weakest first.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Sum,
    Product,
    Power,
    Atom,
}

/// One factor of a product, printed.
struct Factor {
    text: String,
    prec: Prec,
    /// A function application (`\sin\varphi`), written after the other factors so that
    /// `x^{2}\,\sin\varphi` does not read as the sine of a product.
    func: bool,
}

impl Exprs {
    /// The expression as LaTeX math (without the `$` delimiters).
    ///
    /// ```
    /// use eom_sym::Exprs;
    ///
    /// let mut ex = Exprs::new();
    /// for p in ["m", "g", "l"] {
    ///     ex.parameter(p);
    /// }
    /// ex.coordinate("phi");
    /// let e = ex.parse("m*l^2*dot(phi)^2/2 + m*g*l*cos(phi)").unwrap();
    /// assert_eq!(
    ///     ex.to_latex(e),
    ///     r"g\,l\,m\,\cos\varphi + \frac{1}{2}\,l^{2}\,m\,\dot{\varphi}^{2}"
    /// );
    /// ```
    pub fn to_latex(&self, id: Id) -> String {
        self.latex_prec(id).0
    }

    /// A symbol as LaTeX: Greek names become letters (`phi` → `\varphi`, `Theta` →
    /// `\Theta`), what follows the first `_` is a subscript (`m_w` → `m_{w}`, `a_b_c` →
    /// `a_{b,c}`), trailing digits too (`x1` → `x_{1}`), other multi-letter names are
    /// upright (`mass` → `\mathrm{mass}`); derivatives get dots (`\dot{x}`, `\ddot{x}`,
    /// `\dddot{x}`) and from order 4 on a superscript (`x^{(4)}`).
    pub fn symbol_latex(&self, s: Symbol) -> String {
        let (head, sub) = name_latex(self.symbol_name(s));
        let sub = sub.map(|s| format!("_{{{s}}}")).unwrap_or_default();
        match self.symbol_kind(s) {
            SymbolKind::Derivative { order, .. } => match order {
                1 => format!("\\dot{{{head}}}{sub}"),
                2 => format!("\\ddot{{{head}}}{sub}"),
                3 => format!("\\dddot{{{head}}}{sub}"),
                n => format!("{head}{sub}^{{({n})}}"),
            },
            _ => format!("{head}{sub}"),
        }
    }

    /// The printed expression and how strongly it binds.
    fn latex_prec(&self, id: Id) -> (String, Prec) {
        match self.node(id) {
            Node::Num(r) => {
                let atom = r.is_integer() && !r.is_negative();
                (number_latex(r), if atom { Prec::Atom } else { Prec::Product })
            }
            Node::Sym(s) => (self.symbol_latex(*s), Prec::Atom),
            Node::Call(..) => {
                let f = self.latex_factor(id);
                (f.text, f.prec)
            }
            Node::Add(ts) => {
                // Constant last, as in the text printer.
                let mut order: Vec<Id> =
                    ts.iter().copied().filter(|&t| self.as_num(t).is_none()).collect();
                order.extend(ts.iter().copied().filter(|&t| self.as_num(t).is_some()));
                let mut s = String::new();
                for (i, &t) in order.iter().enumerate() {
                    let (negative, magnitude) = self.latex_term(t);
                    s.push_str(match (i, negative) {
                        (0, true) => "-",
                        (0, false) => "",
                        (_, true) => " - ",
                        (_, false) => " + ",
                    });
                    s.push_str(&magnitude);
                }
                (s, Prec::Sum)
            }
            Node::Mul(_) | Node::Pow(..) => {
                let (negative, magnitude, prec) = self.product_latex(id);
                if negative { (format!("-{magnitude}"), Prec::Product) } else { (magnitude, prec) }
            }
        }
    }

    /// `id` printed, in `\left( \right)` when it binds more weakly than `min`.
    fn latex_at(&self, id: Id, min: Prec) -> String {
        let (s, prec) = self.latex_prec(id);
        if prec < min { paren(&s) } else { s }
    }

    /// A term of a sum as (is it negative, its magnitude).
    fn latex_term(&self, t: Id) -> (bool, String) {
        match self.node(t) {
            Node::Num(r) if r.is_negative() => (true, number_latex(&r.abs())),
            Node::Mul(_) | Node::Pow(..) => {
                let (negative, magnitude, _) = self.product_latex(t);
                (negative, magnitude)
            }
            // A sum inside a sum never happens in canonical form; parenthesize anyway.
            _ => (false, self.latex_at(t, Prec::Product)),
        }
    }

    /// A factor that is not a power with a numeric exponent.
    fn latex_factor(&self, f: Id) -> Factor {
        match *self.node(f) {
            Node::Call(Func::Exp, a) => Factor {
                text: format!("e^{{{}}}", self.latex_prec(a).0),
                prec: Prec::Power,
                func: false,
            },
            Node::Call(func, a) => Factor {
                text: format!("{}{}", func_latex(func), self.latex_arg(a)),
                prec: Prec::Power,
                func: true,
            },
            Node::Pow(b, e) if self.as_num(e).is_none() => Factor {
                text: format!("{}^{{{}}}", self.latex_base(b), self.latex_prec(e).0),
                prec: Prec::Power,
                func: false,
            },
            _ => {
                let (text, prec) = self.latex_prec(f);
                Factor { text, prec, func: false }
            }
        }
    }

    /// `b^k` for a rational `k`: `\sqrt{b}`, `\sqrt[3]{b}`, `\sin^{2}\varphi`, `x^{2}`,
    /// `x^{\frac{2}{3}}`.
    fn latex_power(&self, b: Id, k: &Rational) -> Factor {
        if k.is_one() {
            return self.latex_factor(b);
        }
        if !k.is_negative() && k.numer().magnitude().is_one() {
            let root = self.latex_prec(b).0;
            let text = match k.denom().to_string().as_str() {
                "2" => format!("\\sqrt{{{root}}}"),
                n => format!("\\sqrt[{n}]{{{root}}}"),
            };
            return Factor { text, prec: Prec::Atom, func: false };
        }
        if let Node::Call(func, a) = *self.node(b)
            && func != Func::Exp
            && k.is_integer()
            && !k.is_negative()
        {
            let text = format!("{}^{{{k}}}{}", func_latex(func), self.latex_arg(a));
            return Factor { text, prec: Prec::Power, func: true };
        }
        let text = format!("{}^{{{}}}", self.latex_base(b), number_latex(k));
        Factor { text, prec: Prec::Power, func: false }
    }

    /// The base of a power: atoms as they are, a derivative written `x^{(4)}` in braces,
    /// anything else in parentheses.
    fn latex_base(&self, b: Id) -> String {
        if let Node::Sym(s) = *self.node(b)
            && matches!(self.symbol_kind(s), SymbolKind::Derivative { order, .. } if order >= 4)
        {
            return format!("{{{}}}", self.symbol_latex(s));
        }
        self.latex_at(b, Prec::Atom)
    }

    /// A function's argument: `\varphi` or ` x` after the function name for a symbol,
    /// `\left(x - y\right)` for anything else.
    fn latex_arg(&self, a: Id) -> String {
        match *self.node(a) {
            Node::Sym(s) => {
                let s = self.symbol_latex(s);
                if s.starts_with(|c: char| c.is_ascii_alphanumeric()) { format!(" {s}") } else { s }
            }
            _ => paren(&self.latex_prec(a).0),
        }
    }

    /// A product or power as (negative coefficient, magnitude, precedence of the magnitude).
    fn product_latex(&self, id: Id) -> (bool, String, Prec) {
        let factors: Vec<Id> = match self.node(id) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![id],
        };
        let mut coef = Rational::one();
        let mut numer: Vec<Factor> = Vec::new();
        let mut denom: Vec<Factor> = Vec::new();
        for &f in &factors {
            match *self.node(f) {
                Node::Num(ref r) => coef = r.clone(),
                Node::Pow(b, e) if self.as_num(e).is_some() => {
                    let k = self.as_num(e).expect("a number");
                    if k.is_negative() && !self.is_zero(b) {
                        denom.push(self.latex_power(b, &k.abs()));
                    } else {
                        numer.push(self.latex_power(b, k));
                    }
                }
                _ => numer.push(self.latex_factor(f)),
            }
        }
        // Functions last: `x^{2}\,\sin\varphi`, not `\sin\varphi\,x^{2}`.
        let (mut numer, funcs): (Vec<Factor>, Vec<Factor>) =
            numer.into_iter().partition(|f| !f.func);
        numer.extend(funcs);
        let negative = coef.is_negative();
        let integer = |n: &num_bigint::BigInt| Factor {
            text: n.magnitude().to_string(),
            prec: Prec::Atom,
            func: false,
        };
        let (p, q) = (&coef.numer(), &coef.denom());
        let (p_is_one, q_is_one) = (p.magnitude().is_one(), q.is_one());
        if denom.is_empty() {
            let single = factors.len() == 1 && numer.len() == 1;
            let mut parts = Vec::new();
            if !q_is_one {
                let text = format!("\\frac{{{}}}{{{q}}}", p.magnitude());
                parts.push(Factor { text, prec: Prec::Product, func: false });
            } else if !p_is_one {
                parts.push(integer(p));
            }
            parts.extend(numer);
            let prec = if single { parts[0].prec } else { Prec::Product };
            return (negative, join(parts), prec);
        }
        let mut top = Vec::new();
        if !p_is_one {
            top.push(integer(p));
        }
        top.extend(numer);
        let mut bottom = Vec::new();
        if !q_is_one {
            bottom.push(integer(q));
        }
        bottom.extend(denom);
        let top = if top.is_empty() { "1".to_string() } else { join(top) };
        (negative, format!("\\frac{{{top}}}{{{}}}", join(bottom)), Prec::Product)
    }
}

/// `\left(s\right)`.
fn paren(s: &str) -> String {
    format!("\\left({s}\\right)")
}

/// Factors side by side, separated by a thin space, or by `\cdot` before a factor that
/// starts with a digit (`2 \cdot 3^{x}`); a lone factor is left bare (inside `\frac` a sum
/// needs no parentheses), several are parenthesized when they are sums.
fn join(parts: Vec<Factor>) -> String {
    if parts.len() == 1 {
        return parts.into_iter().next().expect("one part").text;
    }
    let mut s = String::new();
    for (i, f) in parts.iter().enumerate() {
        let text = if f.prec < Prec::Product { paren(&f.text) } else { f.text.clone() };
        if i > 0 {
            let digit = text.starts_with(|c: char| c.is_ascii_digit());
            s.push_str(if digit { " \\cdot " } else { "\\," });
        }
        s.push_str(&text);
    }
    s
}

/// `3`, `-3`, `\frac{3}{20}`, `-\frac{3}{20}`.
fn number_latex(r: &Rational) -> String {
    if r.is_integer() {
        return r.to_string();
    }
    let sign = if r.is_negative() { "-" } else { "" };
    format!("{sign}\\frac{{{}}}{{{}}}", r.numer().magnitude(), r.denom())
}

fn func_latex(f: Func) -> &'static str {
    match f {
        Func::Sin => "\\sin",
        Func::Cos => "\\cos",
        Func::Tan => "\\tan",
        Func::Exp => "\\exp",
        Func::Ln => "\\ln",
    }
}

/// A plain name (not a derivative) as LaTeX, the way [`Exprs::symbol_latex`] writes it:
/// `Theta_r` → `\Theta_{r}`, `psi` → `\psi`.
pub fn name_to_latex(name: &str) -> String {
    let (head, sub) = name_latex(name);
    match sub {
        Some(s) => format!("{head}_{{{s}}}"),
        None => head,
    }
}

/// A name as (main part, subscript).
fn name_latex(name: &str) -> (String, Option<String>) {
    let identifier = name.starts_with(|c: char| c.is_ascii_alphabetic())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let parts: Vec<&str> = name.split('_').collect();
    if !identifier || parts.iter().any(|p| p.is_empty()) {
        return (format!("\\mathrm{{{}}}", escape(name)), None);
    }
    if parts.len() == 1 {
        // `x1` → `x_{1}`, `phi12` → `\varphi_{12}`.
        let stem = name.trim_end_matches(|c: char| c.is_ascii_digit());
        if stem.len() < name.len() && (stem.len() == 1 || greek(stem).is_some()) {
            return (word(stem), Some(name[stem.len()..].to_string()));
        }
        return (word(name), None);
    }
    let sub: Vec<String> = parts[1..].iter().map(|p| word(p)).collect();
    (word(parts[0]), Some(sub.join(",")))
}

/// One underscore-free piece of a name: a Greek letter, a single character or number as
/// it is, or an upright word.
fn word(w: &str) -> String {
    if let Some(g) = greek(w) {
        return g.to_string();
    }
    if w.len() == 1 || w.chars().all(|c| c.is_ascii_digit()) {
        return w.to_string();
    }
    format!("\\mathrm{{{w}}}")
}

/// Escapes a name that is not an identifier for use inside `\mathrm{}`.
fn escape(name: &str) -> String {
    let mut s = String::new();
    for c in name.chars() {
        match c {
            '_' | '#' | '$' | '%' | '&' | '{' | '}' => {
                s.push('\\');
                s.push(c);
            }
            '\\' => s.push_str("\\backslash{}"),
            '^' => s.push_str("\\hat{}"),
            '~' => s.push_str("\\sim{}"),
            ' ' => s.push_str("\\ "),
            _ => s.push(c),
        }
    }
    s
}

/// The LaTeX for a Greek letter's name; capitals that look like Latin letters are those.
fn greek(name: &str) -> Option<&'static str> {
    Some(match name {
        "alpha" => "\\alpha",
        "beta" => "\\beta",
        "gamma" => "\\gamma",
        "delta" => "\\delta",
        "epsilon" | "varepsilon" => "\\varepsilon",
        "zeta" => "\\zeta",
        "eta" => "\\eta",
        "theta" => "\\theta",
        "vartheta" => "\\vartheta",
        "iota" => "\\iota",
        "kappa" => "\\kappa",
        "lambda" => "\\lambda",
        "mu" => "\\mu",
        "nu" => "\\nu",
        "xi" => "\\xi",
        "omicron" => "o",
        "pi" => "\\pi",
        "varpi" => "\\varpi",
        "rho" => "\\rho",
        "varrho" => "\\varrho",
        "sigma" => "\\sigma",
        "varsigma" => "\\varsigma",
        "tau" => "\\tau",
        "upsilon" => "\\upsilon",
        "phi" | "varphi" => "\\varphi",
        "chi" => "\\chi",
        "psi" => "\\psi",
        "omega" => "\\omega",
        "ell" => "\\ell",
        "Alpha" => "A",
        "Beta" => "B",
        "Gamma" => "\\Gamma",
        "Delta" => "\\Delta",
        "Epsilon" => "E",
        "Zeta" => "Z",
        "Eta" => "H",
        "Theta" => "\\Theta",
        "Iota" => "I",
        "Kappa" => "K",
        "Lambda" => "\\Lambda",
        "Mu" => "M",
        "Nu" => "N",
        "Xi" => "\\Xi",
        "Omicron" => "O",
        "Pi" => "\\Pi",
        "Rho" => "P",
        "Sigma" => "\\Sigma",
        "Tau" => "T",
        "Upsilon" => "\\Upsilon",
        "Phi" => "\\Phi",
        "Chi" => "X",
        "Psi" => "\\Psi",
        "Omega" => "\\Omega",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A store with coordinates `x phi theta phi_1 psi` and parameters `m g l`; other
    /// names are declared as they are parsed.
    fn store() -> Exprs {
        let mut ex = Exprs::new();
        for q in ["x", "phi", "theta", "phi_1", "psi"] {
            ex.coordinate(q);
        }
        for p in ["m", "g", "l"] {
            ex.parameter(p);
        }
        ex
    }

    fn latex(input: &str) -> String {
        let mut ex = store();
        let e = ex.parse_declaring(input).unwrap_or_else(|err| panic!("{input:?}: {err}"));
        ex.to_latex(e)
    }

    /// Parses `input` and checks its LaTeX.
    fn check(input: &str, expected: &str) {
        assert_eq!(latex(input), expected, "LaTeX of {input:?}");
    }

    #[test]
    fn names() {
        check("phi", r"\varphi");
        check("theta", r"\theta");
        check("Theta", r"\Theta");
        check("psi", r"\psi");
        check("omega", r"\omega");
        check("Omega", r"\Omega");
        check("alpha", r"\alpha");
        check("epsilon", r"\varepsilon");
        check("ell", r"\ell");
        check("Alpha", "A");
        check("Gamma", r"\Gamma");
        check("omicron", "o");
        check("Theta_r", r"\Theta_{r}");
        check("m_w", r"m_{w}");
        check("phi_1", r"\varphi_{1}");
        check("x_phi", r"x_{\varphi}");
        check("k_wheel", r"k_{\mathrm{wheel}}");
        check("a_b_c", r"a_{b,c}");
        check("J_12", r"J_{12}");
        check("mass", r"\mathrm{mass}");
        check("Mass", r"\mathrm{Mass}");
        check("x1", r"x_{1}");
        check("phi12", r"\varphi_{12}");
        check("m1x", r"\mathrm{m1x}");
        check("_x", r"\mathrm{\_x}");
        check("x_", r"\mathrm{x\_}");
        check("x__y", r"\mathrm{x\_\_y}");
        check("u", "u");
        let mut ex = Exprs::new();
        let odd = ex.plain("a#b c");
        assert_eq!(ex.to_latex(odd), r"\mathrm{a\#b\ c}");
    }

    #[test]
    fn derivatives() {
        check("dot(x)", r"\dot{x}");
        check("ddot(phi)", r"\ddot{\varphi}");
        check("dot(ddot(x))", r"\dddot{x}");
        check("ddot(ddot(x))", r"x^{(4)}");
        check("ddot(ddot(ddot(ddot(phi_1))))", r"\varphi_{1}^{(8)}");
        check("dot(phi_1)", r"\dot{\varphi}_{1}");
        check("ddot(phi_1)^2", r"\ddot{\varphi}_{1}^{2}");
        check("ddot(ddot(x))^2", r"{x^{(4)}}^{2}");
        check("dot(x)^2", r"\dot{x}^{2}");
        check("sin(dot(theta))", r"\sin\dot{\theta}");
    }

    #[test]
    fn numbers() {
        check("3", "3");
        check("-3", "-3");
        check("0.15", r"\frac{3}{20}");
        check("-0.15", r"-\frac{3}{20}");
        check("2^(1/2)", r"\sqrt{2}");
        check("3*2^(1/2)", r"3\,\sqrt{2}");
        check("2*3^x", r"2 \cdot 3^{x}");
        check("x*2^x", r"2^{x}\,x");
        check("2^x*3^x", r"2^{x} \cdot 3^{x}");
        check("2^x/3", r"\frac{1}{3} \cdot 2^{x}");
    }

    #[test]
    fn products_and_powers() {
        check("m*g*l", r"g\,l\,m");
        check("2*x", r"2\,x");
        check("-x", "-x");
        check("x/2", r"\frac{1}{2}\,x");
        check("-m*dot(x)^2/2", r"-\frac{1}{2}\,m\,\dot{x}^{2}");
        check("x/m", r"\frac{x}{m}");
        check("3*x/(2*m)", r"\frac{3\,x}{2\,m}");
        check("1/x", r"\frac{1}{x}");
        check("-1/x", r"-\frac{1}{x}");
        check("x^-2", r"\frac{1}{x^{2}}");
        check("1/(x + 1)", r"\frac{1}{x + 1}");
        check("(x + 1)/(m*g)", r"\frac{x + 1}{g\,m}");
        check("1/(m*(x + 1))", r"\frac{1}{m\,\left(x + 1\right)}");
        check("1/(2*(x + 1))", r"\frac{1}{2\,x + 2}");
        check("(x + 1)*(m + g)", r"\left(x + 1\right)\,\left(g + m\right)");
        check("x^2*(2*m - 2*x)", r"x^{2}\,\left(2\,m - 2\,x\right)");
        check("m*(x + 1)/g", r"\frac{m\,\left(x + 1\right)}{g}");
        check("(x + 1)^2", r"\left(x + 1\right)^{2}");
        check("x^(2/3)", r"x^{\frac{2}{3}}");
        check("x^(-2/3)", r"\frac{1}{x^{\frac{2}{3}}}");
        check("x^(1/3)", r"\sqrt[3]{x}");
        check("x^m", r"x^{m}");
        check("x^(m + 1)", r"x^{m + 1}");
        check("x^-m", r"x^{-m}");
        check("(-x)^m", r"\left(-x\right)^{m}");
        check("(1/2)^x", r"\left(\frac{1}{2}\right)^{x}");
        check("(-2)^x", r"\left(-2\right)^{x}");
        check("2^x", r"2^{x}");
        check("(x^m)^g", r"\left(x^{m}\right)^{g}");
        check("(m*x)^g", r"\left(m\,x\right)^{g}");
        check("sqrt(x)^m", r"\sqrt{x}^{m}");
        check("sqrt(x)", r"\sqrt{x}");
        check("sqrt(x^2 + 1)", r"\sqrt{x^{2} + 1}");
        check("1/sqrt(m*g)", r"\frac{1}{\sqrt{g\,m}}");
        check("0^-2", r"0^{-2}");
    }

    #[test]
    fn functions() {
        check("sin(phi)", r"\sin\varphi");
        check("sin(x)", r"\sin x");
        check("cos(theta_1)", r"\cos\theta_{1}");
        check("sin(x - m)", r"-\sin\left(m - x\right)");
        check("tan(2*x)", r"\tan\left(2\,x\right)");
        check("sin(phi)^2", r"\sin^{2}\varphi");
        check("cos(x)^3", r"\cos^{3} x");
        check("1/cos(x)^2", r"\frac{1}{\cos^{2} x}");
        check("cos(x + phi)^2", r"\cos^{2}\left(\varphi + x\right)");
        check("sin(phi)^(1/2)", r"\sqrt{\sin\varphi}");
        check("sin(x)^m", r"\left(\sin x\right)^{m}");
        check("sin(x)^(2/3)", r"\left(\sin x\right)^{\frac{2}{3}}");
        check("exp(x)", r"e^{x}");
        check("exp(-x/m)", r"e^{-\frac{x}{m}}");
        check("m*exp(x)", r"m\,e^{x}");
        check("ln(x)", r"\ln x");
        check("ln(x + 1)", r"\ln\left(x + 1\right)");
        check("ln(x)^2", r"\ln^{2} x");
        check("m*g*l*cos(phi)", r"g\,l\,m\,\cos\varphi");
        check("cos(phi)*x^2", r"x^{2}\,\cos\varphi");
        check("sin(phi)*cos(phi)", r"\cos\varphi\,\sin\varphi");
        check("sin(phi)^2*cos(phi)*m", r"m\,\cos\varphi\,\sin^{2}\varphi");
    }

    #[test]
    fn sums() {
        check("x^2 - 2*x + 1", r"x^{2} - 2\,x + 1");
        check("1 - x", "-x + 1");
        check("x - 3/20", r"x - \frac{3}{20}");
        check("x + 3/20", r"x + \frac{3}{20}");
        check("m*x - g/l", r"-\frac{g}{l} + m\,x");
        check("sin(x + 1)", r"\sin\left(x + 1\right)");
    }

    #[test]
    fn model_expressions() {
        let pendulum = "m*l^2*dot(phi)^2/2 - m*g*l*cos(phi)";
        insta::assert_snapshot!(
            latex(pendulum),
            @r"-g\,l\,m\,\cos\varphi + \frac{1}{2}\,l^{2}\,m\,\dot{\varphi}^{2}"
        );
        let cart = "(m_c + m)*dot(x)^2/2 + m*l*dot(x)*dot(theta)*cos(theta) + m*l^2*dot(theta)^2/2";
        insta::assert_snapshot!(
            latex(cart),
            @r"\frac{1}{2}\,l^{2}\,m\,\dot{\theta}^{2} + l\,m\,\dot{\theta}\,\dot{x}\,\cos\theta + \frac{1}{2}\,\dot{x}^{2}\,\left(m + m_{c}\right)"
        );
        let damped = "-c_d*dot(psi)/J_1 - k*psi/J_1 + u_0*exp(-t/tau)";
        insta::assert_snapshot!(
            latex(damped),
            @r"-\frac{c_{d}\,\dot{\psi}}{J_{1}} - \frac{k\,\psi}{J_{1}} + u_{0}\,e^{-\frac{t}{\tau}}"
        );
    }
}
