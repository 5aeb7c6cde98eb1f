//! Every output either binary writes (the binary, `--emit`, the schema, `--trace`, `--plot`, and
//! a file rewritten in place) goes through [`Output`]: prepared before the work starts, so that a
//! path that cannot be written is refused before a long compile or flight, and finished at its
//! end. What a name becomes when prepared:
//!
//! - `-`, or a path naming this process's descriptor 1 (`/dev/stdout`, `/dev/fd/1`,
//!   `/proc/self/fd/1`): standard output.
//! - a path naming another descriptor of this process (`/dev/fd/N`, `/proc/self/fd/N`, a shell's
//!   process substitution `>(cmd)`): that descriptor, written through as the shell opened it (a
//!   pipe, a terminal, a file at its offset, `>>` appending); it must be open for writing.
//! - an existing file that is not a regular file, once symbolic links are followed (a character
//!   or block device, a FIFO, a socket): opened and written through, never replaced. A FIFO with
//!   no reader yet is opened when the output is first written, waiting for a reader then as a
//!   shell's `>` does; the check before the work never waits.
//! - a regular file, or a name not taken yet: written atomically at the end (a new file beside
//!   the target, then renamed over it; the old file's permissions are kept). A symbolic link is
//!   followed to its final target, which is replaced; the link stays. Prepared means the folder
//!   exists and a file can be created in it (a probe, created and removed at once, so that nothing
//!   is left behind if the run is interrupted), and the target is not one of the run's inputs.
//!
//! Refused when prepared (exit 2): a folder, a name written as one (`out/`), a dangling symbolic link or a loop of them, a folder
//! that does not exist or cannot be written in, a descriptor not open for writing, an input.
//!
//! A reader that goes away (`EPIPE`: `| head`) is [`OutputError::Closed`]: the binaries then end
//! quietly with status 0.

use std::fs::{File, Metadata};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

/// How many symbolic links are followed before a name is taken for a loop (Linux's limit).
const MAX_LINKS: usize = 40;

/// An output named on the command line, checked and ready to be written.
pub struct Output {
    /// The name as given, for messages.
    name: String,
    sink: Sink,
    /// What has been written, held until [`Output::finish`] for an atomic replacement.
    held: Vec<u8>,
}

enum Sink {
    Stdout,
    /// Written through: a device, a FIFO with a reader, a descriptor of ours.
    Through(File),
    #[cfg(unix)]
    Socket(std::os::unix::net::UnixStream),
    /// A FIFO that had no reader when prepared, opened (waiting for one) when first written.
    Fifo {
        path: PathBuf,
        file: Option<File>,
    },
    /// A regular file or a new one, replaced atomically: the final target of any links.
    Atomic {
        target: PathBuf,
        existing: Option<Metadata>,
    },
}

/// Why an output could not be written.
#[derive(Debug, PartialEq)]
pub enum OutputError {
    /// Its reader went away (a broken pipe): not a failure, the run ends quietly.
    Closed,
    Failed(String),
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OutputError::Closed => f.write_str("the reader of an output went away"),
            OutputError::Failed(message) => f.write_str(message),
        }
    }
}

impl From<OutputError> for String {
    fn from(e: OutputError) -> String {
        e.to_string()
    }
}

impl Output {
    /// Standard output.
    pub fn stdout() -> Output {
        Output {
            name: "-".to_string(),
            sink: Sink::Stdout,
            held: Vec::new(),
        }
    }

    /// Checks the output `name` (`-` for standard output) before the work, refusing one of the
    /// `inputs` (`-` is standard input) and whatever cannot be written (see the module's doc).
    pub fn prepare(name: &str, inputs: &[&str]) -> Result<Output, String> {
        if name == "-" {
            return Ok(Output::stdout());
        }
        Output::prepare_path(Path::new(name), inputs)
    }

    /// [`Output::prepare`] for a path (never standard output).
    pub fn prepare_path(path: &Path, inputs: &[&str]) -> Result<Output, String> {
        let name = path.display().to_string();
        let sink = match resolve(path, &name)? {
            Resolved::Descriptor(fd) => descriptor(fd, &name, inputs)?,
            Resolved::Special(target) => special(&target, &name)?,
            Resolved::File(_, Some(m)) if m.is_dir() => {
                return Err(format!("`{name}` is a folder"));
            }
            Resolved::File(target, Some(m)) if !m.is_file() => special(&target, &name)?,
            Resolved::File(target, existing) => {
                if let Some(m) = &existing {
                    refuse_input(&name, m, inputs)?;
                }
                probe(&target)?;
                Sink::Atomic { target, existing }
            }
        };
        Ok(Output {
            name,
            sink,
            held: Vec::new(),
        })
    }

