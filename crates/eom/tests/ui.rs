//! Compile-fail tests of `eom::model!`: what a user sees when the model file is malformed
//! or missing. The expected compiler output is in `tests/ui/*.stderr`; regenerate it with
//! `TRYBUILD=overwrite cargo test -p eom --test ui` and review the diff.
//!
//! The models are named relative to the test files: trybuild compiles each file inside a
//! crate it generates under `target/tests/trybuild/`, and `eom::model!` falls back to the
//! invoking source file's directory (see `eom_macros`).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
