//! The VM on hand-built programs, one test per tricky rule of `docs/semantics.md` (the whole of
//! the semantics is held to the reference interpreter by the root crate's `vm_equivalence`):
//! what it requests and when, what it asks of the vehicle (cancel, skills), and its budget.
//! Traces read `STEP request ACTION by task T`, with tasks numbered depth-first from 0.

mod vm_support;

use tml_runtime::program::{Comparison, Outcome};
use tml_runtime::vm::{Fault, Machine, Status, StepResult};
use vm_support::*;

fn mission(tasks: Vec<Task>, events: Vec<On>) -> Mission {
    Mission {
        skills: Vec::new(),
        tasks,
        events,
        labels: 2,
    }
}

fn lines(text: &str) -> Vec<&str> {
    text.lines().collect()
}

#[test]
fn s1_depth_first_and_completion_at_the_last_done() {
    let p = build(&mission(
        vec![
            group("a", vec![leaf("a1", Do::Go(1.0)), leaf("a2", Do::Go(2.0))]),
            leaf("b", Do::Go(3.0)),
        ],
        vec![],
    ));
    let trace = run(&p, vec![st(DONE), st(RUN), st(DONE)]);
    assert_eq!(
        lines(&trace),
        [
            "0 request 0 by task 1 skills=[]",
            "2 request 0 by task 2 skills=[]",
            "3 request 0 by task 3 skills=[]",
            "4 end Completed",
        ]
    );
}

#[test]
fn s2_every_task_skipped_completes_at_step_0() {
    let p = build(&mission(
        vec![
            leaf("a", Do::Go(1.0)).guard(vec![If::Battery(Comparison::Less, 10.0)]),
            group("b", vec![leaf("b1", Do::Go(1.0))]).guard(vec![If::Const(false)]),
        ],
        vec![],
    ));
    let steps = vec![set(DONE, vec![(BATTERY, Some(Val::Number(50.0)))])];
    assert_eq!(run(&p, steps), "0 end Completed\n");
}

#[test]
fn s3_runs_that_request_nothing_are_skipped_at_once() {
    let p = build(&mission(
        vec![
            group(
                "g",
                vec![leaf("l", Do::Go(1.0)).guard(vec![If::Const(false)])],
            )
            .repeat(u32::MAX),
            leaf("after", Do::Go(2.0)),
        ],
        vec![],
    ));
    let started = std::time::Instant::now();
    assert_eq!(
        lines(&run(&p, vec![])),
        ["0 request 0 by task 2 skills=[]", "1 end Completed"]
    );
    assert!(started.elapsed().as_secs() < 5);
}

#[test]
fn s3_repeats_a_leaf_and_a_compound() {
    let p = build(&mission(
        vec![group("g", vec![leaf("l", Do::Go(1.0)).repeat(2)]).repeat(2)],
        vec![],
    ));
    let trace = run(&p, vec![]);
    assert_eq!(
        lines(&trace),
        [
            "0 request 0 by task 1 skills=[]",
            "1 request 0 by task 1 skills=[]",
            "2 request 0 by task 1 skills=[]",
            "3 request 0 by task 1 skills=[]",
            "4 end Completed"
        ]
    );
}

/// S11e, S3: a run begun at the jump's target is not a whole run; when its target is skipped
/// the ancestor's next run begins at its first child.
#[test]
fn s11e_a_jumped_into_run_takes_no_shortcut() {
    let p = build(&mission(
        vec![
            leaf("x", Do::Go(1.0)),
            group(
                "a",
                vec![
                    leaf("a1", Do::Go(2.0)),
                    leaf("t", Do::Go(3.0)).guard(vec![If::Const(false)]),
                ],
            )
            .repeat(2),
        ],
        vec![on(
            "x",
            vec![If::Battery(Comparison::Greater, 50.0)],
            vec![],
            Then::Jump("t"),
        )],
    ));
    let steps = vec![st(DONE), set(RUN, vec![(BATTERY, Some(Val::Number(90.0)))])];
    assert_eq!(
        lines(&run(&p, steps)),
        [
            "0 request 0 by task 0 skills=[]",
            "1 fire 0",
            "1 request 0 by task 2 skills=[]",
            "2 end Completed",
        ]
    );
}

