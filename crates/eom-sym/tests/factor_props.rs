//! Property tests of [`Exprs::factor`] and [`Exprs::factor_many`] over random canonical
//! polynomials in the sines and cosines of two or three coordinates, their velocities, an
//! input and three or four parameters, with rational coefficients and integer exponents
//! (negative ones for parameters): the factored form has the value of the canonical sum, is
//! the same in a store built the same way or in another order, has no more operations, and
//! keeps its value when it is factored again.
//!
//! The polynomials are built as mass matrix entries are, `Σ cₖ sₖ Pₖ` with the state
//! monomials `sₖ` and the parameter polynomials `Pₖ` drawn from small pools, so that state
//! parts recur and parameter sums are shared; a few factors are atoms other than symbols
//! (`sqrt(2)`, `exp(a)`, `sqrt(a*b)`, `exp(q_1)`, `1/(a + b)`).

use eom_sym::{Exprs, Id, Node, Symbol};
use proptest::prelude::*;

const COORDINATES: [&str; 3] = ["q_1", "q_2", "q_3"];
const PARAMETERS: [&str; 4] = ["a", "b", "c", "d"];
const INPUT: &str = "u";

/// How many coordinates and parameters a case uses.
#[derive(Clone, Copy, Debug)]
struct Shape {
    coordinates: usize,
    parameters: usize,
}

/// A factor that is not a power of a symbol or of a sine or cosine.
#[derive(Clone, Copy, Debug)]
enum Atom {
    Sqrt2,
    ExpA,
    SqrtAb,
    ExpQ1,
    InverseSum,
}

/// A monomial of the state: exponents of `sin q_i`, `cos q_i`, `dot(q_i)` and `u`, and
/// perhaps an atom.
#[derive(Clone, Debug)]
struct StateMonomial {
    sin: [u32; 3],
    cos: [u32; 3],
    dot: [u32; 3],
    input: u32,
    atom: Option<Atom>,
}

/// A monomial of the parameters: `p/q · Π aᵢ^kᵢ`, perhaps times an atom.
#[derive(Clone, Debug)]
struct ParameterMonomial {
    coefficient: (i64, i64),
    exponents: [i64; 4],
    atom: Option<Atom>,
}

/// `Σ cₖ · states[i] · polynomials[j]` over `terms = [(i, j, cₖ)]`.
#[derive(Clone, Debug)]
struct Polynomial {
    shape: Shape,
    states: Vec<StateMonomial>,
    polynomials: Vec<Vec<ParameterMonomial>>,
    terms: Vec<(usize, usize, (i64, i64))>,
}

/// Values of the symbols: coordinates, velocities, the input, parameters (positive).
type Point = ([f64; 3], [f64; 3], f64, [f64; 4]);

fn shape() -> impl Strategy<Value = Shape> {
    (2usize..=3, 3usize..=4).prop_map(|(coordinates, parameters)| Shape { coordinates, parameters })
}

/// A small exponent, most often 0.
fn exponent(low: i64, high: i64) -> impl Strategy<Value = i64> {
    prop_oneof![3 => Just(0i64), 2 => low..=high]
}

fn rational() -> impl Strategy<Value = (i64, i64)> {
    prop_oneof![
        2 => prop_oneof![Just(1i64), Just(-1i64)].prop_map(|p| (p, 1)),
        3 => (-12i64..=12, 1i64..=7).prop_map(|(p, q)| (if p == 0 { 5 } else { p }, q)),
    ]
}

/// Perhaps an atom; `sqrt(a*b)` only in parameter monomials, so that no term squares it:
/// `mul` leaves `sqrt(a*b)^2/a` as `a*b/a`, a product that is not canonical, and the debug
/// check of [`Exprs::mul_sorted`] in `factor` rejects its parameter part.
fn atom(in_parameters: bool) -> impl Strategy<Value = Option<Atom>> {
    let atoms = if in_parameters {
        vec![Atom::Sqrt2, Atom::ExpA, Atom::SqrtAb, Atom::ExpQ1, Atom::InverseSum]
    } else {
        vec![Atom::Sqrt2, Atom::ExpA, Atom::ExpQ1, Atom::InverseSum]
    };
    prop_oneof![12 => Just(None), 1 => prop::sample::select(atoms).prop_map(Some)]
}

fn state_monomial() -> impl Strategy<Value = StateMonomial> {
    let e = || exponent(1, 3).prop_map(|k| k as u32);
    (
        [e(), e(), e()],
        [e(), e(), e()],
        [exponent(1, 2), exponent(1, 2), exponent(1, 2)],
        exponent(1, 1),
        atom(false),
    )
        .prop_map(|(sin, cos, dot, input, atom)| StateMonomial {
            sin,
            cos,
            dot: dot.map(|k| k as u32),
            input: input as u32,
            atom,
        })
}

