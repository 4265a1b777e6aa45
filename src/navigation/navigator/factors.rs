//! The factors of β: each family's product b(u, s) = tanh(u/s) over the robot's parts and the scene's objects,
//! β₀ and β⊥, and, for tests and monitoring, the factors, their arguments u and the singularity measures at a
//! configuration (docs/navigation.md, "Proximity factors").

use nalgebra::SVector;

use super::{Factors, NQ, Navigator, ProximityArgument, SingularityMeasures};
use crate::autodiff::scalar::{Scalar, Vec3, norm2, sub_const, tanh};
use crate::navigation::pairs::{Pair, Part, Target};
use crate::robot::chain::Poses;

/// The product of each factor family.
#[derive(Debug, Clone, Copy)]
pub(super) struct FactorProducts<T> {
    pub(super) obstacles: T,
    pub(super) surface: T,
    pub(super) bad_regions: T,
    pub(super) singularities: T,
    pub(super) joint_limits: T,
}

impl<T: Scalar> FactorProducts<T> {
    /// β_O · β_s · β_J, the part of β every mode shares.
    pub(super) fn common(&self) -> T {
        self.obstacles * self.surface * self.bad_regions * self.singularities * self.joint_limits
    }
}

impl Navigator {
    /// Every factor family's product, β₀, β⊥ and h at q, for tests and monitoring.
    pub fn factors(&self, q: &SVector<f64, NQ>) -> Factors {
        let q: [f64; NQ] = (*q).into();
        let poses = self.arm.poses(&q);
        let products = self.factor_products(&poses, &q);
        let p = poses.end_effector.origin;
        let h = self.belt_h(&p);
        Factors {
            obstacles: products.obstacles,
            surface: products.surface,
            bad_regions: products.bad_regions,
            singularities: products.singularities,
            joint_limits: products.joint_limits,
            beta_0: self.beta_0(&p),
            beta_perp: self.beta_perp(h),
            h,
        }
    }

    /// The argument u of every ellipsoid and bad-region factor at q, each on its own (docs/navigation.md,
    /// "Proximity factors"), in the order of the factors: each robot sphere against every obstacle then the
    /// surface, then the end effector against every obstacle and every bad region. A family's product can
    /// be positive with two of its factors negative; a start must have every u > 0.
    pub fn proximity_arguments(&self, q: &SVector<f64, NQ>) -> Vec<ProximityArgument> {
        let poses = self.arm.poses(&<[f64; NQ]>::from(*q));
        let argument = |part, target, u| ProximityArgument {
            pair: Pair { part, target },
            u,
        };
        let mut arguments = Vec::new();
        for (index, (link, center)) in self.spheres.iter().enumerate() {
            let part = Part::Sphere { index, link: *link };
            let c = poses.frames[*link - 1].point(center);
            for (k, obstacle) in self.obstacles.iter().enumerate() {
                let u = obstacle.clearance(&c, obstacle.grown2[index]);
                arguments.push(argument(part, Target::Obstacle(k), u));
            }
            let m = &self.surface_metric;
            arguments.push(argument(
                part,
                Target::Surface,
                m.clearance(&c, m.grown2[index]),
            ));
        }
        let p = poses.end_effector.origin;
        for (k, obstacle) in self.obstacles.iter().enumerate() {
            let u = obstacle.clearance(&p, 1.0);
            arguments.push(argument(Part::EndEffector, Target::Obstacle(k), u));
        }
        for (k, region) in self.bad_regions.iter().enumerate() {
            let u = norm2(&sub_const(&p, &region.center)) * region.inverse_radius2 - 1.0;
            arguments.push(argument(Part::EndEffector, Target::BadRegion(k), u));
        }
        arguments
    }

    /// s_w², s̃_w, s_e and s_s at q (docs/singularities.md).
    pub fn singularity_measures(&self, q: &SVector<f64, NQ>) -> SingularityMeasures {
        let m = self
            .singularities
            .measures(&self.arm.poses(&<[f64; NQ]>::from(*q)));
        SingularityMeasures {
            wrist_squared: m.wrist_squared,
            wrist: m.wrist,
            elbow: m.elbow,
            shoulder: m.shoulder,
        }
    }

    /// The singularity cell of q: the signs of (s_s, s_e, s̃_w), `true` for positive (docs/singularities.md);
    /// no run of the controller leaves it, since the singularity factors vanish on its boundary.
    pub fn singularity_cell(&self, q: &SVector<f64, NQ>) -> [bool; 3] {
        let m = self.singularity_measures(q);
        [m.shoulder > 0.0, m.elbow > 0.0, m.wrist > 0.0]
    }

    /// β₀ = (r₀² − ‖p − p₀‖²)/r₀² (§III-C).
    pub(super) fn beta_0<T: Scalar>(&self, p: &Vec3<T>) -> T {
        -(norm2(&sub_const(p, &self.workspace_center)) * self.inverse_workspace_radius2) + 1.0
    }

    /// β⊥ = 1 − ((h − δ)/δ)² (§IV-B).
    pub(super) fn beta_perp<T: Scalar>(&self, h: T) -> T {
        let e = (h - self.delta) * self.inverse_delta;
        -(e * e) + 1.0
    }

    /// [s_w², s_e, s_s] (§III-B) of the robot's singularity table (docs/singularities.md).
    fn singular<T: Scalar>(&self, poses: &Poses<T, NQ>) -> [T; 3] {
        let m = self.singularities.measures(poses);
        [m.wrist_squared, m.elbow, m.shoulder]
    }

    /// The product of each factor family b(u, s) = tanh(u/s) (docs/navigation.md, "Proximity factors").
    pub(super) fn factor_products<T: Scalar>(
        &self,
        poses: &Poses<T, NQ>,
        q: &[T; NQ],
    ) -> FactorProducts<T> {
        let s = &self.inverse_scales;
        let factor = |u: T, inverse_scale: f64| tanh(u * inverse_scale);
        let mut obstacles = T::one();
        let mut surface = T::one();
        for (j, (link, center)) in self.spheres.iter().enumerate() {
            // The robot file's links are 1 … n (checked by `Robot::validate`).
            let c = poses.frames[*link - 1].point(center);
            for obstacle in &self.obstacles {
                obstacles *= factor(obstacle.clearance(&c, obstacle.grown2[j]), s.obstacle);
            }
            let m = &self.surface_metric;
            surface *= factor(m.clearance(&c, m.grown2[j]), s.surface);
        }
        // The end effector: a sphere of radius 0 for obstacles and bad regions, exempt from the surface.
        let p = poses.end_effector.origin;
        for obstacle in &self.obstacles {
            obstacles *= factor(obstacle.clearance(&p, 1.0), s.obstacle);
        }
        let mut bad_regions = T::one();
        for region in &self.bad_regions {
            let u = norm2(&sub_const(&p, &region.center)) * region.inverse_radius2 - 1.0;
            bad_regions *= factor(u, s.bad_region);
        }
        let [wrist, elbow, shoulder] = self.singular(poses);
        let singularities = factor(wrist, s.wrist)
            * factor(elbow * elbow, s.elbow)
            * factor(shoulder * shoulder, s.shoulder);
        let mut joint_limits = T::one();
        for (qi, [lo, hi]) in q.iter().zip(&self.joint_limits) {
            joint_limits *= factor((*qi - *lo) * (-*qi + *hi), s.joint_limit);
        }
        FactorProducts {
            obstacles,
            surface,
            bad_regions,
            singularities,
            joint_limits,
        }
    }
}
