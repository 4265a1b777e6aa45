//! Compiles the C++ shim (`shim/surfnav_pinocchio.cpp`) against pip's Pinocchio into a shared library that
//! the crate links.
//!
//! The prefix is `SURFNAV_PINOCCHIO_PREFIX`: the `cmeel.prefix` folder of a Python environment with
//! `benches/pinocchio/requirements.txt` installed (the Makefile's `make bench` and `make pinocchio-bench-test`
//! set it to `.venv`'s).
//!
//! Flags, for a fair comparison with the generated Rust: `-O3`, and no `-march=native` or other target flag,
//! as for CasADi's C (`benches/casadi-c/build.rs`): cc passes `-march=x86-64` for rustc's default target
//! CPU, so Pinocchio's algorithms, compiled here from its headers, get the baseline x86-64 target (SSE2, no
//! AVX, no FMA) the generated Rust gets. `PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION` is not defined on purpose:
//! with it the calls would go to the wheel's precompiled instances, built with flags that are not ours. No
//! `-ffast-math`. Only the URDF parser runs from the wheel's libraries, once, outside any timed call.
//!
//! Why a shared library: cargo does not pass a dependency's `rustc-link-arg` (an rpath) to the dependent's
//! bench and test binaries. So the rpath to the prefix's libraries lives in the shim's own library, whose
//! soname is its absolute path: a binary linking it records that path and needs no `LD_LIBRARY_PATH`.

use std::env;
use std::path::{Path, PathBuf};
use std::process::Command;

const PREFIX_VAR: &str = "SURFNAV_PINOCCHIO_PREFIX";

fn main() {
    println!("cargo:rerun-if-env-changed={PREFIX_VAR}");
    let prefix = PathBuf::from(env::var_os(PREFIX_VAR).unwrap_or_else(|| {
        panic!(
            "{PREFIX_VAR} is not set: it must name the cmeel.prefix folder of a Python environment with pip's \
             pin (tests/pinocchio/requirements.txt and benches/pinocchio/requirements.txt), e.g. \
             .venv/lib/python3.11/site-packages/cmeel.prefix; `make bench` and `make pinocchio-bench-test` \
             install them and set it"
        )
    }));
    let prefix = prefix
        .canonicalize()
        .unwrap_or_else(|e| panic!("{PREFIX_VAR}={}: {e}", prefix.display()));
    let include = prefix.join("include");
    let lib = prefix.join("lib");
    for needed in [
        include.join("pinocchio/algorithm/crba.hpp"),
        include.join("eigen3/Eigen/Core"),
        include.join("urdfdom_headers/urdf_model/model.h"),
        lib.join("libpinocchio_parsers.so"),
    ] {
        assert!(
            needed.exists(),
            "{PREFIX_VAR}={}: no {}; install tests/pinocchio/requirements.txt and \
             benches/pinocchio/requirements.txt into that environment",
            prefix.display(),
            needed.display()
        );
    }

    let shim = Path::new(env!("CARGO_MANIFEST_DIR")).join("shim/surfnav_pinocchio.cpp");
    println!("cargo:rerun-if-changed={}", shim.display());
    let mut build = cc::Build::new();
    build
        .cpp(true)
        .file(&shim)
        .include(&include)
        .include(include.join("eigen3"))
        .include(include.join("urdfdom_headers"))
        .flag("-std=c++17")
        .opt_level(3)
        // As in benches/casadi-c/build.rs: kept when CRATE_CC_NO_DEFAULTS drops opt_level's.
        .flag("-O3")
        // What pinocchio's cmake config gives every user of its headers (pinocchioTargets.cmake).
        .define("BOOST_MPL_LIMIT_LIST_SIZE", "30")
        .define("BOOST_MPL_LIMIT_VECTOR_SIZE", "30")
        .define("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None)
        .define("BOOST_FUSION_INVOKE_MAX_ARITY", "12")
        .define("PINOCCHIO_WITH_URDFDOM", None)
        // A release build, as Pinocchio's own (cmake's Release): without it every call would run its
        // `assert(model.check(data))` and Eigen's index checks.
        .define("NDEBUG", None)
        .define("PINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION", "3")
        .define("PINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION", "0")
        .define("PINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION", "0")
        // Boost's and Pinocchio's headers warn under -Wextra; none of it is this shim's.
        .warnings(false)
        // Line tables would only slow the compile; frame pointers would cost the C++ a register (rustc
        // omits them on this target), as in benches/casadi-c/build.rs.
        .debug(false)
        .force_frame_pointer(false)
        .pic(true);
    let objects = build.compile_intermediates();

    let out = PathBuf::from(env::var_os("OUT_DIR").expect("OUT_DIR"));
    let library = out.join("libsurfnav_pinocchio_shim.so");
    let compiler = build.get_compiler();
    let status = Command::new(compiler.path())
        .arg("-shared")
        .arg("-o")
        .arg(&library)
        .args(&objects)
        .arg(format!("-Wl,-soname,{}", library.display()))
        .arg(format!("-L{}", lib.display()))
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .args(["-lpinocchio_parsers", "-lpinocchio_default"])
        .status()
        .unwrap_or_else(|e| panic!("{}: {e}", compiler.path().display()));
    assert!(
        status.success(),
        "linking {} failed: {status}",
        library.display()
    );
    println!("cargo:rustc-link-search=native={}", out.display());
    println!("cargo:rustc-link-lib=dylib=surfnav_pinocchio_shim");
}
