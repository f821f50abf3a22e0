//! The generated module of a model with velocity constraints (`eom_mech::Constraints`):
//! `mass_matrix` and `forcing` of the free bodies over all `NS` speeds as for any model,
//! and besides them `constraints` (`A`, `b`), `constraint_acceleration` (`g` of
//! `A u̇ = g`), `speeds` (the dependent speeds solved from the state's independent ones)
//! and `accelerations` that reduce `M u̇ = F` to the independent speeds numerically:
//!
//! ```text
//! A_d [C β] = [−A_i g],  (Tᵀ M T) u̇_i = Tᵀ (F − M [0; β]),  u̇_d = C u̇_i + β,
//! ```
//!
//! with `T = [1; C]`. `A_d` is solved by LU with partial pivoting and `Tᵀ M T` by LDLᵀ, in
//! loops over the sizes `NC` and `NI`, so nothing divides by an entry of `A` that vanishes
//! somewhere (the trap of a symbolic solve). The state is `x = [q, u_i]`, `NX = N + NI`.

use std::fmt::Write;

use eom_mech::Constraints;
use eom_sym::Id;

use crate::emit::Emitter;
use crate::module::{Module, array, bindings, doc, matrix, used};

impl Module<'_> {
    fn constraints_of(&self) -> &Constraints {
        self.eq.constraints.as_ref().expect("a constrained model")
    }

    /// `NC`, `NI`, `DEPENDENT`, `INDEPENDENT`.
    pub(crate) fn constraint_constants(&mut self) {
        let c = self.constraints_of();
        let ns = self.eq.state.n_speeds();
        let (dep, ind) = (c.dependent.clone(), c.independent(ns));
        let list = |v: &[usize]| v.iter().map(usize::to_string).collect::<Vec<_>>().join(", ");
        let out = &mut self.out;
        doc(out, "Number of velocity constraints (independent rows of `A u = b`).");
        let _ = writeln!(out, "pub const NC: usize = {};", dep.len());
        doc(out, "Number of independent speeds, which the state holds.");
        let _ = writeln!(out, "pub const NI: usize = {};", ind.len());
        doc(out, "The dependent speeds, as indices into the speeds.");
        let _ = writeln!(out, "pub const DEPENDENT: [usize; NC] = [{}];", list(&dep));
        doc(out, "The independent speeds, as indices into the speeds.");
        let _ = writeln!(out, "pub const INDEPENDENT: [usize; NI] = [{}];", list(&ind));
    }

    /// `constraints`: `A(q)` and `b(q)`; `constraint_acceleration`: `g(q, s)`.
    pub(crate) fn constraint_functions(&mut self) {
        let c = self.constraints_of().clone();
        let (sn, sp) = (self.lay.size, self.lay.arg);
        let mut d =
            String::from("The velocity constraints `A(q) s = b(q)`, one row each:\n\n```text\n");
        for r in &c.rows {
            let _ =
                writeln!(d, "{}: {} = 0", r.name, crate::module::doc_text(&self.ex, r.expression));
        }
        d.push_str("```");
        doc(&mut self.out, &d);
        let mut roots: Vec<Id> = c.matrix.iter().flatten().copied().collect();
        roots.extend(&c.rhs);
        let ns = self.eq.state.n_speeds();
        let nc = c.rows.len();
        let header =
            format!("pub fn constraints(&self, q: &[F; N]) -> ([[F; {sn}]; NC], [F; NC]) {{");
        let codes = self.function_of_q(&header, &roots, None);
        let rows: Vec<Vec<String>> = codes[..nc * ns].chunks(ns).map(<[String]>::to_vec).collect();
        let _ = writeln!(self.out, "\n({}, {})\n}}", matrix(&rows), array(&codes[nc * ns..]));

        doc(
            &mut self.out,
            "`g(q, s)` of `A u̇ = g`: the constraints differentiated along the motion.",
        );
        let header = format!(
            "pub fn constraint_acceleration(&self, q: &[F; N], {sp}: &[F; {sn}]) -> [F; NC] {{"
        );
        let codes = self.function_of_q(&header, &c.acceleration, Some(sp));
        let _ = writeln!(self.out, "\n{}\n}}", array(&codes));
    }

    /// Writes `header`, the bindings `roots` need (of `q`, and of the speeds `speeds` names)
    /// and the lines that compute them; their codes, for the caller's return expression.
    fn function_of_q(&mut self, header: &str, roots: &[Id], speeds: Option<&str>) -> Vec<String> {
        let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
        let codes = em.emit(roots);
        let out = &mut self.out;
        let _ = writeln!(out, "{header}");
        let need = used(&self.ex, roots);
        out.push_str(&bindings(self.eq, &self.leaves, &need, "q", speeds, None, false));
        out.push_str(&em.lines.join("\n"));
        codes
    }

    /// `configuration`: the residuals `f(q)` of the configuration constraints, where the
    /// model has them (a closed loop's drift along a run).
    pub(crate) fn configuration_function(&mut self) {
        let c = self.constraints_of().clone();
        if c.configuration.is_empty() {
            return;
        }
        let mut d = String::from(
            "The residuals `f(q)` of the configuration constraints, zero where the loop closes:\n\n```text\n",
        );
        for (n, f) in &c.configuration {
            let _ = writeln!(d, "{n}: {} = 0", crate::module::doc_text(&self.ex, *f));
        }
        d.push_str("```");
        doc(&mut self.out, &d);
        let roots: Vec<Id> = c.configuration.iter().map(|f| f.1).collect();
        let header = format!("pub fn configuration(&self, q: &[F; N]) -> [F; {}] {{", roots.len());
        let codes = self.function_of_q(&header, &roots, None);
        let _ = writeln!(self.out, "\n{}\n}}", array(&codes));
    }

    /// `speeds`: all the speeds at the state, the dependent ones solved.
    pub(crate) fn dependent_speeds(&mut self) {
        let sn = self.lay.size;
        let out = &mut self.out;
        doc(
            out,
            "All the speeds at the state `x = [q, u_i]`: the independent ones as they are, the dependent ones solved from `A_d u_d = b − A_i u_i` (NaN where `A_d` is singular).",
        );
        let _ = writeln!(
            out,
            "pub fn speeds(&self, x: &[F; NX]) -> [F; {sn}] {{
let mut q = [F::zero(); N];
q.copy_from_slice(&x[..N]);
let (a, b) = self.constraints(&q);
let mut s = [F::zero(); {sn}];
for (j, &k) in INDEPENDENT.iter().enumerate() {{ s[k] = x[N + j]; }}
let mut ad = [[F::zero(); NC]; NC];
let mut rhs = [[F::zero(); 1]; NC];
for r in 0..NC {{
    for (j, &k) in DEPENDENT.iter().enumerate() {{ ad[r][j] = a[r][k]; }}
    let mut v = b[r];
    for &k in INDEPENDENT.iter() {{ v = v - a[r][k] * s[k]; }}
    rhs[r][0] = v;
}}
let ok = lu_solve(&mut ad, &mut rhs);
for (j, &k) in DEPENDENT.iter().enumerate() {{ s[k] = if ok {{ rhs[j][0] }} else {{ F::nan() }}; }}
s
}}"
        );
    }

    /// `accelerations`: the rates of all the speeds, the equations reduced to the
    /// independent ones numerically.
    pub(crate) fn constrained_accelerations(&mut self) {
        let sp = self.lay.arg;
        self.accelerations_with(
            "The rates of all the speeds at `(q, s)` with `s` satisfying the constraints: `M u̇ = F` reduced to the independent speeds, `(Tᵀ M T) u̇_i = Tᵀ (F − M [0; β])` with `T = [1; C]`, `A_d [C β] = [−A_i g]`, solved numerically (never a symbolic inverse), and `u̇_d = C u̇_i + β`.",
            &format!(
                "let (a, _) = self.constraints(q);\nlet g = self.constraint_acceleration(q, {sp});\nreduce(&eom_m, &eom_f, &a, &g)"
            ),
        );
    }

    /// `rhs`: `ẋ = [q̇, u̇_i]`.
    pub(crate) fn constrained_rhs(&mut self) {
        let eq = self.eq;
        let n = eq.state.n_coordinates();
        doc(
            &mut self.out,
            "The state-space right-hand side `ẋ = [q̇, u̇_i]` for the state `x = [q, u_i]`, the dependent speeds solved from the constraints.",
        );
        let _ = writeln!(
            self.out,
            "pub fn rhs(&self, x: &[F; NX], u: &[F; NU]) -> [F; NX] {{
let mut eom_q = [F::zero(); N];
eom_q.copy_from_slice(&x[..N]);
let eom_s = self.speeds(x);
let eom_a = self.accelerations(&eom_q, &eom_s, u);"
        );
        let items: Vec<String> = if self.lay.identity {
            (0..n).map(|i| format!("eom_s[{i}]")).collect()
        } else {
            let kinematic = &eq.state.kinematic;
            let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
            let codes = em.emit(kinematic);
            let need = used(&self.ex, kinematic);
            let out = &mut self.out;
            out.push_str(&bindings(
                eq,
                &self.leaves,
                &need,
                "(&eom_q)",
                Some("(&eom_s)"),
                None,
                false,
            ));
            out.push_str(&em.lines.join("\n"));
            out.push('\n');
            codes
        };
        let out = &mut self.out;
        let _ = writeln!(out, "let mut eom_dx = [F::zero(); NX];");
        for (i, e) in items.iter().enumerate() {
            let _ = writeln!(out, "eom_dx[{i}] = {e};");
        }
        let _ = writeln!(
            out,
            "for (j, &c) in INDEPENDENT.iter().enumerate() {{ eom_dx[N + j] = eom_a[c]; }}\neom_dx\n}}"
        );
    }

    /// `energy`: `K + Π` at the state, the dependent speeds solved.
    pub(crate) fn constrained_energy(&mut self) {
        doc(
            &mut self.out,
            "The total mechanical energy `K + Π` at the state `x = [q, u_i]`, the dependent speeds solved from the constraints.",
        );
        let _ = writeln!(
            self.out,
            "pub fn energy(&self, x: &[F; NX]) -> F {{ let mut q = [F::zero(); N]; q.copy_from_slice(&x[..N]); let s = self.speeds(x); self.kinetic_energy(&q, &s) + self.potential_energy(&q) }}"
        );
    }
}

