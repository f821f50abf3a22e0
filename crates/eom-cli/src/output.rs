//! Where the output of a command goes: standard output, or a path written through.
//!
//! A path is written the way a user expects of `-o`:
//!
//! - `-` is standard output;
//! - a regular file (or a name that does not exist yet) is replaced atomically: a temporary
//!   file in the same directory is filled, synced, given the old file's owner and mode,
//!   and renamed over it, so a reader sees the old contents or the new, never a part;
//! - a symbolic link is followed, through chains and relative links, and the file it
//!   finally names is replaced that way (a dangling link creates its target); the link
//!   stays;
//! - anything else (a device such as `/dev/null`, a FIFO, a terminal) is opened and written
//!   directly, as a shell's `>` would, and is never replaced; so is what a link of /proc
//!   names (`/dev/stdout`, `/dev/fd/3`): an open file, appended to if it is a regular one.
//!
//! Writing to a closed standard output (`eom … | head`) is not an error; writing to a
//! closed standard error is ignored, so neither makes eom panic or change its exit status.

use std::fs::{self, File, Metadata, OpenOptions};
use std::io::{self, ErrorKind, Write};
use std::path::{Path, PathBuf};

use crate::Failure;

/// Whether `path` is `-`, standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Writes `text` to `path` (see the module documentation), or to standard output for
/// `None` and `-`.
pub fn write_output(path: Option<&Path>, text: &str) -> Result<(), Failure> {
    match path {
        None => print(text.as_bytes()),
        Some(path) => write_file(path, "", text.as_bytes()),
    }
}

/// Writes `bytes` to `path` (see the module documentation; `-` is standard output). On an
/// error a file being replaced keeps its contents, no temporary file is left behind, and
/// the message names `path` (`what` says what it is, e.g. `"the plot "`).
pub fn write_file(path: &Path, what: &str, bytes: &[u8]) -> Result<(), Failure> {
    if is_stdout(path) {
        return print(bytes);
    }
    write_path(path, bytes).map_err(|e| {
        let through = match &e.target {
            Some(target) if target != path => format!(" (a link to {})", target.display()),
            _ => String::new(),
        };
        Failure::Other(anyhow::anyhow!(
            "cannot write {what}{}{through}: {}",
            path.display(),
            e.error
        ))
    })
}

/// Writes `bytes` to standard output. A closed pipe (`eom … | head`) is not an error worth
/// reporting; any other failure (a full disk behind `>`) is.
pub fn print(bytes: &[u8]) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != ErrorKind::BrokenPipe => {
            Err(Failure::Other(anyhow::anyhow!("cannot write to standard output: {e}")))
        }
        _ => Ok(()),
    }
}

/// Writes `text` to standard error, ignoring failures: a closed standard error leaves no
/// way to report anything, and must not change the exit status.
pub fn eprint(text: &str) {
    let mut err = io::stderr().lock();
    let _ = err.write_all(text.as_bytes()).and_then(|()| err.flush());
}

/// Why writing a path failed, and the file that was finally named (when known).
struct WriteError {
    target: Option<PathBuf>,
    error: String,
}

impl WriteError {
    fn new(target: Option<&Path>, error: impl ToString) -> Self {
        WriteError { target: target.map(Path::to_path_buf), error: error.to_string() }
    }
}

/// Links followed at most (Linux's own limit, `ELOOP`).
const MAX_LINKS: usize = 40;

fn write_path(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    // What the path names in the end, all links followed by the system.
    let named = match fs::metadata(path) {
        Ok(m) => Some(m),
        Err(e) if e.kind() == ErrorKind::NotFound => None,
        Err(e) => return Err(WriteError::new(None, e)),
    };
    if let Some(m) = &named
        && !m.file_type().is_file()
    {
        // A device, FIFO, socket or directory: written in place (a directory or a
        // socket refuses, with the system's message).
        return write_directly(path, bytes, false).map_err(|e| WriteError::new(None, e));
    }
    match final_name(path).map_err(|e| WriteError::new(None, e))? {
        // Nothing there yet (or a dangling link): the file the links name is created.
        Final::Name(target) => replace(&target, bytes, named.as_ref()),
        // A link of /proc to an open file (`-o /dev/stdout > file`) names that open file,
        // not a path: it is appended to, like the shell's open file, not replaced.
        Final::Open => write_directly(path, bytes, true).map_err(|e| WriteError::new(None, e)),
    }
}

