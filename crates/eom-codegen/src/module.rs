//! The generated module: parameters, constants, and the dynamics functions.

use std::collections::HashMap;
use std::fmt::Write;

use eom_mech::{Equations, Form};
use eom_sym::{Exprs, Id, Symbol, SymbolKind};

use crate::Options;
use crate::docs::plain;
use crate::emit::{Emitter, Ops};
use crate::names::{camel_case, temporary_prefix};
use crate::solve::solve_fn;

/// What one generation produced, besides the source.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Operations in the body of `rhs`.
    pub rhs_ops: Ops,
}

/// A doc attribute carrying `text` safely (a Rust string literal, escaped). `text` is
/// Markdown: anything from the model file in it goes through [`plain`].
pub(crate) fn doc(out: &mut String, text: &str) {
    for line in text.lines() {
        let _ = writeln!(out, "#[doc = {:?}]", format!(" {line}"));
    }
}

/// The locals through which generated code refers to symbols: parameters, coordinates and
/// inputs by name, a coordinate's rate `dot_<q>` and acceleration `ddot_<q>`, any other
/// speed by its own name.
pub(crate) fn leaves(eq: &Equations) -> HashMap<Symbol, String> {
    let ex = &eq.system.exprs;
    let mut m = HashMap::new();
    for p in &eq.system.parameters {
        m.insert(p.quantity.symbol, p.quantity.name.clone());
    }
    for c in eq.system.coordinates.iter().chain(&eq.system.inputs) {
        m.insert(c.symbol, c.name.clone());
    }
    for &s in eq.state.speeds.iter().chain(&eq.state.speed_rates) {
        let name = match ex.symbol_kind(s) {
            SymbolKind::Derivative { of, order } => {
                format!("{}_{}", if order == 1 { "dot" } else { "ddot" }, ex.symbol_name(of))
            }
            _ => ex.symbol_name(s).to_string(),
        };
        m.insert(s, name);
    }
    m
}

/// Which symbols a set of expressions uses.
pub(crate) fn used(ex: &Exprs, roots: &[Id]) -> Vec<Symbol> {
    let mut all: Vec<Symbol> =
        ex.reachable(roots).into_iter().filter_map(|id| ex.as_sym(id)).collect();
    all.sort_unstable();
    all
}

/// The statements that bring parameters, coordinates, velocities and inputs into scope as
/// locals, for the symbols in `need`. `sources` names the arrays: (q, qd, u) or the state.
pub(crate) fn bindings(
    eq: &Equations,
    leaves: &HashMap<Symbol, String>,
    need: &[Symbol],
    q: &str,
    qd: Option<&str>,
    u: Option<&str>,
    state: bool,
) -> String {
    let mut out = String::new();
    let params: Vec<&str> = eq
        .system
        .parameters
        .iter()
        .filter(|p| need.contains(&p.quantity.symbol))
        .map(|p| p.quantity.name.as_str())
        .collect();
    if !params.is_empty() {
        let _ = writeln!(out, "let Params {{ {}, .. }} = self.params;", params.join(", "));
    }
    let pat = |syms: &mut dyn Iterator<Item = (Symbol, String)>| -> String {
        syms.map(|(s, name)| if need.contains(&s) { name } else { "_".into() })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let coords = eq.state.coordinates.iter().map(|&c| (c, leaves[&c].clone()));
    let vels = eq.state.speeds.iter().map(|&v| (v, leaves[&v].clone()));
    if state {
        let all: String = pat(&mut coords.chain(vels));
        if all.split(", ").any(|p| p != "_") {
            let _ = writeln!(out, "let [{all}] = *{q};");
        }
    } else {
        let cq = pat(&mut coords.clone());
        if cq.split(", ").any(|p| p != "_") {
            let _ = writeln!(out, "let [{cq}] = *{q};");
        }
        if let Some(qd) = qd {
            let cv = pat(&mut vels.clone());
            if cv.split(", ").any(|p| p != "_") {
                let _ = writeln!(out, "let [{cv}] = *{qd};");
            }
        }
    }
    if let Some(u) = u {
        let ci = pat(&mut eq.system.inputs.iter().map(|c| (c.symbol, c.name.clone())));
        if !eq.system.inputs.is_empty() && ci.split(", ").any(|p| p != "_") {
            let _ = writeln!(out, "let [{ci}] = *{u};");
        }
    }
    out
}

pub(crate) fn array(items: &[String]) -> String {
    format!("[{}]", items.join(", "))
}

pub(crate) fn matrix(rows: &[Vec<String>]) -> String {
    array(&rows.iter().map(|r| array(r)).collect::<Vec<_>>())
}

/// How the state's layout shows in the generated code: `N` coordinates `q` and as many
/// speeds `qd` when the speeds are the coordinates' rates (or just as many), else `NS`
/// speeds `s`.
pub(crate) struct Layout {
    /// The size of the speed arrays: `N`, or `NS`.
    pub(crate) size: &'static str,
    /// The argument that holds the speeds: `qd`, or `s`.
    pub(crate) arg: &'static str,
    /// Whether every kinematic equation is `q̇ᵢ = uᵢ`.
    pub(crate) identity: bool,
}

impl Layout {
    pub(crate) fn new(eq: &Equations) -> Layout {
        let identity = eq.state.identity_kinematics(&eq.system.exprs);
        let same = eq.state.n_speeds() == eq.state.n_coordinates();
        Layout {
            size: if same { "N" } else { "NS" },
            arg: if identity { "qd" } else { "s" },
            identity,
        }
    }
}

/// Generates the module for `eq`, as Rust source (not yet formatted).
pub(crate) fn module(eq: &Equations, opts: &Options) -> (String, Stats, Vec<usize>) {
    let mut m = Module::new(eq, opts);
    let constrained = eq.constraints.is_some();
    m.opening();
    m.constants();
    if constrained {
        m.constraint_constants();
    }
    m.params();
    m.model_type();
    let _ = writeln!(m.out, "impl<F: Float> {}<F> {{", m.ty);
    m.cut();
    m.constructor();
    m.cut();
    m.mass_matrix();
    m.cut();
    m.forcing();
    m.cut();
    m.input_matrix();
    m.cut();
    if constrained {
        m.constraint_functions();
        m.configuration_function();
        m.cut();
        m.dependent_speeds();
        m.constrained_accelerations();
        m.constrained_rhs();
    } else {
        m.accelerations();
        m.rhs();
    }
    m.cut();
    m.energies();
    if constrained {
        m.constrained_energy();
    } else {
        m.total_energy();
    }
    m.cut();
    if opts.jacobians {
        if constrained {
            m.constrained_jacobians();
        } else {
            m.jacobians();
        }
    }
    m.cut();
    let _ = writeln!(m.out, "}}");
    m.free_functions();
    if constrained {
        m.out.push_str(&crate::constrained::constrained_functions(m.lay.size));
    }
    m.dynamics();
    let _ = writeln!(m.out, "}}");
    (m.out, m.stats, m.cuts)
}

/// The module being written: the equations, their expressions as emitted, how the state
/// shows, and the source so far.
pub(crate) struct Module<'a> {
    pub(crate) eq: &'a Equations,
    pub(crate) opts: &'a Options,
    /// The system's expressions and those generation adds (factored forms, derivatives).
    pub(crate) ex: Exprs,
    /// The expressions as emitted.
    pub(crate) forms: Forms,
    pub(crate) lay: Layout,
    /// The model's type: its name in camel case.
    pub(crate) ty: String,
    /// The prefix of the generated temporaries.
    pub(crate) prefix: String,
    /// The locals through which the generated code refers to symbols.
    pub(crate) leaves: HashMap<Symbol, String>,
    /// The source so far.
    pub(crate) out: String,
    pub(crate) stats: Stats,
    /// Where the impl's methods start, in runs that can be formatted apart (`format.rs`).
    cuts: Vec<usize>,
}

