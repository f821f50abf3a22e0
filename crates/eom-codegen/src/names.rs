//! Names from the model checked as Rust identifiers before any code is emitted.

use eom_mech::Equations;

use crate::CodegenError;

/// Rust's strict and reserved keywords (2024 edition).
const KEYWORDS: &[&str] = &[
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
    "pub", "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "try", "typeof", "unsized", "virtual", "yield", "union", "_",
];

/// Items the generated module defines; a model name equal to one would collide.
pub(crate) const GENERATED: &[&str] = &[
    "N",
    "NU",
    "NX",
    "NS",
    "NC",
    "NI",
    "DEPENDENT",
    "INDEPENDENT",
    "COORDINATES",
    "INPUTS",
    "PARAMETERS",
    "Params",
    "k",
    "solve",
    "lu_solve",
    "reduce",
    "Float",
];

/// UpperCamelCase of a snake_case name: `wheel_rod` → `WheelRod`.
pub fn camel_case(name: &str) -> String {
    name.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next().map(|f| f.to_ascii_uppercase().to_string() + c.as_str()).unwrap_or_default()
        })
        .collect()
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Checks every name the generated code will use; the first problem is returned.
pub(crate) fn check(eq: &Equations) -> Result<(), CodegenError> {
    let sys = &eq.system;
    let bad = |what, name: &str, reason: &str| CodegenError::BadName {
        what,
        name: name.to_string(),
        reason: reason.to_string(),
    };
    if !is_identifier(&sys.name) || sys.name.starts_with(|c: char| c.is_ascii_digit()) {
        return Err(bad("model name", &sys.name, "it is not an identifier"));
    }
    if KEYWORDS.contains(&sys.name.as_str()) {
        return Err(bad("model name", &sys.name, "it is a Rust keyword"));
    }
    let type_name = camel_case(&sys.name);
    let mut names: Vec<(&'static str, &str)> = Vec::new();
    names.extend(sys.parameters.iter().map(|p| ("parameter", p.quantity.name.as_str())));
    names.extend(sys.coordinates.iter().map(|c| ("coordinate", c.name.as_str())));
    names.extend(sys.inputs.iter().map(|c| ("input", c.name.as_str())));
    for (what, name) in &names {
        if !is_identifier(name) {
            return Err(bad(what, name, "it is not an identifier"));
        }
        if KEYWORDS.contains(name) {
            return Err(bad(what, name, "it is a Rust keyword"));
        }
        if GENERATED.contains(name) || *name == type_name {
            return Err(bad(what, name, "the generated module defines an item of that name"));
        }
        if name.starts_with("eom_") {
            return Err(bad(
                what,
                name,
                "names starting with `eom_` are reserved for generated code",
            ));
        }
    }
    for c in &sys.coordinates {
        for prefix in ["dot_", "ddot_"] {
            let derived = format!("{prefix}{}", c.name);
            if let Some((what, _)) = names.iter().find(|(_, n)| *n == derived) {
                return Err(bad(
                    what,
                    &derived,
                    &format!("generated code names the derivative of coordinate `{}` so", c.name),
                ));
            }
        }
    }
    Ok(())
}

/// A prefix for temporaries that no model name uses: `t`, else `tmp`, else `cse`…
pub(crate) fn temporary_prefix(eq: &Equations) -> String {
    let sys = &eq.system;
    let all: Vec<&str> = sys
        .parameters
        .iter()
        .map(|p| p.quantity.name.as_str())
        .chain(sys.coordinates.iter().map(|c| c.name.as_str()))
        .chain(sys.inputs.iter().map(|c| c.name.as_str()))
        .collect();
    for prefix in ["t", "tmp", "cse", "sub", "eom_t"] {
        let clash = all.iter().any(|n| {
            n.strip_prefix(prefix)
                .is_some_and(|rest| !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit()))
        });
        if !clash {
            return prefix.to_string();
        }
    }
    "eom_t".to_string()
}
