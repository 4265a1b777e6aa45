# surfnav: the pipeline is codegen/robots/*.toml → (CasADi, codegen/build.py) → codegen/tapes/*.json
#          → (askama renderer, crate surfnav-codegen) → generated/ (crate surfnav-generated) → src/.

VENV      ?= .venv
PYTHON    ?= python3
PY        := $(VENV)/bin/python
STAMP     := $(VENV)/.requirements-installed
CARGO     ?= cargo
# One optimised profile for every test: the simulation-heavy tests need it, and building the workspace once
# in one profile is faster on a 2-core machine than a debug and a release build.
TEST_PROFILE ?= test-opt

.PHONY: all codegen codegen-check render render-check test run figures bench sweep lint clean-venv

all: test

# The venv is made from the exactly pinned requirements, and remade when they change.
$(STAMP): codegen/requirements.txt
	@test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r codegen/requirements.txt
	@touch $@

## codegen: rebuild the tapes and CasADi's C from the robot files, then render and format generated/.
codegen: $(STAMP)
	$(PY) codegen/build.py
	$(MAKE) --no-print-directory render

## joints-fixture: the general-joint PUMA's tapes (tests/data/puma560_joints.toml) that
## codegen/tests/general_joints.rs checks against the DH PUMA's; only those five are kept.
JOINTS_FIXTURE := $(addprefix codegen/tests/general_joints/puma560_joints_,fk.json inertia.json gravity.json inverse_dynamics.json nav_factors.json)
.PHONY: joints-fixture
joints-fixture: $(STAMP)
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	$(PY) codegen/build.py --robots tests/data --out-tapes "$$tmp/tapes" --out-c "$$tmp/c" && \
	for f in $(JOINTS_FIXTURE); do cp "$$tmp/tapes/$$(basename $$f)" "$$f"; done

## robot: a robot file from a URDF's chain, codegen/robots/$(NAME).toml (codegen/urdf_import.py; codegen/README.md,
## "From a URDF"): `make robot URDF=arm.urdf BASE=base_link TIP=tool0 [SIDE=arm_side.toml] [NAME=arm]`. NAME
## defaults to the URDF's robot name. Then `make codegen` generates its functions.
.PHONY: robot
robot: $(STAMP)
	@test -n "$(URDF)" -a -n "$(BASE)" -a -n "$(TIP)" || \
	  { echo "usage: make robot URDF=file.urdf BASE=link TIP=link [SIDE=side.toml] [NAME=name]"; exit 2; }
	$(PY) codegen/urdf_import.py "$(URDF)" --base "$(BASE)" --tip "$(TIP)" \
	  $(if $(SIDE),--side "$(SIDE)") $(if $(NAME),--name "$(NAME)" --out "codegen/robots/$(NAME).toml")

## render: only the Rust half (tapes → generated/), no Python needed.
render:
	$(CARGO) run --quiet --profile $(TEST_PROFILE) -p surfnav-codegen -- render --tapes codegen/tapes --out generated

