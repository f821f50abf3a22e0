//! The store of nodes and the constructors that keep every node in canonical shape.

use std::cmp::Ordering;
use std::collections::HashMap;

use crate::symbol::SymbolInfo;
use crate::{Func, Id, Node, Rational, SymError, Symbol, SymbolKind};

/// The store of all expressions and symbols of one problem.
///
/// Nodes are hash-consed: building the same expression twice yields the same [`Id`].
/// Constructors apply the automatic simplifications of a computer algebra system (flatten,
/// collect like terms and like factors, fold numbers) so every node is in canonical shape.
#[derive(Debug, Clone)]
pub struct Exprs {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    symbols: Vec<SymbolInfo>,
    by_name: HashMap<String, Symbol>,
    derivatives: HashMap<(Symbol, u8), Symbol>,
    pub(crate) canon_cache: crate::canon::CanonCache,
}

impl Default for Exprs {
    fn default() -> Self {
        Self::new()
    }
}

impl Exprs {
    /// An empty store.
    pub fn new() -> Exprs {
        let mut exprs = Exprs {
            nodes: Vec::new(),
            index: HashMap::new(),
            symbols: Vec::new(),
            by_name: HashMap::new(),
            derivatives: HashMap::new(),
            canon_cache: Default::default(),
        };
        exprs.intern(Node::Num(Rational::zero()));
        exprs.intern(Node::Num(Rational::one()));
        exprs
    }

