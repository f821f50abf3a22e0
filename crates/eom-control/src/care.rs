//! The continuous algebraic Riccati equation and the LQR gain.
//!
//! `AᵀP + PA − PGP + Q = 0` with `G = BR⁻¹Bᵀ`. Its stabilizing solution spans the stable
//! invariant subspace of the Hamiltonian `H = [A, −G; −Q, −Aᵀ]` as `[I; P]`. The matrix
//! sign function `W = sign(H)` maps that subspace to its negative, so `(W + I)[I; P] = 0`:
//!
//! ```text
//! [W₁₂; W₂₂ + I] P = −[W₁₁ + I; W₂₁]
//! ```
//!
//! an overdetermined but consistent system, solved in the least-squares sense. `sign(H)` is
//! the limit of Newton's iteration `Z ← (cZ + (cZ)⁻¹)/2` from `Z = H`, with the determinant
//! scaling `c = |det Z|^(−1/2n)` (Byers) while far from convergence; it needs only LU
//! factorizations. The residual is then checked, and improved by Newton–Kleinman steps
//! `(A − GP)ᵀX + X(A − GP) = −Ric(P)` when it is not already at rounding level.

use nalgebra::{Complex, DMatrix, SVD};

use crate::ControlError;

/// The largest accepted relative residual `‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F / ‖Q‖_F`.
pub const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// Newton–Kleinman refinement is tried when the residual is above this.
const REFINE_ABOVE: f64 = 1e-13;

/// At most this many Newton–Kleinman steps.
const MAX_NEWTON_STEPS: usize = 4;

/// Newton's sign iteration is given up after this many steps.
const MAX_SIGN_ITERATIONS: usize = 100;

/// The stabilizing solution of the Riccati equation.
#[derive(Debug, Clone, PartialEq)]
pub struct Care {
    /// `P`, symmetric positive semidefinite, `n × n`.
    pub p: DMatrix<f64>,
    /// The relative residual `‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F / ‖Q‖_F` (see
    /// [`riccati_residual`]).
    pub residual: f64,
    /// Newton steps of the sign iteration.
    pub sign_iterations: usize,
    /// Newton–Kleinman refinement steps that lowered the residual (and were kept).
    pub newton_steps: usize,
}

/// A linear-quadratic regulator: `u = −K x` minimizes `∫ xᵀQx + uᵀRu dt`.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// The gain `K = R⁻¹BᵀP`, `m × n`.
    pub k: DMatrix<f64>,
    /// The Riccati solution `P`.
    pub p: DMatrix<f64>,
    /// The closed-loop poles, the eigenvalues of `A − BK`, slowest first.
    pub poles: Vec<Complex<f64>>,
    /// The relative residual of the Riccati equation.
    pub residual: f64,
    /// Newton steps of the sign iteration.
    pub sign_iterations: usize,
    /// Newton–Kleinman refinement steps taken.
    pub newton_steps: usize,
}