impl<'a> Module<'a> {
    /// Nothing written yet for `eq`; its large sums factored.
    fn new(eq: &'a Equations, opts: &'a Options) -> Module<'a> {
        let mut ex = eq.system.exprs.clone();
        let forms = Forms::new(eq, &mut ex);
        Module {
            eq,
            opts,
            ex,
            forms,
            lay: Layout::new(eq),
            ty: camel_case(&eq.system.name),
            prefix: temporary_prefix(eq),
            leaves: leaves(eq),
            out: String::new(),
            stats: Stats::default(),
            cuts: Vec::new(),
        }
    }

    /// Marks where the next run of methods starts.
    fn cut(&mut self) {
        self.cuts.push(self.out.len());
    }

    /// The entries of `M` as emitted, row by row.
    fn mass_matrix_entries(&self) -> Vec<Id> {
        self.forms.mass_matrix.iter().flatten().copied().collect()
    }

    /// The entries of `M` and then of `F`, as emitted: the block `accelerations` and the
    /// Jacobians evaluate.
    pub(crate) fn mass_matrix_and_forcing(&self) -> Vec<Id> {
        let mut mf = self.mass_matrix_entries();
        mf.extend(&self.forms.forcing);
        mf
    }

    /// The module's doc comment (the model, the form of its equations), its lint
    /// allowances, `pub mod <name> {` and the `Float` import.
    fn opening(&mut self) {
        let sys = &self.eq.system;
        doc(
            &mut self.out,
            &format!(
                "{}\n\nGenerated by eom from the model `{}`: {}.",
                plain(&sys.title),
                sys.name,
                if self.eq.constraints.is_some() {
                    "`M(q) ṡ = F(q, s, u)` of the free bodies over all the speeds `s`, with the velocity constraints `A(q) s = b(q)`; state `x = [q, u_i]`, the independent speeds"
                } else if self.lay.identity {
                    "`M(q) q̈ = F(q, q̇, u)`, state `x = [q, q̇]`"
                } else {
                    "`M(q) ṡ = F(q, s, u)` over the speeds `s`, `q̇ = W(q) s + w(q)`, state `x = [q, s]`"
                }
            ),
        );
        let _ = writeln!(
            self.out,
            "#[allow(non_snake_case, unused_parens, unused_variables, unused_mut, clippy::all, clippy::pedantic)]"
        );
        let _ = writeln!(self.out, "pub mod {} {{", sys.name);
        let _ = writeln!(self.out, "use {}::Float;", self.opts.num_traits);
    }

    /// The constants: the numbers of coordinates, inputs, speeds (when they differ from the
    /// coordinates) and states, and the names of the coordinates, inputs and parameters.
    fn constants(&mut self) {
        let eq = self.eq;
        let sys = &eq.system;
        let sn = self.lay.size;
        let out = &mut self.out;
        doc(out, "Number of generalized coordinates.");
        let _ = writeln!(out, "pub const N: usize = {};", eq.dof());
        doc(out, "Number of inputs.");
        let _ = writeln!(out, "pub const NU: usize = {};", sys.inputs.len());
        if sn != "N" {
            doc(out, "Number of generalized speeds.");
            let _ = writeln!(out, "pub const NS: usize = {};", eq.state.n_speeds());
        }
        match &eq.constraints {
            Some(c) => {
                doc(out, "Number of states, `N + NI`: the coordinates and the independent speeds.");
                let _ = writeln!(
                    out,
                    "pub const NX: usize = {};",
                    eq.dof() + eq.state.n_speeds() - c.dependent.len()
                );
            }
            None => {
                doc(
                    out,
                    if sn == "N" {
                        "Number of states, `2 N`."
                    } else {
                        "Number of states, `N + NS`."
                    },
                );
                let _ = writeln!(out, "pub const NX: usize = {};", eq.state.len());
            }
        }
        doc(out, "The coordinates, in order.");
        let names = |v: &mut dyn Iterator<Item = &str>| {
            v.map(|s| format!("{s:?}")).collect::<Vec<_>>().join(", ")
        };
        let _ = writeln!(
            out,
            "pub const COORDINATES: [&str; N] = [{}];",
            names(&mut sys.coordinates.iter().map(|c| c.name.as_str()))
        );
        doc(out, "The inputs, in order.");
        let _ = writeln!(
            out,
            "pub const INPUTS: [&str; NU] = [{}];",
            names(&mut sys.inputs.iter().map(|c| c.name.as_str()))
        );
        doc(out, "The parameters, in order.");
        let _ = writeln!(
            out,
            "pub const PARAMETERS: [&str; {}] = [{}];",
            sys.parameters.len(),
            names(&mut sys.parameters.iter().map(|p| p.quantity.name.as_str()))
        );
    }

    /// `Params<F>`, a field per parameter documented with its description and unit, and its
    /// `Default`: the values given in the model file.
    fn params(&mut self) {
        let sys = &self.eq.system;
        let out = &mut self.out;
        doc(out, "The model's parameters (SI units).");
        let _ = writeln!(out, "#[derive(Clone, Copy, Debug, PartialEq)]\npub struct Params<F> {{");
        for p in &sys.parameters {
            let q = &p.quantity;
            // The description and unit as written (escaped: `[kg]` would be a link to `kg`).
            let what = if q.description.is_empty() {
                format!("`{}`", q.name)
            } else {
                plain(&q.description)
            };
            let unit =
                if q.unit.is_empty() { String::new() } else { format!(" ({})", plain(&q.unit)) };
            doc(out, &format!("{what}{unit}"));
            let _ = writeln!(out, "pub {}: F,", q.name);
        }
        let _ = writeln!(out, "}}");
        doc(out, "The values given in the model file.");
        let _ = writeln!(out, "impl Default for Params<f64> {{ fn default() -> Self {{ Params {{");
        for p in &sys.parameters {
            let _ = writeln!(out, "{}: {:?},", p.quantity.name, p.value);
        }
        let _ = writeln!(out, "}} }} }}");
    }

    /// The model's type, holding its parameters, and its `Default`.
    fn model_type(&mut self) {
        let ty = &self.ty;
        let out = &mut self.out;
        doc(
            out,
            &format!(
                "{}: the dynamics, generic over the scalar type.",
                plain(&self.eq.system.title)
            ),
        );
        let _ = writeln!(out, "#[derive(Clone, Copy, Debug, PartialEq)]\npub struct {ty}<F> {{");
        doc(out, "Parameter values.");
        let _ = writeln!(out, "pub params: Params<F>,\n}}");
        let _ = writeln!(
            out,
            "impl Default for {ty}<f64> {{ fn default() -> Self {{ {ty} {{ params: Params::default() }} }} }}"
        );
    }

    /// `new`: the model with the given parameters.
    fn constructor(&mut self) {
        doc(&mut self.out, "A model with the given parameters.");
        let _ = writeln!(
            self.out,
            "pub fn new(params: Params<F>) -> Self {{ {} {{ params }} }}",
            self.ty
        );
    }

    /// The names of the rows of `M` and `F` in the doc comments: the coordinates where the
    /// speeds are their rates, else the declared speeds.
    fn row_names(&self) -> Vec<String> {
        let sys = &self.eq.system;
        if sys.speeds.is_empty() {
            sys.coordinates.iter().map(|c| c.name.clone()).collect()
        } else {
            sys.speeds.iter().map(|s| s.name.clone()).collect()
        }
    }

    /// `mass_matrix`: `M(q)`, its entries shown in the doc comment.
    fn mass_matrix(&mut self) {
        let eq = self.eq;
        let sn = self.lay.size;
        let coord_names = self.row_names();
        let mm = self.mass_matrix_entries();
        let mut d = String::from("The mass matrix `M(q)`:\n\n```text\n");
        for (i, row) in eq.mass_matrix.iter().enumerate() {
            for (j, &m) in row.iter().enumerate() {
                let _ = writeln!(
                    d,
                    "M[{}][{}] = {}",
                    coord_names[i],
                    coord_names[j],
                    doc_text(&self.ex, m)
                );
            }
        }
        d.push_str("```");
        doc(&mut self.out, &d);
        let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
        let codes = em.emit(&mm);
        let out = &mut self.out;
        let _ = writeln!(out, "pub fn mass_matrix(&self, q: &[F; N]) -> [[F; {sn}]; {sn}] {{");
        out.push_str(&bindings(eq, &self.leaves, &used(&self.ex, &mm), "q", None, None, false));
        out.push_str(&em.lines.join("\n"));
        let rows: Vec<Vec<String>> = codes.chunks(eq.dof()).map(|c| c.to_vec()).collect();
        let _ = writeln!(out, "\n{}\n}}", matrix(&rows));
    }

    /// `forcing`: `F(q, q̇, u)`, its entries shown in the doc comment.
    fn forcing(&mut self) {
        let eq = self.eq;
        let (sn, sp) = (self.lay.size, self.lay.arg);
        let mut d = String::from("The forcing `F(q, q̇, u)` of `M q̈ = F`:\n\n```text\n");
        let rows = self.row_names();
        for (i, &f) in eq.forcing.iter().enumerate() {
            let _ = writeln!(d, "F[{}] = {}", rows[i], doc_text(&self.ex, f));
        }
        d.push_str("```");
        doc(&mut self.out, &d);
        let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
        let codes = em.emit(&self.forms.forcing);
        let out = &mut self.out;
        let _ = writeln!(
            out,
            "pub fn forcing(&self, q: &[F; N], {sp}: &[F; {sn}], u: &[F; NU]) -> [F; {sn}] {{"
        );
        let need = used(&self.ex, &self.forms.forcing);
        out.push_str(&bindings(eq, &self.leaves, &need, "q", Some(sp), Some("u"), false));
        out.push_str(&em.lines.join("\n"));
        let _ = writeln!(out, "\n{}\n}}", array(&codes));
    }

    /// `input_matrix`: `B = ∂F/∂u`, as derived when `F` is affine in `u`, else
    /// differentiated here (and then a function of `u` too).
    fn input_matrix(&mut self) {
        let eq = self.eq;
        let (sn, sp) = (self.lay.size, self.lay.arg);
        let (n, nu) = (eq.dof(), eq.system.inputs.len());
        let b: Vec<Vec<Id>> = match &eq.input_matrix {
            Some(b) => b.clone(),
            None => {
                let inputs: Vec<Symbol> = eq.system.inputs.iter().map(|u| u.symbol).collect();
                let ex = &mut self.ex;
                eq.forcing
                    .iter()
                    .map(|&f| inputs.iter().map(|&u| ex.diff(f, u)).collect())
                    .collect()
            }
        };
        let flat: Vec<Id> = b.iter().flatten().copied().collect();
        let affine = if eq.input_matrix.is_some() {
            ""
        } else {
            " (F is not affine in u: this is ∂F/∂u at u)"
        };
        doc(
            &mut self.out,
            &format!("The input matrix `B = ∂F/∂u`, rows by coordinate, columns by input{affine}."),
        );
        let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
        let codes = em.emit(&flat);
        let needs_u = eq.input_matrix.is_none();
        let out = &mut self.out;
        let _ = writeln!(
            out,
            "pub fn input_matrix(&self, q: &[F; N], {sp}: &[F; {sn}]{}) -> [[F; NU]; {sn}] {{",
            if needs_u { ", u: &[F; NU]" } else { "" }
        );
        out.push_str(&bindings(
            eq,
            &self.leaves,
            &used(&self.ex, &flat),
            "q",
            Some(sp),
            needs_u.then_some("u"),
            false,
        ));
        out.push_str(&em.lines.join("\n"));
        let rows: Vec<Vec<String>> = if nu == 0 {
            vec![Vec::new(); n]
        } else {
            codes.chunks(nu).map(|c| c.to_vec()).collect()
        };
        let _ = writeln!(out, "\n{}\n}}", matrix(&rows));
    }

    /// `accelerations`: the `M`, `F` block once, solved numerically; `rhs` calls it (inlined
    /// by the compiler, so the block is not written twice: at 64 links it is a megabyte of
    /// source). Its operations are the statistics' `rhs_ops`.
    fn accelerations(&mut self) {
        self.accelerations_with(
            "The accelerations `q̈`, solving `M q̈ = F` numerically (never a symbolic inverse).",
            "solve(&eom_m, &eom_f)",
        );
    }

    /// `accelerations` documented by `what`, the `M`, `F` block followed by `solve`, the
    /// statements that end it (with `eom_m` and `eom_f` in scope).
    pub(crate) fn accelerations_with(&mut self, what: &str, solve: &str) {
        let (sn, sp) = (self.lay.size, self.lay.arg);
        let mf = self.mass_matrix_and_forcing();
        doc(&mut self.out, what);
        let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
        let block = mf_block_text(&mut em, &mf, self.eq.state.n_speeds());
        self.stats.rhs_ops = em.ops;
        let out = &mut self.out;
        let _ = writeln!(
            out,
            "#[inline]\npub fn accelerations(&self, q: &[F; N], {sp}: &[F; {sn}], u: &[F; NU]) -> [F; {sn}] {{"
        );
        let need = used(&self.ex, &mf);
        out.push_str(&bindings(self.eq, &self.leaves, &need, "q", Some(sp), Some("u"), false));
        out.push_str(&block);
        let _ = writeln!(out, "{solve}\n}}");
    }

    /// `rhs`: `ẋ = [q̇, u̇]` from the kinematic equations and `accelerations`. Where every
    /// kinematic equation is `q̇ᵢ = uᵢ` the rates of the coordinates are the speeds of the
    /// state as they are.
    fn rhs(&mut self) {
        let eq = self.eq;
        let (n, ns) = (eq.state.n_coordinates(), eq.state.n_speeds());
        let out = &mut self.out;
        let q: Vec<String> = (0..n).map(|i| format!("x[{i}]")).collect();
        let s: Vec<String> = (0..ns).map(|i| format!("x[{}]", n + i)).collect();
        if self.lay.identity {
            doc(out, "The state-space right-hand side `ẋ = [q̇, q̈]` for the state `x = [q, q̇]`.");
        } else {
            doc(out, "The state-space right-hand side `ẋ = [q̇, ṡ]` for the state `x = [q, s]`.");
        }
        let _ = writeln!(out, "pub fn rhs(&self, x: &[F; NX], u: &[F; NU]) -> [F; NX] {{");
        let _ = writeln!(out, "let eom_a = self.accelerations(&{}, &{}, u);", array(&q), array(&s));
        let mut items = if self.lay.identity {
            s
        } else {
            let kinematic = &eq.state.kinematic;
            let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
            let codes = em.emit(kinematic);
            let need = used(&self.ex, kinematic);
            out.push_str(&bindings(eq, &self.leaves, &need, "x", None, None, true));
            out.push_str(&em.lines.join("\n"));
            out.push('\n');
            codes
        };
        items.extend((0..ns).map(|i| format!("eom_a[{i}]")));
        let _ = writeln!(out, "{}\n}}", array(&items));
    }

    /// `kinetic_energy` and `potential_energy`, each shown in its doc comment.
    fn energies(&mut self) {
        let eq = self.eq;
        let (sn, sp) = (self.lay.size, self.lay.arg);
        for (name, e, shown, what, with_qd) in [
            (
                "kinetic_energy",
                self.forms.kinetic_energy,
                eq.kinetic_energy,
                "The kinetic energy `K`",
                true,
            ),
            (
                "potential_energy",
                self.forms.potential_energy,
                eq.potential_energy,
                "The potential energy `Π`",
                false,
            ),
        ] {
            let out = &mut self.out;
            doc(out, &format!("{what}:\n\n```text\n{}\n```", doc_text(&self.ex, shown)));
            let mut em = Emitter::new(&self.ex, self.leaves.clone(), &self.prefix);
            let codes = em.emit(&[e]);
            let need = used(&self.ex, &[e]);
            if with_qd {
                let _ = writeln!(out, "pub fn {name}(&self, q: &[F; N], {sp}: &[F; {sn}]) -> F {{");
                out.push_str(&bindings(eq, &self.leaves, &need, "q", Some(sp), None, false));
            } else {
                let _ = writeln!(out, "pub fn {name}(&self, q: &[F; N]) -> F {{");
                out.push_str(&bindings(eq, &self.leaves, &need, "q", None, None, false));
            }
            out.push_str(&em.lines.join("\n"));
            let _ = writeln!(out, "\n{}\n}}", codes[0]);
        }
    }

    /// `energy`: `K + Π` at a state.
    fn total_energy(&mut self) {
        let (sn, sp) = (self.lay.size, self.lay.arg);
        let state = if self.lay.identity { "[q, q̇]" } else { "[q, s]" };
        doc(
            &mut self.out,
            &format!("The total mechanical energy `K + Π` at the state `x = {state}`."),
        );
        let _ = writeln!(
            self.out,
            "pub fn energy(&self, x: &[F; NX]) -> F {{ let mut q = [F::zero(); N]; let mut {sp} = [F::zero(); {sn}]; q.copy_from_slice(&x[..N]); {sp}.copy_from_slice(&x[N..]); self.kinetic_energy(&q, &{sp}) + self.potential_energy(&q) }}"
        );
    }

    /// `∂ẋ/∂x` and `∂ẋ/∂u`, symbolic: with `a = M⁻¹F`, `∂a/∂s = M⁻¹(∂F/∂s − (∂M/∂s) a)`.
    fn jacobians(&mut self) {
        let (leaves, a) = self.acceleration_placeholders();
        let columns = self.acceleration_derivatives(&a);
        let input_columns = self.forcing_input_derivatives();
        let kinematic = self.kinematic_derivatives();
        let terms = JacobianTerms { leaves, a, columns, input_columns, kinematic };
        self.state_jacobian(&terms);
        self.input_jacobian(&terms);
    }

    /// Symbols `eom_a<j>` that stand for the numeric accelerations `a_j`, and the locals
    /// with theirs, `eom_a[j]`.
    fn acceleration_placeholders(&mut self) -> (HashMap<Symbol, String>, Vec<Id>) {
        let mut leaves = self.leaves.clone();
        let ex = &mut self.ex;
        let a: Vec<Id> = (0..self.eq.state.n_speeds())
            .map(|j| {
                let s = ex.declare(&format!("eom_a{j}"), SymbolKind::Plain).expect("reserved name");
                leaves.insert(s, format!("eom_a[{j}]"));
                ex.sym(s)
            })
            .collect();
        (leaves, a)
    }

    /// `∂F/∂s − (∂M/∂s) a` for each state `s` in turn, with the placeholders `a`: the
    /// columns of `M ∂a/∂s`, `ns` entries each.
    fn acceleration_derivatives(&mut self, a: &[Id]) -> Vec<Id> {
        let eq = self.eq;
        let ns = eq.state.n_speeds();
        let forms = &self.forms;
        let ex = &mut self.ex;
        let states: Vec<Symbol> = eq.state.symbols();
        let mut columns: Vec<Id> = Vec::with_capacity(states.len() * ns);
        // Which states each entry contains: most entries of a large model depend on a few
        // states, and differentiating by the others is a walk for nothing.
        let mut entries: Vec<Id> = forms.forcing.clone();
        entries.extend(forms.mass_matrix.iter().flatten());
        let holds = StateSets::new(ex, &entries, &states);
        for (k, &s) in states.iter().enumerate() {
            // The entries with `s`, differentiated in one walk (they share their sums).
            let with: Vec<Id> = entries.iter().copied().filter(|&e| holds.has(e, k)).collect();
            let derivatives: HashMap<Id, Id> =
                with.iter().copied().zip(ex.diff_many(&with, s)).collect();
            for i in 0..ns {
                let df = derivatives.get(&forms.forcing[i]).copied().unwrap_or_else(|| ex.zero());
                let mut terms = vec![df];
                for (j, &aj) in a.iter().enumerate() {
                    let Some(&dm) = derivatives.get(&forms.mass_matrix[i][j]) else { continue };
                    let t = ex.mul2(dm, aj);
                    terms.push(ex.neg(t));
                }
                let v = ex.add(&terms);
                // A row with factored entries is differentiated as factored: multiplying its
                // derivative out would undo the factoring.
                columns.push(if forms.factored_rows[i] || eq.form == Form::Working {
                    v
                } else {
                    ex.canonical(v)
                });
            }
        }
        columns
    }

    /// `∂F/∂u` for each input in turn, `ns` entries each.
    fn forcing_input_derivatives(&mut self) -> Vec<Id> {
        let eq = self.eq;
        let ns = eq.state.n_speeds();
        let ex = &mut self.ex;
        let inputs: Vec<Symbol> = eq.system.inputs.iter().map(|u| u.symbol).collect();
        let mut bcols: Vec<Id> = Vec::with_capacity(ns * inputs.len());
        for &u in &inputs {
            for i in 0..ns {
                let d = ex.diff(eq.forcing[i], u);
                bcols.push(if eq.form == Form::Working { d } else { ex.canonical(d) });
            }
        }
        bcols
    }

    /// The kinematic equations' derivatives by the states that are not zero, as (equation,
    /// state, derivative); none when every kinematic equation is `q̇ᵢ = uᵢ`.
    fn kinematic_derivatives(&mut self) -> Vec<(usize, usize, Id)> {
        let eq = self.eq;
        let ex = &mut self.ex;
        let states: Vec<Symbol> = eq.state.symbols();
        let mut kinematic: Vec<(usize, usize, Id)> = Vec::new();
        if !eq.state.identity_kinematics(ex) {
            for (i, &k) in eq.state.kinematic.iter().enumerate() {
                for (j, &s) in states.iter().enumerate() {
                    let d = ex.diff(k, s);
                    let d = if eq.form == Form::Working { d } else { ex.canonical(d) };
                    if !ex.is_zero(d) {
                        kinematic.push((i, j, d));
                    }
                }
            }
        }
        kinematic
    }

    /// `state_jacobian`: `∂ẋ/∂x`, the columns of the accelerations' block solved with `M`
    /// below the kinematic equations' derivatives.
    fn state_jacobian(&mut self, terms: &JacobianTerms) {
        let eq = self.eq;
        let (n, ns) = (eq.state.n_coordinates(), eq.state.n_speeds());
        let mf = self.mass_matrix_and_forcing();
        let ex = &self.ex;
        let out = &mut self.out;
        let k_exprs: Vec<Id> = terms.kinematic.iter().map(|e| e.2).collect();
        let mut need = used(ex, &mf);
        need.extend(used(ex, &terms.columns));
        need.extend(used(ex, &k_exprs));
        need.extend(eq.state.speeds.iter().copied());
        need.retain(|s| !terms.a.iter().any(|&p| ex.as_sym(p) == Some(*s)));

        doc(
            out,
            "The Jacobian `∂ẋ/∂x` of [`Self::rhs`] at `(x, u)`, row `i` the derivative of `ẋ_i` (exact: symbolic derivatives, numeric solves with `M`).",
        );
        let _ = writeln!(
            out,
            "pub fn state_jacobian(&self, x: &[F; NX], u: &[F; NU]) -> [[F; NX]; NX] {{"
        );
        out.push_str(&bindings(eq, &terms.leaves, &need, "x", None, Some("u"), true));
        // One emitter for both blocks, so the columns reuse what M and F bound.
        let mut em = Emitter::new(ex, terms.leaves.clone(), &self.prefix);
        out.push_str(&mf_block_text(&mut em, &mf, ns));
        let _ = writeln!(out, "let eom_a = solve(&eom_m, &eom_f);");
        em.lines.clear();
        let codes = em.emit(&terms.columns);
        let k_codes = em.emit(&k_exprs);
        out.push_str(&em.lines.join("\n"));
        let _ = writeln!(out, "\nlet mut eom_j = [[F::zero(); NX]; NX];");
        if eq.state.identity_kinematics(ex) {
            for i in 0..n {
                let _ = writeln!(out, "eom_j[{i}][{}] = F::one();", n + i);
            }
        }
        for ((i, j, _), code) in terms.kinematic.iter().zip(&k_codes) {
            let _ = writeln!(out, "eom_j[{i}][{j}] = {code};");
        }
        solved_columns(out, "eom_j", &codes, (n, ns));
        let _ = writeln!(out, "let _ = eom_a;\neom_j\n}}");
    }

    /// `input_jacobian`: `∂ẋ/∂u`, the columns of `∂F/∂u` solved with `M`.
    fn input_jacobian(&mut self, terms: &JacobianTerms) {
        let eq = self.eq;
        let (n, ns) = (eq.state.n_coordinates(), eq.state.n_speeds());
        let mm = self.mass_matrix_entries();
        let ex = &self.ex;
        let out = &mut self.out;
        doc(
            out,
            "The Jacobian `∂ẋ/∂u` of [`Self::rhs`] at `(x, u)`: rows by state, columns by input.",
        );
        let _ = writeln!(
            out,
            "pub fn input_jacobian(&self, x: &[F; NX], u: &[F; NU]) -> [[F; NU]; NX] {{"
        );
        let mut need = used(ex, &mm);
        need.extend(used(ex, &terms.input_columns));
        out.push_str(&bindings(eq, &terms.leaves, &need, "x", None, Some("u"), true));
        let mut em = Emitter::new(ex, terms.leaves.clone(), &self.prefix);
        let all: Vec<Id> = mm.iter().chain(&terms.input_columns).copied().collect();
        let codes = em.emit(&all);
        out.push_str(&em.lines.join("\n"));
        let rows: Vec<Vec<String>> = codes[..ns * ns].chunks(ns).map(|c| c.to_vec()).collect();
        let _ = writeln!(
            out,
            "\nlet eom_m = {};\nlet mut eom_b = [[F::zero(); NU]; NX];",
            matrix(&rows)
        );
        solved_columns(out, "eom_b", &codes[ns * ns..], (n, ns));
        let _ = writeln!(out, "let _ = &eom_m;\neom_b\n}}");
    }

    /// The module's functions outside the impl: `solve` and the constant `k`.
    fn free_functions(&mut self) {
        let ns = self.eq.state.n_speeds();
        let out = &mut self.out;
        if self.eq.constraints.is_none() {
            out.push_str(&solve_fn(ns, self.lay.size));
        }
        doc(
            out,
            "A constant in the scalar type (exact for `f32` and `f64`; NaN if unrepresentable).",
        );
        let _ = writeln!(
            out,
            "#[allow(dead_code)]\n#[inline(always)]\nfn k<F: Float>(v: f64) -> F {{ F::from(v).unwrap_or_else(F::nan) }}"
        );
    }

    /// `impl Dynamics` for the eom runtime, when the options name its path (under their
    /// `cfg`, if any).
    fn dynamics(&mut self) {
        let Some(path) = &self.opts.dynamics else { return };
        if let Some(cfg) = &self.opts.dynamics_cfg {
            let _ = writeln!(self.out, "#[cfg({cfg})]");
        }
        let mut names = (!self.lay.identity).then(|| self.eq.state.names(&self.ex));
        if let Some(c) = &self.eq.constraints {
            let all = self.eq.state.names(&self.ex);
            let n = self.eq.dof();
            let mut kept = all[..n].to_vec();
            kept.extend(
                c.independent(self.eq.state.n_speeds()).iter().map(|&k| all[n + k].clone()),
            );
            names = Some(kept);
        }
        let jacobian = self.opts.jacobians;
        let joint = self.eq.constraints.is_some();
        dynamics_impl(&mut self.out, &self.ty, path, names.as_deref(), (jacobian, joint));
    }
}

