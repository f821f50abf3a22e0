//! The generated code of every model (`crates/eom-models`) against independent
//! computations: the paper's eq. (15) typed by hand, the symbolic equations evaluated by the
//! tape and by `eval_many` with a numeric solve, `f32` against `f64`, dual numbers and
//! finite differences against the generated Jacobians, and energy conservation through
//! the `eom_sim::Dynamics` impl.

use eom_models::{
    cart_pole, cart_pole_shapes, double_pendulum, heavy_top, heavy_top_body_rates, rrr_arm,
    spherical_pendulum, wheel_rod, wheel_rod_couple, wheel_rod_friction, wheel_rod_motor,
};
use eom_sim::Dynamics;
use eom_sym::{Id, Symbol, Tape};
use eom_tests::paper_eq15;
use num_traits::Float;

use dual::D;

// ---- helpers --------------------------------------------------------------------------

/// A seeded xorshift64* generator: the same states on every run and machine.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Rng {
        Rng(seed | 1)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// `|a − b| / max(1, |a|, |b|)`.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / 1f64.max(a.abs()).max(b.abs())
}

/// The largest [`rel`] over two slices.
fn worst_rel(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(&x, &y)| rel(x, y)).fold(0.0, f64::max)
}

/// `|a − b| ≤ tol · max(1, |a|, |b|)`.
fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}

#[track_caller]
fn assert_close(a: f64, b: f64, tol: f64, what: &dyn Fn() -> String) {
    assert!(close(a, b, tol), "{}: {a:e} vs {b:e} (diff {:e}, tol {tol:e})", what(), (a - b).abs());
}

#[track_caller]
fn assert_all_close(a: &[f64], b: &[f64], tol: f64, what: &dyn Fn() -> String) {
    assert_eq!(a.len(), b.len(), "{}: lengths", what());
    for (i, (&x, &y)) in a.iter().zip(b).enumerate() {
        assert_close(x, y, tol, &|| format!("{} [{i}]", what()));
    }
}

const PI: f64 = std::f64::consts::PI;

/// Seeded random states of `C`: coordinates in `[−π, π]` (angles; a position enters no
/// model), velocities and inputs in `[−5, 5]`. States where `M` is nearly singular are
/// drawn again: the Euler angles of a spatial model are singular where two rotation axes
/// line up (the heavy top at θ = 0 or π), and near there every method loses the digits
/// the coordinates lose, which is not what these tests measure.
fn random_point<C: Case>(rng: &mut Rng, n: usize, nu: usize) -> (Vec<f64>, Vec<f64>) {
    for _ in 0..10_000 {
        let x: Vec<f64> = (0..2 * n)
            .map(|i| if i < n { rng.uniform(-PI, PI) } else { rng.uniform(-5.0, 5.0) })
            .collect();
        let u: Vec<f64> = (0..nu).map(|_| rng.uniform(-5.0, 5.0)).collect();
        // Declared speeds: away from where the kinematic equations `q̇ = W u` are
        // singular too (every entry of `W`, the rates of unit speeds, at most 4).
        let kinematics_fine = (0..n).all(|k| {
            let mut unit = x.clone();
            unit[n..].iter_mut().enumerate().for_each(|(j, s)| *s = if j == k { 1.0 } else { 0.0 });
            C::rhs::<f64>(&unit, &u)[..n].iter().all(|r| r.abs() <= 4.0)
        });
        if kinematics_fine && well_conditioned(&C::mass_matrix::<f64>(&x[..n])) {
            return (x, u);
        }
    }
    panic!("{}: no state with a well-conditioned mass matrix in 10 000 draws", C::NAME);
}

/// Whether the symmetric `m` is positive definite and far from singular: each squared
/// pivot of its Cholesky factor keeps at least a hundredth of its diagonal entry, and a
/// hundredth of the largest.
fn well_conditioned(m: &[Vec<f64>]) -> bool {
    let n = m.len();
    let mut l = vec![vec![0.0; n]; n];
    let mut pivots = Vec::with_capacity(n);
    for j in 0..n {
        let d = m[j][j] - (0..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
        if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        l[j][j] = d.sqrt();
        pivots.push(d / m[j][j]);
        for i in j + 1..n {
            l[i][j] = (m[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>()) / l[j][j];
        }
    }
    let largest = (0..n).map(|j| m[j][j]).fold(0.0, f64::max);
    pivots.iter().zip(m).enumerate().all(|(j, (&p, row))| p > 1e-2 && p * row[j] > 1e-2 * largest)
}

/// Solves `M y = b` by Gaussian elimination with partial pivoting (any size): a solve
/// independent of the generated Cramer's rule.
fn gauss_solve(m: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut a: Vec<Vec<f64>> =
        m.iter().zip(b).map(|(row, &bi)| row.iter().copied().chain([bi]).collect()).collect();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs())).expect("nonempty");
        a.swap(k, p);
        for i in k + 1..n {
            let (top, bottom) = a.split_at_mut(i);
            let (pivot, row) = (&top[k], &mut bottom[0]);
            let f = row[k] / pivot[k];
            for (x, &p) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * p;
            }
        }
    }
    let mut y = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i][j] * y[j]).sum();
        y[i] = (a[i][n] - s) / a[i][i];
    }
    y
}

// ---- the models behind one trait ------------------------------------------------------

