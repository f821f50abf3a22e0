//! The generated `WheelRod::<f64>::rhs` against the paper's eq. (15) typed by hand (b = 0,
//! the same model), and the compiled tape evaluating the same right-hand side, side by
//! side in one run; plus `hand_model_rows`, eq. (15) typed by hand in the generated code's
//! arrangement, to tell what the arrangement costs from what the generator does.
//!
//! Every variant computes `ẋ` at the same 64 states per iteration; the conversions
//! between the generated state `[x, φ, ẋ, φ̇]` and the paper's `[φ, x, φ̇, ẋ]` are done
//! once, outside the timed loop. Before criterion runs, an interleaved measurement prints
//! the ratios to `hand_eq15` (robust on a shared, busy machine, where criterion's
//! one-after-the-other measurements drift with the load).
//!
//! ```sh
//! cargo bench -p eom-tests --bench rhs -- --warm-up-time 2 --measurement-time 5
//! ```

// `criterion::black_box` is deprecated in criterion 0.8 in favour of this one (the same function).
use std::hint::black_box;

use std::time::Instant;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group};
use eom_models::wheel_rod::WheelRod;
use eom_sym::{Symbol, Tape};
use eom_tests::paper_eq15;

/// Seeded states `[x, φ, ẋ, φ̇]` and torques, as in the tests' ranges.
fn points(n: usize) -> Vec<([f64; 4], [f64; 1])> {
    let mut s = 0x9e37_79b9_7f4a_7c15_u64;
    let mut uniform = |lo: f64, hi: f64| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
    };
    let pi = std::f64::consts::PI;
    (0..n)
        .map(|_| {
            let x = [uniform(-5.0, 5.0), uniform(-pi, pi), uniform(-5.0, 5.0), uniform(-5.0, 5.0)];
            (x, [uniform(-5.0, 5.0)])
        })
        .collect()
}

/// `rhs` of wheel_rod by the tape: `M` and `F` compiled, the 2×2 solve written out here
/// (as the generated code does), with the parameter values loaded as tape inputs.
struct TapeRhs {
    tape: Tape,
    inputs: Vec<f64>,
    scratch: Vec<f64>,
    out: [f64; 6],
}

impl TapeRhs {
    fn new() -> TapeRhs {
        let eq = eom_tests::derive("wheel_rod");
        let mut symbols: Vec<Symbol> =
            eq.system.parameters.iter().map(|p| p.quantity.symbol).collect();
        symbols.extend(eq.state.symbols());
        symbols.extend(eq.inputs());
        let mut roots: Vec<_> = eq.mass_matrix.iter().flatten().copied().collect();
        roots.extend(&eq.forcing);
        let tape = Tape::compile(&eq.system.exprs, &symbols, &roots).expect("compiles");
        let mut inputs: Vec<f64> = eq.system.parameters.iter().map(|p| p.value).collect();
        inputs.resize(symbols.len(), 0.0);
        let scratch = tape.new_scratch();
        TapeRhs { tape, inputs, scratch, out: [0.0; 6] }
    }

    #[inline]
    fn rhs(&mut self, x: &[f64; 4], u: &[f64; 1]) -> [f64; 4] {
        let np = self.inputs.len() - 5;
        self.inputs[np..np + 4].copy_from_slice(x);
        self.inputs[np + 4] = u[0];
        self.tape.eval(&self.inputs, &mut self.scratch, &mut self.out);
        let [m00, m01, m10, m11, f0, f1] = self.out;
        let inv = 1.0 / (m00 * m11 - m01 * m10);
        [x[2], x[3], (m11 * f0 - m01 * f1) * inv, (m00 * f1 - m10 * f0) * inv]
    }
}

/// Diagnostic: eq. (15) typed by hand again, but in the model file's arrangement, as the
/// generated code has it: rows and state `[x, φ]`, the x row eq. (8) divided by `r`
/// (`M_xx = Θw/r² + m_r + m_w`, `F_x = −T/r − m_r ℓ sin φ φ̇²`). Separates what the
/// arrangement costs from what the code generator does.
#[inline]
#[allow(non_snake_case)]
fn hand_model_rows(p: &paper_eq15::Params, x: &[f64; 4], u: &[f64; 1]) -> [f64; 4] {
    let paper_eq15::Params { m_r, theta_r, m_w, theta_w, l, r, g } = *p;
    let [_, phi, xdot, phidot] = *x;
    let T = u[0];
    let (s, c) = phi.sin_cos();
    let mxx = theta_w / (r * r) + m_r + m_w;
    let mxp = -m_r * l * c;
    let mpp = theta_r + m_r * l * l;
    let fx = -T / r - m_r * l * s * phidot * phidot;
    let fp = g * m_r * l * s;
    let inv_det = 1.0 / (mxx * mpp - mxp * mxp);
    [xdot, phidot, (mpp * fx - mxp * fp) * inv_det, (mxx * fp - mxp * fx) * inv_det]
}

