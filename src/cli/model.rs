//! `surfnav model`: the terms of eq. (1) at one joint state, as JSON or as a table.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use nalgebra::{Dim, Matrix, SVector, Storage};
use serde_json::json;
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;
use surfnav::robot::model::{Implementation, JointState, ModelTerms, NQ};
use surfnav::robot::registry::Which;

#[derive(Debug, Args)]
pub(crate) struct ModelArgs {
    /// Joint angles q, rad, comma-separated (one per joint), in the robot's own base frame.
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Joint rates q̇, rad/s, comma-separated [default: zeros].
    #[arg(long, allow_hyphen_values = true)]
    qd: Option<String>,
    /// Joint accelerations q̈, rad/s², comma-separated [default: zeros].
    #[arg(long, allow_hyphen_values = true)]
    qdd: Option<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Leave the motor armature G²Jm out of B and τ.
    #[arg(long)]
    rigid: bool,
    /// A generated robot's name (`ur10`: its file as embedded) or a robot file (TOML) [default: the
    /// PUMA-560 the generated code is built from].
    #[arg(long)]
    robot: Option<PathBuf>,
}

pub(crate) fn run(args: &ModelArgs) -> Result<()> {
    let robot = match &args.robot {
        Some(path) => match path.to_str().and_then(Which::named) {
            Some(which) if !path.exists() => which.robot()?,
            _ => Robot::load(path)?,
        },
        None => Robot::embedded().context("embedded robot file")?,
    };
    let arm = SerialArm::<NQ>::new(&robot)?;
    let zeros = SVector::<f64, NQ>::zeros();
    let state = JointState {
        q: parse_joint_vector("--q", &args.q)?,
        qd: args
            .qd
            .as_deref()
            .map(|s| parse_joint_vector("--qd", s))
            .transpose()?
            .unwrap_or(zeros),
        qdd: args
            .qdd
            .as_deref()
            .map(|s| parse_joint_vector("--qdd", s))
            .transpose()?
            .unwrap_or(zeros),
    };
    let terms = ModelTerms::evaluate(&robot, &arm, &state, args.rigid);
    let armature = robot.armature && !args.rigid;
    let mut out = std::io::stdout().lock();
    if args.json {
        let value = json!({
            "robot": robot.name,
            "implementation": terms.implementation,
            "armature": armature,
            "q": state.q.as_slice(),
            "qd": state.qd.as_slice(),
            "qdd": state.qdd.as_slice(),
            "pose": rows(&terms.pose),
            "jacobian": rows(&terms.jacobian),
            "inertia": rows(&terms.inertia),
            "coriolis": terms.coriolis.as_slice(),
            "gravity": terms.gravity.as_slice(),
            "tau": terms.tau.as_slice(),
        });
        writeln!(out, "{}", serde_json::to_string_pretty(&value)?)?;
    } else {
        if terms.implementation == Implementation::HandWritten {
            let names: Vec<&str> = Which::ALL.iter().map(|w| w.name()).collect();
            eprintln!(
                "note: robot `{}` is none of the generated robots ({}), or its file changed since \
                 `make codegen`: evaluated by the hand-written version",
                robot.name,
                names.join(", ")
            );
        }
        writeln!(
            out,
            "robot {} ({} code, armature {})",
            robot.name,
            match terms.implementation {
                Implementation::Generated => "generated",
                Implementation::HandWritten => "hand-written",
            },
            if armature { "on" } else { "off" }
        )?;
        section(&mut out, "q (rad)", &state.q.transpose())?;
        section(&mut out, "q̇ (rad/s)", &state.qd.transpose())?;
        section(&mut out, "q̈ (rad/s²)", &state.qdd.transpose())?;
        section(&mut out, "end-effector pose T (base frame, m)", &terms.pose)?;
        section(&mut out, "Jacobian J, rows [v; ω]", &terms.jacobian)?;
        section(&mut out, "inertia B(q) (kg·m²)", &terms.inertia)?;
        section(&mut out, "C(q, q̇)q̇ (N·m)", &terms.coriolis.transpose())?;
        section(&mut out, "gravity g(q) (N·m)", &terms.gravity.transpose())?;
        section(&mut out, "τ = B q̈ + C q̇ + g (N·m)", &terms.tau.transpose())?;
    }
    Ok(())
}

/// Parses `n` comma-separated finite numbers, with an error naming the flag and the faulty value.
fn parse_joint_vector(flag: &str, text: &str) -> Result<SVector<f64, NQ>> {
    let values = text
        .split(',')
        .map(|item| {
            let item = item.trim();
            match item.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => bail!("{flag}: `{item}` is not a finite number"),
                Err(_) => bail!("{flag}: `{item}` is not a number"),
            }
        })
        .collect::<Result<Vec<f64>>>()?;
    if values.len() != NQ {
        bail!(
            "{flag}: expected {NQ} comma-separated values, one per joint, got {}",
            values.len()
        );
    }
    Ok(SVector::from_column_slice(&values))
}

/// A matrix as a list of rows, for JSON.
fn rows<R: Dim, C: Dim, S: Storage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> Vec<Vec<f64>> {
    m.row_iter()
        .map(|row| row.iter().copied().collect())
        .collect()
}

fn section<R: Dim, C: Dim, S: Storage<f64, R, C>>(
    out: &mut impl Write,
    title: &str,
    m: &Matrix<f64, R, C, S>,
) -> Result<()> {
    writeln!(out, "\n{title}")?;
    for row in m.row_iter() {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:>12.6}")).collect();
        writeln!(out, "  {}", cells.join(" "))?;
    }
    Ok(())
}
