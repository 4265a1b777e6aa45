//! Cross-checks of the surface geometry (paper §II, §IV-A, §IV-B): every test compares two independent
//! computations of the same quantity, on the paper's ellipsoid and on a rotated and translated one.
//!
//! Run with `--nocapture` to see the measured errors.

use approx::assert_relative_eq;
use nalgebra::{Matrix2, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_PI_2, PI};
use surfnav::surface::{
    BeltZone, CENTRE_REGULARISER, Ellipsoid, N_NEWTON, NEWTON_FLOOR, Region, SurfaceError,
};

/// The paper's surface (§VI).
fn paper() -> Ellipsoid {
    Ellipsoid::new(
        Vector3::zeros(),
        Vector3::new(0.5, 0.3, 0.2),
        Vector3::zeros(),
        1e3,
    )
    .unwrap()
}

/// The same ellipsoid, rotated and translated.
fn moved() -> Ellipsoid {
    Ellipsoid::new(
        Vector3::new(0.1, -0.2, 0.3),
        Vector3::new(0.5, 0.3, 0.2),
        Vector3::new(0.3, -0.5, 1.2),
        1e3,
    )
    .unwrap()
}

/// The paper's belt: F^d = 5 N at K_e = 10³ N/m (ε⊥ = 5 mm), with our δ = 0.02 m and ε_E = 0.5.
fn zone(surface: &Ellipsoid) -> BeltZone {
    BeltZone::from_force(surface, 0.02, 5.0, 0.5).unwrap()
}

/// `n` + 1 evenly spaced values from `lo` to `hi`, both included.
fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |k| lo + (hi - lo) * k as f64 / n as f64)
}

#[test]
fn normal_and_tangents_agree_with_the_implicit_form() {
    for e in [paper(), moved()] {
        let h = 1e-6;
        for s1 in linspace(-PI, PI, 72) {
            for s2 in linspace(-FRAC_PI_2, FRAC_PI_2, 36) {
                let g = e.point(s1, s2);
                assert!(e.implicit(&g).abs() < 4e-15, "F(g(s)) = {}", e.implicit(&g));
                let n = e.normal(s1, s2);
                assert_relative_eq!(n.norm(), 1.0, epsilon = 1e-15);
                // The normalised gradient x/a² of the implicit function, through `normal_at`.
                assert_relative_eq!(n, e.normal_at(&g).unwrap(), epsilon = 1e-14);
                // Outward: a small step along N leaves the ellipsoid.
                assert!(e.implicit(&(g + 1e-6 * n)) > 0.0);
                // The tangents against central differences of g.
                let [t1, t2] = e.tangents(s1, s2);
                let fd1 = (e.point(s1 + h, s2) - e.point(s1 - h, s2)) / (2.0 * h);
                let fd2 = (e.point(s1, s2 + h) - e.point(s1, s2 - h)) / (2.0 * h);
                assert_relative_eq!(t1, fd1, epsilon = 1e-9);
                assert_relative_eq!(t2, fd2, epsilon = 1e-9);
                assert!(n.dot(&t1).abs() < 1e-15 && n.dot(&t2).abs() < 1e-15);
                // The paper's N = g_s1 × g_s2/‖·‖: equal to ours off the poles (cos s₂ > 0), undefined on them.
                let cross = t1.cross(&t2);
                if s2.abs() < FRAC_PI_2 - 1e-9 {
                    assert_relative_eq!(cross.normalize(), n, epsilon = 1e-13);
                } else {
                    assert!(cross.norm() < 1e-16);
                    assert_relative_eq!(
                        n,
                        e.rotation() * Vector3::z() * s2.signum(),
                        epsilon = 1e-15
                    );
                }
                // Past the poles (cos s₂ < 0) the same points are reached again and the cross product is inward.
                let s2_far = PI - s2;
                if s2.abs() < FRAC_PI_2 - 1e-9 {
                    let [u1, u2] = e.tangents(s1 + PI, s2_far);
                    assert_relative_eq!(e.point(s1 + PI, s2_far), g, epsilon = 1e-15);
                    assert_relative_eq!(u1.cross(&u2).normalize(), -n, epsilon = 1e-13);
                    assert_relative_eq!(e.normal(s1 + PI, s2_far), n, epsilon = 1e-15);
                }
            }
        }
    }
}

