//! Expansion and the canonical form for mechanics: sums of rational × products of powers,
//! and the sines and cosines of each monomial in the form of [`crate::harmonic`]: products
//! of sines and cosines of different angles reduced to sums (`cos θ₁ cos θ₂ + sin θ₁ sin θ₂`
//! is `cos(θ₁ − θ₂)`), angle sums kept whole (`sin(q₁ + q₂)` is one term), and the
//! harmonics of one direction `g` written in `cos g` and `sin g` (power 0 or 1).
//!
//! Trigonometric polynomials have a unique Fourier series, and the form is a function of
//! it, so two expressions equal in value that are polynomials in sines and cosines of
//! rational combinations of angles (with coefficients rational functions of the other
//! symbols) become the same node. Sines and cosines of arguments that hold functions
//! (`sin(sin(8 q))`) stay atoms related only by `sin² = 1 − cos²`, as do negative powers of
//! sines and cosines.

use std::collections::HashMap;

use smallvec::SmallVec;

use crate::exprs::{FxBuild, Ids};
use crate::harmonic::Wave;
use crate::{Exprs, Func, Id, Node};

/// Integer powers of sums up to this are multiplied out; larger ones stay factored.
pub(crate) const MAX_EXPAND_POWER: i64 = 16;

/// A product of sums is multiplied out when that makes at most this many products of
/// terms; a larger one stays a product (of sums in form). The equations of a 64-link chain
/// never come near it; nested time derivatives of symbolic powers, which double in size
/// with each `dot`, would otherwise expand for minutes. Above it the form is no longer
/// unique, and [`Exprs::equivalent`] falls back to evaluation.
const MAX_PRODUCT_TERMS: usize = 10_000;

/// The largest size in bits of the coefficients of two factors that are multiplied out
/// (their numerators and denominators together): beyond it the product stays a product,
/// as numbers beyond 4096 bits stay unfolded (`number.rs`).
const MAX_COEFFICIENT_BITS: usize = 8192;

#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(crate) enum Mode {
    /// Distribute products over sums only.
    Expand,
    /// Also expand angle sums and reduce `sin²` (the canonical form).
    Canonical,
    /// The polynomial form of [`crate::poly`]: sines and cosines of integer combinations
    /// of angles written in the sines and cosines of the angles, `sin²` reduced.
    Poly,
}

/// A bound on the work of canonical forms within a scope: the number of products of terms
/// they may form. Once it is spent, canonical forms stop multiplying out (what they return
/// is equal in value, not canonical) and the scope's owner is told, so that it can take
/// another route or report the bound, instead of running for minutes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Products of terms allowed.
    pub limit: u64,
    /// Products of terms formed so far.
    pub used: u64,
}

impl Budget {
    /// Whether the work went past the limit.
    pub fn exceeded(&self) -> bool {
        self.used > self.limit
    }
}

#[derive(Default, Debug, Clone)]
pub(crate) struct CanonCache {
    /// The bound of the current scope, if any.
    budget: Option<Budget>,
    expand: HashMap<Id, Id, FxBuild>,
    canonical: HashMap<Id, Id, FxBuild>,
    pub(crate) poly: HashMap<Id, Id, FxBuild>,
    /// Sines and cosines in the polynomial form.
    pub(crate) poly_trig: HashMap<(Func, Id), Id, FxBuild>,
    /// Pure products of sines and cosines of the polynomial form in canonical form.
    pub(crate) poly_reduced: HashMap<Id, Id, FxBuild>,
    trig: HashMap<(Func, Id), Id, FxBuild>,
    /// Products of two terms in form, the smaller id first.
    products: HashMap<(Id, Id, Mode), Id, FxBuild>,
    /// Products of the rests of two monomials (see `Exprs::rests_product`).
    rests: HashMap<(Id, Id), Id, FxBuild>,
    /// Monomials with their sines and cosines in form.
    reduced: HashMap<Id, Id, FxBuild>,
    /// Monomials in form split into their trigonometric part and the rest (see
    /// `Exprs::trig_split`).
    split: HashMap<Id, Option<(Id, Id)>, FxBuild>,
    /// Whether an argument holds a function call (then its sine and cosine stay atoms).
    holds_call: HashMap<Id, bool, FxBuild>,
    /// Frequencies of arguments and arguments of frequencies.
    pub(crate) harmonic: crate::harmonic::HarmonicCache,
}

