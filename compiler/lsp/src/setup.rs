//! Which profile and world a mission is checked with: the nearest `tml.toml`, else the editor's
//! settings, else the built-in profile and no world (`docs/editors.md`).
//!
//! Each setup is loaded once and kept while the files it was read from are unchanged (their
//! modification times are compared on every use, so edits made outside the editor count too).

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::SystemTime;
use tml_compiler::levels::{Levels, Setting, WARNINGS};
use tml_compiler::profile::Profile;
use tml_compiler::project::{self, FileProblems, Problem};
use tml_compiler::vehicle::world::World;

/// The editor's settings: `initializationOptions`, or `settings.tml` of
/// `workspace/didChangeConfiguration`.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(rename_all = "camelCase")]
pub struct Settings {
    /// A profile for missions under no `tml.toml`; relative to the workspace root.
    pub profile: Option<String>,
    /// A world for the feasibility checks of missions under no `tml.toml`.
    pub world: Option<String>,
    /// How long typing must pause before a mission is checked again.
    pub debounce_ms: Option<u64>,
    /// Where explanations are linked to, with `{code}` for the code.
    pub explanation_url: Option<String>,
    /// Levels per code, as `tmlc -A`, `-W` and `-D` set them.
    pub diagnostics: Option<DiagnosticSettings>,
}

/// `diagnostics`: `{"levels": {"TML0602": "allow", "warnings": "deny"}}`.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DiagnosticSettings {
    #[serde(default)]
    pub levels: BTreeMap<String, LevelSetting>,
}

/// A code's level in the settings: `tmlc -A`, `-W`, `-D`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum LevelSetting {
    Allow,
    Warn,
    Deny,
}

/// Keys of the `tml` section that editors keep for themselves (`editors/vscode`).
const CLIENT_KEYS: &[&str] = &["serverPath", "trace", "detectMissions"];

impl Settings {
    /// Reads `{"tml": {...}}` or the bare object; `null` and an empty list (as some clients
    /// encode an empty table) are the defaults. Keys it does not know are ignored and named in
    /// the warnings, but for those the editors keep for themselves.
    pub fn from_json(value: &serde_json::Value) -> Result<(Settings, Vec<String>), String> {
        let value = value.get("tml").unwrap_or(value);
        let empty = value.is_null() || value.as_array().is_some_and(Vec::is_empty);
        if empty {
            return Ok((Settings::default(), Vec::new()));
        }
        let settings =
            serde_json::from_value(value.clone()).map_err(|e| format!("the tml settings: {e}"))?;
        let known = [
            "profile",
            "world",
            "debounceMs",
            "explanationUrl",
            "diagnostics",
        ];
        let unknown = value
            .as_object()
            .into_iter()
            .flat_map(|o| o.keys())
            .filter(|k| !known.contains(&k.as_str()) && !CLIENT_KEYS.contains(&k.as_str()))
            .map(|k| {
                format!(
                    "the tml settings: `{k}` is not a setting; ignored (there are {})",
                    known.join(", ")
                )
            })
            .collect();
        Ok((settings, unknown))
    }

    /// The levels `diagnostics.levels` gives: the group `warnings` first, then each code, so
    /// that a code's own level wins over the group's (an object has no order). What cannot be
    /// set is named in the warnings and left out.
    pub fn levels(&self) -> (Levels, Vec<String>) {
        let mut levels = Levels::default();
        let mut warnings = Vec::new();
        let given = self.diagnostics.iter().flat_map(|d| &d.levels);
        let (group, codes): (Vec<_>, Vec<_>) = given.partition(|(k, _)| k.as_str() == WARNINGS);
        for (what, level) in group.into_iter().chain(codes) {
            let setting = match level {
                LevelSetting::Allow => Setting::Allow,
                LevelSetting::Warn => Setting::Warn,
                LevelSetting::Deny => Setting::Deny,
            };
            if let Err(e) = levels.set(setting, what) {
                warnings.push(format!(
                    "the tml settings: `diagnostics.levels`: {e}; ignored"
                ));
            }
        }
        (levels, warnings)
    }
}

/// What a mission is checked with.
pub struct Setup {
    pub profile: Profile,
    pub world: Option<World>,
    /// Problems of the files the setup was read from; published on those files.
    pub problems: Vec<FileProblems>,
    /// Problems without a file to show them in (a setting naming a missing file).
    pub messages: Vec<String>,
    /// The project file it came from, if any.
    pub project: Option<PathBuf>,
    stamps: Vec<(PathBuf, Option<SystemTime>)>,
}

