use nalgebra::{Matrix3, SVector};
use rand::Rng;

use super::draw::random_surface_target;
use super::*;
use crate::robot::model::NQ;
use crate::scenario::ScenarioError;
use crate::simulation::log::{FaultSet, LogRecord};

#[test]
fn start_ids_read_back_and_refuse_garbage() {
    let id = StartId {
        seed: 7,
        index: 123,
    };
    assert_eq!(id.to_string().parse::<StartId>(), Ok(id));
    for bad in [
        "",
        "7",
        "7:",
        ":3",
        "7:3:1",
        "a:1",
        "1:-2",
        "+1:2",
        "1: 2",
        "99999999999999999999:1",
    ] {
        assert!(bad.parse::<StartId>().is_err(), "{bad:?} accepted");
    }
}

#[test]
fn start_streams_depend_on_seed_index_and_stream_only() {
    let draw = |seed, index, stream| {
        let mut rng = start_rng(StartId { seed, index }, stream);
        (0..4).map(|_| rng.random::<u64>()).collect::<Vec<_>>()
    };
    assert_eq!(draw(1, 5, Stream::Start), draw(1, 5, Stream::Start));
    assert_ne!(draw(1, 5, Stream::Start), draw(1, 6, Stream::Start));
    assert_ne!(draw(1, 5, Stream::Start), draw(2, 5, Stream::Start));
    assert_ne!(draw(1, 5, Stream::Start), draw(1, 5, Stream::Target));
    // S and K do not just add up.
    assert_ne!(draw(1, 2, Stream::Start), draw(2, 1, Stream::Start));
}

#[test]
fn nearest_rank_percentiles() {
    let p = Percentiles::of((1..=100).map(f64::from).chain([f64::NAN])).unwrap();
    assert_eq!(
        (p.count, p.p50, p.p90, p.p99, p.max),
        (100, 50.0, 90.0, 99.0, 100.0)
    );
    let one = Percentiles::of([3.5]).unwrap();
    assert_eq!((one.p50, one.p99, one.max), (3.5, 3.5, 3.5));
    assert!(Percentiles::of([f64::INFINITY]).is_none());
}

#[test]
fn random_targets_are_on_g_prime_with_the_tool_along_the_inward_normal() {
    let scenario = Scenario::paper().unwrap();
    // The paper's R_d2 has its z axis along −N at p_d2 (within 0.5°): the convention the random targets
    // follow.
    let p = scenario.surface_target.position;
    let n = scenario.surface.normal_at(&p).unwrap();
    let z = scenario.surface_target.rotation.column(2).into_owned();
    assert!(
        z.dot(&-n) > 0.9999,
        "paper's tool axis · (−N) = {}",
        z.dot(&-n)
    );

    let mut rng = start_rng(StartId { seed: 3, index: 0 }, Stream::Target);
    let eps_perp = scenario.belt.eps_perp();
    for _ in 0..200 {
        let t = random_surface_target(&scenario, &mut rng);
        // On g′: exactly ε⊥ inside g by the exact (Eberly) distance, which the sampler does not use.
        let foot = scenario.surface.foot_point(&t.position);
        let d = foot.signed_distance;
        assert!((d + eps_perp).abs() < 1e-12, "signed distance {d}");
        let r = t.rotation;
        assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-12);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        // g′ lies ε⊥ inside g: the tool axis points from the foot point on g through p_d2, inwards.
        let inward = (t.position - foot.point).normalize();
        assert!(r.column(2).dot(&inward) > 1.0 - 1e-9);
    }
}

#[test]
fn singularity_cells_are_the_signs_of_the_navigators_measures() {
    let scenario = Scenario::paper().unwrap();
    let navigator = crate::navigation::Navigator::new(&scenario.robot, &scenario.scene).unwrap();
    let limits = scenario.arm.limits();
    let mut rng = start_rng(StartId { seed: 9, index: 9 }, Stream::Start);
    let mut seen = std::collections::BTreeSet::new();
    for _ in 0..400 {
        let q = SVector::<f64, NQ>::from_fn(|i, _| {
            limits.q_min[i] + rng.random::<f64>() * (limits.q_max[i] - limits.q_min[i])
        });
        let cell = SingularityCell::of(&scenario.arm, &q);
        let m = navigator.singularity_measures(&q);
        assert_eq!(cell.0[0], m.shoulder > 0.0, "shoulder at {q}");
        assert_eq!(cell.0[1], m.elbow > 0.0, "elbow at {q}");
        // For the PUMA s̃_w = ±sin q₅, with the sign of sin q₅ (q₅ within ±100°).
        assert_eq!(cell.0[2], q[4].sin() > 0.0, "wrist at {q}");
        seen.insert(cell);
    }
    assert_eq!(seen.len(), 8, "uniform starts should visit every cell");
}

