//! Checks of what `--generate` writes for a binary, against the binary's own `--help`: the man
//! page names every flag of the binary and of each subcommand and renders without a warning
//! (with groff, when installed), and each shell's completions name them too.

use super::{root, text};
use std::process::Command;

/// The long flags `--help` lists.
fn flags(help: &str) -> Vec<String> {
    let mut flags: Vec<String> = help
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '-'))
        .filter(|w| w.starts_with("--") && w.len() > 2 && w.as_bytes()[2].is_ascii_lowercase())
        .map(str::to_string)
        .collect();
    flags.sort();
    flags.dedup();
    flags
}

fn run(binary: &str, args: &[&str]) -> String {
    let o = super::run(binary, args, None);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
    text(&o.stdout)
}

/// Checks `--generate` of `binary` (named `name`), whose visible subcommands are `subcommands`.
pub fn check(binary: &str, name: &str, subcommands: &[&str]) {
    let mut expected = flags(&run(binary, &["--help"]));
    assert!(expected.len() > 5, "{expected:?}");
    assert!(expected.contains(&"--generate".to_string()));
    for sub in subcommands {
        expected.extend(flags(&run(binary, &[sub, "--help"])));
    }
    let man = run(binary, &["--generate", "man"]);
    assert!(man.contains(&format!(".TH {name} 1")), "{man}");
    // The synopsis gives every value its name (clap_mangen's own drops them: `[-o ]`).
    let synopsis = man
        .split(".SH SYNOPSIS")
        .nth(1)
        .and_then(|s| s.split(".SH").next())
        .unwrap_or_default();
    assert!(
        synopsis.contains(&format!("\\fB{name}\\fR")) && !synopsis.contains(" \\fR]"),
        "{synopsis}"
    );
    for flag in &expected {
        let roff = flag.replace('-', "\\-");
        assert!(man.contains(&roff), "the man page has no {flag}");
    }
    for sub in subcommands {
        assert!(
            man.contains(&format!(".SS \"{name} {sub}\"")),
            "the man page has no {sub}"
        );
    }
    render_man(name, &man);

    let bash = run(binary, &["--generate", "complete-bash"]);
    assert!(bash.contains(&format!("complete -F _{name}")), "{bash}");
    for word in expected
        .iter()
        .map(String::as_str)
        .chain(subcommands.iter().copied())
    {
        assert!(bash.contains(word), "the bash completions have no {word}");
    }
    match Command::new("bash").args(["-n", "-c", &bash]).output() {
        Ok(o) => assert!(o.status.success(), "bash -n: {}", text(&o.stderr)),
        Err(_) => super::skip(&format!(
            "the {name} bash completions are not parsed: bash is absent"
        )),
    }
    for (kind, mark) in [
        ("complete-zsh", format!("#compdef {name}")),
        ("complete-fish", format!("complete -c {name}")),
        (
            "complete-powershell",
            "Register-ArgumentCompleter".to_string(),
        ),
        (
            "complete-elvish",
            format!("edit:completion:arg-completer[{name}]"),
        ),
    ] {
        let script = run(binary, &["--generate", kind]);
        assert!(script.contains(&mark), "{kind}: {script}");
        assert!(script.contains("generate"), "{kind} completes --generate");
    }
    // Alone: with anything else it is a usage error.
    let o = super::run(binary, &["--generate", "man", "x"], None);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let o = super::run(binary, &["--generate", "troff"], None);
    assert_eq!(o.status.code(), Some(2));
}

/// Renders the page with groff, which must not warn; skipped with a notice without groff
/// (installed by `.ci/install-tools`), failing under CI.
fn render_man(name: &str, man: &str) {
    use std::io::Write;
    use std::process::Stdio;
    let child = Command::new("groff")
        .args(["-man", "-Tutf8", "-ww", "-z"])
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let Ok(mut child) = child else {
        super::skip(&format!(
            "the {name} man page is not rendered: groff is absent (apt-get install groff-base)"
        ));
        return;
    };
    child
        .stdin
        .take()
        .unwrap()
        .write_all(man.as_bytes())
        .unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "groff: {}", text(&o.stderr));
    assert!(o.stderr.is_empty(), "groff warns: {}", text(&o.stderr));
}
