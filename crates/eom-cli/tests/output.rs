//! How the `eom` binary writes its outputs: `-o` writes through (regular files replaced
//! atomically with their mode and owner, symbolic links followed, devices and FIFOs written
//! in place), `-o -` is standard output, failures are clean errors naming the path, and
//! closed pipes never make it panic.
#![cfg(unix)]

use std::fs;
use std::io::Read;
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The model every test generates, by absolute path (the commands run in scratch folders).
fn wheel_rod() -> String {
    root().join("models/wheel_rod.toml").to_str().unwrap().to_string()
}

fn eom_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_eom")).args(args).current_dir(dir).output().expect("eom runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh, empty scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("eom-output-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// `eom codegen <wheel_rod>` to standard output: what every `-o` below must hold (the
/// header names the model path as given).
fn module() -> String {
    let o = eom_in(&root(), &["codegen", &wheel_rod()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("pub struct WheelRod<F>"));
    text
}

/// Whether `bytes` are the generated module (without printing megabytes when not).
fn is_module(bytes: &[u8]) -> bool {
    bytes == module().as_bytes()
}

fn codegen_to(dir: &Path, out: &Path) -> Output {
    eom_in(dir, &["codegen", &wheel_rod(), "-o", out.to_str().unwrap()])
}

/// Names in `dir` that look like a temporary file left behind.
fn leftovers(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

fn is_root(dir: &Path) -> bool {
    let probe = dir.join("owner-probe");
    fs::write(&probe, "").unwrap();
    let root = fs::metadata(&probe).unwrap().uid() == 0;
    fs::remove_file(probe).unwrap();
    root
}

#[test]
fn a_regular_file_is_replaced_atomically_with_its_mode_and_owner() {
    let dir = scratch("regular");
    let out = dir.join("wheel_rod.rs");
    fs::write(&out, "old contents\n").unwrap();
    fs::set_permissions(&out, fs::Permissions::from_mode(0o640)).unwrap();
    // Root can give the file away; eom (also root) must give the new one the same owner.
    let owner = if is_root(&dir) {
        std::os::unix::fs::chown(&out, Some(65534), Some(65534)).unwrap();
        (65534, 65534)
    } else {
        let m = fs::metadata(&out).unwrap();
        (m.uid(), m.gid())
    };
    let before = fs::metadata(&out).unwrap();

    let o = codegen_to(&dir, &out);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let after = fs::metadata(&out).unwrap();
    assert!(is_module(&fs::read(&out).unwrap()));
    assert_eq!(after.permissions().mode() & 0o7777, 0o640, "the mode is kept");
    assert_eq!((after.uid(), after.gid()), owner, "the owner is kept");
    // Replaced by a rename (a new inode), not rewritten in place.
    assert_ne!(after.ino(), before.ino());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));

    // A new file gets the usual mode of new files (0666 less the umask: never more).
    let new = dir.join("new.rs");
    let o = codegen_to(&dir, &new);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(fs::metadata(&new).unwrap().permissions().mode() & 0o7111, 0);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn symbolic_links_are_followed_and_kept() {
    let dir = scratch("links");
    fs::create_dir_all(dir.join("real")).unwrap();
    fs::create_dir_all(dir.join("sub")).unwrap();
    let target = dir.join("real/target.rs");
    fs::write(&target, "old\n").unwrap();
    fs::set_permissions(&target, fs::Permissions::from_mode(0o600)).unwrap();
    // A chain: first -> second (relative) -> real/target.rs (absolute).
    std::os::unix::fs::symlink("second", dir.join("first")).unwrap();
    std::os::unix::fs::symlink(&target, dir.join("second")).unwrap();
    // A relative link is relative to its own folder, not to eom's working directory.
    std::os::unix::fs::symlink("../real/other.rs", dir.join("sub/rel")).unwrap();
    fs::write(dir.join("real/other.rs"), "old\n").unwrap();
    // A dangling link creates the file it names.
    std::os::unix::fs::symlink("real/created.rs", dir.join("dangling")).unwrap();

    for (link, file) in
        [("first", "real/target.rs"), ("sub/rel", "real/other.rs"), ("dangling", "real/created.rs")]
    {
        let o = eom_in(&root(), &["codegen", &wheel_rod(), "-o", dir.join(link).to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{link}: {}", stderr(&o));
        assert!(fs::symlink_metadata(dir.join(link)).unwrap().file_type().is_symlink(), "{link}");
        assert!(is_module(&fs::read(dir.join(file)).unwrap()), "{link} -> {file}");
    }
    assert_eq!(fs::read_link(dir.join("first")).unwrap(), Path::new("second"));
    assert_eq!(fs::read_link(dir.join("second")).unwrap(), target);
    assert_eq!(fs::metadata(&target).unwrap().permissions().mode() & 0o7777, 0o600);
    assert!(leftovers(&dir.join("real")).is_empty());

    // A plot through a link, too.
    std::os::unix::fs::symlink("real/plot.svg", dir.join("plot.svg")).unwrap();
    let o = eom_in(
        &dir,
        &["simulate", &wheel_rod(), "--t-end", "0.1", "--samples", "3", "--plot", "plot.svg"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(fs::symlink_metadata(dir.join("plot.svg")).unwrap().file_type().is_symlink());
    assert!(fs::read_to_string(dir.join("real/plot.svg")).unwrap().contains("<svg"));

    // A loop of links is an error naming the path.
    std::os::unix::fs::symlink("loop_b", dir.join("loop_a")).unwrap();
    std::os::unix::fs::symlink("loop_a", dir.join("loop_b")).unwrap();
    let o = codegen_to(&dir, &dir.join("loop_a"));
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("loop_a") && !stderr(&o).contains("panicked"), "{}", stderr(&o));
    let _ = fs::remove_dir_all(&dir);
}

/// Runs `eom` writing to the FIFO `fifo` while a thread reads it; returns what was read.
fn through_fifo(dir: &Path, fifo: &Path, args: &[&str]) -> Vec<u8> {
    let status = Command::new("mkfifo").arg(fifo).status().expect("mkfifo runs");
    assert!(status.success());
    // Held open for writing (Linux opens a FIFO for reading and writing without waiting),
    // so that opening the reading end does not wait for a writer, and the reader sees the
    // end only when eom and this are done: a FIFO replaced by a file leaves it reading
    // nothing, not hanging.
    let keep = fs::OpenOptions::new().read(true).write(true).open(fifo).unwrap();
    let mut end = fs::File::open(fifo).unwrap();
    let reader = std::thread::spawn(move || {
        let mut bytes = Vec::new();
        end.read_to_end(&mut bytes).unwrap();
        bytes
    });
    let o = eom_in(dir, args);
    drop(keep);
    let bytes = reader.join().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(fs::symlink_metadata(fifo).unwrap().file_type().is_fifo(), "still a FIFO");
    bytes
}

#[test]
fn a_fifo_is_written_not_replaced() {
    let dir = scratch("fifo");
    let fifo = dir.join("module.rs");
    let read = through_fifo(&dir, &fifo, &["codegen", &wheel_rod(), "-o", "module.rs"]);
    assert!(is_module(&read), "{} bytes", read.len());
    // A binary output as well: a PNG plot.
    let plot = dir.join("plot.png");
    let args = ["simulate", &wheel_rod(), "--t-end", "0.1", "--samples", "3", "--plot", "plot.png"];
    let read = through_fifo(&dir, &plot, &args);
    assert!(read.starts_with(b"\x89PNG\r\n\x1a\n"), "{} bytes", read.len());
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_device_node_is_written_not_replaced() {
    let dir = scratch("device");
    if !is_root(&dir) {
        eprintln!("note: not root, so no device node can be made: this case is skipped");
        let _ = fs::remove_dir_all(&dir);
        return;
    }
    // Our own null device (1, 3) and full device (1, 7), never the system's.
    for (name, minor) in [("null", "3"), ("full", "7")] {
        let status = Command::new("mknod").arg(dir.join(name)).args(["c", "1", minor]).status();
        assert!(status.expect("mknod runs").success());
    }
    let null = dir.join("null");
    let o = codegen_to(&dir, &null);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let m = fs::symlink_metadata(&null).unwrap();
    assert!(m.file_type().is_char_device(), "still a device");
    assert_eq!(m.rdev(), (1 << 8) | 3);
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));

    // A device that refuses the bytes is an error naming it.
    let full = dir.join("full");
    let o = codegen_to(&dir, &full);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains(full.to_str().unwrap()) && e.contains("No space left"), "{e}");
    assert!(fs::symlink_metadata(&full).unwrap().file_type().is_char_device());
    // So is a full standard output (it used to be ignored like a closed pipe).
    let o = Command::new(env!("CARGO_BIN_EXE_eom"))
        .args(["codegen", &wheel_rod()])
        .stdout(fs::OpenOptions::new().write(true).open(&full).unwrap())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cannot write to standard output"), "{}", stderr(&o));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_socket_is_an_error_naming_it() {
    let dir = scratch("socket");
    let socket = dir.join("socket");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    let o = codegen_to(&dir, &socket);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("cannot write") && e.contains(socket.to_str().unwrap()), "{e}");
    assert!(fs::symlink_metadata(&socket).unwrap().file_type().is_socket(), "not replaced");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn dash_is_standard_output_for_every_output_flag() {
    let dir = scratch("dash");
    let model = wheel_rod();
    let commands: [&[&str]; 6] = [
        &["derive", &model],
        &["codegen", &model],
        &["simulate", &model, "--t-end", "0.1", "--samples", "3"],
        &["linearize", &model],
        &["lqr", &model, "--q", "1,100,1,1", "--r", "1"],
        &["model", "chain", "--links", "2"],
    ];
    for args in commands {
        let plain = eom_in(&dir, args);
        let dashed = eom_in(&dir, &[args, &["-o", "-"]].concat());
        assert_eq!(dashed.status.code(), Some(0), "{args:?}: {}", stderr(&dashed));
        assert!(!plain.stdout.is_empty(), "{args:?}");
        assert_eq!(dashed.stdout, plain.stdout, "{args:?}");
    }
    assert!(!dir.join("-").exists(), "no file named -");
    // A plot takes its format from its extension, which standard output has not.
    let o = eom_in(&dir, &["simulate", &model, "--plot", "-"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--plot -: a plot is written to a file"), "{}", stderr(&o));
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn an_unwritable_directory_is_a_clean_error_naming_the_path() {
    let dir = scratch("unwritable");
    let locked = dir.join("locked");
    fs::create_dir(&locked).unwrap();
    fs::set_permissions(&dir, fs::Permissions::from_mode(0o755)).unwrap();
    fs::set_permissions(&locked, fs::Permissions::from_mode(0o555)).unwrap();
    // Root writes anywhere: run eom as nobody then, for whom the folder is read-only.
    let root_user = is_root(&dir);
    // Nobody may not reach the build's binary or the checkout (a clone in a folder of mode
    // 0700, as `mktemp -d` makes): both are copied into the scratch folder, which they may.
    let (eom, model) = if root_user {
        let eom = dir.join("eom");
        fs::copy(env!("CARGO_BIN_EXE_eom"), &eom).unwrap();
        let model = dir.join("wheel_rod.toml");
        fs::copy(wheel_rod(), &model).unwrap();
        fs::set_permissions(&model, fs::Permissions::from_mode(0o644)).unwrap();
        (eom, model.to_str().unwrap().to_string())
    } else {
        (PathBuf::from(env!("CARGO_BIN_EXE_eom")), wheel_rod())
    };
    let run = |args: &[&str]| {
        let mut c = Command::new(&eom);
        c.args(args).current_dir(&dir);
        if root_user {
            c.uid(65534).gid(65534);
        }
        c.output().expect("eom runs")
    };
    let out = locked.join("wheel_rod.rs");
    let plot = locked.join("plot.svg");
    let sub = locked.join("sub");
    let cases: [(Vec<&str>, &Path); 5] = [
        (vec!["codegen", &model, "-o", out.to_str().unwrap()], &out),
        (vec!["derive", &model, "-o", out.to_str().unwrap()], &out),
        (vec!["simulate", &model, "--t-end", "0.1", "--plot", plot.to_str().unwrap()], &plot),
        (vec!["paper", "--out-dir", sub.to_str().unwrap()], &sub),
        (vec!["control-study", "--out-dir", sub.to_str().unwrap()], &sub),
    ];
    for (args, path) in cases {
        let o = run(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {e}");
        assert!(e.contains(path.to_str().unwrap()), "{args:?}: {e}");
        assert!(e.contains("Permission denied"), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
    }
    assert_eq!(fs::read_dir(&locked).unwrap().count(), 0, "nothing left in the folder");
    // A folder that does not exist.
    let missing = dir.join("missing/wheel_rod.rs");
    let o = run(&["codegen", &model, "-o", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains(missing.to_str().unwrap()), "{}", stderr(&o));
    fs::set_permissions(&locked, fs::Permissions::from_mode(0o755)).unwrap();
    let _ = fs::remove_dir_all(&dir);
}

/// A pipe whose reading end is already closed, as after `eom … | true`.
fn closed_pipe() -> Stdio {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    writer.into()
}

#[test]
fn closed_pipes_never_make_eom_panic() {
    let run = |args: &[&str], closed_out: bool, closed_err: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_eom"));
        c.args(args).current_dir(root());
        c.stdout(if closed_out { closed_pipe() } else { Stdio::null() });
        c.stderr(if closed_err { closed_pipe() } else { Stdio::null() });
        c.status().expect("eom runs").code()
    };
    let bad_model = "tests/malformed/unknown_symbol_near_miss.toml";
    for (args, code) in [
        // Errors on a closed stderr: the model error, one of ours, one of clap's.
        (vec!["derive", bad_model], Some(1)),
        (vec!["simulate", "models/wheel_rod.toml", "--set", "m_q=3"], Some(2)),
        (vec!["derive", "--no-such-flag"], Some(2)),
    ] {
        assert_eq!(run(&args, false, true), code, "{args:?}, stderr closed");
        assert_eq!(run(&args, true, true), code, "{args:?}, both closed");
    }
    for args in [
        vec!["derive", "models/wheel_rod.toml"],
        vec!["codegen", "models/wheel_rod.toml", "-o", "-"],
        vec!["sym", "canonical", "sin(x)^2 + cos(x)^2"],
        vec!["--help"],
    ] {
        assert_eq!(run(&args, true, false), Some(0), "{args:?}, stdout closed");
        assert_eq!(run(&args, true, true), Some(0), "{args:?}, both closed");
    }
}
