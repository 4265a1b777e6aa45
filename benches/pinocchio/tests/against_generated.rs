//! Pinocchio on each robot's URDF against the robot's generated functions, on seeded states: pose, J, B,
//! C(q, q̇)q̇, C q̇ + g, g, τ and the dynamics set, to 1e-12 relative to max(1, the output's magnitude).
//! The two are independent (Pinocchio's URDF parser and spatial algebra; CasADi's expression graph of the
//! robot file), so this checks the peer computes what the bench compares it with.
//! `cargo test -p surfnav-pinocchio -- --nocapture` prints the largest differences.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use surfnav_generated::traits::{ControlFunctions, GeneratedDynamics};
use surfnav_generated::{Puma560, Ur5};
use surfnav_pinocchio::{Differences, NQ, PUMA560, Peer, Pinocchio, UR5, compare};

const TOLERANCE: f64 = 1e-12;
const STATES: usize = 200;

/// The armature the generated B and τ include: G²·Jm per joint if the robot file turns it on, else 0.
fn armature(peer: &Peer) -> [f64; NQ] {
    let path = Peer::path(peer.robot_file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let file: toml::Table = text.parse().expect("robot file TOML");
    let on = file["armature"].as_bool().expect("armature = true|false");
    let links = file["links"].as_array().expect("[[links]]");
    assert_eq!(links.len(), NQ);
    std::array::from_fn(|i| {
        let number = |key: &str| links[i][key].as_float().expect("a number");
        if on {
            number("gear_ratio").powi(2) * number("motor_inertia")
        } else {
            0.0
        }
    })
}

/// The joint limits of the robot file, to draw q inside them.
fn limits(peer: &Peer) -> [[f64; 2]; NQ] {
    let text = std::fs::read_to_string(Peer::path(peer.robot_file)).expect("robot file");
    let file: toml::Table = text.parse().expect("robot file TOML");
    std::array::from_fn(|i| {
        let l = file["links"][i]["q_limits"].as_array().expect("q_limits");
        [0, 1].map(|k| l[k].as_float().expect("a limit"))
    })
}

fn check<R, const NP: usize>(peer: Peer, seed: u64)
where
    R: GeneratedDynamics<NQ> + ControlFunctions<NQ, NP>,
{
    assert_eq!(R::NAME, peer.name);
    let mut pin = Pinocchio::load(&Peer::path(peer.urdf), peer.tool_frame, &armature(&peer))
        .unwrap_or_else(|e| panic!("{}: {e}", peer.name));
    let limits = limits(&peer);
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut worst = Differences::default();
    for _ in 0..STATES {
        let q = std::array::from_fn(|i| rng.random_range(limits[i][0]..limits[i][1]));
        let qd = std::array::from_fn(|_| rng.random_range(-2.0..2.0));
        let qdd = std::array::from_fn(|_| rng.random_range(-5.0..5.0));
        let d = compare::<R, NP>(&mut pin, &q, &qd, &qdd);
        if let Some((name, value)) = d.over(TOLERANCE) {
            panic!(
                "{}: {name} differs by {value:e} at q = {q:?}, q̇ = {qd:?}",
                peer.name
            );
        }
        worst = worst.max(d);
    }
    println!(
        "{}: largest differences over {STATES} states: {worst:?}",
        peer.name
    );
}

#[test]
fn the_ur5_agrees_with_pinocchio() {
    check::<Ur5, { surfnav_generated::UR5_NP }>(UR5, 11);
}

#[test]
fn the_puma560_agrees_with_pinocchio() {
    check::<Puma560, { surfnav_generated::PUMA560_NP }>(PUMA560, 13);
}

#[test]
fn a_missing_tool_frame_is_an_error() {
    let e = Pinocchio::load(&Peer::path(UR5.urdf), "no_such_frame", &[0.0; NQ]).unwrap_err();
    assert!(e.contains("no_such_frame"), "{e}");
}

/// The check can fail: the PUMA's generated B includes the armature (0.78 kg·m² on joint 1), so Pinocchio
/// without it differs there, and so does τ.
#[test]
fn the_puma560_without_its_armature_does_not_agree() {
    let mut pin = Pinocchio::load(&Peer::path(PUMA560.urdf), PUMA560.tool_frame, &[0.0; NQ])
        .expect("the PUMA's URDF");
    let (q, qd, qdd) = ([0.1; NQ], [0.2; NQ], [1.0; NQ]);
    let d = compare::<Puma560, { surfnav_generated::PUMA560_NP }>(&mut pin, &q, &qd, &qdd);
    assert!(d.inertia > 1e-2 && d.tau > 1e-3, "{d:?}");
    assert!(d.pose < TOLERANCE && d.gravity < TOLERANCE, "{d:?}");
}
