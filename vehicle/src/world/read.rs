//! Typed values out of a parsed TOML table, each with where it was written. Every unknown key,
//! wrong type and missing key is reported as it is met, so one pass finds them all.

use super::error::{WorldError, codes};
use std::ops::Range;
use tml_diagnostics::suggest;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

pub(super) type Span = Range<usize>;

/// A value and the span it was written at.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct At<T> {
    pub value: T,
    pub span: Span,
}

/// A point as written: `[x, y]` or `[x, y, z]`, with each coordinate's span.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Coords {
    pub value: Vec<f64>,
    pub span: Span,
    pub parts: Vec<Span>,
}

/// The errors found so far in one file.
pub(super) struct Report<'t> {
    pub text: &'t str,
    pub errors: Vec<WorldError>,
}

impl Report<'_> {
    pub fn push(&mut self, error: WorldError) {
        self.errors.push(error);
    }

    /// A string value's span without its quotes, as diagnostics point at words.
    pub fn unquoted(&self, span: &Span) -> Span {
        let inner = self.text.get(span.clone()).unwrap_or("");
        for quote in ["\"\"\"", "'''", "\"", "'"] {
            let q = quote.len();
            if inner.len() >= 2 * q && inner.starts_with(quote) && inner.ends_with(quote) {
                return span.start + q..span.end - q;
            }
        }
        span.clone()
    }
}

/// One section of the file (`[vehicle]`, one `[[obstacle]]`) and the keys it may have.
pub(super) struct Section<'a, 'i> {
    table: &'a DeTable<'i>,
    /// The section's header, where a missing key is reported.
    pub span: Span,
    /// As the file writes it: `[vehicle]`, `[[obstacle]]`.
    pub name: &'static str,
}

impl<'a, 'i> Section<'a, 'i> {
    /// Reports every key of `table` that `known` does not list.
    pub fn new(
        report: &mut Report,
        table: &'a DeTable<'i>,
        span: Span,
        name: &'static str,
        known: &[&str],
    ) -> Self {
        let section = Section { table, span, name };
        section.check_keys(report, known);
        section
    }

    /// Reports every key that `known` does not list.
    pub fn check_keys(&self, report: &mut Report, known: &[&str]) {
        let title = self.title();
        for (key, _) in self.table.iter() {
            if !known.contains(&key.get_ref().as_ref()) {
                let mut e = WorldError::new(
                    codes::UNKNOWN_KEY,
                    format!("{title} has no key `{}`", key.get_ref()),
                    key.span(),
                );
                e.help = suggest::closest(key.get_ref(), known.iter().copied())
                    .map(|c| format!("did you mean `{c}`?"))
                    .or_else(|| Some(format!("{title} takes {}", list(known))));
                report.push(e);
            }
        }
    }

