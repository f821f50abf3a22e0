//! eom-codegen: names are checked before code is emitted, docs cannot inject code, and
//! output is deterministic.

use eom_codegen::{CodegenError, Options};

/// A one-coordinate model whose names and description are given.
fn model(param: &str, coord: &str, description: &str) -> String {
    format!(
        r#"
name = "probe"
gravity = ["0", "-g"]
[[parameters]]
name = "g"
value = 9.81
unit = "m/s^2"
[[parameters]]
name = "{param}"
value = 1.0
unit = "kg"
description = {description:?}
[[coordinates]]
name = "{coord}"
unit = "m"
[[bodies]]
name = "bob"
mass = "{param}"
position = ["{coord}", "{coord}"]
"#
    )
}

fn generate(source: &str) -> Result<String, CodegenError> {
    let system = eom_model::load_str(source, "probe.toml").unwrap_or_else(|e| panic!("{e}"));
    let eq = eom_mech::lagrange(&system).unwrap();
    eom_codegen::generate(&eq, &Options::default())
}

fn check_rejected(param: &str, coord: &str, reason: &str) {
    match generate(&model(param, coord, "")) {
        Err(CodegenError::BadName { reason: r, .. }) => {
            assert!(r.contains(reason), "{param}/{coord}: {r}")
        }
        other => panic!("{param}/{coord}: expected a bad name, got {:?}", other.map(|_| ())),
    }
}

#[test]
fn keywords_and_collisions_are_errors() {
    check_rejected("fn", "x", "keyword");
    check_rejected("m", "type", "keyword");
    check_rejected("N", "x", "generated module");
    check_rejected("Params", "x", "generated module");
    check_rejected("Probe", "x", "generated module");
    check_rejected("dot_x", "x", "derivative");
    check_rejected("eom_m", "x", "reserved");
    assert!(generate(&model("m", "x", "")).is_ok());
}

#[test]
fn error_messages_name_the_culprit() {
    let e = generate(&model("fn", "x", "")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "parameter `fn` cannot be used in generated Rust code: it is a Rust keyword"
    );
}

/// Collects every identifier of a token stream (doc strings are literals, not idents).
fn idents(ts: proc_macro2::TokenStream, out: &mut Vec<String>) {
    for tt in ts {
        match tt {
            proc_macro2::TokenTree::Ident(i) => out.push(i.to_string()),
            proc_macro2::TokenTree::Group(g) => idents(g.stream(), out),
            _ => {}
        }
    }
}

#[test]
fn descriptions_cannot_inject_code() {
    let evil = "\"] } fn evil() { panic!(\"owned\") } /* */ #[doc = \"";
    let source = generate(&model("m", "x", evil)).unwrap();
    let file: syn::File = syn::parse_str(&source).unwrap();
    let mut all = Vec::new();
    idents(quote::ToTokens::into_token_stream(file), &mut all);
    assert!(!all.iter().any(|i| i == "evil" || i == "panic"), "code was injected");
    assert!(source.contains("owned"), "the description is still there, as text");
}

#[test]
fn generation_is_deterministic() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/wheel_rod.toml");
    let a = eom_codegen::generate_file(&path, &Options::default()).unwrap();
    let b = eom_codegen::generate_file(&path, &Options::default()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn temporaries_avoid_model_names() {
    // A parameter named t0 pushes temporaries to another prefix.
    let source = generate(&model("t0", "x", "")).unwrap();
    assert!(!source.contains("let t0 ="), "{source}");
}