    /// The name as given.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Standard output, by `-` or by a path naming it.
    pub fn is_stdout(&self) -> bool {
        matches!(self.sink, Sink::Stdout)
    }

    pub fn is_terminal(&self) -> bool {
        match &self.sink {
            Sink::Stdout => std::io::stdout().is_terminal(),
            Sink::Through(f) => f.is_terminal(),
            _ => false,
        }
    }

    /// Whether two outputs would write one file.
    pub fn same_as(&self, other: &Output) -> bool {
        match (&self.sink, &other.sink) {
            (Sink::Stdout, Sink::Stdout) => true,
            (Sink::Atomic { target: a, .. }, Sink::Atomic { target: b, .. }) => a == b,
            (Sink::Fifo { path: a, .. }, Sink::Fifo { path: b, .. }) => a == b,
            _ => false,
        }
    }

    /// Writes `bytes` and finishes.
    pub fn commit(mut self, bytes: &[u8]) -> Result<(), OutputError> {
        self.write_all(bytes).map_err(|e| self.error(e))?;
        self.finish()
    }

    /// Ends the output: a held file is written and renamed over its target; a stream is
    /// flushed (a FIFO nothing was written to is opened and closed, so its reader sees an end).
    pub fn finish(mut self) -> Result<(), OutputError> {
        let done = match &mut self.sink {
            Sink::Atomic { target, existing } => replace(target, existing.as_ref(), &self.held),
            Sink::Fifo { path, file } => match file {
                Some(f) => f.flush(),
                None => File::options().write(true).open(path).map(drop),
            },
            _ => self.flush(),
        };
        done.map_err(|e| self.error(e))
    }

    /// The error of a write to this output.
    pub fn error(&self, e: std::io::Error) -> OutputError {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            return OutputError::Closed;
        }
        OutputError::Failed(match self.sink {
            Sink::Stdout => format!("cannot write to standard output: {e}"),
            _ => format!("cannot write `{}`: {e}", self.name),
        })
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.sink {
            Sink::Stdout => std::io::stdout().write(buf),
            Sink::Through(f) => f.write(buf),
            #[cfg(unix)]
            Sink::Socket(s) => s.write(buf),
            Sink::Fifo { path, file } => {
                let f = match file {
                    Some(f) => f,
                    None => file.insert(File::options().write(true).open(path)?),
                };
                f.write(buf)
            }
            Sink::Atomic { .. } => {
                self.held.extend_from_slice(buf);
                Ok(buf.len())
            }
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.sink {
            Sink::Stdout => std::io::stdout().flush(),
            Sink::Through(f) | Sink::Fifo { file: Some(f), .. } => f.flush(),
            #[cfg(unix)]
            Sink::Socket(s) => s.flush(),
            Sink::Fifo { file: None, .. } | Sink::Atomic { .. } => Ok(()),
        }
    }
}

/// Where a name leads once its symbolic links are followed.
enum Resolved {
    /// One of this process's descriptors.
    Descriptor(i32),
    /// Another process's descriptor that is not a regular file (`/proc/PID/fd/N`): opened as a
    /// path, which the kernel resolves.
    Special(PathBuf),
    /// A path in an existing folder, with what is there (nothing, a file, a folder, a device...).
    File(PathBuf, Option<Metadata>),
}

