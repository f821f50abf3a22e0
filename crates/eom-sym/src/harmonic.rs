//! Sines and cosines of linear combinations of angles, in the canonical form.
//!
//! The argument of every sine and cosine is read as a frequency `f = Σ rₖ aₖ`: its terms'
//! coefficient-free parts `aₖ` (the angles: coordinates, parameters, monomials such as
//! `x/r`, the number one for a constant part) with rational coefficients. A product of
//! sines and cosines is a Fourier series, a sum of `cos f` and `sin f` over frequencies, by
//! the product-to-sum rules; the Fourier series of a function is unique, so two products
//! equal in value reach the same series.
//!
//! The canonical form does not print that series, which reads badly (`cos(2φ)/2 + 1/2`
//! for `cos²φ`), but a form that is a function of it and reads as a teacher writes: the
//! harmonics along one direction `g` (the frequency divided by its largest rational factor,
//! so that its coefficients are coprime integers and the first is positive) with integer
//! multiples `j·g` become a polynomial in `cos g` and `sin g` by Chebyshev's polynomials
//! (`cos jg = T_j(cos g)`, `sin jg = sin g U_{j−1}(cos g)`): `sin g` to the power 0 or 1,
//! any power of `cos g`. So `cos(θ₁ − θ₂)` and `cos(q₁ + q₂)` are single terms, `cos²φ`
//! stays `cos²φ`, `sin φ cos φ` stays, and a model in one angle has exactly the form it had
//! when angle sums were multiplied out. Harmonics with a multiple that is not an integer
//! (`sin(φ/2)`) or above [`MAX_MULTIPLE`] stay `cos f`, `sin f` of their own frequency.

use std::collections::HashMap;

use crate::exprs::FxBuild;
use crate::{Exprs, Func, Id, Node, Rational};

/// Integer multiples `j·g` up to this are written as polynomials in `cos g`, `sin g`;
/// larger ones stay `cos(j g)`, `sin(j g)` (like non-integer multiples).
pub(crate) const MAX_MULTIPLE: i64 = 32;

/// Powers of a sine or cosine up to this are multiplied out; larger ones stay powers.
pub(crate) const MAX_POWER: u32 = 16;

/// A product of sines and cosines whose Fourier series would have more harmonics than this
/// stays a product (of factors in form): `cos q₁ ⋯ cos q₂₀` has 2¹⁹. Above it the form is
/// no longer unique, and equality is decided by evaluation.
pub(crate) const MAX_HARMONICS: usize = 512;

/// A frequency `Σ rₖ aₖ`: atoms (the number one for a constant part) with nonzero
/// coefficients, in the order of the terms of a sum (see `Exprs::cmp_rest`).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(crate) struct Freq(pub(crate) Box<[(Id, Rational)]>);

/// Which function of a frequency.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(crate) enum Wave {
    Cos,
    Sin,
}

/// A Fourier series with rational coefficients: per frequency (normalized so that its
/// first non-constant coefficient is positive), the coefficients of `cos f` and `sin f`.
/// The zero frequency carries the constant in its cosine coefficient.
#[derive(Clone, Debug, Default)]
pub(crate) struct Series {
    terms: Vec<(Freq, Rational, Rational)>,
    index: HashMap<Freq, usize, FxBuild>,
}

impl Series {
    fn constant(c: Rational) -> Series {
        let mut s = Series::default();
        s.push(Freq(Box::new([])), c, Rational::zero());
        s
    }

    fn push(&mut self, f: Freq, c: Rational, s: Rational) {
        match self.index.get(&f) {
            Some(&k) => {
                let t = &mut self.terms[k];
                t.1 = &t.1 + &c;
                t.2 = &t.2 + &s;
            }
            None => {
                self.index.insert(f.clone(), self.terms.len());
                self.terms.push((f, c, s));
            }
        }
    }
}

impl Exprs {
    /// The frequency of a canonical trigonometric argument.
    pub(crate) fn freq_of(&mut self, arg: Id) -> Freq {
        let terms: Vec<Id> = match self.node(arg) {
            Node::Add(ts) => ts.to_vec(),
            _ => vec![arg],
        };
        let mut out: Vec<(Id, Rational)> = Vec::with_capacity(terms.len());
        for t in terms {
            match self.node(t) {
                Node::Num(r) => out.push((self.one(), r.clone())),
                _ => {
                    let (rest, c) = self.split_coefficient(t);
                    out.push((rest, c));
                }
            }
        }
        self.sort_freq(&mut out);
        Freq(out.into_boxed_slice())
    }

