//! The `hialpha` command line.
fn main() {
    eprintln!("hialpha: no subcommands yet");
    std::process::exit(2);
}
