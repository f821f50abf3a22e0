//! Generates the dynamics of the paper's model into `$OUT_DIR/wheel_rod.rs`; cargo reruns
//! this when the model file changes. The path is found at the workspace root.

fn main() {
    eom::build::model("models/wheel_rod.toml");
}
