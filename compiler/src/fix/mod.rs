//! Applying the sure suggestions: `tmlc --fix` and the language server's "fix all" both call
//! [`fix`], as `cargo fix` applies rustc's machine-applicable suggestions.
//!
//! A round takes the first machine-applicable suggestion of each diagnostic whose edits overlap
//! none taken before ([`machine_applicable`]), applies them all and checks the result again;
//! rounds go on until none is left, at most [`MAX_ROUNDS`]. A fix is left out when the result
//! would read worse than its input: it no longer parses, or it has more errors of the earliest
//! kind it has (reading the XML, checking, feasibility). A fix that removes the last error of one
//! kind and so lets a later check run and find its own errors is progress. Where the input
//! compiles (warnings only), the result must compile to the very same state machine: the sure fix
//! of a warning writes out the meaning the compiler already gives the file
//! (`docs/diagnostics.md`, "tmlc --fix"). When a round reads worse, its fixes are tried in halves
//! down to the one that does, which alone is left out (and not tried again), so that one fix
//! never holds the others back. A result that does not parse is never given: then nothing is.

pub mod indent;

use crate::LineIndex;
use crate::codes::Code;
use crate::compile::{self, Feasibility, Options};
use crate::diagnostic::{Applicability, Diagnostic, Edit};
use crate::levels::Levels;
use crate::limits::InputLimits;
use crate::line_diff;
use crate::profile::Profile;
use crate::span::Span;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// Rounds after which fixing stops even if fixes are left (each round applies every fix that
/// does not overlap another, so chains are short).
pub const MAX_ROUNDS: usize = 16;

/// The fixes of one round: of each diagnostic, its first machine-applicable suggestion.
#[derive(Debug, Default)]
pub struct Selected {
    /// In the diagnostics' order, none overlapping another.
    pub fixes: Vec<Selection>,
}

/// One diagnostic's sure fix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Selection {
    pub code: Code,
    /// The diagnostic's primary span.
    pub at: Span,
    pub edits: Vec<Edit>,
}

impl Selected {
    /// The edits of every fix, sorted by position.
    pub fn edits(&self) -> Vec<Edit> {
        edits_of(&self.fixes)
    }
}

fn edits_of(fixes: &[Selection]) -> Vec<Edit> {
    let mut edits: Vec<Edit> = fixes.iter().flat_map(|f| f.edits.iter().cloned()).collect();
    edits.sort_by_key(|e| (e.span.start, e.span.end));
    edits
}

/// The first machine-applicable suggestion of each diagnostic, in the diagnostics' order,
/// leaving out one whose edits overlap (or insert at the same place as) one taken before.
pub fn machine_applicable(diagnostics: &[Diagnostic]) -> Selected {
    let mut selected = Selected::default();
    // The spans taken, none overlapping another: sorted by start, they are sorted by end too.
    let mut taken: BTreeSet<(u32, u32)> = BTreeSet::new();
    let clashes = |taken: &BTreeSet<(u32, u32)>, e: Span| {
        if e.is_empty() {
            taken.contains(&(e.start, e.end))
                || taken
                    .range(..(e.start, 0))
                    .next_back()
                    .is_some_and(|t| t.1 > e.start)
        } else {
            taken
                .range(..(e.end, 0))
                .next_back()
                .is_some_and(|t| t.1 > e.start)
        }
    };
    for d in diagnostics {
        let Some(s) = d
            .suggestions
            .iter()
            .find(|s| s.applicability == Applicability::MachineApplicable)
        else {
            continue;
        };
        if s.edits.is_empty() || s.edits.iter().any(|e| clashes(&taken, e.span)) {
            continue;
        }
        taken.extend(s.edits.iter().map(|e| (e.span.start, e.span.end)));
        selected.fixes.push(Selection {
            code: d.code,
            at: d.primary.span,
            edits: s.edits.clone(),
        });
    }
    selected
}

/// `text` with `edits` (sorted, none overlapping) applied, in one pass; an edit outside the
/// text, cutting a character or overlapping the one before is left out.
pub fn apply(text: &str, edits: &[Edit]) -> String {
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for e in edits {
        let (start, end) = (e.span.start as usize, e.span.end as usize);
        let fits = at <= start
            && start <= end
            && end <= text.len()
            && text.is_char_boundary(start)
            && text.is_char_boundary(end);
        if fits {
            out.push_str(&text[at..start]);
            out.push_str(&e.replacement);
            at = end;
        }
    }
    out.push_str(&text[at..]);
    out
}