/// The expressions of the Jacobians, derived before either is written.
struct JacobianTerms {
    /// The locals of the symbols, the placeholders `eom_a[j]` of the accelerations among
    /// them.
    leaves: HashMap<Symbol, String>,
    /// The placeholders of the numeric accelerations `a_j`.
    a: Vec<Id>,
    /// `∂F/∂s − (∂M/∂s) a`, `ns` entries for each state `s`.
    columns: Vec<Id>,
    /// `∂F/∂u`, `ns` entries for each input.
    input_columns: Vec<Id>,
    /// The kinematic equations' derivatives that are not zero: (equation, state, derivative).
    kinematic: Vec<(usize, usize, Id)>,
}

/// Text of the shared `M`, `F` block (used by the Jacobians too).
pub(crate) fn mf_block_text(em: &mut Emitter, mf: &[Id], n: usize) -> String {
    let codes = em.emit(mf);
    let rows: Vec<Vec<String>> = codes[..n * n].chunks(n).map(|c| c.to_vec()).collect();
    format!(
        "{}\nlet eom_m = {};\nlet eom_f = {};\n",
        em.lines.join("\n"),
        matrix(&rows),
        array(&codes[n * n..])
    )
}

/// Which of a list of symbols each node below some roots contains: a bit set per node,
/// computed children before parents in one pass.
struct StateSets {
    words: usize,
    bits: HashMap<Id, Vec<u64>>,
}