#[test]
fn s8b_a_pending_edge_fires_after_the_handler() {
    let high = If::Battery(Comparison::Greater, 50.0);
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0))],
        vec![
            on("", vec![high.clone()], vec![Do::Go(9.0)], Then::Continue),
            on("", vec![high], vec![], Then::End(Outcome::Aborted)),
        ],
    ));
    let steps = vec![
        st(DONE),
        set(RUN, vec![(BATTERY, Some(Val::Number(90.0)))]),
        st(DONE),
        st(RUN),
    ];
    assert_eq!(
        lines(&run(&p, steps)),
        [
            "0 request 0 by task 0 skills=[]",
            "1 fire 0",
            "1 request 0 by event 0 skills=[]",
            "2 request 0 by task 0 skills=[]",
            "3 fire 1",
            "3 end Aborted",
        ]
    );
}

#[test]
fn s8b_a_pending_edge_is_lost_when_its_condition_falls() {
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0))],
        vec![
            on(
                "",
                vec![If::Battery(Comparison::Greater, 50.0)],
                vec![Do::Go(9.0)],
                Then::Continue,
            ),
            on(
                "",
                vec![If::Battery(Comparison::Greater, 60.0)],
                vec![],
                Then::End(Outcome::Aborted),
            ),
        ],
    ));
    let steps = vec![
        st(DONE),
        set(RUN, vec![(BATTERY, Some(Val::Number(90.0)))]),
        set(DONE, vec![(BATTERY, Some(Val::Number(55.0)))]),
        st(RUN),
        st(DONE),
    ];
    assert_eq!(
        lines(&run(&p, steps)),
        [
            "0 request 0 by task 0 skills=[]",
            "1 fire 0",
            "1 request 0 by event 0 skills=[]",
            "2 request 0 by task 0 skills=[]",
            "4 end Completed",
        ]
    );
}

/// S8d, S11b: each failure of a retried action is a new occurrence, even back to back.
#[test]
fn s8d_a_retry_handler_retries_every_failure() {
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0))],
        vec![on("", vec![If::Outcome(false)], vec![], Then::Continue)],
    ));
    let fail = Status::Failed(TIMEOUT);
    let steps = vec![st(DONE), st(fail), st(fail), st(DONE)];
    assert_eq!(
        lines(&run(&p, steps)),
        [
            "0 request 0 by task 0 skills=[]",
            "1 fire 0",
            "1 request 0 by task 0 skills=[]",
            "2 fire 0",
            "2 request 0 by task 0 skills=[]",
            "3 end Completed",
        ]
    );
}

#[test]
fn s6d_the_failure_reason_and_an_unlisted_one() {
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0))],
        vec![on(
            "",
            vec![If::Failure(GENERAL)],
            vec![],
            Then::End(Outcome::Aborted),
        )],
    ));
    let trace = run(&p, vec![st(DONE), st(Status::Failed(GENERAL))]);
    assert_eq!(lines(&trace)[1..], ["1 fire 0", "1 end Aborted"]);
    let trace = run(&p, vec![st(DONE), st(Status::Failed(u32::MAX))]);
    assert_eq!(lines(&trace)[1..], ["1 end Failed"]);
    let trace = run(&p, vec![st(DONE), st(Status::Failed(TIMEOUT))]);
    assert_eq!(lines(&trace)[1..], ["1 end Failed"]);
}

