//! Graph checks over the state machine: what the checker cannot see one element at a time, but
//! a walk over the mission's control flow can. Tasks that can never run (TML0800), events that
//! can never fire (TML0801), loops that never move the vehicle (TML0802), paths that complete
//! the mission in the air (TML0803) or fly before taking off (TML0804).
//!
//! Every check is conservative in the direction of silence: it reports only what holds on every
//! path it cannot rule out, so a clean mission draws nothing. All are warnings: a mission with a
//! finding still compiles, `-D warnings` refuses it. The cost is linear in the states plus, per
//! event, the leaves of its scope.

mod cfg;
mod cycles;
mod dead_events;
mod dead_tasks;
mod flight;
mod labels;
pub mod satisfiable;
mod tree;

use crate::codes;
use crate::diagnostic::{self, Diagnostic};
use crate::ir::{EventTransition, Handle, Module};
use crate::limits::InputLimits;
use crate::profile::Profile;
use cfg::Cfg;
use dead_tasks::Dead;
use tree::{Skills, Tree};

/// Every finding about the lowered mission, in source order.
pub fn analyse(module: &Module, profile: &Profile, limits: &InputLimits) -> Vec<Diagnostic> {
    let tree = Tree::new(module);
    let skills = Skills::new(module, profile, &tree);
    let task_clashes: Vec<_> = tree
        .preorder
        .iter()
        .filter(|&&s| !module.states[s].guard.is_empty())
        .filter_map(|&s| {
            let guard = module.states[s].guard.iter().copied();
            Some((s, satisfiable::contradiction(module, profile, guard)?))
        })
        .collect();
    let event_clashes: Vec<_> = module
        .events
        .iter()
        .map(|(_, e)| {
            let all = e.scope_condition.iter().chain(&e.guard).copied();
            satisfiable::contradiction(module, profile, all)
        })
        .collect();
    let watched = watched(module, &tree);
    let within_limit = watched.iter().map(|(_, n)| n).sum::<usize>() <= limits.max_event_watch;
    let impossible: Vec<bool> = event_clashes
        .iter()
        .map(|c| c.is_some() || !within_limit)
        .collect();
    let mut cfg = Cfg::build(module, profile, &tree, &skills, &impossible);
    if !within_limit {
        let mut out = Vec::new();
        Dead::new(module, &tree, task_clashes, Vec::new()).report(module, profile, &mut out);
        dead_events::report_clashes(module, profile, &event_clashes, &mut out);
        out.push(skipped(module, &watched, limits));
        diagnostic::sort(&mut out);
        return out;
    }
    cfg.kill(task_clashes.iter().map(|(s, _)| *s));
    let unwritten = labels::unwritten(module, profile, &tree, &cfg);
    cfg.kill(unwritten.iter().map(|u| u.state));
    let dead = Dead::new(module, &tree, task_clashes, unwritten);
    let reached = cfg.reachable(&tree, module);

    let mut out = Vec::new();
    dead.report(module, profile, &mut out);
    let cx = dead_events::Context {
        module,
        profile,
        tree: &tree,
        skills: &skills,
        cfg: &cfg,
        dead: &dead,
        reached: &reached,
    };
    dead_events::report(&cx, &event_clashes, &mut out);
    cycles::report(module, profile, &tree, &cfg, &reached, &mut out);
    flight::report(module, profile, &tree, &cfg, &mut out);
    diagnostic::sort(&mut out);
    out
}

/// How many leaves each event watches.
fn watched(module: &Module, tree: &Tree) -> Vec<(Handle<EventTransition>, usize)> {
    module
        .events
        .iter()
        .map(|(e, event)| (e, tree.leaves_in(event.scope).len()))
        .collect()
}

