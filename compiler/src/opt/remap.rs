//! Deleting from a module: the one place that rebuilds arenas and remaps handles, so that every
//! pass that removes something leaves a compact module with no dangling or unused node.
//!
//! A pass detaches what it removes (drops a child from its parent's list, drops an event with
//! [`retain_events`], stops pointing at a body or a condition) and redirects references to a
//! merged state with [`redirect_states`]; [`compact`] then keeps exactly what is still reachable
//! (the task tree, the final states, and the conditions, actions and bodies they and the events
//! use), in their old relative order, and rewrites every handle. All of it is linear.

use crate::ir::{
    ActionCall, Arena, Condition, EventTransition, Handle, HandlerBody, Module, State, StateKind,
    Termination,
};
use crate::profile::ActionId;

/// Rewrites every reference to a state outside the tree's own links (`InState` conditions,
/// event scopes, termination targets) through `to`.
pub fn redirect_states(module: &mut Module, to: impl Fn(Handle<State>) -> Handle<State>) {
    for (_, condition) in module.conditions.iter_mut() {
        if let Condition::InState { state, .. } = condition {
            *state = to(*state);
        }
    }
    for (_, event) in module.events.iter_mut() {
        event.scope = to(event.scope);
        event.termination = match event.termination {
            Termination::Repeat(t) => Termination::Repeat(t.map(&to)),
            Termination::Abort(t) => Termination::Abort(t.map(&to)),
            Termination::Jump(t) => Termination::Jump(to(t)),
            // Final states are never merged.
            other @ (Termination::Next | Termination::Continue | Termination::Final(_)) => other,
        };
    }
}

/// Keeps the events for which `keep` is true, in their order (their priority).
pub fn retain_events(module: &mut Module, keep: &[bool]) {
    if keep.iter().all(|k| *k) {
        return;
    }
    let old = std::mem::take(&mut module.events);
    let mut events = Arena::with_capacity(old.len());
    for (e, event) in old.iter() {
        if keep[e.index()] {
            events.append(event.clone(), old.span(e));
        }
    }
    module.events = events;
}

/// An old index to its new handle, for the nodes that stay; `None` when all stay.
struct Renumbering<T> {
    new: Option<Vec<Option<Handle<T>>>>,
}

impl<T> Renumbering<T> {
    fn from_marks(marks: &[bool]) -> Self {
        if marks.iter().all(|m| *m) {
            return Renumbering { new: None };
        }
        let mut kept = 0u32;
        let new = marks
            .iter()
            .map(|&m| {
                m.then(|| {
                    kept += 1;
                    Handle::new(kept - 1)
                })
            })
            .collect();
        Renumbering { new: Some(new) }
    }

    fn changes(&self) -> bool {
        self.new.is_some()
    }

    fn get(&self, old: Handle<T>) -> Handle<T> {
        match &self.new {
            None => old,
            Some(new) => new[old.index()].expect("a kept node refers only to kept nodes"),
        }
    }

    /// Moves the kept nodes into a new arena, leaving `vacant()` behind.
    fn rebuild(&self, arena: &mut Arena<T>, vacant: impl Fn() -> T) {
        let Some(new) = &self.new else {
            return;
        };
        let mut out = Arena::with_capacity(new.iter().flatten().count());
        for h in arena.handles() {
            if new[h.index()].is_some() {
                let span = arena.span(h);
                out.append(std::mem::replace(&mut arena[h], vacant()), span);
            }
        }
        *arena = out;
    }
}

pub(super) fn vacant_state() -> State {
    State {
        name: String::new(),
        tasks: Default::default(),
        parent: None,
        kind: StateKind::Compound(Vec::new()),
        guard: Vec::new(),
        repeat: 1,
        entry: Vec::new(),
        exit: Vec::new(),
        next: None,
    }
}

