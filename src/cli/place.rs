//! `surfnav place`: the part of a scenario's surface the arm can press on from its base, or from another
//! base placement given on the command line (`surfnav::scenario::reach`), as a table and `reach.csv`.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use surfnav::report::write_reach_csv;
use surfnav::robot::ik::BranchCriteria;
use surfnav::scenario::{PAPER_TOML, PointStatus, Reach, ReachPoint, reach};

#[derive(Debug, Args)]
pub(crate) struct PlaceArgs {
    /// Scenario file (TOML) [default: the paper's scenario, embedded in the binary].
    scenario: Option<PathBuf>,
    /// The base's position in the world frame, m, written x,y,z [default: the scenario's].
    #[arg(long, allow_hyphen_values = true)]
    base_position: Option<String>,
    /// The base's roll, pitch and yaw in the world frame, rad, written r,p,y [default: the scenario's].
    #[arg(long, allow_hyphen_values = true)]
    base_rpy: Option<String>,
    /// Points spread over the surface.
    #[arg(long, default_value_t = 400)]
    n: usize,
    /// Folder for reach.csv [default: out/<scenario name>-place].
    #[arg(long)]
    out: Option<PathBuf>,
}

pub(crate) fn run(args: &PlaceArgs) -> Result<()> {
    if !(1..=100_000).contains(&args.n) {
        bail!("--n: give between 1 and 100000 points, got {}", args.n);
    }
    let (text, dir) = match &args.scenario {
        Some(path) => (
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?,
            path.parent().map(PathBuf::from),
        ),
        None => (PAPER_TOML.to_owned(), None),
    };
    let base_position = args
        .base_position
        .as_deref()
        .map(|text| three("--base-position", text))
        .transpose()?;
    let base_rpy = args
        .base_rpy
        .as_deref()
        .map(|text| three("--base-rpy", text))
        .transpose()?;
    let report = reach(&text, dir.as_deref(), base_position, base_rpy, args.n)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("{}-place", report.name)));
    print_table(&report)?;
    let written = write_reach_csv(&out, &report)?;
    writeln!(std::io::stdout().lock(), "wrote {}", written.display())?;
    Ok(())
}

/// Three comma-separated finite numbers, with an error naming the flag.
fn three(flag: &str, text: &str) -> Result<[f64; 3]> {
    let values: Vec<&str> = text.split(',').map(str::trim).collect();
    let [a, b, c] = values.as_slice() else {
        bail!(
            "{flag}: expected 3 comma-separated numbers, got {}",
            values.len()
        );
    };
    let mut out = [0.0; 3];
    for (slot, item) in out.iter_mut().zip([a, b, c]) {
        match item.parse::<f64>() {
            Ok(v) if v.is_finite() => *slot = v,
            _ => bail!("{flag}: `{item}` is not a finite number"),
        }
    }
    Ok(out)
}

/// The table `surfnav place` prints.
fn print_table(r: &Reach) -> Result<()> {
    let mut out = std::io::stdout().lock();
    let count = |f: &dyn Fn(&ReachPoint) -> bool| r.points.iter().filter(|p| f(p)).count();
    let candidates =
        count(&|p| !matches!(p.status, PointStatus::InObstacle | PointStatus::InBadRegion));
    let reachable = count(&|p| matches!(p.status, PointStatus::Reachable(_)));
    let share = |k: usize| 100.0 * k as f64 / candidates.max(1) as f64;
    let mut by_cell: BTreeMap<String, usize> = BTreeMap::new();
    for p in &r.points {
        if let PointStatus::Reachable(cells) = &p.status {
            for c in cells {
                *by_cell.entry(c.to_string()).or_default() += 1;
            }
        }
    }
    let [x, y, z] = r.base_position;
    let [roll, pitch, yaw] = r.base_rpy;
    writeln!(out, "scenario   {}, robot {}", r.name, r.robot)?;
    writeln!(
        out,
        "base       position [{x}, {y}, {z}] m, rpy [{roll}, {pitch}, {yaw}] rad (world frame)"
    )?;
    writeln!(
        out,
        "surface    {} points on g′, {candidates} outside obstacles and bad regions (the tool along −N)",
        r.points.len()
    )?;
    let criteria = BranchCriteria::default();
    writeln!(
        out,
        "reachable  {reachable} of {candidates} ({:.1} %): a solution {} rad from every joint limit, \
         σ_min ≥ {}, the arm clear",
        share(reachable),
        criteria.limit_margin,
        criteria.sigma_min
    )?;
    for (cell, k) in &by_cell {
        writeln!(out, "  in cell {cell}  {k} ({:.1} %)", share(*k))?;
    }
    for (status, what) in [
        (
            PointStatus::OutOfReach,
            "out of reach (no solution within the joint limits)",
        ),
        (
            PointStatus::Marginal,
            "near a joint limit or a singularity at every solution",
        ),
        (PointStatus::Collides, "the arm collides at every solution"),
    ] {
        let k = count(&|p| p.status == status);
        writeln!(out, "not        {k} ({:.1} %) {what}", share(k))?;
    }
    let target = match &r.surface_target.status {
        PointStatus::Reachable(cells) => {
            let cells: Vec<String> = cells.iter().map(ToString::to_string).collect();
            format!("reachable in cell {}", cells.join(", "))
        }
        other => format!("not reachable: {}", other.name()),
    };
    writeln!(out, "p_d2       {target}")?;
    Ok(())
}
