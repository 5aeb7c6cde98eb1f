//! The long explanations (`compiler/explain/TMLnnnn.md`, printed by `tmlc --explain`) are
//! tested as code. Each file's first line is `# TMLnnnn: <summary>` with its code's summary, its
//! prose says "This is an error." or "This is a warning.", and the first code block under
//! `## Example` and under `## Fix` behaves as claimed:
//!
//! - a ```xml Example draws its code with the stated severity, and no code the prose does not
//!   name (a cascade the reader is told of); a ```xml Fix checks with no diagnostic at all;
//! - a ```toml Example (profile codes) fails to load with its code; a ```toml Fix loads;
//! - for the world file codes (TML09xx), the same through `tml_vehicle::world::parse`;
//! - for the project file codes (TML11xx), the same through `project::load`, in a folder that
//!   holds a profile and a world (`project_codes`).
//!
//! The graph checks' examples (TML08xx) go through the whole compiler (`compile::compile_source`),
//! since their findings need the lowered mission; the feasibility checks' (TML10xx) through it
//! too, in the default world (`tml_vehicle::world::default_world()`) with the built-in profile's
//! vehicle; the others through `check` alone.

mod support;

use tml_compiler::check;
use tml_compiler::codes::{self, Code, CodeInfo};
use tml_compiler::compile::{self, Options};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::{self, Profile};
use tml_compiler::project;
use tml_compiler::{Diagnostic, Level};

/// Codes whose Example cannot be written inline and checked with the default limits; their Fix
/// is still checked. Keep this list minimal: every other code's Example is run.
const EXAMPLE_NOT_INLINE: &[Code] = &[
    // The example stands for Latin-1 bytes, which a UTF-8 Markdown file cannot hold.
    codes::INVALID_UTF8,
    // 129 nested elements would bury the point of the example.
    codes::TOO_DEEP,
    // A 64 MiB file cannot stand in a Markdown file.
    codes::TOO_LARGE,
    // 65 attributes on one element would bury the point of the example.
    codes::TOO_MANY,
    // Millions of (event, task) pairs would bury it too.
    codes::ANALYSIS_SKIPPED,
    // No leg in the default room outlasts the built-in profile's 120 s action timeout.
    codes::TOO_SLOW,
];

/// A fenced code block: its language tag and its text.
struct Block<'t> {
    lang: &'t str,
    text: String,
}

/// The first fenced block of the section under the heading `## {heading}` (up to the next `## `
/// heading), or why there is none.
fn block<'t>(explanation: &'t str, heading: &str) -> Result<Block<'t>, String> {
    let title = format!("## {heading}");
    let mut lines = explanation
        .lines()
        .skip_while(|line| line.trim_end() != title);
    if lines.next().is_none() {
        return Err(format!("no `{title}` heading"));
    }
    while let Some(line) = lines.next() {
        if line.starts_with("## ") {
            break;
        }
        if let Some(lang) = line.strip_prefix("```") {
            let mut text = String::new();
            for line in lines.by_ref() {
                if line.trim_end() == "```" {
                    return Ok(Block {
                        lang: lang.trim(),
                        text,
                    });
                }
                text.push_str(line);
                text.push('\n');
            }
            return Err(format!("the code block under `{title}` is not closed"));
        }
    }
    Err(format!("no code block under `{title}`"))
}

fn describe(diagnostics: &[Diagnostic]) -> String {
    if diagnostics.is_empty() {
        return "nothing".to_string();
    }
    let all: Vec<String> = diagnostics
        .iter()
        .map(|d| format!("{:?} {}: {}", d.level, d.code, d.message))
        .collect();
    all.join("; ")
}