impl CanonCache {
    /// Room for `additional` more entries in each cache.
    pub(crate) fn reserve(&mut self, additional: usize) {
        self.canonical.reserve(additional);
        self.products.reserve(additional);
        self.reduced.reserve(additional);
        self.split.reserve(additional);
    }
}

impl Exprs {
    /// Bounds the work of canonical forms from now on to `limit` products of terms (see
    /// [`Budget`]), or lifts the bound (`None`); returns the bound that was in force, so
    /// that scopes nest. Results computed past the bound are not cached.
    pub fn set_budget(&mut self, limit: Option<u64>) -> Option<Budget> {
        let old = self.canon_cache.budget.take();
        self.canon_cache.budget = limit.map(|limit| Budget { limit, used: 0 });
        old
    }

    /// The bound in force and the work done under it.
    pub fn budget(&self) -> Option<Budget> {
        self.canon_cache.budget
    }

    /// Puts back a bound that [`Exprs::set_budget`] returned, charged with the work done
    /// since (so a nested scope's work counts in the outer one).
    pub fn restore_budget(&mut self, outer: Option<Budget>) {
        let inner = self.canon_cache.budget.map_or(0, |b| b.used);
        self.canon_cache.budget = outer.map(|b| Budget { used: b.used.saturating_add(inner), ..b });
    }

    /// Whether the bound in force has been spent: canonical forms no longer multiply out.
    pub fn over_budget(&self) -> bool {
        self.canon_cache.budget.is_some_and(|b| b.exceeded())
    }

    /// Charges `n` products of terms to the bound; false once it is spent.
    pub(crate) fn spend(&mut self, n: usize) -> bool {
        match &mut self.canon_cache.budget {
            None => true,
            Some(b) => {
                b.used = b.used.saturating_add(n as u64);
                !b.exceeded()
            }
        }
    }

    /// Multiplies out products and integer powers of sums (arguments of functions too).
    pub fn expand(&mut self, e: Id) -> Id {
        self.canon_rec(e, Mode::Expand)
    }

    /// The canonical form: expanded, `tan` written as `sin/cos`, sines and cosines of sums
    /// and of integer multiples expanded, and every `sin(a)^k` with `k ≥ 2` reduced by
    /// `sin² = 1 − cos²`. Results are cached, so repeated calls are cheap.
    pub fn canonical(&mut self, e: Id) -> Id {
        self.canon_rec(e, Mode::Canonical)
    }

    fn cache(&mut self, mode: Mode) -> &mut HashMap<Id, Id, FxBuild> {
        match mode {
            Mode::Expand => &mut self.canon_cache.expand,
            Mode::Canonical => &mut self.canon_cache.canonical,
            Mode::Poly => &mut self.canon_cache.poly,
        }
    }