#[test]
fn offset_points_have_exact_distance_lambda() {
    for e in [paper(), moved()] {
        let mut worst = 0.0_f64;
        for s1 in linspace(-PI, PI, 90) {
            for s2 in linspace(-FRAC_PI_2, FRAC_PI_2, 45) {
                // Inward only up to the smallest radius of curvature; outward without limit (convex).
                for lambda in linspace(-0.95 * e.rho_m(), 0.5, 20) {
                    let foot = e.foot_point(&e.offset_point(s1, s2, lambda));
                    worst = worst.max((foot.signed_distance - lambda).abs());
                    assert_relative_eq!(foot.point, e.point(s1, s2), epsilon = 1e-12);
                }
            }
        }
        println!("Eberly vs construction: largest |d − λ| = {worst:.2e} m");
        assert!(worst < 1e-14, "{worst}");
    }
}

/// The closest point from Eberly's bisection is on the surface, along the normal there, and as near as a
/// search over the parametrisation finds; the points include the symmetry planes and the centre, where the
/// closest point leaves the plane of the shortest axis.
#[test]
fn eberly_is_the_global_minimum() {
    let axes = [
        [0.5, 0.3, 0.2],
        [0.2, 0.5, 0.3],
        [0.3, 0.3, 0.2],
        [0.25, 0.25, 0.25],
    ];
    let cases = axes
        .map(|a| Ellipsoid::new(Vector3::zeros(), a.into(), Vector3::zeros(), 1e3).unwrap())
        .into_iter()
        .chain([moved()]);
    let mut rng = Pcg64::seed_from_u64(7);
    let mut worst = 0.0_f64;
    for e in cases {
        let a = e.semi_axes();
        let mut points: Vec<Vector3<f64>> = (0..60)
            .map(|_| Vector3::from_fn(|i, _| rng.random_range(-1.6..1.6) * a[i]))
            .collect();
        // Symmetry planes and axes, inside and outside: the zero-coordinate branches.
        for (u, v) in [
            (0.1, 0.05),
            (0.3, 0.0),
            (0.0, 0.1),
            (0.6, 0.2),
            (0.05, 0.0),
            (0.0, 0.0),
        ] {
            for local in [
                Vector3::new(u, v, 0.0),
                Vector3::new(u, 0.0, v),
                Vector3::new(0.0, u, v),
                Vector3::new(-u, 0.0, -v),
            ] {
                points.push(e.centre() + e.rotation() * local);
            }
        }
        for p in points {
            let foot = e.foot_point(&p);
            let on_surface = e.implicit(&foot.point);
            assert!(
                on_surface.abs() < 1e-14,
                "foot off the surface by {on_surface} at {p:?}"
            );
            let offset = p - foot.point;
            assert_relative_eq!(offset.norm(), foot.signed_distance.abs(), epsilon = 1e-15);
            if offset.norm() > 1e-9 {
                let n = e.normal_at(&foot.point).unwrap();
                assert!(
                    offset.normalize().cross(&n).norm() < 1e-10,
                    "not along the normal at {p:?}"
                );
                assert_eq!(
                    offset.dot(&n) > 0.0,
                    e.implicit(&p) > 0.0,
                    "wrong sign at {p:?}"
                );
            }
            let (exact, searched) = (foot.signed_distance.abs(), searched_distance(&e, &p));
            assert!(
                exact <= searched + 1e-15,
                "Eberly {exact} farther than g(s) at {searched} for {p:?}"
            );
            worst = worst.max(searched - exact);
        }
    }
    println!("search over g(s) vs Eberly: largest excess {worst:.2e} m");
    assert!(worst < 1e-12, "{worst}");
}

