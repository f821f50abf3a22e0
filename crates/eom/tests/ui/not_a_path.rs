// The macro takes the model file's path as a string literal.
eom::model!(wheel_rod);

fn main() {}