    pub(crate) fn canon_rec(&mut self, e: Id, mode: Mode) -> Id {
        if let Some(&r) = self.cache(mode).get(&e) {
            return r;
        }
        // Past the bound nothing is cached, so a walk would visit a shared node once per
        // path to it (exponentially often in a chain of squares): what is left stays as
        // it is, and the caller, seeing the bound spent, does not take it for a form.
        if self.over_budget() {
            return e;
        }
        // (A sum's or product's operands copied to the stack: cloning the node would
        // allocate.)
        let operands = match self.node(e) {
            Node::Add(ts) | Node::Mul(ts) => Ids::from_slice(ts),
            _ => Ids::new(),
        };
        let r = match *self.node(e) {
            Node::Num(_) | Node::Sym(_) => e,
            Node::Add(_) => {
                let ts: Ids = operands.iter().map(|&t| self.canon_rec(t, mode)).collect();
                self.add(&ts)
            }
            Node::Mul(_) => {
                let mut acc = self.one();
                for &f in &operands {
                    let f = self.canon_rec(f, mode);
                    acc = self.expand_product(acc, f, mode);
                }
                acc
            }
            Node::Pow(b, x) => {
                let b = self.canon_rec(b, mode);
                let x = self.canon_rec(x, mode);
                match self.as_num(x).and_then(|n| n.to_i64()) {
                    Some(n)
                        if (2..=MAX_EXPAND_POWER).contains(&n)
                            && matches!(self.node(b), Node::Add(_)) =>
                    {
                        let mut acc = b;
                        for _ in 1..n {
                            acc = self.expand_product(acc, b, mode);
                        }
                        acc
                    }
                    _ => {
                        let p = self.pow(b, x);
                        self.reduce(p, mode)
                    }
                }
            }
            Node::Call(f, a) => {
                let a = self.canon_rec(a, mode);
                match (mode, f) {
                    (Mode::Canonical, Func::Sin | Func::Cos) => self.expand_trig(f, a),
                    (Mode::Poly, Func::Sin | Func::Cos) => self.poly_trig(f, a),
                    (Mode::Canonical, Func::Tan) => {
                        let s = self.expand_trig(Func::Sin, a);
                        let c = self.expand_trig(Func::Cos, a);
                        let m1 = self.int(-1);
                        let inv = self.pow(c, m1);
                        let inv = self.canon_rec(inv, mode);
                        self.expand_product(s, inv, mode)
                    }
                    _ => self.call(f, a),
                }
            }
        };
        if !self.over_budget() {
            let cache = self.cache(mode);
            cache.insert(e, r);
            // A form is its own form: re-canonicalizing a result costs a lookup.
            cache.insert(r, r);
        }
        r
    }

    /// The canonical form of the product of expressions that are in canonical form,
    /// multiplied out term by term: what [`Exprs::canonical`] of their product gives,
    /// without walking the factors again.
    pub fn canonical_product(&mut self, factors: &[Id]) -> Id {
        let mut acc = self.one();
        for &f in factors {
            if self.is_zero(f) {
                return self.zero();
            }
            acc = self.expand_product(acc, f, Mode::Canonical);
        }
        acc
    }

    /// The terms of a sum, or the expression itself as the only term.
    fn terms(&self, e: Id) -> Ids {
        match self.node(e) {
            Node::Add(ts) => Ids::from_slice(ts),
            _ => smallvec::smallvec![e],
        }
    }

    /// `a * b` multiplied out, for `a` and `b` already in form.
    pub(crate) fn expand_product(&mut self, a: Id, b: Id, mode: Mode) -> Id {
        let (ta, tb) = (self.terms(a), self.terms(b));
        // Each product of terms is charged by the size of the coefficients it multiplies:
        // chains of squares of sums double their coefficients' digits at every level, and
        // the arithmetic of those numbers, not the count of terms, is then the work. The
        // charge grows with the square of the words (64 bits) of the coefficients, as the
        // gcd that reduces each product does: charged linearly, 30 chained squares spent
        // 2.4 s in gcds of kilobit numbers before Newton–Euler's bound was reached.
        let bits = self.coefficient_bits(&ta) + self.coefficient_bits(&tb);
        if bits > MAX_COEFFICIENT_BITS {
            // Past this the arithmetic of one coefficient (a gcd quadratic in its digits)
            // outweighs any count of terms: the product stays a product.
            return self.mul2(a, b);
        }
        let weight = 1 + (bits / 64).pow(2);
        if ta.len() == 1 && tb.len() == 1 {
            if !self.spend(weight) {
                return self.mul2(a, b);
            }
            return self.monomial_product(a, b, mode);
        }
        let work = ta.len().saturating_mul(tb.len()).saturating_mul(weight);
        if ta.len().saturating_mul(tb.len()) > MAX_PRODUCT_TERMS || !self.spend(work) {
            return self.mul2(a, b);
        }
        let mut out: SmallVec<[Id; 32]> = SmallVec::with_capacity(ta.len() * tb.len());
        for &x in &ta {
            for &y in &tb {
                out.push(self.monomial_product(x, y, mode));
            }
        }
        self.add(&out)
    }