/// min over s of |p − g(s)|: the three best points of a 3° grid, each refined by sampling a grid of half the
/// spacing around the best point so far, 30 times.
fn searched_distance(e: &Ellipsoid, p: &Vector3<f64>) -> f64 {
    let (n1, n2) = (120, 60);
    let step = (2.0 * PI / n1 as f64, PI / n2 as f64);
    let mut coarse: Vec<(f64, (f64, f64))> = (0..n1)
        .flat_map(|i| (0..=n2).map(move |j| (i as f64 * step.0, j as f64 * step.1 - FRAC_PI_2)))
        .map(|s| ((p - e.point(s.0, s.1)).norm(), s))
        .collect();
    coarse.sort_by(|x, y| x.0.total_cmp(&y.0));
    let refine = |&(mut best, mut at): &(f64, (f64, f64))| {
        let mut h = step;
        for _ in 0..30 {
            h = (0.5 * h.0, 0.5 * h.1);
            let centre = at;
            for i in -4..=4 {
                for j in -4..=4 {
                    let s = (centre.0 + i as f64 * h.0, centre.1 + j as f64 * h.1);
                    let d = (p - e.point(s.0, s.1)).norm();
                    if d < best {
                        (best, at) = (d, s);
                    }
                }
            }
        }
        best
    };
    coarse[..3].iter().map(refine).fold(f64::INFINITY, f64::min)
}

/// Samples of the belt g(s) + λN(s), 21 levels λ ∈ [−(δ + ε⊥), δ − ε⊥]: a 2° grid over the whole surface, and
/// 0.25° grids over ±0.1 rad around both ends of the long axis, s = (0, 0) and (π, 0), where the curvature is
/// highest.
fn belt_samples(zone: &BeltZone) -> Vec<(f64, f64, f64)> {
    let (lo, hi) = (
        -(zone.delta() + zone.eps_perp()),
        zone.delta() - zone.eps_perp(),
    );
    let mut s: Vec<(f64, f64)> = Vec::new();
    for s1 in linspace(-PI, PI, 180) {
        s.extend(linspace(-FRAC_PI_2, FRAC_PI_2, 90).map(|s2| (s1, s2)));
    }
    for centre in [0.0, PI] {
        for s1 in linspace(centre - 0.1, centre + 0.1, 46) {
            s.extend(linspace(-0.1, 0.1, 46).map(|s2| (s1, s2)));
        }
    }
    s.into_iter()
        .flat_map(|(s1, s2)| linspace(lo, hi, 20).map(move |lambda| (s1, s2, lambda)))
        .collect()
}

#[test]
fn newton_h_matches_eberly_across_the_belt() {
    for (name, e) in [("paper", paper()), ("moved", moved())] {
        let zone = zone(&e);
        let (mut worst, mut worst_at) = (0.0_f64, (0.0, 0.0, 0.0));
        let mut worst_vs_lambda = 0.0_f64;
        for (s1, s2, lambda) in belt_samples(&zone) {
            let p = e.offset_point(s1, s2, lambda);
            let (newton, exact) = (zone.h(&e, &p), zone.h_exact(&e, &p));
            let error = (newton - exact).abs();
            if error > worst {
                (worst, worst_at) = (error, (s1, s2, lambda));
            }
            worst_vs_lambda =
                worst_vs_lambda.max((newton - (lambda + zone.delta() + zone.eps_perp())).abs());
        }
        let (s1, s2, lambda) = worst_at;
        println!(
            "{name}: largest |h_newton − h_eberly| = {worst:.2e} m = {:.2e}·δ at s = ({s1:.4}, {s2:.4}), λ = {lambda:.4} m \
             (vs construction: {:.2e}·δ); N_NEWTON = {N_NEWTON}",
            worst / zone.delta(),
            worst_vs_lambda / zone.delta(),
        );
        assert!(worst < 1e-9 * zone.delta() && worst_vs_lambda < 1e-9 * zone.delta());
        // The sampled check of `BeltZone::new` sees the same accuracy.
        assert!(zone.sampled_h_error(&e) < 1e-13 * zone.delta());
    }
}