/// The numeric solves of a constrained module: `lu_solve` (`A_d`) and `reduce` (the
/// reduced equations, LDLᵀ), generic over the sizes.
pub(crate) fn constrained_functions(sn: &str) -> String {
    format!(
        "#[doc = \" Solves `A X = B` in place by LU with partial pivoting (`X` into `b`); false where `A` is singular.\"]
#[allow(dead_code)]
fn lu_solve<F: Float, const R: usize, const K: usize>(a: &mut [[F; R]; R], b: &mut [[F; K]; R]) -> bool {{
    let mut scale = F::zero();
    for row in a.iter() {{ for &v in row.iter() {{ scale = scale.max(v.abs()); }} }}
    for col in 0..R {{
        let mut p = col;
        for r in col + 1..R {{ if a[r][col].abs() > a[p][col].abs() {{ p = r; }} }}
        let big = a[p][col].abs();
        if !(big > scale * F::from(1e-13).unwrap_or_else(F::zero)) || !big.is_finite() {{ return false; }}
        a.swap(p, col);
        b.swap(p, col);
        for r in col + 1..R {{
            let f = a[r][col] / a[col][col];
            for j in col..R {{ let v = a[col][j]; a[r][j] = a[r][j] - f * v; }}
            for j in 0..K {{ let v = b[col][j]; b[r][j] = b[r][j] - f * v; }}
        }}
    }}
    for r in (0..R).rev() {{
        for j in 0..K {{
            let mut v = b[r][j];
            for c in r + 1..R {{ v = v - a[r][c] * b[c][j]; }}
            b[r][j] = v / a[r][r];
        }}
    }}
    true
}}
#[doc = \" The rates of all the speeds from `M`, `F`, `A` and `g`: `C` and `β` from `A_d`, the reduced equations `(Tᵀ M T) u̇_i = Tᵀ (F − M [0; β])` by LDLᵀ, and `u̇_d = C u̇_i + β` (NaN where `A_d` or `Tᵀ M T` is singular).\"]
fn reduce<F: Float>(m: &[[F; {sn}]; {sn}], f: &[F; {sn}], a: &[[F; {sn}]; NC], g: &[F; NC]) -> [F; {sn}] {{
    let mut ad = [[F::zero(); NC]; NC];
    let mut cb = [[F::zero(); NI + 1]; NC];
    for r in 0..NC {{
        for (j, &k) in DEPENDENT.iter().enumerate() {{ ad[r][j] = a[r][k]; }}
        for (j, &k) in INDEPENDENT.iter().enumerate() {{ cb[r][j] = -a[r][k]; }}
        cb[r][NI] = g[r];
    }}
    if !lu_solve(&mut ad, &mut cb) {{ return [F::nan(); {sn}]; }}
    // T, column j: the independent speed j, and C[.][j] at the dependent ones.
    let mut t = [[F::zero(); NI]; {sn}];
    for (j, &k) in INDEPENDENT.iter().enumerate() {{ t[k][j] = F::one(); }}
    for (r, &k) in DEPENDENT.iter().enumerate() {{ for j in 0..NI {{ t[k][j] = cb[r][j]; }} }}
    // F − M β̂, then Tᵀ M T and Tᵀ (F − M β̂).
    let mut fb = *f;
    for i in 0..{sn} {{ for (r, &k) in DEPENDENT.iter().enumerate() {{ fb[i] = fb[i] - m[i][k] * cb[r][NI]; }} }}
    let mut mt = [[F::zero(); NI]; {sn}];
    for i in 0..{sn} {{ for j in 0..NI {{ let mut v = F::zero(); for k in 0..{sn} {{ v = v + m[i][k] * t[k][j]; }} mt[i][j] = v; }} }}
    let mut mr = [[F::zero(); NI]; NI];
    let mut fr = [F::zero(); NI];
    for i in 0..NI {{
        for j in 0..NI {{ let mut v = F::zero(); for k in 0..{sn} {{ v = v + t[k][i] * mt[k][j]; }} mr[i][j] = v; }}
        let mut v = F::zero();
        for k in 0..{sn} {{ v = v + t[k][i] * fb[k]; }}
        fr[i] = v;
    }}
    // LDLᵀ of the reduced matrix, then the substitutions.
    let mut l = [[F::zero(); NI]; NI];
    let mut d = [F::zero(); NI];
    for j in 0..NI {{
        let mut dj = mr[j][j];
        for k in 0..j {{ dj = dj - l[j][k] * l[j][k] * d[k]; }}
        d[j] = dj;
        l[j][j] = F::one();
        for i in j + 1..NI {{
            let mut v = mr[i][j];
            for k in 0..j {{ v = v - l[i][k] * l[j][k] * d[k]; }}
            l[i][j] = v / dj;
        }}
    }}
    let mut y = fr;
    for i in 0..NI {{ for k in 0..i {{ y[i] = y[i] - l[i][k] * y[k]; }} }}
    for i in 0..NI {{ y[i] = y[i] / d[i]; }}
    for i in (0..NI).rev() {{ for k in i + 1..NI {{ y[i] = y[i] - l[k][i] * y[k]; }} }}
    let mut rates = [F::zero(); {sn}];
    for (j, &k) in INDEPENDENT.iter().enumerate() {{ rates[k] = y[j]; }}
    for (r, &k) in DEPENDENT.iter().enumerate() {{
        let mut v = cb[r][NI];
        for j in 0..NI {{ v = v + cb[r][j] * y[j]; }}
        rates[k] = v;
    }}
    rates
}}
"
    )
}

