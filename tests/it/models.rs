//! Every model in models/ derives, and its reports are pinned by snapshots.

use eom_tests::relative;

fn derive_path(path: &std::path::Path) -> eom_mech::Equations {
    let system = eom_model::load_file(path).unwrap_or_else(|e| panic!("{e}"));
    eom_mech::lagrange(&system).unwrap_or_else(|e| panic!("{}: {e}", relative(path)))
}

#[test]
fn text_of_every_model() {
    insta::glob!("../../models", "*.toml", |path| {
        insta::assert_snapshot!(eom_report::text(&derive_path(path)));
    });
}

#[test]
fn latex_of_every_model() {
    insta::glob!("../../models", "*.toml", |path| {
        insta::assert_snapshot!(eom_report::latex(&derive_path(path)));
    });
}

/// Runs `check` on every model file (a plain loop: insta's glob is for snapshots).
fn for_each_model(check: impl Fn(&std::path::Path)) {
    let mut files: Vec<_> = std::fs::read_dir(eom_tests::root().join("models"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6);
    for path in files {
        check(&path);
    }
}

/// Every expression string in the JSON output parses back to the very same node.
#[test]
fn json_expressions_parse_back() {
    for_each_model(|path| {
        let eq = derive_path(path);
        let json = eom_report::json(&eq);
        let mut ex = eq.system.exprs.clone();
        let mut check = |text: &serde_json::Value, id: eom_sym::Id| {
            let text = text.as_str().expect("expression string");
            assert_eq!(ex.parse(text).unwrap(), id, "{text}");
        };
        for (i, row) in eq.mass_matrix.iter().enumerate() {
            for (j, &m) in row.iter().enumerate() {
                check(&json["mass_matrix"][i][j], m);
            }
        }
        for (i, &f) in eq.forcing.iter().enumerate() {
            check(&json["forcing"][i], f);
        }
        check(&json["kinetic_energy"], eq.kinetic_energy);
        check(&json["potential_energy"], eq.potential_energy);
        let names: Vec<&str> = eq.system.coordinates.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(json["coordinates"], serde_json::json!(names));
    });
}

/// The mass matrix is the Hessian of K in the velocities, whichever way it was built.
#[test]
fn mass_matrix_is_the_hessian_of_kinetic_energy() {
    for_each_model(|path| {
        let eq = derive_path(path);
        let mut ex = eq.system.exprs.clone();
        for (i, &vi) in eq.state.speeds.iter().enumerate() {
            let dk = ex.diff(eq.kinetic_energy, vi);
            for (j, &vj) in eq.state.speeds.iter().enumerate() {
                let h = ex.diff(dk, vj);
                let h = ex.canonical(h);
                assert_eq!(h, eq.mass_matrix[i][j], "{} M[{i}][{j}]", relative(path));
            }
        }
    });
}
