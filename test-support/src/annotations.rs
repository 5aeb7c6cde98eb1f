//! The one annotation dialect of our corpora (`missions/broken/`, its `profiles/` and `worlds/`,
//! `missions/defects/`, `missions/infeasible/`): what a file must draw and what it is checked
//! with, written in the file itself, so that a new case is a new file and nothing else.
//!
//! A file's annotations are its first lines, each a comment in the file's own syntax holding
//! `KEY: VALUE` (`<!-- expect: TML0305 "sideways" -->` in XML, `# expect: TML0905 "start"` in
//! TOML); the first line that is not one ends them. A file that cannot hold a comment there (an
//! empty file, invalid UTF-8, a declaration that must come first) has them in a sidecar
//! `NAME.expect` beside it instead, one bare `KEY: VALUE` a line. A key is a lower-case word;
//! two kinds of value:
//!
//! - `expect: TMLnnnn "TEXT"`, optionally followed by `line N`: a diagnostic of that code whose
//!   primary span covers exactly TEXT (which runs to the value's last quote, so it may hold
//!   quotes; empty for an empty span), starting on line N when given. A file may expect several;
//!   the first is the one its name starts with.
//! - any other key, a setting `NAME = VALUE` (`vehicle: max_speed = 2`, `limits:
//!   max_event_watch = 5`) that the harness applies before checking the file.
//!
//! Each harness names the keys it knows: any other key is an error, so a misspelt annotation
//! fails rather than being read as nothing. What else a file may draw is the harness's rule.

use std::fmt;
use std::path::Path;

/// The comment syntax the annotations are read in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Syntax {
    /// `<!-- KEY: VALUE -->`
    Xml,
    /// `# KEY: VALUE`
    Toml,
    /// `KEY: VALUE`, every line: a sidecar `.expect` file.
    Bare,
}

impl Syntax {
    /// The syntax of a file by its extension: `.xml` or `.toml`, and `.expect` for a sidecar.
    pub fn of(path: &Path) -> Option<Syntax> {
        match path.extension()?.to_str()? {
            "xml" => Some(Syntax::Xml),
            "toml" => Some(Syntax::Toml),
            "expect" => Some(Syntax::Bare),
            _ => None,
        }
    }

    /// The comment's inside, trimmed, when `line` is a comment of this syntax.
    fn inside(self, line: &str) -> Option<&str> {
        let line = line.trim();
        let inner = match self {
            Syntax::Xml => line.strip_prefix("<!--")?.strip_suffix("-->")?,
            Syntax::Toml => line.strip_prefix('#')?,
            Syntax::Bare => line,
        };
        Some(inner.trim())
    }
}

/// A diagnostic a file must draw.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Expectation {
    /// `TMLnnnn`.
    pub code: String,
    /// The text the primary span covers exactly.
    pub text: String,
    /// The 1-based line the span starts on, when the annotation gives it.
    pub line: Option<usize>,
}

impl Expectation {
    /// Reads `TMLnnnn "TEXT"` or `TMLnnnn "TEXT" line N`.
    pub fn parse(value: &str) -> Result<Expectation, String> {
        let form = || format!("`{value}` is not `TMLnnnn \"text\"` (then maybe `line N`)");
        let digits = value.strip_prefix("TML").ok_or_else(form)?;
        let number = digits
            .get(..4)
            .filter(|d| d.bytes().all(|b| b.is_ascii_digit()));
        let number = number.ok_or_else(form)?;
        let quoted = digits[4..].strip_prefix(' ').ok_or_else(form)?.trim_start();
        let close = quoted.rfind('"').ok_or_else(form)?;
        if !quoted.starts_with('"') || close == 0 {
            return Err(form());
        }
        let rest = quoted[close + 1..].trim();
        let line = match rest {
            "" => None,
            _ => {
                let n = rest.strip_prefix("line ").ok_or_else(form)?;
                Some(n.trim().parse().map_err(|_| form())?)
            }
        };
        Ok(Expectation {
            code: format!("TML{number}"),
            text: quoted[1..close].to_string(),
            line,
        })
    }

    /// The code's number: 305 for `TML0305`.
    pub fn number(&self) -> u16 {
        self.code[3..].parse().expect("four digits")
    }

