//! Levels per code, as rustc's `-A`, `-W` and `-D` set them per lint: `tmlc -A TML0602` hides
//! that warning, `-D TML0602` makes it an error, `-W TML0602` a warning again, and the group
//! `warnings` stands for every code whose level is warning. For each code the last setting that
//! names it, itself or through the group, wins.
//!
//! Only warnings can be lowered: a code whose level is error stops the mission from compiling
//! (the file cannot be read, a name is unknown, a value has no meaning), so allowing it or making
//! it a warning is refused. `-D` on an error changes nothing.

use crate::codes::{self, Code};
use crate::{Diagnostic, Level, suggest};
use std::borrow::Cow;
use std::collections::BTreeMap;

/// What `-A`, `-W` and `-D` ask for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Setting {
    Allow,
    Warn,
    Deny,
}

impl Setting {
    /// The command line's flag.
    pub fn flag(self) -> &'static str {
        match self {
            Setting::Allow => "-A",
            Setting::Warn => "-W",
            Setting::Deny => "-D",
        }
    }
}

/// The group that stands for every code whose level is warning.
pub const WARNINGS: &str = "warnings";

/// The settings given, per code; a code not here is reported at its own level.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Levels {
    codes: BTreeMap<Code, Given>,
}

/// A code's setting, and whether it came from the group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Given {
    setting: Setting,
    by_group: bool,
}

impl Levels {
    /// Sets `what`, a code (`TML0602`, `tml0602`, `0602`, `602`) or `warnings`, to `setting`,
    /// over what was set before. The error is a usage error's message: an unknown name (with the
    /// closest one), or an error lowered.
    pub fn set(&mut self, setting: Setting, what: &str) -> Result<(), String> {
        if what == WARNINGS {
            for info in codes::ALL.iter().filter(|i| i.level == Level::Warning) {
                let given = Given {
                    setting,
                    by_group: true,
                };
                self.codes.insert(info.code, given);
            }
            return Ok(());
        }
        let flag = setting.flag();
        let Some(info) = codes::lookup(what) else {
            // Nearest first, so that of codes a slip apart the nearest in number is suggested.
            let mut names: Vec<(u16, String)> = codes::ALL
                .iter()
                .map(|i| (i.code.0, i.code.to_string()))
                .collect();
            if let Some(n) = codes::number(what) {
                names.sort_by_key(|(code, _)| code.abs_diff(n));
            }
            let candidates =
                std::iter::once(WARNINGS).chain(names.iter().map(|(_, name)| name.as_str()));
            let hint = match suggest::closest(what, candidates) {
                Some(better) => format!("did you mean `{flag} {better}`?"),
                None => format!("codes look like TML0602, and `{WARNINGS}` is every warning"),
            };
            return Err(format!(
                "`{flag} {what}`: no diagnostic code or group `{what}`; {hint}"
            ));
        };
        match (info.level, setting) {
            (Level::Warning, _) => {
                let given = Given {
                    setting,
                    by_group: false,
                };
                self.codes.insert(info.code, given);
                Ok(())
            }
            (Level::Error | Level::Note, Setting::Deny) => Ok(()),
            (Level::Error | Level::Note, Setting::Allow | Setting::Warn) => Err(format!(
                "`{flag} {what}`: {} ({}) is an error: a mission with one cannot be compiled, so it \
                 cannot be allowed or made a warning; only warnings can",
                info.code, info.summary
            )),
        }
    }

    /// Whether nothing was set, so every code is reported at its own level.
    pub fn is_empty(&self) -> bool {
        self.codes.is_empty()
    }

    /// Whether `code`'s diagnostics are hidden.
    pub fn allows(&self, code: Code) -> bool {
        self.codes
            .get(&code)
            .is_some_and(|g| g.setting == Setting::Allow)
    }