/// The severity the prose states, with its lines joined.
fn stated_severity(prose: &str) -> Result<Level, String> {
    let prose = prose.split_whitespace().collect::<Vec<_>>().join(" ");
    match (
        prose.contains("This is an error."),
        prose.contains("This is a warning."),
    ) {
        (true, false) => Ok(Level::Error),
        (false, true) => Ok(Level::Warning),
        _ => Err(r#"the prose must say either "This is an error." or "This is a warning.""#.into()),
    }
}

/// What is wrong with an Example's diagnostics, if anything.
fn example_problem(
    code: Code,
    prose: &str,
    severity: Option<Level>,
    found: &[Diagnostic],
) -> Option<String> {
    let Some(own) = found.iter().find(|d| d.code == code) else {
        return Some(format!(
            "the Example draws no {code}, but {}",
            describe(found)
        ));
    };
    if let Some(other) = found.iter().find(|d| !prose.contains(&d.code.to_string())) {
        return Some(format!(
            "the Example also draws {}, which the prose does not mention: {}",
            other.code,
            describe(found)
        ));
    }
    match severity {
        Some(stated) if own.level != stated => Some(format!(
            "the prose says {stated:?}, but the Example draws {}",
            describe(found)
        )),
        _ => None,
    }
}

fn check_xml(code: Code, text: &str) -> Vec<Diagnostic> {
    let (profile, limits) = (Profile::builtin(), InputLimits::default());
    if code.0 / 100 == 8 {
        compile::compile_source(text, &profile, &limits, Options::default()).diagnostics
    } else if code.0 / 100 == 10 {
        let world = tml_vehicle::world::default_world();
        let feasibility = compile::Feasibility::In(&world);
        compile::compile_source_in(text, &profile, &limits, Options::default(), feasibility)
            .diagnostics
    } else {
        check::check_source(text, &profile, &limits).diagnostics
    }
}

fn is_world(code: Code) -> bool {
    code.0 / 100 == 9
}

fn is_project(code: Code) -> bool {
    code.0 / 100 == 11
}

/// The codes a project file draws when it is read in a folder that holds `profiles/quad.toml`
/// (the built-in profile) and `worlds/hall.toml` (the default world), and nothing else.
fn project_codes(text: &str) -> Vec<Diagnostic> {
    let dir = support::temp_dir("tml-explain", "project");
    for (file, source) in [
        ("profiles/quad.toml", profile::BUILTIN_SOURCE),
        ("worlds/hall.toml", tml_vehicle::world::DEFAULT_WORLD),
    ] {
        let file = dir.join(file);
        std::fs::create_dir_all(file.parent().unwrap()).unwrap();
        std::fs::write(file, source).unwrap();
    }
    let path = dir.join(project::FILE_NAME);
    std::fs::write(&path, text).unwrap();
    let loaded = project::load(&path);
    std::fs::remove_dir_all(&dir).unwrap();
    loaded
        .problems
        .into_iter()
        .flat_map(|p| p.diagnostics)
        .collect()
}

/// The codes a world file draws, or `None` when it reads.
fn world_codes(text: &str) -> Option<Vec<&'static str>> {
    tml_vehicle::world::parse(text)
        .err()
        .map(|errors| errors.iter().map(|e| e.code).collect())
}

/// A world Example must draw its code and no other (world errors are all errors).
fn world_problem(code: Code, found: &[&str]) -> Option<String> {
    let own = code.to_string();
    (found.is_empty() || found.iter().any(|c| *c != own))
        .then(|| format!("the Example draws {found:?}, not only {own}"))
}

