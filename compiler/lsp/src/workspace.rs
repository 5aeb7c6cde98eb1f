//! Workspace symbols: the tasks and events of every mission of the projects the editor works in,
//! matched against what is typed in the editor's symbol search.
//!
//! The projects are the folders of the nearest `tml.toml` of each open mission and of each
//! workspace folder; when there is none, the workspace folders themselves. Their missions are
//! the `.xml` files under them whose root element is `<mission>`, read from disk, but for the
//! open ones, whose text is the editor's. Every search is bounded, so that a huge folder (a home
//! directory under a stray `tml.toml`) cannot hang the server: at most [`MAX_ENTRIES`] directory
//! entries are looked at and [`MAX_FILES`] missions read, files over [`MAX_FILE_BYTES`] are
//! skipped, hidden folders, `target` and `node_modules` are not entered, links are not followed;
//! at most [`MAX_RESULTS`] symbols are answered. What a search left out is said in the log.
//!
//! A name matches when it holds the query's characters in order, ignoring case (with a `/` in
//! the query, a task's path is matched instead). Results come best first (the whole name, then
//! names that start with the query, hold it, hold its characters in order), then by file and
//! position, so the order never depends on the file system's. Each file's symbols are kept
//! until it changes (its modification time and size, or the open document's version).

use crate::ide::{self, SymbolKind};
use crate::text::{Encoding, Text};
use crate::uri;
use lsp_types as lsp;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::SystemTime;

pub const MAX_ENTRIES: usize = 20_000;
pub const MAX_FILES: usize = 2_000;
pub const MAX_FILE_BYTES: u64 = 16 << 20;
pub const MAX_RESULTS: usize = 256;
const MAX_DEPTH: usize = 32;

/// An open document, as the search sees it.
pub struct Open<'a> {
    pub uri: &'a lsp::Uri,
    pub version: i32,
    pub text: &'a Text,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Stamp {
    Open(i32),
    Disk(Option<SystemTime>, u64),
}

struct Item {
    name: String,
    /// The name, lowercased, and the path (container and name), lowercased.
    name_key: String,
    path_key: String,
    container: Option<String>,
    kind: SymbolKind,
    range: lsp::Range,
}

struct File {
    uri: lsp::Uri,
    stamp: Stamp,
    items: Rc<Vec<Item>>,
}

/// The symbols of the files searched before, by URI.
#[derive(Default)]
pub struct Index {
    files: BTreeMap<String, File>,
}

/// What a search found, and what it left out, in words for the log.
pub struct Found {
    pub symbols: Vec<lsp::SymbolInformation>,
    pub notes: Vec<String>,
}

impl Index {
    /// The symbols of the missions under `roots` and of the `open` documents that match `query`.
    pub fn search(
        &mut self,
        roots: &[PathBuf],
        open: &[Open],
        query: &str,
        encoding: Encoding,
    ) -> Found {
        let mut notes = Vec::new();
        let (paths, walk_notes) = missions_under(roots);
        notes.extend(walk_notes);
        let mut wanted: BTreeMap<String, Source> = BTreeMap::new();
        for path in paths {
            if let Some(u) = uri::from_path(&path) {
                wanted.insert(u.as_str().to_string(), Source::Disk(u, path));
            }
        }
        for doc in open {
            wanted.insert(doc.uri.as_str().to_string(), Source::Open(doc));
        }
        let mut skipped = 0;
        let mut files: Vec<(lsp::Uri, Rc<Vec<Item>>)> = Vec::with_capacity(wanted.len());
        for (key, source) in wanted {
            match self.file(&key, source, encoding) {
                Some(file) => files.push(file),
                None => skipped += 1,
            }
        }
        if skipped > 0 {
            notes.push(format!(
                "workspace symbols: {skipped} files were left out (unreadable, not UTF-8, or \
                 over {} MiB)",
                MAX_FILE_BYTES >> 20
            ));
        }
        // Only the files searched now are kept.
        let keep: BTreeSet<&str> = files.iter().map(|(u, _)| u.as_str()).collect();
        self.files.retain(|k, _| keep.contains(k.as_str()));

        let query = query.trim().to_lowercase();
        let by_path = query.contains('/');
        let mut matches: Vec<(u8, usize, usize)> = Vec::new();
        for (f, (_, items)) in files.iter().enumerate() {
            for (i, item) in items.iter().enumerate() {
                let key = if by_path {
                    &item.path_key
                } else {
                    &item.name_key
                };
                if let Some(rank) = ide::match_rank(&query, key) {
                    matches.push((rank, f, i));
                }
            }
        }
        matches.sort_unstable();
        if matches.len() > MAX_RESULTS {
            notes.push(format!(
                "workspace symbols: {} symbols match `{query}`; the best {MAX_RESULTS} are given",
                matches.len()
            ));
            matches.truncate(MAX_RESULTS);
        }
        #[allow(deprecated)]
        let symbols = matches
            .into_iter()
            .map(|(_, f, i)| {
                let (uri, items) = &files[f];
                let item = &items[i];
                lsp::SymbolInformation {
                    name: item.name.clone(),
                    kind: match item.kind {
                        SymbolKind::Event => lsp::SymbolKind::EVENT,
                        SymbolKind::Mission
                        | SymbolKind::Task
                        | SymbolKind::Action
                        | SymbolKind::EventHandling => lsp::SymbolKind::NAMESPACE,
                    },
                    tags: None,
                    deprecated: None,
                    location: lsp::Location {
                        uri: uri.clone(),
                        range: item.range,
                    },
                    container_name: item.container.clone(),
                }
            })
            .collect();
        Found { symbols, notes }
    }

