//! Velocity constraints on the tape: the dependent speeds solved from `A_d u_d = b − A_i u_i`
//! and the equations reduced to the independent speeds, numerically at every call (see
//! `eom_mech::Constraints`):
//!
//! ```text
//! C = −A_d⁻¹ A_i,  β = A_d⁻¹ g,  u̇_d = C u̇_i + β,
//! (M_ii + Cᵀ M_di + M_id C + Cᵀ M_dd C) u̇_i = F_i + Cᵀ F_d − (M_id + Cᵀ M_dd) β,
//! ```
//!
//! Kane's equations with the constraint forces eliminated, `Tᵀ M T u̇_i = Tᵀ (F − M [0; β])`.
//! [`multipliers_route`] solves the same motion the other way, Lagrange's equations with
//! multipliers `[M Aᵀ; A 0] [u̇; −λ] = [F; g]`, so that the two are compared.

use eom_mech::Constraints;

/// The split of the speeds and the scratch of the reduction.
#[derive(Clone, Debug)]
pub(crate) struct Reduction {
    /// Independent speeds, indices into all speeds.
    pub(crate) independent: Vec<usize>,
    /// Dependent speeds.
    pub(crate) dependent: Vec<usize>,
}

/// The reduction's work arrays, sized once so that no call allocates.
#[derive(Clone, Debug, Default)]
pub(crate) struct Scratch {
    ad: Vec<f64>,
    rhs: Vec<f64>,
    t: Vec<f64>,
    mt: Vec<f64>,
    bias: Vec<f64>,
    pub(crate) c: Vec<f64>,
    pub(crate) beta: Vec<f64>,
}

impl Reduction {
    pub(crate) fn new(c: &Constraints, n_speeds: usize) -> Reduction {
        Reduction { independent: c.independent(n_speeds), dependent: c.dependent.clone() }
    }

    /// Work arrays for this reduction.
    pub(crate) fn scratch(&self) -> Scratch {
        let (m, ni) = (self.rows(), self.independent.len());
        let n = m + ni;
        Scratch {
            ad: vec![0.0; m * m],
            rhs: vec![0.0; m * (ni + 1)],
            t: vec![0.0; n * ni],
            mt: vec![0.0; n * ni],
            bias: vec![0.0; n],
            c: vec![0.0; m * ni],
            beta: vec![0.0; m],
        }
    }

    /// Number of constraints (and dependent speeds).
    pub(crate) fn rows(&self) -> usize {
        self.dependent.len()
    }

    /// Solves the dependent speeds into `u` (all speeds, the independent ones set) from
    /// `A` (row-major, `m × n`) and `b`; false where `A_d` is singular.
    pub(crate) fn dependent_speeds(
        &self,
        a: &[f64],
        b: &[f64],
        u: &mut [f64],
        w: &mut Scratch,
    ) -> bool {
        let (m, n) = (self.rows(), u.len());
        let (ad, rhs) = (&mut w.ad, &mut w.rhs[..m]);
        for r in 0..m {
            for (j, &k) in self.dependent.iter().enumerate() {
                ad[r * m + j] = a[r * n + k];
            }
            rhs[r] = b[r] - self.independent.iter().map(|&k| a[r * n + k] * u[k]).sum::<f64>();
        }
        if !lu_solve(ad, rhs, m, 1) {
            return false;
        }
        for (j, &k) in self.dependent.iter().enumerate() {
            u[k] = rhs[j];
        }
        true
    }