/// The symbolic pieces of a constrained module's Jacobians (see
/// [`Module::constrained_jacobians`]).
struct Pieces {
    /// The locals of the symbols, the placeholders `eom_a[k]` and `eom_mu[r]` among them.
    leaves: std::collections::HashMap<eom_sym::Symbol, String>,
    /// For each of `y = [q, s]` (all coordinates, then all speeds), the derivative of the
    /// KKT right-hand side less `∂K/∂y z`: `∂F/∂y − (∂M/∂y) a − (∂A/∂y)ᵀ μ` (`NS`
    /// entries), then `∂g/∂y − (∂A/∂y) a` (`NC`).
    columns: Vec<Id>,
    /// `∂e/∂q_j` of the rows `e = A s − b`, for each coordinate in turn (`NC` each).
    rows_q: Vec<Id>,
    /// `∂F/∂w` for each input in turn (`NS` each).
    inputs: Vec<Id>,
    /// The kinematic equations' derivatives by `y`, for each equation in turn (`N + NS`
    /// each; empty where every kinematic equation is `q̇ᵢ = sᵢ`).
    kinematic: Vec<Id>,
}

impl Module<'_> {
    /// The pieces of the Jacobians, differentiated in the module's store.
    fn jacobian_pieces(&mut self) -> Pieces {
        use eom_sym::SymbolKind;
        let eq = self.eq;
        let c = self.constraints_of().clone();
        let (ns, nc) = (eq.state.n_speeds(), c.rows.len());
        let canonical = eq.form == eom_mech::Form::Canonical;
        let mut leaves = self.leaves.clone();
        let ex = &mut self.ex;
        let mut placeholder = |ex: &mut eom_sym::Exprs, name: String, local: String| {
            let s = ex.declare(&name, SymbolKind::Plain).expect("a reserved name");
            leaves.insert(s, local);
            ex.sym(s)
        };
        let a: Vec<Id> =
            (0..ns).map(|k| placeholder(ex, format!("eom_a{k}"), format!("eom_a[{k}]"))).collect();
        let mu: Vec<Id> = (0..nc)
            .map(|r| placeholder(ex, format!("eom_mu{r}"), format!("eom_mu[{r}]")))
            .collect();
        let form = |ex: &mut eom_sym::Exprs, e: Id| if canonical { ex.canonical(e) } else { e };
        let y: Vec<eom_sym::Symbol> =
            eq.state.coordinates.iter().chain(&eq.state.speeds).copied().collect();
        let mut columns = Vec::with_capacity(y.len() * (ns + nc));
        for &v in &y {
            for i in 0..ns {
                let mut terms = vec![ex.diff(eq.forcing[i], v)];
                for (&m, &ak) in eq.mass_matrix[i].iter().zip(&a) {
                    let dm = ex.diff(m, v);
                    let t = ex.mul2(dm, ak);
                    terms.push(ex.neg(t));
                }
                for (row, &mr) in c.matrix.iter().zip(&mu) {
                    let da = ex.diff(row[i], v);
                    let t = ex.mul2(da, mr);
                    terms.push(ex.neg(t));
                }
                let e = ex.add(&terms);
                columns.push(form(ex, e));
            }
            for (row, &gr) in c.matrix.iter().zip(&c.acceleration) {
                let mut terms = vec![ex.diff(gr, v)];
                for (&arow, &ak) in row.iter().zip(&a) {
                    let da = ex.diff(arow, v);
                    let t = ex.mul2(da, ak);
                    terms.push(ex.neg(t));
                }
                let e = ex.add(&terms);
                columns.push(form(ex, e));
            }
        }
        let mut rows_q = Vec::new();
        for &q in &eq.state.coordinates {
            for r in &c.rows {
                let d = ex.diff(r.expression, q);
                rows_q.push(form(ex, d));
            }
        }
        let mut inputs = Vec::new();
        for w in &eq.system.inputs {
            for i in 0..ns {
                let d = ex.diff(eq.forcing[i], w.symbol);
                inputs.push(form(ex, d));
            }
        }
        let mut kinematic = Vec::new();
        if !self.lay.identity {
            for &k in &eq.state.kinematic {
                for &v in &y {
                    let d = ex.diff(k, v);
                    kinematic.push(form(ex, d));
                }
            }
        }
        Pieces { leaves, columns, rows_q, inputs, kinematic }
    }

    /// `state_jacobian` and `input_jacobian` of a constrained module, exact: the motion's
    /// accelerations `a` and multipliers solve `K z = r`, `K = [M Aᵀ; A 0]`, `z = [a; μ]`,
    /// `r = [F; g]` (Lagrange's equations with multipliers, the same motion as the reduced
    /// equations), so `K ∂z/∂y = ∂r/∂y − (∂K/∂y) z` for each coordinate and speed `y`, the
    /// derivatives symbolic and the solves numeric; the state's speeds reach all the speeds
    /// through `∂u_i/∂u_i = 1`, `∂u_d/∂u_i = C` and `∂u_d/∂q = −A_d⁻¹ ∂(A s − b)/∂q`.
    pub(crate) fn constrained_jacobians(&mut self) {
        let p = self.jacobian_pieces();
        let eq = self.eq;
        let sn = self.lay.size;
        let (ns, nc) = (eq.state.n_speeds(), self.constraints_of().rows.len());
        let mut em = Emitter::new(&self.ex, p.leaves.clone(), &self.prefix);
        let cols = em.emit(&p.columns);
        let rows_q = em.emit(&p.rows_q);
        let kin = em.emit(&p.kinematic);
        let inputs = em.emit(&p.inputs);
        let mut roots: Vec<Id> = p.columns.clone();
        roots.extend(&p.rows_q);
        roots.extend(&p.kinematic);
        roots.extend(&p.inputs);
        let mut need = used(&self.ex, &roots);
        need.retain(|s| !p.leaves[s].starts_with("eom_"));
        let out = &mut self.out;
        doc(
            out,
            "The Jacobians `∂ẋ/∂x` and `∂ẋ/∂u` of [`Self::rhs`] at `(x, u)` (rows by state; exact: the derivatives symbolic, the solves of `[M Aᵀ; A 0]`, of `A_d` and of the dependent speeds numeric).",
        );
        out.push_str(&kkt_prelude(sn));
        out.push_str(&bindings(
            eq,
            &p.leaves,
            &need,
            "(&eom_q)",
            Some("(&eom_s)"),
            Some("u"),
            false,
        ));
        out.push_str(&em.lines.join("\n"));
        out.push('\n');
        // ∂z/∂y: K D = P, P by columns of y.
        let _ = writeln!(out, "let mut eom_d = [[F::zero(); NY]; NK];");
        for (e, code) in cols.iter().enumerate() {
            let _ = writeln!(out, "eom_d[{}][{}] = {code};", e % (ns + nc), e / (ns + nc));
        }
        let _ =
            writeln!(out, "let mut eom_kd = eom_kk;\nlet _ = lu_solve(&mut eom_kd, &mut eom_d);");
        // ∂u/∂x over all the speeds: C from A_d C = −A_i, and −A_d⁻¹ ∂e/∂q.
        let _ = writeln!(
            out,
            "let mut eom_ad = [[F::zero(); NC]; NC];
let mut eom_rhs = [[F::zero(); NX]; NC];
for r in 0..NC {{
    for (j, &c) in DEPENDENT.iter().enumerate() {{ eom_ad[r][j] = eom_am[r][c]; }}
    for (j, &c) in INDEPENDENT.iter().enumerate() {{ eom_rhs[r][N + j] = -eom_am[r][c]; }}
}}"
        );
        for (e, code) in rows_q.iter().enumerate() {
            let _ = writeln!(out, "eom_rhs[{}][{}] = -({code});", e % nc, e / nc);
        }
        out.push_str(&chain_text(sn));
        if self.lay.identity {
            let _ = writeln!(
                out,
                "for i in 0..N {{ for j in 0..NX {{ eom_ja[i][j] = eom_du[i][j]; }} }}"
            );
        } else {
            let _ = writeln!(out, "let mut eom_kin = [[F::zero(); NY]; N];");
            let ny = eq.dof() + ns;
            for (e, code) in kin.iter().enumerate() {
                let _ = writeln!(out, "eom_kin[{}][{}] = {code};", e / ny, e % ny);
            }
            let _ = writeln!(
                out,
                "for i in 0..N {{ for j in 0..NX {{ let mut v = F::zero(); for l in 0..NY {{ v = v + eom_kin[i][l] * eom_dy[l][j]; }} eom_ja[i][j] = v; }} }}"
            );
        }
        // ∂ẋ/∂u: K ∂z/∂w = [∂F/∂w; 0].
        let _ = writeln!(out, "let mut eom_pw = [[F::zero(); NU]; NK];");
        for (e, code) in inputs.iter().enumerate() {
            let _ = writeln!(out, "eom_pw[{}][{}] = {code};", e % ns, e / ns);
        }
        let _ = writeln!(
            out,
            "let mut eom_kw = eom_kk;
let _ = lu_solve(&mut eom_kw, &mut eom_pw);
let mut eom_jb = [[F::zero(); NU]; NX];
for (jj, &c) in INDEPENDENT.iter().enumerate() {{ for w in 0..NU {{ eom_jb[N + jj][w] = eom_pw[c][w]; }} }}
let _ = (&eom_a, &eom_mu);
(eom_ja, eom_jb)
}}"
        );
    }
}

