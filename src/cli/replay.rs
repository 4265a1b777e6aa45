//! `surfnav replay DIR`: makes `DIR/replay.html` again from what `surfnav run` wrote there (`log.csv` and
//! `scene.json`), without rerunning the scenario.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use surfnav::report::replay;

#[derive(Debug, Args)]
pub(crate) struct ReplayArgs {
    /// A run's folder (`surfnav run --out DIR`), with its log.csv and scene.json.
    dir: PathBuf,
}

pub(crate) fn run(args: &ReplayArgs) -> Result<()> {
    let (path, bytes) = replay::remake(&args.dir)?;
    writeln!(
        std::io::stdout().lock(),
        "wrote {} ({:.2} MB)",
        path.display(),
        bytes as f64 / 1e6
    )?;
    Ok(())
}