#[test]
fn an_accepted_start_passes_the_scenarios_checks_and_reaches_its_pose() {
    let scenario = Scenario::paper().unwrap();
    // In the target's cell: from elsewhere a start may be refused, and this one is about acceptance.
    let drawn = draw_start(&scenario, StartId { seed: 11, index: 4 }, false, true).unwrap();
    let s = &drawn.scenario;
    let p = s.arm.end_effector(&s.q0.q).translation.vector;
    assert!((p - s.start.position).norm() < 1e-12);
    assert!(s.belt.in_w_ext(s.belt.h_exact(&s.surface, &p)));
    // The same start again, from nothing but its id.
    let again = draw_start(&scenario, drawn.id, false, true).unwrap();
    assert_eq!(again.scenario.q0.q, s.q0.q);
    assert_eq!(again.start_draws, drawn.start_draws);
}

#[test]
fn an_unreachable_start_is_refused_unless_drawn_in_the_target_cell() {
    let unreachable = ScenarioError::Unreachable {
        cell: String::from("+-+"),
        reason: String::from("every solution in the cell is beyond q5's limit"),
    };
    assert_eq!(
        refusal(&unreachable, false),
        Refusal::Refuse(String::from(
            "every solution in the cell is beyond q5's limit"
        ))
    );
    assert!(matches!(refusal(&unreachable, true), Refusal::Redraw(_)));
    // Any other refusal (a collision at q(0), p(0) outside W_ext, ...) is redrawn, with its message.
    let collision = ScenarioError::Invalid {
        field: String::from("targets.start"),
        message: String::from("sphere 2 (link 3) is in collision with obstacle 1"),
    };
    for in_target_cell in [false, true] {
        assert_eq!(
            refusal(&collision, in_target_cell),
            Refusal::Redraw(collision.to_string())
        );
    }
}

#[test]
fn a_start_not_run_is_an_error_of_one_line_for_a_rerun() {
    let start = UnrunStart {
        id: StartId { seed: 4, index: 2 },
        outcome: Outcome::Refused,
        start_draws: 3,
        target_draws: 0,
        q0: Some(SVector::zeros()),
        message: String::from("no solution in the cell"),
    };
    let message = SweepError::NotRun(Box::new(start)).to_string();
    assert!(
        message.starts_with("start 4:2: refused before it moves"),
        "{message}"
    );
    assert!(message.ends_with(": no solution in the cell") && !message.contains('\n'));
}

/// A run that ended with `outcome`, at rest at 0.5 rad from every limit, without saturation.
fn ran(index: u64, outcome: Outcome) -> StartResult {
    let mut r = StartResult::blank(StartId { seed: 1, index }, outcome);
    r.start_draws = 2;
    r.q0 = [0.1; NQ];
    r.start_position = [0.3, -0.4, 0.1];
    r.cell = Some(SingularityCell([true, false, true]));
    r.target_cell = r.cell;
    r.sim_time_s = 5.0;
    r.min_clearance_m = 0.01 + index as f64 * 1e-3;
    r.min_clearance_pair = String::from("end effector – surface");
    r.end_joint_speed_rad_s = 1e-5;
    r.end_limit_joint = 3;
    r.end_limit_margin_rad = 0.5;
    r.end_saturated_share = 0.0;
    r
}

