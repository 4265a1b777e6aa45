//! A navigation fault in contact (issue 28, item 4): the UR10 of `scenarios/ur10_melon.toml` with the
//! UR5's tracking gain (40 instead of 20). Held at the edge of bad region 0 while the reference crosses it,
//! the arm closes on the region to 0.01 mm, where the 1 kHz loop on the barrier chatters (τ₂ at ±330 N·m)
//! and crosses in: the navigation function is not finite (β < 0), a navigation fault.
//!
//! The safe torque of such a fault retreats (`surfnav::control`, "Faults"): it lets the contact go and moves
//! the end effector off the surface along its normal, so every fault episode ends and the arm leaves the
//! region, instead of being held pressed inside it to the end of the run (which the safe torque of a held
//! contact did: 186,000 physics steps inside, 7.7 N). The cause, the sampled loop on the barrier, is not
//! removed by the retreat: the run still collides and `surfnav run` fails it, which is asserted too.

use surfnav::scenario::Scenario;
use surfnav::simulation::log::{FaultSet, LoggedMode};
use surfnav::simulation::{self};
use surfnav::sweep::failure;

#[test]
fn a_navigation_fault_in_contact_retreats_out_of_the_bad_region() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let text = std::fs::read_to_string(format!("{dir}/ur10_melon.toml")).unwrap();
    let fast = text.replace(
        "gain = { approach = 3.0, surface = 20.0, tracking = 20.0 }",
        "gain = { approach = 3.0, surface = 20.0, tracking = 40.0 }",
    );
    assert_ne!(fast, text);
    let scenario = Scenario::from_toml_str(&fast, Some(std::path::Path::new(dir))).unwrap();
    let run = simulation::run(&scenario).unwrap();
    let records = &run.records;
    let first = records
        .iter()
        .position(|r| r.faults.contains(FaultSet::NAVIGATION))
        .expect("the navigation fault this scenario is for");
    assert!(
        records[first - 1].mode == LoggedMode::Tracking && records[first - 1].normal_force > 1.0,
        "not in contact when it faulted"
    );
    // Every episode of safe torque ends within 2 s (the retreat takes the state back into φ's domain), and
    // in each that began in contact the end effector rises off the surface: the contact force falls (to
    // less than half of what it was; to 0 in those long enough).
    let mut start = None;
    for (i, r) in records.iter().enumerate() {
        match (r.mode == LoggedMode::Fault, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                let duration = r.t - records[s].t;
                assert!(
                    duration < 2.0,
                    "a fault at {} s lasted {duration} s",
                    records[s].t
                );
                // A fault can clear for a period and return: the force is judged over the 2 s after the
                // episode's start, whatever the law did in between.
                let before = if s > 0 {
                    records[s - 1].normal_force
                } else {
                    0.0
                };
                let least = records[s..]
                    .iter()
                    .take_while(|e| e.t < records[s].t + 2.0)
                    .map(|e| e.normal_force)
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    before == 0.0 || least < 0.5 * before,
                    "the fault at {} s never let the contact go",
                    records[s].t
                );
                start = None;
            }
            _ => {}
        }
    }
    assert_eq!(start, None, "the run ended in a fault");
    // The cause is still there: the run collided, and is failed for it.
    let reason = failure(&scenario, &run).expect("a failed run");
    assert!(reason.contains("collided"), "{reason}");
    eprintln!(
        "{reason}; {} fault periods in {} episodes",
        run.summary.faults.periods, run.summary.faults.episodes
    );
}