/// One generated model, its functions at any scalar type with the model file's parameter
/// values (converted by `F::from`), slices in and `Vec`s out.
trait Case {
    const NAME: &'static str;
    const N: usize;
    const NU: usize;
    const COORDINATES: &'static [&'static str];
    const INPUTS: &'static [&'static str];
    const PARAMETERS: &'static [&'static str];
    /// The names of the `Params` fields listed in the test, in that order.
    const FIELDS: &'static [&'static str];
    /// `Params::default()` in the order of [`Case::FIELDS`].
    fn default_params() -> Vec<f64>;
    fn rhs<F: Float>(x: &[F], u: &[F]) -> Vec<F>;
    fn accelerations<F: Float>(q: &[F], qd: &[F], u: &[F]) -> Vec<F>;
    fn mass_matrix<F: Float>(q: &[F]) -> Vec<Vec<F>>;
    fn forcing<F: Float>(q: &[F], qd: &[F], u: &[F]) -> Vec<F>;
    fn input_matrix<F: Float>(q: &[F], qd: &[F]) -> Vec<Vec<F>>;
    fn kinetic_energy<F: Float>(q: &[F], qd: &[F]) -> F;
    fn potential_energy<F: Float>(q: &[F]) -> F;
    fn energy<F: Float>(x: &[F]) -> F;
    fn state_jacobian<F: Float>(x: &[F], u: &[F]) -> Vec<Vec<F>>;
    fn input_jacobian<F: Float>(x: &[F], u: &[F]) -> Vec<Vec<F>>;
    /// The `f64` model as an `eom_sim` system (the `sim` feature's impl).
    fn dynamics() -> Box<dyn Dynamics>;
}

macro_rules! case {
    ($case:ident, $m:ident, $ty:ident, [$($p:ident),* $(,)?]) => {
        struct $case;

        impl $case {
            fn model<F: Float>() -> $m::$ty<F> {
                let d = $m::Params::default();
                $m::$ty::new($m::Params { $($p: F::from(d.$p).expect("parameter in range")),* })
            }
        }

        impl Case for $case {
            const NAME: &'static str = stringify!($m);
            const N: usize = $m::N;
            const NU: usize = $m::NU;
            const COORDINATES: &'static [&'static str] = &$m::COORDINATES;
            const INPUTS: &'static [&'static str] = &$m::INPUTS;
            const PARAMETERS: &'static [&'static str] = &$m::PARAMETERS;
            const FIELDS: &'static [&'static str] = &[$(stringify!($p)),*];
            fn default_params() -> Vec<f64> {
                let d = $m::Params::default();
                vec![$(d.$p),*]
            }
            fn rhs<F: Float>(x: &[F], u: &[F]) -> Vec<F> {
                Self::model::<F>().rhs(&x.try_into().unwrap(), &u.try_into().unwrap()).to_vec()
            }
            fn accelerations<F: Float>(q: &[F], qd: &[F], u: &[F]) -> Vec<F> {
                Self::model::<F>()
                    .accelerations(&q.try_into().unwrap(), &qd.try_into().unwrap(), &u.try_into().unwrap())
                    .to_vec()
            }
            fn mass_matrix<F: Float>(q: &[F]) -> Vec<Vec<F>> {
                Self::model::<F>().mass_matrix(&q.try_into().unwrap()).iter().map(|r| r.to_vec()).collect()
            }
            fn forcing<F: Float>(q: &[F], qd: &[F], u: &[F]) -> Vec<F> {
                Self::model::<F>()
                    .forcing(&q.try_into().unwrap(), &qd.try_into().unwrap(), &u.try_into().unwrap())
                    .to_vec()
            }
            fn input_matrix<F: Float>(q: &[F], qd: &[F]) -> Vec<Vec<F>> {
                Self::model::<F>()
                    .input_matrix(&q.try_into().unwrap(), &qd.try_into().unwrap())
                    .iter()
                    .map(|r| r.to_vec())
                    .collect()
            }
            fn kinetic_energy<F: Float>(q: &[F], qd: &[F]) -> F {
                Self::model::<F>().kinetic_energy(&q.try_into().unwrap(), &qd.try_into().unwrap())
            }
            fn potential_energy<F: Float>(q: &[F]) -> F {
                Self::model::<F>().potential_energy(&q.try_into().unwrap())
            }
            fn energy<F: Float>(x: &[F]) -> F {
                Self::model::<F>().energy(&x.try_into().unwrap())
            }
            fn state_jacobian<F: Float>(x: &[F], u: &[F]) -> Vec<Vec<F>> {
                Self::model::<F>()
                    .state_jacobian(&x.try_into().unwrap(), &u.try_into().unwrap())
                    .iter()
                    .map(|r| r.to_vec())
                    .collect()
            }
            fn input_jacobian<F: Float>(x: &[F], u: &[F]) -> Vec<Vec<F>> {
                Self::model::<F>()
                    .input_jacobian(&x.try_into().unwrap(), &u.try_into().unwrap())
                    .iter()
                    .map(|r| r.to_vec())
                    .collect()
            }
            fn dynamics() -> Box<dyn Dynamics> {
                Box::new($m::$ty::<f64>::default())
            }
        }
    };
}

