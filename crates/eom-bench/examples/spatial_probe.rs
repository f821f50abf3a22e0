fn main() {
    for name in ["heavy_top", "spherical_pendulum", "rrr_arm"] {
        let sys =
            eom_model::load_file(std::path::Path::new(&format!("models/{name}.toml"))).unwrap();
        let t = std::time::Instant::now();
        let w = eom_mech::lagrange_in(&sys, Some(eom_mech::Form::Working)).unwrap();
        let tw = t.elapsed();
        let mut roots: Vec<_> = w.mass_matrix.iter().flatten().copied().collect();
        roots.extend(&w.forcing);
        let size = w.system.exprs.expanded_size(&roots);
        let t = std::time::Instant::now();
        let c = eom_mech::lagrange_in(&sys, Some(eom_mech::Form::Canonical)).unwrap();
        let tc = t.elapsed();
        let t = std::time::Instant::now();
        let k = eom_mech::kane(&sys).unwrap();
        let tk = t.elapsed();
        let mut croots: Vec<_> = c.mass_matrix.iter().flatten().copied().collect();
        croots.extend(&c.forcing);
        let csize = c.system.exprs.expanded_size(&croots);
        println!(
            "{name}: working {tw:?} est {size}, canonical {tc:?} terms {csize}, kane {tk:?} {:?}",
            k.form
        );
    }
}
