//! The bridge between a [`NavScene`] and the runtime parameter vector of the generated navigation
//! functions (docs/navigation.md, "Parameter vector").
//!
//! The vector's role and the choices behind it: docs/design.md, "The parameter vector".
//! Every number is placed through the named ranges of [`crate::robot::generated::layout`], which the
//! renderer makes from the model script's layout: nothing here knows an offset, so a layout change in
//! `codegen/model/params.py` is a compile error or a test failure, never a silent misreading.

use core::ops::Range;

use crate::robot::generated::layout;
use nalgebra::{Matrix3, Vector3};

use super::scene::{Ball, EllipsoidShape, FactorScales, NavScene, PerMode};

/// Length of the parameter vector.
pub const NP: usize = layout::LEN;

/// A scene that does not fit the generated functions' capacities.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "the scene has {found} {what}, but the generated functions have {capacity} slots: raise \
     `codegen.{key}` in the robot file and run `make codegen`"
)]
pub struct CapacityError {
    /// What overflowed (`obstacles`, `bad regions`).
    pub what: &'static str,
    /// The robot file's key that sets the capacity.
    pub key: &'static str,
    /// How many the scene has.
    pub found: usize,
    /// How many slots the generated code has.
    pub capacity: usize,
}

/// The parameter vector of a scene: what the generated `nav_*` functions take as `params`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavParams(pub [f64; NP]);

impl NavParams {
    /// Fills the vector from `scene`; unused obstacle and bad-region slots are masked (`active` = 0, so that
    /// their factor is exactly 1) and hold a harmless unit shape.
    pub fn from_scene(scene: &NavScene) -> Result<NavParams, CapacityError> {
        check_capacity(
            "obstacles",
            "obstacle_capacity",
            scene.obstacles.len(),
            layout::obstacle::SLOTS,
        )?;
        check_capacity(
            "bad regions",
            "bad_region_capacity",
            scene.bad_regions.len(),
            layout::bad_region::SLOTS,
        )?;
        let mut p = [0.0; NP];
        put_geometry(&mut p, scene);
        put_obstacles(&mut p, scene);
        put_bad_regions(&mut p, scene);
        put_weights(&mut p, scene);
        put_targets(&mut p, scene);
        Ok(NavParams(p))
    }

