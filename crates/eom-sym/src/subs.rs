//! Substitution and symbol queries.

use std::collections::HashMap;

use crate::exprs::FxBuild;
use crate::{Exprs, Id, Node, Symbol};

impl Exprs {
    /// Simultaneous substitution: every occurrence of a key of `map` (any subexpression,
    /// usually a symbol) is replaced by its value; replacements are not substituted again.
    pub fn subs(&mut self, e: Id, map: &HashMap<Id, Id>) -> Id {
        let mut memo: HashMap<Id, Id, FxBuild> = HashMap::default();
        self.subs_rec(e, map, &mut memo)
    }

    fn subs_rec(
        &mut self,
        e: Id,
        map: &HashMap<Id, Id>,
        memo: &mut HashMap<Id, Id, FxBuild>,
    ) -> Id {
        if let Some(&r) = map.get(&e) {
            return r;
        }
        if let Some(&r) = memo.get(&e) {
            return r;
        }
        let r = match self.node(e).clone() {
            Node::Num(_) | Node::Sym(_) => e,
            Node::Add(ts) => {
                let ts: Vec<Id> = ts.iter().map(|&t| self.subs_rec(t, map, memo)).collect();
                self.add(&ts)
            }
            Node::Mul(fs) => {
                let fs: Vec<Id> = fs.iter().map(|&f| self.subs_rec(f, map, memo)).collect();
                self.mul(&fs)
            }
            Node::Pow(b, x) => {
                let b = self.subs_rec(b, map, memo);
                let x = self.subs_rec(x, map, memo);
                self.pow(b, x)
            }
            Node::Call(f, a) => {
                let a = self.subs_rec(a, map, memo);
                self.call(f, a)
            }
        };
        memo.insert(e, r);
        r
    }

    /// How deeply function calls nest in `e`: 0 without a call, 1 for `sin(x)`, 2 for
    /// `sin(cos(x))`, … (one walk of its DAG). Every derivative of a call multiplies by the
    /// derivative of its argument, so the work of derivations grows with this depth.
    pub fn call_depth(&self, e: Id) -> usize {
        let mut depth: std::collections::HashMap<Id, usize> = std::collections::HashMap::new();
        // Children are interned before their parents: ascending ids are a topological order.
        for id in self.reachable(&[e]) {
            let d = match self.node(id) {
                Node::Num(_) | Node::Sym(_) => 0,
                Node::Add(xs) | Node::Mul(xs) => xs.iter().map(|x| depth[x]).max().unwrap_or(0),
                Node::Pow(b, x) => depth[b].max(depth[x]),
                Node::Call(_, a) => depth[a] + 1,
            };
            depth.insert(id, d);
        }
        depth[&e]
    }

    /// Whether [`Exprs::tree_size`] of `e` is at most `limit`, walking at most about
    /// `limit` nodes (a tree larger than the limit is recognized without walking its DAG).
    pub fn tree_size_at_most(&self, e: Id, limit: u64) -> bool {
        let mut stack = vec![e];
        let mut count = 0u64;
        while let Some(id) = stack.pop() {
            count += 1;
            if count > limit {
                return false;
            }
            match self.node(id) {
                Node::Num(_) | Node::Sym(_) => {}
                Node::Add(xs) | Node::Mul(xs) => stack.extend(xs.iter().copied()),
                Node::Pow(b, k) => stack.extend([*b, *k]),
                Node::Call(_, a) => stack.push(*a),
            }
        }
        true
    }

    /// The number of nodes of `e` written out as a tree (saturating at `u64::MAX`): what
    /// printing it as text costs, where [`Exprs::dag_size`] is what the store holds. The
    /// two differ by the sharing: a time derivative of a product of symbolic powers can
    /// double the tree with each `dot` while the store grows by a few nodes.
    pub fn tree_size(&self, e: Id) -> u64 {
        let order = self.reachable(&[e]);
        let mut size: HashMap<Id, u64, FxBuild> = HashMap::default();
        for id in order {
            let sum = |ids: &[Id]| ids.iter().fold(1u64, |a, c| a.saturating_add(size[c]));
            let s = match self.node(id) {
                Node::Num(_) | Node::Sym(_) => 1,
                Node::Add(xs) | Node::Mul(xs) => sum(xs),
                Node::Pow(b, k) => sum(&[*b, *k]),
                Node::Call(_, a) => sum(&[*a]),
            };
            size.insert(id, s);
        }
        size[&e]
    }

