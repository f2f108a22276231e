//! `cargo xtask <task>`: build steps that cargo alone does not do.
fn main() {
    eprintln!("xtask: no tasks yet");
    std::process::exit(2);
}