/// Edits that turn `old` into `new`, line by line ([`line_diff`]): for an editor, which then
/// keeps its cursor where nothing changed.
pub fn edits_between(old: &str, new: &str) -> Vec<Edit> {
    let (old_starts, new_starts) = (line_diff::line_starts(old), line_diff::line_starts(new));
    line_diff::hunks(old, new)
        .into_iter()
        .map(|h| {
            Edit::new(
                Span::new(old_starts[h.old.start], old_starts[h.old.end]),
                &new[new_starts[h.new.start]..new_starts[h.new.end]],
            )
        })
        .collect()
}

/// What fixing a text gave.
#[derive(Debug)]
pub struct Fixed {
    /// The text with the fixes applied; the input itself when none was.
    pub text: String,
    /// How many fixes were applied, per code.
    pub applied: BTreeMap<Code, usize>,
    /// The diagnostics of `text`, as checking gives them.
    pub diagnostics: Vec<Diagnostic>,
    /// The sure fixes left out, each because the file would read worse with it.
    pub refused: Vec<Refused>,
    /// Why fixing stopped before every sure fix was tried, if it did.
    pub stopped: Option<Stopped>,
}

impl Fixed {
    pub fn count(&self) -> usize {
        self.applied.values().sum()
    }
}

/// A sure fix left out: its diagnostic's code, the line of the diagnostic (in the text of its
/// round), and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refused {
    pub code: Code,
    pub line: usize,
    pub why: Worse,
}

impl fmt::Display for Refused {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let why = match &self.why {
            Worse::NoLongerParses => "the file would no longer parse".to_string(),
            Worse::MoreErrors { before, after } => {
                format!("the file would have {after} errors instead of {before}")
            }
            Worse::MeaningChanged => "the file would compile to another state machine".to_string(),
        };
        write!(
            f,
            "the fix of {} at line {} was left out: {why}",
            self.code, self.line
        )
    }
}

/// Why fixing stopped early.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stopped {
    /// The fixed text still does not parse, so none of the fixes is given.
    Unparsed,
    /// Fixes were still found after [`MAX_ROUNDS`] rounds.
    Rounds,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Worse {
    /// The text parsed, and would not.
    NoLongerParses,
    /// More errors of the earliest kind there is.
    MoreErrors { before: usize, after: usize },
    /// The file compiled and would compile to another state machine: a compiler bug.
    MeaningChanged,
}

impl fmt::Display for Stopped {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stopped::Unparsed => write!(
                f,
                "no fix was applied: the file would still not parse; fix its XML first"
            ),
            Stopped::Rounds => write!(
                f,
                "fixes were still found after {MAX_ROUNDS} rounds; run again to go on"
            ),
        }
    }
}

/// What checking a text gives, as the rounds compare it.
struct Reading {
    diagnostics: Vec<Diagnostic>,
    /// The state machine as text, when it compiles.
    machine: Option<String>,
    parses: bool,
    /// The earliest kind of error there is (none: `Kind::None`), and how many of it.
    worst: (Kind, usize),
    errors: usize,
}

/// The kinds of error in the order they are found; each runs only when the ones before found
/// nothing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Xml,
    Check,
    Feasibility,
    None,
}

fn kind(code: Code) -> Kind {
    match code.0 {
        0..100 => Kind::Xml,
        1000..1100 => Kind::Feasibility,
        _ => Kind::Check,
    }
}

/// Checks `text` with `profile`, as `tmlc --check` would with the same profile and world.
fn read(text: &str, profile: &Profile, limits: &InputLimits, feasibility: Feasibility) -> Reading {
    let compiled = compile::compile_source_in(
        text,
        profile,
        limits,
        Options { optimize: false },
        feasibility,
    );
    let machine = compiled
        .module
        .as_ref()
        .map(|m| crate::ir::text::print(m, profile));
    let xml_errors = compiled
        .diagnostics
        .iter()
        .any(|d| d.is_error() && kind(d.code) == Kind::Xml);
    let parses = !xml_errors || crate::syntax::parse(text, limits).0.well_formed;
    Reading::new(compiled.diagnostics, machine, parses)
}

impl Reading {
    fn new(diagnostics: Vec<Diagnostic>, machine: Option<String>, parses: bool) -> Reading {
        let errors = diagnostics.iter().filter(|d| d.is_error());
        let first = errors
            .clone()
            .map(|d| kind(d.code))
            .min()
            .unwrap_or(Kind::None);
        let count = errors.clone().filter(|d| kind(d.code) == first).count();
        let errors = errors.count();
        Reading {
            diagnostics,
            machine,
            parses,
            worst: (first, count),
            errors,
        }
    }
}

