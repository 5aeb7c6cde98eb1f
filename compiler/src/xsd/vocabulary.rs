//! The schema's names: the profile's actions, arguments, skills and parameters and the
//! language's comparisons and termination modes, each as a union of the spellings offered for
//! completion (documented from the profile) and a pattern per spelling the checker accepts.

use super::pattern::fold_pattern;
use super::write::Xsd;
use crate::mission::{Comparison, Mode};
use crate::profile::describe::{self, Style};
use crate::profile::{ParamType, Profile, names_fold};
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// A spelling offered for completion, with its documentation.
struct Word {
    spelling: String,
    doc: String,
}

/// A spelling that validates but is not offered (a D0 form), with why.
struct Hidden {
    spelling: String,
    note: String,
}

/// A name's current spellings, offered with its documentation, and its D0 ones, which validate
/// but are not offered.
fn spellings<'a>(
    words: &mut Vec<Word>,
    hidden: &mut Vec<Hidden>,
    name: &str,
    aliases: &[String],
    legacy: impl Iterator<Item = &'a str>,
    doc: String,
) {
    words.push(Word {
        spelling: name.trim().to_string(),
        doc: doc.clone(),
    });
    for alias in aliases {
        words.push(Word {
            spelling: alias.trim().to_string(),
            doc: format!("Another name of {name}. {doc}"),
        });
    }
    for spelling in legacy {
        hidden.push(Hidden {
            spelling: spelling.trim().to_string(),
            note: format!("the D0 form of {name} (TML0206)"),
        });
    }
}

