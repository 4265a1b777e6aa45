//! Writing a file whole or not at all.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::ReportError;

/// Tells apart the temporary files of concurrent writes by one process (the process id tells apart
/// processes).
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` through a temporary file in the same directory, renamed into place once it
/// is complete and synced: a reader, or a crash, sees the old file or the new one, never half of it. On
/// failure the temporary file is removed. Returns `path`.
pub(super) fn write(path: &Path, bytes: &[u8]) -> Result<PathBuf, ReportError> {
    let temporary = temporary_name(path);
    let result = write_then_rename(&temporary, path, bytes);
    if result.is_err() {
        // Nothing useful can be done if this fails too: the error that matters is the first one.
        let _ = fs::remove_file(&temporary);
    }
    result
        .map(|()| path.to_path_buf())
        .map_err(|error| ReportError::Write {
            path: path.to_path_buf(),
            error,
        })
}

fn write_then_rename(temporary: &Path, path: &Path, bytes: &[u8]) -> io::Result<()> {
    // `create_new`: never truncate someone else's file that happens to have the temporary name.
    let mut file = File::create_new(temporary)?;
    file.write_all(bytes)?;
    file.sync_all()?;
    drop(file);
    fs::rename(temporary, path)
}

/// `.NAME.PID.N.tmp` beside `path`: hidden, and in the same directory so that the rename stays on one
/// file system (and so is atomic).
fn temporary_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()))
}
