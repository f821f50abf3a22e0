use eom_sym::{Exprs, Func, Id};

use crate::{by_polynomial_form, paper_store, s};

/// Builders for short cases without the parser.
fn sin(ex: &mut Exprs, a: Id) -> Id {
    ex.call(Func::Sin, a)
}

#[test]
fn constructors_collect_like_terms_and_fold_numbers() {
    let mut ex = paper_store();
    let x = s(&mut ex, "x");
    let two = ex.int(2);
    let x2 = ex.mul2(two, x);
    let sum = ex.add(&[x, x2, x]);
    assert_eq!(ex.to_text(sum), "4*x");
    let p = ex.mul(&[x, x, x]);
    assert_eq!(ex.to_text(p), "x^3");
    let q = ex.div(p, x);
    assert_eq!(ex.to_text(q), "x^2");
    let zero = ex.sub(q, q);
    assert!(ex.is_zero(zero));
    let half = ex.div(x, two);
    assert_eq!(ex.to_text(half), "x/2");
    let m = ex.neg(half);
    assert_eq!(ex.to_text(m), "-x/2");
}

#[test]
fn building_order_does_not_matter() {
    let mut ex = paper_store();
    let (x, phi, l) = (s(&mut ex, "x"), s(&mut ex, "phi"), s(&mut ex, "l"));
    let a = ex.add(&[x, phi, l]);
    let b = ex.add(&[l, x, phi]);
    assert_eq!(a, b);
    let c = ex.mul(&[phi, l, x]);
    let d = ex.mul(&[x, phi, l]);
    assert_eq!(c, d);
}

#[test]
fn parity_of_sine_and_cosine() {
    let mut ex = paper_store();
    let x = s(&mut ex, "x");
    let nx = ex.neg(x);
    let a = sin(&mut ex, nx);
    let b = sin(&mut ex, x);
    let nb = ex.neg(b);
    assert_eq!(a, nb);
    let c = ex.cos(nx);
    let d = ex.cos(x);
    assert_eq!(c, d);
}

#[test]
fn pythagoras_reduces_to_one() {
    let mut ex = paper_store();
    let phi = s(&mut ex, "phi");
    let l = s(&mut ex, "l");
    let sp = ex.sin(phi);
    let cp = ex.cos(phi);
    let s2 = ex.powi(sp, 2);
    let c2 = ex.powi(cp, 2);
    let sum = ex.add2(s2, c2);
    let l2 = ex.powi(l, 2);
    let e = ex.mul2(l2, sum);
    let canon = ex.canonical(e);
    assert_eq!(canon, l2);
}

#[test]
fn angle_sums_stay_whole_and_multiples_expand() {
    let mut ex = paper_store();
    let (x, phi) = (s(&mut ex, "x"), s(&mut ex, "phi"));
    let sum = ex.sub(x, phi);
    let lhs = ex.cos(sum);
    let c = ex.canonical(lhs);
    assert_eq!(ex.to_text(c), "cos(phi - x)");
    // Its expansion is the same node.
    let expanded = ex.parse("cos(phi)*cos(x) + sin(phi)*sin(x)").unwrap();
    assert_eq!(ex.canonical(expanded), c);
    // sin(2x) = 2 sin x cos x
    let two = ex.int(2);
    let x2 = ex.mul2(two, x);
    let s2 = ex.sin(x2);
    let c2 = ex.canonical(s2);
    assert_eq!(ex.to_text(c2), "2*cos(x)*sin(x)");
    // cos(2x) = 2 cos² x − 1
    let cc2 = ex.cos(x2);
    let cc = ex.canonical(cc2);
    assert_eq!(ex.to_text(cc), "2*cos(x)^2 - 1");
}