    /// Atoms in the order of a sum's terms, the constant (the number one) first.
    fn sort_freq(&self, atoms: &mut [(Id, Rational)]) {
        atoms.sort_by(|a, b| match (self.as_num(a.0).is_some(), self.as_num(b.0).is_some()) {
            (true, true) => std::cmp::Ordering::Equal,
            (true, false) => std::cmp::Ordering::Less,
            (false, true) => std::cmp::Ordering::Greater,
            (false, false) => self.cmp_rest(a.0, b.0),
        });
    }

    /// `f + sign·g`, in order.
    fn combine(&self, f: &Freq, g: &Freq, negate: bool) -> Freq {
        let mut out: Vec<(Id, Rational)> = Vec::with_capacity(f.0.len() + g.0.len());
        let (mut i, mut j) = (0, 0);
        let key = |ex: &Exprs, a: Id| (ex.as_num(a).is_none(), a);
        while i < f.0.len() || j < g.0.len() {
            let take = if i == f.0.len() {
                std::cmp::Ordering::Greater
            } else if j == g.0.len() {
                std::cmp::Ordering::Less
            } else {
                let (a, b) = (f.0[i].0, g.0[j].0);
                if a == b {
                    std::cmp::Ordering::Equal
                } else {
                    match (key(self, a).0, key(self, b).0) {
                        (false, true) => std::cmp::Ordering::Less,
                        (true, false) => std::cmp::Ordering::Greater,
                        _ => self.cmp_rest(a, b),
                    }
                }
            };
            match take {
                std::cmp::Ordering::Less => {
                    out.push(f.0[i].clone());
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    let (a, r) = &g.0[j];
                    out.push((*a, if negate { -r } else { r.clone() }));
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    let r = if negate { &f.0[i].1 - &g.0[j].1 } else { &f.0[i].1 + &g.0[j].1 };
                    if !r.is_zero() {
                        out.push((f.0[i].0, r));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        Freq(out.into_boxed_slice())
    }

    /// `f` with its first non-constant coefficient positive, and whether it was negated
    /// (`cos(−f) = cos f`, `sin(−f) = −sin f`). A constant alone is made positive.
    fn normalized(&self, f: Freq) -> (Freq, bool) {
        let lead = f.0.iter().find(|(a, _)| self.as_num(*a).is_none()).or(f.0.first());
        match lead {
            Some((_, r)) if r.is_negative() => {
                let neg: Vec<(Id, Rational)> = f.0.iter().map(|(a, r)| (*a, -r)).collect();
                (Freq(neg.into_boxed_slice()), true)
            }
            _ => (f, false),
        }
    }

    /// The argument `Σ rₖ aₖ` as an expression.
    fn freq_node(&mut self, f: &Freq) -> Id {
        let terms: Vec<Id> =
            f.0.iter()
                .map(|(a, r)| {
                    let c = self.num(r.clone());
                    if self.as_num(*a).is_some() { c } else { self.mul2(c, *a) }
                })
                .collect();
        self.add(&terms)
    }

    /// The direction and multiple of a normalized frequency: `f = j·g` with `g`'s
    /// coefficients coprime integers (the first non-constant positive) and `j > 0`.
    fn ray(&self, f: &Freq) -> (Freq, Rational) {
        let mut j: Option<Rational> = None;
        for (_, r) in f.0.iter() {
            let r = r.abs();
            j = Some(match j {
                None => r,
                Some(g) => g.gcd(&r),
            });
        }
        let j = j.unwrap_or_else(Rational::one);
        let g: Vec<(Id, Rational)> = f.0.iter().map(|(a, r)| (*a, r / &j)).collect();
        (Freq(g.into_boxed_slice()), j)
    }

    /// The Fourier series of `cos f` or `sin f` for a canonical argument `arg`.
    fn wave_series(&mut self, wave: Wave, arg: Id) -> Series {
        let f = self.freq_of(arg);
        let (f, negated) = self.normalized(f);
        let mut s = Series::default();
        if f.0.is_empty() {
            return Series::constant(if wave == Wave::Cos {
                Rational::one()
            } else {
                Rational::zero()
            });
        }
        match wave {
            Wave::Cos => s.push(f, Rational::one(), Rational::zero()),
            Wave::Sin => s.push(f, Rational::zero(), Rational::int(if negated { -1 } else { 1 })),
        }
        s
    }

    /// The product of two series, by the product-to-sum rules.
    fn series_product(&self, a: &Series, b: &Series) -> Series {
        let half = Rational::frac(1, 2).expect("nonzero");
        let mut out = Series::default();
        for (f, fc, fs) in &a.terms {
            for (g, gc, gs) in &b.terms {
                if f.0.is_empty() || g.0.is_empty() {
                    // A constant times a wave.
                    let (k, (h, hc, hs)) =
                        if f.0.is_empty() { (fc, (g, gc, gs)) } else { (gc, (f, fc, fs)) };
                    out.push(h.clone(), k * hc, k * hs);
                    continue;
                }
                // cos f cos g = ½[cos(f−g) + cos(f+g)]    sin f sin g = ½[cos(f−g) − cos(f+g)]
                // sin f cos g = ½[sin(f+g) + sin(f−g)]    cos f sin g = ½[sin(f+g) − sin(f−g)]
                let cc = &(fc * gc) * &half;
                let ss = &(fs * gs) * &half;
                let sc = &(fs * gc) * &half;
                let cs = &(fc * gs) * &half;
                for (h, sign) in [(self.combine(f, g, true), -1i64), (self.combine(f, g, false), 1)]
                {
                    let (h, negated) = self.normalized(h);
                    // cos(h) coefficient and sin(h) coefficient for f − g (sign −1) or f + g.
                    let (c, mut s) =
                        if sign < 0 { (&cc + &ss, &sc - &cs) } else { (&cc - &ss, &sc + &cs) };
                    if negated {
                        s = -&s;
                    }
                    if h.0.is_empty() {
                        out.push(h, c, Rational::zero());
                    } else {
                        out.push(h, c, s);
                    }
                }
            }
        }
        out.terms.retain(|t| !(t.1.is_zero() && t.2.is_zero()));
        out.index = out.terms.iter().enumerate().map(|(k, t)| (t.0.clone(), k)).collect();
        out
    }

    /// Whether a factor of a canonical monomial is a sine or cosine to a positive integer
    /// power, and which: `(wave, argument, power)`.
    pub(crate) fn trig_factor(&self, f: Id) -> Option<(Wave, Id, u32)> {
        let (base, k) = match *self.node(f) {
            Node::Pow(b, k) => (b, self.as_num(k)?.to_i64()?),
            _ => (f, 1),
        };
        let k = u32::try_from(k).ok().filter(|&k| (1..=MAX_POWER).contains(&k))?;
        match *self.node(base) {
            Node::Call(Func::Cos, a) => Some((Wave::Cos, a, k)),
            Node::Call(Func::Sin, a) => Some((Wave::Sin, a, k)),
            _ => None,
        }
    }

    /// Whether the trigonometric factors of a monomial are in canonical form already: all
    /// along one direction `g` as `sin g` (power at most 1) and powers of `cos g`, or a
    /// single harmonic that stays whole.
    pub(crate) fn trig_settled(&mut self, factors: &[(Wave, Id, u32)]) -> bool {
        match factors {
            [] => true,
            [(_, a, k)] if !self.chebyshev(*a) => *k == 1,
            _ => {
                let first = factors[0].1;
                factors.iter().all(|&(w, a, k)| a == first && (w == Wave::Cos || k == 1))
                    && self.chebyshev(first)
                    && factors.len() <= 2
            }
        }
    }

    /// Whether `arg` is a direction `g` of the canonical form (the `g` of `cos g`): its
    /// frequency is its own direction, normalized.
    fn chebyshev(&mut self, arg: Id) -> bool {
        let f = self.freq_of(arg);
        let (f, negated) = self.normalized(f);
        if negated {
            return false;
        }
        let (_, j) = self.ray(&f);
        j.is_one()
    }

    /// The canonical form of a product of sines and cosines to positive powers: a sum of
    /// `(coefficient, monomial in cos g and sin g or a whole harmonic)`; `None` when the
    /// product has more than [`MAX_HARMONICS`] harmonics.
    pub(crate) fn trig_canonical(
        &mut self,
        factors: &[(Wave, Id, u32)],
    ) -> Option<Vec<(Rational, Id)>> {
        let mut series = Series::constant(Rational::one());
        for &(wave, a, k) in factors {
            let s = self.wave_series(wave, a);
            for _ in 0..k {
                // Each factor at most doubles the harmonics.
                if 2 * series.terms.len() > MAX_HARMONICS || !self.spend(series.terms.len()) {
                    return None;
                }
                series = self.series_product(&series, &s);
            }
        }
        Some(self.series_form(&series))
    }

    /// A series written in the canonical form (see the module's docs).
    fn series_form(&mut self, series: &Series) -> Vec<(Rational, Id)> {
        let mut out: Vec<(Rational, Id)> = Vec::new();
        for (f, c, s) in &series.terms {
            if f.0.is_empty() {
                out.push((c.clone(), self.one()));
                continue;
            }
            let (g, j) = self.ray(f);
            let multiple = j.to_i64().filter(|&j| (1..=MAX_MULTIPLE).contains(&j));
            match multiple {
                Some(j) => {
                    let arg = self.freq_node(&g);
                    let cg = self.cos(arg);
                    let sg = self.sin(arg);
                    if !c.is_zero() {
                        for (k, t) in chebyshev_t(j).into_iter().enumerate() {
                            if t != 0 {
                                let m = self.powi(cg, k as i64);
                                out.push((c * &Rational::int(t), m));
                            }
                        }
                    }
                    if !s.is_zero() {
                        for (k, u) in chebyshev_u(j - 1).into_iter().enumerate() {
                            if u != 0 {
                                let ck = self.powi(cg, k as i64);
                                let m = self.mul2(sg, ck);
                                out.push((s * &Rational::int(u), m));
                            }
                        }
                    }
                }
                None => {
                    let arg = self.freq_node(f);
                    if !c.is_zero() {
                        out.push((c.clone(), self.cos(arg)));
                    }
                    if !s.is_zero() {
                        out.push((s.clone(), self.sin(arg)));
                    }
                }
            }
        }
        out
    }
}

/// The coefficients of the Chebyshev polynomial `T_j` (`cos jg = T_j(cos g)`), lowest first.
fn chebyshev_t(j: i64) -> Vec<i64> {
    let (mut a, mut b) = (vec![1i64], vec![0i64, 1]);
    if j == 0 {
        return a;
    }
    for _ in 1..j {
        // T_{n+1} = 2x T_n − T_{n−1}
        let mut c = vec![0i64; b.len() + 1];
        for (k, &v) in b.iter().enumerate() {
            c[k + 1] += 2 * v;
        }
        for (k, &v) in a.iter().enumerate() {
            c[k] -= v;
        }
        a = b;
        b = c;
    }
    b
}

/// The coefficients of the Chebyshev polynomial `U_j` (`sin (j+1)g = sin g U_j(cos g)`).
fn chebyshev_u(j: i64) -> Vec<i64> {
    let (mut a, mut b) = (vec![1i64], vec![0i64, 2]);
    if j == 0 {
        return a;
    }
    for _ in 1..j {
        // U_{n+1} = 2x U_n − U_{n−1}
        let mut c = vec![0i64; b.len() + 1];
        for (k, &v) in b.iter().enumerate() {
            c[k + 1] += 2 * v;
        }
        for (k, &v) in a.iter().enumerate() {
            c[k] -= v;
        }
        a = b;
        b = c;
    }
    b
}

#[cfg(test)]
mod tests {
    use super::{chebyshev_t, chebyshev_u};

    #[test]
    fn chebyshev_polynomials() {
        assert_eq!(chebyshev_t(2), [-1, 0, 2]);
        assert_eq!(chebyshev_t(3), [0, -3, 0, 4]);
        assert_eq!(chebyshev_u(1), [0, 2]);
        assert_eq!(chebyshev_u(2), [-1, 0, 4]);
        // The largest multiple written out fits an i64.
        assert!(chebyshev_t(super::MAX_MULTIPLE).iter().all(|c| c.abs() < 1 << 62));
    }
}