/// TML0805, on the event that watches the most tasks.
fn skipped(
    module: &Module,
    watched: &[(Handle<EventTransition>, usize)],
    limits: &InputLimits,
) -> Diagnostic {
    let total: usize = watched.iter().map(|(_, n)| n).sum();
    let (widest, leaves) = watched
        .iter()
        .copied()
        .max_by_key(|&(e, n)| (n, std::cmp::Reverse(e)))
        .expect("events watch tasks when the limit is passed");
    let event = &module.events[widest];
    Diagnostic::new(
        codes::ANALYSIS_SKIPPED,
        format!(
            "the graph checks were skipped: {} events watch {total} tasks in all, more than the {} they follow",
            watched.len(),
            limits.max_event_watch
        ),
        module.events.span(widest),
    )
    .with_primary_message(format!("event `{}` alone watches {leaves} tasks", event.name))
    .with_note("only contradictory conditions were looked for; dead tasks, dead events, idle loops and take-off and landing paths were not")
    .with_help("give events a `currentTask` condition, so that each watches only the tasks it is about")
}

#[cfg(test)]
mod tests {
    use crate::compile::{Options, compile_source};
    use crate::limits::InputLimits;
    use crate::profile::Profile;

    /// The graph findings for a mission: code and primary text.
    fn findings(text: &str) -> Vec<(String, String)> {
        let compiled = compile_source(
            text,
            &Profile::builtin(),
            &InputLimits::default(),
            Options::default(),
        );
        assert!(compiled.module.is_some(), "{:?}", compiled.diagnostics);
        compiled
            .diagnostics
            .iter()
            .filter(|d| d.code.0 / 100 == 8)
            .map(|d| (d.code.to_string(), text[d.primary.span.range()].to_string()))
            .collect()
    }

    fn mission(tasks: &str, events: &str) -> String {
        format!(
            "<mission name=\"m\"><task name=\"Up\"><action name=\"TAKE_OFF\"/></task>{tasks}\
             <task name=\"Down\"><action name=\"LAND\"/></task><event_handling>{events}</event_handling></mission>"
        )
    }

    const WAIT: &str = "<action name=\"WAIT\"><argument name=\"duration\" value=\"1\"/></action>";
    const LOW: &str = "<condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"less than\" value=\"20\"/>";

    #[test]
    fn continue_and_abort_task_do_not_loop() {
        let tasks = format!("<task name=\"Hold\"><repeat times=\"3\"/>{WAIT}</task>");
        for mode in ["CONTINUE", "NEXT_TASK", "ABORT_TASK"] {
            let events = format!(
                "<event name=\"e\"><condition currentTask=\"Hold\"/>{LOW}<action name=\"STABILIZE\"/><termination mode=\"{mode}\"/></event>"
            );
            assert_eq!(findings(&mission(&tasks, &events)), [], "{mode}");
        }
        let events = format!(
            "<event name=\"e\"><condition currentTask=\"Hold\"/>{LOW}<termination mode=\"REPEAT_TASK\"/></event>"
        );
        assert_eq!(
            findings(&mission(&tasks, &events)),
            [("TML0802".into(), "REPEAT_TASK".into())]
        );
    }

    #[test]
    fn a_loop_through_a_move_is_fine() {
        let tasks = format!(
            "<task name=\"A\">{WAIT}</task><task name=\"B\"><action name=\"MOVE_FORWARDS\"><argument name=\"distance\" value=\"1\"/></action></task>"
        );
        let events = format!(
            "<event name=\"e\"><condition currentTask=\"B\"/>{LOW}<termination mode=\"JUMP_TO_TASK\" task=\"A\"/></event>"
        );
        assert_eq!(findings(&mission(&tasks, &events)), []);
        // The move can be skipped: the loop may go round without it.
        let guarded = tasks.replace("<task name=\"B\">", &format!("<task name=\"B\">{LOW}"));
        let events = format!(
            "<event name=\"e\"><condition currentTask=\"A\"/>{LOW}<termination mode=\"JUMP_TO_TASK\" task=\"A\"/></event>"
        );
        assert_eq!(
            findings(&mission(&guarded, &events)),
            [("TML0802".into(), "JUMP_TO_TASK".into())]
        );
    }

