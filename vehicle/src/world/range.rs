//! What a number in a world file may be: each rule a `TML0904` at the number when broken. The
//! rules and their wording are `crate::spec`'s, which a profile's `[vehicle]` words alike.

use super::error::{WorldError, codes};
use super::read::{At, Report, Section, Span};
pub(super) use crate::spec::Rule;

/// Whether `n` obeys `rule`, reporting it at `span` when not.
pub(super) fn check(report: &mut Report, key: &str, n: f64, span: &Span, rule: Rule) -> bool {
    if rule.holds(n) {
        return true;
    }
    report.push(
        WorldError::new(
            codes::OUT_OF_RANGE,
            format!("`{key}` is {n}, but must be {}", rule.describe()),
            span.clone(),
        )
        .with_help(format!("write a value {}", rule.describe())),
    );
    false
}

/// The number under `key` if it is there and obeys `rule`.
pub(super) fn number(
    section: &Section,
    report: &mut Report,
    key: &str,
    rule: Rule,
) -> Option<At<f64>> {
    let at = section.number(report, key)?;
    check(report, key, at.value, &at.span, rule).then_some(at)
}

/// Like [`number`], and reports the key missing.
pub(super) fn required(
    section: &Section,
    report: &mut Report,
    key: &str,
    rule: Rule,
    example: &str,
) -> Option<At<f64>> {
    if !section.has(key) {
        section.missing(report, key, example);
    }
    number(section, report, key, rule)
}

/// Overwrites `field` with the number under `key` when it is there and obeys `rule`.
pub(super) fn set(section: &Section, report: &mut Report, key: &str, rule: Rule, field: &mut f64) {
    if let Some(at) = number(section, report, key, rule) {
        *field = at.value;
    }
}
