//! The compiled tape: the DAG lowered once to a flat register program, then evaluated
//! fast and without allocation, as often as needed.
//!
//! [`Tape::compile`] walks the nodes reachable from the outputs in id order (children
//! first, so every shared node is computed once) and lowers each to simple `f64`
//! instructions: sums and products become chains of binary operations, a term with a
//! negative coefficient a subtraction, a negative power a division, `x^(1/2)` a square root,
//! small integer powers multiplications. Constants are folded, exact rationals are rounded
//! to `f64` once, identical operations are emitted once, and unused values are dropped. A
//! product whose only reader is a sum is fused with it into one `a*b ± c` instruction
//! (rounded twice, like the two operations it replaces: one dispatch saved, same value).
//!
//! The scratch array holds, in this order, the constants, the inputs and the temporaries.
//! [`Tape::eval`] copies the first two in as two block copies, then runs the instructions;
//! temporaries reuse registers whose last reader has run, so the scratch stays small.
//!
//! The tape is the floating-point boundary: it computes exactly what `f64` computes, so
//! dividing by zero gives an infinity or NaN and `ln` of a negative number NaN, where
//! [`Exprs::eval`] reports [`SymError::DivisionByZero`].

use std::collections::HashMap;

use crate::eval::apply;
use crate::{Exprs, Func, Id, Node, Rational, SymError, Symbol};

/// Largest natural power lowered to multiplications (`x^4 = (x*x)*(x*x)`) instead of `powi`.
const MAX_MUL_POWER: u32 = 4;

/// A compiled, ready-to-run evaluation of several expressions at once.
///
/// ```
/// use eom_sym::{Exprs, Tape};
///
/// let mut ex = Exprs::new();
/// let x = ex.coordinate("x");
/// let m = ex.parameter("m");
/// let s = ex.sin(x);
/// let e = ex.mul2(m, s);
/// let inputs = [ex.as_sym(x).unwrap(), ex.as_sym(m).unwrap()];
/// let tape = Tape::compile(&ex, &inputs, &[e, x]).unwrap();
///
/// let mut scratch = tape.new_scratch();
/// let mut out = [0.0; 2];
/// tape.eval(&[0.5, 2.0], &mut scratch, &mut out);
/// assert_eq!(out, [2.0 * 0.5f64.sin(), 0.5]);
/// ```
#[derive(Clone, Debug)]
pub struct Tape {
    /// Loaded into `scratch[..consts.len()]` before the instructions run.
    consts: Vec<f64>,
    /// Number of inputs, loaded right after the constants.
    n_inputs: usize,
    instrs: Vec<Instr>,
    /// The register holding each output.
    outputs: Vec<u32>,
    scratch_len: usize,
}

/// How many operations of each kind a [`Tape`] runs per evaluation.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub adds: usize,
    /// Multiplications.
    pub muls: usize,
    /// Divisions.
    pub divs: usize,
    /// Negations.
    pub negs: usize,
    /// Square roots and integer and real powers (`powi`, `powf`).
    pub powers: usize,
    /// Calls of `sin`, `cos`, `tan`, `exp`, `ln`.
    pub functions: usize,
}

impl OpCounts {
    /// All operations together (a fused multiply-add counts twice, so this may exceed
    /// [`Tape::len`]).
    pub fn total(&self) -> usize {
        self.adds + self.muls + self.divs + self.negs + self.powers + self.functions
    }
}

/// One instruction: the first field is the destination register, the others are operand
/// registers, except the exponent of `Powi`.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Instr {
    /// `a*b + c`, rounded twice (no fused multiply-add): exactly a `Mul` then an `Add`.
    MulAdd(u32, u32, u32, u32),
    /// `a*b - c`.
    MulSub(u32, u32, u32, u32),
    /// `c - a*b`.
    SubMul(u32, u32, u32, u32),
    Add(u32, u32, u32),
    Sub(u32, u32, u32),
    Mul(u32, u32, u32),
    Div(u32, u32, u32),
    Powf(u32, u32, u32),
    Neg(u32, u32),
    Powi(u32, u32, i32),
    Sqrt(u32, u32),
    Sin(u32, u32),
    Cos(u32, u32),
    Tan(u32, u32),
    Exp(u32, u32),
    Ln(u32, u32),
}

impl Tape {
    /// Compiles the evaluation of `outputs`, reading the symbols' values from an input
    /// slice ordered as `inputs` (a symbol listed twice takes the first position; symbols
    /// the outputs do not use are allowed).
    ///
    /// Fails with [`SymError::MissingSymbol`] when an output uses a symbol not in `inputs`.
    pub fn compile(exprs: &Exprs, inputs: &[Symbol], outputs: &[Id]) -> Result<Tape, SymError> {
        let mut position: Vec<Option<u32>> = vec![None; exprs.symbol_count()];
        for (i, s) in inputs.iter().enumerate() {
            if let Some(p) = position.get_mut(s.index())
                && p.is_none()
            {
                *p = Some(index32(i));
            }
        }
        let mut b = Builder::default();
        for i in 0..inputs.len() {
            b.push(Def::Input(index32(i)));
        }
        // Value of every node lowered so far (`u32::MAX` for the others).
        let mut val = vec![u32::MAX; exprs.len()];
        for id in exprs.reachable(outputs) {
            let v = |x: &Id| val[x.index()];
            let y = match exprs.node(id) {
                Node::Num(r) => b.constant(r.to_f64()),
                Node::Sym(s) => match position.get(s.index()).copied().flatten() {
                    // Inputs are the first values, in order.
                    Some(i) => i,
                    None => return Err(SymError::MissingSymbol { name: exprs.symbol_text(*s) }),
                },
                Node::Add(ts) => b.sum(ts.iter().map(v)),
                Node::Mul(fs) => match b.product(exprs, &val, fs) {
                    (true, m) => b.unary(Op::Neg, m),
                    (false, m) => m,
                },
                Node::Pow(base, e) => match exprs.as_num(*e) {
                    Some(r) => b.power(v(base), r),
                    None => b.binary(Op::Powf, v(base), v(e)),
                },
                Node::Call(f, a) => b.unary(Op::Call(*f), v(a)),
            };
            val[id.index()] = y;
        }
        let outs: Vec<u32> = outputs.iter().map(|o| val[o.index()]).collect();
        Ok(b.allocate(inputs.len(), &outs))
    }

