//! The missions a folder named on the command line stands for, as `tmlc fmt` and `tmlc --fix`
//! read them: gofmt's walk, and `cargo fmt`'s.

use std::path::{Path, PathBuf};

/// The `.xml` files under `dir`, in name order, depth first; names that start with `.` and links
/// are skipped. An unreadable folder is an error in its place.
pub fn missions(dir: &Path) -> Vec<Result<PathBuf, String>> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let entries = match std::fs::read_dir(&dir) {
            Ok(entries) => entries,
            Err(e) => {
                out.push(Err(format!("cannot read folder `{}`: {e}", dir.display())));
                continue;
            }
        };
        let mut entries: Vec<_> = entries.filter_map(Result::ok).collect();
        entries.sort_by_key(|e| e.file_name());
        let mut folders = Vec::new();
        for entry in entries {
            if entry.file_name().to_string_lossy().starts_with('.') {
                continue;
            }
            let path = entry.path();
            match entry.file_type() {
                Ok(t) if t.is_dir() => folders.push(path),
                Ok(t) if t.is_file() && path.extension().is_some_and(|e| e == "xml") => {
                    out.push(Ok(path))
                }
                _ => {}
            }
        }
        // Files of a folder first, then its folders in name order.
        stack.extend(folders.into_iter().rev());
    }
    out
}
