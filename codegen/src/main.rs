//! `surfnav-codegen render|check --tapes DIR --out DIR`: renders CasADi expression tapes into the crate
//! `surfnav-generated`, or checks that the crate is what the tapes give.
//!
//! Exit codes: 0 when done (or up to date), 1 when `check` finds a difference, 2 on any error (a bad tape,
//! a file that cannot be read or written), which prints as one line naming the file.
#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use surfnav_codegen::error::Error;
use surfnav_codegen::files;

/// The message `check` ends with when the generated crate is out of date.
const DRIFT_HINT: &str =
    "generated/ is not up to date with codegen/tapes: run `make codegen` and commit the result";

#[derive(Parser)]
#[command(
    version,
    about = "Renders CasADi expression tapes into the Rust crate surfnav-generated"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render the crate into OUT, and delete the generated files there that the tapes no longer give.
    Render(Dirs),
    /// Render in memory and compare with OUT: print a unified diff and exit 1 if anything differs.
    Check(Dirs),
}

#[derive(Args)]
struct Dirs {
    /// The tape directory, holding index.json and one <function>.json per function.
    #[arg(long, value_name = "DIR")]
    tapes: PathBuf,
    /// The generated crate's directory.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
}

fn run(command: Command) -> Result<ExitCode, Error> {
    match command {
        Command::Render(Dirs { tapes, out }) => {
            let rendered = surfnav_codegen::render(&tapes, &surfnav_codegen::rustfmt_dir(&out))?;
            let written = files::write(&out, &rendered)?;
            println!(
                "rendered {} files from {} into {}: {} written, {} unchanged, {} stale removed",
                rendered.len(),
                tapes.display(),
                out.display(),
                written.changed.len(),
                written.unchanged,
                written.removed.len()
            );
            for file in &written.removed {
                println!("removed stale {file}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Check(Dirs { tapes, out }) => {
            let rendered = surfnav_codegen::render(&tapes, &surfnav_codegen::rustfmt_dir(&out))?;
            let differences = files::check(&out, &rendered)?;
            if differences.is_empty() {
                println!(
                    "OK: {} is up to date with {} ({} files)",
                    out.display(),
                    tapes.display(),
                    rendered.len()
                );
                return Ok(ExitCode::SUCCESS);
            }
            for d in &differences {
                print!("{}", d.diff);
            }
            for d in &differences {
                println!("{}: {}", out.join(&d.file).display(), d.drift);
            }
            println!("{DRIFT_HINT}");
            Ok(ExitCode::from(1))
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
