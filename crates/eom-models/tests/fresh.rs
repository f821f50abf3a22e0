//! A plain `cargo test` fails when the checked-in generated code is stale.

use std::path::Path;

#[test]
fn checked_in_code_is_fresh() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let files = eom_codegen::checked_in::files(&root).expect("models generate");
    let mut stale = Vec::new();
    for (path, text) in &files {
        if std::fs::read_to_string(path).ok().as_deref() != Some(text.as_str()) {
            stale.push(path.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    assert!(stale.is_empty(), "stale generated files {stale:?}: run `cargo xtask codegen`");
}
