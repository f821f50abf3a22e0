//! Property tests over random expression trees: derivatives against finite differences,
//! `canonical`/`expand` against the value they rewrite, `dt` against the chain rule, and
//! `subs` against evaluation. The trees stay inside the real domain of every function
//! (logarithms and roots only of `1 + a²`, divisions only by `2 + sin²` or the positive
//! parameter), so every value is finite.

use std::collections::HashMap;

use eom_sym::{Exprs, Func, Id, Node, Rational, Symbol};
use proptest::prelude::*;

use crate::by_polynomial_form;

/// A small expression tree; [`lower`] builds it with the constructors.
#[derive(Clone, Debug)]
enum Tree {
    /// `p/q`.
    Num(i64, i64),
    /// The coordinate `q`.
    Q,
    /// `dot(q)`.
    Qd,
    /// The parameter `m` (positive).
    M,
    /// The input `u`.
    U,
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Neg(Box<Tree>),
    /// `a^n`, `0 ≤ n ≤ 3`.
    Powi(Box<Tree>, i64),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
    /// `tan(sin(a)/2)`: the argument stays within ±1/2, far from the poles.
    Tan(Box<Tree>),
    Exp(Box<Tree>),
    /// `ln(1 + a²)`.
    Ln(Box<Tree>),
    /// `ln(exp(a))`.
    LnExp(Box<Tree>),
    /// `sqrt(1 + a²)`.
    Sqrt(Box<Tree>),
    /// `(1 + a²)^(p/q)`.
    Powq(Box<Tree>, i64, i64),
    /// `(1 + a²)^sin(b)`: a symbolic exponent.
    PowSym(Box<Tree>, Box<Tree>),
    /// `a / (2 + sin(b)²)`.
    DivSin(Box<Tree>, Box<Tree>),
    /// `a / m`.
    DivM(Box<Tree>),
    /// `a · m^(p/q)`.
    MulMq(Box<Tree>, i64, i64),
}

fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        3 => Just(Tree::Q),
        2 => Just(Tree::Qd),
        2 => Just(Tree::M),
        1 => Just(Tree::U),
        2 => prop_oneof![
            (-3i64..=3).prop_map(|n| Tree::Num(n, 1)),
            (-3i64..=3, 2i64..=4).prop_map(|(p, q)| Tree::Num(p, q)),
        ],
    ];
    // Depth at most 5: a leaf under at most four levels of operations.
    leaf.prop_recursive(4, 24, 2, |inner| {
        let b = move || inner.clone().prop_map(Box::new);
        prop_oneof![
            3 => (b(), b()).prop_map(|(x, y)| Tree::Add(x, y)),
            2 => (b(), b()).prop_map(|(x, y)| Tree::Sub(x, y)),
            3 => (b(), b()).prop_map(|(x, y)| Tree::Mul(x, y)),
            1 => b().prop_map(Tree::Neg),
            2 => (b(), 0i64..=3).prop_map(|(x, n)| Tree::Powi(x, n)),
            2 => b().prop_map(Tree::Sin),
            2 => b().prop_map(Tree::Cos),
            1 => b().prop_map(Tree::Tan),
            1 => b().prop_map(Tree::Exp),
            1 => b().prop_map(Tree::Ln),
            1 => b().prop_map(Tree::LnExp),
            1 => b().prop_map(Tree::Sqrt),
            1 => (b(), -3i64..=3, 2i64..=3).prop_map(|(x, p, q)| Tree::Powq(x, p, q)),
            1 => (b(), b()).prop_map(|(x, y)| Tree::PowSym(x, y)),
            1 => (b(), b()).prop_map(|(x, y)| Tree::DivSin(x, y)),
            1 => b().prop_map(Tree::DivM),
            1 => (b(), -2i64..=2, 1i64..=3).prop_map(|(x, p, q)| Tree::MulMq(x, p, q)),
        ]
    })
}

/// The store and its symbols.
struct Store {
    ex: Exprs,
    q: Id,
    qd: Id,
    qdd: Id,
    m: Id,
    u: Id,
}

