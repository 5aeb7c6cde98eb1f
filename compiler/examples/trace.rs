//! Compiles a mission and runs it on the reference interpreter against a script:
//! `cargo run -p tml-compiler --example trace -- MISSION.xml [SCRIPT.toml]`.

use tml_compiler::compile::{Options, compile_source};
use tml_compiler::interp::{self, Timeline};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let profile = Profile::builtin();
    let source = std::fs::read_to_string(&args[0]).expect("readable mission");
    let compiled = compile_source(
        &source,
        &profile,
        &InputLimits::default(),
        Options { optimize: false },
    );
    let Some(module) = compiled.module else {
        eprintln!("{} error(s)", compiled.error_count());
        std::process::exit(1);
    };
    let script = match args.get(1) {
        Some(path) => Timeline::parse(
            &std::fs::read_to_string(path).expect("readable script"),
            &profile,
        )
        .unwrap_or_else(|e| panic!("{e}")),
        None => Timeline::default(),
    };
    let trace = interp::run(&module, &profile, &script, interp::DEFAULT_MAX_STEPS);
    print!("{}", trace.render(&module, &profile));
}
