//! What `eom simulate` puts in and takes out besides the state: inputs that are constants
//! or expressions of the time (`--input 'T=0.1*sin(2*t)'`), and extra columns that are
//! expressions of the model's symbols (`--column 'E=K + Pi'`), both compiled to tapes.

use std::cell::RefCell;
use std::collections::HashMap;

use eom_mech::Equations;
use eom_sym::{Exprs, Id, Symbol, SymbolKind, Tape};

use crate::Failure;

/// The name of the time in `--input` and `--column` expressions.
pub const TIME: &str = "t";

/// The inputs of a simulation, each a constant or an expression of the time and the
/// parameters (at their values after `--set`); unset inputs are 0.
#[derive(Debug)]
pub struct Inputs {
    /// Input names, in model order.
    pub names: Vec<String>,
    /// Each input's value.
    values: Vec<Value>,
    /// `[t, parameters]` → the inputs that vary, in order.
    tape: Tape,
    /// `[t, parameters]` (`t` written at each evaluation), the tape's registers and
    /// outputs.
    scratch: RefCell<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

/// One input: a number, exactly as given, or the `k`-th output of the tape (and its text).
#[derive(Debug, Clone)]
enum Value {
    Constant(f64),
    Varying(usize, String),
}

/// Splits `NAME=TEXT`; a malformed one is a usage error.
pub fn split<'a>(text: &'a str, flag: &str) -> Result<(&'a str, &'a str), Failure> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| Failure::Usage(format!("{flag} `{text}`: expected NAME=VALUE")))?;
    let (name, value) = (name.trim(), value.trim());
    if name.is_empty() || value.is_empty() {
        return Err(Failure::Usage(format!("{flag} `{text}`: expected NAME=VALUE")));
    }
    Ok((name, value))
}

/// A store to parse in: the model's, with the time declared (an error if the model has a
/// symbol of that name already, which would make `t` ambiguous).
fn with_time(eq: &Equations, flag: &str) -> Result<(Exprs, Symbol), Failure> {
    let mut ex = eq.system.exprs.clone();
    if ex.lookup(TIME).is_some() {
        return Err(Failure::Usage(format!(
            "{flag}: the model has a symbol `{TIME}` of its own, so `{TIME}` cannot name the time"
        )));
    }
    let t = ex.declare(TIME, SymbolKind::Plain).map_err(|e| Failure::Other(e.into()))?;
    Ok((ex, t))
}

/// Parses `text` in `ex`, where `names` resolves the names allowed; an unknown one is a
/// usage error that lists them.
fn parse(
    ex: &mut Exprs,
    text: &str,
    given: &str,
    flag: &str,
    names: &[(String, Id)],
) -> Result<Id, Failure> {
    ex.parse_with(text, &mut |_, name| names.iter().find(|(n, _)| n == name).map(|p| p.1)).map_err(
        |e| {
            let known: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
            Failure::Usage(format!("{flag} `{given}`: {e} (it may use {})", known.join(", ")))
        },
    )
}

