//! The compiled tape against `Exprs::eval_many` on the kinetic energy of a planar 10-link
//! chain (relative angles) and its derivatives by the joint velocities.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use eom_sym::{Exprs, Id, Symbol, Tape};

const LINKS: usize = 10;

/// `T = ½ Σ mᵢ (ẋᵢ² + ẏᵢ²)` and `∂T/∂q̇ᵢ`, with the symbols in input order
/// (`q`, `dot(q)`, `m`, `l`).
fn chain() -> (Exprs, Vec<Symbol>, Vec<Id>) {
    let mut ex = Exprs::new();
    let mut q = Vec::new();
    let mut qd = Vec::new();
    let mut m = Vec::new();
    let mut l = Vec::new();
    for i in 0..LINKS {
        let qi = ex.coordinate(&format!("q{i}"));
        qd.push(ex.dot(qi).unwrap());
        q.push(qi);
        m.push(ex.parameter(&format!("m{i}")));
        l.push(ex.parameter(&format!("l{i}")));
    }
    let (mut x, mut y, mut angle) = (ex.zero(), ex.zero(), ex.zero());
    let mut terms = Vec::new();
    for i in 0..LINKS {
        angle = ex.add2(angle, q[i]);
        let (c, s) = (ex.cos(angle), ex.sin(angle));
        let (lc, ls) = (ex.mul2(l[i], c), ex.mul2(l[i], s));
        x = ex.add2(x, lc);
        y = ex.add2(y, ls);
        let (vx, vy) = (ex.dt(x), ex.dt(y));
        let (vx2, vy2) = (ex.powi(vx, 2), ex.powi(vy, 2));
        let v2 = ex.add2(vx2, vy2);
        terms.push(ex.mul2(m[i], v2));
    }
    let sum = ex.add(&terms);
    let half = ex.num(eom_sym::Rational::frac(1, 2).unwrap());
    let t = ex.mul2(half, sum);
    let mut outputs = vec![t];
    for &v in &qd {
        let s = ex.as_sym(v).unwrap();
        outputs.push(ex.diff(t, s));
    }
    let inputs = [&q, &qd, &m, &l].into_iter().flatten().map(|&v| ex.as_sym(v).unwrap()).collect();
    (ex, inputs, outputs)
}

fn bench(c: &mut Criterion) {
    let (ex, inputs, outputs) = chain();
    let tape = Tape::compile(&ex, &inputs, &outputs).unwrap();
    let values: Vec<f64> = (0..inputs.len()).map(|i| 0.3 + 0.1 * i as f64).collect();
    println!(
        "10-link chain: {} DAG nodes, {} instructions {:?}, {} registers",
        ex.dag_size(&outputs),
        tape.len(),
        tape.op_counts(),
        tape.scratch_len()
    );
    let lookup = |s: Symbol| inputs.iter().position(|&t| t == s).map(|i| values[i]);

    let mut group = c.benchmark_group("ke_10_link_chain");
    let mut scratch = tape.new_scratch();
    let mut out = vec![0.0; tape.n_outputs()];
    group.bench_function("tape", |b| {
        b.iter(|| {
            tape.eval(black_box(&values), &mut scratch, &mut out);
            black_box(&out);
        })
    });
    group.bench_function("eval_many", |b| {
        b.iter(|| black_box(ex.eval_many(black_box(&outputs), &lookup).unwrap()))
    });
    group.bench_function("compile", |b| {
        b.iter(|| black_box(Tape::compile(&ex, &inputs, black_box(&outputs)).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