/// The start of `jacobians`: the state's speeds, `M`, `F`, `A` and `g` there, and
/// `[M Aᵀ; A 0] [a; μ] = [F; g]` solved (`eom_kk` keeps the matrix).
fn kkt_prelude(sn: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "pub fn jacobians(&self, x: &[F; NX], u: &[F; NU]) -> ([[F; NX]; NX], [[F; NU]; NX]) {{
const NK: usize = {sn} + NC;
const NY: usize = N + {sn};
let mut eom_q = [F::zero(); N];
eom_q.copy_from_slice(&x[..N]);
let eom_s = self.speeds(x);
let (eom_am, _) = self.constraints(&eom_q);
let eom_m = self.mass_matrix(&eom_q);
let eom_f = self.forcing(&eom_q, &eom_s, u);
let eom_g = self.constraint_acceleration(&eom_q, &eom_s);
let mut eom_k = [[F::zero(); NK]; NK];
let mut eom_z = [[F::zero(); 1]; NK];
for i in 0..{sn} {{
    for j in 0..{sn} {{ eom_k[i][j] = eom_m[i][j]; }}
    for r in 0..NC {{ eom_k[i][{sn} + r] = eom_am[r][i]; eom_k[{sn} + r][i] = eom_am[r][i]; }}
    eom_z[i][0] = eom_f[i];
}}
for r in 0..NC {{ eom_z[{sn} + r][0] = eom_g[r]; }}
let eom_kk = eom_k;
let _ = lu_solve(&mut eom_k, &mut eom_z);
let mut eom_a = [F::zero(); {sn}];
for i in 0..{sn} {{ eom_a[i] = eom_z[i][0]; }}
let mut eom_mu = [F::zero(); NC];
for r in 0..NC {{ eom_mu[r] = eom_z[{sn} + r][0]; }}"
    );
    out
}