    /// The symbols of one file, from the cache while it is unchanged; None when it cannot be
    /// read (or is too large).
    fn file(
        &mut self,
        key: &str,
        source: Source,
        encoding: Encoding,
    ) -> Option<(lsp::Uri, Rc<Vec<Item>>)> {
        let stamp = match &source {
            Source::Open(doc) => Stamp::Open(doc.version),
            Source::Disk(_, path) => {
                let meta = std::fs::metadata(path).ok()?;
                if meta.len() > MAX_FILE_BYTES {
                    return None;
                }
                Stamp::Disk(meta.modified().ok(), meta.len())
            }
        };
        if let Some(f) = self.files.get(key).filter(|f| f.stamp == stamp) {
            return Some((f.uri.clone(), f.items.clone()));
        }
        let (uri, items) = match source {
            Source::Open(doc) => (doc.uri.clone(), items(doc.text, encoding)),
            Source::Disk(uri, path) => {
                let text = std::fs::read_to_string(&path).ok()?;
                (uri, items(&Text::new(text), encoding))
            }
        };
        let items = Rc::new(items);
        self.files.insert(
            key.to_string(),
            File {
                uri: uri.clone(),
                stamp,
                items: items.clone(),
            },
        );
        Some((uri, items))
    }
}

enum Source<'a> {
    Open(&'a Open<'a>),
    Disk(lsp::Uri, PathBuf),
}

fn items(text: &Text, encoding: Encoding) -> Vec<Item> {
    if ide::root_element(text.as_str()) != Some("mission") {
        return Vec::new();
    }
    ide::named_items(text.as_str())
        .into_iter()
        .map(|n| {
            let path = match &n.container {
                Some(c) if n.kind == SymbolKind::Task => format!("{c}/{}", n.name),
                _ => n.name.clone(),
            };
            Item {
                name_key: n.name.to_lowercase(),
                path_key: path.to_lowercase(),
                name: n.name,
                container: n.container,
                kind: n.kind,
                range: text.range(n.span, encoding),
            }
        })
        .collect()
}

