// Pinocchio's CppADCodeGen path against plain Pinocchio, on a robot's URDF: each function is traced with
// Pinocchio's AD scalar, CppADCodeGen writes its C code and compiles it with `-O3` (no -march, no -ffast-math,
// the flags of benches/casadi-c and benches/pinocchio: not Pinocchio's default `-Ofast`), and the compiled
// function is checked equal to plain Pinocchio to 1e-12 (relative to max(1, |output|)) and timed beside it.
// Plain Pinocchio is itself checked equal to the generated Rust (benches/pinocchio/tests), so this is a check
// against the generated functions too. `make pinocchio-cppadcg-bench` builds and runs it (its own target:
// the host program is a heavy compile), and writes one JSON file of medians.
//
// Usage: cppadcg_bench NAME URDF TOOL_FRAME ARMATURE(comma-separated, per joint) WORK_DIR OUT.json
// (the libraries CppADCodeGen compiles are written into WORK_DIR; give absolute paths).

#include <pinocchio/codegen/cppadcg-algo.hpp>  // first: it makes Pinocchio's scalar traits know CppAD's types

#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace pin = pinocchio;
using Gen = pin::CodeGenBase<double>;

// One function of (q, q̇, q̈) traced into a CppADCodeGen library: `body` fills Y from the AD model and data
// (and a gravity-free copy). Only the forward evaluation is generated, no derivatives.
struct Traced : Gen {
  using Body = std::function<void(ADModel &, ADData &, ADModel &, ADData &, const ADVectorXs &,
                                  const ADVectorXs &, const ADVectorXs &, ADVectorXs &)>;

  Traced(const Model &model, Eigen::Index outputs, const std::string &name, Body body)
      : Gen(model, 3 * model.nv, outputs, name, "cg_" + name), body(std::move(body)),
        ad_model_ng(ad_model), ad_data_ng(ad_model_ng) {
    build_jacobian = false;
    ad_model_ng.gravity.setZero();
  }

  void buildMap() override {
    CppAD::Independent(ad_X);
    const Eigen::Index n = ad_model.nv;
    ADVectorXs q = ad_X.segment(0, n), v = ad_X.segment(n, n), a = ad_X.segment(2 * n, n);
    body(ad_model, ad_data, ad_model_ng, ad_data_ng, q, v, a, ad_Y);
    ad_fun.Dependent(ad_X, ad_Y);
    ad_fun.optimize("no_compare_op");
  }

  const VectorXs &output() const { return y; }

  Body body;
  ADModel ad_model_ng;
  ADData ad_data_ng;
};

// The same function on doubles, with the plain model and data (and the gravity-free copy).
using Plain = std::function<void(pin::Model &, pin::Data &, pin::Model &, pin::Data &, const Eigen::VectorXd &,
                                 const Eigen::VectorXd &, const Eigen::VectorXd &, Eigen::VectorXd &)>;

// Writes the tool frame's pose (16, column-major) and LOCAL_WORLD_ALIGNED Jacobian (6·n, column-major) from
// oMi and the joint Jacobians (after computeJointJacobians or crba WORLD) into y from `at`.
template <typename M, typename D, typename V>
void pose_and_jacobian(const M &model, D &data, pin::FrameIndex tool, V &y, Eigen::Index at) {
  using S = typename M::Scalar;
  const auto &pose = pin::updateFramePlacement(model, data, tool);
  Eigen::Matrix<S, 4, 4> h = pose.toHomogeneousMatrix();
  for (int k = 0; k < 16; ++k) y[at + k] = h(k % 4, k / 4);
  // At most 12 columns: fixed storage, so the plain evaluation allocates nothing.
  Eigen::Matrix<S, 6, Eigen::Dynamic, 0, 6, 12> j(6, model.nv);
  j.setZero();
  pin::getFrameJacobian(model, data, tool, pin::LOCAL_WORLD_ALIGNED, j);
  for (Eigen::Index k = 0; k < 6 * model.nv; ++k) y[at + 16 + k] = j(k % 6, k / 6);
}

// B with both triangles, column-major, into y from `at`.
template <typename D, typename V>
void full_inertia(D &data, Eigen::Index n, V &y, Eigen::Index at) {
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::Index r = 0; r < n; ++r) y[at + c * n + r] = r <= c ? data.M(r, c) : data.M(c, r);
}

struct Function {
  std::string name;
  Eigen::Index outputs;
  Traced::Body traced;
  Plain plain;
};