    /// The ids of every node reachable from `roots`, in increasing order, so children come
    /// before parents (the order in which to evaluate them). Iterative: no recursion depth.
    pub fn reachable(&self, roots: &[Id]) -> Vec<Id> {
        // One bit per node of the store: a walk from a small root in a large store clears
        // an eighth of what a `Vec<bool>` would.
        let mut seen = vec![0u64; self.len().div_ceil(64)];
        let mut stack: Vec<Id> = roots.to_vec();
        let mut out = Vec::new();
        while let Some(id) = stack.pop() {
            let (word, bit) = (id.index() / 64, 1u64 << (id.index() % 64));
            if seen[word] & bit != 0 {
                continue;
            }
            seen[word] |= bit;
            out.push(id);
            match self.node(id) {
                Node::Num(_) | Node::Sym(_) => {}
                Node::Add(xs) | Node::Mul(xs) => stack.extend(xs.iter().copied()),
                Node::Pow(b, x) => stack.extend([*b, *x]),
                Node::Call(_, a) => stack.push(*a),
            }
        }
        out.sort_unstable();
        out
    }

    /// How many terms the expressions would have multiplied out, at most (saturating): a
    /// sum adds its terms', a product multiplies its factors', an integer power of a sum
    /// raises it, every other node counts one. One walk of the DAG, so a caller can tell
    /// whether a canonical form is worth building before building it.
    pub fn expanded_size(&self, roots: &[Id]) -> u64 {
        let order = self.reachable(roots);
        let mut size: HashMap<Id, u64, FxBuild> = HashMap::default();
        for id in order {
            let s = match self.node(id) {
                Node::Num(_) | Node::Sym(_) | Node::Call(..) => 1,
                Node::Add(ts) => ts.iter().fold(0u64, |a, t| a.saturating_add(size[t])),
                Node::Mul(fs) => fs.iter().fold(1u64, |a, f| a.saturating_mul(size[f])),
                Node::Pow(b, e) => match self.as_num(*e).and_then(|k| k.to_i64()) {
                    Some(k) if k > 1 => {
                        size[b].saturating_pow(u32::try_from(k).unwrap_or(u32::MAX))
                    }
                    _ => 1,
                },
            };
            size.insert(id, s);
        }
        roots.iter().fold(0u64, |a, r| a.saturating_add(size[r]))
    }

    /// The symbols in `e`, in declaration order.
    pub fn free_symbols(&self, e: Id) -> Vec<Symbol> {
        let mut syms: Vec<Symbol> =
            self.reachable(&[e]).into_iter().filter_map(|id| self.as_sym(id)).collect();
        syms.sort_unstable();
        syms
    }

    /// Whether `s` occurs in `e`.
    pub fn contains(&self, e: Id, s: Symbol) -> bool {
        self.free_symbols(e).contains(&s)
    }

    /// The size of the DAG of `e` by one walk: its distinct nodes, their operands (each
    /// node's children, counted once per node) and the size in bits of its largest number
    /// ([`crate::Rational::bits`]).
    pub fn dag_measures(&self, e: Id) -> DagMeasures {
        let mut m = DagMeasures::default();
        for id in self.reachable(&[e]) {
            m.nodes += 1;
            m.operands += match self.node(id) {
                Node::Num(r) => {
                    m.number_bits = m.number_bits.max(r.bits());
                    0
                }
                Node::Sym(_) => 0,
                Node::Add(xs) | Node::Mul(xs) => xs.len(),
                Node::Pow(..) => 2,
                Node::Call(..) => 1,
            };
        }
        m
    }

    /// Number of distinct nodes reachable from `roots` (the size of the DAG).
    pub fn dag_size(&self, roots: &[Id]) -> usize {
        self.reachable(roots).len()
    }
}

/// What [`Exprs::dag_measures`] counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DagMeasures {
    /// Distinct nodes.
    pub nodes: usize,
    /// Children of the distinct nodes.
    pub operands: usize,
    /// Bits of the largest number.
    pub number_bits: u64,
}
