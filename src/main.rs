//! `wcmps`: the command line. Everything is in `cli/` (binary side), over the `wcmps` library.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