impl Setup {
    /// Every file it was read from.
    pub fn files(&self) -> impl Iterator<Item = &Path> {
        self.stamps.iter().map(|(path, _)| path.as_path())
    }

    fn stale(&self) -> bool {
        self.stamps
            .iter()
            .any(|(path, when)| modified(path) != *when)
    }
}

pub struct Setups {
    settings: Settings,
    root: Option<PathBuf>,
    by_project: BTreeMap<PathBuf, Rc<Setup>>,
    from_settings: Option<Rc<Setup>>,
}

impl Setups {
    pub fn new(settings: Settings, root: Option<PathBuf>) -> Setups {
        Setups {
            settings,
            root,
            by_project: BTreeMap::new(),
            from_settings: None,
        }
    }

    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    pub fn set_settings(&mut self, settings: Settings) {
        if settings != self.settings {
            self.settings = settings;
            self.from_settings = None;
        }
    }

    /// The setup of the mission at `path` (`None` for a document that is not a file).
    pub fn for_mission(&mut self, path: Option<&Path>) -> Rc<Setup> {
        let found = path.and_then(Path::parent).and_then(project::find);
        match found {
            Some(file) => {
                let fresh = self.by_project.get(&file).filter(|s| !s.stale()).cloned();
                fresh.unwrap_or_else(|| {
                    let setup = Rc::new(from_project(&file));
                    self.by_project.insert(file, setup.clone());
                    setup
                })
            }
            None => {
                let fresh = self.from_settings.as_ref().filter(|s| !s.stale()).cloned();
                fresh.unwrap_or_else(|| {
                    let setup = Rc::new(from_settings(&self.settings, self.root.as_deref()));
                    self.from_settings = Some(setup.clone());
                    setup
                })
            }
        }
    }

    /// Forgets every setup, so that the next use reads the files again.
    pub fn clear(&mut self) {
        self.by_project.clear();
        self.from_settings = None;
    }
}

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

fn stamps(files: Vec<PathBuf>) -> Vec<(PathBuf, Option<SystemTime>)> {
    files
        .into_iter()
        .map(|f| {
            let when = modified(&f);
            (f, when)
        })
        .collect()
}

fn from_project(file: &Path) -> Setup {
    let loaded = project::load(file);
    Setup {
        profile: loaded.profile,
        world: loaded.world,
        problems: loaded.problems,
        messages: Vec::new(),
        project: Some(file.to_path_buf()),
        stamps: stamps(loaded.files),
    }
}

fn from_settings(settings: &Settings, root: Option<&Path>) -> Setup {
    let resolve = |name: &str| match root {
        Some(root) => root.join(name),
        None => PathBuf::from(name),
    };
    let mut setup = Setup {
        profile: Profile::builtin(),
        world: None,
        problems: Vec::new(),
        messages: Vec::new(),
        project: None,
        stamps: Vec::new(),
    };
    let mut files = Vec::new();
    if let Some(name) = &settings.profile {
        let path = resolve(name);
        files.push(path.clone());
        match project::read_profile(&path) {
            Ok(p) => setup.profile = p,
            Err(problem) => setup.problem("profile", problem),
        }
    }
    if let Some(name) = &settings.world {
        let path = resolve(name);
        files.push(path.clone());
        match project::read_world(&path) {
            Ok(w) => setup.world = Some(w),
            Err(problem) => setup.problem("world", problem),
        }
    }
    setup.stamps = stamps(files);
    setup
}

impl Setup {
    fn problem(&mut self, what: &str, problem: Problem) {
        let meanwhile = match what {
            "profile" => "checking with the built-in profile",
            _ => "checking without a world",
        };
        match problem {
            Problem::Unreadable { path, why } => self.messages.push(format!(
                "tml: cannot read the {what} `{}` of the setting `tml.{what}`: {why}; {meanwhile}",
                path.display()
            )),
            Problem::Broken(own) => {
                self.messages.push(format!(
                    "tml: the {what} `{}` of the setting `tml.{what}` has errors; {meanwhile}",
                    own.path.display()
                ));
                self.problems.push(own);
            }
        }
    }
}
