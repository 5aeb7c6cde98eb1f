//! Links from a diagnostic's code to its long explanation (`tmlc --explain CODE`).
//!
//! Editors open a diagnostic's `codeDescription.href` when its code is clicked. The explanations
//! are compiled into `tmlc`, so by default the server writes the one asked for, once, into a
//! cache folder of this version and links to that file; the setting `explanationUrl` (with
//! `{code}` in it) links to a web page instead.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use tml_compiler::codes::{self, Code};

pub struct Explanations {
    template: Option<String>,
    /// Where the explanations are written: the user's cache, else the temporary folder.
    folders: [PathBuf; 2],
    written: BTreeMap<Code, Option<lsp_types::Uri>>,
}

impl Explanations {
    pub fn new(template: Option<String>) -> Explanations {
        Explanations {
            template,
            folders: [
                cache_folder(),
                std::env::temp_dir().join(format!("tml-explain-{}", env!("CARGO_PKG_VERSION"))),
            ],
            written: BTreeMap::new(),
        }
    }

    pub fn set_template(&mut self, template: Option<String>) {
        if template != self.template {
            self.template = template;
            self.written.clear();
        }
    }

    /// Where the explanation of `code` can be read, or `None` when it cannot be written.
    pub fn link(&mut self, code: Code) -> Option<lsp_types::Uri> {
        if let Some(uri) = self.written.get(&code) {
            return uri.clone();
        }
        let uri = match &self.template {
            Some(t) => t.replace("{code}", &code.to_string()).parse().ok(),
            None => self
                .folders
                .iter()
                .find_map(|folder| write(folder, code))
                .and_then(|path| crate::uri::from_path(&path)),
        };
        self.written.insert(code, uri.clone());
        uri
    }
}

fn cache_folder() -> PathBuf {
    let version = format!("explain-{}", env!("CARGO_PKG_VERSION"));
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .unwrap_or_else(std::env::temp_dir);
    base.join("tml").join(version)
}

/// Writes the explanation unless the file already holds it; atomically, so that two servers
/// never see half a file.
fn write(folder: &Path, code: Code) -> Option<PathBuf> {
    let info = codes::lookup(&code.to_string())?;
    let path = folder.join(format!("{code}.md"));
    if std::fs::read(&path).is_ok_and(|held| held == info.explanation.as_bytes()) {
        return Some(path);
    }
    std::fs::create_dir_all(folder).ok()?;
    let temporary = folder.join(format!(".{code}.{}.tmp", std::process::id()));
    std::fs::write(&temporary, info.explanation).ok()?;
    std::fs::rename(&temporary, &path).ok()?;
    Some(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_template_names_the_code() {
        let mut e = Explanations::new(Some("https://example.org/explain/{code}.html".into()));
        let uri = e.link(codes::UNKNOWN_ACTION).unwrap();
        assert_eq!(uri.as_str(), "https://example.org/explain/TML0200.html");
    }

    #[test]
    fn the_default_is_a_file_holding_the_explanation() {
        let folder = std::env::temp_dir().join(format!("tml-explain-test-{}", std::process::id()));
        let path = write(&folder, codes::UNKNOWN_ACTION).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("# TML0200:"), "{text}");
        assert_eq!(write(&folder, codes::UNKNOWN_ACTION), Some(path));
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
