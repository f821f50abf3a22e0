//! Controllability: the rank of `[B, AB, …, Aⁿ⁻¹B]`, and which modes are not reached.

use std::fmt;

use nalgebra::{Complex, DMatrix, SVD};

/// The result of the controllability test of `(A, B)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Controllability {
    /// The numerical rank of the controllability matrix.
    pub rank: usize,
    /// The number of states; controllable when `rank == n`.
    pub n: usize,
    /// The singular values of the controllability matrix, largest first.
    pub singular_values: Vec<f64>,
    /// Singular values at or below this count as zero: `max(n, n·m) · ε · σ_max`.
    pub tolerance: f64,
    /// The eigenvalues `λ` of `A` for which `[A − λI, B]` loses rank (the
    /// Popov–Belevitch–Hautus test), computed only when the rank is deficient.
    pub uncontrollable_modes: Vec<Complex<f64>>,
}

impl Controllability {
    /// Whether every state can be steered: full rank.
    pub fn is_controllable(&self) -> bool {
        self.rank == self.n
    }
}

impl fmt::Display for Controllability {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let smallest = self.singular_values.last().copied().unwrap_or(0.0);
        let largest = self.singular_values.first().copied().unwrap_or(0.0);
        if self.is_controllable() {
            write!(
                f,
                "controllable: the controllability matrix [B, AB, …, A^{}B] has rank {} of {} \
                 (singular values {largest:.3e} to {smallest:.3e})",
                self.n.saturating_sub(1),
                self.rank,
                self.n
            )
        } else {
            write!(
                f,
                "not controllable: the controllability matrix [B, AB, …, A^{}B] has rank {} of {} \
                 (singular values below {:.3e} count as zero)",
                self.n.saturating_sub(1),
                self.rank,
                self.n,
                self.tolerance
            )?;
            if !self.uncontrollable_modes.is_empty() {
                let modes: Vec<String> =
                    self.uncontrollable_modes.iter().map(|p| complex_text(*p)).collect();
                write!(f, "; the input does not reach the modes λ = {}", modes.join(", "))?;
            }
            Ok(())
        }
    }
}

/// `a ± bi` style text of a complex number (`-1.5`, `0.3+2i`).
pub(crate) fn complex_text(p: Complex<f64>) -> String {
    if p.im.abs() <= 1e-12 * p.re.abs().max(1.0) {
        format!("{:.6}", p.re)
    } else {
        format!("{:.6}{:+.6}i", p.re, p.im)
    }
}

/// `[B, AB, A²B, …, Aⁿ⁻¹B]`, `n × n·m`.
pub fn controllability_matrix(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, m) = (a.nrows(), b.ncols());
    let mut c = DMatrix::zeros(n, n * m);
    let mut block = b.clone();
    for k in 0..n {
        c.view_mut((0, k * m), (n, m)).copy_from(&block);
        block = a * &block;
    }
    c
}

/// The controllability test of `(A, B)`: the numerical rank of the controllability matrix
/// from its singular values, with tolerance `max(n, n·m) · ε · σ_max` (as MATLAB's `rank`);
/// when deficient, the modes the input does not reach by the PBH test.
pub fn controllability(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Controllability {
    let (n, m) = (a.nrows(), b.ncols());
    if n == 0 {
        return Controllability {
            rank: 0,
            n,
            singular_values: Vec::new(),
            tolerance: 0.0,
            uncontrollable_modes: Vec::new(),
        };
    }
    let c = controllability_matrix(a, b);
    let mut sv: Vec<f64> = if m == 0 || c.iter().any(|v| !v.is_finite()) {
        vec![0.0; n.min(n * m).max(1)]
    } else {
        match SVD::try_new(c, false, false, f64::EPSILON, 10_000) {
            Some(svd) => svd.singular_values.iter().copied().collect(),
            None => vec![0.0; n.min(n * m)],
        }
    };
    sv.sort_by(|x, y| y.total_cmp(x));
    let largest = sv.first().copied().unwrap_or(0.0);
    let tolerance = (n.max(n * m) as f64) * f64::EPSILON * largest;
    let rank = if largest == 0.0 { 0 } else { sv.iter().filter(|&&s| s > tolerance).count() };
    let uncontrollable_modes = if rank < n { pbh_modes(a, b) } else { Vec::new() };
    Controllability { rank, n, singular_values: sv, tolerance, uncontrollable_modes }
}

/// The eigenvalues `λ` of `A` for which the smallest singular value of `[A − λI, B]` is
/// below `√ε · ‖[A, B]‖` (looser than the rank test: the computed `λ` carries its own
/// rounding error).
fn pbh_modes(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let (n, m) = (a.nrows(), b.ncols());
    let scale = a.norm().max(b.norm()).max(f64::MIN_POSITIVE);
    let tol = f64::EPSILON.sqrt() * scale;
    let mut modes = Vec::new();
    for lambda in crate::eigenvalues(a) {
        if !lambda.re.is_finite() {
            continue;
        }
        let pencil = DMatrix::<Complex<f64>>::from_fn(n, n + m, |i, j| {
            if j < n {
                let d = if i == j { lambda } else { Complex::new(0.0, 0.0) };
                Complex::new(a[(i, j)], 0.0) - d
            } else {
                Complex::new(b[(i, j - n)], 0.0)
            }
        });
        let smallest = SVD::try_new(pencil, false, false, f64::EPSILON, 10_000)
            .map(|s| s.singular_values.iter().copied().fold(f64::INFINITY, f64::min))
            .unwrap_or(0.0);
        // n rows: n singular values, the smallest decides.
        if smallest <= tol && !modes.iter().any(|p: &Complex<f64>| (p - lambda).norm() <= tol) {
            modes.push(lambda);
        }
    }
    modes
}