    #[test]
    fn handlers_during_take_off_and_landing_find_the_vehicle_in_the_air() {
        let events = format!(
            "<event name=\"e\">{LOW}<action name=\"STABILIZE\"/><action name=\"LAND\"/><termination mode=\"ABORT_MISSION\"/></event>"
        );
        assert_eq!(findings(&mission("", &events)), []);
        let events = format!(
            "<event name=\"e\">{LOW}<action name=\"LAND\"/><termination mode=\"NEXT_TASK\"/></event>"
        );
        let tasks = "<task name=\"Go\"><action name=\"STABILIZE\"/></task>";
        assert_eq!(
            findings(&mission(tasks, &events)),
            [("TML0804".into(), "STABILIZE".into())],
            "a handler that lands and goes on leaves the next task on the ground"
        );
        let memorize =
            "<action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"p\"/></action>";
        let go = "<task name=\"Go\"><action name=\"GO_TO_POINT\"><argument name=\"coordinates\" label=\"p\"/></action></task>";
        let at_landing = |actions: &str, mode: &str| {
            format!(
                "<event name=\"e\"><condition currentTask=\"Down\"/>{LOW}{actions}<termination mode=\"{mode}\"/></event>"
            )
        };
        // CONTINUE lets the landing finish (or resume it); NEXT_TASK gives it up in the air.
        assert_eq!(
            findings(&mission(go, &at_landing(memorize, "CONTINUE"))),
            []
        );
        assert_eq!(
            findings(&mission(go, &at_landing(memorize, "NEXT_TASK"))),
            [("TML0803".into(), "TAKE_OFF".into())]
        );
    }

    #[test]
    fn labels_written_by_handlers_or_loops_count() {
        let memorize =
            "<action name=\"MEMORIZE_POINT\"><argument name=\"coordinates\" label=\"p\"/></action>";
        let known = "<condition label=\"p\" comparison=\"known\" value=\"yes\"/>";
        let go =
            "<action name=\"GO_TO_POINT\"><argument name=\"coordinates\" label=\"p\"/></action>";
        let tasks =
            format!("<task name=\"Back\">{known}{go}</task><task name=\"Mark\">{memorize}</task>");
        assert_eq!(
            findings(&mission(&tasks, "")),
            [("TML0800".into(), "p".into())]
        );
        let by_handler = format!(
            "<event name=\"e\"><condition currentTask=\"Up\"/>{LOW}{memorize}<termination mode=\"CONTINUE\"/></event>"
        );
        assert_eq!(findings(&mission(&tasks, &by_handler)), []);
        let repeated = format!("<task name=\"Loop\"><repeat times=\"2\"/>{tasks}</task>");
        assert_eq!(findings(&mission(&repeated, "")), []);
    }

    #[test]
    fn a_jump_into_a_dead_task_revives_what_it_reaches() {
        let tasks = format!(
            "<task name=\"Dead\">{LOW}<condition parameter=\"BATTERY_CHARGE_PERCENTAGE\" comparison=\"greater than\" value=\"50\"/>\
             <task name=\"Inner\"><action name=\"FLIP\"/></task></task><task name=\"Wait\">{WAIT}</task>"
        );
        let events = format!(
            "<event name=\"jump\"><condition currentTask=\"Wait\"/>{LOW}<termination mode=\"JUMP_TO_TASK\" task=\"Dead/Inner\"/></event>\
             <event name=\"inner\"><condition currentTask=\"Dead/Inner\"/>{LOW}<termination mode=\"NEXT_TASK\"/></event>"
        );
        let found = findings(&mission(&tasks, &events));
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].0, "TML0800");
    }

    #[test]
    fn a_long_idle_mission_is_one_finding_and_no_deep_recursion() {
        let waits: String = (0..20_000)
            .map(|i| format!("<task name=\"W{i}\">{WAIT}</task>"))
            .collect();
        let events =
            format!("<event name=\"retry\">{LOW}<termination mode=\"REPEAT_TASK\"/></event>");
        assert_eq!(
            findings(&mission(&waits, &events)),
            [("TML0802".into(), "REPEAT_TASK".into())]
        );
        let events = format!(
            "<event name=\"restart\">{LOW}<termination mode=\"JUMP_TO_TASK\" task=\"W0\"/></event>"
        );
        assert_eq!(
            findings(&mission(&waits, &events)),
            [("TML0802".into(), "JUMP_TO_TASK".into())]
        );
    }
}