pub(super) fn names(x: &mut Xsd, profile: &Profile) {
    x.section("Names: the profile's vocabulary and the language's words");

    // Actions.
    let mut words = Vec::new();
    let mut hidden = Vec::new();
    for action in &profile.actions {
        let legacy = action.legacy.iter().map(|l| l.name.as_str());
        let doc = action_doc(action);
        spellings(
            &mut words,
            &mut hidden,
            &action.name,
            &action.aliases,
            legacy,
            doc,
        );
    }
    names_type(
        x,
        "ActionName",
        "An action of the vehicle profile (unknown: TML0200). Spellings that differ in case, \
         `_` or spaces validate too (tmlc warns, TML0205), as do D0 names (TML0206).",
        &words,
        &hidden,
    );

    // Argument names: every action's, since which action takes which is not the schema's to say.
    let mut by_spelling: Vec<(String, Vec<String>)> = Vec::new();
    let mut hidden = Vec::new();
    for action in &profile.actions {
        for argument in &action.arguments {
            let doc = format!("{}: {}", action.name, argument_doc(argument));
            let mut add = |spelling: &str, doc: String| {
                let spelling = spelling.trim().to_string();
                match by_spelling.iter_mut().find(|(s, _)| *s == spelling) {
                    Some((_, docs)) => docs.push(doc),
                    None => by_spelling.push((spelling, vec![doc])),
                }
            };
            add(&argument.name, doc.clone());
            for alias in &argument.aliases {
                add(alias, format!("another name of `{}`, {doc}", argument.name));
            }
            for legacy in &argument.legacy {
                hidden.push(Hidden {
                    spelling: legacy.name.trim().to_string(),
                    note: format!(
                        "the D0 form of `{}` of {} (TML0206)",
                        argument.name, action.name
                    ),
                });
            }
        }
    }
    let words: Vec<Word> = by_spelling
        .into_iter()
        .map(|(spelling, docs)| Word {
            spelling,
            doc: format!("Argument of {}", docs.join("; of ")),
        })
        .collect();
    names_type(
        x,
        "ArgumentName",
        "An argument of some action of the vehicle profile; whether the enclosing action takes \
         it only tmlc checks (TML0300).",
        &words,
        &hidden,
    );

    // Skills.
    let mut words = Vec::new();
    let mut hidden = Vec::new();
    for skill in &profile.skills {
        let legacy = skill.legacy.iter().map(String::as_str);
        let doc = skill.doc.clone();
        spellings(
            &mut words,
            &mut hidden,
            &skill.name,
            &skill.aliases,
            legacy,
            doc,
        );
    }
    names_type(
        x,
        "SkillName",
        "A skill of the vehicle profile (unknown: TML0201).",
        &words,
        &hidden,
    );

    // Parameters.
    let mut words = Vec::new();
    let mut hidden = Vec::new();
    let mut legacy_comparisons = Vec::new();
    for parameter in &profile.parameters {
        let names = parameter.legacy.iter().map(|l| l.name.as_str());
        let doc = parameter_doc(profile, parameter);
        let (name, aliases) = (&parameter.name, &parameter.aliases);
        spellings(&mut words, &mut hidden, name, aliases, names, doc);
        for legacy in &parameter.legacy {
            // The checker matches a legacy comparison against the folded text, so only a
            // spelling already folded can ever match.
            for (old, _) in &legacy.comparisons {
                if names_fold(old) == *old {
                    legacy_comparisons.push(Hidden {
                        spelling: old.clone(),
                        note: format!("a D0 comparison of {} (TML0206)", legacy.name.trim()),
                    });
                }
            }
        }
    }
    names_type(
        x,
        "ParameterName",
        "A parameter of the vehicle profile (unknown: TML0202).",
        &words,
        &hidden,
    );

    // Comparisons.
    let mut words: Vec<Word> = Comparison::ALL
        .iter()
        .map(|(c, s)| Word {
            spelling: s.to_string(),
            doc: sentence(c.meaning()),
        })
        .collect();
    words.push(Word {
        spelling: "known".to_string(),
        doc: "Whether a memory label has been written: with label=\"...\" and value=\"yes\" or \
              \"no\"."
            .to_string(),
    });
    let mut hidden = vec![Hidden {
        spelling: "less".to_string(),
        note: "the D0 form of `less than` (TML0206)".to_string(),
    }];
    hidden.extend(legacy_comparisons);
    names_type(
        x,
        "ComparisonWord",
        "A comparison of TML (unknown: TML0203), matched ignoring case, `_` and spaces. Which \
         comparisons fit which parameter only tmlc checks (TML0400).",
        &words,
        &hidden,
    );

    // Termination modes, and the D0 `ending step`, which cannot name a task to jump to.
    let modes = |jump: bool| -> Vec<Word> {
        Mode::ALL
            .iter()
            .filter(|(m, _)| jump || *m != Mode::JumpToTask)
            .map(|(m, s)| Word {
                spelling: s.to_string(),
                doc: sentence(m.meaning()),
            })
            .collect()
    };
    names_type(
        x,
        "TerminationMode",
        "A termination mode of TML (unknown: TML0204); other case validates too (tmlc warns, \
         TML0205).",
        &modes(true),
        &[],
    );
    names_type(
        x,
        "EndingStep",
        "A termination mode in D0's `ending step`; not JUMP_TO_TASK, whose `task` an <ending> \
         cannot give (TML0106).",
        &modes(false),
        &[],
    );
}

