//! Malformed model files (`tests/malformed/*.toml`): each is refused, its diagnostics point
//! where its first line says, and the rendered diagnostics are snapshots.
//!
//! The first line of each file is `# expect LINE:COL[, LINE:COL…] what is wrong`, listing
//! the position of every diagnostic, in file order.

/// The positions a file's first line announces.
fn expected_positions(shown: &str, source: &str) -> Vec<(usize, usize)> {
    let first = source.lines().next().unwrap_or("");
    let Some(rest) = first.strip_prefix("# expect ") else {
        panic!("{shown}: the first line must be `# expect LINE:COL[, LINE:COL…] what is wrong`");
    };
    let positions: Vec<(usize, usize)> = rest
        .split_whitespace()
        .map_while(|word| {
            let (line, col) = word.trim_end_matches(',').split_once(':')?;
            Some((line.parse().ok()?, col.parse().ok()?))
        })
        .collect();
    assert!(!positions.is_empty(), "{shown}: no `LINE:COL` after `# expect ` on the first line");
    assert!(
        positions.is_sorted(),
        "{shown}: the positions on the first line must be in file order: {positions:?}"
    );
    positions
}

#[test]
fn diagnostics() {
    insta::glob!("../malformed", "*.toml", |path| {
        let source = std::fs::read_to_string(path).expect("the file is readable");
        let shown = eom_tests::relative(path);
        let expected = expected_positions(&shown, &source);
        let err = match eom_model::load_str(&source, &shown) {
            Ok(_) => panic!(
                "{shown} loads without error, but it is malformed ({})",
                source.lines().next().unwrap_or("")
            ),
            Err(err) => err,
        };
        let found: Vec<(usize, usize)> =
            err.diagnostics.iter().map(|d| eom_model::line_col(&source, d.span.start)).collect();
        assert_eq!(
            found, expected,
            "{shown}: diagnostics at these (line, column), but its first line expects others:\n{err}"
        );
        insta::assert_snapshot!(err.to_string());
    });
}
