//! The `rollaxis` command line: flags in, the library's reports out as tables or JSON.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
