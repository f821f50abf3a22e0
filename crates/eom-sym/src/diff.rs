//! Differentiation: partial derivatives and the total time derivative, memoized over the
//! DAG so the cost is linear in its size.

use std::collections::HashMap;

use crate::exprs::{FxBuild, Ids};
use crate::{Exprs, Func, Id, Node, Symbol, SymbolKind};

impl Exprs {
    /// `∂e/∂s`.
    pub fn diff(&mut self, e: Id, s: Symbol) -> Id {
        let mut memo: HashMap<Id, Id, FxBuild> = HashMap::default();
        self.derive(e, &mut memo, &mut |ex, t| if t == s { ex.one() } else { ex.zero() })
    }

    /// `∂e/∂s` for every `e` of `es`, in one walk: subexpressions the expressions share (a
    /// matrix's entries share many) are differentiated once.
    pub fn diff_many(&mut self, es: &[Id], s: Symbol) -> Vec<Id> {
        let mut memo: HashMap<Id, Id, FxBuild> = HashMap::default();
        es.iter()
            .map(|&e| {
                self.derive(e, &mut memo, &mut |ex, t| if t == s { ex.one() } else { ex.zero() })
            })
            .collect()
    }

    /// `∂e/∂s` for every `s` of `symbols`, in one reverse walk of `e` (the adjoint method):
    /// each node's sensitivity is passed down to the children that hold one of the symbols,
    /// so the cost is that of `e`'s DAG and of the results, where one derivative per symbol
    /// walks the DAG once per symbol. Used for the partial velocities of a velocity by
    /// every speed.
    pub fn gradient(&mut self, e: Id, symbols: &[Symbol]) -> Vec<Id> {
        let order = self.reachable(&[e]);
        // Which nodes hold a symbol of interest (children come before parents).
        let position: HashMap<Symbol, usize, FxBuild> =
            symbols.iter().enumerate().map(|(k, &s)| (s, k)).collect();
        let mut holds: HashMap<Id, bool, FxBuild> = HashMap::default();
        for &id in &order {
            let h = match self.node(id) {
                Node::Num(_) => false,
                Node::Sym(s) => position.contains_key(s),
                Node::Add(xs) | Node::Mul(xs) => xs.iter().any(|x| holds[x]),
                Node::Pow(b, x) => holds[b] || holds[x],
                Node::Call(_, a) => holds[a],
            };
            holds.insert(id, h);
        }
        let mut adjoint: HashMap<Id, Vec<Id>, FxBuild> = HashMap::default();
        adjoint.insert(e, vec![self.one()]);
        let mut out = vec![self.zero(); symbols.len()];
        for &id in order.iter().rev() {
            if !holds[&id] {
                continue;
            }
            let Some(parts) = adjoint.remove(&id) else { continue };
            let a = self.add(&parts);
            let mut pass = |ex: &mut Exprs, child: Id, weight: Id| {
                if holds[&child] {
                    let t = ex.mul2(a, weight);
                    adjoint.entry(child).or_default().push(t);
                }
            };
            match self.node(id).clone() {
                Node::Num(_) => {}
                Node::Sym(s) => out[position[&s]] = a,
                Node::Add(xs) => {
                    let one = self.one();
                    for x in xs.iter() {
                        pass(self, *x, one);
                    }
                }
                Node::Mul(fs) => {
                    for (i, &f) in fs.iter().enumerate() {
                        if holds[&f] {
                            let others: Vec<Id> = fs
                                .iter()
                                .enumerate()
                                .filter(|&(j, _)| j != i)
                                .map(|(_, &g)| g)
                                .collect();
                            let w = self.mul(&others);
                            pass(self, f, w);
                        }
                    }
                }
                Node::Pow(b, x) => {
                    if holds[&b] {
                        let m1 = self.int(-1);
                        let x1 = self.add2(x, m1);
                        let p = self.pow(b, x1);
                        let w = self.mul2(x, p);
                        pass(self, b, w);
                    }
                    if holds[&x] {
                        let lb = self.call(Func::Ln, b);
                        let w = self.mul2(id, lb);
                        pass(self, x, w);
                    }
                }
                Node::Call(f, arg) => {
                    let w = match f {
                        Func::Sin => self.cos(arg),
                        Func::Cos => {
                            let s = self.sin(arg);
                            self.neg(s)
                        }
                        Func::Tan => {
                            let c = self.cos(arg);
                            self.powi(c, -2)
                        }
                        Func::Exp => id,
                        Func::Ln => self.powi(arg, -1),
                    };
                    pass(self, arg, w);
                }
            }
        }
        out
    }

