//! The `porodrop` binary: see [`figures::cli`].

fn main() -> std::process::ExitCode {
    figures::cli::main()
}
