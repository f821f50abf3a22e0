use eom_sym::{Exprs, Func};

use crate::{paper_store, s};

#[test]
fn derivatives_of_elementary_functions() {
    let mut ex = paper_store();
    let x = s(&mut ex, "x");
    let xs = ex.as_sym(x).unwrap();
    let cases: Vec<(eom_sym::Id, &str)> = {
        let sx = ex.sin(x);
        let cx = ex.cos(x);
        let tx = ex.call(Func::Tan, x);
        let exx = ex.call(Func::Exp, x);
        let lx = ex.call(Func::Ln, x);
        let x3 = ex.powi(x, 3);
        let rx = ex.sqrt(x);
        vec![
            (sx, "cos(x)"),
            (cx, "-sin(x)"),
            (tx, "1/cos(x)^2"),
            (exx, "exp(x)"),
            (lx, "1/x"),
            (x3, "3*x^2"),
            (rx, "1/(2*sqrt(x))"),
        ]
    };
    for (e, want) in cases {
        let d = ex.diff(e, xs);
        assert_eq!(ex.to_text(d), want, "d/dx {}", ex.to_text(e));
    }
}

#[test]
fn time_derivative_knows_the_coordinates() {
    let mut ex = paper_store();
    let (x, phi, l) = (s(&mut ex, "x"), s(&mut ex, "phi"), s(&mut ex, "l"));
    // eq. (1): x_r = x − l sin φ
    let sp = ex.sin(phi);
    let lsp = ex.mul2(l, sp);
    let xr = ex.sub(x, lsp);
    let v = ex.dt(xr);
    assert_eq!(ex.to_text(v), "-l*cos(phi)*dot(phi) + dot(x)");
    let a = ex.dt(v);
    assert_eq!(ex.to_text(a), "-l*cos(phi)*ddot(phi) + l*sin(phi)*dot(phi)^2 + ddot(x)");
    let first = ex.dt(x);
    let second = ex.dt(first);
    let third = ex.dt(second);
    assert_eq!(ex.to_text(third), "dot(ddot(x))");
}

#[test]
fn parameters_and_inputs_are_constant_in_time() {
    let mut ex = paper_store();
    let (t, g) = (s(&mut ex, "T"), s(&mut ex, "g"));
    let e = ex.mul2(t, g);
    let d = ex.dt(e);
    assert!(ex.is_zero(d));
}

/// (nodes the derivative of e_n adds, edges of e_n's DAG), where e_{k+1} = sin(e_k)·e_k:
/// as a tree e_n has 2^n leaves; as a DAG of flat products, O(n) nodes and O(n²) edges.
fn derivative_cost(n: usize) -> (usize, usize) {
    let mut ex = Exprs::new();
    let x = ex.coordinate("x");
    let xs = ex.as_sym(x).unwrap();
    let mut e = x;
    for _ in 0..n {
        let s = ex.sin(e);
        e = ex.mul2(s, e);
    }
    let edges: usize = ex
        .reachable(&[e])
        .into_iter()
        .map(|id| match ex.node(id) {
            eom_sym::Node::Add(xs) | eom_sym::Node::Mul(xs) => xs.len(),
            eom_sym::Node::Pow(..) => 2,
            eom_sym::Node::Call(..) => 1,
            _ => 0,
        })
        .sum();
    let before = ex.len();
    ex.diff(e, xs);
    (ex.len() - before, edges)
}

#[test]
fn memoized_derivative_is_linear_in_dag_size() {
    let (created_40, edges_40) = derivative_cost(40);
    let (created_80, edges_80) = derivative_cost(80);
    let per_edge_40 = created_40 as f64 / edges_40 as f64;
    let per_edge_80 = created_80 as f64 / edges_80 as f64;
    // Work per edge of the input stays flat as the input grows (a tree walk would visit
    // 2^80 leaves).
    assert!(per_edge_80 < 1.25 * per_edge_40, "{per_edge_40:.2} → {per_edge_80:.2} nodes per edge");
    assert!(per_edge_80 < 4.0, "{per_edge_80:.2} nodes per edge");
}
