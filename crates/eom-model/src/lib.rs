//! # eom-model: the model file format
//!
//! A model file is TOML with expressions as strings in eom-sym's syntax (the reference is
//! `models/README.md`). [`load_file`] and [`load_str`] turn it into an
//! [`eom_mech::System`], or into a [`ModelError`] that lists every problem with its line
//! and column, pointing inside expression strings where the problem is. [`derive_file`] and
//! [`derive_str`] go on to the equations of motion, by the method asked for: the one
//! pipeline from a model file to [`eom_mech::Equations`] that every caller uses.
#![warn(missing_docs)]

mod derive;
mod diag;
mod load;
mod names;
mod raw;
mod spatial_chain;
pub mod units;
mod write;

pub use derive::{DeriveError, at_expression, derive, derive_file, derive_str};
pub use diag::{Diagnostic, ModelError, line_col};
pub use load::{load_file, load_str};
pub use spatial_chain::{SpatialJoint, spatial_chain_file};
pub use write::{chain_file, chain_file_in, to_toml};