fn parameter_monomial() -> impl Strategy<Value = ParameterMonomial> {
    let e = || exponent(-2, 2);
    (rational(), [e(), e(), e(), e()], atom(true)).prop_map(|(coefficient, exponents, atom)| {
        ParameterMonomial { coefficient, exponents, atom }
    })
}

fn polynomial() -> impl Strategy<Value = Polynomial> {
    (
        shape(),
        prop::collection::vec(state_monomial(), 1..=8),
        prop::collection::vec(prop::collection::vec(parameter_monomial(), 1..=3), 1..=4),
    )
        .prop_flat_map(|(shape, states, polynomials)| {
            let term = (0..states.len(), 0..polynomials.len(), rational());
            let terms = prop::collection::vec(term, 1..=40);
            (Just(shape), Just(states), Just(polynomials), terms)
        })
        .prop_map(|(shape, states, polynomials, terms)| Polynomial {
            shape,
            states,
            polynomials,
            terms,
        })
}

/// The entries of a matrix: polynomials over the same pools of state monomials and
/// parameter polynomials, each with its own terms, so that sums recur across entries.
fn matrix() -> impl Strategy<Value = Vec<Polynomial>> {
    let entries = prop::collection::vec(
        prop::collection::vec((0usize..8, 0usize..4, rational()), 1..=40),
        1..=3,
    );
    (polynomial(), entries).prop_map(|(first, entries)| {
        let mut all = vec![first.clone()];
        for terms in entries {
            let terms = terms
                .into_iter()
                .map(|(i, j, c)| (i % first.states.len(), j % first.polynomials.len(), c))
                .collect();
            all.push(Polynomial { terms, ..first.clone() });
        }
        all
    })
}

