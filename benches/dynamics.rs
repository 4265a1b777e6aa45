//! Generated vs hand-written PUMA-560 kinematics, dynamics and navigation functions, on the same seeded
//! inputs, side by side (`cargo bench --bench dynamics`); with `--features casadi-c`, CasADi's own C code of
//! the same functions too (crate `surfnav-casadi-c`, `-O3`).
//!
//! Every bench is `puma560/<function>/<implementation>`, the implementation one of `generated`,
//! `hand_written` and `casadi_c`: criterion writes it to
//! `target/criterion/puma560/<function>_<implementation>/new/estimates.json`.

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::hint::black_box;
use surfnav::arm::SerialArm;
use surfnav::navigation::Navigator;
use surfnav::navigation::params::NavParams;
use surfnav::robot::Robot;
#[cfg(feature = "casadi-c")]
use surfnav_casadi_c as casadi_c;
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

/// CasADi's C code of every benchmarked function, each wrapper with its own work arrays.
#[cfg(feature = "casadi-c")]
struct CasadiC {
    fk: casadi_c::Puma560Fk,
    jacobian: casadi_c::Puma560Jacobian,
    inertia: casadi_c::Puma560Inertia,
    coriolis: casadi_c::Puma560Coriolis,
    gravity: casadi_c::Puma560Gravity,
    dynamics_set: casadi_c::Puma560DynamicsSet,
    nav_approach: casadi_c::Puma560NavApproach,
    nav_surface: casadi_c::Puma560NavSurface,
    nav_tracking: casadi_c::Puma560NavTracking,
    belt_distance: casadi_c::Puma560BeltDistance,
}

#[cfg(feature = "casadi-c")]
impl CasadiC {
    fn new() -> Self {
        let signature = "the C code has the generated function's signature";
        CasadiC {
            fk: casadi_c::Puma560Fk::new().expect(signature),
            jacobian: casadi_c::Puma560Jacobian::new().expect(signature),
            inertia: casadi_c::Puma560Inertia::new().expect(signature),
            coriolis: casadi_c::Puma560Coriolis::new().expect(signature),
            gravity: casadi_c::Puma560Gravity::new().expect(signature),
            dynamics_set: casadi_c::Puma560DynamicsSet::new().expect(signature),
            nav_approach: casadi_c::Puma560NavApproach::new().expect(signature),
            nav_surface: casadi_c::Puma560NavSurface::new().expect(signature),
            nav_tracking: casadi_c::Puma560NavTracking::new().expect(signature),
            belt_distance: casadi_c::Puma560BeltDistance::new().expect(signature),
        }
    }
}

