//! CasADi's C code against the generated Rust, function by function, on the tapes' golden vectors and on
//! seeded random states near them, and against the values CasADi itself computed for those vectors.
//!
//! The C and the Rust come from the same CasADi model (the navigation functions' C with plain far-field
//! factors, the Rust's with their saturation test, which keeps the values); the renderer folds constants,
//! expands small powers and fuses sin/cos, and the two sides' libm functions differ in the last bit, so
//! they differ by the order of rounding only. `cargo test -p surfnav-casadi-c
//! -- --nocapture` prints the largest difference of each function.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use surfnav_casadi_c::*;
use surfnav_generated as generated;

/// Same expression graph, different rounding order: relative to each output's largest magnitude.
const TOL: f64 = 1e-12;

/// The scale an output's difference is measured against: its largest entry, or at least 1 for φ_t.
///
/// φ_t = s·(∇_{p_d}γ · ṗ_d) is a dot product that cancels when p − p_d is nearly orthogonal to ṗ_d: there
/// its relative error grows without bound while its terms agree to rounding (UR5 9.8e-11 relative at one
/// seeded state, where the two sides' sines and cosines differ in the last bit). φ ∈ [0, 1), so its rate is
/// compared as the golden vectors compare every output, to `TOL`·max(1, |φ_t|).
///
/// A factor β = Π tanh(u/s) near contact is a clearance u that is a difference of distances of order 0.1 m:
/// its absolute rounding is ~1e-17, so its relative error grows as u → 0 (the UR3's β_surface of 3.2e-7 at
/// a golden vector: 4.5e-12 relative, 1.4e-18 absolute). β ∈ [0, 1], so it is compared to `TOL`·max(1e-4, |β|).
fn scale_floor(output: &str) -> f64 {
    if output == "phi_t" {
        1.0
    } else if output.starts_with("beta_") {
        1e-4
    } else {
        1e-300
    }
}

/// Seeded random states drawn around each golden vector.
const PERTURBATIONS: usize = 4;

/// Every input or output of a function, in order, each a column-major vector.
type Values = Vec<Vec<f64>>;
/// A function behind that flat interface, with its state (the C wrapper's work arrays).
type Evaluate = Box<dyn FnMut(&[Vec<f64>]) -> Values>;

/// One function: its wrapper's ports, and both implementations behind one flat interface (every input and
/// output as a column-major vector, in order).
struct Case {
    name: &'static str,
    inputs: &'static [Port],
    outputs: &'static [Port],
    casadi_c: Evaluate,
    generated: fn(&[Vec<f64>]) -> Values,
}

/// `v` as the fixed-size array a function takes.
fn arr<const N: usize>(v: &[f64]) -> &[f64; N] {
    v.try_into().expect("an input of the function's length")
}

macro_rules! case {
    ($wrapper:ident = $name:ident ($($input:ident),*) -> $output:ident) => {
        case!(@make $wrapper = $name ($($input),*), |out| vec![out.to_vec()])
    };
    ($wrapper:ident = $name:ident ($($input:ident),*) -> { $($field:ident),* }) => {
        case!(@make $wrapper = $name ($($input),*), |out| vec![$(out.$field.to_vec()),*])
    };
    (@make $wrapper:ident = $name:ident ($($input:ident),*), |$out:ident| $flatten:expr) => {{
        let mut function = $wrapper::new().expect(concat!(stringify!($name), ": the C code's signature"));
        Case {
            name: $wrapper::NAME,
            inputs: $wrapper::INPUTS,
            outputs: $wrapper::OUTPUTS,
            casadi_c: Box::new(move |inputs: &[Vec<f64>]| {
                let [$($input),*] = inputs else { panic!("{} inputs", inputs.len()) };
                let $out = function.call($(arr($input)),*).expect("the C evaluation");
                $flatten
            }),
            generated: |inputs: &[Vec<f64>]| {
                let [$($input),*] = inputs else { panic!("{} inputs", inputs.len()) };
                let $out = generated::$name($(arr($input)),*);
                $flatten
            },
        }
    }};
}