/// Follows the symbolic links of `path`'s last component to what they finally name, its folders
/// made canonical; stops at a descriptor of this process.
fn resolve(path: &Path, name: &str) -> Result<Resolved, String> {
    let mut path = path.to_path_buf();
    let mut link: Option<PathBuf> = None;
    let dangling = |to: &Path| {
        format!(
            "`{name}` is a symbolic link to `{}`, which does not exist",
            to.display()
        )
    };
    for _ in 0..MAX_LINKS {
        if names_a_folder(&path) {
            return Err(match &link {
                None => format!("`{name}` ends with `/`, so it names a folder; give a file's name"),
                Some(_) => format!(
                    "`{name}` is a symbolic link to `{}`, which names a folder",
                    path.display()
                ),
            });
        }
        let file_name = path
            .file_name()
            .ok_or_else(|| format!("`{name}` does not name a file"))?
            .to_owned();
        let parent = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let folder = match std::fs::canonicalize(parent) {
            Ok(f) if f.is_dir() => f,
            Ok(_) => return Err(format!("`{}` is not a folder", parent.display())),
            Err(_) if link.is_some() => return Err(dangling(&path)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return Err(format!("the folder `{}` does not exist", parent.display()));
            }
            Err(e) => {
                return Err(format!(
                    "cannot reach the folder `{}`: {e}",
                    parent.display()
                ));
            }
        };
        let here = folder.join(&file_name);
        #[cfg(unix)]
        if let Some((ours, fd)) = descriptor_path(&folder, &file_name) {
            if ours {
                return Ok(Resolved::Descriptor(fd));
            }
            if std::fs::metadata(&here).is_ok_and(|m| !m.is_file()) {
                return Ok(Resolved::Special(here));
            }
        }
        match std::fs::symlink_metadata(&here) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&here).map_err(|e| {
                    format!("cannot read the symbolic link `{}`: {e}", here.display())
                })?;
                path = folder.join(to);
                link = Some(here);
            }
            Ok(m) => return Ok(Resolved::File(here, Some(m))),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                return match link {
                    Some(_) => Err(dangling(&here)),
                    None => Ok(Resolved::File(here, None)),
                };
            }
            Err(e) => return Err(format!("cannot write `{name}`: {e}")),
        }
    }
    Err(format!(
        "`{name}`: more than {MAX_LINKS} symbolic links in a row (a loop?)"
    ))
}

/// `Some((ours, N))` when `folder/file` is a descriptor path, `/proc/PID/fd/N` (also of a thread,
/// `/proc/PID/task/TID/fd/N`, and `/dev/fd/N` where that is a folder of its own): `ours` when
/// PID is this process.
#[cfg(unix)]
fn descriptor_path(folder: &Path, file: &std::ffi::OsStr) -> Option<(bool, i32)> {
    let fd: i32 = file.to_str()?.parse().ok()?;
    if folder == Path::new("/dev/fd") {
        return Some((true, fd));
    }
    let mut parts = folder.strip_prefix("/proc").ok()?.iter();
    let pid = parts.next()?.to_str()?;
    let rest: Vec<_> = parts.collect();
    let is_fd_folder = match rest.as_slice() {
        [fd] => *fd == "fd",
        [task, _, fd] => *task == "task" && *fd == "fd",
        _ => false,
    };
    is_fd_folder.then(|| (pid == std::process::id().to_string(), fd))
}

/// One of this process's descriptors, if open for writing.
#[cfg(unix)]
fn descriptor(fd: i32, name: &str, inputs: &[&str]) -> Result<Sink, String> {
    use rustix::fs::OFlags;
    use std::os::fd::BorrowedFd;
    let fail = |e: std::io::Error| format!("cannot write `{name}`: {e}");
    // SAFETY: `resolve` found the descriptor in `/proc/self/fd` (or `/dev/fd`) just now, so it
    // is open, and nothing closes descriptors while the arguments are read.
    let borrowed = unsafe { BorrowedFd::borrow_raw(fd) };
    let file = File::from(borrowed.try_clone_to_owned().map_err(fail)?);
    let m = file.metadata().map_err(fail)?;
    if m.is_file() {
        refuse_input(name, &m, inputs)?;
    }
    if fd == 1 {
        return Ok(Sink::Stdout);
    }
    let flags = rustix::fs::fcntl_getfl(&file).map_err(|e| fail(e.into()))?;
    let mode = flags & OFlags::ACCMODE;
    if mode != OFlags::WRONLY && mode != OFlags::RDWR {
        return Err(format!(
            "`{name}` is descriptor {fd}, which is not open for writing"
        ));
    }
    Ok(Sink::Through(file))
}

#[cfg(not(unix))]
fn descriptor(_fd: i32, name: &str, _inputs: &[&str]) -> Result<Sink, String> {
    Err(format!("cannot write `{name}`: not a file"))
}