/// Shapes, finiteness, `Q = Qᵀ ⪰ 0`, `R = Rᵀ ≻ 0`; returns `R⁻¹`.
fn check(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, ControlError> {
    let (n, m) = (a.nrows(), b.ncols());
    let dim = |what: String| Err(ControlError::Dimension(what));
    if n == 0 || a.ncols() != n {
        return dim(format!("A must be square and not empty, not {}×{}", n, a.ncols()));
    }
    if b.nrows() != n || m == 0 {
        return dim(format!("B must be {n}×m with m ≥ 1, not {}×{m}", b.nrows()));
    }
    if q.shape() != (n, n) {
        return dim(format!("Q must be {n}×{n}, not {}×{}", q.nrows(), q.ncols()));
    }
    if r.shape() != (m, m) {
        return dim(format!("R must be {m}×{m}, not {}×{}", r.nrows(), r.ncols()));
    }
    if [a, b, q, r].iter().any(|x| x.iter().any(|v| !v.is_finite())) {
        return Err(ControlError::InvalidArgument(
            "A, B, Q and R must have finite entries".to_owned(),
        ));
    }
    let symmetric = |x: &DMatrix<f64>| (x - x.transpose()).norm() <= 1e-12 * x.norm();
    if !symmetric(q) {
        return Err(ControlError::InvalidArgument("Q must be symmetric".to_owned()));
    }
    let q_min = q.clone().symmetric_eigenvalues().min();
    if q_min < -1e-12 * q.norm() {
        return Err(ControlError::InvalidArgument(format!(
            "Q must be positive semidefinite (its smallest eigenvalue is {q_min:.3e})"
        )));
    }
    if !symmetric(r) {
        return Err(ControlError::InvalidArgument("R must be symmetric".to_owned()));
    }
    let chol = r
        .clone()
        .cholesky()
        .ok_or_else(|| ControlError::InvalidArgument("R must be positive definite".to_owned()))?;
    Ok(chol.inverse())
}

/// `AᵀP + PA − PGP + Q`.
fn residual_matrix(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> DMatrix<f64> {
    a.transpose() * p + p * a - p * g * p + q
}

/// The residual relative to `‖Q‖_F`; for `Q = 0`, relative to the largest of the other
/// terms.
fn relative(
    res: &DMatrix<f64>,
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let scale = q.norm();
    let scale = if scale > 0.0 {
        scale
    } else {
        (a.transpose() * p).norm().max((p * g * p).norm()).max(f64::MIN_POSITIVE)
    };
    res.norm() / scale
}

/// The relative residual `‖AᵀP + PA − PBR⁻¹BᵀP + Q‖_F / ‖Q‖_F` of a candidate `P` (for
/// `Q = 0`, relative to `max(‖AᵀP‖, ‖PBR⁻¹BᵀP‖)`); NaN when `R` is not invertible.
pub fn riccati_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let Some(rinv) = r.clone().try_inverse() else {
        return f64::NAN;
    };
    let g = b * rinv * b.transpose();
    relative(&residual_matrix(a, &g, q, p), a, &g, q, p)
}

fn symmetrize(p: &DMatrix<f64>) -> DMatrix<f64> {
    (p + p.transpose()) * 0.5
}

/// `sign(H)` by the scaled Newton iteration, and the number of steps.
fn sign_function(h: DMatrix<f64>) -> Result<(DMatrix<f64>, usize), ControlError> {
    let nn = h.nrows();
    let on_axis = || {
        ControlError::NoStabilizingSolution(
            "the Hamiltonian matrix has eigenvalues on the imaginary axis, so (A, B) is not \
             stabilizable or Q does not weigh a mode of A on the imaginary axis"
                .to_owned(),
        )
    };
    let mut z = h;
    let mut scaling = true;
    let mut previous = f64::INFINITY;
    for k in 1..=MAX_SIGN_ITERATIONS {
        let lu = z.clone().lu();
        let u = lu.u();
        let mut log_det = 0.0;
        for i in 0..nn {
            let d = u[(i, i)].abs();
            if d == 0.0 || !d.is_finite() {
                return Err(on_axis());
            }
            log_det += d.ln();
        }
        let inv = lu.try_inverse().ok_or_else(on_axis)?;
        let c = if scaling { (-log_det / nn as f64).exp() } else { 1.0 };
        let next = (&z * c + inv * (1.0 / c)) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if !change.is_finite() {
            return Err(on_axis());
        }
        if change < 1e-2 {
            // Near the limit scaling only slows the quadratic convergence down.
            scaling = false;
        }
        if change <= 1e-14 || (change <= 1e-9 && change >= previous) {
            return Ok((z, k));
        }
        previous = change;
    }
    Err(ControlError::NoStabilizingSolution(format!(
        "the sign iteration did not converge in {MAX_SIGN_ITERATIONS} steps (the Hamiltonian \
         has eigenvalues at or near the imaginary axis)"
    )))
}

/// The stabilizing solution `P` of `AᵀP + PA − PBR⁻¹BᵀP + Q = 0`, with `Q = Qᵀ ⪰ 0` and
/// `R = Rᵀ ≻ 0`: matrix sign function, least-squares solve for `P`, Newton–Kleinman
/// refinement when needed. Fails when no stabilizing solution exists (`(A, B)` not
/// stabilizable, or `Q` blind to a mode on the imaginary axis) and when the residual stays
/// above [`RESIDUAL_TOLERANCE`].
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Care, ControlError> {
    let rinv = check(a, b, q, r)?;
    let n = a.nrows();
    let g = symmetrize(&(b * &rinv * b.transpose()));
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&-&g);
    h.view_mut((n, 0), (n, n)).copy_from(&-q);
    h.view_mut((n, n), (n, n)).copy_from(&-a.transpose());
    let (w, sign_iterations) = sign_function(h)?;

    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&-(w.view((0, 0), (n, n)) + &eye));
    rhs.view_mut((n, 0), (n, n)).copy_from(&-w.view((n, 0), (n, n)));
    let svd = SVD::try_new(lhs, true, true, f64::EPSILON, 10_000).ok_or_else(|| {
        ControlError::NoStabilizingSolution("the SVD of the sign function failed".to_owned())
    })?;
    let largest = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let smallest = svd.singular_values.iter().copied().fold(f64::INFINITY, f64::min);
    if smallest <= 2.0 * n as f64 * f64::EPSILON * largest {
        return Err(ControlError::NoStabilizingSolution(
            "the stable invariant subspace of the Hamiltonian is not of the form [I; P]".to_owned(),
        ));
    }
    let p = svd
        .solve(&rhs, 0.0)
        .map_err(|e| ControlError::NoStabilizingSolution(format!("solving for P: {e}")))?;
    let mut p = symmetrize(&p);
    let mut residual = relative(&residual_matrix(a, &g, q, &p), a, &g, q, &p);

    let mut newton_steps = 0;
    for _ in 0..MAX_NEWTON_STEPS {
        if residual <= REFINE_ABOVE {
            break;
        }
        let res = residual_matrix(a, &g, q, &p);
        let closed = a - &g * &p;
        let Some(x) = crate::lyapunov(&closed, &-res) else { break };
        let candidate = symmetrize(&(&p + x));
        let r_candidate = relative(&residual_matrix(a, &g, q, &candidate), a, &g, q, &candidate);
        if r_candidate < residual || residual.is_nan() {
            p = candidate;
            residual = r_candidate;
            newton_steps += 1;
        } else {
            break;
        }
    }
    if residual.is_nan() || residual > RESIDUAL_TOLERANCE {
        return Err(ControlError::Inaccurate { residual, tolerance: RESIDUAL_TOLERANCE });
    }
    let poles = crate::eigenvalues(&(a - &g * &p));
    if let Some(bad) = poles.iter().find(|s| s.re.is_nan() || s.re >= 0.0) {
        return Err(ControlError::NoStabilizingSolution(format!(
            "the closed loop A − BR⁻¹BᵀP has the pole {} outside the open left half-plane",
            crate::ctrb::complex_text(*bad)
        )));
    }
    Ok(Care { p, residual, sign_iterations, newton_steps })
}

/// The LQR design for `ẋ = Ax + Bu` with weights `Q = Qᵀ ⪰ 0` (`n × n`) and `R = Rᵀ ≻ 0`
/// (`m × m`): `K = R⁻¹BᵀP` from [`care`], and the closed-loop poles, the eigenvalues of
/// `A − BK`.
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, ControlError> {
    let care = care(a, b, q, r)?;
    let rinv =
        r.clone().cholesky().map(|c| c.inverse()).ok_or_else(|| {
            ControlError::InvalidArgument("R must be positive definite".to_owned())
        })?;
    let k = rinv * b.transpose() * &care.p;
    let poles = crate::eigenvalues(&(a - b * &k));
    Ok(Lqr {
        k,
        p: care.p,
        poles,
        residual: care.residual,
        sign_iterations: care.sign_iterations,
        newton_steps: care.newton_steps,
    })
}
