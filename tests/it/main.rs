//! End-to-end tests: model files → equations → reports.

mod malformed;
mod models;
mod paper;