case!(CartPole, cart_pole, CartPole, [m_c, m_p, l, Theta_p, g]);
case!(CartPoleShapes, cart_pole_shapes, CartPoleShapes, [m_c, m_p, l, Theta_p, g]);
case!(DoublePendulum, double_pendulum, DoublePendulum, [m_1, m_2, l_1, l_2, g]);
case!(HeavyTop, heavy_top, HeavyTop, [m, l, A, C, g]);
case!(HeavyTopBodyRates, heavy_top_body_rates, HeavyTopBodyRates, [m, l, A, C, g]);
case!(RrrArm, rrr_arm, RrrArm, [m_1, m_2, m_3, h, d, l_2, l_3, J_1, J_1t, J_2, J_2a, J_3, J_3a, g]);
case!(SphericalPendulum, spherical_pendulum, SphericalPendulum, [m, l, g]);
case!(WheelRod, wheel_rod, WheelRod, [m_r, Theta_r, m_w, Theta_w, l, r, g]);
case!(WheelRodCouple, wheel_rod_couple, WheelRodCouple, [m_r, Theta_r, m_w, Theta_w, l, r, g]);
case!(
    WheelRodFriction,
    wheel_rod_friction,
    WheelRodFriction,
    [m_r, Theta_r, m_w, Theta_w, l, r, g, d]
);
case!(WheelRodMotor, wheel_rod_motor, WheelRodMotor, [m_r, Theta_r, m_w, Theta_w, l, r, g]);

/// Runs a generic check for every model in `models/`.
macro_rules! for_every_model {
    ($f:ident) => {{
        $f::<CartPole>();
        $f::<CartPoleShapes>();
        $f::<DoublePendulum>();
        $f::<HeavyTop>();
        $f::<HeavyTopBodyRates>();
        $f::<RrrArm>();
        $f::<SphericalPendulum>();
        $f::<WheelRod>();
        $f::<WheelRodCouple>();
        $f::<WheelRodFriction>();
        $f::<WheelRodMotor>();
    }};
}

/// Every model file has its checked-in module here (a new model must be added above), or,
/// with velocity constraints (a state of the independent speeds, one `jacobians`), in
/// `rolling.rs`.
#[test]
fn every_model_file_is_covered() {
    let mut files: Vec<String> = std::fs::read_dir(eom_tests::root().join("models"))
        .unwrap()
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "toml")
                .then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    files.sort();
    let covered = [
        CartPole::NAME,
        CartPoleShapes::NAME,
        DoublePendulum::NAME,
        HeavyTop::NAME,
        HeavyTopBodyRates::NAME,
        RrrArm::NAME,
        SphericalPendulum::NAME,
        WheelRod::NAME,
        WheelRodCouple::NAME,
        WheelRodFriction::NAME,
        WheelRodMotor::NAME,
    ];
    let constrained = ["chaplygin_sleigh", "four_bar", "rolling_disc", "two_wheeled_robot"];
    let mut all: Vec<&str> = covered.iter().chain(&constrained).copied().collect();
    all.sort_unstable();
    assert_eq!(files, all);
}

// ---- 1, 2: the paper's eq. (15) --------------------------------------------------------

/// The two hand-typed forms (the 2×2 inverse of eq. 15, and eqs. 7–8 by elimination) agree.
#[test]
fn hand_typed_eq15_agrees_with_eq7_8() {
    let mut rng = Rng::new(15);
    for b in [0.0, 1.0] {
        for _ in 0..1000 {
            let (phi, phidot, xdot, t) = (
                rng.uniform(-PI, PI),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-5.0, 5.0),
                rng.uniform(-5.0, 5.0),
            );
            let a = paper_eq15::accelerations_eq15(b, phi, phidot, xdot, t);
            let c = paper_eq15::accelerations_eq7_8(b, phi, phidot, xdot, t);
            let what = || format!("b = {b}, phi = {phi}, phidot = {phidot}, T = {t}");
            assert_close(a.0, c.0, 1e-12, &|| format!("phi_ddot, {}", what()));
            assert_close(a.1, c.1, 1e-12, &|| format!("x_ddot, {}", what()));
        }
    }
}

/// The parameter values of the wheel–rod models are Table I's.
#[test]
fn generated_defaults_are_table_i() {
    let t = paper_eq15::TABLE_I;
    for p in [
        wheel_rod::Params::default(),
        wheel_rod_couple::Params::default().into_wheel_rod(),
        wheel_rod_motor::Params::default().into_wheel_rod(),
    ] {
        assert_eq!(
            [p.m_r, p.Theta_r, p.m_w, p.Theta_w, p.l, p.r, p.g],
            [t.m_r, t.theta_r, t.m_w, t.theta_w, t.l, t.r, t.g]
        );
    }
}

/// The other wheel–rod models' parameters as `wheel_rod`'s (the same fields).
trait IntoWheelRod {
    fn into_wheel_rod(self) -> wheel_rod::Params<f64>;
}

macro_rules! into_wheel_rod {
    ($($m:ident),*) => {$(
        impl IntoWheelRod for $m::Params<f64> {
            fn into_wheel_rod(self) -> wheel_rod::Params<f64> {
                let $m::Params { m_r, Theta_r, m_w, Theta_w, l, r, g, .. } = self;
                wheel_rod::Params { m_r, Theta_r, m_w, Theta_w, l, r, g }
            }
        }
    )*};
}
into_wheel_rod!(wheel_rod_couple, wheel_rod_motor);

