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
//!
//! Frequencies and the coefficients of series are small fractions of machine integers
//! ([`Q`]); a product whose arithmetic would overflow them stays a product (of factors in
//! form), like one with more than [`MAX_HARMONICS`] harmonics.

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
/// no longer unique, and equality is decided by the randomized identity test.
pub(crate) const MAX_HARMONICS: usize = 512;

/// A fraction `n/d` of machine integers, `d > 0`, in lowest terms.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(crate) struct Q {
    n: i64,
    d: i64,
}

impl Q {
    const ZERO: Q = Q { n: 0, d: 1 };
    const ONE: Q = Q { n: 1, d: 1 };

    fn new(n: i128, d: i128) -> Option<Q> {
        // Nearly always both fit machine integers: reduced there, without 128-bit division.
        if let (Ok(n), Ok(d)) = (i64::try_from(n), i64::try_from(d))
            && n != i64::MIN
            && d != i64::MIN
        {
            if d == 1 {
                return Some(Q { n, d });
            }
            let g = crate::number::gcd_u64(n.unsigned_abs(), d.unsigned_abs()).max(1) as i64;
            let (n, d) = if d < 0 { (-n / g, -d / g) } else { (n / g, d / g) };
            return Some(Q { n, d });
        }
        let g = gcd(n.unsigned_abs(), d.unsigned_abs()).max(1) as i128;
        let (n, d) = if d < 0 { (-n / g, -d / g) } else { (n / g, d / g) };
        Some(Q { n: i64::try_from(n).ok()?, d: i64::try_from(d).ok()? })
    }
    fn from_rational(r: &Rational) -> Option<Q> {
        Some(Q { n: r.numer().try_into().ok()?, d: r.denom().try_into().ok()? })
    }
    fn rational(self) -> Rational {
        Rational::frac(self.n, self.d).expect("a positive denominator")
    }
    fn int(n: i64) -> Q {
        Q { n, d: 1 }
    }
    fn is_zero(self) -> bool {
        self.n == 0
    }
    fn is_negative(self) -> bool {
        self.n < 0
    }
    fn neg(self) -> Q {
        Q { n: -self.n, d: self.d }
    }
    fn add(self, o: Q) -> Option<Q> {
        let (a, b, c, d) =
            (i128::from(self.n), i128::from(self.d), i128::from(o.n), i128::from(o.d));
        Q::new(a * d + c * b, b * d)
    }
    fn sub(self, o: Q) -> Option<Q> {
        self.add(o.neg())
    }
    fn mul(self, o: Q) -> Option<Q> {
        Q::new(i128::from(self.n) * i128::from(o.n), i128::from(self.d) * i128::from(o.d))
    }
    fn div(self, o: Q) -> Option<Q> {
        Q::new(i128::from(self.n) * i128::from(o.d), i128::from(self.d) * i128::from(o.n))
    }
    /// The largest `g > 0` with `self/g` and `o/g` integers.
    fn gcd(self, o: Q) -> Option<Q> {
        let n = gcd(self.n.unsigned_abs().into(), o.n.unsigned_abs().into());
        let d = lcm(self.d.unsigned_abs().into(), o.d.unsigned_abs().into())?;
        Q::new(i128::try_from(n).ok()?, i128::try_from(d).ok()?)
    }
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

fn lcm(a: u128, b: u128) -> Option<u128> {
    (a / gcd(a, b).max(1)).checked_mul(b)
}

/// A frequency `Σ rₖ aₖ`: atoms (the number one for a constant part) with nonzero
/// coefficients, the constant first and then in the order of the terms of a sum (see
/// `Exprs::cmp_rest`).
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(crate) struct Freq(pub(crate) FreqTerms);

/// A frequency's atoms and coefficients, on the stack for the few of an angle sum.
pub(crate) type FreqTerms = smallvec::SmallVec<[(Id, Q); 4]>;

impl Freq {
    /// The atoms and their coefficients as rationals.
    pub(crate) fn terms(&self) -> impl Iterator<Item = (Id, Rational)> + '_ {
        self.0.iter().map(|&(a, q)| (a, q.rational()))
    }
}

/// Which function of a frequency.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(crate) enum Wave {
    Cos,
    Sin,
}

/// A Fourier series: per frequency (normalized so that its first non-constant
/// coefficient is positive), the coefficients of `cos f` and `sin f`. The zero frequency
/// carries the constant in its cosine coefficient.
#[derive(Clone, Debug, Default)]
struct Series {
    terms: Vec<(Freq, Q, Q)>,
    /// Where each frequency is in `terms`, once there are more than [`Series::SCAN`] of
    /// them (a few are found faster by looking at each).
    index: HashMap<Freq, usize, FxBuild>,
}

