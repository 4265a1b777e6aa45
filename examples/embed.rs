//! The controller in your own 1 kHz loop, configured in code: no scenario file.
//!
//! A user who links `surfnav` into a real-time loop knows their robot's base pose, the surface they press
//! on, the force, the target on it and the joint angles the arm starts from. This example writes those
//! down (the numbers of the paper's §VI scene, without its obstacles and bad regions), fills a
//! [`ControllerConfig`] from them, and runs [`Controller::step`] at 1 kHz against the simulated plant, which
//! stands in for the arm's drives and its force sensor. On a real controller the loop body is the same
//! three lines: read the measurement, `step`, write the torques.
//!
//! `cargo run --release --example embed` prints the modes as they change and the final force.

use std::error::Error;

use nalgebra::{Matrix3, Rotation3, SVector, Vector3};
use surfnav::control::{
    Controller, ControllerConfig, Convergence, ForceProfile, LoggedMode, LoopConfig, Measurement,
    ParameterCurve, PerMode, Pose, Sensors, Trajectory, surface_parameters,
};
use surfnav::navigation::params::NavParams;
use surfnav::navigation::{EllipsoidShape, FactorScales, JointTerm, NavScene};
use surfnav::plant::GeneratedArm;
use surfnav::plant::{Plant, PlantConfig};
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;
use surfnav::robot::ik;
use surfnav::surface::Ellipsoid;
use surfnav_generated::Puma560;

/// The control rate, Hz.
const RATE_HZ: f64 = 1000.0;

