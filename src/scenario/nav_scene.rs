//! `[navigation]`, and the navigation functions' scene of the whole file with its parameter vector (the
//! generated code's input, within the capacities it was generated for).

use super::file::{NavigationSection, ScalesSection, per_mode};
use super::geometry::{Geometry, shape};
use super::targets::Targets;
use super::{ScenarioError, Tracking, invalid};
use crate::navigation::params::NavParams;
use crate::navigation::{
    Ball, FactorScales, JointTerm, KAPPA_MIN, KAPPA_MIN_REASON, NavScene, PerMode,
};
use crate::robot::model::NQ;
use crate::surface::BeltZone;
use crate::validate::{at_least, non_negative, positive};

/// The checked `[navigation]`.
pub(super) struct NavigationValues {
    /// κ per mode.
    kappa: PerMode<f64>,
    /// K per mode.
    gain: PerMode<f64>,
    /// The factor families' scales.
    scales: FactorScales,
    /// w_R.
    weight_orientation: f64,
    /// w_h.
    weight_normal: f64,
    /// ε of the tracking field.
    pub epsilon: f64,
    /// The joint term's weights (its target q* is set with the branch).
    joint: JointTerm,
    /// How much larger than its ball each bad region is to the navigation functions, m.
    bad_region_margin: f64,
}

impl NavigationValues {
    /// `[navigation]`: κ ≥ [`KAPPA_MIN`], gains, scales, weights and ε > 0, joint weights ≥ 0.
    pub(super) fn read(n: &NavigationSection) -> Result<NavigationValues, ScenarioError> {
        let kappa = per_mode("navigation.kappa", n.kappa, |field, k| {
            at_least(field, k, KAPPA_MIN, KAPPA_MIN_REASON)
        })?;
        let gain = per_mode("navigation.gain", n.gain, positive)?;
        let scales = scales(&n.scales)?;
        let weight_orientation = positive("navigation.weight_orientation", n.weight_orientation)?;
        let weight_normal = positive("navigation.weight_normal", n.weight_normal)?;
        let epsilon = positive("navigation.epsilon", n.epsilon)?;
        let joint = JointTerm {
            target: [0.0; NQ],
            approach: joint_weights(
                "navigation.joint_weight.approach",
                n.joint_weight.as_ref().map(|j| &j.approach),
            )?,
            surface: joint_weights(
                "navigation.joint_weight.surface",
                n.joint_weight.as_ref().map(|j| &j.surface),
            )?,
        };
        let bad_region_margin = non_negative(
            "navigation.bad_region_margin_m",
            n.bad_region_margin_m.unwrap_or(0.0),
        )?;
        Ok(NavigationValues {
            bad_region_margin,
            kappa,
            gain,
            scales,
            weight_orientation,
            weight_normal,
            epsilon,
            joint,
        })
    }
}

/// `navigation.scales`: each > 0.
fn scales(sc: &ScalesSection) -> Result<FactorScales, ScenarioError> {
    Ok(FactorScales {
        obstacle: positive("navigation.scales.obstacle", sc.obstacle)?,
        surface: positive("navigation.scales.surface", sc.surface)?,
        bad_region: positive("navigation.scales.bad_region", sc.bad_region)?,
        joint_limit: positive("navigation.scales.joint_limit", sc.joint_limit)?,
        wrist: positive("navigation.scales.wrist", sc.wrist)?,
        elbow: positive("navigation.scales.elbow", sc.elbow)?,
        shoulder: positive("navigation.scales.shoulder", sc.shoulder)?,
    })
}

/// One mode's `navigation.joint_weight`: one weight ≥ 0 per joint (absent: zeros, the paper's γ).
fn joint_weights(field: &str, w: Option<&Vec<f64>>) -> Result<[f64; NQ], ScenarioError> {
    let Some(w) = w else {
        return Ok([0.0; NQ]);
    };
    if w.len() != NQ {
        return Err(invalid(
            field,
            format!("expected {NQ} weights, one per joint, got {}", w.len()),
        ));
    }
    let mut out = [0.0; NQ];
    for (i, x) in w.iter().enumerate() {
        out[i] = non_negative(&format!("{field}[{i}]"), *x)?;
    }
    Ok(out)
}

/// The navigation functions' scene of the file (base frame) and its parameter vector: each bad region's
/// ball grown by `navigation.bad_region_margin_m`, so that the end effector the factor stops at the grown
/// ball keeps that margin from the true one, which the collision monitor judges. p_d2 must lie outside
/// the grown balls. The scene must pass
/// [`NavScene::validate`], and fit the generated code's capacities for obstacles and bad regions.
pub(super) fn scene(
    values: &NavigationValues,
    geometry: &Geometry,
    belt: &BeltZone,
    targets: &Targets,
    tracking: Option<&Tracking>,
) -> Result<(NavScene, NavParams), ScenarioError> {
    let scene = NavScene {
        surface: shape(&geometry.surface),
        delta: belt.delta(),
        eps_perp: belt.eps_perp(),
        workspace_center: targets.workspace_center,
        workspace_radius: targets.workspace_radius,
        obstacles: geometry.obstacles.iter().map(shape).collect(),
        bad_regions: geometry
            .bad_regions
            .iter()
            .map(|b| Ball {
                center: b.centre,
                radius: b.radius + values.bad_region_margin,
            })
            .collect(),
        scales: values.scales,
        target_approach_position: targets.approach.position,
        target_approach_rotation: targets.approach.rotation,
        target_surface_position: targets.surface.position,
        target_surface_rotation: targets.surface.rotation,
        tracking_rotation: tracking.map_or(targets.surface.rotation, |tr| tr.rotation),
        weight_orientation: values.weight_orientation,
        weight_normal: values.weight_normal,
        kappa: values.kappa,
        gain: values.gain,
        epsilon_tracking: values.epsilon,
        joint: values.joint,
    };
    if let Some((k, ball)) = scene
        .bad_regions
        .iter()
        .enumerate()
        .find(|(_, b)| (targets.surface.position - b.center).norm() <= b.radius)
    {
        return Err(invalid(
            "navigation.bad_region_margin_m",
            format!(
                "p_d2 is within the margin of bad region {k}: {:.4} m from its centre, radius {} m with the margin",
                (targets.surface.position - ball.center).norm(),
                ball.radius
            ),
        ));
    }
    scene
        .validate()
        .map_err(|error| invalid("navigation", error.to_string()))?;
    let params = NavParams::from_scene(&scene).map_err(|error| {
        invalid(
            if error.what == "obstacles" {
                "obstacles"
            } else {
                "bad_regions"
            },
            error.to_string(),
        )
    })?;
    Ok((scene, params))
}