/// A generated wheel–rod model (state `[x, φ, ẋ, φ̇]`) against eq. (15) with this `b`
/// (state `[φ, x, φ̇, ẋ]`), `accelerations` and `rhs`, at 1000 random states and torques.
fn check_eq15<C: Case>(b: f64, seed: u64) {
    assert_eq!(C::COORDINATES, ["x", "phi"]);
    assert_eq!(C::INPUTS, ["T"]);
    let mut rng = Rng::new(seed);
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        let (x, phi) = (rng.uniform(-5.0, 5.0), rng.uniform(-PI, PI));
        let (xdot, phidot) = (rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
        let t = rng.uniform(-5.0, 5.0);
        let what = || {
            format!("{}: x = {x}, phi = {phi}, xdot = {xdot}, phidot = {phidot}, T = {t}", C::NAME)
        };

        let (phi_ddot, x_ddot) = paper_eq15::accelerations_eq15(b, phi, phidot, xdot, t);
        let acc = C::accelerations::<f64>(&[x, phi], &[xdot, phidot], &[t]);
        assert_close(acc[0], x_ddot, 1e-12, &|| format!("accelerations x_ddot, {}", what()));
        assert_close(acc[1], phi_ddot, 1e-12, &|| format!("accelerations phi_ddot, {}", what()));

        let z = paper_eq15::rhs_eq15(b, &[phi, x, phidot, xdot], t);
        let dx = C::rhs::<f64>(&[x, phi, xdot, phidot], &[t]);
        // [ẋ, φ̇, ẍ, φ̈] against [φ̇, ẋ, φ̈, ẍ].
        let want = [z[1], z[0], z[3], z[2]];
        worst = worst.max(worst_rel(&acc, &[x_ddot, phi_ddot])).max(worst_rel(&dx, &want));
        assert_all_close(&dx, &want, 1e-12, &|| format!("rhs, {}", what()));
    }
    eprintln!("{} vs eq. (15) with b = {b}: worst relative difference {worst:.2e}", C::NAME);
}

#[test]
fn generated_wheel_rod_is_eq15_with_b_0() {
    check_eq15::<WheelRod>(0.0, 0x5eed_0001);
}

#[test]
fn generated_wheel_rod_couple_is_eq15_with_b_0() {
    check_eq15::<WheelRodCouple>(0.0, 0x5eed_0002);
}

#[test]
fn generated_wheel_rod_motor_is_eq15_with_b_1() {
    check_eq15::<WheelRodMotor>(1.0, 0x5eed_0003);
}

// ---- 3: generated == tape == eval_many ------------------------------------------------

/// The symbolic side of one model: its equations, and the symbols in the order
/// `[parameters, q, q̇, u]` that both the tape and `eval_many` read.
struct Symbolic {
    eq: eom_mech::Equations,
    symbols: Vec<Symbol>,
    params: Vec<f64>,
}

impl Symbolic {
    fn new<C: Case>() -> Symbolic {
        let eq = eom_tests::derive(C::NAME);
        let sys = &eq.system;
        let names: Vec<&str> = sys.parameters.iter().map(|p| p.quantity.name.as_str()).collect();
        assert_eq!(names, C::PARAMETERS, "{}: PARAMETERS", C::NAME);
        assert_eq!(C::FIELDS, C::PARAMETERS, "{}: the test's field list", C::NAME);
        let coords: Vec<&str> = sys.coordinates.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(coords, C::COORDINATES, "{}: COORDINATES", C::NAME);
        let inputs: Vec<&str> = sys.inputs.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(inputs, C::INPUTS, "{}: INPUTS", C::NAME);
        let params: Vec<f64> = sys.parameters.iter().map(|p| p.value).collect();
        assert_eq!(params, C::default_params(), "{}: Params::default()", C::NAME);
        let mut symbols: Vec<Symbol> = sys.parameters.iter().map(|p| p.quantity.symbol).collect();
        symbols.extend(eq.coordinates());
        symbols.extend(eq.state.speeds.iter().copied());
        symbols.extend(eq.inputs());
        Symbolic { eq, symbols, params }
    }

    /// `[parameters, x, u]`.
    fn values(&self, x: &[f64], u: &[f64]) -> Vec<f64> {
        self.params.iter().chain(x).chain(u).copied().collect()
    }

    /// `M` (row-major), `F`, `K`, `Π` and `B` (row-major), the outputs of every evaluation.
    fn roots(&self) -> Vec<Id> {
        let eq = &self.eq;
        let mut roots: Vec<Id> = eq.mass_matrix.iter().flatten().copied().collect();
        roots.extend(&eq.forcing);
        roots.push(eq.kinetic_energy);
        roots.push(eq.potential_energy);
        let b = eq.input_matrix.as_ref().expect("every model is affine in its inputs");
        roots.extend(b.iter().flatten());
        roots
    }
}

/// The outputs of [`Symbolic::roots`] split up.
struct Evaluated {
    m: Vec<Vec<f64>>,
    f: Vec<f64>,
    k: f64,
    pi: f64,
    b: Vec<Vec<f64>>,
    acc: Vec<f64>,
}