impl Store {
    fn new() -> Store {
        let mut ex = Exprs::new();
        let q = ex.coordinate("q");
        let qd = ex.dot(q).unwrap();
        let qdd = ex.ddot(q).unwrap();
        let m = ex.parameter("m");
        let u = ex.input("u");
        Store { ex, q, qd, qdd, m, u }
    }

    fn sym(&self, id: Id) -> Symbol {
        self.ex.as_sym(id).unwrap()
    }

    /// The four free symbols of the trees, in the order of [`Point`]'s values.
    fn symbols(&self) -> [Symbol; 4] {
        [self.sym(self.q), self.sym(self.qd), self.sym(self.m), self.sym(self.u)]
    }

    fn rational(&mut self, p: i64, q: i64) -> Id {
        self.ex.num(Rational::frac(p, q).unwrap())
    }

    /// `1 + a²`, positive for every real `a`.
    fn one_plus_square(&mut self, a: Id) -> Id {
        let a2 = self.ex.powi(a, 2);
        let one = self.ex.one();
        self.ex.add2(one, a2)
    }

    fn lower(&mut self, t: &Tree) -> Id {
        match t {
            Tree::Num(p, q) => self.rational(*p, *q),
            Tree::Q => self.q,
            Tree::Qd => self.qd,
            Tree::M => self.m,
            Tree::U => self.u,
            Tree::Add(a, b) => {
                let (a, b) = (self.lower(a), self.lower(b));
                self.ex.add2(a, b)
            }
            Tree::Sub(a, b) => {
                let (a, b) = (self.lower(a), self.lower(b));
                self.ex.sub(a, b)
            }
            Tree::Mul(a, b) => {
                let (a, b) = (self.lower(a), self.lower(b));
                self.ex.mul2(a, b)
            }
            Tree::Neg(a) => {
                let a = self.lower(a);
                self.ex.neg(a)
            }
            Tree::Powi(a, n) => {
                let a = self.lower(a);
                self.ex.powi(a, *n)
            }
            Tree::Sin(a) => {
                let a = self.lower(a);
                self.ex.sin(a)
            }
            Tree::Cos(a) => {
                let a = self.lower(a);
                self.ex.cos(a)
            }
            Tree::Tan(a) => {
                let a = self.lower(a);
                let s = self.ex.sin(a);
                let half = self.rational(1, 2);
                let arg = self.ex.mul2(half, s);
                self.ex.call(Func::Tan, arg)
            }
            Tree::Exp(a) => {
                let a = self.lower(a);
                self.ex.call(Func::Exp, a)
            }
            Tree::Ln(a) => {
                let a = self.lower(a);
                let b = self.one_plus_square(a);
                self.ex.call(Func::Ln, b)
            }
            Tree::LnExp(a) => {
                let a = self.lower(a);
                let e = self.ex.call(Func::Exp, a);
                self.ex.call(Func::Ln, e)
            }
            Tree::Sqrt(a) => {
                let a = self.lower(a);
                let b = self.one_plus_square(a);
                self.ex.sqrt(b)
            }
            Tree::Powq(a, p, q) => {
                let a = self.lower(a);
                let b = self.one_plus_square(a);
                let e = self.rational(*p, *q);
                self.ex.pow(b, e)
            }
            Tree::PowSym(a, b) => {
                let (a, b) = (self.lower(a), self.lower(b));
                let base = self.one_plus_square(a);
                let e = self.ex.sin(b);
                self.ex.pow(base, e)
            }
            Tree::DivSin(a, b) => {
                let (a, b) = (self.lower(a), self.lower(b));
                let s = self.ex.sin(b);
                let s2 = self.ex.powi(s, 2);
                let two = self.ex.int(2);
                let d = self.ex.add2(two, s2);
                self.ex.div(a, d)
            }
            Tree::DivM(a) => {
                let a = self.lower(a);
                self.ex.div(a, self.m)
            }
            Tree::MulMq(a, p, q) => {
                let a = self.lower(a);
                let e = self.rational(*p, *q);
                let mp = self.ex.pow(self.m, e);
                self.ex.mul2(a, mp)
            }
        }
    }