    /// The word under `key` if it is one of `vocabulary`; reports nothing.
    pub fn peek_word(&self, key: &str, vocabulary: &[&'static str]) -> Option<&'static str> {
        let DeValue::String(s) = self.get(key)?.get_ref() else {
            return None;
        };
        vocabulary.iter().copied().find(|&w| w == s.as_ref())
    }

    /// `[vehicle]` in backticks; the root as words.
    fn title(&self) -> String {
        if self.name.starts_with('[') {
            format!("`{}`", self.name)
        } else {
            self.name.to_string()
        }
    }

    fn get(&self, key: &str) -> Option<&'a Spanned<DeValue<'i>>> {
        self.table.get(key)
    }

    pub fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    /// The span of `key`'s value, or of the section when the key is absent.
    pub fn span_of(&self, key: &str) -> Span {
        self.get(key).map_or(self.span.clone(), Spanned::span)
    }

    pub fn missing(&self, report: &mut Report, key: &str, example: &str) {
        report.push(
            WorldError::new(
                codes::MISSING_KEY,
                format!("{} needs `{key}`", self.title()),
                self.span.clone(),
            )
            .with_help(format!("add `{key} = {example}` to this section")),
        );
    }

    fn wrong_type(&self, report: &mut Report, key: &str, value: &Spanned<DeValue>, want: &str) {
        report.push(
            WorldError::new(
                codes::WRONG_TYPE,
                format!(
                    "`{key}` in {} should be {want}, not {}",
                    self.title(),
                    kind_of(value.get_ref())
                ),
                value.span(),
            )
            .with_help(format!("write {want}")),
        );
    }

    pub fn number(&self, report: &mut Report, key: &str) -> Option<At<f64>> {
        let value = self.get(key)?;
        let Some(n) = number(value.get_ref()) else {
            self.wrong_type(report, key, value, "a number");
            return None;
        };
        finite(
            report,
            key,
            At {
                value: n,
                span: value.span(),
            },
        )
    }

    pub fn required_number(
        &self,
        report: &mut Report,
        key: &str,
        example: &str,
    ) -> Option<At<f64>> {
        if !self.has(key) {
            self.missing(report, key, example);
        }
        self.number(report, key)
    }

    /// A whole number from 0 to `u32::MAX` (a marker id).
    pub fn id(&self, report: &mut Report, key: &str) -> Option<At<u32>> {
        let value = self.get(key)?;
        let DeValue::Integer(i) = value.get_ref() else {
            self.wrong_type(report, key, value, "a whole number");
            return None;
        };
        let digits: String = i.as_str().chars().filter(|&c| c != '_').collect();
        match u32::from_str_radix(digits.trim_start_matches('+'), i.radix()) {
            Ok(n) => Some(At {
                value: n,
                span: value.span(),
            }),
            Err(_) => {
                report.push(
                    WorldError::new(
                        codes::OUT_OF_RANGE,
                        format!("`{key}` must be a whole number from 0 to {}", u32::MAX),
                        value.span(),
                    )
                    .with_help("marker ids are ArUco ids: 0, 1, 2, ..."),
                );
                None
            }
        }
    }

    pub fn string(&self, report: &mut Report, key: &str) -> Option<At<String>> {
        let value = self.get(key)?;
        let DeValue::String(s) = value.get_ref() else {
            self.wrong_type(report, key, value, "a string in quotes");
            return None;
        };
        Some(At {
            value: s.to_string(),
            span: value.span(),
        })
    }

    /// One of `vocabulary`; the span is the word's, inside its quotes.
    pub fn word(
        &self,
        report: &mut Report,
        key: &str,
        vocabulary: &[&'static str],
    ) -> Option<At<&'static str>> {
        let written = self.string(report, key)?;
        let span = report.unquoted(&written.span);
        if let Some(&word) = vocabulary.iter().find(|&&w| w == written.value) {
            return Some(At { value: word, span });
        }
        let mut e = WorldError::new(
            codes::UNKNOWN_WORD,
            format!("`{key}` cannot be `{}`", written.value),
            span,
        );
        e.help = Some(
            match suggest::closest(&written.value, vocabulary.iter().copied()) {
                Some(c) => format!("did you mean `{c}`? (one of {})", list(vocabulary)),
                None => format!("`{key}` is one of {}", list(vocabulary)),
            },
        );
        report.push(e);
        None
    }

    /// An array of `dims` numbers (`dims` is 2, 3, or 2..=3 as `min..=max`).
    pub fn coords(
        &self,
        report: &mut Report,
        key: &str,
        dims: std::ops::RangeInclusive<usize>,
    ) -> Option<Coords> {
        let value = self.get(key)?;
        let want = match (*dims.start(), *dims.end()) {
            (2, 2) => "a pair `[x, y]`",
            (3, 3) => "a point `[x, y, z]`",
            _ => "a point `[x, y]` or `[x, y, z]`",
        };
        let DeValue::Array(items) = value.get_ref() else {
            self.wrong_type(report, key, value, want);
            return None;
        };
        if !dims.contains(&items.len()) {
            report.push(
                WorldError::new(
                    codes::WRONG_TYPE,
                    format!(
                        "`{key}` in {} should be {want}, not {} numbers",
                        self.title(),
                        items.len()
                    ),
                    value.span(),
                )
                .with_help(format!("write {want}")),
            );
            return None;
        }
        let mut coords = Coords {
            value: Vec::with_capacity(items.len()),
            span: value.span(),
            parts: Vec::with_capacity(items.len()),
        };
        let mut ok = true;
        for item in items.iter() {
            match number(item.get_ref()) {
                Some(n) => {
                    let at = finite(
                        report,
                        key,
                        At {
                            value: n,
                            span: item.span(),
                        },
                    );
                    ok &= at.is_some();
                    coords.value.push(n);
                    coords.parts.push(item.span());
                }
                None => {
                    self.wrong_type(report, key, item, "a number");
                    ok = false;
                }
            }
        }
        ok.then_some(coords)
    }

    pub fn required_coords(
        &self,
        report: &mut Report,
        key: &str,
        dims: std::ops::RangeInclusive<usize>,
        example: &str,
    ) -> Option<Coords> {
        if !self.has(key) {
            self.missing(report, key, example);
        }
        self.coords(report, key, dims)
    }

    /// The table under `key` (`[bounds]` in the root), or nothing when absent.
    pub fn table(
        &self,
        report: &mut Report,
        key: &str,
        name: &'static str,
        known: &[&str],
    ) -> Option<Section<'a, 'i>> {
        let value = self.get(key)?;
        match value.get_ref() {
            DeValue::Table(t) => Some(Section::new(report, t, value.span(), name, known)),
            _ => {
                self.wrong_type(report, key, value, &format!("a section `{name}`"));
                None
            }
        }
    }

    /// The tables of an array of tables (`[[obstacle]]`), in file order.
    pub fn tables(
        &self,
        report: &mut Report,
        key: &str,
        name: &'static str,
        known: &[&str],
    ) -> Vec<Section<'a, 'i>> {
        let out = self.tables_unchecked(report, key, name);
        for s in &out {
            s.check_keys(report, known);
        }
        out
    }

    /// Like [`Section::tables`], leaving the keys to [`Section::check_keys`].
    pub fn tables_unchecked(
        &self,
        report: &mut Report,
        key: &str,
        name: &'static str,
    ) -> Vec<Section<'a, 'i>> {
        let Some(value) = self.get(key) else {
            return Vec::new();
        };
        let want = format!("a list of `{name}` sections");
        let DeValue::Array(items) = value.get_ref() else {
            self.wrong_type(report, key, value, &want);
            return Vec::new();
        };
        let mut out = Vec::with_capacity(items.len());
        for item in items.iter() {
            match item.get_ref() {
                DeValue::Table(table) => out.push(Section {
                    table,
                    span: item.span(),
                    name,
                }),
                _ => self.wrong_type(report, key, item, &want),
            }
        }
        out
    }
}

fn number(value: &DeValue) -> Option<f64> {
    match value {
        DeValue::Float(f) => {
            let digits: String = f.as_str().chars().filter(|&c| c != '_').collect();
            Some(digits.parse().unwrap_or(f64::NAN))
        }
        DeValue::Integer(i) => {
            let digits: String = i.as_str().chars().filter(|&c| c != '_').collect();
            let n = i64::from_str_radix(digits.trim_start_matches('+'), i.radix()).ok()?;
            Some(n as f64)
        }
        _ => None,
    }
}

fn finite(report: &mut Report, key: &str, at: At<f64>) -> Option<At<f64>> {
    if at.value.is_finite() {
        return Some(at);
    }
    report.push(
        WorldError::new(
            codes::OUT_OF_RANGE,
            format!("`{key}` must be a finite number"),
            at.span,
        )
        .with_help("write a number such as `1.5`"),
    );
    None
}

fn kind_of(value: &DeValue) -> &'static str {
    match value {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) | DeValue::Float(_) => "a number",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// `a`, `b` or `c`, for help lines.
pub(super) fn list(words: &[&str]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}
