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

/// A pendulum whose title, descriptions and units hold everything Markdown, HTML, rustdoc
/// and Rust comments could take for something else.
const NASTY: &str = r#"
name = "nasty"
title = "A *nasty* <model> [title] with `ticks`, https://example.com & &amp; | pipes | ~~struck~~ #1"
gravity = ["0", "-g"]

[[parameters]]
name = "g"
value = 9.81
unit = "m/s^2"
description = "Gravity [m/s^2] of the <b>bob</b>, see [the docs](https://example.com), [`Self::rhs`], [crate::nope] and <https://example.com>"

[[parameters]]
name = "m"
value = 1.0
unit = "kg"
description = "First line\n    indented like code\n```rust\nfn main() { panic!() }\n```\n- a list\n1. one\n---\n# Heading\n> quote\n\ttabbed\rcarriage\u202Ebidi\u0000nul and a trailing backslash\\"

[[parameters]]
name = "l"
value = 0.5
unit = "m"
description = "<!-- an unclosed comment, <details> and </div>, footnote[^1]\n\n[^1]: the note\n\n| a | b |\n|---|---|\n| 1 | 2 |"

[[parameters]]
name = "c"
value = 0.1
unit = "kg*m^2*s^(-2)"

[[coordinates]]
name = "phi"
unit = "rad"
description = "x_1*y_2*z and `unbalanced"

[[bodies]]
name = "bob"
mass = "m"
position = ["l*sin(phi)", "-l*cos(phi)"]

[[loads]]
name = "spring"
type = "generalized"
coordinate = "phi"
value = "-c*phi"
"#;

/// Whatever a model file's descriptions hold, the generated module documents without a
/// warning (rustdoc with `-D warnings`, in a crate of its own) and has no doctest.
#[test]
fn descriptions_document_cleanly_in_any_crate() {
    let system = eom_model::load_str(NASTY, "nasty.toml").unwrap_or_else(|e| panic!("{e}"));
    let eq = eom_mech::lagrange(&system).unwrap();
    let opts = Options::default().with_num_traits("crate::num_traits");
    let source = eom_codegen::generate(&eq, &opts).unwrap();
    for line in source.lines().filter(|l| l.trim_start().starts_with("///")) {
        assert!(!line.contains('\r') && !line.contains('\u{202E}'), "{line:?}");
    }

    let dir = std::env::temp_dir().join(format!("eom-codegen-rustdoc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("nasty.rs"), &source).unwrap();
    // rustdoc resolves names but does not type-check bodies: a stand-in trait will do.
    std::fs::write(
        dir.join("lib.rs"),
        "//! Generated code in a crate that denies warnings.\n#![deny(warnings)]\n\
         /// Stands in for num-traits.\npub mod num_traits {\n    /// A float.\n    pub trait Float {}\n}\ninclude!(\"nasty.rs\");\n",
    )
    .unwrap();
    let rustdoc = std::env::var_os("RUSTDOC").unwrap_or_else(|| "rustdoc".into());
    let run = |test: bool| {
        let mut c = std::process::Command::new(&rustdoc);
        c.args(["--edition", "2024", "--crate-type", "lib", "--crate-name", "nasty"]);
        c.args(["-D", "warnings", "lib.rs", "-o", "doc"]).current_dir(&dir);
        if test {
            c.arg("--test");
        }
        c.output().expect("rustdoc runs")
    };
    let doc = run(false);
    let messages = String::from_utf8_lossy(&doc.stderr).into_owned();
    assert!(doc.status.success() && messages.is_empty(), "{messages}");
    // The descriptions are there, as text.
    let html = std::fs::read_to_string(dir.join("doc/nasty/nasty/struct.Params.html")).unwrap();
    assert!(html.contains("Gravity [m/s^2] of the &lt;b&gt;bob&lt;/b&gt;"), "{html}");
    assert!(html.contains("indented like code"), "{html}");
    let test = run(true);
    let out = String::from_utf8_lossy(&test.stdout).into_owned();
    assert!(test.status.success() && out.contains("running 0 tests"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}
