//! The paper's state-space model, eq. (15), typed by hand in Rust, and eqs. (7) and (8)
//! solved for the accelerations by elimination, as an independent second form.
//!
//! The paper's state is `z = [φ, x, φ̇, ẋ]` (rod angle first), unlike the generated code,
//! which orders the coordinates as the model file does: `[x, φ, ẋ, φ̇]`. With
//! `b = 0` this is the corrected model (torque on the wheel alone, `wheel_rod`), with
//! `b = 1` the benchmark model (motor stator on the rod, `wheel_rod_motor`).
//!
//! ```text
//! M(z₁) = [[Θr + m_r l², −m_r l cos z₁], [−m_r r l cos z₁, Θw/r + (m_w + m_r) r]]
//! f(z₁, z₃) = [g, −r z₃²]ᵀ m_r l sin z₁
//! z̈ = M⁻¹ (f − [b, 1]ᵀ T)
//! ```

/// The model's parameters, named as in Table I (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// Mass of the rod (kg).
    pub m_r: f64,
    /// Mass moment of inertia of the rod (kg m²).
    pub theta_r: f64,
    /// Mass of the wheel (kg).
    pub m_w: f64,
    /// Mass moment of inertia of the wheel (kg m²).
    pub theta_w: f64,
    /// Distance between the rod's centre of mass and its pivoted end (m).
    pub l: f64,
    /// Radius of the wheel (m).
    pub r: f64,
    /// Gravitational acceleration (m/s²).
    pub g: f64,
}

/// Table I of the paper (ℓ = 400 mm and r = 100 mm in metres).
pub const TABLE_I: Params =
    Params { m_r: 2.0, theta_r: 0.15, m_w: 5.0, theta_w: 0.04, l: 0.4, r: 0.1, g: 9.81 };

impl Params {
    /// Eq. (15): `(φ̈, ẍ)` by the 2×2 inverse of `M`, written out by hand.
    #[inline]
    #[allow(non_snake_case)]
    pub fn accelerations_eq15(&self, b: f64, phi: f64, phidot: f64, T: f64) -> (f64, f64) {
        let Params { m_r, theta_r, m_w, theta_w, l, r, g } = *self;
        let (s, c) = phi.sin_cos();
        // M = [[m11, m12], [m21, m22]].
        let m11 = theta_r + m_r * l * l;
        let m12 = -m_r * l * c;
        let m21 = -m_r * r * l * c;
        let m22 = theta_w / r + (m_w + m_r) * r;
        // f − [b, 1]ᵀ T.
        let k = m_r * l * s;
        let f1 = g * k - b * T;
        let f2 = -r * phidot * phidot * k - T;
        // M⁻¹ = [[m22, −m12], [−m21, m11]] / det M.
        let inv_det = 1.0 / (m11 * m22 - m12 * m21);
        ((m22 * f1 - m12 * f2) * inv_det, (m11 * f2 - m21 * f1) * inv_det)
    }

    /// Eq. (15), the whole right-hand side `ż` for `z = [φ, x, φ̇, ẋ]`.
    #[inline]
    #[allow(non_snake_case)]
    pub fn rhs_eq15(&self, b: f64, z: &[f64; 4], T: f64) -> [f64; 4] {
        let (phi_ddot, x_ddot) = self.accelerations_eq15(b, z[0], z[2], T);
        [z[2], z[3], phi_ddot, x_ddot]
    }

    /// Eqs. (7) and (8), with the benchmark model's extra `−b T` on the right of (7), solved
    /// for the accelerations by elimination rather than by an inverse:
    ///
    /// ```text
    /// (7)  Θr φ̈ = m_r ℓ ẍ cos φ − m_r ℓ² φ̈ + m_r g ℓ sin φ − b T
    /// (8)  Θw/r ẍ = m_r r ℓ (φ̈ cos φ − φ̇² sin φ) − (m_w + m_r) r ẍ − T
    /// ```
    ///
    /// (7) gives `φ̈ = (m_r ℓ cos φ ẍ + m_r g ℓ sin φ − b T) / (Θr + m_r ℓ²)`; put into (8),
    /// that is one linear equation in `ẍ`.
    #[allow(non_snake_case)]
    pub fn accelerations_eq7_8(&self, b: f64, phi: f64, phidot: f64, T: f64) -> (f64, f64) {
        let Params { m_r, theta_r, m_w, theta_w, l, r, g } = *self;
        let (sin, cos) = (phi.sin(), phi.cos());
        let a = theta_r + m_r * l * l;
        // φ̈ = p ẍ + q.
        let p = m_r * l * cos / a;
        let q = (m_r * g * l * sin - b * T) / a;
        // (Θw/r + (m_w + m_r) r) ẍ = m_r r ℓ cos φ (p ẍ + q) − m_r r ℓ φ̇² sin φ − T.
        let lhs = theta_w / r + (m_w + m_r) * r - m_r * r * l * cos * p;
        let rhs = m_r * r * l * cos * q - m_r * r * l * phidot.powi(2) * sin - T;
        let x_ddot = rhs / lhs;
        (p * x_ddot + q, x_ddot)
    }
}

/// Eq. (15) with Table I: `(φ̈, ẍ)` at the angle `phi`, the rates `phidot` and `xdot` and
/// the torque `T` (`ẋ` does not enter the model; it is an argument for symmetry with the
/// state).
#[allow(non_snake_case)]
pub fn accelerations_eq15(b: f64, phi: f64, phidot: f64, xdot: f64, T: f64) -> (f64, f64) {
    let _ = xdot;
    TABLE_I.accelerations_eq15(b, phi, phidot, T)
}

/// Eqs. (7) and (8) solved by elimination, with Table I (see [`Params::accelerations_eq7_8`]).
#[allow(non_snake_case)]
pub fn accelerations_eq7_8(b: f64, phi: f64, phidot: f64, xdot: f64, T: f64) -> (f64, f64) {
    let _ = xdot;
    TABLE_I.accelerations_eq7_8(b, phi, phidot, T)
}

/// Eq. (15) with Table I: `ż` for the paper's state `z = [φ, x, φ̇, ẋ]`.
#[allow(non_snake_case)]
pub fn rhs_eq15(b: f64, z: &[f64; 4], T: f64) -> [f64; 4] {
    TABLE_I.rhs_eq15(b, z, T)
}
