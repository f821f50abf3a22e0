//! Where a spatial chain's derivation spends its time: the working form, its estimate of
//! the canonical size, and the canonical passes of Lagrange and Kane.
fn main() {
    let joint = eom_model::SpatialJoint::TwoAxis;
    for a in std::env::args().skip(1) {
        let (n, sys) = match a.parse::<usize>() {
            Ok(n) => (
                n,
                eom_model::load_str(&eom_model::spatial_chain_file(n, joint), "chain.toml")
                    .unwrap(),
            ),
            Err(_) => (0, eom_model::load_file(std::path::Path::new(&a)).unwrap()),
        };
        let t = std::time::Instant::now();
        let w = eom_mech::lagrange_in(&sys, Some(eom_mech::Form::Working)).unwrap();
        let tw = t.elapsed();
        let mut roots: Vec<_> = w.mass_matrix.iter().flatten().copied().collect();
        roots.extend(&w.forcing);
        let size = w.system.exprs.expanded_size(&roots);
        let k_size = w.system.exprs.expanded_size(&[w.kinetic_energy, w.potential_energy]);
        println!("  K estimate {k_size}");
        let t = std::time::Instant::now();
        let reps = 1;
        for _ in 0..reps {
            let _ = eom_mech::kane(&sys).unwrap();
        }
        let tk = t.elapsed() / reps;
        let k = eom_mech::kane(&sys).unwrap();
        let m: Vec<_> = k.mass_matrix.iter().flatten().copied().collect();
        println!(
            "  M nodes {}, F nodes {}, both {}",
            k.system.exprs.dag_size(&m),
            k.system.exprs.dag_size(&k.forcing),
            k.system.exprs.dag_size(&[m.clone(), k.forcing.clone()].concat())
        );
        let t = std::time::Instant::now();
        let (src, stats) = eom_codegen::generate_with_stats(
            &k,
            &eom_codegen::Options { jacobians: false, ..Default::default() },
        )
        .unwrap();
        let tg = t.elapsed();
        println!(
            "{n} links: working {tw:?} (estimate {size}), kane {tk:?} {:?}, codegen {tg:?}, {} ops, {} lines",
            k.form,
            stats.rhs_ops.total(),
            src.lines().count()
        );
    }
}
