//! Fixes in the source for what the feasibility checks find on the state machine: TML1005's
//! `<skill name="AVOID_OBSTACLES"/>` added to the task whose straight leg it is, where the
//! language orders it (after the task's own skills, before everything else), indented as the
//! task's children are. Only for an action of a task: a handler's may fire during many tasks,
//! and the finding names only the first. Never sure: the skill changes how the vehicle flies
//! (and drains the battery), and moving the destination may be what the author wants.

use crate::codes;
use crate::diagnostic::{Applicability, Diagnostic, Suggestion};
use crate::fix::indent::{self, Child, Place};
use crate::layout::Layout;
use crate::limits::InputLimits;
use crate::profile::Profile;
use crate::span::Span;
use crate::syntax::{self, ElementId};
use std::collections::BTreeMap;

/// Attaches the fixes to `found`, the findings on the mission read from `source`.
pub fn attach(found: &mut [Diagnostic], source: &str, profile: &Profile, limits: &InputLimits) {
    if !found
        .iter()
        .any(|d| d.code == codes::STRAIGHT_INTO_OBSTACLE)
    {
        return;
    }
    let Some(skill) = super::action::avoidance(profile) else {
        return;
    };
    let skill = &profile.skill(skill).name;
    let (doc, _) = syntax::parse(source, limits);
    let layout = Layout::of(source);
    let tasks: BTreeMap<Span, ElementId> = (0..doc.elements.len() as u32)
        .map(ElementId)
        .filter(|&id| doc.element(id).name == "task")
        .filter_map(|id| Some((doc.attribute(id, "name")?.value_span, id)))
        .collect();
    let text = format!("<skill name=\"{skill}\"/>");
    for d in found
        .iter_mut()
        .filter(|d| d.code == codes::STRAIGHT_INTO_OBSTACLE)
    {
        // The task the action runs in is the finding's last label that names a task; a
        // handler's action has none.
        let Some(&task) = d.labels.iter().rev().find_map(|l| tasks.get(&l.span)) else {
            continue;
        };
        let last_skill = doc
            .children(task)
            .filter(|&c| matches!(doc.element(c).name, "skill" | "behavior"))
            .last();
        let place = last_skill.map_or(Place::First, Place::After);
        let edit = indent::insert_children(&doc, &layout, task, place, &[Child::new(&text)]);
        d.suggestions.push(Suggestion {
            message: format!("turn on {skill} in this task"),
            applicability: Applicability::MaybeIncorrect,
            edits: vec![edit],
        });
    }
}
