//! A navigation fault in contact (issue 28, item 4): the UR10 of `scenarios/ur10_melon.toml` with the
//! UR5's tracking gain (40 instead of 12). Held at the edge of bad region 0 while the reference crosses it,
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
        "gain = { approach = 3.0, surface = 20.0, tracking = 12.0 }",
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

/// The retreat of a navigation fault out of an obstacle (docs/navigation.md, "The real loop"): the paper's
/// PUMA started with a link a little inside obstacle O2, where mode Φ's barrier is not finite. The safe
/// torque of a held state would keep it there; the retreat climbs β_obstacles in joint space, so the arm
/// leaves the obstacle and the law takes over again.
#[test]
fn a_navigation_fault_in_an_obstacle_climbs_out_in_joint_space() {
    use nalgebra::SVector;
    use surfnav::control::Pose;
    use surfnav::plant::{GeneratedArm, Plant, PlantConfig};
    use surfnav::robot::generated::{Generated, Measurement};
    use surfnav::robot::registry::Which;

    let scenario = Scenario::from_toml_str(surfnav::scenario::PAPER_TOML, None).unwrap();
    let robot = Which::of(&scenario.robot).expect("the embedded PUMA is generated");
    let beta = |q: &SVector<f64, 6>| {
        robot
            .nav_factors(&(*q).into(), &scenario.params.0)
            .beta_obstacles
    };
    // The end effector 3 mm inside an obstacle, along one of its axes, at an orientation of the task,
    // where only the obstacles' factor is violated: a state a delay or a push could leave the arm in.
    let base_inverse = scenario.base.inverse();
    let clear = |q: &SVector<f64, 6>| {
        let f = robot.nav_factors(&(*q).into(), &scenario.params.0);
        [
            f.beta_surface,
            f.beta_singular,
            f.beta_joint_limits,
            f.beta_0,
        ]
        .iter()
        .all(|b| *b > 0.05)
    };
    let q = scenario
        .world
        .obstacles
        .iter()
        .flat_map(|o| {
            (0..6).map(move |k| {
                let axis = nalgebra::Vector3::ith(k % 3, if k < 3 { 1.0 } else { -1.0 });
                let depth = o.axes[k % 3] - 0.003;
                o.center + o.rotation * axis * depth
            })
        })
        .flat_map(|p| {
            [scenario.start.rotation, scenario.surface_target.rotation].map(|rotation| Pose {
                position: base_inverse.transform_point(&p.into()).coords,
                rotation,
            })
        })
        .flat_map(|pose| surfnav::robot::ik::solutions(&scenario.arm, &pose))
        .map(|s| s.q)
        .find(|q| (-0.5..0.0).contains(&beta(q)) && clear(q))
        .expect("a pose 3 mm inside an obstacle the arm can take");
    let inside = beta(&q);
    let config = PlantConfig {
        substeps: scenario.control.substeps,
        surface: Some(scenario.surface),
        contact_damping: 0.0,
        contact_friction: 0.0,
    };
    let mut plant = Plant::new(GeneratedArm::new(), q, SVector::zeros(), config).expect("plant");
    let mut controller = scenario.controller(Generated::default());
    let dt = 1.0 / scenario.control.rate_hz;
    let mut wrench = plant.measured_wrench();
    let (mut faulted, mut out_at) = (0, None);
    while plant.t() < 3.0 {
        let m = Measurement {
            t: plant.t(),
            q: *plant.q(),
            qd: *plant.qd(),
            wrench,
        };
        let tau = controller.step(&m);
        if controller.status().faults.contains(FaultSet::NAVIGATION) {
            faulted += 1;
        } else if out_at.is_none() {
            out_at = Some(plant.t());
        }
        wrench = plant.step(&tau.0, dt).expect("plant step");
    }
    let out_at = out_at.expect("the arm never left the obstacle");
    let after = beta(plant.q());
    eprintln!(
        "β_obstacles {inside:.4} → {after:.4}; {faulted} fault periods, out at {out_at:.3} s"
    );
    assert!(faulted > 0, "the start inside was no navigation fault");
    assert!(out_at < 1.0, "still inside at {out_at} s");
    assert!(after > 0.0, "back inside at the end: β_obstacles {after}");
}