/// `NAME` (a union): `NAMEWord`, the offered spellings as an enumeration for completion, and
/// `NAMESpelling`, a pattern per spelling (offered or not) matching what the checker accepts.
fn names_type(x: &mut Xsd, name: &str, doc: &str, words: &[Word], hidden: &[Hidden]) {
    let word_type = format!("{name}Word");
    let spelling_type = format!("{name}Spelling");
    x.blank();
    x.open("xs:simpleType", &[("name", name)]);
    x.doc(doc);
    let members = if words.is_empty() {
        spelling_type.clone()
    } else {
        format!("{word_type} {spelling_type}")
    };
    x.empty("xs:union", &[("memberTypes", &members)]);
    x.close("xs:simpleType");

    let mut seen = BTreeSet::new();
    if !words.is_empty() {
        x.blank();
        x.open("xs:simpleType", &[("name", &word_type)]);
        x.open("xs:restriction", &[("base", "xs:token")]);
        for word in words {
            // The enumeration compares collapsed text; a spelling with inner runs of spaces
            // could not be written, and a repeated one is offered once.
            let collapsed = collapse(&word.spelling);
            if collapsed.is_empty() || !seen.insert(collapsed.clone()) {
                continue;
            }
            x.open("xs:enumeration", &[("value", &collapsed)]);
            x.doc(word.doc.trim());
            x.close("xs:enumeration");
        }
        x.close("xs:restriction");
        x.close("xs:simpleType");
    }

    x.blank();
    x.open("xs:simpleType", &[("name", &spelling_type)]);
    x.doc(
        "Every spelling the checker accepts: any case, runs of `_` and white space between \
         words and around them.",
    );
    x.open("xs:restriction", &[("base", "xs:string")]);
    let mut folded_seen = BTreeSet::new();
    let all = words.iter().map(|w| (w.spelling.as_str(), None)).chain(
        hidden
            .iter()
            .map(|h| (h.spelling.as_str(), Some(h.note.as_str()))),
    );
    let mut any = false;
    for (spelling, note) in all {
        let folded = names_fold(spelling);
        if !folded_seen.insert(folded.clone()) {
            continue;
        }
        any = true;
        x.open("xs:pattern", &[("value", &fold_pattern(&folded))]);
        match note {
            Some(note) => x.doc(&format!("`{spelling}`: {note}")),
            None => x.doc(&format!("`{spelling}`")),
        }
        x.close("xs:pattern");
    }
    if !any {
        // Nothing is accepted: the empty text is the only match of the pattern, and it is too
        // short.
        x.empty("xs:pattern", &[("value", "")]);
        x.empty("xs:minLength", &[("value", "1")]);
    }
    x.close("xs:restriction");
    x.close("xs:simpleType");
}

fn action_doc(action: &crate::profile::Action) -> String {
    let mut doc = action.doc.trim().to_string();
    if action.arguments.is_empty() {
        doc.push_str(" No arguments.");
        return doc.trim().to_string();
    }
    doc.push_str(" Arguments: ");
    let arguments: Vec<String> = action
        .arguments
        .iter()
        .map(|a| format!("{} ({})", a.name, describe::argument_facts(a, Style::Plain)))
        .collect();
    doc.push_str(&arguments.join("; "));
    if !action.one_of.is_empty() {
        let groups: Vec<String> = action
            .one_of
            .iter()
            .map(|group| {
                group
                    .iter()
                    .map(|&i| action.arguments[i].name.as_str())
                    .collect::<Vec<_>>()
                    .join(" + ")
            })
            .collect();
        let _ = write!(doc, ". Exactly one of: {}", groups.join(" | "));
    }
    doc.push('.');
    doc.trim().to_string()
}

fn argument_doc(argument: &crate::profile::Argument) -> String {
    let facts = describe::argument_facts(argument, Style::Plain);
    format!("{} ({facts}). {}", argument.name, argument.doc.trim())
        .trim()
        .to_string()
}

fn parameter_doc(profile: &Profile, parameter: &crate::profile::Parameter) -> String {
    let facts = describe::parameter_facts(profile, parameter, Style::Plain);
    let comparisons = match parameter.ty {
        ParamType::Number => {
            "equal, not equal to, less than (or equal to), greater than (or equal to)"
        }
        ParamType::Set => "includes",
        ParamType::Enum | ParamType::Bool | ParamType::Task => "equal, not equal to",
    };
    format!(
        "{} ({facts}; compared with {comparisons})",
        parameter.doc.trim()
    )
    .trim()
    .to_string()
}

/// A meaning in words as a sentence: capitalized, with a full stop.
fn sentence(meaning: &str) -> String {
    let mut chars = meaning.chars();
    let first = chars.next().map(|c| c.to_uppercase().collect::<String>());
    format!("{}{}.", first.unwrap_or_default(), chars.as_str())
}

/// Runs of XML white space made one space, none at the ends: what `xs:token` compares.
fn collapse(text: &str) -> String {
    text.split([' ', '\t', '\n', '\r'])
        .filter(|w| !w.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}
