//! The `pipeline` command line (under construction).
fn main() {
    println!("pipeline {}", env!("CARGO_PKG_VERSION"));
}