/// Whether `after` reads worse than `before`, and how.
fn worse(before: &Reading, after: &Reading) -> Option<Worse> {
    if before.parses && !after.parses {
        return Some(Worse::NoLongerParses);
    }
    let ((k0, n0), (k1, n1)) = (before.worst, after.worst);
    if k1 < k0 || (k1 == k0 && n1 > n0) {
        return Some(Worse::MoreErrors {
            before: before.errors,
            after: after.errors,
        });
    }
    if before.machine.is_some() && after.machine != before.machine {
        return Some(Worse::MeaningChanged);
    }
    None
}

/// Applies every machine-applicable suggestion to `source`, checked with `profile` (and the
/// feasibility checks of `feasibility`), round after round, as the module's documentation says.
pub fn fix(
    source: &str,
    profile: &Profile,
    limits: &InputLimits,
    feasibility: Feasibility<'_>,
) -> Fixed {
    fix_with_levels(source, profile, limits, feasibility, &Levels::default())
}

/// [`fix`], leaving alone the suggestions of the codes `levels` allows (hides), as rustc's fixes
/// of an allowed lint are never made. The diagnostics returned are as checking gives them.
pub fn fix_with_levels(
    source: &str,
    profile: &Profile,
    limits: &InputLimits,
    feasibility: Feasibility<'_>,
    levels: &Levels,
) -> Fixed {
    let allowed = |code| levels.allows(code);
    fix_with(source, allowed, |text| {
        read(text, profile, limits, feasibility)
    })
}

fn fix_with(
    source: &str,
    allowed: impl Fn(Code) -> bool,
    mut read: impl FnMut(&str) -> Reading,
) -> Fixed {
    let mut text = source.to_string();
    let mut reading = read(&text);
    let mut applied: BTreeMap<Code, usize> = BTreeMap::new();
    let mut refused: Vec<Refused> = Vec::new();
    // What each fix left out did (its code, the text it replaced and its replacements), so
    // that it is not tried again in a later round.
    let mut left_out: BTreeSet<(Code, Vec<(String, String)>)> = BTreeSet::new();
    let mut stopped = None;
    for round in 0.. {
        let fingerprint = |text: &str, f: &Selection| {
            let edits = f.edits.iter();
            let edits = edits.map(|e| {
                let replaced = text.get(e.span.range()).unwrap_or_default();
                (replaced.to_string(), e.replacement.clone())
            });
            (f.code, edits.collect::<Vec<_>>())
        };
        let mut fixes = match reading.diagnostics.iter().any(|d| allowed(d.code)) {
            false => machine_applicable(&reading.diagnostics).fixes,
            true => {
                let shown = reading.diagnostics.iter().filter(|d| !allowed(d.code));
                machine_applicable(&shown.cloned().collect::<Vec<_>>()).fixes
            }
        };
        fixes.retain(|f| !left_out.contains(&fingerprint(&text, f)));
        if fixes.is_empty() {
            break;
        }
        if round == MAX_ROUNDS {
            stopped = Some(Stopped::Rounds);
            break;
        }
        let mut trial = Trial {
            text: &text,
            before: &reading,
            read: &mut read,
            refused: Vec::new(),
        };
        let (taken, result) = trial.accept(Vec::new(), None, fixes);
        for r in std::mem::take(&mut trial.refused) {
            left_out.insert(fingerprint(&text, &r.0));
            refused.push(r.1);
        }
        let Some((next_text, next)) = result.filter(|(t, _)| *t != text) else {
            break;
        };
        for f in taken {
            *applied.entry(f.code).or_default() += 1;
        }
        text = next_text;
        reading = next;
    }
    if !reading.parses && text != source {
        return Fixed {
            text: source.to_string(),
            applied: BTreeMap::new(),
            diagnostics: read(source).diagnostics,
            refused,
            stopped: Some(Stopped::Unparsed),
        };
    }
    Fixed {
        text,
        applied,
        diagnostics: reading.diagnostics,
        refused,
        stopped,
    }
}

/// One round's search for the fixes that can be applied together.
struct Trial<'t, R> {
    text: &'t str,
    before: &'t Reading,
    read: &'t mut R,
    /// The fixes left out, with why.
    refused: Vec<(Selection, Refused)>,
}

