//! Numeric evaluation, iterative over the DAG in child-before-parent order.

use crate::{Exprs, Func, Id, Node, SymError, Symbol};

impl Exprs {
    /// Evaluates `e` with the values `value(s)` gives the symbols. An error names the first
    /// symbol without a value, or the subexpression that divides by zero.
    pub fn eval(&self, e: Id, value: &dyn Fn(Symbol) -> Option<f64>) -> Result<f64, SymError> {
        Ok(self.eval_many(&[e], value)?[0])
    }

    /// Evaluates several expressions at once, sharing their common subexpressions.
    pub fn eval_many(
        &self,
        roots: &[Id],
        value: &dyn Fn(Symbol) -> Option<f64>,
    ) -> Result<Vec<f64>, SymError> {
        let order = self.reachable(roots);
        let mut slot = vec![0usize; self.len()];
        let mut vals = Vec::with_capacity(order.len());
        for (i, &id) in order.iter().enumerate() {
            slot[id.index()] = i;
            let v = |x: &Id| vals[slot[x.index()]];
            let y = match self.node(id) {
                Node::Num(r) => r.to_f64(),
                Node::Sym(s) => value(*s)
                    .ok_or_else(|| SymError::MissingSymbol { name: self.symbol_text(*s) })?,
                Node::Add(ts) => ts.iter().map(v).sum(),
                Node::Mul(fs) => fs.iter().map(v).product(),
                Node::Pow(b, x) => {
                    let (b, xv) = (v(b), v(x));
                    if b == 0.0 && xv < 0.0 {
                        return Err(SymError::DivisionByZero { expr: self.to_text(id) });
                    }
                    powf(b, xv, self.as_num(*x).and_then(|r| r.to_i64()))
                }
                Node::Call(f, a) => apply(*f, v(a)),
            };
            vals.push(y);
        }
        Ok(roots.iter().map(|r| vals[slot[r.index()]]).collect())
    }
}

/// `b^x`, exact for small integer exponents.
pub(crate) fn powf(b: f64, x: f64, int: Option<i64>) -> f64 {
    match int {
        Some(n) if i32::try_from(n).is_ok() => b.powi(n as i32),
        _ if x == 0.5 => b.sqrt(),
        _ => b.powf(x),
    }
}

/// A function's value.
pub(crate) fn apply(f: Func, a: f64) -> f64 {
    match f {
        Func::Sin => a.sin(),
        Func::Cos => a.cos(),
        Func::Tan => a.tan(),
        Func::Exp => a.exp(),
        Func::Ln => a.ln(),
    }
}