/// The plain Newton iteration, written out again without the floor and with the unnormalised
/// d = t·sqrt(Σ xᵢ²/(t + aᵢ²)²): in the paper's belt it must give the same d, that is, the floor never binds
/// and the normalisation is 1 at the root. Also reports how far left the iterates go.
#[test]
fn safeguards_are_inactive_in_the_belt() {
    for e in [paper(), moved()] {
        let zone = zone(&e);
        let a = e.semi_axes();
        let a_min2 = a.min() * a.min();
        let mut lowest = 0.0_f64;
        for (s1, s2, lambda) in belt_samples(&zone).into_iter().step_by(7) {
            let p = e.offset_point(s1, s2, lambda);
            let x = e.to_local(&p);
            let mut t = 0.0_f64;
            for _ in 0..N_NEWTON {
                let f: f64 = (0..3)
                    .map(|i| (a[i] * x[i] / (t + a[i] * a[i])).powi(2))
                    .sum::<f64>()
                    - 1.0;
                let slope: f64 = (0..3)
                    .map(|i| -2.0 * (a[i] * x[i]).powi(2) / (t + a[i] * a[i]).powi(3))
                    .sum();
                t -= f / slope;
                lowest = lowest.min(t / a_min2);
            }
            let d = t
                * (0..3)
                    .map(|i| (x[i] / (t + a[i] * a[i])).powi(2))
                    .sum::<f64>()
                    .sqrt();
            // Equal to rounding (the two are written differently); a binding floor would show as a gross error.
            assert!(
                (d - e.signed_distance(&p)).abs() < 1e-15,
                "{d} vs {}",
                e.signed_distance(&p)
            );
        }
        println!(
            "lowest Newton iterate in the belt: t = {lowest:.3}·a_min² (floor: −{NEWTON_FLOOR}·a_min²)"
        );
        assert!(lowest > -NEWTON_FLOOR + 0.1);
    }
}

/// Off the belt the Newton h is not accurate (far outside it has not converged), but it must still put every
/// point in the right region: correct sign everywhere, and below or above the belt where the exact h is.
#[test]
fn newton_regions_match_exact_regions_everywhere() {
    let mut rng = Pcg64::seed_from_u64(11);
    for e in [paper(), moved()] {
        let zone = zone(&e);
        let cuts = [
            0.0,
            zone.delta(),
            zone.delta() + zone.eps_perp(),
            (2.0 - zone.eps_e()) * zone.delta(),
            2.0 * zone.delta(),
        ];
        let mut checked = 0;
        for k in 0..60_000 {
            let scale = [0.3, 0.7, 2.0, 50.0][k % 4];
            let local = Vector3::from_fn(|_, _| rng.random_range(-scale..scale));
            let p = e.centre() + e.rotation() * local;
            let (newton, exact) = (zone.h(&e, &p), zone.h_exact(&e, &p));
            assert!(newton.is_finite());
            if cuts.iter().all(|c| (exact - c).abs() > 1e-9 * zone.delta()) {
                assert_eq!(
                    zone.region(newton),
                    zone.region(exact),
                    "at {p:?}: h {newton} vs exact {exact}"
                );
                checked += 1;
            }
        }
        // The centre itself: deep inside, not NaN and not on the surface.
        assert_eq!(
            zone.region(zone.h(&e, &e.centre())),
            Some(Region::BelowBelt)
        );
        assert!(checked > 59_000);
    }
}

#[test]
fn rho_m_matches_principal_curvatures() {
    let cases = [
        ([0.5, 0.3, 0.2], [0.0; 3]),
        ([0.2, 0.5, 0.3], [0.3, -0.5, 1.2]),
        ([0.3, 0.2, 0.5], [0.0; 3]),
        ([0.4, 0.4, 0.1], [0.0; 3]),
        ([0.25, 0.25, 0.25], [0.0; 3]),
    ];
    for (a, rpy) in cases {
        let e = Ellipsoid::new(Vector3::new(0.1, 0.2, -0.3), a.into(), rpy.into(), 1e3).unwrap();
        let mut smallest = f64::INFINITY;
        let (n1, n2) = (360, 180);
        for i in 0..n1 {
            // Latitudes strictly between the poles, where the parametrisation is regular.
            for j in 1..n2 {
                let s1 = 2.0 * PI * i as f64 / n1 as f64;
                let s2 = PI * j as f64 / n2 as f64 - FRAC_PI_2;
                if (i * n2 + j) % 101 == 0 {
                    check_second_derivatives(&e, s1, s2);
                }
                let radii = principal_radii(&e, s1, s2);
                smallest = smallest.min(radii[0]).min(radii[1]);
            }
        }
        let rho_m = e.rho_m();
        println!(
            "a = {a:?}: rho_m = {rho_m:.6}, smallest sampled principal radius = {smallest:.6}"
        );
        assert!(smallest >= rho_m * (1.0 - 1e-12), "{smallest} < {rho_m}");
        // When the long axis is a₃ its ends are the poles, which the regular grid only approaches.
        let tolerance = if a[2] > a[0].max(a[1]) { 1e-3 } else { 1e-12 };
        assert!(
            smallest <= rho_m * (1.0 + tolerance),
            "{smallest} > {rho_m}"
        );
    }
}

