//! Atomic writes and stale temporary files.
//!
//! Every output file (table, plot, report) is written to a temporary file `.tmp-<pid>-<name>`
//! in its own directory, synced and renamed into place, so that a reader or a crash never
//! sees a half-written file. A run killed mid-write leaves its temporary file behind; the next
//! run in that directory removes it ([`remove_stale_temps`]).

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// An I/O error on a path.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct FileError {
    /// The path.
    pub path: PathBuf,
    /// The I/O error.
    pub source: std::io::Error,
}

/// A writer that keeps the first I/O error of the writer it wraps.
///
/// Encoders that write through a writer (polars' Parquet writer) report a failed write as
/// their own error ("Invalid thrift: transport error"), without the path or the cause; the
/// caller takes the kept error ([`KeepError::take_error`]) and reports it with its path.
#[derive(Debug)]
pub struct KeepError<W> {
    inner: W,
    error: Option<std::io::Error>,
}

impl<W> KeepError<W> {
    /// Wraps `inner`.
    pub fn new(inner: W) -> Self {
        Self { inner, error: None }
    }

    /// The wrapped writer.
    pub fn into_inner(self) -> W {
        self.inner
    }

    /// The first I/O error a write or flush returned, if any.
    pub fn take_error(&mut self) -> Option<std::io::Error> {
        self.error.take()
    }

    fn keep<T>(&mut self, r: std::io::Result<T>) -> std::io::Result<T> {
        r.map_err(|e| {
            let copy = std::io::Error::new(e.kind(), e.to_string());
            if self.error.is_none() {
                self.error = Some(e);
            }
            copy
        })
    }
}

impl<W: std::io::Write> std::io::Write for KeepError<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let r = self.inner.write(buf);
        self.keep(r)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let r = self.inner.flush();
        self.keep(r)
    }
}

/// A temporary path next to `path` whose name keeps `path`'s extension (image encoders pick
/// the format from it).
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
}

/// Moves a finished temporary file into place: fsync, rename, fsync the directory.
pub fn commit_temp(tmp: &Path, path: &Path) -> Result<(), std::io::Error> {
    File::open(tmp)?.sync_all()?;
    std::fs::rename(tmp, path)?;
    if let Some(dir) = path.parent() {
        // Persist the rename itself; directories cannot be opened for syncing on every
        // platform, so a failure here is not an error.
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// Writes `path` through a temporary file in the same directory and renames it into place,
/// so that readers never see a half-written file.
///
/// `write` fills the open file; `io` turns an I/O error of the temporary file into the
/// caller's error type.
pub fn write_atomically<E>(
    path: &Path,
    write: impl FnOnce(&mut File) -> Result<(), E>,
    io: impl Fn(std::io::Error) -> E + Copy,
) -> Result<(), E> {
    let tmp = temp_path(path);
    let result = (|| {
        let mut file = File::create(&tmp).map_err(io)?;
        write(&mut file)?;
        file.flush().map_err(io)?;
        drop(file);
        commit_temp(&tmp, path).map_err(io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The process id of a temporary file written by [`temp_path`]
/// (`.tmp-<pid>-<name>`), if `name` is one.
pub fn temp_file_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(".tmp-")?;
    let (pid, file) = rest.split_once('-')?;
    if file.is_empty() {
        return None;
    }
    pid.parse().ok()
}

/// Removes the temporary files (`.tmp-<pid>-*`) that a killed run left in `dir`: those whose
/// process no longer exists. Liveness is read from `/proc/<pid>`, so this only acts where
/// `/proc/self` exists (Linux); elsewhere, and for files of live processes (a concurrent run),
/// nothing is removed. Returns the removed paths, sorted. A missing `dir` has none.
pub fn remove_stale_temps(dir: &Path) -> Result<Vec<PathBuf>, FileError> {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() || !dir.is_dir() {
        return Ok(Vec::new());
    }
    let io = |source| FileError {
        path: dir.to_owned(),
        source,
    };
    let mut removed = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let entry = entry.map_err(io)?;
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temp_file_pid) else {
            continue;
        };
        if pid == std::process::id() || proc.join(pid.to_string()).exists() {
            continue;
        }
        let path = entry.path();
        match std::fs::remove_file(&path) {
            Ok(()) => removed.push(path),
            // Another run cleaned it up first.
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => return Err(FileError { path, source }),
        }
    }
    removed.sort();
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temp_names_carry_the_pid_and_the_extension() {
        assert_eq!(temp_file_pid(".tmp-123-fig04.parquet"), Some(123));
        assert_eq!(temp_file_pid(".tmp-123-"), None);
        assert_eq!(temp_file_pid(".tmp-x-fig04.parquet"), None);
        assert_eq!(temp_file_pid("fig04.parquet"), None);
        let tmp = temp_path(Path::new("/a/b.png"));
        assert_eq!(tmp.extension().and_then(|e| e.to_str()), Some("png"));
        let name = tmp.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        assert_eq!(temp_file_pid(name), Some(std::process::id()));
    }

    /// The writer's own error (kind and message) is kept for the caller, whatever the
    /// encoder above it makes of the copy it is given.
    #[test]
    fn keep_error_keeps_the_writers_first_error() {
        struct Full;
        impl std::io::Write for Full {
            fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
                Err(std::io::Error::new(
                    std::io::ErrorKind::StorageFull,
                    "disk full",
                ))
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let mut w = KeepError::new(Full);
        let copy = w.write(b"abc").unwrap_err();
        assert_eq!(copy.kind(), std::io::ErrorKind::StorageFull);
        assert!(w.write(b"d").is_err());
        let kept = w.take_error().unwrap();
        assert_eq!(kept.kind(), std::io::ErrorKind::StorageFull);
        assert_eq!(kept.to_string(), "disk full");
        assert!(w.take_error().is_none());
        assert!(w.flush().is_ok());
    }
}
