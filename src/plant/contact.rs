//! The contact of §IV-A: the surface g is a spring of stiffness K_e that pushes the end effector back along
//! the outward normal N with force K_e·π, π the penetration of g.
//!
//! The plant is the truth, so π and N must be exact, not the controllers' fixed five Newton steps
//! ([`Ellipsoid::signed_distance`], accurate in the belt only): [`penetration`] takes them from
//! [`exact_distance`](crate::surface::exact_distance), the same foot-point equation solved to convergence
//! (about 60 ns). Outside points cost one evaluation of the implicit function: no force.

use nalgebra::{SVector, Vector3};

use crate::surface::{Ellipsoid, SurfaceDistance, exact_distance_local};

/// How far the end effector is inside the surface, and the outward unit normal at its foot point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Penetration {
    /// π = −d ≥ 0, d the exact signed distance of the point to g (positive outside), m.
    pub depth: f64,
    /// Outward unit normal N of g at the foot point (base frame).
    pub normal: Vector3<f64>,
}

/// The exact penetration of `p` (base frame, m) into `surface`: `None` when p is outside or on it.
pub fn penetration(surface: &Ellipsoid, p: &Vector3<f64>) -> Option<Penetration> {
    let x = surface.to_local(p);
    let implicit = x.component_div(&surface.semi_axes()).norm_squared() - 1.0;
    // NaN (a non-finite p) is no contact; the plant refuses non-finite states anyway.
    if implicit >= 0.0 || implicit.is_nan() {
        return None;
    }
    let SurfaceDistance {
        signed_distance,
        normal,
    } = exact_distance_local(surface, &x, implicit);
    // Inside, d ≤ 0; a point within rounding of the surface may come out as +1e-20: no negative depth.
    Some(Penetration {
        depth: (-signed_distance).max(0.0),
        normal,
    })
}

/// The contact state at one instant: penetration, normal, the normal force the surface exerts and its
/// friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState {
    /// π ≥ 0, m (0 out of contact).
    pub penetration: f64,
    /// Outward unit normal N at the foot point; zero out of contact.
    pub normal: Vector3<f64>,
    /// f_n ≥ 0, N: the surface pushes the end effector with f_n·N.
    pub normal_force: f64,
    /// The friction force the surface exerts on the end effector, tangent to it, N (zero without friction).
    pub friction: Vector3<f64>,
}

impl ContactState {
    /// No contact.
    pub const NONE: ContactState = ContactState {
        penetration: 0.0,
        normal: Vector3::new(0.0, 0.0, 0.0),
        normal_force: 0.0,
        friction: Vector3::new(0.0, 0.0, 0.0),
    };

    /// Whether the end effector is inside the surface.
    pub fn in_contact(&self) -> bool {
        self.penetration > 0.0
    }

    /// The force the end effector exerts on the surface, −(f_n·N + f_t) (N, base frame): the force part of
    /// eq. (1)'s wrench F.
    pub fn force(&self) -> Vector3<f64> {
        -(self.normal_force * self.normal + self.friction)
    }

    /// The wrench F = [−(f_n·N + f_t); 0] of eq. (1), what a force sensor at the end effector reads: the
    /// force the end effector exerts on the environment, and no moment (the contact acts at a point).
    pub fn wrench(&self) -> SVector<f64, 6> {
        let f = self.force();
        SVector::<f64, 6>::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
    }
}

/// The speed along the surface below which Coulomb friction is smoothed, m/s: f_t = −μ f_n v_t /
/// √(‖v_t‖² + v_s²) is μ f_n within 0.5 % above 10 v_s and vanishes at rest, so the plant's right-hand side
/// stays continuous for RK4. 1 mm/s is a tenth of the paper's slowest tracking speeds.
pub const FRICTION_SMOOTHING_SPEED: f64 = 1e-3;

/// The surface as the paper's spring (§IV-A), K_e from [`Ellipsoid::stiffness`], with an optional viscous
/// term for a lossy contact and optional Coulomb friction along the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModel {
    surface: Ellipsoid,
    damping: f64,
    friction: f64,
}

