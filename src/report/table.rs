//! The table `surfnav run` prints: the run's figures of merit, grouped by phase.

use std::fmt::Write;

use crate::simulation::log::Summary;

/// A short, aligned table of the run: phase times, the end of mode B, the tracking statistics, the
/// smallest clearance and its pair, collisions, Lyapunov increases, faults and timing.
///
/// Small lengths are shown in millimetres (the summary.json keeps metres); a phase that never happened
/// reads "never", and a value that is not finite (the NaN or infinity of a figure whose phase never came)
/// reads `–`, never `NaN`.
pub fn summary_table(summary: &Summary) -> String {
    let rows = robot_rows(summary)
        .into_iter()
        .chain(approach_rows(summary))
        .chain(surface_rows(summary))
        .chain(tracking_rows(summary))
        .chain(safety_rows(summary))
        .chain(timing_rows(summary));
    let mut table = String::new();
    for (section, label, value) in rows {
        // Widths count chars, not bytes, so Φ and → align like any letter.
        let _ = writeln!(table, "{section:<10}{label:<31}{value}");
    }
    table
}

/// A row of the table: its section (on the section's first row only), its label and its value.
type Row = (&'static str, &'static str, String);

/// The robot section: which robot ran, from which file, on which code.
fn robot_rows(summary: &Summary) -> [Row; 3] {
    let r = &summary.robot;
    [
        ("robot", "name", r.name.clone()),
        (
            "",
            "file",
            format!("{} (FNV-1a {})", r.file, r.file_fnv1a64),
        ),
        (
            "",
            "code",
            format!("controller {}, plant {}", r.controller, r.plant),
        ),
    ]
}

/// The approach section: when mode Φ switched to B, and how many switches there were.
fn approach_rows(summary: &Summary) -> [Row; 1] {
    let a = &summary.approach;
    let switches = match a.switches {
        1 => "1 switch".to_string(),
        n => format!("{n} switches"),
    };
    [(
        "approach",
        "switch Φ → B at",
        format!("{} ({switches})", time(a.t_switch_s)),
    )]
}

/// The surface section: when mode B converged, and its final errors and force.
fn surface_rows(summary: &Summary) -> [Row; 4] {
    let s = &summary.surface;
    let orientation = if s.final_orientation_error_rad.is_finite() {
        format!(
            "{:.4} rad ({:.2}°)",
            s.final_orientation_error_rad,
            s.final_orientation_error_rad.to_degrees()
        )
    } else {
        MISSING.to_string()
    };
    [
        ("surface", "converged at", time(s.t_converged_s)),
        ("", "final position error", mm(s.final_position_error_m)),
        ("", "final orientation error", orientation),
        (
            "",
            "final normal force",
            number(s.final_normal_force_n, 3, "N"),
        ),
    ]
}

/// The tracking section: when it started, its errors, force errors and bad-region clearance.
fn tracking_rows(summary: &Summary) -> [Row; 6] {
    let t = &summary.tracking;
    [
        ("tracking", "started at", time(t.t_start_s)),
        (
            "",
            "max error outside bad regions",
            mm(t.max_error_outside_bad_regions_m),
        ),
        ("", "RMS error", mm(t.rms_error_m)),
        (
            "",
            "normal force RMS error",
            number(t.normal_force_rms_error_n, 3, "N"),
        ),
        (
            "",
            "force RMS outside bad regions",
            number(t.normal_force_rms_error_outside_bad_regions_n, 3, "N"),
        ),
        (
            "",
            "min bad-region clearance",
            mm(t.min_bad_region_clearance_m),
        ),
    ]
}

/// The safety section: the smallest clearance and its pair, collisions, Lyapunov increases and faults.
fn safety_rows(summary: &Summary) -> [Row; 4] {
    let f = &summary.faults;
    let faults = if f.periods == 0 {
        "none".to_string()
    } else {
        format!(
            "{} periods in {} episodes ({}), safe torque in {}, first at {}",
            f.periods,
            f.episodes,
            f.kinds.names().collect::<Vec<_>>().join(", "),
            f.safe_torque_periods,
            time(f.first_s)
        )
    };
    [
        (
            "safety",
            "min clearance",
            format!(
                "{} ({})",
                mm(summary.min_clearance_m),
                summary.min_clearance_pair
            ),
        ),
        (
            "",
            "collisions (physics steps)",
            summary.collisions.to_string(),
        ),
        (
            "",
            "Lyapunov increases",
            format!(
                "{} (tolerance {:e})",
                summary.lyapunov_increases, summary.lyapunov_tolerance
            ),
        ),
        ("", "faults (control periods)", faults),
    ]
}

/// The timing section: simulated time, wall time and the real-time factor.
fn timing_rows(summary: &Summary) -> [Row; 3] {
    [
        (
            "timing",
            "simulated time",
            number(summary.sim_time_s, 3, "s"),
        ),
        ("", "wall time", number(summary.wall_time_s, 3, "s")),
        (
            "",
            "real-time factor",
            number(summary.real_time_factor, 2, "×"),
        ),
    ]
}

/// A time, s, or "never" for a phase that did not happen.
fn time(t: Option<f64>) -> String {
    t.map_or_else(|| "never".to_string(), |t| number(t, 3, "s"))
}

/// A length given in metres, shown in millimetres.
fn mm(metres: f64) -> String {
    number(metres * 1e3, 2, "mm")
}

/// What a value that is not finite reads as.
const MISSING: &str = "–";

/// `value` with `decimals` decimals and its unit; a non-finite value as [`MISSING`], without unit.
fn number(value: f64, decimals: usize, unit: &str) -> String {
    if value.is_finite() {
        let sep = if unit == "×" { "" } else { " " };
        format!("{value:.decimals$}{sep}{unit}")
    } else {
        MISSING.to_string()
    }
}
