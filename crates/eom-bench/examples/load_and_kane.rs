//! Loading and Kane's method on a spatial chain, as `cargo xtask bench-sympy --spatial`
//! times them: an entry point for profilers and instruction counts.
//!
//! ```text
//! cargo build --release -p eom-bench --example load_and_kane
//! valgrind --tool=callgrind target/release/examples/load_and_kane two-axis 1 1
//! target/release/examples/load_and_kane spherical 400 1 2>&1 | sort -n | head -1
//! ```
//!
//! Arguments: the joint (`two-axis` or `spherical`), the repetitions (each run's
//! nanoseconds printed to stderr when more than one) and the links.

/// The allocator of the `eom` binary and of `eom-bench`.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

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
        let sys = eom_model::load_str(&text, "chain.toml").expect("the chain loads");
        let eq = eom_mech::kane(&sys).expect("Kane's method derives the chain");
        let ns = t.elapsed().as_nanos();
        std::hint::black_box(&eq);
        if reps > 1 {
            eprintln!("{ns}");
        } else {
            eprintln!(
                "nodes after loading {}, after Kane's method {}",
                sys.exprs.len(),
                eq.system.exprs.len()
            );
        }
    }
}
