//! Where `tmlc` and `tmlrt` write (`src/common/output.rs`): a device node, a FIFO, a socket and a
//! descriptor are written through and stay what they are; a symbolic link is followed and stays
//! a link; a regular file is replaced atomically with its permissions; an input is never
//! overwritten; and every output that cannot be written is refused before the work starts.
//! Every node, FIFO, socket and link is the test's own, in a temporary folder.

#![cfg(unix)]

mod support;

use std::fs::File;
use std::io::Read;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};
use support::{root, text};

const TMLC: &str = env!("CARGO_BIN_EXE_tmlc");
const TMLRT: &str = env!("CARGO_BIN_EXE_tmlrt");
const MISSION: &str = "missions/search_5_1.xml";

fn temp_dir(test: &str) -> PathBuf {
    support::temp_dir("outputs", test)
}

fn run(program: &str, args: &[&str]) -> Output {
    support::run(program, args, None)
}

/// The binary `tmlc` writes for the mission, through standard output.
fn binary() -> Vec<u8> {
    let o = run(TMLC, &[MISSION, "-o", "-"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    o.stdout
}

fn is_root() -> bool {
    std::fs::metadata("/proc/self").is_ok_and(|m| m.uid() == 0)
}

/// What is left in `dir` besides `expected`: temporary files must not be.
fn leftovers(dir: &Path, expected: &[&str]) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !expected.contains(&n.as_str()))
        .collect();
    names.sort();
    names
}