#[test]
fn equal_values_reach_the_same_form() {
    let mut ex = paper_store();
    let (x, y) = (s(&mut ex, "x"), s(&mut ex, "y"));
    // sin(x + y)·cos(x − y) = ½ (sin 2x + sin 2y)
    let xy = ex.add2(x, y);
    let xmy = ex.sub(x, y);
    let sa = ex.sin(xy);
    let cb = ex.cos(xmy);
    let lhs = ex.mul2(sa, cb);
    let two = ex.int(2);
    let x2 = ex.mul2(two, x);
    let y2 = ex.mul2(two, y);
    let s2x = ex.sin(x2);
    let s2y = ex.sin(y2);
    let sum = ex.add2(s2x, s2y);
    let rhs = ex.div(sum, two);
    let (cl, cr) = (ex.canonical(lhs), ex.canonical(rhs));
    assert_eq!(cl, cr, "{} vs {}", ex.to_text(cl), ex.to_text(cr));
    let v = ex.equivalent(lhs, rhs);
    assert!(v.equal);
    assert_eq!(v.method, eom_sym::Method::Canonical);
}

#[test]
fn tan_is_sin_over_cos_in_canonical_form() {
    let mut ex = paper_store();
    let x = s(&mut ex, "x");
    let t = ex.call(Func::Tan, x);
    let c = ex.cos(x);
    let prod = ex.mul2(t, c);
    let canon = ex.canonical(prod);
    let sx = ex.sin(x);
    assert_eq!(canon, sx);
}

#[test]
fn rational_identities_past_the_canonical_form_are_proved_exactly() {
    let mut ex = paper_store();
    let (a, b) = (s(&mut ex, "a"), s(&mut ex, "b"));
    // a/(a+b) + b/(a+b) = 1, a rational identity the canonical form does not reach: the
    // randomized test over a prime field proves it (floating point was the fallback once).
    let ab = ex.add2(a, b);
    let p = ex.div(a, ab);
    let q = ex.div(b, ab);
    let lhs = ex.add2(p, q);
    let one = ex.one();
    let v = ex.equivalent(lhs, one);
    assert!(v.equal);
    assert!(
        matches!(v.method, eom_sym::Method::Randomized { error_log2, .. } if error_log2 <= -60),
        "{:?}",
        v.method
    );
    let two = ex.int(2);
    let v = ex.equivalent(lhs, two);
    assert!(!v.equal);
    assert!(matches!(v.method, eom_sym::Method::Randomized { error_log2: i32::MIN, .. }));
}

#[test]
fn powers_of_products_and_roots() {
    let mut ex = paper_store();
    let (a, b) = (s(&mut ex, "a"), s(&mut ex, "b"));
    let ab = ex.mul2(a, b);
    let sq = ex.powi(ab, 2);
    assert_eq!(ex.to_text(sq), "a^2*b^2");
    let four = ex.int(4);
    let r = ex.sqrt(four);
    assert_eq!(ex.to_text(r), "2");
    let two = ex.int(2);
    let r2 = ex.sqrt(two);
    assert_eq!(ex.to_text(r2), "sqrt(2)");
    let back = ex.mul2(r2, r2);
    assert_eq!(back, two);
    let sum = ex.add2(a, b);
    let sq = ex.powi(sum, 2);
    let e = ex.expand(sq);
    assert_eq!(ex.to_text(e), "a^2 + 2*a*b + b^2");
}

#[test]
fn huge_exponents_stay_symbolic() {
    let mut ex = Exprs::new();
    let three = ex.int(3);
    let big = ex.powi(three, 1 << 40);
    assert!(ex.as_num(big).is_none());
    assert_eq!(ex.to_text(big), "3^1099511627776");
}

#[test]
fn trig_of_trig_stays_an_atom() {
    // Expanding sin(sin(8q)) as an angle sum would take gigabytes; it is left as it is.
    let mut ex = Exprs::new();
    ex.coordinate("q");
    for text in ["sin(sin(8*q))", "tan(sin(8*q^3)/2)", "cos(2*sin(q) + 3*cos(q))", "sin(1000*q)"] {
        let e = ex.parse(text).unwrap();
        let c = ex.canonical(e);
        assert!(ex.dag_size(&[c]) < 200, "{text}: {}", ex.dag_size(&[c]));
        let again = ex.canonical(c);
        assert_eq!(again, c, "{text}: canonical is idempotent");
    }
}

