//! Which of the program's skills are on, by vocabulary skill, as the VM switches them.

#[derive(Debug, Clone)]
pub(crate) struct Switches {
    on: Vec<bool>,
}

impl Switches {
    /// All `n` off.
    pub(crate) fn new(n: usize) -> Switches {
        Switches { on: vec![false; n] }
    }

    /// A skill outside the vocabulary is ignored.
    pub(crate) fn set(&mut self, skill: u32, on: bool) {
        if let Some(s) = self.on.get_mut(skill as usize) {
            *s = on;
        }
    }

    /// Whether `skill` is bound and on.
    pub(crate) fn is_on(&self, skill: Option<u32>) -> bool {
        skill.is_some_and(|s| self.on.get(s as usize).copied().unwrap_or(false))
    }

    /// How many are on.
    pub(crate) fn count(&self) -> usize {
        self.on.iter().filter(|&&s| s).count()
    }
}
