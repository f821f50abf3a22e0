//! Factoring for evaluation: an expression equal to a canonical sum, with fewer
//! operations, for code generation. Not a canonical form.
//!
//! The canonical form multiplies everything out; the mass matrix entry of a chain link,
//! `l_i l_j (m_j/2 + m_{j+1} + … + m_n)(cos θ_i cos θ_j + sin θ_i sin θ_j)`, becomes
//! `2(n − j) + 1` monomials of five factors each. [`Exprs::factor`] gets the structure back:
//!
//! 1. Each term is split into its *state* part (the factors that depend on coordinates,
//!    velocities, inputs or other non-parameters) and its *parameter* part (coefficient and
//!    parameters), and terms are grouped by state part: `Σ_s s · P_s(params)`.
//! 2. Each parameter polynomial `P_s` is written `c_s g_s R_s`: its leading coefficient,
//!    the monomial common to all its terms, and the rest, a sum whose first coefficient is 1
//!    (one with a constant term is kept whole). Sums `R` shared by several state parts are
//!    factored out: `Σ_R R · (Σ_s c_s g_s s)`, and the same `R` recurs across the entries
//!    of a matrix, where it is one node, so code generation computes it once.
//! 3. What is left is factored greedily in Horner's way: the factor common to the most
//!    terms goes outside the parentheses, recursively.
//!
//! The result is deterministic: every choice is made in the canonical order of
//! expressions, never by id.

use std::collections::HashMap;

use crate::exprs::FxBuild;
use crate::{Exprs, Id, Node, Rational, SymbolKind};

/// Per node: 0 not yet known, 1 parameters only, 2 not.
type ParamMemo = Vec<u8>;

/// Sums with fewer terms than this are left as they are by the greedy step.
const MIN_TERMS: usize = 2;

impl Exprs {
    /// An expression equal to `e` with fewer operations to evaluate (see the module
    /// documentation); `e` is returned unchanged when it is not a sum. Sums nested inside
    /// products, powers and functions are left alone.
    pub fn factor(&mut self, e: Id) -> Id {
        let mut param = ParamMemo::new();
        self.factor_with(e, &mut param)
    }

    /// [`Exprs::factor`] of several expressions, sharing the work (an expression that
    /// occurs twice, as `M_ij` and `M_ji` do, is factored once).
    pub fn factor_many(&mut self, es: &[Id]) -> Vec<Id> {
        let mut param = ParamMemo::new();
        let mut done: HashMap<Id, Id, FxBuild> = HashMap::default();
        es.iter()
            .map(|&e| match done.get(&e) {
                Some(&f) => f,
                None => {
                    let f = self.factor_with(e, &mut param);
                    done.insert(e, f);
                    f
                }
            })
            .collect()
    }