/// The `.xml` files under `roots` (nested roots searched once), in a stable order, within the
/// bounds; what was left out, in words.
fn missions_under(roots: &[PathBuf]) -> (Vec<PathBuf>, Vec<String>) {
    let mut roots: Vec<&PathBuf> = roots.iter().collect();
    roots.sort();
    roots.dedup();
    let outer: Vec<&PathBuf> = roots
        .iter()
        .filter(|r| !roots.iter().any(|o| o != *r && r.starts_with(o)))
        .copied()
        .collect();
    let (mut found, mut entries, mut notes) = (Vec::new(), 0usize, Vec::new());
    let mut stack: Vec<(PathBuf, usize)> = outer.iter().rev().map(|r| ((*r).clone(), 0)).collect();
    while let Some((dir, depth)) = stack.pop() {
        let Ok(read) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut children: Vec<(String, PathBuf, bool)> = Vec::new();
        for entry in read.flatten() {
            entries += 1;
            if entries > MAX_ENTRIES {
                notes.push(format!(
                    "workspace symbols: the search stopped after {MAX_ENTRIES} directory \
                     entries under {}",
                    outer
                        .iter()
                        .map(|r| r.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
                return (found, notes);
            }
            let name = entry.file_name().to_string_lossy().into_owned();
            // The entry itself, links not followed.
            let Ok(kind) = entry.file_type() else {
                continue;
            };
            if kind.is_dir() {
                if !name.starts_with('.') && name != "target" && name != "node_modules" {
                    children.push((name, entry.path(), true));
                }
            } else if kind.is_file() && Path::new(&name).extension().is_some_and(|e| e == "xml") {
                children.push((name, entry.path(), false));
            }
        }
        children.sort();
        for (_, path, is_dir) in children.iter().rev() {
            if *is_dir {
                if depth + 1 < MAX_DEPTH {
                    stack.push((path.clone(), depth + 1));
                }
            } else {
                found.push(path.clone());
            }
        }
        if found.len() >= MAX_FILES {
            found.truncate(MAX_FILES);
            notes.push(format!(
                "workspace symbols: only the first {MAX_FILES} XML files were searched"
            ));
            return (found, notes);
        }
    }
    (found, notes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(found: &Found) -> Vec<(String, String, Option<String>)> {
        found
            .symbols
            .iter()
            .map(|s| {
                let file = s
                    .location
                    .uri
                    .as_str()
                    .rsplit('/')
                    .next()
                    .unwrap()
                    .to_string();
                (s.name.clone(), file, s.container_name.clone())
            })
            .collect()
    }

    #[test]
    fn missions_under_the_roots_and_the_open_ones() {
        let dir = std::env::temp_dir().join(format!("tml-lsp-workspace-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for d in ["a/deep", "b", ".hidden", "target"] {
            std::fs::create_dir_all(dir.join(d)).unwrap();
        }
        let mission = |task: &str| {
            format!(
                "<?xml version=\"1.0\"?>\n<!-- c -->\n<mission name=\"m\"><task name=\"{task}\"><task name=\"Leg\"/></task><event_handling><event name=\"{task} seen\"/></event_handling></mission>\n"
            )
        };
        std::fs::write(dir.join("a/one.xml"), mission("Survey")).unwrap();
        std::fs::write(dir.join("a/deep/two.xml"), mission("Sweep")).unwrap();
        std::fs::write(dir.join("b/three.xml"), mission("Land")).unwrap();
        std::fs::write(
            dir.join("b/other.xml"),
            "<project><task name=\"Survey\"/></project>",
        )
        .unwrap();
        std::fs::write(dir.join("b/notes.txt"), mission("Survey")).unwrap();
        std::fs::write(dir.join(".hidden/h.xml"), mission("Survey")).unwrap();
        std::fs::write(dir.join("target/t.xml"), mission("Survey")).unwrap();
        let mut index = Index::default();
        let roots = vec![dir.clone(), dir.join("a")];
        let found = index.search(&roots, &[], "s", Encoding::Utf16);
        let s = |t: &str| t.to_string();
        assert_eq!(
            names(&found),
            [
                // Names that start with `s`, then those that hold it; by file within each.
                (s("Sweep"), s("two.xml"), None),
                (s("Sweep seen"), s("two.xml"), Some(s("event handling"))),
                (s("Survey"), s("one.xml"), None),
                (s("Survey seen"), s("one.xml"), Some(s("event handling"))),
                (s("Land seen"), s("three.xml"), Some(s("event handling"))),
            ]
        );
        assert!(found.notes.is_empty(), "{:?}", found.notes);
        // A path, and the open text over the file's.
        let open_uri = uri::from_path(&dir.join("b/three.xml")).unwrap();
        let text = Text::new(mission("Landing"));
        let open = [Open {
            uri: &open_uri,
            version: 3,
            text: &text,
        }];
        let found = index.search(&roots, &open, "LANDING/leg", Encoding::Utf16);
        assert_eq!(
            names(&found),
            [(s("Leg"), s("three.xml"), Some(s("Landing")))]
        );
        let range = found.symbols[0].location.range;
        assert_eq!(
            (
                range.start.line,
                range.end.character - range.start.character
            ),
            (2, 3)
        );
        // Nothing matches; an empty query matches everything.
        assert!(
            index
                .search(&roots, &open, "zz", Encoding::Utf16)
                .symbols
                .is_empty()
        );
        assert_eq!(
            index
                .search(&roots, &open, "", Encoding::Utf16)
                .symbols
                .len(),
            9
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_huge_folder_is_searched_within_bounds() {
        let dir = std::env::temp_dir().join(format!("tml-lsp-huge-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let many = (0..MAX_RESULTS + 10)
            .map(|i| format!("<task name=\"Step {i}\"/>"))
            .collect::<String>();
        std::fs::write(dir.join("m.xml"), format!("<mission>{many}</mission>")).unwrap();
        let mut index = Index::default();
        let found = index.search(std::slice::from_ref(&dir), &[], "step", Encoding::Utf16);
        assert_eq!(found.symbols.len(), MAX_RESULTS);
        assert_eq!(found.symbols[0].name, "Step 0");
        assert!(
            found.notes[0].contains("the best 256 are given"),
            "{:?}",
            found.notes
        );
        // A link to a folder above is not followed.
        #[cfg(unix)]
        {
            let before =
                names(&index.search(std::slice::from_ref(&dir), &[], "step 1", Encoding::Utf16));
            std::os::unix::fs::symlink(&dir, dir.join("loop")).unwrap();
            let after =
                names(&index.search(std::slice::from_ref(&dir), &[], "step 1", Encoding::Utf16));
            assert_eq!(before, after);
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
