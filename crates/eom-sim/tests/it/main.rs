//! Integration tests of eom-sim: one binary, a module per topic.

mod api;
mod convergence;
mod dense;
mod energy;
mod errors;
mod events;
mod inputs;
mod systems;
mod tableau;
