//! ARCHITECTURE.md maps every crate and every top-level module: a module declared in a crate's
//! root and missing from the map fails here, so the map cannot silently fall behind the code.

mod support;

use std::path::Path;

/// The modules a crate root declares (`mod x;` and `pub mod x;`, with or without a visibility).
fn modules(root_file: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(root_file).unwrap();
    text.lines()
        .filter_map(|line| {
            let line = line.trim_start();
            let rest = ["pub mod ", "pub(crate) mod ", "mod "]
                .iter()
                .find_map(|p| line.strip_prefix(p))?;
            let name = rest.strip_suffix(';')?;
            name.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_')
                .then(|| name.to_string())
        })
        .collect()
}

/// The text of the section headed `## `{crate}` modules`.
fn section<'a>(map: &'a str, krate: &str) -> &'a str {
    let head = format!("## `{krate}` modules");
    let start = map
        .find(&head)
        .unwrap_or_else(|| panic!("ARCHITECTURE.md has no section {head}"));
    let rest = &map[start + head.len()..];
    &rest[..rest.find("\n## ").unwrap_or(rest.len())]
}

fn mentions(text: &str, module: &str) -> bool {
    [
        format!("`{module}`"),
        format!("`{module}::"),
        format!("::{module}`"),
    ]
    .iter()
    .any(|m| text.contains(m.as_str()))
}

#[test]
fn every_crate_and_top_level_module_is_on_the_map() {
    let root = support::root();
    let map = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let crates = [
        ("tml-compiler", "compiler/src/lib.rs"),
        ("tml-runtime", "runtime/src/lib.rs"),
        ("tml-vehicle", "vehicle/src/lib.rs"),
        ("tml-sim", "sim/src/lib.rs"),
        ("tml-lsp", "compiler/lsp/src/lib.rs"),
        ("tml-diagnostics", "diagnostics/src/lib.rs"),
        ("tml-test-support", "test-support/src/lib.rs"),
    ];
    let mut missing = Vec::new();
    for (krate, lib) in crates {
        assert!(
            map.contains(&format!("| `{krate}` |")),
            "{krate} is not in the crates table"
        );
        let text = section(&map, krate);
        for module in modules(&root.join(lib)) {
            if !mentions(text, &module) {
                missing.push(format!("{krate}::{module}"));
            }
        }
    }
    // The binaries' crate: its modules are on its row of the crates table.
    let row = map
        .lines()
        .find(|l| l.starts_with("| `tml` |"))
        .expect("the tml row");
    for file in [
        "src/lib.rs",
        "src/common.rs",
        "src/bin/tmlc/main.rs",
        "src/bin/tmlrt/main.rs",
    ] {
        for module in modules(&root.join(file)) {
            if !mentions(row, &module) {
                missing.push(format!("tml ({file})::{module}"));
            }
        }
    }
    // Every crate of the workspace is one of these.
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let members = manifest
        .lines()
        .find(|l| l.starts_with("members"))
        .expect("members");
    for member in members.split('"').skip(1).step_by(2) {
        let name = std::fs::read_to_string(root.join(member).join("Cargo.toml"))
            .unwrap()
            .lines()
            .find_map(|l| {
                l.strip_prefix("name = \"")?
                    .strip_suffix('"')
                    .map(String::from)
            })
            .expect("a package name");
        if !map.contains(&format!("| `{name}` |")) {
            missing.push(format!("crate {name}"));
        }
    }
    assert!(
        missing.is_empty(),
        "missing from ARCHITECTURE.md: {missing:?}"
    );
}