    /// `e` at the point, or `None` where the value is not finite or so large that
    /// comparisons in floating point lose their meaning.
    fn value(&self, e: Id, at: &[(Symbol, f64)]) -> Option<f64> {
        let v = self.ex.eval(e, &|s| at.iter().find(|p| p.0 == s).map(|p| p.1));
        let v = v.unwrap_or_else(|err| panic!("{}: {err}", self.ex.to_text(e)));
        (v.is_finite() && v.abs() < 1e8).then_some(v)
    }
}

/// A point: values of `q`, `dot(q)`, `m` and `u`.
type Point = [f64; 4];

fn point() -> impl Strategy<Value = Point> {
    (-2.0..2.0f64, -2.0..2.0f64, 0.5..2.0f64, -2.0..2.0f64).prop_map(|(a, b, c, d)| [a, b, c, d])
}

fn assignment(syms: [Symbol; 4], p: &Point) -> Vec<(Symbol, f64)> {
    syms.into_iter().zip(p.iter().copied()).collect()
}

/// 128 cases per property, or `PROPTEST_CASES` when set (for a longer hunt).
/// Property tests run with a fixed seed, so a CI run is reproducible and a failure names
/// its input; `PROPTEST_RNG_SEED=<n>` (proptest's own variable) explores other seeds.
fn config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|n| n.parse().ok()).unwrap_or(128);
    let seed = std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    ProptestConfig {
        cases,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed),
        ..ProptestConfig::default()
    }
}

/// Whether `a` and `b` agree to `rel` relative to their size (absolute below 1).
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * 1f64.max(a.abs()).max(b.abs())
}

/// A first-order bound on the rounding error of evaluating `e` in `f64` at the point, by
/// forward error analysis over the DAG. Expanded forms sum many large terms that nearly
/// cancel (`sin(9x)` as a polynomial of degree 9 in `cos x`), so comparing them with the
/// factored form needs a tolerance that grows with that cancellation.
fn rounding_error(ex: &Exprs, e: Id, at: &[(Symbol, f64)]) -> f64 {
    let eps = f64::EPSILON;
    let order = ex.reachable(&[e]);
    let mut val: HashMap<Id, (f64, f64)> = HashMap::with_capacity(order.len());
    for &id in &order {
        let get = |x: &Id| val[x];
        let (v, err) = match ex.node(id) {
            Node::Num(r) => {
                let v = r.to_f64();
                (v, eps * v.abs())
            }
            Node::Sym(s) => (at.iter().find(|p| p.0 == *s).map_or(f64::NAN, |p| p.1), 0.0),
            Node::Add(ts) => {
                let parts: Vec<(f64, f64)> = ts.iter().map(get).collect();
                let v: f64 = parts.iter().map(|p| p.0).sum();
                let size: f64 = parts.iter().map(|p| p.0.abs()).sum();
                let err: f64 = parts.iter().map(|p| p.1).sum();
                (v, err + parts.len() as f64 * eps * size)
            }
            Node::Mul(fs) => {
                let parts: Vec<(f64, f64)> = fs.iter().map(get).collect();
                let v: f64 = parts.iter().map(|p| p.0).product();
                let mut err = parts.len() as f64 * eps * v.abs();
                for (i, p) in parts.iter().enumerate() {
                    let others: f64 = parts
                        .iter()
                        .enumerate()
                        .filter(|&(j, _)| j != i)
                        .map(|(_, q)| q.0.abs())
                        .product();
                    err += p.1 * others;
                }
                (v, err)
            }
            Node::Pow(b, x) => {
                let ((bv, be), (xv, xe)) = (get(b), get(x));
                let v = bv.powf(xv);
                let mut err = 4.0 * eps * v.abs();
                if be > 0.0 {
                    err += (xv * bv.powf(xv - 1.0)).abs() * be;
                }
                if xe > 0.0 {
                    err += (v * bv.abs().ln()).abs() * xe;
                }
                (v, err)
            }
            Node::Call(f, a) => {
                let (av, ae) = get(a);
                let (v, slope) = match f {
                    Func::Sin => (av.sin(), av.cos().abs()),
                    Func::Cos => (av.cos(), av.sin().abs()),
                    Func::Tan => (av.tan(), 1.0 + av.tan().powi(2)),
                    Func::Exp => (av.exp(), av.exp()),
                    Func::Ln => (av.ln(), 1.0 / av.abs()),
                };
                (v, slope * ae + 2.0 * eps * v.abs())
            }
        };
        val.insert(id, (v, err));
    }
    val[&e].1
}

