//! End-to-end tests: model files → equations → reports.

mod models;
mod paper;