/// [g_s₁s₁, g_s₁s₂, g_s₂s₂], written out here (world frame).
fn second_derivatives(e: &Ellipsoid, s1: f64, s2: f64) -> [Vector3<f64>; 3] {
    let (a, r) = (e.semi_axes(), e.rotation());
    let ((sin1, cos1), (sin2, cos2)) = (s1.sin_cos(), s2.sin_cos());
    [
        r * Vector3::new(-a.x * cos1 * cos2, -a.y * sin1 * cos2, 0.0),
        r * Vector3::new(a.x * sin1 * sin2, -a.y * cos1 * sin2, 0.0),
        r * Vector3::new(-a.x * cos1 * cos2, -a.y * sin1 * cos2, -a.z * sin2),
    ]
}

/// The second derivatives against central differences of `tangents`.
fn check_second_derivatives(e: &Ellipsoid, s1: f64, s2: f64) {
    let [g11, g12, g22] = second_derivatives(e, s1, s2);
    let h = 1e-6;
    let ([p1, p2], [m1, m2]) = (e.tangents(s1 + h, s2), e.tangents(s1 - h, s2));
    assert_relative_eq!((p1 - m1) / (2.0 * h), g11, epsilon = 1e-8);
    assert_relative_eq!((p2 - m2) / (2.0 * h), g12, epsilon = 1e-8);
    let ([_, p2], [_, m2]) = (e.tangents(s1, s2 + h), e.tangents(s1, s2 - h));
    assert_relative_eq!((p2 - m2) / (2.0 * h), g22, epsilon = 1e-8);
}

/// Principal radii of curvature 1/|κ| from the first (I) and second (II) fundamental forms: κ solves
/// det(II − κ·I) = 0, that is, κ is an eigenvalue of the symmetric L⁻¹·II·L⁻ᵀ with I = LLᵀ, computed in a form
/// that stays accurate at umbilics (where the discriminant form loses half the digits).
fn principal_radii(e: &Ellipsoid, s1: f64, s2: f64) -> [f64; 2] {
    let [t1, t2] = e.tangents(s1, s2);
    let [g11, g12, g22] = second_derivatives(e, s1, s2);
    let n = e.normal(s1, s2);
    let first = Matrix2::new(t1.dot(&t1), t1.dot(&t2), t1.dot(&t2), t2.dot(&t2));
    let second = Matrix2::new(g11.dot(&n), g12.dot(&n), g12.dot(&n), g22.dot(&n));
    let l_inv = first.cholesky().unwrap().l().try_inverse().unwrap();
    let m = l_inv * second * l_inv.transpose();
    let (mean, radius) = (
        0.5 * (m[(0, 0)] + m[(1, 1)]),
        (0.5 * (m[(0, 0)] - m[(1, 1)])).hypot(m[(0, 1)]),
    );
    [1.0 / (mean + radius).abs(), 1.0 / (mean - radius).abs()]
}

