//! The project's venv (`.venv`, made by `make codegen`, always there within `make test`), for the tests that run
//! the code generator's Python scripts.

use std::path::{Path, PathBuf};
use std::process::Command;

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The venv's python if it can import `module`, else None (after saying why, so that the test passes).
pub fn python_with(module: &str) -> Option<PathBuf> {
    let python = Path::new(ROOT).join(".venv/bin/python");
    if !python.exists() {
        eprintln!("skipped: no {} (run `make codegen`)", python.display());
        return None;
    }
    let probe = Command::new(&python)
        .args(["-c", &format!("import {module}")])
        .output()
        .expect("run the venv's python");
    if !probe.status.success() {
        eprintln!("skipped: the venv has no {module} (run `make codegen-check`)");
        return None;
    }
    Some(python)
}