/// An existing file that is not a regular file, opened to be written through. A FIFO without a
/// reader is opened later; a socket is connected to.
#[cfg(unix)]
fn special(target: &Path, name: &str) -> Result<Sink, String> {
    use rustix::fs::{Mode, OFlags};
    use std::os::unix::fs::FileTypeExt;
    let fail = |e: std::io::Error| format!("cannot write `{name}`: {e}");
    let kind = std::fs::metadata(target).map_err(fail)?.file_type();
    if kind.is_socket() {
        let stream = std::os::unix::net::UnixStream::connect(target).map_err(fail)?;
        return Ok(Sink::Socket(stream));
    }
    let flags = OFlags::WRONLY | OFlags::NONBLOCK | OFlags::NOCTTY | OFlags::CLOEXEC;
    match rustix::fs::open(target, flags, Mode::empty()) {
        Ok(fd) => {
            // Non-blocking only to open without waiting; written in blocking mode.
            rustix::fs::fcntl_setfl(&fd, OFlags::empty()).map_err(|e| fail(e.into()))?;
            Ok(Sink::Through(File::from(fd)))
        }
        Err(rustix::io::Errno::NXIO) if kind.is_fifo() => {
            rustix::fs::access(target, rustix::fs::Access::WRITE_OK).map_err(|e| fail(e.into()))?;
            Ok(Sink::Fifo {
                path: target.to_path_buf(),
                file: None,
            })
        }
        Err(e) => Err(fail(e.into())),
    }
}

#[cfg(not(unix))]
fn special(_target: &Path, name: &str) -> Result<Sink, String> {
    Err(format!("cannot write `{name}`: not a regular file"))
}

/// Whether `path` is written as a folder (`out/`, `out/.`): open(2) would refuse it as a file,
/// though [`Path::file_name`] reads it as `out`.
fn names_a_folder(path: &Path) -> bool {
    let text = path.as_os_str().to_string_lossy();
    text.ends_with('/') || text.ends_with("/.") || text == "."
}

/// Refuses a regular file (`target`'s metadata) that is one of the `inputs` (`-`: standard
/// input), through any link, hard or symbolic.
fn refuse_input(name: &str, target: &Metadata, inputs: &[&str]) -> Result<(), String> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let is = |input: &str| {
            let path = if input == "-" { "/dev/stdin" } else { input };
            std::fs::metadata(path)
                .is_ok_and(|m| m.is_file() && m.dev() == target.dev() && m.ino() == target.ino())
        };
        if let Some(input) = inputs.iter().find(|i| is(i)) {
            return Err(match *input {
                "-" => format!("`{name}` is standard input; refusing to overwrite it"),
                i if i == name => format!("`{name}` is an input; refusing to overwrite it"),
                i => format!("`{name}` is the input `{i}`; refusing to overwrite it"),
            });
        }
    }
    #[cfg(not(unix))]
    let _ = (name, target, inputs);
    Ok(())
}

