//! `simulation::ExternalLoop`, the library's closed loop on a plant outside it (the MuJoCo runner's), driven
//! here by the own plant from outside: its log and summary must be `simulation::run`'s, bit for bit, for
//! the paper's scenario and for one with every disturbance the loop itself applies (noise, faults, the
//! real loop's delays and lost readings). An outside plant that lost nothing would then give the own
//! plant's run exactly.

use std::path::Path;

use nalgebra::SVector;
use surfnav::plant::{GeneratedModel, JointLosses, Plant, PlantConfig};
use surfnav::robot::generated::{NP, NQ};
use surfnav::scenario::Scenario;
use surfnav::simulation::{self, ExternalLoop, Run, SimulationError};
use surfnav_generated::Puma560;

/// `scenario` run by an [`ExternalLoop`] on the own plant (the generated PUMA-560 and the scenario's
/// contact spring, its joint losses applied by the plant).
fn run_outside(scenario: &Scenario) -> Result<Run, SimulationError> {
    let mut closed = ExternalLoop::new(scenario, Puma560)?;
    let contact = scenario.disturbances.contact;
    let config = PlantConfig {
        substeps: scenario.control.substeps,
        surface: Some(match contact {
            Some(c) => scenario
                .surface
                .with_stiffness(c.stiffness_scale * scenario.surface.stiffness())
                .expect("a valid stiffness"),
            None => scenario.surface,
        }),
        contact_damping: contact.map_or(0.0, |c| c.damping),
        contact_friction: contact.map_or(0.0, |c| c.friction),
    };
    let mut plant = Plant::new(
        GeneratedModel::<Puma560, NQ, NP>::new(),
        scenario.q0.q,
        SVector::zeros(),
        config,
    )?;
    plant.set_joint_losses(scenario.disturbances.real_loop.joints)?;
    let dt = closed.period();
    closed.observe(plant.t(), plant.q());
    let mut wrench = plant.measured_wrench();
    loop {
        let t = plant.t();
        let tau = closed.command(
            t,
            *plant.q(),
            *plant.qd(),
            wrench,
            plant.contact().normal_force,
        )?;
        // One physics step per substep, observed as the own loop observes them.
        struct Watch<'a>(&'a mut ExternalLoop<Puma560>);
        impl surfnav::plant::PhysicsObserver<NQ> for Watch<'_> {
            fn observe<D: surfnav::plant::PlantDynamics<NQ>>(
                &mut self,
                s: &surfnav::plant::PhysicsSample<'_, D, NQ>,
            ) {
                self.0.observe(s.t, s.q);
            }
        }
        wrench = plant.step_observed(&tau, dt, &mut Watch(&mut closed))?;
        if closed.conclude(plant.t())? {
            break;
        }
    }
    let collisions = 0;
    let mut run = closed.finish(collisions, "own plant, outside", 0.0);
    run.summary.collisions = run.monitor.collisions();
    Ok(run)
}

fn scenario(name: &str, extra: &str) -> Scenario {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let text = std::fs::read_to_string(dir.join(name)).expect("the scenario file") + extra;
    Scenario::from_toml_str(&text, Some(&dir)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn assert_same_run(s: &Scenario) {
    let own = simulation::run(s).expect("the own loop's run");
    let outside = run_outside(s).expect("the external loop's run");
    assert_eq!(
        own.records.len(),
        outside.records.len(),
        "{}: periods",
        s.name
    );
    for (a, b) in own.records.iter().zip(&outside.records) {
        // Debug's text, so that a NaN equals itself.
        assert_eq!(
            format!("{a:?}"),
            format!("{b:?}"),
            "{}: the record at t = {}",
            s.name,
            a.t
        );
    }
    let (mut a, mut b) = (own.summary.clone(), outside.summary.clone());
    a.wall_time_s = 0.0;
    b.wall_time_s = 0.0;
    a.real_time_factor = 0.0;
    b.real_time_factor = 0.0;
    b.robot.plant = a.robot.plant.clone();
    assert_eq!(
        serde_json::to_value(&a).unwrap(),
        serde_json::to_value(&b).unwrap(),
        "{}: the summaries",
        s.name
    );
    assert_eq!(format!("{:?}", own.events), format!("{:?}", outside.events));
}

#[test]
fn the_paper_run_outside_is_the_own_loops_bit_for_bit() {
    assert_same_run(&scenario("paper.toml", ""));
}

#[test]
fn every_disturbance_of_the_loop_acts_outside_as_inside() {
    // Noise, a torque-limit fault and a wrench dropout, 2 ms of measurement and 1 ms of actuation delay
    // with the controller told 3 ms, lost readings in bursts, joint friction and ripple.
    let extra = "\n[disturbances]\nmeasurement_delay_s = 0.002\nactuation_delay_s = 0.001\n\
        [disturbances.noise]\nseed = 3\nq_rad = 1e-4\nqd_rad_s = 1e-3\nforce_n = 0.05\nmoment_nm = 0.0\n\
        [disturbances.lost_measurements]\nseed = 9\nprobability = 0.002\nburst = 2\n\
        [disturbances.friction]\nviscous_nm_s_rad = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]\ncoulomb_nm = [0.2, 0.2, 0.2, 0.1, 0.1, 0.1]\n\
        [disturbances.torque_ripple]\nfraction = [0.01, 0.01, 0.01, 0.01, 0.01, 0.01]\ncycles_per_rad = 6.0\n\
        [[disturbances.faults]]\nkind = \"torque-limit\"\nstart_s = 1.0\nduration_s = 0.2\njoint = 3\ntau_max_nm = 5.0\n\
        [[disturbances.faults]]\nkind = \"wrench-dropout\"\nstart_s = 6.0\nduration_s = 0.05\n";
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper.toml"))
            .unwrap()
            .replacen(
                "[control]\n",
                "[control]\ndelay_s = 0.003\nobserver_gain = 30.0\n",
                1,
            );
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let s = Scenario::from_toml_str(&(text + extra), Some(&dir)).expect("the disturbed scenario");
    assert!(!s.disturbances.real_loop.joints.is_none());
    assert_same_run(&s);
}

#[test]
fn the_external_loop_refuses_calls_out_of_order_and_bad_joint_losses() {
    let s = scenario("paper.toml", "");
    let mut closed = ExternalLoop::new(&s, Puma560).unwrap();
    assert!(matches!(
        closed.conclude(0.001),
        Err(SimulationError::External(_))
    ));
    let z = SVector::zeros();
    closed
        .command(0.0, s.q0.q, z, SVector::zeros(), 0.0)
        .unwrap();
    let again = closed.command(0.0, s.q0.q, z, SVector::zeros(), 0.0);
    assert!(matches!(again, Err(SimulationError::External(_))));
    let mut bad = s.clone();
    bad.disturbances.real_loop.joints = JointLosses {
        ripple: SVector::repeat(1.5),
        ..JointLosses::NONE
    };
    let refused = ExternalLoop::new(&bad, Puma560).unwrap_err().to_string();
    assert!(
        refused.contains("torque ripple must be in [0, 1)"),
        "{refused}"
    );
}