/// The middle of `jacobians`: the speeds' derivatives by the state (`C`, and
/// `−A_d⁻¹ ∂e/∂q` already in `eom_rhs`), and the rates' rows of the independent speeds from
/// `∂z/∂y` (`eom_d`).
fn chain_text(sn: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "let _ = lu_solve(&mut eom_ad, &mut eom_rhs);
let mut eom_du = [[F::zero(); NX]; {sn}];
for (j, &c) in INDEPENDENT.iter().enumerate() {{ eom_du[c][N + j] = F::one(); }}
for (r, &c) in DEPENDENT.iter().enumerate() {{ for j in 0..NX {{ eom_du[c][j] = eom_rhs[r][j]; }} }}
// The total derivative of y = [q, s] by x, then of the rates.
let mut eom_dy = [[F::zero(); NX]; NY];
for j in 0..N {{ eom_dy[j][j] = F::one(); }}
for l in 0..{sn} {{ for j in 0..NX {{ eom_dy[N + l][j] = eom_du[l][j]; }} }}
let mut eom_ja = [[F::zero(); NX]; NX];
for (jj, &c) in INDEPENDENT.iter().enumerate() {{
    for j in 0..NX {{
        let mut v = F::zero();
        for l in 0..NY {{ v = v + eom_d[c][l] * eom_dy[l][j]; }}
        eom_ja[N + jj][j] = v;
    }}
}}"
    );
    out
}
