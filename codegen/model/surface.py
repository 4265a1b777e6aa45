"""Surface geometry for code generation (paper §II, §IV-A, §IV-B).

The surface is an ellipsoid with centre ``c``, semi-axes ``a`` and orientation ``rot`` (a 3×3 rotation whose
columns are the local axes; ``rotation_rpy`` builds it from roll-pitch-yaw as Rz(yaw)·Ry(pitch)·Rx(roll)).
Local coordinates are x = rotᵀ(p − c).

Every function takes CasADi expressions (SX, MX or DM column vectors; 3-vectors for ``p``, ``c``, ``a``, ``rpy``)
and builds an expression of the same kind, so that any geometric parameter can be a symbol: at run time the
scenario's geometry is a parameter vector. No function branches on a value.

``signed_distance`` and ``h`` are the same computation as ``Ellipsoid::signed_distance`` and ``BeltZone::h`` in
``core/src/surface.rs`` (operation for operation); ``N_NEWTON``, ``NEWTON_FLOOR`` and ``CENTRE_REGULARISER`` are
written only here: ``codegen/build.py`` exports them through the generated crate, whose constants the Rust
runtime uses. The reasons for each
choice are documented there; in short:

- d is found by ``N_NEWTON`` unrolled Newton steps from t = 0 on the foot-point equation
  F(t) = Σ (aᵢxᵢ/(t + aᵢ²))² − 1 = 0, with F′(t) = −2 Σ aᵢ²xᵢ²/(t + aᵢ²)³; 5 steps bring the error to rounding
  (10⁻¹⁴·δ) over the paper's belt, 4 leave 8·10⁻⁹·δ;
- every iterate is kept at t ≥ −NEWTON_FLOOR·a_min² by ``fmax``: inactive in the paper's belt (the iterates stay
  above −0.34·a_min²), it stops a first step that overshoots past the pole at −a_min² (near-spherical surfaces,
  deep belts, points deep inside);
- d = t·‖x/(t + a²)‖/‖a∘x/(t + a²)‖: the denominator is 1 at the root, and keeps deep-inside points deep.

Run this file to check it against reference values of the Rust implementation and to print operation counts.
"""

import casadi as ca

N_NEWTON = 5
NEWTON_FLOOR = 0.9
CENTRE_REGULARISER = 1e-200