impl StateSets {
    fn new(ex: &Exprs, roots: &[Id], symbols: &[Symbol]) -> StateSets {
        let words = symbols.len().div_ceil(64).max(1);
        let index: HashMap<Symbol, usize> =
            symbols.iter().enumerate().map(|(k, &s)| (s, k)).collect();
        let mut bits: HashMap<Id, Vec<u64>> = HashMap::new();
        // `reachable` lists children before parents.
        for id in ex.reachable(roots) {
            let mut set = vec![0u64; words];
            let union = |child: &Id, set: &mut [u64]| {
                for (w, c) in set.iter_mut().zip(&bits[child]) {
                    *w |= c;
                }
            };
            match ex.node(id) {
                eom_sym::Node::Num(_) => {}
                eom_sym::Node::Sym(t) => {
                    if let Some(&k) = index.get(t) {
                        set[k / 64] |= 1 << (k % 64);
                    }
                }
                eom_sym::Node::Add(xs) | eom_sym::Node::Mul(xs) => {
                    for x in xs.iter() {
                        union(x, &mut set);
                    }
                }
                eom_sym::Node::Pow(b, x) => {
                    union(b, &mut set);
                    union(x, &mut set);
                }
                eom_sym::Node::Call(_, a) => union(a, &mut set),
            }
            bits.insert(id, set);
        }
        StateSets { words, bits }
    }

