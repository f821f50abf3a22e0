//! Expressions to Rust: one `let` per shared node of the DAG (common subexpressions are
//! already one node), `sin_cos` where both are needed, and minimal parentheses.

use std::collections::HashMap;

use eom_sym::{Exprs, Func, Id, Node, Rational, Symbol};

/// Binding strength of a Rust expression, weakest first.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Prec {
    Sum,
    Product,
    Unary,
    Postfix,
}

/// Counts of arithmetic in emitted code (for reports and benchmarks).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Ops {
    /// Additions and subtractions.
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
    /// Calls of sin, cos, sin_cos, tan, exp, ln, sqrt, powi, powf.
    pub calls: usize,
}

impl Ops {
    /// All operations.
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.calls
    }
}

/// Writes the statements of one function body.
pub(crate) struct Emitter<'a> {
    ex: &'a Exprs,
    /// Rust text of each symbol (a local).
    leaves: HashMap<Symbol, String>,
    prefix: String,
    counter: usize,
    /// Nodes already bound to a local in this function.
    bound: HashMap<Id, String>,
    /// The statements, in order.
    pub lines: Vec<String>,
    pub ops: Ops,
}

impl<'a> Emitter<'a> {
    pub(crate) fn new(ex: &'a Exprs, leaves: HashMap<Symbol, String>, prefix: &str) -> Emitter<'a> {
        Emitter {
            ex,
            leaves,
            prefix: prefix.to_string(),
            counter: 0,
            bound: HashMap::new(),
            lines: Vec::new(),
            ops: Ops::default(),
        }
    }

    /// A fresh local name.
    pub(crate) fn fresh(&mut self) -> String {
        let n = format!("{}{}", self.prefix, self.counter);
        self.counter += 1;
        n
    }

    /// Emits `let`s for the shared parts of `outputs` and returns the Rust text of each.
    pub(crate) fn emit(&mut self, outputs: &[Id]) -> Vec<String> {
        let ex = self.ex;
        let order = ex.reachable(outputs);
        let mut uses: HashMap<Id, usize> = HashMap::new();
        for &o in outputs {
            *uses.entry(o).or_default() += 1;
        }
        for &id in &order {
            for c in children(ex, id) {
                *uses.entry(c).or_default() += 1;
            }
        }
        // sin and cos of the same argument, both needed: one sin_cos.
        let mut trig: HashMap<(Func, Id), Id> = HashMap::new();
        for &id in &order {
            if let Node::Call(f @ (Func::Sin | Func::Cos), a) = *ex.node(id) {
                trig.insert((f, a), id);
            }
        }
        for &id in &order {
            if self.bound.contains_key(&id) {
                continue;
            }
            match *ex.node(id) {
                Node::Num(_) | Node::Sym(_) => {}
                Node::Call(f @ (Func::Sin | Func::Cos), a) => {
                    let other = if f == Func::Sin { Func::Cos } else { Func::Sin };
                    match trig.get(&(other, a)) {
                        Some(&partner) if !self.bound.contains_key(&partner) => {
                            let (s, c) = (self.fresh(), self.fresh());
                            let arg = self.code_at(a, Prec::Postfix);
                            self.lines.push(format!("let ({s}, {c}) = {arg}.sin_cos();"));
                            self.ops.calls += 1;
                            let (sin_id, cos_id) =
                                if f == Func::Sin { (id, partner) } else { (partner, id) };
                            self.bound.insert(sin_id, s);
                            self.bound.insert(cos_id, c);
                        }
                        _ => self.bind(id),
                    }
                }
                _ if uses.get(&id).copied().unwrap_or(0) > 1 => self.bind(id),
                _ => {}
            }
        }
        outputs.iter().map(|&o| self.code_at(o, Prec::Sum)).collect()
    }

    fn bind(&mut self, id: Id) {
        let (code, _) = self.code(id);
        let name = self.fresh();
        self.lines.push(format!("let {name} = {code};"));
        self.bound.insert(id, name);
    }

    fn code_at(&mut self, id: Id, min: Prec) -> String {
        let (s, p) = self.code(id);
        if p < min { format!("({s})") } else { s }
    }

    /// The Rust text of a node and how strongly it binds. Counts the operations it writes.
    fn code(&mut self, id: Id) -> (String, Prec) {
        if let Some(name) = self.bound.get(&id) {
            return (name.clone(), Prec::Postfix);
        }
        let ex = self.ex;
        match ex.node(id) {
            Node::Num(r) => number(r),
            Node::Sym(s) => {
                (self.leaves.get(s).cloned().unwrap_or_else(|| "F::nan()".into()), Prec::Postfix)
            }
            Node::Add(ts) => {
                let ts = ts.clone();
                let mut out = String::new();
                for (i, &t) in ts.iter().enumerate() {
                    let (neg, mag) = self.term(t);
                    match (i, neg) {
                        (0, true) => out.push('-'),
                        (0, false) => {}
                        (_, true) => out.push_str(" - "),
                        (_, false) => out.push_str(" + "),
                    }
                    if i > 0 {
                        self.ops.adds += 1;
                    }
                    out.push_str(&mag);
                }
                (out, Prec::Sum)
            }
            Node::Mul(_) | Node::Pow(..) => {
                let (neg, mag, p) = self.product(id);
                if neg {
                    (format!("-{}", paren_if(mag, p, Prec::Unary)), Prec::Unary)
                } else {
                    (mag, p)
                }
            }
            Node::Call(f, a) => {
                let (f, a) = (*f, *a);
                let arg = self.code_at(a, Prec::Postfix);
                self.ops.calls += 1;
                let name = match f {
                    Func::Sin => "sin",
                    Func::Cos => "cos",
                    Func::Tan => "tan",
                    Func::Exp => "exp",
                    Func::Ln => "ln",
                };
                (format!("{arg}.{name}()"), Prec::Postfix)
            }
        }
    }

    /// A term of a sum as (negative, magnitude at product level or tighter).
    fn term(&mut self, t: Id) -> (bool, String) {
        let ex = self.ex;
        if self.bound.contains_key(&t) {
            return (false, self.code_at(t, Prec::Product));
        }
        match ex.node(t) {
            Node::Num(r) if r.is_negative() => (true, number(&r.abs()).0),
            Node::Mul(_) | Node::Pow(..) => {
                let (neg, mag, p) = self.product(t);
                (neg, paren_if(mag, p, Prec::Product))
            }
            _ => (false, self.code_at(t, Prec::Product)),
        }
    }

    /// A product or power as (negative coefficient, magnitude, precedence).
    fn product(&mut self, id: Id) -> (bool, String, Prec) {
        let ex = self.ex;
        let factors: Vec<Id> = match ex.node(id) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![id],
        };
        let mut coef = Rational::one();
        let mut numer: Vec<String> = Vec::new();
        let mut denom: Vec<(String, Prec)> = Vec::new();
        for f in factors {
            if self.bound.contains_key(&f) {
                numer.push(self.code_at(f, Prec::Postfix));
                continue;
            }
            match ex.node(f) {
                Node::Num(r) => coef = r.clone(),
                Node::Pow(b, e) => {
                    let (b, e) = (*b, *e);
                    match ex.as_num(e).cloned() {
                        Some(k) if k.is_negative() => {
                            let p = self.power(b, &k.abs());
                            denom.push(p);
                        }
                        Some(k) => {
                            let p = self.power(b, &k);
                            numer.push(p.0);
                        }
                        None => {
                            let base = self.code_at(b, Prec::Postfix);
                            let exp = self.code_at(e, Prec::Sum);
                            self.ops.calls += 1;
                            numer.push(format!("{base}.powf({exp})"));
                        }
                    }
                }
                _ => numer.push(self.code_at(f, Prec::Product)),
            }
        }
        let negative = coef.is_negative();
        let coef = coef.abs();
        if !coef.is_one() {
            numer.insert(0, number(&coef).0);
        }
        self.ops.muls += numer.len().saturating_sub(1) + denom.len().saturating_sub(1);
        let mut s = if numer.is_empty() { "F::one()".to_string() } else { numer.join(" * ") };
        let mut prec = if numer.len() > 1 { Prec::Product } else { Prec::Postfix };
        if !denom.is_empty() {
            self.ops.divs += 1;
            s.push_str(" / ");
            if denom.len() == 1 && denom[0].1 == Prec::Postfix {
                s.push_str(&denom[0].0);
            } else {
                let all: Vec<&str> = denom.iter().map(|d| d.0.as_str()).collect();
                s.push_str(&format!("({})", all.join(" * ")));
            }
            prec = Prec::Product;
        }
        (negative, s, prec)
    }