fn bench(c: &mut Criterion) {
    let pts = points(64);
    // The same states in the paper's order [φ, x, φ̇, ẋ], converted once.
    let paper: Vec<([f64; 4], f64)> =
        pts.iter().map(|(x, u)| ([x[1], x[0], x[3], x[2]], u[0])).collect();
    let model = WheelRod::<f64>::default();
    let params = paper_eq15::TABLE_I;
    let mut tape = TapeRhs::new();

    // The three agree before anything is timed.
    for ((x, u), (z, t)) in pts.iter().zip(&paper) {
        let g = model.rhs(x, u);
        let h = params.rhs_eq15(0.0, z, *t);
        let p = tape.rhs(x, u);
        let d = hand_model_rows(&params, x, u);
        for (a, b) in
            [(g[2], h[3]), (g[3], h[2]), (g[2], p[2]), (g[3], p[3]), (g[2], d[2]), (g[3], d[3])]
        {
            assert!((a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0), "{a} vs {b}");
        }
    }

    let mut group = c.benchmark_group("wheel_rod_rhs");
    group.throughput(Throughput::Elements(pts.len() as u64));
    group.bench_function(BenchmarkId::new("generated", pts.len()), |bch| {
        bch.iter(|| {
            for (x, u) in &pts {
                black_box(black_box(&model).rhs(black_box(x), black_box(u)));
            }
        })
    });
    group.bench_function(BenchmarkId::new("hand_eq15", pts.len()), |bch| {
        bch.iter(|| {
            for (z, t) in &paper {
                black_box(black_box(&params).rhs_eq15(0.0, black_box(z), black_box(*t)));
            }
        })
    });
    group.bench_function(BenchmarkId::new("hand_model_rows", pts.len()), |bch| {
        bch.iter(|| {
            for (x, u) in &pts {
                black_box(hand_model_rows(black_box(&params), black_box(x), black_box(u)));
            }
        })
    });
    group.bench_function(BenchmarkId::new("tape", pts.len()), |bch| {
        bch.iter(|| {
            for (x, u) in &pts {
                black_box(tape.rhs(black_box(x), black_box(u)));
            }
        })
    });
    group.finish();
}

/// The ratios of the variants to `hand_eq15` measured interleaved: short blocks of each,
/// in rotating order, many rounds, so that a busy machine slows all of them alike (criterion
/// measures one after the other, and on a shared machine the load changes in between).
/// Prints the median of the per-round ratios and the ratio of the fastest blocks.
fn interleaved() {
    const ROUNDS: usize = 301;
    const REPS: usize = 100;
    let pts = points(64);
    let paper: Vec<([f64; 4], f64)> =
        pts.iter().map(|(x, u)| ([x[1], x[0], x[3], x[2]], u[0])).collect();
    let model = WheelRod::<f64>::default();
    let params = paper_eq15::TABLE_I;
    let mut tape = TapeRhs::new();
    let mut run = |k: usize| -> f64 {
        let t = Instant::now();
        for _ in 0..REPS {
            match k {
                0 => {
                    for (z, t) in &paper {
                        black_box(black_box(&params).rhs_eq15(0.0, black_box(z), black_box(*t)));
                    }
                }
                1 => {
                    for (x, u) in &pts {
                        black_box(black_box(&model).rhs(black_box(x), black_box(u)));
                    }
                }
                2 => {
                    for (x, u) in &pts {
                        black_box(hand_model_rows(black_box(&params), black_box(x), black_box(u)));
                    }
                }
                _ => {
                    for (x, u) in &pts {
                        black_box(tape.rhs(black_box(x), black_box(u)));
                    }
                }
            }
        }
        t.elapsed().as_secs_f64()
    };
    let names = ["hand_eq15", "generated", "hand_model_rows", "tape"];
    let mut times = vec![Vec::with_capacity(ROUNDS); names.len()];
    for k in 0..names.len() {
        run(k); // warm-up
    }
    for round in 0..ROUNDS {
        for i in 0..names.len() {
            let k = (round + i) % names.len();
            times[k].push(run(k));
        }
    }
    let per_eval = |t: f64| t / (REPS * pts.len()) as f64 * 1e9;
    let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    println!("interleaved, {ROUNDS} rounds of {} evaluations per variant:", REPS * pts.len());
    for k in 0..names.len() {
        let mut ratios: Vec<f64> = times[k].iter().zip(&times[0]).map(|(a, b)| a / b).collect();
        ratios.sort_by(f64::total_cmp);
        println!(
            "  {:<16} fastest block {:6.2} ns/eval   {}/hand_eq15: median {:.3}, fastest/fastest {:.3}",
            names[k],
            per_eval(min(&times[k])),
            names[k],
            ratios[ROUNDS / 2],
            min(&times[k]) / min(&times[0]),
        );
    }
}

criterion_group!(benches, bench);

fn main() {
    interleaved();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