impl Evaluated {
    fn new(v: &[f64], n: usize, nu: usize) -> Evaluated {
        let m: Vec<Vec<f64>> = v[..n * n].chunks(n).map(|r| r.to_vec()).collect();
        let f = v[n * n..n * n + n].to_vec();
        let (k, pi) = (v[n * n + n], v[n * n + n + 1]);
        let b = if nu == 0 {
            vec![Vec::new(); n]
        } else {
            v[n * n + n + 2..].chunks(nu).map(|r| r.to_vec()).collect()
        };
        let acc = gauss_solve(&m, &f);
        Evaluated { m, f, k, pi, b, acc }
    }
}

fn generated_vs_tape_vs_eval<C: Case>() {
    let sym = Symbolic::new::<C>();
    let (n, nu) = (C::N, C::NU);
    let ex = &sym.eq.system.exprs;
    let roots = sym.roots();
    let tape =
        Tape::compile(ex, &sym.symbols, &roots).unwrap_or_else(|e| panic!("{}: {e}", C::NAME));
    let mut scratch = tape.new_scratch();
    let mut out = vec![0.0; roots.len()];
    let mut rng = Rng::new(0x7a9e ^ C::NAME.len() as u64);
    let (mut worst_tape, mut worst_eval) = (0.0f64, 0.0f64);
    for trial in 0..1000 {
        let (x, u) = random_point::<C>(&mut rng, n, nu);
        let (q, qd) = x.split_at(n);
        let what = |s: &str| format!("{}: {s} at x = {x:?}, u = {u:?} (trial {trial})", C::NAME);

        let values = sym.values(&x, &u);
        tape.eval(&values, &mut scratch, &mut out);
        let by_tape = Evaluated::new(&out, n, nu);
        let value = |s: Symbol| sym.symbols.iter().position(|&t| t == s).map(|i| values[i]);
        let by_eval = Evaluated::new(&ex.eval_many(&roots, &value).unwrap(), n, nu);

        // rhs and accelerations: generated (Cramer) against both numeric solves.
        let rhs = C::rhs::<f64>(&x, &u);
        if sym.eq.state.identity_kinematics(ex) {
            assert_all_close(&rhs[..n], qd, 0.0, &|| what("rhs q̇ part"));
        } else {
            // The kinematic equations q̇ = W(q) u of declared speeds, evaluated.
            let rates = ex.eval_many(&sym.eq.state.kinematic, &value).unwrap();
            assert_all_close(&rhs[..n], &rates, 1e-12, &|| what("rhs q̇ part"));
        }
        let acc = C::accelerations::<f64>(q, qd, &u);
        assert_all_close(&rhs[n..], &acc, 0.0, &|| what("rhs vs accelerations"));
        worst_tape = worst_tape.max(worst_rel(&acc, &by_tape.acc));
        worst_eval = worst_eval.max(worst_rel(&acc, &by_eval.acc));
        assert_all_close(&acc, &by_tape.acc, 1e-12, &|| what("accelerations vs tape"));
        assert_all_close(&acc, &by_eval.acc, 1e-12, &|| what("accelerations vs eval_many"));
        assert_all_close(&by_tape.acc, &by_eval.acc, 1e-12, &|| what("tape vs eval_many"));

        // M, F, B entry by entry, and the energies.
        let m = C::mass_matrix::<f64>(q);
        let f = C::forcing::<f64>(q, qd, &u);
        let b = C::input_matrix::<f64>(q, qd);
        for by in [&by_tape, &by_eval] {
            for i in 0..n {
                assert_all_close(&m[i], &by.m[i], 1e-12, &|| what(&format!("mass_matrix row {i}")));
                assert_all_close(&b[i], &by.b[i], 1e-12, &|| {
                    what(&format!("input_matrix row {i}"))
                });
            }
            assert_all_close(&f, &by.f, 1e-12, &|| what("forcing"));
            assert_close(C::kinetic_energy::<f64>(q, qd), by.k, 1e-12, &|| what("kinetic_energy"));
            assert_close(C::potential_energy::<f64>(q), by.pi, 1e-12, &|| what("potential_energy"));
            assert_close(C::energy::<f64>(&x), by.k + by.pi, 1e-12, &|| what("energy"));
        }
        // The Dynamics impl gives the very same rhs.
        let mut dx = vec![0.0; 2 * n];
        C::dynamics().rhs(0.0, &x, &u, &mut dx);
        assert_all_close(&dx, &rhs, 0.0, &|| what("Dynamics::rhs"));
    }
    eprintln!(
        "{}: worst relative difference of the accelerations, generated vs tape {worst_tape:.2e}, vs eval_many {worst_eval:.2e}",
        C::NAME
    );
}

#[test]
fn every_model_generated_equals_tape_equals_eval() {
    for_every_model!(generated_vs_tape_vs_eval);
}

// ---- 4: f32 ---------------------------------------------------------------------------