    /// `M̃ u̇_i = F̃` (the reduced matrix into `mt`, `ni × ni`, and `ft`) from `M`, `F`, `A`
    /// and `g` at the state; `C` and `β` into the scratch. False where `A_d` is singular.
    pub(crate) fn reduce(
        &self,
        (mass, forcing): (&[f64], &[f64]),
        (a, g): (&[f64], &[f64]),
        (mt, ft): (&mut [f64], &mut [f64]),
        w: &mut Scratch,
    ) -> bool {
        let (m, ni) = (self.rows(), self.independent.len());
        let n = m + ni;
        // A_d [C β] = [−A_i g]
        let Scratch { ad, rhs, t: tcol, mt: mtc, bias: mb, c, beta } = w;
        for r in 0..m {
            for (j, &k) in self.dependent.iter().enumerate() {
                ad[r * m + j] = a[r * n + k];
            }
            for (j, &k) in self.independent.iter().enumerate() {
                rhs[r * (ni + 1) + j] = -a[r * n + k];
            }
            rhs[r * (ni + 1) + ni] = g[r];
        }
        if !lu_solve(ad, rhs, m, ni + 1) {
            return false;
        }
        for r in 0..m {
            c[r * ni..(r + 1) * ni].copy_from_slice(&rhs[r * (ni + 1)..r * (ni + 1) + ni]);
            beta[r] = rhs[r * (ni + 1) + ni];
        }
        // T, column j: e_{independent[j]} + Σ_r C[r][j] e_{dependent[r]}; Tᵀ M T and
        // Tᵀ (F − M β̂) with β̂ the β at the dependent speeds.
        let t = |k: usize, j: usize| -> f64 {
            if let Some(p) = self.independent.iter().position(|&x| x == k) {
                f64::from(u8::from(p == j))
            } else {
                let r = self.dependent.iter().position(|&x| x == k).expect("a speed");
                c[r * ni + j]
            }
        };
        for k in 0..n {
            for j in 0..ni {
                tcol[k * ni + j] = t(k, j);
            }
        }
        for (k, x) in mb.iter_mut().enumerate() {
            *x = forcing[k]
                - self
                    .dependent
                    .iter()
                    .enumerate()
                    .map(|(r, &d)| mass[k * n + d] * beta[r])
                    .sum::<f64>();
        }
        // M T, then Tᵀ (M T).
        for k in 0..n {
            for j in 0..ni {
                mtc[k * ni + j] = (0..n).map(|l| mass[k * n + l] * tcol[l * ni + j]).sum();
            }
        }
        for i in 0..ni {
            for j in 0..ni {
                mt[i * ni + j] = (0..n).map(|k| tcol[k * ni + i] * mtc[k * ni + j]).sum();
            }
            ft[i] = (0..n).map(|k| tcol[k * ni + i] * mb[k]).sum();
        }
        true
    }
}

/// Solves `A X = B` in place by LU with partial pivoting (`A` `n × n`, `B` `n × k`, both
/// row-major; `X` into `B`); false where `A` is singular.
pub(crate) fn lu_solve(a: &mut [f64], b: &mut [f64], n: usize, k: usize) -> bool {
    let scale = a.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
    for col in 0..n {
        let (p, big) = (col..n)
            .map(|r| (r, a[r * n + col].abs()))
            .fold((col, -1.0), |best, x| if x.1 > best.1 { x } else { best });
        if big.is_nan() || big <= 1e-13 * scale || !big.is_finite() {
            return false;
        }
        if p != col {
            for j in 0..n {
                a.swap(p * n + j, col * n + j);
            }
            for j in 0..k {
                b.swap(p * k + j, col * k + j);
            }
        }
        let d = a[col * n + col];
        for r in col + 1..n {
            let f = a[r * n + col] / d;
            if f == 0.0 {
                continue;
            }
            for j in col..n {
                a[r * n + j] -= f * a[col * n + j];
            }
            for j in 0..k {
                b[r * k + j] -= f * b[col * k + j];
            }
        }
    }
    for r in (0..n).rev() {
        for j in 0..k {
            let s: f64 = (r + 1..n).map(|c| a[r * n + c] * b[c * k + j]).sum();
            b[r * k + j] = (b[r * k + j] - s) / a[r * n + r];
        }
    }
    true
}

/// Lagrange's equations with multipliers: `[M Aᵀ; A 0] [u̇; −λ] = [F; g]` solved densely for
/// all speeds' rates (into `udot`) and the multipliers (into `lambda`); false where the
/// system is singular.
pub fn multipliers_route(
    mass: &[f64],
    forcing: &[f64],
    a: &[f64],
    g: &[f64],
    udot: &mut [f64],
    lambda: &mut [f64],
) -> bool {
    let (n, m) = (forcing.len(), g.len());
    let size = n + m;
    let mut k = vec![0.0; size * size];
    let mut rhs = vec![0.0; size];
    for i in 0..n {
        for j in 0..n {
            k[i * size + j] = mass[i * n + j];
        }
        for r in 0..m {
            k[i * size + n + r] = a[r * n + i];
            k[(n + r) * size + i] = a[r * n + i];
        }
        rhs[i] = forcing[i];
    }
    rhs[n..].copy_from_slice(g);
    if !lu_solve(&mut k, &mut rhs, size, 1) {
        return false;
    }
    udot.copy_from_slice(&rhs[..n]);
    for (l, x) in lambda.iter_mut().zip(&rhs[n..]) {
        *l = -x;
    }
    true
}
