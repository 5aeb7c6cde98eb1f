//! The vehicle's keys (`tml_vehicle::spec::KEYS`) against the files that write them out: the
//! built-in profile's `[vehicle]` and docs/language.md 13.6 for the keys a profile may give, the
//! default world's `[vehicle]` and `[battery]` and docs/world.md for those a world may. Each key
//! is there with the table's default and unit, and nothing is there that the table lacks: a
//! default changed in the table fails here until the files follow.

use std::collections::BTreeMap;
use std::path::Path;
use tml_compiler::profile::{BUILTIN_SOURCE, Limits, Profile};
use tml_vehicle::spec::{self, Key, Rule, Section, Value};
use tml_vehicle::world::{BatterySpec, DEFAULT_WORLD, VehicleSpec, default_world};

const SECTIONS: [Section; 2] = [Section::Vehicle, Section::Battery];

fn read(path: &str) -> String {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{}: {e}", full.display()))
}

fn key(name: &str) -> Option<&'static Key> {
    spec::KEYS.iter().find(|k| k.name == name)
}

/// The keys a profile may give, or a world may give in `section`.
fn names(section: Option<Section>) -> Vec<&'static str> {
    match section {
        None => spec::profile_names().to_vec(),
        Some(s) => spec::world_names(s),
    }
}

/// Where `names` and the keys a file writes differ: documented but not in the table, or in the
/// table but not documented.
fn compare_keys(failures: &mut Vec<String>, what: &str, written: &[String], names: &[&str]) {
    for w in written {
        if !names.contains(&w.as_str()) {
            failures.push(format!(
                "{what}: `{w}` is not a key of tml_vehicle::spec there"
            ));
        }
    }
    for n in names {
        if !written.iter().any(|w| w == n) {
            failures.push(format!("{what}: no `{n}`"));
        }
    }
}

/// `[vehicle]` or `[battery]` of a TOML file: each number key with the table's default.
fn toml_section(failures: &mut Vec<String>, what: &str, table: &toml::Table, names: &[&str]) {
    let written: Vec<String> = table.keys().cloned().collect();
    let numbers: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| key(n).is_some_and(|k| k.number().is_some()))
        .collect();
    compare_keys(failures, what, &written, &numbers);
    for (name, value) in table {
        let Some(n) = key(name).and_then(Key::number) else {
            continue;
        };
        let given = value
            .as_float()
            .or_else(|| value.as_integer().map(|i| i as f64));
        if given != Some(n.default) {
            failures.push(format!(
                "{what}: `{name} = {value}`, the table's default is {:?}",
                n.default
            ));
        }
    }
}

fn section_of<'t>(root: &'t toml::Table, name: &str) -> &'t toml::Table {
    root.get(name)
        .and_then(toml::Value::as_table)
        .unwrap_or_else(|| panic!("no [{name}] table"))
}