    /// Whether a diagnostic of `code` whose primary span covers `text` and starts on `line`
    /// meets it.
    pub fn is_met_by(&self, code: &str, text: &str, line: usize) -> bool {
        self.code == code && self.text == text && self.line.is_none_or(|l| l == line)
    }
}

impl fmt::Display for Expectation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {:?}", self.code, self.text)?;
        if let Some(line) = self.line {
            write!(f, " line {line}")?;
        }
        Ok(())
    }
}

/// A file's annotations, read and checked.
#[derive(Debug, Default)]
pub struct Annotations {
    expectations: Vec<Expectation>,
    /// (key, name, value) of each setting, in order.
    settings: Vec<(String, String, String)>,
}

impl Annotations {
    /// The annotations of the corpus file `path`: those of its sidecar `NAME.expect` when there
    /// is one, else its first lines in the syntax of its extension. Errors name the file and line.
    pub fn of_file(path: &Path, keys: &[&str]) -> Result<Annotations, String> {
        let sidecar = path.with_extension("expect");
        let (source, syntax) = if sidecar.is_file() {
            (sidecar, Syntax::Bare)
        } else {
            let syntax = Syntax::of(path)
                .ok_or_else(|| format!("{}: no annotation syntax", path.display()))?;
            (path.to_path_buf(), syntax)
        };
        let bytes = std::fs::read(&source).map_err(|e| format!("{}: {e}", source.display()))?;
        Annotations::of_text(&String::from_utf8_lossy(&bytes), syntax, keys)
            .map_err(|e| format!("{}:{e}", source.display()))
    }

    /// The annotations at the head of `text`; an error starts with its line's number.
    pub fn of_text(text: &str, syntax: Syntax, keys: &[&str]) -> Result<Annotations, String> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut out = Annotations::default();
        for (i, line) in text.lines().enumerate() {
            if syntax == Syntax::Bare && line.trim().is_empty() {
                continue;
            }
            let Some((key, value)) = syntax.inside(line).and_then(split_key) else {
                if syntax == Syntax::Bare {
                    return Err(format!("{}: not `KEY: VALUE`", i + 1));
                }
                break;
            };
            if !keys.contains(&key) {
                return Err(format!(
                    "{}: `{key}:` is no annotation here (known: {})",
                    i + 1,
                    keys.join(", ")
                ));
            }
            if key == "expect" {
                let e = Expectation::parse(value).map_err(|e| format!("{}: {e}", i + 1))?;
                out.expectations.push(e);
            } else {
                let (name, v) = value
                    .split_once('=')
                    .map(|(n, v)| (n.trim(), v.trim()))
                    .filter(|(n, v)| !n.is_empty() && !v.is_empty())
                    .ok_or_else(|| {
                        format!("{}: `{key}: {value}` is not `{key}: NAME = VALUE`", i + 1)
                    })?;
                out.settings.push((key.into(), name.into(), v.into()));
            }
        }
        Ok(out)
    }

    /// The diagnostics the file must draw, in the order written.
    pub fn expectations(&self) -> &[Expectation] {
        &self.expectations
    }

    /// The settings of `key` (`vehicle`), as (name, value) pairs in the order written.
    pub fn settings(&self, key: &str) -> Vec<(&str, &str)> {
        self.settings
            .iter()
            .filter(|(k, _, _)| k == key)
            .map(|(_, n, v)| (n.as_str(), v.as_str()))
            .collect()
    }
}