    /// Whether the root `e` contains symbol number `k`.
    fn has(&self, e: Id, k: usize) -> bool {
        debug_assert!(k / 64 < self.words);
        self.bits[&e][k / 64] & (1 << (k % 64)) != 0
    }
}

/// Sums of at least this many terms are factored before they are emitted (see
/// [`eom_sym::Exprs::factor`]): the multiplied-out canonical form of a long chain's
/// equations has `O(n³)` terms, the factored one `O(n²)`. Smaller sums of small models are
/// emitted as derived, reading like the report; factoring would save them little.
const FACTOR_MIN_TERMS: usize = 8;

/// Models with more coordinates than this have every sum factored (where the solve is
/// LDLᵀ rather than Cramer's rule, see `solve.rs`).
const FACTOR_ALL_ABOVE: usize = 3;

/// A doc comment shows an expression of at most this many terms; a larger one is
/// summarized (`eom derive` prints it whole).
const DOC_MAX_TERMS: usize = 16;

/// Nor one whose text would have more nodes than this (a working-form expression shares
/// nodes that its text writes out again).
const DOC_MAX_NODES: u64 = 400;

/// The expressions as emitted: large sums factored, the others as derived.
pub(crate) struct Forms {
    mass_matrix: Vec<Vec<Id>>,
    forcing: Vec<Id>,
    kinetic_energy: Id,
    potential_energy: Id,
    /// Whether row `i` of `M` or `F[i]` was factored.
    factored_rows: Vec<bool>,
}

