//! Document URIs and file paths.

use lsp_types::Uri;
use std::path::{Path, PathBuf};

/// The local file a `file:` URI names.
pub fn to_path(uri: &Uri) -> Option<PathBuf> {
    url::Url::parse(uri.as_str()).ok()?.to_file_path().ok()
}

pub fn from_path(path: &Path) -> Option<Uri> {
    url::Url::from_file_path(path).ok()?.as_str().parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_round_trip_with_escapes() {
        let path = Path::new("/tmp/missions dir/búsqueda.xml");
        let uri = from_path(path).unwrap();
        assert_eq!(uri.as_str(), "file:///tmp/missions%20dir/b%C3%BAsqueda.xml");
        assert_eq!(to_path(&uri).as_deref(), Some(path));
        assert_eq!(to_path(&"untitled:Untitled-1".parse().unwrap()), None);
    }
}
