//! A broken world file (`tmlc --world W`) reported like a broken mission: each
//! [`WorldError`] becomes the compiler's [`Diagnostic`], rendered through the same path, so that
//! one diagnostic type runs through the whole compiler.

use crate::codes::{self, Code};
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use tml_vehicle::world::WorldError;

/// The world file's errors as diagnostics on its text (spans are byte ranges into it).
pub fn diagnostics(errors: &[WorldError]) -> Vec<Diagnostic> {
    errors.iter().map(diagnostic).collect()
}

fn diagnostic(e: &WorldError) -> Diagnostic {
    let span = |r: &std::ops::Range<usize>| Span::new(r.start, r.end);
    let mut d = Diagnostic::new(code(e.code), e.message.clone(), span(&e.span));
    for (range, text) in &e.labels {
        d = d.with_label(span(range), text.clone());
    }
    if let Some(help) = &e.help {
        d = d.with_help(help.clone());
    }
    d
}

/// The registered code `TML09nn` names (the registry lists every world code, a test holds it).
fn code(text: &str) -> Code {
    codes::lookup(text).map_or(codes::WORLD_SYNTAX, |info| info.code)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_world_error_keeps_its_code_span_labels_and_help() {
        let text = "[world]\nname = \"x\"\n[bounds]\nx = [0.0, 9.0]\ny = [0.0, 9.0]\n\
                    ceiling = 3.0\n[start]\nposition = [4.0, 4.0, 0.0]\n[vehicle]\nmax_sped = 1.0\n";
        let errors = tml_vehicle::world::parse(text).expect_err("a misspelt key");
        let found = diagnostics(&errors);
        assert_eq!(found.len(), errors.len());
        let d = &found[0];
        assert_eq!(d.code.to_string(), errors[0].code);
        assert_eq!(&text[d.primary.span.range()], &text[errors[0].span.clone()]);
        assert_eq!(d.help.len(), usize::from(errors[0].help.is_some()));
        assert!(d.is_error());
    }

    #[test]
    fn every_world_code_is_registered() {
        for c in tml_vehicle::world::codes::ALL {
            assert_eq!(code(c).to_string(), c);
        }
    }
}