def rotation_rpy(rpy):
    """R = Rz(yaw)·Ry(pitch)·Rx(roll) from rpy = (roll, pitch, yaw), as nalgebra's ``from_euler_angles``."""
    sr, cr = ca.sin(rpy[0]), ca.cos(rpy[0])
    sp, cp = ca.sin(rpy[1]), ca.cos(rpy[1])
    sy, cy = ca.sin(rpy[2]), ca.cos(rpy[2])
    return ca.vertcat(
        ca.horzcat(cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
        ca.horzcat(sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
        ca.horzcat(-sp, cp * sr, cp * cr),
    )


def to_local(p, c, rot):
    """Local coordinates x = rotᵀ(p − c)."""
    return ca.mtimes(rot.T, p - c)


def implicit(p, c, a, rot):
    """F(x) = Σ (xᵢ/aᵢ)² − 1 (§II): negative inside (G⁻), zero on the surface, positive outside (G⁺)."""
    return ca.sumsqr(to_local(p, c, rot) / a) - 1


def point(s1, s2, c, a, rot):
    """The parametrisation g(s₁, s₂) of eq. (2): c + rot·(a₁ cos s₁ cos s₂, a₂ sin s₁ cos s₂, a₃ sin s₂)."""
    local = ca.vertcat(a[0] * ca.cos(s1) * ca.cos(s2), a[1] * ca.sin(s1) * ca.cos(s2), a[2] * ca.sin(s2))
    return c + ca.mtimes(rot, local)


def tangents(s1, s2, a, rot):
    """The tangent vectors (g_s₁, g_s₂) of §II; g_s₁ vanishes at the poles s₂ = ±π/2."""
    g_s1 = ca.vertcat(-a[0] * ca.sin(s1) * ca.cos(s2), a[1] * ca.cos(s1) * ca.cos(s2), 0)
    g_s2 = ca.vertcat(-a[0] * ca.cos(s1) * ca.sin(s2), -a[1] * ca.sin(s1) * ca.sin(s2), a[2] * ca.cos(s2))
    return ca.mtimes(rot, g_s1), ca.mtimes(rot, g_s2)


def normal(s1, s2, a, rot):
    """The unit outward normal N(s₁, s₂) (§II, eq. (3)), as the normalised gradient of F at g(s).

    The paper's g_s₁ × g_s₂ equals a₁a₂a₃ cos s₂ times this direction (unnormalised): it agrees for |s₂| < π/2,
    vanishes at the poles and points inward for cos s₂ < 0; the gradient form is outward everywhere.
    """
    local = ca.vertcat(ca.cos(s1) * ca.cos(s2) / a[0], ca.sin(s1) * ca.cos(s2) / a[1], ca.sin(s2) / a[2])
    return ca.mtimes(rot, local / ca.norm_2(local))


def normal_at(p, c, a, rot):
    """The unit outward normal of the level set of F through p, rot·(x/a²)/‖x/a²‖ (undefined at the centre)."""
    gradient = to_local(p, c, rot) / (a * a)
    return ca.mtimes(rot, gradient / ca.norm_2(gradient))


def offset_point(s1, s2, lam, c, a, rot):
    """g(s) + λ·N(s) (§IV-A); at signed distance exactly λ from the surface for λ > −ρ_m."""
    return point(s1, s2, c, a, rot) + lam * normal(s1, s2, a, rot)


def g_prime(s1, s2, c, a, rot, eps_perp):
    """g′ = g − ε⊥·N (§IV-A): where the end effector presses with F^d = K_e·ε⊥; h = δ on it."""
    return offset_point(s1, s2, -eps_perp, c, a, rot)


def beta(s1, s2, c, a, rot, delta, eps_perp):
    """β = g − (δ + ε⊥)·N (§IV-A): the inner boundary of the belt; h = 0 on it."""
    return offset_point(s1, s2, -(delta + eps_perp), c, a, rot)


def gamma(s1, s2, c, a, rot, delta, eps_perp):
    """γ = g + (δ − ε⊥)·N (§IV-A): the outer boundary of the belt; h = 2δ on it."""
    return offset_point(s1, s2, delta - eps_perp, c, a, rot)


def rho_m(a):
    """ρ_m = a_min²/a_max, the smallest principal radius of curvature (§II; the belt needs 2δ < ρ_m)."""
    a_min = ca.fmin(ca.fmin(a[0], a[1]), a[2])
    return a_min * a_min / ca.fmax(ca.fmax(a[0], a[1]), a[2])


def signed_distance(p, c, a, rot):
    """The smooth signed distance d(p), positive outside, of ``Ellipsoid::signed_distance`` (§IV-B).

    With qᵢ = t + aᵢ² and uᵢ = aᵢxᵢ/qᵢ, F = Σuᵢ² − 1 and −F′/2 = Σuᵢ²/qᵢ, so a Newton step is
    t ← t + F/(2Σuᵢ²/qᵢ). The foot point is y = a²x/q and x − y = t·x/q.
    """
    x = to_local(p, c, rot)
    a2 = [a[i] * a[i] for i in range(3)]
    a_min2 = ca.fmin(ca.fmin(a2[0], a2[1]), a2[2])
    ax = [a[i] * x[i] for i in range(3)]
    floor = -NEWTON_FLOOR * a_min2
    t = 0
    for _ in range(N_NEWTON):
        q = [t + a2[i] for i in range(3)]
        u = [ax[i] / q[i] for i in range(3)]
        u2 = [u[i] * u[i] for i in range(3)]
        f = u2[0] + u2[1] + u2[2] - 1
        half_slope = u2[0] / q[0] + u2[1] / q[1] + u2[2] / q[2]
        t = ca.fmax(t + f / (2 * half_slope), floor)
    q = [t + a2[i] for i in range(3)]
    v = [x[i] / q[i] for i in range(3)]
    w = [a[i] * v[i] for i in range(3)]
    v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    return t * ca.sqrt((v2 + CENTRE_REGULARISER) / (w2 + a_min2 * CENTRE_REGULARISER))


def h(p, c, a, rot, delta, eps_perp):
    """h(p) = d(p) + δ + ε⊥ (§IV-B, in γ_d of eq. (5) and β⊥): 0 on β, δ on g′, 2δ on γ."""
    return signed_distance(p, c, a, rot) + delta + eps_perp


def _count_ops(function):
    """Arithmetic instructions of an SX Function: all but inputs, outputs and constants (the tapes' n_ops)."""
    skip = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST}
    return sum(1 for k in range(function.n_instructions()) if function.instruction_id(k) not in skip)


def _self_check():
    """Compare with the Rust implementation, check ∇h against the normal, and print operation counts."""
    # The rotated and translated ellipsoid and the paper's belt of tests/suite/surface_geometry.rs, and h exact (Eberly)
    # and Newton, both from Rust, at three points, copied from that test's REFERENCE table.
    c, a, rpy = ca.DM([0.1, -0.2, 0.3]), ca.DM([0.5, 0.3, 0.2]), ca.DM([0.3, -0.5, 1.2])
    delta, eps_perp = 0.02, 5.0 / 1e3
    reference = [
        ([0.0338, 0.1712, 0.4492], 0.02899487054298906, 0.028994870542989094),
        ([-0.0844, -0.5874, 0.0954], 0.004963666470079324, 0.0049636664700793585),
        ([0.2469, 0.188, 0.533], 0.0010276224812761766, 0.0010276224812762564),
    ]

    p_sym, c_sym, a_sym, rpy_sym = (ca.SX.sym(name, 3) for name in ("p", "c", "a", "rpy"))
    delta_sym, eps_sym = ca.SX.sym("delta"), ca.SX.sym("eps_perp")
    h_sym = h(p_sym, c_sym, a_sym, rotation_rpy(rpy_sym), delta_sym, eps_sym)
    inputs = [p_sym, c_sym, a_sym, rpy_sym, delta_sym, eps_sym]
    h_fun = ca.Function("h", inputs, [h_sym], {"cse": True})
    grad_fun = ca.Function("grad_h", inputs, [ca.gradient(h_sym, p_sym)], {"cse": True})

    for p, h_exact, h_newton in reference:
        value = float(h_fun(ca.DM(p), c, a, rpy, delta, eps_perp))
        print(f"p = {p}: h casadi = {value!r}, rust newton = {h_newton!r}, rust exact = {h_exact!r}")
        assert abs(value - h_newton) <= 1e-17 and abs(value - h_exact) < 1e-15, (value, h_newton, h_exact)
    # The same expression built on MX symbols evaluates alike.
    p_mx = ca.MX.sym("p", 3)
    h_mx = ca.Function("h_mx", [p_mx], [h(p_mx, c, a, rotation_rpy(rpy), delta, eps_perp)])
    assert abs(float(h_mx(ca.DM(reference[0][0]))) - reference[0][2]) <= 1e-17
    # At the centre the floor and the regulariser give d = -NEWTON_FLOOR*a_min, as in Rust (not NaN).
    at_centre = float(h_fun(c, c, a, rpy, delta, eps_perp))
    assert abs(at_centre - (delta + eps_perp - NEWTON_FLOOR * 0.2)) < 1e-15, at_centre

    # ∇h at g(s) + λN(s) is N(s), the outward normal at the foot point, across the belt.
    rot = rotation_rpy(rpy)
    worst_grad = 0.0
    for s1, s2 in [(0.0, 0.0), (3.14159, 0.0), (0.7, -0.4), (2.0, 1.2), (-1.0, 1.5707963)]:
        for lam in [-(delta + eps_perp), -eps_perp, 0.0, delta - eps_perp]:
            p = offset_point(s1, s2, lam, c, a, rot)
            grad = grad_fun(p, c, a, rpy, delta, eps_perp)
            worst_grad = max(worst_grad, float(ca.norm_inf(grad - normal(s1, s2, a, rot))))
            on_level = float(h_fun(p, c, a, rpy, delta, eps_perp)) - (lam + delta + eps_perp)
            assert abs(on_level) < 1e-15, on_level
    print(f"largest |grad h - N(foot)| = {worst_grad:.2e}")
    assert worst_grad < 1e-9, worst_grad

    # Operation counts, with the orientation as rpy (sin and cos in every evaluation) or as a matrix parameter.
    rot_sym = ca.SX.sym("rot", 3, 3)
    h_rot = ca.Function(
        "h_rot", [p_sym, c_sym, a_sym, rot_sym, delta_sym, eps_sym],
        [h(p_sym, c_sym, a_sym, rot_sym, delta_sym, eps_sym)], {"cse": True})
    for function in (h_fun, h_rot, grad_fun):
        print(f"{function.name()}: n_instructions = {function.n_instructions()}, ops = {_count_ops(function)}")


if __name__ == "__main__":
    _self_check()