/// Whether `v` (the value of an expression) and `w` (of its rewrite) agree to `1e-9`
/// relative, or within the rounding errors of evaluating the two.
fn agree(st: &Store, e: Id, r: Id, at: &[(Symbol, f64)], v: f64, w: f64) -> bool {
    close(v, w, 1e-9)
        || (v - w).abs() <= 8.0 * (rounding_error(&st.ex, e, at) + rounding_error(&st.ex, r, at))
}

/// Whether the canonical form of `e` stays small enough to build in a test.
///
/// `canonical` expands `sin` and `cos` of every sum and integer multiple, whatever the
/// terms are: `sin(c₁X₁ + c₂X₂ + …)` becomes a polynomial with about `Π (|cᵢ| + 1)` terms.
/// When the argument itself holds trigonometric functions, their expansion feeds large
/// integer coefficients into it (`sin(8q) = 128 cos⁷q sin q − 192 cos⁵q sin q + …`):
/// `sin(sin(5*q))` has 221 terms, `sin(sin(6*q))` 3811, and `sin(sin(8*q))` exhausts
/// memory. Trees whose trigonometric arguments, in canonical
/// form, would cost more than a small bound are left out of the properties that build
/// canonical forms (innermost arguments are checked first, so the check itself stays
/// cheap).
fn canonical_is_tame(st: &mut Store, e: Id) -> bool {
    const BOUND: f64 = 64.0;
    for id in st.ex.reachable(&[e]) {
        let Node::Call(Func::Sin | Func::Cos | Func::Tan, a) = *st.ex.node(id) else { continue };
        let a = st.ex.canonical(a);
        let terms: Vec<Id> = match st.ex.node(a) {
            Node::Add(ts) => ts.to_vec(),
            _ => vec![a],
        };
        let mut cost = 1.0;
        for t in terms {
            let c = match st.ex.node(t) {
                Node::Mul(fs) => st.ex.as_num(fs[0]).map_or(1.0, |c| c.to_f64().abs()),
                _ => 1.0,
            };
            cost *= 2.0 * c.max(1.0);
        }
        if cost > BOUND {
            return false;
        }
    }
    true
}