    /// The largest size in bits (numerator and denominator) of the coefficients of `terms`.
    fn coefficient_bits(&self, terms: &[Id]) -> usize {
        terms
            .iter()
            .map(|&t| match self.node(t) {
                Node::Num(r) => r.bits() as usize,
                Node::Mul(fs) => match self.node(fs[0]) {
                    Node::Num(r) => r.bits() as usize,
                    _ => 0,
                },
                _ => 0,
            })
            .max()
            .unwrap_or(0)
    }

    /// `x * y` for two terms already in form. Powers of a common base that meet can leave a
    /// sum as a factor (`q·√s · √s = q·s`) or an integer power of one
    /// (`s^(3/2) · s^(3/2) = s³`); those are multiplied out too, so the result is a sum of
    /// monomials again. (The new sum is nested inside the old terms, so this terminates.)
    fn monomial_product(&mut self, x: Id, y: Id, mode: Mode) -> Id {
        let key = if x <= y { (x, y, mode) } else { (y, x, mode) };
        if let Some(&r) = self.canon_cache.products.get(&key) {
            return r;
        }
        let r = self.monomial_product_new(x, y, mode);
        if !self.over_budget() {
            self.canon_cache.products.insert(key, r);
        }
        r
    }

    fn monomial_product_new(&mut self, x: Id, y: Id, mode: Mode) -> Id {
        if mode == Mode::Canonical
            && let Some(r) = self.split_product(x, y)
        {
            return r;
        }
        let m = self.mul2(x, y);
        let factors: Ids = match self.node(m) {
            Node::Mul(fs) => Ids::from_slice(fs),
            Node::Pow(..) => smallvec::smallvec![m],
            _ => return self.reduce(m, mode),
        };
        if !factors.iter().any(|&f| self.is_expandable_sum(f)) {
            return self.reduce(m, mode);
        }
        // Sums kept as factors because their product is too large stay so (expanding them
        // here again would only meet the same bound).
        let size = factors
            .iter()
            .filter(|&&f| self.is_expandable_sum(f))
            .map(|&f| self.expanded_terms(f))
            .fold(1usize, usize::saturating_mul);
        if size > MAX_PRODUCT_TERMS {
            return self.reduce(m, mode);
        }
        let mut acc = self.one();
        for f in factors {
            let f = if self.is_expandable_sum(f) { self.canon_rec(f, mode) } else { f };
            acc = self.expand_product(acc, f, mode);
        }
        acc
    }

    /// `x * y` for two terms in canonical form, by parts: the sines and cosines of the two
    /// multiplied (and reduced) on their own, the rest multiplied as it is, then the two
    /// multiplied out. The sines and cosines of one monomial recur in many (`m l² cos θ θ̇²`,
    /// `Θ cos θ θ̇`), so their products are formed once each (`products` caches them), and
    /// a product with a factor free of sines and cosines, whose trigonometric part is
    /// already in form, does no reduction at all. The node is the one
    /// [`Exprs::monomial_product`]'s general path builds (the form is unique). `None`
    /// where that path must run: both factors purely trigonometric, or a factor it treats
    /// apart (a sum, a sine or cosine of an argument that holds a function, a negative or
    /// fractional power of one).
    fn split_product(&mut self, x: Id, y: Id) -> Option<Id> {
        let (px, tx) = self.trig_split(x)?;
        let (py, ty) = self.trig_split(y)?;
        let one = self.one();
        if px == one && py == one {
            return None;
        }
        // The rests hold no sine or cosine, but powers of one base may meet in a sum
        // (`√s · √s`), which the general path multiplies out.
        let p = self.rests_product(px, py);
        let sum = match self.node(p) {
            Node::Mul(fs) => fs.iter().any(|&f| self.is_expandable_sum(f)),
            _ => self.is_expandable_sum(p),
        };
        if sum {
            return None;
        }
        if tx == one || ty == one {
            // The other factor's sines and cosines are in form already.
            let t = if tx == one { ty } else { tx };
            return Some(self.mul2(p, t));
        }
        let t = self.monomial_product(tx, ty, Mode::Canonical);
        Some(self.expand_product(p, t, Mode::Expand))
    }

