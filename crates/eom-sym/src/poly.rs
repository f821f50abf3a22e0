//! The polynomial form: a working form for multiplying out sums of products whose result
//! is wanted in the canonical form, and whose factors cancel in between.
//!
//! The canonical form ([`crate::harmonic`]) writes a product of sines and cosines of
//! different angles as a sum of harmonics: `cos b cos c` is `cos(b − c)/2 + cos(b + c)/2`.
//! A product of such sums forms a Fourier series for each pair of terms, and has twice
//! the terms. The polynomial form writes the sine or cosine of an integer combination of
//! angles in the sines and cosines of the angles themselves (`cos(b + c)` is
//! `cos b cos c − sin b sin c`), with `sin² = 1 − cos²`: the monomials `cosʲ a sin a^ε`
//! (`ε ≤ 1`) of independent angles are a basis of the trigonometric polynomials, so what
//! cancels in value cancels here too, and a product of two monomials is a product of
//! factors and at most a `1 − cos²`. `Σ (ω × I ω)·∂ω/∂u` of a body turned by three
//! rotations is a few terms in the end; in between, its harmonic sums are three to four
//! times as long.
//!
//! [`Exprs::in_trig_form`] converts canonical factors (each once: the conversion is
//! memoized), [`Exprs::sum_of_products_in`] multiplies and sums in this form, and
//! [`Exprs::canonical_from`] writes the sum in the canonical form, which is unique: the
//! node is the one that multiplying out in canonical form gives.
//! Arguments that are not integer combinations of angles (`sin(φ/2)`, `cos(x + 1)`) keep
//! their sine or cosine as an atom, which is exact too; only fewer terms cancel.

use crate::canon::{MAX_EXPAND_POWER, Mode};
use crate::harmonic::MAX_MULTIPLE;
use crate::{Exprs, Func, Id, Node};

/// The most terms the sine or cosine of a combination of angles may have written in the
/// angles' sines and cosines; a larger one stays an atom.
const MAX_EXPANSION: u64 = 64;

/// The form in which sums of products are multiplied out before their result is put in
/// canonical form: the two differ in their trigonometric part only.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum TrigForm {
    /// The canonical form's own (`harmonic.rs`): angle sums whole, products of
    /// sines and cosines as sums of harmonics.
    Harmonic,
    /// The polynomial form (see the module's docs): everything in the sines and cosines of
    /// the angles themselves.
    Polynomial,
}

impl Exprs {
    /// The form in which expressions built from `canonical` multiply out in fewer terms:
    /// the polynomial form where it writes them in at most three quarters of the terms of
    /// the canonical form (a body turned by rotations about different axes, whose products
    /// of sines and cosines of separate angles are harmonic sums), the canonical one
    /// otherwise (a chain whose angles add up, which the canonical form keeps whole).
    pub fn smaller_trig_form(&mut self, canonical: &[Id]) -> TrigForm {
        let terms = |ex: &Exprs, e: Id| match ex.node(e) {
            Node::Add(ts) => ts.len(),
            _ => 1,
        };
        let (mut harmonic, mut polynomial) = (0, 0);
        for &e in canonical {
            harmonic += terms(self, e);
            let p = self.poly(e);
            polynomial += terms(self, p);
        }
        // A quarter fewer at least: where the two are close, the polynomial form's
        // products grow faster (an angle sum written out is a sum in every product).
        if 4 * polynomial <= 3 * harmonic { TrigForm::Polynomial } else { TrigForm::Harmonic }
    }

    /// A canonical expression in `form`.
    pub fn in_trig_form(&mut self, form: TrigForm, canonical: Id) -> Id {
        match form {
            TrigForm::Harmonic => canonical,
            TrigForm::Polynomial => self.poly(canonical),
        }
    }

    /// Any expression (a derivative, say) multiplied out in `form`.
    pub fn multiplied_out_in(&mut self, form: TrigForm, e: Id) -> Id {
        match form {
            TrigForm::Harmonic => self.canonical(e),
            TrigForm::Polynomial => self.canon_rec(e, Mode::Poly),
        }
    }