    /// The scene a vector describes: the inverse of [`NavParams::from_scene`] on the active slots. It lets
    /// the hand-written functions be evaluated at the golden vectors CasADi computed, whose inputs are
    /// raw vectors.
    pub fn to_scene(&self) -> NavScene {
        let p = &self.0;
        let v3 = |r: Range<usize>| Vector3::from_column_slice(&p[r]);
        let m3 = |r: Range<usize>| Matrix3::from_column_slice(&p[r]);
        let one = |r: Range<usize>| p[r.start];
        let obstacles = (0..layout::obstacle::SLOTS)
            .map(|k| {
                move |field: Range<usize>| {
                    record(layout::obstacle::OFFSET, layout::obstacle::STRIDE, k, field)
                }
            })
            .filter(|slot| p[slot(layout::obstacle::ACTIVE).start] != 0.0)
            .map(|slot| EllipsoidShape {
                center: v3(slot(layout::obstacle::CENTER)),
                axes: v3(slot(layout::obstacle::AXES)),
                rotation: m3(slot(layout::obstacle::ROTATION)),
            })
            .collect();
        let bad_regions = (0..layout::bad_region::SLOTS)
            .map(|k| {
                move |field: Range<usize>| {
                    record(
                        layout::bad_region::OFFSET,
                        layout::bad_region::STRIDE,
                        k,
                        field,
                    )
                }
            })
            .filter(|slot| p[slot(layout::bad_region::ACTIVE).start] != 0.0)
            .map(|slot| Ball {
                center: v3(slot(layout::bad_region::CENTER)),
                radius: one(slot(layout::bad_region::RADIUS)),
            })
            .collect();
        NavScene {
            surface: EllipsoidShape {
                center: v3(layout::SURFACE_CENTER),
                axes: v3(layout::SURFACE_AXES),
                rotation: m3(layout::SURFACE_ROTATION),
            },
            delta: one(layout::DELTA),
            eps_perp: one(layout::EPS_PERP),
            workspace_center: v3(layout::WORKSPACE_CENTER),
            workspace_radius: one(layout::WORKSPACE_RADIUS),
            obstacles,
            bad_regions,
            scales: FactorScales {
                obstacle: one(layout::SCALE_OBSTACLE),
                surface: one(layout::SCALE_SURFACE),
                bad_region: one(layout::SCALE_BAD_REGION),
                joint_limit: one(layout::SCALE_JOINT_LIMIT),
                wrist: one(layout::SCALE_WRIST),
                elbow: one(layout::SCALE_ELBOW),
                shoulder: one(layout::SCALE_SHOULDER),
            },
            target_approach_position: v3(layout::TARGET_APPROACH_POSITION),
            target_approach_rotation: m3(layout::TARGET_APPROACH_ROTATION),
            target_surface_position: v3(layout::TARGET_SURFACE_POSITION),
            target_surface_rotation: m3(layout::TARGET_SURFACE_ROTATION),
            tracking_rotation: m3(layout::TRACKING_ROTATION),
            weight_orientation: one(layout::WEIGHT_ORIENTATION),
            weight_normal: one(layout::WEIGHT_NORMAL),
            kappa: PerMode {
                approach: one(layout::KAPPA_APPROACH),
                surface: one(layout::KAPPA_SURFACE),
                tracking: one(layout::KAPPA_TRACKING),
            },
            gain: PerMode {
                approach: one(layout::GAIN_APPROACH),
                surface: one(layout::GAIN_SURFACE),
                tracking: one(layout::GAIN_TRACKING),
            },
            epsilon_tracking: one(layout::EPSILON_TRACKING),
            joint: super::scene::JointTerm {
                target: p[layout::JOINT_TARGET].try_into().expect("n joint angles"),
                approach: p[layout::WEIGHT_JOINT_APPROACH]
                    .try_into()
                    .expect("n weights"),
                surface: p[layout::WEIGHT_JOINT_SURFACE]
                    .try_into()
                    .expect("n weights"),
            },
        }
    }
}

/// The surface, the belt (δ, ε⊥) and the workspace sphere.
fn put_geometry(p: &mut [f64; NP], scene: &NavScene) {
    put(p, layout::SURFACE_CENTER, scene.surface.center.as_slice());
    put(p, layout::SURFACE_AXES, scene.surface.axes.as_slice());
    put(
        p,
        layout::SURFACE_ROTATION,
        scene.surface.rotation.as_slice(),
    );
    put(p, layout::DELTA, &[scene.delta]);
    put(p, layout::EPS_PERP, &[scene.eps_perp]);
    put(
        p,
        layout::WORKSPACE_CENTER,
        scene.workspace_center.as_slice(),
    );
    put(p, layout::WORKSPACE_RADIUS, &[scene.workspace_radius]);
}

/// The obstacle slots: the scene's obstacles, then masked unit shapes.
fn put_obstacles(p: &mut [f64; NP], scene: &NavScene) {
    let unit = EllipsoidShape {
        center: Vector3::zeros(),
        axes: Vector3::repeat(1.0),
        rotation: Matrix3::identity(),
    };
    for k in 0..layout::obstacle::SLOTS {
        let (shape, active) = scene.obstacles.get(k).map_or((&unit, 0.0), |o| (o, 1.0));
        let slot = |field: Range<usize>| {
            record(layout::obstacle::OFFSET, layout::obstacle::STRIDE, k, field)
        };
        put(p, slot(layout::obstacle::CENTER), shape.center.as_slice());
        put(p, slot(layout::obstacle::AXES), shape.axes.as_slice());
        put(
            p,
            slot(layout::obstacle::ROTATION),
            shape.rotation.as_slice(),
        );
        put(p, slot(layout::obstacle::ACTIVE), &[active]);
    }
}