/// The problems with one code's explanation, if any.
fn problems(info: &CodeInfo) -> Vec<String> {
    let mut out = Vec::new();
    let code = info.code;
    let title = format!("# {code}: {}", info.summary);
    let first = info.explanation.lines().next().unwrap_or_default();
    if first != title {
        out.push(format!("the first line is {first:?}, not {title:?}"));
    }
    let example_at = info.explanation.find("\n## Example\n");
    let fix_at = info.explanation.find("\n## Fix\n");
    if !matches!((example_at, fix_at), (Some(e), Some(f)) if e < f) {
        out.push("the headings must be `## Example`, then `## Fix`".to_string());
    }
    let prose = &info.explanation[..example_at.unwrap_or(0)];
    let severity = stated_severity(prose).map_err(|e| out.push(e)).ok();

    match block(info.explanation, "Example") {
        Err(e) => out.push(e),
        Ok(_) if EXAMPLE_NOT_INLINE.contains(&code) => {}
        Ok(Block { lang: "xml", text }) => {
            out.extend(example_problem(
                code,
                prose,
                severity,
                &check_xml(code, &text),
            ));
        }
        Ok(Block { lang: "toml", text }) if is_world(code) => match world_codes(&text) {
            None => out.push(format!("the Example world reads; expected {code}")),
            Some(found) => out.extend(world_problem(code, &found)),
        },
        Ok(Block { lang: "toml", text }) if is_project(code) => {
            let found = project_codes(&text);
            out.extend(example_problem(code, prose, severity, &found));
        }
        Ok(Block { lang: "toml", text }) => match profile::load(&text) {
            Ok(_) => out.push(format!("the Example profile loads; expected {code}")),
            Err(found) => out.extend(example_problem(code, prose, severity, &found)),
        },
        Ok(Block { lang, .. }) => out.push(format!("the Example is ```{lang}, not xml or toml")),
    }

    match block(info.explanation, "Fix") {
        Err(e) => out.push(e),
        Ok(Block { lang: "xml", text }) => {
            let found = check_xml(code, &text);
            if !found.is_empty() {
                out.push(format!("the Fix is not clean: {}", describe(&found)));
            }
        }
        Ok(Block { lang: "toml", text }) if is_world(code) => {
            if let Some(found) = world_codes(&text) {
                out.push(format!("the Fix world does not read: {found:?}"));
            }
        }
        Ok(Block { lang: "toml", text }) if is_project(code) => {
            let found = project_codes(&text);
            if !found.is_empty() {
                out.push(format!(
                    "the Fix project file does not read: {}",
                    describe(&found)
                ));
            }
        }
        Ok(Block { lang: "toml", text }) => {
            if let Err(found) = profile::load(&text) {
                out.push(format!(
                    "the Fix profile does not load: {}",
                    describe(&found)
                ));
            }
        }
        Ok(Block { lang, .. }) => out.push(format!("the Fix is ```{lang}, not xml or toml")),
    }
    out
}

#[test]
fn the_world_codes_are_the_simulators() {
    let registered: Vec<String> = codes::ALL
        .iter()
        .filter(|info| is_world(info.code))
        .map(|info| info.code.to_string())
        .collect();
    assert_eq!(registered, tml_vehicle::world::codes::ALL);
}

#[test]
fn every_explanation_behaves_as_it_says() {
    let failures: Vec<String> = codes::ALL
        .iter()
        .flat_map(|info| {
            problems(info)
                .into_iter()
                .map(move |p| format!("compiler/explain/{}.md: {p}", info.code))
        })
        .collect();
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn blocks_are_found_in_their_section() {
    let text = "# T\n\nProse.\n\n## Example\n\n```xml\n<a/>\n```\n\n## Fix\n\nNo block.\n";
    let example = block(text, "Example").unwrap();
    assert_eq!((example.lang, example.text.as_str()), ("xml", "<a/>\n"));
    assert!(block(text, "Fix").is_err());
    assert!(block(text, "Missing").is_err());
}

/// `docs/diagnostics.md` lists every code, in order, and no other, each with the registry's level
/// and its summary (which the document may quote code in, or follow with the limit's default).
#[test]
fn the_diagnostics_document_lists_every_code() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/diagnostics.md"))
        .expect("docs/diagnostics.md");
    let listed: Vec<(String, String, String)> = text
        .lines()
        .filter_map(|line| {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            (cells.len() >= 5 && cells[1].starts_with("TML") && cells[1].len() == 7).then(|| {
                (
                    cells[1].to_string(),
                    cells[2].to_string(),
                    cells[3].to_string(),
                )
            })
        })
        .collect();
    let plain = |s: &str| s.replace('`', "");
    let codes_listed: Vec<&str> = listed.iter().map(|(c, _, _)| c.as_str()).collect();
    let registered: Vec<String> = codes::ALL.iter().map(|i| i.code.to_string()).collect();
    assert_eq!(codes_listed, registered);
    for ((code, level, summary), info) in listed.iter().zip(codes::ALL) {
        assert_eq!(level, info.level.as_str(), "{code}: the document's level");
        assert!(
            plain(summary).starts_with(&plain(info.summary)),
            "{code}: the document says {summary:?}, the registry {:?}",
            info.summary
        );
    }
}
