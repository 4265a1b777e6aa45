//! Formatting rendered Rust with rustfmt, so that the output is what `cargo fmt` would leave and the same,
//! byte for byte, on every run.

use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};

use crate::error::Error;

/// Formats `source` with `rustfmt --edition 2024 --emit stdout`, run in `dir`, so that it finds the
/// `rustfmt.toml` that `cargo fmt` would use for files there. The `RUSTFMT` environment variable overrides
/// the binary, as it does for cargo.
///
/// # Errors
///
/// rustfmt cannot be started or rejects the source; `file` names the file in the message.
pub fn format(source: &str, file: &str, dir: &Path) -> Result<String, Error> {
    let fail = |message: String| Error::Rustfmt {
        file: file.to_owned(),
        message,
    };
    let rustfmt = std::env::var_os("RUSTFMT").unwrap_or_else(|| "rustfmt".into());
    let mut child = Command::new(&rustfmt)
        .args(["--edition", "2024", "--emit", "stdout"])
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| fail(format!("cannot run `{}`: {e}", rustfmt.to_string_lossy())))?;
    // Write from another thread: rustfmt may fill its output pipe before it has read all of a large file.
    let mut stdin = child
        .stdin
        .take()
        .ok_or_else(|| fail("no stdin".to_owned()))?;
    let (written, output) = std::thread::scope(|scope| {
        let writer = scope.spawn(move || stdin.write_all(source.as_bytes()));
        let output = child.wait_with_output();
        (writer.join(), output)
    });
    let output = output.map_err(|e| fail(e.to_string()))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        let first = stderr
            .lines()
            .find(|l| !l.trim().is_empty())
            .unwrap_or("no message");
        return Err(fail(format!("{} ({first})", output.status)));
    }
    written
        .map_err(|_| fail("the thread writing to rustfmt panicked".to_owned()))?
        .map_err(|e| fail(e.to_string()))?;
    String::from_utf8(output.stdout).map_err(|e| fail(e.to_string()))
}