fn cases() -> Vec<Case> {
    vec![
        case!(Puma560BeltDistance = puma560_belt_distance(q, params) -> { h, p }),
        case!(Puma560Coriolis = puma560_coriolis(q, qd) -> c),
        case!(Puma560DynamicsSet = puma560_dynamics_set(q, qd) -> { b, c, g, t_ee, j }),
        case!(Puma560Fk = puma560_fk(q) -> t_ee),
        case!(Puma560Frames = puma560_frames(q) -> { t1, t2, t3, t4, t5, t6, t_ee }),
        case!(Puma560Gravity = puma560_gravity(q) -> g),
        case!(Puma560Inertia = puma560_inertia(q) -> b),
        case!(Puma560InverseDynamics = puma560_inverse_dynamics(q, qd, qdd) -> tau),
        case!(Puma560Jacobian = puma560_jacobian(q) -> j),
        case!(Puma560NavApproach = puma560_nav_approach(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Puma560NavApproachHessian = puma560_nav_approach_hessian(q, params) -> hess),
        case!(
            Puma560NavFactors = puma560_nav_factors(q, params) -> {
                beta_obstacles,
                beta_surface,
                beta_bad_regions,
                beta_singular,
                beta_joint_limits,
                beta_0,
                beta_perp,
                h
            }
        ),
        case!(Puma560NavSurface = puma560_nav_surface(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Puma560NavSurfaceHessian = puma560_nav_surface_hessian(q, params) -> hess),
        case!(
            Puma560NavTracking = puma560_nav_tracking(q, qd, f_t, params, p_d, v_d, a_d) -> {
                phi,
                grad,
                phi_t,
                f,
                df_dq_qd,
                df_dt,
                h
            }
        ),
        case!(Puma560NavTrackingHessian = puma560_nav_tracking_hessian(q, params, p_d) -> hess),
        case!(Ur5BeltDistance = ur5_belt_distance(q, params) -> { h, p }),
        case!(Ur5Coriolis = ur5_coriolis(q, qd) -> c),
        case!(Ur5DynamicsSet = ur5_dynamics_set(q, qd) -> { b, c, g, t_ee, j }),
        case!(Ur5Fk = ur5_fk(q) -> t_ee),
        case!(Ur5Frames = ur5_frames(q) -> { t1, t2, t3, t4, t5, t6, t_ee }),
        case!(Ur5Gravity = ur5_gravity(q) -> g),
        case!(Ur5Inertia = ur5_inertia(q) -> b),
        case!(Ur5InverseDynamics = ur5_inverse_dynamics(q, qd, qdd) -> tau),
        case!(Ur5Jacobian = ur5_jacobian(q) -> j),
        case!(Ur5NavApproach = ur5_nav_approach(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Ur5NavApproachHessian = ur5_nav_approach_hessian(q, params) -> hess),
        case!(
            Ur5NavFactors = ur5_nav_factors(q, params) -> {
                beta_obstacles,
                beta_surface,
                beta_bad_regions,
                beta_singular,
                beta_joint_limits,
                beta_0,
                beta_perp,
                h
            }
        ),
        case!(Ur5NavSurface = ur5_nav_surface(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Ur5NavSurfaceHessian = ur5_nav_surface_hessian(q, params) -> hess),
        case!(
            Ur5NavTracking = ur5_nav_tracking(q, qd, f_t, params, p_d, v_d, a_d) -> {
                phi,
                grad,
                phi_t,
                f,
                df_dq_qd,
                df_dt,
                h
            }
        ),
        case!(Ur5NavTrackingHessian = ur5_nav_tracking_hessian(q, params, p_d) -> hess),
        case!(Ur10BeltDistance = ur10_belt_distance(q, params) -> { h, p }),
        case!(Ur10Coriolis = ur10_coriolis(q, qd) -> c),
        case!(Ur10DynamicsSet = ur10_dynamics_set(q, qd) -> { b, c, g, t_ee, j }),
        case!(Ur10Fk = ur10_fk(q) -> t_ee),
        case!(Ur10Frames = ur10_frames(q) -> { t1, t2, t3, t4, t5, t6, t_ee }),
        case!(Ur10Gravity = ur10_gravity(q) -> g),
        case!(Ur10Inertia = ur10_inertia(q) -> b),
        case!(Ur10InverseDynamics = ur10_inverse_dynamics(q, qd, qdd) -> tau),
        case!(Ur10Jacobian = ur10_jacobian(q) -> j),
        case!(Ur10NavApproach = ur10_nav_approach(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Ur10NavApproachHessian = ur10_nav_approach_hessian(q, params) -> hess),
        case!(
            Ur10NavFactors = ur10_nav_factors(q, params) -> {
                beta_obstacles,
                beta_surface,
                beta_bad_regions,
                beta_singular,
                beta_joint_limits,
                beta_0,
                beta_perp,
                h
            }
        ),
        case!(Ur10NavSurface = ur10_nav_surface(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Ur10NavSurfaceHessian = ur10_nav_surface_hessian(q, params) -> hess),
        case!(
            Ur10NavTracking = ur10_nav_tracking(q, qd, f_t, params, p_d, v_d, a_d) -> {
                phi,
                grad,
                phi_t,
                f,
                df_dq_qd,
                df_dt,
                h
            }
        ),
        case!(Ur10NavTrackingHessian = ur10_nav_tracking_hessian(q, params, p_d) -> hess),
        case!(Ur3BeltDistance = ur3_belt_distance(q, params) -> { h, p }),
        case!(Ur3Coriolis = ur3_coriolis(q, qd) -> c),
        case!(Ur3DynamicsSet = ur3_dynamics_set(q, qd) -> { b, c, g, t_ee, j }),
        case!(Ur3Fk = ur3_fk(q) -> t_ee),
        case!(Ur3Frames = ur3_frames(q) -> { t1, t2, t3, t4, t5, t6, t_ee }),
        case!(Ur3Gravity = ur3_gravity(q) -> g),
        case!(Ur3Inertia = ur3_inertia(q) -> b),
        case!(Ur3InverseDynamics = ur3_inverse_dynamics(q, qd, qdd) -> tau),
        case!(Ur3Jacobian = ur3_jacobian(q) -> j),
        case!(Ur3NavApproach = ur3_nav_approach(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Ur3NavApproachHessian = ur3_nav_approach_hessian(q, params) -> hess),
        case!(
            Ur3NavFactors = ur3_nav_factors(q, params) -> {
                beta_obstacles,
                beta_surface,
                beta_bad_regions,
                beta_singular,
                beta_joint_limits,
                beta_0,
                beta_perp,
                h
            }
        ),
        case!(Ur3NavSurface = ur3_nav_surface(q, qd, f_t, params) -> { phi, grad, f, df_dq_qd, h }),
        case!(Ur3NavSurfaceHessian = ur3_nav_surface_hessian(q, params) -> hess),
        case!(
            Ur3NavTracking = ur3_nav_tracking(q, qd, f_t, params, p_d, v_d, a_d) -> {
                phi,
                grad,
                phi_t,
                f,
                df_dq_qd,
                df_dt,
                h
            }
        ),
        case!(Ur3NavTrackingHessian = ur3_nav_tracking_hessian(q, params, p_d) -> hess),
    ]
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn tape(name: &str) -> Value {
    json(&repo().join(format!("codegen/tapes/{name}.json")))
}

fn vectors(value: &Value) -> Vec<Vec<f64>> {
    serde_json::from_value(value.clone()).expect("a list of number lists")
}

/// Largest difference of `a` from `reference` relative to the reference's largest magnitude (at least
/// `floor`, `scale_floor`'s: 1e-300 makes an all-zero output match exactly): entries that are structural
/// zeros on one side come out as rounding noise on the other, which a per-entry relative error would blow
/// up.
fn rel_diff(a: &[f64], reference: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), reference.len());
    let scale = reference.iter().fold(floor, |m, x| m.max(x.abs()));
    a.iter()
        .zip(reference)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// The worst `rel_diff` over every output, and which output it was.
fn worst(case: &Case, a: &[Vec<f64>], reference: &[Vec<f64>]) -> (f64, &'static str) {
    assert_eq!(a.len(), case.outputs.len());
    assert_eq!(reference.len(), case.outputs.len());
    case.outputs
        .iter()
        .zip(a.iter().zip(reference))
        .map(|(port, (x, y))| (rel_diff(x, y, scale_floor(port.name)), port.name))
        .fold((0.0, ""), |w, d| if d.0 > w.0 { d } else { w })
}

#[test]
fn every_c_file_and_every_tape_has_a_wrapper_with_the_tapes_signature() {
    let wrapped: BTreeSet<String> = cases().iter().map(|c| c.name.to_owned()).collect();
    let index = json(&repo().join("codegen/tapes/index.json"));
    let taped: BTreeSet<String> = index["robots"]
        .as_array()
        .expect("robots")
        .iter()
        .flat_map(|robot| robot["functions"].as_array().expect("functions").iter())
        .map(|f| f.as_str().expect("a function name").to_owned())
        .collect();
    let c_files: BTreeSet<String> = std::fs::read_dir(repo().join("codegen/casadi_c"))
        .expect("codegen/casadi_c")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "c"))
        .map(|p| p.file_stem().expect("stem").to_string_lossy().into_owned())
        .collect();
    assert_eq!(wrapped, taped, "wrappers vs codegen/tapes/index.json");
    assert_eq!(wrapped, c_files, "wrappers vs codegen/casadi_c/*.c");
    for case in cases() {
        let tape = tape(case.name);
        for (what, ports, taped) in [
            ("inputs", case.inputs, &tape["inputs"]),
            ("outputs", case.outputs, &tape["outputs"]),
        ] {
            let taped: Vec<(String, usize, usize)> = taped
                .as_array()
                .expect(what)
                .iter()
                .map(|p| {
                    (
                        p["name"].as_str().expect("name").to_owned(),
                        p["rows"].as_u64().expect("rows") as usize,
                        p["cols"].as_u64().expect("cols") as usize,
                    )
                })
                .collect();
            let wrapper: Vec<(String, usize, usize)> = ports
                .iter()
                .map(|p| (p.name.to_owned(), p.rows, p.cols))
                .collect();
            assert_eq!(wrapper, taped, "{}: {what}", case.name);
        }
    }
}

#[test]
fn casadi_c_equals_the_generated_rust_and_casadi_on_the_golden_vectors() {
    let mut largest = (0.0, "(none)", "");
    for mut case in cases() {
        let tape = tape(case.name);
        let golden = tape["golden"].as_array().expect("golden vectors");
        assert!(!golden.is_empty(), "{}: no golden vector", case.name);
        let (mut vs_rust, mut vs_casadi, mut identical) = (0.0_f64, 0.0_f64, 0);
        for vector in golden {
            let inputs = vectors(&vector["inputs"]);
            let c = (case.casadi_c)(&inputs);
            let rust = (case.generated)(&inputs);
            let casadi = vectors(&vector["outputs"]);
            identical += usize::from(c == rust);
            let (d, output) = worst(&case, &c, &rust);
            assert!(
                d <= TOL,
                "{}.{output}: CasADi-C vs generated Rust {d:e}",
                case.name
            );
            vs_rust = vs_rust.max(d);
            if d > largest.0 {
                largest = (d, case.name, output);
            }
            let (d, output) = worst(&case, &c, &casadi);
            assert!(
                d <= TOL,
                "{}.{output}: CasADi-C vs CasADi's golden values {d:e}",
                case.name
            );
            vs_casadi = vs_casadi.max(d);
        }
        println!(
            "{:30} {:3} golden vectors: vs generated Rust {vs_rust:8.2e} ({identical} bit for bit), \
             vs CasADi {vs_casadi:8.2e}",
            case.name,
            golden.len()
        );
    }
    println!(
        "largest difference: {:.2e} {}.{}",
        largest.0, largest.1, largest.2
    );
}

/// Moves every input but the scene's parameters a little away from a golden vector (the parameters hold
/// rotations and sizes that only make sense as they are); kinematics and dynamics, which have no
/// parameters, get a whole new random q.
fn perturb(rng: &mut Pcg64, ports: &[Port], golden: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let navigation = ports.iter().any(|p| p.name == "params");
    ports
        .iter()
        .zip(golden)
        .map(|(port, values)| {
            values
                .iter()
                .map(|&x| match port.name {
                    "params" => x,
                    "q" if navigation => x + rng.random_range(-0.05..0.05),
                    "q" => rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
                    "p_d" => x + rng.random_range(-0.005..0.005),
                    _ => x + rng.random_range(-0.5..0.5),
                })
                .collect()
        })
        .collect()
}

#[test]
fn casadi_c_equals_the_generated_rust_on_seeded_random_states() {
    let mut rng = Pcg64::seed_from_u64(5);
    let mut largest = (0.0, "(none)", "");
    for mut case in cases() {
        let tape = tape(case.name);
        let (mut states, mut non_finite, mut identical, mut vs_rust) = (0, 0, 0, 0.0_f64);
        for vector in tape["golden"].as_array().expect("golden vectors") {
            let golden = vectors(&vector["inputs"]);
            for _ in 0..PERTURBATIONS {
                let inputs = perturb(&mut rng, case.inputs, &golden);
                let c = (case.casadi_c)(&inputs);
                let rust = (case.generated)(&inputs);
                states += 1;
                if rust.iter().flatten().any(|x| !x.is_finite()) {
                    // Off the functions' domain (a factor's root, say) both must say so, entry by entry.
                    non_finite += 1;
                    for (x, y) in c.iter().flatten().zip(rust.iter().flatten()) {
                        assert_eq!(x.is_finite(), y.is_finite(), "{}: {x} vs {y}", case.name);
                    }
                    continue;
                }
                identical += usize::from(c == rust);
                let (d, output) = worst(&case, &c, &rust);
                assert!(
                    d <= TOL,
                    "{}.{output}: CasADi-C vs generated Rust {d:e} at {inputs:?}",
                    case.name
                );
                vs_rust = vs_rust.max(d);
                if d > largest.0 {
                    largest = (d, case.name, output);
                }
            }
        }
        assert!(
            non_finite * 10 <= states,
            "{}: {non_finite} of {states} states not finite",
            case.name
        );
        println!(
            "{:30} {states:3} random states: vs generated Rust {vs_rust:8.2e} ({identical} bit for bit, \
             {non_finite} not finite)",
            case.name
        );
    }
    println!(
        "largest difference: {:.2e} {}.{}",
        largest.0, largest.1, largest.2
    );
}

#[test]
fn buffers_of_the_wrong_length_are_refused_before_c_reads_them() {
    let mut fk = Puma560Fk::new().expect("puma560_fk");
    let q = [0.1; 6];
    let mut t_ee = [0.0; 16];
    let function = fk.function();
    assert_eq!(function.name(), "puma560_fk");
    assert_eq!(
        function.eval(&[&q[..5]], &mut [&mut t_ee[..]]),
        Err(CasadiError::Buffer {
            function: "puma560_fk",
            direction: Direction::Input,
            index: Some(0),
            found: 5,
            expected: 6
        })
    );
    assert_eq!(
        function.eval(&[&q[..]], &mut [&mut t_ee[..12]]),
        Err(CasadiError::Buffer {
            function: "puma560_fk",
            direction: Direction::Output,
            index: Some(0),
            found: 12,
            expected: 16
        })
    );
    let err = function
        .eval(&[&q[..], &q[..]], &mut [&mut t_ee[..]])
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "puma560_fk: 2 input buffers given, 1 required"
    );
    assert_eq!(t_ee, [0.0; 16], "nothing written on a refused call");
    function
        .eval(&[&q[..]], &mut [&mut t_ee[..]])
        .expect("the right buffers");
    assert_eq!(
        t_ee,
        fk.call(&q).expect("call"),
        "the generic and the typed call agree"
    );
    assert_eq!(t_ee[15], 1.0, "a homogeneous transform");
}
