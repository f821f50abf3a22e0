//! Whether two derivations of one system agree: their mass matrices and forcings entry by
//! entry, by canonical form where it decides, else numerically.

use std::collections::HashMap;

use eom_sym::{Exprs, Id, Node, Symbol, SymbolKind};

use crate::Equations;

/// How two derivations of the same system compare: `M` and `F` entry by entry.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Agreement {
    /// Whether every entry of `M` and `F` is equal.
    pub equal: bool,
    /// How that was decided: by canonical form (a proof) if every entry was, else
    /// numerically (with the fewest points any entry agreed at).
    pub method: eom_sym::Method,
    /// The entries that differ, e.g. `M[x][phi]`.
    pub differences: Vec<String>,
}

/// Compares the mass matrices and forcings of two derivations of one system (e.g.
/// Lagrange and Newton–Euler) with [`Exprs::equivalent`]: each store is separate, so the
/// second's expressions are rebuilt in a copy of the first's.
pub fn compare(a: &Equations, b: &Equations) -> Agreement {
    let mut ex = a.system.exprs.clone();
    let src = &b.system.exprs;
    let mut roots: Vec<Id> = b.mass_matrix.iter().flatten().copied().collect();
    roots.extend(&b.forcing);
    let memo = import(&mut ex, src, &roots);
    let names: Vec<&str> = a.system.coordinates.iter().map(|c| c.name.as_str()).collect();
    let mut pairs: Vec<(String, Id, Id)> = Vec::new();
    let n = a.dof().min(b.dof());
    for i in 0..n {
        for j in 0..n {
            pairs.push((
                format!("M[{}][{}]", names[i], names[j]),
                a.mass_matrix[i][j],
                memo[&b.mass_matrix[i][j]],
            ));
        }
    }
    for i in 0..n {
        pairs.push((format!("F[{}]", names[i]), a.forcing[i], memo[&b.forcing[i]]));
    }
    let mut differences = Vec::new();
    let mut methods = Vec::with_capacity(pairs.len());
    for (what, x, y) in pairs {
        let v = ex.equivalent(x, y);
        if !v.equal {
            differences.push(what);
        }
        methods.push(v.method);
    }
    if a.dof() != b.dof() {
        differences.push("the number of coordinates".to_string());
    }
    Agreement { equal: differences.is_empty(), method: weakest(&methods), differences }
}

/// The proof of all entries together: canonical if every entry's was; else numeric if any
/// was (with the fewest points any entry agreed at); else randomized, with the union bound
/// on the probability that any verdict "equal" is wrong (certain verdicts add nothing).
fn weakest(methods: &[eom_sym::Method]) -> eom_sym::Method {
    use eom_sym::Method;
    let numeric = methods.iter().filter_map(|m| match m {
        Method::Numeric { points } => Some(*points),
        _ => None,
    });
    if let Some(points) = numeric.min() {
        return Method::Numeric { points };
    }
    let randomized: Vec<(u32, i32)> = methods
        .iter()
        .filter_map(|m| match m {
            Method::Randomized { draws, error_log2 } => Some((*draws, *error_log2)),
            _ => None,
        })
        .collect();
    if randomized.is_empty() {
        return Method::Canonical;
    }
    let draws = randomized.iter().map(|r| r.0).min().unwrap_or(0);
    let uncertain: Vec<i32> = randomized.iter().map(|r| r.1).filter(|&e| e != i32::MIN).collect();
    let error_log2 = match uncertain.iter().max() {
        None => i32::MIN,
        // Σ 2^eᵢ ≤ k · 2^max ≤ 2^(max + ⌈log₂ k⌉).
        Some(&max) => max + (usize::BITS - (uncertain.len() - 1).leading_zeros()) as i32,
    };
    Method::Randomized { draws, error_log2 }
}

/// Rebuilds the expressions `roots` of `src` in `dst`, symbols matched by name and kind.
fn import(dst: &mut Exprs, src: &Exprs, roots: &[Id]) -> HashMap<Id, Id> {
    let mut memo: HashMap<Id, Id> = HashMap::new();
    for id in src.reachable(roots) {
        let new = match src.node(id).clone() {
            Node::Num(r) => dst.num(r),
            Node::Sym(s) => {
                let sym = match src.symbol_kind(s) {
                    SymbolKind::Derivative { of, order } => {
                        let base = import_symbol(dst, src, of);
                        dst.derivative(base, order).unwrap_or(base)
                    }
                    _ => import_symbol(dst, src, s),
                };
                dst.sym(sym)
            }
            Node::Add(ts) => {
                let ts: Vec<Id> = ts.iter().map(|t| memo[t]).collect();
                dst.add(&ts)
            }
            Node::Mul(fs) => {
                let fs: Vec<Id> = fs.iter().map(|f| memo[f]).collect();
                dst.mul(&fs)
            }
            Node::Pow(b, e) => dst.pow(memo[&b], memo[&e]),
            Node::Call(f, a) => dst.call(f, memo[&a]),
        };
        memo.insert(id, new);
    }
    memo
}

fn import_symbol(dst: &mut Exprs, src: &Exprs, s: Symbol) -> Symbol {
    let name = src.symbol_name(s);
    match dst.lookup(name) {
        Some(t) => t,
        None => {
            let kind = src.symbol_kind(s);
            // A name of another kind is taken: a fresh plain symbol keeps them apart.
            dst.declare(name, kind).unwrap_or_else(|_| {
                dst.declare(&format!("{name}'"), SymbolKind::Plain).expect("a fresh name")
            })
        }
    }
}
