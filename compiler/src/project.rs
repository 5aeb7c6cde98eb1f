//! The project file, `tml.toml`: which vehicle profile and world the missions in its folder and
//! below are checked with.
//!
//! `tmlc` and the language server both look for it from the mission's folder upward, so the
//! editor and the command line never disagree about a mission. Paths in it are relative to its
//! own folder. Everything it names is optional: without a profile the built-in one is used,
//! without a world only the checks that need none run.

use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::profile::{self, Profile};
use crate::span::Span;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use tml_vehicle::world::{self, World};

pub const FILE_NAME: &str = "tml.toml";

/// The largest project, profile or world file read.
const MAX_BYTES: u64 = 4 << 20;

/// What a `tml.toml` says, with the span of each path for diagnostics.
#[derive(Debug, Default, PartialEq)]
pub struct Project {
    pub profile: Option<(String, Span)>,
    pub world: Option<(String, Span)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProjectFile {
    profile: Option<toml::Spanned<String>>,
    world: Option<toml::Spanned<String>>,
}

pub fn parse(text: &str) -> Result<Project, Box<Diagnostic>> {
    let file: ProjectFile = toml::from_str(text).map_err(|e| {
        let span = e.span().map_or(Span::new(0, text.len().min(1)), |r| {
            Span::new(r.start, r.end)
        });
        Box::new(
            Diagnostic::new(
                codes::PROJECT_INVALID,
                "the project file is not valid",
                span,
            )
            .with_primary_message(e.message().trim().to_string())
            .with_help(
                "a `tml.toml` holds `profile = \"PATH\"` and `world = \"PATH\"`, both optional",
            ),
        )
    })?;
    let spanned = |s: toml::Spanned<String>| {
        let r = s.span();
        // Inside the quotes, as mission diagnostics point at attribute values.
        let span = Span::new(r.start + 1, r.end.saturating_sub(1).max(r.start + 1));
        (s.into_inner(), span)
    };
    Ok(Project {
        profile: file.profile.map(spanned),
        world: file.world.map(spanned),
    })
}

/// The nearest `tml.toml` in `dir` or a folder above it.
pub fn find(dir: &Path) -> Option<PathBuf> {
    dir.ancestors()
        .map(|d| d.join(FILE_NAME))
        .find(|p| p.is_file())
}

/// Problems found in one file: the project file or a file it names.
#[derive(Debug)]
pub struct FileProblems {
    pub path: PathBuf,
    pub text: String,
    pub diagnostics: Vec<Diagnostic>,
}

/// A project file read with what it names. A part that cannot be read is left at its default
/// (the built-in profile, no world) and its problems are kept.
#[derive(Debug)]
pub struct Loaded {
    pub profile: Profile,
    pub world: Option<World>,
    pub problems: Vec<FileProblems>,
    /// Every file read, the project file first, so that a change to any of them can be noticed.
    pub files: Vec<PathBuf>,
}

/// Reads the project file at `path` and the profile and world it names.
pub fn load(path: &Path) -> Loaded {
    load_needed(path, Needed::BOTH)
}

/// What of a project file is read: a profile or world given otherwise (on the command line) is
/// not, so that a problem with it is no problem of the run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Needed {
    pub profile: bool,
    pub world: bool,
}

impl Needed {
    pub const BOTH: Needed = Needed {
        profile: true,
        world: true,
    };
}

