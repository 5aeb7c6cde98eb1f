//! Name lookup with the four ways a written name can match: exactly, by a current alias, by a
//! deprecated (D0) spelling, or only when case is ignored.

/// The name tables hold only the profile's own names and are never filled from a mission, so a
/// keyed hash buys nothing: an untrusted name only probes. FxHash is several times cheaper.
type Map<V> = rustc_hash::FxHashMap<String, V>;

/// Names fold as "did you mean" compares them: case-folded, with runs of spaces and
/// underscores made one space, so that `go to point`, `Go_To_Point` and `GO_TO_POINT` fold alike.
pub use crate::suggest::fold;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Found {
    /// The canonical name or a current alias (the paper's spellings): silent.
    Current(u32),
    /// A deprecated spelling: the index into the item's `legacy` list.
    Legacy(u32, usize),
    /// Only a case-insensitive match of a current spelling; `.1` is that spelling's index in
    /// the lookup order.
    Case(u32, usize),
}

impl Found {
    pub fn id(self) -> u32 {
        match self {
            Found::Current(id) | Found::Legacy(id, _) | Found::Case(id, _) => id,
        }
    }
}

#[derive(Debug, Default)]
pub struct NameIndex {
    exact: Map<Found>,
    folded: Map<(u32, usize)>,
    folded_legacy: Map<(u32, usize)>,
    /// Current spellings in declaration order, for "did you mean" and case fixes.
    spellings: Vec<String>,
}

impl NameIndex {
    /// Adds a current spelling; false when the spelling is taken.
    pub fn add_current(&mut self, name: &str, id: u32) -> bool {
        if self.exact.contains_key(name) {
            return false;
        }
        let index = self.spellings.len();
        self.spellings.push(name.to_string());
        self.exact.insert(name.to_string(), Found::Current(id));
        self.folded.entry(fold(name)).or_insert((id, index));
        true
    }

    pub fn add_legacy(&mut self, name: &str, id: u32, legacy: usize) -> bool {
        if self.exact.contains_key(name) {
            return false;
        }
        self.exact
            .insert(name.to_string(), Found::Legacy(id, legacy));
        self.folded_legacy.entry(fold(name)).or_insert((id, legacy));
        true
    }

    pub fn find(&self, name: &str) -> Option<Found> {
        if let Some(found) = self.exact.get(name) {
            return Some(*found);
        }
        let name = name.trim();
        if let Some(found) = self.exact.get(name) {
            return Some(*found);
        }
        let folded = fold(name);
        if let Some(&(id, index)) = self.folded.get(&folded) {
            return Some(Found::Case(id, index));
        }
        self.folded_legacy
            .get(&folded)
            .map(|&(id, legacy)| Found::Legacy(id, legacy))
    }

    pub fn spelling(&self, index: usize) -> &str {
        &self.spellings[index]
    }

    pub fn current_spellings(&self) -> impl Iterator<Item = &str> {
        self.spellings.iter().map(String::as_str)
    }

    /// The current spelling closest to `written`, for "did you mean".
    pub fn closest(&self, written: &str) -> Option<&str> {
        crate::suggest::closest(written, self.current_spellings())
    }
}
