//! `Exprs::equivalent` and the proof it rests on: canonical form, the exact randomized
//! identity test over a prime field, or floating point.

use eom_sym::{Exprs, Method};

use crate::paper_store;

fn verdict(ex: &mut Exprs, a: &str, b: &str) -> (bool, Method) {
    let (a, b) = (ex.parse(a).unwrap(), ex.parse(b).unwrap());
    let v = ex.equivalent(a, b);
    (v.equal, v.method)
}

fn randomized_equal(m: Method) -> bool {
    matches!(m, Method::Randomized { error_log2, draws } if error_log2 <= -60 && draws >= 1)
}

#[test]
fn angle_identities_are_proved_by_canonical_form() {
    let mut ex = paper_store();
    for (a, b) in [
        ("sin(x + y)", "sin(x)*cos(y) + cos(x)*sin(y)"),
        ("cos(phi/2)^2", "(1 + cos(phi))/2"),
        ("sin(phi/3)^3", "(3*sin(phi/3) - sin(phi))/4"),
        ("cos(x - y)*cos(x + y)", "cos(x)^2 - sin(y)^2"),
    ] {
        assert_eq!(verdict(&mut ex, a, b), (true, Method::Canonical), "{a} = {b}");
    }
}

/// Where the canonical form is not unique (negative powers of cosines meet sums of
/// angles), the randomized test proves the identity, with its error bound.
#[test]
fn identities_past_the_canonical_form_are_proved_by_the_field() {
    let mut ex = paper_store();
    for (a, b) in [
        ("cos(2*phi)/cos(phi)", "2*cos(phi) - 1/cos(phi)"),
        ("sin(x + y)/cos(x)/cos(y)", "tan(x) + tan(y)"),
        ("(1 - cos(phi))/sin(phi)", "sin(phi)/(1 + cos(phi))"),
        ("cos(x + 1)^2 + sin(1 + x)^2", "1"),
    ] {
        let (equal, method) = verdict(&mut ex, a, b);
        assert!(equal, "{a} = {b}: {method:?}");
        assert!(method == Method::Canonical || randomized_equal(method), "{a}: {method:?}");
    }
    let (equal, method) = verdict(&mut ex, "cos(2*phi)/cos(phi)", "2*cos(phi)");
    assert!(!equal);
    assert!(matches!(method, Method::Randomized { error_log2: i32::MIN, .. }), "{method:?}");
}

/// A difference too large for the canonical form within its bound: 20 cosines of
/// independent angles make 2¹⁹ harmonics, and the field decides.
#[test]
fn a_product_too_large_to_expand_is_decided_exactly() {
    let mut ex = Exprs::new();
    let names: Vec<String> = (0..20).map(|k| format!("q{k}")).collect();
    for n in &names {
        ex.coordinate(n);
    }
    let product = names.iter().map(|n| format!("cos({n})")).collect::<Vec<_>>().join("*");
    // The same product with the first two cosines written by the product-to-sum rule.
    let rest = names[2..].iter().map(|n| format!("cos({n})")).collect::<Vec<_>>().join("*");
    let other = format!("(cos(q0 - q1) + cos(q0 + q1))/2*{rest}");
    let (equal, method) = verdict(&mut ex, &product, &other);
    assert!(equal && randomized_equal(method), "{method:?}");
    let wrong = format!("(cos(q0 - q1) - cos(q0 + q1))/2*{rest}");
    let (equal, _) = verdict(&mut ex, &product, &wrong);
    assert!(!equal);
}

/// What the field cannot express falls back to floating point, and says so.
#[test]
fn exponentials_fall_back_to_floating_point() {
    let mut ex = paper_store();
    let (equal, method) = verdict(&mut ex, "exp(x)*exp(phi)", "exp(x + phi)");
    assert!(equal);
    assert!(matches!(method, Method::Numeric { .. }), "{method:?}");
}
