//! The store of nodes and the constructors that keep every node in canonical shape.

use std::cmp::Ordering;
use std::collections::HashMap;

use crate::symbol::SymbolInfo;
use crate::{Func, Id, Node, Rational, SymError, Symbol, SymbolKind};

use smallvec::SmallVec;

/// A short list of ids on the stack: the terms or factors a sum or product is built from.
pub(crate) type Ids = SmallVec<[Id; 8]>;

/// The store of all expressions and symbols of one problem.
///
/// Nodes are hash-consed: building the same expression twice yields the same [`Id`].
/// Constructors apply the automatic simplifications of a computer algebra system (flatten,
/// collect like terms and like factors, fold numbers) so every node is in canonical shape.
#[derive(Debug, Clone)]
pub struct Exprs {
    nodes: Vec<Node>,
    /// Each node's order key ([`Exprs::order_key`]), by id: where two differ, they are the
    /// canonical order of the two nodes, and [`Exprs::cmp`] need not walk them.
    keys: Vec<u64>,
    /// The id of every node, found by the node's hash: each node is stored once, in
    /// `nodes`, and the table holds only ids.
    index: hashbrown::HashTable<(u64, Id)>,
    symbols: Vec<SymbolInfo>,
    /// Each symbol's position in the canonical order of symbols.
    symbol_rank: Vec<u32>,
    by_name: HashMap<String, Symbol>,
    derivatives: HashMap<(Symbol, u8), Symbol>,
    pub(crate) canon_cache: crate::canon::CanonCache,
    /// The id of −1, once it exists.
    minus_one: Option<Id>,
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
            keys: Vec::new(),
            index: hashbrown::HashTable::new(),
            symbols: Vec::new(),
            symbol_rank: Vec::new(),
            by_name: HashMap::new(),
            derivatives: HashMap::new(),
            canon_cache: Default::default(),
            minus_one: None,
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
        let hash = hash_node(&node);
        let nodes = &self.nodes;
        if let Some(&(_, id)) =
            self.index.find(hash, |&(h, id)| h == hash && nodes[id.index()] == node)
        {
            return id;
        }
        self.push_node(hash, node)
    }

    /// The sum or product of `ids` (already in canonical order), found without building
    /// the node: most sums and products built are found, and building each would allocate
    /// its list only to drop it.
    pub(crate) fn intern_list(&mut self, kind: List, ids: &[Id]) -> Id {
        let hash = hash_list(kind, ids);
        let nodes = &self.nodes;
        let same = |id: Id| match (&nodes[id.index()], kind) {
            (Node::Add(ts), List::Add) | (Node::Mul(ts), List::Mul) => **ts == *ids,
            _ => false,
        };
        if let Some(&(_, id)) = self.index.find(hash, |&(h, id)| h == hash && same(id)) {
            return id;
        }
        let node = match kind {
            List::Add => Node::Add(ids.into()),
            List::Mul => Node::Mul(ids.into()),
        };
        self.push_node(hash, node)
    }

    /// Makes room for `additional` more nodes, and as many entries in each cache of the
    /// canonical form, so that a derivation whose size is known roughly does not grow its
    /// tables step by step (each step rehashes every entry).
    pub fn reserve(&mut self, additional: usize) {
        self.nodes.reserve(additional);
        self.keys.reserve(additional);
        self.index.reserve(additional, |&(h, _)| h);
        self.canon_cache.reserve(additional);
    }

    fn push_node(&mut self, hash: u64, node: Node) -> Id {
        let id = Id(u32::try_from(self.nodes.len()).expect("more than 2^32 expression nodes"));
        let key = self.order_key(&node);
        self.keys.push(key);
        self.nodes.push(node);
        // The table keeps each node's hash, so growing it never touches the nodes.
        self.index.insert_unique(hash, (hash, id), |&(h, _)| h);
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
        // The rank of every symbol in the canonical order, so that comparing two symbols
        // is comparing two integers (symbols are few; expressions compare them a lot).
        let mut order: Vec<Symbol> = (0..self.symbols.len() as u32).map(Symbol).collect();
        order.sort_by(|&x, &y| self.symbol_key(x).cmp(&self.symbol_key(y)).then(x.cmp(&y)));
        self.symbol_rank.resize(order.len(), 0);
        for (rank, x) in order.into_iter().enumerate() {
            self.symbol_rank[x.index()] = rank as u32;
        }
        s
    }

    /// What symbols are ordered by: name, then derivative order.
    fn symbol_key(&self, s: Symbol) -> (&str, u8) {
        let order = match self.symbol_kind(s) {
            SymbolKind::Derivative { order, .. } => order,
            _ => 0,
        };
        (self.symbol_name(s), order)
    }

    /// The `order`-th time derivative of `base`: a coordinate or a speed, or itself a
    /// derivative of one (then the orders add). For any other symbol, `None`.
    pub fn derivative(&mut self, base: Symbol, order: u8) -> Option<Symbol> {
        let (coordinate, order) = match self.symbol_kind(base) {
            SymbolKind::Coordinate | SymbolKind::Speed => (base, order),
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
        // A product keeps its factors and flips its coefficient: the node `mul` would
        // build, without sorting and merging factors that are sorted and merged already.
        if let Node::Mul(fs) = self.node(a) {
            let factors: Vec<Id> = match self.node(fs[0]) {
                Node::Num(c) => {
                    let c = -c;
                    let rest = &fs[1..];
                    if let [f] = rest
                        && matches!(self.node(*f), Node::Add(_))
                        && !self.is_grouped(*f)
                    {
                        // c·(a + b) is distributed by `mul`.
                        let m1 = self.minus_one();
                        return self.mul(&[m1, a]);
                    }
                    if c.is_one() {
                        return match rest {
                            [f] => *f,
                            _ => self.intern(Node::Mul(rest.into())),
                        };
                    }
                    let rest = rest.to_vec();
                    let c = self.num(c);
                    std::iter::once(c).chain(rest).collect()
                }
                _ => {
                    let fs = fs.to_vec();
                    let m1 = self.minus_one();
                    std::iter::once(m1).chain(fs).collect()
                }
            };
            return self.intern_list(List::Mul, &factors);
        }
        if let Node::Add(ts) = self.node(a)
            && !self.is_grouped(a)
        {
            // Each term negated: the order of a sum's terms ignores their coefficients and
            // no two are alike, so the negated terms are the sum `mul` distributes to.
            let ts = Ids::from_slice(ts);
            let negated: Ids = ts.iter().map(|&t| self.neg(t)).collect();
            let r = self.intern_list(List::Add, &negated);
            debug_assert_eq!(r, {
                let m1 = self.minus_one();
                self.mul(&[m1, a])
            });
            return r;
        }
        let m1 = self.minus_one();
        self.mul(&[m1, a])
    }

    /// The number −1 (built once: negation is everywhere).
    fn minus_one(&mut self) -> Id {
        match self.minus_one {
            Some(id) => id,
            None => {
                let id = self.int(-1);
                self.minus_one = Some(id);
                id
            }
        }
    }

    /// The sum of `terms`, flattened, with like terms collected and numbers folded.
    pub fn add(&mut self, terms: &[Id]) -> Id {
        // The constant (most sums have none).
        let mut constant = Folded::Empty;
        // The non-number terms; like terms (equal but for the coefficient) are collected
        // below without building their coefficient-free parts as nodes.
        let mut split: Ids = SmallVec::with_capacity(terms.len());
        for &t in terms {
            match self.node(t) {
                Node::Num(_) => constant.plus(self, t),
                Node::Add(ts) => {
                    for &u in ts.iter() {
                        match &self.nodes[u.index()] {
                            Node::Num(_) => constant.plus(self, u),
                            _ => split.push(u),
                        }
                    }
                }
                _ => split.push(t),
            }
        }
        if split.len() > 1 {
            split.sort_by(|&a, &b| self.cmp_rest(a, b));
        }
        let mut out: Ids = SmallVec::with_capacity(split.len() + 1);
        if let Some(c) = constant.unless(self, Rational::is_zero).id(self) {
            out.push(c);
        }
        let mut i = 0;
        while i < split.len() {
            let mut j = i + 1;
            while j < split.len() && self.same_rest(split[i], split[j]) {
                j += 1;
            }
            if j == i + 1 {
                // A term without a like term stays as it is: `c * rest` is `c * rest`.
                out.push(split[i]);
            } else {
                let mut c = Rational::zero();
                for &t in &split[i..j] {
                    c = &c + &self.coefficient(t);
                }
                if !c.is_zero() {
                    let (rest, _) = self.split_coefficient(split[i]);
                    out.push(self.with_coefficient(c, rest));
                }
            }
            i = j;
        }
        match out.len() {
            0 => self.zero(),
            1 => out[0],
            _ => self.intern_list(List::Add, &out),
        }
    }

    /// A sum of the working form: `terms` added without flattening the sums among them,
    /// so a sum that other expressions share stays one node (`M_rs = M_{r+1,s} + e·P` keeps
    /// `M_{r+1,s}` whole, and code generation adds to it instead of adding its terms
    /// again). Zeros are dropped and the operands put in canonical order, so building it
    /// twice gives one node; its value is the flattened sum's, which [`Exprs::canonical`]
    /// reaches.
    pub fn add_grouped(&mut self, terms: &[Id]) -> Id {
        let mut keep: Vec<Id> = terms.iter().copied().filter(|&t| !self.is_zero(t)).collect();
        match keep.len() {
            0 => self.zero(),
            1 => keep[0],
            _ => {
                keep.sort_by(|&a, &b| self.cmp(a, b).then(a.cmp(&b)));
                self.intern_list(List::Add, &keep)
            }
        }
    }

    /// Whether a sum is a grouped sum of the working form ([`Exprs::add_grouped`]): one
    /// with a sum among its terms (a sum built by [`Exprs::add`] never has one).
    pub fn is_grouped(&self, e: Id) -> bool {
        match self.node(e) {
            Node::Add(ts) => ts.iter().any(|&t| matches!(self.node(t), Node::Add(_))),
            _ => false,
        }
    }

    /// The numeric coefficient of a non-number term: `3` of `3*x*y`, `1` of `x*y`.
    fn coefficient(&self, t: Id) -> Rational {
        if let Node::Mul(fs) = self.node(t)
            && let Node::Num(c) = self.node(fs[0])
        {
            return c.clone();
        }
        Rational::one()
    }

    /// Whether two non-number terms differ at most in their coefficient.
    fn same_rest(&self, a: Id, b: Id) -> bool {
        a == b || self.factor_list(&a) == self.factor_list(&b)
    }

    /// The order of two non-number terms in a sum, by their coefficient-free parts (see
    /// [`Exprs::cmp_factor_lists`]).
    pub(crate) fn cmp_rest(&self, a: Id, b: Id) -> Ordering {
        if a == b {
            return Ordering::Equal;
        }
        self.cmp_factor_lists(self.factor_list(&a), self.factor_list(&b))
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
        match self.merge_monomials(a, b) {
            Some(r) => {
                debug_assert_eq!(
                    r,
                    self.mul(&[a, b]),
                    "merge_monomials builds the node mul builds"
                );
                r
            }
            None => self.mul(&[a, b]),
        }
    }

    /// The product of factors taken in order from a canonical product, some left out (a
    /// number only first): the node [`Exprs::mul`] would build, without its sorting.
    /// Debug builds check that it is.
    pub fn mul_sorted(&mut self, factors: &[Id]) -> Id {
        let r = match factors {
            [] => self.one(),
            [f] => *f,
            [c, f] if self.as_num(*c).is_some() && matches!(self.node(*f), Node::Add(_)) => {
                self.mul(factors)
            }
            _ => self.intern_list(List::Mul, factors),
        };
        debug_assert_eq!(r, self.mul(factors), "mul_sorted of factors out of canonical order");
        r
    }

    /// `a * b` for two monomials whose factors have no base in common: their factor lists
    /// merged in canonical order, the coefficients multiplied. This is the node `mul`
    /// builds, without its sorting and its powers: `None` (use `mul`) unless every factor
    /// is a symbol, a function, or a symbol or function to a number, which `mul` leaves as
    /// they are, and no base occurs in both.
    fn merge_monomials(&mut self, a: Id, b: Id) -> Option<Id> {
        // A number alone: one leaves the other as it is, and zero is zero (as `mul` folds
        // them); any other is a coefficient with no factors.
        let (one, zero) = (self.one(), self.zero());
        if a == one {
            return Some(b);
        }
        if b == one {
            return Some(a);
        }
        if a == zero || b == zero {
            return Some(zero);
        }
        let simple = |ex: &Exprs, f: Id| match ex.node(f) {
            Node::Sym(_) | Node::Call(..) => true,
            Node::Pow(base, e) => ex.is_plain_power(*base, *e),
            _ => false,
        };
        let parts = |ex: &Exprs, m: Id| -> Option<(Option<Id>, Ids)> {
            match ex.node(m) {
                Node::Mul(fs) => {
                    let (c, rest) = match ex.node(fs[0]) {
                        Node::Num(_) => (Some(fs[0]), &fs[1..]),
                        _ => (None, &fs[..]),
                    };
                    rest.iter().all(|&f| simple(ex, f)).then(|| (c, SmallVec::from_slice(rest)))
                }
                Node::Num(_) => Some((Some(m), SmallVec::new())),
                _ => simple(ex, m).then(|| (None, smallvec::smallvec![m])),
            }
        };
        let (ca, fa) = parts(self, a)?;
        let (cb, fb) = parts(self, b)?;
        let base = |ex: &Exprs, f: Id| match *ex.node(f) {
            Node::Pow(b, _) => b,
            _ => f,
        };
        let mut out: Ids = SmallVec::with_capacity(fa.len() + fb.len() + 1);
        // The coefficient's place, filled (or given up) below, so that it is not inserted
        // in front of the factors afterwards.
        let coefficient_first = ca.is_some() || cb.is_some();
        if coefficient_first {
            out.push(Id(0));
        }
        let (mut i, mut j) = (0, 0);
        while i < fa.len() && j < fb.len() {
            match self.cmp(base(self, fa[i]), base(self, fb[j])) {
                Ordering::Less => {
                    out.push(fa[i]);
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(fb[j]);
                    j += 1;
                }
                Ordering::Equal => {
                    // Powers of one symbol or sine, cosine, tangent or logarithm: the
                    // exponents added, as `mul` collects them.
                    let b = base(self, fa[i]);
                    if !matches!(
                        self.node(b),
                        Node::Sym(_) | Node::Call(Func::Sin | Func::Cos | Func::Tan | Func::Ln, _)
                    ) {
                        return None;
                    }
                    let e = &self.exponent(fa[i]) + &self.exponent(fb[j]);
                    let e = self.num(e);
                    let p = self.pow(b, e);
                    match self.node(p) {
                        _ if p == self.one() => {}
                        Node::Pow(pb, _) if *pb == b => out.push(p),
                        _ if p == b => out.push(p),
                        _ => return None,
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        // One by one: a few ids each, where `extend_from_slice` calls `memcpy`.
        for &f in fa[i..].iter().chain(&fb[j..]) {
            out.push(f);
        }
        let coef = match (ca, cb) {
            (None, None) => None,
            (Some(c), None) | (None, Some(c)) => Some(c),
            (Some(x), Some(y)) => {
                let c = self.as_num(x).expect("a number") * self.as_num(y).expect("a number");
                match c {
                    c if c.is_zero() => return None,
                    c if c.is_one() => None,
                    c => Some(self.num(c)),
                }
            }
        };
        match coef {
            Some(c) => out[0] = c,
            None if coefficient_first => {
                out.remove(0);
            }
            None => {}
        }
        Some(match out.len() {
            0 => self.one(),
            1 => out[0],
            _ => self.intern_list(List::Mul, &out),
        })
    }

    /// The numeric exponent of a factor that `merge_monomials` accepts (1 unless a power).
    fn exponent(&self, f: Id) -> Rational {
        match *self.node(f) {
            Node::Pow(_, e) => self.as_num(e).cloned().unwrap_or_else(Rational::one),
            _ => Rational::one(),
        }
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        let m1 = self.minus_one();
        let inv = self.pow(b, m1);
        self.mul(&[a, inv])
    }

    /// The product of `factors`, flattened, with powers of a common base collected and
    /// numbers folded; a number times a sum is distributed.
    pub fn mul(&mut self, factors: &[Id]) -> Id {
        // The coefficient (most products have none, or one number as it is).
        let mut coef = Folded::Empty;
        let mut split: SmallVec<[(Id, Id); 8]> = SmallVec::with_capacity(factors.len() + 4);
        for &f in factors {
            match &self.nodes[f.index()] {
                Node::Num(_) => coef.times(self, f),
                Node::Mul(fs) => {
                    for &g in fs.iter() {
                        match &self.nodes[g.index()] {
                            Node::Num(_) => coef.times(self, g),
                            _ => split.push(self.split_power(g)),
                        }
                    }
                }
                _ => split.push(self.split_power(f)),
            }
        }
        if coef.is_zero(self) {
            return self.zero();
        }
        if split.len() > 1 {
            split.sort_by(|a, b| self.cmp(a.0, b.0));
        }
        let mut out: Ids = SmallVec::with_capacity(split.len() + 1);
        // Whether a power folded into something with another base, so that `out` may be
        // out of order (otherwise it is in the order of the bases, sorted above).
        let mut reordered = false;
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
                let exps: Ids = split[i..j].iter().map(|p| p.1).collect();
                self.add(&exps)
            };
            i = j;
            let p = self.pow(base, exponent);
            match &self.nodes[p.index()] {
                Node::Num(_) => coef.times(self, p),
                Node::Mul(fs) => {
                    // A power that split into factors, e.g. (4*x)^(1/2) → 2*x^(1/2).
                    reordered = true;
                    for &g in fs.iter() {
                        match &self.nodes[g.index()] {
                            Node::Num(_) => coef.times(self, g),
                            _ => out.push(g),
                        }
                    }
                }
                Node::Pow(b, _) if *b == base => out.push(p),
                _ => {
                    reordered |= p != base;
                    out.push(p);
                }
            }
        }
        let coef = coef.unless(self, Rational::is_one);
        if coef.is_zero(self) {
            return self.zero();
        }
        if reordered && out.len() > 1 {
            // Powers that folded may have changed the order of bases; keep it canonical.
            out.sort_by(|&a, &b| self.cmp_factor(a, b));
            // A power of a product that split into factors, `(a*b)^-1 = a^-1*b^-1`, can
            // meet a factor of the same base (`a * (a*b)^-1`): collect those once more.
            // The second pass splits nothing again (no base is a product now), so it ends.
            let shared =
                out.windows(2).any(|w| self.split_power(w[0]).0 == self.split_power(w[1]).0);
            if shared {
                let mut all = out;
                all.extend(coef.id(self));
                return self.mul(&all);
            }
        }
        let Some(coef) = coef.id(self) else {
            return match out.len() {
                0 => self.one(),
                1 => out[0],
                _ => self.intern_list(List::Mul, &out),
            };
        };
        if out.is_empty() {
            return coef;
        }
        if out.len() == 1
            && let Node::Add(ts) = self.node(out[0])
            && !self.is_grouped(out[0])
        {
            // c * (a + b) → c*a + c*b, so that like terms meet (not into a grouped sum of
            // the working form, which stays whole).
            let ts = ts.clone();
            let c = coef;
            let scaled: Vec<Id> = ts.iter().map(|&t| self.mul(&[c, t])).collect();
            return self.add(&scaled);
        }
        let mut all = Vec::with_capacity(out.len() + 1);
        all.push(coef);
        all.extend(out);
        self.intern_list(List::Mul, &all)
    }

    /// Splits a factor into (base, exponent): `x^2` → (`x`, 2), `x` → (`x`, 1).
    fn split_power(&self, f: Id) -> (Id, Id) {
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

    /// Whether `base ^ exponent` is a symbol, or a sine, cosine, tangent or logarithm, to a
    /// number: a power the constructors keep as it is.
    fn is_plain_power(&self, base: Id, exponent: Id) -> bool {
        matches!(
            self.node(base),
            Node::Sym(_) | Node::Call(Func::Sin | Func::Cos | Func::Tan | Func::Ln, _)
        ) && matches!(self.node(exponent), Node::Num(_))
    }

    /// `base ^ exponent`, simplified where that is valid for all real values.
    pub fn pow(&mut self, base: Id, exponent: Id) -> Id {
        // The common cases first, without cloning: x^1 = x, x^0 = 1 (ids 1 and 0 are the
        // numbers 1 and 0), a symbol or function to a number.
        if exponent == self.one() {
            return base;
        }
        if exponent == self.zero() {
            return self.one();
        }
        if self.is_plain_power(base, exponent) {
            return self.intern(Node::Pow(base, exponent));
        }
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
        let (ka, kb) = (self.keys[a.index()], self.keys[b.index()]);
        if ka != kb {
            debug_assert_eq!(ka.cmp(&kb), self.cmp_walk(a, b), "the order keys follow cmp");
            return ka.cmp(&kb);
        }
        self.cmp_walk(a, b)
    }

    /// A key of `node` monotone in the canonical order ([`Exprs::cmp`]): `cmp(a, b)` is
    /// `Less` wherever `key(a) < key(b)`, so two nodes whose keys differ are ordered by
    /// their keys, and only equal keys need the walk. The top three bits are the node's
    /// class (the rank `cmp` orders by first); below them what `cmp` compares next, as far
    /// as it fits: a symbol's name (its first seven bytes) and derivative order, a
    /// function's name and then its argument's key, a power's base's key, a sum's or
    /// product's first operand's key (a key cut short stays monotone). A number's rests
    /// at its class: its key never decides.
    fn order_key(&self, node: &Node) -> u64 {
        let class = |c: u64| c << 61;
        let below = |id: &Id, shift: u32| self.keys[id.index()] >> shift;
        match node {
            Node::Num(_) => class(0),
            Node::Sym(s) => {
                let (name, order) = self.symbol_key(*s);
                let derivative = matches!(
                    self.symbol_kind(*s),
                    SymbolKind::Derivative { .. } | SymbolKind::Speed
                );
                let mut prefix = 0u64;
                for (k, &byte) in name.as_bytes().iter().take(7).enumerate() {
                    prefix |= u64::from(byte) << (8 * (6 - k));
                }
                // The order counts only between equal names: one longer than its prefix
                // sorts after every name that is the prefix itself, whatever the order.
                let order = if name.len() > 7 { 31 } else { u64::from(order.min(31)) };
                class(if derivative { 3 } else { 1 }) | prefix << 5 | order
            }
            Node::Call(f, x) => class(2) | f.name_rank() << 58 | below(x, 6),
            Node::Pow(b, _) => class(4) | below(b, 3),
            Node::Mul(xs) => class(5) | below(&xs[0], 3),
            Node::Add(xs) => class(6) | below(&xs[0], 3),
        }
    }

    /// [`Exprs::cmp`] by walking the two nodes.
    fn cmp_walk(&self, a: Id, b: Id) -> Ordering {
        let (na, nb) = (self.node(a), self.node(b));
        // Factors read as one writes them: number, parameters, coordinates, functions of
        // them, then velocities and accelerations: `2*l*m*cos(phi)*dot(phi)`.
        let rank = |n: &Node| match n {
            Node::Num(_) => 0,
            Node::Sym(s) => match self.symbol_kind(*s) {
                SymbolKind::Derivative { .. } | SymbolKind::Speed => 3,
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
                if f == g {
                    self.cmp(*x, *y)
                } else {
                    f.name().cmp(g.name())
                }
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
    fn cmp_factor_lists(&self, fa: &[Id], fb: &[Id]) -> Ordering {
        for (&x, &y) in fa.iter().zip(fb.iter()) {
            if x == y {
                continue;
            }
            let (bx, ex) = self.base_exp(x);
            let (by, ey) = self.base_exp(y);
            let o = self.cmp(bx, by).then_with(|| match (self.as_num(ex), self.as_num(ey)) {
                _ if ex == ey => Ordering::Equal,
                (Some(p), Some(q)) => q.cmp(p),
                _ => self.cmp(ey, ex),
            });
            if o != Ordering::Equal {
                return o;
            }
        }
        fa.len().cmp(&fb.len())
    }

    /// The non-number factors of a term (a product's factors after its coefficient, or the
    /// term itself).
    fn factor_list<'a>(&'a self, id: &'a Id) -> &'a [Id] {
        match &self.nodes[id.index()] {
            Node::Mul(fs) => match self.node(fs[0]) {
                Node::Num(_) => &fs[1..],
                _ => fs,
            },
            _ => std::slice::from_ref(id),
        }
    }

    fn base_exp(&self, f: Id) -> (Id, Id) {
        match *self.node(f) {
            Node::Pow(b, e) => (b, e),
            _ => (f, Id(1)),
        }
    }

    /// Symbols by name, then derivative order, then declaration (precomputed ranks).
    fn cmp_symbol(&self, x: Symbol, y: Symbol) -> Ordering {
        self.symbol_rank[x.index()].cmp(&self.symbol_rank[y.index()])
    }
}

/// The hash of a node for the interning table: FxHash (one multiply per word), much
/// faster than SipHash on the short slices of ids that nodes are. Nothing iterates the
/// table, so the hash never shows in output.
fn hash_node(node: &Node) -> u64 {
    use std::hash::{Hash, Hasher};
    match node {
        Node::Add(ts) => hash_list(List::Add, ts),
        Node::Mul(fs) => hash_list(List::Mul, fs),
        _ => {
            let mut h = FxHasher(0);
            node.hash(&mut h);
            h.finish()
        }
    }
}

/// A number folded from number nodes, as `mul` collects a product's coefficient and `add`
/// a sum's constant: none yet (the operation's identity), one number as its node (most
/// products and sums: no arithmetic, no new number to intern), or a computed value.
enum Folded {
    Empty,
    Node(Id),
    Value(Rational),
}

impl Folded {
    /// Folds in the number node `n` by `op`.
    fn fold(&mut self, ex: &Exprs, n: Id, op: fn(&Rational, &Rational) -> Rational) {
        let r = ex.as_num(n).expect("a number node");
        *self = match std::mem::replace(self, Folded::Empty) {
            Folded::Empty => Folded::Node(n),
            Folded::Node(a) => Folded::Value(op(ex.as_num(a).expect("a number node"), r)),
            Folded::Value(v) => Folded::Value(op(&v, r)),
        };
    }

    fn times(&mut self, ex: &Exprs, n: Id) {
        self.fold(ex, n, |a, b| a * b);
    }

    fn plus(&mut self, ex: &Exprs, n: Id) {
        self.fold(ex, n, |a, b| a + b);
    }

    fn value<'a>(&'a self, ex: &'a Exprs) -> Option<&'a Rational> {
        match self {
            Folded::Empty => None,
            Folded::Node(n) => ex.as_num(*n),
            Folded::Value(v) => Some(v),
        }
    }

    fn is_zero(&self, ex: &Exprs) -> bool {
        self.value(ex).is_some_and(Rational::is_zero)
    }

    /// `Empty` if the value is the operation's identity (`is_identity`).
    fn unless(self, ex: &Exprs, is_identity: fn(&Rational) -> bool) -> Folded {
        if self.value(ex).is_some_and(is_identity) { Folded::Empty } else { self }
    }

    /// The number as a node, `None` if empty.
    fn id(self, ex: &mut Exprs) -> Option<Id> {
        match self {
            Folded::Empty => None,
            Folded::Node(n) => Some(n),
            Folded::Value(v) => Some(ex.num(v)),
        }
    }
}

/// Which list a sum or product node holds: see [`Exprs::intern_list`].
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum List {
    Add,
    Mul,
}

/// The hash of a sum's or product's node from its list, as [`hash_node`] gives it.
fn hash_list(kind: List, ids: &[Id]) -> u64 {
    use std::hash::Hasher;
    let mut h = FxHasher(1 + kind as u64);
    h.add(ids.len() as u64);
    for id in ids {
        h.add(u64::from(id.0));
    }
    h.finish()
}

#[derive(Default)]
pub(crate) struct FxHasher(u64);

/// Builds [`FxHasher`]s: for the crate's maps keyed by ids, which nothing iterates.
pub(crate) type FxBuild = std::hash::BuildHasherDefault<FxHasher>;

impl FxHasher {
    const K: u64 = 0xf135_7aea_2e62_a9c5;

    #[inline]
    fn add(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(26) ^ word).wrapping_mul(Self::K);
    }
}

impl std::hash::Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut word = [0u8; 8];
            word[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(word) ^ ((rest.len() as u64) << 59));
        }
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        // Spread the high bits down: hashbrown takes its control byte from the top 7 bits
        // and its bucket from the low ones.
        self.0.rotate_left(20)
    }
}

#[cfg(test)]
mod merge_tests {
    use crate::Exprs;

    /// `mul2`'s merge of monomials builds the node `mul` builds, for products of every
    /// pair of a set of monomials (common bases, powers, functions, coefficients).
    #[test]
    fn merging_monomials_is_multiplying_them() {
        let mut ex = Exprs::new();
        ex.coordinate("x");
        ex.coordinate("y");
        ex.parameter("a");
        ex.parameter("b");
        let atoms = [
            "x", "y", "a", "b", "sin(x)", "cos(x)", "cos(y)^2", "x^-1", "a^(1/2)", "2", "-1/3",
            "dot(x)^2", "exp(a)", "ln(b)", "tan(y)", "sin(x)^3", "b^-2",
        ];
        let atoms: Vec<_> = atoms.iter().map(|t| ex.parse(t).unwrap()).collect();
        let mut monomials = atoms.clone();
        for (k, &p) in atoms.iter().enumerate() {
            for &q in &atoms[k..] {
                let r = ex.mul(&[p, q]);
                monomials.push(r);
                let s = ex.mul(&[r, atoms[(k * 7 + 3) % atoms.len()]]);
                monomials.push(s);
            }
        }
        for &p in &monomials {
            for &q in &monomials {
                let expected = ex.mul(&[p, q]);
                assert_eq!(ex.mul2(p, q), expected, "{} * {}", ex.to_text(p), ex.to_text(q));
            }
        }
    }
}

#[cfg(test)]
mod split_power_tests {
    use crate::Exprs;

    /// A power of a product that splits into factors meets the factors already there:
    /// `a * (a*b)^-1` is `1/b`, not `a*a^-1*b^-1` (a review of `factor` found it).
    #[test]
    fn split_powers_merge_with_their_bases() {
        let mut ex = Exprs::new();
        for name in ["a", "b", "g", "l_1", "l_2"] {
            ex.parameter(name);
        }
        for (text, expected) in [
            ("a * (a*b)^-1", "1/b"),
            // A fractional power of a product stays whole (it splits only for positive bases).
            ("a^2 * (a*b)^(-1/2) * b", "a^2*b/sqrt(a*b)"),
            ("sqrt(l_1*l_2)*(sqrt(l_1*l_2)/l_1 + l_1*g/sqrt(l_1*l_2))", "g*l_1 + l_2"),
        ] {
            let e = ex.parse(text).unwrap();
            let c = ex.canonical(e);
            assert_eq!(ex.to_text(c), expected, "{text}");
        }
    }
}

#[cfg(test)]
mod size_tests {
    /// Numbers are boxed so that a node is three words: the store of a long chain holds
    /// over a million of them.
    #[test]
    fn a_node_is_small() {
        assert!(std::mem::size_of::<crate::Node>() <= 24, "{}", std::mem::size_of::<crate::Node>());
    }
}
