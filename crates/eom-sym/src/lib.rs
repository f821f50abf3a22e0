//! # eom-sym: the symbolic core of eom
//!
//! Expressions live in an [`Exprs`] store as a hash-consed DAG: every node is an [`Id`],
//! children come before parents, and equal expressions are one node, so equality is an id
//! compare and common subexpressions are shared for free. Numbers are exact
//! [`Rational`]s. Constructors keep every node in canonical shape; [`Exprs::canonical`]
//! goes further (expansion, angle sums, `sin² + cos² = 1`) so that expressions equal in
//! value, polynomial in sines and cosines, become the same node.
//!
//! ```
//! use eom_sym::Exprs;
//!
//! let mut ex = Exprs::new();
//! let x = ex.coordinate("x");
//! let s = ex.sin(x);
//! let c = ex.cos(x);
//! let s2 = ex.powi(s, 2);
//! let c2 = ex.powi(c, 2);
//! let one = ex.add2(s2, c2);
//! assert_eq!(ex.canonical(one), ex.one());
//!
//! let e = ex.parse("x^3 + sin(x)").unwrap();
//! let d = ex.diff_wrt(e, x).unwrap();
//! assert_eq!(ex.to_text(d), "3*x^2 + cos(x)");
//! ```
#![warn(missing_docs)]

mod canon;
mod diff;
mod equiv;
mod error;
mod eval;
mod exprs;
mod factor;
mod harmonic;
mod identity;
mod latex;
mod node;
mod number;
mod parse;
mod poly;
mod subs;
mod symbol;
mod tape;
mod text;

pub use canon::Budget;
pub use equiv::{Equivalence, Method};
pub use error::SymError;
pub use eval::Evaluator;
pub use exprs::Exprs;
pub use latex::name_to_latex;
pub use node::{Func, Id, Node};
pub use number::Rational;
pub use poly::TrigForm;
pub use subs::DagMeasures;
pub use symbol::{Symbol, SymbolKind};
pub use tape::{OpCounts, Tape};
