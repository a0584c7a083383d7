//! Where results go: stdout, or a file written atomically (a temporary file
//! in the same folder, renamed over the target when complete), and a
//! streaming sink for studies whose rows arrive one by one.
//!
//! A target file is never turned against the user: it must be a regular
//! file or absent (a symbolic link, a directory, a FIFO, a device or a
//! socket is refused, exit status 2, before any work); the temporary file
//! beside it is created exclusively (`O_EXCL`) under a random name; an
//! existing file keeps its permissions (a new one gets 0644); a temporary
//! file still pending when the process gets SIGINT, SIGTERM or SIGHUP is
//! removed before the process dies of the signal. A failed write is an
//! I/O error naming the file (exit status 1).

use crate::load::CliError;
use aeroplate::Error;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// Temporary files to remove if a terminating signal arrives.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static HANDLER: OnceLock<()> = OnceLock::new();

/// Remove every pending temporary file, then die of `sig` as if unhandled.
fn on_signal(sig: i32) {
    if let Ok(list) = PENDING.lock() {
        for p in list.iter() {
            let _ = std::fs::remove_file(p);
        }
    }
    let _ = signal_hook::low_level::emulate_default_handler(sig);
    std::process::exit(128 + sig);
}

/// Install (once) the thread that cleans up on SIGINT, SIGTERM and SIGHUP.
fn install_handler() {
    HANDLER.get_or_init(|| {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
            std::thread::spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    on_signal(sig);
                }
            });
        }
    });
}

fn register(path: &Path) {
    install_handler();
    if let Ok(mut list) = PENDING.lock() {
        list.push(path.to_path_buf());
    }
}

fn unregister(path: &Path) {
    if let Ok(mut list) = PENDING.lock() {
        list.retain(|p| p != path);
    }
}

/// Every file `aeroplate reproduce` writes into its `--output-dir`.
pub const REPRODUCE_FILES: &[&str] = &[
    "table1.csv",
    "table1.svg",
    "fig3.csv",
    "fig3.svg",
    "fig4.csv",
    "fig4.svg",
    "fig5.csv",
    "fig5.svg",
    "fig6.csv",
    "fig6.svg",
    "fig7.csv",
    "fig7.svg",
    "fig8.csv",
    "fig8.svg",
    "fig9.csv",
    "fig9.svg",
    "fig10.csv",
    "fig10.svg",
    "fig11.csv",
    "fig11.svg",
    "fig12.csv",
    "fig12.svg",
    "fig13.csv",
    "fig13.svg",
    "fig14.csv",
    "fig14.svg",
    "fig15.csv",
    "fig15.svg",
    "report.md",
];

/// [`check_target`] on every file `names` in `dir`, before any is written:
/// one that is not a regular file or absent refuses the whole run.
pub fn check_targets(dir: &Path, names: &[&str], key: &str) -> Result<(), CliError> {
    names.iter().try_for_each(|name| check_target(&dir.join(name), key))
}

/// Refuse (exit status 2, naming `key` and the path) a target that is not
/// a regular file or absent: a symbolic link, a directory, a FIFO, a
/// device or a socket. Called before any work and again before writing.
pub fn check_target(path: &Path, key: &str) -> Result<(), CliError> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(CliError::io(path, e)),
    };
    let t = meta.file_type();
    if t.is_file() {
        return Ok(());
    }
    let what = if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a directory"
    } else {
        special_kind(&t)
    };
    Err(CliError::from(Error::invalid(
        key,
        path.display(),
        format!("is {what}: aeroplate writes only to a regular file or a new name; remove it or choose another"),
    )))
}

#[cfg(unix)]
fn special_kind(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &std::fs::FileType) -> &'static str {
    "not a regular file"
}

/// The folder a temporary file for `path` goes in (`.` for a bare name).
fn dir_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A new temporary file for `path` (after [`check_target`]): in its folder,
/// created exclusively under a random name `.NAME.XXXXXX.partial` (then
/// `suffix`, e.g. `.png` for a writer that goes by the extension), and
/// removed if a terminating signal arrives before [`publish`].
pub fn temp_for(path: &Path, key: &str, suffix: &str) -> Result<tempfile::NamedTempFile, CliError> {
    check_target(path, key)?;
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "aeroplate".into());
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(&format!(".partial{suffix}"))
        .tempfile_in(dir_of(path))
        .map_err(|e| CliError::io(path, e))?;
    register(tmp.path());
    Ok(tmp)
}