    /// Evaluates the outputs at `inputs` (ordered as at compilation) into `outputs`, using
    /// `scratch` as registers; allocates nothing. The arithmetic is plain `f64`: a division
    /// by zero gives an infinity or NaN, it is not detected.
    ///
    /// # Panics
    /// When `inputs` or `outputs` do not have exactly [`Tape::n_inputs`] and
    /// [`Tape::n_outputs`] elements, or `scratch` has fewer than [`Tape::scratch_len`]
    /// (get one from [`Tape::new_scratch`]). These are programming errors.
    pub fn eval(&self, inputs: &[f64], scratch: &mut [f64], outputs: &mut [f64]) {
        assert_eq!(
            inputs.len(),
            self.n_inputs,
            "Tape::eval: got {} inputs, the tape reads {}",
            inputs.len(),
            self.n_inputs
        );
        assert!(
            scratch.len() >= self.scratch_len,
            "Tape::eval: scratch has {} registers, the tape needs {}",
            scratch.len(),
            self.scratch_len
        );
        assert_eq!(
            outputs.len(),
            self.outputs.len(),
            "Tape::eval: room for {} outputs, the tape writes {}",
            outputs.len(),
            self.outputs.len()
        );
        let s = &mut scratch[..self.scratch_len];
        let nc = self.consts.len();
        s[..nc].copy_from_slice(&self.consts);
        s[nc..nc + self.n_inputs].copy_from_slice(inputs);
        for &ins in &self.instrs {
            macro_rules! run {
                ($d:expr, $e:expr) => {
                    s[$d as usize] = $e
                };
            }
            let r = |i: u32| i as usize;
            match ins {
                Instr::MulAdd(d, a, b, c) => run!(d, s[r(a)] * s[r(b)] + s[r(c)]),
                Instr::MulSub(d, a, b, c) => run!(d, s[r(a)] * s[r(b)] - s[r(c)]),
                Instr::SubMul(d, a, b, c) => run!(d, s[r(c)] - s[r(a)] * s[r(b)]),
                Instr::Add(d, a, b) => run!(d, s[r(a)] + s[r(b)]),
                Instr::Sub(d, a, b) => run!(d, s[r(a)] - s[r(b)]),
                Instr::Mul(d, a, b) => run!(d, s[r(a)] * s[r(b)]),
                Instr::Div(d, a, b) => run!(d, s[r(a)] / s[r(b)]),
                Instr::Powf(d, a, b) => run!(d, s[r(a)].powf(s[r(b)])),
                Instr::Neg(d, a) => run!(d, -s[r(a)]),
                Instr::Powi(d, a, n) => run!(d, s[r(a)].powi(n)),
                Instr::Sqrt(d, a) => run!(d, s[r(a)].sqrt()),
                Instr::Sin(d, a) => run!(d, s[r(a)].sin()),
                Instr::Cos(d, a) => run!(d, s[r(a)].cos()),
                Instr::Tan(d, a) => run!(d, s[r(a)].tan()),
                Instr::Exp(d, a) => run!(d, s[r(a)].exp()),
                Instr::Ln(d, a) => run!(d, s[r(a)].ln()),
            }
        }
        for (o, &reg) in outputs.iter_mut().zip(&self.outputs) {
            *o = s[reg as usize];
        }
    }

    /// Evaluates the outputs at `inputs`, allocating the scratch and the result.
    ///
    /// # Panics
    /// When `inputs` does not have exactly [`Tape::n_inputs`] elements.
    pub fn eval_alloc(&self, inputs: &[f64]) -> Vec<f64> {
        let mut scratch = self.new_scratch();
        let mut out = vec![0.0; self.outputs.len()];
        self.eval(inputs, &mut scratch, &mut out);
        out
    }

    /// A scratch array of the right length for [`Tape::eval`].
    pub fn new_scratch(&self) -> Vec<f64> {
        vec![0.0; self.scratch_len]
    }

    /// Number of registers [`Tape::eval`] needs: constants, inputs and temporaries.
    pub fn scratch_len(&self) -> usize {
        self.scratch_len
    }

    /// Number of instructions (the block copies of constants and inputs not counted).
    pub fn len(&self) -> usize {
        self.instrs.len()
    }

    /// Whether there is no instruction: every output is a constant or an input.
    pub fn is_empty(&self) -> bool {
        self.instrs.is_empty()
    }

    /// Number of input values [`Tape::eval`] reads.
    pub fn n_inputs(&self) -> usize {
        self.n_inputs
    }

    /// Number of output values [`Tape::eval`] writes.
    pub fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    /// Number of distinct constants the tape loads.
    pub fn n_constants(&self) -> usize {
        self.consts.len()
    }

    /// How many operations of each kind one evaluation runs.
    pub fn op_counts(&self) -> OpCounts {
        let mut c = OpCounts::default();
        for ins in &self.instrs {
            let n = match ins {
                Instr::MulAdd(..) | Instr::MulSub(..) | Instr::SubMul(..) => {
                    c.muls += 1;
                    &mut c.adds
                }
                Instr::Add(..) | Instr::Sub(..) => &mut c.adds,
                Instr::Mul(..) => &mut c.muls,
                Instr::Div(..) => &mut c.divs,
                Instr::Neg(..) => &mut c.negs,
                Instr::Powf(..) | Instr::Powi(..) | Instr::Sqrt(..) => &mut c.powers,
                Instr::Sin(..)
                | Instr::Cos(..)
                | Instr::Tan(..)
                | Instr::Exp(..)
                | Instr::Ln(..) => &mut c.functions,
            };
            *n += 1;
        }
        c
    }
}