impl ContactModel {
    /// The spring of `surface`, plus `damping` (N·s/m, ≥ 0; 0 is the paper's pure spring) and the friction
    /// coefficient `friction` (≥ 0). The damping force is −damping·(N·ṗ) along N, and the total normal force
    /// is clamped at 0 (the surface pushes, never pulls); friction opposes the velocity along the surface,
    /// smoothed below [`FRICTION_SMOOTHING_SPEED`]. Callers validate both ([`super::PlantConfig`] does).
    pub(crate) fn new(surface: Ellipsoid, damping: f64, friction: f64) -> Self {
        ContactModel {
            surface,
            damping,
            friction,
        }
    }

    /// The surface.
    pub fn surface(&self) -> &Ellipsoid {
        &self.surface
    }

    /// Viscous damping, N·s/m.
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// The Coulomb friction coefficient μ.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// Whether the contact force depends on the end effector's velocity (damping or friction).
    pub fn needs_velocity(&self) -> bool {
        self.damping > 0.0 || self.friction > 0.0
    }

    /// The contact at end-effector position `p` (m) and velocity `v` (m/s), base frame: f_n = K_e·π for the
    /// pure spring; with damping, f_n = max(0, K_e·π − c·N·v), since the penetration rate is π̇ = −N·v; with
    /// friction, f_t = −μ f_n v_t/√(‖v_t‖² + v_s²), v_t = v − (N·v)N.
    pub fn evaluate(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> ContactState {
        match penetration(&self.surface, p) {
            None => ContactState::NONE,
            Some(Penetration { depth, normal }) => {
                let spring = self.surface.stiffness() * depth;
                let normal_force = if self.damping > 0.0 {
                    (spring - self.damping * normal.dot(v)).max(0.0)
                } else {
                    spring
                };
                let friction = if self.friction > 0.0 {
                    let tangential = v - normal * normal.dot(v);
                    let speed = (tangential.norm_squared()
                        + FRICTION_SMOOTHING_SPEED * FRICTION_SMOOTHING_SPEED)
                        .sqrt();
                    tangential * (-self.friction * normal_force / speed)
                } else {
                    Vector3::zeros()
                };
                ContactState {
                    penetration: depth,
                    normal,
                    normal_force,
                    friction,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_opposes_sliding_within_the_coulomb_bound_and_vanishes_at_rest() {
        let surface = Ellipsoid::new(
            Vector3::zeros(),
            Vector3::new(0.5, 0.3, 0.2),
            Vector3::zeros(),
            1e4,
        )
        .unwrap();
        let model = ContactModel::new(surface, 0.0, 0.3);
        // 1 mm inside the top of the ellipsoid, where N = +z.
        let p = Vector3::new(0.0, 0.0, 0.199);
        for v in [
            Vector3::new(0.05, 0.0, -0.01),
            Vector3::new(0.0, -1e-4, 0.0),
            Vector3::new(0.02, 0.03, 0.0),
        ] {
            let c = model.evaluate(&p, &v);
            assert!((c.normal_force - 10.0).abs() < 1e-9, "{}", c.normal_force);
            assert!(c.friction.dot(&c.normal).abs() < 1e-12);
            assert!(c.friction.dot(&v) < 0.0);
            assert!(c.friction.norm() <= 0.3 * c.normal_force);
            // Far above the smoothing speed, Coulomb's μ f_n.
            let sliding = (v - c.normal * c.normal.dot(&v)).norm();
            if sliding > 10.0 * FRICTION_SMOOTHING_SPEED {
                assert!(c.friction.norm() > 0.995 * 0.3 * c.normal_force);
            }
            // The sensor reads the reaction: −(f_n N + f_t).
            assert_eq!(c.force(), -(c.normal * c.normal_force + c.friction));
        }
        assert_eq!(
            model.evaluate(&p, &Vector3::zeros()).friction,
            Vector3::zeros()
        );
        let frictionless = ContactModel::new(surface, 0.0, 0.0);
        assert_eq!(
            frictionless
                .evaluate(&p, &Vector3::new(0.05, 0.0, 0.0))
                .friction,
            Vector3::zeros()
        );
    }
}
