//! Butcher tableaux of explicit Runge–Kutta methods, as data.

/// An explicit Runge–Kutta method: `k_i = f(t + c_i h, x + h Σ_{j<i} a_ij k_j)`,
/// `x₁ = x + h Σ b_i k_i`, and for an embedded pair the error estimate `h Σ e_i k_i` with
/// `e = b − b̂`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau {
    /// Name of the method.
    pub name: &'static str,
    /// Order of the solution `b`.
    pub order: u32,
    /// Nodes `c_i`.
    pub c: &'static [f64],
    /// The strictly lower triangle of `A`: row `i` holds `a_i0 … a_i(i−1)`.
    pub a: &'static [&'static [f64]],
    /// Weights of the solution.
    pub b: &'static [f64],
    /// Error weights `b − b̂` of the embedded method; empty when there is none.
    pub e: &'static [f64],
    /// First same as last: the last stage is evaluated at the new solution, so it is the
    /// next step's first stage (`a` of the last row equals `b`).
    pub fsal: bool,
}

impl Tableau {
    /// The classical fourth-order method.
    pub const RK4: Tableau = Tableau {
        name: "RK4",
        order: 4,
        c: &[0.0, 0.5, 0.5, 1.0],
        a: &[&[], &[0.5], &[0.0, 0.5], &[0.0, 0.0, 1.0]],
        b: &[1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
        e: &[],
        fsal: false,
    };

    /// Dormand and Prince's 5(4) pair (Hairer, Nørsett & Wanner, *Solving ODEs I*,
    /// Table II.5.2): fifth-order solution, fourth-order error estimate, FSAL.
    pub const DOPRI5: Tableau = Tableau {
        name: "DOPRI5",
        order: 5,
        c: &[0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
        a: &[
            &[],
            &[1.0 / 5.0],
            &[3.0 / 40.0, 9.0 / 40.0],
            &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
            &[19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0],
            &[9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0],
            &[35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
        ],
        b: &[35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
        e: &[
            71.0 / 57600.0,
            0.0,
            -71.0 / 16695.0,
            71.0 / 1920.0,
            -17253.0 / 339200.0,
            22.0 / 525.0,
            -1.0 / 40.0,
        ],
        fsal: true,
    };

    /// Number of stages.
    pub const fn stages(&self) -> usize {
        self.c.len()
    }
}
