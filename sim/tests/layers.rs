//! The simulator's modules are layered in the order of ARCHITECTURE.md's `tml-sim` table: a
//! module names (`crate::m`) only itself and the modules above it, so they form no cycle.

use std::path::{Path, PathBuf};

/// The modules of the table, in its order.
fn order(root: &Path) -> Vec<String> {
    let map = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let head = "## `tml-sim` modules";
    let rest = &map[map.find(head).expect("the tml-sim section") + head.len()..];
    let section = &rest[..rest.find("\n## ").unwrap_or(rest.len())];
    section
        .lines()
        .filter_map(|l| l.strip_prefix("| `")?.split_once("` |").map(|(m, _)| m))
        .map(String::from)
        .collect()
}

/// The files of module `m`: `src/m.rs` or everything under `src/m/`.
fn files(src: &Path, m: &str) -> Vec<PathBuf> {
    let file = src.join(format!("{m}.rs"));
    if file.exists() {
        return vec![file];
    }
    let mut out = Vec::new();
    let mut dirs = vec![src.join(m)];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap_or_else(|_| panic!("no module {m}")) {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    out
}

/// The names that follow `crate::` outside comments, `crate::{a, b::c}` giving `a` and `b`.
fn named(text: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
        for (i, _) in line.match_indices("crate::") {
            let after = &line[i + "crate::".len()..];
            match after.strip_prefix('{') {
                Some(group) => {
                    let group = &group[..group.find('}').unwrap_or(group.len())];
                    out.extend(group.split(',').map(ident).filter(|s| !s.is_empty()));
                }
                None => out.push(ident(after)),
            }
        }
    }
    out
}

#[test]
fn each_module_uses_only_those_above_it() {
    let sim = Path::new(env!("CARGO_MANIFEST_DIR"));
    let src = sim.join("src");
    let order = order(sim.parent().unwrap());
    let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap();
    for m in &order {
        assert!(
            lib.contains(&format!("mod {m};")),
            "{m} is in the table but not a module"
        );
    }
    let mut wrong = Vec::new();
    for (rank, m) in order.iter().enumerate() {
        for file in files(&src, m) {
            let text = std::fs::read_to_string(&file).unwrap();
            for used in named(&text) {
                match order.iter().position(|o| *o == used) {
                    Some(r) if r <= rank => {}
                    Some(_) => wrong.push(format!("{} uses {used}, below it", file.display())),
                    None => wrong.push(format!(
                        "{} names crate::{used}, not a module of the table",
                        file.display()
                    )),
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
}

#[test]
fn the_reader_finds_grouped_and_plain_paths() {
    let text = "use crate::a::B;\n// crate::c\nuse crate::{d, e::F};\nlet x = crate::g::h();";
    assert_eq!(named(text), ["a", "d", "e", "g"]);
}