/// Drops every state outside the task tree (except the final states) and every condition,
/// action and handler body nothing refers to any more, renumbering what stays. Nodes are moved,
/// not copied, and an arena that loses nothing is left in place.
pub fn compact(module: &mut Module) {
    let mut live_states = vec![false; module.states.len()];
    for s in module.tree() {
        live_states[s.index()] = true;
    }
    for f in module.finals {
        live_states[f.index()] = true;
    }
    let mut live_conditions = vec![false; module.conditions.len()];
    let mut live_actions = vec![false; module.actions.len()];
    let mut live_bodies = vec![false; module.bodies.len()];
    for (s, state) in module.states.iter() {
        if !live_states[s.index()] {
            continue;
        }
        for c in &state.guard {
            live_conditions[c.index()] = true;
        }
        if let StateKind::Leaf(a) = state.kind {
            live_actions[a.index()] = true;
        }
    }
    for (_, event) in module.events.iter() {
        for c in event.guard.iter().chain(&event.scope_condition) {
            live_conditions[c.index()] = true;
        }
        live_bodies[event.body.index()] = true;
    }
    for (b, body) in module.bodies.iter() {
        if live_bodies[b.index()] {
            for a in &body.actions {
                live_actions[a.index()] = true;
            }
        }
    }

    let states: Renumbering<State> = Renumbering::from_marks(&live_states);
    let conditions: Renumbering<Condition> = Renumbering::from_marks(&live_conditions);
    let actions = Renumbering::from_marks(&live_actions);
    let bodies: Renumbering<HandlerBody> = Renumbering::from_marks(&live_bodies);
    states.rebuild(&mut module.states, vacant_state);
    conditions.rebuild(&mut module.conditions, || Condition::Const(false));
    actions.rebuild(&mut module.actions, || ActionCall {
        action: ActionId(0),
        arguments: Default::default(),
    });
    bodies.rebuild(&mut module.bodies, HandlerBody::default);

    if states.changes() || conditions.changes() || actions.changes() {
        for (_, st) in module.states.iter_mut() {
            if states.changes() {
                st.parent = st.parent.map(|p| states.get(p));
                st.next = st.next.map(|n| states.get(n));
            }
            st.guard.iter_mut().for_each(|c| *c = conditions.get(*c));
            match &mut st.kind {
                StateKind::Compound(children) if states.changes() => {
                    children.iter_mut().for_each(|c| *c = states.get(*c));
                }
                StateKind::Leaf(a) => *a = actions.get(*a),
                StateKind::Compound(_) | StateKind::Final(_) => {}
            }
        }
    }
    if states.changes() {
        for (_, c) in module.conditions.iter_mut() {
            if let Condition::InState { state, .. } = c {
                *state = states.get(*state);
            }
        }
        module.root = states.get(module.root);
        module.finals = module.finals.map(|f| states.get(f));
    }
    if actions.changes() {
        for (_, b) in module.bodies.iter_mut() {
            b.actions.iter_mut().for_each(|a| *a = actions.get(*a));
        }
    }
    for (_, event) in module.events.iter_mut() {
        remap_event(event, &states, &conditions, &bodies);
    }
}

fn remap_event(
    event: &mut EventTransition,
    states: &Renumbering<State>,
    conditions: &Renumbering<Condition>,
    bodies: &Renumbering<HandlerBody>,
) {
    event.scope = states.get(event.scope);
    event.scope_condition = event.scope_condition.map(|c| conditions.get(c));
    event.guard.iter_mut().for_each(|c| *c = conditions.get(*c));
    event.body = bodies.get(event.body);
    event.termination = match event.termination {
        Termination::Repeat(t) => Termination::Repeat(t.map(|t| states.get(t))),
        Termination::Abort(t) => Termination::Abort(t.map(|t| states.get(t))),
        Termination::Jump(t) => Termination::Jump(states.get(t)),
        Termination::Final(f) => Termination::Final(states.get(f)),
        other @ (Termination::Next | Termination::Continue) => other,
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::opt::testing::{compile, states_named};

    const MISSION: &str = r#"<mission name="m">
      <task name="A"><action name="TAKE_OFF"/></task>
      <task name="B">
        <condition parameter="BATTERY_CHARGE_PERCENTAGE" comparison="greater than" value="10"/>
        <action name="STABILIZE"/>
      </task>
      <task name="C"><action name="LAND"/></task>
      <event_handling>
        <event name="E1">
          <condition currentTask="C"/>
          <action name="STABILIZE"/>
          <termination mode="JUMP_TO_TASK" task="A"/>
        </event>
        <event name="E2">
          <condition currentTask="B"/>
          <action name="LAND"/>
          <termination mode="ABORT_TASK"/>
        </event>
      </event_handling>
    </mission>"#;

    #[test]
    fn compact_without_removal_changes_nothing() {
        let (mut module, profile) = compile(MISSION);
        let before = format!("{module:?}");
        compact(&mut module);
        assert_eq!(format!("{module:?}"), before);
        assert_eq!(crate::ir::validate(&module, &profile), Ok(()));
    }

    #[test]
    fn detached_state_and_event_are_dropped_and_handles_renumbered() {
        let (mut module, profile) = compile(MISSION);
        let [b] = states_named(&module, ["B"]);
        let root = module.root;
        if let StateKind::Compound(children) = &mut module.states[root].kind {
            children.retain(|c| *c != b);
        }
        let a = module.children(root)[0];
        module.states[a].next = Some(module.children(root)[1]);
        retain_events(&mut module, &[true, false]);
        compact(&mut module);
        assert_eq!(crate::ir::validate(&module, &profile), Ok(()));
        assert_eq!(module.states.len(), 3 + 3);
        assert_eq!(
            module.conditions.len(),
            1,
            "B's guard and E2's scope condition are gone"
        );
        assert_eq!(module.bodies.len(), 1);
        assert_eq!(module.actions.len(), 3, "TAKE_OFF, LAND, E1's STABILIZE");
        let [a, c] = states_named(&module, ["A", "C"]);
        assert_eq!(
            module.events[Handle::new(0)].termination,
            Termination::Jump(a)
        );
        assert_eq!(module.events[Handle::new(0)].scope, c);
    }

    #[test]
    fn redirect_rewrites_scopes_targets_and_conditions() {
        let (mut module, profile) = compile(MISSION);
        let [a, c] = states_named(&module, ["A", "C"]);
        redirect_states(&mut module, |s| if s == a { c } else { s });
        assert_eq!(
            module.events[Handle::new(0)].termination,
            Termination::Jump(c)
        );
        assert_eq!(crate::ir::validate(&module, &profile), Ok(()));
    }
}
