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
        self.evaluator(roots).eval(value)
    }

    /// The walk of [`Exprs::eval_many`] for `roots`, found once, to evaluate them at many
    /// values of their symbols (a check at several configurations, a sweep).
    pub fn evaluator(&self, roots: &[Id]) -> Evaluator<'_> {
        let order = self.reachable(roots);
        let mut slot = vec![0u32; self.len()];
        for (i, id) in order.iter().enumerate() {
            slot[id.index()] = u32::try_from(i).expect("fewer than 2^32 nodes");
        }
        Evaluator { exprs: self, roots: roots.to_vec(), order, slot }
    }
}

/// Expressions ready to be evaluated at any values of their symbols ([`Exprs::evaluator`]).
#[derive(Debug)]
pub struct Evaluator<'a> {
    exprs: &'a Exprs,
    roots: Vec<Id>,
    /// The nodes the roots reach, children before parents.
    order: Vec<Id>,
    /// Each reached node's position in `order`, by its index in the store.
    slot: Vec<u32>,
}

impl Evaluator<'_> {
    /// The roots' values with the values `value(s)` gives the symbols. An error names the
    /// first symbol without a value, or the subexpression that divides by zero.
    pub fn eval(&self, value: &dyn Fn(Symbol) -> Option<f64>) -> Result<Vec<f64>, SymError> {
        let ex = self.exprs;
        let mut vals = Vec::with_capacity(self.order.len());
        for &id in &self.order {
            let v = |x: &Id| vals[self.slot[x.index()] as usize];
            let y = match ex.node(id) {
                Node::Num(r) => r.to_f64(),
                Node::Sym(s) => {
                    value(*s).ok_or_else(|| SymError::MissingSymbol { name: ex.symbol_text(*s) })?
                }
                Node::Add(ts) => ts.iter().map(v).sum(),
                Node::Mul(fs) => fs.iter().map(v).product(),
                Node::Pow(b, x) => {
                    let (b, xv) = (v(b), v(x));
                    if b == 0.0 && xv < 0.0 {
                        return Err(SymError::DivisionByZero { expr: ex.to_text(id) });
                    }
                    powf(b, xv, ex.as_num(*x).and_then(|r| r.to_i64()))
                }
                Node::Call(f, a) => apply(*f, v(a)),
            };
            vals.push(y);
        }
        Ok(self.roots.iter().map(|r| vals[self.slot[r.index()] as usize]).collect())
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

#[cfg(test)]
mod tests {
    use crate::Exprs;

    #[test]
    fn an_evaluator_gives_eval_many_s_values_at_every_point() {
        let mut ex = Exprs::new();
        let (x, k) = (ex.coordinate("x"), ex.parameter("k"));
        let (x, k) = (ex.as_sym(x).unwrap(), ex.as_sym(k).unwrap());
        let roots = [
            ex.parse("k*cos(x)^2 + sin(2*x)/k").unwrap(),
            ex.parse("sqrt(k + x^2)*cos(x)").unwrap(),
            ex.parse("cos(x)^2").unwrap(),
        ];
        let walk = ex.evaluator(&roots);
        for (xv, kv) in [(0.0, 1.0), (0.7, 2.5), (-3.0, 0.25)] {
            let value = |s| [(x, xv), (k, kv)].into_iter().find(|&(t, _)| t == s).map(|p| p.1);
            let once = walk.eval(&value).unwrap();
            assert_eq!(once, ex.eval_many(&roots, &value).unwrap());
            let expected = kv * xv.cos().powi(2) + (2.0 * xv).sin() / kv;
            assert!((once[0] - expected).abs() < 1e-12, "{once:?} at x = {xv}, k = {kv}");
        }
        // A symbol without a value is named, as `eval_many` names it.
        let err = walk.eval(&|s| (s == x).then_some(1.0)).unwrap_err();
        assert!(err.to_string().contains('k'), "{err}");
    }
}
