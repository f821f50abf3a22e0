// A model file that is not there.
eom::model!("no_such_model.toml");

fn main() {}