impl Series {
    fn constant(c: Q) -> Series {
        let mut s = Series::default();
        s.push(Freq(FreqTerms::new()), c, Q::ZERO);
        s
    }

    /// The number of terms up to which a frequency is looked up by a scan.
    const SCAN: usize = 16;

    fn find(&self, f: &Freq) -> Option<usize> {
        if self.terms.len() <= Series::SCAN {
            self.terms.iter().position(|t| &t.0 == f)
        } else {
            self.index.get(f).copied()
        }
    }

    fn push(&mut self, f: Freq, c: Q, s: Q) -> Option<()> {
        match self.find(&f) {
            Some(k) => {
                let t = &mut self.terms[k];
                t.1 = t.1.add(c)?;
                t.2 = t.2.add(s)?;
            }
            None => {
                if self.terms.len() == Series::SCAN {
                    // Past the scan: index every term so far.
                    self.index =
                        self.terms.iter().enumerate().map(|(k, t)| (t.0.clone(), k)).collect();
                }
                if self.terms.len() >= Series::SCAN {
                    self.index.insert(f.clone(), self.terms.len());
                }
                self.terms.push((f, c, s));
            }
        }
        Some(())
    }
}

/// What the canonical form keeps per trigonometric argument and direction.
#[derive(Default, Debug, Clone)]
pub(crate) struct HarmonicCache {
    /// The frequency of each argument.
    freq: HashMap<Id, Option<Freq>, FxBuild>,
    /// The argument node of each frequency.
    node: HashMap<Freq, Id, FxBuild>,
}

impl Exprs {
    /// The frequency of a canonical trigonometric argument (`None` when a coefficient does
    /// not fit a machine fraction).
    pub(crate) fn freq_of(&mut self, arg: Id) -> Option<Freq> {
        if let Some(f) = self.canon_cache.harmonic.freq.get(&arg) {
            return f.clone();
        }
        let terms: Vec<Id> = match self.node(arg) {
            Node::Add(ts) => ts.to_vec(),
            _ => vec![arg],
        };
        let mut out: FreqTerms = FreqTerms::with_capacity(terms.len());
        let mut fits = true;
        for t in terms {
            let (atom, c) = match self.node(t) {
                Node::Num(r) => (self.one(), r.clone()),
                _ => self.split_coefficient(t),
            };
            match Q::from_rational(&c) {
                Some(q) => out.push((atom, q)),
                None => fits = false,
            }
        }
        let f = fits.then(|| {
            self.sort_freq(&mut out);
            Freq(out)
        });
        self.canon_cache.harmonic.freq.insert(arg, f.clone());
        f
    }

    /// Atoms in the order of a sum's terms, the constant (the number one) first.
    fn sort_freq(&self, atoms: &mut [(Id, Q)]) {
        atoms.sort_by(|a, b| self.cmp_atoms(a.0, b.0));
    }

    fn cmp_atoms(&self, a: Id, b: Id) -> std::cmp::Ordering {
        use std::cmp::Ordering;
        if a == b {
            return Ordering::Equal;
        }
        match (self.as_num(a).is_some(), self.as_num(b).is_some()) {
            (true, true) => Ordering::Equal,
            (true, false) => Ordering::Less,
            (false, true) => Ordering::Greater,
            (false, false) => self.cmp_rest(a, b),
        }
    }

