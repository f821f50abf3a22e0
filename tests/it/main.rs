//! End-to-end tests: model files → equations → reports.

mod generated;
mod hardening;
mod kane;
mod layout;
mod malformed;
mod models;
mod newton;
mod paper;
mod spatial;
mod spatial_newton;
mod speeds;
mod step_response;