fn index32(i: usize) -> u32 {
    u32::try_from(i).expect("tape larger than 2^32 values")
}

// ---- lowering to SSA values ----------------------------------------------------------

/// An operation on values.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
enum Op {
    MulAdd,
    MulSub,
    SubMul,
    Add,
    Sub,
    Mul,
    Div,
    Powf,
    Neg,
    Powi(i32),
    Sqrt,
    Call(Func),
}

impl Op {
    /// Number of operands.
    fn arity(self) -> usize {
        match self {
            Op::MulAdd | Op::MulSub | Op::SubMul => 3,
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Powf => 2,
            Op::Neg | Op::Powi(_) | Op::Sqrt | Op::Call(_) => 1,
        }
    }

    /// The value, computed exactly as [`Tape::eval`] computes it (`y` unused if unary).
    fn compute(self, x: f64, y: f64) -> f64 {
        match self {
            Op::MulAdd | Op::MulSub | Op::SubMul => unreachable!("fused only after folding"),
            Op::Add => x + y,
            Op::Sub => x - y,
            Op::Mul => x * y,
            Op::Div => x / y,
            Op::Powf => x.powf(y),
            Op::Neg => -x,
            Op::Powi(n) => x.powi(n),
            Op::Sqrt => x.sqrt(),
            Op::Call(f) => apply(f, x),
        }
    }

    fn instr(self, d: u32, [a, b, c]: [u32; 3]) -> Instr {
        match self {
            Op::MulAdd => Instr::MulAdd(d, a, b, c),
            Op::MulSub => Instr::MulSub(d, a, b, c),
            Op::SubMul => Instr::SubMul(d, a, b, c),
            Op::Add => Instr::Add(d, a, b),
            Op::Sub => Instr::Sub(d, a, b),
            Op::Mul => Instr::Mul(d, a, b),
            Op::Div => Instr::Div(d, a, b),
            Op::Powf => Instr::Powf(d, a, b),
            Op::Neg => Instr::Neg(d, a),
            Op::Powi(n) => Instr::Powi(d, a, n),
            Op::Sqrt => Instr::Sqrt(d, a),
            Op::Call(Func::Sin) => Instr::Sin(d, a),
            Op::Call(Func::Cos) => Instr::Cos(d, a),
            Op::Call(Func::Tan) => Instr::Tan(d, a),
            Op::Call(Func::Exp) => Instr::Exp(d, a),
            Op::Call(Func::Ln) => Instr::Ln(d, a),
        }
    }
}

/// The definition of a value (values are numbered in definition order, so operands come
/// before their users).
#[derive(Clone, Copy, Debug)]
enum Def {
    Const(f64),
    Input(u32),
    /// The first [`Op::arity`] operands are meaningful.
    Op(Op, [u32; 3]),
}

impl Def {
    fn operands(&self) -> &[u32] {
        match self {
            Def::Op(op, args) => &args[..op.arity()],
            _ => &[],
        }
    }
}

/// `|r| = whole + half/2`, for exponents lowered without `powf`.
#[derive(Clone, Copy, Debug)]
struct Exponent {
    negative: bool,
    whole: u32,
    half: bool,
}

impl Exponent {
    /// `r` as an integer or half-integer exponent, if it is one of reasonable size.
    fn of(r: &Rational) -> Option<Exponent> {
        let twice = (r + r).to_i64()?;
        let magnitude = u32::try_from(twice.unsigned_abs() / 2).ok()?;
        Some(Exponent { negative: twice < 0, whole: magnitude, half: twice % 2 != 0 })
    }
}

/// Builds SSA values with constant folding and value numbering.
#[derive(Debug, Default)]
struct Builder {
    defs: Vec<Def>,
    consts: HashMap<u64, u32>,
    ops: HashMap<(Op, u32, u32), u32>,
}

impl Builder {
    fn push(&mut self, d: Def) -> u32 {
        let v = index32(self.defs.len());
        self.defs.push(d);
        v
    }

    fn constant(&mut self, x: f64) -> u32 {
        if let Some(&v) = self.consts.get(&x.to_bits()) {
            return v;
        }
        let v = self.push(Def::Const(x));
        self.consts.insert(x.to_bits(), v);
        v
    }

    /// The value of `v` when it is a constant.
    fn value(&self, v: u32) -> Option<f64> {
        match self.defs[v as usize] {
            Def::Const(x) => Some(x),
            _ => None,
        }
    }

    /// `m` when `v` is `-m`.
    fn negated(&self, v: u32) -> Option<u32> {
        match self.defs[v as usize] {
            Def::Op(Op::Neg, [m, ..]) => Some(m),
            _ => None,
        }
    }

    fn unary(&mut self, op: Op, a: u32) -> u32 {
        debug_assert_eq!(op.arity(), 1);
        if let Some(x) = self.value(a) {
            return self.constant(op.compute(x, 0.0));
        }
        if op == Op::Neg
            && let Some(m) = self.negated(a)
        {
            return m;
        }
        self.intern(op, a, 0)
    }

    fn binary(&mut self, op: Op, a: u32, b: u32) -> u32 {
        debug_assert_eq!(op.arity(), 2);
        let (x, y) = (self.value(a), self.value(b));
        if let (Some(x), Some(y)) = (x, y) {
            return self.constant(op.compute(x, y));
        }
        // Identities exact in floating point (up to the sign of a zero sum).
        match (op, x, y) {
            (Op::Mul, Some(1.0), _) | (Op::Add, Some(0.0), _) => return b,
            (Op::Mul | Op::Div, _, Some(1.0)) | (Op::Add | Op::Sub, _, Some(0.0)) => return a,
            (Op::Mul, Some(-1.0), _) => return self.unary(Op::Neg, b),
            (Op::Mul | Op::Div, _, Some(-1.0)) | (Op::Sub, Some(0.0), _) => {
                let n = if op == Op::Sub { b } else { a };
                return self.unary(Op::Neg, n);
            }
            _ => {}
        }
        if matches!(op, Op::Mul | Op::Div)
            && let (Some(a), Some(b)) = (self.negated(a), self.negated(b))
        {
            return self.binary(op, a, b);
        }
        let (a, b) = if matches!(op, Op::Add | Op::Mul) && a > b { (b, a) } else { (a, b) };
        self.intern(op, a, b)
    }