/// Runs `tmlc` or `tmlrt` and fails instead of hanging past `limit`.
fn run_within(program: &str, args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(program)
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{args:?} still runs after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn mknod(path: &Path, major: u64, minor: u64) -> bool {
    let o = Command::new("mknod")
        .arg(path)
        .args(["c", &major.to_string(), &minor.to_string()])
        .output();
    matches!(o, Ok(o) if o.status.success())
}

#[test]
fn a_device_node_is_written_through_and_stays_a_device() {
    if !is_root() {
        support::notice(
            "a_device_node_is_written_through_and_stays_a_device skipped: mknod needs root",
        );
        return;
    }
    let dir = temp_dir("device");
    // Our own nodes of the kernel's null and full devices (1,3 and 1,7).
    let (null, full) = (dir.join("null"), dir.join("full"));
    assert!(mknod(&null, 1, 3) && mknod(&full, 1, 7), "mknod");
    let rdev = std::fs::metadata(&null).unwrap().rdev();
    let n = null.to_str().unwrap();
    for args in [
        &[MISSION, "-o", n][..],
        &[MISSION, "--emit=ir", "-o", n],
        &["schema", "-o", n],
    ] {
        let o = run(TMLC, args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
    }
    let bin = dir.join("m.bin");
    std::fs::write(&bin, binary()).unwrap();
    let b = bin.to_str().unwrap();
    let o = run(
        TMLRT,
        &[b, "--sim", "--trace", n, "--plot", &format!("{n}.svg")],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let m = std::fs::metadata(&null).unwrap();
    assert!(m.file_type().is_char_device(), "still a device");
    assert_eq!(m.rdev(), rdev, "the same device");
    // A device that refuses the bytes is an I/O error, and it too stays a device.
    let o = run(TMLC, &[MISSION, "--emit=ir", "-o", full.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("No space left"),
        "{}",
        text(&o.stderr)
    );
    assert!(
        std::fs::metadata(&full)
            .unwrap()
            .file_type()
            .is_char_device()
    );
    assert_eq!(
        leftovers(&dir, &["null", "full", "m.bin", "null.svg"]),
        [] as [&str; 0]
    );
    std::fs::remove_dir_all(&dir).ok();
}

fn mkfifo(path: &Path) {
    let o = Command::new("mkfifo")
        .arg(path)
        .output()
        .expect("mkfifo runs");
    assert!(o.status.success(), "mkfifo");
}

/// Reads the FIFO at `path` to its end, on a thread.
fn read_fifo(path: &Path) -> std::thread::JoinHandle<Vec<u8>> {
    let path = path.to_path_buf();
    std::thread::spawn(move || {
        let mut bytes = Vec::new();
        File::open(path).unwrap().read_to_end(&mut bytes).unwrap();
        bytes
    })
}

#[test]
fn a_fifo_is_written_through_and_its_check_never_waits() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("fifo");
    mkfifo(&fifo);
    let f = fifo.to_str().unwrap();
    // With a reader: the bytes go through it, and it stays a FIFO.
    let reader = read_fifo(&fifo);
    let o = run(TMLC, &[MISSION, "-o", f]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(reader.join().unwrap(), binary());
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    // Without a reader, checking the output does not wait for one: a mission with errors
    // writes nothing and ends at once.
    let broken = dir.join("broken.xml");
    std::fs::write(
        &broken,
        "<mission name=\"m\"><task name=\"t\"><action name=\"LANDD\"/></task></mission>",
    )
    .unwrap();
    let o = run_within(
        TMLC,
        &[broken.to_str().unwrap(), "-o", f],
        Duration::from_secs(30),
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    // A trace streams into a FIFO as the flight goes, the same lines as into a file.
    let bin = dir.join("m.bin");
    std::fs::write(&bin, binary()).unwrap();
    let b = bin.to_str().unwrap();
    let reader = read_fifo(&fifo);
    let o = run(TMLRT, &[b, "--sim", "--trace", f]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let streamed = reader.join().unwrap();
    let file = dir.join("t.jsonl");
    let o = run(TMLRT, &[b, "--sim", "--trace", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    assert!(streamed == std::fs::read(&file).unwrap(), "the same trace");
    assert_eq!(
        leftovers(&dir, &["fifo", "broken.xml", "m.bin", "t.jsonl"]),
        [] as [&str; 0]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_socket_is_written_through() {
    let dir = temp_dir("socket");
    let path = dir.join("sock");
    let listener = std::os::unix::net::UnixListener::bind(&path).unwrap();
    let reader = std::thread::spawn(move || {
        let (mut stream, _) = listener.accept().unwrap();
        let mut bytes = Vec::new();
        stream.read_to_end(&mut bytes).unwrap();
        bytes
    });
    let o = run(TMLC, &[MISSION, "--emit=ir", "-o", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let printed = run(TMLC, &[MISSION, "--emit=ir"]).stdout;
    assert_eq!(reader.join().unwrap(), printed);
    assert!(std::fs::metadata(&path).unwrap().file_type().is_socket());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_symbolic_link_is_followed_and_stays_a_link() {
    let dir = temp_dir("link");
    std::fs::create_dir(dir.join("real")).unwrap();
    let target = dir.join("real/m.bin");
    std::fs::write(&target, "old").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
    // A relative link, resolved from its own folder, and a link to that link.
    std::fs::create_dir(dir.join("links")).unwrap();
    let link = dir.join("links/m.bin");
    std::os::unix::fs::symlink("../real/m.bin", &link).unwrap();
    let chain = dir.join("chain.bin");
    std::os::unix::fs::symlink(&link, &chain).unwrap();
    for out in [&link, &chain] {
        std::fs::write(&target, "old").unwrap();
        let o = run(TMLC, &[MISSION, "-o", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
        assert!(
            std::fs::symlink_metadata(out)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&target).unwrap(), binary(), "{out:?}");
        let mode = std::fs::metadata(&target).unwrap().permissions().mode();
        assert_eq!(
            mode & 0o777,
            0o640,
            "the replaced file's permissions are kept"
        );
    }
    assert_eq!(leftovers(&dir.join("real"), &["m.bin"]), [] as [&str; 0]);
    assert_eq!(leftovers(&dir.join("links"), &["m.bin"]), [] as [&str; 0]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn what_cannot_be_written_is_refused_before_the_work() {
    let dir = temp_dir("refused");
    std::os::unix::fs::symlink("nowhere/m.bin", dir.join("dangling")).unwrap();
    std::os::unix::fs::symlink("loop2", dir.join("loop1")).unwrap();
    std::os::unix::fs::symlink("loop1", dir.join("loop2")).unwrap();
    std::fs::create_dir(dir.join("folder")).unwrap();
    std::fs::write(dir.join("file"), "").unwrap();
    let at = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let cases = [
        (at("dangling"), "which does not exist"),
        (at("loop1"), "symbolic links in a row"),
        (at("folder"), "is a folder"),
        (at("absent/m.bin"), "does not exist"),
        (at("file/m.bin"), "is not a folder"),
        // Written as a folder: not one to create, nor the file it would name without the `/`.
        (at("absent/"), "names a folder"),
        (at("file/"), "names a folder"),
        (at("file/."), "names a folder"),
        (at("folder/"), "names a folder"),
    ];
    // A mission with errors: had its output been checked after compiling, its diagnostics
    // would show; checked before, nothing else does.
    let broken = at("broken.xml");
    std::fs::write(
        &broken,
        "<mission name=\"m\"><task name=\"t\"><action name=\"LANDD\"/></task></mission>",
    )
    .unwrap();
    let bin = at("m.bin");
    std::fs::write(&bin, binary()).unwrap();
    for (out, why) in &cases {
        let o = run(TMLC, &[&broken, "-o", out]);
        assert_eq!(o.status.code(), Some(2), "{out}: {}", text(&o.stderr));
        let err = text(&o.stderr);
        assert!(
            err.contains(why) && !err.contains("TML0200"),
            "{out}: {err}"
        );
        // Nor is a flight flown for nothing: no progress, no summary.
        let o = run(TMLRT, &[&bin, "--sim", "--trace", out]);
        assert_eq!(o.status.code(), Some(2), "{out}: {}", text(&o.stderr));
        let err = text(&o.stderr);
        assert!(o.stdout.is_empty() && err.contains(why), "{out}: {err}");
    }
    std::fs::create_dir(dir.join("folder.png")).unwrap();
    mkfifo(&dir.join("fifo.svg"));
    for out in [
        at("folder.png"),
        at("absent/plot.png"),
        at("file/plot.svg"),
        at("fifo.svg/"),
    ] {
        let o = run_within(
            TMLRT,
            &[&bin, "--sim", "--plot", &out],
            Duration::from_secs(60),
        );
        assert_eq!(o.status.code(), Some(2), "{out}: {}", text(&o.stderr));
        assert!(o.stdout.is_empty(), "{out}");
    }
    assert_eq!(
        std::fs::read(dir.join("file")).unwrap(),
        b"",
        "the file is untouched"
    );
    assert!(!dir.join("absent").exists());
    // A folder nobody may write in (root may write anywhere).
    let locked = dir.join("locked");
    std::fs::create_dir(&locked).unwrap();
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o555)).unwrap();
    if is_root() {
        support::notice("the read-only folder case skipped: root writes in any folder");
    } else {
        let out = locked.join("m.bin");
        let o = run(TMLC, &[&broken, "-o", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            text(&o.stderr).contains("cannot write in the folder"),
            "{}",
            text(&o.stderr)
        );
    }
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755)).unwrap();
    // An unknown plot format is refused before the flight too.
    let o = run(TMLRT, &[&bin, "--sim", "--plot", &at("plot.jpg")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        o.stdout.is_empty() && text(&o.stderr).contains("`.png`"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(
        leftovers(
            &dir,
            &[
                "dangling",
                "loop1",
                "loop2",
                "folder",
                "folder.png",
                "fifo.svg",
                "file",
                "broken.xml",
                "locked",
                "m.bin"
            ]
        ),
        [] as [&str; 0]
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs `tmlc` with its standard output on `stdout`.
fn tmlc_with_stdout(args: &[&str], stdout: impl Into<Stdio>) -> Output {
    Command::new(TMLC)
        .args(args)
        .current_dir(root())
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[test]
fn a_descriptor_is_written_as_the_shell_opened_it() {
    let dir = temp_dir("descriptor");
    let expected = binary();
    // The test's own link to standard output, as `/dev/stdout` is one (the machine's is never
    // written by a test).
    let stdout_link = dir.join("stdout");
    std::os::unix::fs::symlink("/proc/self/fd/1", &stdout_link).unwrap();
    let stdout_link = stdout_link.to_str().unwrap();
    // Standard output a pipe: such a link and `/proc/self/fd/1` go into it.
    for name in [stdout_link, "/proc/self/fd/1"] {
        let o = tmlc_with_stdout(&[MISSION, "-o", name], Stdio::piped());
        assert_eq!(o.status.code(), Some(0), "{name}: {}", text(&o.stderr));
        assert_eq!(o.stdout, expected, "{name}");
    }
    // Standard output a file opened to append (`>>`): appended to, not replaced.
    let log = dir.join("log.bin");
    std::fs::write(&log, "kept\n").unwrap();
    let file = File::options().append(true).open(&log).unwrap();
    let o = tmlc_with_stdout(&[MISSION, "-o", stdout_link], file);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let mut appended = b"kept\n".to_vec();
    appended.extend(&expected);
    assert_eq!(std::fs::read(&log).unwrap(), appended);
    // Another descriptor (`3>file`, as a process substitution gives): written through; one open
    // only for reading is refused before the work.
    let out = dir.join("three.bin");
    let script = format!(
        "exec \"$0\" {MISSION} -o /proc/self/fd/3 3>'{}'",
        out.display()
    );
    let o = Command::new("sh")
        .args(["-c", &script, TMLC])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(std::fs::read(&out).unwrap(), expected);
    let script = format!(
        "exec \"$0\" {MISSION} -o /proc/self/fd/3 3<'{}'",
        out.display()
    );
    let o = Command::new("sh")
        .args(["-c", &script, TMLC])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("not open for writing"),
        "{}",
        text(&o.stderr)
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_input_is_never_overwritten() {
    let dir = temp_dir("input");
    let mission = dir.join("m.xml");
    let original = std::fs::read(root().join(MISSION)).unwrap();
    std::fs::write(&mission, &original).unwrap();
    let m = mission.to_str().unwrap();
    // Through a symbolic link, a hard link, and standard output appending to it.
    let link = dir.join("link.xml");
    std::os::unix::fs::symlink(&mission, &link).unwrap();
    let hard = dir.join("hard.xml");
    std::fs::hard_link(&mission, &hard).unwrap();
    for out in [link.to_str().unwrap(), hard.to_str().unwrap()] {
        let o = run(TMLC, &[m, "-o", out]);
        assert_eq!(o.status.code(), Some(2), "{out}");
        assert!(
            text(&o.stderr).contains("refusing to overwrite"),
            "{}",
            text(&o.stderr)
        );
    }
    let append = File::options().append(true).open(&mission).unwrap();
    let o = tmlc_with_stdout(&[m, "-o", "/proc/self/fd/1"], append);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert_eq!(std::fs::read(&mission).unwrap(), original);
    // The default output of a mission named `.bin` would be the mission itself.
    let named_bin = dir.join("odd.bin");
    std::fs::write(&named_bin, &original).unwrap();
    let o = run(TMLC, &[named_bin.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(&named_bin).unwrap(), original);
    // tmlrt's inputs: the binary, the script, the world.
    let bin = dir.join("m.bin");
    std::fs::write(&bin, binary()).unwrap();
    let b = bin.to_str().unwrap();
    // A binary whose name a plot could have.
    let png = dir.join("m.png");
    std::fs::write(&png, binary()).unwrap();
    let p = png.to_str().unwrap();
    let script = "missions/scripts/search_5_1_found.toml";
    for args in [
        &[b, "--script", script, "--trace", b][..],
        &[b, "--script", script, "--trace", script],
        &[
            b,
            "--sim",
            "--world",
            "missions/default_world.toml",
            "--trace",
            "missions/default_world.toml",
        ],
        &[p, "--sim", "--plot", p],
    ] {
        let o = run(TMLRT, args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o.stderr));
        assert!(
            text(&o.stderr).contains("refusing to overwrite"),
            "{}",
            text(&o.stderr)
        );
    }
    assert!(
        tml_runtime::load(&std::fs::read(&bin).unwrap()).is_ok(),
        "the binary is intact"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_project_file_and_what_it_names_are_inputs_too() {
    let dir = temp_dir("project-inputs");
    std::fs::create_dir_all(dir.join("worlds")).unwrap();
    let world = std::fs::read(root().join("missions/default_world.toml")).unwrap();
    std::fs::write(dir.join("worlds/w.toml"), &world).unwrap();
    let o = run(TMLC, &["--print-profile"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    std::fs::write(dir.join("p.toml"), &o.stdout).unwrap();
    let project = "profile = \"p.toml\"\nworld = \"worlds/w.toml\"\n";
    std::fs::write(dir.join("tml.toml"), project).unwrap();
    std::fs::copy(root().join(MISSION), dir.join("m.xml")).unwrap();
    let m = dir.join("m.xml");
    for (target, emit) in [
        ("tml.toml", None),
        ("p.toml", Some("--emit=ir")),
        ("worlds/w.toml", None),
    ] {
        let out = dir.join(target);
        let before = std::fs::read(&out).unwrap();
        let mut args = vec![m.to_str().unwrap(), "-o", out.to_str().unwrap()];
        args.extend(emit);
        let o = run(TMLC, &args);
        assert_eq!(o.status.code(), Some(2), "{target}: {}", text(&o.stderr));
        assert!(
            text(&o.stderr).contains("refusing to overwrite"),
            "{target}: {}",
            text(&o.stderr)
        );
        assert_eq!(std::fs::read(&out).unwrap(), before, "{target}");
    }
    // Given on the command line, the project's profile and world are not read.
    let given = [
        "--profile",
        "compiler/src/profile/default.toml",
        "--world",
        "missions/default_world.toml",
    ];
    let out = dir.join("p.toml");
    let mut args = vec![m.to_str().unwrap(), "-o", out.to_str().unwrap()];
    args.extend(given);
    let o = run(TMLC, &args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    std::fs::remove_dir_all(&dir).ok();
}
