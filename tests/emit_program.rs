//! The back end on every mission in `missions/` (its planted defects included) and every
//! compilable file in `../shared`: the program, with and without its debug section, survives the
//! binary format unchanged, the runtime's verifier accepts it, and emitting is deterministic.

mod support;

use std::path::{Path, PathBuf};
use support::{root, shared};
use tml_compiler::back::{self, DebugInput};
use tml_compiler::compile::{Options, compile_bytes};
use tml_compiler::limits::InputLimits;
use tml_compiler::profile::Profile;
use tml_runtime::binary;

/// The `.xml` files under `missions/` and `../shared/{paper,corpus}`, sorted; the broken ones
/// are skipped as they do not compile.
fn missions() -> Vec<PathBuf> {
    let mut found = Vec::new();
    walk(&root().join("missions"), &mut found);
    if let Some(dir) = shared("emit_program (../shared part)") {
        for sub in ["paper", "corpus"] {
            walk(&dir.join(sub), &mut found);
        }
    }
    found.sort();
    found
}

fn walk(dir: &Path, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries {
        let path = entry.unwrap().path();
        if path.is_dir() {
            walk(&path, found);
        } else if path.extension().is_some_and(|e| e == "xml") {
            found.push(path);
        }
    }
}

#[test]
fn every_mission_round_trips_and_verifies() {
    let profile = Profile::builtin();
    let mut compiled = 0;
    for path in missions() {
        let bytes = std::fs::read(&path).unwrap();
        let source = String::from_utf8_lossy(&bytes);
        for optimize in [true, false] {
            let Some(module) = compile_bytes(
                &bytes,
                &profile,
                &InputLimits::default(),
                Options { optimize },
            )
            .module
            else {
                continue;
            };
            compiled += 1;
            let name = path.display().to_string();
            let input = DebugInput {
                file: &name,
                source: &source,
            };
            for debug in [Some(&input), None] {
                let program = back::emit(&module, &profile, debug);
                assert_eq!(
                    program,
                    back::emit(&module, &profile, debug),
                    "{name}: deterministic"
                );
                let written = binary::write(&program);
                assert_eq!(written, binary::write(&program), "{name}: deterministic");
                let read = binary::read(&written)
                    .unwrap_or_else(|e| panic!("{name} (optimize {optimize}): {e}"));
                assert_eq!(read, program, "{name}: read back as written");
                assert_eq!(read.debug.is_some(), debug.is_some(), "{name}");
                tml_runtime::verify(program.clone())
                    .unwrap_or_else(|e| panic!("{name} (optimize {optimize}): {e}"));
                tml_runtime::load(&written)
                    .unwrap_or_else(|e| panic!("{name} (optimize {optimize}): {e}"));
                if debug.is_some() {
                    assert_eq!(binary::strip(&program), back::emit(&module, &profile, None));
                }
            }
        }
    }
    assert!(compiled >= 4, "the missions in missions/ compile");
}

/// The size targets of `docs/performance.md` for the shipped missions: the stripped program at
/// most 10% of the XML, with the debug section at most 30% (the file name as `tmlc` records it).
#[test]
fn the_shipped_missions_meet_the_size_targets() {
    let profile = Profile::builtin();
    for name in ["imav2016.xml", "search_5_1.xml"] {
        let path = root().join("missions").join(name);
        let bytes = std::fs::read(&path).unwrap();
        let source = String::from_utf8_lossy(&bytes);
        let options = Options { optimize: true };
        let module = compile_bytes(&bytes, &profile, &InputLimits::default(), options)
            .module
            .expect("a shipped mission compiles");
        let file = format!("missions/{name}");
        let input = DebugInput {
            file: &file,
            source: &source,
        };
        let stripped = binary::write(&back::emit(&module, &profile, None)).len();
        let debug = binary::write(&back::emit(&module, &profile, Some(&input))).len();
        let percent = |n: usize| 100.0 * n as f64 / bytes.len() as f64;
        eprintln!(
            "{name}: {} bytes of XML, {stripped} stripped ({:.1}%), {debug} with debug ({:.1}%)",
            bytes.len(),
            percent(stripped),
            percent(debug)
        );
        assert!(percent(stripped) <= 10.0, "{name}: stripped {stripped}");
        assert!(percent(debug) <= 30.0, "{name}: with debug {debug}");
    }
}