    fn intern(&mut self, op: Op, a: u32, b: u32) -> u32 {
        if let Some(&v) = self.ops.get(&(op, a, b)) {
            return v;
        }
        let v = self.push(Def::Op(op, [a, b, 0]));
        self.ops.insert((op, a, b), v);
        v
    }

    /// `vs[0] op vs[1] op ...`, left to right, so that sums and products sharing a prefix
    /// (`x₂ = a + b`, `x₃ = a + b + c`) share its instructions; `None` for no values.
    fn chain(&mut self, op: Op, vs: &[u32]) -> Option<u32> {
        let (&first, rest) = vs.split_first()?;
        Some(rest.iter().fold(first, |acc, &v| self.binary(op, acc, v)))
    }

    /// The sum of the terms: positive terms first, then the folded constant, then the
    /// negated terms subtracted.
    fn sum(&mut self, terms: impl Iterator<Item = u32>) -> u32 {
        let mut c = 0.0;
        let (mut pos, mut neg) = (Vec::new(), Vec::new());
        for t in terms {
            if let Some(x) = self.value(t) {
                c += x;
            } else if let Some(m) = self.negated(t) {
                neg.push(m);
            } else {
                pos.push(t);
            }
        }
        if c != 0.0 {
            pos.push(self.constant(c));
        }
        match self.chain(Op::Add, &pos) {
            Some(acc) => neg.iter().fold(acc, |acc, &m| self.binary(Op::Sub, acc, m)),
            None => match self.chain(Op::Add, &neg) {
                Some(n) => self.unary(Op::Neg, n),
                None => self.constant(0.0),
            },
        }
    }

    /// The product of the factors as (negative, magnitude): constant factors folded into one
    /// coefficient, factors with negative integer or half-integer exponents divided by.
    fn product(&mut self, exprs: &Exprs, val: &[u32], factors: &[Id]) -> (bool, u32) {
        let mut coef = 1.0;
        let mut negative = false;
        let (mut num, mut den) = (Vec::new(), Vec::new());
        for &f in factors {
            let v = val[f.index()];
            if let Some(x) = self.value(v) {
                coef *= x;
                continue;
            }
            if let Node::Pow(base, e) = *exprs.node(f)
                && let Some(e) = exprs.as_num(e).and_then(Exponent::of)
                && e.negative
            {
                den.push(self.natural_power(val[base.index()], e));
                continue;
            }
            match self.negated(v) {
                Some(m) => {
                    negative = !negative;
                    num.push(m);
                }
                None => num.push(v),
            }
        }
        if coef < 0.0 {
            negative = !negative;
            coef = -coef;
        }
        let k = self.constant(coef);
        let top = match self.chain(Op::Mul, &num) {
            Some(n) => self.binary(Op::Mul, k, n),
            None => k,
        };
        let m = match self.chain(Op::Mul, &den) {
            Some(d) => self.binary(Op::Div, top, d),
            None => top,
        };
        (negative, m)
    }

    /// `b^|e|`.
    fn natural_power(&mut self, b: u32, e: Exponent) -> u32 {
        let whole = (e.whole > 0).then(|| self.int_power(b, e.whole));
        let root = e.half.then(|| self.unary(Op::Sqrt, b));
        match (whole, root) {
            (Some(w), Some(r)) => self.binary(Op::Mul, w, r),
            (Some(v), None) | (None, Some(v)) => v,
            (None, None) => self.constant(1.0),
        }
    }

    /// `b^n` for a natural `n`.
    fn int_power(&mut self, b: u32, n: u32) -> u32 {
        if let Some(m) = self.negated(b) {
            let p = self.int_power(m, n);
            return if n.is_multiple_of(2) { p } else { self.unary(Op::Neg, p) };
        }
        match n {
            0 => self.constant(1.0),
            1 => b,
            2 => self.binary(Op::Mul, b, b),
            3 => {
                let sq = self.binary(Op::Mul, b, b);
                self.binary(Op::Mul, sq, b)
            }
            4 => {
                let sq = self.binary(Op::Mul, b, b);
                self.binary(Op::Mul, sq, sq)
            }
            _ => match i32::try_from(n) {
                Ok(n) => self.unary(Op::Powi(n), b),
                Err(_) => {
                    let e = self.constant(f64::from(n));
                    self.binary(Op::Powf, b, e)
                }
            },
        }
    }

    /// `b^r` for a number `r`.
    fn power(&mut self, b: u32, r: &Rational) -> u32 {
        match Exponent::of(r) {
            Some(e) if !e.negative => self.natural_power(b, e),
            Some(e) if e.half || e.whole <= MAX_MUL_POWER => {
                let p = self.natural_power(b, e);
                let one = self.constant(1.0);
                self.binary(Op::Div, one, p)
            }
            Some(Exponent { whole, .. }) if i32::try_from(whole).is_ok() => {
                self.unary(Op::Powi(-(whole as i32)), b)
            }
            _ => {
                let e = self.constant(r.to_f64());
                self.binary(Op::Powf, b, e)
            }
        }
    }

    // ---- registers -------------------------------------------------------------------