/// The report of a large-deflection command (`lco`, `postbuckling`,
/// `chart`) in the case's format: pretty JSON of the core's report, or the
/// command's CSV or table text, written to `--output` or stdout; its plot
/// first, when `--plot` asks for one (`title` after the preset's name).
pub fn emit<T: serde::Serialize>(
    case: &crate::CaseArgs,
    report: &T,
    plot: Option<&Path>,
    title: &str,
    panel: impl Fn(&str, &T) -> (crate::plot::Panel, Vec<crate::plot::Stroke>),
    csv: impl Fn(&T) -> String,
    table: impl Fn(&T) -> String,
) -> Result<(), CliError> {
    if let Some(p) = plot {
        let title = case.preset.as_deref().map(|n| format!("{n}: {title}")).unwrap_or(title.to_string());
        let (panel, strokes) = panel(&title, report);
        crate::plot::render_styled(p, &[panel], &[strokes])?;
    }
    let text = match case.format {
        crate::Format::Json => format!("{:#}\n", crate::report::to_json(report)),
        crate::Format::Csv => csv(report),
        crate::Format::Table => table(report),
    };
    write_all(case.output.as_deref(), &text)
}

/// Write `text` to `path` atomically, or to stdout when `path` is `None`.
pub fn write_all(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    match path {
        None => write_stdout(text),
        Some(p) => write_file(p, text.as_bytes(), "--output"),
    }
}

fn write_stdout(text: &str) -> Result<(), CliError> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|_| out.flush()).map_err(|e| CliError::io(Path::new("-"), e))
}

/// Write `bytes` to `path` atomically (temporary file beside it, then rename).
pub fn write_file(path: &Path, bytes: &[u8], key: &str) -> Result<(), CliError> {
    let mut tmp = temp_for(path, key, "")?;
    if let Err(e) = tmp.write_all(bytes).and_then(|_| tmp.flush()) {
        unregister(tmp.path());
        return Err(CliError::io(path, e));
    }
    publish(tmp, path, key)
}

/// Rename a finished temporary file onto `path` (checked again to be a
/// regular file or absent), with the permissions of the file it replaces,
/// or 0644 for a new one (a temporary file is created owner-only).
pub fn publish(tmp: tempfile::NamedTempFile, path: &Path, key: &str) -> Result<(), CliError> {
    let tmp_path = tmp.path().to_path_buf();
    let result = (|| {
        check_target(path, key)?;
        let perms = match std::fs::metadata(path) {
            Ok(m) => Some(m.permissions()),
            Err(_) => new_file_permissions(),
        };
        if let Some(perms) = perms {
            tmp.as_file().set_permissions(perms).map_err(|e| CliError::io(path, e))?;
        }
        tmp.persist(path).map_err(|e| CliError::io(path, e.error))?;
        Ok(())
    })();
    unregister(&tmp_path);
    result
}

#[cfg(unix)]
fn new_file_permissions() -> Option<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt;
    Some(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn new_file_permissions() -> Option<std::fs::Permissions> {
    None
}

/// A sink for rows that arrive over time. To stdout, each row is flushed
/// as it is written; to a file, rows go to a random-named temporary file
/// in its folder (flushed row by row; removed on SIGINT, SIGTERM or
/// SIGHUP) that is renamed to the file when the run completes.
pub struct Stream {
    target: Option<(PathBuf, tempfile::NamedTempFile)>,
}

impl Stream {
    /// Open the sink (`None`: stdout).
    pub fn open(path: Option<&Path>) -> Result<Stream, CliError> {
        let target = match path {
            None => None,
            Some(p) => Some((p.to_path_buf(), temp_for(p, "--output", "")?)),
        };
        Ok(Stream { target })
    }

    /// Write and flush one piece of output.
    pub fn write(&mut self, text: &str) -> Result<(), CliError> {
        match &mut self.target {
            None => write_stdout(text),
            Some((p, f)) => f.write_all(text.as_bytes()).and_then(|_| f.flush()).map_err(|e| CliError::io(p, e)),
        }
    }

    /// Complete the output: rename the temporary file to the target.
    pub fn finish(mut self) -> Result<(), CliError> {
        if let Some((p, f)) = self.target.take() {
            if let Err(e) = f.as_file().sync_all() {
                unregister(f.path());
                return Err(CliError::io(&p, e));
            }
            publish(f, &p, "--output")?;
        }
        Ok(())
    }
}

impl Drop for Stream {
    fn drop(&mut self) {
        // An unfinished stream's temporary file is deleted by its own drop.
        if let Some((_, f)) = &self.target {
            unregister(f.path());
        }
    }
}
