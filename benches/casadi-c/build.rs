//! Compiles every `codegen/casadi_c/*.c` (CasADi's own C code of the functions `make codegen` builds) into one
//! static library, with `-O3`.
//!
//! No `-march=native` or other target flag here: the C gets the baseline x86-64 target that rustc compiles
//! the generated Rust for by default (SSE2, no AVX, no FMA; cc itself passes `-march=x86-64` when rustc's
//! target CPU is the default one, and follows a `-Ctarget-cpu` in RUSTFLAGS otherwise), so a benchmark
//! compares code generators, not instruction sets. Nor `-ffast-math`: the C keeps IEEE semantics, as the
//! Rust does.

use std::path::{Path, PathBuf};

fn main() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../codegen/casadi_c")
        .canonicalize()
        .expect("codegen/casadi_c: run `make codegen`");
    println!("cargo:rerun-if-changed={}", folder.display());
    let mut files: Vec<PathBuf> = std::fs::read_dir(&folder)
        .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "c"))
        .collect();
    assert!(
        !files.is_empty(),
        "{}: no CasADi C files; run `make codegen`",
        folder.display()
    );
    // Sorted, so the archive (and so the link) does not depend on the directory's order.
    files.sort();
    for file in &files {
        println!("cargo:rerun-if-changed={}", file.display());
    }
    cc::Build::new()
        .files(&files)
        .opt_level(3)
        // opt_level(3) is among cc's default flags, which CRATE_CC_NO_DEFAULTS drops; the explicit flag
        // stays. Only CFLAGS, passed after it, can override it, on purpose.
        .flag("-O3")
        // CasADi's entry points all take (arg, res, iw, w, mem) whether they use them or not: the
        // unused-parameter warnings of -Wextra would be printed for every function of every file.
        .flag_if_supported("-Wno-unused-parameter")
        // The UR5's Hessians are one function of 20 000 operations: gcc's variable tracking for their line
        // tables gives up on them with a note per file. Debug info only; the code is the same.
        .flag_if_supported("-fno-var-tracking-assignments")
        // cc keeps frame pointers whenever the profile has debug info (the release and bench profiles have
        // line tables), which costs the C a register; rustc omits them on this target either way.
        .force_frame_pointer(false)
        .compile("surfnav_casadi_c");
}
