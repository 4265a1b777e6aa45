//! What a sweep writes: `sweep.csv` and the table `surfnav sweep` prints.

use super::*;

impl SweepReport {
    /// `sweep.csv`: [`CSV_HEADER`], then one row per start in index order. Numbers are written in Rust's
    /// shortest form that reads back to the same f64; a value the start did not get (NaN, an absent time,
    /// cell or cause) is empty. Nothing in it depends on the machine's speed or the number of threads.
    pub fn csv(&self) -> Result<String, String> {
        csv_of(&self.results)
    }

    /// The table `surfnav sweep` prints. A value no start had reads `–`, never NaN.
    pub fn table(&self) -> String {
        let s = self.stats();
        let mut rows = self.head_rows(&s);
        rows.extend(self.tail_rows(&s));
        let mut out = aligned(&rows);
        if !self.options.in_target_cell {
            out.push_str(&cells_section(&s));
        }
        if !s.failures.is_empty() {
            out.push_str(&self.failures_section(&s));
        }
        out
    }

    /// The table's first rows: the scenario, the starts and the rates.
    fn head_rows(&self, s: &SweepStats) -> Vec<(&'static str, String)> {
        let n = self.results.len();
        let runnable = s.runnable;
        let rate = |r: &Rate| rate_text(r, runnable);
        let not_run = Outcome::ALL
            .iter()
            .filter(|o| !o.ran())
            .filter_map(|o| s.outcomes.get(o).map(|c| format!("{c} {o}")))
            .collect::<Vec<_>>();
        let mut rows: Vec<(&str, String)> = vec![
            ("scenario", self.scenario.clone()),
            (
                "starts",
                format!(
                    "{n}, seed {}{}",
                    self.options.seed,
                    match (self.options.random_targets, self.options.in_target_cell) {
                        (false, false) => "",
                        (true, false) => ", random targets",
                        (false, true) => ", in p_d2's singularity cell",
                        (true, true) => ", random targets, in p_d2's singularity cell",
                    }
                ),
            ),
            (
                "runnable starts",
                if not_run.is_empty() {
                    format!("{runnable} of {n}")
                } else {
                    format!(
                        "{runnable} of {n}; not run: {} (not failures of the controller, left out of \
                         every rate below)",
                        not_run.join(", ")
                    )
                },
            ),
            ("reached the surface (Φ → B)", rate(&s.reached_surface)),
            ("converged to p_d2 (mode B)", rate(&s.converged)),
            ("completed the task", rate(&s.completed)),
            (
                "in p_d2's singularity cell",
                format!(
                    "{}, of which {} completed",
                    rate(&s.in_target_cell),
                    percent(s.completed_in_target_cell.fraction)
                ),
            ),
        ];
        if let (Some(t), Some(eps)) = (&s.tracked_within_tolerance, self.tolerance) {
            rows.push((
                "tracked within ε",
                format!("{} (ε = {} mm)", rate(t), eps * 1e3),
            ));
        }
        rows
    }

    /// The table's last rows: outcomes, causes, times, clearance, collisions, saturation and the run time.
    fn tail_rows(&self, s: &SweepStats) -> Vec<(&'static str, String)> {
        let outcomes = Outcome::ALL
            .iter()
            .rev()
            .filter_map(|o| s.outcomes.get(o).map(|c| format!("{o} {c}")))
            .collect::<Vec<_>>()
            .join(", ");
        let causes = Cause::ALL
            .iter()
            .filter_map(|c| {
                s.causes
                    .get(c)
                    .map(|k| format!("{c} {} (e.g. {})", k.count, k.example))
            })
            .collect::<Vec<_>>();
        vec![
            ("outcomes", outcomes),
            (
                "causes",
                if causes.is_empty() {
                    "none".to_owned()
                } else {
                    causes.join(", ")
                },
            ),
            (
                "time to reach the surface",
                percentiles_text(&s.time_to_surface_s),
            ),
            ("time to converge", percentiles_text(&s.time_to_converge_s)),
            ("min clearance", clearance_text(&s.min_clearance)),
            (
                "collisions (physics steps)",
                format!("{} in {} starts", s.collisions, s.collided.len()),
            ),
            (
                "torque-saturation periods",
                format!(
                    "{} in {} starts",
                    s.torque_saturation_periods, s.saturated_starts
                ),
            ),
            ("Lyapunov increases", s.lyapunov_increases.to_string()),
            (
                "start acceptance",
                format!("{} of the joint box", percent(s.start_acceptance)),
            ),
            (
                "time",
                format!(
                    "{} s simulated in {} s wall on {} threads",
                    fixed(s.sim_time_s, 1),
                    fixed(s.wall_time_s, 1),
                    self.options.threads.unwrap_or(0)
                ),
            ),
        ]
    }

