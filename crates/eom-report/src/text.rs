//! The equations as plain text, one per line, in the expression syntax of model files.

use eom_mech::Equations;

/// `M`, `F`, `B`, `K`, `Π`, `R` and `Q`, one equation per line.
pub fn text(eq: &Equations) -> String {
    let sys = &eq.system;
    let ex = &sys.exprs;
    let coordinates: Vec<&str> = sys.coordinates.iter().map(|c| c.name.as_str()).collect();
    let mut out = String::new();
    let line =
        |out: &mut String, lhs: String, rhs: String| out.push_str(&format!("{lhs} = {rhs}\n"));
    out.push_str(&format!("# {}: {}\n", sys.name, sys.title));
    // The rows and columns are the speeds: the coordinates' rates, or the declared ones.
    let names: Vec<&str> = if sys.speeds.is_empty() {
        out.push_str(&format!(
            "# M(q) ddot(q) = F(q, dot(q), u) with q = [{}]\n",
            coordinates.join(", ")
        ));
        coordinates
    } else {
        let speeds: Vec<&str> = sys.speeds.iter().map(|s| s.name.as_str()).collect();
        out.push_str(&format!(
            "# M(q) dot(w) = F(q, w, u) with q = [{}] and the declared speeds w = [{}], \
             dot(q) = W(q) w:\n",
            coordinates.join(", "),
            speeds.join(", ")
        ));
        for (c, &k) in coordinates.iter().zip(&eq.state.kinematic) {
            line(&mut out, format!("dot({c})"), ex.to_text(k));
        }
        speeds
    };
    for (i, row) in eq.mass_matrix.iter().enumerate() {
        for (j, &m) in row.iter().enumerate() {
            line(&mut out, format!("M[{}][{}]", names[i], names[j]), ex.to_text(m));
        }
    }
    for (i, &f) in eq.forcing.iter().enumerate() {
        line(&mut out, format!("F[{}]", names[i]), ex.to_text(f));
    }
    if let Some(b) = &eq.input_matrix {
        for (i, row) in b.iter().enumerate() {
            for (k, &e) in row.iter().enumerate() {
                line(&mut out, format!("B[{}][{}]", names[i], sys.inputs[k].name), ex.to_text(e));
            }
        }
    }
    line(&mut out, "K".into(), ex.to_text(eq.kinetic_energy));
    line(&mut out, "Pi".into(), ex.to_text(eq.potential_energy));
    if !ex.is_zero(eq.dissipation) {
        line(&mut out, "R".into(), ex.to_text(eq.dissipation));
    }
    for (i, &q) in eq.generalized_forces.iter().enumerate() {
        line(&mut out, format!("Q[{}]", names[i]), ex.to_text(q));
    }
    out
}