    /// Number of nodes in the store.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the store holds no node (never true: 0 and 1 always exist).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    pub(crate) fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("more than 2^32 expression nodes"));
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        id
    }

    // ---- symbols -------------------------------------------------------------------

    /// Declares a symbol, or returns the existing one of that name and kind.
    ///
    /// Fails when the name is taken by a symbol of another kind.
    pub fn declare(&mut self, name: &str, kind: SymbolKind) -> Result<Symbol, SymError> {
        if let Some(&s) = self.by_name.get(name) {
            let existing = self.symbols[s.index()].kind;
            if existing == kind {
                return Ok(s);
            }
            return Err(SymError::Redeclared { name: name.to_string() });
        }
        let s = self.push_symbol(name, kind);
        self.by_name.insert(name.to_string(), s);
        if kind == SymbolKind::Coordinate {
            self.derivative(s, 1);
            self.derivative(s, 2);
        }
        Ok(s)
    }

    fn push_symbol(&mut self, name: &str, kind: SymbolKind) -> Symbol {
        let s = Symbol(self.symbols.len() as u32);
        self.symbols.push(SymbolInfo { name: name.to_string(), kind });
        s
    }

    /// The `order`-th time derivative of `base`: a coordinate, or itself a derivative of
    /// one (then the orders add). For any other symbol, `None`.
    pub fn derivative(&mut self, base: Symbol, order: u8) -> Option<Symbol> {
        let (coordinate, order) = match self.symbol_kind(base) {
            SymbolKind::Coordinate => (base, order),
            SymbolKind::Derivative { of, order: o } => (of, o.checked_add(order)?),
            _ => return None,
        };
        if order == 0 {
            return Some(coordinate);
        }
        if let Some(&s) = self.derivatives.get(&(coordinate, order)) {
            return Some(s);
        }
        let name = self.symbols[coordinate.index()].name.clone();
        let s = self.push_symbol(&name, SymbolKind::Derivative { of: coordinate, order });
        self.derivatives.insert((coordinate, order), s);
        Some(s)
    }

    /// Looks a symbol up by name (derivatives are reached through [`Exprs::derivative`]).
    pub fn lookup(&self, name: &str) -> Option<Symbol> {
        self.by_name.get(name).copied()
    }

    /// All declared names, in declaration order (for "did you mean" hints).
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.symbols
            .iter()
            .filter(|s| !matches!(s.kind, SymbolKind::Derivative { .. }))
            .map(|s| s.name.as_str())
    }

    /// The symbol's name (for a derivative, the name of its coordinate).
    pub fn symbol_name(&self, s: Symbol) -> &str {
        &self.symbols[s.index()].name
    }

    /// What the symbol stands for.
    pub fn symbol_kind(&self, s: Symbol) -> SymbolKind {
        self.symbols[s.index()].kind
    }

    /// Number of symbols declared (derivatives included).
    pub fn symbol_count(&self) -> usize {
        self.symbols.len()
    }

    /// Declares a parameter and returns it as an expression.
    ///
    /// # Panics
    /// When the name is already declared with another kind; use [`Exprs::declare`] to get
    /// an error value instead.
    pub fn parameter(&mut self, name: &str) -> Id {
        self.declared(name, SymbolKind::Parameter)
    }

    /// Declares a coordinate and returns it as an expression (see [`Exprs::parameter`]).
    pub fn coordinate(&mut self, name: &str) -> Id {
        self.declared(name, SymbolKind::Coordinate)
    }

    /// Declares an input and returns it as an expression (see [`Exprs::parameter`]).
    pub fn input(&mut self, name: &str) -> Id {
        self.declared(name, SymbolKind::Input)
    }

    /// Declares a plain symbol and returns it as an expression (see [`Exprs::parameter`]).
    pub fn plain(&mut self, name: &str) -> Id {
        self.declared(name, SymbolKind::Plain)
    }

    fn declared(&mut self, name: &str, kind: SymbolKind) -> Id {
        match self.declare(name, kind) {
            Ok(s) => self.sym(s),
            Err(e) => panic!("{e}"),
        }
    }

    /// `dot(q)` as an expression, for a coordinate expression `q`.
    pub fn dot(&mut self, q: Id) -> Option<Id> {
        self.nth_dot(q, 1)
    }

    /// `ddot(q)` as an expression, for a coordinate expression `q`.
    pub fn ddot(&mut self, q: Id) -> Option<Id> {
        self.nth_dot(q, 2)
    }

    fn nth_dot(&mut self, q: Id, order: u8) -> Option<Id> {
        let Node::Sym(s) = *self.node(q) else { return None };
        let d = self.derivative(s, order)?;
        Some(self.sym(d))
    }

    // ---- leaves --------------------------------------------------------------------

    /// A number.
    pub fn num(&mut self, r: Rational) -> Id {
        self.intern(Node::Num(r))
    }

    /// An integer.
    pub fn int(&mut self, n: i64) -> Id {
        self.num(Rational::int(n))
    }

    /// The number 0.
    pub fn zero(&self) -> Id {
        Id(0)
    }

    /// The number 1.
    pub fn one(&self) -> Id {
        Id(1)
    }

    /// A symbol as an expression.
    pub fn sym(&mut self, s: Symbol) -> Id {
        self.intern(Node::Sym(s))
    }

    /// The number behind an id, if it is one.
    pub fn as_num(&self, id: Id) -> Option<&Rational> {
        match self.node(id) {
            Node::Num(r) => Some(r),
            _ => None,
        }
    }

    /// The symbol behind an id, if it is one.
    pub fn as_sym(&self, id: Id) -> Option<Symbol> {
        match self.node(id) {
            Node::Sym(s) => Some(*s),
            _ => None,
        }
    }

    /// Whether the expression is the number 0.
    pub fn is_zero(&self, id: Id) -> bool {
        id == self.zero()
    }

    // ---- sums ----------------------------------------------------------------------

    /// `a + b`.
    pub fn add2(&mut self, a: Id, b: Id) -> Id {
        self.add(&[a, b])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(&[a, nb])
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        let m1 = self.int(-1);
        self.mul(&[m1, a])
    }

    /// The sum of `terms`, flattened, with like terms collected and numbers folded.
    pub fn add(&mut self, terms: &[Id]) -> Id {
        let mut constant = Rational::zero();
        let mut split: Vec<(Id, Rational)> = Vec::with_capacity(terms.len());
        for &t in terms {
            match self.node(t) {
                Node::Num(r) => constant = &constant + r,
                Node::Add(ts) => {
                    let ts = ts.clone();
                    for &u in ts.iter() {
                        match self.node(u) {
                            Node::Num(r) => constant = &constant + r,
                            _ => split.push(self.split_coefficient(u)),
                        }
                    }
                }
                _ => split.push(self.split_coefficient(t)),
            }
        }
        if split.len() > 1 {
            split.sort_by(|a, b| self.cmp_term(a.0, b.0));
        }
        let mut out: Vec<Id> = Vec::with_capacity(split.len() + 1);
        if !constant.is_zero() {
            out.push(self.num(constant));
        }
        let mut i = 0;
        while i < split.len() {
            let rest = split[i].0;
            let mut c = split[i].1.clone();
            let mut j = i + 1;
            while j < split.len() && split[j].0 == rest {
                c = &c + &split[j].1;
                j += 1;
            }
            i = j;
            if !c.is_zero() {
                out.push(self.with_coefficient(c, rest));
            }
        }
        match out.len() {
            0 => self.zero(),
            1 => out[0],
            _ => self.intern(Node::Add(out.into_boxed_slice())),
        }
    }

    /// Splits a non-number term into (rest, coefficient): `3*x*y` → (`x*y`, 3).
    pub(crate) fn split_coefficient(&mut self, t: Id) -> (Id, Rational) {
        if let Node::Mul(fs) = self.node(t)
            && let Node::Num(c) = self.node(fs[0])
        {
            let c = c.clone();
            let rest = if fs.len() == 2 {
                fs[1]
            } else {
                let rest: Box<[Id]> = fs[1..].into();
                self.intern(Node::Mul(rest))
            };
            return (rest, c);
        }
        (t, Rational::one())
    }

    /// `c * rest` for a canonical `rest` that holds no numeric factor.
    fn with_coefficient(&mut self, c: Rational, rest: Id) -> Id {
        if c.is_one() {
            return rest;
        }
        if let Node::Add(_) = self.node(rest) {
            let c = self.num(c);
            return self.mul(&[c, rest]);
        }
        let c = self.num(c);
        let factors: Box<[Id]> = match self.node(rest) {
            Node::Mul(fs) => std::iter::once(c).chain(fs.iter().copied()).collect(),
            _ => Box::new([c, rest]),
        };
        self.intern(Node::Mul(factors))
    }

    // ---- products ------------------------------------------------------------------

    /// `a * b`.
    pub fn mul2(&mut self, a: Id, b: Id) -> Id {
        self.mul(&[a, b])
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let m1 = self.int(-1);
        let inv = self.pow(b, m1);
        self.mul(&[a, inv])
    }

    /// The product of `factors`, flattened, with powers of a common base collected and
    /// numbers folded; a number times a sum is distributed.
    pub fn mul(&mut self, factors: &[Id]) -> Id {
        let mut coef = Rational::one();
        let mut split: Vec<(Id, Id)> = Vec::with_capacity(factors.len());
        for &f in factors {
            match self.node(f) {
                Node::Num(r) => coef = &coef * r,
                Node::Mul(fs) => {
                    let fs = fs.clone();
                    for &g in fs.iter() {
                        match self.node(g) {
                            Node::Num(r) => coef = &coef * r,
                            _ => split.push(self.split_power(g)),
                        }
                    }
                }
                _ => split.push(self.split_power(f)),
            }
        }
        if coef.is_zero() {
            return self.zero();
        }
        if split.len() > 1 {
            split.sort_by(|a, b| self.cmp(a.0, b.0));
        }
        let mut out: Vec<Id> = Vec::with_capacity(split.len() + 1);
        let mut i = 0;
        while i < split.len() {
            let base = split[i].0;
            let mut j = i + 1;
            while j < split.len() && split[j].0 == base {
                j += 1;
            }
            let exponent = if j == i + 1 {
                split[i].1
            } else {
                let exps: Vec<Id> = split[i..j].iter().map(|p| p.1).collect();
                self.add(&exps)
            };
            i = j;
            let p = self.pow(base, exponent);
            match self.node(p) {
                Node::Num(r) => coef = &coef * r,
                Node::Mul(fs) => {
                    // A power that split into factors, e.g. (4*x)^(1/2) → 2*x^(1/2).
                    for &g in fs.iter() {
                        match self.node(g) {
                            Node::Num(r) => coef = &coef * r,
                            _ => out.push(g),
                        }
                    }
                }
                _ => out.push(p),
            }
        }
        if coef.is_zero() {
            return self.zero();
        }
        if out.len() > 1 {
            // Powers that folded may have changed the order of bases; keep it canonical.
            out.sort_by(|&a, &b| self.cmp_factor(a, b));
        }
        if out.len() == 1 && coef.is_one() {
            return out[0];
        }
        if out.is_empty() {
            return self.num(coef);
        }
        if out.len() == 1
            && let Node::Add(ts) = self.node(out[0])
        {
            // c * (a + b) → c*a + c*b, so that like terms meet.
            let ts = ts.clone();
            let c = self.num(coef);
            let scaled: Vec<Id> = ts.iter().map(|&t| self.mul(&[c, t])).collect();
            return self.add(&scaled);
        }
        let mut all = Vec::with_capacity(out.len() + 1);
        if !coef.is_one() {
            all.push(self.num(coef));
        }
        all.extend(out);
        self.intern(Node::Mul(all.into_boxed_slice()))
    }

    /// Splits a factor into (base, exponent): `x^2` → (`x`, 2), `x` → (`x`, 1).
    fn split_power(&mut self, f: Id) -> (Id, Id) {
        match *self.node(f) {
            Node::Pow(b, e) => (b, e),
            _ => (f, self.one()),
        }
    }

    fn cmp_factor(&self, a: Id, b: Id) -> Ordering {
        let base = |id: Id| match *self.node(id) {
            Node::Pow(b, _) => b,
            _ => id,
        };
        self.cmp(base(a), base(b)).then_with(|| self.cmp(a, b))
    }

    // ---- powers --------------------------------------------------------------------

    /// `base ^ n` for an integer `n`.
    pub fn powi(&mut self, base: Id, n: i64) -> Id {
        let e = self.int(n);
        self.pow(base, e)
    }

    /// `sqrt(a)`, which is `a^(1/2)`.
    pub fn sqrt(&mut self, a: Id) -> Id {
        let half = self.num(Rational::frac(1, 2).expect("nonzero"));
        self.pow(a, half)
    }

    /// `base ^ exponent`, simplified where that is valid for all real values.
    pub fn pow(&mut self, base: Id, exponent: Id) -> Id {
        let e_num = self.as_num(exponent).cloned();
        if let Some(e) = &e_num {
            if e.is_zero() {
                return self.one();
            }
            if e.is_one() {
                return base;
            }
        }
        match (self.node(base).clone(), e_num) {
            (Node::Num(b), _) if b.is_one() => self.one(),
            (Node::Num(b), Some(e)) if e.is_integer() => {
                match e.to_i64().and_then(|n| b.pow_int(n)) {
                    Some(v) => self.num(v),
                    None => self.intern(Node::Pow(base, exponent)),
                }
            }
            (Node::Num(b), Some(e)) if !b.is_negative() => {
                // Exact roots: (4/9)^(3/2) = 8/27.
                let q = e.denom().try_into().ok().filter(|&q: &u32| q <= 64);
                let p = e.numer().try_into().ok().filter(|p: &i64| p.unsigned_abs() <= 4096);
                if let (Some(q), Some(p)) = (q, p)
                    && let Some(root) = b.exact_root(q)
                {
                    let r = self.num(root);
                    return self.powi(r, p);
                }
                self.intern(Node::Pow(base, exponent))
            }
            (Node::Pow(b, e1), Some(e)) if e.is_integer() => {
                let e2 = self.num(e);
                let e = self.mul(&[e1, e2]);
                self.pow(b, e)
            }
            (Node::Mul(fs), Some(e)) if e.is_integer() => {
                let fs: Vec<Id> = fs.iter().map(|&f| self.pow(f, exponent)).collect();
                self.mul(&fs)
            }
            (Node::Call(Func::Exp, a), _) => {
                let a = self.mul(&[a, exponent]);
                self.call(Func::Exp, a)
            }
            _ => self.intern(Node::Pow(base, exponent)),
        }
    }

    // ---- functions -----------------------------------------------------------------

    /// `sin(a)`.
    pub fn sin(&mut self, a: Id) -> Id {
        self.call(Func::Sin, a)
    }

    /// `cos(a)`.
    pub fn cos(&mut self, a: Id) -> Id {
        self.call(Func::Cos, a)
    }

    /// `f(a)`, with the identities valid for every real argument applied: values at zero,
    /// parity (`sin(-a) = -sin(a)`, `cos(-a) = cos(a)`), `exp(ln(a)) = a`, `ln(exp(a)) = a`.
    pub fn call(&mut self, f: Func, a: Id) -> Id {
        let zero = self.is_zero(a);
        match f {
            Func::Sin | Func::Tan if zero => self.zero(),
            Func::Cos | Func::Exp if zero => self.one(),
            Func::Sin | Func::Tan if self.is_negative_form(a) => {
                let na = self.neg(a);
                let v = self.call(f, na);
                self.neg(v)
            }
            Func::Cos if self.is_negative_form(a) => {
                let na = self.neg(a);
                self.call(f, na)
            }
            Func::Exp => match *self.node(a) {
                Node::Call(Func::Ln, inner) => inner,
                _ => self.intern(Node::Call(f, a)),
            },
            Func::Ln => match *self.node(a) {
                Node::Num(ref r) if r.is_one() => self.zero(),
                Node::Call(Func::Exp, inner) => inner,
                _ => self.intern(Node::Call(f, a)),
            },
            _ => self.intern(Node::Call(f, a)),
        }
    }

    /// Whether the canonical sign of `a` is negative: a negative number, a product with a
    /// negative coefficient, or a sum whose first non-constant term is one of those.
    pub(crate) fn is_negative_form(&self, a: Id) -> bool {
        match self.node(a) {
            Node::Num(r) => r.is_negative(),
            Node::Mul(fs) => matches!(self.node(fs[0]), Node::Num(r) if r.is_negative()),
            Node::Add(ts) => ts
                .iter()
                .find(|&&t| !matches!(self.node(t), Node::Num(_)))
                .is_some_and(|&t| self.is_negative_form(t)),
            _ => false,
        }
    }

    // ---- order ---------------------------------------------------------------------

    /// The canonical order of expressions: by structure alone (numbers, symbols by name,
    /// calls, powers, products, sums), never by id or hash, so it does not depend on the
    /// order in which expressions were built.
    pub fn cmp(&self, a: Id, b: Id) -> Ordering {
        if a == b {
            return Ordering::Equal;
        }
        let (na, nb) = (self.node(a), self.node(b));
        // Factors read as one writes them: number, parameters, coordinates, functions of
        // them, then velocities and accelerations: `2*l*m*cos(phi)*dot(phi)`.
        let rank = |n: &Node| match n {
            Node::Num(_) => 0,
            Node::Sym(s) => match self.symbol_kind(*s) {
                SymbolKind::Derivative { .. } => 3,
                _ => 1,
            },
            Node::Call(..) => 2,
            Node::Pow(..) => 4,
            Node::Mul(_) => 5,
            Node::Add(_) => 6,
        };
        rank(na).cmp(&rank(nb)).then_with(|| match (na, nb) {
            (Node::Num(x), Node::Num(y)) => x.cmp(y),
            (Node::Sym(x), Node::Sym(y)) => self.cmp_symbol(*x, *y),
            (Node::Call(f, x), Node::Call(g, y)) => {
                f.name().cmp(g.name()).then_with(|| self.cmp(*x, *y))
            }
            (Node::Pow(b1, e1), Node::Pow(b2, e2)) => {
                self.cmp(*b1, *b2).then_with(|| self.cmp(*e1, *e2))
            }
            (Node::Mul(xs), Node::Mul(ys)) | (Node::Add(xs), Node::Add(ys)) => {
                for (&x, &y) in xs.iter().zip(ys.iter()) {
                    let o = self.cmp(x, y);
                    if o != Ordering::Equal {
                        return o;
                    }
                }
                xs.len().cmp(&ys.len())
            }
            _ => Ordering::Equal,
        })
    }

    /// The order of terms in a sum: monomials compared factor by factor (by base, higher
    /// powers first), so `a^2 + 2*a*b + b^2` reads as one writes it.
    pub(crate) fn cmp_term(&self, a: Id, b: Id) -> Ordering {
        if a == b {
            return Ordering::Equal;
        }
        let fa = self.factor_list(a);
        let fb = self.factor_list(b);
        for (&x, &y) in fa.iter().zip(fb.iter()) {
            let (bx, ex) = self.base_exp(x);
            let (by, ey) = self.base_exp(y);
            let o = self.cmp(bx, by).then_with(|| match (self.as_num(ex), self.as_num(ey)) {
                (Some(p), Some(q)) => q.cmp(p),
                _ => self.cmp(ey, ex),
            });
            if o != Ordering::Equal {
                return o;
            }
        }
        fa.len().cmp(&fb.len()).then_with(|| self.cmp(a, b))
    }

    fn factor_list(&self, id: Id) -> Vec<Id> {
        match self.node(id) {
            Node::Mul(fs) => fs.iter().copied().filter(|&f| self.as_num(f).is_none()).collect(),
            _ => vec![id],
        }
    }

    fn base_exp(&self, f: Id) -> (Id, Id) {
        match *self.node(f) {
            Node::Pow(b, e) => (b, e),
            _ => (f, Id(1)),
        }
    }

    fn cmp_symbol(&self, x: Symbol, y: Symbol) -> Ordering {
        let key = |s: Symbol| {
            let order = match self.symbol_kind(s) {
                SymbolKind::Derivative { order, .. } => order,
                _ => 0,
            };
            (self.symbol_name(s), order)
        };
        key(x).cmp(&key(y)).then(x.cmp(&y))
    }
}