#[test]
fn the_built_in_profile_writes_every_default() {
    let mut failures = Vec::new();
    let root: toml::Table = BUILTIN_SOURCE.parse().unwrap();
    let vehicle = section_of(&root, "vehicle");
    let what = "compiler/src/profile/default.toml [vehicle]";
    toml_section(&mut failures, what, vehicle, &names(None));
    // No fence by default: the file shows one in a comment.
    if !BUILTIN_SOURCE.contains("\n# geofence = {") {
        failures.push(format!("{what}: no `# geofence = {{ ... }}` example"));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    assert_eq!(Profile::builtin().vehicle, Limits::default());
}

#[test]
fn the_default_world_writes_every_default() {
    let mut failures = Vec::new();
    let root: toml::Table = DEFAULT_WORLD.parse().unwrap();
    for s in SECTIONS {
        let what = format!("missions/default_world.toml {}", s.header());
        toml_section(
            &mut failures,
            &what,
            section_of(&root, s.name()),
            &names(Some(s)),
        );
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    let world = default_world();
    assert_eq!(world.vehicle, VehicleSpec::default());
    assert_eq!(world.battery, BatterySpec::default());
}

/// The rows of the first table after the heading that contains `heading`, each by its
/// columns' names in lower case.
fn doc_rows(text: &str, heading: &str) -> Vec<BTreeMap<String, String>> {
    let mut lines = text
        .lines()
        .skip_while(|l| !(l.starts_with("###") && l.contains(heading)))
        .skip(1)
        .take_while(|l| !l.starts_with('#'))
        .filter(|l| l.starts_with('|'));
    let cells = |l: &str| -> Vec<String> {
        l.trim()
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect()
    };
    let Some(header) = lines.next() else {
        panic!("no table under `{heading}`");
    };
    let columns: Vec<String> = cells(header).iter().map(|c| c.to_lowercase()).collect();
    lines
        .skip(1)
        .map(|l| columns.iter().cloned().zip(cells(l)).collect())
        .collect()
}

/// A doc's table of keys: the table's default and unit in each row, and, where the doc has a
/// range column, the rule.
fn doc_table(
    failures: &mut Vec<String>,
    what: &str,
    rows: &[BTreeMap<String, String>],
    names: &[&str],
) {
    let written: Vec<String> = rows.iter().map(|r| r["key"].replace('`', "")).collect();
    compare_keys(failures, what, &written, names);
    for (row, name) in rows.iter().zip(&written) {
        let Some(k) = key(name) else {
            continue;
        };
        let (default, range) = match &k.value {
            Value::Number(n) => (format!("{:?}", n.default), rule_as_docs_write_it(n.rule)),
            Value::Fence => ("none".to_string(), "each `min < max`".to_string()),
        };
        let documented = row["default"].as_str();
        let same = match (documented.parse::<f64>(), k.number()) {
            (Ok(d), Some(n)) => d == n.default,
            _ => documented == default,
        };
        if !same {
            failures.push(format!(
                "{what}: `{name}` defaults to {documented}, the table's default is {default}"
            ));
        }
        let unit = row["unit"].replace('²', "^2");
        if unit != k.unit {
            failures.push(format!(
                "{what}: `{name}` in {unit}, the table's unit is {}",
                k.unit
            ));
        }
        if let Some(documented) = row.get("range")
            && !documented.starts_with(&range)
        {
            failures.push(format!(
                "{what}: `{name}`'s range is {documented:?}, the table's rule {range:?}"
            ));
        }
    }
}

/// docs/language.md's short form of each rule.
fn rule_as_docs_write_it(rule: Rule) -> String {
    match rule {
        Rule::Positive => "> 0".to_string(),
        Rule::NonNegative => "≥ 0".to_string(),
        Rule::Under(hi) => format!("0 to below {hi}"),
        Rule::Between(lo, hi) => format!("{lo} < x < {hi}"),
        Rule::UpTo(hi) => format!("> 0, ≤ {hi}"),
        Rule::Within(lo, hi) => format!("{lo} to {hi}"),
    }
}

#[test]
fn the_docs_write_every_key_with_its_default() {
    let mut failures = Vec::new();
    let language = read("docs/language.md");
    let rows = doc_rows(&language, "`[vehicle]` (optional table)");
    doc_table(&mut failures, "docs/language.md 13.6", &rows, &names(None));
    let world = read("docs/world.md");
    for s in SECTIONS {
        let heading = format!("### `{}`", s.header());
        let rows = doc_rows(&world, &heading);
        let what = format!("docs/world.md {}", s.header());
        doc_table(&mut failures, &what, &rows, &names(Some(s)));
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// The one default outside the table: a world's ceiling is its bounds', and the default room's
/// is the profile's `max_altitude`.
#[test]
fn the_default_rooms_ceiling_is_the_profiles() {
    assert_eq!(
        default_world().bounds.ceiling,
        Limits::default().max_altitude
    );
    // The profile has no capacity: its percentages are of a full battery, where a world starts.
    assert_eq!(BatterySpec::default().initial, 100.0);
}
