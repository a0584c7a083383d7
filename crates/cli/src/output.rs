//! Where results go: stdout, or a file written atomically (a temporary file
//! in the same folder, renamed over the target when complete), and a
//! streaming sink for studies whose rows arrive one by one.

use crate::load::CliError;
use aeroplate::Error;
use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

fn io_error(key: &str, path: &Path, e: io::Error) -> CliError {
    if e.kind() == io::ErrorKind::BrokenPipe && key == "stdout" {
        // The reader closed the pipe (`aeroplate study ... | head`): what it
        // wanted has been written; stop quietly, as Unix tools do.
        std::process::exit(0);
    }
    CliError::from(Error::invalid(key, path.display(), format!("cannot write: {e}")))
}

/// Write `text` to `path` atomically, or to stdout when `path` is `None`.
pub fn write_all(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    match path {
        None => {
            let mut out = io::stdout().lock();
            out.write_all(text.as_bytes()).and_then(|_| out.flush()).map_err(|e| io_error("stdout", Path::new("-"), e))
        }
        Some(p) => write_file(p, text.as_bytes(), "--output"),
    }
}

/// Write `bytes` to `path` atomically (temporary file beside it, then rename).
pub fn write_file(path: &Path, bytes: &[u8], key: &str) -> Result<(), CliError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(&dir).map_err(|e| io_error(key, path, e))?;
    tmp.write_all(bytes).map_err(|e| io_error(key, path, e))?;
    publish(tmp, path).map_err(|e| io_error(key, path, e))
}

/// Rename a finished temporary file onto `path` with ordinary permissions
/// (a temporary file is created owner-only).
pub fn publish(tmp: tempfile::NamedTempFile, path: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file().set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// A sink for rows that arrive over time. To stdout, each row is flushed
/// as it is written; to a file, rows go to `FILE.partial` (flushed row by
/// row, so an interrupted run leaves every finished row there) and the
/// file is renamed to `FILE` when the run completes.
pub struct Stream {
    target: Option<(PathBuf, PathBuf, File)>,
}

impl Stream {
    /// Open the sink (`None`: stdout).
    pub fn open(path: Option<&Path>) -> Result<Stream, CliError> {
        let target = match path {
            None => None,
            Some(p) => {
                let mut partial = p.as_os_str().to_owned();
                partial.push(".partial");
                let partial = PathBuf::from(partial);
                let f = File::create(&partial).map_err(|e| io_error("--output", p, e))?;
                Some((p.to_path_buf(), partial, f))
            }
        };
        Ok(Stream { target })
    }

    /// Write and flush one piece of output.
    pub fn write(&mut self, text: &str) -> Result<(), CliError> {
        match &mut self.target {
            None => {
                let mut out = io::stdout().lock();
                out.write_all(text.as_bytes())
                    .and_then(|_| out.flush())
                    .map_err(|e| io_error("stdout", Path::new("-"), e))
            }
            Some((p, _, f)) => {
                f.write_all(text.as_bytes()).and_then(|_| f.flush()).map_err(|e| io_error("--output", p, e))
            }
        }
    }

    /// Complete the output: rename `FILE.partial` to `FILE`.
    pub fn finish(self) -> Result<(), CliError> {
        if let Some((p, partial, f)) = self.target {
            f.sync_all().map_err(|e| io_error("--output", &p, e))?;
            drop(f);
            std::fs::rename(&partial, &p).map_err(|e| io_error("--output", &p, e))?;
        }
        Ok(())
    }
}

/// Quote a CSV field when it needs it (comma, quote, newline).
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