impl Inputs {
    /// The inputs of `eq` from `--input NAME=VALUE|EXPR` assignments; `parameters` are the
    /// values in use (model order).
    pub fn new(
        eq: &Equations,
        assignments: &[String],
        parameters: &[f64],
    ) -> Result<Inputs, Failure> {
        let sys = &eq.system;
        let names: Vec<String> = sys.inputs.iter().map(|u| u.name.clone()).collect();
        let mut given: Vec<Option<&str>> = vec![None; names.len()];
        for a in assignments {
            let (name, value) = split(a, "--input")?;
            let k = names.iter().position(|n| n == name).ok_or_else(|| {
                Failure::Usage(format!(
                    "--input: the model has no input `{name}` (it has {})",
                    if names.is_empty() { "none".to_string() } else { names.join(", ") }
                ))
            })?;
            given[k] = Some(value);
        }
        let (mut ex, t) = with_time(eq, "--input")?;
        // An input may use the time and the parameters; not the state (that is feedback:
        // `eom lqr`), nor other inputs.
        let mut allowed = vec![(TIME.to_string(), ex.sym(t))];
        for p in &sys.parameters {
            allowed.push((p.quantity.name.clone(), ex.sym(p.quantity.symbol)));
        }
        let mut values = Vec::with_capacity(names.len());
        let mut varying = Vec::new();
        for (k, g) in given.iter().enumerate() {
            let value = match g {
                None => Value::Constant(0.0),
                Some(text) => match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Value::Constant(v),
                    Ok(_) => {
                        return Err(Failure::Usage(format!(
                            "--input `{}={text}`: the value must be finite",
                            names[k]
                        )));
                    }
                    Err(_) => {
                        let shown = format!("{}={text}", names[k]);
                        varying.push(parse(&mut ex, text, &shown, "--input", &allowed)?);
                        Value::Varying(varying.len() - 1, text.to_string())
                    }
                },
            };
            values.push(value);
        }
        let mut reads = vec![t];
        reads.extend(sys.parameters.iter().map(|p| p.quantity.symbol));
        let tape = Tape::compile(&ex, &reads, &varying).map_err(|e| Failure::Other(e.into()))?;
        let mut args = vec![0.0];
        args.extend_from_slice(parameters);
        let scratch = RefCell::new((args, tape.new_scratch(), vec![0.0; varying.len()]));
        let inputs = Inputs { names, values, tape, scratch };
        // A value that is not finite at t = 0 is refused before integrating.
        let mut u = vec![0.0; inputs.names.len()];
        inputs.at(0.0, &mut u);
        if let Some(k) = u.iter().position(|v| !v.is_finite()) {
            return Err(Failure::Usage(format!(
                "--input `{}={}`: the value at t = 0 is {}, not a finite number",
                inputs.names[k],
                given[k].unwrap_or("0"),
                u[k]
            )));
        }
        Ok(inputs)
    }

    /// The inputs at time `t`.
    pub fn at(&self, t: f64, u: &mut [f64]) {
        if !self.is_constant() {
            let mut s = self.scratch.borrow_mut();
            let (args, regs, out) = &mut *s;
            args[0] = t;
            self.tape.eval(args, regs, out);
            for (u, v) in u.iter_mut().zip(&self.values) {
                if let Value::Varying(k, _) = v {
                    *u = out[*k];
                }
            }
        }
        for (u, v) in u.iter_mut().zip(&self.values) {
            if let Value::Constant(c) = v {
                *u = *c;
            }
        }
    }

    /// Whether every input is a constant.
    pub fn is_constant(&self) -> bool {
        self.values.iter().all(|v| matches!(v, Value::Constant(_)))
    }

    /// Each input as JSON: its number when constant, else its expression's text.
    pub fn json(&self) -> serde_json::Map<String, serde_json::Value> {
        self.names
            .iter()
            .zip(&self.values)
            .map(|(n, v)| {
                let v = match v {
                    Value::Constant(c) => serde_json::json!(c),
                    Value::Varying(_, text) => serde_json::json!(text),
                };
                (n.clone(), v)
            })
            .collect()
    }

    /// `T = 1`, `T = 0.1*sin(2*t)`: the inputs for a plot's title.
    pub fn describe(&self) -> String {
        if self.names.is_empty() {
            return "no input".into();
        }
        self.names
            .iter()
            .zip(&self.values)
            .map(|(n, v)| match v {
                Value::Constant(c) => format!("{n} = {c}"),
                Value::Varying(_, text) => format!("{n} = {text}"),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl eom_sim::Input for Inputs {
    fn value(&self, t: f64, _x: &[f64], u: &mut [f64]) {
        self.at(t, u);
    }

    fn n_inputs(&self) -> Option<usize> {
        Some(self.names.len())
    }
}

/// Extra columns of a trajectory, each an expression of the time, the state, the inputs,
/// the parameters, the model's definitions and its energies `K` and `Pi`.
#[derive(Debug)]
pub struct Columns {
    /// Column names, as given.
    pub names: Vec<String>,
    /// `[t, q, q̇, u, parameters]` → the columns.
    tape: Tape,
}

/// Names a column expression may use besides the symbols: the energies.
const ENERGIES: [&str; 2] = ["K", "Pi"];

impl Columns {
    /// Compiles `--column NAME=EXPR` assignments for `eq`.
    pub fn new(eq: &Equations, assignments: &[String]) -> Result<Columns, Failure> {
        let sys = &eq.system;
        let (mut ex, t) = with_time(eq, "--column")?;
        let mut allowed = vec![(TIME.to_string(), ex.sym(t))];
        let symbols: Vec<Symbol> = eq
            .state
            .symbols()
            .into_iter()
            .chain(eq.inputs())
            .chain(sys.parameters.iter().map(|p| p.quantity.symbol))
            .collect();
        for &s in &symbols {
            allowed.push((ex.symbol_text(s), ex.sym(s)));
        }
        // `x_dot` for `dot(x)`, as in the CSV's header: the kinematic equation (with
        // declared speeds, `q̇ = W w`; else the speed itself).
        let mut rates: HashMap<Id, Id> = HashMap::new();
        for (&q, &k) in eq.state.coordinates.iter().zip(&eq.state.kinematic) {
            allowed.push((format!("{}_dot", ex.symbol_name(q)), k));
            if let Some(d) = ex.derivative(q, 1) {
                rates.insert(ex.sym(d), k);
            }
        }
        for d in &sys.definitions {
            allowed.push((d.name.clone(), d.value));
        }
        for (name, e) in ENERGIES.into_iter().zip([eq.kinetic_energy, eq.potential_energy]) {
            if ex.lookup(name).is_none() && !sys.definitions.iter().any(|d| d.name == name) {
                allowed.push((name.to_string(), e));
            }
        }
        let mut names = Vec::new();
        let mut values = Vec::new();
        for a in assignments {
            let (name, text) = split(a, "--column")?;
            if names.iter().any(|n| n == name) {
                return Err(Failure::Usage(format!("--column `{a}`: a second column `{name}`")));
            }
            let value = parse(&mut ex, text, a, "--column", &allowed)?;
            values.push(ex.subs(value, &rates));
            names.push(name.to_string());
        }
        let mut reads = vec![t];
        reads.extend(symbols);
        let tape = Tape::compile(&ex, &reads, &values).map_err(|e| Failure::Other(e.into()))?;
        Ok(Columns { names, tape })
    }

    /// The columns along `sol` (sampled states), with the inputs and the parameters in use.
    pub fn values(
        &self,
        sol: &eom_sim::Solution,
        inputs: &Inputs,
        parameters: &[f64],
    ) -> Vec<(String, Vec<f64>)> {
        let mut cols: Vec<(String, Vec<f64>)> =
            self.names.iter().map(|n| (n.clone(), Vec::with_capacity(sol.len()))).collect();
        if cols.is_empty() {
            return cols;
        }
        let nu = inputs.names.len();
        let mut u = vec![0.0; nu];
        let mut scratch = self.tape.new_scratch();
        let mut out = vec![0.0; self.names.len()];
        let mut args = Vec::new();
        for (k, &t) in sol.times().iter().enumerate() {
            inputs.at(t, &mut u);
            args.clear();
            args.push(t);
            args.extend_from_slice(sol.state(k));
            args.extend_from_slice(&u);
            args.extend_from_slice(parameters);
            self.tape.eval(&args, &mut scratch, &mut out);
            for (c, &v) in cols.iter_mut().zip(&out) {
                c.1.push(v);
            }
        }
        cols
    }
}
