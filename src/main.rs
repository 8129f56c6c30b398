use clap::Parser;

#[cfg(unix)]
unsafe extern "C" {
    fn signal(signum: i32, handler: usize) -> usize;
}

fn main() -> std::process::ExitCode {
    // Output piped into `head` and closed early: end quietly like other command-line tools
    // (default SIGPIPE action) instead of panicking on the failed write.
    #[cfg(unix)]
    unsafe {
        const SIGPIPE: i32 = 13;
        const SIG_DFL: usize = 0;
        signal(SIGPIPE, SIG_DFL);
    }
    waterjoint::cli::run(waterjoint::cli::Cli::parse())
}
