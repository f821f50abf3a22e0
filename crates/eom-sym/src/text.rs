//! Plain-text printer, in exactly the syntax the parser reads, with minimal parentheses.

use crate::{Exprs, Id, Node, Rational, Symbol, SymbolKind};

/// Binding strength, weakest first.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Top,
    Sum,
    Product,
    Power,
    Atom,
}

impl Exprs {
    /// The expression in the model files' syntax; parsing it gives the same node back.
    pub fn to_text(&self, id: Id) -> String {
        let mut out = String::new();
        self.write_text(id, Prec::Top, &mut out);
        out
    }

    /// A symbol as written in expressions: `x`, `dot(x)`, `ddot(x)`.
    pub fn symbol_text(&self, s: Symbol) -> String {
        let name = self.symbol_name(s);
        match self.symbol_kind(s) {
            SymbolKind::Derivative { order, .. } => {
                let mut text = name.to_string();
                let mut left = order;
                while left > 0 {
                    let step = if left >= 2 { 2 } else { 1 };
                    text = format!("{}({text})", if step == 2 { "ddot" } else { "dot" });
                    left -= step;
                }
                text
            }
            _ => name.to_string(),
        }
    }

    fn write_text(&self, id: Id, outer: Prec, out: &mut String) {
        let (body, prec) = self.text_with_prec(id);
        if prec < outer {
            out.push('(');
            out.push_str(&body);
            out.push(')');
        } else {
            out.push_str(&body);
        }
    }

    /// The printed expression and how strongly it binds.
    fn text_with_prec(&self, id: Id) -> (String, Prec) {
        match self.node(id) {
            Node::Num(r) => {
                let atom = r.is_integer() && !r.is_negative();
                (r.to_string(), if atom { Prec::Atom } else { Prec::Product })
            }
            Node::Sym(s) => (self.symbol_text(*s), Prec::Atom),
            Node::Call(f, a) => {
                let mut s = format!("{}(", f.name());
                self.write_text(*a, Prec::Top, &mut s);
                s.push(')');
                (s, Prec::Atom)
            }
            Node::Add(ts) => {
                // Constant last: `x + 1`, as one writes it.
                let mut order: Vec<Id> =
                    ts.iter().copied().filter(|&t| self.as_num(t).is_none()).collect();
                order.extend(ts.iter().copied().filter(|&t| self.as_num(t).is_some()));
                let mut s = String::new();
                for (i, &t) in order.iter().enumerate() {
                    let (negative, magnitude) = self.signed_term(t);
                    match (i, negative) {
                        (0, true) => s.push('-'),
                        (0, false) => {}
                        (_, true) => s.push_str(" - "),
                        (_, false) => s.push_str(" + "),
                    }
                    s.push_str(&magnitude);
                }
                (s, Prec::Sum)
            }
            Node::Mul(_) | Node::Pow(..) => {
                let (negative, magnitude, prec) = self.product_text(id);
                if negative { (format!("-{magnitude}"), Prec::Product) } else { (magnitude, prec) }
            }
        }
    }

    /// A term of a sum as (is it negative, its magnitude printed at product level).
    fn signed_term(&self, t: Id) -> (bool, String) {
        match self.node(t) {
            Node::Num(r) if r.is_negative() => (true, r.abs().to_string()),
            Node::Mul(_) | Node::Pow(..) => {
                let (negative, magnitude, _) = self.product_text(t);
                (negative, magnitude)
            }
            _ => {
                let mut s = String::new();
                self.write_text(t, Prec::Sum, &mut s);
                // A sum inside a sum never happens in canonical form; parenthesize anyway.
                (false, s)
            }
        }
    }

    /// A product or power as (negative coefficient, magnitude, precedence of the magnitude).
    fn product_text(&self, id: Id) -> (bool, String, Prec) {
        let factors: Vec<Id> = match self.node(id) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![id],
        };
        let mut coef = Rational::one();
        let mut numer: Vec<String> = Vec::new();
        let mut denom: Vec<String> = Vec::new();
        // How the lone power binds when the product is just that power: `sqrt(x)` is an
        // atom, `x^2` a power.
        let mut power_prec = Prec::Product;
        // Whether the one symbolic denominator is a sum to the first power.
        let mut denom_sum = false;
        for &f in &factors {
            match self.node(f) {
                Node::Num(r) => coef = r.clone(),
                Node::Pow(b, e) => {
                    let e = *e;
                    let b = *b;
                    match self.as_num(e) {
                        // `0^(-2)` stays in the numerator: `1/0^2` would read back as `1/0`.
                        Some(k) if k.is_negative() && !self.is_zero(b) => {
                            denom.push(self.power_text(b, &k.abs()));
                            denom_sum =
                                k == &Rational::int(-1) && matches!(self.node(b), Node::Add(_));
                        }
                        Some(k) => {
                            let half = *k == Rational::frac(1, 2).expect("nonzero");
                            numer.push(self.power_text(b, k));
                            power_prec = if half { Prec::Atom } else { Prec::Power };
                        }
                        None => {
                            let mut s = String::new();
                            self.write_text(b, Prec::Atom, &mut s);
                            s.push('^');
                            self.write_text(e, Prec::Atom, &mut s);
                            numer.push(s);
                            power_prec = Prec::Power;
                        }
                    }
                }
                _ => {
                    let mut s = String::new();
                    self.write_text(f, Prec::Product, &mut s);
                    numer.push(s);
                }
            }
        }
        let negative = coef.is_negative();
        let (cn, cd) = (coef.numer().magnitude().to_string(), coef.denom().to_string());
        let mut parts: Vec<String> = Vec::new();
        if cn != "1" {
            parts.push(cn);
        }
        parts.extend(numer);
        if cd != "1" {
            if denom.len() == 1 && denom_sum {
                // `m/(m + x)/2`: `m/(2*(m + x))` would read back as `m/(2*m + 2*x)`.
                denom.push(cd);
                let mut s = if parts.is_empty() { "1".to_string() } else { parts.join("*") };
                s.push('/');
                s.push_str(&denom.join("/"));
                return (negative, s, Prec::Product);
            }
            denom.insert(0, cd);
        }
        let only_power = parts.len() == 1 && denom.is_empty() && factors.len() == 1;
        let mut s = if parts.is_empty() { "1".to_string() } else { parts.join("*") };
        if !denom.is_empty() {
            s.push('/');
            // Each denominator factor binds at least as a power (`x`, `x^(2/3)`,
            // `sqrt(x*y)`, `(x + y)^2`), so one needs no parentheses.
            if denom.len() == 1 {
                s.push_str(&denom[0]);
            } else {
                s.push('(');
                s.push_str(&denom.join("*"));
                s.push(')');
            }
        }
        let prec = if only_power { power_prec } else { Prec::Product };
        (negative, s, prec)
    }

    /// `b^k` for a rational `k` (negative only for `b = 0`): `sqrt(b)` for 1/2, `b^2`,
    /// `b^(2/3)`, `0^(-1)`.
    fn power_text(&self, b: Id, k: &Rational) -> String {
        let mut s = String::new();
        if k.is_one() {
            self.write_text(b, Prec::Product, &mut s);
            return s;
        }
        if *k == Rational::frac(1, 2).expect("nonzero") {
            s.push_str("sqrt(");
            self.write_text(b, Prec::Top, &mut s);
            s.push(')');
            return s;
        }
        self.write_text(b, Prec::Atom, &mut s);
        s.push('^');
        if k.is_integer() && !k.is_negative() {
            s.push_str(&k.to_string());
        } else {
            s.push('(');
            s.push_str(&k.to_string());
            s.push(')');
        }
        s
    }
}
