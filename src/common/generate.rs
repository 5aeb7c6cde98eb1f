//! `--generate KIND`: a man page (clap_mangen) or a shell's completion script (clap_complete),
//! made from the binary's own argument definitions, so they never drift from `--help`.

use clap::ValueEnum;
use clap_complete::Shell;
use clap_mangen::Man;
use roff::{Roff, bold, roman};
use std::io::Write;

/// What `--generate` writes to standard output.
#[derive(Clone, Copy, PartialEq, Eq, Debug, ValueEnum)]
pub enum Kind {
    /// The man page (roff) on standard output.
    Man,
    /// Completions for Bash.
    CompleteBash,
    /// Completions for Zsh.
    CompleteZsh,
    /// Completions for Fish.
    CompleteFish,
    /// Completions for PowerShell.
    CompletePowershell,
    /// Completions for Elvish.
    CompleteElvish,
}

/// The text of `kind` for the command `command`.
pub fn generate(kind: Kind, mut command: clap::Command) -> Vec<u8> {
    let shell = match kind {
        Kind::Man => return man(command),
        Kind::CompleteBash => Shell::Bash,
        Kind::CompleteZsh => Shell::Zsh,
        Kind::CompleteFish => Shell::Fish,
        Kind::CompletePowershell => Shell::PowerShell,
        Kind::CompleteElvish => Shell::Elvish,
    };
    let name = command.get_name().to_string();
    let mut out = Vec::new();
    clap_complete::generate(shell, &mut command, name, &mut out);
    out
}

/// The man page: clap_mangen's sections, where the list of subcommands is replaced by one part
/// per visible subcommand with its usage and options (clap_mangen alone points at a page of its
/// own for each, which one page on standard output cannot hold).
fn man(mut command: clap::Command) -> Vec<u8> {
    command.build();
    let page = Man::new(command.clone());
    // Each part rendered alone starts with the same preamble; the page needs it once.
    let preamble = Roff::new().render();
    let mut out = String::new();
    let mut add = |part: &dyn Fn(&mut Vec<u8>) -> std::io::Result<()>| {
        let mut bytes = Vec::new();
        // Writing into memory cannot fail.
        let _ = part(&mut bytes);
        let text = String::from_utf8_lossy(&bytes);
        let text = match out.is_empty() {
            true => &text[..],
            false => text.strip_prefix(&preamble).unwrap_or(&text),
        };
        out.push_str(text);
    };
    add(&|w| page.render_title(w));
    add(&|w| page.render_name_section(w));
    add(&|w| page.render_synopsis_section(w));
    add(&|w| page.render_description_section(w));
    add(&|w| page.render_options_section(w));
    let name = command.get_name().to_string();
    let subcommands: Vec<_> = command
        .get_subcommands()
        .filter(|s| !s.is_hide_set())
        .collect();
    if !subcommands.is_empty() {
        add(&|w| Roff::new().control("SH", ["SUBCOMMANDS"]).to_writer(w));
    }
    for sub in subcommands {
        let mut sub = sub.clone();
        let usage = sub.render_usage().to_string();
        let usage = usage.trim_start_matches("Usage: ").to_string();
        let mut part = Roff::new();
        part.control("SS", [format!("{name} {}", sub.get_name()).as_str()]);
        if let Some(about) = sub.get_about() {
            part.text([roman(about.to_string())]);
            part.control("PP", []);
        }
        part.text([bold(usage)]);
        add(&|w| part.to_writer(w));
        let options = Man::new(sub);
        add(&|w| {
            let mut bytes = Vec::new();
            options.render_options_section(&mut bytes)?;
            // The options go under the subcommand, not under a section of their own.
            let text = String::from_utf8_lossy(&bytes).replacen(".SH OPTIONS\n", "", 1);
            w.write_all(text.as_bytes())
        });
    }
    add(&|w| page.render_version_section(w));
    out.into_bytes()
}