#[test]
fn regions_by_construction() {
    let e = moved();
    let zone = zone(&e);
    let (delta, eps_perp, eps_e) = (zone.delta(), zone.eps_perp(), zone.eps_e());
    let inner_sliver = (2.0 - eps_e) * delta;
    const T: bool = true;
    const F: bool = false;
    // (h, region, membership of [belt, I, E, δE, E′, I′, W_ext]): at each boundary, then inside each region.
    #[rustfmt::skip]
    let table: [(f64, Region, [bool; 7]); 11] = [
        (0.0, Region::Internal, [T, T, F, F, F, T, F]),                   // β belongs to I and I′
        (delta, Region::Internal, [T, T, F, F, F, T, F]),                 // g′ belongs to I, not E
        (delta + eps_perp, Region::ExternalOutside, [T, F, T, F, T, T, F]), // g to E′ and I′
        (inner_sliver, Region::ExternalOutside, [T, F, T, F, T, F, F]),   // δE's inner edge: E − δE
        (2.0 * delta, Region::OuterSliver, [T, F, T, T, T, F, T]),        // γ belongs to the belt
        (-0.5 * delta, Region::BelowBelt, [F, F, F, F, F, F, F]),
        (0.5 * delta, Region::Internal, [T, T, F, F, F, T, F]),
        (delta + 0.5 * eps_perp, Region::ExternalInside, [T, F, T, F, F, T, F]),
        (0.5 * (delta + eps_perp + inner_sliver), Region::ExternalOutside, [T, F, T, F, T, F, F]),
        (0.5 * (inner_sliver + 2.0 * delta), Region::OuterSliver, [T, F, T, T, T, F, T]),
        (3.0 * delta, Region::AboveBelt, [F, F, F, F, F, F, T]),
    ];
    let predicates = |h: f64| {
        [
            zone.in_belt(h),
            zone.in_internal(h),
            zone.in_external(h),
            zone.in_outer_sliver(h),
            zone.in_e_prime(h),
            zone.in_i_prime(h),
            zone.in_w_ext(h),
        ]
    };
    for (h, region, members) in table {
        assert_eq!(zone.region(h), Some(region), "h = {h}");
        assert_eq!(predicates(h), members, "h = {h}");
        // The same point placed by construction, and nudged 10⁻⁹·δ to either side of the value (the Newton h is
        // far more accurate than that): the open or closed end shows.
        for nudge in [-1e-9 * delta, 0.0, 1e-9 * delta] {
            let target = h + nudge;
            for (s1, s2) in [(0.0, 0.0), (PI, 0.0), (0.7, -0.4), (2.0, FRAC_PI_2)] {
                let p = e.offset_point(s1, s2, target - delta - eps_perp);
                let measured = zone.h(&e, &p);
                assert!(
                    (measured - target).abs() < 1e-12 * delta,
                    "{measured} vs {target}"
                );
                if nudge != 0.0 {
                    assert_eq!(zone.region(measured), zone.region(target));
                    assert_eq!(predicates(measured), predicates(target));
                }
            }
        }
    }
    // Each predicate is a union of regions, and W_ext and (E − δE) ∪ I tile h ≥ 0 (one mode everywhere).
    for h in linspace(-2.0 * delta, 4.0 * delta, 6000) {
        let region = zone.region(h).unwrap();
        use Region::*;
        let from_region = [
            matches!(
                region,
                Internal | ExternalInside | ExternalOutside | OuterSliver
            ),
            matches!(region, Internal),
            matches!(region, ExternalInside | ExternalOutside | OuterSliver),
            matches!(region, OuterSliver),
            matches!(region, ExternalOutside | OuterSliver),
            matches!(region, Internal | ExternalInside) || h == delta + eps_perp,
            matches!(region, OuterSliver | AboveBelt),
        ];
        assert_eq!(predicates(h), from_region, "h = {h}");
        let mode_b_entry = zone.in_internal(h) || (zone.in_external(h) && !zone.in_outer_sliver(h));
        assert_eq!(h >= 0.0, zone.in_w_ext(h) != mode_b_entry, "h = {h}");
    }
}

#[test]
fn offset_surfaces_are_where_h_says() {
    for e in [paper(), moved()] {
        let zone = zone(&e);
        for s1 in linspace(-PI, PI, 24) {
            for s2 in linspace(-FRAC_PI_2, FRAC_PI_2, 12) {
                let h = |p: Vector3<f64>| zone.h(&e, &p);
                assert!(h(zone.beta(&e, s1, s2)).abs() < 1e-15);
                assert!((h(zone.g_prime(&e, s1, s2)) - zone.delta()).abs() < 1e-15);
                assert!((h(e.point(s1, s2)) - zone.delta() - zone.eps_perp()).abs() < 1e-15);
                assert!((h(zone.gamma(&e, s1, s2)) - 2.0 * zone.delta()).abs() < 1e-15);
            }
        }
    }
}