/// Where a chain of symbolic links ends.
enum Final {
    /// A name that is not a link, or does not exist.
    Name(PathBuf),
    /// A link in /proc (`/dev/stdout` leads to `/proc/self/fd/1`): what it names is an
    /// open file, whose path may be another file's by now.
    Open,
}

/// The name that `path` finally stands for: symbolic links followed one by one (a
/// relative link is relative to the directory that holds it) up to the first name that is
/// not a link or does not exist.
fn final_name(path: &Path) -> io::Result<Final> {
    let mut name = path.to_path_buf();
    for _ in 0..=MAX_LINKS {
        match fs::symlink_metadata(&name) {
            Ok(m) if m.file_type().is_symlink() => {
                let dir = match name.parent() {
                    Some(d) if d.as_os_str().is_empty() => Path::new("."),
                    Some(d) => d,
                    None => Path::new("/"),
                };
                if fs::canonicalize(dir).is_ok_and(|d| d.starts_with("/proc")) {
                    return Ok(Final::Open);
                }
                let link = fs::read_link(&name)?;
                name = match name.parent() {
                    Some(d) if link.is_relative() => d.join(link),
                    _ => link,
                };
            }
            Ok(_) => return Ok(Final::Name(name)),
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(Final::Name(name)),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other(format!("more than {MAX_LINKS} levels of symbolic links")))
}

/// Opens `path` for writing without creating or replacing it and writes `bytes` (appended
/// for a regular file reached through an open file's link).
fn write_directly(path: &Path, bytes: &[u8], append: bool) -> io::Result<()> {
    let mut file = OpenOptions::new().write(true).append(append).open(path)?;
    file.write_all(bytes)?;
    file.flush()
}

/// Replaces the file `target` atomically by one holding `bytes`, with the owner and mode
/// of `old` (the file replaced, `None` if there is none).
fn replace(target: &Path, bytes: &[u8], old: Option<&Metadata>) -> Result<(), WriteError> {
    let err = |what: &str, e: io::Error| WriteError::new(Some(target), format!("{what}{e}"));
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let (tmp, mut file) = temporary(dir, &name, old)
        .map_err(|e| err(&format!("cannot create a temporary file in {}: ", dir.display()), e))?;
    let filled = (|| {
        file.write_all(bytes)?;
        if let Some(old) = old {
            keep_owner_and_mode(&file, old)?;
        }
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, target)
    })();
    filled.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        err("", e)
    })
}

/// A new file beside the target, named after it (`.<name>.tmp<pid>.<k>`), never one that
/// exists. Replacing `old`, it is made with no more permissions than `old` has, so that
/// the contents are never readable by more users than before.
fn temporary(dir: &Path, name: &str, old: Option<&Metadata>) -> io::Result<(PathBuf, File)> {
    let mut options = OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    if let Some(old) = old {
        use std::os::unix::fs::{MetadataExt, OpenOptionsExt};
        options.mode(old.mode() & 0o777);
    }
    #[cfg(not(unix))]
    let _ = old;
    let mut k = 0u32;
    loop {
        let tmp = dir.join(format!(".{name}.tmp{}.{k}", std::process::id()));
        match options.open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == ErrorKind::AlreadyExists && k < 100 => k += 1,
            Err(e) => return Err(e),
        }
    }
}

/// Gives `file` the owner (where permitted: root may give any, others only a group they
/// belong to) and then the permissions of `old` (after the owner: changing it clears
/// set-id bits).
fn keep_owner_and_mode(file: &File, old: &Metadata) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{MetadataExt, fchown};
        let new = file.metadata()?;
        if (new.uid(), new.gid()) != (old.uid(), old.gid())
            && fchown(file, Some(old.uid()), Some(old.gid())).is_err()
        {
            let _ = fchown(file, None, Some(old.gid()));
        }
    }
    file.set_permissions(old.permissions())
}