## codegen-check: regenerate into a temporary folder and fail with a diff if anything committed differs.
## The Python half (CasADi rebuilding every tape and the C, minutes on 2 cores) is remade only when a file
## it reads or compares has changed since it last passed: its stamp depends on all of them (a fresh clone
## has no stamp, so it always runs there). The Rust half, render-check, always runs.
CODEGEN_INPUTS := codegen/requirements.txt $(wildcard codegen/*.py) \
  $(shell find codegen/model codegen/robots codegen/tapes codegen/casadi_c tests/data \
    codegen/tests/general_joints -type f -not -name '*.pyc' 2>/dev/null)
CODEGEN_CHECKED := $(or $(CARGO_TARGET_DIR),target)/.codegen-checked
codegen-check: $(CODEGEN_CHECKED)
	$(MAKE) --no-print-directory render-check

$(CODEGEN_CHECKED): $(STAMP) $(CODEGEN_INPUTS)
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	$(PY) codegen/build.py --out-tapes "$$tmp/tapes" --out-c "$$tmp/casadi_c" >/dev/null && \
	if ! diff -ru codegen/tapes "$$tmp/tapes" || ! diff -ru codegen/casadi_c "$$tmp/casadi_c"; then \
	  echo "codegen/tapes or codegen/casadi_c is not up to date with codegen/robots and codegen/model: run \`make codegen\` and commit the result"; \
	  exit 1; \
	fi
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	$(PY) codegen/build.py --robots tests/data --out-tapes "$$tmp/tapes" --out-c "$$tmp/c" >/dev/null && \
	for f in $(JOINTS_FIXTURE); do \
	  diff -u "$$f" "$$tmp/tapes/$$(basename $$f)" || { \
	    echo "$$f is not up to date with codegen/model: run \`make joints-fixture\` and commit the result"; exit 1; }; \
	done
	@echo "codegen-check: codegen/tapes, codegen/casadi_c and the general-joint fixture tapes are up to date"
	@mkdir -p $(@D) && touch $@

## chromium: the headless browser tests/suite/replay_browser.rs opens replay.html in (Debian's `chromium`),
## installed with apt-get when absent (as root, or through sudo); SURFNAV_CHROMIUM names another binary.
CHROMIUM ?= $(or $(SURFNAV_CHROMIUM),/usr/bin/chromium)
.PHONY: chromium
chromium:
	@test -x "$(CHROMIUM)" || { \
	  echo "chromium: $(CHROMIUM) absent, installing Debian's chromium"; \
	  if [ "$$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq chromium >/dev/null; }
	@test -x "$(CHROMIUM)" || { echo "chromium: $(CHROMIUM) still absent"; exit 1; }

## render-check: the Rust half of codegen-check (generated/ against the committed tapes).
render-check:
	$(CARGO) run --quiet --profile $(TEST_PROFILE) -p surfnav-codegen -- check --tapes codegen/tapes --out generated

## test: the drift check, every test of the workspace, no_std checks of the generated crate and of the control
## core, and the embedding example (a configuration made in code, run in a 1 kHz loop against the plant).
## Everything after `cargo test` uses what it built (the example, the binary) rather than asking cargo again
## with another package selection, whose other feature set would compile surfnav once more. The no_std
## crates are type-checked (`cargo check`): what std-less compilation can refuse, checking refuses, and a
## library is not linked.
## The Pinocchio peer (surfnav-pinocchio) is left out of the workspace run: it builds only against pip's pin,
## which pinocchio-test installs; pinocchio-bench-test runs its tests last.
# Every workspace crate but the Pinocchio peer, which needs SURFNAV_PINOCCHIO_PREFIX (pinocchio-bench-test), and
# the Python extension, which does not link as a test binary (python-test builds it with maturin).
WORKSPACE := --workspace --exclude surfnav-pinocchio --exclude surfnav-python
test: codegen-check chromium
	$(CARGO) test $(WORKSPACE) --profile $(TEST_PROFILE)
	$(CARGO) check -p surfnav-generated --no-default-features --profile $(TEST_PROFILE)
	$(CARGO) check -p surfnav-core --no-default-features --profile $(TEST_PROFILE)
	$(BENCH_TARGET)/$(TEST_PROFILE)/examples/embed
	$(MAKE) --no-print-directory python-test
	$(MAKE) --no-print-directory pinocchio-test
	$(MAKE) --no-print-directory pinocchio-bench-test

## python-test: the Python package (python/: PyO3, maturin, an abi3 wheel), built and installed into $(VENV)
## by python-install with MuJoCo (python/mujoco-requirements.txt: surfnav.mujoco, docs/mujoco.md), then its
## pytest tests (python/tests/), which check it against the `surfnav` binary of
## `cargo test --workspace` (built here if it is not: a no-op within `make test`).
## python-install: the wheel, built in $(TEST_PROFILE) into the shared target directory (it reuses the registry
## crates `cargo test` compiled; surfnav itself is compiled once more: python/Cargo.toml), installed into $(VENV).
.PHONY: python-install python-test python-example
PY_STAMP   := $(VENV)/.python-requirements-installed
PY_TARGET   = $(abspath $(BENCH_TARGET))
PY_WHEELS   = $(PY_TARGET)/python-wheel
$(PY_STAMP): python/requirements.txt python/mujoco-requirements.txt $(STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r python/requirements.txt \
	  -r python/mujoco-requirements.txt
	@touch $@

python-install: $(PY_STAMP)
	rm -rf $(PY_WHEELS)
	CARGO_TARGET_DIR=$(PY_TARGET) $(VENV)/bin/maturin build --quiet --profile $(TEST_PROFILE) \
	  --manifest-path python/Cargo.toml --interpreter $(PY) --out $(PY_WHEELS)
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --force-reinstall $(PY_WHEELS)/surfnav-*.whl

python-test: python-install
	$(CARGO) test --quiet $(WORKSPACE) --profile $(TEST_PROFILE) --no-run
	SURFNAV_BIN=$(PY_TARGET)/$(TEST_PROFILE)/surfnav $(VENV)/bin/pytest -q python/tests

## mujoco: MUJOCO.md, the scenarios run on the own plant and in MuJoCo side by side, what MuJoCo's own
## contact, friction and capsule links do, an in-cell sweep on both plants on the same starts, and the speed (python/surfnav/mujoco/report.py, docs/mujoco.md).
## MUJOCO_N: starts of its in-cell sweep (the issue's report has 500: `make mujoco MUJOCO_N=500`).
.PHONY: mujoco
MUJOCO_N ?= 20
mujoco: python-install
	$(PY) -m surfnav.mujoco report --root . --md MUJOCO.md --figures docs/figures --n $(MUJOCO_N)

## pinocchio-test: the UR3, UR5 and UR10 imported from their URDFs against Pinocchio on the same URDF (tests/pinocchio/,
## Pinocchio pinned in tests/pinocchio/requirements.txt, installed into $(VENV); pytest from python-install's).
.PHONY: pinocchio-test
PIN_STAMP := $(VENV)/.pinocchio-requirements-installed
$(PIN_STAMP): tests/pinocchio/requirements.txt $(PY_STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r tests/pinocchio/requirements.txt
	@touch $@

pinocchio-test: $(PIN_STAMP)
	$(CARGO) test --quiet $(WORKSPACE) --profile $(TEST_PROFILE) --no-run
	SURFNAV_BIN=$(PY_TARGET)/$(TEST_PROFILE)/surfnav $(VENV)/bin/pytest -q -s tests/pinocchio

## pinocchio-bench-test: the benchmark peer (crate surfnav-pinocchio: Pinocchio's C++ behind a shim, compiled
## against pip's pin in $(VENV)) against the generated functions of the UR5 and the PUMA-560, 200 seeded
## states each, to 1e-12 (benches/pinocchio/tests/). The shim's headers come from benches/pinocchio/requirements.txt.
## Every cargo command that builds the workspace needs SURFNAV_PINOCCHIO_PREFIX (benches/pinocchio/build.rs).
.PHONY: pinocchio-bench-test
PIN_BENCH_STAMP := $(VENV)/.pinocchio-bench-requirements-installed
$(PIN_BENCH_STAMP): benches/pinocchio/requirements.txt $(PIN_STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r benches/pinocchio/requirements.txt
	@touch $@
# Evaluated when a recipe runs, after the stamp has made the venv.
PIN_PREFIX = $(shell $(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix

pinocchio-bench-test: $(PIN_BENCH_STAMP)
	SURFNAV_PINOCCHIO_PREFIX=$(PIN_PREFIX) $(CARGO) test --profile $(TEST_PROFILE) -p surfnav-pinocchio -- --nocapture

## pinocchio-cppadcg-bench: Pinocchio's CppADCodeGen path against plain Pinocchio, on the UR5 and the PUMA-560
## (benches/pinocchio/cppadcg/cppadcg_bench.cpp): each function of benches/dynamics.rs traced, its C compiled
## with -O3, checked equal to plain Pinocchio to 1e-12, both timed; the medians into
## $(BENCH_TARGET)/pinocchio-cppadcg-<robot>.json. Not in `make test` or `make bench`: the host program is a
## heavy compile (minutes, GBs of memory).
.PHONY: pinocchio-cppadcg-bench
PIN_CG_STAMP := $(VENV)/.pinocchio-cppadcg-requirements-installed
$(PIN_CG_STAMP): benches/pinocchio/cppadcg/requirements.txt $(PIN_BENCH_STAMP)
	$(PY) -m pip install --quiet --disable-pip-version-check -r benches/pinocchio/cppadcg/requirements.txt
	@touch $@
PIN_CG_DIR  = $(abspath $(BENCH_TARGET))/pinocchio-cppadcg
# The flags of benches/pinocchio/build.rs: -O3, the baseline target, NDEBUG, pinocchio's cmake definitions
# (and quiet about its headers' deprecations).
PIN_CG_CXXFLAGS = -O3 -DNDEBUG -std=c++17 -Wno-deprecated-declarations -I$(PIN_PREFIX)/include -I$(PIN_PREFIX)/include/eigen3 \
  -I$(PIN_PREFIX)/include/urdfdom_headers -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_WITH_URDFDOM
# G²·Jm per joint if the robot file turns the armature on, else 0 (what the generated B includes).
PIN_ARMATURE = $(shell $(PY) -c 'import sys, tomllib; r = tomllib.load(open(sys.argv[1], "rb")); \
  print(",".join(str(l["gear_ratio"] ** 2 * l["motor_inertia"] if r["armature"] else 0.0) for l in r["links"]))' $(1))
pinocchio-cppadcg-bench: $(PIN_CG_STAMP)
	@mkdir -p $(PIN_CG_DIR)
	$(PYTHON) benches/report.py time --into $(BENCH_TIMINGS) pinocchio_cppadcg_host_build -- \
	  c++ $(PIN_CG_CXXFLAGS) benches/pinocchio/cppadcg/cppadcg_bench.cpp -o $(PIN_CG_DIR)/cppadcg_bench \
	  -L$(PIN_PREFIX)/lib -Wl,-rpath,$(PIN_PREFIX)/lib -lpinocchio_parsers -lpinocchio_default -lcppad_lib -ldl
	$(PIN_CG_DIR)/cppadcg_bench ur5 $(abspath codegen/robots/urdf/ur5_robot.urdf) tool0 \
	  $(call PIN_ARMATURE,codegen/robots/ur5.toml) $(PIN_CG_DIR) $(abspath $(BENCH_TARGET))/pinocchio-cppadcg-ur5.json
	$(PIN_CG_DIR)/cppadcg_bench puma560 $(abspath tests/data/puma560.urdf) link6 \
	  $(call PIN_ARMATURE,codegen/robots/puma560.toml) $(PIN_CG_DIR) $(abspath $(BENCH_TARGET))/pinocchio-cppadcg-puma560.json

## python-example: the README's figures drawn with matplotlib from `surfnav.run` (examples/python/figures.py,
## its pinned matplotlib in examples/python/requirements.txt) into out/python-figures/.
python-example: python-install
	$(PY) -m pip install --quiet --disable-pip-version-check -r examples/python/requirements.txt
	$(PY) examples/python/figures.py out/python-figures

lint:
	$(CARGO) clippy $(WORKSPACE) --all-targets --profile $(TEST_PROFILE) -- -D warnings
	$(CARGO) clippy -p surfnav-core --lib --no-default-features --profile $(TEST_PROFILE) -- -D warnings
	$(CARGO) clippy -p surfnav-python --profile $(TEST_PROFILE) -- -D warnings

## run: the paper's scenario end to end.
run:
	$(CARGO) run --release -- run

## figures: rerun the paper's scenario and the force loop's stiffness cases (examples/force_stiffness.rs),
## and refresh the figures the README shows (replay.png: a screenshot of the replay page in headless Chromium).
FIGURES := scene_3d scene_3d_surface position joints tracking_error normal_force
figures:
	$(CARGO) run --release -- run --out out/paper
	$(CARGO) run --release --example force_stiffness -- out/force_stiffness
	mkdir -p docs/figures
	for f in $(FIGURES); do cp out/paper/$$f.png docs/figures/; done
	cp out/force_stiffness/force_stiffness.png docs/figures/
	$(MAKE) --no-print-directory chromium
	$(CARGO) run --release --example replay_screenshot -- out/paper/replay.html docs/figures/replay.png

## bench: generated vs hand-written vs CasADi's C vs Pinocchio (criterion: benches/dynamics.rs, benches/control_step.rs),
## the latency of one control step (examples/latency.rs), its profile (make profile; skipped without perf), the
## release build time of the generated crate and
## the codegen time (into a temporary folder: the tree is untouched), written to BENCHMARKS.md.
# Everything lands in cargo's target directory: criterion/, latency.json, bench-timings.json.
BENCH_TARGET   = $(or $(CARGO_TARGET_DIR),target)
BENCH_TIMINGS  = $(BENCH_TARGET)/bench-timings.json
# Short but stable: each benchmark's median moves by a few per cent between runs with these.
CRITERION_ARGS ?= --warm-up-time 1 --measurement-time 3
bench: $(STAMP) $(PIN_BENCH_STAMP)
	@mkdir -p $(BENCH_TARGET) && rm -f $(BENCH_TIMINGS) $(BENCH_TARGET)/profile.md && touch $(BENCH_TARGET)/bench-start
	SURFNAV_PINOCCHIO_PREFIX=$(PIN_PREFIX) $(CARGO) bench --features casadi-c,pinocchio \
	  --bench dynamics --bench control_step -- $(CRITERION_ARGS)
	$(CARGO) run --release --features casadi-c --example latency -- --out $(BENCH_TARGET)/latency.json
	-$(MAKE) --no-print-directory profile
	$(CARGO) clean --release -p surfnav-generated
	$(PYTHON) benches/report.py time --into $(BENCH_TIMINGS) generated_release_build -- \
	  $(CARGO) build --release -p surfnav-generated
	$(CARGO) build --quiet --profile $(TEST_PROFILE) -p surfnav-codegen
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	$(PYTHON) benches/report.py time --into $(BENCH_TIMINGS) codegen_build_py -- \
	  $(PY) codegen/build.py --out-tapes "$$tmp/tapes" --out-c "$$tmp/casadi_c" && \
	$(PYTHON) benches/report.py time --into $(BENCH_TIMINGS) codegen_render -- \
	  $(CARGO) run --quiet --profile $(TEST_PROFILE) -p surfnav-codegen -- \
	  render --tapes "$$tmp/tapes" --out "$$tmp/generated"
	$(PYTHON) benches/report.py write --target $(BENCH_TARGET) --timings $(BENCH_TIMINGS) \
	  --since $(BENCH_TARGET)/bench-start --criterion-args "$(CRITERION_ARGS)" --out BENCHMARKS.md

## sweep: the convergence sweeps of SWEEP.md, SWEEP_N starts each (seed SWEEP_SEED), with the release binary,
## each into out/sweep-<name>/; then benches/sweep_report.py writes SWEEP.md from their summary.json and copies
## each figure of the starts (success_by_start.png) to docs/figures/sweep-<name>.png. Try it small first:
## `make sweep SWEEP_N=40`. A start in a cell where no random target is reachable costs up to 50 inverse
## kinematics solves before it is recorded target-refused: the random-target sweep is the slowest (about half
## its starts are target-refused; 0.35 s of wall time per start on 2 cores, an hour for 10⁴), so its N is
## SWEEP_RANDOM_N, SWEEP_N unless given. Each sweep's table is kept in out/sweep-<name>.txt. A sweep in which some start collided exits
## 1 with everything written: a result for the page, not an error of make.
SWEEP_N    ?= 10000
SWEEP_RANDOM_N ?= $(SWEEP_N)
SWEEP_SEED ?= 1
SWEEP_OUT  ?= out
SWEEP_BIN   = $(BENCH_TARGET)/release/surfnav
# name, N, then the arguments: the scenario (none: the paper's, embedded) and the flags.
SWEEPS = "paper-cell $(SWEEP_N) --in-target-cell" \
         "paper-cell-random $(SWEEP_RANDOM_N) --in-target-cell --random-targets" \
         "paper-all-cells $(SWEEP_N)" \
         "other-target-cell $(SWEEP_N) scenarios/other_target.toml --in-target-cell" \
         "moved-obstacles-cell $(SWEEP_N) scenarios/moved_obstacles.toml --in-target-cell" \
         "stiff-surface-cell $(SWEEP_N) scenarios/stiff_surface.toml --in-target-cell" \
         "ur5-melon-cell $(SWEEP_N) scenarios/ur5_melon.toml --in-target-cell" \
         "ur3-melon-cell $(SWEEP_N) scenarios/ur3_melon.toml --in-target-cell" \
         "ur10-melon-cell $(SWEEP_N) scenarios/ur10_melon.toml --in-target-cell"
# SWEEP_ONLY: names of SWEEPS to rerun (e.g. `make sweep SWEEP_ONLY="ur5-melon-cell"`); the page keeps the
# other sweeps' sections as they were, each with the commit it ran at.
SWEEP_ONLY ?=
sweep:
	$(CARGO) build --release
	@mkdir -p $(SWEEP_OUT) && set -e; dirs=; for spec in $(SWEEPS); do \
	  set -- $$spec; name=$$1; n=$$2; shift 2; \
	  if [ -n "$(SWEEP_ONLY)" ] && ! echo " $(SWEEP_ONLY) " | grep -q " $$name "; then continue; fi; \
	  dirs="$$dirs $(SWEEP_OUT)/sweep-$$name"; \
	  echo "surfnav sweep $$* --n $$n --seed $(SWEEP_SEED) --out $(SWEEP_OUT)/sweep-$$name"; \
	  code=0; $(SWEEP_BIN) sweep "$$@" --n $$n --seed $(SWEEP_SEED) --out $(SWEEP_OUT)/sweep-$$name \
	    > $(SWEEP_OUT)/sweep-$$name.txt || code=$$?; \
	  head -n 24 $(SWEEP_OUT)/sweep-$$name.txt; \
	  if [ $$code -gt 1 ]; then exit $$code; fi; \
	done; \
	if [ -z "$$dirs" ]; then echo "make sweep: SWEEP_ONLY names none of SWEEPS: $(SWEEP_ONLY)"; exit 2; fi; \
	$(PYTHON) benches/sweep_report.py --out SWEEP.md --figures docs/figures $(if $(SWEEP_ONLY),--keep-others) $$dirs

clean-venv:
	rm -rf $(VENV)

## profile: where the time of a control step (per mode) and of a simulated run goes (benches/profile.py:
## `perf record` with DWARF call graphs over examples/profile.rs), into $(BENCH_TARGET)/profile.md and .json,
## which `make bench` puts into BENCHMARKS.md. Needs perf (Debian's linux-perf).
.PHONY: profile
profile:
	@command -v perf >/dev/null || { echo "make profile: perf not found (Debian: apt-get install linux-perf)"; exit 2; }
	$(CARGO) build --release --example profile
	$(PYTHON) benches/profile.py --binary $(BENCH_TARGET)/release/examples/profile --target $(BENCH_TARGET)

## vendor-three: the three.js files every replay.html embeds (vendor/three/README.md), from the npm package at
## THREE_VERSION (`npm pack`: the registry's tarball, no install), into vendor/three/.
THREE_VERSION := 0.185.1
.PHONY: vendor-three
vendor-three:
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	(cd "$$tmp" && npm pack --silent three@$(THREE_VERSION) >/dev/null && tar xzf three-$(THREE_VERSION).tgz) && \
	cp "$$tmp/package/build/three.core.min.js" "$$tmp/package/build/three.module.min.js" \
	  "$$tmp/package/examples/jsm/controls/OrbitControls.js" "$$tmp/package/LICENSE" vendor/three/ && \
	echo "vendor/three: three@$(THREE_VERSION)"