    /// `Σ_k Π_j products[k][j]` in `form`, for factors in it.
    pub fn sum_of_products_in(&mut self, form: TrigForm, products: &[&[Id]]) -> Id {
        let mode = match form {
            TrigForm::Harmonic => Mode::Canonical,
            TrigForm::Polynomial => Mode::Poly,
        };
        let mut terms = Vec::with_capacity(products.len());
        for factors in products {
            if factors.iter().any(|&f| self.is_zero(f)) {
                continue;
            }
            // (The first factor is in form: multiplying it by one would only copy it.)
            let Some((&first, rest)) = factors.split_first() else {
                terms.push(self.one());
                continue;
            };
            let mut acc = first;
            for &f in rest {
                acc = self.expand_product(acc, f, mode);
            }
            terms.push(acc);
        }
        self.add(&terms)
    }

    /// The canonical form of an expression in `form`.
    pub fn canonical_from(&mut self, form: TrigForm, e: Id) -> Id {
        match form {
            TrigForm::Harmonic => e,
            TrigForm::Polynomial => self.canonical_of_poly(e),
        }
    }

    /// The polynomial form of an expression in canonical form (memoized): each term's
    /// sines and cosines converted once per product of them, the rest kept.
    pub fn poly(&mut self, e: Id) -> Id {
        if let Some(&r) = self.canon_cache.poly.get(&e) {
            return r;
        }
        let to_poly = |ex: &mut Exprs, t: Id| ex.canon_rec(t, Mode::Poly);
        let r = self.rewrite_trig_parts(e, Mode::Poly, to_poly, to_poly);
        // Past the bound of a scope, results are not forms: not cached (as in `canon.rs`).
        if !self.over_budget() {
            self.canon_cache.poly.insert(e, r);
            self.canon_cache.poly.insert(r, r);
        }
        r
    }

    /// The canonical form of an expression in the polynomial form: each term's sines and
    /// cosines reduced once per product of them.
    pub fn canonical_of_poly(&mut self, e: Id) -> Id {
        let reduce = |ex: &mut Exprs, trig: Id| {
            if let Some(&r) = ex.canon_cache.poly_reduced.get(&trig) {
                return r;
            }
            let r = ex.reduce(trig, Mode::Canonical);
            if !ex.over_budget() {
                ex.canon_cache.poly_reduced.insert(trig, r);
            }
            r
        };
        self.rewrite_trig_parts(e, Mode::Expand, reduce, Exprs::canonical)
    }

    /// The sum of `e`'s terms, each split into its sines and cosines and the rest
    /// (`trig_split`): the first rewritten by `trig` and multiplied by the rest in `mode`,
    /// a term without them kept, one that does not split rewritten whole by `other`.
    fn rewrite_trig_parts(
        &mut self,
        e: Id,
        mode: Mode,
        trig: impl Fn(&mut Exprs, Id) -> Id,
        other: impl Fn(&mut Exprs, Id) -> Id,
    ) -> Id {
        let terms: Vec<Id> = match self.node(e) {
            Node::Add(ts) => ts.to_vec(),
            _ => vec![e],
        };
        let one = self.one();
        let mut out = Vec::with_capacity(terms.len());
        for t in terms {
            out.push(match self.trig_split(t) {
                Some((_, p)) if p == one => t,
                Some((rest, p)) => {
                    let p = trig(self, p);
                    self.expand_product(rest, p, mode)
                }
                None => other(self, t),
            });
        }
        self.add(&out)
    }

    /// `sin a` or `cos a` in the polynomial form, for an argument in form.
    pub(crate) fn poly_trig(&mut self, f: Func, a: Id) -> Id {
        if let Some(&r) = self.canon_cache.poly_trig.get(&(f, a)) {
            return r;
        }
        let r = self.poly_trig_new(f, a).unwrap_or_else(|| self.call(f, a));
        if !self.over_budget() {
            self.canon_cache.poly_trig.insert((f, a), r);
        }
        r
    }