fn f32_agrees_with_f64<C: Case>() {
    let (n, nu) = (C::N, C::NU);
    let mut rng = Rng::new(0xf32);
    let mut worst = 0.0f64;
    for _ in 0..1000 {
        let (x, u) = random_point::<C>(&mut rng, n, nu);
        // The f64 reference at the very f32 values, so only the arithmetic differs.
        let x32: Vec<f32> = x.iter().map(|&v| v as f32).collect();
        let u_32: Vec<f32> = u.iter().map(|&v| v as f32).collect();
        let x64: Vec<f64> = x32.iter().map(|&v| f64::from(v)).collect();
        let u_64: Vec<f64> = u_32.iter().map(|&v| f64::from(v)).collect();
        let what = |s: &str| format!("{}: f32 {s} at x = {x64:?}, u = {u_64:?}", C::NAME);

        let a: Vec<f64> = C::rhs::<f32>(&x32, &u_32).iter().map(|&v| f64::from(v)).collect();
        let b = C::rhs::<f64>(&x64, &u_64);
        assert!(a.iter().all(|v| v.is_finite()), "{}", what("rhs not finite"));
        for (&p, &r) in a.iter().zip(&b) {
            worst = worst.max((p - r).abs() / 1f64.max(p.abs()).max(r.abs()));
        }
        assert_all_close(&a, &b, 1e-4, &|| what("rhs"));
        let e32 = f64::from(C::energy::<f32>(&x32));
        assert_close(e32, C::energy::<f64>(&x64), 1e-4, &|| what("energy"));
        let j32 = C::state_jacobian::<f32>(&x32, &u_32);
        let j64 = C::state_jacobian::<f64>(&x64, &u_64);
        for (r32, r64) in j32.iter().zip(&j64) {
            let r32: Vec<f64> = r32.iter().map(|&v| f64::from(v)).collect();
            assert_all_close(&r32, r64, 1e-4, &|| what("state_jacobian"));
        }
    }
    eprintln!("{}: worst f32 rhs relative error {worst:.2e}", C::NAME);
}

#[test]
fn f32_models_agree_with_f64() {
    for_every_model!(f32_agrees_with_f64);
}

// ---- 5: dual numbers and finite differences against the generated Jacobians ------------

/// `∂rhs/∂x` and `∂rhs/∂u` by forward-mode dual numbers, one column per seeded variable.
fn dual_jacobians<C: Case>(x: &[f64], u: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<f64>) {
    let nx = x.len();
    let xd: Vec<D> = x.iter().map(|&v| D::constant(v)).collect();
    let ud: Vec<D> = u.iter().map(|&v| D::constant(v)).collect();
    let mut a = vec![vec![0.0; nx]; nx];
    let mut b = vec![vec![0.0; u.len()]; nx];
    let mut value = Vec::new();
    for j in 0..nx {
        let mut xs = xd.clone();
        xs[j] = D::variable(x[j]);
        let y = C::rhs::<D>(&xs, &ud);
        value = y.iter().map(|v| v.re()).collect();
        for i in 0..nx {
            a[i][j] = y[i].eps();
        }
    }
    for k in 0..u.len() {
        let mut us = ud.clone();
        us[k] = D::variable(u[k]);
        let y = C::rhs::<D>(&xd, &us);
        for i in 0..nx {
            b[i][k] = y[i].eps();
        }
    }
    (a, b, value)
}

/// `∂rhs/∂x` and `∂rhs/∂u` by central differences, step `∛ε · max(1, |·|)`.
fn fd_jacobians<C: Case>(x: &[f64], u: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let nx = x.len();
    let step = |v: f64| f64::EPSILON.cbrt() * v.abs().max(1.0);
    let mut a = vec![vec![0.0; nx]; nx];
    let mut b = vec![vec![0.0; u.len()]; nx];
    for j in 0..nx {
        let h = step(x[j]);
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (C::rhs::<f64>(&xp, u), C::rhs::<f64>(&xm, u));
        for i in 0..nx {
            a[i][j] = (fp[i] - fm[i]) / (xp[j] - xm[j]);
        }
    }
    for k in 0..u.len() {
        let h = step(u[k]);
        let (mut up, mut um) = (u.to_vec(), u.to_vec());
        up[k] += h;
        um[k] -= h;
        let (fp, fm) = (C::rhs::<f64>(x, &up), C::rhs::<f64>(x, &um));
        for i in 0..nx {
            b[i][k] = (fp[i] - fm[i]) / (up[k] - um[k]);
        }
    }
    (a, b)
}

fn jacobians_agree<C: Case>() {
    let (n, nu) = (C::N, C::NU);
    let mut rng = Rng::new(0xd0a1 + C::NAME.len() as u64);
    let (mut worst_fd, mut worst_dual) = (0.0f64, 0.0f64);
    for trial in 0..1000 {
        let (x, u) = random_point::<C>(&mut rng, n, nu);
        let what = |s: &str| format!("{}: {s} at x = {x:?}, u = {u:?} (trial {trial})", C::NAME);
        let ja = C::state_jacobian::<f64>(&x, &u);
        let jb = C::input_jacobian::<f64>(&x, &u);
        let (da, db, value) = dual_jacobians::<C>(&x, &u);
        assert_all_close(&value, &C::rhs::<f64>(&x, &u), 1e-14, &|| what("dual real part vs rhs"));
        for i in 0..2 * n {
            worst_dual = worst_dual.max(worst_rel(&ja[i], &da[i])).max(worst_rel(&jb[i], &db[i]));
            assert_all_close(&ja[i], &da[i], 1e-10, &|| {
                what(&format!("state_jacobian row {i} vs dual"))
            });
            assert_all_close(&jb[i], &db[i], 1e-10, &|| {
                what(&format!("input_jacobian row {i} vs dual"))
            });
        }
        let (fa, fb) = fd_jacobians::<C>(&x, &u);
        for i in 0..2 * n {
            for (j, (&g, &d)) in ja[i].iter().zip(&fa[i]).enumerate() {
                worst_fd = worst_fd.max((g - d).abs() / 1f64.max(g.abs()).max(d.abs()));
                assert_close(g, d, 1e-6, &|| {
                    what(&format!("state_jacobian[{i}][{j}] vs central differences"))
                });
            }
            assert_all_close(&jb[i], &fb[i], 1e-6, &|| {
                what(&format!("input_jacobian row {i} vs central differences"))
            });
        }
    }
    eprintln!(
        "{}: worst relative difference of the Jacobians, generated vs dual numbers {worst_dual:.2e}, state_jacobian vs central differences {worst_fd:.2e}",
        C::NAME
    );
}