#[test]
fn s6d_outcome_is_false_in_guards() {
    let p = build(&mission(
        vec![
            leaf("a", Do::Go(1.0)),
            leaf("b", Do::Go(2.0)).guard(vec![If::Outcome(true)]),
        ],
        vec![],
    ));
    assert_eq!(
        lines(&run(&p, vec![])),
        ["0 request 0 by task 0 skills=[]", "1 end Completed"]
    );
}

#[test]
fn s6b_a_skill_fed_parameter_has_no_value_while_its_skill_is_off() {
    let p = build(&mission(
        vec![
            leaf("own", Do::Go(1.0))
                .skills(&[0])
                .guard(vec![If::Seen(true)]),
            leaf("on", Do::Go(2.0)).skills(&[0]),
        ],
        vec![on(
            "",
            vec![If::Seen(true)],
            vec![],
            Then::End(Outcome::Aborted),
        )],
    ));
    let steps = vec![set(DONE, vec![(SEEN, Some(Val::Bool(true)))]), st(RUN)];
    assert_eq!(
        lines(&run(&p, steps)),
        [
            "0 request 0 by task 1 skills=[0]",
            "1 fire 0",
            "1 end Aborted"
        ]
    );
}

#[test]
fn s6c_sets() {
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0))],
        vec![
            on(
                "",
                vec![If::Markers(Comparison::Equal, 4.0)],
                vec![],
                Then::End(Outcome::Aborted),
            ),
            on(
                "",
                vec![If::Markers(Comparison::Includes, 4.0)],
                vec![],
                Then::End(Outcome::Completed),
            ),
        ],
    ));
    let seen = |items: Vec<f64>| vec![st(DONE), set(RUN, vec![(MARKERS, Some(Val::Set(items)))])];
    assert_eq!(
        lines(&run(&p, seen(vec![4.0])))[1..],
        ["1 fire 0", "1 end Aborted"]
    );
    assert_eq!(
        lines(&run(&p, seen(vec![1.0, 4.0])))[1..],
        ["1 fire 1", "1 end Completed"]
    );
}

/// S9a: MEMORIZE_POINT in a handler is done at once, without disturbing the running action; in
/// the task tree it is the vehicle's, and its label is written when it is done (S5, S10: before
/// a handler firing at that step).
#[test]
fn s9a_memorize_in_a_handler_does_not_preempt() {
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0)), leaf("b", Do::Fly(0))],
        vec![on(
            "a",
            vec![If::Battery(Comparison::Less, 20.0)],
            vec![Do::Mem(0)],
            Then::Continue,
        )],
    ));
    let steps = vec![
        st(DONE),
        set(RUN, vec![(BATTERY, Some(Val::Number(10.0)))]),
        st(DONE),
    ];
    let (trace, vehicle) = run_with(&p, steps, 100, false);
    assert_eq!(
        lines(&trace),
        [
            "0 request 0 by task 0 skills=[]",
            "1 fire 0",
            "1 request 1 by event 0 skills=[]",
            "2 request 2 by task 1 skills=[]",
            "3 end Completed",
        ]
    );
    assert_eq!(
        vehicle.log,
        ["request 0 1", "request 2 L0=Some([1.0, 2.0, 3.0])"],
        "no cancel, MEM never sent"
    );
}

#[test]
fn s10_completion_comes_before_the_handler() {
    let p = build(&mission(
        vec![leaf("m", Do::Mem(1)), leaf("b", Do::Go(1.0))],
        vec![on(
            "",
            vec![If::Outcome(true), If::Known(1, true)],
            vec![],
            Then::End(Outcome::Aborted),
        )],
    ));
    // The label is written first, but the event sees the memory as it was before the step
    // (S7): it rises only at the next evaluation, after b's request re-armed it (S8d).
    let (trace, vehicle) = run_with(&p, vec![st(DONE), st(DONE), st(DONE)], 100, false);
    assert_eq!(
        lines(&trace),
        [
            "0 request 1 by task 0 skills=[]",
            "1 request 0 by task 1 skills=[]",
            "2 fire 0",
            "2 end Aborted",
        ]
    );
    assert_eq!(vehicle.log, ["request 1 L1=None", "request 0 1"]);
}