    /// `f ± g`, in order; `None` on overflow.
    fn combine(&self, f: &Freq, g: &Freq, negate: bool) -> Option<Freq> {
        use std::cmp::Ordering;
        let mut out: FreqTerms = FreqTerms::with_capacity(f.0.len() + g.0.len());
        let (mut i, mut j) = (0, 0);
        while i < f.0.len() || j < g.0.len() {
            let take = if i == f.0.len() {
                Ordering::Greater
            } else if j == g.0.len() {
                Ordering::Less
            } else {
                self.cmp_atoms(f.0[i].0, g.0[j].0)
            };
            match take {
                Ordering::Less => {
                    out.push(f.0[i]);
                    i += 1;
                }
                Ordering::Greater => {
                    let (a, r) = g.0[j];
                    out.push((a, if negate { r.neg() } else { r }));
                    j += 1;
                }
                Ordering::Equal => {
                    let (a, r) = f.0[i];
                    let s = g.0[j].1;
                    let r = if negate { r.sub(s)? } else { r.add(s)? };
                    if !r.is_zero() {
                        out.push((a, r));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        Some(Freq(out))
    }

    /// `f` with its first non-constant coefficient positive, and whether it was negated
    /// (`cos(−f) = cos f`, `sin(−f) = −sin f`). A constant alone is made positive.
    fn normalized(&self, f: Freq) -> (Freq, bool) {
        let lead = f.0.iter().find(|(a, _)| self.as_num(*a).is_none()).or(f.0.first());
        match lead {
            Some((_, r)) if r.is_negative() => {
                let neg: FreqTerms = f.0.iter().map(|&(a, r)| (a, r.neg())).collect();
                (Freq(neg), true)
            }
            _ => (f, false),
        }
    }

    /// The argument `Σ rₖ aₖ` as an expression (memoized).
    fn freq_node(&mut self, f: &Freq) -> Id {
        if let Some(&id) = self.canon_cache.harmonic.node.get(f) {
            return id;
        }
        let terms: Vec<Id> =
            f.0.iter()
                .map(|&(a, r)| {
                    let c = self.num(r.rational());
                    if self.as_num(a).is_some() { c } else { self.mul2(c, a) }
                })
                .collect();
        let id = self.add(&terms);
        self.canon_cache.harmonic.node.insert(f.clone(), id);
        id
    }

    /// The direction and multiple of a normalized frequency: `f = j·g` with `g`'s
    /// coefficients coprime integers (the first non-constant positive) and `j > 0`.
    fn ray(&self, f: &Freq) -> Option<(Freq, Q)> {
        let mut j: Option<Q> = None;
        for &(_, r) in f.0.iter() {
            let r = if r.is_negative() { r.neg() } else { r };
            j = Some(match j {
                None => r,
                Some(g) => g.gcd(r)?,
            });
        }
        let j = j.unwrap_or(Q::ONE);
        let g: Option<FreqTerms> = f.0.iter().map(|&(a, r)| Some((a, r.div(j)?))).collect();
        Some((Freq(g?), j))
    }

    /// The Fourier series of `cos f` or `sin f` for a canonical argument `arg`.
    fn wave_series(&mut self, wave: Wave, arg: Id) -> Option<Series> {
        let f = self.freq_of(arg)?;
        let (f, negated) = self.normalized(f);
        if f.0.is_empty() {
            return Some(Series::constant(if wave == Wave::Cos { Q::ONE } else { Q::ZERO }));
        }
        let mut s = Series::default();
        match wave {
            Wave::Cos => s.push(f, Q::ONE, Q::ZERO)?,
            Wave::Sin => s.push(f, Q::ZERO, Q::int(if negated { -1 } else { 1 }))?,
        }
        Some(s)
    }

    /// The product of two series, by the product-to-sum rules.
    fn series_product(&self, a: &Series, b: &Series) -> Option<Series> {
        let half = Q { n: 1, d: 2 };
        let mut out = Series::default();
        for (f, fc, fs) in &a.terms {
            for (g, gc, gs) in &b.terms {
                if f.0.is_empty() || g.0.is_empty() {
                    // A constant times a wave.
                    let (k, (h, hc, hs)) =
                        if f.0.is_empty() { (fc, (g, gc, gs)) } else { (gc, (f, fc, fs)) };
                    out.push(h.clone(), k.mul(*hc)?, k.mul(*hs)?)?;
                    continue;
                }
                // cos f cos g = ½[cos(f−g) + cos(f+g)]    sin f sin g = ½[cos(f−g) − cos(f+g)]
                // sin f cos g = ½[sin(f+g) + sin(f−g)]    cos f sin g = ½[sin(f+g) − sin(f−g)]
                let cc = fc.mul(*gc)?.mul(half)?;
                let ss = fs.mul(*gs)?.mul(half)?;
                let sc = fs.mul(*gc)?.mul(half)?;
                let cs = fc.mul(*gs)?.mul(half)?;
                for (h, difference) in
                    [(self.combine(f, g, true)?, true), (self.combine(f, g, false)?, false)]
                {
                    let (h, negated) = self.normalized(h);
                    let (c, s) = if difference {
                        (cc.add(ss)?, sc.sub(cs)?)
                    } else {
                        (cc.sub(ss)?, sc.add(cs)?)
                    };
                    let s = if negated { s.neg() } else { s };
                    let s = if h.0.is_empty() { Q::ZERO } else { s };
                    out.push(h, c, s)?;
                }
            }
        }
        out.terms.retain(|t| !(t.1.is_zero() && t.2.is_zero()));
        out.index = if out.terms.len() > Series::SCAN {
            out.terms.iter().enumerate().map(|(k, t)| (t.0.clone(), k)).collect()
        } else {
            HashMap::default()
        };
        Some(out)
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
                factors.len() <= 2
                    && factors.iter().all(|&(w, a, k)| a == first && (w == Wave::Cos || k == 1))
                    && self.chebyshev(first)
            }
        }
    }

    /// Whether `arg` is a direction `g` of the canonical form (the `g` of `cos g`): its
    /// frequency is its own direction, normalized.
    fn chebyshev(&mut self, arg: Id) -> bool {
        let Some(f) = self.freq_of(arg) else { return false };
        let (f, negated) = self.normalized(f);
        !negated && self.ray(&f).is_some_and(|(_, j)| j == Q::ONE)
    }

    /// The canonical form of a product of sines and cosines to positive powers: a sum of
    /// `(coefficient, monomial in cos g and sin g or a whole harmonic)`; `None` when the
    /// product has more than [`MAX_HARMONICS`] harmonics or its numbers overflow.
    pub(crate) fn trig_canonical(
        &mut self,
        factors: &[(Wave, Id, u32)],
    ) -> Option<Vec<(Rational, Id)>> {
        let mut series = Series::constant(Q::ONE);
        for &(wave, a, k) in factors {
            let s = self.wave_series(wave, a)?;
            for _ in 0..k {
                // Each factor at most doubles the harmonics.
                if 2 * series.terms.len() > MAX_HARMONICS || !self.spend(series.terms.len()) {
                    return None;
                }
                series = self.series_product(&series, &s)?;
            }
        }
        // Writing the form out interns a few nodes per harmonic: charged too.
        if !self.spend(4 * series.terms.len()) {
            return None;
        }
        self.series_form(&series)
    }

    /// A series written in the canonical form (see the module's docs).
    fn series_form(&mut self, series: &Series) -> Option<Vec<(Rational, Id)>> {
        let mut out: Vec<(Rational, Id)> = Vec::new();
        for (f, c, s) in &series.terms {
            if f.0.is_empty() {
                out.push((c.rational(), self.one()));
                continue;
            }
            let (g, j) = self.ray(f)?;
            let multiple = (j.d == 1 && (1..=MAX_MULTIPLE).contains(&j.n)).then_some(j.n);
            match multiple {
                Some(j) => {
                    let arg = self.freq_node(&g);
                    let cg = self.cos(arg);
                    let sg = self.sin(arg);
                    if !c.is_zero() {
                        for (k, t) in chebyshev_t(j).into_iter().enumerate() {
                            if t != 0 {
                                let m = self.powi(cg, k as i64);
                                out.push((c.mul(Q::int(t))?.rational(), m));
                            }
                        }
                    }
                    if !s.is_zero() {
                        for (k, u) in chebyshev_u(j - 1).into_iter().enumerate() {
                            if u != 0 {
                                let ck = self.powi(cg, k as i64);
                                let m = self.mul2(sg, ck);
                                out.push((s.mul(Q::int(u))?.rational(), m));
                            }
                        }
                    }
                }
                None => {
                    let arg = self.freq_node(f);
                    if !c.is_zero() {
                        out.push((c.rational(), self.cos(arg)));
                    }
                    if !s.is_zero() {
                        out.push((s.rational(), self.sin(arg)));
                    }
                }
            }
        }
        Some(out)
    }
}

/// The coefficients of the Chebyshev polynomial `T_j` (`cos jg = T_j(cos g)`), lowest first.
pub(crate) fn chebyshev_t(j: i64) -> Vec<i64> {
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
pub(crate) fn chebyshev_u(j: i64) -> Vec<i64> {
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
    use super::{Q, chebyshev_t, chebyshev_u};

    #[test]
    fn chebyshev_polynomials() {
        assert_eq!(chebyshev_t(2), [-1, 0, 2]);
        assert_eq!(chebyshev_t(3), [0, -3, 0, 4]);
        assert_eq!(chebyshev_u(1), [0, 2]);
        assert_eq!(chebyshev_u(2), [-1, 0, 4]);
        // The largest multiple written out fits an i64.
        assert!(chebyshev_t(super::MAX_MULTIPLE).iter().all(|c| c.abs() < 1 << 62));
    }

    #[test]
    fn small_fractions() {
        let (a, b) = (Q::new(1, 2).unwrap(), Q::new(-2, 6).unwrap());
        assert_eq!(b, Q { n: -1, d: 3 });
        assert_eq!(a.add(b), Q::new(1, 6));
        assert_eq!(a.gcd(Q::new(3, 4).unwrap()), Q::new(1, 4));
        assert_eq!(Q::int(i64::MAX).add(Q::int(1)), None);
    }
}
