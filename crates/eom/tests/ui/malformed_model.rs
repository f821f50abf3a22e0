// A model file with problems: its diagnostics become one compile error at the path.
eom::model!("malformed_model.toml");

fn main() {}