    /// Drops the values the outputs do not need, fuses multiplications into the sum that
    /// is their only reader, and assigns registers: constants, then the inputs, then
    /// temporaries, reused once their last reader has run.
    fn allocate(self, n_inputs: usize, outs: &[u32]) -> Tape {
        let mut defs = self.defs;
        let n = defs.len();
        let mut live = vec![false; n];
        for &o in outs {
            live[o as usize] = true;
        }
        for i in (0..n).rev() {
            if live[i] {
                for &a in defs[i].operands() {
                    live[a as usize] = true;
                }
            }
        }
        fuse_multiply_add(&mut defs, &mut live, outs);

        let mut reg = vec![u32::MAX; n];
        let mut consts = Vec::new();
        for (i, d) in defs.iter().enumerate() {
            if let Def::Const(x) = *d
                && live[i]
            {
                reg[i] = index32(consts.len());
                consts.push(x);
            }
        }
        for (i, d) in defs.iter().enumerate() {
            if let Def::Input(k) = *d {
                reg[i] = index32(consts.len() + k as usize);
            }
        }
        // The last instruction reading each value; outputs are read after all of them.
        let mut last = vec![0usize; n];
        for (i, d) in defs.iter().enumerate() {
            if live[i] {
                for &a in d.operands() {
                    last[a as usize] = i;
                }
            }
        }
        for &o in outs {
            last[o as usize] = usize::MAX;
        }
        let mut next = consts.len() + n_inputs;
        let mut free: Vec<u32> = Vec::new();
        let mut instrs = Vec::new();
        for (i, d) in defs.iter().enumerate() {
            let Def::Op(op, _) = *d else { continue };
            if !live[i] {
                continue;
            }
            let mut regs = [0; 3];
            for (k, &x) in d.operands().iter().enumerate() {
                regs[k] = reg[x as usize];
                // A temporary read here for the last time is free for the result.
                let first_read = !d.operands()[..k].contains(&x);
                if first_read && matches!(defs[x as usize], Def::Op(..)) && last[x as usize] == i {
                    free.push(reg[x as usize]);
                }
            }
            let dst = free.pop().unwrap_or_else(|| {
                next += 1;
                index32(next - 1)
            });
            reg[i] = dst;
            instrs.push(op.instr(dst, regs));
        }
        Tape {
            consts,
            n_inputs,
            instrs,
            outputs: outs.iter().map(|&o| reg[o as usize]).collect(),
            scratch_len: next,
        }
    }
}