    /// `b^k` for a positive rational `k`, as a factor (product level or tighter).
    fn power(&mut self, b: Id, k: &Rational) -> (String, Prec) {
        let base = self.code_at(b, Prec::Postfix);
        if k.is_one() {
            return (base, Prec::Postfix);
        }
        if let Some(n) = k.to_i64() {
            // A square written as a product repeats its base; past a few lines the base
            // is not repeated (a chain of squares would double the text at each level).
            if n == 2 && base.len() <= SQUARE_TEXT {
                self.ops.muls += 1;
                return (format!("{base} * {base}"), Prec::Product);
            }
            self.ops.calls += 1;
            return (format!("{base}.powi({n})"), Prec::Postfix);
        }
        self.ops.calls += 1;
        if *k == Rational::frac(1, 2).expect("nonzero") {
            return (format!("{base}.sqrt()"), Prec::Postfix);
        }
        (format!("{base}.powf({})", number(k).0), Prec::Postfix)
    }
}

/// The longest base (as text) that a square writes twice, `b * b`; a longer one is
/// `b.powi(2)`.
const SQUARE_TEXT: usize = 200;

/// The children of a node.
fn children(ex: &Exprs, id: Id) -> Vec<Id> {
    match ex.node(id) {
        Node::Num(_) | Node::Sym(_) => Vec::new(),
        Node::Add(xs) | Node::Mul(xs) => xs.to_vec(),
        Node::Pow(b, e) => vec![*b, *e],
        Node::Call(_, a) => vec![*a],
    }
}

/// A number as a generic float: `k(0.15)` (folded to a constant for f32 and f64).
fn number(r: &Rational) -> (String, Prec) {
    let v = r.to_f64();
    if v == 1.0 {
        return ("F::one()".into(), Prec::Postfix);
    }
    if v == 0.0 {
        return ("F::zero()".into(), Prec::Postfix);
    }
    let text = format!("{:?}", v.abs());
    let lit = if v < 0.0 { format!("k::<F>(-{text})") } else { format!("k::<F>({text})") };
    (lit, Prec::Postfix)
}

fn paren_if(s: String, p: Prec, min: Prec) -> String {
    if p < min { format!("({s})") } else { s }
}