    fn factor_with(&mut self, e: Id, param: &mut ParamMemo) -> Id {
        let Node::Add(ts) = self.node(e) else { return e };
        let terms: Vec<Id> = ts.to_vec();
        if self.is_grouped(e) {
            // A grouped sum of the working form: its sums stay shared, the rest is factored.
            let (sums, rest): (Vec<Id>, Vec<Id>) =
                terms.into_iter().partition(|&t| matches!(self.node(t), Node::Add(_)));
            let rest = self.add(&rest);
            let mut parts = sums;
            parts.push(self.factor_with(rest, param));
            return self.add_grouped(&parts);
        }
        // 1. Group by state part, in the order the terms come.
        let mut groups: Vec<(Vec<Id>, Vec<Id>)> = Vec::new();
        let mut group_of: HashMap<Vec<Id>, usize, FxBuild> = HashMap::default();
        let (mut state, mut params) = (Vec::new(), Vec::new());
        for t in terms {
            state.clear();
            params.clear();
            let factors: &[Id] = match self.node(t) {
                Node::Mul(fs) => fs,
                _ => std::slice::from_ref(&t),
            };
            for &f in factors {
                if self.is_parameter_only(f, param) {
                    params.push(f);
                } else {
                    state.push(f);
                }
            }
            // A subsequence of a canonical product's factors is canonical as it stands.
            let params = self.mul_sorted(&params);
            match group_of.get(&state) {
                Some(&k) => groups[k].1.push(params),
                None => {
                    group_of.insert(state.clone(), groups.len());
                    groups.push((state.clone(), vec![params]));
                }
            }
        }
        // 2. Each parameter polynomial as c·g·R; group the state parts by R.
        let mut by_rest: Vec<(Id, Vec<Id>)> = Vec::new();
        let mut rest_of: HashMap<Id, usize, FxBuild> = HashMap::default();
        for (state, params) in groups {
            let p = self.add(&params);
            let (scale, rest) = self.content(p);
            let mut factors = state;
            factors.push(scale);
            let term = self.mul(&factors);
            let k = *rest_of.entry(rest).or_insert_with(|| {
                by_rest.push((rest, Vec::new()));
                by_rest.len() - 1
            });
            by_rest[k].1.push(term);
        }
        // 3. Horner on what multiplies each R.
        let mut out = Vec::with_capacity(by_rest.len());
        for (rest, terms) in by_rest {
            let inner = self.horner(terms);
            out.push(self.mul2(rest, inner));
        }
        self.add(&out)
    }

    /// Whether `e` depends on parameters (and numbers) only.
    fn is_parameter_only(&self, e: Id, memo: &mut ParamMemo) -> bool {
        if memo.len() <= e.index() {
            memo.resize(self.len().max(e.index() + 1), 0);
        }
        match memo[e.index()] {
            1 => return true,
            2 => return false,
            _ => {}
        }
        let v = match self.node(e) {
            Node::Num(_) => true,
            Node::Sym(s) => self.symbol_kind(*s) == SymbolKind::Parameter,
            Node::Add(xs) | Node::Mul(xs) => xs.iter().all(|&x| self.is_parameter_only(x, memo)),
            Node::Pow(b, x) => self.is_parameter_only(*b, memo) && self.is_parameter_only(*x, memo),
            Node::Call(_, a) => self.is_parameter_only(*a, memo),
        };
        memo[e.index()] = if v { 1 } else { 2 };
        v
    }

    /// A sum `p` as `(c·g, R)`: `c` the coefficient of its first term, `g` the monomial
    /// common to all its terms, `R = p/(c·g)`; for a single term, `(p, 1)`.
    fn content(&mut self, p: Id) -> (Id, Id) {
        let Node::Add(ts) = self.node(p) else { return (p, self.one()) };
        let ts: Vec<Id> = ts.to_vec();
        if ts.iter().any(|&t| self.as_num(t).is_some()) {
            // A constant term: no common monomial (the sum is kept whole).
            return (self.one(), p);
        }
        let lead = self.split_coefficient(ts[0]).1;
        let mut common: Option<Vec<(Id, Rational)>> = None;
        for &t in &ts {
            let powers = self.powers(t);
            common = Some(match common {
                None => powers,
                Some(c) => c
                    .into_iter()
                    .filter_map(|(b, k)| {
                        let (_, k2) = powers.iter().find(|(b2, _)| *b2 == b)?;
                        // The smaller exponent, and only when both have the same sign.
                        if k.is_negative() != k2.is_negative() {
                            return None;
                        }
                        let min = if k.abs() <= k2.abs() { k } else { k2.clone() };
                        Some((b, min))
                    })
                    .collect(),
            });
        }
        let common = common.unwrap_or_default();
        let mut g = vec![self.num(lead.clone())];
        for (b, k) in &common {
            let k = self.num(k.clone());
            g.push(self.pow(*b, k));
        }
        let g = self.mul(&g);
        let scaled: Vec<Id> = ts.iter().map(|&t| self.divide(t, &lead, &common)).collect();
        (g, self.add(&scaled))
    }