fn point() -> impl Strategy<Value = Point> {
    let q = || -3.0..3.0f64;
    let v = || -2.0..2.0f64;
    let p = || 0.5..2.0f64;
    ([q(), q(), q()], [v(), v(), v()], v(), [p(), p(), p(), p()])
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

/// A store with the symbols declared. `scrambled` declares them in another order and
/// builds unrelated nodes first, so that every id differs from those of a plain store.
fn store(scrambled: bool) -> Exprs {
    let mut ex = Exprs::new();
    if scrambled {
        for p in PARAMETERS.iter().rev() {
            ex.parameter(p);
        }
        ex.input(INPUT);
        for q in COORDINATES.iter().rev() {
            ex.coordinate(q);
        }
        ex.parse("cos(q_3)*a^-1 + sin(q_2)*b + exp(c) + dot(q_1)*u - 7/3").expect("parses");
    } else {
        for q in COORDINATES {
            ex.coordinate(q);
        }
        for p in PARAMETERS {
            ex.parameter(p);
        }
        ex.input(INPUT);
    }
    ex
}

fn symbol(ex: &mut Exprs, name: &str) -> Id {
    let s = ex.lookup(name).unwrap_or_else(|| panic!("no symbol {name}"));
    ex.sym(s)
}

fn number(ex: &mut Exprs, (p, q): (i64, i64)) -> Id {
    let p = ex.int(p);
    let q = ex.int(q);
    ex.div(p, q)
}

fn atom_expr(ex: &mut Exprs, atom: Atom) -> Id {
    let text = match atom {
        Atom::Sqrt2 => "sqrt(2)",
        Atom::ExpA => "exp(a)",
        Atom::SqrtAb => "sqrt(a*b)",
        Atom::ExpQ1 => "exp(q_1)",
        Atom::InverseSum => "1/(a + b)",
    };
    ex.parse(text).expect("parses")
}

/// The canonical form of the polynomial.
fn build(ex: &mut Exprs, poly: &Polynomial) -> Id {
    let Shape { coordinates, parameters } = poly.shape;
    let mut states = Vec::new();
    for m in &poly.states {
        let mut fs = Vec::new();
        for (i, name) in COORDINATES.iter().enumerate().take(coordinates) {
            let q = symbol(ex, name);
            let s = ex.sin(q);
            let c = ex.cos(q);
            let v = ex.dot(q).expect("a coordinate");
            fs.push(ex.powi(s, i64::from(m.sin[i])));
            fs.push(ex.powi(c, i64::from(m.cos[i])));
            fs.push(ex.powi(v, i64::from(m.dot[i])));
        }
        let u = symbol(ex, INPUT);
        fs.push(ex.powi(u, i64::from(m.input)));
        if let Some(a) = m.atom {
            fs.push(atom_expr(ex, a));
        }
        states.push(ex.mul(&fs));
    }
    let mut polynomials = Vec::new();
    for p in &poly.polynomials {
        let mut ts = Vec::new();
        for m in p {
            let mut fs = vec![number(ex, m.coefficient)];
            for (k, name) in PARAMETERS.iter().enumerate().take(parameters) {
                let s = symbol(ex, name);
                fs.push(ex.powi(s, m.exponents[k]));
            }
            if let Some(a) = m.atom {
                fs.push(atom_expr(ex, a));
            }
            ts.push(ex.mul(&fs));
        }
        polynomials.push(ex.add(&ts));
    }
    let terms: Vec<Id> = poly
        .terms
        .iter()
        .map(|&(i, j, c)| {
            let c = number(ex, c);
            ex.mul(&[c, states[i], polynomials[j]])
        })
        .collect();
    let sum = ex.add(&terms);
    ex.canonical(sum)
}

/// The values of the point, by symbol.
fn assignment(ex: &mut Exprs, p: &Point) -> Vec<(Symbol, f64)> {
    let mut at = Vec::new();
    for (i, name) in COORDINATES.iter().enumerate() {
        let q = ex.lookup(name).expect("declared");
        at.push((q, p.0[i]));
        at.push((ex.derivative(q, 1).expect("a coordinate"), p.1[i]));
    }
    at.push((ex.lookup(INPUT).expect("declared"), p.2));
    for (k, name) in PARAMETERS.iter().enumerate() {
        at.push((ex.lookup(name).expect("declared"), p.3[k]));
    }
    at
}

fn value(ex: &Exprs, e: Id, at: &[(Symbol, f64)]) -> f64 {
    let v = ex.eval(e, &|s| at.iter().find(|p| p.0 == s).map(|p| p.1));
    v.unwrap_or_else(|err| panic!("{}: {err}", ex.to_text(e)))
}

/// The size the rounding error of a sum is relative to: the sum of its terms' magnitudes
/// (at least 1).
fn magnitude(ex: &Exprs, e: Id, at: &[(Symbol, f64)]) -> f64 {
    let terms: Vec<Id> = match ex.node(e) {
        Node::Add(ts) => ts.to_vec(),
        _ => vec![e],
    };
    terms.iter().map(|&t| value(ex, t, at).abs()).sum::<f64>().max(1.0)
}

/// Whether `factored` has the value of `original` at every point, to 1e-9 of the size of
/// the terms of `original`. On failure, a message with both expressions.
fn same_value(
    ex: &mut Exprs,
    original: Id,
    factored: Id,
    points: &[Point],
) -> Result<(), TestCaseError> {
    for p in points {
        let at = assignment(ex, p);
        let (a, b) = (value(ex, original, &at), value(ex, factored, &at));
        let scale = magnitude(ex, original, &at).max(a.abs());
        prop_assert!(
            (a - b).abs() <= 1e-9 * scale,
            "{}\n  factored: {}\n  at {:?}: {} vs {}",
            ex.to_text(original),
            ex.to_text(factored),
            p,
            a,
            b
        );
    }
    Ok(())
}

/// Operations to evaluate the DAG of `roots`, each node once: `n − 1` for a sum or product
/// of `n` operands, one for a power or function call.
fn operations(ex: &Exprs, roots: &[Id]) -> usize {
    ex.reachable(roots)
        .into_iter()
        .map(|id| match ex.node(id) {
            Node::Num(_) | Node::Sym(_) => 0,
            Node::Add(xs) | Node::Mul(xs) => xs.len() - 1,
            Node::Pow(..) | Node::Call(..) => 1,
        })
        .sum()
}

proptest! {
    #![proptest_config(config())]

    /// `factor` keeps the value, and factoring the factored form again keeps it too.
    #[test]
    fn factoring_keeps_the_value(poly in polynomial(), points in [point(), point(), point(), point()]) {
        let mut ex = store(false);
        let e = build(&mut ex, &poly);
        let f = ex.factor(e);
        same_value(&mut ex, e, f, &points)?;
        let g = ex.factor(f);
        same_value(&mut ex, e, g, &points)?;
    }

    /// `factor_many` keeps the value of every entry of a matrix or of unrelated sums (an
    /// entry listed twice included), gives what `factor` gives, and `eval_many` of the
    /// factored entries agrees.
    #[test]
    fn factoring_many_keeps_the_values(
        polys in prop_oneof![matrix(), prop::collection::vec(polynomial(), 2..=4)],
        points in [point(), point(), point()],
    ) {
        let mut ex = store(false);
        let mut es: Vec<Id> = polys.iter().map(|p| build(&mut ex, p)).collect();
        es.push(es[0]);
        let fs = ex.factor_many(&es);
        prop_assert_eq!(fs.len(), es.len());
        prop_assert_eq!(fs[0], fs[es.len() - 1]);
        for (&e, &f) in es.iter().zip(&fs) {
            same_value(&mut ex, e, f, &points)?;
            prop_assert_eq!(ex.factor(e), f, "{}", ex.to_text(e));
        }
        let at = assignment(&mut ex, &points[0]);
        let many = ex.eval_many(&fs, &|s| at.iter().find(|p| p.0 == s).map(|p| p.1)).unwrap();
        for (&f, v) in fs.iter().zip(many) {
            prop_assert_eq!(value(&ex, f, &at).to_bits(), v.to_bits());
        }
    }

    /// The factored form does not depend on the store: the same text from a fresh store
    /// built the same way, and from one with the symbols declared in another order.
    #[test]
    fn factoring_is_deterministic(
        polys in prop_oneof![matrix(), prop::collection::vec(polynomial(), 1..=3)],
    ) {
        let texts = |scrambled: bool| {
            let mut ex = store(scrambled);
            let es: Vec<Id> = polys.iter().map(|p| build(&mut ex, p)).collect();
            let fs = ex.factor_many(&es);
            let canonical: Vec<String> = es.iter().map(|&e| ex.to_text(e)).collect();
            let factored: Vec<String> = fs.iter().map(|&f| ex.to_text(f)).collect();
            (canonical, factored)
        };
        let first = texts(false);
        prop_assert_eq!(&texts(false), &first);
        let scrambled = texts(true);
        prop_assert_eq!(&scrambled.0, &first.0, "canonical forms differ between stores");
        prop_assert_eq!(&scrambled.1, &first.1);
    }

    /// Factoring never adds operations to an entry, as the documentation of `factor`
    /// promises (for several entries together, whose canonical forms share terms, it
    /// promises nothing).
    #[test]
    fn factoring_never_adds_operations(polys in matrix()) {
        let mut ex = store(false);
        let es: Vec<Id> = polys.iter().map(|p| build(&mut ex, p)).collect();
        let fs = ex.factor_many(&es);
        for (&e, &f) in es.iter().zip(&fs) {
            prop_assert!(
                operations(&ex, &[f]) <= operations(&ex, &[e]),
                "{} ({} operations)\n  factored: {} ({} operations)",
                ex.to_text(e), operations(&ex, &[e]), ex.to_text(f), operations(&ex, &[f])
            );
        }
    }
}

/// Terms sharing an atom that `x^-1` does not cancel in a product (`exp(a)`, whose inverse
/// is `exp(-a)`; `sqrt(a*b)`, whose inverse is `1/(a*b)`) or that is a power of a number
/// (`sqrt(2)`): factoring used to take it outside without end, and overflowed the stack.
#[test]
fn shared_atoms_that_are_not_powers_of_symbols() {
    for text in [
        "exp(a)*q_1 + exp(a)*q_2",
        "exp(q_1)*dot(q_1) + exp(q_1)*u",
        "sqrt(2)*a*q_1 + sqrt(2)*a*q_2",
        "sqrt(a*b)*q_1 + sqrt(a*b)*q_2 + sqrt(a*b)^3*u",
        "exp(a)*sqrt(2)*(q_1 + q_2)*(a + b)",
    ] {
        let mut ex = store(false);
        let e = ex.parse(text).expect("parses");
        let e = ex.canonical(e);
        let f = ex.factor(e);
        let p = ([0.3, -1.2, 0.7], [0.4, -0.9, 1.3], -0.6, [1.1, 0.6, 1.7, 0.9]);
        same_value(&mut ex, e, f, &[p]).unwrap_or_else(|err| panic!("{text}: {err}"));
    }
}

/// A root is not taken outside the parentheses: `sqrt(a)*(q_1 + q_2)` stays, rather than
/// becoming `a*(q_1/sqrt(a) + q_2/sqrt(a))`, which has more operations and divides by zero
/// where `a` is 0.
#[test]
fn roots_stay_inside() {
    let mut ex = store(false);
    let e = ex.parse("sqrt(a)*q_1 + sqrt(a)*q_2 + sqrt(a*b)*u - sqrt(a*b)*q_3").expect("parses");
    let e = ex.canonical(e);
    let f = ex.factor(e);
    let a = ex.lookup("a").expect("declared");
    let at = |s: Symbol| Some(if s == a { 0.0 } else { 0.5 });
    let (x, y) = (ex.eval(e, &at), ex.eval(f, &at));
    assert!(
        x.is_ok() && x == y,
        "{} at a = 0: {x:?}\n  factored: {}: {y:?}",
        ex.to_text(e),
        ex.to_text(f)
    );
    assert!(operations(&ex, &[f]) <= operations(&ex, &[e]), "{}", ex.to_text(f));
}