/// The bad-region slots: the scene's balls, then masked unit balls.
fn put_bad_regions(p: &mut [f64; NP], scene: &NavScene) {
    let unit_ball = Ball {
        center: Vector3::zeros(),
        radius: 1.0,
    };
    for k in 0..layout::bad_region::SLOTS {
        let (ball, active) = scene
            .bad_regions
            .get(k)
            .map_or((&unit_ball, 0.0), |b| (b, 1.0));
        let slot = |field: Range<usize>| {
            record(
                layout::bad_region::OFFSET,
                layout::bad_region::STRIDE,
                k,
                field,
            )
        };
        put(p, slot(layout::bad_region::CENTER), ball.center.as_slice());
        put(p, slot(layout::bad_region::RADIUS), &[ball.radius]);
        put(p, slot(layout::bad_region::ACTIVE), &[active]);
    }
}

/// The factor scales, the weights of γ, κ, the field gains and ε.
fn put_weights(p: &mut [f64; NP], scene: &NavScene) {
    let s = &scene.scales;
    for (range, value) in [
        (layout::SCALE_OBSTACLE, s.obstacle),
        (layout::SCALE_SURFACE, s.surface),
        (layout::SCALE_BAD_REGION, s.bad_region),
        (layout::SCALE_JOINT_LIMIT, s.joint_limit),
        (layout::SCALE_WRIST, s.wrist),
        (layout::SCALE_ELBOW, s.elbow),
        (layout::SCALE_SHOULDER, s.shoulder),
        (layout::WEIGHT_ORIENTATION, scene.weight_orientation),
        (layout::WEIGHT_NORMAL, scene.weight_normal),
        (layout::KAPPA_APPROACH, scene.kappa.approach),
        (layout::KAPPA_SURFACE, scene.kappa.surface),
        (layout::KAPPA_TRACKING, scene.kappa.tracking),
        (layout::GAIN_APPROACH, scene.gain.approach),
        (layout::GAIN_SURFACE, scene.gain.surface),
        (layout::GAIN_TRACKING, scene.gain.tracking),
        (layout::EPSILON_TRACKING, scene.epsilon_tracking),
    ] {
        put(p, range, &[value]);
    }
}

/// The targets of φ (p_d1, R_d1, p_d2, R_d2, R_tr) and the joint term.
fn put_targets(p: &mut [f64; NP], scene: &NavScene) {
    put(
        p,
        layout::TARGET_APPROACH_POSITION,
        scene.target_approach_position.as_slice(),
    );
    put(
        p,
        layout::TARGET_APPROACH_ROTATION,
        scene.target_approach_rotation.as_slice(),
    );
    put(
        p,
        layout::TARGET_SURFACE_POSITION,
        scene.target_surface_position.as_slice(),
    );
    put(
        p,
        layout::TARGET_SURFACE_ROTATION,
        scene.target_surface_rotation.as_slice(),
    );
    put(
        p,
        layout::TRACKING_ROTATION,
        scene.tracking_rotation.as_slice(),
    );
    put(p, layout::JOINT_TARGET, &scene.joint.target);
    put(p, layout::WEIGHT_JOINT_APPROACH, &scene.joint.approach);
    put(p, layout::WEIGHT_JOINT_SURFACE, &scene.joint.surface);
}

fn check_capacity(
    what: &'static str,
    key: &'static str,
    found: usize,
    capacity: usize,
) -> Result<(), CapacityError> {
    if found > capacity {
        return Err(CapacityError {
            what,
            key,
            found,
            capacity,
        });
    }
    Ok(())
}

/// Range of field `field` of record `k` of a slotted block.
fn record(offset: usize, stride: usize, k: usize, field: Range<usize>) -> Range<usize> {
    let start = offset + k * stride;
    start + field.start..start + field.end
}

fn put(p: &mut [f64; NP], range: Range<usize>, values: &[f64]) {
    p[range].copy_from_slice(values);
}