    /// A canonical monomial divided by `c·Π bᵏ`, where each `bᵏ` divides it: its factors
    /// in order, the powers lowered, the coefficient divided. Each `bᵏ` lowers one factor,
    /// the first of base `b` whose exponent has the sign of `k` (the one [`Exprs::content`]
    /// and [`Exprs::horner`] looked at): a product with a base twice, as `mul` once left
    /// `a*b/a` in the canonical form of `sqrt(a*b)*(sqrt(a*b)/a + c)`, would otherwise be
    /// divided twice.
    fn divide(&mut self, t: Id, c: &Rational, powers: &[(Id, Rational)]) -> Id {
        let factors: Vec<Id> = match self.node(t) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![t],
        };
        let inv = c.recip().expect("a term's coefficient is not zero");
        let mut coef = inv;
        let mut out = Vec::with_capacity(factors.len());
        let mut pending = vec![true; powers.len()];
        for f in factors {
            if let Some(r) = self.as_num(f) {
                coef = &coef * r;
                continue;
            }
            let (b, k) = match self.node(f) {
                Node::Pow(b, k) if self.as_num(*k).is_some() => {
                    (*b, self.as_num(*k).cloned().expect("a number"))
                }
                _ => (f, Rational::one()),
            };
            let lowered = powers.iter().enumerate().position(|(i, (p, kg))| {
                pending[i] && *p == b && kg.is_negative() == k.is_negative()
            });
            match lowered {
                None => out.push(f),
                Some(i) => {
                    pending[i] = false;
                    let left = &k - &powers[i].1;
                    if !left.is_zero() {
                        let left = self.num(left);
                        out.push(self.pow(b, left));
                    }
                }
            }
        }
        if !coef.is_one() {
            let c = self.num(coef);
            out.insert(0, c);
        }
        match out.len() {
            // (1 when the monomial was all common: its product is the coefficient.)
            0 => self.one(),
            1 => out[0],
            _ => {
                if out.len() == 2
                    && self.as_num(out[0]).is_some()
                    && matches!(self.node(out[1]), Node::Add(_))
                {
                    return self.mul(&out);
                }
                self.intern_list(crate::exprs::List::Mul, &out)
            }
        }
    }

    /// The factors of a monomial as (base, exponent), numbers left out.
    fn powers(&self, t: Id) -> Vec<(Id, Rational)> {
        let factors: &[Id] = match self.node(t) {
            Node::Mul(fs) => fs,
            _ => std::slice::from_ref(&t),
        };
        factors
            .iter()
            .filter(|&&f| self.as_num(f).is_none())
            .map(|&f| match self.node(f) {
                Node::Pow(b, k) => match self.as_num(*k) {
                    Some(k) => (*b, k.clone()),
                    None => (f, Rational::one()),
                },
                _ => (f, Rational::one()),
            })
            .collect()
    }

    /// Greedy Horner: the factor that divides the most terms goes outside, recursively.
    fn horner(&mut self, terms: Vec<Id>) -> Id {
        if terms.len() < MIN_TERMS {
            return self.add(&terms);
        }
        // How many terms each factor divides (a power counts as its base, once). A base
        // divides a term only to an exponent of at least 1: `sqrt(a)` taken outside as
        // `a*(1/sqrt(a) + …)` costs operations and divides by zero where `a` is 0. A number
        // is never taken outside: dividing by it only changes a coefficient, so a power of
        // it, as in `sqrt(2)`, would divide the same terms again without end.
        let one = Rational::one();
        let mut count: HashMap<Id, usize> = HashMap::new();
        let mut first_seen: Vec<Id> = Vec::new();
        for &t in &terms {
            for (b, k) in self.powers(t) {
                if k < one || self.as_num(b).is_some() {
                    continue;
                }
                let c = count.entry(b).or_insert_with(|| {
                    first_seen.push(b);
                    0
                });
                *c += 1;
            }
        }
        let best = first_seen
            .iter()
            .copied()
            .filter(|b| count[b] >= 2)
            .max_by(|&a, &b| count[&a].cmp(&count[&b]).then_with(|| self.cmp(b, a)));
        let Some(atom) = best else {
            return self.add(&terms);
        };
        // Each term is divided by lowering the power of the atom in it, not by multiplying
        // with `atom^-1`: that is `exp(-a)` for `exp(a)` and `1/(x*y)` for `sqrt(x*y)`,
        // which the product keeps beside the atom instead of cancelling it.
        let (mut with, mut without) = (Vec::new(), Vec::new());
        for t in terms {
            if self.powers(t).iter().any(|(b, k)| *b == atom && *k >= one) {
                with.push(self.divide(t, &one, &[(atom, one.clone())]));
            } else {
                without.push(t);
            }
        }
        let inner = self.horner(with);
        let outside = self.mul2(atom, inner);
        let rest = self.horner(without);
        match rest {
            r if self.is_zero(r) => outside,
            r => self.add2(outside, r),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Exprs;

    fn value_at(ex: &Exprs, e: crate::Id) -> f64 {
        ex.eval(e, &|s| Some(0.3 + 0.17 * s.index() as f64)).unwrap()
    }

    fn declare(ex: &mut Exprs) {
        for p in ["l_1", "l_2", "m_1", "m_2", "m_3", "g"] {
            ex.parameter(p);
        }
        ex.coordinate("a");
        ex.coordinate("b");
    }

    #[test]
    fn factoring_keeps_the_value_and_finds_shared_sums() {
        let mut ex = Exprs::new();
        declare(&mut ex);
        let e = ex
            .parse(
                "l_1*l_2*(m_2/2 + m_3)*(cos(a)*cos(b) + sin(a)*sin(b)) + g*l_1*(m_1/2 + m_2 + m_3)*sin(a)*dot(b)^2",
            )
            .unwrap();
        let c = ex.canonical(e);
        let f = ex.factor(c);
        assert!((value_at(&ex, c) - value_at(&ex, f)).abs() < 1e-12);
        let text = ex.to_text(f);
        assert!(text.contains("m_2 + 2*m_3") || text.contains("m_2/2 + m_3"), "{text}");
        assert_ne!(f, c);
        // Deterministic: the same result in a store built in another order.
        let mut other = Exprs::new();
        other.coordinate("b");
        other.parameter("m_3");
        other.parameter("l_2");
        other.parse("m_3 + dot(b) + sin(b) + l_2").unwrap();
        declare(&mut other);
        let e2 = other
            .parse(
                "l_1*l_2*(m_2/2 + m_3)*(cos(a)*cos(b) + sin(a)*sin(b)) + g*l_1*(m_1/2 + m_2 + m_3)*sin(a)*dot(b)^2",
            )
            .unwrap();
        let c2 = other.canonical(e2);
        let f2 = other.factor(c2);
        assert_eq!(other.to_text(f2), text);
    }

    #[test]
    fn a_monomial_is_left_alone() {
        let mut ex = Exprs::new();
        ex.parameter("l");
        ex.parameter("m");
        ex.coordinate("phi");
        let e = ex.parse("-l*m*sin(phi)*dot(phi)^2").unwrap();
        assert_eq!(ex.factor(e), e);
    }

    /// The canonical form below once held `l_1*l_2/l_1` (`mul` now merges it to `l_2`);
    /// taking the content out keeps the value either way.
    #[test]
    fn a_base_twice_in_a_product_is_divided_once() {
        let mut ex = Exprs::new();
        declare(&mut ex);
        let e = ex.parse("sqrt(l_1*l_2)*(sqrt(l_1*l_2)/l_1 + l_1*g/sqrt(l_1*l_2))").unwrap();
        let p = ex.canonical(e);
        let (g, r) = ex.content(p);
        let back = ex.mul2(g, r);
        assert!((value_at(&ex, p) - value_at(&ex, back)).abs() < 1e-12, "{}", ex.to_text(back));
    }
}