/// Rewrites `a*b + c`, `a*b - c` and `c - a*b`, where the product has no other reader, as
/// one fused instruction (still two roundings, so the value is unchanged) and drops the
/// product: one dispatch instead of two.
fn fuse_multiply_add(defs: &mut [Def], live: &mut [bool], outs: &[u32]) {
    let mut readers = vec![0u32; defs.len()];
    for (i, d) in defs.iter().enumerate() {
        if live[i] {
            for &a in d.operands() {
                readers[a as usize] += 1;
            }
        }
    }
    for &o in outs {
        // Read once more after the tape: never fused away.
        readers[o as usize] += 1;
    }
    for i in 0..defs.len() {
        let Def::Op(op @ (Op::Add | Op::Sub), [a, b, _]) = defs[i] else { continue };
        if !live[i] {
            continue;
        }
        let product = |v: u32| match defs[v as usize] {
            Def::Op(Op::Mul, [x, y, _]) if readers[v as usize] == 1 => Some((x, y)),
            _ => None,
        };
        let (fused, (x, y), other, m) = match (product(a), product(b)) {
            (Some(p), _) => (if op == Op::Add { Op::MulAdd } else { Op::MulSub }, p, b, a),
            (None, Some(p)) => (if op == Op::Add { Op::MulAdd } else { Op::SubMul }, p, a, b),
            (None, None) => continue,
        };
        defs[i] = Def::Op(fused, [x, y, other]);
        live[m as usize] = false;
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// A store with the plain symbols `x`, `y`, `z`.
    fn store() -> (Exprs, [Id; 3], Vec<Symbol>) {
        let mut ex = Exprs::new();
        let xs = [ex.plain("x"), ex.plain("y"), ex.plain("z")];
        let syms = xs.iter().map(|&v| ex.as_sym(v).unwrap()).collect();
        (ex, xs, syms)
    }

    fn num(ex: &mut Exprs, p: i64, q: i64) -> Id {
        ex.num(Rational::frac(p, q).unwrap())
    }

    /// Whether `a` (tape) and `b` (`eval_many`) agree to 1e-12 relative to `scale`; NaN
    /// matches NaN.
    fn close(a: f64, b: f64, scale: f64) -> bool {
        (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= 1e-12 * scale
    }

    /// Compiles `outputs` and checks the tape against `eval_many` at `point`, relative to
    /// the largest magnitude among the intermediate values (so a cancellation does not
    /// count rounding noise as a difference).
    fn check(ex: &Exprs, syms: &[Symbol], outputs: &[Id], point: &[f64]) -> Tape {
        let tape = Tape::compile(ex, syms, outputs).unwrap();
        assert_eq!((tape.n_inputs(), tape.n_outputs()), (syms.len(), outputs.len()));
        let value = |s: Symbol| syms.iter().position(|&t| t == s).map(|i| point[i]);
        let expected = ex.eval_many(outputs, &value).unwrap();
        let got = tape.eval_alloc(point);
        // Twice through one scratch: nothing may depend on leftovers.
        let mut scratch = vec![f64::NAN; tape.scratch_len() + 3];
        let mut again = vec![0.0; outputs.len()];
        tape.eval(point, &mut scratch, &mut again);
        tape.eval(point, &mut scratch, &mut again);
        for (k, &o) in outputs.iter().enumerate() {
            let inner = ex.eval_many(&ex.reachable(&[o]), &value).unwrap();
            let scale = inner.iter().filter(|v| v.is_finite()).fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(
                close(got[k], expected[k], scale),
                "{}: tape {} vs eval {} at {point:?}",
                ex.to_text(o),
                got[k],
                expected[k]
            );
            assert_eq!(got[k].to_bits(), again[k].to_bits());
        }
        tape
    }

    type Build = fn(&mut Exprs, [Id; 3]) -> Vec<Id>;

    const CASES: &[(&str, Build)] = &[
        ("polynomial", |ex, [x, y, z]| {
            let x2 = ex.powi(x, 2);
            let three = ex.int(3);
            let a = ex.mul(&[three, x2, y]);
            let m2 = ex.int(-2);
            let b = ex.mul(&[m2, x, y, z]);
            let five = ex.int(5);
            let p = ex.add(&[a, b, five]);
            let s = ex.add(&[x, y, z]);
            let cube = ex.powi(s, 3);
            let quartic = ex.powi(s, 4);
            let big = ex.powi(x, 9);
            vec![p, cube, quartic, big]
        }),
        ("shared subexpressions", |ex, [x, y, z]| {
            let u = ex.add2(x, y);
            let s = ex.sin(u);
            let c = ex.cos(u);
            let s2 = ex.mul2(s, s);
            let sz = ex.mul2(s, z);
            let cs = ex.mul2(c, s);
            let e = ex.add(&[s2, sz, cs]);
            let f = ex.mul2(e, c);
            vec![e, f, s]
        }),
        ("functions", |ex, [x, y, z]| {
            let s = ex.sin(x);
            let c = ex.cos(y);
            let t = ex.call(Func::Tan, z);
            let e = ex.call(Func::Exp, x);
            let l = ex.call(Func::Ln, y);
            let r = ex.sqrt(z);
            let x2 = ex.powi(x, 2);
            let one = ex.one();
            let p = ex.add2(x2, one);
            let lp = ex.call(Func::Ln, p);
            let nested = ex.sin(e);
            vec![s, c, t, e, l, r, lp, nested]
        }),
        ("negative powers", |ex, [x, y, z]| {
            let a = ex.powi(x, -1);
            let b = ex.powi(y, -2);
            let c = ex.powi(x, -7);
            let cz = ex.mul2(c, z);
            let y3 = ex.powi(y, -3);
            let zh = num(ex, -1, 2);
            let zr = ex.pow(z, zh);
            let seven = ex.int(7);
            let q = ex.mul(&[seven, x, y3, zr]);
            let s = ex.add2(x, z);
            let si = ex.powi(s, -2);
            vec![a, b, c, cz, q, si]
        }),
        ("rational powers", |ex, [x, y, z]| {
            let mut out = vec![ex.sqrt(x)];
            for (p, q) in [(3, 2), (-1, 2), (2, 3), (-5, 2), (7, 3), (1, 5)] {
                let e = num(ex, p, q);
                out.push(ex.pow(y, e));
            }
            let h = num(ex, 5, 2);
            let zh = ex.pow(z, h);
            out.push(ex.mul2(x, zh));
            out
        }),
        ("constants only", |ex, _| {
            let two = ex.int(2);
            let r = ex.sqrt(two);
            let k = num(ex, 3, 7);
            let a = ex.add2(r, k);
            let one = ex.one();
            let s = ex.sin(one);
            let l = ex.call(Func::Ln, two);
            let three = ex.int(3);
            let l3 = ex.mul2(l, three);
            let e = ex.pow(two, k);
            vec![a, s, l3, e, two]
        }),
        ("an input alone", |_, [_, y, _]| vec![y]),
        ("duplicate outputs", |ex, [x, y, _]| {
            let e = ex.mul2(x, y);
            let s = ex.sin(e);
            vec![s, s, x, s, e]
        }),
        ("symbolic exponents", |ex, [x, y, _]| {
            let a = ex.pow(x, y);
            let two = ex.int(2);
            let b = ex.pow(two, x);
            vec![a, b]
        }),
        ("signs", |ex, [x, y, z]| {
            let a = ex.sub(x, y);
            let nx = ex.neg(x);
            let b = ex.sub(nx, y);
            let c = ex.mul2(nx, y);
            let two = ex.int(2);
            let d = ex.sub(two, x);
            let s = ex.add2(x, y);
            let ns = ex.neg(s);
            let e = ex.mul2(ns, z);
            let m3 = ex.int(-3);
            let m3x = ex.mul2(m3, x);
            let f = ex.add2(m3x, y);
            let g = ex.neg(m3x);
            vec![a, b, c, d, e, f, g, nx]
        }),
        ("quotients", |ex, [x, y, z]| {
            let s = ex.add2(y, z);
            let a = ex.div(x, s);
            let one = ex.one();
            let m1 = ex.int(-1);
            let xp = ex.add2(x, one);
            let xm = ex.add2(x, m1);
            let b = ex.div(xp, xm);
            let c = ex.div(one, x);
            let xy = ex.mul2(x, y);
            let d = ex.div(z, xy);
            vec![a, b, c, d]
        }),
        ("no outputs", |_, _| vec![]),
    ];

    const POINTS: &[[f64; 3]] = &[[0.7, 1.3, 2.1], [1.9, 0.4, 0.25], [-0.6, 1.1, 3.0]];

    #[test]
    fn tape_matches_eval() {
        for (name, build) in CASES {
            let (mut ex, xs, syms) = store();
            let outputs = build(&mut ex, xs);
            for point in POINTS {
                let tape = check(&ex, &syms, &outputs, point);
                assert!(tape.scratch_len() <= ex.dag_size(&outputs) + syms.len(), "{name}");
            }
        }
    }

    #[test]
    fn lowering_picks_cheap_instructions() {
        let (mut ex, [x, y, _], syms) = store();
        let counts = |ex: &Exprs, e: Id| Tape::compile(ex, &syms, &[e]).unwrap().op_counts();
        let none = OpCounts::default();
        let e = ex.sub(x, y);
        assert_eq!(counts(&ex, e), OpCounts { adds: 1, ..none });
        let e = ex.div(x, y);
        assert_eq!(counts(&ex, e), OpCounts { divs: 1, ..none });
        let e = ex.sqrt(x);
        assert_eq!(counts(&ex, e), OpCounts { powers: 1, ..none });
        let e = ex.powi(x, 2);
        assert_eq!(counts(&ex, e), OpCounts { muls: 1, ..none });
        let e = ex.powi(x, 4);
        assert_eq!(counts(&ex, e), OpCounts { muls: 2, ..none });
        let e = ex.neg(x);
        assert_eq!(counts(&ex, e), OpCounts { negs: 1, ..none });
        // -x - y: one negation of a sum.
        let nx = ex.neg(x);
        let e = ex.sub(nx, y);
        assert_eq!(counts(&ex, e), OpCounts { adds: 1, negs: 1, ..none });
        // 3x - 2y: two scalings and a subtraction.
        let (three, two) = (ex.int(3), ex.int(2));
        let (a, b) = (ex.mul2(three, x), ex.mul2(two, y));
        let e = ex.sub(a, b);
        assert_eq!(counts(&ex, e), OpCounts { adds: 1, muls: 2, ..none });
        // x^(3/2) / y^2 = x*sqrt(x) / (y*y).
        let h = num(&mut ex, 3, 2);
        let xh = ex.pow(x, h);
        let y2 = ex.powi(y, -2);
        let e = ex.mul2(xh, y2);
        assert_eq!(counts(&ex, e), OpCounts { muls: 2, divs: 1, powers: 1, ..none });
        // sin(x) and cos(x) with x^2 shared.
        let x2 = ex.powi(x, 2);
        let (s, c) = (ex.sin(x2), ex.cos(x2));
        let tape = Tape::compile(&ex, &syms, &[s, c, x2]).unwrap();
        assert_eq!(tape.op_counts(), OpCounts { muls: 1, functions: 2, ..none });
        assert_eq!(tape.len(), 3);
        // (-x-y)^2 squares x+y, no negation.
        let s = ex.add2(x, y);
        let ns = ex.neg(s);
        let e = ex.powi(ns, 2);
        assert_eq!(counts(&ex, e), OpCounts { adds: 1, muls: 1, ..none });
    }

    #[test]
    fn products_fuse_into_their_only_sum() {
        let (mut ex, [x, y, z], syms) = store();
        let xy = ex.mul2(x, y);
        let nxy = ex.neg(xy);
        let nz = ex.neg(z);
        let one = OpCounts { adds: 1, muls: 1, ..Default::default() };
        for e in [ex.add2(xy, z), ex.add2(nxy, z), ex.add2(xy, nz)] {
            let tape = check(&ex, &syms, &[e], &[0.3, 0.7, 1.1]);
            assert_eq!((tape.len(), tape.op_counts()), (1, one), "{}", ex.to_text(e));
        }
        // A product with another reader stays on its own.
        let s = ex.sin(xy);
        let e = ex.add2(xy, s);
        let tape = check(&ex, &syms, &[e], &[0.3, 0.7, 1.1]);
        assert_eq!(tape.len(), 3);
        let tape = check(&ex, &syms, &[e, xy], &[0.3, 0.7, 1.1]);
        assert_eq!(tape.len(), 3);
        // An output is read after the tape, so it is never fused away.
        let e = ex.add2(xy, z);
        let tape = check(&ex, &syms, &[e, xy], &[0.3, 0.7, 1.1]);
        assert_eq!(tape.len(), 2);
    }

    #[test]
    fn constants_and_inputs_need_no_instruction() {
        let (mut ex, [x, _, _], syms) = store();
        let two = ex.int(2);
        let r = ex.sqrt(two);
        let k = num(&mut ex, 1, 3);
        let c = ex.add2(r, k);
        let tape = Tape::compile(&ex, &syms, &[c, x, c]).unwrap();
        assert!(tape.is_empty());
        assert_eq!(tape.n_constants(), 1);
        assert_eq!(
            tape.eval_alloc(&[5.0, 6.0, 7.0]),
            [2f64.sqrt() + 1.0 / 3.0, 5.0, 2f64.sqrt() + 1.0 / 3.0]
        );
    }

    #[test]
    fn division_by_zero_is_float() {
        let (mut ex, [x, y, _], syms) = store();
        let q = ex.div(y, x);
        let l = ex.call(Func::Ln, x);
        let xm = ex.powi(x, -2);
        let tape = Tape::compile(&ex, &syms, &[q, l, xm]).unwrap();
        let out = tape.eval_alloc(&[0.0, 1.0, 0.0]);
        assert_eq!(out, [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY]);
        let out = tape.eval_alloc(&[0.0, 0.0, 0.0]);
        assert!(out[0].is_nan());
        assert!(ex.eval(q, &|_| Some(0.0)).is_err());
    }

    #[test]
    fn missing_symbols_are_named() {
        let (mut ex, [x, y, _], syms) = store();
        let q = ex.coordinate("q");
        let qd = ex.dot(q).unwrap();
        let e = ex.mul2(x, y);
        let err = Tape::compile(&ex, &syms[..1], &[e]).unwrap_err();
        assert_eq!(err, SymError::MissingSymbol { name: "y".into() });
        let f = ex.add2(x, qd);
        let err = Tape::compile(&ex, &syms, &[f]).unwrap_err();
        assert_eq!(err, SymError::MissingSymbol { name: "dot(q)".into() });
        // Unused and repeated inputs are fine; a repeated one reads its first position.
        let qs = ex.as_sym(q).unwrap();
        let tape = Tape::compile(&ex, &[syms[1], qs, syms[0], syms[1]], &[e]).unwrap();
        assert_eq!(tape.eval_alloc(&[3.0, 0.0, 2.0, 100.0]), [6.0]);
    }

    #[test]
    #[should_panic(expected = "Tape::eval: got 2 inputs, the tape reads 3")]
    fn wrong_input_count_panics() {
        let (ex, [x, _, _], syms) = store();
        Tape::compile(&ex, &syms, &[x]).unwrap().eval_alloc(&[1.0, 2.0]);
    }

    #[test]
    #[should_panic(expected = "Tape::eval: scratch has 0 registers")]
    fn short_scratch_panics() {
        let (ex, [x, _, _], syms) = store();
        Tape::compile(&ex, &syms, &[x]).unwrap().eval(&[1.0; 3], &mut [], &mut [0.0]);
    }

    #[test]
    #[should_panic(expected = "Tape::eval: room for 2 outputs, the tape writes 1")]
    fn wrong_output_count_panics() {
        let (ex, [x, _, _], syms) = store();
        let tape = Tape::compile(&ex, &syms, &[x]).unwrap();
        tape.eval(&[1.0; 3], &mut tape.new_scratch(), &mut [0.0; 2]);
    }

    #[test]
    fn registers_are_reused_along_a_chain() {
        let (mut ex, [x, y, _], syms) = store();
        let mut e = x;
        for _ in 0..300 {
            let s = ex.sin(e);
            let sy = ex.mul2(s, y);
            e = ex.add2(sy, x);
        }
        let nodes = ex.dag_size(&[e]);
        let tape = Tape::compile(&ex, &syms, &[e]).unwrap();
        assert!(nodes > 900);
        // sin, then y*sin + x fused.
        assert_eq!(tape.len(), 600);
        assert_eq!(
            tape.op_counts(),
            OpCounts { adds: 300, muls: 300, functions: 300, ..Default::default() }
        );
        assert!(tape.scratch_len() <= 3 + 2, "scratch {}", tape.scratch_len());
        check(&ex, &syms, &[e], &[0.3, 0.9, 0.0]);
    }

    /// A random expression over `x`, `y`, `z`; [`build`] keeps ln, sqrt, negative and
    /// fractional powers on positive arguments (`a² + 1`) and exp on bounded ones.
    #[derive(Clone, Debug)]
    enum Tree {
        Sym(usize),
        Num(i64, i64),
        Add(Box<Tree>, Box<Tree>),
        Sub(Box<Tree>, Box<Tree>),
        Mul(Box<Tree>, Box<Tree>),
        Div(Box<Tree>, Box<Tree>),
        Neg(Box<Tree>),
        Powi(Box<Tree>, i64),
        Powr(Box<Tree>, i64, i64),
        Sqrt(Box<Tree>),
        Call(Func, Box<Tree>),
    }

    fn tree() -> impl Strategy<Value = Tree> {
        let leaf = prop_oneof![
            3 => (0..3usize).prop_map(Tree::Sym),
            1 => (-5i64..=5, 1i64..=3).prop_map(|(p, q)| Tree::Num(p, q)),
        ];
        leaf.prop_recursive(5, 40, 2, |t| {
            let b = |t: Tree| Box::new(t);
            let func = prop_oneof![
                Just(Func::Sin),
                Just(Func::Cos),
                Just(Func::Tan),
                Just(Func::Exp),
                Just(Func::Ln)
            ];
            prop_oneof![
                (t.clone(), t.clone()).prop_map(move |(x, y)| Tree::Add(b(x), b(y))),
                (t.clone(), t.clone()).prop_map(move |(x, y)| Tree::Sub(b(x), b(y))),
                (t.clone(), t.clone()).prop_map(move |(x, y)| Tree::Mul(b(x), b(y))),
                (t.clone(), t.clone()).prop_map(move |(x, y)| Tree::Div(b(x), b(y))),
                t.clone().prop_map(move |x| Tree::Neg(b(x))),
                (t.clone(), -4i64..=4).prop_map(move |(x, n)| Tree::Powi(b(x), n)),
                (t.clone(), -5i64..=5, 2i64..=3).prop_map(move |(x, p, q)| Tree::Powr(b(x), p, q)),
                t.clone().prop_map(move |x| Tree::Sqrt(b(x))),
                (func, t).prop_map(move |(f, x)| Tree::Call(f, b(x))),
            ]
        })
    }

    fn build(ex: &mut Exprs, xs: &[Id; 3], t: &Tree) -> Id {
        let positive = |ex: &mut Exprs, a: Id| {
            let a2 = ex.powi(a, 2);
            let one = ex.one();
            ex.add2(a2, one)
        };
        match t {
            Tree::Sym(i) => xs[*i],
            Tree::Num(p, q) => num(ex, *p, *q),
            Tree::Add(a, b) | Tree::Sub(a, b) | Tree::Mul(a, b) | Tree::Div(a, b) => {
                let (a, b) = (build(ex, xs, a), build(ex, xs, b));
                match t {
                    Tree::Add(..) => ex.add2(a, b),
                    Tree::Sub(..) => ex.sub(a, b),
                    Tree::Mul(..) => ex.mul2(a, b),
                    _ => {
                        let b = positive(ex, b);
                        ex.div(a, b)
                    }
                }
            }
            Tree::Neg(a) => {
                let a = build(ex, xs, a);
                ex.neg(a)
            }
            Tree::Powi(a, n) => {
                let a = build(ex, xs, a);
                let a = if *n < 0 { positive(ex, a) } else { a };
                ex.powi(a, *n)
            }
            Tree::Powr(a, p, q) => {
                let a = build(ex, xs, a);
                let a = positive(ex, a);
                let e = num(ex, *p, *q);
                ex.pow(a, e)
            }
            Tree::Sqrt(a) => {
                let a = build(ex, xs, a);
                let a = positive(ex, a);
                ex.sqrt(a)
            }
            Tree::Call(f, a) => {
                let a = build(ex, xs, a);
                let a = match f {
                    // tan on [-1, 1], exp on [-1/2, 1/2], ln on [1, ∞).
                    Func::Tan => ex.sin(a),
                    Func::Exp => {
                        let d = positive(ex, a);
                        ex.div(a, d)
                    }
                    Func::Ln => positive(ex, a),
                    Func::Sin | Func::Cos => a,
                };
                ex.call(*f, a)
            }
        }
    }

    proptest! {
        #[test]
        fn random_expressions_match_eval(
            trees in prop::collection::vec(tree(), 1..4),
            point in prop::array::uniform3(-2.0f64..2.0),
        ) {
            let (mut ex, xs, syms) = store();
            let mut outputs: Vec<Id> = trees.iter().map(|t| build(&mut ex, &xs, t)).collect();
            // Subexpressions shared across outputs, and an output repeated.
            outputs.push(outputs[0]);
            check(&ex, &syms, &outputs, &point);
        }
    }
}
