//! Links from a diagnostic's code to its long explanation (`tmlc --explain CODE`).
//!
//! Editors open a diagnostic's `codeDescription.href` when its code is clicked. The explanations
//! are compiled into `tmlc`, so by default the server writes the one asked for, once, into the
//! user's cache folder for this version and links to that file (no link without one: never a
//! shared temporary folder); the setting `explanationUrl` (with `{code}` in it) links to a web
//! page instead.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use tml_compiler::codes::{self, Code};

pub struct Explanations {
    template: Option<String>,
    /// Where the explanations are written: the user's own cache, never a folder others share
    /// (in a shared temporary folder another user could plant links); none without one.
    folder: Option<PathBuf>,
    written: BTreeMap<Code, Option<lsp_types::Uri>>,
}

impl Explanations {
    pub fn new(template: Option<String>) -> Explanations {
        Explanations {
            template,
            folder: cache_folder(),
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
                .folder
                .as_deref()
                .and_then(|folder| write(folder, code))
                .and_then(|path| crate::uri::from_path(&path)),
        };
        self.written.insert(code, uri.clone());
        uri
    }
}

/// `$XDG_CACHE_HOME/tml/explain-VERSION`, else `~/.cache/tml/explain-VERSION`; none without
/// either (no link then: `tmlc --explain` still explains).
fn cache_folder() -> Option<PathBuf> {
    let version = format!("explain-{}", env!("CARGO_PKG_VERSION"));
    let base = std::env::var_os("XDG_CACHE_HOME")
        .map(PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| {
            std::env::var_os("HOME")
                .map(PathBuf::from)
                .filter(|p| p.is_absolute())
                .map(|h| h.join(".cache"))
        })?;
    Some(base.join("tml").join(version))
}

/// Writes the explanation unless the file already holds it; atomically, so that two servers
/// never see half a file, through a temporary file created anew (never through a link).
fn write(folder: &Path, code: Code) -> Option<PathBuf> {
    use std::io::Write;
    let info = codes::lookup(&code.to_string())?;
    let path = folder.join(format!("{code}.md"));
    if std::fs::read(&path).is_ok_and(|held| held == info.explanation.as_bytes()) {
        return Some(path);
    }
    std::fs::create_dir_all(folder).ok()?;
    let temporary = folder.join(format!(".{code}.{}.tmp", std::process::id()));
    let _ = std::fs::remove_file(&temporary);
    let written = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&temporary)
        .and_then(|mut f| f.write_all(info.explanation.as_bytes()));
    if written.is_err() || std::fs::rename(&temporary, &path).is_err() {
        let _ = std::fs::remove_file(&temporary);
        return None;
    }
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

    #[cfg(unix)]
    #[test]
    fn a_link_where_the_temporary_file_goes_is_never_written_through() {
        let folder = std::env::temp_dir().join(format!("tml-explain-link-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let victim = folder.join("victim.txt");
        std::fs::write(&victim, "mine").unwrap();
        let planted = folder.join(format!(".TML0200.{}.tmp", std::process::id()));
        std::os::unix::fs::symlink(&victim, &planted).unwrap();
        let path = write(&folder, codes::UNKNOWN_ACTION).unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "mine");
        assert!(
            std::fs::read_to_string(&path)
                .unwrap()
                .starts_with("# TML0200:")
        );
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
