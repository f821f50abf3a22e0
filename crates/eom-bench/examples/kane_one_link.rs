//! Kane's method on the one-link spatial chain, repeated: what its canonical pass costs.
fn main() {
    let text = eom_model::spatial_chain_file(1, eom_model::SpatialJoint::TwoAxis);
    let sys = eom_model::load_str(&text, "chain.toml").unwrap();
    let reps = 2000;
    let t = std::time::Instant::now();
    for _ in 0..reps {
        std::hint::black_box(eom_mech::kane(&sys).unwrap());
    }
    println!("kane: {:?} per derivation", t.elapsed() / reps);
    let t = std::time::Instant::now();
    for _ in 0..reps {
        std::hint::black_box(eom_mech::lagrange_in(&sys, Some(eom_mech::Form::Working)).unwrap());
    }
    println!("working form alone: {:?}", t.elapsed() / reps);
}
