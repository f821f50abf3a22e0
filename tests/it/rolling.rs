//! Velocity constraints (`models/rolling_disc.toml`, `models/chaplygin_sleigh.toml`)
//! against independent results: SymPy's `KanesMethod` with dependent speeds (numbers checked
//! in by `xtask/rolling_reference.py`), Lagrange's equations with multipliers, energy
//! conservation, the disc's steady circular rolling and the sleigh's closed-form motion.

use eom_mech::{compare, kane, lagrange};
use eom_sim::{Dopri5, Dynamics, ZeroInput};
use eom_tape::TapeModel;

fn reference() -> serde_json::Value {
    let path = eom_tests::root().join("tests/data/rolling_reference.json");
    let text = std::fs::read_to_string(&path).expect("tests/data/rolling_reference.json");
    serde_json::from_str(&text).expect("valid JSON")
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().expect("an array").iter().map(|x| x.as_f64().expect("a number")).collect()
}

fn tape(name: &str) -> TapeModel {
    TapeModel::new(&eom_tests::derive(name)).expect("the model compiles")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// At every state of the reference: the dependent speeds eom solves, the rates of the
/// independent speeds by Kane's reduced equations, the rates of all the speeds by
/// Lagrange's equations with multipliers, and the energy, all equal SymPy's to 1e-10.
#[test]
fn rolling_models_match_sympy_kanes_method_with_dependent_speeds() {
    let data = reference();
    assert_eq!(data["generated_by"], "xtask/rolling_reference.py");
    for name in ["rolling_disc", "chaplygin_sleigh"] {
        let r = &data["models"][name];
        let eq = eom_tests::derive(name);
        let c = eq.constraints.as_ref().expect("constraints");
        let speeds: Vec<String> = eq.state.names(&eq.system.exprs)[eq.dof()..].to_vec();
        let dependent: Vec<&str> = c.dependent.iter().map(|&k| speeds[k].as_str()).collect();
        let want: Vec<&str> =
            r["dependent"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
        assert_eq!(dependent, want, "{name}: the dependent speeds eom chose");
        let model = TapeModel::new(&eq).unwrap();
        for (k, s) in r["states"].as_array().unwrap().iter().enumerate() {
            let mut x = numbers(&s["q"]);
            x.extend(numbers(&s["u_independent"]));
            let u_dep = numbers(&s["u_dependent"]);
            let u_dot = numbers(&s["u_dot"]);
            let all = model.speeds(&x);
            for (j, &d) in c.dependent.iter().enumerate() {
                assert!(close(all[d], u_dep[j], 1e-10), "{name} state {k}: {}", speeds[d]);
            }
            let ind = c.independent(speeds.len());
            let mut acc = vec![0.0; ind.len()];
            assert!(model.accelerations(&x, &[], &mut acc), "{name} state {k}");
            for (j, &i) in ind.iter().enumerate() {
                assert!(
                    close(acc[j], u_dot[i], 1e-10),
                    "{name} state {k}: rate of {}: eom {} SymPy {}",
                    speeds[i],
                    acc[j],
                    u_dot[i]
                );
            }
            let (all_rates, _) = model.multipliers(&x, &[]).expect("multipliers");
            for (i, (&a, &b)) in all_rates.iter().zip(&u_dot).enumerate() {
                assert!(close(a, b, 1e-10), "{name} state {k}: multipliers' rate of {}", speeds[i]);
            }
            let e = s["energy"].as_f64().unwrap();
            assert!(close(model.energy(&x), e, 1e-12), "{name} state {k}: energy");
        }
    }
}

/// Lagrange's equations and Kane's method give the same free equations and the same
/// constraints.
#[test]
fn lagrange_and_kane_agree_on_constrained_models() {
    for name in ["rolling_disc", "chaplygin_sleigh"] {
        let sys = eom_model::load_file(&eom_tests::model_path(name)).unwrap();
        let (l, k) = (lagrange(&sys).unwrap(), kane(&sys).unwrap());
        assert!(compare(&l, &k).equal, "{name}");
        let (cl, ck) = (l.constraints.as_ref().unwrap(), k.constraints.as_ref().unwrap());
        assert_eq!(cl.dependent, ck.dependent);
        let (el, ek) = (&l.system.exprs, &k.system.exprs);
        for (a, b) in cl.matrix.iter().flatten().zip(ck.matrix.iter().flatten()) {
            assert_eq!(el.to_text(*a), ek.to_text(*b), "{name}: A (both canonical)");
        }
    }
}

/// A leaning, spinning, turning disc conserves `K + Π` (the rolling constraints do no
/// work) and keeps rolling: its contact point moves with the material point's zero
/// velocity, `ẋ = r φ̇ cos ψ`, `ẏ = r φ̇ sin ψ`.
#[test]
fn the_rolling_disc_conserves_energy() {
    let model = tape("rolling_disc");
    let x0 = [0.0, 0.0, 0.0, 0.3, 0.0, 1.0, -0.5, 6.0];
    let e0 = model.energy(&x0);
    let sol =
        Dopri5::new().with_rtol(1e-10).with_atol(1e-10).solve(&model, &ZeroInput, 0.0, 3.0, &x0);
    let sol = sol.expect("the run completes");
    let drift = sol.states().map(|x| (model.energy(x) - e0).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-7 * e0.abs(), "energy drift {drift:e} of {e0}");
    let r = 0.3;
    for x in sol.states() {
        let u = model.speeds(x);
        let (psi, phid) = (x[2], u[4]);
        assert!((u[0] - r * phid * psi.cos()).abs() < 1e-9);
        assert!((u[1] - r * phid * psi.sin()).abs() < 1e-9);
    }
}

/// Steady circular rolling: at a lean `θ` and turn rate `Ω`, the spin rate `φ̇` that
/// solves `(m r²/4) Ω² sin θ cos θ − (3 m r²/2) Ω cos θ (φ̇ + Ω sin θ) − m g r sin θ = 0`
/// (the closed form the reference script checks with SymPy) keeps the lean, the rates and
/// the contact point's circle of radius `r φ̇ / Ω`.
#[test]
fn steady_circular_rolling_keeps_its_circle() {
    let (r, g) = (0.3, 9.81);
    let model = tape("rolling_disc");
    let (theta, omega) = (0.35_f64, 1.7_f64);
    let (s, c) = theta.sin_cos();
    let phid = (r / 4.0 * omega * omega * s * c - g * s) / (1.5 * r * omega * c) - omega * s;
    let x0 = [0.0, 0.0, 0.0, theta, 0.0, omega, 0.0, phid];
    let sol =
        Dopri5::new().with_rtol(1e-11).with_atol(1e-11).solve(&model, &ZeroInput, 0.0, 4.0, &x0);
    let sol = sol.expect("the run completes");
    let radius = r * phid / omega;
    // The circle's centre: to the left of the heading x at ψ = 0 by the signed radius.
    let centre = [0.0, radius];
    for x in sol.states() {
        assert!((x[3] - theta).abs() < 1e-7, "lean {}", x[3]);
        assert!((x[5] - omega).abs() < 1e-7, "turn rate {}", x[5]);
        let d = ((x[0] - centre[0]).powi(2) + (x[1] - centre[1]).powi(2)).sqrt();
        assert!((d - radius.abs()).abs() < 1e-6, "distance {d} from the centre, radius {radius}");
    }
    // It has gone round more than once.
    assert!(sol.final_state()[2] > 6.5);
}

/// Upright rolling is stable above a critical spin rate (`g/(3r)` squared for a thin
/// disc, 3.3 rad/s here): well above, a small lean stays small; well below, the disc
/// falls over.
#[test]
fn fast_upright_rolling_stays_up_and_slow_falls() {
    let model = tape("rolling_disc");
    let run = |phid: f64, t: f64| {
        let x0 = [0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0, phid];
        let sol =
            Dopri5::new().with_rtol(1e-9).with_atol(1e-9).solve(&model, &ZeroInput, 0.0, t, &x0);
        sol.map(|s| s.states().map(|x| x[3].abs()).fold(0.0, f64::max))
    };
    let fast = run(10.0, 6.0).expect("fast rolling runs");
    assert!(fast < 0.1, "fast rolling leaned to {fast}");
    let slow = run(1.0, 1.0).expect("slow rolling runs");
    assert!(slow > 0.6, "slow rolling leaned only to {slow}");
}

/// The Chaplygin sleigh against its closed form: with `J = I + m a²`, `u̇ = a w²`,
/// `ẇ = −(m a / J) u w`, so `m u² + J w² = m U²` and `u = U tanh(k t + c)`,
/// `w = sqrt(m/J) U sech(k t + c)` (`k = a m U / J`), and the heading turns by
/// `θ = sqrt(m/J) U / k · (gd(k t + c) − gd(c))`, `gd` the Gudermannian.
#[test]
fn the_chaplygin_sleigh_follows_its_closed_form() {
    let (m, i, a) = (1.5_f64, 0.04_f64, 0.25_f64);
    let j = i + m * a * a;
    let model = tape("chaplygin_sleigh");
    let (u0, w0) = (0.2_f64, 2.0_f64);
    let x0 = [0.0, 0.0, 0.0, u0, w0];
    let sol =
        Dopri5::new().with_rtol(1e-11).with_atol(1e-11).solve(&model, &ZeroInput, 0.0, 5.0, &x0);
    let sol = sol.expect("the run completes");
    let big_u = (u0 * u0 + j / m * w0 * w0).sqrt();
    let k = a * m * big_u / j;
    let c = (u0 / big_u).atanh();
    let gd = |x: f64| x.sinh().atan();
    for (t, x) in sol.times().iter().copied().zip(sol.states()) {
        let z = k * t + c;
        let (u, w) = (big_u * z.tanh(), (m / j).sqrt() * big_u / z.cosh());
        let theta = (m / j).sqrt() * big_u / k * (gd(z) - gd(c));
        assert!((x[3] - u).abs() < 1e-7, "u at t = {t}: {} against {u}", x[3]);
        assert!((x[4] - w).abs() < 1e-7, "w at t = {t}: {} against {w}", x[4]);
        assert!((x[2] - theta).abs() < 1e-7, "theta at t = {t}: {} against {theta}", x[2]);
    }
    // The state holds the independent speeds only.
    assert_eq!(model.state_names(), ["x", "y", "theta", "u", "w"]);
}

/// The same disc with its frame given as one sequence of three rotations and its centre
/// by a position (no lean frame to read the contact direction off): eom writes the contact
/// with `s = |a × z|` as a square root, and the motion is the same.
#[test]
fn a_disc_without_a_lean_frame_rolls_the_same() {
    let text = std::fs::read_to_string(eom_tests::model_path("rolling_disc")).unwrap();
    let text = text
        .replace(
            "[[frames]]\nname = \"L\"\nrotations = [[\"z\", \"psi\"], [\"x\", \"theta\"]]\ndescription",
            "# description",
        )
        .replace(
            "name = \"D\"\nparent = \"L\"\nrotations = [[\"y\", \"phi\"]]",
            "name = \"D\"\nrotations = [[\"z\", \"psi\"], [\"x\", \"theta\"], [\"y\", \"phi\"]]",
        )
        .replace("frame = \"L\"\ndescription = \"The disc's centre\"", "description = \"unused\"")
        .replace(
            "at = \"G\"",
            "position = [\"x + r*sin(psi)*sin(theta)\", \"y - r*cos(psi)*sin(theta)\", \"r*cos(theta)\"]",
        );
    let eq = eom_model::derive_str(&text, "one_frame.toml", eom_mech::Method::Kane)
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    let c = eq.constraints.as_ref().unwrap();
    let ex = &eq.system.exprs;
    assert!(c.rows.iter().any(|r| ex.to_text(r.expression).contains("sqrt")), "the general way");
    let (one, lean) = (TapeModel::new(&eq).unwrap(), tape("rolling_disc"));
    let data = reference();
    for s in data["models"]["rolling_disc"]["states"].as_array().unwrap() {
        let mut x = numbers(&s["q"]);
        x.extend(numbers(&s["u_independent"]));
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        assert!(one.accelerations(&x, &[], &mut a) && lean.accelerations(&x, &[], &mut b));
        for k in 0..3 {
            assert!(close(a[k], b[k], 1e-10), "{a:?} against {b:?}");
        }
    }
}

/// The robot at planar states of `wheel_rod_motor.toml` (the paper's b = 1): heading 0, no
/// turning, the wheels together, each motor half the torque. The planar x–y plane is the
/// robot's x–z plane seen from −y, so the rod's angle and the torque change sign (`φ = −pitch`,
/// `T = −(T_l + T_r)`) and the planar wheel angle `ψ = −x/r` is the robot's wheel angle
/// `x/r` turned the other way.
fn robot_against_planar(robot: &TapeModel, planar: &TapeModel) {
    let r = 0.1;
    let mut seed = 7_u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..6 {
        let (x, phi, xd, phid, t) = (next(), 0.8 * next(), 2.0 * next(), 2.0 * next(), next());
        let mut p = [0.0; 2];
        assert!(planar.accelerations(&[x, phi, xd, phid], &[t], &mut p));
        let state = [x, 0.0, 0.0, -phi, x / r, x / r, -phid, xd / r, xd / r];
        let mut a = [0.0; 3];
        assert!(robot.accelerations(&state, &[-t / 2.0, -t / 2.0], &mut a));
        assert!(close(a[0], -p[1], 1e-10), "pitch: {} against {}", a[0], -p[1]);
        assert!(close(a[1], p[0] / r, 1e-10) && close(a[2], p[0] / r, 1e-10), "wheels");
        let (all, _) = robot.multipliers(&state, &[-t / 2.0, -t / 2.0]).unwrap();
        assert!(close(all[0], p[0], 1e-10) && all[1].abs() < 1e-10 && all[2].abs() < 1e-10);
    }
}

/// The paper's point in space: the robot whose motors' stators sit on the body reduces to
/// `wheel_rod_motor.toml` (b = 1), and the same robot with the torques on the wheels alone
/// to `wheel_rod.toml` (b = 0).
#[test]
fn the_two_wheeled_robot_reduces_to_the_papers_planar_models() {
    robot_against_planar(&tape("two_wheeled_robot"), &tape("wheel_rod_motor"));
    let text = std::fs::read_to_string(eom_tests::model_path("two_wheeled_robot")).unwrap();
    assert_eq!(text.matches("reaction = \"body\"\n").count(), 2);
    let wheels_alone = text.replace("reaction = \"body\"\n", "");
    let eq = eom_model::derive_str(&wheels_alone, "b0.toml", eom_mech::Method::Lagrange).unwrap();
    robot_against_planar(&TapeModel::new(&eq).unwrap(), &tape("wheel_rod"));
}

/// Two wheels on one axle state the same sideways condition: eom keeps three of the four
/// rows, says which it dropped, and the motion it integrates keeps all four.
#[test]
fn the_robots_redundant_row_is_dropped_and_still_holds() {
    let eq = eom_tests::derive("two_wheeled_robot");
    let c = eq.constraints.as_ref().unwrap();
    let names: Vec<&str> = c.rows.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["left_rolling", "left_sideways", "right_rolling"]);
    assert_eq!(c.redundant.len(), 1);
    assert_eq!(c.redundant[0].name, "right_sideways");
    let text = eom_report::text(&eq);
    assert!(text.contains("# constraint[right_sideways] is implied by the others (dropped)"));
    // Driving and turning: unequal torques.
    let model = TapeModel::new(&eq).unwrap();
    let input = |_t: f64, _x: &[f64], u: &mut [f64]| u.copy_from_slice(&[0.08, -0.02]);
    let x0 = [0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 0.0, 0.0];
    let sol = Dopri5::new().with_rtol(1e-10).with_atol(1e-10);
    let sol = sol.solve(&model, &eom_sim::FnInput(input), 0.0, 1.0, &x0).unwrap();
    let (r, d) = (0.1, 0.2);
    for x in sol.states() {
        let u = model.speeds(x);
        let (h, forward) = (x[2], u[0] * x[2].cos() + u[1] * x[2].sin());
        // Each wheel's contact: forward speed r φ̇ at the wheel, none sideways.
        assert!((forward - d * u[2] - r * u[4]).abs() < 1e-9, "left wheel rolls");
        assert!((forward + d * u[2] - r * u[5]).abs() < 1e-9, "right wheel rolls");
        assert!((u[1] * h.cos() - u[0] * h.sin()).abs() < 1e-9, "no sideways slip");
    }
    assert!(sol.final_state()[2] < -0.05, "it turns right: heading {}", sol.final_state()[2]);
}

/// The generated code of the constrained models (`crates/eom-models`, `no_std`) computes
/// what the tape does: the dependent speeds, `ẋ = [q̇, u̇_i]` and the energy, at the
/// reference states (and the robot with torques).
#[test]
fn generated_constrained_code_matches_the_tape() {
    use eom_models::{chaplygin_sleigh, four_bar, rolling_disc, two_wheeled_robot};
    let data = reference();
    let check = |name: &str, x: &[f64], u: &[f64], rhs: &[f64], speeds: &[f64], energy: f64| {
        let model = tape(name);
        let mut dx = vec![0.0; model.n_states()];
        model.rhs(0.0, x, u, &mut dx);
        for (k, (a, b)) in rhs.iter().zip(&dx).enumerate() {
            assert!(close(*a, *b, 1e-11), "{name}: ẋ[{k}] generated {a} tape {b}");
        }
        for (a, b) in speeds.iter().zip(model.speeds(x)) {
            assert!(close(*a, b, 1e-12), "{name}: speeds");
        }
        assert!(close(energy, model.energy(x), 1e-12), "{name}: energy");
    };
    for s in data["models"]["rolling_disc"]["states"].as_array().unwrap() {
        let mut x = numbers(&s["q"]);
        x.extend(numbers(&s["u_independent"]));
        let xs: [f64; rolling_disc::NX] = x.clone().try_into().unwrap();
        let m = rolling_disc::RollingDisc::default();
        check("rolling_disc", &x, &[], &m.rhs(&xs, &[]), &m.speeds(&xs), m.energy(&xs));
    }
    for s in data["models"]["chaplygin_sleigh"]["states"].as_array().unwrap() {
        let mut x = numbers(&s["q"]);
        x.extend(numbers(&s["u_independent"]));
        let xs: [f64; chaplygin_sleigh::NX] = x.clone().try_into().unwrap();
        let m = chaplygin_sleigh::ChaplyginSleigh::default();
        check("chaplygin_sleigh", &x, &[], &m.rhs(&xs, &[]), &m.speeds(&xs), m.energy(&xs));
    }
    let x = [0.3, -0.2, 0.7, 0.2, 1.0, -2.0, 0.5, 3.0, -1.0];
    let u = [0.4, -0.1];
    let m = two_wheeled_robot::TwoWheeledRobot::default();
    check("two_wheeled_robot", &x, &u, &m.rhs(&x, &u), &m.speeds(&x), m.energy(&x));
    let mut x = vec![0.6, 0.3, 0.8, 0.7];
    let closed = tape("four_bar");
    closed.complete_configuration(&mut x).unwrap();
    let xs: [f64; four_bar::NX] = x.clone().try_into().unwrap();
    let m = four_bar::FourBar::default();
    check("four_bar", &x, &[0.2], &m.rhs(&xs, &[0.2]), &m.speeds(&xs), m.energy(&xs));
    let q: [f64; four_bar::N] = x[..3].try_into().unwrap();
    for (a, (_, b)) in m.configuration(&q).iter().zip(closed.configuration_residuals(&x)) {
        assert!((a - b).abs() < 1e-14 && a.abs() < 1e-12);
    }
    // In f32 too: the generated code is generic over the float type.
    let m32 = rolling_disc::RollingDisc::<f32> {
        params: rolling_disc::Params { m: 2.0, r: 0.3, g: 9.81 },
    };
    let dx = m32.rhs(&[0.1, 0.2, 0.3, 0.2, 0.0, 1.0, -0.5, 6.0], &[]);
    let d64 =
        rolling_disc::RollingDisc::default().rhs(&[0.1, 0.2, 0.3, 0.2, 0.0, 1.0, -0.5, 6.0], &[]);
    for (a, b) in dx.iter().zip(d64) {
        assert!((f64::from(*a) - b).abs() < 1e-4 * (1.0 + b.abs()));
    }
}

/// The two-wheeled robot against SymPy's `KanesMethod` with dependent speeds, derived
/// independently in `xtask/sympy_robot.py` (its `--write` checked in the numbers).
#[test]
fn the_two_wheeled_robot_matches_sympy() {
    let path = eom_tests::root().join("tests/data/two_wheeled_robot_sympy.json");
    let data: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(data["generated_by"], "xtask/sympy_robot.py --write");
    let mut x = numbers(&data["q"]);
    x.extend(numbers(&data["u_independent"]));
    let (u, want) = (numbers(&data["inputs"]), numbers(&data["rates_independent"]));
    let model = tape("two_wheeled_robot");
    let mut a = [0.0; 3];
    assert!(model.accelerations(&x, &u, &mut a));
    for k in 0..3 {
        assert!(close(a[k], want[k], 1e-12), "{a:?} against SymPy's {want:?}");
    }
}

/// A one-coordinate system in a closure, for the four-bar's closed form.
struct Ode<F: Fn(&[f64], &mut [f64])>(usize, F);

impl<F: Fn(&[f64], &mut [f64])> Dynamics for Ode<F> {
    fn n_states(&self) -> usize {
        self.0
    }
    fn n_inputs(&self) -> usize {
        0
    }
    fn rhs(&self, _t: f64, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        (self.1)(x, dx)
    }
}

/// The four-bar as a parallelogram (crank = rocker, coupler = ground): the coupler only
/// translates, `θ₂ = 0`, `θ₃ = θ₁`, and the crank is a pendulum of inertia
/// `J = (m₁ + m₃) a²/3 + m₂ a²` under the weight `(m₁/2 + m₃/2 + m₂) g a sin θ₁` (its angle
/// from the downward vertical). The
/// constrained motion eom integrates (three coordinates, one independent speed, the loop
/// closed from a guess) follows that one-coordinate equation, and the loop stays closed.
#[test]
fn the_four_bar_follows_its_closed_form_and_its_loop_closes() {
    let (m1, m2, m3, a, g) = (0.5, 1.0, 0.5, 0.3, 9.81);
    let model = tape("four_bar");
    // θ₃ given as a guess on the parallelogram's branch, θ₂ as one where the coupler and
    // the rocker line up (Newton's matrix singular there: the damped step goes on).
    let mut x0 = vec![0.57, 0.3, 0.3, 0.0];
    assert!(model.complete_configuration(&mut x0).is_ok());
    assert!(x0[1].abs() < 1e-12 && (x0[2] - 0.57).abs() < 1e-12, "closed at {x0:?}");
    let dopri = || Dopri5::new().with_rtol(1e-11).with_atol(1e-11);
    let sol = dopri().solve(&model, &ZeroInput, 0.0, 3.0, &x0).unwrap();
    let j = (m1 + m3) * a * a / 3.0 + m2 * a * a;
    let weight = (m1 / 2.0 + m3 / 2.0 + m2) * g * a;
    let pendulum = Ode(2, |x: &[f64], dx: &mut [f64]| {
        dx[0] = x[1];
        dx[1] = -weight * x[0].sin() / j;
    });
    let times = sol.times().to_vec();
    let closed =
        dopri().with_sample_times(times).solve(&pendulum, &ZeroInput, 0.0, 3.0, &[0.57, 0.0]);
    let closed = closed.unwrap();
    for (x, y) in sol.states().zip(closed.states()) {
        assert!((x[0] - y[0]).abs() < 1e-7 && (x[3] - y[1]).abs() < 1e-6, "{x:?} against {y:?}");
        for (name, r) in model.configuration_residuals(x) {
            assert!(r.abs() < 1e-9, "{name} drifts to {r}");
        }
    }
}

/// A general four-bar (no two links alike), unforced: the loop closes from a guess,
/// stays closed along a run, and the energy is conserved.
#[test]
fn a_general_four_bar_keeps_its_loop_and_its_energy() {
    let text = std::fs::read_to_string(eom_tests::model_path("four_bar")).unwrap();
    let text = text
        .replace(
            "value = 0.6\nunit = \"m\"\ndescription = \"Length of the coupler\"",
            "value = 0.7\nunit = \"m\"\ndescription = \"Length of the coupler\"",
        )
        .replace(
            "value = 0.3\nunit = \"m\"\ndescription = \"Length of the rocker\"",
            "value = 0.45\nunit = \"m\"\ndescription = \"Length of the rocker\"",
        );
    let eq = eom_model::derive_str(&text, "general.toml", eom_mech::Method::Lagrange).unwrap();
    let model = TapeModel::new(&eq).unwrap();
    let mut x0 = vec![1.2, 0.2, 1.5, 3.0];
    let steps = model.complete_configuration(&mut x0).expect("the loop closes");
    assert!(steps > 0);
    let e0 = model.energy(&x0);
    let sol = Dopri5::new().with_rtol(1e-11).with_atol(1e-11);
    let sol = sol.solve(&model, &ZeroInput, 0.0, 2.0, &x0).unwrap();
    for x in sol.states() {
        assert!((model.energy(x) - e0).abs() < 1e-7 * (1.0 + e0.abs()), "energy");
        for (name, r) in model.configuration_residuals(x) {
            assert!(r.abs() < 1e-8, "{name} drifts to {r}");
        }
    }
    // No solution near a guess that cannot close: the links too short to reach.
    let far = text.replace(
        "value = 0.6\nunit = \"m\"\ndescription = \"Distance between the ground pivots\"",
        "value = 3.0\nunit = \"m\"\ndescription = \"Distance between the ground pivots\"",
    );
    let eq = eom_model::derive_str(&far, "far.toml", eom_mech::Method::Lagrange).unwrap();
    let e = TapeModel::new(&eq).unwrap().complete_configuration(&mut [0.5, 0.5, 0.5, 0.0]);
    let e = e.unwrap_err();
    assert!(e.residual.abs() > 0.1 && e.solved_for == ["theta_2", "theta_3"], "{e:?}");
}

/// The multipliers of Lagrange's equations with multipliers are the friction forces of
/// the ground on the wheel along its rolling direction and sideways: in steady circular
/// rolling the only horizontal force on the disc is the centripetal one,
/// `m Ω² (R + r sin θ)` sideways toward the circle's centre (`R = r φ̇ / Ω`, the centre of
/// mass `r sin θ` inside the contact's circle), and none along the rolling direction.
#[test]
fn steady_rolling_needs_the_centripetal_friction() {
    let (m, r, g) = (2.0, 0.3, 9.81);
    let model = tape("rolling_disc");
    for (theta, omega) in [(0.35_f64, 1.7_f64), (-0.5, -2.4), (0.2, -0.8)] {
        let (s, c) = theta.sin_cos();
        let phid = (r / 4.0 * omega * omega * s * c - g * s) / (1.5 * r * omega * c) - omega * s;
        let x0 = [0.0, 0.0, 0.0, theta, 0.0, omega, 0.0, phid];
        let (rates, lambda) = model.multipliers(&x0, &[]).unwrap();
        assert!(rates[2..].iter().all(|a| a.abs() < 1e-9), "steady: {rates:?}");
        let radius = r * phid / omega;
        let want = m * omega * omega * (radius + r * s);
        assert!(lambda[0].abs() < 1e-9, "no force along the rolling direction: {lambda:?}");
        assert!(close(lambda[1], want, 1e-9), "sideways {} against {want}", lambda[1]);
    }
    assert_eq!(model.constraint_names(), ["rim_rolling", "rim_sideways"]);
}

/// A disc whose centre's height is a coordinate of its own, `z`: eom adds the contact-height
/// constraint `z − r cos θ = 0`, solves `z` where a motion starts, and the disc rolls as
/// `rolling_disc.toml` does; the height row's multiplier is the normal force (`m g` in
/// steady rolling, where the centre keeps its height).
#[test]
fn a_free_centre_gets_the_contact_height_constraint() {
    let text = std::fs::read_to_string(eom_tests::model_path("rolling_disc")).unwrap();
    let text = text
        .replacen(
            "[[coordinates]]\nname = \"psi\"",
            "[[coordinates]]\nname = \"z\"\nunit = \"m\"\ndescription = \"Height of the centre\"\n\n[[coordinates]]\nname = \"psi\"",
            1,
        )
        .replace(
            "at = \"G\"",
            "position = [\"x + r*sin(psi)*sin(theta)\", \"y - r*cos(psi)*sin(theta)\", \"z\"]",
        );
    let eq = eom_model::derive_str(&text, "free_z.toml", eom_mech::Method::Kane).unwrap();
    let c = eq.constraints.as_ref().unwrap();
    assert_eq!(c.configuration.len(), 1);
    assert_eq!(c.configuration[0].0, "rim_height");
    assert_eq!(eq.system.exprs.to_text(c.configuration[0].1), "-r*cos(theta) + z");
    assert!(eom_report::text(&eq).contains("configuration[rim_height]: -r*cos(theta) + z = 0"));
    let (free, lean) = (TapeModel::new(&eq).unwrap(), tape("rolling_disc"));
    let data = reference();
    for s in data["models"]["rolling_disc"]["states"].as_array().unwrap() {
        let q = numbers(&s["q"]);
        let mut x = vec![q[0], q[1], 0.0, q[2], q[3], q[4]];
        x.extend(numbers(&s["u_independent"]));
        free.complete_configuration(&mut x).unwrap();
        assert!((x[2] - 0.3 * q[3].cos()).abs() < 1e-12, "z solved");
        let mut y = q.clone();
        y.extend(numbers(&s["u_independent"]));
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        assert!(free.accelerations(&x, &[], &mut a) && lean.accelerations(&y, &[], &mut b));
        for k in 0..3 {
            assert!(close(a[k], b[k], 1e-10), "{a:?} against {b:?}");
        }
    }
    // Steady rolling: the normal force carries the weight.
    let (m, r, g, theta, omega) = (2.0, 0.3, 9.81, 0.35_f64, 1.7_f64);
    let (s, cth) = theta.sin_cos();
    let phid = (r / 4.0 * omega * omega * s * cth - g * s) / (1.5 * r * omega * cth) - omega * s;
    let mut x = vec![0.0, 0.0, 0.0, 0.0, theta, 0.0, omega, 0.0, phid];
    free.complete_configuration(&mut x).unwrap();
    let (_, lambda) = free.multipliers(&x, &[]).unwrap();
    assert_eq!(free.constraint_names(), ["rim_rolling", "rim_sideways", "rim_height"]);
    assert!(close(lambda[2], m * g, 1e-10), "normal force {} against m g", lambda[2]);
    assert!(close(lambda[1], m * omega * omega * (r * phid / omega + r * s), 1e-9));
}

/// Linearized where it hangs, the parallelogram four-bar oscillates at the closed form's
/// `ω = sqrt((m₁/2 + m₃/2 + m₂) g a / J)`; the robot balancing upright has the unstable
/// pitch mode of the paper's b = 1 model it reduces to.
#[test]
fn constrained_models_linearize_at_their_equilibria() {
    use eom_control::LinearSystem;
    let (m1, m2, m3, a, g) = (0.5_f64, 1.0_f64, 0.5_f64, 0.3_f64, 9.81_f64);
    let model = tape("four_bar");
    let mut x = vec![0.0, 0.2, 0.1, 0.0];
    model.complete_configuration(&mut x).unwrap();
    let lin = LinearSystem::linearize(&model, &x, &[0.0]).unwrap();
    let j = (m1 + m3) * a * a / 3.0 + m2 * a * a;
    let omega = ((m1 / 2.0 + m3 / 2.0 + m2) * g * a / j).sqrt();
    let largest = lin.eigenvalues().iter().map(|p| p.im.abs()).fold(0.0, f64::max);
    assert!((largest - omega).abs() < 1e-6 * omega, "{largest} against {omega}");
    let robot = LinearSystem::linearize(&tape("two_wheeled_robot"), &[0.0; 9], &[0.0, 0.0]);
    let planar = LinearSystem::linearize(&tape("wheel_rod_motor"), &[0.0; 4], &[0.0]);
    let unstable = |s: &LinearSystem| s.eigenvalues().iter().map(|p| p.re).fold(0.0, f64::max);
    let (r, p) = (unstable(&robot.unwrap()), unstable(&planar.unwrap()));
    assert!(r > 1.0 && (r - p).abs() < 1e-6 * p, "robot {r} against planar {p}");
}

/// The generated Jacobians of the constrained models against central differences of their
/// generated `rhs`, at states off every equilibrium (with inputs where a model has them).
#[test]
fn generated_constrained_jacobians_match_central_differences() {
    use eom_models::{chaplygin_sleigh, four_bar, rolling_disc, two_wheeled_robot};
    fn check<const NX: usize, const NU: usize>(
        name: &str,
        rhs: impl Fn(&[f64; NX], &[f64; NU]) -> [f64; NX],
        jacobians: impl Fn(&[f64; NX], &[f64; NU]) -> ([[f64; NX]; NX], [[f64; NU]; NX]),
        x: [f64; NX],
        u: [f64; NU],
    ) {
        let (ja, jb) = jacobians(&x, &u);
        let h = 1e-6;
        for k in 0..NX {
            let (mut xp, mut xm) = (x, x);
            xp[k] += h;
            xm[k] -= h;
            let (fp, fm) = (rhs(&xp, &u), rhs(&xm, &u));
            for i in 0..NX {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    (ja[i][k] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{name}: ∂ẋ{i}/∂x{k} {} against {fd}",
                    ja[i][k]
                );
            }
        }
        for w in 0..NU {
            let (mut up, mut um) = (u, u);
            up[w] += h;
            um[w] -= h;
            let (fp, fm) = (rhs(&x, &up), rhs(&x, &um));
            for i in 0..NX {
                let fd = (fp[i] - fm[i]) / (2.0 * h);
                assert!((jb[i][w] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "{name}: ∂ẋ{i}/∂u{w}");
            }
        }
    }
    let m = rolling_disc::RollingDisc::default();
    check(
        "rolling_disc",
        |x, u| m.rhs(x, u),
        |x, u| m.jacobians(x, u),
        [0.3, -0.2, 0.7, 0.4, 1.1, 1.3, -0.6, 4.0],
        [],
    );
    let m = chaplygin_sleigh::ChaplyginSleigh::default();
    check(
        "chaplygin_sleigh",
        |x, u| m.rhs(x, u),
        |x, u| m.jacobians(x, u),
        [0.3, -0.2, 0.7, 0.5, 1.5],
        [],
    );
    let m = two_wheeled_robot::TwoWheeledRobot::default();
    check(
        "two_wheeled_robot",
        |x, u| m.rhs(x, u),
        |x, u| m.jacobians(x, u),
        [0.3, -0.2, 0.7, 0.2, 1.0, -2.0, 0.5, 3.0, -1.0],
        [0.4, -0.1],
    );
    // The four-bar off its closed loop would not be a state: closed first.
    let mut x = vec![0.6, 0.3, 0.8, 0.7];
    tape("four_bar").complete_configuration(&mut x).unwrap();
    let m = four_bar::FourBar::default();
    check("four_bar", |x, u| m.rhs(x, u), |x, u| m.jacobians(x, u), x.try_into().unwrap(), [0.2]);
}
