//! Differentiation: partial derivatives and the total time derivative, memoized over the
//! DAG so the cost is linear in its size.

use std::collections::HashMap;

use crate::{Exprs, Func, Id, Node, Symbol, SymbolKind};

impl Exprs {
    /// `∂e/∂s`.
    pub fn diff(&mut self, e: Id, s: Symbol) -> Id {
        let mut memo = HashMap::new();
        self.derive(e, &mut memo, &mut |ex, t| if t == s { ex.one() } else { ex.zero() })
    }

    /// `∂e/∂s` for every `e` of `es`, in one walk: subexpressions the expressions share (a
    /// matrix's entries share many) are differentiated once.
    pub fn diff_many(&mut self, es: &[Id], s: Symbol) -> Vec<Id> {
        let mut memo = HashMap::new();
        es.iter()
            .map(|&e| {
                self.derive(e, &mut memo, &mut |ex, t| if t == s { ex.one() } else { ex.zero() })
            })
            .collect()
    }

    /// `∂e/∂x` for an expression `x` that is a symbol; `None` when `x` is not a symbol.
    pub fn diff_wrt(&mut self, e: Id, x: Id) -> Option<Id> {
        let s = self.as_sym(x)?;
        Some(self.diff(e, s))
    }

    /// The total time derivative: `d/dt q = dot(q)`, `d/dt dot(q) = ddot(q)`; parameters,
    /// inputs and plain symbols are constant.
    pub fn dt(&mut self, e: Id) -> Id {
        let mut memo = HashMap::new();
        self.derive(e, &mut memo, &mut |ex, t| match ex.symbol_kind(t) {
            SymbolKind::Coordinate | SymbolKind::Derivative { .. } => {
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
        memo: &mut HashMap<Id, Id>,
        leaf: &mut dyn FnMut(&mut Exprs, Symbol) -> Id,
    ) -> Id {
        if let Some(&d) = memo.get(&e) {
            return d;
        }
        let d = match self.node(e).clone() {
            Node::Num(_) => self.zero(),
            Node::Sym(s) => leaf(self, s),
            Node::Add(ts) => {
                let ds: Vec<Id> = ts.iter().map(|&t| self.derive(t, memo, leaf)).collect();
                self.add(&ds)
            }
            Node::Mul(fs) => {
                let ds: Vec<Id> = fs.iter().map(|&f| self.derive(f, memo, leaf)).collect();
                let mut terms = Vec::new();
                for (i, &di) in ds.iter().enumerate() {
                    if self.is_zero(di) {
                        continue;
                    }
                    let mut factors: Vec<Id> = fs.to_vec();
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