#[test]
fn failure_causes_follow_the_documented_rules_in_order() {
    let cause = |r: &StartResult| Cause::of(r);
    assert_eq!(cause(&ran(0, Outcome::Completed)), None);
    for (outcome, expected) in [
        (Outcome::StartRefused, Cause::StartRefused),
        (Outcome::TargetRefused, Cause::TargetRefused),
        (Outcome::Refused, Cause::Refused),
        (Outcome::Error, Cause::Error),
        (Outcome::Collision, Cause::Collision),
    ] {
        let mut r = ran(0, outcome);
        // Whatever else the run did: these come first.
        r.end_saturated_share = 1.0;
        r.p1_waits = 10;
        assert_eq!(cause(&r), Some(expected), "{outcome}");
    }
    // Converged, never tracked, waited in P₁: a saddle, even if saturated.
    let mut saddle = ran(0, Outcome::Incomplete);
    saddle.t_converged_s = Some(4.0);
    saddle.p1_waits = 300;
    saddle.end_saturated_share = 1.0;
    assert_eq!(cause(&saddle), Some(Cause::Saddle));
    // Tracking started: no saddle, whatever P₁ did before.
    saddle.t_tracking_start_s = Some(4.5);
    saddle.end_saturated_share = 0.0;
    assert_eq!(cause(&saddle), Some(Cause::NoProgress));

    let mut r = ran(0, Outcome::NotConverged);
    r.end_joint_speed_rad_s = 0.5;
    assert_eq!(cause(&r), Some(Cause::StillMoving));
    r.end_saturated_share = SATURATION_SHARE;
    assert_eq!(cause(&r), Some(Cause::TorqueSaturation));
    r.end_saturated_share = SATURATION_SHARE * 0.99;
    r.end_joint_speed_rad_s = AT_REST * 0.5;
    assert_eq!(cause(&r), Some(Cause::NoProgress));
    r.end_limit_margin_rad = LIMIT_MARGIN * 0.5;
    assert_eq!(cause(&r), Some(Cause::JointLimitEquilibrium));
    // Moving near a limit is still moving.
    r.end_joint_speed_rad_s = AT_REST * 2.0;
    assert_eq!(cause(&r), Some(Cause::StillMoving));
    // A run of no record (NaN speed) cannot be at rest.
    let mut r = ran(0, Outcome::NoContact);
    r.end_joint_speed_rad_s = f64::NAN;
    assert_eq!(cause(&r), Some(Cause::StillMoving));
}

fn record(t: f64, tau: [f64; NQ], faults: FaultSet) -> LogRecord {
    LogRecord {
        t,
        mode: crate::simulation::log::LoggedMode::Approach,
        q: [0.0; 6],
        qd: [0.0; 6],
        tau,
        faults,
        position: [0.0; 3],
        rpy: [0.0; 3],
        reference: [0.0; 3],
        reference_in_bad_region: false,
        normal_force: 0.0,
        desired_force: 0.0,
        lyapunov: 0.0,
        min_clearance: 1.0,
    }
}

#[test]
fn saturation_counts_torques_at_the_limit_and_the_share_of_the_last_window() {
    let tau_max = [10.0; NQ];
    let at_limit = {
        let mut tau = [1.0; NQ];
        tau[4] = -10.0;
        tau
    };
    assert!(saturated(&record(0.0, at_limit, FaultSet::NONE), &tau_max));
    assert!(!saturated(
        &record(0.0, [9.99; NQ], FaultSet::NONE),
        &tau_max
    ));
    // An actuator's limit clips below tau_max: saturated too.
    assert!(saturated(
        &record(0.0, [3.0; NQ], FaultSet::TORQUE_LIMIT),
        &tau_max
    ));
    // 3 s at 100 Hz: saturated in the first second and in the last 0.25 s.
    let records: Vec<LogRecord> = (0..300)
        .map(|k| {
            let t = f64::from(k) * 0.01;
            let tau = if !(100..275).contains(&k) {
                at_limit
            } else {
                [0.0; NQ]
            };
            record(t, tau, FaultSet::NONE)
        })
        .collect();
    let (periods, share) = saturation(&records, &tau_max, 1.0);
    assert_eq!(periods, 100 + 25);
    // The last second is t ≥ 1.99: 100 periods, 25 saturated.
    assert!((share - 25.0 / 100.0).abs() < 1e-12, "{share}");
    let (periods, share) = saturation(&[], &tau_max, 1.0);
    assert_eq!(periods, 0);
    assert!(share.is_nan());
}

fn report(results: Vec<StartResult>, in_target_cell: bool) -> SweepReport {
    let scenario = Scenario::paper().unwrap();
    SweepReport {
        scenario: String::from("test"),
        scenario_file: Some(String::from("scenarios/test.toml")),
        options: SweepOptions {
            n: results.len() as u64,
            seed: 1,
            random_targets: false,
            in_target_cell,
            threads: Some(1),
        },
        tolerance: Some(0.01),
        world: scenario.world.clone(),
        surface_target: Some([0.25, -0.15, -0.14]),
        results,
        wall_time_s: 1.0,
    }
}