    /// The diagnostics as they are reported: the allowed ones left out, the denied warnings made
    /// errors with a note naming the flag, the others as they are.
    pub fn apply<'d>(&self, diagnostics: &'d [Diagnostic]) -> Cow<'d, [Diagnostic]> {
        let touched = |d: &Diagnostic| {
            d.level == Level::Warning
                && self
                    .codes
                    .get(&d.code)
                    .is_some_and(|g| g.setting != Setting::Warn)
        };
        if !diagnostics.iter().any(touched) {
            return Cow::Borrowed(diagnostics);
        }
        let reported = diagnostics.iter().filter_map(|d| {
            let given = self
                .codes
                .get(&d.code)
                .filter(|_| d.level == Level::Warning);
            match given {
                None => Some(d.clone()),
                Some(g) => match g.setting {
                    Setting::Allow => None,
                    Setting::Warn => Some(d.clone()),
                    Setting::Deny => {
                        let note = match g.by_group {
                            true => format!("`-D {WARNINGS}` makes every warning an error"),
                            false => format!("`-D {}` makes this warning an error", d.code),
                        };
                        Some(
                            Diagnostic {
                                level: Level::Error,
                                ..d.clone()
                            }
                            .with_note(note),
                        )
                    }
                },
            }
        });
        Cow::Owned(reported.collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Span;

    fn diagnostics() -> Vec<Diagnostic> {
        [
            codes::LABEL_NEVER_READ,
            codes::NAME_CASE,
            codes::UNKNOWN_ACTION,
        ]
        .into_iter()
        .map(|code| Diagnostic::new(code, "m", Span::new(0, 1)))
        .collect()
    }

    fn reported(settings: &[(Setting, &str)]) -> Vec<(Code, Level)> {
        let mut levels = Levels::default();
        for &(setting, what) in settings {
            levels.set(setting, what).unwrap();
        }
        let all = diagnostics();
        levels
            .apply(&all)
            .iter()
            .map(|d| (d.code, d.level))
            .collect()
    }

    #[test]
    fn the_last_setting_of_a_code_wins() {
        use Level::{Error, Warning};
        use Setting::{Allow, Deny, Warn};
        let (read, case, action) = (
            codes::LABEL_NEVER_READ,
            codes::NAME_CASE,
            codes::UNKNOWN_ACTION,
        );
        let own = vec![(read, Warning), (case, Warning), (action, Error)];
        assert_eq!(reported(&[]), own);
        assert_eq!(reported(&[(Warn, "warnings")]), own);
        assert_eq!(
            reported(&[(Allow, "TML0602")]),
            [(case, Warning), (action, Error)]
        );
        assert_eq!(
            reported(&[(Deny, "warnings")]),
            [(read, Error), (case, Error), (action, Error)]
        );
        assert_eq!(
            reported(&[(Deny, "warnings"), (Allow, "602")]),
            [(case, Error), (action, Error)]
        );
        assert_eq!(
            reported(&[(Allow, "tml0602"), (Deny, "warnings")]),
            [(read, Error), (case, Error), (action, Error)]
        );
        assert_eq!(
            reported(&[(Deny, "TML0205"), (Warn, "TML0205")]),
            own,
            "-W after -D"
        );
        assert_eq!(reported(&[(Allow, "warnings")]), [(action, Error)]);
        assert_eq!(reported(&[(Deny, "TML0200")]), own, "-D on an error");
    }

    #[test]
    fn a_denied_warning_says_which_flag_made_it_an_error() {
        let mut levels = Levels::default();
        levels.set(Setting::Deny, "TML0602").unwrap();
        let all = diagnostics();
        let out = levels.apply(&all);
        assert_eq!(out[0].notes, ["`-D TML0602` makes this warning an error"]);
        assert!(out[1].notes.is_empty());
        levels.set(Setting::Deny, "warnings").unwrap();
        let out = levels.apply(&all);
        assert_eq!(out[0].notes, ["`-D warnings` makes every warning an error"]);
    }

    #[test]
    fn unknown_names_and_lowered_errors_are_refused() {
        let mut levels = Levels::default();
        let e = levels.set(Setting::Deny, "warning").unwrap_err();
        assert!(e.contains("did you mean `-D warnings`?"), "{e}");
        let e = levels.set(Setting::Allow, "TML0607").unwrap_err();
        assert!(e.contains("did you mean `-A TML0602`?"), "{e}");
        let e = levels.set(Setting::Warn, "nonsense").unwrap_err();
        assert!(e.contains("codes look like TML0602"), "{e}");
        for setting in [Setting::Allow, Setting::Warn] {
            let e = levels.set(setting, "TML0200").unwrap_err();
            assert!(
                e.contains("TML0200 (an action the vehicle profile does not have) is an error")
            );
        }
        assert!(levels.is_empty(), "nothing is set by a refusal");
    }
}
