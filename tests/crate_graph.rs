//! The crates' arrows as ARCHITECTURE.md draws them: the compiler and the language server link
//! no simulator, no plotting and no graph-search library (the planner they share with the
//! simulator is the vehicle model's own), and no crate of ours has a dev-dependency on a crate
//! that depends on it (which would link two copies of it into its tests), counting an optional
//! dependency only when the features the dev-dependency asks for turn it on: `tml-test-support`
//! depends on the compiler only through its `invariants` and `random-mission` features, which
//! the crates below the compiler never ask for.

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
    let want: [(&str, &[&str]); 8] = [
        ("tml-diagnostics", &[]),
        ("tml-runtime", &["tml-diagnostics"]),
        ("tml-vehicle", &["tml-diagnostics"]),
        (
            "tml-compiler",
            &["tml-diagnostics", "tml-runtime", "tml-vehicle"],
        ),
        ("tml-sim", &["tml-runtime", "tml-vehicle"]),
        ("tml-lsp", &["tml-compiler", "tml-diagnostics"]),
        // Optional: through its features only.
        ("tml-test-support", &["tml-compiler"]),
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
    let packages = workspace_packages();
    assert_eq!(packages.len(), want.len(), "a crate is missing here");
    for (package, expected) in want {
        let ours: BTreeSet<&str> = packages[package]
            .dependencies
            .iter()
            .filter(|d| d.kind != "dev")
            .map(|d| d.name.as_str())
            .filter(|name| packages.contains_key(*name))
            .collect();
        assert_eq!(ours, expected.iter().copied().collect(), "{package}");
    }
}

#[test]
fn the_test_support_needs_the_compiler_only_through_its_features() {
    let packages = workspace_packages();
    let plain = active(&packages["tml-test-support"], &BTreeSet::new());
    assert!(
        plain.iter().all(|(name, _)| !packages.contains_key(name)),
        "{plain:?}"
    );
    for feature in ["invariants", "random-mission"] {
        let enabled = [feature.to_string()].into();
        let on = active(&packages["tml-test-support"], &enabled);
        assert!(
            on.iter().any(|(name, _)| name == "tml-compiler"),
            "{feature}: {on:?}"
        );
    }
    for package in ["tml-compiler", "tml-runtime", "tml-vehicle"] {
        let dev = packages[package]
            .dependencies
            .iter()
            .find(|d| d.kind == "dev" && d.name == "tml-test-support");
        assert!(dev.is_some(), "{package}'s tests use the shared support");
    }
}

#[test]
fn no_dev_dependency_closes_a_cycle() {
    let packages = workspace_packages();
    for (package, p) in &packages {
        for dev in p.dependencies.iter().filter(|d| d.kind == "dev") {
            if !packages.contains_key(&dev.name) || dev.name == *package {
                continue;
            }
            assert!(
                !reaches(&packages, &dev.name, dev.asks(), package),
                "{package} has a dev-dependency on {} (features {:?}), which depends on {package}",
                dev.name,
                dev.features
            );
        }
    }
}

/// Whether `from`, with the features `features`, depends on `to` through normal or build
/// dependencies, optional ones counted only when a feature turns them on.
fn reaches(
    packages: &BTreeMap<String, Package>,
    from: &str,
    features: BTreeSet<String>,
    to: &str,
) -> bool {
    let mut stack = vec![(from.to_string(), features)];
    let mut seen = BTreeSet::new();
    while let Some((name, features)) = stack.pop() {
        if name == to {
            return true;
        }
        if !seen.insert((name.clone(), features.clone())) {
            continue;
        }
        if let Some(p) = packages.get(&name) {
            stack.extend(active(p, &features));
        }
    }
    false
}

/// A package's features with those they turn on, transitively.
fn closure(p: &Package, features: &BTreeSet<String>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut stack: Vec<String> = features.iter().cloned().collect();
    while let Some(f) = stack.pop() {
        if p.features.contains_key(&f) && out.insert(f.clone()) {
            stack.extend(
                p.features[&f]
                    .iter()
                    .filter(|g| !g.contains(':') && !g.contains('/'))
                    .cloned(),
            );
        }
    }
    out
}

/// The normal and build dependencies of `p` with `features` on, each with the features it gets.
fn active(p: &Package, features: &BTreeSet<String>) -> Vec<(String, BTreeSet<String>)> {
    let on = closure(p, features);
    let entries: Vec<&str> = on
        .iter()
        .flat_map(|f| p.features[f].iter().map(String::as_str))
        .collect();
    p.dependencies
        .iter()
        .filter(|d| d.kind != "dev")
        .filter(|d| {
            !d.optional
                || entries.iter().any(|e| {
                    *e == format!("dep:{}", d.name)
                        || *e == d.name
                        || e.starts_with(&format!("{}/", d.name))
                })
        })
        .map(|d| {
            let mut asks = d.asks();
            for e in &entries {
                let rest = e
                    .strip_prefix(&format!("{}/", d.name))
                    .or_else(|| e.strip_prefix(&format!("{}?/", d.name)));
                asks.extend(rest.map(str::to_string));
            }
            (d.name.clone(), asks)
        })
        .collect()
}

struct Package {
    dependencies: Vec<Dependency>,
    /// Each feature and what it turns on (`dep:NAME`, `NAME/FEATURE`, other features).
    features: BTreeMap<String, Vec<String>>,
}

struct Dependency {
    name: String,
    /// "normal", "build" or "dev".
    kind: String,
    optional: bool,
    features: Vec<String>,
    default_features: bool,
}

impl Dependency {
    /// The features this dependency asks of its package.
    fn asks(&self) -> BTreeSet<String> {
        let mut out: BTreeSet<String> = self.features.iter().cloned().collect();
        if self.default_features {
            out.insert("default".into());
        }
        out
    }
}

/// Each workspace package's declared dependencies and features.
fn workspace_packages() -> BTreeMap<String, Package> {
    let meta: serde_json::Value = serde_json::from_str(&cargo(&[
        "metadata",
        "--format-version",
        "1",
        "--no-deps",
        "--offline",
    ]))
    .expect("cargo metadata is JSON");
    let strings = |v: &serde_json::Value| -> Vec<String> {
        v.as_array()
            .expect("a list")
            .iter()
            .map(|s| s.as_str().expect("a string").to_string())
            .collect()
    };
    meta["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| {
            let dependencies = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .map(|d| Dependency {
                    name: d["name"].as_str().expect("name").to_string(),
                    kind: d["kind"].as_str().unwrap_or("normal").to_string(),
                    optional: d["optional"].as_bool().unwrap_or(false),
                    features: strings(&d["features"]),
                    default_features: d["uses_default_features"].as_bool().unwrap_or(true),
                })
                .collect();
            let features = p["features"]
                .as_object()
                .expect("features")
                .iter()
                .map(|(name, list)| (name.clone(), strings(list)))
                .collect();
            let package = Package {
                dependencies,
                features,
            };
            (p["name"].as_str().expect("name").to_string(), package)
        })
        .collect()
}