    /// `∂e/∂x` for an expression `x` that is a symbol; `None` when `x` is not a symbol.
    pub fn diff_wrt(&mut self, e: Id, x: Id) -> Option<Id> {
        let s = self.as_sym(x)?;
        Some(self.diff(e, s))
    }

    /// The total time derivative: `d/dt q = dot(q)`, `d/dt dot(q) = ddot(q)`; parameters,
    /// inputs and plain symbols are constant.
    pub fn dt(&mut self, e: Id) -> Id {
        let mut memo: HashMap<Id, Id, FxBuild> = HashMap::default();
        self.derive(e, &mut memo, &mut |ex, t| match ex.symbol_kind(t) {
            SymbolKind::Coordinate | SymbolKind::Speed | SymbolKind::Derivative { .. } => {
                let d = ex.derivative(t, 1).expect("time derivative of order above 255");
                ex.sym(d)
            }
            _ => ex.zero(),
        })
    }

    /// The chain rule over the DAG, with `leaf` giving the derivative of each symbol.
    fn derive(
        &mut self,
        e: Id,
        memo: &mut HashMap<Id, Id, FxBuild>,
        leaf: &mut dyn FnMut(&mut Exprs, Symbol) -> Id,
    ) -> Id {
        if let Some(&d) = memo.get(&e) {
            return d;
        }
        // (A sum's or product's operands copied to the stack: cloning the node would
        // allocate.)
        let operands = match self.node(e) {
            Node::Add(ts) | Node::Mul(ts) => Ids::from_slice(ts),
            _ => Ids::new(),
        };
        let d = match *self.node(e) {
            Node::Num(_) => self.zero(),
            Node::Sym(s) => leaf(self, s),
            Node::Add(_) => {
                let ds: Ids = operands.iter().map(|&t| self.derive(t, memo, leaf)).collect();
                self.add(&ds)
            }
            Node::Mul(_) => {
                let ds: Ids = operands.iter().map(|&f| self.derive(f, memo, leaf)).collect();
                let mut terms: Ids = Ids::new();
                for (i, &di) in ds.iter().enumerate() {
                    if self.is_zero(di) {
                        continue;
                    }
                    let mut factors = operands.clone();
                    factors[i] = di;
                    terms.push(self.mul(&factors));
                }
                self.add(&terms)
            }
            Node::Pow(b, x) => {
                let db = self.derive(b, memo, leaf);
                let dx = self.derive(x, memo, leaf);
                let mut terms = Vec::new();
                if !self.is_zero(db) {
                    // x · b^(x−1) · b'
                    let m1 = self.int(-1);
                    let x1 = self.add2(x, m1);
                    let p = self.pow(b, x1);
                    terms.push(self.mul(&[x, p, db]));
                }
                if !self.is_zero(dx) {
                    // b^x · ln(b) · x'
                    let lb = self.call(Func::Ln, b);
                    terms.push(self.mul(&[e, lb, dx]));
                }
                self.add(&terms)
            }
            Node::Call(f, a) => {
                let da = self.derive(a, memo, leaf);
                if self.is_zero(da) {
                    self.zero()
                } else {
                    let outer = match f {
                        Func::Sin => self.cos(a),
                        Func::Cos => {
                            let s = self.sin(a);
                            self.neg(s)
                        }
                        Func::Tan => {
                            let c = self.cos(a);
                            self.powi(c, -2)
                        }
                        Func::Exp => e,
                        Func::Ln => self.powi(a, -1),
                    };
                    self.mul2(outer, da)
                }
            }
        };
        memo.insert(e, d);
        d
    }
}