// The functions of benches/dynamics.rs, the same way the shim computes them (surfnav_pinocchio.cpp).
std::vector<Function> functions(Eigen::Index n, pin::FrameIndex tool) {
#define BODY(...) [=](auto &m, auto &d, auto &mng, auto &dng, const auto &q, const auto &v, const auto &a, auto &y) { \
  (void)mng; (void)dng; (void)v; (void)a; __VA_ARGS__; }
  auto both = [](auto body) { return std::make_pair(Traced::Body(body), Plain(body)); };
  std::vector<Function> out;
  auto add = [&](std::string name, Eigen::Index outputs, auto body) {
    auto [t, p] = both(body);
    out.push_back({std::move(name), outputs, t, p});
  };
  add("inverse_dynamics", n, BODY(y = pin::rnea(m, d, q, v, a)));
  add("inertia", n * n, BODY(pin::crba(m, d, q, pin::Convention::WORLD); full_inertia(d, n, y, 0)));
  add("coriolis", n, BODY(y = pin::nonLinearEffects(mng, dng, q, v)));
  add("gravity", n, BODY(y = pin::computeGeneralizedGravity(m, d, q)));
  add("fk_jacobian", 16 + 6 * n, BODY(pin::computeJointJacobians(m, d, q); pose_and_jacobian(m, d, tool, y, 0)));
  add("dynamics_set", n * n + 2 * n + 16 + 6 * n, BODY(
    y.segment(n * n, n) = pin::nonLinearEffects(mng, dng, q, v);
    y.segment(n * n + n, n) = pin::computeGeneralizedGravity(m, d, q);
    pin::crba(m, d, q, pin::Convention::WORLD);
    full_inertia(d, n, y, 0);
    pose_and_jacobian(m, d, tool, y, n * n + 2 * n)));
#undef BODY
  return out;
}

// Median over 31 batches of the mean time per call, ns.
double median_ns(const std::function<void(int)> &call) {
  const int batch = 2000;
  for (int i = 0; i < batch; ++i) call(i);
  std::vector<double> means;
  for (int b = 0; b < 31; ++b) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < batch; ++i) call(i);
    means.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / batch);
  }
  std::nth_element(means.begin(), means.begin() + 15, means.end());
  return means[15];
}

int main(int argc, char **argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: %s NAME URDF TOOL_FRAME ARMATURE WORK_DIR OUT.json\n", argv[0]);
    return 2;
  }
  const std::string name = argv[1], urdf = argv[2], tool_frame = argv[3], work = argv[5], out_path = argv[6];
  pin::Model model;
  pin::urdf::buildModel(urdf, model);
  const Eigen::Index n = model.nv;
  {
    std::stringstream armature(argv[4]);
    std::string item;
    for (Eigen::Index k = 0; std::getline(armature, item, ','); ++k) model.armature[k] = std::stod(item);
  }
  model.name = name;
  const pin::FrameIndex tool = model.getFrameId(tool_frame);
  pin::Model model_ng = model;
  model_ng.gravity.setZero();
  pin::Data data(model), data_ng(model_ng);

  // Seeded states: q in [−π, π], q̇ in [−2, 2], q̈ in [−5, 5].
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  struct State {
    Eigen::VectorXd x, q, v, a;
  };
  std::vector<State> xs;
  for (int s = 0; s < 100; ++s) {
    Eigen::VectorXd x(3 * n);
    for (Eigen::Index k = 0; k < 3 * n; ++k) x[k] = unit(rng) * (k < n ? M_PI : k < 2 * n ? 2.0 : 5.0);
    xs.push_back({x, x.segment(0, n), x.segment(n, n), x.segment(2 * n, n)});
  }
  if (chdir(work.c_str()) != 0) {
    std::perror(work.c_str());
    return 2;
  }

  FILE *json = std::fopen(out_path.c_str(), "w");
  std::fprintf(json, "{\n  \"robot\": \"%s\",\n  \"compile_flags\": \"-O3\",\n  \"functions\": {", name.c_str());
  bool first = true;
  for (const Function &f : functions(n, tool)) {
    Traced traced(model, f.outputs, name + "_" + f.name, f.traced);
    const auto t0 = std::chrono::steady_clock::now();
    traced.initLib();
    traced.compileLib("/usr/bin/gcc", "-O3");
    traced.loadLib(false);
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    Eigen::VectorXd y(f.outputs);
    double worst = 0.0;
    for (const auto &s : xs) {
      f.plain(model, data, model_ng, data_ng, s.q, s.v, s.a, y);
      traced.evalFunction(s.x);
      const double scale = std::max(1.0, y.cwiseAbs().maxCoeff());
      worst = std::max(worst, (traced.output() - y).cwiseAbs().maxCoeff() / scale);
    }
    if (!(worst <= 1e-12)) {
      std::fprintf(stderr, "%s %s: CppADCodeGen differs from plain Pinocchio by %.3e\n", name.c_str(),
                   f.name.c_str(), worst);
      return 1;
    }
    const double plain_ns = median_ns([&](int i) {
      const State &s = xs[i % xs.size()];
      f.plain(model, data, model_ng, data_ng, s.q, s.v, s.a, y);
    });
    const double codegen_ns = median_ns([&](int i) { traced.evalFunction(xs[i % xs.size()].x); });
    std::printf("%-8s %-17s plain %8.0f ns   codegen %8.0f ns   max difference %.1e   (traced and compiled in %.1f s)\n",
                name.c_str(), f.name.c_str(), plain_ns, codegen_ns, worst, build_s);
    std::fprintf(json, "%s\n    \"%s\": {\"plain_ns\": %.1f, \"codegen_ns\": %.1f, \"max_difference\": %.3e}",
                 first ? "" : ",", f.name.c_str(), plain_ns, codegen_ns, worst);
    first = false;
  }
  std::fprintf(json, "\n  }\n}\n");
  std::fclose(json);
  return 0;
}
