//! What `--emit` shows, pinned by snapshots: the IR before the optimizer (`__ir_O0`), after it
//! (`__ir`) and the Graphviz graph (`__dot`) of every mission in `missions/` (with the planted
//! defects of `missions/defects/`, which the optimizer has most to do on) and of every file in
//! `../shared/` that compiles. The files are found by walking the folders, so a new one is
//! covered (and fails until its snapshots are accepted) without editing this test.

mod support;

use std::path::{Path, PathBuf};
use support::{root, shared};
use tml_compiler::compile::{Options, compile_bytes};
use tml_compiler::ir::{self, Module};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;

/// The missions to show, each with the stem of its snapshots' names.
fn missions() -> Vec<(String, PathBuf)> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(root().join("missions")).unwrap() {
        let path = entry.unwrap().path();
        if path.is_file() && path.extension().is_some_and(|e| e == "xml") {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            found.push((stem, path));
        }
    }
    let ours = root().join("missions");
    walk(&ours, &ours.join("defects"), &mut found);
    if let Some(dir) = shared("emit (../shared part)") {
        for sub in ["paper", "corpus"] {
            walk(&dir, &dir.join(sub), &mut found);
        }
    }
    found.sort();
    found
}

fn walk(base: &Path, dir: &Path, found: &mut Vec<(String, PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.unwrap().path();
        if path.is_dir() {
            walk(base, &path, found);
        } else if path.extension().is_some_and(|e| e == "xml") {
            let relative = path.strip_prefix(base).unwrap().with_extension("");
            let stem = relative.to_string_lossy().replace(['/', '\\'], "__");
            found.push((stem, path));
        }
    }
}

fn compile(path: &Path, profile: &Profile, optimize: bool) -> Option<Module> {
    let bytes = std::fs::read(path).unwrap();
    compile_bytes(
        &bytes,
        profile,
        &InputLimits::default(),
        Options { optimize },
    )
    .module
}

/// The snapshots each compilable mission has, by name.
fn outputs(path: &Path, stem: &str, profile: &Profile) -> Option<Vec<(String, String)>> {
    let unoptimized = compile(path, profile, false)?;
    let optimized = compile(path, profile, true).expect("compiles with and without the optimizer");
    Some(vec![
        (
            format!("emit__{stem}__ir_O0"),
            ir::text::print(&unoptimized, profile),
        ),
        (
            format!("emit__{stem}__ir"),
            ir::text::print(&optimized, profile),
        ),
        (
            format!("emit__{stem}__dot"),
            ir::dot::print(&optimized, profile),
        ),
    ])
}

#[test]
fn ir_and_dot_of_every_mission() {
    let profile = Profile::builtin();
    let mut count = 0;
    for (stem, path) in missions() {
        let Some(outputs) = outputs(&path, &stem, &profile) else {
            assert!(
                !path.starts_with(root().join("missions")),
                "{}: our missions compile",
                path.display()
            );
            continue;
        };
        for (name, text) in outputs {
            snapshot!(name, text);
        }
        count += 1;
    }
    assert!(count >= 2, "missions/ holds at least two missions");
}

#[test]
fn printing_is_deterministic() {
    let profile = Profile::builtin();
    for (stem, path) in missions() {
        let first = outputs(&path, &stem, &profile);
        assert_eq!(first, outputs(&path, &stem, &profile), "{stem}");
    }
}

/// Every `emit__` snapshot belongs to a mission that compiles, and every such mission has all
/// three: a deleted or renamed mission leaves no stale snapshot behind.
#[test]
fn snapshots_match_the_missions() {
    let profile = Profile::builtin();
    let mut expected = Vec::new();
    for (stem, path) in missions() {
        if let Some(outputs) = outputs(&path, &stem, &profile) {
            expected.extend(outputs.into_iter().map(|(name, _)| name));
        }
    }
    let shared_present =
        shared("snapshots_match_the_missions (stale ../shared snapshots)").is_some();
    let mut present = Vec::new();
    for entry in std::fs::read_dir(root().join("snapshots")).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        if let Some(name) = name
            .strip_prefix("emit__")
            .and_then(|n| n.strip_suffix(".snap"))
        {
            present.push(format!("emit__{name}"));
        }
    }
    for name in &expected {
        assert!(
            present.contains(name),
            "{name}.snap is missing: run `INSTA_UPDATE=always cargo test --test emit`"
        );
    }
    if shared_present {
        for name in &present {
            assert!(
                expected.contains(name),
                "snapshots/{name}.snap belongs to no mission that compiles; delete it"
            );
        }
    }
}

/// Graphviz reads every graph without a warning; without `dot` (installed by
/// `.ci/install-tools`) skipped with a notice, failing under CI.
#[test]
fn graphviz_accepts_every_graph() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    if !Command::new("dot")
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success())
    {
        support::skip(
            "graphviz_accepts_every_graph skipped: `dot` is not installed (apt-get install graphviz)",
        );
        return;
    }
    let profile = Profile::builtin();
    let mut drawn = 0;
    for (stem, path) in missions() {
        let Some(module) = compile(&path, &profile, true) else {
            continue;
        };
        let mut child = Command::new("dot")
            .arg("-Tsvg")
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(ir::dot::print(&module, &profile).as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && stderr.is_empty(),
            "{stem}: {stderr}"
        );
        drawn += 1;
    }
    assert!(drawn >= 2, "only {drawn} graphs were drawn");
}
