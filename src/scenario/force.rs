//! The force F^d over time, the force loop's gain, and the belt of §IV-A that the force makes on the
//! surface.

use super::file::{BeltSection, ForceSection};
use super::{ScenarioError, invalid};
use crate::control::ForceProfile;
use crate::navigation::PerMode;
use crate::surface::{BeltZone, Ellipsoid, SurfaceError};
use crate::validate::{non_negative, positive};

/// The checked `[force]` and `[belt]`.
pub(super) struct ForceAndBelt {
    /// F^d over time.
    pub force: ForceProfile,
    /// k_F per mode (mode Φ never adapts ε⊥).
    pub feedback_gain: PerMode<f64>,
    /// The belt at the force of mode B, F^d = `force.desired`.
    pub belt: BeltZone,
}

impl ForceAndBelt {
    /// `[force]` and `[belt]` on `surface` (stiffness K_e).
    pub(super) fn read(
        force: &ForceSection,
        belt: &BeltSection,
        surface: &Ellipsoid,
    ) -> Result<ForceAndBelt, ScenarioError> {
        let desired = non_negative("force.desired", force.desired)?;
        let points = profile_points(&force.profile)?;
        let profile = if points.is_empty() {
            ForceProfile::constant(desired)
        } else {
            ForceProfile::piecewise(desired, &points)
                .map_err(|e| invalid("force.profile", e.to_string()))?
        };
        let feedback_gain = match &force.feedback_gain {
            None => PerMode::all(0.0),
            Some(g) => PerMode {
                approach: 0.0,
                surface: non_negative("force.feedback_gain.surface", g.surface)?,
                tracking: non_negative("force.feedback_gain.tracking", g.tracking)?,
            },
        };
        let belt = belt_zone(belt, surface, desired, &points, &profile)?;
        Ok(ForceAndBelt {
            force: profile,
            feedback_gain,
            belt,
        })
    }
}

/// `force.profile`'s (t, F) points: times finite, ≥ 0 and strictly increasing, forces ≥ 0.
fn profile_points(profile: &[[f64; 2]]) -> Result<Vec<(f64, f64)>, ScenarioError> {
    let mut last_time = -1.0;
    let mut points = Vec::with_capacity(profile.len());
    for (k, &[t, f]) in profile.iter().enumerate() {
        let field = format!("force.profile[{k}]");
        if !(t.is_finite() && t >= 0.0 && t > last_time) {
            return Err(invalid(
                &field,
                format!("times must be finite, >= 0 s and strictly increasing, got {t}"),
            ));
        }
        points.push((t, non_negative(&field, f)?));
        last_time = t;
    }
    Ok(points)
}

/// The belt of `[belt]` at F^d = `desired`. §IV-A: 0 ≤ ε⊥ < δ for every force the run asks for (ε⊥ =
/// F/K_e, `desired` and each of the profile's `points`), 0 < 2δ < ρ_m, and the deepest ε⊥ of `profile`
/// must make a valid belt too (ε⊥ < δ, ε_E ≤ 1 − ε⊥/δ, accurate h).
fn belt_zone(
    section: &BeltSection,
    surface: &Ellipsoid,
    desired: f64,
    points: &[(f64, f64)],
    profile: &ForceProfile,
) -> Result<BeltZone, ScenarioError> {
    let stiffness = surface.stiffness();
    let delta = positive("belt.delta", section.delta)?;
    let eps_e = positive("belt.eps_e", section.eps_e)?;
    let forces = std::iter::once(("force.desired".to_owned(), desired)).chain(
        points
            .iter()
            .enumerate()
            .map(|(k, &(_, f))| (format!("force.profile[{k}]"), f)),
    );
    for (field, f) in forces {
        let eps_perp = f / stiffness;
        if eps_perp >= delta {
            return Err(invalid(
                &field,
                format!(
                    "0 <= eps_perp < delta violated (§IV-A): eps_perp = F/K_e = {f} N / {stiffness} N/m = \
                     {eps_perp:.4} m, not below belt.delta = {delta} m"
                ),
            ));
        }
    }
    let rho_m = surface.rho_m();
    if 2.0 * delta >= rho_m {
        return Err(invalid(
            "belt.delta",
            format!(
                "0 < 2*delta < rho_m violated (§IV-A): 2*delta = {} m, rho_m = {rho_m:.4} m (the smallest \
                 principal radius of curvature of surface.semi_axes, a_min^2/a_max)",
                2.0 * delta
            ),
        ));
    }
    BeltZone::new(surface, delta, profile.max() / stiffness, eps_e).map_err(belt_error)?;
    BeltZone::new(surface, delta, desired / stiffness, eps_e).map_err(belt_error)
}

/// The TOML field a belt error is about.
fn belt_error(error: SurfaceError) -> ScenarioError {
    let field = match error {
        SurfaceError::EpsPerp { .. } | SurfaceError::Force(_) => "force",
        SurfaceError::EpsE { .. } => "belt.eps_e",
        _ => "belt.delta",
    };
    invalid(field, error.to_string())
}
