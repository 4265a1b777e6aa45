//! The whole closed loop on two independent implementations of the control functions: the paper's scenario
//! run with the controller on the generated code and on the hand-written nalgebra/dual-number version
//! ([`HandWritten`]) must give the same trajectory, up to rounding amplified by the dynamics.

use surfnav::navigation::HandWritten;
use surfnav::scenario::Scenario;
use surfnav::simulation::log::LoggedMode;
use surfnav::simulation::{run, run_with};

#[test]
fn paper_scenario_on_hand_written_functions_follows_the_generated_run() {
    let scenario = Scenario::paper().expect("the paper's scenario");
    let functions =
        HandWritten::new(&scenario.robot, &scenario.scene).expect("hand-written functions");
    let generated = run(&scenario).expect("generated run");
    let hand_written = run_with(&scenario, functions).expect("hand-written run");

    // The same mode sequence, period by period: a switch one period apart would show here.
    let modes = |r: &surfnav::simulation::Run| -> Vec<LoggedMode> {
        r.records.iter().map(|x| x.mode).collect()
    };
    assert_eq!(generated.records.len(), hand_written.records.len());
    assert_eq!(modes(&generated), modes(&hand_written));

    // The two agree to 1e-13 per evaluation; through 26 s of closed loop (with saturation and a stiff
    // contact spring) rounding could grow, but measured it stays at 6e-15 rad and 6e-12 relative torque.
    let mut largest_q = 0.0_f64;
    let mut largest_tau = 0.0_f64;
    for (a, b) in generated.records.iter().zip(&hand_written.records) {
        for i in 0..6 {
            largest_q = largest_q.max((a.q[i] - b.q[i]).abs());
            largest_tau = largest_tau.max((a.tau[i] - b.tau[i]).abs() / (1.0 + a.tau[i].abs()));
        }
    }
    eprintln!("largest |Δq| = {largest_q:e} rad, largest relative Δτ = {largest_tau:e}");
    assert!(
        largest_q < 1e-10,
        "joint angles differ by {largest_q:e} rad"
    );
    assert!(
        largest_tau < 1e-8,
        "torques differ by {largest_tau:e} (relative)"
    );

    let (a, b) = (&generated.summary, &hand_written.summary);
    assert_eq!(a.collisions, 0);
    assert_eq!(b.collisions, 0);
    assert_eq!(a.lyapunov_increases, b.lyapunov_increases);
    assert!((a.min_clearance_m - b.min_clearance_m).abs() < 1e-6);
}
