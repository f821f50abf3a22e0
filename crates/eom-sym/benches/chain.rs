//! The symbolic core on the kinetic energy of an n-link planar pendulum chain with absolute
//! angles `theta_i`: link `i` is a uniform rod of mass `m_i` and length `l_i` (inertia
//! `m_i l_i²/12` about its centre), hanging from the end of link `i − 1`.
//!
//! Benchmarked for n = 2, 5, 10, 20, each iteration on a fresh store so that hash-consing
//! and the canonical-form cache do not carry work over from the previous one:
//! - `diff`: `∂K/∂dot(theta_i)` and `∂K/∂theta_i` for every `i`;
//! - `canonical`: the canonical form of `K`;
//! - `lagrange_terms`: `d/dt ∂K/∂q̇ᵢ − ∂K/∂qᵢ` for every `i`, each step in canonical form,
//!   as `eom_mech::lagrange` computes them.

use std::hint::black_box;

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use eom_sym::{Exprs, Id, Rational, Symbol};

const SIZES: [usize; 4] = [2, 5, 10, 20];

/// A store holding the chain's kinetic energy.
struct Chain {
    ex: Exprs,
    /// `K`, as built (velocities squared, not multiplied out).
    k: Id,
    /// `theta_i`.
    q: Vec<Symbol>,
    /// `dot(theta_i)`.
    qd: Vec<Symbol>,
}

fn chain(n: usize) -> Chain {
    let mut ex = Exprs::new();
    let half = ex.num(Rational::frac(1, 2).unwrap());
    let twelfth = ex.num(Rational::frac(1, 12).unwrap());
    let (mut q, mut qd) = (Vec::with_capacity(n), Vec::with_capacity(n));
    // The end of the previous link: the pivot, then each joint in turn.
    let (mut jx, mut jy) = (ex.zero(), ex.zero());
    let mut terms = Vec::with_capacity(2 * n);
    for i in 1..=n {
        let theta = ex.coordinate(&format!("theta_{i}"));
        let omega = ex.dot(theta).unwrap();
        let m = ex.parameter(&format!("m_{i}"));
        let l = ex.parameter(&format!("l_{i}"));
        let (s, c) = (ex.sin(theta), ex.cos(theta));
        let (ls, lc) = (ex.mul2(l, s), ex.mul2(l, c));
        // Centre of the rod: half way along it, from the downward vertical.
        let hls = ex.mul2(half, ls);
        let hlc = ex.mul2(half, lc);
        let x = ex.add2(jx, hls);
        let y = ex.sub(jy, hlc);
        jx = ex.add2(jx, ls);
        jy = ex.sub(jy, lc);
        let (vx, vy) = (ex.dt(x), ex.dt(y));
        let (vx2, vy2) = (ex.powi(vx, 2), ex.powi(vy, 2));
        let v2 = ex.add2(vx2, vy2);
        terms.push(ex.mul(&[half, m, v2]));
        // ½ (m l²/12) ω²
        let l2 = ex.powi(l, 2);
        let w2 = ex.powi(omega, 2);
        terms.push(ex.mul(&[half, twelfth, m, l2, w2]));
        q.push(ex.as_sym(theta).unwrap());
        qd.push(ex.as_sym(omega).unwrap());
    }
    let k = ex.add(&terms);
    Chain { ex, k, q, qd }
}

/// `∂K/∂q̇ᵢ` and `∂K/∂qᵢ` for every `i`.
fn partials(c: &mut Chain) -> Vec<Id> {
    let mut out = Vec::with_capacity(2 * c.q.len());
    for (&q, &qd) in c.q.iter().zip(&c.qd) {
        out.push(c.ex.diff(c.k, qd));
        out.push(c.ex.diff(c.k, q));
    }
    out
}

/// `d/dt ∂K/∂q̇ᵢ − ∂K/∂qᵢ` for every `i`, in canonical form at each step.
fn lagrange_terms(c: &mut Chain) -> Vec<Id> {
    let ex = &mut c.ex;
    let k = ex.canonical(c.k);
    let mut out = Vec::with_capacity(c.q.len());
    for (&q, &qd) in c.q.iter().zip(&c.qd) {
        let p = ex.diff(k, qd);
        let p = ex.canonical(p);
        let d = ex.dt(p);
        let d = ex.canonical(d);
        let g = ex.diff(k, q);
        let g = ex.canonical(g);
        let r = ex.sub(d, g);
        out.push(ex.canonical(r));
    }
    out
}

fn sizes() {
    for n in SIZES {
        let mut c = chain(n);
        let k = c.ex.dag_size(&[c.k]);
        let p = partials(&mut c);
        let p = c.ex.dag_size(&p);
        let kc = c.ex.canonical(c.k);
        let terms = match c.ex.node(kc) {
            eom_sym::Node::Add(ts) => ts.len(),
            _ => 1,
        };
        let kc = c.ex.dag_size(&[kc]);
        let l = lagrange_terms(&mut c);
        let l = c.ex.dag_size(&l);
        eprintln!(
            "n = {n:2}: K {k:6} nodes, ∂K/∂q̇ and ∂K/∂q {p:7}, canonical K {kc:7} \
             ({terms} terms), Lagrange terms {l:8}; store {} nodes",
            c.ex.len()
        );
    }
}

fn bench(cr: &mut Criterion) {
    sizes();
    let mut group = cr.benchmark_group("chain");
    group.sample_size(10);
    for n in SIZES {
        group.bench_with_input(BenchmarkId::new("diff", n), &n, |b, &n| {
            b.iter_batched(|| chain(n), |mut c| black_box(partials(&mut c)), BatchSize::LargeInput)
        });
        group.bench_with_input(BenchmarkId::new("canonical", n), &n, |b, &n| {
            b.iter_batched(
                || chain(n),
                |mut c| black_box(c.ex.canonical(c.k)),
                BatchSize::LargeInput,
            )
        });
        group.bench_with_input(BenchmarkId::new("lagrange_terms", n), &n, |b, &n| {
            b.iter_batched(
                || chain(n),
                |mut c| black_box(lagrange_terms(&mut c)),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