impl Forms {
    fn new(eq: &Equations, ex: &mut Exprs) -> Forms {
        let n = eq.state.n_speeds();
        let mut all: Vec<Id> = eq.mass_matrix.iter().flatten().copied().collect();
        all.extend(&eq.forcing);
        all.push(eq.kinetic_energy);
        all.push(eq.potential_energy);
        let large: Vec<Id> = all
            .iter()
            .copied()
            .filter(|&e| n > FACTOR_ALL_ABOVE || terms(ex, e) >= FACTOR_MIN_TERMS)
            .collect();
        let mut factored: HashMap<Id, Id> =
            large.iter().copied().zip(ex.factor_many(&large)).collect();
        if eq.form == Form::Working {
            // The working form's sums are shared already; factoring helps where their terms
            // share their state parts (a chain in absolute angles: `Σ m_b D_rs`) and is left
            // undone where it does not make the whole DAG smaller (in relative angles it
            // would take apart the sums the entries share).
            let after: Vec<Id> =
                all.iter().map(|e| factored.get(e).copied().unwrap_or(*e)).collect();
            if operations(ex, &after) >= operations(ex, &all) {
                factored.clear();
            }
        }
        let form: Vec<Id> = all.iter().map(|e| factored.get(e).copied().unwrap_or(*e)).collect();
        let mass_matrix: Vec<Vec<Id>> = form[..n * n].chunks(n).map(<[Id]>::to_vec).collect();
        let forcing = form[n * n..n * n + n].to_vec();
        let factored_rows = (0..n)
            .map(|i| forcing[i] != eq.forcing[i] || mass_matrix[i] != eq.mass_matrix[i])
            .collect();
        Forms {
            kinetic_energy: form[n * n + n],
            potential_energy: form[n * n + n + 1],
            mass_matrix,
            forcing,
            factored_rows,
        }
    }
}