#[test]
fn every_model_jacobians_agree_with_dual_numbers_and_finite_differences() {
    for_every_model!(jacobians_agree);
}

// ---- 6: energy through eom-sim ---------------------------------------------------------

#[test]
fn double_pendulum_conserves_energy_through_eom_sim() {
    let model = double_pendulum::DoublePendulum::<f64>::default();
    // A gentle swing and a chaotic one (both rods well above the horizontal).
    for x0 in [[1.0, -0.5, 0.3, -0.2], [2.0, 2.5, 0.0, 0.0]] {
        let sol = eom_sim::Dopri5::new()
            .with_rtol(1e-12)
            .with_atol(1e-12)
            .solve(&model, &eom_sim::ZeroInput, 0.0, 10.0, &x0)
            .unwrap();
        assert_eq!(sol.final_time(), 10.0);
        let e0 = model.energy(&x0);
        let mut worst = 0.0f64;
        for x in sol.states() {
            let x: [f64; 4] = x.try_into().unwrap();
            worst = worst.max((model.energy(&x) - e0).abs() / e0.abs());
        }
        eprintln!(
            "double_pendulum from {x0:?}: E = {e0}, {} steps, max |ΔE|/|E| = {worst:.2e}",
            sol.len() - 1
        );
        assert!(worst < 1e-9, "double_pendulum from {x0:?}: |ΔE|/|E| = {worst:e}");
    }
}

// ---- 7: Dynamics::jacobian ---------------------------------------------------------------

fn dynamics_jacobian_is_row_major<C: Case>() {
    let (n, nu) = (C::N, C::NU);
    let sys = C::dynamics();
    assert_eq!((sys.n_states(), sys.n_inputs()), (2 * n, nu));
    let mut rng = Rng::new(0xa11);
    for _ in 0..100 {
        let (x, u) = random_point::<C>(&mut rng, n, nu);
        let mut a = vec![f64::NAN; 4 * n * n];
        let mut b = vec![f64::NAN; 2 * n * nu];
        assert!(sys.jacobian(0.0, &x, &u, &mut a, &mut b), "{}: jacobian not provided", C::NAME);
        let ja = C::state_jacobian::<f64>(&x, &u);
        let jb = C::input_jacobian::<f64>(&x, &u);
        let flat_a: Vec<f64> = ja.iter().flatten().copied().collect();
        let flat_b: Vec<f64> = jb.iter().flatten().copied().collect();
        assert_eq!(a, flat_a, "{}: A", C::NAME);
        assert_eq!(b, flat_b, "{}: B", C::NAME);
        let lin = eom_sim::linearize(&*sys, 0.0, &x, &u).unwrap();
        assert!(lin.analytic);
        assert_eq!(lin.a(1, 2 * n - 1), ja[1][2 * n - 1]);
    }
}

#[test]
fn every_model_dynamics_jacobian_is_state_and_input_jacobian() {
    for_every_model!(dynamics_jacobian_is_row_major);
}

// ---- a num-dual scalar that is a num_traits::Float --------------------------------------

/// `num_dual::Dual64` wrapped so that it implements `num_traits::Float`, which the
/// generated code requires and num-dual does not implement (its dual numbers implement
/// its own `DualNum` instead, and neither `NumCast` nor `ToPrimitive`). Every smooth
/// function delegates to num-dual's derivative rules; the piecewise-constant ones
/// (`floor`, `signum`, …) have zero derivative.
mod dual {
    use std::num::FpCategory;
    use std::ops::{Add, Div, Mul, Neg, Rem, Sub};

    use num_dual::{Dual64, DualNum};
    use num_traits::{Float, Num, NumCast, One, ToPrimitive, Zero};

    #[derive(Clone, Copy, Debug)]
    pub struct D(pub Dual64);

    impl D {
        /// A constant: zero derivative.
        pub fn constant(v: f64) -> D {
            D(Dual64::from_re(v))
        }
        /// The seeded variable: derivative one.
        pub fn variable(v: f64) -> D {
            D(Dual64::from_re(v).derivative())
        }
        pub fn re(self) -> f64 {
            self.0.re
        }
        pub fn eps(self) -> f64 {
            self.0.eps
        }
    }

    impl PartialEq for D {
        fn eq(&self, o: &D) -> bool {
            self.0.re == o.0.re
        }
    }

    impl PartialOrd for D {
        fn partial_cmp(&self, o: &D) -> Option<std::cmp::Ordering> {
            self.0.re.partial_cmp(&o.0.re)
        }
    }

