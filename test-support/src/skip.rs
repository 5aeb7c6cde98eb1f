//! Every skip of every test: something a test needs is absent (`../shared` beside the project,
//! a tool `.ci/install-tools` installs). Elsewhere a skip is a notice that `cargo test` shows;
//! under CI, which has all of them, it is a failure, so that nothing is left out unseen there.

use std::path::PathBuf;

/// Whether the tests run under CI (`CI` set, as CI services set it), where nothing is skipped.
pub fn under_ci() -> bool {
    std::env::var_os("CI").is_some()
}

/// A notice in the test output: written to the standard error directly, which libtest does not
/// capture (it captures `print!` and `eprint!` only), so that `cargo test` shows it.
pub fn notice(text: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "notice: {text}");
}

/// What a test leaves out because something it needs is absent: a visible notice, or, under
/// CI, a failure.
pub fn skip(reason: &str) {
    assert!(!under_ci(), "{reason}; CI is set, where nothing is skipped");
    notice(reason);
}

/// `../shared` beside the project, or None when it is absent ([`skip`]: failing under CI);
/// `test` names what is skipped.
pub fn shared(test: &str) -> Option<PathBuf> {
    let dir = crate::root().join("../shared");
    if dir.is_dir() {
        Some(dir)
    } else {
        skip(&format!(
            "{test} skipped: ../shared is absent beside the project"
        ));
        None
    }
}

/// The file or folder `relative` of `../shared`, or None when it is absent ([`skip`]).
pub fn shared_path(relative: &str) -> Option<PathBuf> {
    let path = shared(relative)?.join(relative);
    if path.exists() {
        Some(path)
    } else {
        skip(&format!("../shared/{relative} is absent"));
        None
    }
}
