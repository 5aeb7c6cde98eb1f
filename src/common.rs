//! What `tmlc` and `tmlrt` share (each includes this file): reading the command line with the
//! exit codes both promise (2 for a usage error, never clap's own), reading an input file with a
//! size limit, and writing outputs safely (files atomically and never over an input, standard
//! output without panicking).

use std::io::{Read, Write};
use std::path::Path;
use std::process::ExitCode;

/// The parsed command line, or the exit code after clap has printed help, a version or a usage
/// error (2).
pub fn parse_args<C: clap::Parser>() -> Result<C, ExitCode> {
    C::try_parse().map_err(|e| {
        let _ = e.print();
        if e.use_stderr() {
            ExitCode::from(2)
        } else {
            ExitCode::SUCCESS
        }
    })
}

/// Reads the text of `path` (a `what`: "world"), refusing more than `max` bytes without reading
/// them all, and anything not UTF-8.
pub fn read_text(path: &str, max: usize, what: &str) -> Result<String, String> {
    let fail = |e: std::io::Error| format!("cannot read {what} `{path}`: {e}");
    let f = std::fs::File::open(path).map_err(fail)?;
    let mut bytes = Vec::new();
    f.take(max as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() > max {
        return Err(format!("{what} `{path}` is larger than {} KiB", max >> 10));
    }
    String::from_utf8(bytes).map_err(|e| format!("cannot read {what} `{path}`: not UTF-8: {e}"))
}

/// Whether two paths name one file (through symbolic or hard links); false when either is absent.
pub fn same_file(a: &Path, b: &Path) -> bool {
    if let (Ok(x), Ok(y)) = (std::fs::canonicalize(a), std::fs::canonicalize(b))
        && x == y
    {
        return true;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if let (Ok(x), Ok(y)) = (std::fs::metadata(a), std::fs::metadata(b)) {
            return x.dev() == y.dev() && x.ino() == y.ino();
        }
    }
    false
}

/// Writes `bytes` to `target` atomically: into a new file beside it, then renamed over it, so
/// that a reader never sees half a file and a failure leaves the old one in place.
pub fn write_file(target: &Path, bytes: &[u8]) -> Result<(), String> {
    let path = target.display();
    let fail = |e: std::io::Error| format!("cannot write `{path}`: {e}");
    let file_name = target
        .file_name()
        .ok_or_else(|| format!("cannot write `{path}`: not a file name"))?;
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let (temp, mut file) = (0..100)
        .find_map(|n| {
            let temp = dir.join(format!(
                ".{}.{}-{n}.tmp",
                file_name.to_string_lossy(),
                std::process::id()
            ));
            match std::fs::File::create_new(&temp) {
                Ok(f) => Some(Ok((temp, f))),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => None,
                Err(e) => Some(Err(e)),
            }
        })
        .unwrap_or_else(|| Err(std::io::ErrorKind::AlreadyExists.into()))
        .map_err(fail)?;
    let written = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            std::fs::rename(&temp, target)
        });
    if let Err(e) = written {
        let _ = std::fs::remove_file(&temp);
        return Err(fail(e));
    }
    Ok(())
}

/// Writes to standard output; a closed pipe is an I/O problem (exit 2), never a panic.
pub fn write_stdout(bytes: &[u8]) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|()| out.flush())
        .map_err(|e| format!("cannot write to standard output: {e}"))
}

/// Rewrites the file at `path` in place (through [`write_file`]) with `bytes`, unless it no longer
/// holds `original`: a file that changed while a tool worked on it (an editor saved it) is refused
/// and left as it is.
#[allow(dead_code)]
pub fn rewrite(path: &Path, original: &[u8], bytes: &[u8]) -> Result<(), String> {
    let now = std::fs::read(path).map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
    if now != original {
        return Err(format!(
            "`{}` changed while it was being worked on; left as it is, run again",
            path.display()
        ));
    }
    write_file(path, bytes)
}