/// `key: value`, when the line starts with a lower-case word and a colon.
fn split_key(inner: &str) -> Option<(&str, &str)> {
    let (key, value) = inner.split_once(':')?;
    let word = key.starts_with(|c: char| c.is_ascii_lowercase())
        && key.chars().all(|c| c.is_ascii_lowercase() || c == '_');
    word.then(|| (key, value.trim()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn expect(value: &str) -> Expectation {
        Expectation::parse(value).unwrap()
    }

    #[test]
    fn expectations_read_as_written() {
        let e = expect(r#"TML0305 "sideways""#);
        assert_eq!(
            (e.code.as_str(), e.text.as_str(), e.line),
            ("TML0305", "sideways", None)
        );
        assert_eq!(e.number(), 305);
        assert_eq!(expect(r#"TML0002 """#).text, "");
        assert_eq!(expect(r#"TML0115 "name=""""#).text, r#"name="""#);
        let e = expect(r#"TML0803 "<action name="TAKE_OFF"/>""#);
        assert_eq!(e.text, r#"<action name="TAKE_OFF"/>"#);
        let e = expect(r#"TML1000 "GO_TO_POINT" line 10"#);
        assert_eq!((e.text.as_str(), e.line), ("GO_TO_POINT", Some(10)));
        assert_eq!(e.to_string(), r#"TML1000 "GO_TO_POINT" line 10"#);
        for wrong in [
            r#"TML03 "x""#,
            r#"TML0305"x""#,
            "TML0305 sideways",
            r#"TML0305 ""#,
            r#"TML0305 "x" row 3"#,
            r#"TML0305 "x" line three"#,
            r#"E0305 "x""#,
        ] {
            assert!(Expectation::parse(wrong).is_err(), "{wrong}");
        }
    }

    #[test]
    fn the_head_ends_at_the_first_line_that_is_no_annotation() {
        let text = "<!-- expect: TML0801 \"Survey\" -->\n\
                    <!-- expect: TML0800 \"x\" comparison=\"equal\" -->\n\
                    <!-- limits: max_event_watch = 5 -->\n\
                    <!-- The event watches: a task that never runs. -->\n\
                    <!-- expect: TML0100 \"late\" -->\n";
        let a = Annotations::of_text(text, Syntax::Xml, &["expect", "limits"]).unwrap();
        let codes: Vec<&str> = a.expectations().iter().map(|e| e.code.as_str()).collect();
        assert_eq!(codes, ["TML0801", "TML0800"]);
        assert_eq!(a.expectations()[1].text, r#"x" comparison="equal"#);
        assert_eq!(a.settings("limits"), [("max_event_watch", "5")]);
        assert!(a.settings("vehicle").is_empty());
    }

    #[test]
    fn each_syntax_reads_the_same_annotations() {
        let keys = ["expect", "vehicle"];
        let xml = "\u{feff}<!-- expect: TML1002 \"GO\" line 9 -->\n<!-- vehicle: reserve = 97.5 -->\n<m/>";
        let toml = "# expect: TML1002 \"GO\" line 9\n# vehicle: reserve = 97.5\n[bounds]";
        let bare = "expect: TML1002 \"GO\" line 9\n\nvehicle: reserve = 97.5\n";
        for (text, syntax) in [
            (xml, Syntax::Xml),
            (toml, Syntax::Toml),
            (bare, Syntax::Bare),
        ] {
            let a = Annotations::of_text(text, syntax, &keys).unwrap();
            assert_eq!(a.expectations(), [expect(r#"TML1002 "GO" line 9"#)]);
            assert_eq!(a.settings("vehicle"), [("reserve", "97.5")]);
        }
        let a = Annotations::of_text(
            "# A comment: not a key.\n# expect: TML0900 \"x\"",
            Syntax::Toml,
            &keys,
        );
        assert!(a.unwrap().expectations().is_empty());
    }

    #[test]
    fn unknown_keys_and_bad_values_are_errors() {
        let keys = ["expect"];
        let err = |text: &str, syntax| Annotations::of_text(text, syntax, &keys).unwrap_err();
        assert!(err("<!-- expcet: TML0100 \"x\" -->", Syntax::Xml).starts_with("1: `expcet:`"));
        assert!(err("<!-- expect: TML0100 -->", Syntax::Xml).starts_with("1: "));
        assert!(err("expect: TML0100 \"x\"\nwhatever", Syntax::Bare).starts_with("2: "));
        let settings = ["expect", "vehicle"];
        assert!(Annotations::of_text("# vehicle: reserve", Syntax::Toml, &settings).is_err());
        assert!(Annotations::of_text("# vehicle: = 3", Syntax::Toml, &settings).is_err());
    }

    #[test]
    fn a_met_expectation_is_code_text_and_line() {
        let e = expect(r#"TML1000 "GO" line 10"#);
        assert!(e.is_met_by("TML1000", "GO", 10));
        assert!(!e.is_met_by("TML1000", "GO", 11));
        assert!(!e.is_met_by("TML1001", "GO", 10));
        assert!(!e.is_met_by("TML1000", "GO ", 10));
        assert!(expect(r#"TML1000 "GO""#).is_met_by("TML1000", "GO", 99));
    }
}