    /// `px · py` for the rests of two monomials (`trig_split`), memoized: the same few
    /// parameters and rates recur in the rests of a model's monomials.
    fn rests_product(&mut self, px: Id, py: Id) -> Id {
        let key = if px <= py { (px, py) } else { (py, px) };
        if let Some(&r) = self.canon_cache.rests.get(&key) {
            return r;
        }
        let r = self.mul2(px, py);
        self.canon_cache.rests.insert(key, r);
        r
    }

    /// Whether a factor is a sine or cosine, or a power of one.
    fn is_trig_base(&self, f: Id) -> bool {
        let base = match *self.node(f) {
            Node::Pow(b, _) => b,
            _ => f,
        };
        matches!(self.node(base), Node::Call(Func::Sin | Func::Cos, _))
    }

    /// A monomial in form as `(rest, trigonometric part)`: its sines and cosines of angles
    /// to positive powers (those [`Exprs::reduce`] writes as a Fourier series), and the
    /// coefficient and other factors. `None` for a monomial with a factor the general path
    /// treats apart (see [`Exprs::split_product`]). Memoized.
    pub(crate) fn trig_split(&mut self, x: Id) -> Option<(Id, Id)> {
        if let Some(&r) = self.canon_cache.split.get(&x) {
            return r;
        }
        let factors: Ids = match self.node(x) {
            Node::Mul(fs) => Ids::from_slice(fs),
            Node::Add(_) => return None,
            _ => smallvec::smallvec![x],
        };
        let (mut rest, mut trig) = (Ids::new(), Ids::new());
        let mut ok = true;
        for f in factors {
            match self.trig_factor(f) {
                Some((_, a, _)) if !self.holds_call(a) => trig.push(f),
                _ if self.is_trig_base(f) || self.is_expandable_sum(f) => {
                    ok = false;
                    break;
                }
                _ => rest.push(f),
            }
        }
        let r = ok.then(|| (self.mul_sorted(&rest), self.mul_sorted(&trig)));
        self.canon_cache.split.insert(x, r);
        r
    }

    /// How many terms a factor that [`Exprs::is_expandable_sum`] accepts has multiplied out,
    /// at most: `k` for a sum of `k` terms, `k^n` for its `n`-th power.
    fn expanded_terms(&self, f: Id) -> usize {
        match *self.node(f) {
            Node::Add(ref ts) => ts.len(),
            Node::Pow(b, k) => {
                let n = self.as_num(k).and_then(|k| k.to_i64()).unwrap_or(1).max(1);
                self.terms(b).len().saturating_pow(u32::try_from(n).unwrap_or(u32::MAX))
            }
            _ => 1,
        }
    }

    /// Whether a factor is a sum, or a power of one that [`Exprs::expand`] multiplies out.
    fn is_expandable_sum(&self, f: Id) -> bool {
        match *self.node(f) {
            Node::Add(_) => true,
            Node::Pow(b, k) => {
                matches!(self.node(b), Node::Add(_))
                    && self
                        .as_num(k)
                        .and_then(|k| k.to_i64())
                        .is_some_and(|k| (2..=MAX_EXPAND_POWER).contains(&k))
            }
            _ => false,
        }
    }

    /// A monomial's sines and cosines in canonical form: those of angles by the Fourier
    /// series of their product (unless already in form), `sin(a)^k`, `k ≥ 2`, of an
    /// argument that holds a function as `sin(a)^(k mod 2) (1 − cos²a)^(k/2)`.
    pub(crate) fn reduce(&mut self, m: Id, mode: Mode) -> Id {
        match mode {
            Mode::Expand => return m,
            Mode::Poly => return self.reduce_poly(m),
            Mode::Canonical => {}
        }
        if let Some(&r) = self.canon_cache.reduced.get(&m) {
            return r;
        }
        let r = self.reduce_new(m, mode);
        if !self.over_budget() {
            self.canon_cache.reduced.insert(m, r);
        }
        r
    }