#[test]
fn starts_not_run_are_counted_apart_and_out_of_the_rates() {
    let mut results = Vec::new();
    let mut completed = ran(0, Outcome::Completed);
    completed.t_switch_s = Some(1.0);
    completed.t_converged_s = Some(3.0);
    completed.final_position_error_m = 5e-4;
    completed.tracking_max_error_m = 0.002;
    results.push(completed);
    let mut moving = ran(1, Outcome::NoContact);
    moving.end_joint_speed_rad_s = 0.3;
    moving.saturated_periods = 40;
    moving.cause = Cause::of(&moving);
    results.push(moving);
    let mut at_rest = ran(2, Outcome::NotConverged);
    at_rest.t_switch_s = Some(2.0);
    at_rest.cause = Cause::of(&at_rest);
    results.push(at_rest);
    // Refused in another cell, and one with no acceptable q(0) at all.
    let mut refused = StartResult::blank(StartId { seed: 1, index: 3 }, Outcome::Refused);
    refused.cell = Some(SingularityCell([false, true, true]));
    refused.start_draws = 3;
    refused.cause = Cause::of(&refused);
    refused.error = Some(String::from("no solution in the cell"));
    results.push(refused);
    let mut none = StartResult::blank(StartId { seed: 1, index: 4 }, Outcome::StartRefused);
    none.start_draws = MAX_START_DRAWS;
    none.cause = Cause::of(&none);
    results.push(none);
    let sweep = report(results, false);
    let s = sweep.stats();

    assert_eq!((s.runnable, s.not_run), (3, 2));
    assert_eq!(s.completed.count, 1);
    assert!((s.completed.fraction - 1.0 / 3.0).abs() < 1e-12);
    assert!((s.reached_surface.fraction - 2.0 / 3.0).abs() < 1e-12);
    assert_eq!(s.failures, ["1:1", "1:2"]);
    assert_eq!(s.failures_at_rest, 1);
    assert_eq!((s.torque_saturation_periods, s.saturated_starts), (40, 1));
    let causes: Vec<(Cause, usize, &str)> = s
        .causes
        .iter()
        .map(|(c, k)| (*c, k.count, k.example.as_str()))
        .collect();
    assert_eq!(
        causes,
        [
            (Cause::StartRefused, 1, "1:4"),
            (Cause::Refused, 1, "1:3"),
            (Cause::NoProgress, 1, "1:2"),
            (Cause::StillMoving, 1, "1:1"),
        ]
    );
    // All eight cells, in order; the refused start in its own, the start-refused one in none.
    let cells: Vec<(&str, usize, usize, usize)> = s
        .cells
        .iter()
        .map(|c| (c.cell.as_str(), c.starts, c.refused, c.completed))
        .collect();
    assert_eq!(cells.len(), 8);
    assert_eq!((cells[0].0, cells[7].0), ("+++", "---"));
    assert!(cells.contains(&("+-+", 3, 0, 1)));
    assert!(cells.contains(&("-++", 1, 1, 0)));
    let empty = s.cells.iter().find(|c| c.cell == "+++").unwrap();
    assert!(empty.completed_fraction.is_nan());
    // 4 of the 5 starts had a q(0), in 2 + 2 + 2 + 3 + 10 000 draws.
    assert!((s.start_acceptance - 4.0 / f64::from(6 + 3 + MAX_START_DRAWS)).abs() < 1e-15);

    // The CSV: a cause column, empty cells rather than NaN.
    let csv = sweep.csv().unwrap();
    assert!(!csv.contains("NaN"), "{csv}");
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let header = reader.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(&rows[0][column("cause")], "");
    assert_eq!(&rows[1][column("cause")], "still-moving");
    assert_eq!(&rows[1][column("saturated_periods")], "40");
    assert_eq!(&rows[3][column("outcome")], "refused");
    assert_eq!(&rows[3][column("cell")], "-++");
    assert_eq!(&rows[3][column("error")], "no solution in the cell");
    assert_eq!(&rows[4][column("cell")], "");
    assert_eq!(&rows[4][column("q0_1_rad")], "");

    // The table: no NaN, the starts not run said apart, the per-cell table.
    let table = sweep.table();
    assert!(!table.contains("NaN"), "{table}");
    assert!(
        table.contains("3 of 5; not run: 1 start-refused, 1 refused"),
        "{table}"
    );
    assert!(table.contains("33.3 % (1 of 3 runnable)"), "{table}");
    assert!(
        table.contains("  -++         1        1  – (0 of 0)"),
        "{table}"
    );
    assert!(table.contains("still-moving 1 (e.g. 1:1)"), "{table}");
    // Without a run at all, every rate reads –.
    let nothing = report(
        vec![StartResult::blank(
            StartId { seed: 1, index: 0 },
            Outcome::TargetRefused,
        )],
        true,
    );
    let table = nothing.table();
    assert!(
        !table.contains("NaN") && table.contains("– (0 of 0 runnable)"),
        "{table}"
    );
}