fn main() -> Result<(), Box<dyn Error>> {
    // The robot the generated code is built for, and where its base stands in the cell (the cell frame is
    // the one the fixture was measured in).
    let robot = Robot::embedded()?;
    let arm = SerialArm::<6>::new(&robot)?;
    let base_rotation = Rotation3::from_axis_angle(&Vector3::z_axis(), -1.363);
    let base_position = Vector3::new(-0.049, 0.361, -1.004);
    let to_base = |p: Vector3<f64>| base_rotation.inverse() * (p - base_position);
    let rotation_to_base = |r: Matrix3<f64>| *base_rotation.inverse().matrix() * r;

    // The surface: an ellipsoid of semi-axes 0.5, 0.3, 0.2 m at the cell's origin, K_e = 10³ N/m.
    let (k_e, force, delta) = (1e3, 5.0, 0.02);
    let surface = Ellipsoid::new(
        to_base(Vector3::zeros()),
        Vector3::new(0.5, 0.3, 0.2),
        Vector3::new(0.0, 0.0, 1.363),
        k_e,
    )?;
    let eps_perp = force / k_e;

    // The target on the surface, p_d2 on g′ = g − ε⊥N with the tool along −N, and the arm's start.
    let zyz = |a: f64, b: f64, c: f64| {
        *(Rotation3::from_axis_angle(&Vector3::z_axis(), a)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), c))
        .matrix()
    };
    let surface_target = Pose {
        position: to_base(Vector3::new(0.2475, -0.1475, -0.1375)),
        rotation: rotation_to_base(zyz(2.1115926535897931, 0.5, -2.1115926535897931)),
    };
    let q0 = [-0.3734, 0.0938, -1.1057, 0.0, 1.0120, 3.2364];
    // q*, the target's joint angles nearest the start: the joint term of γ pulls towards it.
    let q_star = ik::solutions(&arm, &surface_target)
        .into_iter()
        .min_by(|a, b| {
            let d = |s: &ik::Solution| (s.q - SVector::from(q0)).norm();
            d(a).total_cmp(&d(b))
        })
        .ok_or("p_d2 is out of the arm's reach")?;
    // With a joint term, mode Φ aims at p_d2 moved δ inwards (docs/navigation.md, "The joint term").
    let inward = -surface
        .normal_at(&surface_target.position)
        .ok_or("p_d2 is at the surface's centre")?;
    let approach_target = Pose {
        position: surface_target.position + inward * delta,
        rotation: surface_target.rotation,
    };

    // The navigation functions' scene, then their parameter vector.
    let gain = PerMode {
        approach: 3.0,
        surface: 20.0,
        tracking: 40.0,
    };
    let scene = NavScene {
        surface: EllipsoidShape {
            center: surface.centre(),
            axes: surface.semi_axes(),
            rotation: surface.rotation(),
        },
        delta,
        eps_perp,
        workspace_center: to_base(Vector3::zeros()),
        workspace_radius: 1.0,
        obstacles: Vec::new(),
        bad_regions: Vec::new(),
        scales: FactorScales {
            obstacle: 1.0,
            surface: 1.0,
            bad_region: 1.0,
            joint_limit: 0.5,
            wrist: 0.1,
            elbow: 0.01,
            shoulder: 0.01,
        },
        target_approach_position: approach_target.position,
        target_approach_rotation: approach_target.rotation,
        target_surface_position: surface_target.position,
        target_surface_rotation: surface_target.rotation,
        tracking_rotation: surface_target.rotation,
        weight_orientation: 0.3,
        weight_normal: 10.0,
        kappa: PerMode {
            approach: 4.0,
            surface: 8.0,
            tracking: 4.0,
        },
        gain,
        epsilon_tracking: 0.01,
        joint: JointTerm {
            target: q_star.q.into(),
            approach: [0.3; 6],
            surface: [0.05, 0.05, 0.05, 0.15, 0.15, 0.15],
        },
    };
    scene.validate()?;
    let params = NavParams::from_scene(&scene)?;

    // After pressing at p_d2: 10 s along the surface, to the point of parameters 0.3 rad further in s₁.
    let start = surface_parameters(&surface, &surface_target.position, 0.0);
    let curve = ParameterCurve {
        start,
        via: None,
        end: [start[0] + 0.3, start[1]],
    };
    let tracking = Trajectory::new(surface, curve, 10.0, ForceProfile::constant(force));

    let limits = arm.limits();
    let config = ControllerConfig {
        params: params.0,
        surface,
        eps_e: 0.5,
        rate_hz: RATE_HZ,
        c: PerMode {
            approach: 5.0,
            surface: 4.0,
            tracking: 10.0,
        },
        speed_limit: PerMode {
            approach: 1.0,
            surface: 1.0,
            tracking: f64::INFINITY,
        },
        barrier: true,
        potential_weight: 0.1,
        tau_max: limits.tau_max,
        approach_target,
        surface_target,
        tracking: Some(tracking),
        force,
        force_feedback_gain: PerMode::all(0.0),
        convergence: Convergence {
            position: 1e-3,
            orientation: 0.01,
            force: 0.05,
            hold: 0.1,
            saddle_eps0: 0.1,
        },
        sensors: Sensors {
            q_min: limits.q_min.map(|q| q - 0.05),
            q_max: limits.q_max.map(|q| q + 0.05),
            qd_max: limits.qd_max.map(|qd| 2.0 * qd),
            force_range: 100.0,
            moment_range: 10.0,
            convergence_filter: 0.0,
        },
        q0,
        // Libfranka's torque-rate limit: no mode switch steps the torque.
        real_loop: LoopConfig {
            delay_periods: 0,
            torque_rate_limit: 1000.0,
            observer_gain: 0.0,
            estimate_gain: 1.0,
            desired_force_feedforward: false,
        },
    };

    // 1. Once: the controller on the robot's generated functions (it checks the configuration).
    let mut controller = Controller::new(&config, Puma560)?;
    // The plant stands in for the arm: its drives take τ, its encoders and force sensor give the rest.
    let mut plant = Plant::new(
        GeneratedArm::new(),
        SVector::from(q0),
        SVector::zeros(),
        PlantConfig {
            substeps: 1,
            surface: Some(surface),
            contact_damping: 0.0,
            contact_friction: 0.0,
        },
    )?;
    let dt = 1.0 / RATE_HZ;
    let mut wrench = plant.measured_wrench();
    let mut mode = None;
    while plant.t() < 40.0 {
        // 2. Every period: the measurement in, the torques out.
        let m = Measurement {
            t: plant.t(),
            q: *plant.q(),
            qd: *plant.qd(),
            wrench,
        };
        let tau = controller.step(&m);
        let status = controller.status();
        if mode != Some(status.mode) {
            println!("t = {:6.3} s: {}", m.t, status.mode.name());
            mode = Some(status.mode);
        }
        wrench = plant.step(&tau.0, dt)?;
        // 3. Until the task is done: B converged and the reference run through, with 1 s to settle.
        if controller.done(m.t, 1.0) {
            break;
        }
    }
    let status = controller.status();
    let normal = surface
        .normal_at(&status.position)
        .ok_or("the end effector is at the surface's centre")?;
    let normal_force = -normal.dot(&wrench.fixed_rows::<3>(0));
    println!(
        "done at t = {:.3} s in mode {}: normal force {normal_force:.3} N (F^d = {force} N), {:.2} mm from \
         the reference",
        plant.t(),
        status.mode.name(),
        1e3 * (status.position - status.reference).norm()
    );
    if !controller.done(plant.t(), 1.0) || status.mode == LoggedMode::Fault {
        return Err("the task did not complete".into());
    }
    Ok(())
}