    fn reduce_new(&mut self, m: Id, mode: Mode) -> Id {
        match self.node(m) {
            Node::Add(ts) => {
                let ts = Ids::from_slice(ts);
                let ts: Ids = ts.iter().map(|&t| self.reduce(t, mode)).collect();
                self.add(&ts)
            }
            Node::Pow(..) | Node::Mul(_) | Node::Call(..) => {
                let factors: Ids = match self.node(m) {
                    Node::Mul(fs) => Ids::from_slice(fs),
                    _ => smallvec::smallvec![m],
                };
                let mut keep: Ids = SmallVec::with_capacity(factors.len());
                let mut waves: SmallVec<[(Wave, Id, u32); 4]> = SmallVec::new();
                let mut expansions: Ids = SmallVec::new();
                for f in factors {
                    match self.trig_factor(f) {
                        Some((wave, a, k)) if !self.holds_call(a) => waves.push((wave, a, k)),
                        Some((Wave::Sin, a, k)) if k >= 2 && i64::from(k) <= MAX_EXPAND_POWER => {
                            let s = self.sin(a);
                            if k % 2 == 1 {
                                keep.push(s);
                            }
                            expansions.push(self.cos_squared_complement(a, k / 2));
                        }
                        _ => keep.push(f),
                    }
                }
                if (expansions.is_empty() && self.trig_settled(&waves)) || self.over_budget() {
                    return m;
                }
                if !waves.is_empty() {
                    match self.trig_canonical(&waves) {
                        Some(terms) => {
                            let terms: Vec<Id> = terms
                                .into_iter()
                                .map(|(c, t)| {
                                    let c = self.num(c);
                                    self.mul2(c, t)
                                })
                                .collect();
                            expansions.push(self.add(&terms));
                        }
                        // Too many harmonics: the factors stay as they are.
                        None => keep.extend(waves.iter().map(|&(w, a, k)| {
                            let f = if w == Wave::Sin { self.sin(a) } else { self.cos(a) };
                            self.powi(f, i64::from(k))
                        })),
                    }
                }
                let mut acc = self.mul(&keep);
                for x in expansions {
                    acc = self.expand_product(acc, x, Mode::Expand);
                }
                acc
            }
            _ => m,
        }
    }

    /// `(1 − cos² a)^j` multiplied out: `sin(a)^(2j)` by `sin² = 1 − cos²`.
    pub(crate) fn cos_squared_complement(&mut self, a: Id, j: u32) -> Id {
        let c = self.cos(a);
        let c2 = self.powi(c, 2);
        let one = self.one();
        let base = self.sub(one, c2);
        let mut acc = self.one();
        for _ in 0..j {
            acc = self.expand_product(acc, base, Mode::Expand);
        }
        acc
    }

    /// Whether an expression holds a function call anywhere (memoized).
    pub(crate) fn holds_call(&mut self, a: Id) -> bool {
        if let Some(&v) = self.canon_cache.holds_call.get(&a) {
            return v;
        }
        let v = self.reachable(&[a]).iter().any(|&id| matches!(self.node(id), Node::Call(..)));
        self.canon_cache.holds_call.insert(a, v);
        v
    }

    /// `sin(a)` or `cos(a)` in canonical form, for a canonical `a`: the argument's
    /// harmonic written along its direction (`sin 2x = 2 sin x cos x`, `cos(x − y)` whole).
    /// An argument that holds a function (as in `sin(sin(8q))`) stays an atom.
    fn expand_trig(&mut self, f: Func, a: Id) -> Id {
        if let Some(&r) = self.canon_cache.trig.get(&(f, a)) {
            return r;
        }
        if self.over_budget() {
            return self.call(f, a);
        }
        let r = if self.holds_call(a) {
            self.call(f, a)
        } else {
            let wave = if f == Func::Sin { Wave::Sin } else { Wave::Cos };
            match self.trig_canonical(&[(wave, a, 1)]) {
                Some(terms) => {
                    let terms: Vec<Id> = terms
                        .into_iter()
                        .map(|(c, t)| {
                            let c = self.num(c);
                            self.mul2(c, t)
                        })
                        .collect();
                    self.add(&terms)
                }
                // A frequency whose coefficients do not fit machine fractions, or past the
                // bound: the call stays as it is.
                None => self.call(f, a),
            }
        };
        if !self.over_budget() {
            self.canon_cache.trig.insert((f, a), r);
        }
        r
    }
}