/// S9b, S11b: the first commanding action preempts the running one (the vehicle is told to
/// cancel it); CONTINUE requests it again once the handler is done.
#[test]
fn s9b_preemption_cancels_and_continue_retries() {
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0))],
        vec![on(
            "",
            vec![If::Battery(Comparison::Less, 20.0)],
            vec![Do::Go(7.0), Do::Go(8.0)],
            Then::Continue,
        )],
    ));
    let steps = vec![
        st(DONE),
        set(RUN, vec![(BATTERY, Some(Val::Number(10.0)))]),
        st(RUN),
        st(DONE),
        st(DONE),
        st(DONE),
    ];
    let (trace, vehicle) = run_with(&p, steps, 100, false);
    assert_eq!(
        lines(&trace),
        [
            "0 request 0 by task 0 skills=[]",
            "1 fire 0",
            "1 request 0 by event 0 skills=[]",
            "3 request 0 by event 0 skills=[]",
            "4 request 0 by task 0 skills=[]",
            "5 end Completed",
        ]
    );
    assert_eq!(
        vehicle.log,
        [
            "request 0 1",
            "cancel",
            "request 0 7",
            "request 0 8",
            "request 0 1"
        ]
    );
}

#[test]
fn s9c_a_failing_handler_action_fails_the_mission() {
    let p = build(&mission(
        vec![leaf("a", Do::Go(1.0))],
        vec![on(
            "",
            vec![If::Battery(Comparison::Less, 20.0)],
            vec![Do::Go(7.0)],
            Then::Continue,
        )],
    ));
    let steps = vec![
        st(DONE),
        set(RUN, vec![(BATTERY, Some(Val::Number(10.0)))]),
        st(Status::Failed(GENERAL)),
    ];
    assert_eq!(lines(&run(&p, steps))[3..], ["2 end Failed"]);
}

#[test]
fn s11_repeat_abort_and_jump_to_an_active_task() {
    let tasks = || {
        vec![
            group("g", vec![leaf("g1", Do::Go(1.0)), leaf("g2", Do::Go(2.0))]).repeat(3),
            leaf("z", Do::Go(3.0)),
        ]
    };
    let at_g2 = |then| {
        build(&mission(
            tasks(),
            vec![on(
                "g2",
                vec![If::Battery(Comparison::Less, 20.0)],
                vec![],
                then,
            )],
        ))
    };
    let steps = || {
        vec![
            set(DONE, vec![(BATTERY, Some(Val::Number(10.0)))]),
            st(DONE),
            st(RUN),
        ]
    };
    // REPEAT_TASK on the scope g: g afresh, at its first run.
    assert_eq!(
        lines(&run(&at_g2(Then::Repeat("g")), steps()))[..4],
        [
            "0 request 0 by task 1 skills=[]",
            "1 request 0 by task 2 skills=[]",
            "2 fire 0",
            "2 request 0 by task 1 skills=[]",
        ]
    );
    // ABORT_TASK on g gives up its runs.
    assert_eq!(
        lines(&run(&at_g2(Then::Abort("g")), steps()))[2..4],
        ["2 fire 0", "2 request 0 by task 3 skills=[]"]
    );
    // ABORT_TASK of the interrupted leaf: g goes on with its next run.
    assert_eq!(
        lines(&run(&at_g2(Then::Abort("")), steps()))[2..4],
        ["2 fire 0", "2 request 0 by task 1 skills=[]"]
    );
    // JUMP_TO_TASK to the active leaf leaves and enters it again.
    assert_eq!(
        lines(&run(&at_g2(Then::Jump("g2")), steps()))[2..4],
        ["2 fire 0", "2 request 0 by task 2 skills=[]"]
    );
    // END_MISSION while the action runs: the vehicle is told to cancel it.
    let (trace, vehicle) = run_with(&at_g2(Then::End(Outcome::Completed)), steps(), 100, false);
    assert_eq!(lines(&trace)[2..], ["2 fire 0", "2 end Completed"]);
    assert_eq!(vehicle.log.last().map(String::as_str), Some("cancel"));
}

