//! The crates' arrows as ARCHITECTURE.md draws them: the compiler and the language server link
//! no simulator, no plotting and no graph-search library (the planner they share with the
//! simulator is the vehicle model's own), and no crate of ours has a dev-dependency on a crate
//! that depends on it (which would link two copies of it into its tests).

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

fn cargo(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// The packages `package` links (normal and build dependencies, not dev ones), by name.
fn linked(package: &str) -> BTreeSet<String> {
    let tree = cargo(&[
        "tree",
        "--offline",
        "--locked",
        "-p",
        package,
        "-e",
        "normal,build",
        "--prefix",
        "none",
        "--format",
        "{p}",
    ]);
    tree.lines()
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect()
}

/// Crates that belong to the simulator, its plots or a general search library.
const NOT_IN_THE_FRONT_END: [&str; 10] = [
    "tml-sim",
    "plotters",
    "plotters-backend",
    "plotters-svg",
    "png",
    "ab_glyph",
    "ttf-noto-sans",
    "rand_chacha",
    "rand_core",
    "pathfinding",
];

#[test]
fn the_compiler_and_the_language_server_link_no_simulator() {
    for package in ["tml-compiler", "tml-lsp"] {
        let linked = linked(package);
        assert!(linked.contains("tml-vehicle"), "{package}: {linked:?}");
        let wrong: Vec<_> = NOT_IN_THE_FRONT_END
            .iter()
            .filter(|c| linked.contains(**c))
            .collect();
        assert!(wrong.is_empty(), "{package} links {wrong:?}");
    }
    let lsp = linked("tml-lsp");
    assert!(lsp.contains("tml-compiler"));
}

#[test]
fn the_arrows_go_one_way() {
    let want: [(&str, &[&str]); 7] = [
        ("tml-diagnostics", &[]),
        ("tml-runtime", &["tml-diagnostics"]),
        ("tml-vehicle", &["tml-diagnostics"]),
        (
            "tml-compiler",
            &["tml-diagnostics", "tml-runtime", "tml-vehicle"],
        ),
        ("tml-sim", &["tml-runtime", "tml-vehicle"]),
        ("tml-lsp", &["tml-compiler", "tml-diagnostics"]),
        (
            "tml",
            &[
                "tml-compiler",
                "tml-lsp",
                "tml-runtime",
                "tml-sim",
                "tml-vehicle",
            ],
        ),
    ];
    let deps = workspace_dependencies();
    for (package, expected) in want {
        let ours: BTreeSet<&str> = deps[package]
            .iter()
            .filter(|(_, kind)| kind != "dev")
            .map(|(name, _)| name.as_str())
            .filter(|name| deps.contains_key(*name))
            .collect();
        assert_eq!(ours, expected.iter().copied().collect(), "{package}");
    }
}

#[test]
fn no_dev_dependency_closes_a_cycle() {
    let deps = workspace_dependencies();
    for (package, list) in &deps {
        for (dev, _) in list.iter().filter(|(_, kind)| kind == "dev") {
            if !deps.contains_key(dev) || dev == package {
                continue;
            }
            assert!(
                !reaches(&deps, dev, package),
                "{package} has a dev-dependency on {dev}, which depends on {package}"
            );
        }
    }
}

/// Whether `from` depends on `to` through normal or build dependencies.
fn reaches(deps: &BTreeMap<String, Vec<(String, String)>>, from: &str, to: &str) -> bool {
    let mut stack = vec![from.to_string()];
    let mut seen = BTreeSet::new();
    while let Some(p) = stack.pop() {
        if p == to {
            return true;
        }
        if !seen.insert(p.clone()) {
            continue;
        }
        if let Some(list) = deps.get(&p) {
            stack.extend(
                list.iter()
                    .filter(|(_, kind)| kind != "dev")
                    .map(|(name, _)| name.clone()),
            );
        }
    }
    false
}

/// Each workspace package's declared dependencies: (name, kind), kind "normal", "build" or "dev".
fn workspace_dependencies() -> BTreeMap<String, Vec<(String, String)>> {
    let meta: serde_json::Value = serde_json::from_str(&cargo(&[
        "metadata",
        "--format-version",
        "1",
        "--no-deps",
        "--offline",
    ]))
    .expect("cargo metadata is JSON");
    meta["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .map(|d| {
                    let kind = d["kind"].as_str().unwrap_or("normal").to_string();
                    (d["name"].as_str().expect("name").to_string(), kind)
                })
                .collect();
            (p["name"].as_str().expect("name").to_string(), deps)
        })
        .collect()
}