proptest! {
    #![proptest_config(config())]

    /// `∂e/∂s` against a five-point central difference, for each of the four symbols. The
    /// difference is tried with five step sizes, and one that agrees is enough: truncation
    /// and rounding errors move with the step, a wrong derivative does not.
    #[test]
    fn derivative_matches_finite_difference(t in tree(), points in [point(), point(), point()]) {
        let mut st = Store::new();
        let e = st.lower(&t);
        let syms = st.symbols();
        let derivatives: Vec<Id> = syms.iter().map(|&s| st.ex.diff(e, s)).collect();
        for p in &points {
            let at = assignment(syms, p);
            if st.value(e, &at).is_none() {
                continue;
            }
            for (k, &d) in derivatives.iter().enumerate() {
                let exact = st.ex.eval(d, &|s| at.iter().find(|p| p.0 == s).map(|p| p.1));
                let exact = exact.unwrap_or_else(|err| panic!("{}: {err}", st.ex.to_text(d)));
                let mut estimates = Vec::new();
                for step in [1e-2, 1e-3, 1e-4, 1e-5, 1e-6] {
                    let h = step * 1f64.max(p[k].abs());
                    let mut f = [0.0; 4];
                    let mut finite = true;
                    for (slot, off) in f.iter_mut().zip([-2.0, -1.0, 1.0, 2.0]) {
                        let mut shifted = at.clone();
                        shifted[k].1 += off * h;
                        match st.value(e, &shifted) {
                            Some(v) => *slot = v,
                            None => finite = false,
                        }
                    }
                    if finite {
                        estimates.push((f[0] - 8.0 * f[1] + 8.0 * f[2] - f[3]) / (12.0 * h));
                    }
                }
                if estimates.is_empty() {
                    continue;
                }
                prop_assert!(
                    exact.is_finite() && estimates.iter().any(|&fd| close(exact, fd, 1e-5)),
                    "d/d{} of {}\n  = {}\n  at {:?}: {} vs finite differences {:?}",
                    st.ex.symbol_text(syms[k]), st.ex.to_text(e), st.ex.to_text(d), p, exact,
                    estimates
                );
            }
        }
    }

    /// `canonical` and `expand` rewrite without changing the value.
    #[test]
    fn canonical_and_expand_preserve_value(t in tree(), points in [point(), point(), point()]) {
        let mut st = Store::new();
        let e = st.lower(&t);
        if !canonical_is_tame(&mut st, e) {
            return Ok(());
        }
        let c = st.ex.canonical(e);
        let x = st.ex.expand(e);
        let syms = st.symbols();
        for p in &points {
            let at = assignment(syms, p);
            let Some(v) = st.value(e, &at) else { continue };
            for (what, r) in [("canonical", c), ("expand", x)] {
                let w = st.value(r, &at);
                prop_assert!(
                    w.is_some_and(|w| agree(&st, e, r, &at, v, w)),
                    "{} of {}\n  = {}\n  at {:?}: {} vs {:?}",
                    what, st.ex.to_text(e), st.ex.to_text(r), p, v, w
                );
            }
        }
    }

    /// The canonical form is a fixed point: canonicalizing it again changes nothing (a form
    /// that still holds unexpanded angle sums or multiples is not canonical).
    #[test]
    fn canonical_is_idempotent(t in tree()) {
        let mut st = Store::new();
        let e = st.lower(&t);
        if !canonical_is_tame(&mut st, e) {
            return Ok(());
        }
        let c = st.ex.canonical(e);
        let again = st.ex.canonical(c);
        prop_assert!(
            again == c,
            "canonical of {}\n  = {}\n  again {}",
            st.ex.to_text(e), st.ex.to_text(c), st.ex.to_text(again)
        );
    }

    /// A sum of products multiplied out in the polynomial form is the node that
    /// multiplying out in canonical form gives (`e₁ e₂ + e₂`), and the polynomial form of
    /// a canonical expression converts back to it.
    #[test]
    fn sums_of_products_by_the_polynomial_form_are_canonical(a in tree(), b in tree()) {
        let mut st = Store::new();
        let (a, b) = (st.lower(&a), st.lower(&b));
        let ab = st.ex.mul2(a, b);
        if !canonical_is_tame(&mut st, ab) {
            return Ok(());
        }
        let (a, b) = (st.ex.canonical(a), st.ex.canonical(b));
        let by_poly = by_polynomial_form(&mut st.ex, &[&[a, b], &[b]]);
        let product = st.ex.canonical_product(&[a, b]);
        let by_canonical = st.ex.add2(product, b);
        prop_assert!(
            by_poly == by_canonical,
            "{} · {} + the second\n  by the polynomial form {}\n  in canonical form {}",
            st.ex.to_text(a), st.ex.to_text(b), st.ex.to_text(by_poly),
            st.ex.to_text(by_canonical)
        );
        let p = st.ex.poly(a);
        let back = st.ex.canonical_of_poly(p);
        prop_assert!(back == a, "{} back from {}: {}", st.ex.to_text(a), st.ex.to_text(p),
            st.ex.to_text(back));
    }

    /// `dt e = ∂e/∂q · dot(q) + ∂e/∂dot(q) · ddot(q)` (parameter and input are constant).
    #[test]
    fn dt_is_the_chain_rule(t in tree()) {
        let mut st = Store::new();
        let e = st.lower(&t);
        if !canonical_is_tame(&mut st, e) {
            return Ok(());
        }
        let d = st.ex.dt(e);
        let (qs, qds) = (st.sym(st.q), st.sym(st.qd));
        let de_dq = st.ex.diff(e, qs);
        let de_dqd = st.ex.diff(e, qds);
        let a = st.ex.mul2(de_dq, st.qd);
        let b = st.ex.mul2(de_dqd, st.qdd);
        let chain = st.ex.add2(a, b);
        let v = st.ex.equivalent(d, chain);
        prop_assert!(
            v.equal,
            "dt of {}\n  = {}\n  chain rule {}\n  ({:?})",
            st.ex.to_text(e), st.ex.to_text(d), st.ex.to_text(chain), v.method
        );
    }

    /// Substituting a number for a symbol, then evaluating, is evaluating with that value.
    #[test]
    fn subs_then_eval_is_eval(
        t in tree(),
        k in 0usize..4,
        (num, den) in (-8i64..=8, 1i64..=4),
        p in point(),
    ) {
        let mut st = Store::new();
        let e = st.lower(&t);
        let syms = st.symbols();
        // The parameter is positive; the others take any value in [-2, 2].
        let num = if k == 2 { num.abs().max(1) } else { num };
        let value = Rational::frac(num, den).unwrap();
        let r = st.ex.num(value.clone());
        let key = st.ex.sym(syms[k]);
        let map = HashMap::from([(key, r)]);
        let s = st.ex.subs(e, &map);
        prop_assert!(!st.ex.contains(s, syms[k]));
        let mut at = assignment(syms, &p);
        at[k].1 = value.to_f64();
        let Some(v) = st.value(e, &at) else { return Ok(()) };
        let w = st.value(s, &at);
        prop_assert!(
            w.is_some_and(|w| agree(&st, e, s, &at, v, w)),
            "{} with {} = {}\n  = {}\n  at {:?}: {} vs {:?}",
            st.ex.to_text(e), st.ex.symbol_text(syms[k]), value, st.ex.to_text(s), at, v, w
        );
    }
}