/// A new, empty file beside `target`, which no other process or run picks.
fn create_temp(target: &Path) -> std::io::Result<(PathBuf, File)> {
    let folder = target.parent().unwrap_or(Path::new("."));
    let file_name = target.file_name().unwrap_or_default().to_string_lossy();
    for n in 0..100 {
        let temp = folder.join(format!(".{file_name}.{}-{n}.tmp", std::process::id()));
        match File::create_new(&temp) {
            Ok(f) => return Ok((temp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::ErrorKind::AlreadyExists.into())
}

/// Checks that a file can be created beside `target`, leaving nothing there.
fn probe(target: &Path) -> Result<(), String> {
    let folder = target.parent().unwrap_or(Path::new("."));
    let (temp, file) = create_temp(target)
        .map_err(|e| format!("cannot write in the folder `{}`: {e}", folder.display()))?;
    drop(file);
    let _ = std::fs::remove_file(temp);
    Ok(())
}

/// A temporary file, removed unless it was renamed into place.
struct Temp {
    path: PathBuf,
    placed: bool,
}

impl Drop for Temp {
    fn drop(&mut self) {
        if !self.placed {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Writes `bytes` into a new file beside `target` and renames it over `target`, keeping the
/// permissions (and, where allowed, the owner) of the file it replaces.
fn replace(target: &Path, existing: Option<&Metadata>, bytes: &[u8]) -> std::io::Result<()> {
    // Something else may have been put there since the output was prepared.
    if let Ok(now) = std::fs::symlink_metadata(target)
        && !now.is_file()
    {
        return Err(std::io::Error::other(
            "it is no longer a regular file; left as it is",
        ));
    }
    let (path, mut file) = create_temp(target)?;
    let mut temp = Temp {
        path,
        placed: false,
    };
    if let Some(m) = existing {
        file.set_permissions(m.permissions())?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            // Only root may give a file away; anyone else keeps the file as theirs.
            let _ = std::os::unix::fs::fchown(&file, Some(m.uid()), Some(m.gid()));
        }
    }
    file.write_all(bytes)?;
    file.sync_all()?;
    drop(file);
    std::fs::rename(&temp.path, target)?;
    temp.placed = true;
    Ok(())
}

#[cfg(test)]
/// Writes `bytes` to `target`, prepared and committed at once (see [`Output`]).
pub fn write_file(target: &Path, bytes: &[u8]) -> Result<(), String> {
    Output::prepare_path(target, &[])?
        .commit(bytes)
        .map_err(String::from)
}

/// Writes to standard output; a closed pipe is [`OutputError::Closed`], never a panic.
pub fn write_stdout(bytes: &[u8]) -> Result<(), OutputError> {
    Output::stdout().commit(bytes)
}

/// The file that a tool rewriting `name` in place rewrites: the one it names through symbolic
/// links (which stay links), refused unless it is a regular file.
pub fn in_place_target(name: &str) -> Result<PathBuf, String> {
    let fail = |e: std::io::Error| format!("cannot read `{name}`: {e}");
    let path = std::fs::canonicalize(name).map_err(fail)?;
    if !std::fs::metadata(&path).map_err(fail)?.is_file() {
        return Err(format!(
            "`{name}` is not a regular file, and only those are rewritten in place; left as it is"
        ));
    }
    Ok(path)
}

/// Rewrites the file at `path` (as [`in_place_target`] gives it) in place, atomically, unless it
/// no longer holds `original`: a file that changed while a tool worked on it (an editor saved it)
/// is refused and left as it is, and so is a read-only one. A file with other names (hard
/// links), which a rename would leave behind, is written through instead.
pub fn rewrite(path: &Path, original: &[u8], bytes: &[u8]) -> Result<(), String> {
    let fail = |e: std::io::Error| format!("cannot read `{}`: {e}", path.display());
    let cannot = |e: std::io::Error| format!("cannot write `{}`: {e}", path.display());
    let meta = std::fs::metadata(path).map_err(fail)?;
    if meta.permissions().readonly() {
        return Err(format!("`{}` is read-only; left as it is", path.display()));
    }
    let now = std::fs::read(path).map_err(fail)?;
    if now != original {
        return Err(format!(
            "`{}` changed while it was being worked on; left as it is, run again",
            path.display()
        ));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if meta.nlink() > 1 {
            // As vim writes such a file, so that every name sees the new text.
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .truncate(true)
                .open(path)
                .map_err(cannot)?;
            file.write_all(bytes).map_err(cannot)?;
            return file.sync_all().map_err(cannot);
        }
    }
    replace(path, Some(&meta), bytes).map_err(cannot)
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::ffi::OsStr;

    #[test]
    fn descriptor_paths_and_whose_they_are() {
        let me = std::process::id();
        let at = |folder: &str, file: &str| descriptor_path(Path::new(folder), OsStr::new(file));
        assert_eq!(at(&format!("/proc/{me}/fd"), "1"), Some((true, 1)));
        assert_eq!(
            at(&format!("/proc/{me}/task/{me}/fd"), "63"),
            Some((true, 63))
        );
        assert_eq!(at("/dev/fd", "3"), Some((true, 3)));
        assert_eq!(at("/proc/1/fd", "2"), Some((false, 2)));
        assert_eq!(at(&format!("/proc/{me}/fd"), "x"), None);
        assert_eq!(at(&format!("/proc/{me}/fdinfo"), "1"), None);
        assert_eq!(at(&format!("/proc/{me}"), "1"), None);
        assert_eq!(at("/tmp/fd", "1"), None);
    }

    #[test]
    fn a_new_file_is_prepared_and_written_atomically() {
        let dir = std::env::temp_dir().join(format!("tml-output-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("out.txt");
        let out = Output::prepare_path(&target, &[]).unwrap();
        assert!(!target.exists(), "nothing is written when prepared");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "the probe is gone"
        );
        out.commit(b"one").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"one");
        let input = target.to_str().unwrap();
        let refused = Output::prepare_path(&target, &[input]).err().unwrap();
        assert!(refused.contains("is an input"), "{refused}");
        write_file(&target, b"two").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"two");
        assert!(
            rewrite(&target, b"one", b"three").is_err(),
            "it changed meanwhile"
        );
        rewrite(&target, b"two", b"three").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"three");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(&dir).ok();
    }
}
