//! temporary: load + Kane of one spatial link, for callgrind.
fn main() {
    let mut args = std::env::args().skip(1);
    let joint = match args.next().as_deref() {
        Some("spherical") => eom_model::SpatialJoint::Spherical,
        _ => eom_model::SpatialJoint::TwoAxis,
    };
    let reps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let links: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    let text = eom_model::spatial_chain_file(links, joint);
    for _ in 0..reps {
        let t = std::time::Instant::now();
        let sys = eom_model::load_str(&text, "chain.toml").unwrap();
        let eq = eom_mech::kane(&sys).unwrap();
        std::hint::black_box(&eq);
        if reps == 1 {
            eprintln!("nodes after load {}, after kane {}", sys.exprs.len(), eq.system.exprs.len());
        }
        if reps > 1 {
            eprintln!("{}", t.elapsed().as_nanos());
        }
    }
}
#[allow(dead_code)]
fn stats() {}