#[test]
fn validation_errors() {
    let e = paper();
    let belt = |delta, eps_perp, eps_e| BeltZone::new(&e, delta, eps_perp, eps_e).unwrap_err();
    assert_eq!(belt(0.0, 0.0, 0.5), SurfaceError::Delta(0.0));
    assert!(matches!(belt(f64::NAN, 0.0, 0.5), SurfaceError::Delta(_)));
    assert_eq!(
        belt(0.02, -1e-3, 0.5),
        SurfaceError::EpsPerp {
            eps_perp: -1e-3,
            delta: 0.02
        }
    );
    assert_eq!(
        belt(0.02, 0.02, 0.5),
        SurfaceError::EpsPerp {
            eps_perp: 0.02,
            delta: 0.02
        }
    );
    assert_eq!(
        belt(0.045, 5e-3, 0.5),
        SurfaceError::BeltTooWide {
            two_delta: 0.09,
            rho_m: e.rho_m()
        }
    );
    assert!(
        belt(0.045, 5e-3, 0.5).to_string().contains("rho_m = 0.08"),
        "{}",
        belt(0.045, 5e-3, 0.5)
    );
    assert_eq!(
        belt(0.02, 5e-3, 0.0),
        SurfaceError::EpsE {
            eps_e: 0.0,
            max: 0.75
        }
    );
    assert_eq!(
        belt(0.02, 5e-3, 0.8),
        SurfaceError::EpsE {
            eps_e: 0.8,
            max: 0.75
        }
    );
    assert!(BeltZone::new(&e, 0.02, 5e-3, 0.75).is_ok());
    let force = BeltZone::from_force(&e, 0.02, -1.0, 0.5).unwrap_err();
    assert_eq!(force, SurfaceError::Force(-1.0));
    let paper_belt = BeltZone::from_force(&e, 0.02, 5.0, 0.5).unwrap();
    assert_eq!(paper_belt.eps_perp(), 5e-3);
    // A belt that the paper allows (2δ < ρ_m) but is too deep for the Newton h: refused, with the fix named.
    let sphere = Ellipsoid::new(
        Vector3::zeros(),
        Vector3::new(0.2, 0.2, 0.2),
        Vector3::zeros(),
        1e3,
    )
    .unwrap();
    let deep = BeltZone::new(&sphere, 0.09, 0.08, 0.05).unwrap_err();
    assert!(matches!(deep, SurfaceError::HInaccurate { .. }), "{deep}");
    assert!(deep.to_string().contains("raise N_NEWTON"), "{deep}");
    for message in [
        belt(0.0, 0.0, 0.5),
        belt(0.02, 0.02, 0.5),
        belt(0.045, 5e-3, 0.5),
        belt(0.02, 5e-3, 0.8),
        force,
        deep,
    ]
    .map(|err| err.to_string())
    {
        assert!(!message.contains('\n'), "{message}");
        println!("{message}");
    }
}

/// Reference values shared with the self-check of `codegen/model/surface.py`: h exact (Eberly) and Newton at
/// three points of the belt (near g, near γ and, at the end of the long axis, near β), for the moved ellipsoid
/// and the paper's belt. The CasADi h must reproduce the Newton values to rounding, and so the exact ones.
const REFERENCE: [([f64; 3], f64, f64); 3] = [
    (
        [0.0338, 0.1712, 0.4492],
        0.02899487054298906,
        0.028994870542989094,
    ),
    (
        [-0.0844, -0.5874, 0.0954],
        0.004963666470079324,
        0.0049636664700793585,
    ),
    (
        [0.2469, 0.188, 0.533],
        0.0010276224812761766,
        0.0010276224812762564,
    ),
];

#[test]
fn reference_points_for_the_python_self_check() {
    let e = moved();
    let zone = zone(&e);
    for (p, h_exact, h_newton) in REFERENCE {
        let p = Vector3::from(p);
        let (exact, newton) = (zone.h_exact(&e, &p), zone.h(&e, &p));
        println!(
            "p = {:?}: h_exact = {exact:?}, h_newton = {newton:?}",
            p.as_slice()
        );
        assert!(
            (exact - h_exact).abs() < 1e-17 && (newton - h_newton).abs() < 1e-17,
            "{exact:?}, {newton:?}"
        );
        assert!((exact - newton).abs() < 1e-15);
    }
}

/// The constants of the Newton h must be the same in both implementations.
#[test]
fn constants_match_codegen_model() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/codegen/model/surface.py");
    let source = std::fs::read_to_string(path).unwrap();
    let value = |name: &str| -> f64 {
        let line = source
            .lines()
            .find(|l| l.starts_with(&format!("{name} = ")))
            .unwrap();
        line[name.len() + 3..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert_eq!(value("N_NEWTON"), N_NEWTON as f64);
    assert_eq!(value("NEWTON_FLOOR"), NEWTON_FLOOR);
    assert_eq!(value("CENTRE_REGULARISER"), CENTRE_REGULARISER);
}