/// Column `k` of `columns` (each `ns` entries: a right-hand side of `M y = b`) solved with
/// `eom_m` into rows `n..n + ns` of column `k` of `target`; all-zero columns left as they
/// are.
fn solved_columns(out: &mut String, target: &str, columns: &[String], (n, ns): (usize, usize)) {
    for (k, col) in columns.chunks(ns).enumerate() {
        if col.iter().all(|c| c == "F::zero()") {
            continue;
        }
        let _ = writeln!(out, "let eom_y = solve(&eom_m, &{});", array(col));
        for i in 0..ns {
            let _ = writeln!(out, "{target}[{}][{k}] = eom_y[{i}];", n + i);
        }
    }
}

/// The arithmetic to evaluate expressions once, every shared node once: an operation per
/// operand after the first of a sum or product, one per power and call.
fn operations(ex: &Exprs, roots: &[Id]) -> usize {
    ex.reachable(roots)
        .into_iter()
        .map(|id| match ex.node(id) {
            eom_sym::Node::Add(xs) | eom_sym::Node::Mul(xs) => xs.len() - 1,
            eom_sym::Node::Pow(..) | eom_sym::Node::Call(..) => 1,
            _ => 0,
        })
        .sum()
}

/// Number of terms of a sum (1 for anything else).
fn terms(ex: &Exprs, e: Id) -> usize {
    match ex.node(e) {
        eom_sym::Node::Add(ts) => ts.len(),
        _ => 1,
    }
}