fn dynamics(c: &mut Criterion) {
    let arm = SerialArm::<6>::new(&robot()).expect("6 joints");
    let (q, qd) = state();
    let (qa, qda): ([f64; 6], [f64; 6]) = (q.into(), qd.into());
    #[cfg(feature = "casadi-c")]
    let mut peer = CasadiC::new();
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
    #[cfg(feature = "casadi-c")]
    g.bench_function("fk_jacobian/casadi_c", |b| {
        b.iter(|| {
            (
                peer.fk.call(black_box(&qa)),
                peer.jacobian.call(black_box(&qa)),
            )
        });
    });
    g.bench_function("inertia/generated", |b| {
        b.iter(|| generated::puma560_inertia(black_box(&qa)))
    });
    g.bench_function("inertia/hand_written", |b| {
        b.iter(|| arm.crba(black_box(&q)))
    });
    #[cfg(feature = "casadi-c")]
    g.bench_function("inertia/casadi_c", |b| {
        b.iter(|| peer.inertia.call(black_box(&qa)))
    });
    g.bench_function("coriolis/generated", |b| {
        b.iter(|| generated::puma560_coriolis(black_box(&qa), black_box(&qda)))
    });
    g.bench_function("coriolis/hand_written", |b| {
        b.iter(|| arm.coriolis(black_box(&q), black_box(&qd)))
    });
    #[cfg(feature = "casadi-c")]
    g.bench_function("coriolis/casadi_c", |b| {
        b.iter(|| peer.coriolis.call(black_box(&qa), black_box(&qda)))
    });
    g.bench_function("gravity/generated", |b| {
        b.iter(|| generated::puma560_gravity(black_box(&qa)))
    });
    g.bench_function("gravity/hand_written", |b| {
        b.iter(|| arm.gravity(black_box(&q)))
    });
    #[cfg(feature = "casadi-c")]
    g.bench_function("gravity/casadi_c", |b| {
        b.iter(|| peer.gravity.call(black_box(&qa)))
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
    #[cfg(feature = "casadi-c")]
    g.bench_function("dynamics_set/casadi_c", |b| {
        b.iter(|| peer.dynamics_set.call(black_box(&qa), black_box(&qda)));
    });
    g.finish();
}

/// The inputs of golden vector 0 of a tape: a meaningful scene (its parameters) and configuration.
fn golden_inputs(function: &str) -> Vec<Vec<f64>> {
    let path = format!(
        "{}/codegen/tapes/{function}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let tape: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("tape")).expect("tape JSON");
    serde_json::from_value(tape["golden"][0]["inputs"].clone()).expect("inputs")
}

/// A golden state of one navigation function: q, q̇ and the scene, with F_T = 0 (the field outside I′,
/// where a control step spends nearly all its time), and the hand-written navigator of the same scene.
struct NavState {
    q: [f64; 6],
    qd: [f64; 6],
    f_t: [f64; 6],
    params: NavParams,
    nav: Navigator,
    /// The rest of the inputs (the tracking reference p_d, v_d, a_d).
    rest: Vec<Vec<f64>>,
}

impl NavState {
    /// `params_at` is the position of the parameter vector among the function's inputs.
    fn new(function: &str, params_at: usize) -> Self {
        let inputs = golden_inputs(function);
        let params = NavParams(inputs[params_at].clone().try_into().expect("params"));
        let nav = Navigator::new(&robot(), &params.to_scene()).expect("scene");
        NavState {
            q: inputs[0].clone().try_into().expect("q"),
            qd: inputs[1].clone().try_into().expect("qd"),
            f_t: [0.0; 6],
            params,
            nav,
            rest: inputs[params_at + 1..].to_vec(),
        }
    }

    fn vectors(&self) -> (Vec6, Vec6, Vec6) {
        (
            Vec6::from(self.q),
            Vec6::from(self.qd),
            Vec6::from(self.f_t),
        )
    }

    /// The tracking reference p_d, v_d, a_d.
    fn reference(&self) -> [[f64; 3]; 3] {
        std::array::from_fn(|k| self.rest[k].clone().try_into().expect("a 3-vector"))
    }
}

/// Checks, once before timing, that two implementations agree on the bench's inputs: a bench that times two
/// different computations (inputs in the wrong order, say) compares nothing.
fn assert_agree(what: &str, a: &[f64], reference: &[f64]) {
    let scale = reference.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let d = a
        .iter()
        .zip(reference)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        d <= 1e-8 * scale,
        "{what}: the implementations differ by {d:e}"
    );
}

fn navigation(c: &mut Criterion) {
    #[cfg(feature = "casadi-c")]
    let mut peer = CasadiC::new();
    let mut g = c.benchmark_group("puma560");

    let s = NavState::new("puma560_nav_approach", 3);
    let (qv, qdv, ftv) = s.vectors();
    let f = generated::puma560_nav_approach(&s.q, &s.qd, &s.f_t, &s.params.0).f;
    assert_agree(
        "nav_approach",
        s.nav.approach(&qv, &qdv, &ftv).f.as_slice(),
        &f,
    );
    #[cfg(feature = "casadi-c")]
    assert_agree(
        "nav_approach",
        &peer
            .nav_approach
            .call(&s.q, &s.qd, &s.f_t, &s.params.0)
            .expect("C")
            .f,
        &f,
    );
    g.bench_function("nav_approach/generated", |b| {
        b.iter(|| {
            generated::puma560_nav_approach(
                black_box(&s.q),
                black_box(&s.qd),
                &s.f_t,
                black_box(&s.params.0),
            )
        });
    });
    g.bench_function("nav_approach/hand_written", |b| {
        b.iter(|| s.nav.approach(black_box(&qv), black_box(&qdv), &ftv))
    });
    #[cfg(feature = "casadi-c")]
    g.bench_function("nav_approach/casadi_c", |b| {
        b.iter(|| {
            peer.nav_approach.call(
                black_box(&s.q),
                black_box(&s.qd),
                &s.f_t,
                black_box(&s.params.0),
            )
        });
    });

    let s = NavState::new("puma560_nav_surface", 3);
    let (qv, qdv, ftv) = s.vectors();
    let f = generated::puma560_nav_surface(&s.q, &s.qd, &s.f_t, &s.params.0).f;
    assert_agree(
        "nav_surface",
        s.nav.surface(&qv, &qdv, &ftv).f.as_slice(),
        &f,
    );
    #[cfg(feature = "casadi-c")]
    assert_agree(
        "nav_surface",
        &peer
            .nav_surface
            .call(&s.q, &s.qd, &s.f_t, &s.params.0)
            .expect("C")
            .f,
        &f,
    );
    g.bench_function("nav_surface/generated", |b| {
        b.iter(|| {
            generated::puma560_nav_surface(
                black_box(&s.q),
                black_box(&s.qd),
                &s.f_t,
                black_box(&s.params.0),
            )
        });
    });
    g.bench_function("nav_surface/hand_written", |b| {
        b.iter(|| s.nav.surface(black_box(&qv), black_box(&qdv), &ftv))
    });
    #[cfg(feature = "casadi-c")]
    g.bench_function("nav_surface/casadi_c", |b| {
        b.iter(|| {
            peer.nav_surface.call(
                black_box(&s.q),
                black_box(&s.qd),
                &s.f_t,
                black_box(&s.params.0),
            )
        });
    });
    g.bench_function("belt_distance/generated", |b| {
        b.iter(|| generated::puma560_belt_distance(black_box(&s.q), black_box(&s.params.0)));
    });
    g.bench_function("belt_distance/hand_written", |b| {
        b.iter(|| s.nav.belt_distance(black_box(&qv)))
    });
    #[cfg(feature = "casadi-c")]
    g.bench_function("belt_distance/casadi_c", |b| {
        b.iter(|| {
            peer.belt_distance
                .call(black_box(&s.q), black_box(&s.params.0))
        });
    });

    let s = NavState::new("puma560_nav_tracking", 3);
    let (qv, qdv, ftv) = s.vectors();
    let [p_d, v_d, a_d] = s.reference();
    let (p_dv, v_dv, a_dv) = (Vector3::from(p_d), Vector3::from(v_d), Vector3::from(a_d));
    let f = generated::puma560_nav_tracking(&s.q, &s.qd, &s.f_t, &s.params.0, &p_d, &v_d, &a_d).f;
    let hand_written = s.nav.tracking(&qv, &qdv, &ftv, &p_dv, &v_dv, &a_dv);
    assert_agree("nav_tracking", hand_written.f.as_slice(), &f);
    #[cfg(feature = "casadi-c")]
    assert_agree(
        "nav_tracking",
        &peer
            .nav_tracking
            .call(&s.q, &s.qd, &s.f_t, &s.params.0, &p_d, &v_d, &a_d)
            .expect("C")
            .f,
        &f,
    );
    g.bench_function("nav_tracking/generated", |b| {
        b.iter(|| {
            generated::puma560_nav_tracking(
                black_box(&s.q),
                black_box(&s.qd),
                &s.f_t,
                black_box(&s.params.0),
                black_box(&p_d),
                black_box(&v_d),
                black_box(&a_d),
            )
        });
    });
    g.bench_function("nav_tracking/hand_written", |b| {
        b.iter(|| {
            s.nav.tracking(
                black_box(&qv),
                black_box(&qdv),
                &ftv,
                black_box(&p_dv),
                black_box(&v_dv),
                black_box(&a_dv),
            )
        });
    });
    #[cfg(feature = "casadi-c")]
    g.bench_function("nav_tracking/casadi_c", |b| {
        b.iter(|| {
            peer.nav_tracking.call(
                black_box(&s.q),
                black_box(&s.qd),
                &s.f_t,
                black_box(&s.params.0),
                black_box(&p_d),
                black_box(&v_d),
                black_box(&a_d),
            )
        });
    });
    g.finish();
}

criterion_group!(benches, dynamics, navigation);
criterion_main!(benches);
