use clap::Parser;

fn main() -> std::process::ExitCode {
    waterjoint::cli::run(waterjoint::cli::Cli::parse())
}
