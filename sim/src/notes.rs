//! The notes of what happened, stamped with their tick's time, kept until they are taken.

use crate::clock;
use crate::state::Note;

#[derive(Debug, Clone, Default)]
pub(crate) struct Notes {
    list: Vec<Note>,
}

impl Notes {
    pub(crate) fn add(&mut self, tick: u64, text: String) {
        self.list.push(Note {
            t: clock::seconds(tick),
            text,
        });
    }

    /// Every note since the last call, oldest first.
    pub(crate) fn take(&mut self) -> impl Iterator<Item = Note> + '_ {
        self.list.drain(..)
    }
}
