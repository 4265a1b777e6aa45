// Pinocchio behind a C interface for the benchmarks (crate surfnav-pinocchio, src/ffi.rs).
//
// One handle owns a Model loaded from a URDF (pinocchio::urdf::buildModel), its armature set by the caller,
// the tool frame's id, and the Data every call reuses: after `surfnav_pin_new` no call allocates. Matrices
// are written column-major, the layout of the generated functions' outputs. The algorithms are compiled here,
// from Pinocchio's headers, with this crate's flags (build.rs): not the wheel's precompiled instantiations.

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <string>

namespace pin = pinocchio;

namespace {

// Column-major views of the caller's arrays: assigning into them copies, nothing is allocated.
using VecMap = Eigen::Map<Eigen::VectorXd>;
using ConstVec = Eigen::Map<const Eigen::VectorXd>;
using MatMap = Eigen::Map<Eigen::MatrixXd>;

}  // namespace

struct surfnav_pin {
  pin::Model model;
  // The same model without gravity: its nonLinearEffects is C(q, q̇)q̇ alone, in one RNEA pass.
  pin::Model model_no_gravity;
  pin::Data data;
  pin::Data data_no_gravity;
  pin::FrameIndex tool;
  // The tool's 6×nv Jacobian, made once so that getFrameJacobian allocates nothing.
  pin::Data::Matrix6x jacobian;
};

extern "C" {

// Loads `urdf`, sets the armature (nq values), finds `tool_frame`. On failure returns null and writes the
// reason into `error` (at most `error_len` bytes, NUL-terminated).
surfnav_pin *surfnav_pin_new(const char *urdf, const char *tool_frame, const double *armature, int nq,
                             char *error, size_t error_len) noexcept {
  try {
    std::unique_ptr<surfnav_pin> h(new surfnav_pin());
    pin::urdf::buildModel(std::string(urdf), h->model);
    if (h->model.nq != nq || h->model.nv != nq) {
      std::snprintf(error, error_len, "%s: %d joint coordinates, not %d", urdf, h->model.nq, nq);
      return nullptr;
    }
    if (!h->model.existFrame(tool_frame)) {
      std::snprintf(error, error_len, "%s: no frame named '%s'", urdf, tool_frame);
      return nullptr;
    }
    h->model.armature = ConstVec(armature, nq);
    h->tool = h->model.getFrameId(tool_frame);
    h->model_no_gravity = h->model;
    h->model_no_gravity.gravity.setZero();
    h->data = pin::Data(h->model);
    h->data_no_gravity = pin::Data(h->model_no_gravity);
    h->jacobian = pin::Data::Matrix6x::Zero(6, nq);
    return h.release();
  } catch (const std::exception &e) {
    std::snprintf(error, error_len, "%s", e.what());
    return nullptr;
  }
}

void surfnav_pin_free(surfnav_pin *h) noexcept { delete h; }

// τ = RNEA(q, q̇, q̈), armature included.
void surfnav_pin_rnea(surfnav_pin *h, const double *q, const double *qd, const double *qdd, double *tau) noexcept {
  const int n = h->model.nv;
  VecMap(tau, n) = pin::rnea(h->model, h->data, ConstVec(q, n), ConstVec(qd, n), ConstVec(qdd, n));
}

// B(q) by the CRBA, armature on the diagonal; Pinocchio fills the upper triangle, the lower is copied here.
void surfnav_pin_crba(surfnav_pin *h, const double *q, double *b) noexcept {
  const int n = h->model.nv;
  pin::crba(h->model, h->data, ConstVec(q, n), pin::Convention::WORLD);
  MatMap(b, n, n) = h->data.M.selfadjointView<Eigen::Upper>();
}

// C(q, q̇)q̇ + g(q).
void surfnav_pin_nle(surfnav_pin *h, const double *q, const double *qd, double *nle) noexcept {
  const int n = h->model.nv;
  VecMap(nle, n) = pin::nonLinearEffects(h->model, h->data, ConstVec(q, n), ConstVec(qd, n));
}

// C(q, q̇)q̇: nonLinearEffects of the gravity-free model (one pass, no subtraction).
void surfnav_pin_coriolis(surfnav_pin *h, const double *q, const double *qd, double *c) noexcept {
  const int n = h->model.nv;
  VecMap(c, n) = pin::nonLinearEffects(h->model_no_gravity, h->data_no_gravity, ConstVec(q, n),
                                       ConstVec(qd, n));
}

// g(q).
void surfnav_pin_gravity(surfnav_pin *h, const double *q, double *g) noexcept {
  const int n = h->model.nv;
  VecMap(g, n) = pin::computeGeneralizedGravity(h->model, h->data, ConstVec(q, n));
}

namespace {

// The tool frame's pose and its Jacobian (LOCAL_WORLD_ALIGNED: the base-frame geometric Jacobian, linear
// rows first), from the joint placements and joint Jacobians already in data (data.oMi, data.J).
void tool_pose_and_jacobian(surfnav_pin *h, double *t_ee, double *j) {
  const int n = h->model.nv;
  const pin::SE3 &pose = pin::updateFramePlacement(h->model, h->data, h->tool);
  Eigen::Map<Eigen::Matrix4d> pose_out(t_ee);
  pose_out = pose.toHomogeneousMatrix();
  pin::getFrameJacobian(h->model, h->data, h->tool, pin::LOCAL_WORLD_ALIGNED, h->jacobian);
  MatMap(j, 6, n) = h->jacobian;
}

}  // namespace

// The tool frame's pose (4×4) and Jacobian (6×nq): computeJointJacobians (forward kinematics and every
// joint's Jacobian in one pass), then the frame's.
void surfnav_pin_fk_jacobian(surfnav_pin *h, const double *q, double *t_ee, double *j) noexcept {
  const int n = h->model.nv;
  pin::computeJointJacobians(h->model, h->data, ConstVec(q, n));
  tool_pose_and_jacobian(h, t_ee, j);
}

// What the generated `<robot>_dynamics_set` returns: B, C(q, q̇)q̇, g, the tool pose and J, in four passes:
// nonLinearEffects of the gravity-free model for C q̇, computeGeneralizedGravity for g, then crba in the
// WORLD convention last, which leaves the forward kinematics (data.oMi) and the joint Jacobians (data.J) that
// the tool's pose and Jacobian are read from, with no pass of their own. Measured against the other ways on
// both robots (g++ -O3, one loaded 2-core run): nonLinearEffects − gravity instead of the gravity-free model,
// or crba LOCAL + computeJointJacobians, are within 5 % of this (2.5–3.1 µs, noise); computeAllTerms (M, nle,
// J and more in one call, g on top) is 1.6–2.8× slower.
void surfnav_pin_dynamics_set(surfnav_pin *h, const double *q, const double *qd, double *b, double *c,
                              double *g, double *t_ee, double *j) noexcept {
  const int n = h->model.nv;
  const ConstVec qv(q, n);
  VecMap(c, n) = pin::nonLinearEffects(h->model_no_gravity, h->data_no_gravity, qv, ConstVec(qd, n));
  VecMap(g, n) = pin::computeGeneralizedGravity(h->model, h->data, qv);
  pin::crba(h->model, h->data, qv, pin::Convention::WORLD);
  MatMap(b, n, n) = h->data.M.selfadjointView<Eigen::Upper>();
  tool_pose_and_jacobian(h, t_ee, j);
}

}  // extern "C"