/// S4: the vehicle hears of a skill when the first active task listing it is entered and the
/// last is left; requests carry the union.
#[test]
fn s4_skills_are_counted() {
    let p = build(&Mission {
        skills: vec![1],
        tasks: vec![
            group("g", vec![leaf("l", Do::Go(1.0)).skills(&[0, 1])]).skills(&[0]),
            leaf("z", Do::Go(2.0)),
        ],
        events: vec![],
        labels: 0,
    });
    let (trace, vehicle) = run_with(&p, vec![], 100, false);
    assert_eq!(
        lines(&trace),
        [
            "0 request 0 by task 1 skills=[0, 1]",
            "1 request 0 by task 2 skills=[1]",
            "2 end Completed",
        ]
    );
    assert_eq!(
        vehicle.log,
        [
            "skill 1 true",
            "skill 0 true",
            "request 0 1",
            "skill 0 false",
            "request 0 2",
            "skill 1 false",
        ]
    );
}

/// An exhausted budget is a fault: the run stops (the action cancelled, skills off) and stays
/// stopped.
#[test]
fn an_exhausted_budget_is_a_reported_fault() {
    let p = build(&Mission {
        skills: vec![0],
        tasks: vec![
            leaf("a", Do::Go(1.0)),
            group(
                "g",
                vec![leaf("l", Do::Go(1.0)).guard(vec![If::Const(false)])],
            ),
            leaf("b", Do::Go(1.0)),
        ],
        events: vec![],
        labels: 0,
    });
    let mut machine = Machine::new(&p);
    assert!(machine.budget() > 100);
    machine.set_budget(6);
    let mut vehicle = Scripted::new(vec![]);
    let mut ends = Vec::new();
    let mut sink = |step: u64, event: tml_runtime::vm::VmEvent<'_>| {
        if let tml_runtime::vm::VmEvent::End { end } = event {
            ends.push((step, end));
        }
    };
    vehicle.advance();
    assert_eq!(machine.step(&mut vehicle, &mut sink), StepResult::Running);
    vehicle.advance();
    let faulted = StepResult::Faulted(Fault::Budget);
    assert_eq!(machine.step(&mut vehicle, &mut sink), faulted);
    assert_eq!(machine.step(&mut vehicle, &mut sink), faulted);
    assert_eq!(
        ends,
        [(1, tml_runtime::vm::End::Fault(Fault::Budget))],
        "reported once"
    );
    assert_eq!(machine.active_states().count(), 0);
    assert_eq!(
        vehicle.log,
        ["skill 0 true", "request 0 1", "skill 0 false"]
    );
}

#[test]
fn the_machine_reports_its_state() {
    let p = build(&mission(
        vec![leaf("m", Do::Mem(1)), leaf("b", Do::Go(1.0))],
        vec![],
    ));
    let mut machine = Machine::new(&p);
    let mut vehicle = Scripted::new(vec![]);
    assert_eq!(machine.step_index(), None);
    vehicle.advance();
    machine.step(&mut vehicle, &mut ());
    assert_eq!(machine.active_states().collect::<Vec<_>>(), [0, 1]);
    assert_eq!(machine.label(1), None);
    vehicle.advance();
    machine.step(&mut vehicle, &mut ());
    assert_eq!(machine.step_index(), Some(1));
    assert_eq!(machine.label(1), Some([1.0, 2.0, 3.0]));
    assert!(machine.is_active(2) && !machine.is_active(1));
    assert_eq!(machine.handler(), None);
}
