//! Generated vs hand-written PUMA-560 kinematics, dynamics and navigation functions, on the same seeded
//! inputs, side by side (`cargo bench --bench dynamics`). Bench names carry the robot and the function.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::hint::black_box;
use surfnav::arm::SerialArm;
use surfnav::navigation::Navigator;
use surfnav::navigation::params::NavParams;
use surfnav::robot::Robot;
use surfnav_generated as generated;

type Vec6 = SVector<f64, 6>;

fn robot() -> Robot {
    Robot::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/puma560.toml"
    ))
    .expect("robot file")
}

/// A seeded joint state inside the limits.
fn state() -> (Vec6, Vec6) {
    let limits = robot().joint_limits::<6>().expect("limits");
    let mut rng = Pcg64::seed_from_u64(7);
    let q = Vec6::from_fn(|i, _| rng.random_range(limits.q_min[i]..limits.q_max[i]));
    let qd = Vec6::from_fn(|_, _| rng.random_range(-1.0..1.0));
    (q, qd)
}

fn dynamics(c: &mut Criterion) {
    let arm = SerialArm::<6>::new(&robot()).expect("6 joints");
    let (q, qd) = state();
    let (qa, qda): ([f64; 6], [f64; 6]) = (q.into(), qd.into());
    let mut g = c.benchmark_group("puma560");
    g.bench_function("fk_jacobian/generated", |b| {
        b.iter(|| {
            (
                generated::puma560_fk(black_box(&qa)),
                generated::puma560_jacobian(black_box(&qa)),
            )
        });
    });
    g.bench_function("fk_jacobian/hand_written", |b| {
        b.iter(|| arm.fk_jacobian(black_box(&q)))
    });
    g.bench_function("inertia/generated", |b| {
        b.iter(|| generated::puma560_inertia(black_box(&qa)))
    });
    g.bench_function("inertia/hand_written", |b| {
        b.iter(|| arm.crba(black_box(&q)))
    });
    g.bench_function("coriolis/generated", |b| {
        b.iter(|| generated::puma560_coriolis(black_box(&qa), black_box(&qda)))
    });
    g.bench_function("coriolis/hand_written", |b| {
        b.iter(|| arm.coriolis(black_box(&q), black_box(&qd)))
    });
    g.bench_function("gravity/generated", |b| {
        b.iter(|| generated::puma560_gravity(black_box(&qa)))
    });
    g.bench_function("gravity/hand_written", |b| {
        b.iter(|| arm.gravity(black_box(&q)))
    });
    g.bench_function("dynamics_set/generated", |b| {
        b.iter(|| generated::puma560_dynamics_set(black_box(&qa), black_box(&qda)));
    });
    g.bench_function("dynamics_set/hand_written", |b| {
        b.iter(|| {
            let q = black_box(&q);
            (
                arm.crba(q),
                arm.coriolis(q, black_box(&qd)),
                arm.gravity(q),
                arm.fk_jacobian(q),
            )
        });
    });
    g.finish();
}

/// The navigation functions at a golden state of the tapes (a meaningful scene and configuration).
fn navigation(c: &mut Criterion) {
    let tape: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/codegen/tapes/puma560_nav_surface.json"
        ))
        .expect("tape"),
    )
    .expect("tape JSON");
    let input = |k: usize| -> Vec<f64> {
        serde_json::from_value(tape["golden"][0]["inputs"][k].clone()).expect("input")
    };
    let q: [f64; 6] = input(0).try_into().expect("q");
    let qd: [f64; 6] = input(1).try_into().expect("qd");
    let f_t = [0.0; 6];
    let params = NavParams(input(3).try_into().expect("params"));
    let nav = Navigator::new(&robot(), &params.to_scene()).expect("scene");
    let (qv, qdv, ftv) = (Vec6::from(q), Vec6::from(qd), Vec6::from(f_t));
    let mut g = c.benchmark_group("puma560");
    g.bench_function("nav_surface/generated", |b| {
        b.iter(|| {
            generated::puma560_nav_surface(
                black_box(&q),
                black_box(&qd),
                &f_t,
                black_box(&params.0),
            )
        });
    });
    g.bench_function("nav_surface/hand_written", |b| {
        b.iter(|| nav.surface(black_box(&qv), black_box(&qdv), &ftv))
    });
    g.bench_function("belt_distance/generated", |b| {
        b.iter(|| generated::puma560_belt_distance(black_box(&q), black_box(&params.0)));
    });
    g.bench_function("belt_distance/hand_written", |b| {
        b.iter(|| nav.belt_distance(black_box(&qv)))
    });
    g.finish();
}

criterion_group!(benches, dynamics, navigation);
criterion_main!(benches);