/// [`load`], reading only the parts `needed`.
pub fn load_needed(path: &Path, needed: Needed) -> Loaded {
    let mut loaded = Loaded {
        profile: Profile::builtin(),
        world: None,
        problems: Vec::new(),
        files: vec![path.to_path_buf()],
    };
    let text = match read(path) {
        Ok(text) => text,
        Err(why) => {
            // The project file itself (TML1100), not a file it names (TML1101).
            let d = Diagnostic::new(
                codes::PROJECT_INVALID,
                format!("cannot read the project file `{}`: {why}", path.display()),
                Span::UNKNOWN,
            );
            loaded.problem(path, String::new(), d);
            return loaded;
        }
    };
    let project = match parse(&text) {
        Ok(p) => p,
        Err(d) => {
            loaded.problem(path, text, *d);
            return loaded;
        }
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    if let Some((name, span)) = project.profile.as_ref().filter(|_| needed.profile) {
        let target = dir.join(name);
        loaded.files.push(target.clone());
        match read_profile(&target) {
            Ok(p) => loaded.profile = p,
            Err(problem) => loaded.named_problem(path, &text, *span, "profile", problem),
        }
    }
    if let Some((name, span)) = project.world.as_ref().filter(|_| needed.world) {
        let target = dir.join(name);
        loaded.files.push(target.clone());
        match read_world(&target) {
            Ok(w) => loaded.world = Some(w),
            Err(problem) => loaded.named_problem(path, &text, *span, "world", problem),
        }
    }
    loaded
}

/// Why a named file could not be used.
#[derive(Debug)]
pub enum Problem {
    Unreadable {
        path: PathBuf,
        why: String,
    },
    /// It was read and has errors of its own.
    Broken(FileProblems),
}

pub fn read_profile(path: &Path) -> Result<Profile, Problem> {
    read_with(path, profile::load)
}

pub fn read_world(path: &Path) -> Result<World, Problem> {
    read_with(path, |text| {
        world::parse(text).map_err(|errors| crate::feasibility::world::diagnostics(&errors))
    })
}

fn read_with<T>(
    path: &Path,
    parse: impl FnOnce(&str) -> Result<T, Vec<Diagnostic>>,
) -> Result<T, Problem> {
    let text = read(path).map_err(|why| Problem::Unreadable {
        path: path.to_path_buf(),
        why,
    })?;
    parse(&text).map_err(|diagnostics| {
        Problem::Broken(FileProblems {
            path: path.to_path_buf(),
            text,
            diagnostics,
        })
    })
}

impl Loaded {
    /// A file named at `span` of the project file `path` cannot be used.
    fn named_problem(&mut self, path: &Path, text: &str, span: Span, what: &str, problem: Problem) {
        match problem {
            Problem::Unreadable { path: target, why } => {
                self.problem(path, text.to_string(), unreadable(&target, &why, span));
            }
            Problem::Broken(own) => {
                self.problem(path, text.to_string(), broken(&own.path, what, span));
                self.problems.push(own);
            }
        }
    }

    fn problem(&mut self, path: &Path, text: String, diagnostic: Diagnostic) {
        match self.problems.iter_mut().find(|p| p.path == path) {
            Some(p) => p.diagnostics.push(diagnostic),
            None => self.problems.push(FileProblems {
                path: path.to_path_buf(),
                text,
                diagnostics: vec![diagnostic],
            }),
        }
    }

    pub fn has_problems(&self) -> bool {
        !self.problems.is_empty()
    }
}

fn read(path: &Path) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(MAX_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(format!("it is larger than {} MiB", MAX_BYTES >> 20));
    }
    String::from_utf8(bytes).map_err(|_| "it is not UTF-8 text".to_string())
}

fn unreadable(path: &Path, why: &str, span: Span) -> Diagnostic {
    Diagnostic::new(
        codes::PROJECT_FILE,
        format!("cannot read `{}`: {why}", path.display()),
        span,
    )
    .with_help("paths in `tml.toml` are relative to the folder it is in")
}

fn broken(path: &Path, what: &str, span: Span) -> Diagnostic {
    Diagnostic::new(
        codes::PROJECT_FILE,
        format!("the {what} `{}` has errors", path.display()),
        span,
    )
    .with_primary_message(format!("this {what}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_keys_are_optional_and_spans_are_inside_the_quotes() {
        assert_eq!(parse("").unwrap(), Project::default());
        let text = "profile = \"p/quad.toml\"\n";
        let project = parse(text).unwrap();
        let (name, span) = project.profile.unwrap();
        assert_eq!(
            (name.as_str(), &text[span.range()]),
            ("p/quad.toml", "p/quad.toml")
        );
    }

    #[test]
    fn unknown_keys_and_bad_toml_are_project_errors() {
        for text in ["profil = \"x\"", "profile = ", "profile = 3", "[world]\n"] {
            let d = parse(text).unwrap_err();
            assert_eq!(d.code, codes::PROJECT_INVALID, "{text}");
            assert!(d.primary.span.end as usize <= text.len(), "{text}");
        }
    }

    #[test]
    fn a_missing_profile_falls_back_to_the_built_in_one_with_a_problem() {
        let dir = std::env::temp_dir().join(format!("tml-project-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(FILE_NAME);
        std::fs::write(&path, "profile = \"missing.toml\"\n").unwrap();
        let loaded = load(&path);
        assert_eq!(loaded.profile.name, Profile::builtin().name);
        assert_eq!(loaded.problems.len(), 1);
        assert_eq!(loaded.problems[0].diagnostics[0].code, codes::PROJECT_FILE);
        assert_eq!(loaded.files.len(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