/// Sums of products of canonical factors, multiplied out in the polynomial form, reach the
/// node that multiplying out in canonical form reaches: for products of sines and cosines
/// of angle sums that cancel, and for the arguments the polynomial form keeps whole (half
/// angles, constant parts, functions inside, a sum of many angles).
#[test]
fn sums_of_products_in_the_polynomial_form_are_canonical() {
    let mut ex = Exprs::new();
    for q in ["a", "b", "c", "d", "e", "f", "g", "h", "k"] {
        ex.coordinate(q);
    }
    for p in ["J", "m", "l"] {
        ex.parameter(p);
    }
    let cases: &[&[&[&str]]] = &[
        // ω·Iω of a body turned about x, y, z by a, b, c: c cancels.
        &[
            &["J", "cos(b)*cos(c)*dot(a) + sin(c)*dot(b)", "cos(b)*cos(c)*dot(a) + sin(c)*dot(b)"],
            &["J", "cos(c)*dot(b) - cos(b)*sin(c)*dot(a)", "cos(c)*dot(b) - cos(b)*sin(c)*dot(a)"],
            &["m", "sin(b)*dot(a) + dot(c)", "sin(b)*dot(a) + dot(c)"],
        ],
        &[&["cos(a + b)", "sin(a - b)"], &["-1", "sin(2*a)", "cos(2*b)", "1/2"]],
        &[&["cos(3*a - 2*b)", "sin(a + b + c)", "l"], &["cos(a)^2", "sin(b)^3"]],
        &[&["sin(a/2)", "sin(a)"], &["cos(a/2)^2", "cos(c + 1)"], &["sin(c + 1)", "l"]],
        &[&["sin(sin(a))^2", "cos(b)"], &["cos(sin(a))^2", "cos(b)"], &["sin(b)^2", "l"]],
        &[
            &["sin(a + b + c + d + e + f + g + h + k)", "cos(a)"],
            &["cos(a + b + c + d + e + f + g + h + k)", "sin(a)"],
        ],
        &[&["(J + m)^2", "cos(a - b)"], &["sqrt(l)", "sqrt(l)", "sin(b)^2"]],
    ];
    for case in cases {
        let products: Vec<Vec<Id>> = case
            .iter()
            .map(|p| {
                p.iter()
                    .map(|f| {
                        let e = ex.parse(f).expect("parses");
                        ex.canonical(e)
                    })
                    .collect()
            })
            .collect();
        let refs: Vec<&[Id]> = products.iter().map(Vec::as_slice).collect();
        let by_poly = by_polynomial_form(&mut ex, &refs);
        let terms: Vec<Id> = products.iter().map(|p| ex.canonical_product(p)).collect();
        let by_canonical = ex.add(&terms);
        assert_eq!(
            ex.to_text(by_poly),
            ex.to_text(by_canonical),
            "{case:?} in the polynomial form"
        );
        assert_eq!(by_poly, by_canonical);
        // The polynomial form of a canonical expression and back is the expression.
        let p = ex.poly(by_canonical);
        assert_eq!(ex.canonical_of_poly(p), by_canonical);
    }
}

#[test]
fn the_polynomial_form_writes_angle_sums_in_the_angles() {
    let mut ex = Exprs::new();
    for q in ["a", "b"] {
        ex.coordinate(q);
    }
    let cases = [
        ("cos(a + b)", "cos(a)*cos(b) - sin(a)*sin(b)"),
        ("sin(2*a - b)", "-2*cos(a)^2*sin(b) + 2*cos(a)*cos(b)*sin(a) + sin(b)"),
        ("sin(a)^2*cos(b)", "-cos(a)^2*cos(b) + cos(b)"),
        ("sin(a/2)", "sin(a/2)"),
    ];
    for (e, poly) in cases {
        let e = ex.parse(e).expect("parses");
        let e = ex.canonical(e);
        let p = ex.poly(e);
        assert_eq!(ex.to_text(p), poly);
    }
}