    /// The failures' part of the table: a header, then one line per failure at the end of its run.
    fn failures_section(&self, s: &SweepStats) -> String {
        let mut out = format!(
            "failures ({}; rerun one with `surfnav run --start-from-sweep S:K{}`):\n",
            s.failures.len(),
            rerun_flags(&self.options)
        );
        out.push_str(&format!(
            "  {} of them ended at rest (|q̇| < {AT_REST} rad/s). Start, outcome, cause, q(0) in p_d2's \
             singularity cell or not, and at the end: distance to g, largest joint speed, the joint \
             nearest its limit, ‖p − p_d2‖ (mode B)\n",
            s.failures_at_rest
        ));
        for x in self.failures() {
            out.push_str(&format!(
                "  {:<10} {:<14} {:<23} cell {} {:>8} mm {:>7} rad/s  q{} {} rad from its limit {:>8} mm\n",
                x.id.to_string(),
                x.outcome.name(),
                x.cause.map_or("", Cause::name),
                if x.cell.is_some() && x.cell == x.target_cell {
                    "same "
                } else {
                    "other"
                },
                fixed(x.end_surface_distance_m * 1e3, 1),
                fixed(x.end_joint_speed_rad_s, 3),
                x.end_limit_joint,
                fixed(x.end_limit_margin_rad, 3),
                fixed(x.final_position_error_m * 1e3, 1),
            ));
        }
        out
    }
}

/// A rate as the table writes it: the percentage, then the count of the runnable starts.
fn rate_text(r: &Rate, runnable: usize) -> String {
    format!(
        "{} ({} of {runnable} runnable)",
        percent(r.fraction),
        r.count
    )
}

/// Percentiles of a time as the table writes them, or `none` when no start had the time.
fn percentiles_text(p: &Option<Percentiles>) -> String {
    p.map_or_else(
        || "none".to_owned(),
        |p| {
            format!(
                "p50 {} s, p90 {} s, p99 {} s, max {} s",
                fixed(p.p50, 3),
                fixed(p.p90, 3),
                fixed(p.p99, 3),
                fixed(p.max, 3)
            )
        },
    )
}

/// The smallest clearance as the table writes it: millimetres, the pair and the start, or `none`.
fn clearance_text(c: &Option<SmallestClearance>) -> String {
    c.as_ref().map_or_else(
        || "none".to_owned(),
        |c| {
            format!(
                "{} mm ({}, start {})",
                fixed(c.clearance_m * 1e3, 2),
                c.pair,
                c.start
            )
        },
    )
}

/// The rows as lines, each label padded to the longest so that the values line up.
fn aligned(rows: &[(&str, String)]) -> String {
    let width = rows.iter().map(|r| r.0.chars().count()).max().unwrap_or(0);
    let mut out = String::new();
    for (label, value) in rows {
        let pad = width - label.chars().count();
        out.push_str(&format!("{label}{}  {value}\n", " ".repeat(pad)));
    }
    out
}

/// The part of the table by q(0)'s singularity cell: a header, then one line per cell.
fn cells_section(s: &SweepStats) -> String {
    let mut out = format!(
        "by q(0)'s singularity cell (shoulder, elbow, wrist signs; p_d2's: {}); refused: not run, \
         left out of the completion rate:\n  cell    starts  refused  completed of runnable\n",
        s.surface_target_cell.as_deref().unwrap_or("random")
    );
    for c in &s.cells {
        out.push_str(&format!(
            "  {}  {:>8}  {:>7}  {} ({} of {})\n",
            c.cell,
            c.starts,
            c.refused,
            percent(c.completed_fraction),
            c.completed,
            c.runnable
        ));
    }
    out
}

/// The rows `results` as `sweep.csv` ([`SweepReport::csv`]).
pub(super) fn csv_of(results: &[StartResult]) -> Result<String, String> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(CSV_HEADER).map_err(|e| e.to_string())?;
    let num = |v: f64| {
        if v.is_nan() {
            String::new()
        } else {
            v.to_string()
        }
    };
    let opt = |v: Option<f64>| v.map_or_else(String::new, num);
    let text = |v: Option<String>| v.unwrap_or_default();
    for x in results {
        let mut row: Vec<String> = vec![
            x.id.index.to_string(),
            x.id.seed.to_string(),
            x.id.to_string(),
            x.start_draws.to_string(),
            x.target_draws.to_string(),
        ];
        row.extend(x.q0.iter().copied().map(num));
        row.extend(x.start_position.iter().copied().map(num));
        row.extend(x.surface_target.iter().copied().map(num));
        row.extend(x.surface_target_rpy.iter().copied().map(num));
        row.extend([
            text(x.cell.map(|c| c.to_string())),
            text(x.target_cell.map(|c| c.to_string())),
            x.outcome.name().to_owned(),
            text(x.cause.map(|c| c.name().to_owned())),
            opt(x.t_switch_s),
            opt(x.t_converged_s),
            opt(x.t_tracking_start_s),
            x.sim_time_s.to_string(),
            x.switches.to_string(),
            num(x.final_position_error_m),
            num(x.final_orientation_error_rad),
            num(x.final_normal_force_n),
            num(x.tracking_max_error_m),
            num(x.min_clearance_m),
            x.min_clearance_pair.clone(),
            num(x.end_surface_distance_m),
            num(x.end_joint_speed_rad_s),
            text((x.end_limit_joint > 0).then(|| x.end_limit_joint.to_string())),
            num(x.end_limit_margin_rad),
            x.collisions.to_string(),
            x.lyapunov_increases.to_string(),
            x.saturated_periods.to_string(),
            num(x.end_saturated_share),
            x.p1_waits.to_string(),
            x.error.clone().unwrap_or_default(),
        ]);
        writer.write_record(&row).map_err(|e| e.to_string())?;
    }
    let bytes = writer.into_inner().map_err(|e| e.to_string())?;
    String::from_utf8(bytes).map_err(|e| e.to_string())
}