// Minimal cases the properties found, kept as plain tests.

/// `sin(m - 3*u)` splits into `sin(m)cos(-3u) + cos(m)sin(-3u)`; the negative multiple was
/// left unexpanded, so the result was not canonical (canonicalizing it again expanded
/// `sin(3u)`), and equal expressions got different forms.
#[test]
fn negative_multiples_in_angle_sums_are_expanded() {
    let mut ex = Exprs::new();
    ex.parameter("m");
    ex.input("u");
    let a = ex.parse("sin(m - 3*u)").unwrap();
    let b = ex.parse("sin(m)*cos(3*u) - cos(m)*sin(3*u)").unwrap();
    let (ca, cb) = (ex.canonical(a), ex.canonical(b));
    assert_eq!(ca, cb, "{} vs {}", ex.to_text(ca), ex.to_text(cb));
    assert_eq!(ex.canonical(ca), ca);
    // An angle sum stays whole: the frequency m − 3u is its own direction.
    assert_eq!(ex.to_text(ca), "sin(m - 3*u)");
}

/// `(s^(3/2))² = s³` and `√s·√s = s` arise while multiplying out; the sum they leave as a
/// factor was not multiplied out in turn.
#[test]
fn sums_that_powers_leave_behind_are_multiplied_out() {
    let mut ex = Exprs::new();
    ex.coordinate("q");
    for (input, expanded) in [
        ("(1 + (q^2 + 1)^(3/2))^2", "q^6 + 3*q^4 + 3*q^2 + 2*(q^2 + 1)^(3/2) + 2"),
        (
            "(q*sqrt(q^2 + 1) + 1)*(sqrt(q^2 + 1) + 1)",
            "q^3 + q + q*sqrt(q^2 + 1) + sqrt(q^2 + 1) + 1",
        ),
    ] {
        let e = ex.parse(input).unwrap();
        let want = ex.parse(expanded).unwrap();
        for r in [ex.expand(e), ex.canonical(e)] {
            assert_eq!(r, want, "{input}: {}", ex.to_text(r));
        }
    }
}