    /// `None` where the sine or cosine stays an atom: an angle alone, an argument that
    /// holds a function, a constant part, a multiple that is not an integer or above
    /// [`MAX_MULTIPLE`].
    fn poly_trig_new(&mut self, f: Func, a: Id) -> Option<Id> {
        if self.holds_call(a) {
            return None;
        }
        let freq = self.freq_of(a)?;
        let mut multiples = Vec::with_capacity(freq.0.len());
        for (atom, q) in freq.terms() {
            let n = q.to_i64().filter(|n| (1..=MAX_MULTIPLE).contains(&n.abs()))?;
            if self.as_num(atom).is_some() {
                return None;
            }
            multiples.push((atom, n));
        }
        if let [(_, 1)] = multiples[..] {
            return None;
        }
        // The expansion has up to `Π (|nₖ| + 1)` terms: `sin(φ + a₁ + ⋯ + a₂₀)` would have
        // 2²¹, where the canonical form keeps it whole.
        let size = multiples.iter().try_fold(1u64, |acc, &(_, n)| {
            acc.checked_mul(n.unsigned_abs() + 1).filter(|&s| s <= MAX_EXPANSION)
        });
        size?;
        // (C + i S) = Π (cos nₖaₖ + i sin nₖaₖ).
        let (mut c, mut s) = (self.one(), self.zero());
        for (atom, n) in multiples {
            let (cn, sn) = self.multiple(atom, n);
            let cc = self.expand_product(c, cn, Mode::Poly);
            let ss = self.expand_product(s, sn, Mode::Poly);
            let cs = self.expand_product(c, sn, Mode::Poly);
            let sc = self.expand_product(s, cn, Mode::Poly);
            c = self.sub(cc, ss);
            s = self.add2(sc, cs);
        }
        Some(if f == Func::Sin { s } else { c })
    }

    /// `(cos n a, sin n a)` as polynomials in `cos a`, `sin a` (Chebyshev's `T_n`, `U_{n−1}`).
    fn multiple(&mut self, atom: Id, n: i64) -> (Id, Id) {
        let (ca, sa) = (self.cos(atom), self.sin(atom));
        let m = n.abs();
        let mut cos_terms = Vec::new();
        for (k, t) in crate::harmonic::chebyshev_t(m).into_iter().enumerate() {
            if t != 0 {
                let c = self.int(t);
                let p = self.powi(ca, k as i64);
                cos_terms.push(self.mul2(c, p));
            }
        }
        let mut sin_terms = Vec::new();
        for (k, u) in crate::harmonic::chebyshev_u(m - 1).into_iter().enumerate() {
            if u != 0 {
                let c = self.int(if n < 0 { -u } else { u });
                let p = self.powi(ca, k as i64);
                let p = self.mul2(sa, p);
                sin_terms.push(self.mul2(c, p));
            }
        }
        (self.add(&cos_terms), self.add(&sin_terms))
    }

    /// A monomial of the polynomial form with every `sin(a)^k`, `k ≥ 2`, written as
    /// `sin(a)^(k mod 2) (1 − cos² a)^(k/2)` and multiplied out.
    pub(crate) fn reduce_poly(&mut self, m: Id) -> Id {
        let square = |ex: &Exprs, f: Id| match *ex.node(f) {
            Node::Pow(b, k) => {
                matches!(ex.node(b), Node::Call(Func::Sin, _))
                    && ex
                        .as_num(k)
                        .and_then(|k| k.to_i64())
                        .is_some_and(|k| (2..=MAX_EXPAND_POWER).contains(&k))
            }
            _ => false,
        };
        let any = match self.node(m) {
            Node::Mul(fs) => fs.iter().any(|&f| square(self, f)),
            _ => square(self, m),
        };
        if !any {
            return m;
        }
        let factors: Vec<Id> = match self.node(m) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![m],
        };
        let mut keep = Vec::with_capacity(factors.len());
        let mut expansions = Vec::new();
        for f in factors {
            if !square(self, f) {
                keep.push(f);
                continue;
            }
            let Node::Pow(b, k) = *self.node(f) else { unreachable!("a power") };
            let k = self.as_num(k).and_then(|k| k.to_i64()).expect("an integer power");
            let Node::Call(_, a) = *self.node(b) else { unreachable!("a sine") };
            if k % 2 == 1 {
                keep.push(b);
            }
            let half = u32::try_from(k / 2).expect("a power of at most MAX_EXPAND_POWER");
            expansions.push(self.cos_squared_complement(a, half));
        }
        let mut acc = self.mul(&keep);
        for x in expansions {
            acc = self.expand_product(acc, x, Mode::Poly);
        }
        acc
    }
}
