//! Helpers the end-to-end tests alone share: running the binaries, checking a file, rendering
//! both ways, and keeping snapshots in the top-level `snapshots/` folder. Locating the root and
//! `../shared` and every skip are the workspace's (`tml_test_support::skip`), re-exported here.

// Each test uses some of them.
#![allow(dead_code, unused_imports)]

pub mod flying;
pub mod generated;

pub use tml_test_support::root;
pub use tml_test_support::skip::{notice, shared, shared_path, skip, under_ci};

use std::path::{Path, PathBuf};
use tml_compiler::check::{self, Checked};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_compiler::render::{self, SourceFile};

/// This build of `tmlc`, for the language server's client (`tml_test_support::lsp`).
pub const TMLC: &str = env!("CARGO_BIN_EXE_tmlc");

/// Runs one of the built binaries in the project's root, feeding it `stdin` when given.
pub fn run(program: &str, args: &[&str], stdin: Option<&[u8]>) -> std::process::Output {
    run_in(&root(), program, args, stdin)
}

/// Runs one of the built binaries in `dir`, feeding it `stdin` when given.
pub fn run_in(
    dir: &Path,
    program: &str,
    args: &[&str],
    stdin: Option<&[u8]>,
) -> std::process::Output {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut child = Command::new(program)
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    if let Some(input) = stdin {
        let _ = child.stdin.take().unwrap().write_all(input);
    }
    drop(child.stdin.take());
    child.wait_with_output().unwrap()
}

/// A process's output as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A fresh, empty directory for one test's files: `prefix-test-pid` in the system's temp dir.
pub fn temp_dir(prefix: &str, test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("{prefix}-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    dir
}

pub fn check_file(path: &Path) -> (String, Checked) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    let checked = check::check_bytes(&bytes, &Profile::builtin(), &InputLimits::default());
    (String::from_utf8_lossy(&bytes).into_owned(), checked)
}

/// A path as shown in rendered diagnostics: relative and stable across machines.
pub fn display_name(path: &Path) -> String {
    let text = path.to_string_lossy().replace('\\', "/");
    for marker in ["/shared/", "/missions/"] {
        if let Some(i) = text.rfind(marker) {
            return text[i + 1..].to_string();
        }
    }
    text
}

pub fn human(name: &str, text: &str, checked: &Checked) -> String {
    render::render_human(&SourceFile { name, text }, &checked.diagnostics)
}

pub fn json(name: &str, text: &str, checked: &Checked) -> String {
    render::json_line(&SourceFile { name, text }, &checked.diagnostics)
}

/// Codes and 1-based lines of every diagnostic, as `TML0113@11`.
pub fn codes_and_lines(text: &str, checked: &Checked) -> Vec<String> {
    let index = tml_compiler::LineIndex::new(text);
    checked
        .diagnostics
        .iter()
        .map(|d| {
            format!(
                "{}@{}",
                d.code,
                index.line_col(d.primary.span.start as usize).0
            )
        })
        .collect()
}

#[macro_export]
macro_rules! snapshot {
    ($name:expr, $value:expr) => {
        insta::with_settings!({
            snapshot_path => concat!(env!("CARGO_MANIFEST_DIR"), "/snapshots"),
            prepend_module_to_snapshot => false,
            omit_expression => true,
        }, {
            insta::assert_snapshot!($name, $value);
        })
    };
}