/// An expression for a doc comment: its text, or for a large sum how many terms it has.
pub(crate) fn doc_text(ex: &Exprs, e: Id) -> String {
    match terms(ex, e) {
        k if k > DOC_MAX_TERMS => format!("a sum of {k} terms (`eom derive` prints it)"),
        _ if !ex.tree_size_at_most(e, DOC_MAX_NODES) => {
            format!("an expression of {} shared nodes (`eom derive` prints it)", ex.dag_size(&[e]))
        }
        _ => ex.to_text(e),
    }
}

/// `impl Dynamics for Model<f64>`, for the eom runtime (named by full path). The state's
/// names are the coordinates' and `<coordinate>_dot`, unless `names` gives them.
pub(crate) fn dynamics_impl(
    out: &mut String,
    ty: &str,
    path: &str,
    names: Option<&[String]>,
    (jacobian, joint): (bool, bool),
) {
    let names = match names {
        None => "let mut names: ::std::vec::Vec<::std::string::String> = COORDINATES.iter().map(|c| ::std::string::ToString::to_string(c)).collect();
        names.extend(COORDINATES.iter().map(|c| ::std::format!(\"{c}_dot\")));
        names".to_string(),
        Some(names) => {
            let list: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
            format!("[{}].iter().map(|c| ::std::string::ToString::to_string(c)).collect()", list.join(", "))
        }
    };
    let jacobian = if jacobian {
        "fn jacobian(&self, _t: f64, x: &[f64], u: &[f64], a: &mut [f64], b: &mut [f64]) -> bool {
        let mut xs = [0.0; NX];
        xs.copy_from_slice(x);
        let mut us = [0.0; NU];
        us.copy_from_slice(u);
        JACOBIANS
        for i in 0..NX {
            a[i * NX..(i + 1) * NX].copy_from_slice(&ja[i]);
            b[i * NU..(i + 1) * NU].copy_from_slice(&jb[i]);
        }
        true
    }"
    } else {
        ""
    };
    let both = if joint {
        "let (ja, jb) = self.jacobians(&xs, &us);"
    } else {
        "let ja = self.state_jacobian(&xs, &us);\n        let jb = self.input_jacobian(&xs, &us);"
    };
    let jacobian = jacobian.replace("JACOBIANS", both);
    let _ = writeln!(
        out,
        "impl {path} for {ty}<f64> {{
    fn n_states(&self) -> usize {{ NX }}
    fn n_inputs(&self) -> usize {{ NU }}
    fn state_names(&self) -> ::std::vec::Vec<::std::string::String> {{
        {names}
    }}
    fn input_names(&self) -> ::std::vec::Vec<::std::string::String> {{
        INPUTS.iter().map(|c| ::std::string::ToString::to_string(c)).collect()
    }}
    fn rhs(&self, _t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) {{
        let mut xs = [0.0; NX];
        xs.copy_from_slice(x);
        let mut us = [0.0; NU];
        us.copy_from_slice(u);
        dx.copy_from_slice(&{ty}::<f64>::rhs(self, &xs, &us));
    }}
    {jacobian}
}}"
    );
}