impl<R: FnMut(&str) -> Reading> Trial<'_, R> {
    /// The fixes of `candidates` that go with `base` (taken already, giving `result`) without
    /// reading worse than the round's input: all of them when they can, else each half in turn,
    /// down to single fixes, which are left out with the reason. A few bad fixes among many
    /// cost a few checks each (a halving's worth), not one check per fix.
    fn accept(
        &mut self,
        base: Vec<Selection>,
        result: Option<(String, Reading)>,
        mut candidates: Vec<Selection>,
    ) -> (Vec<Selection>, Option<(String, Reading)>) {
        if candidates.is_empty() {
            return (base, result);
        }
        let mut all = base.clone();
        all.extend(candidates.iter().cloned());
        let text = apply(self.text, &edits_of(&all));
        let reading = (self.read)(&text);
        let Some(why) = worse(self.before, &reading) else {
            return (all, Some((text, reading)));
        };
        if let [only] = candidates.as_slice() {
            let (line, _) = LineIndex::new(self.text).line_col(only.at.start as usize);
            let refused = Refused {
                code: only.code,
                line,
                why,
            };
            self.refused.push((only.clone(), refused));
            return (base, result);
        }
        let second = candidates.split_off(candidates.len() / 2);
        let (base, result) = self.accept(base, result, candidates);
        self.accept(base, result, second)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edits_between_two_texts_turn_one_into_the_other() {
        let cases = [
            ("a\nb\nc\n", "a\nB\nc\n"),
            ("a\nb\nc", "a\nb\nc\nd"),
            ("a\r\nb\r\n", "b\r\n"),
            ("", "x\n"),
            ("x\n", ""),
            ("same\n", "same\n"),
        ];
        for (old, new) in cases {
            let edits = edits_between(old, new);
            assert_eq!(apply(old, &edits), new, "{old:?} to {new:?}: {edits:?}");
        }
        assert!(edits_between("same\n", "same\n").is_empty());
    }

    /// A checker of made-up texts of words. A word `from>to` is a warning whose sure fix writes
    /// `to` (where `to` is the last part, `%` is written `<` and `_` a space); `<` does not
    /// parse; a word with `!` is an error. The state machine is each word's last part (its first
    /// for a word starting with `=`), without `~`.
    fn made_up(text: &str) -> Reading {
        let mut diagnostics = Vec::new();
        let mut meaning = Vec::new();
        let mut at = 0;
        for word in text.split(' ') {
            let span = Span::new(at, at + word.len());
            if let Some((_, to)) = word.split_once('>') {
                let to = if to.contains('>') {
                    to.to_string()
                } else {
                    to.replace('%', "<").replace('_', " ")
                };
                diagnostics.push(
                    Diagnostic::new(crate::codes::NAME_CASE, "w", span).with_replacement(
                        "fix",
                        span,
                        to,
                        Applicability::MachineApplicable,
                    ),
                );
            }
            if word.contains('!') {
                diagnostics.push(Diagnostic::new(crate::codes::UNKNOWN_ACTION, "e", span));
            }
            if word.contains('<') {
                diagnostics.push(Diagnostic::new(crate::codes::XML_SYNTAX, "x", span));
            }
            let part = if word.starts_with('=') {
                word.split('>').next()
            } else {
                word.rsplit('>').next()
            };
            meaning.push(part.unwrap_or_default().replace('~', ""));
            at += word.len() + 1;
        }
        let errors = diagnostics.iter().any(Diagnostic::is_error);
        let machine = (!errors).then(|| meaning.join(" "));
        Reading::new(diagnostics, machine, !text.contains('<'))
    }

    fn made_up_fix(source: &str) -> Fixed {
        fix_with(source, |_| false, made_up)
    }

    #[test]
    fn rounds_go_on_until_nothing_is_left_to_fix() {
        let fixed = made_up_fix("a>b>c d>e");
        assert_eq!(fixed.text, "c e");
        assert_eq!(fixed.count(), 3);
        assert_eq!(fixed.stopped, None);
    }

    #[test]
    fn a_fix_that_reads_worse_is_left_out_and_the_rounds_before_it_kept() {
        let refused = |why| {
            vec![Refused {
                code: crate::codes::NAME_CASE,
                line: 1,
                why,
            }]
        };
        let fixed = made_up_fix("b>a>%");
        assert_eq!(fixed.text, "a>%");
        assert_eq!(fixed.refused, refused(Worse::NoLongerParses));
        assert_eq!(fixed.stopped, None);
        let fixed = made_up_fix("x! a>!_!");
        assert_eq!(fixed.text, "x! a>!_!");
        let more = Worse::MoreErrors {
            before: 2,
            after: 3,
        };
        assert_eq!(fixed.refused, refused(more));
        let fixed = made_up_fix("=a>b");
        assert_eq!(fixed.text, "=a>b");
        assert_eq!(fixed.refused, refused(Worse::MeaningChanged));
        // The same state machine: accepted.
        assert_eq!(made_up_fix("a>a~").text, "a~");
    }

    #[test]
    fn one_fix_that_reads_worse_does_not_hold_the_others_back() {
        // Of eight fixes, the sixth would change the meaning: the seven others are applied.
        let fixed = made_up_fix("a>b c>d e>f g>h i>j =k>l m>n o>p");
        assert_eq!(fixed.text, "b d f h j =k>l n p");
        assert_eq!(fixed.count(), 7);
        assert_eq!(fixed.refused.len(), 1);
        assert_eq!(fixed.refused[0].why, Worse::MeaningChanged);
        // Two bad ones, at either end, and later rounds: each left out once.
        let fixed = made_up_fix("=a>b c>d>e f>g =h>i");
        assert_eq!(fixed.text, "=a>b e g =h>i");
        assert_eq!(fixed.refused.len(), 2);
        assert_eq!(fixed.stopped, None);
        // Every fix bad: nothing applied, each reported once.
        let fixed = made_up_fix("=a>b =c>d =e>f");
        assert_eq!(fixed.text, "=a>b =c>d =e>f");
        assert_eq!(fixed.refused.len(), 3);
        assert_eq!(fixed.count(), 0);
    }

    #[test]
    fn a_fix_of_an_error_may_reveal_errors_of_a_later_kind() {
        let fixed = made_up_fix("<>x!");
        assert_eq!(fixed.text, "x!");
        assert_eq!(fixed.stopped, None);
    }

    #[test]
    fn a_text_that_still_does_not_parse_is_not_given() {
        let fixed = made_up_fix("< a>b");
        assert_eq!(fixed.text, "< a>b");
        assert_eq!(fixed.stopped, Some(Stopped::Unparsed));
        assert!(fixed.applied.is_empty());
    }

    #[test]
    fn rounds_are_bounded() {
        let chain = format!("{}b", "a>".repeat(MAX_ROUNDS + 4));
        let fixed = made_up_fix(&chain);
        assert_eq!(fixed.stopped, Some(Stopped::Rounds));
        assert_eq!(fixed.count(), MAX_ROUNDS);
    }

    #[test]
    fn overlapping_fixes_wait_for_the_next_round() {
        let suggest = |d: Diagnostic, start, end, text: &str| {
            d.with_replacement(
                "fix",
                Span::new(start, end),
                text,
                Applicability::MachineApplicable,
            )
        };
        let code = crate::codes::NAME_CASE;
        let diagnostics = [
            suggest(Diagnostic::new(code, "a", Span::new(0, 1)), 0, 2, "x"),
            suggest(Diagnostic::new(code, "b", Span::new(1, 2)), 1, 3, "y"),
            suggest(Diagnostic::new(code, "c", Span::new(4, 5)), 4, 4, "z"),
            suggest(Diagnostic::new(code, "d", Span::new(4, 5)), 4, 4, "w"),
        ];
        let selected = machine_applicable(&diagnostics);
        assert_eq!(selected.fixes.len(), 2);
        assert_eq!(apply("abcdef", &selected.edits()), "xcdzef");
        // At a replacement's ends an insertion fits; inside it, it does not.
        let diagnostics = [
            suggest(Diagnostic::new(code, "a", Span::new(1, 3)), 1, 3, "X"),
            suggest(Diagnostic::new(code, "b", Span::new(1, 1)), 1, 1, "<"),
            suggest(Diagnostic::new(code, "c", Span::new(3, 3)), 3, 3, ">"),
            suggest(Diagnostic::new(code, "d", Span::new(2, 2)), 2, 2, "!"),
            suggest(Diagnostic::new(code, "e", Span::new(0, 2)), 0, 2, "?"),
        ];
        let selected = machine_applicable(&diagnostics);
        assert_eq!(selected.fixes.len(), 3);
        assert_eq!(apply("abcdef", &selected.edits()), "a<X>def");
    }
}