    macro_rules! binary {
        ($($tr:ident $f:ident),*) => {$(
            impl $tr for D {
                type Output = D;
                #[inline]
                fn $f(self, o: D) -> D {
                    D($tr::$f(self.0, o.0))
                }
            }
        )*};
    }
    binary!(Add add, Sub sub, Mul mul, Div div, Rem rem);

    impl Neg for D {
        type Output = D;
        fn neg(self) -> D {
            D(-self.0)
        }
    }

    impl Zero for D {
        fn zero() -> D {
            D::constant(0.0)
        }
        fn is_zero(&self) -> bool {
            self.0.re == 0.0 && self.0.eps == 0.0
        }
    }

    impl One for D {
        fn one() -> D {
            D::constant(1.0)
        }
    }

    impl Num for D {
        type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
        fn from_str_radix(s: &str, radix: u32) -> Result<D, Self::FromStrRadixErr> {
            f64::from_str_radix(s, radix).map(D::constant)
        }
    }

    impl ToPrimitive for D {
        fn to_i64(&self) -> Option<i64> {
            self.0.re.to_i64()
        }
        fn to_u64(&self) -> Option<u64> {
            self.0.re.to_u64()
        }
        fn to_f64(&self) -> Option<f64> {
            Some(self.0.re)
        }
    }

    impl NumCast for D {
        fn from<T: ToPrimitive>(n: T) -> Option<D> {
            n.to_f64().map(D::constant)
        }
    }

    macro_rules! constants {
        ($($f:ident),*) => {$(
            fn $f() -> D {
                D::constant(<f64 as Float>::$f())
            }
        )*};
    }
    macro_rules! predicates {
        ($($f:ident),*) => {$(
            fn $f(self) -> bool {
                Float::$f(self.0.re)
            }
        )*};
    }
    macro_rules! steps {
        ($($f:ident),*) => {$(
            fn $f(self) -> D {
                D::constant(Float::$f(self.0.re))
            }
        )*};
    }
    macro_rules! smooth {
        ($($f:ident),*) => {$(
            #[inline]
            fn $f(self) -> D {
                D(DualNum::$f(&self.0))
            }
        )*};
    }

    impl Float for D {
        constants!(
            nan,
            infinity,
            neg_infinity,
            neg_zero,
            min_value,
            min_positive_value,
            max_value,
            epsilon
        );
        predicates!(is_nan, is_infinite, is_finite, is_normal, is_sign_positive, is_sign_negative);
        steps!(floor, ceil, round, trunc, signum);
        smooth!(
            recip, sqrt, exp, exp2, ln, log2, log10, cbrt, sin, cos, tan, asin, acos, atan, exp_m1,
            ln_1p, sinh, cosh, tanh, asinh, acosh, atanh
        );

        fn classify(self) -> FpCategory {
            self.0.re.classify()
        }
        fn fract(self) -> D {
            self - self.trunc()
        }
        fn abs(self) -> D {
            if self.0.re < 0.0 { -self } else { self }
        }
        fn mul_add(self, a: D, b: D) -> D {
            self * a + b
        }
        #[inline]
        fn powi(self, n: i32) -> D {
            D(DualNum::powi(&self.0, n))
        }
        fn powf(self, n: D) -> D {
            if n.0.eps == 0.0 {
                D(DualNum::powf(&self.0, n.0.re))
            } else {
                D(DualNum::powd(&self.0, n.0))
            }
        }
        fn log(self, base: D) -> D {
            self.ln() / base.ln()
        }
        fn max(self, o: D) -> D {
            if o.0.re > self.0.re || self.0.re.is_nan() { o } else { self }
        }
        fn min(self, o: D) -> D {
            if o.0.re < self.0.re || self.0.re.is_nan() { o } else { self }
        }
        fn abs_sub(self, o: D) -> D {
            if self.0.re > o.0.re { self - o } else { D::zero() }
        }
        fn hypot(self, o: D) -> D {
            (self * self + o * o).sqrt()
        }
        fn atan2(self, o: D) -> D {
            D(DualNum::atan2(&self.0, o.0))
        }
        #[inline]
        fn sin_cos(self) -> (D, D) {
            let (s, c) = DualNum::sin_cos(&self.0);
            (D(s), D(c))
        }
        fn integer_decode(self) -> (u64, i16, i8) {
            Float::integer_decode(self.0.re)
        }
    }

    /// The wrapper's derivatives are num-dual's: a quick check of the rules the generated
    /// code uses (products, quotients, `sin_cos`, powers, constants from `F::from`).
    #[test]
    fn dual_wrapper_differentiates() {
        let x = D::variable(0.7);
        let k: D = <D as NumCast>::from(2.5).unwrap();
        let (s, c) = x.sin_cos();
        let y = k * s * c / (x * x + D::one()) - x.powi(3);
        // d/dx [2.5 sin x cos x / (x² + 1) − x³]
        let v = 0.7f64;
        let want = 2.5 * ((2.0 * v).cos() * (v * v + 1.0) - (v.sin() * v.cos()) * 2.0 * v)
            / (v * v + 1.0).powi(2)
            - 3.0 * v * v;
        assert!((y.eps() - want).abs() < 1e-14, "{} vs {want}", y.eps());
        assert_eq!(k.eps(), 0.0);
    }
}
