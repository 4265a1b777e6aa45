//! The `surfnav` command line.
#![forbid(unsafe_code)]

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // One line, naming what is wrong: anyhow's alternate form joins the causes with ": ".
            eprintln!("error: {error:#}");
            // 1: a run that went wrong (its files are written); 2: input that could not be used.
            if error.downcast_ref::<cli::RunFailed>().is_some() {
                ExitCode::FAILURE
            } else {
                ExitCode::from(2)
            }
        }
    }
}
